//! What the display keeps: rolling time histories, the latest sonar scan as
//! a polar image, the maps, the hub's window and the spy table. The bus
//! side writes it frame by frame; each browser session reads it at its own
//! pace (see `view`), so a slow browser never holds the bus up.

use std::collections::BTreeMap;
use std::f64::consts::TAU;
use std::time::Instant;

use oberon_client::RawMessage;
use oberon_protocol::codec;
use oberon_protocol::payloads::*;
use oberon_protocol::units::wrap_pi;
use oberon_protocol::Payload;
use serde::de::DeserializeOwned;
use serde_json::Value;

use crate::ring::Ring;
use crate::spy::SpyTable;

/// Longest selectable history window, seconds.
pub const RETAIN_S: f64 = 600.0;
/// At most this many points per second per series (decimation on ingest).
const SERIES_MIN_DT: f64 = 0.05;
const TRACK_MIN_DT: f64 = 0.1;
/// Bearing cells of the sonar image (0.9 degrees each, the default step).
pub const SONAR_CELLS: usize = 400;
/// Range bins kept per ping (max-pooled down from the head's bins).
pub const SONAR_BINS: usize = 256;
/// Landmarks kept at most (a turn of the head sees a few).
const SONAR_LANDMARKS: usize = 200;

/// The time-history series, by the id the page uses.
pub const SERIES: &[&str] = &[
    "heading",
    "heading_sp",
    "heading_truth",
    "depth",
    "depth_sp",
    "depth_truth",
    "port",
    "starboard",
    "vertical",
];

/// The tracks on the absolute map.
pub const TRACKS: &[&str] = &["truth", "gpf", "amf"];

/// One time history: (t seconds since the epoch, value) points.
#[derive(Debug)]
pub struct Series {
    pub points: Ring<[f64; 2]>,
    min_dt: f64,
}

impl Series {
    fn new(min_dt: f64, cap: usize) -> Series {
        Series {
            points: Ring::new(cap),
            min_dt,
        }
    }

    fn push(&mut self, t: f64, v: f64) {
        if !t.is_finite() || !v.is_finite() {
            return;
        }
        // At most one point per min_dt slot of time: a steady rate however
        // the source's spacing jitters.
        if let Some(last) = self.points.back() {
            if t >= last[0] && (t / self.min_dt).floor() == (last[0] / self.min_dt).floor() {
                return;
            }
        }
        self.points.push([t, v]);
        self.points.trim_front(|p| p[0] < t - RETAIN_S);
    }
}

/// A vehicle track: (t, x, y).
#[derive(Debug)]
pub struct Track {
    pub points: Ring<[f64; 3]>,
    min_dt: f64,
}

impl Track {
    fn push(&mut self, t: f64, x: f64, y: f64) {
        if !(t.is_finite() && x.is_finite() && y.is_finite()) {
            return;
        }
        if let Some(last) = self.points.back() {
            if t >= last[0] && t - last[0] < self.min_dt {
                return;
            }
        }
        self.points.push([t, x, y]);
    }
}

/// One bearing cell of the sonar image.
#[derive(Debug, Clone, Default)]
pub struct SonarRow {
    /// `Sonar::seq` when last written; 0 = never.
    pub seq: u64,
    pub bearing: f64,
    pub max_range: f64,
    pub bins: Vec<u8>,
}

/// The sonar scan as a polar intensity image, one row per bearing cell,
/// overwritten as the head sweeps (vehicle frame, as the thesis's display).
#[derive(Debug)]
pub struct Sonar {
    pub rows: Vec<SonarRow>,
    pub seq: u64,
    pub sweep: Option<f64>,
    /// (t, bearing, range) of principal returns.
    pub returns: Ring<[f64; 3]>,
    /// (t, bearing, range, label or -1) of the landmarks of the latest
    /// turn of the head. Drawn in the vehicle frame without motion
    /// correction, so a landmark of the turn before would show its target
    /// twice: the sweep removes a landmark when it comes round to its
    /// bearing again, as it overwrites the image's rows.
    pub landmarks: Vec<[f64; 4]>,
    /// Bumped whenever `landmarks` changes.
    pub landmarks_version: u64,
}

impl Sonar {
    fn ping(&mut self, p: &SonarPing) {
        if !(p.bearing.is_finite() && p.max_range.is_finite()) || p.bins.is_empty() {
            return;
        }
        let b = p.bearing.rem_euclid(TAU);
        let cell = ((b / TAU * SONAR_CELLS as f64).round() as usize) % SONAR_CELLS;
        self.seq += 1;
        let row = &mut self.rows[cell];
        row.seq = self.seq;
        row.bearing = wrap_pi(p.bearing);
        row.max_range = p.max_range;
        row.bins = pool_max(&p.bins, SONAR_BINS);
        let bearing = row.bearing;
        if let Some(from) = self.sweep {
            self.sweep_past(from, bearing);
        }
        self.sweep = Some(bearing);
    }

    /// The head moved from bearing `from` to `to` (the shorter way round):
    /// landmarks in that arc are the previous turn's.
    fn sweep_past(&mut self, from: f64, to: f64) {
        let arc = wrap_pi(to - from);
        let before = self.landmarks.len();
        self.landmarks.retain(|l| {
            let off = wrap_pi(l[1] - from);
            let swept = if arc >= 0.0 {
                off > 0.0 && off <= arc
            } else {
                off < 0.0 && off >= arc
            };
            !swept
        });
        if self.landmarks.len() != before {
            self.landmarks_version += 1;
        }
    }

    fn landmark(&mut self, mark: [f64; 4]) {
        if self.landmarks.len() >= SONAR_LANDMARKS {
            self.landmarks.remove(0);
        }
        self.landmarks.push(mark);
        self.landmarks_version += 1;
    }
}

/// Max-pools `bins` down to at most `n` (a target's echo must not vanish).
fn pool_max(bins: &[u8], n: usize) -> Vec<u8> {
    if bins.len() <= n {
        return bins.to_vec();
    }
    (0..n)
        .map(|k| {
            let a = k * bins.len() / n;
            let b = ((k + 1) * bins.len() / n).max(a + 1);
            bins[a..b].iter().copied().max().unwrap_or(0)
        })
        .collect()
}

/// Latest value of something shown whole, with a version so that each
/// session sends it only when it changed.
#[derive(Debug, Default)]
pub struct Latest {
    pub value: Option<Value>,
    pub version: u64,
}

impl Latest {
    fn set(&mut self, value: Value) {
        self.value = Some(value);
        self.version += 1;
    }
}

/// Where the bus link stands, for the page's banner.
#[derive(Debug, Default, Clone, serde::Serialize)]
pub struct LinkStats {
    pub hub: String,
    pub connected: bool,
    pub frames: u64,
    /// Frames the hub dropped for us (our queue overflowed).
    pub dropped: u64,
    pub undecodable: u64,
    pub browsers: u32,
    pub last_error: Option<String>,
}

/// The whole display.
#[derive(Debug)]
pub struct State {
    /// Stamp (s since the epoch) of the latest plotted frame: the right
    /// edge of the time plots, so playback of an old log plots as live.
    pub now: f64,
    pub series: BTreeMap<&'static str, Series>,
    pub tracks: BTreeMap<&'static str, Track>,
    pub sonar: Sonar,
    pub hub: Latest,
    /// Joins and leaves: JSON objects with t, what, name, address, reason.
    pub events: Ring<Value>,
    pub pid: Latest,
    /// The latest PID_SETPOINT and PID_GAINS seen, with their sources.
    pub pid_commands: Latest,
    pub relative: Latest,
    pub gpf: Latest,
    pub amf: Latest,
    pub world: Latest,
    pub truth: Latest,
    pub logger: Latest,
    pub playback: Latest,
    pub spy: SpyTable,
    pub link: LinkStats,
    last_setpoint: Option<Value>,
    last_gains: BTreeMap<String, Value>,
}

impl State {
    pub fn new(hub: &str) -> State {
        let series = SERIES
            .iter()
            .map(|&id| {
                let cap = (RETAIN_S / SERIES_MIN_DT) as usize + 16;
                (id, Series::new(SERIES_MIN_DT, cap))
            })
            .collect();
        let tracks = TRACKS
            .iter()
            .map(|&id| {
                let track = Track {
                    points: Ring::new(20_000),
                    min_dt: if id == "truth" { TRACK_MIN_DT } else { 0.0 },
                };
                (id, track)
            })
            .collect();
        State {
            now: 0.0,
            series,
            tracks,
            sonar: Sonar {
                rows: vec![SonarRow::default(); SONAR_CELLS],
                seq: 0,
                sweep: None,
                returns: Ring::new(600),
                landmarks: Vec::new(),
                landmarks_version: 0,
            },
            hub: Latest::default(),
            events: Ring::new(200),
            pid: Latest::default(),
            pid_commands: Latest::default(),
            relative: Latest::default(),
            gpf: Latest::default(),
            amf: Latest::default(),
            world: Latest::default(),
            truth: Latest::default(),
            logger: Latest::default(),
            playback: Latest::default(),
            spy: SpyTable::new(2000),
            link: LinkStats {
                hub: hub.to_owned(),
                ..LinkStats::default()
            },
            last_setpoint: None,
            last_gains: BTreeMap::new(),
        }
    }

    fn series(&mut self, id: &'static str, t: f64, v: f64) {
        if let Some(s) = self.series.get_mut(id) {
            s.push(t, v);
        }
    }

    fn track(&mut self, id: &'static str, t: f64, x: f64, y: f64) {
        if let Some(s) = self.tracks.get_mut(id) {
            s.push(t, x, y);
        }
    }

    /// Takes in one frame from the bus. Never fails: a frame that does not
    /// decode is counted and shown in the spy, nothing else.
    pub fn ingest(&mut self, msg: &RawMessage, now: Instant) {
        self.link.frames += 1;
        let h = msg.header();
        self.spy.hit(msg, now);
        let t = h.stamp as f64 * 1e-9;
        let payload = msg.payload();
        let routed = match h.name {
            "HEADING" => decode::<Heading>(h.schema, payload).map(|v| {
                self.series("heading", t, deg(v.heading));
            }),
            "DEPTH" => decode::<Depth>(h.schema, payload).map(|v| {
                self.series("depth", t, v.depth);
            }),
            "THRUSTER_CMD" => decode::<ThrusterCmd>(h.schema, payload).map(|v| {
                self.series("port", t, v.port);
                self.series("starboard", t, v.starboard);
                self.series("vertical", t, v.vertical);
            }),
            "PID_STATUS" => decode::<PidStatus>(h.schema, payload).map(|v| {
                self.series("heading_sp", t, deg(v.heading_setpoint));
                self.series("depth_sp", t, v.depth_setpoint);
                self.pid.set(to_value(&v));
            }),
            "PID_SETPOINT" => decode::<PidSetpoint>(h.schema, payload).map(|v| {
                self.last_setpoint = Some(serde_json::json!({
                    "source": h.source, "t": t, "value": to_value(&v),
                }));
                self.set_pid_commands();
            }),
            "PID_GAINS" => decode::<PidGains>(h.schema, payload).map(|v| {
                let axis = match v.axis {
                    PidAxis::Heading => "heading",
                    PidAxis::Depth => "depth",
                };
                self.last_gains.insert(
                    axis.to_owned(),
                    serde_json::json!({ "source": h.source, "t": t, "value": to_value(&v) }),
                );
                self.set_pid_commands();
            }),
            "SIM_TRUTH" => decode::<SimTruth>(h.schema, payload).map(|v| {
                self.series("heading_truth", t, deg(v.psi));
                self.series("depth_truth", t, v.depth);
                self.track("truth", t, v.x, v.y);
                // The pose itself is shown whole, but not 50 times a second.
                let stale = self
                    .truth
                    .value
                    .as_ref()
                    .and_then(|p| p.get("t"))
                    .and_then(Value::as_f64)
                    .is_none_or(|last| (t - last).abs() >= 0.1);
                if stale {
                    self.truth.set(serde_json::json!({
                        "t": t, "x": v.x, "y": v.y, "psi": v.psi, "depth": v.depth,
                    }));
                }
            }),
            "SIM_WORLD" => decode::<SimWorld>(h.schema, payload).map(|v| {
                let value = to_value(&v);
                if self.world.value.as_ref() != Some(&value) {
                    self.world.set(value);
                }
            }),
            "SONAR_PING" => decode::<SonarPing>(h.schema, payload).map(|v| self.sonar.ping(&v)),
            "PRINCIPAL_RETURN" => decode::<PrincipalReturn>(h.schema, payload).map(|v| {
                if v.bearing.is_finite() && v.range.is_finite() {
                    self.sonar.returns.push([t, wrap_pi(v.bearing), v.range]);
                }
            }),
            "LANDMARK_OBS" => decode::<LandmarkObs>(h.schema, payload).map(|v| {
                if v.bearing.is_finite() && v.range.is_finite() {
                    let label = v.label.map_or(-1.0, f64::from);
                    self.sonar.landmark([t, wrap_pi(v.bearing), v.range, label]);
                }
            }),
            "MAP_RELATIVE" => {
                decode::<MapRelative>(h.schema, payload).map(|v| self.relative.set(to_value(&v)))
            }
            "MAP_ABSOLUTE" => decode::<MapAbsolute>(h.schema, payload).map(|v| match v.filter {
                MapFilter::Gpf => self.gpf.set(to_value(&v)),
                MapFilter::Amf => self.amf.set(to_value(&v)),
            }),
            "VEHICLE_POSE" => decode::<VehiclePose>(h.schema, payload).map(|v| {
                let id = match v.filter {
                    MapFilter::Gpf => "gpf",
                    MapFilter::Amf => "amf",
                };
                self.track(id, t, v.x, v.y);
            }),
            "HUB_STATUS" => decode::<HubStatus>(h.schema, payload).map(|v| {
                if self.hub.value.is_none() {
                    // Those who joined before the display did: from the window.
                    let mut present: Vec<&ProcessStatus> = v.processes.iter().collect();
                    present.sort_by_key(|p| p.since);
                    for p in present {
                        let seen = self.events.since(0).any(|e| {
                            e["name"] == p.name.as_str() && e["address"] == p.address.as_str()
                        });
                        if !seen {
                            self.events.push(serde_json::json!({
                                "t": p.since as f64 * 1e-9, "what": "joined", "name": p.name,
                                "address": p.address, "reason": "there when the display started",
                            }));
                        }
                    }
                }
                self.hub.set(to_value(&v));
            }),
            "HUB_PROCESS_JOINED" => decode::<HubProcessJoined>(h.schema, payload).map(|v| {
                self.events.push(serde_json::json!({
                    "t": t, "what": "joined", "name": v.name, "address": v.address,
                    "reason": if v.replay { "replay" } else { "" },
                }));
            }),
            "HUB_PROCESS_LEFT" => decode::<HubProcessLeft>(h.schema, payload).map(|v| {
                self.events.push(serde_json::json!({
                    "t": t, "what": "left", "name": v.name, "address": v.address,
                    "reason": v.reason,
                }));
            }),
            "LOGGER_STATUS" => {
                decode::<LoggerStatus>(h.schema, payload).map(|v| self.logger.set(to_value(&v)))
            }
            "PLAYBACK_STATUS" => {
                decode::<PlaybackStatus>(h.schema, payload).map(|v| self.playback.set(to_value(&v)))
            }
            _ => return,
        };
        match routed {
            Some(()) => {
                if h.source != "commhub" {
                    self.now = t;
                }
            }
            None => self.link.undecodable += 1,
        }
    }

    fn set_pid_commands(&mut self) {
        self.pid_commands.set(serde_json::json!({
            "setpoint": self.last_setpoint,
            "gains": self.last_gains,
        }));
    }
}

/// Decodes a payload of a known type; `None` when the schema or the bytes
/// are not that type (counted by the caller, never a panic).
fn decode<T: Payload + DeserializeOwned>(schema: u32, payload: &[u8]) -> Option<T> {
    if schema != T::SCHEMA {
        return None;
    }
    codec::decode_exact::<T>(payload, "psd payload").ok()
}

fn to_value<T: serde::Serialize>(v: &T) -> Value {
    serde_json::to_value(v).unwrap_or(Value::Null)
}

/// Radians to degrees in (-180, 180].
pub fn deg(rad: f64) -> f64 {
    wrap_pi(rad).to_degrees()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pooling_keeps_the_peak() {
        let mut bins = vec![0u8; 1000];
        bins[777] = 200;
        let pooled = pool_max(&bins, 256);
        assert_eq!(pooled.len(), 256);
        assert_eq!(pooled.iter().copied().max(), Some(200));
        assert_eq!(pool_max(&[1, 2, 3], 256), vec![1, 2, 3]);
    }

    use std::f64::consts::PI;

    #[test]
    fn angles_wrap() {
        assert!((deg(3.0 * PI / 2.0) + 90.0).abs() < 1e-9);
        assert!((deg(PI) - 180.0).abs() < 1e-9);
        assert!((wrap_pi(-PI) - PI).abs() < 1e-9);
    }

    #[test]
    fn series_decimate_and_keep_a_window() {
        let mut s = Series::new(0.05, 100_000);
        for k in 0..10_000 {
            s.push(k as f64 * 0.01, 1.0);
        }
        // 100 s at 100 Hz decimated to 20 Hz.
        assert!(
            (1990..=2010).contains(&s.points.len()),
            "{}",
            s.points.len()
        );
        s.push(1000.0, 2.0);
        assert_eq!(s.points.len(), 1, "older than the window is dropped");
        s.push(1001.0, f64::NAN);
        assert_eq!(s.points.len(), 1);
    }

    /// Two turns of a head stepping anticlockwise past two targets, each
    /// landmark published a few pings after the head passed it.
    #[test]
    fn the_sonar_view_holds_one_turn_of_landmarks() {
        let mut sonar = State::new("hub").sonar;
        let step = 0.9f64.to_radians();
        let targets = [1.0, -2.0];
        let mut seen_at_most = 0;
        for turn in 0..2 {
            // The vehicle moved between turns: the same target, elsewhere.
            let shift = 0.05 * turn as f64;
            let mut published = [false; 2];
            for k in 0..400 {
                let bearing = wrap_pi(k as f64 * step);
                sonar.ping(&SonarPing {
                    bearing,
                    max_range: 20.0,
                    bins: vec![1],
                });
                for (i, &b) in targets.iter().enumerate() {
                    let at = wrap_pi(b + shift);
                    let past = wrap_pi(bearing - at);
                    if !published[i] && past > 5.0 * step && past < 10.0 * step {
                        published[i] = true;
                        sonar.landmark([turn as f64, at, 5.0 - shift, i as f64]);
                    }
                }
                for label in [0.0, 1.0] {
                    let n = sonar.landmarks.iter().filter(|l| l[3] == label).count();
                    assert!(
                        n <= 1,
                        "turn {turn} ping {k}: target {label} drawn {n} times"
                    );
                }
                seen_at_most = seen_at_most.max(sonar.landmarks.len());
            }
        }
        assert_eq!(seen_at_most, 2, "both targets were shown");
        assert_eq!(sonar.landmarks.len(), 2);
        assert!(
            sonar.landmarks.iter().all(|l| l[0] == 1.0),
            "only the second turn's: {:?}",
            sonar.landmarks
        );
    }
}
