//! What the sonar app is given (its back end and the mission's `[sonar]`)
//! and how a back end fails: the vocabulary that the app and every back
//! end share, so that neither imports the other.

use std::path::PathBuf;

use crate::capture::Protocol;
use crate::config::SonarConfig;
use crate::error::ConfigError;

/// Where the pings come from.
#[derive(Debug, Clone, PartialEq)]
pub enum Backend {
    /// Synthesised from SIM_WORLD and SIM_TRUTH.
    Sim {
        /// Noise seed of the synthesised echoes.
        seed: u64,
        /// Label an observation with the true target it came from (within
        /// this distance), as a simulation can; 0 leaves labels out.
        label_radius_m: f64,
    },
    /// A SeaNet head on a serial device.
    Serial { device: String, baud: u32 },
    /// A raw capture.
    File {
        path: PathBuf,
        playback: FilePlayback,
    },
}

/// The sonar app's settings.
#[derive(Debug, Clone)]
pub struct Settings {
    pub sonar: SonarConfig,
    pub backend: Backend,
}

/// Why a back end stopped. The framework puts the process name in front.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    #[error("bad setting sonar.{}: {}", .0.key, .0.reason)]
    Config(#[from] ConfigError),
    #[error("serial device {device}: {reason}")]
    Device { device: String, reason: String },
    #[error(
        "the head on {device} stopped answering: no {wanted} after sending {request} \
         {tries} times, {timeout_s} s apart"
    )]
    Silent {
        device: String,
        request: String,
        wanted: String,
        tries: u32,
        timeout_s: f64,
    },
    #[error("capture {path}: {reason}")]
    File { path: String, reason: String },
}

/// How a file is played.
#[derive(Debug, Clone, PartialEq)]
pub struct FilePlayback {
    pub protocol: Protocol,
    /// Pings per second; None: recorded spacing, or the mission's scan rate.
    pub rate: Option<f64>,
    /// Start again at the end of the file.
    pub repeat: bool,
}
