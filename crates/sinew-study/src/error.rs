//! Errors of study files, overrides and tables.

use std::path::PathBuf;

/// Why a study could not be loaded, resolved or tabulated. Messages have the
/// form `FILE:LINE: FIELD: expected …, found …`.
#[derive(Debug, thiserror::Error)]
pub enum StudyError {
    /// A file could not be read or written.
    #[error("{}: {source}", file.display())]
    Io {
        /// The file.
        file: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// The study file (or a file it names) is not what it should be.
    #[error("{}{}: {field}: expected {expected}, found {found}", file.display(), line.map(|l| format!(":{l}")).unwrap_or_default())]
    Invalid {
        /// The file.
        file: PathBuf,
        /// 1-based line, when known.
        line: Option<usize>,
        /// The field (`parameters[1].path`, …).
        field: String,
        /// What was expected.
        expected: String,
        /// What was found.
        found: String,
    },
    /// A results table could not be written or read.
    #[error("{}: {message}", file.display())]
    Table {
        /// The table file.
        file: PathBuf,
        /// What went wrong.
        message: String,
    },
}

impl StudyError {
    /// An [`StudyError::Invalid`].
    pub fn invalid(file: impl Into<PathBuf>, line: Option<usize>, field: impl Into<String>, expected: impl Into<String>, found: impl Into<String>) -> Self {
        StudyError::Invalid { file: file.into(), line, field: field.into(), expected: expected.into(), found: found.into() }
    }

    /// An [`StudyError::Io`].
    pub fn io(file: impl Into<PathBuf>, source: std::io::Error) -> Self {
        StudyError::Io { file: file.into(), source }
    }

    /// The line of the study file the error is about, if any.
    pub fn line(&self) -> Option<usize> {
        match self {
            StudyError::Invalid { line, .. } => *line,
            _ => None,
        }
    }
}
