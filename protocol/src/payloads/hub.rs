//! The CommHub's own events (source `commhub`).

use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct HubProcessJoined {
    pub name: String,
    pub address: String,
    pub version: String,
    /// Nanoseconds since the UNIX epoch.
    pub since: u64,
    pub replay: bool,
}

#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct HubProcessLeft {
    pub name: String,
    pub address: String,
    /// Why the link closed: "closed by peer", "ping timeout", a protocol error...
    pub reason: String,
}

/// One filter of a process, as `NAME_GLOB@SOURCE_GLOB`.
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct SubscriptionInfo {
    pub id: u32,
    pub name: String,
    pub source: String,
}

/// The CommHub window's row for one process.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct ProcessStatus {
    pub name: String,
    pub address: String,
    pub version: String,
    pub since: u64,
    pub replay: bool,
    pub msgs_in_per_s: f64,
    pub msgs_out_per_s: f64,
    pub bytes_in_per_s: f64,
    pub bytes_out_per_s: f64,
    pub msgs_in_per_s_10s: f64,
    pub msgs_out_per_s_10s: f64,
    pub bytes_in_per_s_10s: f64,
    pub bytes_out_per_s_10s: f64,
    pub msgs_in: u64,
    pub msgs_out: u64,
    /// Frames dropped for this receiver because its queue was full.
    pub drops: u64,
    pub queued_frames: u64,
    pub subscriptions: Vec<SubscriptionInfo>,
}

/// A link the hub closed for a protocol error, kept for the status window.
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct LinkIncident {
    pub at: u64,
    pub process: String,
    pub address: String,
    pub reason: String,
}

#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct HubStatus {
    pub hub_version: String,
    pub listen: String,
    pub started: u64,
    pub now: u64,
    pub processes: Vec<ProcessStatus>,
    pub frames_routed: u64,
    pub recent_incidents: Vec<LinkIncident>,
}
