//! The end-of-mission summary: processes, restarts, messages routed, where
//! the log went, and the first real error.

use std::fmt::Write;
use std::path::PathBuf;
use std::time::Duration;

use oberon_client::{Comms, Options, TlsOptions};
use oberon_protocol::payloads::{HubStatus, LoggerStatus, HUB_STATUS, LOGGER_STATUS};

/// What the hub (and the logger, if any) said at the end.
#[derive(Debug, Default)]
pub struct Fetched {
    pub hub: Option<HubStatus>,
    pub logger: Option<LoggerStatus>,
}

/// Asks the hub for HUB_STATUS (the request `oberon status` makes) and,
/// when a logger runs, waits briefly for its LOGGER_STATUS.
pub async fn fetch(
    hub: &str,
    token: Option<String>,
    tls: Option<TlsOptions>,
    logger: bool,
) -> Fetched {
    let name = super::super::tool_name("launch");
    let opts = Options::new(&name, hub)
        .reconnect(false)
        .token(token)
        .tls(tls);
    let Ok(comms) = Comms::connect(opts).await else {
        return Fetched::default();
    };
    let mut statuses = comms.subscribe(&HUB_STATUS).from("commhub");
    let mut loggers = comms.subscribe(&LOGGER_STATUS);
    statuses.ready().await;
    if logger {
        loggers.ready().await;
    }
    comms.request_status();
    let mut out = Fetched::default();
    let deadline = tokio::time::Instant::now() + Duration::from_secs(3);
    while out.hub.is_none() || (logger && out.logger.is_none()) {
        tokio::select! {
            m = statuses.recv() => match m {
                Some(Ok(m)) if m.header.dest.is_some() => out.hub = Some(m.value),
                Some(_) => {}
                None => break,
            },
            m = loggers.recv(), if logger => match m {
                Some(Ok(m)) => out.logger = Some(m.value),
                Some(_) => {}
                None => break,
            },
            _ = tokio::time::sleep_until(deadline) => break,
        }
    }
    comms.close().await;
    out
}

#[derive(Debug, Clone)]
pub struct Row {
    pub name: String,
    pub pids: Vec<u32>,
    pub restarts: u32,
    pub ended: String,
    pub failed: bool,
    pub gave_up: bool,
    /// Messages the process sent through the hub.
    pub msgs_out: Option<u64>,
    /// Messages the hub delivered to it.
    pub msgs_in: Option<u64>,
}

#[derive(Debug, Clone)]
pub struct Report {
    pub mission: String,
    pub origin: String,
    pub hub: String,
    pub reason: String,
    pub wall: Duration,
    pub time_scale: f64,
    pub rows: Vec<Row>,
    pub routed: Option<u64>,
    pub log_dir: Option<PathBuf>,
    pub logger: Option<LoggerStatus>,
    pub first_error: Option<(String, String)>,
    /// What went wrong without failing (a program that never joined).
    pub warnings: Vec<String>,
}

impl Report {
    /// Processes that failed and were not brought back.
    pub fn failures(&self) -> usize {
        self.rows.iter().filter(|r| r.failed).count()
    }

    pub fn render(&self) -> String {
        let mut o = String::new();
        let wall = self.wall.as_secs_f64();
        let _ = writeln!(o);
        let _ = writeln!(o, "== mission {} ({}) ==", self.mission, self.origin);
        let _ = writeln!(
            o,
            "ended: {}; ran {:.1} s wall, {:.1} s mission time (time scale {})",
            self.reason,
            wall,
            wall * self.time_scale,
            self.time_scale
        );
        let _ = writeln!(o, "hub: {}", self.hub);
        let _ = writeln!(
            o,
            "{:<12} {:<16} {:>8} {:>10} {:>10}  ended",
            "process", "pid", "restarts", "msgs sent", "msgs recv"
        );
        let num = |v: Option<u64>| v.map_or("-".to_owned(), |n| n.to_string());
        for r in &self.rows {
            let pids = r
                .pids
                .iter()
                .map(u32::to_string)
                .collect::<Vec<_>>()
                .join(",");
            let mut ended = r.ended.clone();
            if r.gave_up {
                ended.push_str(" (gave up restarting)");
            }
            let _ = writeln!(
                o,
                "{:<12} {:<16} {:>8} {:>10} {:>10}  {}",
                r.name,
                if pids.is_empty() { "-".into() } else { pids },
                r.restarts,
                num(r.msgs_out),
                num(r.msgs_in),
                ended
            );
        }
        let restarts: u32 = self.rows.iter().map(|r| r.restarts).sum();
        let _ = writeln!(o, "restarts: {restarts}");
        match self.routed {
            Some(n) => {
                let _ = writeln!(
                    o,
                    "messages routed: {n} (by the hub, {:.0}/s)",
                    n as f64 / wall.max(1e-3)
                );
            }
            None => {
                let _ = writeln!(o, "messages routed: unknown (the hub did not answer)");
            }
        }
        match (&self.log_dir, &self.logger) {
            (_, Some(l)) => {
                let _ = writeln!(
                    o,
                    "log: {} ({} messages, {} bytes, {} dropped)",
                    l.file, l.messages, l.bytes, l.drops
                );
                if !l.error.is_empty() {
                    let _ = writeln!(o, "logger error: {}", l.error);
                }
            }
            (Some(dir), None) => {
                let _ = writeln!(o, "log: in {}", dir.display());
            }
            (None, None) => {
                let _ = writeln!(o, "log: none (no process of this mission writes one)");
            }
        }
        for w in &self.warnings {
            let _ = writeln!(o, "warning: {w}");
        }
        if let Some((who, what)) = &self.first_error {
            let _ = writeln!(o, "first error: [{who}] {what}");
        }
        let failures = self.failures();
        if failures > 0 {
            let _ = writeln!(o, "{failures} process(es) failed");
        }
        o
    }
}
