//! What `oberon status --watch` shows: the hub's latest status and the
//! recent joins, leaves and reconnections. The follower (`watch`) fills it
//! and the terminal view (`tui`) draws it; neither imports the other.

use std::collections::VecDeque;

use oberon_protocol::payloads::HubStatus;

/// Join, leave and connection events kept for the view.
const EVENTS_KEPT: usize = 200;

/// What the view shows: the hub's latest status and what happened lately.
#[derive(Debug, Default)]
pub struct WatchState {
    pub me: String,
    pub hub: String,
    pub status: Option<HubStatus>,
    pub connected: bool,
    /// Counts the HUB_STATUS messages received.
    pub statuses_seen: u64,
    /// Newest last: (wall-clock `HH:MM:SS`, text).
    pub events: VecDeque<(String, String)>,
    /// Counts every event, also those no longer kept.
    pub events_seen: u64,
}

impl WatchState {
    pub fn event(&mut self, text: String) {
        if self.events.len() == EVENTS_KEPT {
            self.events.pop_front();
        }
        self.events.push_back((clock_now(), text));
        self.events_seen += 1;
    }
}

/// `HH:MM:SS` UTC, for the event log.
fn clock_now() -> String {
    let s = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_secs())
        .unwrap_or(0)
        % 86_400;
    format!("{:02}:{:02}:{:02}", s / 3600, (s / 60) % 60, s % 60)
}
