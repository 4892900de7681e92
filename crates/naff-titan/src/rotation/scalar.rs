//! Forward-mode dual numbers with six partial derivatives ([`Dual6`]: exact Jacobians for
//! the variational equations and an AD check of the hand-derived gradient), so that the
//! vector field is written once over [`Scalar`] and evaluated in plain `f64` (the hot
//! path) or in duals.

use std::ops::{Add, Div, Mul, Neg, Sub};

pub use crate::scalar::Scalar;

/// A forward-mode dual number with six partial derivatives (one per state variable).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dual6 {
    /// The value.
    pub v: f64,
    /// The partial derivatives with respect to the six seeded variables.
    pub d: [f64; 6],
}

impl Dual6 {
    /// The variable number `index` (0..6) with value `v`: derivative 1 along itself.
    pub fn variable(v: f64, index: usize) -> Self {
        let mut d = [0.0; 6];
        d[index] = 1.0;
        Self { v, d }
    }
    #[inline]
    fn map(self, v: f64, slope: f64) -> Self {
        let mut d = self.d;
        for x in &mut d {
            *x *= slope;
        }
        Self { v, d }
    }
}

impl Add for Dual6 {
    type Output = Self;
    #[inline]
    fn add(self, o: Self) -> Self {
        let mut d = self.d;
        for (x, y) in d.iter_mut().zip(o.d) {
            *x += y;
        }
        Self { v: self.v + o.v, d }
    }
}
impl Sub for Dual6 {
    type Output = Self;
    #[inline]
    fn sub(self, o: Self) -> Self {
        let mut d = self.d;
        for (x, y) in d.iter_mut().zip(o.d) {
            *x -= y;
        }
        Self { v: self.v - o.v, d }
    }
}
impl Mul for Dual6 {
    type Output = Self;
    #[inline]
    fn mul(self, o: Self) -> Self {
        let mut d = [0.0; 6];
        for (i, x) in d.iter_mut().enumerate() {
            *x = self.d[i] * o.v + self.v * o.d[i];
        }
        Self { v: self.v * o.v, d }
    }
}
impl Div for Dual6 {
    type Output = Self;
    #[inline]
    fn div(self, o: Self) -> Self {
        let inv = 1.0 / o.v;
        let v = self.v * inv;
        let mut d = [0.0; 6];
        for (i, x) in d.iter_mut().enumerate() {
            *x = (self.d[i] - v * o.d[i]) * inv;
        }
        Self { v, d }
    }
}
impl Neg for Dual6 {
    type Output = Self;
    #[inline]
    fn neg(self) -> Self {
        self.map(-self.v, -1.0)
    }
}
impl Add<f64> for Dual6 {
    type Output = Self;
    #[inline]
    fn add(self, o: f64) -> Self {
        Self {
            v: self.v + o,
            d: self.d,
        }
    }
}
impl Sub<f64> for Dual6 {
    type Output = Self;
    #[inline]
    fn sub(self, o: f64) -> Self {
        Self {
            v: self.v - o,
            d: self.d,
        }
    }
}
impl Mul<f64> for Dual6 {
    type Output = Self;
    #[inline]
    fn mul(self, o: f64) -> Self {
        self.map(self.v * o, o)
    }
}
impl Div<f64> for Dual6 {
    type Output = Self;
    #[inline]
    fn div(self, o: f64) -> Self {
        self.map(self.v / o, 1.0 / o)
    }
}

impl Scalar for Dual6 {
    fn constant(x: f64) -> Self {
        Self { v: x, d: [0.0; 6] }
    }
    fn value(self) -> f64 {
        self.v
    }
    fn sqrt(self) -> Self {
        let s = self.v.sqrt();
        self.map(s, 0.5 / s)
    }
    fn sin_cos(self) -> (Self, Self) {
        let (s, c) = self.v.sin_cos();
        (self.map(s, c), self.map(c, -s))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dual_derivatives_match_closed_forms() {
        let x = Dual6::variable(0.7, 2);
        let y = Dual6::variable(1.3, 4);
        let (s, c) = (x * y).sin_cos();
        let f = s / (c + 3.0) + (x / y).sqrt() * 2.0 - x;
        // d/dx and d/dy of f by hand.
        let (xv, yv) = (0.7_f64, 1.3_f64);
        let u = xv * yv;
        let g = u.sin() / (u.cos() + 3.0);
        let dg_du = (u.cos() * (u.cos() + 3.0) + u.sin() * u.sin()) / (u.cos() + 3.0).powi(2);
        let h = (xv / yv).sqrt();
        let dfdx = dg_du * yv + 2.0 * 0.5 / h / yv - 1.0;
        let dfdy = dg_du * xv - 2.0 * 0.5 / h * xv / (yv * yv);
        assert!((f.v - (g + 2.0 * h - xv)).abs() < 1e-15);
        assert!((f.d[2] - dfdx).abs() < 1e-14);
        assert!((f.d[4] - dfdy).abs() < 1e-14);
        assert_eq!(f.d[0], 0.0);
    }
}
