//! A validated, uniformly sampled series: samples `f_n` at times `t_n = t0 + n·dt`.

use crate::error::{Error, Result};
use num_complex::Complex64;

/// The samples of a series: real or complex.
#[derive(Debug, Clone, PartialEq)]
pub enum Samples {
    /// Real samples `x_n`; decomposed into cosines of positive frequency.
    Real(Vec<f64>),
    /// Complex samples `z_n`; decomposed into exponentials of signed frequency.
    Complex(Vec<Complex64>),
}

impl Samples {
    /// Number of samples.
    pub fn len(&self) -> usize {
        match self {
            Samples::Real(v) => v.len(),
            Samples::Complex(v) => v.len(),
        }
    }
    /// True when there are no samples.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// The smallest series the engine accepts.
pub const MIN_SAMPLES: usize = 16;

/// A uniformly sampled series, validated on construction: at least [`MIN_SAMPLES`]
/// finite samples, a finite `dt > 0` and a finite `t0`.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    samples: Samples,
    dt: f64,
    t0: f64,
}

impl Series {
    /// A real series `x_n = x(t0 + n·dt)`.
    pub fn real(samples: Vec<f64>, dt: f64, t0: f64) -> Result<Self> {
        if let Some((index, v)) = samples.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(Error::NonFinite {
                index,
                value: v.to_string(),
            });
        }
        Self::new(Samples::Real(samples), dt, t0)
    }

    /// A complex series `z_n = z(t0 + n·dt)`.
    pub fn complex(samples: Vec<Complex64>, dt: f64, t0: f64) -> Result<Self> {
        if let Some((index, v)) = samples
            .iter()
            .enumerate()
            .find(|(_, v)| !(v.re.is_finite() && v.im.is_finite()))
        {
            return Err(Error::NonFinite {
                index,
                value: v.to_string(),
            });
        }
        Self::new(Samples::Complex(samples), dt, t0)
    }

    fn new(samples: Samples, dt: f64, t0: f64) -> Result<Self> {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(Error::InvalidTimeStep { dt });
        }
        if !t0.is_finite() {
            return Err(Error::NonFiniteParameter {
                name: "t0",
                value: t0,
            });
        }
        if samples.len() < MIN_SAMPLES {
            return Err(Error::SeriesTooShort {
                len: samples.len(),
                min: MIN_SAMPLES,
            });
        }
        Ok(Self { samples, dt, t0 })
    }

    /// The samples.
    pub fn samples(&self) -> &Samples {
        &self.samples
    }
    /// Number of samples `N`.
    pub fn len(&self) -> usize {
        self.samples.len()
    }
    /// Always false: a validated series has at least [`MIN_SAMPLES`] samples.
    pub fn is_empty(&self) -> bool {
        false
    }
    /// True for a real series.
    pub fn is_real(&self) -> bool {
        matches!(self.samples, Samples::Real(_))
    }
    /// The time step, in the caller's time unit.
    pub fn dt(&self) -> f64 {
        self.dt
    }
    /// The time of the first sample.
    pub fn t0(&self) -> f64 {
        self.t0
    }
    /// The time of sample `n`, `t0 + n·dt`.
    pub fn time(&self, n: usize) -> f64 {
        self.t0 + n as f64 * self.dt
    }
    /// The time span `T = N·dt` that sets the frequency resolution `2π/T`.
    pub fn span(&self) -> f64 {
        self.len() as f64 * self.dt
    }
}
