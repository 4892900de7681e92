//! The NAFF loop, planned once per length and run many times.

use crate::error::{Error, Result};
use crate::series::{Series, MIN_SAMPLES};
use crate::spectrum::SpectrumPlan;
use crate::term::Decomposition;
use crate::window::HannWindow;

/// The most terms a series of `len` samples supports with a window of order `p`: each term
/// needs its own main lobe, `2(p + 1)` resolution bins wide.
pub fn max_supported_terms(len: usize, window_order: u32) -> usize {
    (len / (2 * (window_order as usize + 1))).max(1)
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
    pub(crate) min_signal_to_noise: f64,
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
            min_signal_to_noise: 0.0,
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
    /// error. By default, 0 (off). Must be ≥ 0.
    pub fn min_signal_to_noise(mut self, snr: f64) -> Self {
        self.options.min_signal_to_noise = snr;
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
        if !(o.min_signal_to_noise >= 0.0 && o.min_signal_to_noise.is_finite()) {
            return Err(invalid(
                "min_signal_to_noise",
                o.min_signal_to_noise.to_string(),
                "must be finite and ≥ 0",
            ));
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
        crate::naff_loop::run(self, series)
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
