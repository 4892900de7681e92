//! The real-number abstraction shared by the analytical theory and the rotation model,
//! so that each Hamiltonian is written once and evaluated in `f64` or in dual numbers.

use std::ops::{Add, Div, Mul, Neg, Sub};

/// The real-number operations the Titan models need, written once for `f64` and for the
/// dual numbers of the analytical theory ([`crate::analytic::scalar::Dual2`])
/// and of the rotation ([`crate::rotation::scalar::Dual6`]).
pub trait Scalar:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + Add<f64, Output = Self>
    + Sub<f64, Output = Self>
    + Mul<f64, Output = Self>
    + Div<f64, Output = Self>
{
    /// A constant.
    fn constant(x: f64) -> Self;
    /// The value (the real part for duals).
    fn value(self) -> f64;
    /// Square root.
    fn sqrt(self) -> Self;
    /// (sin, cos).
    fn sin_cos(self) -> (Self, Self);
    /// Sine. By default, from [`Scalar::sin_cos`].
    #[inline(always)]
    fn sin(self) -> Self {
        self.sin_cos().0
    }
    /// Cosine. By default, from [`Scalar::sin_cos`].
    #[inline(always)]
    fn cos(self) -> Self {
        self.sin_cos().1
    }
    /// `self·a + b`; with `FUSED`, plain `f64` rounds once (a fused multiply-add, one
    /// instruction where the `fma` target feature is enabled, a slow library call where it
    /// is not). By default, `self * a + b`.
    #[inline(always)]
    fn mul_add_if<const FUSED: bool>(self, a: Self, b: Self) -> Self {
        self * a + b
    }
}

impl Scalar for f64 {
    #[inline(always)]
    fn constant(x: f64) -> Self {
        x
    }
    #[inline(always)]
    fn value(self) -> f64 {
        self
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }
    #[inline(always)]
    fn sin_cos(self) -> (Self, Self) {
        f64::sin_cos(self)
    }
    #[inline(always)]
    fn sin(self) -> Self {
        f64::sin(self)
    }
    #[inline(always)]
    fn cos(self) -> Self {
        f64::cos(self)
    }
    #[inline(always)]
    fn mul_add_if<const FUSED: bool>(self, a: Self, b: Self) -> Self {
        if FUSED {
            f64::mul_add(self, a, b)
        } else {
            self * a + b
        }
    }
}
