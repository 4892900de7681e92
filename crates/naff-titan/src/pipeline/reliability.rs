//! The reliability of a frequency: how far it moves when the analysis changes.
//!
//! Laskar's frequency-map analysis judges a frequency by its stability under a change of
//! the analysis: the frequency found over two different time intervals, or with two
//! different weighting windows, differs by little for a well-determined (isolated) line and
//! by much for a line that is blended with an unresolved neighbour (J. Laskar, 1993,
//! "Frequency analysis for multi-dimensional systems. Global dynamics and diffusion",
//! Physica D 67, 257–281, Sect. 3; J. Laskar, 2003, "Frequency map analysis and
//! quasiperiodic decompositions", arXiv:math/0305364, Sects. 3–4). Here every variable is
//! decomposed a second time with the window `χ_p` of another order ([`ALTERNATE_WINDOW_ORDER`]
//! instead of the engine's default 1) and each term is matched with its counterpart:
//!
//! - the difference of the two frequencies, the **window shift**, is a measure of the
//!   frequency's uncertainty that includes the contamination by unresolved neighbours,
//!   which the formal standard error of the least-squares fit does not see;
//! - a free mode (φu, φv, φw) is measured from its **most stable member**: for the complex
//!   ηq + iξq a free libration appears as a pair `±φw` and the two members are blended
//!   with different forced neighbours, so one may be clean while the other is not
//!   ([`measure_free_mode`]).

use naff::term::{Decomposition, Term};

/// The window order of the second decomposition (the first one uses the engine's default,
/// 1). Order 2 narrows the side lobes further (Laskar 2003, Sect. 3) and so weighs an
/// unresolved neighbour differently.
pub const ALTERNATE_WINDOW_ORDER: u32 = 2;

/// Window shifts are looked for within this fraction of the resolution `2π/T`: a line
/// that moves further than half a bin is not the same line.
const MATCH_FRACTION_OF_RESOLUTION: f64 = 0.5;

/// A member is a candidate only if its amplitude is at least this fraction of the
/// strongest member's: a faint member is stable for want of neighbours, not for its
/// quality, and it is measured less precisely.
const MIN_MEMBER_AMPLITUDE_FRACTION: f64 = 0.1;

/// The counterpart of `term` in `alternate` within half a bin: the engine's matching of
/// the window stability test ([`naff::stability::counterpart`]). Returns its index.
pub fn counterpart(term: &Term, alternate: &Decomposition, resolution_rad: f64) -> Option<usize> {
    naff::stability::counterpart(
        term,
        alternate,
        MATCH_FRACTION_OF_RESOLUTION * resolution_rad,
    )
}

/// `|ν(p = 1) − ν(p = 2)|` of `term`, rad per time unit, or `None` when it has no
/// counterpart in `alternate` (the term is then not confirmed by the second window).
pub fn window_shift(term: &Term, alternate: &Decomposition, resolution_rad: f64) -> Option<f64> {
    counterpart(term, alternate, resolution_rad)
        .map(|j| (alternate.terms[j].frequency - term.frequency).abs())
}

/// One member (`+ν` or `−ν`) of a free mode, seen with the two windows.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct MemberStability {
    /// Signed frequency with the default window, rad/yr.
    pub frequency: f64,
    /// Signed frequency of its counterpart with the alternate window, rad/yr (none when
    /// the alternate decomposition has no counterpart).
    pub alternate_frequency: Option<f64>,
    /// Amplitude with the default window.
    pub amplitude: f64,
    /// Formal standard error of the frequency, rad/yr.
    pub frequency_sigma: f64,
    /// `|frequency − alternate_frequency|`, rad/yr.
    pub window_shift: Option<f64>,
}

/// A free mode measured from its most stable member.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct FreeModeMeasurement {
    /// `|ν|` of the chosen member with the default window, rad/yr.
    pub frequency_rad_per_year: f64,
    /// Its uncertainty: `√(σ_formal² + shift²)`, rad/yr.
    pub uncertainty_rad_per_year: f64,
    /// The chosen member's index in `members`.
    pub chosen: usize,
    /// The candidate members (the strongest of each sign), strongest first.
    pub members: Vec<MemberStability>,
}

impl FreeModeMeasurement {
    /// The chosen member.
    pub fn member(&self) -> &MemberStability {
        &self.members[self.chosen]
    }
}

/// Measures the free mode of analytical frequency `frequency_guess` (rad/yr, > 0) in
/// `primary` (default window) with the help of `alternate` (window order
/// [`ALTERNATE_WINDOW_ORDER`]), skipping the terms of `primary` listed in `excluded`
/// (recovered short periods, whose frequency is not the detected one).
///
/// The candidates are the strongest term of each sign within 10 % of `|ν| =
/// frequency_guess` (one for a real series, two for a complex one), each at least
/// a tenth of the strongest. The chosen one has the smallest
/// window shift; a member without counterpart counts as unstable. Returns `None` when no
/// term is near `frequency_guess`.
pub fn measure_free_mode(
    primary: &Decomposition,
    alternate: &Decomposition,
    excluded: &[usize],
    frequency_guess: f64,
    resolution_rad: f64,
) -> Option<FreeModeMeasurement> {
    let near = |sign: f64| {
        primary
            .terms
            .iter()
            .enumerate()
            .filter(|(j, _)| !excluded.contains(j))
            .filter(|(_, t)| t.frequency != 0.0 && t.frequency.signum() == sign)
            .filter(|(_, t)| (t.frequency.abs() - frequency_guess).abs() < 0.1 * frequency_guess)
            .max_by(|a, b| a.1.amplitude.total_cmp(&b.1.amplitude))
            .map(|(_, t)| *t)
    };
    let mut found: Vec<Term> = [1.0, -1.0].into_iter().filter_map(near).collect();
    found.sort_by(|a, b| b.amplitude.total_cmp(&a.amplitude));
    let strongest = found.first()?.amplitude;
    let members: Vec<MemberStability> = found
        .iter()
        .filter(|t| t.amplitude >= MIN_MEMBER_AMPLITUDE_FRACTION * strongest)
        .map(|t| {
            let alt = counterpart(t, alternate, resolution_rad).map(|j| alternate.terms[j]);
            MemberStability {
                frequency: t.frequency,
                alternate_frequency: alt.map(|a| a.frequency),
                amplitude: t.amplitude,
                frequency_sigma: t.frequency_sigma,
                window_shift: alt.map(|a| (a.frequency - t.frequency).abs()),
            }
        })
        .collect();
    // Smallest shift wins; no counterpart ranks last; ties keep the stronger member.
    let chosen = (0..members.len())
        .min_by(|&a, &b| {
            let s = |m: &MemberStability| m.window_shift.unwrap_or(f64::INFINITY);
            s(&members[a]).total_cmp(&s(&members[b]))
        })
        .unwrap_or(0);
    let m = &members[chosen];
    let uncertainty = match m.window_shift {
        Some(shift) => m.frequency_sigma.hypot(shift),
        // Not confirmed by the second window: a quarter bin, the engine's minimum
        // separation of two lines.
        None => m.frequency_sigma.hypot(0.25 * resolution_rad),
    };
    Some(FreeModeMeasurement {
        frequency_rad_per_year: m.frequency.abs(),
        uncertainty_rad_per_year: uncertainty,
        chosen,
        members,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use naff::series::Series;
    use naff::{Complex64, Naff};
    use std::f64::consts::TAU;

    /// Three terms of `series` with the window of order `p`.
    fn three_terms(series: &Series, n: usize, p: u32) -> Decomposition {
        Naff::builder()
            .max_terms(3)
            .window_order(p)
            .build(n)
            .unwrap()
            .decompose(series)
            .unwrap()
    }

    /// A free libration `a·e^{iνt} + b·e^{−iνt}` whose `+ν` member has a weak forced
    /// neighbour a fifth of a bin away, left unresolved (the decomposition stops at three
    /// terms, before reaching it, as the weak lines of ηq + iξq with TASS): the `+ν` member
    /// moves with the window order, the `−ν` member does not, and the measurement must
    /// take `−ν`.
    #[test]
    fn free_mode_is_measured_from_the_member_stable_under_a_change_of_window() {
        let n = 8192;
        let dt = 1.0;
        let span = n as f64 * dt;
        let resolution = TAU / span;
        let nu = 0.0205;
        let neighbour = nu + 0.2 * resolution;
        let forced = 0.0179; // a resolved forced line, as 2Φ6 in ηq + iξq
        let z: Vec<Complex64> = (0..n)
            .map(|k| {
                let t = k as f64 * dt;
                Complex64::from_polar(4.2e-4, nu * t + 0.3)
                    + Complex64::from_polar(2.9e-4, -nu * t - 0.4)
                    + Complex64::from_polar(0.6e-4, neighbour * t + 1.1)
                    + Complex64::from_polar(1.6e-4, forced * t + 2.0)
            })
            .collect();
        let series = Series::complex(z, dt, 0.0).unwrap();
        let decompose = |p| three_terms(&series, n, p);
        let primary = decompose(1);
        let alternate = decompose(ALTERNATE_WINDOW_ORDER);
        let m = measure_free_mode(&primary, &alternate, &[], nu, resolution).unwrap();
        assert_eq!(m.members.len(), 2, "{m:?}");
        let plus = m.members.iter().find(|x| x.frequency > 0.0).unwrap();
        let minus = m.members.iter().find(|x| x.frequency < 0.0).unwrap();
        // The blended member is off and moves with the window, the clean one is neither …
        let (plus_shift, minus_shift) = (plus.window_shift.unwrap(), minus.window_shift.unwrap());
        assert!(plus_shift > 50.0 * minus_shift, "{m:?}");
        assert!(
            (plus.frequency - nu).abs() > 100.0 * (minus.frequency + nu).abs(),
            "{m:?}"
        );
        // … and the clean one is chosen, although it is the weaker.
        assert!(plus.amplitude > minus.amplitude, "{m:?}");
        assert!(m.member().frequency < 0.0, "{m:?}");
        assert!(
            (m.frequency_rad_per_year - nu).abs() < 1e-4 * resolution,
            "{} vs {nu}",
            m.frequency_rad_per_year
        );
        assert!(m.uncertainty_rad_per_year >= minus_shift);
    }

    /// An isolated real line: one member, tiny shift, the frequency recovered.
    #[test]
    fn isolated_real_line_has_a_small_window_shift() {
        let n = 4096;
        let resolution = TAU / n as f64;
        let nu = 0.3;
        let x: Vec<f64> = (0..n)
            .map(|k| 1.0 + 0.5 * (nu * k as f64 + 0.2).cos() + 0.1 * (0.71 * k as f64).cos())
            .collect();
        let series = Series::real(x, 1.0, 0.0).unwrap();
        let d = |p| three_terms(&series, n, p);
        let m = measure_free_mode(&d(1), &d(2), &[], 0.29, resolution).unwrap();
        assert_eq!(m.members.len(), 1);
        assert!((m.frequency_rad_per_year - nu).abs() < 1e-9, "{m:?}");
        assert!(m.member().window_shift.unwrap() < 1e-9, "{m:?}");
    }
}
