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
    /// The first `len` samples and the last `len` samples, as two series (`len ≤ N/2`,
    /// at least [`MIN_SAMPLES`]).
    pub(crate) fn halves(&self, len: usize) -> (Series, Series) {
        let n = self.len();
        let second_start = n - len;
        let part = |start: usize| Series {
            samples: match &self.samples {
                Samples::Real(x) => Samples::Real(x[start..start + len].to_vec()),
                Samples::Complex(z) => Samples::Complex(z[start..start + len].to_vec()),
            },
            dt: self.dt,
            t0: self.t0 + start as f64 * self.dt,
        };
        (part(0), part(second_start))
    }

    /// A copy with every sample multiplied by `2^k` (exact, barring overflow or
    /// underflow).
    pub(crate) fn scaled_by_power_of_two(&self, k: i32) -> Series {
        let samples = match &self.samples {
            Samples::Real(x) => Samples::Real(x.iter().map(|v| ldexp(*v, k)).collect()),
            Samples::Complex(z) => Samples::Complex(
                z.iter()
                    .map(|v| Complex64::new(ldexp(v.re, k), ldexp(v.im, k)))
                    .collect(),
            ),
        };
        Series {
            samples,
            dt: self.dt,
            t0: self.t0,
        }
    }

    /// The largest absolute value of a sample (of a real or imaginary part).
    pub(crate) fn max_abs(&self) -> f64 {
        match &self.samples {
            Samples::Real(x) => x.iter().fold(0.0, |m, v| m.max(v.abs())),
            Samples::Complex(z) => z.iter().fold(0.0, |m, v| m.max(v.re.abs()).max(v.im.abs())),
        }
    }

    /// The time span `T = N·dt` that sets the frequency resolution `2π/T`.
    pub fn span(&self) -> f64 {
        self.len() as f64 * self.dt
    }
}

/// `x · 2^k`, exact when the result is a normal number, in steps that cannot overflow the
/// factor itself.
pub(crate) fn ldexp(x: f64, k: i32) -> f64 {
    let mut x = x;
    let mut k = k;
    while k != 0 {
        let step = k.clamp(-1000, 1000);
        x *= f64::from_bits(((1023 + step) as u64) << 52);
        k -= step;
    }
    x
}

/// The exponent `e` with `2^e ≤ |x| < 2^{e+1}` of a finite, non-zero `x` (subnormals too).
pub(crate) fn binary_exponent(x: f64) -> i32 {
    let bits = x.abs().to_bits();
    let biased = (bits >> 52) as i32;
    if biased == 0 {
        // Subnormal: the leading bit of the fraction sets the exponent.
        let fraction = bits & ((1u64 << 52) - 1);
        -1023 - (fraction.leading_zeros() as i32 - 12)
    } else {
        biased - 1023
    }
}
