//! Errors of the rotation model and its runs. Each variant carries the offending values.

use thiserror::Error;

/// What went wrong in a rotation run or analysis.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum RotationError {
    /// A setting is out of its valid range.
    #[error("invalid setting {name} = {value}: {reason}")]
    InvalidSetting {
        name: &'static str,
        value: String,
        reason: &'static str,
    },
    /// The integration produced a non-finite state.
    #[error("non-finite state at step {step} (t = {t_years} yr), component {component}")]
    NonFinite {
        step: u64,
        t_years: f64,
        component: usize,
    },
    /// Newton's method for the periodic orbit did not converge.
    #[error("periodic orbit: no convergence after {iterations} Newton iterations (residual {residual:e})")]
    NoConvergence { iterations: usize, residual: f64 },
    /// The monodromy matrix does not have three elliptic pairs of multipliers.
    #[error("monodromy: {reason}")]
    Monodromy { reason: String },
    /// The integrator refused its set-up.
    #[error("integrator: {0}")]
    Ode(#[from] crate::ode::OdeError),
    /// Writing or reading the output failed.
    #[error("{path}: {message}")]
    Io { path: String, message: String },
    /// A samples file is malformed.
    #[error("{path}: row {row}, column {column}: {message}")]
    BadSamples {
        path: String,
        row: usize,
        column: String,
        message: String,
    },
}
