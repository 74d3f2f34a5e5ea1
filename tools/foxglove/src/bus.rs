//! The bus side's periodic line: what was forwarded and dropped since the
//! last one. Frames themselves reach the router through the app's inbox
//! (`app.rs`); the router never waits on a client (it only try-sends).

use std::sync::atomic::Ordering;
use std::time::Instant;

use crate::router::Shared;

/// Wall seconds between two report lines.
pub const REPORT_EVERY_S: f64 = 10.0;

/// The counts at the last report.
#[derive(Debug)]
pub struct Report {
    forwarded: u64,
    dropped: u64,
    at: Instant,
}

impl Report {
    pub fn new() -> Report {
        Report {
            forwarded: 0,
            dropped: 0,
            at: Instant::now(),
        }
    }

    /// Logs the line; returns the clients dropped since the last report.
    pub fn log(&mut self, shared: &Shared) -> u64 {
        let n = shared.stats.forwarded.load(Ordering::Relaxed);
        let dropped = shared.stats.dropped.load(Ordering::Relaxed);
        let rate = (n - self.forwarded) as f64 / self.at.elapsed().as_secs_f64().max(1e-3);
        tracing::info!(
            "foxglove: {} client(s), {n} messages forwarded ({rate:.0}/s), {dropped} client(s) dropped",
            shared.clients(),
        );
        let new = dropped - self.dropped;
        (self.forwarded, self.dropped, self.at) = (n, dropped, Instant::now());
        new
    }
}
