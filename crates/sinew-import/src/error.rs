//! [`ImportError`]: why an `.osim` model could not be translated.

use std::fmt;
use std::path::PathBuf;

use thiserror::Error;

/// An element that has no translation into a sinew model.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Refusal {
    /// 1-based line of the element in the `.osim` file.
    pub line: u32,
    /// Element path from the document root.
    pub path: String,
    /// Why it cannot be translated, and what sinew supports instead.
    pub reason: String,
}

/// Everything that stops an import. `Display` names the file, the line, the
/// element path and what was expected and found.
#[derive(Debug, Error)]
pub enum ImportError {
    /// The `.osim` file could not be read or is invalid (`sinew-osim`'s error).
    #[error(transparent)]
    Osim(#[from] sinew_osim::OsimError),
    /// The model's structure cannot be expressed at all (a closed loop, a
    /// reversed joint, a transform axis of several coordinates, …).
    #[error("{}:{line}: {path}: expected {expected}, found {found}", file.display())]
    Element {
        /// The `.osim` file.
        file: PathBuf,
        /// 1-based line.
        line: u32,
        /// Element path.
        path: String,
        /// What a sinew model can express.
        expected: String,
        /// What the file has.
        found: String,
    },
    /// Elements sinew does not model; importing with `allow_partial` leaves
    /// them out and lists them.
    #[error("{}", Untranslatable(file, items))]
    Untranslatable {
        /// The `.osim` file.
        file: PathBuf,
        /// Every element that has no translation, in document order.
        items: Vec<Refusal>,
    },
    /// The overlay file is invalid.
    #[error("{}:{}: {field}: expected {expected}, found {found}", file.display(), line.map_or_else(|| "?".to_string(), |l| l.to_string()))]
    Overlay {
        /// The overlay file.
        file: PathBuf,
        /// 1-based line, when known.
        line: Option<u32>,
        /// Field path in the overlay.
        field: String,
        /// What was expected.
        expected: String,
        /// What was found.
        found: String,
    },
}

struct Untranslatable<'a>(&'a PathBuf, &'a [Refusal]);

impl fmt::Display for Untranslatable<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let n = self.1.len();
        write!(
            f,
            "{} element{} of {} cannot be translated into a sinew model (import with --allow-partial to leave {} out and list {} in the model's README and `import.left_out`):",
            n,
            if n == 1 { "" } else { "s" },
            self.0.display(),
            if n == 1 { "it" } else { "them" },
            if n == 1 { "it" } else { "them" }
        )?;
        for r in self.1 {
            write!(f, "\n  {}:{}: {}: {}", self.0.display(), r.line, r.path, r.reason)?;
        }
        Ok(())
    }
}
