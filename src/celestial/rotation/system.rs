//! The rotation model as an [`OdeSystem`]: Hamilton's equations of
//! [`RotationModel::vector_field`] with Saturn's direction from an orbit source.

use super::hamiltonian::{Forcing, RotationModel, STATE_DIMENSION};
use super::scalar::Dual6;
use crate::celestial::ephemeris::{Ephemeris, OrbitState};
use crate::ode::OdeSystem;

/// Where the rotation model gets Titan's orbit at time t. It is called once per distinct
/// time (the system caches the last orbit, so a PECE step costs one call).
pub trait OrbitSource {
    /// A short name for reports.
    fn name(&self) -> &str;
    /// The orbit at `t_years`.
    fn orbit(&mut self, t_years: f64) -> OrbitState;
}

/// An [`OrbitSource`] that evaluates an [`Ephemeris`] directly at every call.
pub struct DirectOrbit<'a> {
    ephemeris: &'a dyn Ephemeris,
}

impl<'a> DirectOrbit<'a> {
    /// Direct evaluation of `ephemeris`.
    pub fn new(ephemeris: &'a dyn Ephemeris) -> Self {
        Self { ephemeris }
    }
}

impl OrbitSource for DirectOrbit<'_> {
    fn name(&self) -> &str {
        self.ephemeris.name()
    }
    #[inline]
    fn orbit(&mut self, t_years: f64) -> OrbitState {
        self.ephemeris.state(t_years)
    }
}

/// Hamilton's equations of the rotation (eq. hamilton) for the state vector
/// `[p − n t, P, r, R, ξq, ηq]` (see [`super::hamiltonian`]), time in Julian years.
pub struct RotationSystem<O> {
    model: RotationModel,
    source: O,
    cached_t_years: f64,
    cached_orbit: OrbitState,
    cached_forcing: Forcing,
    orbit_calls: u64,
}

impl<O: OrbitSource> RotationSystem<O> {
    /// The system of `model` forced by the orbit of `source`.
    pub fn new(model: RotationModel, source: O) -> Self {
        Self {
            model,
            source,
            cached_t_years: f64::NAN,
            cached_orbit: OrbitState::default(),
            cached_forcing: Forcing {
                direction: [1.0, 0.0, 0.0],
                distance_factor: 1.0,
            },
            orbit_calls: 0,
        }
    }

    /// The model.
    pub fn model(&self) -> &RotationModel {
        &self.model
    }

    /// The orbit source.
    pub fn source(&self) -> &O {
        &self.source
    }

    /// How many times the orbit source was called.
    pub fn orbit_calls(&self) -> u64 {
        self.orbit_calls
    }

    /// The orbit at `t_years` (cached).
    #[inline]
    pub fn orbit(&mut self, t_years: f64) -> &OrbitState {
        self.refresh(t_years);
        &self.cached_orbit
    }

    #[inline]
    fn refresh(&mut self, t_years: f64) {
        if t_years.to_bits() != self.cached_t_years.to_bits() {
            self.cached_orbit = self.source.orbit(t_years);
            self.cached_forcing = self.model.forcing(&self.cached_orbit);
            self.cached_t_years = t_years;
            self.orbit_calls += 1;
        }
    }

    /// The vector field and its exact Jacobian ∂f_i/∂y_j (forward-mode AD) at (t, y).
    pub fn vector_field_and_jacobian(
        &mut self,
        t_years: f64,
        y: &[f64; STATE_DIMENSION],
    ) -> ([f64; STATE_DIMENSION], [[f64; STATE_DIMENSION]; STATE_DIMENSION]) {
        self.refresh(t_years);
        let seeded: [Dual6; 6] = std::array::from_fn(|j| Dual6::variable(y[j], j));
        let f = self
            .model
            .vector_field(t_years, &seeded, &self.cached_forcing);
        (f.map(|x| x.v), f.map(|x| x.d))
    }
}

impl<O: OrbitSource> OdeSystem for RotationSystem<O> {
    fn dimension(&self) -> usize {
        STATE_DIMENSION
    }

    #[inline]
    fn derivatives(&mut self, t: f64, y: &[f64], dydt: &mut [f64]) {
        self.refresh(t);
        let state: &[f64; STATE_DIMENSION] = y
            .try_into()
            .expect("the rotation state has 6 components (see STATE_DIMENSION)");
        let f = self.model.vector_field(t, state, &self.cached_forcing);
        dydt[..STATE_DIMENSION].copy_from_slice(&f);
    }
}
