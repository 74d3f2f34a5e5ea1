//! Gap records: the logger lost its link to the hub and frames were lost.
//! One `oberon.gap` metadata record per gap (docs/logging.md) says when,
//! why, how many frames the hub discarded for the logger, and how many seq
//! numbers each source skipped across it.

use std::collections::{BTreeMap, HashMap};
use std::time::{Duration, Instant};

use serde::{Deserialize, Serialize};

use crate::format::rfc3339;

/// Where one source's seq numbers stopped and went on across a gap.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct SourceGap {
    /// Last seq logged before the gap.
    pub after: u64,
    /// First seq logged after it; None if the source was not heard again
    /// before the record was written.
    pub resumed: Option<u64>,
}

impl SourceGap {
    /// Seq numbers skipped (0 when the source restarted from a lower seq).
    pub fn missing(&self) -> u64 {
        self.resumed
            .map_or(0, |r| r.saturating_sub(self.after).saturating_sub(1))
    }
}

/// One gap in a log.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Gap {
    /// Publish stamp of the newest frame logged before the gap (the
    /// disconnection time if none, or if earlier), ns since the epoch.
    pub start: u64,
    /// When the logger was connected again; None while it is not.
    pub end: Option<u64>,
    /// Why the link broke, as the logger saw it.
    pub reason: String,
    /// Frames the hub said it discarded for the logger when it closed the
    /// link; None when the hub said nothing (it did not close the link, or
    /// it restarted).
    pub hub_discarded: Option<u64>,
    /// Per source heard before the gap.
    pub sources: BTreeMap<String, SourceGap>,
}

/// Metadata keys of a gap record.
const KEYS: [&str; 4] = ["start", "end", "reason", "sources"];

impl Gap {
    /// Seq numbers skipped by all sources together. Counts point-to-point
    /// messages between others too, which the logger never receives.
    pub fn seq_missing(&self) -> u64 {
        self.sources.values().map(SourceGap::missing).sum()
    }

    /// Frames lost: the larger of the hub's count (frames queued for the
    /// logger) and the seq count (which also covers frames sent while the
    /// logger was not connected at all).
    pub fn lost(&self) -> u64 {
        self.hub_discarded.unwrap_or(0).max(self.seq_missing())
    }

    /// Seconds from start to end (0 while open).
    pub fn duration_s(&self) -> f64 {
        self.end
            .map_or(0.0, |e| e.saturating_sub(self.start) as f64 / 1e9)
    }

    /// The record's pairs; `lost`, `seq_missing` and the UTC times are
    /// written for people and other tools, and recomputed on reading.
    pub fn to_metadata(&self) -> BTreeMap<String, String> {
        let mut m = BTreeMap::new();
        m.insert("start".to_owned(), self.start.to_string());
        m.insert("start_utc".to_owned(), rfc3339(self.start));
        if let Some(end) = self.end {
            m.insert("end".to_owned(), end.to_string());
            m.insert("end_utc".to_owned(), rfc3339(end));
        }
        m.insert("reason".to_owned(), self.reason.clone());
        m.insert(
            "hub_discarded".to_owned(),
            self.hub_discarded
                .map_or_else(|| "unknown".to_owned(), |n| n.to_string()),
        );
        m.insert("seq_missing".to_owned(), self.seq_missing().to_string());
        m.insert("lost".to_owned(), self.lost().to_string());
        m.insert(
            "sources".to_owned(),
            serde_json::to_string(&self.sources).unwrap_or_default(),
        );
        m
    }

    /// Reads a record back; a damaged one is None (reported, not fatal).
    pub fn from_metadata(m: &BTreeMap<String, String>) -> Option<Gap> {
        if !KEYS.iter().any(|k| m.contains_key(*k)) {
            return None;
        }
        Some(Gap {
            start: m.get("start")?.parse().ok()?,
            end: match m.get("end") {
                Some(e) => Some(e.parse().ok()?),
                None => None,
            },
            reason: m.get("reason").cloned().unwrap_or_default(),
            hub_discarded: m.get("hub_discarded").and_then(|n| n.parse().ok()),
            sources: serde_json::from_str(m.get("sources")?).ok()?,
        })
    }
}

/// How long after the reconnection a gap waits for its sources and the
/// hub's count before it is written with what is known.
pub const SETTLE: Duration = Duration::from_secs(3);

/// A gap being recorded by the writer: opened at the disconnection, ended
/// at the reconnection, written once every source heard before it has
/// been heard again and the hub has told its count, or `SETTLE` after the
/// reconnection, whichever is first.
#[derive(Debug)]
pub(crate) struct PendingGap {
    pub gap: Gap,
    reconnected: Option<Instant>,
}

impl PendingGap {
    pub fn open(start: u64, reason: &str, last_seq: &HashMap<String, u64>) -> PendingGap {
        let sources = last_seq
            .iter()
            .map(|(s, &after)| {
                (
                    s.clone(),
                    SourceGap {
                        after,
                        resumed: None,
                    },
                )
            })
            .collect();
        PendingGap {
            gap: Gap {
                start,
                end: None,
                reason: reason.to_owned(),
                hub_discarded: None,
                sources,
            },
            reconnected: None,
        }
    }

    pub fn end(&mut self, at: u64) {
        self.gap.end = Some(at);
        self.reconnected = Some(Instant::now());
    }

    /// A frame logged while the gap is open: the first seq of each source.
    pub fn saw(&mut self, source: &str, seq: u64) {
        if let Some(s) = self.gap.sources.get_mut(source) {
            s.resumed.get_or_insert(seq);
        }
    }

    pub fn settled(&self) -> bool {
        let Some(since) = self.reconnected else {
            return false;
        };
        let all_back = self.gap.sources.values().all(|s| s.resumed.is_some());
        (all_back && self.gap.hub_discarded.is_some()) || since.elapsed() >= SETTLE
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn gap() -> Gap {
        let mut sources = BTreeMap::new();
        sources.insert(
            "sim".to_owned(),
            SourceGap {
                after: 506,
                resumed: Some(1020),
            },
        );
        sources.insert(
            "gone".to_owned(),
            SourceGap {
                after: 7,
                resumed: None,
            },
        );
        sources.insert(
            "restarted".to_owned(),
            SourceGap {
                after: 90,
                resumed: Some(0),
            },
        );
        Gap {
            start: 1_000_000_000,
            end: Some(11_080_000_000),
            reason: "hub closed the connection".into(),
            hub_discarded: Some(300),
            sources,
        }
    }

    #[test]
    fn counts_take_the_larger_of_the_hub_and_the_seq_numbers() {
        let mut g = gap();
        assert_eq!(g.seq_missing(), 513);
        assert_eq!(g.lost(), 513);
        g.hub_discarded = Some(600);
        assert_eq!(g.lost(), 600);
        g.hub_discarded = None;
        assert_eq!(g.lost(), 513);
        assert!((g.duration_s() - 10.08).abs() < 1e-9);
    }

    #[test]
    fn a_record_reads_back_as_written() {
        let g = gap();
        let m = g.to_metadata();
        assert_eq!(m["lost"], "513");
        assert_eq!(Gap::from_metadata(&m), Some(g.clone()));
        let mut unknown = g;
        unknown.hub_discarded = None;
        unknown.end = None;
        let m = unknown.to_metadata();
        assert_eq!(m["hub_discarded"], "unknown");
        assert_eq!(Gap::from_metadata(&m), Some(unknown));
    }

    #[test]
    fn a_pending_gap_settles_once_all_sources_are_back_and_the_hub_spoke() {
        let last: HashMap<String, u64> = [("a".to_owned(), 5), ("b".to_owned(), 9)].into();
        let mut p = PendingGap::open(100, "gone", &last);
        p.saw("a", 8);
        p.saw("b", 10);
        assert!(!p.settled(), "not reconnected yet");
        p.end(200);
        assert!(!p.settled(), "the hub has not told its count");
        p.gap.hub_discarded = Some(2);
        assert!(p.settled());
        p.saw("a", 20);
        assert_eq!(p.gap.sources["a"].resumed, Some(8), "the first seq counts");
        assert_eq!(p.gap.seq_missing(), 2);
    }

    #[test]
    fn a_damaged_record_is_none() {
        let mut m = gap().to_metadata();
        m.insert("sources".into(), "{not json".into());
        assert_eq!(Gap::from_metadata(&m), None);
        m.insert("sources".into(), "{}".into());
        m.insert("start".into(), "-3".into());
        assert_eq!(Gap::from_metadata(&m), None);
        assert_eq!(Gap::from_metadata(&BTreeMap::new()), None);
    }
}
