//! Integrators that know nothing of Titan: a system of first-order ODEs `dy/dt = f(t, y)`
//! and constant-step Adams–Bashforth–Moulton.
//!
//! - [`Abm`]: constant-step Adams–Bashforth–Moulton in PECE form (order 10 by default),
//!   forward (`h > 0`) or backward (`h < 0`). "Plan once, step many": [`Abm::new`]
//!   derives the coefficients, fills the history with the self-starting
//!   [`gragg_bulirsch_stoer_step`], and every [`Abm::step`] after that is allocation-free
//!   and costs two evaluations of `f`, both at the new time `t + h`.
//! - [`coefficients`]: the Adams coefficients, derived exactly in rational arithmetic.

mod abm;
pub mod coefficients;
mod rational;
mod starter;

pub use abm::{Abm, AbmOptions};
pub use rational::Ratio;
pub use starter::{gragg_bulirsch_stoer_step, StarterOptions};

use thiserror::Error;

/// A system of first-order ordinary differential equations `dy/dt = f(t, y)`.
pub trait OdeSystem {
    /// Dimension of the state.
    fn dimension(&self) -> usize;
    /// Writes `f(t, y)` into `dydt`.
    fn derivatives(&mut self, t: f64, y: &[f64], dydt: &mut [f64]);
    /// [`OdeSystem::derivatives`], free to use fused multiply-adds (called by
    /// [`Abm::step_fused`](crate::ode::Abm::step_fused)). By default, the same.
    #[inline(always)]
    fn derivatives_fused(&mut self, t: f64, y: &[f64], dydt: &mut [f64]) {
        self.derivatives(t, y, dydt);
    }
}

/// Errors of the integrators (bad set-up; stepping itself cannot fail).
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum OdeError {
    /// The step is zero or not finite.
    #[error("integration step h must be finite and non-zero, got {h}")]
    InvalidStep { h: f64 },
    /// The start time is not finite.
    #[error("start time t0 must be finite, got {t0}")]
    InvalidStartTime { t0: f64 },
    /// The initial state does not have the system's dimension.
    #[error("initial state has {len} components, the system has dimension {dimension}")]
    DimensionMismatch { len: usize, dimension: usize },
    /// A component of the initial state is NaN or infinite.
    #[error("initial state component {index} is not finite ({value})")]
    NonFiniteState { index: usize, value: f64 },
    /// The requested order is outside the supported range.
    #[error("Adams order {order} is not supported (valid: {min}..={max})")]
    UnsupportedOrder {
        order: usize,
        min: usize,
        max: usize,
    },
    /// A starter option is out of range.
    #[error("invalid starter option {name} = {value}: {reason}")]
    InvalidStarterOption {
        name: &'static str,
        value: usize,
        reason: &'static str,
    },
    /// The derivatives became NaN or infinite while filling the history.
    #[error("derivative component {index} is not finite at t = {t} while starting")]
    NonFiniteDerivative { index: usize, t: f64 },
}
