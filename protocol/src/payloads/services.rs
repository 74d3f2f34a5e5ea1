//! Payloads of the support services: VSI, logger, playback, and generic records.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

/// Ask the VSI for the latest value of a variable (a message name).
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct VsiQuery {
    pub variable: String,
}

/// The VSI's answer, sent point to point to the asker.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct VsiReply {
    pub variable: String,
    pub found: bool,
    /// The principal scalar of the value (heading, depth, rate...), NaN when none.
    pub value: f64,
    pub sigma: f64,
    /// Header stamp of the stored message, ns since the epoch.
    pub stamp: u64,
    /// Seconds since the VSI received it.
    pub age: f64,
    pub source: String,
    pub schema: u32,
    /// The stored payload, undecoded, for types without a principal scalar.
    pub payload: Vec<u8>,
}

#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct LoggerStatus {
    pub file: String,
    pub messages: u64,
    pub bytes: u64,
    pub drops: u64,
    /// Empty while writing works; else the write error (disk full...) that
    /// stopped the logger.
    pub error: String,
}

#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct PlaybackStatus {
    pub file: String,
    pub position_s: f64,
    pub duration_s: f64,
    pub rate: f64,
    pub paused: bool,
    pub sent: u64,
}

/// What `oberon pub` sends for a name it does not know.
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct KeyValues {
    pub fields: BTreeMap<String, String>,
}
