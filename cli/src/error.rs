//! The one error type of the `hfdem` library.

use std::path::PathBuf;

/// Everything that can go wrong in the `hfdem` library, with enough context
/// (file, line, element, field) for the user to fix the input.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// Invalid Weibull strength parameters or facet area.
    #[error("facet strength model: {0}")]
    Strength(#[from] hfdem_kernel::StrengthError),
    /// Invalid cohesive law parameters.
    #[error("cohesive law: {0}")]
    Law(#[from] hfdem_kernel::LawError),
    /// A command-line or scene value that is out of range.
    #[error("invalid value for `{field}`: {reason}")]
    InvalidValue {
        /// The option or scene field.
        field: String,
        /// What is wrong with it.
        reason: String,
    },
    /// A mesh that cannot be used: names the element (tet, node or facet)
    /// and what is wrong with it.
    #[error("mesh: {element}: {reason}")]
    Mesh {
        /// The element, node or facet concerned (0-based ids, or file tags).
        element: String,
        /// What is wrong with it.
        reason: String,
    },
    /// A mesh file that cannot be read: names the file and line.
    #[error("{path}:{line}: {reason}")]
    MeshFile {
        /// The file.
        path: PathBuf,
        /// The 1-based line number (0 if not known).
        line: usize,
        /// What is wrong.
        reason: String,
    },
    /// A scene file that cannot be used: names the file, line and field.
    #[error("{path}:{line}: {reason}")]
    SceneFile {
        /// The file.
        path: PathBuf,
        /// The 1-based line number (0 if not known).
        line: usize,
        /// What is wrong.
        reason: String,
    },
    /// The explicit loop went unstable or produced non-finite values; the
    /// run stopped before writing them.
    #[error("run unstable at step {step} (t = {time:.6e} s): {reason}")]
    Unstable {
        /// Step number.
        step: u64,
        /// Simulated time (s).
        time: f64,
        /// Diagnostic.
        reason: String,
    },
    /// A checkpoint that cannot be used: truncated, corrupt, of another
    /// format version or of another scene.
    #[error("checkpoint {path}: {reason}")]
    Checkpoint {
        /// The checkpoint file.
        path: PathBuf,
        /// What is wrong with it.
        reason: String,
    },
    /// Reading or writing a file failed.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
}

impl Error {
    /// Wraps an I/O error with the path it concerns.
    pub fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        Error::Io {
            path: path.into(),
            source,
        }
    }
}
