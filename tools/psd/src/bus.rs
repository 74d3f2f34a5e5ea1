//! The Comms side: the link's own events (connected, lost, frames the hub
//! dropped for us) forwarded from their broadcast into the app's loop, and
//! applied to the display state there. Frames themselves come through the
//! app's inbox (`*` from `*`); this never waits for a browser: sessions
//! read the state at their own pace.

use std::sync::Mutex;

use oberon_app::EventSender;
use oberon_client::{Comms, CommsEvent};
use tokio::sync::{broadcast, watch};
use tokio::task::JoinHandle;

use crate::state::State;

/// What the display's own tasks send into its loop.
#[derive(Debug)]
pub enum Event {
    /// The subscriptions are in place: ask for the hub's window.
    Ready,
    Link(CommsEvent),
    /// The web server stopped by itself.
    ServeFailed(String),
}

pub fn lock(state: &Mutex<State>) -> std::sync::MutexGuard<'_, State> {
    state.lock().unwrap_or_else(|p| p.into_inner())
}

/// Forwards the link's events until the link or the app is gone.
pub fn forward_link_events(comms: &Comms, events: EventSender) -> JoinHandle<()> {
    let mut link = comms.events();
    tokio::spawn(async move {
        loop {
            let ev = match link.recv().await {
                Ok(ev) => ev,
                Err(broadcast::error::RecvError::Lagged(_)) => continue,
                Err(broadcast::error::RecvError::Closed) => return,
            };
            if events.send(Box::new(Event::Link(ev))).await.is_err() {
                return;
            }
        }
    })
}

/// Applies one link event to the state.
pub fn link_event(state: &Mutex<State>, comms: &Comms, ev: CommsEvent) {
    match ev {
        CommsEvent::Connected => {
            lock(state).link.connected = true;
            comms.request_status();
        }
        CommsEvent::Disconnected { reason } => {
            let mut s = lock(state);
            s.link.connected = false;
            s.link.last_error = Some(format!("hub link lost: {reason}"));
        }
        CommsEvent::Dropped { count } | CommsEvent::Discarded { count, .. } => {
            lock(state).link.dropped += count
        }
        CommsEvent::DeliveryError { dest, reason, .. } => {
            lock(state).link.last_error = Some(format!("delivery to {dest}: {reason}"));
        }
    }
}

/// Completes when `stop` turns true (or its sender is gone).
pub async fn stopped(stop: &mut watch::Receiver<bool>) {
    let _ = stop.wait_for(|s| *s).await;
}
