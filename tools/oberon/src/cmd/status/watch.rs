//! `oberon status --watch`: follows HUB_STATUS (every second) and the join
//! and leave events, and shows them live, as uXMS does for MOOSDB.

use std::io::IsTerminal;
use std::time::Duration;

use oberon_client::{Comms, CommsEvent, Options};
use oberon_protocol::payloads::{HUB_PROCESS_JOINED, HUB_PROCESS_LEFT, HUB_STATUS};

use super::view_state::{sanitise, WatchState};

pub async fn run(opts: Options, me: String, log_file: Option<String>) -> anyhow::Result<()> {
    let hub = opts.hub.clone();
    let comms = Comms::connect(opts).await?;
    let mut events = comms.events();
    let mut statuses = comms.subscribe(&HUB_STATUS).from("commhub");
    let mut joins = comms.subscribe(&HUB_PROCESS_JOINED).from("commhub");
    let mut leaves = comms.subscribe(&HUB_PROCESS_LEFT).from("commhub");
    statuses.ready().await;
    joins.ready().await;
    leaves.ready().await;
    comms.request_status();

    let mut state = WatchState {
        me,
        hub,
        connected: true,
        log_file,
        ..WatchState::default()
    };
    let mut view = if std::io::stdout().is_terminal() {
        View::Terminal(super::tui::Terminal::enter()?)
    } else {
        View::Lines {
            statuses: 0,
            events: 0,
        }
    };
    let mut keys = tokio::time::interval(Duration::from_millis(100));
    let shutdown = crate::runtime::shutdown_signal();
    tokio::pin!(shutdown);
    let mut dirty = true;
    loop {
        if dirty {
            view.draw(&state)?;
            dirty = false;
        }
        tokio::select! {
            _ = &mut shutdown => break,
            _ = keys.tick() => {
                if let View::Terminal(term) = &mut view {
                    match term.poll_keys()? {
                        super::tui::Key::Quit => break,
                        super::tui::Key::Redraw => dirty = true,
                        super::tui::Key::None => {}
                    }
                }
            }
            Some(msg) = statuses.recv() => match msg {
                Ok(mut msg) => {
                    sanitise(&mut msg.value);
                    state.status = Some(msg.value);
                    state.statuses_seen += 1;
                    dirty = true;
                }
                Err(e) => state.event(format!("bad HUB_STATUS: {e}")),
            },
            Some(Ok(msg)) = joins.recv() => {
                let j = msg.value;
                if j.name != state.me {
                    let replay = if j.replay { " (replay)" } else { "" };
                    state.event(format!("joined {} from {} v{}{replay}", j.name, j.address, j.version));
                    dirty = true;
                }
            }
            Some(Ok(msg)) = leaves.recv() => {
                let l = msg.value;
                state.event(format!("left {} ({}): {}", l.name, l.address, l.reason));
                dirty = true;
            }
            Ok(event) = events.recv() => {
                match event {
                    CommsEvent::Connected => {
                        state.connected = true;
                        if let View::Terminal(term) = &mut view {
                            term.repaint()?;
                        }
                        state.event(format!("connected to {}", state.hub));
                        comms.request_status();
                    }
                    CommsEvent::Disconnected { reason } => {
                        state.connected = false;
                        state.event(format!("lost the hub: {reason}; reconnecting"));
                    }
                    CommsEvent::Dropped { count } => {
                        state.event(format!("the hub dropped {count} status frames for this view"));
                    }
                    _ => {}
                }
                dirty = true;
            }
        }
    }
    view.leave()?;
    Ok(())
}

/// A full-screen terminal view, or plain tables one after another when the
/// output is a pipe or a file (`watch`-style, for logs and scripts).
enum View {
    Terminal(super::tui::Terminal),
    /// How many statuses and events were printed already.
    Lines {
        statuses: u64,
        events: u64,
    },
}

impl View {
    fn draw(&mut self, state: &WatchState) -> anyhow::Result<()> {
        match self {
            View::Terminal(term) => term.draw(state),
            View::Lines { statuses, events } => {
                use std::io::Write;
                let mut out = std::io::stdout().lock();
                let new_events = (state.events_seen - *events).min(state.events.len() as u64);
                for (at, text) in state
                    .events
                    .iter()
                    .skip(state.events.len() - new_events as usize)
                {
                    writeln!(out, "{at} {text}")?;
                }
                *events = state.events_seen;
                if let Some(status) = state
                    .status
                    .as_ref()
                    .filter(|_| state.statuses_seen > *statuses)
                {
                    writeln!(out, "{}", super::table(status, &state.me))?;
                    *statuses = state.statuses_seen;
                }
                out.flush()?;
                Ok(())
            }
        }
    }

    fn leave(self) -> anyhow::Result<()> {
        match self {
            View::Terminal(term) => term.leave(),
            View::Lines { .. } => Ok(()),
        }
    }
}
