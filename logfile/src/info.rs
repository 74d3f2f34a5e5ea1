//! `log info`: what a log holds. From the summary when the file was closed
//! cleanly (quick on any size), else by scanning every chunk.

use std::collections::BTreeMap;
use std::path::Path;

use oberon_protocol::payloads::payload_codec;
use serde::Serialize;

use crate::format::{rfc3339, META_END, META_GAP};
use crate::gap::Gap;
use crate::index::read_index;
use crate::reader::LogReader;
use crate::LogError;

#[derive(Debug, Clone, Serialize)]
pub struct ChannelInfo {
    pub name: String,
    pub source: String,
    pub type_name: String,
    pub count: u64,
    /// Messages per second over the log's duration.
    pub rate_hz: f64,
}

#[derive(Debug, Clone, Serialize)]
pub struct LogInfo {
    pub file: String,
    pub size: u64,
    /// True when read from the summary; false when scanned.
    pub indexed: bool,
    /// True when the file was closed cleanly (it has its summary).
    pub clean: bool,
    pub start: u64,
    pub end: u64,
    pub start_utc: String,
    pub end_utc: String,
    pub duration_s: f64,
    pub messages: u64,
    pub chunks: u64,
    pub compressed_bytes: u64,
    pub uncompressed_bytes: u64,
    pub channels: Vec<ChannelInfo>,
    /// Frames the hub dropped for the logger (known after a clean close).
    pub drops: Option<u64>,
    /// Missing seq numbers per source.
    pub seq_gaps: BTreeMap<String, u64>,
    pub metadata: BTreeMap<String, BTreeMap<String, String>>,
    /// Times the logger lost its link and frames with it (`oberon.gap`).
    pub gaps: Vec<Gap>,
    /// Damage found while scanning.
    pub problems: Vec<String>,
}

/// Reads the summary if there is one (unless `scan`), else every chunk.
pub fn log_info(path: &Path, scan: bool) -> Result<LogInfo, LogError> {
    let mut file = std::fs::File::open(path).map_err(|e| LogError::io(path, "cannot open", e))?;
    let size = file
        .metadata()
        .map_err(|e| LogError::io(path, "cannot stat", e))?
        .len();
    let index = if scan { None } else { read_index(&mut file) };
    let mut info = match index {
        Some(index) => {
            let mut info = empty(path, size, true, true, index.start, index.end);
            info.messages = index.messages;
            info.chunks = index.chunks.len() as u64;
            info.compressed_bytes = index.chunks.iter().map(|c| c.compressed).sum();
            info.uncompressed_bytes = index.chunks.iter().map(|c| c.uncompressed).sum();
            for c in &index.channels {
                info.channels.push(ChannelInfo {
                    name: c.name.clone(),
                    source: c.source.clone(),
                    type_name: c.type_name.clone(),
                    count: index.counts.get(&c.id).copied().unwrap_or(0),
                    rate_hz: 0.0,
                });
            }
            take_metadata(&mut info, index.metadata);
            info
        }
        None => scan_info(path, size)?,
    };
    if let Some(end) = info.metadata.get(META_END) {
        info.drops = end.get("drops").and_then(|d| d.parse().ok());
        if info.indexed {
            if let Some(gaps) = end.get("seq_gaps") {
                info.seq_gaps = serde_json::from_str(gaps).unwrap_or_default();
            }
        }
    }
    let d = info.duration_s;
    for c in &mut info.channels {
        c.rate_hz = if d > 0.0 { c.count as f64 / d } else { 0.0 };
    }
    info.channels
        .sort_by(|a, b| (&a.name, &a.source).cmp(&(&b.name, &b.source)));
    Ok(info)
}

fn empty(path: &Path, size: u64, indexed: bool, clean: bool, start: u64, end: u64) -> LogInfo {
    LogInfo {
        file: path.display().to_string(),
        size,
        indexed,
        clean,
        start,
        end,
        start_utc: rfc3339(start),
        end_utc: rfc3339(end),
        duration_s: end.saturating_sub(start) as f64 / 1e9,
        messages: 0,
        chunks: 0,
        compressed_bytes: 0,
        uncompressed_bytes: 0,
        channels: Vec::new(),
        drops: None,
        seq_gaps: BTreeMap::new(),
        metadata: BTreeMap::new(),
        gaps: Vec::new(),
        problems: Vec::new(),
    }
}

/// Metadata by name, gap records apart (there may be many).
fn take_metadata(info: &mut LogInfo, records: Vec<(String, BTreeMap<String, String>)>) {
    for (name, pairs) in records {
        if name != META_GAP {
            info.metadata.insert(name, pairs);
            continue;
        }
        match Gap::from_metadata(&pairs) {
            Some(gap) => info.gaps.push(gap),
            None => info
                .problems
                .push(format!("damaged {META_GAP} record: {pairs:?}")),
        }
    }
}

fn scan_info(path: &Path, size: u64) -> Result<LogInfo, LogError> {
    let mut reader = LogReader::open(path)?;
    let mut counts: BTreeMap<(String, String, u32), u64> = BTreeMap::new();
    let mut last_seq: BTreeMap<String, u64> = BTreeMap::new();
    let mut gaps: BTreeMap<String, u64> = BTreeMap::new();
    let (mut start, mut end, mut messages, mut bytes) = (u64::MAX, 0u64, 0u64, 0u64);
    let mut problems = Vec::new();
    for item in reader.by_ref() {
        let rec = match item {
            Ok(r) => r,
            Err(p) => {
                problems.push(p.to_string());
                continue;
            }
        };
        let Ok(h) = rec.frame.header() else { continue };
        *counts
            .entry((h.name.to_owned(), h.source.to_owned(), h.schema))
            .or_default() += 1;
        if let Some(last) = last_seq.get(h.source) {
            if h.seq > last + 1 {
                *gaps.entry(h.source.to_owned()).or_default() += h.seq - last - 1;
            }
        }
        last_seq.insert(h.source.to_owned(), h.seq);
        start = start.min(rec.log_time);
        end = end.max(rec.log_time);
        messages += 1;
        bytes += rec.frame.wire_len() as u64;
    }
    if messages == 0 {
        start = 0;
    }
    let state = reader.state();
    let mut info = empty(path, size, false, state.clean_end, start, end);
    info.messages = messages;
    info.uncompressed_bytes = bytes;
    info.seq_gaps = gaps;
    info.problems = problems;
    take_metadata(&mut info, state.metadata.clone());
    for ((name, source, schema), count) in counts {
        info.channels.push(ChannelInfo {
            name,
            source,
            type_name: payload_codec(schema)
                .map_or("unknown", |c| c.type_name)
                .to_owned(),
            count,
            rate_hz: 0.0,
        });
    }
    Ok(info)
}

/// `lost:` and one line per gap: the frames the logger's disconnections cost.
fn lost_text(gaps: &[Gap]) -> String {
    let lost: u64 = gaps.iter().map(Gap::lost).sum();
    let plural = if gaps.len() == 1 { "" } else { "s" };
    let mut out = format!(
        "lost:      {lost} frames in {} gap{plural} (logger disconnected)",
        gaps.len()
    );
    for g in gaps {
        let hub = g
            .hub_discarded
            .map_or_else(|| "unknown".to_owned(), |n| n.to_string());
        out.push_str(&format!(
            "\ngap:       {} for {:.3} s: {} frames lost ({hub} discarded by the hub, {} missing seq numbers): {}",
            rfc3339(g.start),
            g.duration_s(),
            g.lost(),
            g.seq_missing(),
            g.reason
        ));
    }
    out
}

/// The text `oberon log info` prints.
pub fn info_text(info: &LogInfo) -> String {
    use std::fmt::Write;
    let mut out = String::new();
    let _ = writeln!(
        out,
        "file:      {} ({} bytes{})",
        info.file,
        info.size,
        if info.clean {
            ""
        } else {
            ", not closed cleanly: scanned"
        }
    );
    let _ = writeln!(out, "start:     {}", info.start_utc);
    let _ = writeln!(out, "end:       {}", info.end_utc);
    let _ = writeln!(out, "duration:  {:.3} s", info.duration_s);
    let _ = writeln!(out, "messages:  {}", info.messages);
    if info.chunks > 0 {
        let _ = writeln!(
            out,
            "chunks:    {} ({} bytes compressed, {} uncompressed)",
            info.chunks, info.compressed_bytes, info.uncompressed_bytes
        );
    }
    match info.drops {
        Some(d) => {
            let _ = writeln!(out, "drops:     {d}");
        }
        None => {
            let _ = writeln!(out, "drops:     unknown (no end record)");
        }
    }
    if !info.gaps.is_empty() {
        let _ = writeln!(out, "{}", lost_text(&info.gaps));
    }
    if !info.seq_gaps.is_empty() {
        let gaps: Vec<String> = info
            .seq_gaps
            .iter()
            .map(|(s, n)| format!("{s}: {n}"))
            .collect();
        // A source's seq counts its point-to-point messages too, which the
        // logger never receives: a skip is a loss only if the hub dropped
        // frames for the logger.
        let skipped: u64 = info.seq_gaps.values().sum();
        let lost = info.drops.unwrap_or(0).min(skipped);
        let text = if lost == 0 {
            format!("{skipped} point-to-point, not logged ({})", gaps.join(", "))
        } else {
            format!(
                "{} point-to-point, not logged, and {lost} lost (the hub's drops) ({})",
                skipped - lost,
                gaps.join(", ")
            )
        };
        let _ = writeln!(out, "seq skips: {text}");
    }
    for (name, pairs) in &info.metadata {
        for (k, v) in pairs {
            let shown = if v.len() > 80 || v.contains('\n') {
                format!("({} bytes)", v.len())
            } else {
                v.clone()
            };
            let _ = writeln!(out, "meta:      {name}.{k} = {shown}");
        }
    }
    let _ = writeln!(
        out,
        "{:<20} {:<20} {:<18} {:>10} {:>10}",
        "name", "source", "type", "count", "rate Hz"
    );
    for c in &info.channels {
        let _ = writeln!(
            out,
            "{:<20} {:<20} {:<18} {:>10} {:>10.2}",
            c.name, c.source, c.type_name, c.count, c.rate_hz
        );
    }
    for p in &info.problems {
        let _ = writeln!(out, "damage:    {p}");
    }
    out
}
