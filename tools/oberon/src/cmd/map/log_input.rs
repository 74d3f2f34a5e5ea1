//! `map run` over an MCAP log of the suite (written by `oberon logger`): every logged
//! frame, in the order the logger received it (the hub's order, which is the order the
//! live `gpf` process received it too), goes through the same [`Feed`] as the live
//! process. So the maps equal the ones the live process (or one fed a replay of the
//! log with `--original-stamps`) published, given the same settings. The settings
//! start from the live process's defaults and the mission stored in the log's
//! metadata (its `[gpf]` table and `[mission].time_scale`), then the command line's.
//! SIM_TRUTH and SIM_WORLD give the truth, for the metrics only.
//!
//! Damaged parts of the log are skipped and counted (the reader reports them).

use std::path::Path;

use anyhow::Context;
use oberon_gpf::mapper::History;
use oberon_gpf::offline::OfflineResult;
use oberon_gpf::{Event, Feed, FeedConfig};
use oberon_logfile::format::META_MISSION;
use oberon_logfile::LogReader;
use oberon_protocol::payloads::{SimTruth, SimWorld, SIM_TRUTH, SIM_WORLD};
use oberon_protocol::{codec, HeaderRef, Payload, Topic};

use super::filter_args::FilterArgs;

/// What the conversion skipped.
#[derive(Debug, Default, Clone)]
pub struct LogNotes {
    pub messages: u64,
    pub used: u64,
    pub undecodable: u64,
    pub damaged: Vec<String>,
}

/// A run over a log.
#[derive(Debug)]
pub struct LogRun {
    /// The truth as events (for the figures).
    pub events: Vec<Event>,
    pub result: OfflineResult,
    pub history: History,
    /// The settings used.
    pub config: FeedConfig,
    /// Where the mission came from, if the log had one.
    pub mission: Option<String>,
    pub notes: LogNotes,
}

fn decode<T: Payload>(topic: &Topic<T>, h: &HeaderRef<'_>, payload: &[u8]) -> Option<T> {
    if h.schema != topic.schema() {
        return None;
    }
    codec::decode_exact::<T>(payload, "payload").ok()
}

/// Runs both filters over the log at `path`, as the live process would have.
pub fn run_log(path: &Path, filter: &FilterArgs) -> anyhow::Result<LogRun> {
    let mut reader =
        LogReader::open(path).with_context(|| format!("map run: {}", path.display()))?;
    let mut notes = LogNotes::default();
    let mut records = Vec::new();
    for item in reader.by_ref() {
        match item {
            Ok(r) => records.push(r),
            Err(p) => notes.damaged.push(p.to_string()),
        }
    }
    // the settings: the live defaults, the log's mission, the command line
    let mut cfg = FeedConfig::default();
    let mut mission = None;
    if let Some((_, m)) = reader
        .state()
        .metadata
        .iter()
        .find(|(name, _)| name == META_MISSION)
    {
        if let Some(text) = m.get("text") {
            let origin = format!(
                "the mission in {} ({})",
                path.display(),
                m.get("path").map_or("?", String::as_str)
            );
            let g = crate::cmd::gpf::parse_mission(text, &origin)?;
            crate::cmd::gpf::apply_mission_feed(&mut cfg, &g, Path::new(&origin))?;
            mission = Some(origin);
        }
    }
    cfg.mapper = filter.apply(cfg.mapper)?;
    cfg.truth = true;
    let scale = cfg.time_scale;
    let time = |stamp: u64| stamp as f64 * 1e-9 * scale;
    // truth events for the figures (and the initial pose when asked for)
    let mut events = Vec::new();
    let mut world_seen = false;
    for rec in &records {
        let Ok(h) = rec.frame.header() else { continue };
        match h.name {
            "SIM_TRUTH" => {
                if let Some(v) = decode::<SimTruth>(&SIM_TRUTH, &h, rec.frame.payload()) {
                    events.push(Event::Truth {
                        t: time(h.stamp),
                        x: v.x,
                        y: v.y,
                        psi: v.psi,
                    });
                }
            }
            "SIM_WORLD" if !world_seen => {
                if let Some(w) = decode::<SimWorld>(&SIM_WORLD, &h, rec.frame.payload()) {
                    world_seen = true;
                    events.extend(w.landmarks.iter().map(|l| Event::LandmarkTruth {
                        id: l.id,
                        x: l.x,
                        y: l.y,
                    }));
                }
            }
            _ => {}
        }
    }
    let initial = if cfg.mapper.initial_from_truth {
        events.iter().find_map(|e| match *e {
            Event::Truth { x, y, psi, .. } => Some([x, y, psi]),
            _ => None,
        })
    } else {
        None
    };
    let mut feed = Feed::new(cfg.clone(), initial, true)
        .with_context(|| format!("map run: {}", path.display()))?;
    let mut out = Vec::new();
    let mut landmarks = 0u64;
    for rec in &records {
        notes.messages += 1;
        let Ok(h) = rec.frame.header() else {
            notes.undecodable += 1;
            continue;
        };
        landmarks += u64::from(h.name == "LANDMARK_OBS");
        let rejected = feed.rejected;
        out.clear();
        if feed.frame(&h, rec.frame.payload(), &mut out) {
            notes.used += 1;
        } else if feed.rejected > rejected {
            notes.undecodable += 1;
        }
    }
    anyhow::ensure!(
        landmarks > 0,
        "map run: {}: no LANDMARK_OBS in the log ({} messages read)",
        path.display(),
        notes.messages
    );
    let (result, history) = feed
        .finish()
        .with_context(|| format!("map run: {}", path.display()))?;
    Ok(LogRun {
        events,
        result,
        history,
        config: cfg,
        mission,
        notes,
    })
}
