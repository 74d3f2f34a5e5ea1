//! oberon-logfile: the OberonSuite log format on disk (MCAP).
//!
//! It holds the format's constants and metadata ([`format`]), the gap
//! records of lost frames ([`gap`]), the writer (with its own chunk path:
//! record layout and a compressing thread),
//! a reader that survives crashes and damage, the record checks that run
//! before the mcap crate parses anything, the summary index, `info`,
//! export, import and recovery, and include/exclude selections.
//! It depends on the wire crate alone: no runtime, no transport, so file
//! tools and fuzzers use it as they are. It must not decode payloads except
//! through `oberon_protocol::payloads`, and never names the wire encoding:
//! frames are stored as received.

mod encode;
pub mod export;
pub mod filter;
pub mod format;
pub mod gap;
pub mod import;
pub mod index;
pub mod info;
mod lz4_frame;
pub mod reader;
pub mod records;
pub mod recover;
mod sink;
pub mod writer;

use std::path::Path;

pub use filter::Selection;
pub use gap::{Gap, SourceGap};
pub use reader::{LogReader, LogRecord, Problem};
pub use writer::{Compression, LogWriter, WriteStats, WriterOptions};

/// Everything that can go wrong with a log file; each names the file or
/// the line.
#[derive(Debug, thiserror::Error)]
pub enum LogError {
    #[error("{what} log file {path}: {reason}")]
    Io {
        path: String,
        what: &'static str,
        reason: String,
    },
    #[error("{path} is not an OberonSuite log: {reason}")]
    NotLog { path: String, reason: String },
    #[error("log {path} stopped after an earlier write error")]
    Failed { path: String },
    #[error("frame cannot be logged: {reason}")]
    BadFrame { reason: String },
    #[error("bad glob {glob:?}")]
    BadGlob { glob: String },
    #[error("{file}:{line}: {reason}")]
    BadLine {
        file: String,
        line: usize,
        reason: String,
    },
    #[error("cannot write the output")]
    Output {
        /// Its kind tells a closed pipe (`log cat | head`) from a failure.
        #[source]
        source: std::io::Error,
    },
}

impl LogError {
    pub fn io(path: &Path, what: &'static str, e: std::io::Error) -> LogError {
        LogError::Io {
            path: path.display().to_string(),
            what,
            reason: e.to_string(),
        }
    }

    pub fn mcap(path: &Path, what: &'static str, e: mcap::McapError) -> LogError {
        // The mcap error's text hides its cause ("No space left on device").
        let mut reason = e.to_string();
        let mut cause = std::error::Error::source(&e);
        while let Some(c) = cause {
            reason = format!("{reason}: {c}");
            cause = c.source();
        }
        LogError::Io {
            path: path.display().to_string(),
            what,
            reason,
        }
    }

    /// Fills in the file name of a reader error.
    pub fn in_file(self, path: &Path) -> LogError {
        match self {
            LogError::NotLog { reason, .. } => LogError::NotLog {
                path: path.display().to_string(),
                reason,
            },
            other => other,
        }
    }
}
