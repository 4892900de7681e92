//! The rotation model as an [`OdeSystem`]: Hamilton's equations of
//! [`RotationModel::vector_field`] with Saturn's direction from an orbit source.

use super::hamiltonian::{spin_phase, Angles, Forcing, RotationModel, STATE_DIMENSION};
use super::scalar::Dual6;
use crate::ephemeris::{Ephemeris, EphemerisError, GridCursor, OrbitAngles, OrbitState};
use crate::ode::OdeSystem;

/// Where the rotation model gets Titan's orbit. The system calls [`OrbitSource::saturn`]
/// once per distinct time (a PECE step costs one call) and [`OrbitSource::orbit`] only
/// where the full elements are needed (samples, initial conditions).
pub trait OrbitSource {
    /// A short name for reports.
    fn name(&self) -> &str;
    /// Saturn's position seen from Titan (km) and its norm (km) at `t_years` (hot path).
    fn saturn(&mut self, t_years: f64) -> ([f64; 3], f64);
    /// The full orbit at `t_years`.
    fn orbit(&mut self, t_years: f64) -> OrbitState;
    /// λ, Ω and I at `t_years` (for samples). By default, from [`OrbitSource::orbit`].
    fn angles(&mut self, t_years: f64) -> OrbitAngles {
        (&self.orbit(t_years)).into()
    }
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
    fn saturn(&mut self, t_years: f64) -> ([f64; 3], f64) {
        let s = self.ephemeris.state(t_years);
        (s.saturn_from_satellite_km, s.distance_km)
    }
    fn orbit(&mut self, t_years: f64) -> OrbitState {
        self.ephemeris.state(t_years)
    }
}

/// The hot-path [`OrbitSource`]: the ephemeris' stepper on the integration grid
/// `t0 + n·h` (phasor recurrences, see [`crate::ephemeris`]) through a
/// [`GridCursor`]; off-grid times (the ABM starter) are evaluated directly.
pub struct GridOrbit<'a> {
    name: String,
    cursor: GridCursor<'a>,
}

impl<'a> GridOrbit<'a> {
    /// A cursor on the grid `t0_years + n·step_years` of `ephemeris`.
    pub fn new(
        ephemeris: &'a dyn Ephemeris,
        t0_years: f64,
        step_years: f64,
    ) -> Result<Self, EphemerisError> {
        Ok(Self {
            name: ephemeris.name().to_owned(),
            cursor: GridCursor::new(ephemeris, t0_years, step_years)?,
        })
    }

    /// Off-grid (direct) evaluations so far.
    pub fn direct_evaluations(&self) -> u64 {
        self.cursor.direct_evaluations()
    }
}

impl OrbitSource for GridOrbit<'_> {
    fn name(&self) -> &str {
        &self.name
    }
    #[inline]
    fn saturn(&mut self, t_years: f64) -> ([f64; 3], f64) {
        self.cursor.at(t_years)
    }
    fn orbit(&mut self, t_years: f64) -> OrbitState {
        self.cursor.state_at(t_years)
    }
    fn angles(&mut self, t_years: f64) -> OrbitAngles {
        self.cursor.angles_at(t_years)
    }
}

/// sin and cos of an angle that moves little between calls: from the last directly
/// evaluated neighbour x0 by the addition formulas with sin δ, cos δ as Taylor
/// polynomials (|δ| ≤ 1e-3: truncation below 3e-25), else directly (and x0 := x).
/// The angles φ = p − n t and r move by ~1e-6 rad per step, so libm is called about
/// once per thousand steps instead of twice per step.
///
/// A call within [`NearbySinCos::SAME_STEP`] of the previous polynomial call (the
/// corrector's evaluation after the predictor's, ~1e-14 rad apart) is a first-order
/// update of that call's result (error below δ²/2 = 5e-19); it is never used as a base
/// itself, so nothing accumulates.
#[derive(Debug, Clone, Copy)]
struct NearbySinCos {
    x0: f64,
    sin0: f64,
    cos0: f64,
    x_last: f64,
    sin_last: f64,
    cos_last: f64,
}

impl NearbySinCos {
    const WINDOW: f64 = 1e-3;
    const SAME_STEP: f64 = 1e-9;

    fn new() -> Self {
        Self {
            x0: 0.0,
            sin0: 0.0,
            cos0: 1.0,
            x_last: f64::NAN,
            sin_last: 0.0,
            cos_last: 1.0,
        }
    }

    #[inline(always)]
    fn sin_cos(&mut self, x: f64) -> (f64, f64) {
        let near = x - self.x_last;
        if near.abs() <= Self::SAME_STEP {
            return (
                self.sin_last + self.cos_last * near,
                self.cos_last - self.sin_last * near,
            );
        }
        let d = x - self.x0;
        let (s, c) = if d.abs() <= Self::WINDOW {
            let d2 = d * d;
            // Multiplications by rounded reciprocals: the terms they touch are < 2e-7.
            let sin_d = d * (1.0 - d2 * (1.0 / 6.0) * (1.0 - d2 * (1.0 / 20.0)));
            let cos_d = 1.0 - d2 * 0.5 * (1.0 - d2 * (1.0 / 12.0) * (1.0 - d2 * (1.0 / 30.0)));
            (
                self.sin0 * cos_d + self.cos0 * sin_d,
                self.cos0 * cos_d - self.sin0 * sin_d,
            )
        } else {
            let (s, c) = x.sin_cos();
            (self.x0, self.sin0, self.cos0) = (x, s, c);
            (s, c)
        };
        (self.x_last, self.sin_last, self.cos_last) = (x, s, c);
        (s, c)
    }
}

/// sin and cos of n·t along a run: between exact anchors (every
/// [`SpinPhase::ANCHOR_EVERY`] new times, or after a jump |n Δt| > 0.1 rad) the phasor
/// is rotated by n Δt with sin, cos of n Δt from their Taylor series (to x¹¹, below
/// 3e-25 for |x| ≤ 0.1); the anchors use the exact product n·t (see [`spin_phase`]).
#[derive(Debug, Clone, Copy)]
struct SpinPhase {
    n: f64,
    t_prev: f64,
    sin: f64,
    cos: f64,
    since_anchor: u32,
}

impl SpinPhase {
    const ANCHOR_EVERY: u32 = 1024;

    fn new(n: f64) -> Self {
        Self {
            n,
            t_prev: f64::NAN,
            sin: 0.0,
            cos: 1.0,
            since_anchor: Self::ANCHOR_EVERY,
        }
    }

    #[inline(always)]
    fn at(&mut self, t: f64) -> (f64, f64) {
        let x = self.n * (t - self.t_prev);
        if self.since_anchor < Self::ANCHOR_EVERY && x.abs() <= 0.1 {
            let x2 = x * x;
            let sin_x = x
                * (1.0
                    - x2 * (1.0 / 6.0)
                        * (1.0
                            - x2 * (1.0 / 20.0)
                                * (1.0 - x2 * (1.0 / 42.0) * (1.0 - x2 * (1.0 / 72.0)))));
            let cos_x = 1.0
                - x2 * 0.5
                    * (1.0
                        - x2 * (1.0 / 12.0)
                            * (1.0
                                - x2 * (1.0 / 30.0)
                                    * (1.0 - x2 * (1.0 / 56.0) * (1.0 - x2 * (1.0 / 90.0)))));
            let (s, c) = (self.sin, self.cos);
            self.sin = s * cos_x + c * sin_x;
            self.cos = c * cos_x - s * sin_x;
            self.since_anchor += 1;
        } else {
            (self.sin, self.cos) = spin_phase(self.n, t);
            self.since_anchor = 0;
        }
        self.t_prev = t;
        (self.sin, self.cos)
    }
}

/// Hamilton's equations of the rotation (eq. (21) \[equ:hamilton\]) for the state vector
/// `[p − n t, P, r, R, ξq, ηq]` (see [`super::hamiltonian`]), time in Julian years.
///
/// Per distinct time it calls the orbit source once and evaluates sin, cos of n t once;
/// per evaluation it needs no transcendental call (see `NearbySinCos`) beyond two
/// square roots.
pub struct RotationSystem<O> {
    model: RotationModel,
    source: O,
    cached_t_years: f64,
    cached_forcing: Forcing,
    /// sin, cos of n t at the cached time.
    cached_spin_phase: (f64, f64),
    spin_phase: SpinPhase,
    phi_angle: NearbySinCos,
    r_angle: NearbySinCos,
    orbit_calls: u64,
}

impl<O: OrbitSource> RotationSystem<O> {
    /// The system of `model` forced by the orbit of `source`.
    pub fn new(model: RotationModel, source: O) -> Self {
        Self {
            model,
            source,
            cached_t_years: f64::NAN,
            cached_forcing: Forcing {
                direction: [1.0, 0.0, 0.0],
                distance_factor: 1.0,
            },
            cached_spin_phase: (0.0, 1.0),
            spin_phase: SpinPhase::new(model.n_rad_per_year()),
            phi_angle: NearbySinCos::new(),
            r_angle: NearbySinCos::new(),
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

    /// The full orbit at `t_years`, from the source (not cached).
    pub fn orbit(&mut self, t_years: f64) -> OrbitState {
        self.source.orbit(t_years)
    }

    /// λ, Ω and I at `t_years`, from the source (not cached; for samples).
    pub fn angles(&mut self, t_years: f64) -> OrbitAngles {
        self.source.angles(t_years)
    }

    #[inline(always)]
    fn refresh(&mut self, t_years: f64) {
        if t_years.to_bits() != self.cached_t_years.to_bits() {
            let (saturn_km, distance_km) = self.source.saturn(t_years);
            self.cached_forcing = self.model.forcing_from(saturn_km, distance_km);
            self.cached_spin_phase = self.spin_phase.at(t_years);
            self.cached_t_years = t_years;
            self.orbit_calls += 1;
        }
    }

    /// The vector field and its exact Jacobian ∂f_i/∂y_j (forward-mode AD) at (t, y).
    pub fn vector_field_and_jacobian(
        &mut self,
        t_years: f64,
        y: &[f64; STATE_DIMENSION],
    ) -> (
        [f64; STATE_DIMENSION],
        [[f64; STATE_DIMENSION]; STATE_DIMENSION],
    ) {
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

    #[inline(always)]
    fn derivatives(&mut self, t: f64, y: &[f64], dydt: &mut [f64]) {
        self.derivatives_impl::<false>(t, y, dydt);
    }

    #[inline(always)]
    fn derivatives_fused(&mut self, t: f64, y: &[f64], dydt: &mut [f64]) {
        self.derivatives_impl::<true>(t, y, dydt);
    }
}

impl<O: OrbitSource> RotationSystem<O> {
    /// Hamilton's equations at (t, y); `F` selects the fused vector field.
    #[inline(always)]
    fn derivatives_impl<const F: bool>(&mut self, t: f64, y: &[f64], dydt: &mut [f64]) {
        self.refresh(t);
        let state: &[f64; STATE_DIMENSION] = y
            .try_into()
            .expect("the rotation state has 6 components (see STATE_DIMENSION)");
        let (sin_phi, cos_phi) = self.phi_angle.sin_cos(state[0]);
        let (sin_r, cos_r) = self.r_angle.sin_cos(state[2]);
        let (sin_nt, cos_nt) = self.cached_spin_phase;
        // p = φ + n t.
        let angles = Angles {
            sin_p: sin_phi * cos_nt + cos_phi * sin_nt,
            cos_p: cos_phi * cos_nt - sin_phi * sin_nt,
            sin_r,
            cos_r,
        };
        let f = if F {
            self.model
                .vector_field_with_angles_fused(state, &self.cached_forcing, angles)
        } else {
            self.model
                .vector_field_with_angles(state, &self.cached_forcing, angles)
        };
        dydt[..STATE_DIMENSION].copy_from_slice(&f);
    }
}
