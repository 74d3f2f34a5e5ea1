//! APP_STATUS: what the framework measures of every app and reports once a
//! second: tick and message rates, handler times, inbox depth, warnings.

use std::time::Duration;

use oberon_protocol::payloads::AppStatus;
use tokio::time::Instant;

/// Distinct warnings kept per report.
pub const MAX_WARNINGS: usize = 8;
/// Longest warning text reported (longer ones are cut).
const MAX_WARNING_CHARS: usize = 200;
/// Handler times kept per report for the median (a sample beyond is
/// folded into the maximum only).
const MAX_SAMPLES: usize = 4096;

#[derive(Debug)]
pub(crate) struct Health {
    started: Instant,
    since: Instant,
    ticks: u64,
    mail_in_report: u64,
    mail: u64,
    bad_mail: u64,
    inbox_max: usize,
    times_us: Vec<f64>,
    max_us: f64,
}

impl Health {
    pub fn new() -> Health {
        let now = Instant::now();
        Health {
            started: now,
            since: now,
            ticks: 0,
            mail_in_report: 0,
            mail: 0,
            bad_mail: 0,
            inbox_max: 0,
            times_us: Vec::new(),
            max_us: 0.0,
        }
    }

    pub fn handled(&mut self, took: Duration) {
        let us = took.as_secs_f64() * 1e6;
        if self.times_us.len() < MAX_SAMPLES {
            self.times_us.push(us);
        }
        self.max_us = self.max_us.max(us);
    }

    /// Wall time since the app started.
    pub fn uptime(&self) -> Duration {
        self.started.elapsed()
    }

    pub fn tick(&mut self) {
        self.ticks += 1;
    }

    pub fn mail(&mut self, waiting: usize) {
        self.mail += 1;
        self.mail_in_report += 1;
        self.inbox_max = self.inbox_max.max(waiting);
    }

    pub fn bad_mail(&mut self) {
        self.bad_mail += 1;
    }

    /// The report for the time since the last one; starts the next.
    pub fn report(&mut self, warnings: &mut Vec<String>, wanted: f64, dropped: u64) -> AppStatus {
        let now = Instant::now();
        let secs = (now - self.since).as_secs_f64().max(1e-9);
        self.times_us.sort_by(f64::total_cmp);
        let p50 = self
            .times_us
            .get(self.times_us.len() / 2)
            .copied()
            .unwrap_or(0.0);
        let status = AppStatus {
            uptime: (now - self.started).as_secs_f64(),
            tick_rate: self.ticks as f64 / secs,
            tick_rate_wanted: wanted,
            mail_rate: self.mail_in_report as f64 / secs,
            handler_p50: p50,
            handler_max: self.max_us,
            inbox_depth: u32::try_from(self.inbox_max).unwrap_or(u32::MAX),
            mail: self.mail,
            bad_mail: self.bad_mail,
            dropped,
            warnings: warnings
                .drain(..)
                .map(|w| w.chars().take(MAX_WARNING_CHARS).collect())
                .collect(),
        };
        self.since = now;
        self.ticks = 0;
        self.mail_in_report = 0;
        self.inbox_max = 0;
        self.times_us.clear();
        self.max_us = 0.0;
        status
    }
}
