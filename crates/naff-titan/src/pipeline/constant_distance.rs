//! The d = d0 variant: Saturn's tidal potential with the distance
//! held at its mean value d0, the direction still following the orbit.
//!
//! In eq. (21) \[equ:hamilton\] of Noyelles, Lemaître & Vienne (2008) the distance enters only
//! through the factor (d0/d)³(1 + δs(d0/d)²) ([`crate::rotation::Forcing`]);
//! Saturn's direction enters through the unit vector. Feeding the model an orbit whose
//! Saturn vector is rescaled to length d0 therefore sets that factor to 1 + δs, which is
//! the analytical theory's assumption (Sect. 3: d = d0), without touching the model.
//! The orbital elements (λ, ϖ, Ω, I, e and their rates) are passed through unchanged.

use crate::ephemeris::OrbitState;
use crate::rotation::OrbitSource;

/// Appended to the inner source's name (and so recorded in the run's manifest).
pub const NAME_SUFFIX: &str = " (d = d0)";

/// An [`OrbitSource`] that reports Saturn at its true direction and at distance `d0_km`.
pub struct ConstantDistance<O> {
    inner: O,
    d0_km: f64,
    name: String,
}

impl<O: OrbitSource> ConstantDistance<O> {
    /// `inner` with Saturn's distance held at `d0_km` (the coefficients' d0, eq. (13) \[equ:d0\]).
    pub fn new(inner: O, d0_km: f64) -> Self {
        let name = format!("{}{NAME_SUFFIX}", inner.name());
        Self { inner, d0_km, name }
    }
}

impl<O: OrbitSource> OrbitSource for ConstantDistance<O> {
    fn name(&self) -> &str {
        &self.name
    }
    #[inline]
    fn saturn(&mut self, t_years: f64) -> ([f64; 3], f64) {
        let (s, d) = self.inner.saturn(t_years);
        let k = self.d0_km / d;
        ([s[0] * k, s[1] * k, s[2] * k], self.d0_km)
    }
    fn orbit(&mut self, t_years: f64) -> OrbitState {
        let mut o = self.inner.orbit(t_years);
        let k = self.d0_km / o.distance_km;
        for x in &mut o.saturn_from_satellite_km {
            *x *= k;
        }
        o.distance_km = self.d0_km;
        o
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::constants::{HamiltonianCoefficients, SatelliteParameters};
    use crate::ephemeris::compact;
    use crate::rotation::{DirectOrbit, ModelVariants, RotationModel};

    /// The model's distance factor becomes 1 + δs at every time, and Saturn's direction is
    /// the true one, while the true orbit's factor varies with e ≈ 0.029 by ±3e = ±9 %.
    #[test]
    fn distance_factor_is_one_plus_delta_s_and_direction_is_kept() {
        let c = HamiltonianCoefficients::new(&SatelliteParameters::titan_2008()).unwrap();
        let model = RotationModel::new(c, ModelVariants::default());
        let titan = compact::compact();
        let mut truth = DirectOrbit::new(&titan);
        let mut fixed = ConstantDistance::new(DirectOrbit::new(&titan), c.d0_km);
        assert!(fixed.name().ends_with(NAME_SUFFIX));
        let (mut lo, mut hi) = (f64::INFINITY, 0.0_f64);
        for k in 0..64 {
            let t = -4500.0 + 0.7 * k as f64;
            let (s, d) = truth.saturn(t);
            let true_factor = model.forcing_from(s, d).distance_factor;
            lo = lo.min(true_factor);
            hi = hi.max(true_factor);
            let (sf, df) = fixed.saturn(t);
            let f = model.forcing_from(sf, df);
            assert!((f.distance_factor - (1.0 + c.delta_s)).abs() < 1e-14, "{t}");
            let truth_dir = model.forcing_from(s, d).direction;
            for (a, b) in f.direction.iter().zip(truth_dir) {
                assert!((a - b).abs() < 1e-15);
            }
            let o = fixed.orbit(t);
            assert_eq!(o.distance_km, c.d0_km);
            assert_eq!(o.inclination_rad, truth.orbit(t).inclination_rad);
        }
        assert!(hi / lo > 1.1, "true factor range {lo}..{hi}");
    }
}
