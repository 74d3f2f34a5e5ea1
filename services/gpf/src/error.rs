//! The crate's error type.

use std::path::PathBuf;

use crate::id::LandmarkId;

/// Every failure the mapper can report. None of them is a panic.
#[derive(Debug, thiserror::Error)]
pub enum GpfError {
    /// A line of a dataset file could not be parsed.
    #[error("{}:{line}: {msg}", file.display())]
    Parse {
        /// The file.
        file: PathBuf,
        /// 1-based line number.
        line: usize,
        /// What was wrong.
        msg: String,
    },
    /// A dataset file could not be read.
    #[error("cannot read {}: {source}", file.display())]
    Io {
        /// The file.
        file: PathBuf,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
    /// An observation with non-finite or out-of-range values.
    #[error("invalid observation: {0}")]
    InvalidObservation(String),
    /// A configuration value out of range.
    #[error("invalid configuration: {0}")]
    Config(String),
    /// A constraint or seed names a landmark that is not in the (sub-)map.
    #[error("landmark {0} is not in the map")]
    UnknownLandmark(LandmarkId),
    /// Two landmarks are in different components of the map network.
    #[error("landmarks {0} and {1} are not connected in the map network")]
    NotConnected(LandmarkId, LandmarkId),
    /// A matrix that must be positive definite was not.
    #[error("numerical failure: {0}")]
    Numerical(String),
}
