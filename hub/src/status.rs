//! Per-link traffic counters and their 1 s and 10 s rate windows, and the
//! byte budget that keeps a HUB_STATUS inside one frame.

use std::collections::VecDeque;
use std::time::Instant;

use oberon_protocol::payloads::{HubStatus, LinkIncident, ProcessStatus, SubscriptionInfo};

/// Bytes a string takes in the fixed-int layout (u64 length, then bytes).
fn string(s: &str) -> usize {
    8 + s.len()
}

/// Header, frame prefix and rounding: kept free in every status frame.
const FRAME_MARGIN: usize = 1024;
/// A marker's text is short; this bounds its encoding.
const MARKER: usize = 4 + 8 + 8 + 8 + 48;

/// Counts the encoded size of a HUB_STATUS as it is built, so that it never
/// exceeds the frame limit: rows and subscriptions are taken while they
/// fit, and what is left out is said by a marker entry (name `...`).
#[derive(Debug)]
pub struct StatusBudget {
    left: usize,
}

impl StatusBudget {
    /// Subscriptions listed per process at most; the rest are counted.
    pub const SUBSCRIPTIONS_SHOWN: usize = 64;

    /// A budget for `base` (a status without processes) in `max_frame`,
    /// with room kept for the "more processes" marker.
    pub fn new(max_frame: usize, base: &HubStatus) -> StatusBudget {
        let incidents: usize = base.recent_incidents.iter().map(incident).sum();
        let fixed = string(&base.hub_version) + string(&base.listen) + 8 * 5 + incidents;
        StatusBudget {
            left: max_frame.saturating_sub(FRAME_MARGIN + fixed + row(&marker_row())),
        }
    }

    fn take(&mut self, n: usize) -> bool {
        match self.left.checked_sub(n) {
            Some(left) => {
                self.left = left;
                true
            }
            None => false,
        }
    }

    /// Takes room for a row without subscriptions, and for its two markers.
    pub fn take_row(&mut self, r: &ProcessStatus) -> bool {
        self.take(row(r) + 2 * MARKER)
    }

    pub fn take_subscription(&mut self, s: &SubscriptionInfo) -> bool {
        self.take(subscription(s))
    }

    /// The entry that stands for `n` subscriptions not listed.
    pub fn more_subscriptions(n: usize) -> SubscriptionInfo {
        SubscriptionInfo {
            id: u32::MAX,
            name: "...".into(),
            source: format!("{n} more not listed"),
        }
    }

    /// The entry that counts subscriptions refused for the limit.
    pub fn refused_subscriptions(n: u64) -> SubscriptionInfo {
        SubscriptionInfo {
            id: u32::MAX,
            name: "...".into(),
            source: format!("{n} refused (limit)"),
        }
    }

    /// The row that stands for `n` processes not listed.
    pub fn more_processes(n: usize) -> ProcessStatus {
        ProcessStatus {
            address: format!("{n} more processes not listed"),
            ..marker_row()
        }
    }
}

fn marker_row() -> ProcessStatus {
    ProcessStatus {
        name: "...".into(),
        address: "x".repeat(48),
        ..ProcessStatus::default()
    }
}

fn row(r: &ProcessStatus) -> usize {
    string(&r.name)
        + string(&r.address)
        + string(&r.version)
        + 8
        + 1
        + 8 * 8
        + 8 * 4
        + 8
        + r.subscriptions.iter().map(subscription).sum::<usize>()
}

fn subscription(s: &SubscriptionInfo) -> usize {
    4 + string(&s.name) + string(&s.source)
}

fn incident(i: &LinkIncident) -> usize {
    8 + string(&i.process) + string(&i.address) + string(&i.reason)
}

/// Monotonic totals for one link.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Counters {
    pub msgs_in: u64,
    pub bytes_in: u64,
    pub msgs_out: u64,
    pub bytes_out: u64,
}

/// Rates in per second.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Rates {
    pub msgs_in: f64,
    pub bytes_in: f64,
    pub msgs_out: f64,
    pub bytes_out: f64,
}

/// Samples of the counters, one per status tick, enough for 10 s.
#[derive(Debug, Default)]
pub struct RateWindow {
    samples: VecDeque<(Instant, Counters)>,
}

const KEEP: usize = 11;

impl RateWindow {
    /// A window whose first sample is "nothing yet" at `at` (a link's
    /// start), so that the first tick already rates what came since.
    pub fn starting(at: Instant) -> RateWindow {
        let mut w = RateWindow::default();
        w.sample(at, Counters::default());
        w
    }

    pub fn sample(&mut self, at: Instant, counters: Counters) {
        if self.samples.len() == KEEP {
            self.samples.pop_front();
        }
        self.samples.push_back((at, counters));
    }

    /// Rate over the last `ticks` samples (fewer if the link is young).
    pub fn rates(&self, ticks: usize) -> Rates {
        let Some(&(t1, c1)) = self.samples.back() else {
            return Rates::default();
        };
        let back = ticks.min(self.samples.len() - 1);
        if back == 0 {
            return Rates::default();
        }
        let (t0, c0) = self.samples[self.samples.len() - 1 - back];
        let dt = (t1 - t0).as_secs_f64();
        if dt <= 0.0 {
            return Rates::default();
        }
        let per_s = |a: u64, b: u64| (a.saturating_sub(b)) as f64 / dt;
        Rates {
            msgs_in: per_s(c1.msgs_in, c0.msgs_in),
            bytes_in: per_s(c1.bytes_in, c0.bytes_in),
            msgs_out: per_s(c1.msgs_out, c0.msgs_out),
            bytes_out: per_s(c1.bytes_out, c0.bytes_out),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::time::Duration;

    #[test]
    fn the_budget_counts_exactly_what_the_codec_writes() {
        let mut status = HubStatus {
            hub_version: "1.2.3".into(),
            listen: "127.0.0.1:7500".into(),
            recent_incidents: vec![LinkIncident {
                process: "p".into(),
                reason: "why".into(),
                ..LinkIncident::default()
            }],
            ..HubStatus::default()
        };
        let base = oberon_protocol::codec::encode_to_vec(&status, "t")
            .expect("enc")
            .len();
        let mut b = StatusBudget::new(1 << 20, &status);
        let start = b.left;
        let mut r = ProcessStatus {
            name: "sampler".into(),
            address: "127.0.0.1:1".into(),
            version: "0.1".into(),
            ..ProcessStatus::default()
        };
        r.subscriptions.push(StatusBudget::more_subscriptions(7));
        assert!(b.take(row(&r)));
        status.processes.push(r);
        let full = oberon_protocol::codec::encode_to_vec(&status, "t")
            .expect("enc")
            .len();
        assert_eq!(start - b.left, full - base);
        assert!(MARKER >= subscription(&StatusBudget::refused_subscriptions(u64::MAX)));
    }

    #[test]
    fn one_and_ten_second_rates() {
        let mut w = RateWindow::default();
        let t0 = Instant::now();
        for s in 0..=10u64 {
            // 100 msgs/s for 9 s, then 1000 in the last second.
            let msgs = if s < 10 { s * 100 } else { 900 + 1000 };
            w.sample(
                t0 + Duration::from_secs(s),
                Counters {
                    msgs_in: msgs,
                    ..Counters::default()
                },
            );
        }
        assert!((w.rates(1).msgs_in - 1000.0).abs() < 1e-9);
        assert!((w.rates(10).msgs_in - 190.0).abs() < 1e-9);
    }

    #[test]
    fn a_young_link_is_rated_from_its_start() {
        let t0 = Instant::now();
        let mut w = RateWindow::starting(t0);
        w.sample(
            t0 + Duration::from_millis(500),
            Counters {
                msgs_in: 50,
                ..Counters::default()
            },
        );
        assert!((w.rates(1).msgs_in - 100.0).abs() < 1e-9);
        assert!((w.rates(10).msgs_in - 100.0).abs() < 1e-9);
    }
}
