//! The CommHub's own events (source `commhub`).

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// A process joined the hub.
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct HubProcessJoined {
    /// The process's name on the bus.
    pub name: String,
    /// Its address as the hub sees it (`ip:port`, or `zenoh`).
    pub address: String,
    /// Its software version, as it said in its hello.
    pub version: String,
    /// When it joined, since the UNIX epoch.
    #[schemars(extend("unit" = "ns"))]
    pub since: u64,
    /// Whether the hub granted it replay (sending under other sources).
    pub replay: bool,
}

/// A process left the hub.
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct HubProcessLeft {
    /// The process's name on the bus.
    pub name: String,
    /// Its address as the hub saw it.
    pub address: String,
    /// Why the link closed: "closed by peer", "ping timeout", a protocol error...
    pub reason: String,
}

/// One filter of a process, as `NAME_GLOB@SOURCE_GLOB`.
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SubscriptionInfo {
    /// The subscription's id, chosen by the process.
    pub id: u32,
    /// Message-name glob.
    pub name: String,
    /// Source glob.
    pub source: String,
}

/// The CommHub window's row for one process.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ProcessStatus {
    /// The process's name on the bus.
    pub name: String,
    /// Its address as the hub sees it.
    pub address: String,
    /// Its software version.
    pub version: String,
    /// When it joined, since the UNIX epoch.
    #[schemars(extend("unit" = "ns"))]
    pub since: u64,
    /// Whether the hub granted it replay.
    pub replay: bool,
    /// Messages from it over the last second.
    #[schemars(extend("unit" = "1/s"))]
    pub msgs_in_per_s: f64,
    /// Messages to it over the last second.
    #[schemars(extend("unit" = "1/s"))]
    pub msgs_out_per_s: f64,
    /// Bytes from it over the last second.
    #[schemars(extend("unit" = "B/s"))]
    pub bytes_in_per_s: f64,
    /// Bytes to it over the last second.
    #[schemars(extend("unit" = "B/s"))]
    pub bytes_out_per_s: f64,
    /// Messages from it, averaged over 10 s.
    #[schemars(extend("unit" = "1/s"))]
    pub msgs_in_per_s_10s: f64,
    /// Messages to it, averaged over 10 s.
    #[schemars(extend("unit" = "1/s"))]
    pub msgs_out_per_s_10s: f64,
    /// Bytes from it, averaged over 10 s.
    #[schemars(extend("unit" = "B/s"))]
    pub bytes_in_per_s_10s: f64,
    /// Bytes to it, averaged over 10 s.
    #[schemars(extend("unit" = "B/s"))]
    pub bytes_out_per_s_10s: f64,
    /// Messages from it since it joined.
    pub msgs_in: u64,
    /// Messages to it since it joined.
    pub msgs_out: u64,
    /// Frames dropped for this receiver because its queue was full.
    pub drops: u64,
    /// Frames waiting in its queue.
    pub queued_frames: u64,
    /// Its filters.
    pub subscriptions: Vec<SubscriptionInfo>,
}

/// A link the hub closed for a protocol error, kept for the status window.
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct LinkIncident {
    /// When the link was closed, since the UNIX epoch.
    #[schemars(extend("unit" = "ns"))]
    pub at: u64,
    /// The process's name, if it had joined.
    pub process: String,
    /// Its address.
    pub address: String,
    /// The protocol error.
    pub reason: String,
}

/// The CommHub window (thesis 5.6.1), every second.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct HubStatus {
    /// The hub's software version.
    pub hub_version: String,
    /// The address it listens on.
    pub listen: String,
    /// When it started, since the UNIX epoch.
    #[schemars(extend("unit" = "ns"))]
    pub started: u64,
    /// When this status was made, since the UNIX epoch.
    #[schemars(extend("unit" = "ns"))]
    pub now: u64,
    /// One row per connected process.
    pub processes: Vec<ProcessStatus>,
    /// Frames routed since the start.
    pub frames_routed: u64,
    /// Links recently closed for protocol errors.
    pub recent_incidents: Vec<LinkIncident>,
}
