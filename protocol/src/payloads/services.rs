//! Payloads of the support services: VSI, logger, and generic records.

use std::collections::BTreeMap;

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// Ask the VSI for the latest value of a variable (a message name).
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct VsiQuery {
    /// The message name whose latest value is wanted.
    pub variable: String,
}

/// The VSI's answer, sent point to point to the asker.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct VsiReply {
    /// The message name asked for.
    pub variable: String,
    /// Whether the VSI has seen it.
    pub found: bool,
    /// The principal scalar of the value (heading, depth, rate...), in the
    /// message's own unit; NaN (null in JSON) when it has none.
    #[schemars(extend("type" = ["number", "null"]))]
    pub value: f64,
    /// Standard deviation of `value`, when the message carries one; else 0.
    pub sigma: f64,
    /// Header stamp of the stored message, since the UNIX epoch.
    #[schemars(extend("unit" = "ns"))]
    pub stamp: u64,
    /// Time since the VSI received it.
    #[schemars(extend("unit" = "s"))]
    pub age: f64,
    /// The process that published it.
    pub source: String,
    /// Schema id of the stored payload.
    pub schema: u32,
    /// The stored payload, undecoded, for types without a principal scalar.
    pub payload: Vec<u8>,
}

/// The logger's state.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct LoggerStatus {
    /// The log file being written.
    pub file: String,
    /// Messages written so far.
    pub messages: u64,
    /// Bytes written so far.
    #[schemars(extend("unit" = "B"))]
    pub bytes: u64,
    /// Messages the hub dropped for the logger (discarded when it closed
    /// the logger's link included).
    pub drops: u64,
    /// Empty while writing works; else the write error (disk full...) that
    /// stopped the logger.
    pub error: String,
    /// Times the link to the hub broke (a gap record each in the log).
    /// New in version 2.
    pub gaps: u64,
    /// Frames lost in those gaps, once each gap's record is written.
    /// New in version 2.
    pub lost: u64,
}

/// `LoggerStatus` as version 1 laid it out (no gap counts): never
/// published any more, known so that logs recorded before version 2 still
/// decode.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct LoggerStatusV1 {
    /// The log file being written.
    pub file: String,
    /// Messages written so far.
    pub messages: u64,
    /// Bytes written so far.
    #[schemars(extend("unit" = "B"))]
    pub bytes: u64,
    /// Messages the hub dropped for the logger.
    pub drops: u64,
    /// Empty while writing works; else the write error that stopped it.
    pub error: String,
}

impl From<LoggerStatusV1> for LoggerStatus {
    /// Version 1 counted no gaps: 0.
    fn from(v1: LoggerStatusV1) -> LoggerStatus {
        LoggerStatus {
            file: v1.file,
            messages: v1.messages,
            bytes: v1.bytes,
            drops: v1.drops,
            error: v1.error,
            gaps: 0,
            lost: 0,
        }
    }
}

/// What `oberon pub --raw` sends for a name outside the catalogue.
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct KeyValues {
    /// FIELD=VALUE pairs as given, values as text.
    pub fields: BTreeMap<String, String>,
}

/// Every process's health, from the App framework once a second.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct AppStatus {
    /// Time since the app started.
    #[schemars(extend("unit" = "s"))]
    pub uptime: f64,
    /// Ticks handled per second over the last report (all the app's ticks).
    #[schemars(extend("unit" = "Hz"))]
    pub tick_rate: f64,
    /// Ticks it asked for per second (the sum of its tick rates).
    #[schemars(extend("unit" = "Hz"))]
    pub tick_rate_wanted: f64,
    /// Messages handled per second over the last report.
    #[schemars(extend("unit" = "Hz"))]
    pub mail_rate: f64,
    /// Median time in a handler (message, tick or event) over the last report.
    #[schemars(extend("unit" = "us"))]
    pub handler_p50: f64,
    /// Longest time in a handler over the last report.
    #[schemars(extend("unit" = "us"))]
    pub handler_max: f64,
    /// Most messages waiting in the inbox at once over the last report.
    pub inbox_depth: u32,
    /// Messages handled since the start.
    pub mail: u64,
    /// Messages refused since the start: wrong schema or undecodable.
    pub bad_mail: u64,
    /// Frames the hub dropped for this app since the start (queue full).
    pub dropped: u64,
    /// Warnings raised over the last report, distinct, at most 8.
    pub warnings: Vec<String>,
}

/// How bad an alarm is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum AlarmLevel {
    #[default]
    Warning,
    Critical,
}

/// An alarm raised by a process (a watchdog, a driver).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Alarm {
    pub level: AlarmLevel,
    /// What is wrong, in words.
    pub what: String,
    /// The value that raised it, in the unit `what` names.
    pub value: f64,
}
