//! The library's error type. Every variant says what was wrong, where it was
//! (file and line, or the key path in a spec) and the offending value.

use std::path::Path;

/// A result with the library's error.
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// Everything that can go wrong in phevsim.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A file could not be read or written.
    #[error("{path}: {action}: {source}")]
    Io {
        path: String,
        action: &'static str,
        #[source]
        source: std::io::Error,
    },
    /// A text input is malformed at a given line (1-based).
    #[error("{path}:{line}: {message}")]
    Parse { path: String, line: usize, message: String },
    /// A text input is malformed as a whole (no line to point at).
    #[error("{path}: {message}")]
    Format { path: String, message: String },
    /// A parameter broke a validation rule: `key = value: rule`.
    #[error("{key} = {value}: {rule}")]
    Invalid { key: String, value: String, rule: String },
    /// An error inside a named file (a spec or scenario).
    #[error("{path}: {source}")]
    InFile {
        path: String,
        #[source]
        source: Box<Error>,
    },
    /// A name that is neither a built-in nor an existing file.
    #[error("unknown {what} `{name}`: not a built-in ({known}) and no such file")]
    UnknownName { what: &'static str, name: String, known: String },
    /// The output directory exists and is not empty.
    #[error("{path}: output directory is not empty (use --force to write into it)")]
    OutputNotEmpty { path: String },
    /// Another run holds the output directory.
    #[error("{path}: another phevsim run is writing this output directory")]
    OutputBusy { path: String },
    /// The integrator failed; carries the time and the state vector.
    #[error("solver failed at t = {time_s} s: {message}; state = {state:?}")]
    Solver { time_s: f64, message: String, state: Vec<f64> },
    /// A scenario ran but could not produce what it promised.
    #[error("scenario {scenario}: {message}")]
    Scenario { scenario: String, message: String },
    /// A figure could not be drawn.
    #[error("plot {path}: {message}")]
    Plot { path: String, message: String },
}

impl Error {
    /// An I/O error on `path`.
    pub fn io(path: &Path, action: &'static str, source: std::io::Error) -> Self {
        Error::Io { path: path.display().to_string(), action, source }
    }

    /// A validation error.
    pub fn invalid(key: impl Into<String>, value: impl ToString, rule: impl Into<String>) -> Self {
        Error::Invalid { key: key.into(), value: value.to_string(), rule: rule.into() }
    }

    /// Wraps this error with the file it came from.
    pub fn in_file(self, path: &Path) -> Self {
        Error::InFile { path: path.display().to_string(), source: Box::new(self) }
    }

    /// True when the error is the user's input (a file, a spec, a name, an
    /// option), false for internal failures such as a solver breakdown.
    pub fn is_input_error(&self) -> bool {
        match self {
            Error::Io { .. }
            | Error::Parse { .. }
            | Error::Format { .. }
            | Error::Invalid { .. }
            | Error::UnknownName { .. }
            | Error::OutputNotEmpty { .. }
            | Error::OutputBusy { .. } => true,
            Error::InFile { source, .. } => source.is_input_error(),
            Error::Solver { .. } | Error::Scenario { .. } | Error::Plot { .. } => false,
        }
    }
}
