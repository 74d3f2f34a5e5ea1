//! One browser's view of the state: cursors into every history and the
//! versions it has, so that each update carries only what is new (the
//! first one carries everything retained). Built under the state lock at
//! the session's own pace; the bus side never waits for it.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::time::{Duration, Instant};

use serde_json::{json, Map, Value};

use crate::state::{Latest, State, SERIES, SONAR_CELLS, TRACKS};

/// How often a browser gets the spy table (it is decoded text).
const SPY_EVERY: Duration = Duration::from_millis(500);
/// Spy rows sent at most.
const SPY_ROWS: usize = 200;

/// What one browser has already been sent.
#[derive(Debug)]
pub struct Cursors {
    first: bool,
    series: BTreeMap<&'static str, u64>,
    tracks: BTreeMap<&'static str, u64>,
    sonar: u64,
    returns: u64,
    landmarks: u64,
    events: u64,
    versions: BTreeMap<&'static str, u64>,
    pub spy_name: String,
    pub spy_source: String,
    spy_due: Option<Instant>,
}

impl Default for Cursors {
    fn default() -> Self {
        Cursors {
            first: true,
            series: BTreeMap::new(),
            tracks: BTreeMap::new(),
            sonar: 0,
            returns: 0,
            landmarks: 0,
            events: 0,
            versions: BTreeMap::new(),
            spy_name: "*".into(),
            spy_source: "*".into(),
            spy_due: None,
        }
    }
}

impl Cursors {
    /// Sends the spy table at the next update (the filter changed).
    pub fn spy_now(&mut self) {
        self.spy_due = None;
    }
}

/// Seconds relative to the epoch shown with millisecond resolution.
fn ms(t: f64) -> f64 {
    (t * 1000.0).round() / 1000.0
}

fn short(v: f64) -> f64 {
    (v * 1e4).round() / 1e4
}

fn hex(bins: &[u8]) -> String {
    let mut s = String::with_capacity(bins.len() * 2);
    for b in bins {
        let _ = write!(s, "{b:02x}");
    }
    s
}

/// The next update for this browser, as JSON text.
pub fn update(state: &mut State, c: &mut Cursors, now: Instant) -> String {
    let mut out = Map::new();
    out.insert("type".into(), "update".into());
    out.insert("reset".into(), c.first.into());
    out.insert("now".into(), ms(state.now).into());
    out.insert("link".into(), json!(state.link));

    let mut series = Map::new();
    for &id in SERIES {
        let Some(s) = state.series.get(id) else {
            continue;
        };
        let cursor = c.series.entry(id).or_insert(0);
        let pts: Vec<[f64; 2]> = s
            .points
            .since(*cursor)
            .map(|p| [ms(p[0]), short(p[1])])
            .collect();
        *cursor = s.points.next_seq();
        if !pts.is_empty() {
            series.insert(id.into(), json!(pts));
        }
    }
    out.insert("series".into(), series.into());

    let mut tracks = Map::new();
    for &id in TRACKS {
        let Some(s) = state.tracks.get(id) else {
            continue;
        };
        let cursor = c.tracks.entry(id).or_insert(0);
        let pts: Vec<[f64; 2]> = s
            .points
            .since(*cursor)
            .map(|p| [short(p[1]), short(p[2])])
            .collect();
        *cursor = s.points.next_seq();
        if !pts.is_empty() {
            tracks.insert(id.into(), json!(pts));
        }
    }
    out.insert("tracks".into(), tracks.into());

    let sonar = &state.sonar;
    let rows: Vec<Value> = sonar
        .rows
        .iter()
        .enumerate()
        .filter(|(_, r)| r.seq > c.sonar)
        .map(|(i, r)| json!([i, short(r.bearing), short(r.max_range), hex(&r.bins)]))
        .collect();
    c.sonar = sonar.seq;
    let returns: Vec<[f64; 3]> = sonar
        .returns
        .since(c.returns)
        .map(|p| [ms(p[0]), short(p[1]), short(p[2])])
        .collect();
    c.returns = sonar.returns.next_seq();
    let mut so = json!({
        "cells": SONAR_CELLS,
        "sweep": sonar.sweep,
        "rows": rows,
        "returns": returns,
    });
    // The landmarks to draw, whole, when they changed: those of the
    // latest turn of the head (see `state::Sonar`).
    if c.landmarks != sonar.landmarks_version {
        c.landmarks = sonar.landmarks_version;
        let landmarks: Vec<[f64; 4]> = sonar
            .landmarks
            .iter()
            .map(|p| [ms(p[0]), short(p[1]), short(p[2]), p[3]])
            .collect();
        so["landmarks"] = json!(landmarks);
    }
    out.insert("sonar".into(), so);

    let events: Vec<&Value> = state.events.since(c.events).collect();
    if !events.is_empty() {
        out.insert("events".into(), json!(events));
    }
    c.events = state.events.next_seq();

    let latest: [(&'static str, &Latest); 10] = [
        ("hub", &state.hub),
        ("pid", &state.pid),
        ("pid_commands", &state.pid_commands),
        ("relative", &state.relative),
        ("gpf", &state.gpf),
        ("amf", &state.amf),
        ("world", &state.world),
        ("truth", &state.truth),
        ("logger", &state.logger),
        ("playback", &state.playback),
    ];
    for (key, l) in latest {
        let have = c.versions.entry(key).or_insert(0);
        if l.version != *have {
            *have = l.version;
            if let Some(v) = &l.value {
                out.insert(key.into(), v.clone());
            }
        }
    }

    if c.spy_due.is_none_or(|due| now >= due) {
        c.spy_due = Some(now + SPY_EVERY);
        let (rows, matched) = state.spy.view(&c.spy_name, &c.spy_source, SPY_ROWS, now);
        out.insert(
            "spy".into(),
            json!({
                "name": c.spy_name,
                "source": c.spy_source,
                "matched": matched,
                "rows": rows,
                "overflow": state.spy.overflow,
            }),
        );
    }
    c.first = false;
    Value::Object(out).to_string()
}

#[cfg(test)]
mod tests {
    use super::*;
    use oberon_client::RawMessage;
    use oberon_protocol::frame::message_frame;
    use oberon_protocol::payloads::{Heading, HubStatus, ProcessStatus, SonarPing};
    use oberon_protocol::{HeaderRef, Payload};

    fn msg<T: Payload>(name: &str, source: &str, t: f64, value: &T) -> RawMessage {
        let header = HeaderRef {
            name,
            source,
            dest: None,
            seq: 1,
            stamp: (t * 1e9) as u64,
            schema: T::SCHEMA,
        };
        RawMessage {
            frame: message_frame(&header, value).expect("encodes"),
        }
    }

    fn parse(text: &str) -> Value {
        serde_json::from_str(text).expect("the view is JSON")
    }

    #[test]
    fn updates_carry_only_what_is_new() {
        let mut state = State::new("127.0.0.1:7500");
        let now = Instant::now();
        let t0 = 1.8e9;
        for k in 0..10 {
            let h = Heading {
                heading: 0.1 * k as f64,
                sigma: 0.01,
            };
            state.ingest(&msg("HEADING", "sampler", t0 + k as f64, &h), now);
        }
        let ping = SonarPing {
            bearing: 0.5,
            max_range: 20.0,
            bins: vec![0, 7, 255],
        };
        state.ingest(&msg("SONAR_PING", "sonar", t0 + 9.5, &ping), now);
        let status = HubStatus {
            processes: vec![ProcessStatus {
                name: "sim".into(),
                ..ProcessStatus::default()
            }],
            ..HubStatus::default()
        };
        state.ingest(&msg("HUB_STATUS", "commhub", t0 + 9.6, &status), now);

        let mut c = Cursors::default();
        let first = parse(&update(&mut state, &mut c, now));
        assert_eq!(first["reset"], true);
        assert_eq!(
            first["series"]["heading"].as_array().map(Vec::len),
            Some(10)
        );
        assert_eq!(first["sonar"]["rows"][0][3], "0007ff");
        assert_eq!(first["hub"]["processes"][0]["name"], "sim");
        assert_eq!(
            first["events"][0]["name"], "sim",
            "present before we joined"
        );
        assert!(first["spy"]["rows"]
            .as_array()
            .is_some_and(|r| r.len() == 3));

        let h = Heading {
            heading: 3.0,
            sigma: 0.01,
        };
        state.ingest(&msg("HEADING", "sampler", t0 + 11.0, &h), now);
        let second = parse(&update(&mut state, &mut c, now));
        assert_eq!(second["reset"], false);
        let pts = second["series"]["heading"].as_array().expect("new points");
        assert_eq!(pts.len(), 1);
        assert!((pts[0][1].as_f64().unwrap_or(0.0) - 3.0f64.to_degrees()).abs() < 1e-3);
        assert!(second.get("hub").is_none(), "unchanged: not sent again");
        assert_eq!(second["sonar"]["rows"].as_array().map(Vec::len), Some(0));
        assert!(second.get("spy").is_none(), "the spy goes twice a second");
        assert_eq!(second["now"], t0 + 11.0);
    }

    #[test]
    fn garbage_is_counted_not_fatal() {
        let mut state = State::new("hub");
        let now = Instant::now();
        // A HEADING whose payload is another type, and one of the right
        // schema with bytes that do not decode.
        state.ingest(
            &msg("HEADING", "rogue", 1.0, &"not a heading".to_owned()),
            now,
        );
        let header = HeaderRef {
            name: "DEPTH",
            source: "rogue",
            dest: None,
            seq: 2,
            stamp: 2,
            schema: oberon_protocol::payloads::Depth::SCHEMA,
        };
        let frame = message_frame(&header, &[0xffu8; 3][..]).expect("encodes");
        state.ingest(&RawMessage { frame }, now);
        assert_eq!(state.link.undecodable, 2);
        assert_eq!(state.link.frames, 2);
        let mut c = Cursors::default();
        let v = parse(&update(&mut state, &mut c, now));
        assert_eq!(v["series"].as_object().map(|m| m.len()), Some(0));
        assert_eq!(v["spy"]["rows"].as_array().map(Vec::len), Some(2));
    }
}
