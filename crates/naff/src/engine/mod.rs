//! The NAFF loop, planned once per length and run many times.

pub(crate) mod jet;
pub(crate) mod orthogonal;
pub(crate) mod polish;
pub(crate) mod refine;
pub(crate) mod search;
pub(crate) mod spectrum;
pub mod stability;
pub mod window;

use crate::engine::spectrum::SpectrumPlan;
use crate::engine::stability::Stability;
use crate::engine::window::HannWindow;
use crate::error::{Error, Result};
use crate::series::{Series, MIN_SAMPLES};
use crate::term::Decomposition;

/// The most terms a series of `len` samples supports with a window of order `p`: each term
/// needs its own main lobe, `2(p + 1)` resolution bins wide.
pub fn max_supported_terms(len: usize, window_order: u32) -> usize {
    (len / (2 * (window_order as usize + 1))).max(1)
}

/// The false-alarm probability of the default significance floor: the chance that white
/// noise alone puts one spurious term into a decomposition (see [`default_min_signal_to_noise`]).
pub const DEFAULT_FALSE_ALARM_PROBABILITY: f64 = 1e-3;

/// The default signal-to-noise floor for `len` samples: `√(2 ln(N / P_fa))` with
/// `P_fa` = [`DEFAULT_FALSE_ALARM_PROBABILITY`].
///
/// For white noise, `(A/σ_A)²/2` of the strongest of the `N` independent frequencies of a
/// periodogram is the maximum of `N` unit exponential variables, so the floor is crossed
/// by noise alone with probability `≈ N·exp(−snr²/2) = P_fa`. It is 5.3 at N = 1024, 5.9 at
/// 16384 and 6.4 at 2^20.
pub fn default_min_signal_to_noise(len: usize) -> f64 {
    (2.0 * (len.max(2) as f64 / DEFAULT_FALSE_ALARM_PROBABILITY).ln()).sqrt()
}

/// The default resolution rule of a window of order `p`: no two terms closer than the
/// main-lobe half-width of the Hann^p window, `(p + 1)` resolution bins `2π/T` (for
/// `p = 1`, the `2ν0` of Noyelles, Lemaître & Vienne 2008, Sect. 5).
pub fn default_min_separation_bins(window_order: u32) -> f64 {
    window_order as f64 + 1.0
}

/// When to apply the final least-squares polish (see [`NaffBuilder::polish`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Polish {
    /// Never.
    Off,
    /// Only when the residual is indistinguishable from white noise above round-off.
    Auto,
    /// Always.
    On,
}

/// Options of the engine, validated by [`NaffBuilder::build`].
#[derive(Debug, Clone, PartialEq)]
pub struct NaffOptions {
    pub(crate) window_order: u32,
    pub(crate) max_terms: usize,
    /// Whether `max_terms` was set explicitly (then exceeding the data is an error;
    /// the default is clamped to what the data support).
    pub(crate) max_terms_explicit: bool,
    pub(crate) min_relative_amplitude: f64,
    pub(crate) duplicate_tolerance: f64,
    pub(crate) max_refinement_iterations: usize,
    pub(crate) refinement_tolerance: f64,
    pub(crate) phase_origin: Option<f64>,
    pub(crate) padding: usize,
    pub(crate) polish: Polish,
    /// `None`: [`default_min_signal_to_noise`].
    pub(crate) min_signal_to_noise: Option<f64>,
    /// `None`: [`default_min_separation_bins`].
    pub(crate) min_separation_bins: Option<f64>,
    pub(crate) stability: Stability,
}

impl NaffOptions {
    /// The significance floor in force for `len` samples (0: off).
    pub fn min_signal_to_noise_for(&self, len: usize) -> f64 {
        self.min_signal_to_noise
            .unwrap_or_else(|| default_min_signal_to_noise(len))
    }
    /// The resolution rule in force, in resolution bins `2π/T`.
    pub fn min_separation_in_bins(&self) -> f64 {
        self.min_separation_bins
            .unwrap_or_else(|| default_min_separation_bins(self.window_order))
    }
    /// The Hann order of the window.
    pub fn window_order(&self) -> u32 {
        self.window_order
    }
    /// The stability test.
    pub fn stability(&self) -> Stability {
        self.stability
    }
}

impl Default for NaffOptions {
    fn default() -> Self {
        Self {
            window_order: 1,
            max_terms: 20,
            max_terms_explicit: false,
            min_relative_amplitude: 1e-10,
            duplicate_tolerance: 0.1,
            max_refinement_iterations: 20,
            refinement_tolerance: 1e-11,
            phase_origin: None,
            padding: 2,
            polish: Polish::Auto,
            min_signal_to_noise: None,
            min_separation_bins: None,
            stability: Stability::Off,
        }
    }
}

/// Builds a [`Naff`] plan. Every setter documents its default; [`build`](Self::build)
/// validates all of them at once.
#[derive(Debug, Clone, Default)]
pub struct NaffBuilder {
    options: NaffOptions,
}

impl NaffBuilder {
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

    /// Validates the options and returns them.
    pub fn options(self) -> Result<NaffOptions> {
        let o = self.options;
        let invalid = |name, value: String, reason| Error::InvalidOption {
            name,
            value,
            reason,
        };
        if o.window_order > 16 {
            return Err(invalid(
                "window_order",
                o.window_order.to_string(),
                "must be at most 16",
            ));
        }
        if o.max_terms == 0 {
            return Err(invalid("max_terms", "0".into(), "must be at least 1"));
        }
        if !(0.0..1.0).contains(&o.min_relative_amplitude) {
            return Err(invalid(
                "min_relative_amplitude",
                o.min_relative_amplitude.to_string(),
                "must be in [0, 1)",
            ));
        }
        if !(o.duplicate_tolerance > 0.0 && o.duplicate_tolerance <= 1.0) {
            return Err(invalid(
                "duplicate_tolerance",
                o.duplicate_tolerance.to_string(),
                "must be in (0, 1]",
            ));
        }
        if !(o.refinement_tolerance > 0.0 && o.refinement_tolerance.is_finite()) {
            return Err(invalid(
                "refinement_tolerance",
                o.refinement_tolerance.to_string(),
                "must be finite and > 0",
            ));
        }
        if !(1..=16).contains(&o.padding) {
            return Err(invalid(
                "padding",
                o.padding.to_string(),
                "must be in 1..=16",
            ));
        }
        if let Some(t) = o.phase_origin {
            if !t.is_finite() {
                return Err(Error::NonFiniteParameter {
                    name: "phase_origin",
                    value: t,
                });
            }
        }
        if let Some(snr) = o.min_signal_to_noise {
            if !(snr >= 0.0 && snr.is_finite()) {
                return Err(invalid(
                    "min_signal_to_noise",
                    snr.to_string(),
                    "must be finite and ≥ 0",
                ));
            }
        }
        if let Some(bins) = o.min_separation_bins {
            if !(0.05..=16.0).contains(&bins) {
                return Err(invalid(
                    "min_separation",
                    bins.to_string(),
                    "must be in [0.05, 16] resolution bins",
                ));
            }
        }
        Ok(o)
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
    options: NaffOptions,
    n_samples: usize,
    window: HannWindow,
    spectrum: SpectrumPlan,
    /// `Σ w_n² n_c² / (Σ w_n n_c²)²` and `Σ w_n² / N²`: the window's noise gains.
    frequency_noise_gain: f64,
    amplitude_noise_gain: f64,
    /// The plan of the stability test: window order `p + 1` on `N` samples, or order `p`
    /// on `⌊N/2⌋` samples.
    stability_plan: Option<Box<Naff>>,
    /// The polish's rectangular window, made on first use.
    polish_plan: std::sync::OnceLock<crate::engine::polish::PolishPlan>,
}

impl Naff {
    /// A builder with every option at its default.
    pub fn builder() -> NaffBuilder {
        NaffBuilder::default()
    }

    fn plan(mut options: NaffOptions, n_samples: usize) -> Result<Naff> {
        if n_samples < MIN_SAMPLES {
            return Err(Error::SeriesTooShort {
                len: n_samples,
                min: MIN_SAMPLES,
            });
        }
        let window_min = 2 * options.window_order as usize + 2;
        if n_samples < window_min {
            return Err(Error::WindowTooLong {
                order: options.window_order,
                len: n_samples,
                min: window_min,
            });
        }
        let max = max_supported_terms(n_samples, options.window_order);
        if !options.max_terms_explicit {
            options.max_terms = options.max_terms.min(max);
        }
        if options.max_terms > max {
            return Err(Error::TooManyTerms {
                requested: options.max_terms,
                len: n_samples,
                max,
            });
        }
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
                o.min_separation_bins = options.min_separation_bins;
                o.max_terms = o
                    .max_terms
                    .min(max_supported_terms(n_samples, o.window_order));
                o.max_terms_explicit = false;
                Some(Box::new(Naff::plan(o, n_samples)?))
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
                Some(Box::new(Naff::plan(o, half)?))
            }
        };
        let window = HannWindow::new(options.window_order, n_samples);
        let spectrum = SpectrumPlan::new(n_samples, options.padding);
        let half = 0.5 * (n_samples as f64 - 1.0);
        let (mut s_w2n2, mut s_wn2, mut s_w2) = (0.0, 0.0, 0.0);
        for (n, w) in window.weights().iter().enumerate() {
            let x2 = (n as f64 - half).powi(2);
            s_w2n2 += w * w * x2;
            s_wn2 += w * x2;
            s_w2 += w * w;
        }
        let len = n_samples as f64;
        Ok(Naff {
            options,
            n_samples,
            window,
            spectrum,
            frequency_noise_gain: s_w2n2 / (s_wn2 * s_wn2),
            amplitude_noise_gain: s_w2 / (len * len),
            stability_plan,
            polish_plan: std::sync::OnceLock::new(),
        })
    }

    /// The length this plan was made for.
    pub fn n_samples(&self) -> usize {
        self.n_samples
    }

    /// The validated options.
    pub fn options(&self) -> &NaffOptions {
        &self.options
    }

    /// Decomposes one series of the planned length.
    pub fn decompose(&self, series: &Series) -> Result<Decomposition> {
        if series.len() != self.n_samples {
            return Err(Error::LengthMismatch {
                planned: self.n_samples,
                len: series.len(),
            });
        }
        let origin = self.options.phase_origin.unwrap_or(0.0);
        if !((origin - series.t0()) / series.dt()).is_finite() {
            return Err(Error::PhaseOriginTooFar {
                origin,
                t0: series.t0(),
                dt: series.dt(),
            });
        }
        let mut d = crate::engine::search::run(self, series, self.options.max_terms)?;
        if let Some(plan) = &self.stability_plan {
            // The comparison analysis looks for a few more terms than were found, so that
            // a line found in a different order is still matched.
            let budget = (d.terms.len() + 2).min(plan.options.max_terms).max(1);
            match self.options.stability {
                Stability::Window => {
                    let alternate = crate::engine::search::run(plan, series, budget)?;
                    crate::engine::stability::apply_window(&mut d, &alternate);
                }
                Stability::Halves => {
                    let (first, second) = series.halves(plan.n_samples);
                    let first = crate::engine::search::run(plan, &first, budget)?;
                    let second = crate::engine::search::run(plan, &second, budget)?;
                    crate::engine::stability::apply_halves(&mut d, &first, &second);
                }
                Stability::Off => {}
            }
        }
        Ok(d)
    }

    pub(crate) fn polish_plan(&self) -> &crate::engine::polish::PolishPlan {
        self.polish_plan
            .get_or_init(|| crate::engine::polish::PolishPlan::new(self.n_samples))
    }
    pub(crate) fn window(&self) -> &HannWindow {
        &self.window
    }
    pub(crate) fn spectrum_plan(&self) -> &SpectrumPlan {
        &self.spectrum
    }
    pub(crate) fn noise_gains(&self) -> (f64, f64) {
        (self.frequency_noise_gain, self.amplitude_noise_gain)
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
