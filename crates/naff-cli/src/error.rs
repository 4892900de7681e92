//! The binary's error: one line of text and an exit code.

use std::fmt;

/// What went wrong, for the exit code.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// Bad options or arguments: exit code 2.
    Usage,
    /// Bad data or a failed computation: exit code 1.
    Data,
    /// The reader of our output went away: exit code 0, silently.
    BrokenPipe,
}

/// A one-line error message with its kind.
#[derive(Debug)]
pub struct CliError {
    pub kind: Kind,
    pub message: String,
}

impl CliError {
    /// A usage error (exit code 2).
    pub fn usage(message: impl Into<String>) -> Self {
        Self {
            kind: Kind::Usage,
            message: message.into(),
        }
    }
    /// A data error (exit code 1).
    pub fn data(message: impl Into<String>) -> Self {
        Self {
            kind: Kind::Data,
            message: message.into(),
        }
    }
    pub fn is_broken_pipe(&self) -> bool {
        self.kind == Kind::BrokenPipe
    }
    pub fn exit_code(&self) -> i32 {
        match self.kind {
            Kind::Usage => 2,
            Kind::Data => 1,
            Kind::BrokenPipe => 0,
        }
    }
}

impl fmt::Display for CliError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

impl From<naff::Error> for CliError {
    fn from(e: naff::Error) -> Self {
        match e {
            naff::Error::InvalidOption { .. } => CliError::usage(e.to_string()),
            _ => CliError::data(e.to_string()),
        }
    }
}

impl From<std::io::Error> for CliError {
    fn from(e: std::io::Error) -> Self {
        if e.kind() == std::io::ErrorKind::BrokenPipe {
            Self {
                kind: Kind::BrokenPipe,
                message: String::new(),
            }
        } else {
            CliError::data(e.to_string())
        }
    }
}

impl From<naff_io::IoError> for CliError {
    fn from(e: naff_io::IoError) -> Self {
        match e {
            e if e.is_broken_pipe() => Self {
                kind: Kind::BrokenPipe,
                message: String::new(),
            },
            // The file is fine; the argument names a column it does not have.
            e @ naff_io::IoError::UnknownColumn { .. } => CliError::usage(e.to_string()),
            e => CliError::data(e.to_string()),
        }
    }
}

impl From<naff_plot::PlotError> for CliError {
    fn from(e: naff_plot::PlotError) -> Self {
        match e {
            e @ naff_plot::PlotError::InvalidSize { .. } => CliError::usage(e.to_string()),
            e => CliError::data(e.to_string()),
        }
    }
}
