//! What one decomposition reads from a plan: the validated options, the window, the FFT
//! plans and the noise gains, made once per series length.

use crate::engine::options::{max_supported_terms, NaffOptions};
use crate::engine::polish::PolishPlan;
use crate::engine::spectrum::SpectrumPlan;
use crate::engine::window::HannWindow;
use crate::error::{Error, Result};
use crate::series::MIN_SAMPLES;
use std::sync::OnceLock;

/// The plan of the term search for one length and one set of options.
pub(crate) struct Plan {
    options: NaffOptions,
    n_samples: usize,
    window: HannWindow,
    spectrum: SpectrumPlan,
    /// `Σ w_n² n_c² / (Σ w_n n_c²)²` and `Σ w_n² / N²`: the window's noise gains.
    frequency_noise_gain: f64,
    amplitude_noise_gain: f64,
    /// The polish's rectangular window, made on first use.
    polish: OnceLock<PolishPlan>,
}

impl Plan {
    /// Checks the length against the options (a default `max_terms` is clamped to what
    /// the length supports) and makes the plan.
    pub fn new(mut options: NaffOptions, n_samples: usize) -> Result<Plan> {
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
        Ok(Plan {
            options,
            n_samples,
            window,
            spectrum,
            frequency_noise_gain: s_w2n2 / (s_wn2 * s_wn2),
            amplitude_noise_gain: s_w2 / (len * len),
            polish: OnceLock::new(),
        })
    }

    pub fn options(&self) -> &NaffOptions {
        &self.options
    }
    pub fn n_samples(&self) -> usize {
        self.n_samples
    }
    pub fn window(&self) -> &HannWindow {
        &self.window
    }
    pub fn spectrum_plan(&self) -> &SpectrumPlan {
        &self.spectrum
    }
    /// `(frequency gain, amplitude gain)`, see the fields.
    pub fn noise_gains(&self) -> (f64, f64) {
        (self.frequency_noise_gain, self.amplitude_noise_gain)
    }
    pub fn polish_plan(&self) -> &PolishPlan {
        self.polish.get_or_init(|| PolishPlan::new(self.n_samples))
    }
}
