//! Engine errors as Python exceptions: every one a `ValueError`, carrying the engine's
//! one-line message.

use pyo3::create_exception;
use pyo3::exceptions::PyValueError;
use pyo3::PyErr;

create_exception!(
    naff_rs,
    NaffError,
    PyValueError,
    "An error of the NAFF engine (a ValueError): the message says what was wrong and where."
);
create_exception!(
    naff_rs,
    InvalidSeriesError,
    NaffError,
    "The series cannot be analysed: too short, a sample not finite, a bad time step, a \
     window longer than the data."
);
create_exception!(
    naff_rs,
    InvalidOptionError,
    NaffError,
    "An option is out of its valid range (or more terms than the data support)."
);
create_exception!(
    naff_rs,
    AliasError,
    NaffError,
    "The two decompositions given to the alias recovery are inconsistent."
);
create_exception!(
    naff_rs,
    ModesError,
    NaffError,
    "A proper-mode set or an identification request is unusable."
);

/// The Python exception of an engine error, with `context` (such as "row 3") in front.
pub fn to_py(error: &naff::Error, context: Option<&str>) -> PyErr {
    use naff::Error as E;
    let message = match context {
        Some(c) => format!("{c}: {error}"),
        None => error.to_string(),
    };
    match error {
        E::SeriesTooShort { .. }
        | E::NonFinite { .. }
        | E::InvalidTimeStep { .. }
        | E::WindowTooLong { .. }
        | E::LengthMismatch { .. } => InvalidSeriesError::new_err(message),
        E::InvalidOption { .. }
        | E::TooManyTerms { .. }
        | E::NonFiniteParameter { .. }
        | E::PhaseOriginTooFar { .. } => InvalidOptionError::new_err(message),
        E::Alias { .. } => AliasError::new_err(message),
        E::Modes { .. } => ModesError::new_err(message),
        _ => NaffError::new_err(message),
    }
}

/// An invalid argument caught before the engine sees it.
pub fn invalid_option(message: impl Into<String>) -> PyErr {
    InvalidOptionError::new_err(message.into())
}

/// An input array the engine cannot take (wrong shape, mismatched lengths).
pub fn invalid_series(message: impl Into<String>) -> PyErr {
    InvalidSeriesError::new_err(message.into())
}

/// A panic inside the engine, caught before it crosses into Python: a bug, reported as a
/// `NaffError` rather than pyo3's `PanicException` (a `BaseException` that `except
/// Exception` does not catch).
pub fn internal(payload: Box<dyn std::any::Any + Send>) -> PyErr {
    let what = payload
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic".to_string());
    NaffError::new_err(format!(
        "internal error in the NAFF engine (please report it): {what}"
    ))
}
