//! The model-error estimate of a decomposition: how far each line moves when the analysis
//! changes.
//!
//! The standard errors of a term (`*_sigma`) are those of white noise. On real records the
//! larger error is usually the model's: a line blended with an unresolved neighbour, a
//! slow drift of the frequency, the leakage of weaker lines left out. Laskar judges a
//! frequency by its stability under a change of the analysis (J. Laskar, 1993, Physica D
//! 67, 257–281, Sect. 3; J. Laskar, 2003, arXiv:math/0305364, Sects. 3–4): the frequency
//! found with two different weighting windows, or over two different time intervals,
//! differs by little for an isolated, steady line and by much for a blend or a drift.
//!
//! - [`Stability::Window`] decomposes the series again with the window of order `p + 1`
//!   (its side lobes fall faster, so it weighs unresolved neighbours and leakage
//!   differently) and reports `|ν_p − ν_{p+1}|` and `|A_p − A_{p+1}|`.
//! - [`Stability::Halves`] decomposes the first and the second half of the record and
//!   reports `|ν_first − ν_second|` and `|A_first − A_second|`. For a line whose frequency
//!   drifts, this is the drift over half the record (the quantity of frequency-map
//!   analysis); for a steady line it is about `2√2` times the noise σ of the whole record,
//!   since each half has half the samples and half the span.
//!
//! Each term is matched with its counterpart within half a resolution bin of the analysis
//! it is compared with (same sign of frequency for a complex series). A term with no
//! counterpart is not confirmed: its frequency stability is set to half a bin of the whole
//! record, `π/T`, and its amplitude stability to its amplitude.

use crate::term::{Decomposition, Term};
use std::f64::consts::PI;

/// Which stability test gives every term its model-error estimate.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Stability {
    /// No test (the default of the library): only the white-noise σ's.
    #[default]
    Off,
    /// The same record with the window of the next order, `p + 1`.
    Window,
    /// The first and the second half of the record, with the same window.
    Halves,
}

impl Stability {
    /// The name used by the command line and the output files.
    pub fn as_str(self) -> &'static str {
        match self {
            Stability::Off => "off",
            Stability::Window => "window",
            Stability::Halves => "halves",
        }
    }
}

impl std::fmt::Display for Stability {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

impl std::str::FromStr for Stability {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "off" | "none" => Ok(Stability::Off),
            "window" => Ok(Stability::Window),
            "halves" => Ok(Stability::Halves),
            other => Err(format!(
                "unknown stability test `{other}` (expected off, window or halves)"
            )),
        }
    }
}

/// The counterpart of `term` in `other`: same sign of frequency (for a complex series),
/// within `reach` rad per time unit, the nearest in frequency and amplitude. Returns its
/// index.
pub fn counterpart(term: &Term, other: &Decomposition, reach: f64) -> Option<usize> {
    let resolution = other.resolution();
    other
        .terms
        .iter()
        .enumerate()
        .filter(|(_, a)| a.frequency.signum() == term.frequency.signum() || term.frequency == 0.0)
        .filter(|(_, a)| (a.frequency - term.frequency).abs() <= reach)
        .map(|(j, a)| {
            // Distance in bins plus the amplitude mismatch in e-folds: two lines of the
            // same strength a quarter bin apart stay apart.
            let amplitude_mismatch = if a.amplitude > 0.0 && term.amplitude > 0.0 {
                (a.amplitude / term.amplitude).ln().abs()
            } else {
                f64::INFINITY
            };
            let d = (a.frequency - term.frequency).abs() / resolution + amplitude_mismatch;
            (j, d)
        })
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .map(|(j, _)| j)
}

/// Half a resolution bin of `d`, `π/T`: the reach of a counterpart, and the stability of a
/// term that has none.
fn half_bin(d: &Decomposition) -> f64 {
    PI / (d.n_samples as f64 * d.dt)
}

/// Sets every term's stability from the decomposition of the same record with the
/// window of the next order.
pub(crate) fn apply_window(primary: &mut Decomposition, alternate: &Decomposition) {
    let reach = half_bin(primary);
    for t in &mut primary.terms {
        let (df, da) = match counterpart(t, alternate, reach) {
            Some(j) => {
                let a = &alternate.terms[j];
                (
                    (a.frequency - t.frequency).abs(),
                    (a.amplitude - t.amplitude).abs(),
                )
            }
            None => (reach, t.amplitude),
        };
        t.frequency_stability = Some(df);
        t.amplitude_stability = Some(da);
    }
    primary.stability = Stability::Window;
}

/// Sets every term's stability from the decompositions of the two halves of the record.
pub(crate) fn apply_halves(
    primary: &mut Decomposition,
    first: &Decomposition,
    second: &Decomposition,
) {
    let unconfirmed = half_bin(primary);
    let reach = half_bin(first);
    for t in &mut primary.terms {
        let pair = counterpart(t, first, reach).zip(counterpart(t, second, reach));
        let (df, da) = match pair {
            Some((i, j)) => {
                let (a, b) = (&first.terms[i], &second.terms[j]);
                (
                    (a.frequency - b.frequency).abs(),
                    (a.amplitude - b.amplitude).abs(),
                )
            }
            None => (unconfirmed, t.amplitude),
        };
        t.frequency_stability = Some(df);
        t.amplitude_stability = Some(da);
    }
    primary.stability = Stability::Halves;
}
