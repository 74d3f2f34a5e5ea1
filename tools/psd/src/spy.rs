//! The spy panel's table, as MOOS's uXMS: one row per (name, source) with
//! its count, rate and latest value. Ingest only counts and keeps the
//! frame (a cheap shared buffer); decoding to text happens when a browser
//! looks, at most once per new frame, so a flood costs the bus side little.

use std::collections::HashMap;
use std::time::{Duration, Instant};

use oberon_client::RawMessage;
use oberon_protocol::glob::glob_match;
use oberon_protocol::payloads::payload_to_json;
use serde::Serialize;

/// Characters of a decoded value shown in the panel.
const VALUE_CHARS: usize = 300;

#[derive(Debug)]
struct Row {
    count: u64,
    window_start: Instant,
    in_window: u64,
    rate: f64,
    last: RawMessage,
    last_at: Instant,
    /// The decoded latest value, filled on first look.
    text: Option<String>,
}

impl Row {
    fn rate(&self, now: Instant) -> f64 {
        let since = now.saturating_duration_since(self.window_start);
        if since >= Duration::from_secs(2) {
            0.0
        } else if since >= Duration::from_secs(1) {
            self.in_window as f64 / since.as_secs_f64()
        } else {
            self.rate
        }
    }
}

/// One row as the page shows it.
#[derive(Debug, Serialize)]
pub struct SpyRowView {
    pub name: String,
    pub source: String,
    pub dest: Option<String>,
    pub count: u64,
    pub rate: f64,
    pub age: f64,
    pub value: String,
}

#[derive(Debug)]
pub struct SpyTable {
    rows: HashMap<String, HashMap<String, Row>>,
    len: usize,
    cap: usize,
    /// Frames not given a row because the table was full.
    pub overflow: u64,
}

impl SpyTable {
    pub fn new(cap: usize) -> SpyTable {
        SpyTable {
            rows: HashMap::new(),
            len: 0,
            cap,
            overflow: 0,
        }
    }

    pub fn hit(&mut self, msg: &RawMessage, now: Instant) {
        let h = msg.header();
        if let Some(row) = self
            .rows
            .get_mut(h.name)
            .and_then(|by_source| by_source.get_mut(h.source))
        {
            let since = now.saturating_duration_since(row.window_start);
            if since >= Duration::from_secs(1) {
                row.rate = row.in_window as f64 / since.as_secs_f64();
                row.window_start = now;
                row.in_window = 0;
            }
            row.in_window += 1;
            row.count += 1;
            row.last = msg.clone();
            row.last_at = now;
            row.text = None;
            return;
        }
        if self.len >= self.cap {
            self.overflow += 1;
            return;
        }
        self.len += 1;
        self.rows.entry(h.name.to_owned()).or_default().insert(
            h.source.to_owned(),
            Row {
                count: 1,
                window_start: now,
                in_window: 1,
                rate: 0.0,
                last: msg.clone(),
                last_at: now,
                text: None,
            },
        );
    }

    /// The rows matching both globs, sorted by name then source, at most
    /// `limit`; also how many matched in all.
    pub fn view(
        &mut self,
        name_glob: &str,
        source_glob: &str,
        limit: usize,
        now: Instant,
    ) -> (Vec<SpyRowView>, usize) {
        let mut keys: Vec<(&String, &String)> = Vec::new();
        for (name, by_source) in &self.rows {
            if !glob_match(name_glob, name) {
                continue;
            }
            for source in by_source.keys() {
                if glob_match(source_glob, source) {
                    keys.push((name, source));
                }
            }
        }
        keys.sort();
        let matched = keys.len();
        let keys: Vec<(String, String)> = keys
            .into_iter()
            .take(limit)
            .map(|(n, s)| (n.clone(), s.clone()))
            .collect();
        let mut out = Vec::with_capacity(keys.len());
        for (name, source) in keys {
            let Some(row) = self
                .rows
                .get_mut(&name)
                .and_then(|by_source| by_source.get_mut(&source))
            else {
                continue;
            };
            let text = row.text.get_or_insert_with(|| describe(&row.last)).clone();
            out.push(SpyRowView {
                dest: row.last.header().dest.map(str::to_owned),
                count: row.count,
                rate: row.rate(now),
                age: now.saturating_duration_since(row.last_at).as_secs_f64(),
                value: text,
                name,
                source,
            });
        }
        (out, matched)
    }
}

/// The latest value as short text: decoded JSON where the type is known.
fn describe(msg: &RawMessage) -> String {
    let h = msg.header();
    let mut s = match payload_to_json(h.name, h.schema, msg.payload()) {
        Ok(v) => v.to_string(),
        Err(e) => format!("<{e}>"),
    };
    if s.len() > VALUE_CHARS {
        let mut cut = VALUE_CHARS;
        while !s.is_char_boundary(cut) {
            cut -= 1;
        }
        s.truncate(cut);
        s.push_str("...");
    }
    s
}
