//! What `oberon status --watch` shows: the hub's latest status and the
//! recent joins, leaves and reconnections. The follower (`watch`) fills it
//! and the terminal view (`tui`) draws it; neither imports the other.

use std::collections::VecDeque;

use oberon_protocol::names::printable;
use oberon_protocol::payloads::HubStatus;

/// Join, leave and connection events kept for the view.
const EVENTS_KEPT: usize = 200;
/// Longest event line shown.
const EVENT_CHARS: usize = 512;
/// Longest field of a status shown.
const FIELD_CHARS: usize = 128;

/// Escapes every text a peer put in `status` (see [`printable`]).
pub fn sanitise(status: &mut HubStatus) {
    let clean = |s: &mut String| *s = printable(s, FIELD_CHARS);
    clean(&mut status.hub_version);
    clean(&mut status.listen);
    for p in &mut status.processes {
        clean(&mut p.name);
        clean(&mut p.address);
        clean(&mut p.version);
        for f in &mut p.subscriptions {
            clean(&mut f.name);
            clean(&mut f.source);
        }
    }
    for i in &mut status.recent_incidents {
        clean(&mut i.process);
        clean(&mut i.address);
        clean(&mut i.reason);
    }
}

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
    /// Where log lines go while the full-screen view is up.
    pub log_file: Option<String>,
}

impl WatchState {
    pub fn event(&mut self, text: String) {
        if self.events.len() == EVENTS_KEPT {
            self.events.pop_front();
        }
        // Peers' names, versions and reasons are in it: escaped, so that
        // none can forge a line or drive the terminal.
        self.events
            .push_back((clock_now(), printable(&text, EVENT_CHARS)));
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

#[cfg(test)]
mod tests {
    use super::*;
    use oberon_protocol::payloads::{LinkIncident, ProcessStatus};

    #[test]
    fn peer_text_is_escaped_for_the_terminal() {
        let mut status = HubStatus {
            processes: vec![ProcessStatus {
                name: "a".into(),
                version: "1\x1b]0;pwned\x07".into(),
                ..ProcessStatus::default()
            }],
            recent_incidents: vec![LinkIncident {
                reason: "x\nforged".into(),
                ..LinkIncident::default()
            }],
            ..HubStatus::default()
        };
        sanitise(&mut status);
        assert_eq!(status.processes[0].version, "1\\u{1b}]0;pwned\\u{7}");
        assert_eq!(status.recent_incidents[0].reason, "x\\nforged");
        let mut state = WatchState::default();
        state.event("left a (b): \x1b[2J".into());
        assert!(!state.events[0].1.contains('\x1b'));
    }
}
