//! Errors are values: every failure a user can cause names the field and the value.

use std::fmt;

/// Every error sandfish reports. Variants name what went wrong so the message can say which
/// field, file or particle is at fault.
#[derive(Debug, Clone, PartialEq)]
pub enum SandfishError {
    /// An input value outside its allowed range: `field` is a dotted path (`materials.soil.poisson_ratio`).
    InvalidParameter {
        field: String,
        value: String,
        allowed: String,
    },
    /// A file that could not be read, parsed or written.
    Io { path: String, message: String },
    /// A data file whose contents are malformed (a bad CSV row, a degenerate STL face, ...).
    Format { path: String, message: String },
    /// A simulation that had to stop (NaN, runaway overlap, ...), with a diagnostic.
    Simulation { message: String },
    /// A numerical method that could not produce an answer (singular design, no root, ...).
    Numerical { message: String },
}

impl SandfishError {
    /// Shorthand for [`SandfishError::InvalidParameter`].
    pub fn invalid(
        field: impl Into<String>,
        value: impl fmt::Display,
        allowed: impl Into<String>,
    ) -> Self {
        SandfishError::InvalidParameter {
            field: field.into(),
            value: value.to_string(),
            allowed: allowed.into(),
        }
    }

    /// Shorthand for [`SandfishError::Io`] from a `std::io::Error`.
    pub fn io(path: impl AsRef<std::path::Path>, err: impl fmt::Display) -> Self {
        SandfishError::Io {
            path: path.as_ref().display().to_string(),
            message: err.to_string(),
        }
    }
}

impl fmt::Display for SandfishError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SandfishError::InvalidParameter {
                field,
                value,
                allowed,
            } => {
                write!(
                    f,
                    "invalid value for `{field}`: {value} (allowed: {allowed})"
                )
            }
            SandfishError::Io { path, message } => write!(f, "{path}: {message}"),
            SandfishError::Format { path, message } => write!(f, "{path}: {message}"),
            SandfishError::Simulation { message } => write!(f, "simulation stopped: {message}"),
            SandfishError::Numerical { message } => write!(f, "numerical failure: {message}"),
        }
    }
}

impl std::error::Error for SandfishError {}

/// Result alias used throughout the crate.
pub type Result<T> = std::result::Result<T, SandfishError>;
