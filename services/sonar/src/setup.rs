//! What the `oberon sonar` process is given (its back end, settings and bus
//! options) and how it fails: the vocabulary that the process and every
//! back end share, so that neither imports the other.

use std::path::PathBuf;

use oberon_client::{ConnectError, Options, PublishError};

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

/// How the sonar process runs.
#[derive(Debug, Clone)]
pub struct Config {
    pub comms: Options,
    /// Mission seconds per wall-clock second.
    pub time_scale: f64,
    pub sonar: SonarConfig,
    pub backend: Backend,
}

#[derive(Debug, thiserror::Error)]
pub enum Error {
    #[error(transparent)]
    Connect(#[from] ConnectError),
    #[error(transparent)]
    Publish(#[from] PublishError),
    #[error("sonar: bad setting sonar.{}: {}", .0.key, .0.reason)]
    Config(#[from] ConfigError),
    #[error("sonar: serial device {device}: {reason}")]
    Device { device: String, reason: String },
    #[error(
        "sonar: the head on {device} stopped answering: no {wanted} after sending {request} \
         {tries} times, {timeout_s} s apart"
    )]
    Silent {
        device: String,
        request: String,
        wanted: String,
        tries: u32,
        timeout_s: f64,
    },
    #[error("sonar: capture {path}: {reason}")]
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
