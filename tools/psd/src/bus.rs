//! The Comms side: everything on the bus (`*` from `*`) routed into the
//! display state, one short lock per frame. It never waits for a browser:
//! sessions read the state at their own pace.

use std::sync::{Arc, Mutex};
use std::time::Instant;

use oberon_client::{Comms, CommsEvent};
use tokio::sync::{broadcast, watch};

use crate::state::State;

pub fn lock(state: &Mutex<State>) -> std::sync::MutexGuard<'_, State> {
    state.lock().unwrap_or_else(|p| p.into_inner())
}

/// Runs until `stop` turns true or the link is gone for good.
pub async fn run(comms: Comms, state: Arc<Mutex<State>>, mut stop: watch::Receiver<bool>) {
    let mut events = comms.events();
    let mut sub = comms.subscribe_raw("*");
    sub.ready().await;
    // The hub's window at once rather than within the second.
    comms.request_status();
    lock(&state).link.connected = true;
    loop {
        tokio::select! {
            msg = sub.recv() => match msg {
                Some(Ok(msg)) => lock(&state).ingest(&msg, Instant::now()),
                Some(Err(e)) => {
                    tracing::warn!("psd: bad frame from the hub: {e}");
                    lock(&state).link.last_error = Some(e.to_string());
                }
                None => {
                    tracing::warn!("psd: the hub link is gone for good");
                    lock(&state).link.connected = false;
                    return;
                }
            },
            ev = events.recv() => match ev {
                Ok(CommsEvent::Connected) => {
                    lock(&state).link.connected = true;
                    comms.request_status();
                }
                Ok(CommsEvent::Disconnected { reason }) => {
                    let mut s = lock(&state);
                    s.link.connected = false;
                    s.link.last_error = Some(format!("hub link lost: {reason}"));
                }
                Ok(CommsEvent::Dropped { count } | CommsEvent::Discarded { count, .. }) => {
                    lock(&state).link.dropped += count
                }
                Ok(CommsEvent::DeliveryError { dest, reason, .. }) => {
                    lock(&state).link.last_error = Some(format!("delivery to {dest}: {reason}"));
                }
                Err(broadcast::error::RecvError::Lagged(_)) => {}
                Err(broadcast::error::RecvError::Closed) => {
                    events = comms.events();
                }
            },
            _ = stopped(&mut stop) => return,
        }
    }
}

/// Completes when `stop` turns true (or its sender is gone).
pub async fn stopped(stop: &mut watch::Receiver<bool>) {
    let _ = stop.wait_for(|s| *s).await;
}
