//! The 3D scene, derived from bus messages: one place for the live server
//! and the MCAP export alike. Frames: `world` (the pool, x along it, y
//! across, z up, so z = -depth) and one vehicle frame per source of the
//! vehicle's pose: `vehicle_truth` (SIM_TRUTH), `vehicle_gpf` and
//! `vehicle_amf` (VEHICLE_POSE, turned by the latest HEADING). A ping is
//! drawn in the vehicle frame of the truth when a simulation runs, else
//! the GPF's (nothing before the first pose); returns and observations of
//! the current scan are placed in the world at that pose.
//!
//! The scene only builds a derived message that `wanted` asks for, and
//! the caller only decodes the inputs such a message needs ([`Derived::inputs`])
//! plus the few low-rate messages whose state the scene keeps ([`KEEPS_STATE`]).

mod build;
pub mod geometry;
mod primitives;

use std::collections::{BTreeMap, VecDeque};

use oberon_protocol::payloads::{
    Depth, Heading, LandmarkObs, MapAbsolute, MapFilter, MapRelative, PrincipalReturn, SimTruth,
    SimWorld, SonarPing, VehiclePose,
};
use serde::de::DeserializeOwned;
use serde_json::Value;

use crate::schemas;

pub const WORLD: &str = "world";
pub const VEHICLE_TRUTH: &str = "vehicle_truth";
pub const VEHICLE_GPF: &str = "vehicle_gpf";
pub const VEHICLE_AMF: &str = "vehicle_amf";

/// Poses a track keeps (the oldest go first).
pub const TRACK_POSES: usize = 2000;
/// Returns and observations the current scan keeps at most.
pub const SCAN_ITEMS: usize = 2000;
/// The scan is sent at most this often (it carries every item of the
/// turn), and at each landmark observation.
pub const SCAN_EVERY_NS: u64 = 250_000_000;

/// A derived channel.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Derived {
    Transforms,
    World,
    MapGpf,
    MapAmf,
    MapRelative,
    SonarPing,
    Scan,
    TrackGpf,
    TrackAmf,
}

/// Messages whose state the scene always keeps, decoded whether or not
/// anyone looks: all low rate (1 Hz, per projection, per fix).
pub const KEEPS_STATE: &[&str] = &["SIM_WORLD", "MAP_ABSOLUTE", "VEHICLE_POSE"];

impl Derived {
    pub const ALL: [Derived; 9] = [
        Derived::Transforms,
        Derived::World,
        Derived::MapGpf,
        Derived::MapAmf,
        Derived::MapRelative,
        Derived::SonarPing,
        Derived::Scan,
        Derived::TrackGpf,
        Derived::TrackAmf,
    ];

    pub fn topic(self) -> &'static str {
        match self {
            Derived::Transforms => "/tf",
            Derived::World => "/scene/world",
            Derived::MapGpf => "/scene/map/gpf",
            Derived::MapAmf => "/scene/map/amf",
            Derived::MapRelative => "/scene/map/relative",
            Derived::SonarPing => "/scene/sonar/ping",
            Derived::Scan => "/scene/sonar/scan",
            Derived::TrackGpf => "/scene/track/gpf",
            Derived::TrackAmf => "/scene/track/amf",
        }
    }

    pub fn schema_name(self) -> &'static str {
        match self {
            Derived::Transforms => "foxglove.FrameTransforms",
            Derived::SonarPing => "foxglove.PointCloud",
            Derived::TrackGpf | Derived::TrackAmf => "foxglove.PosesInFrame",
            _ => "foxglove.SceneUpdate",
        }
    }

    /// The official JSON Schema, as embedded.
    pub fn schema(self) -> &'static str {
        match self {
            Derived::Transforms => schemas::FRAME_TRANSFORMS,
            Derived::SonarPing => schemas::POINT_CLOUD,
            Derived::TrackGpf | Derived::TrackAmf => schemas::POSES_IN_FRAME,
            _ => schemas::SCENE_UPDATE,
        }
    }

    /// The bus messages it is computed from.
    pub fn inputs(self) -> &'static [&'static str] {
        match self {
            Derived::Transforms => &["SIM_TRUTH", "VEHICLE_POSE", "HEADING", "DEPTH"],
            Derived::World => &["SIM_WORLD"],
            Derived::MapGpf | Derived::MapAmf => &["MAP_ABSOLUTE"],
            Derived::MapRelative => &["MAP_RELATIVE", "MAP_ABSOLUTE"],
            Derived::SonarPing => &["SONAR_PING", "SIM_TRUTH"],
            Derived::Scan => &[
                "PRINCIPAL_RETURN",
                "LANDMARK_OBS",
                "SONAR_PING",
                "SIM_TRUTH",
                "VEHICLE_POSE",
                "HEADING",
            ],
            Derived::TrackGpf | Derived::TrackAmf => &["VEHICLE_POSE", "HEADING"],
        }
    }
}

/// One derived message to send or write.
#[derive(Debug, Clone, PartialEq)]
pub struct Output {
    pub derived: Derived,
    pub value: Value,
}

/// A vehicle pose in the world: x, y, z, yaw.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Pose {
    x: f64,
    y: f64,
    z: f64,
    yaw: f64,
}

/// A return or observation of the current scan, in the world.
#[derive(Debug, Clone, PartialEq)]
struct ScanItem {
    observation: bool,
    at: [f64; 3],
    label: Option<u32>,
    /// The head's sweep (radians, cumulative) when it was seen.
    sweep: f64,
}

/// The scene's state: what later messages need of earlier ones.
#[derive(Debug, Default)]
pub struct Scene {
    heading: Option<f64>,
    depth: Option<f64>,
    truth: Option<Pose>,
    gpf: Option<Pose>,
    /// The latest landmarks of the GPF and the AMF, for anchoring the
    /// relative map (the GPF's where it has them).
    landmarks: [BTreeMap<u32, [f64; 2]>; 2],
    tracks: [VecDeque<(Pose, u64)>; 2],
    scan: VecDeque<ScanItem>,
    /// The head's cumulative sweep and its last bearing.
    sweep: f64,
    last_bearing: Option<f64>,
    /// When the scan was last sent (stamp, ns).
    scan_sent: Option<u64>,
}

fn decode<T: DeserializeOwned>(value: &Value) -> Option<T> {
    T::deserialize(value).ok()
}

fn filter_index(f: MapFilter) -> usize {
    match f {
        MapFilter::Gpf => 0,
        MapFilter::Amf => 1,
    }
}

impl Scene {
    pub fn new() -> Scene {
        Scene::default()
    }

    /// Whether a message of `name` must be decoded for the scene, given
    /// which derived channels are wanted.
    pub fn needs(name: &str, wanted: impl Fn(Derived) -> bool) -> bool {
        KEEPS_STATE.contains(&name)
            || Derived::ALL
                .iter()
                .any(|&d| wanted(d) && d.inputs().contains(&name))
    }

    /// The frame sonar data is drawn in now: one whose transform has been
    /// sent (none before the first pose).
    fn sonar_frame(&self) -> Option<&'static str> {
        match (self.truth, self.gpf) {
            (Some(_), _) => Some(VEHICLE_TRUTH),
            (None, Some(_)) => Some(VEHICLE_GPF),
            (None, None) => None,
        }
    }

    fn sonar_pose(&self) -> Option<Pose> {
        self.truth.or(self.gpf)
    }

    /// Takes one decoded payload (`value`, of message `name`, stamped `ns`)
    /// and returns the derived messages it makes, of those `wanted`.
    pub fn ingest(
        &mut self,
        name: &str,
        ns: u64,
        value: &Value,
        wanted: impl Fn(Derived) -> bool,
    ) -> Vec<Output> {
        let mut out = Vec::new();
        let mut emit = |d: Derived, make: &mut dyn FnMut() -> Option<Value>| {
            if wanted(d) {
                if let Some(value) = make() {
                    out.push(Output { derived: d, value });
                }
            }
        };
        match name {
            "HEADING" => {
                if let Some(h) = decode::<Heading>(value) {
                    self.heading = Some(h.heading);
                }
            }
            "DEPTH" => {
                if let Some(d) = decode::<Depth>(value) {
                    self.depth = Some(d.depth);
                }
            }
            "SIM_TRUTH" => {
                let Some(t) = decode::<SimTruth>(value) else {
                    return out;
                };
                let pose = Pose {
                    x: t.x,
                    y: t.y,
                    z: -t.depth,
                    yaw: t.psi,
                };
                self.truth = Some(pose);
                emit(Derived::Transforms, &mut || {
                    Some(build::transforms(ns, VEHICLE_TRUTH, pose))
                });
            }
            "VEHICLE_POSE" => {
                let Some(p) = decode::<VehiclePose>(value) else {
                    return out;
                };
                let pose = Pose {
                    x: p.x,
                    y: p.y,
                    z: -self.depth.unwrap_or(0.0),
                    yaw: self.heading.unwrap_or(0.0),
                };
                let i = filter_index(p.filter);
                if p.filter == MapFilter::Gpf {
                    self.gpf = Some(pose);
                }
                let track = &mut self.tracks[i];
                if track.len() == TRACK_POSES {
                    track.pop_front();
                }
                track.push_back((pose, ns));
                let (frame, derived) = match p.filter {
                    MapFilter::Gpf => (VEHICLE_GPF, Derived::TrackGpf),
                    MapFilter::Amf => (VEHICLE_AMF, Derived::TrackAmf),
                };
                emit(Derived::Transforms, &mut || {
                    Some(build::transforms(ns, frame, pose))
                });
                let track = &self.tracks[i];
                emit(derived, &mut || Some(build::track(ns, track)));
            }
            "SIM_WORLD" => {
                let Some(w) = decode::<SimWorld>(value) else {
                    return out;
                };
                emit(Derived::World, &mut || Some(build::world(ns, &w)));
            }
            "MAP_ABSOLUTE" => {
                let Some(m) = decode::<MapAbsolute>(value) else {
                    return out;
                };
                self.landmarks[filter_index(m.filter)] =
                    m.landmarks.iter().map(|l| (l.id, [l.x, l.y])).collect();
                let derived = match m.filter {
                    MapFilter::Gpf => Derived::MapGpf,
                    MapFilter::Amf => Derived::MapAmf,
                };
                emit(derived, &mut || Some(build::absolute_map(ns, &m)));
            }
            "MAP_RELATIVE" => {
                let Some(m) = decode::<MapRelative>(value) else {
                    return out;
                };
                let [gpf, amf] = &self.landmarks;
                let anchor = |i: u32| gpf.get(&i).or_else(|| amf.get(&i)).copied();
                emit(Derived::MapRelative, &mut || {
                    Some(build::relative_map(ns, &m, &anchor))
                });
            }
            "SONAR_PING" => {
                let Some(p) = decode::<SonarPing>(value) else {
                    return out;
                };
                self.advance_sweep(p.bearing);
                if let Some(frame) = self.sonar_frame() {
                    emit(Derived::SonarPing, &mut || build::ping(ns, frame, &p));
                }
            }
            "PRINCIPAL_RETURN" | "LANDMARK_OBS" => {
                let observation = name == "LANDMARK_OBS";
                let (range, bearing, label) = if observation {
                    match decode::<LandmarkObs>(value) {
                        Some(o) => (o.range, o.bearing, o.label),
                        None => return out,
                    }
                } else {
                    match decode::<PrincipalReturn>(value) {
                        Some(r) => (r.range, r.bearing, None),
                        None => return out,
                    }
                };
                if !observation {
                    self.advance_sweep(bearing);
                }
                let Some(pose) = self.sonar_pose() else {
                    return out;
                };
                if !(range.is_finite() && bearing.is_finite()) {
                    return out;
                }
                let a = pose.yaw + bearing;
                let at = [pose.x + range * a.cos(), pose.y + range * a.sin(), pose.z];
                if self.scan.len() == SCAN_ITEMS {
                    self.scan.pop_front();
                }
                self.scan.push_back(ScanItem {
                    observation,
                    at,
                    label,
                    sweep: self.sweep,
                });
                let due = self
                    .scan_sent
                    .is_none_or(|t| ns.abs_diff(t) >= SCAN_EVERY_NS);
                if (observation || due) && wanted(Derived::Scan) {
                    self.scan_sent = Some(ns);
                    let scan = &self.scan;
                    emit(Derived::Scan, &mut || Some(build::scan(ns, scan)));
                }
            }
            _ => {}
        }
        out
    }

    /// Follows the head's bearing; what is a full turn old leaves the scan.
    fn advance_sweep(&mut self, bearing: f64) {
        if !bearing.is_finite() {
            return;
        }
        if let Some(last) = self.last_bearing {
            self.sweep += geometry::angle_diff(last, bearing).abs();
        }
        self.last_bearing = Some(bearing);
        while self
            .scan
            .front()
            .is_some_and(|i| self.sweep - i.sweep >= std::f64::consts::TAU)
        {
            self.scan.pop_front();
        }
    }
}

#[cfg(test)]
mod tests;
