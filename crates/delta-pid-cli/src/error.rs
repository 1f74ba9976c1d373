//! The CLI's error type and its exit codes.
//!
//! Every variant keeps the error it came from as its [`std::error::Error::source`], and its one-line
//! message (what `main` prints on stderr) names what was wrong.

use std::path::PathBuf;

use crate::config::ConfigError;

/// Why a command failed.
#[derive(Debug, thiserror::Error)]
pub(crate) enum CliError {
    /// A value the user gave was rejected by the library (exit code 2).
    #[error("{0}")]
    Invalid(#[source] delta_pid::Error),
    /// A flag's value was rejected by the library (exit code 2); the message names the flag.
    #[error("{flag}: {source}")]
    Flag {
        /// The flag as written, e.g. `--kp`.
        flag: String,
        /// What the library reported.
        #[source]
        source: delta_pid::Error,
    },
    /// The configuration file cannot be read or used (exit code 2).
    #[error(transparent)]
    Config(Box<ConfigError>),
    /// The flags do not fit together (exit code 2).
    #[error("{0}")]
    Usage(String),
    /// The command failed while running (exit code 1).
    #[error("{0}")]
    Failed(#[source] delta_pid::Error),
    /// An output file or folder could not be written (exit code 1).
    #[error("{}: {source}", path.display())]
    Io {
        /// The file or folder.
        path: PathBuf,
        /// What the system reported.
        #[source]
        source: std::io::Error,
    },
    /// A figure could not be rendered (exit code 1).
    #[error("figure {}: {reason}", path.display())]
    Figure {
        /// The SVG file.
        path: PathBuf,
        /// What plotters reported.
        reason: String,
    },
    /// A size or the estimated work, memory or output is past a limit (exit code 2).
    #[error(transparent)]
    Limit(#[from] crate::limits::LimitError),
    /// Writing to stdout failed (exit code 1; a closed pipe is not an error, see `main`).
    #[error("stdout: {0}")]
    Stdout(#[source] std::io::Error),
    /// The uncertainty file of `montecarlo` cannot be read or used (exit code 2).
    #[error("uncertainty {}{}: {message}", path.display(), crate::config::location(field.as_deref(), *line))]
    Uncertainty {
        /// The file.
        path: PathBuf,
        /// The field at fault, where known.
        field: Option<String>,
        /// 1-based line, where known.
        line: Option<usize>,
        /// What was wrong, on one line.
        message: String,
    },
    /// The controllers file of `montecarlo --config` cannot be read or used (exit code 2).
    #[error("controllers {}{}: {message}", path.display(), crate::config::location(field.as_deref(), *line))]
    StudyFile {
        /// The file.
        path: PathBuf,
        /// The field at fault, where known (`controller[2].kp`).
        field: Option<String>,
        /// 1-based line, where known.
        line: Option<usize>,
        /// What was wrong, on one line.
        message: String,
    },
}

impl From<ConfigError> for CliError {
    fn from(e: ConfigError) -> Self {
        Self::Config(Box::new(e))
    }
}

impl CliError {
    /// Process exit code: 2 for bad input, 1 for a failure while running.
    pub(crate) fn exit_code(&self) -> u8 {
        match self {
            Self::Invalid(_)
            | Self::Flag { .. }
            | Self::Config(_)
            | Self::Usage(_)
            | Self::Limit(_)
            | Self::Uncertainty { .. }
            | Self::StudyFile { .. } => 2,
            Self::Failed(_) | Self::Io { .. } | Self::Figure { .. } | Self::Stdout(_) => 1,
        }
    }

    /// Bad input: a library error about a value the user gave.
    pub(crate) fn invalid(err: impl Into<delta_pid::Error>) -> Self {
        Self::Invalid(err.into())
    }

    /// A failure while running.
    pub(crate) fn failed(err: impl Into<delta_pid::Error>) -> Self {
        Self::Failed(err.into())
    }

    /// An I/O error on `path`.
    pub(crate) fn io(path: impl Into<PathBuf>) -> impl FnOnce(std::io::Error) -> Self {
        let path = path.into();
        move |source| Self::Io { path, source }
    }
}

#[cfg(test)]
mod tests {
    use std::error::Error as _;

    use super::*;

    #[test]
    fn errors_keep_their_source_and_exit_code() {
        let lib = delta_pid::Error::from(
            delta_pid::controllers::StandardPid::new(-1.0, 1.0, 1.0, 0.1).unwrap_err(),
        );
        let msg = lib.to_string();
        let e = CliError::invalid(lib);
        assert_eq!(e.exit_code(), 2);
        assert_eq!(e.to_string(), msg);
        assert!(
            e.source()
                .and_then(|s| s.downcast_ref::<delta_pid::Error>())
                .is_some()
        );
        let e = CliError::io("/x")(std::io::Error::other("disk full"));
        assert_eq!(e.exit_code(), 1);
        assert_eq!(e.to_string(), "/x: disk full");
        assert!(e.source().is_some());
    }
}
