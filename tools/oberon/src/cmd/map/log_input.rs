//! `map run` over an MCAP log of the suite (written by `oberon logger`): the messages
//! the mapper uses become events, timed by their header stamps (seconds from the
//! first message):
//! - LANDMARK_OBS: a heading event with the heading it carries, then the landmark;
//! - HEADING: a heading event;
//! - THRUSTER_CMD: moving events, as the `gpf` process decides them (the
//!   surge demand |port + starboard| / 2 above [`MOVING_THRESHOLD`], still [`SETTLE`]
//!   seconds after);
//! - SIM_TRUTH and SIM_WORLD: truth, for the metrics only.
//!
//! Damaged parts of the log are skipped and counted (the reader reports them).

use std::path::Path;

use anyhow::Context;
use oberon_gpf::Event;
use oberon_logger::LogReader;
use oberon_protocol::payloads::{
    Heading, LandmarkObs, SimTruth, SimWorld, ThrusterCmd, HEADING, LANDMARK_OBS, SIM_TRUTH,
    SIM_WORLD, THRUSTER_CMD,
};
use oberon_protocol::{codec, HeaderRef, Payload, Topic};

/// Thruster demand above which the vehicle moves (the process's default).
pub const MOVING_THRESHOLD: f64 = 0.05;
/// Seconds after the last moving command until the vehicle counts as still.
pub const SETTLE: f64 = 2.0;

/// What the conversion skipped.
#[derive(Debug, Default, Clone)]
pub struct LogNotes {
    pub messages: u64,
    pub used: u64,
    pub undecodable: u64,
    pub damaged: Vec<String>,
}

fn decode<T: Payload>(topic: &Topic<T>, h: &HeaderRef<'_>, payload: &[u8]) -> Option<T> {
    if h.schema != topic.schema() {
        return None;
    }
    codec::decode_exact::<T>(payload, "payload").ok()
}

/// Reads the mapper's events from the log at `path`.
pub fn read_log(path: &Path) -> anyhow::Result<(Vec<Event>, LogNotes)> {
    let reader = LogReader::open(path).with_context(|| format!("map run: {}", path.display()))?;
    let mut notes = LogNotes::default();
    let mut events = Vec::new();
    let mut t0: Option<u64> = None;
    let mut world_seen = false;
    let (mut moving, mut last_active) = (false, f64::NEG_INFINITY);
    for item in reader {
        let rec = match item {
            Ok(r) => r,
            Err(p) => {
                notes.damaged.push(p.to_string());
                continue;
            }
        };
        notes.messages += 1;
        let Ok(h) = rec.frame.header() else {
            notes.undecodable += 1;
            continue;
        };
        let t0 = *t0.get_or_insert(h.stamp);
        let t = (i128::from(h.stamp) - i128::from(t0)) as f64 * 1e-9;
        let payload = rec.frame.payload();
        // Some(decoded) for the messages the mapper uses, None for the others
        let used: Option<bool> = match h.name {
            "LANDMARK_OBS" => Some(
                decode::<LandmarkObs>(&LANDMARK_OBS, &h, payload)
                    .map(|o| {
                        events.push(Event::Heading {
                            t,
                            psi: o.heading,
                            sigma: o.sigma_heading,
                        });
                        events.push(Event::Landmark {
                            t,
                            range: o.range,
                            bearing: o.bearing,
                            sigma_range: o.sigma_range,
                            sigma_bearing: o.sigma_bearing,
                            label: o.label,
                        });
                    })
                    .is_some(),
            ),
            "HEADING" => Some(
                decode::<Heading>(&HEADING, &h, payload)
                    .map(|v| {
                        events.push(Event::Heading {
                            t,
                            psi: v.heading,
                            sigma: v.sigma,
                        })
                    })
                    .is_some(),
            ),
            "THRUSTER_CMD" => Some(
                decode::<ThrusterCmd>(&THRUSTER_CMD, &h, payload)
                    .map(|c| {
                        let active = (0.5 * (c.port + c.starboard)).abs() > MOVING_THRESHOLD;
                        if active {
                            last_active = t;
                            if !moving {
                                moving = true;
                                events.push(Event::Moving { t, moving: true });
                            }
                        } else if moving && t - last_active >= SETTLE {
                            moving = false;
                            events.push(Event::Moving {
                                t: last_active + SETTLE,
                                moving: false,
                            });
                        }
                    })
                    .is_some(),
            ),
            "SIM_TRUTH" => Some(
                decode::<SimTruth>(&SIM_TRUTH, &h, payload)
                    .map(|v| {
                        events.push(Event::Truth {
                            t,
                            x: v.x,
                            y: v.y,
                            psi: v.psi,
                        })
                    })
                    .is_some(),
            ),
            "SIM_WORLD" => Some(
                decode::<SimWorld>(&SIM_WORLD, &h, payload)
                    .map(|w| {
                        if !world_seen {
                            world_seen = true;
                            events.extend(w.landmarks.iter().map(|l| Event::LandmarkTruth {
                                id: l.id,
                                x: l.x,
                                y: l.y,
                            }));
                        }
                    })
                    .is_some(),
            ),
            _ => None,
        };
        match used {
            Some(true) => notes.used += 1,
            Some(false) => notes.undecodable += 1,
            None => {}
        }
    }
    anyhow::ensure!(
        events.iter().any(|e| matches!(e, Event::Landmark { .. })),
        "map run: {}: no LANDMARK_OBS in the log ({} messages read)",
        path.display(),
        notes.messages
    );
    Ok((events, notes))
}
