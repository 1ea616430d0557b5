//! The crate's one error type.

use std::path::PathBuf;

/// What can go wrong while drawing or writing pictures.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum VizError {
    /// The output folder cannot be created or written.
    #[error("cannot write output folder {path}: {source}")]
    Output {
        /// The output folder the user named.
        path: PathBuf,
        /// The underlying I/O error.
        source: std::io::Error,
    },
    /// The output folder's name is taken by something that is not a folder.
    #[error("cannot write output folder {path}: it exists and is not a folder")]
    NotAFolder {
        /// The output folder the user named.
        path: PathBuf,
    },
    /// A PNG could not be encoded.
    #[error("cannot write {path}: {message}")]
    Encode {
        /// The file.
        path: PathBuf,
        /// The encoder's message.
        message: String,
    },
    /// A file name given to an output folder is not a plain file name.
    #[error("'{name}' is not a plain file name")]
    FileName {
        /// The name.
        name: String,
    },
    /// A camera index beyond the checker's (or the scene's) cameras.
    #[error("camera index {index}: there are {cameras} cameras")]
    CameraIndex {
        /// The index given.
        index: usize,
        /// How many cameras there are.
        cameras: usize,
    },
    /// plotters failed to draw a chart.
    #[error("plot '{what}': {message}")]
    Plot {
        /// Which chart.
        what: String,
        /// plotters' message.
        message: String,
    },
    /// The checker refused a query (wrong camera index, configuration, frame size, ...).
    #[error(transparent)]
    Checker(#[from] argus_checker::CheckerError),
}

/// Result with [`VizError`].
pub type Result<T, E = VizError> = std::result::Result<T, E>;
