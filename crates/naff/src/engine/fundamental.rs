//! The strongest line alone: Laskar's fundamental frequency, the maximum of the windowed
//! energy `E(ν)` of the data (Laskar 1993; Noyelles, Lemaître & Vienne 2008, Sect. 4.2,
//! the first step of NAFF), with no other term fitted.
//!
//! The coarse peak of the windowed, zero-padded FFT is refined to machine precision by the
//! safeguarded Newton of the engine's refinement (`engine/refine.rs`) on `dE/dν`, and the
//! amplitude is the windowed projection at the refined frequency: for complex input
//! `a = ψ(ν)`, for real input the cosine and sine coefficients `c/C`, `s/S` of the
//! projection on `{cos νt, sin νt}` (so the line's own mirror image at `−ν` is accounted
//! for).
//!
//! This is what nafflib, PyNAFF and SUSSIX compute for a tune; it costs one FFT and a few
//! O(N) sums, several times less than a [`Naff`](crate::Naff) decomposition of one term,
//! which also measures the noise, gives standard errors and may polish the fit by least
//! squares. The two agree on the frequency of an isolated line to round-off; when other
//! lines leak into the main one through the window, only the decomposition, which fits
//! them, removes that bias.

use crate::engine::model::Component;
use crate::engine::plan::Plan;
use crate::engine::refine::{maximize, Bracket, Projector};
use crate::engine::NaffBuilder;
use crate::error::{Error, Result};
use crate::series::{binary_exponent, ldexp, SeriesRef};
use crate::term::{phase_advance, wrap_phase};
use num_complex::Complex64;
use std::f64::consts::{PI, TAU};

/// Newton stops when its step is below this many resolution bins. It converges
/// quadratically, and the error left after a step of `s` bins is of order `s²` bins: here
/// 1e-16 bins, below the round-off of the frequency, one iteration sooner than the
/// decomposition's 1e-10 (whose first pass is re-refined later anyway).
const ACCEPT_BINS: f64 = 1e-8;

/// Samples whose largest part lies within `2^±SCALE_FREE_EXPONENT` are analysed as they
/// are, without the copy of a scaled series: the energy is of order the square of the
/// samples (times `N²` in its second derivative), far from overflow there.
const SCALE_FREE_EXPONENT: i32 = 400;

/// The strongest line of a series, in the units of the input.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Line {
    /// Angular frequency ν, rad per time unit (signed for complex input, ≥ 0 for real).
    pub frequency: f64,
    /// Amplitude `A ≥ 0` of the exponential (complex input) or of the cosine (real input).
    pub amplitude: f64,
    /// Phase φ in rad, in (−π, π], at t = 0: the line is `A·exp(i(νt + φ))` or
    /// `A·cos(νt + φ)`.
    pub phase: f64,
}

impl Line {
    /// Frequency in cycles per time unit, `ν/2π` (a tune, for turn data with dt = 1).
    pub fn frequency_cycles(&self) -> f64 {
        self.frequency / TAU
    }
    /// `A·exp(iφ)`.
    pub fn complex_amplitude(&self) -> Complex64 {
        Complex64::from_polar(self.amplitude, self.phase)
    }
}

/// A plan for the strongest line of series of one length: the window and the FFT are made
/// once, then [`real`](Self::real) and [`complex`](Self::complex) run on any number of
/// series (from any number of threads).
pub struct FundamentalPlan {
    /// The decomposition's plan for the same length, window and padding: its validation,
    /// window and FFT plans (the term search's other parts are not used).
    plan: Plan,
}

impl FundamentalPlan {
    /// The plan for series of `n_samples` samples, a Hann window of order `window_order`
    /// (0 is rectangular; at most 16) and a coarse FFT zero-padded by `padding` (1..=16),
    /// validated as [`NaffBuilder::build`] validates them.
    pub fn new(n_samples: usize, window_order: u32, padding: usize) -> Result<Self> {
        let options = NaffBuilder::default()
            .window_order(window_order)
            .padding(padding)
            .options()?;
        Ok(Self {
            plan: Plan::new(options, n_samples)?,
        })
    }

    /// The number of samples planned for.
    pub fn n_samples(&self) -> usize {
        self.plan.n_samples()
    }

    /// The strongest cosine `A·cos(νt + φ)`, ν in [0, π/dt], of the real samples
    /// `x_n = x(t0 + n·dt)`; `None` when every sample is zero.
    pub fn real(&self, x: &[f64], dt: f64, t0: f64) -> Result<Option<Line>> {
        self.run(SeriesRef::real(x, dt, t0)?)
    }

    /// The strongest exponential `A·exp(i(νt + φ))`, ν in (−π/dt, π/dt], of the complex
    /// samples `z_n = z(t0 + n·dt)`; `None` when every sample is zero.
    pub fn complex(&self, z: &[Complex64], dt: f64, t0: f64) -> Result<Option<Line>> {
        self.run(SeriesRef::complex(z, dt, t0)?)
    }

    fn run(&self, series: SeriesRef<'_>) -> Result<Option<Line>> {
        let len = self.plan.n_samples();
        let window = self.plan.window();
        if series.len() != len {
            return Err(Error::LengthMismatch {
                planned: len,
                len: series.len(),
            });
        }
        let real = series.is_real();
        // Powers and their derivatives overflow (or underflow) for samples far from 1: such
        // data are scaled by a power of two, exactly, as the decomposition scales them
        // (`engine/search.rs`), and the amplitude back.
        let largest = series.max_abs();
        if largest == 0.0 {
            return Ok(None);
        }
        let exponent = binary_exponent(largest);
        let normalised;
        let samples = if exponent.abs() <= SCALE_FREE_EXPONENT {
            series.samples()
        } else {
            normalised = series.scaled_by_power_of_two(-exponent);
            normalised.samples().view()
        };
        let rescale = |a: f64| {
            if exponent.abs() <= SCALE_FREE_EXPONENT {
                a
            } else {
                ldexp(a, exponent)
            }
        };
        let Some((start, padded)) = self.plan.spectrum_plan().strongest(window, samples) else {
            return Ok(None);
        };
        let (lowest, highest) = if real { (0.0, PI) } else { (-PI, PI) };
        let projector = Projector::new(window.weights(), samples);
        let refined = maximize(
            &projector,
            window,
            &[],
            real,
            Bracket {
                start: start.clamp(lowest, highest),
                lower: (start - 1.5 * padded).max(lowest),
                upper: (start + 1.5 * padded).min(highest),
                accept_bins: ACCEPT_BINS,
            },
        );
        let omega = refined.omega;
        let psi = refined.data_projection;
        let component = if real {
            let g2 = window.overlap(2.0 * omega);
            let (cos_norm, sin_norm) = (0.5 * (1.0 + g2), 0.5 * (1.0 - g2));
            // At ν = 0 (or π) one of the two functions vanishes on the samples.
            let part = |value: f64, norm: f64| if norm > 1e-13 { value / norm } else { 0.0 };
            Component::Sinusoid {
                omega,
                alpha: part(psi.re, cos_norm),
                beta: part(-psi.im, sin_norm),
            }
        } else {
            Component::Exponential { omega, a: psi }
        };
        let (amplitude, centre_phase) = match component {
            Component::Exponential { a, .. } => (rescale(a.norm()), a.arg()),
            Component::Sinusoid { alpha, beta, .. } => {
                (rescale(alpha.hypot(beta)), (-beta).atan2(alpha))
            }
        };
        // The projections are in centred time n_c = n − (N − 1)/2: carry the phase to t = 0.
        let dt = series.dt();
        let to_origin = -series.t0() / dt - 0.5 * (len as f64 - 1.0);
        if !to_origin.is_finite() {
            return Err(Error::PhaseOriginTooFar {
                origin: 0.0,
                t0: series.t0(),
                dt,
            });
        }
        Ok(Some(Line {
            frequency: omega / dt,
            amplitude,
            phase: wrap_phase(centre_phase + phase_advance(omega, to_origin)),
        }))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Naff;

    fn tones(len: usize, lines: &[(f64, f64, f64)]) -> Vec<Complex64> {
        (0..len)
            .map(|n| {
                lines
                    .iter()
                    .map(|&(nu, a, phi)| Complex64::from_polar(a, nu * n as f64 + phi))
                    .sum()
            })
            .collect()
    }

    #[test]
    fn an_exact_exponential_is_recovered_to_round_off() {
        let z = tones(1000, &[(-1.234_567, 0.8, 2.5)]);
        for p in [0, 1, 2, 3] {
            let plan = FundamentalPlan::new(z.len(), p, 2).unwrap();
            let l = plan.complex(&z, 1.0, 0.0).unwrap().unwrap();
            assert!((l.frequency + 1.234_567).abs() < 1e-13, "p = {p}: {l:?}");
            assert!((l.amplitude - 0.8).abs() < 1e-12, "p = {p}: {l:?}");
            assert!((l.phase - 2.5).abs() < 1e-10, "p = {p}: {l:?}");
        }
    }

    #[test]
    fn a_real_cosine_with_time_units_and_an_offset_start() {
        // x(t) = 1.5 cos(0.7 t + 0.3) at t = 10 + 0.1 n: ν in rad per time unit, φ at t = 0.
        let (dt, t0) = (0.1, 10.0);
        let x: Vec<f64> = (0..4096)
            .map(|n| 1.5 * (0.7 * (t0 + n as f64 * dt) + 0.3).cos())
            .collect();
        let plan = FundamentalPlan::new(x.len(), 1, 2).unwrap();
        let l = plan.real(&x, dt, t0).unwrap().unwrap();
        assert!((l.frequency - 0.7).abs() < 1e-12, "{l:?}");
        assert!((l.amplitude - 1.5).abs() < 1e-10, "{l:?}");
        assert!((l.phase - 0.3).abs() < 1e-8, "{l:?}");
    }

    #[test]
    fn agrees_with_a_one_term_decomposition_of_an_isolated_line() {
        // A main line and two weak ones far from it (hundreds of bins): the leakage through
        // the Hann² window is far below round-off, so both methods give the same line.
        let len = 2048;
        let z = tones(
            len,
            &[(1.9, 1.0, 0.4), (0.6, 0.05, -1.0), (-2.3, 0.02, 2.0)],
        );
        let plan = FundamentalPlan::new(len, 2, 2).unwrap();
        let l = plan.complex(&z, 1.0, 0.0).unwrap().unwrap();
        let d = Naff::builder()
            .max_terms(1)
            .window_order(2)
            .build(len)
            .unwrap()
            .decompose_complex(&z, 1.0, 0.0)
            .unwrap();
        assert!((l.frequency - d.terms[0].frequency).abs() < 1e-13);
        assert!((l.amplitude - d.terms[0].amplitude).abs() < 1e-9);
        assert!((l.frequency - 1.9).abs() < 1e-12);
    }

    #[test]
    fn the_scale_of_the_data_does_not_matter() {
        let z = tones(512, &[(0.9, 1.0, 0.3), (-2.0, 0.1, 1.0)]);
        let plan = FundamentalPlan::new(z.len(), 2, 2).unwrap();
        let unit = plan.complex(&z, 1.0, 0.0).unwrap().unwrap();
        for scale in [1e-300, 1e-200, 1e200, 1e300] {
            let scaled: Vec<Complex64> = z.iter().map(|v| v * scale).collect();
            let l = plan.complex(&scaled, 1.0, 0.0).unwrap().unwrap();
            assert!(
                (l.frequency - unit.frequency).abs() < 1e-15,
                "scale {scale:e}"
            );
            assert!(
                (l.amplitude / scale - unit.amplitude).abs() < 1e-12,
                "scale {scale:e}"
            );
            assert!((l.phase - unit.phase).abs() < 1e-12, "scale {scale:e}");
        }
    }

    #[test]
    fn a_zero_series_has_no_line_and_bad_input_is_an_error() {
        let plan = FundamentalPlan::new(64, 1, 2).unwrap();
        assert_eq!(plan.real(&[0.0; 64], 1.0, 0.0).unwrap(), None);
        let mut x = vec![1.0; 64];
        x[5] = f64::NAN;
        assert!(matches!(
            plan.real(&x, 1.0, 0.0),
            Err(Error::NonFinite { index: 5, .. })
        ));
        assert!(matches!(
            plan.real(&[1.0; 63], 1.0, 0.0),
            Err(Error::LengthMismatch { .. })
        ));
        assert!(FundamentalPlan::new(64, 17, 2).is_err());
        assert!(FundamentalPlan::new(64, 1, 0).is_err());
        assert!(FundamentalPlan::new(3, 1, 2).is_err());
        // t = 0, where phases refer, is more steps from t0 than f64 counts.
        assert!(matches!(
            plan.real(&[1.0; 64], 1e-308, -1e5),
            Err(Error::PhaseOriginTooFar { .. })
        ));
    }
}
