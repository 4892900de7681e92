//! `circular`: the analytical model's orbit (paper Sect. 3): circular, constant
//! inclination γ = sin(I/2) on Saturn's equator, fixed node. For validation.

use num_complex::Complex64;

use super::precise::reduced_angle;
use super::{compact, orbit_state_from_elements, Elements, Ephemeris, OrbitState};

/// A circular orbit with a fixed node. Build with [`CircularEphemeris::default`] and
/// adjust the public fields.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CircularEphemeris {
    /// λ at t = 0, rad. By default, TASS1.7's λ0 = 4.936792168079816.
    pub mean_longitude_at_epoch_rad: f64,
    /// n = dλ/dt, rad/yr. By default, 143.9240478491399 (paper Table 1; TASS).
    pub mean_motion_rad_per_year: f64,
    /// γ = sin(I/2). By default, 5.6024e-3 (paper Table 1).
    pub sin_half_inclination: f64,
    /// Ω, rad. By default, 3.221498291239513 (phase of TASS1.7's constant ζ term).
    pub node_rad: f64,
    /// Orbit radius, km. By default, the `compact` semi-major axis
    /// a_ref·(1 + dn)^(−2/3) ≈ 1.22194e6 km.
    pub radius_km: f64,
}

impl Default for CircularEphemeris {
    fn default() -> Self {
        let c = compact::compact();
        CircularEphemeris {
            mean_longitude_at_epoch_rad: compact::LAMBDA0_RAD,
            mean_motion_rad_per_year: compact::MEAN_MOTION_RAD_PER_YEAR,
            sin_half_inclination: 5.6024e-3,
            node_rad: 3.221498291239513,
            radius_km: c.semi_major_axis_km(compact::DN),
        }
    }
}

impl Ephemeris for CircularEphemeris {
    fn name(&self) -> &str {
        "circular"
    }

    fn state(&self, t_years: f64) -> OrbitState {
        self.state_split(t_years, 0.0)
    }

    fn state_split(&self, t_hi_years: f64, t_lo_years: f64) -> OrbitState {
        let lambda_reduced = reduced_angle(
            self.mean_longitude_at_epoch_rad,
            self.mean_motion_rad_per_year,
            t_hi_years,
            t_lo_years,
        );
        let el = Elements {
            lambda_reduced,
            lambda_unreduced: self.mean_longitude_at_epoch_rad
                + self.mean_motion_rad_per_year * t_hi_years
                + self.mean_motion_rad_per_year * t_lo_years,
            lambda_rate: self.mean_motion_rad_per_year,
            dn: 0.0,
            z: Complex64::new(0.0, 0.0),
            z_rate: Complex64::new(0.0, 0.0),
            zeta: Complex64::from_polar(self.sin_half_inclination, self.node_rad),
            zeta_rate: Complex64::new(0.0, 0.0),
        };
        orbit_state_from_elements(&el, self.radius_km, 0.0)
    }
}
