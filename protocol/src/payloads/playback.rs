//! Payloads of playback: its progress, its clock, and the commands that
//! steer it over the bus.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// Playback's progress.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct PlaybackStatus {
    /// The log being played.
    pub file: String,
    /// Log time played so far.
    #[schemars(extend("unit" = "s"))]
    pub position_s: f64,
    /// Log time of the whole selection.
    #[schemars(extend("unit" = "s"))]
    pub duration_s: f64,
    /// Speed relative to the recording (0: as fast as possible).
    #[schemars(extend("unit" = "1"))]
    pub rate: f64,
    /// Whether playback is paused.
    pub paused: bool,
    /// Messages sent so far.
    pub sent: u64,
}

/// What a PLAYBACK_CONTROL asks playback to do.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum PlaybackCommand {
    /// Stop sending until resumed; the log's clock stops too.
    Pause,
    /// Go on from where it paused.
    Resume,
    /// Jump to `value` seconds from the log's start.
    Seek,
    /// Jump by `value` seconds (negative: back) from the position.
    SeekBy,
    /// Play at `value` times the recorded speed (0: as fast as possible).
    Rate,
    /// While paused, send the next message and stay paused.
    Step,
}

/// Steers a running `oberon play`, as its keys do.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct PlaybackControl {
    /// The playback process to steer; empty for every one.
    pub target: String,
    /// What to do.
    pub command: PlaybackCommand,
    /// The command's argument: seconds for `seek` and `seek_by`, the
    /// speed for `rate`; ignored by the others.
    pub value: f64,
}

/// The log's time during playback, published at a fixed rate with
/// `oberon play --clock`, so that apps under replay can run on log time.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct PlaybackClock {
    /// The log's time now: its receive time at the logger, since the UNIX
    /// epoch, advancing at `rate` between messages.
    #[schemars(extend("unit" = "ns"))]
    pub log_time: u64,
    /// Speed relative to the recording (0: as fast as possible).
    #[schemars(extend("unit" = "1"))]
    pub rate: f64,
    /// Whether playback is paused (the log's time stands still).
    pub paused: bool,
}
