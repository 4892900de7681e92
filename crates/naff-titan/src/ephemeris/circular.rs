//! `circular`: the analytical model's orbit (paper Sect. 3): circular, constant
//! inclination γ = sin(I/2) on Saturn's equator, fixed node. For validation.

use num_complex::Complex64;

use super::precise::reduced_angle;
use super::{
    compact, orbit_state_from_elements, Elements, Ephemeris, EphemerisError, EphemerisStepper,
    OrbitState,
};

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

    fn stepper(
        &self,
        t0_years: f64,
        step_years: f64,
    ) -> Result<Box<dyn EphemerisStepper + '_>, EphemerisError> {
        Ok(Box::new(CircularStepper::new(self, t0_years, step_years)?))
    }
}

/// Steps between exact re-anchorings of the circular cursor's phasor.
const CIRCULAR_ANCHOR_STEPS: i64 = 1024;

/// The fast cursor of [`CircularEphemeris`]: the phasor exp(iλ) advances by one complex
/// multiplication per step and is recomputed exactly every 1024 steps.
pub struct CircularStepper<'a> {
    eph: &'a CircularEphemeris,
    t0: f64,
    h: f64,
    index: i64,
    anchor: i64,
    cos_lambda: f64,
    sin_lambda: f64,
    rot_cos: f64,
    rot_sin: f64,
    zeta: Complex64,
    saturn_km: [f64; 3],
}

impl<'a> CircularStepper<'a> {
    /// A cursor at index 0 of the grid `t0 + n·h`.
    pub fn new(
        eph: &'a CircularEphemeris,
        t0_years: f64,
        step_years: f64,
    ) -> Result<Self, EphemerisError> {
        super::validate_grid(t0_years, step_years)?;
        let (rot_sin, rot_cos) =
            reduced_angle(0.0, eph.mean_motion_rad_per_year, step_years, 0.0).sin_cos();
        let mut s = CircularStepper {
            eph,
            t0: t0_years,
            h: step_years,
            index: 0,
            anchor: 0,
            cos_lambda: 1.0,
            sin_lambda: 0.0,
            rot_cos,
            rot_sin,
            zeta: Complex64::from_polar(eph.sin_half_inclination, eph.node_rad),
            saturn_km: [0.0; 3],
        };
        s.seek(0);
        Ok(s)
    }

    fn anchor_at(&mut self, index: i64) {
        let (hi, lo) = super::precise::grid_time(self.t0, self.h, index);
        let lambda = reduced_angle(
            self.eph.mean_longitude_at_epoch_rad,
            self.eph.mean_motion_rad_per_year,
            hi,
            lo,
        );
        (self.sin_lambda, self.cos_lambda) = lambda.sin_cos();
        self.anchor = index;
    }

    fn evaluate(&mut self) {
        let (v, _) = super::saturn_vector_over_a(
            Complex64::new(0.0, 0.0),
            self.zeta,
            self.cos_lambda,
            self.sin_lambda,
        );
        let a = self.eph.radius_km;
        self.saturn_km = [a * v[0], a * v[1], a * v[2]];
    }
}

impl EphemerisStepper for CircularStepper<'_> {
    fn index(&self) -> i64 {
        self.index
    }
    fn start_years(&self) -> f64 {
        self.t0
    }
    fn step_years(&self) -> f64 {
        self.h
    }
    fn saturn_from_satellite_km(&self) -> [f64; 3] {
        self.saturn_km
    }
    fn distance_km(&self) -> f64 {
        self.eph.radius_km
    }
    fn orbit_state(&self) -> OrbitState {
        let (hi, lo) = super::precise::grid_time(self.t0, self.h, self.index);
        let mut s = self.eph.state_split(hi, lo);
        s.saturn_from_satellite_km = self.saturn_km;
        s
    }
    fn advance(&mut self) {
        self.index += 1;
        if self.index - self.anchor >= CIRCULAR_ANCHOR_STEPS {
            self.anchor_at(self.index);
        } else {
            let (c, s) = (self.cos_lambda, self.sin_lambda);
            self.cos_lambda = c * self.rot_cos - s * self.rot_sin;
            self.sin_lambda = s * self.rot_cos + c * self.rot_sin;
        }
        self.evaluate();
    }
    fn seek(&mut self, index: i64) {
        self.index = index;
        self.anchor_at(index);
        self.evaluate();
    }
}
