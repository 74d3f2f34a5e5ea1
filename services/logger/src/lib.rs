//! oberon-logger: the DataLogger and playback processes of OberonSuite
//! (thesis 5.6.2: "a system stethoscope" that writes every CMessage, and a
//! playback that re-sends them so that "to all other applications this
//! playback is indistinguishable from real life operation").
//!
//! It holds the two processes, apps on the framework ([`logger::Logger`]
//! and [`play::Playback`]), the playback engine with an injectable clock
//! and its commands, and the timeline that plays several logs as one. The file format is
//! `oberon-logfile`'s; this crate must not parse or lay out log records
//! itself, nor decode payloads.

mod log_files;
pub mod logger;
pub mod play;
pub mod playback;
mod receive;
pub mod timeline;

pub use oberon_logfile::LogError;
