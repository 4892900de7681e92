//! A small forward-mode automatic-differentiation type that carries the value, the
//! gradient and the full Hessian with respect to [`NVARS`] variables, so that the averaged
//! Hamiltonian is written once over [`Scalar`] for `f64` and for it.
//!
//! Second-order forward mode: for y = f(u), ∇y = f'(u) ∇u and
//! ∇²y = f'(u) ∇²u + f''(u) ∇u ∇uᵀ; for y = u v, ∇²y = u ∇²v + v ∇²u + ∇u ∇vᵀ + ∇v ∇uᵀ.
//! The Hessian is exact up to round-off (no truncation error), which is why the "exact"
//! route uses it.

use std::ops::{Add, Div, Mul, Neg, Sub};

pub use crate::scalar::Scalar;

/// Number of independent variables: (σ, ρ, ξq, P, R, ηq).
pub const NVARS: usize = 6;

/// A value with its gradient and Hessian (second-order hyper-dual number).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dual2 {
    pub value: f64,
    pub gradient: [f64; NVARS],
    pub hessian: [[f64; NVARS]; NVARS],
}

impl Dual2 {
    /// The independent variable number `index` with the given value.
    ///
    /// # Panics
    /// If `index >= NVARS` (programmer error).
    pub fn variable(index: usize, value: f64) -> Self {
        let mut gradient = [0.0; NVARS];
        gradient[index] = 1.0;
        Self {
            value,
            gradient,
            hessian: [[0.0; NVARS]; NVARS],
        }
    }

    /// y = f(u) with f(u), f'(u), f''(u) given.
    fn chain(self, f: f64, df: f64, d2f: f64) -> Self {
        let mut out = Self {
            value: f,
            gradient: [0.0; NVARS],
            hessian: [[0.0; NVARS]; NVARS],
        };
        for i in 0..NVARS {
            out.gradient[i] = df * self.gradient[i];
            for j in 0..NVARS {
                out.hessian[i][j] =
                    df * self.hessian[i][j] + d2f * self.gradient[i] * self.gradient[j];
            }
        }
        out
    }

    fn recip(self) -> Self {
        let inv = 1.0 / self.value;
        self.chain(inv, -inv * inv, 2.0 * inv * inv * inv)
    }
}

impl Add for Dual2 {
    type Output = Self;
    fn add(mut self, rhs: Self) -> Self {
        self.value += rhs.value;
        for i in 0..NVARS {
            self.gradient[i] += rhs.gradient[i];
            for j in 0..NVARS {
                self.hessian[i][j] += rhs.hessian[i][j];
            }
        }
        self
    }
}

impl Neg for Dual2 {
    type Output = Self;
    fn neg(mut self) -> Self {
        self.value = -self.value;
        for i in 0..NVARS {
            self.gradient[i] = -self.gradient[i];
            for j in 0..NVARS {
                self.hessian[i][j] = -self.hessian[i][j];
            }
        }
        self
    }
}

impl Sub for Dual2 {
    type Output = Self;
    fn sub(self, rhs: Self) -> Self {
        self + (-rhs)
    }
}

impl Mul for Dual2 {
    type Output = Self;
    fn mul(self, rhs: Self) -> Self {
        let mut out = Self {
            value: self.value * rhs.value,
            gradient: [0.0; NVARS],
            hessian: [[0.0; NVARS]; NVARS],
        };
        for i in 0..NVARS {
            out.gradient[i] = self.value * rhs.gradient[i] + rhs.value * self.gradient[i];
            for j in 0..NVARS {
                out.hessian[i][j] = self.value * rhs.hessian[i][j]
                    + rhs.value * self.hessian[i][j]
                    + self.gradient[i] * rhs.gradient[j]
                    + rhs.gradient[i] * self.gradient[j];
            }
        }
        out
    }
}

impl Div for Dual2 {
    type Output = Self;
    #[allow(clippy::suspicious_arithmetic_impl)] // a / b = a · (1/b)
    fn div(self, rhs: Self) -> Self {
        self * rhs.recip()
    }
}

impl Add<f64> for Dual2 {
    type Output = Self;
    fn add(mut self, rhs: f64) -> Self {
        self.value += rhs;
        self
    }
}

impl Sub<f64> for Dual2 {
    type Output = Self;
    fn sub(mut self, rhs: f64) -> Self {
        self.value -= rhs;
        self
    }
}

impl Mul<f64> for Dual2 {
    type Output = Self;
    fn mul(mut self, rhs: f64) -> Self {
        self.value *= rhs;
        for i in 0..NVARS {
            self.gradient[i] *= rhs;
            for j in 0..NVARS {
                self.hessian[i][j] *= rhs;
            }
        }
        self
    }
}

impl Div<f64> for Dual2 {
    type Output = Self;
    #[allow(clippy::suspicious_arithmetic_impl)] // a / b = a · (1/b)
    fn div(self, rhs: f64) -> Self {
        self * (1.0 / rhs)
    }
}

impl Scalar for Dual2 {
    fn constant(value: f64) -> Self {
        Self {
            value,
            gradient: [0.0; NVARS],
            hessian: [[0.0; NVARS]; NVARS],
        }
    }
    fn sin_cos(self) -> (Self, Self) {
        let (s, c) = self.value.sin_cos();
        (self.chain(s, c, -s), self.chain(c, -s, -c))
    }
    fn sin(self) -> Self {
        let (s, c) = self.value.sin_cos();
        self.chain(s, c, -s)
    }
    fn cos(self) -> Self {
        let (s, c) = self.value.sin_cos();
        self.chain(c, -s, -c)
    }
    fn sqrt(self) -> Self {
        let r = self.value.sqrt();
        self.chain(r, 0.5 / r, -0.25 / (r * self.value))
    }
    fn value(self) -> f64 {
        self.value
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// f(x, y) = sin(x y) / sqrt(1 + x²) against its hand-derived Hessian.
    #[test]
    fn hessian_of_a_known_function() {
        let (x0, y0) = (0.7, -1.3);
        let x = Dual2::variable(0, x0);
        let y = Dual2::variable(1, y0);
        let one = Dual2::constant(1.0);
        let f = (x * y).sin() / (one + x * x).sqrt();
        // By hand: g = sin(xy), w = (1+x²)^(-1/2).
        let (s, c) = (x0 * y0).sin_cos();
        let w = (1.0 + x0 * x0).powf(-0.5);
        let wx = -x0 * w.powi(3);
        let wxx = (2.0 * x0 * x0 - 1.0) * w.powi(5);
        let fxx = -y0 * y0 * s * w + 2.0 * y0 * c * wx + s * wxx;
        let fxy = (c - x0 * y0 * s) * w + x0 * c * wx;
        let fyy = -x0 * x0 * s * w;
        assert!((f.value - s * w).abs() < 1e-15);
        assert!((f.gradient[0] - (y0 * c * w + s * wx)).abs() < 1e-14);
        assert!((f.gradient[1] - x0 * c * w).abs() < 1e-14);
        assert!((f.hessian[0][0] - fxx).abs() < 1e-14);
        assert!((f.hessian[0][1] - fxy).abs() < 1e-14);
        assert!((f.hessian[1][0] - fxy).abs() < 1e-14);
        assert!((f.hessian[1][1] - fyy).abs() < 1e-14);
    }
}
