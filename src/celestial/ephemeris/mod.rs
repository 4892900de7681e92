//! Titan's orbit as seen by the rotation model: an [`Ephemeris`] trait and its
//! implementations (`compact`, `circular`, `tass`).
//!
//! Time `t` is in Julian years from J1980 = JD 2444240.0 (TT); the frame is the TASS frame
//! (Saturn's equator, x-axis to its ascending node on the J2000 ecliptic), see
//! `../shared/data/tass17/README.md`.

/// Titan's orbit at one instant, in the TASS frame.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct OrbitState {
    /// Saturn's position seen from Titan (`−r_Titan`), km.
    pub saturn_from_satellite_km: [f64; 3],
    /// Saturn–Titan distance `d`, km.
    pub distance_km: f64,
    /// Mean longitude λ, rad (not reduced modulo 2π).
    pub mean_longitude_rad: f64,
    /// Longitude of the pericentre ϖ, rad.
    pub pericentre_longitude_rad: f64,
    /// Longitude of the ascending node Ω, rad.
    pub node_longitude_rad: f64,
    /// Inclination I on Saturn's equator, rad.
    pub inclination_rad: f64,
    /// Eccentricity e.
    pub eccentricity: f64,
    /// dλ/dt, rad/yr.
    pub mean_longitude_rate_rad_per_year: f64,
    /// dΩ/dt, rad/yr.
    pub node_rate_rad_per_year: f64,
}

/// A source of Titan's orbit.
pub trait Ephemeris: Send + Sync {
    /// A short name for reports (`compact`, `circular`, `tass`).
    fn name(&self) -> &str;
    /// The orbit at `t_years` (Julian years from J1980), by direct evaluation.
    fn state(&self, t_years: f64) -> OrbitState;
}
