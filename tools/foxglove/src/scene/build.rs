//! Each derived message from the scene's state: the Foxglove JSON of
//! transforms, the pool and its targets, the maps, a ping, the scan and
//! the tracks.

use std::collections::VecDeque;

use base64::Engine;
use oberon_protocol::payloads::{MapAbsolute, MapFilter, MapRelative, SimWorld, SonarPing};
use serde_json::{json, Value};

use super::geometry::sigma_ellipse;
use super::primitives::{
    add, delete_all, entity, line, pose, scene_update, sphere, text, time, transform, Rgba, WHITE,
};
use super::{Pose, ScanItem, WORLD};

const POOL: Rgba = [0.3, 0.6, 1.0, 1.0];
const TARGET: Rgba = [1.0, 0.8, 0.2, 1.0];
const GPF: Rgba = [0.2, 1.0, 0.4, 1.0];
const AMF: Rgba = [1.0, 0.4, 0.8, 1.0];
const RELATIVE: Rgba = [0.6, 0.6, 1.0, 0.8];
const RETURN: Rgba = [1.0, 0.3, 0.2, 1.0];
const OBSERVATION: Rgba = [1.0, 1.0, 0.0, 1.0];
/// Points on a drawn ellipse.
const ELLIPSE_POINTS: usize = 36;

pub fn transforms(ns: u64, child: &str, p: Pose) -> Value {
    json!({ "transforms": [transform(ns, WORLD, child, [p.x, p.y, p.z], p.yaw)] })
}

pub fn track(ns: u64, poses: &VecDeque<(Pose, u64)>) -> Value {
    let poses: Vec<Value> = poses
        .iter()
        .map(|(p, _)| pose(p.x, p.y, p.z, p.yaw))
        .collect();
    json!({ "timestamp": time(ns), "frame_id": WORLD, "poses": poses })
}

/// The pool outline at the surface and one entity per target.
pub fn world(ns: u64, w: &SimWorld) -> Value {
    let mut pool = entity(ns, WORLD, "pool");
    let (l, wd) = (w.pool_length, w.pool_width);
    let corners = [[0.0, 0.0, 0.0], [l, 0.0, 0.0], [l, wd, 0.0], [0.0, wd, 0.0]];
    add(&mut pool, "lines", line(1, &corners, 0.1, POOL));
    let mut entities = vec![pool];
    for t in &w.landmarks {
        let mut e = entity(ns, WORLD, &format!("target/{}", t.id));
        add(&mut e, "spheres", sphere([t.x, t.y, 0.0], 0.4, TARGET));
        add(
            &mut e,
            "texts",
            text([t.x, t.y, 0.6], &format!("target {}", t.id), 14.0, TARGET),
        );
        entities.push(e);
    }
    scene_update(vec![delete_all(ns)], entities)
}

/// Each landmark as its 1-sigma ellipse and its id.
pub fn absolute_map(ns: u64, m: &MapAbsolute) -> Value {
    let (tag, c) = match m.filter {
        MapFilter::Gpf => ("gpf", GPF),
        MapFilter::Amf => ("amf", AMF),
    };
    let entities = m
        .landmarks
        .iter()
        .map(|lm| {
            let mut e = entity(ns, WORLD, &format!("landmark/{tag}/{}", lm.id));
            add(&mut e, "spheres", sphere([lm.x, lm.y, 0.0], 0.15, c));
            if let Some(pts) = sigma_ellipse(lm.cov, ELLIPSE_POINTS) {
                let pts: Vec<[f64; 3]> = pts
                    .iter()
                    .map(|d| [lm.x + d[0], lm.y + d[1], 0.0])
                    .collect();
                add(&mut e, "lines", line(1, &pts, 0.04, c));
            }
            add(
                &mut e,
                "texts",
                text([lm.x, lm.y, 0.4], &format!("{tag} {}", lm.id), 12.0, c),
            );
            e
        })
        .collect();
    scene_update(vec![delete_all(ns)], entities)
}

/// The constrained relative states x_j - x_i as segments from landmark
/// i where an absolute map has placed it (`anchor`); others are not drawn.
pub fn relative_map(ns: u64, m: &MapRelative, anchor: &dyn Fn(u32) -> Option<[f64; 2]>) -> Value {
    let mut e = entity(ns, WORLD, "relative");
    let mut pts = Vec::new();
    for s in &m.constrained {
        let Some([x, y]) = anchor(s.i) else {
            continue;
        };
        let [dx, dy] = s.estimate;
        if dx.is_finite() && dy.is_finite() {
            pts.push([x, y, 0.05]);
            pts.push([x + dx, y + dy, 0.05]);
        }
    }
    let drawn = !pts.is_empty();
    if drawn {
        add(&mut e, "lines", line(2, &pts, 0.03, RELATIVE));
    }
    scene_update(vec![delete_all(ns)], if drawn { vec![e] } else { vec![] })
}

/// One ping as points along the head's bearing in the vehicle frame, one
/// per bin of at least 1/16 of the ping's strongest echo (the rest is
/// noise and would make the cloud five times the ping): fields x, y
/// (float32) and intensity (uint8), 9 bytes a point.
pub fn ping(ns: u64, frame: &str, p: &SonarPing) -> Option<Value> {
    if !(p.bearing.is_finite() && p.max_range.is_finite() && p.max_range > 0.0) || p.bins.is_empty()
    {
        return None;
    }
    let floor = (p.bins.iter().copied().max().unwrap_or(0) / 16).max(1);
    let step = p.max_range / p.bins.len() as f64;
    let (c, s) = (p.bearing.cos(), p.bearing.sin());
    let mut data = Vec::new();
    for (k, &v) in p.bins.iter().enumerate() {
        if v < floor {
            continue;
        }
        let r = (k as f64 + 0.5) * step;
        data.extend_from_slice(&((r * c) as f32).to_le_bytes());
        data.extend_from_slice(&((r * s) as f32).to_le_bytes());
        data.push(v);
    }
    // Types: 7 FLOAT32, 1 UINT8.
    let field =
        |name: &str, offset: u32, kind: u8| json!({ "name": name, "offset": offset, "type": kind });
    Some(json!({
        "timestamp": time(ns),
        "frame_id": frame,
        "pose": pose(0.0, 0.0, 0.0, 0.0),
        "point_stride": 9,
        "fields": [field("x", 0, 7), field("y", 4, 7), field("intensity", 8, 1)],
        "data": base64::engine::general_purpose::STANDARD.encode(&data),
    }))
}

/// The principal returns (red) and landmark observations (yellow, with
/// their label) of the current scan, in the world.
pub fn scan(ns: u64, items: &VecDeque<ScanItem>) -> Value {
    let mut returns = entity(ns, WORLD, "scan/returns");
    let mut observations = entity(ns, WORLD, "scan/observations");
    for item in items {
        if item.observation {
            add(
                &mut observations,
                "spheres",
                sphere(item.at, 0.25, OBSERVATION),
            );
            if let Some(label) = item.label {
                let [x, y, z] = item.at;
                add(
                    &mut observations,
                    "texts",
                    text([x, y, z + 0.4], &format!("obs {label}"), 10.0, WHITE),
                );
            }
        } else {
            add(&mut returns, "spheres", sphere(item.at, 0.1, RETURN));
        }
    }
    scene_update(vec![delete_all(ns)], vec![returns, observations])
}
