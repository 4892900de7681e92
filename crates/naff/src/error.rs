//! Structured errors of the engine. Every variant carries the offending values, so the
//! binary can print one line that says what was wrong and where.

use thiserror::Error;

/// Errors raised by the engine (series validation, planning and decomposition).
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum Error {
    /// The series is shorter than the engine can analyse.
    #[error("series too short: {len} samples, at least {min} are needed")]
    SeriesTooShort { len: usize, min: usize },
    /// A sample is NaN or infinite.
    #[error("sample {index} is not finite ({value})")]
    NonFinite { index: usize, value: String },
    /// The time step is zero, negative or not finite.
    #[error("time step dt must be finite and > 0, got {dt}")]
    InvalidTimeStep { dt: f64 },
    /// The time of the first sample (or a phase origin) is not finite.
    #[error("{name} must be finite, got {value}")]
    NonFiniteParameter { name: &'static str, value: f64 },
    /// A builder option is out of its valid range.
    #[error("invalid option {name} = {value}: {reason}")]
    InvalidOption {
        name: &'static str,
        value: String,
        reason: &'static str,
    },
    /// The phase origin is so many time steps from the first sample that the count
    /// overflows: phases there mean nothing.
    #[error("the phase origin t = {origin:e} is too far from t0 = {t0:e} in steps of dt = {dt:e}")]
    PhaseOriginTooFar { origin: f64, t0: f64, dt: f64 },
    /// The window of this order spans more samples than the series has.
    #[error("a window of order {order} needs at least {min} samples, the series has {len}")]
    WindowTooLong { order: u32, len: usize, min: usize },
    /// More terms were requested than the data can support.
    #[error("{requested} terms requested, but {len} samples support at most {max}")]
    TooManyTerms {
        requested: usize,
        len: usize,
        max: usize,
    },
    /// The plan was made for another length.
    #[error("the plan was built for {planned} samples, the series has {len}")]
    LengthMismatch { planned: usize, len: usize },
    /// Two decompositions handed to the alias recovery are inconsistent.
    #[error("alias recovery: {reason}")]
    Alias { reason: String },
    /// A proper-mode set is unusable.
    #[error("proper modes: {reason}")]
    Modes { reason: String },
}

/// Shorthand for results of this crate's engine.
pub type Result<T, E = Error> = std::result::Result<T, E>;
