//! Titan's orbit as seen by the rotation model: an [`Ephemeris`] trait and its
//! implementations (`compact`, `circular`, `tass`).
//!
//! Time `t` is in Julian years from J1980 = JD 2444240.0 (TT); the frame is the TASS frame
//! (Saturn's equator, x-axis to its ascending node on the J2000 ecliptic), see
//! `../shared/data/tass17/README.md`.
//!
//! - [`tass::TassTheory`]: the full TASS1.7 series (Vienne & Duriez 1995; Duriez & Vienne
//!   1997), read from a directory in the CSV layout of `shared/data/tass17`.
//! - [`compact::compact`]: Titan's TASS1.7 terms with amplitude ≥ 1e-5, built in.
//! - [`circular::CircularEphemeris`]: circular orbit, constant inclination, fixed node.
//!
//! # The hot path
//! [`Ephemeris::stepper`] returns an [`EphemerisStepper`] on the grid `t0 + n·h` (exact
//! in `n`; the grid time is carried in double-double, so there is no `f64` round-off of
//! `t` at ±4500 yr). For the series ephemerides ([`SeriesStepper`]) each short-period
//! term's phasor advances by one complex multiplication per step (its frequency times
//! the tiny step of its Δλ multiplier phase), every phasor is re-anchored exactly at the
//! start of each node interval (512 steps), and the long-period parts come from Taylor
//! polynomials recomputed exactly at each node, with degrees chosen from rigorous bounds.
//! Kepler's equation takes one Newton step per step, with cos F and sin F carried by
//! small rotations. Against exact-time direct evaluation of every term the position
//! agrees to ≤ 6e-15 (relative) over 10^6 steps; a step costs ~35–45× less than direct
//! evaluation (see `benches/ephemeris.rs`).
//!
//! On a fine grid the series ephemerides go one step further
//! ([`interpolated::InterpolatedStepper`]): the exact stepper runs on every `s`-th grid
//! point only (`s` a power of two, 4 for Titan at h = 1.6e-4 yr, chosen from an error
//! estimate of the orbit's spectrum) and fixed-weight Lagrange interpolation on 28 nodes
//! fills the points between, within 1e-14 of direct evaluation.
//!
//! [`GridCursor`] wraps a stepper for use inside an [`crate::ode::OdeSystem`]: on-grid
//! times advance the stepper (the PECE corrector's second call at the same time is a
//! cache hit), anything else (the ABM starter's sub-steps) falls back to direct
//! evaluation.

pub mod circular;
pub mod compact;
pub mod interpolated;
mod phasors;
mod precise;
mod series;
mod stepper;
pub mod tass;

pub use circular::{CircularEphemeris, CircularStepper};
pub use series::{SeriesEphemeris, SeriesTerm};
pub use stepper::{SeriesStepper, StepperOptions};

use num_complex::Complex64;
use thiserror::Error;

/// Kilometres per astronomical unit: IAU 2012 Resolution B2 (au = 149 597 870 700 m
/// exactly).
pub const KM_PER_AU: f64 = 149_597_870.700;

/// Titan's orbit at one instant, in the TASS frame.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct OrbitState {
    /// Saturn's position seen from Titan (`−r_Titan`), km.
    pub saturn_from_satellite_km: [f64; 3],
    /// Saturn–Titan distance `d`, km.
    pub distance_km: f64,
    /// Mean longitude λ, rad (not reduced modulo 2π; at |t| ~ 4500 yr its `f64` resolution
    /// is ~1e-10 rad, the position itself is computed from the exactly reduced angle).
    pub mean_longitude_rad: f64,
    /// Longitude of the pericentre ϖ, rad, in (−π, π].
    pub pericentre_longitude_rad: f64,
    /// Longitude of the ascending node Ω, rad, in (−π, π].
    pub node_longitude_rad: f64,
    /// Inclination I on Saturn's equator, rad.
    pub inclination_rad: f64,
    /// Eccentricity e.
    pub eccentricity: f64,
    /// dλ/dt, rad/yr.
    pub mean_longitude_rate_rad_per_year: f64,
    /// dΩ/dt, rad/yr.
    pub node_rate_rad_per_year: f64,
    /// dϖ/dt, rad/yr.
    pub pericentre_rate_rad_per_year: f64,
    /// dI/dt, rad/yr.
    pub inclination_rate_rad_per_year: f64,
    /// Osculating-theory semi-major axis `a` (from `n0·(1 + dn)`), km.
    pub semi_major_axis_km: f64,
}

/// The three angles of the orbit that the rotation's samples need (σ = p − λ + π,
/// ρ = r + Ω, and I), cheaper to get from a stepper than the whole [`OrbitState`].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct OrbitAngles {
    /// Mean longitude λ, rad, unreduced (as [`OrbitState::mean_longitude_rad`]).
    pub mean_longitude_rad: f64,
    /// Longitude of the ascending node Ω, rad.
    pub node_longitude_rad: f64,
    /// Inclination I, rad.
    pub inclination_rad: f64,
}

impl From<&OrbitState> for OrbitAngles {
    fn from(s: &OrbitState) -> Self {
        OrbitAngles {
            mean_longitude_rad: s.mean_longitude_rad,
            node_longitude_rad: s.node_longitude_rad,
            inclination_rad: s.inclination_rad,
        }
    }
}

/// A source of Titan's orbit.
pub trait Ephemeris: Send + Sync {
    /// A short name for reports (`compact`, `circular`, `tass`).
    fn name(&self) -> &str;
    /// The orbit at `t_years` (Julian years from J1980), by direct evaluation.
    fn state(&self, t_years: f64) -> OrbitState;
    /// The orbit at `t_hi_years + t_lo_years` (a double-double time), by direct evaluation.
    /// By default, `state(t_hi_years + t_lo_years)`; the series ephemerides use both parts.
    fn state_split(&self, t_hi_years: f64, t_lo_years: f64) -> OrbitState {
        self.state(t_hi_years + t_lo_years)
    }
    /// A cursor on the grid `t0_years + n·step_years`, positioned at `n = 0`.
    /// By default, a [`DirectStepper`] (direct evaluation at each step).
    fn stepper(
        &self,
        t0_years: f64,
        step_years: f64,
    ) -> Result<Box<dyn EphemerisStepper + '_>, EphemerisError> {
        Ok(Box::new(DirectStepper::new(self, t0_years, step_years)?))
    }
}

/// A cursor that walks an ephemeris along a uniform time grid `t0 + n·h`.
pub trait EphemerisStepper: Send {
    /// The grid index `n`.
    fn index(&self) -> i64;
    /// The grid origin `t0`, years.
    fn start_years(&self) -> f64;
    /// The grid step `h`, years (negative for backward grids).
    fn step_years(&self) -> f64;
    /// `t0 + n·h` rounded to `f64` (the exact grid time is `t0 + n·h` in real arithmetic).
    fn time_years(&self) -> f64 {
        self.start_years() + self.index() as f64 * self.step_years()
    }
    /// Saturn seen from the satellite at the current index, km (hot path).
    fn saturn_from_satellite_km(&self) -> [f64; 3];
    /// Saturn–satellite distance at the current index, km (hot path).
    fn distance_km(&self) -> f64;
    /// Both of the above in one call (the hot path's single virtual call).
    fn saturn_and_distance_km(&self) -> ([f64; 3], f64) {
        (self.saturn_from_satellite_km(), self.distance_km())
    }
    /// The full orbit state at the current index (angles and rates; costlier).
    fn orbit_state(&self) -> OrbitState;
    /// λ, Ω and I at the current index, equal to those of [`EphemerisStepper::orbit_state`].
    /// By default, taken from it.
    fn angles(&self) -> OrbitAngles {
        self.angles_from_raw(self.raw_angles())
    }
    /// Three numbers from which [`EphemerisStepper::angles_from_raw`] gives the angles at
    /// the current index: cheap to take and to store at every step, where the angles
    /// themselves may need library calls (atan2, asin). By default, λ, Ω and I.
    fn raw_angles(&self) -> [f64; 3] {
        let a = OrbitAngles::from(&self.orbit_state());
        [
            a.mean_longitude_rad,
            a.node_longitude_rad,
            a.inclination_rad,
        ]
    }
    /// The angles from [`EphemerisStepper::raw_angles`] (of any index). By default, the
    /// identity.
    fn angles_from_raw(&self, raw: [f64; 3]) -> OrbitAngles {
        OrbitAngles {
            mean_longitude_rad: raw[0],
            node_longitude_rad: raw[1],
            inclination_rad: raw[2],
        }
    }
    /// Moves to `n + 1`.
    fn advance(&mut self);
    /// Moves to any index (re-anchors exactly).
    fn seek(&mut self, index: i64);
}

/// Errors of the ephemerides: reading TASS data and setting up steppers.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum EphemerisError {
    /// A data file could not be opened or read.
    #[error("cannot read {path}: {reason}")]
    Io { path: String, reason: String },
    /// A required column is absent from a CSV header.
    #[error("{path}: missing column `{column}` in the header")]
    MissingColumn { path: String, column: String },
    /// A field does not parse or is out of range (`row` is the 1-based line of the file,
    /// the header being line 1).
    #[error("{path}: row {row}, column `{column}`: bad value `{value}` ({reason})")]
    BadValue {
        path: String,
        row: usize,
        column: String,
        value: String,
        reason: &'static str,
    },
    /// A satellite has no row in a table where it is required.
    #[error("{path}: no row for satellite {satellite}")]
    MissingSatellite { path: String, satellite: u8 },
    /// A satellite number outside 1..=8.
    #[error("satellite {satellite} is not in TASS1.7 (valid: 1..=8)")]
    UnknownSatellite { satellite: u8 },
    /// The stepper supports a bounded number of distinct multiplier sets.
    #[error("series stepper: {sets} multiplier sets among the short-period terms, at most {max} supported")]
    TooManyMultiplierSets { sets: usize, max: usize },
    /// An ephemeris name that is not `compact`, `circular` or `tass:DIR`.
    #[error("unknown ephemeris `{spec}` (expected compact, circular or tass:DIR)")]
    UnknownSpec { spec: String },
    /// Stepper options out of range.
    #[error("series stepper: max_node_steps = {max_node_steps} must be ≥ 2 and tolerance = {tolerance} > 0")]
    InvalidStepperOption { max_node_steps: i64, tolerance: f64 },
    /// The grid step is zero or not finite, or the origin is not finite.
    #[error("ephemeris grid: t0 = {t0_years} yr and step = {step_years} yr must be finite, step non-zero")]
    InvalidGrid { t0_years: f64, step_years: f64 },
}

/// Builds an ephemeris from its command-line spelling: `compact`, `circular`, or
/// `tass:DIR` (the TASS1.7 CSV directory).
pub fn from_spec(spec: &str) -> Result<Box<dyn Ephemeris>, EphemerisError> {
    match spec {
        "compact" => Ok(Box::new(compact::compact())),
        "circular" => Ok(Box::new(CircularEphemeris::default())),
        _ => match spec.strip_prefix("tass:") {
            Some(dir) if !dir.is_empty() => Ok(Box::new(tass::TassTheory::load(dir)?.titan()?)),
            _ => Err(EphemerisError::UnknownSpec { spec: spec.into() }),
        },
    }
}

/// The fallback cursor: direct evaluation at every grid point (double-double grid time).
pub struct DirectStepper<'a, E: Ephemeris + ?Sized> {
    ephemeris: &'a E,
    t0: f64,
    h: f64,
    index: i64,
    state: OrbitState,
}

impl<'a, E: Ephemeris + ?Sized> DirectStepper<'a, E> {
    /// A cursor at `n = 0` of the grid `t0 + n·h`.
    pub fn new(ephemeris: &'a E, t0_years: f64, step_years: f64) -> Result<Self, EphemerisError> {
        validate_grid(t0_years, step_years)?;
        let mut s = DirectStepper {
            ephemeris,
            t0: t0_years,
            h: step_years,
            index: 0,
            state: OrbitState::default(),
        };
        s.seek(0);
        Ok(s)
    }
}

impl<E: Ephemeris + ?Sized> EphemerisStepper for DirectStepper<'_, E> {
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
        self.state.saturn_from_satellite_km
    }
    fn distance_km(&self) -> f64 {
        self.state.distance_km
    }
    fn orbit_state(&self) -> OrbitState {
        self.state
    }
    fn advance(&mut self) {
        self.seek(self.index + 1);
    }
    fn seek(&mut self, index: i64) {
        self.index = index;
        let (hi, lo) = precise::grid_time(self.t0, self.h, index);
        self.state = self.ephemeris.state_split(hi, lo);
    }
}

pub(crate) fn validate_grid(t0_years: f64, step_years: f64) -> Result<(), EphemerisError> {
    if !t0_years.is_finite() || !step_years.is_finite() || step_years == 0.0 {
        return Err(EphemerisError::InvalidGrid {
            t0_years,
            step_years,
        });
    }
    Ok(())
}

/// Wraps a stepper for use inside an ODE right-hand side that is called at arbitrary
/// times: [`GridCursor::at`] returns Saturn's vector and distance at `t`, advancing (or
/// seeking) the stepper when `t` is a grid time and evaluating directly otherwise.
///
/// The PECE step of [`crate::ode::Abm`] evaluates twice at each new grid time; the second
/// call hits the cache.
pub struct GridCursor<'a> {
    ephemeris: &'a dyn Ephemeris,
    stepper: Box<dyn EphemerisStepper + 'a>,
    t0: f64,
    inverse_step: f64,
    /// The stepper's index (kept here so the hot path makes one virtual call).
    index: i64,
    direct_evaluations: u64,
}

impl<'a> GridCursor<'a> {
    /// A cursor on the grid `t0 + n·h` of `ephemeris`.
    pub fn new(
        ephemeris: &'a dyn Ephemeris,
        t0_years: f64,
        step_years: f64,
    ) -> Result<Self, EphemerisError> {
        let stepper = ephemeris.stepper(t0_years, step_years)?;
        Ok(GridCursor {
            ephemeris,
            index: stepper.index(),
            t0: stepper.start_years(),
            stepper,
            inverse_step: 1.0 / step_years,
            direct_evaluations: 0,
        })
    }

    /// Saturn seen from the satellite (km) and the distance (km) at `t_years`.
    ///
    /// A time within 1e-6 step of a grid point counts as that grid point (the exact grid
    /// time is used); other times are evaluated directly.
    #[inline]
    pub fn at(&mut self, t_years: f64) -> ([f64; 3], f64) {
        match self.grid_index(t_years) {
            Some(n) => {
                if n == self.index + 1 {
                    self.stepper.advance();
                    self.index = n;
                } else {
                    self.seek_to(n);
                }
                self.stepper.saturn_and_distance_km()
            }
            None => {
                self.direct_evaluations += 1;
                let s = self.ephemeris.state(t_years);
                (s.saturn_from_satellite_km, s.distance_km)
            }
        }
    }

    /// The grid index of `t_years` when it is within 1e-6 step of a grid point.
    #[inline]
    fn grid_index(&self, t_years: f64) -> Option<i64> {
        let x = (t_years - self.t0) * self.inverse_step;
        let n = round_to_integer(x);
        ((x - n).abs() <= 1e-6 && n.abs() < 9.0e15).then_some(n as i64)
    }

    /// Positions the stepper at grid index `n` (exactly, by a seek, unless it is there).
    fn seek_to(&mut self, n: i64) {
        if n != self.index {
            self.stepper.seek(n);
            self.index = n;
        }
    }

    /// The full orbit state at `t_years` (grid or not), for outputs.
    pub fn state_at(&mut self, t_years: f64) -> OrbitState {
        match self.grid_index(t_years) {
            Some(n) => {
                self.seek_to(n);
                self.stepper.orbit_state()
            }
            None => self.ephemeris.state(t_years),
        }
    }

    /// λ, Ω and I at `t_years` (grid or not), for samples.
    pub fn angles_at(&mut self, t_years: f64) -> OrbitAngles {
        match self.grid_index(t_years) {
            Some(n) => {
                self.seek_to(n);
                self.stepper.angles()
            }
            None => (&self.ephemeris.state(t_years)).into(),
        }
    }

    /// The underlying stepper.
    pub fn stepper(&self) -> &dyn EphemerisStepper {
        self.stepper.as_ref()
    }

    /// How many off-grid (direct) evaluations were made.
    pub fn direct_evaluations(&self) -> u64 {
        self.direct_evaluations
    }
}

/// The integer nearest to x for |x| < 2^51 (ties away from zero or to even, either is
/// fine for grid indices), without the library call that `f64::round` is on the baseline
/// x86-64 target; larger |x| are returned as they are (they are integers already or
/// rejected by the caller).
#[inline]
fn round_to_integer(x: f64) -> f64 {
    const SHIFT: f64 = 6_755_399_441_055_744.0; // 1.5·2^52
    if x.abs() < 2_251_799_813_685_248.0 {
        (x + SHIFT) - SHIFT
    } else {
        x
    }
}

/// The satellite's mean elements in complex form at one instant, with their rates.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(crate) struct Elements {
    /// λ reduced to about (−π, π] (exact reduction), rad.
    pub lambda_reduced: f64,
    /// λ unreduced (plain `f64`), rad.
    pub lambda_unreduced: f64,
    pub lambda_rate: f64,
    /// dn (relative correction of the mean motion).
    pub dn: f64,
    /// z = k + i h = e·exp(iϖ).
    pub z: Complex64,
    pub z_rate: Complex64,
    /// ζ = q + i p = sin(I/2)·exp(iΩ).
    pub zeta: Complex64,
    pub zeta_rate: Complex64,
}

/// Saturn seen from the satellite, in units of `a`, from elements and the eccentric
/// longitude's cosine and sine (README of the TASS1.7 data, "How to evaluate", step 6).
/// Returns the vector and `r/a = 1 − k cos F − h sin F`.
#[inline]
pub(crate) fn saturn_vector_over_a(
    z: Complex64,
    zeta: Complex64,
    cos_f: f64,
    sin_f: f64,
) -> ([f64; 3], f64) {
    let (k, h) = (z.re, z.im);
    let (q, p) = (zeta.re, zeta.im);
    let psi = 1.0 / (1.0 + (1.0 - k * k - h * h).sqrt());
    let phi = h * cos_f - k * sin_f;
    let x = cos_f - k - psi * h * phi;
    let y = sin_f - h + psi * k * phi;
    let big_x = x * (1.0 - 2.0 * p * p) + 2.0 * p * q * y;
    let big_y = 2.0 * p * q * x + y * (1.0 - 2.0 * q * q);
    let big_z = 2.0 * (1.0 - p * p - q * q).sqrt() * (q * y - p * x);
    let r_over_a = 1.0 - k * cos_f - h * sin_f;
    ([-big_x, -big_y, -big_z], r_over_a)
}

/// A Newton correction below this has left an error ~ (e/2)·dw² < 1e-16.
pub(crate) const KEPLER_CONVERGED: f64 = 1e-7;

/// The Newton correction dw of `w = F − λ` for Kepler's equation in the TASS form
/// (λ = F − k sin F + h cos F), given cos F and sin F at the current w.
#[inline(always)]
pub(crate) fn kepler_newton_correction(w: f64, k: f64, h: f64, cos_f: f64, sin_f: f64) -> f64 {
    let g = w - (k * sin_f - h * cos_f);
    let slope = 1.0 - k * cos_f - h * sin_f;
    -g / slope
}

/// (cos, sin) of F + dw to second order in dw (for a converged Newton correction, so
/// that the last update needs no new sine and cosine).
#[inline(always)]
pub(crate) fn turn_by_small_angle(cos_f: f64, sin_f: f64, dw: f64) -> (f64, f64) {
    let half_sq = 0.5 * dw * dw;
    (
        cos_f * (1.0 - half_sq) - sin_f * dw,
        sin_f * (1.0 - half_sq) + cos_f * dw,
    )
}

/// Solves Kepler's equation in the TASS form λ = F − k sin F + h cos F for `w = F − λ`
/// by Newton's method from `w_guess`. Returns `(w, cos F, sin F)`.
#[inline]
pub(crate) fn solve_kepler(lambda: f64, k: f64, h: f64, w_guess: f64) -> (f64, f64, f64) {
    let mut w = w_guess;
    for _ in 0..30 {
        let (s, c) = (lambda + w).sin_cos();
        let dw = kepler_newton_correction(w, k, h, c, s);
        w += dw;
        if dw.abs() < KEPLER_CONVERGED {
            let (cos_f, sin_f) = turn_by_small_angle(c, s, dw);
            return (w, cos_f, sin_f);
        }
    }
    let (s, c) = (lambda + w).sin_cos();
    (w, c, s)
}

/// Orbit state from elements (all fields), given `a` in km.
pub(crate) fn orbit_state_from_elements(el: &Elements, a_km: f64, w_guess: f64) -> OrbitState {
    let (_, cos_f, sin_f) = solve_kepler(el.lambda_reduced, el.z.re, el.z.im, w_guess);
    let (v, r_over_a) = saturn_vector_over_a(el.z, el.zeta, cos_f, sin_f);
    let e = el.z.norm();
    let s = el.zeta.norm();
    let (pericentre_rate, node_rate, inclination_rate) = element_angle_rates(el);
    OrbitState {
        saturn_from_satellite_km: [a_km * v[0], a_km * v[1], a_km * v[2]],
        distance_km: a_km * r_over_a,
        mean_longitude_rad: el.lambda_unreduced,
        pericentre_longitude_rad: el.z.im.atan2(el.z.re),
        node_longitude_rad: el.zeta.im.atan2(el.zeta.re),
        inclination_rad: 2.0 * s.asin(),
        eccentricity: e,
        mean_longitude_rate_rad_per_year: el.lambda_rate,
        node_rate_rad_per_year: node_rate,
        pericentre_rate_rad_per_year: pericentre_rate,
        inclination_rate_rad_per_year: inclination_rate,
        semi_major_axis_km: a_km,
    }
}

/// dϖ/dt = Im(ż·z̄)/|z|², dΩ/dt = Im(ζ̇·ζ̄)/|ζ|², dI/dt = 2 (d|ζ|/dt)/√(1−|ζ|²).
fn element_angle_rates(el: &Elements) -> (f64, f64, f64) {
    let z2 = el.z.norm_sqr();
    let pericentre_rate = if z2 > 0.0 {
        (el.z_rate * el.z.conj()).im / z2
    } else {
        0.0
    };
    let s2 = el.zeta.norm_sqr();
    let (node_rate, inclination_rate) = if s2 > 0.0 {
        let prod = el.zeta_rate * el.zeta.conj();
        let ds = prod.re / s2.sqrt();
        (prod.im / s2, 2.0 * ds / (1.0 - s2).sqrt())
    } else {
        (0.0, 0.0)
    };
    (pericentre_rate, node_rate, inclination_rate)
}
