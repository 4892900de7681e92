//! Second-order forward-mode differentiation in one variable: a value with its first and
//! second derivatives. Used to differentiate the window kernel and the projected energy
//! exactly, so that the frequency refinement can run Newton on `dE/dν`.

use std::ops::{Add, Div, Mul, Neg, Sub};

/// `(f, f', f'')` at one point.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(crate) struct Jet {
    pub v: f64,
    pub d1: f64,
    pub d2: f64,
}

impl Jet {
    pub const fn new(v: f64, d1: f64, d2: f64) -> Self {
        Self { v, d1, d2 }
    }
    pub const fn constant(v: f64) -> Self {
        Self {
            v,
            d1: 0.0,
            d2: 0.0,
        }
    }
    /// The independent variable itself at `x`.
    pub const fn variable(x: f64) -> Self {
        Self {
            v: x,
            d1: 1.0,
            d2: 0.0,
        }
    }
    pub fn scale(self, k: f64) -> Self {
        Self::new(self.v * k, self.d1 * k, self.d2 * k)
    }
    pub fn sin_cos(self) -> (Self, Self) {
        let (s, c) = self.v.sin_cos();
        let d1sq = self.d1 * self.d1;
        (
            Self::new(s, c * self.d1, c * self.d2 - s * d1sq),
            Self::new(c, -s * self.d1, -s * self.d2 - c * d1sq),
        )
    }
    pub fn square(self) -> Self {
        self * self
    }
}

impl Add for Jet {
    type Output = Jet;
    fn add(self, o: Jet) -> Jet {
        Jet::new(self.v + o.v, self.d1 + o.d1, self.d2 + o.d2)
    }
}
impl Sub for Jet {
    type Output = Jet;
    fn sub(self, o: Jet) -> Jet {
        Jet::new(self.v - o.v, self.d1 - o.d1, self.d2 - o.d2)
    }
}
impl Neg for Jet {
    type Output = Jet;
    fn neg(self) -> Jet {
        Jet::new(-self.v, -self.d1, -self.d2)
    }
}
impl Mul for Jet {
    type Output = Jet;
    fn mul(self, o: Jet) -> Jet {
        Jet::new(
            self.v * o.v,
            self.d1 * o.v + self.v * o.d1,
            self.d2 * o.v + 2.0 * self.d1 * o.d1 + self.v * o.d2,
        )
    }
}
impl Div for Jet {
    type Output = Jet;
    fn div(self, o: Jet) -> Jet {
        let q = self.v / o.v;
        let q1 = (self.d1 - q * o.d1) / o.v;
        let q2 = (self.d2 - 2.0 * q1 * o.d1 - q * o.d2) / o.v;
        Jet::new(q, q1, q2)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quotient_and_sine_match_closed_forms() {
        // f(x) = sin(x)/x² at x = 0.7.
        let x = Jet::variable(0.7);
        let (s, _) = x.sin_cos();
        let f = s / (x * x);
        let xv: f64 = 0.7;
        let d1 = xv.cos() / xv.powi(2) - 2.0 * xv.sin() / xv.powi(3);
        let d2 = -xv.sin() / xv.powi(2) - 4.0 * xv.cos() / xv.powi(3) + 6.0 * xv.sin() / xv.powi(4);
        assert!((f.v - xv.sin() / xv.powi(2)).abs() < 1e-15);
        assert!((f.d1 - d1).abs() < 1e-14);
        assert!((f.d2 - d2).abs() < 1e-13);
    }
}
