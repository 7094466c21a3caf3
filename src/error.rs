//! Errors: misuse of the library or bad input. Results such as "the target escapes" are
//! outcomes, not errors, and live with the computation that produces them.

use std::fmt;

/// Convenient alias used throughout the crate.
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// Everything that can go wrong when vigil is used with bad input, or when a numerical
/// back end fails to produce a trustworthy answer.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A numeric parameter broke one of the engine's rules (Vo > Vt > 0, Lss > 0, finite
    /// numbers, N ≥ 1, ...). `name` is the parameter's name as the command line spells it
    /// (without the leading `--`), so the CLI can point at the flag.
    #[error("{name} {rule} (got {value})")]
    InvalidParameter {
        /// Parameter name, e.g. `vo`.
        name: String,
        /// The rule that was broken, phrased to follow the name: "must be greater than vt".
        rule: String,
        /// The offending value(s), already formatted.
        value: String,
    },

    /// A problem file is malformed or breaks a validation rule.
    #[error("{location}: {message}")]
    Problem {
        /// File, line and field the message is about.
        location: Location,
        /// What is wrong.
        message: String,
    },

    /// The conic solver stopped with a status that is neither a solution nor a proof of
    /// infeasibility; no number is derived from such a run.
    #[error("conic solver failed ({context}): status {status}")]
    Solver {
        /// Clarabel's status, as it names it (`MaxIterations`, `NumericalError`, ...).
        status: String,
        /// Which programme was being solved.
        context: String,
    },

    /// A computed result failed its own a-posteriori verification (for example a repaired
    /// schedule that still breaks a constraint). This is a bug or a numerically hopeless
    /// instance; it is reported rather than turned into a number.
    #[error("verification failed: {0}")]
    Verification(String),

    /// A feature that this build does not include was requested.
    #[error("{0}")]
    Unsupported(String),

    /// Reading or writing a file failed.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// The underlying error.
        source: std::io::Error,
    },
}

impl Error {
    /// Shorthand for [`Error::InvalidParameter`].
    pub fn invalid(
        name: impl Into<String>,
        rule: impl Into<String>,
        value: impl fmt::Display,
    ) -> Self {
        Error::InvalidParameter {
            name: name.into(),
            rule: rule.into(),
            value: value.to_string(),
        }
    }

    /// True when the error is the caller's fault (bad input), as opposed to a failure of the
    /// machinery. The CLI maps the first kind to exit status 2 and the second to 1.
    pub fn is_input_error(&self) -> bool {
        matches!(
            self,
            Error::InvalidParameter { .. } | Error::Problem { .. } | Error::Unsupported(_)
        )
    }
}

/// Where in a problem file a message applies.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Location {
    /// The file's path as given.
    pub file: String,
    /// 1-based line, when known.
    pub line: Option<usize>,
    /// Dotted field path, e.g. `obstacles[1].vertices`, when known.
    pub field: Option<String>,
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.file)?;
        if let Some(line) = self.line {
            write!(f, ":{line}")?;
        }
        if let Some(field) = &self.field {
            write!(f, ": field `{field}`")?;
        }
        Ok(())
    }
}

/// Checks that `value` is a finite number.
///
/// # Errors
/// [`Error::InvalidParameter`] naming `name` when `value` is NaN or infinite.
pub fn require_finite(name: &str, value: f64) -> Result<f64> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(Error::invalid(name, "must be a finite number", value))
    }
}
