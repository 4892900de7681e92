//! The NAFF engine, planned once per length and run many times.
//!
//! Its files, in dependency order (each uses only files above it):
//!
//! - `jet`: second-order forward-mode numbers `(f, f', f'')`;
//! - `simd`: the `NAFF_FORCE_PORTABLE` switch of the SIMD kernels;
//! - `window`: the Hann^p window and the closed-form overlap `G(Δ)` of two windowed
//!   exponentials (jet);
//! - `orthogonal`: Gram–Schmidt as a Cholesky factor of the Gram matrix;
//! - `model`: the terms of the model (`Component`), their closed-form projections and
//!   their synthesis on the samples (jet, window);
//! - `refine`: the data projection `φ(ω)` and its SIMD kernel, the energy `E(ν)` and its
//!   Newton maximisation (jet, simd, window, model);
//! - `spectrum`: the windowed, zero-padded FFT, the residual spectrum of the term search
//!   and the whiteness test (window, model);
//! - `polish`: the joint least-squares fit (jet, window, model, refine);
//! - `stability`: the model-error estimate from a second analysis;
//! - `options`: the options, their defaults and their validation (stability);
//! - `plan`: what one decomposition reads from a plan (options, window, spectrum, polish);
//! - `search`: the term loop (all of the above);
//! - this file: [`Naff`] and [`NaffBuilder`] (options, plan, search, stability).

pub mod fundamental;
pub(crate) mod jet;
pub(crate) mod model;
pub mod options;
pub(crate) mod orthogonal;
pub(crate) mod plan;
pub(crate) mod polish;
pub(crate) mod refine;
pub(crate) mod search;
pub mod simd;
pub mod spectrum;
pub mod stability;
#[cfg(test)]
mod test_rng;
pub mod window;

pub use crate::engine::options::{
    default_min_separation_bins, default_min_signal_to_noise, max_supported_terms, NaffOptions,
    Polish, DEFAULT_FALSE_ALARM_PROBABILITY,
};

use crate::engine::plan::Plan;
use crate::engine::stability::Stability;
use crate::error::{Error, Result};
use crate::series::{Series, SeriesRef, MIN_SAMPLES};
use crate::term::Decomposition;
use num_complex::Complex64;

/// Builds a [`Naff`] plan. Every setter documents its default; [`build`](Self::build)
/// validates all of them at once.
#[derive(Debug, Clone, Default)]
pub struct NaffBuilder {
    options: NaffOptions,
}

impl NaffBuilder {
    /// A builder that starts from `options` (e.g. those of another plan,
    /// [`Naff::options`]); they are validated again by [`build`](Self::build).
    pub fn from_options(options: NaffOptions) -> Self {
        Self { options }
    }
    /// Hann order `p` of the window `χ_p(τ) ∝ (1 + cos πτ)^p`; `p = 0` is rectangular.
    /// By default, 1. At most 16.
    pub fn window_order(mut self, p: u32) -> Self {
        self.options.window_order = p;
        self
    }
    /// Maximum number of terms to extract. By default, 20 (or fewer if the series cannot
    /// support 20, see [`max_supported_terms`]). Must be ≥ 1; a larger value than the
    /// series supports is an error.
    pub fn max_terms(mut self, k: usize) -> Self {
        self.options.max_terms = k;
        self.options.max_terms_explicit = true;
        self
    }
    /// Stop when the next amplitude is below this fraction of the strongest one.
    /// By default, 1e-10. Must be in [0, 1).
    pub fn min_relative_amplitude(mut self, r: f64) -> Self {
        self.options.min_relative_amplitude = r;
        self
    }
    /// Stop when the next frequency is within this fraction of `2π/T` of a term already
    /// found. By default, 0.1. Must be in (0, 1].
    pub fn duplicate_tolerance(mut self, fraction_of_resolution: f64) -> Self {
        self.options.duplicate_tolerance = fraction_of_resolution;
        self
    }
    /// Cap on the passes of iterative re-refinement of every term (Champenois 1998);
    /// 0 switches it off. By default, 20.
    pub fn max_refinement_iterations(mut self, n: usize) -> Self {
        self.options.max_refinement_iterations = n;
        self
    }
    /// Re-refinement has converged when no frequency moves by more than this many
    /// resolution units `2π/T`. By default, 1e-11. Must be > 0.
    pub fn refinement_tolerance(mut self, fraction_of_resolution: f64) -> Self {
        self.options.refinement_tolerance = fraction_of_resolution;
        self
    }
    /// Refer phases to time `t_origin` (same unit as `t0`). By default, t = 0.
    pub fn phase_origin(mut self, t_origin: f64) -> Self {
        self.options.phase_origin = Some(t_origin);
        self
    }
    /// Zero-padding factor of the coarse FFT (FFT length ≥ padding·N). By default, 2.
    /// Must be in 1..=16.
    pub fn padding(mut self, factor: usize) -> Self {
        self.options.padding = factor;
        self
    }
    /// Final least-squares polish. By default, [`Polish::Auto`].
    pub fn polish(mut self, polish: Polish) -> Self {
        self.options.polish = polish;
        self
    }
    /// Stop when the next term's amplitude is below this multiple of its own standard
    /// error, the noise being measured on the residual's spectrum (its median power).
    /// By default [`default_min_signal_to_noise`] (false-alarm probability 1e-3 for white
    /// noise: 5.3 at N = 1024, 6.4 at 2^20). 0 switches the floor off. Must be ≥ 0.
    pub fn min_signal_to_noise(mut self, snr: f64) -> Self {
        self.options.min_signal_to_noise = Some(snr);
        self
    }
    /// The resolution rule: no two terms closer than this many resolution bins `2π/T`.
    /// A peak closer than that to a term already found is not a new term; the term is
    /// re-refined and its [`Term::unresolved_neighbours`](crate::Term::unresolved_neighbours)
    /// counts the event. By default the window's main-lobe half-width, `p + 1` bins
    /// ([`default_min_separation_bins`]).
    ///
    /// Below that is **super-resolution**: it can separate close lines of exact synthetic
    /// data, but on real records (noise, drift, modulation) it fits one broad line by
    /// several close terms whose amplitudes and frequencies mean nothing. Must be in
    /// [0.05, 16].
    pub fn min_separation(mut self, bins: f64) -> Self {
        self.options.min_separation_bins = Some(bins);
        self
    }
    /// The model-error estimate given to every term ([`Stability`]). By default
    /// [`Stability::Off`]; `Window` and `Halves` each cost about one more decomposition.
    pub fn stability(mut self, test: Stability) -> Self {
        self.options.stability = test;
        self
    }

    /// Report only the terms whose frequency ν, in rad per time unit, lies in
    /// `[min, max]` (ends included), as the `minfreq`/`maxfreq` of FMFT
    /// (Šidlichovský & Nesvorný 1996). A real series has ν ≥ 0, so there the band applies
    /// to ν ≥ 0 (a negative `min` is 0); a complex series has signed ν in (−π/dt, π/dt].
    ///
    /// The lines outside the band are still found, in the usual order of the search, and
    /// subtracted while it goes on, so that their leakage through the window does not
    /// bias the lines inside; but they are not terms of the result and do not count towards
    /// [`max_terms`](Self::max_terms). A line refined to a frequency outside the band is
    /// not reported, wherever its coarse peak was. The residual and the noise level are
    /// those of the whole model. With nothing significant inside the band, the
    /// decomposition has no term and stops with [`StopReason::NothingInBand`].
    ///
    /// By default there is no band. Both ends must be finite, with `min < max`.
    ///
    /// [`StopReason::NothingInBand`]: crate::StopReason::NothingInBand
    pub fn frequency_band(mut self, min: f64, max: f64) -> Self {
        self.options.frequency_band = Some((min, max));
        self
    }

    /// Validates the options and returns them.
    pub fn options(self) -> Result<NaffOptions> {
        self.options.validate()
    }

    /// Validates the options and plans the engine for series of `n_samples` samples.
    pub fn build(self, n_samples: usize) -> Result<Naff> {
        let options = self.options()?;
        Naff::plan(options, n_samples)
    }
}

/// A NAFF plan for one series length: FFT plans, window weights and kernel coefficients
/// are made once, then [`decompose`](Naff::decompose) runs on any number of series.
/// `Naff` is `Send + Sync`.
pub struct Naff {
    plan: Plan,
    /// The plan of the stability test: window order `p + 1` on `N` samples, or order `p`
    /// on `⌊N/2⌋` samples.
    stability_plan: Option<Plan>,
}

impl Naff {
    /// A builder with every option at its default.
    pub fn builder() -> NaffBuilder {
        NaffBuilder::default()
    }

    fn plan(options: NaffOptions, n_samples: usize) -> Result<Naff> {
        let plan = Plan::new(options, n_samples)?;
        let options = plan.options();
        let stability_plan = match options.stability {
            Stability::Off => None,
            Stability::Window => {
                let mut o = options.clone();
                o.stability = Stability::Off;
                // The next order, or the previous one at the top of the range or when the
                // next one would not fit in the series.
                let next = o.window_order + 1;
                o.window_order = if next <= 16 && n_samples >= 2 * next as usize + 2 {
                    next
                } else {
                    o.window_order.saturating_sub(1)
                };
                o.max_terms = o
                    .max_terms
                    .min(max_supported_terms(n_samples, o.window_order));
                o.max_terms_explicit = false;
                Some(Plan::new(o, n_samples)?)
            }
            Stability::Halves => {
                let half = n_samples / 2;
                if half < MIN_SAMPLES {
                    return Err(Error::InvalidOption {
                        name: "stability",
                        value: "halves".into(),
                        reason: "needs at least 32 samples (two halves of 16)",
                    });
                }
                let mut o = options.clone();
                o.stability = Stability::Off;
                o.max_terms = o.max_terms.min(max_supported_terms(half, o.window_order));
                o.max_terms_explicit = false;
                Some(Plan::new(o, half)?)
            }
        };
        Ok(Naff {
            plan,
            stability_plan,
        })
    }

    /// The length this plan was made for.
    pub fn n_samples(&self) -> usize {
        self.plan.n_samples()
    }

    /// The validated options (a default `max_terms` clamped to what the planned length
    /// supports). [`NaffBuilder::from_options`] makes a builder of them again.
    pub fn options(&self) -> &NaffOptions {
        self.plan.options()
    }

    /// Decomposes one series of the planned length.
    pub fn decompose(&self, series: &Series) -> Result<Decomposition> {
        self.decompose_ref(series.view())
    }

    /// Decomposes one borrowed series of the planned length; the same result as
    /// [`decompose`](Self::decompose) of a [`Series`] with the same samples, bit for bit.
    pub fn decompose_ref(&self, series: SeriesRef<'_>) -> Result<Decomposition> {
        if series.len() != self.n_samples() {
            return Err(Error::LengthMismatch {
                planned: self.n_samples(),
                len: series.len(),
            });
        }
        let options = self.options();
        let origin = options.phase_origin.unwrap_or(0.0);
        if !((origin - series.t0()) / series.dt()).is_finite() {
            return Err(Error::PhaseOriginTooFar {
                origin,
                t0: series.t0(),
                dt: series.dt(),
            });
        }
        let mut d = search::run(&self.plan, series, options.max_terms)?;
        if let Some(plan) = &self.stability_plan {
            // The comparison analysis looks for a few more terms than were found, so that
            // a line found in a different order is still matched.
            let budget = (d.terms.len() + 2).min(plan.options().max_terms).max(1);
            match options.stability {
                Stability::Window => {
                    let alternate = search::run(plan, series, budget)?;
                    stability::apply_window(&mut d, &alternate);
                }
                Stability::Halves => {
                    let (first, second) = series.halves(plan.n_samples());
                    let first = search::run(plan, first, budget)?;
                    let second = search::run(plan, second, budget)?;
                    stability::apply_halves(&mut d, &first, &second);
                }
                Stability::Off => {}
            }
        }
        Ok(d)
    }

    /// Decomposes the real samples `x_n = x(t0 + n·dt)` without copying them: validated
    /// as [`Series::real`] validates them, then as [`decompose`](Self::decompose).
    ///
    /// ```
    /// use naff::Naff;
    /// let x: Vec<f64> = (0..256).map(|n| 0.5 * (0.3 * n as f64).cos()).collect();
    /// let naff = Naff::builder().max_terms(1).build(x.len())?;
    /// let d = naff.decompose_real(&x, 1.0, 0.0)?;
    /// assert!((d.terms[0].frequency - 0.3).abs() < 1e-12);
    /// assert!((d.terms[0].amplitude - 0.5).abs() < 1e-12);
    /// # Ok::<(), naff::Error>(())
    /// ```
    pub fn decompose_real(&self, x: &[f64], dt: f64, t0: f64) -> Result<Decomposition> {
        self.decompose_ref(SeriesRef::real(x, dt, t0)?)
    }

    /// Decomposes the complex samples `z_n = z(t0 + n·dt)` without copying them:
    /// validated as [`Series::complex`] validates them, then as
    /// [`decompose`](Self::decompose).
    pub fn decompose_complex(&self, z: &[Complex64], dt: f64, t0: f64) -> Result<Decomposition> {
        self.decompose_ref(SeriesRef::complex(z, dt, t0)?)
    }

    /// Decomposes many series of the planned length, in parallel with rayon when the
    /// `parallel` feature is on. Results are in input order.
    pub fn decompose_batch(&self, series: &[Series]) -> Vec<Result<Decomposition>> {
        #[cfg(feature = "parallel")]
        {
            use rayon::prelude::*;
            series.par_iter().map(|s| self.decompose(s)).collect()
        }
        #[cfg(not(feature = "parallel"))]
        {
            series.iter().map(|s| self.decompose(s)).collect()
        }
    }
}

/// Decomposes one series with the given options (plans, then runs once).
pub fn decompose(series: &Series, builder: NaffBuilder) -> Result<Decomposition> {
    builder.build(series.len())?.decompose(series)
}

/// Decomposes the real samples `x_n = x(t0 + n·dt)` with the given options, without
/// copying them (plans, then runs once; see [`Naff::decompose_real`]).
///
/// ```
/// let x: Vec<f64> = (0..512).map(|n| 2.0 * (0.7 * n as f64 + 0.25).cos()).collect();
/// let d = naff::decompose_real(&x, 0.5, 0.0, naff::Naff::builder().max_terms(1))?;
/// // 0.7 rad per sample at dt = 0.5: 1.4 rad per time unit.
/// assert!((d.terms[0].frequency - 1.4).abs() < 1e-12);
/// # Ok::<(), naff::Error>(())
/// ```
pub fn decompose_real(x: &[f64], dt: f64, t0: f64, builder: NaffBuilder) -> Result<Decomposition> {
    let series = SeriesRef::real(x, dt, t0)?;
    builder.build(series.len())?.decompose_ref(series)
}

/// Decomposes the complex samples `z_n = z(t0 + n·dt)` with the given options, without
/// copying them (plans, then runs once; see [`Naff::decompose_complex`]).
pub fn decompose_complex(
    z: &[Complex64],
    dt: f64,
    t0: f64,
    builder: NaffBuilder,
) -> Result<Decomposition> {
    let series = SeriesRef::complex(z, dt, t0)?;
    builder.build(series.len())?.decompose_ref(series)
}
