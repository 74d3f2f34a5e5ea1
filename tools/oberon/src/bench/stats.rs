//! Percentiles and the result records `oberon bench --json` prints.

use serde::{Deserialize, Serialize};

/// One measurement, with the keys docs/performance.md documents for `--json`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct BenchResult {
    pub pattern: String,
    pub transport: String,
    pub size_bytes: usize,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub p50_us: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub p99_us: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub msgs_per_s: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub deliveries_per_s: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub lost: Option<u64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub samples: Option<u64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub subscribers: Option<u32>,
}

/// The q-quantile (0..=1) of sorted samples, nearest rank.
pub fn quantile(sorted: &[f64], q: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    let rank = (q * sorted.len() as f64).ceil() as usize;
    sorted[rank.clamp(1, sorted.len()) - 1]
}

/// One-way latency percentiles from round-trip times in nanoseconds.
pub fn one_way_us(rtts_ns: &mut [u64]) -> (f64, f64) {
    rtts_ns.sort_unstable();
    let one_way: Vec<f64> = rtts_ns.iter().map(|&r| r as f64 / 2000.0).collect();
    (quantile(&one_way, 0.50), quantile(&one_way, 0.99))
}

/// What a receiving role reports: how many, and when the first and last came.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct SinkReport {
    pub received: u64,
    pub first_ns: u64,
    pub last_ns: u64,
}

/// Frames a sink takes from its subscription at once: the sinks drain what
/// is waiting and read the clock once per batch, so that the figure is the
/// transport's, not a timer and a clock read per message in the harness.
pub const SINK_BATCH: usize = 1024;

impl SinkReport {
    /// Counts `n` messages taken together at `now_ns`.
    pub fn count(&mut self, n: u64, now_ns: u64) {
        if n == 0 {
            return;
        }
        if self.received == 0 {
            self.first_ns = now_ns;
        }
        self.last_ns = now_ns;
        self.received += n;
    }
}

/// Deliveries per second over the union of the sinks' receive windows.
pub fn aggregate_rate(reports: &[SinkReport]) -> (u64, f64) {
    let received: u64 = reports.iter().map(|r| r.received).sum();
    let first = reports
        .iter()
        .filter(|r| r.received > 0)
        .map(|r| r.first_ns)
        .min();
    let last = reports.iter().map(|r| r.last_ns).max();
    match (first, last) {
        (Some(f), Some(l)) if l > f => (received, received as f64 / ((l - f) as f64 / 1e9)),
        _ => (received, 0.0),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nearest_rank_quantiles() {
        let v: Vec<f64> = (1..=100).map(f64::from).collect();
        assert_eq!(quantile(&v, 0.5), 50.0);
        assert_eq!(quantile(&v, 0.99), 99.0);
        assert_eq!(quantile(&v, 1.0), 100.0);
        let mut rtts = vec![4000, 2000, 6000];
        assert_eq!(one_way_us(&mut rtts), (2.0, 3.0));
    }

    #[test]
    fn rate_over_union_of_windows() {
        let r = [
            SinkReport {
                received: 500,
                first_ns: 1_000_000_000,
                last_ns: 1_500_000_000,
            },
            SinkReport {
                received: 500,
                first_ns: 1_100_000_000,
                last_ns: 2_000_000_000,
            },
        ];
        let (n, rate) = aggregate_rate(&r);
        assert_eq!(n, 1000);
        assert!((rate - 1000.0).abs() < 1e-6);
    }
}
