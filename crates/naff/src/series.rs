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
    /// The samples as borrowed slices (no copy).
    pub fn view(&self) -> SamplesRef<'_> {
        match self {
            Samples::Real(v) => SamplesRef::Real(v),
            Samples::Complex(v) => SamplesRef::Complex(v),
        }
    }
}

/// Borrowed samples of a series: real or complex.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SamplesRef<'a> {
    /// Real samples `x_n`.
    Real(&'a [f64]),
    /// Complex samples `z_n`.
    Complex(&'a [Complex64]),
}

impl SamplesRef<'_> {
    /// Number of samples.
    pub fn len(&self) -> usize {
        match self {
            SamplesRef::Real(v) => v.len(),
            SamplesRef::Complex(v) => v.len(),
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
        SeriesRef::real(&samples, dt, t0)?;
        Ok(Self {
            samples: Samples::Real(samples),
            dt,
            t0,
        })
    }

    /// A complex series `z_n = z(t0 + n·dt)`.
    pub fn complex(samples: Vec<Complex64>, dt: f64, t0: f64) -> Result<Self> {
        SeriesRef::complex(&samples, dt, t0)?;
        Ok(Self {
            samples: Samples::Complex(samples),
            dt,
            t0,
        })
    }

    /// The series as a borrowed view (no copy).
    pub fn view(&self) -> SeriesRef<'_> {
        SeriesRef {
            samples: self.samples.view(),
            dt: self.dt,
            t0: self.t0,
        }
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

/// A uniformly sampled series that borrows its samples, validated on construction as a
/// [`Series`] is (same checks, same errors). The engine reads the samples where they are:
/// [`Naff::decompose_ref`](crate::Naff::decompose_ref) gives bit for bit the result of
/// [`Naff::decompose`](crate::Naff::decompose) on a [`Series`] of the same samples.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SeriesRef<'a> {
    samples: SamplesRef<'a>,
    dt: f64,
    t0: f64,
}

impl<'a> From<&'a Series> for SeriesRef<'a> {
    fn from(series: &'a Series) -> Self {
        series.view()
    }
}

impl<'a> SeriesRef<'a> {
    /// A real series `x_n = x(t0 + n·dt)` on borrowed samples.
    pub fn real(samples: &'a [f64], dt: f64, t0: f64) -> Result<Self> {
        if let Some((index, v)) = samples.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(Error::NonFinite {
                index,
                value: v.to_string(),
            });
        }
        Self::new(SamplesRef::Real(samples), dt, t0)
    }

    /// A complex series `z_n = z(t0 + n·dt)` on borrowed samples.
    pub fn complex(samples: &'a [Complex64], dt: f64, t0: f64) -> Result<Self> {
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
        Self::new(SamplesRef::Complex(samples), dt, t0)
    }

    fn new(samples: SamplesRef<'a>, dt: f64, t0: f64) -> Result<Self> {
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
    pub fn samples(&self) -> SamplesRef<'a> {
        self.samples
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
        matches!(self.samples, SamplesRef::Real(_))
    }
    /// The time step, in the caller's time unit.
    pub fn dt(&self) -> f64 {
        self.dt
    }
    /// The time of the first sample.
    pub fn t0(&self) -> f64 {
        self.t0
    }
    /// The time span `T = N·dt` that sets the frequency resolution `2π/T`.
    pub fn span(&self) -> f64 {
        self.len() as f64 * self.dt
    }

    /// The first `len` samples and the last `len` samples, as two views (`len ≤ N/2`,
    /// at least [`MIN_SAMPLES`]).
    pub(crate) fn halves(&self, len: usize) -> (SeriesRef<'a>, SeriesRef<'a>) {
        let n = self.len();
        let second_start = n - len;
        let part = |start: usize| SeriesRef {
            samples: match self.samples {
                SamplesRef::Real(x) => SamplesRef::Real(&x[start..start + len]),
                SamplesRef::Complex(z) => SamplesRef::Complex(&z[start..start + len]),
            },
            dt: self.dt,
            t0: self.t0 + start as f64 * self.dt,
        };
        (part(0), part(second_start))
    }

    /// A copy with every sample multiplied by `2^k` (exact, barring overflow or
    /// underflow): the engine's normalised working copy.
    pub(crate) fn scaled_by_power_of_two(&self, k: i32) -> Series {
        let samples = match self.samples {
            SamplesRef::Real(x) => Samples::Real(x.iter().map(|v| ldexp(*v, k)).collect()),
            SamplesRef::Complex(z) => Samples::Complex(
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
        match self.samples {
            SamplesRef::Real(x) => x.iter().fold(0.0, |m, v| m.max(v.abs())),
            SamplesRef::Complex(z) => z.iter().fold(0.0, |m, v| m.max(v.re.abs()).max(v.im.abs())),
        }
    }
}
