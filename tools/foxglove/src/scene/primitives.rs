//! JSON builders for the Foxglove message types the scene uses, field for
//! field as the official JSON Schemas (tools/foxglove/schemas) require them.

use serde_json::{json, Value};

use super::geometry::{split_ns, yaw_quaternion};

pub type Rgba = [f64; 4];

pub const WHITE: Rgba = [1.0, 1.0, 1.0, 1.0];

pub fn time(ns: u64) -> Value {
    let (sec, nsec) = split_ns(ns);
    json!({ "sec": sec, "nsec": nsec })
}

fn color(c: Rgba) -> Value {
    json!({ "r": c[0], "g": c[1], "b": c[2], "a": c[3] })
}

/// A pose at (x, y, z) turned `yaw` about +z.
pub fn pose(x: f64, y: f64, z: f64, yaw: f64) -> Value {
    let [qx, qy, qz, qw] = yaw_quaternion(yaw);
    json!({
        "position": { "x": x, "y": y, "z": z },
        "orientation": { "x": qx, "y": qy, "z": qz, "w": qw },
    })
}

pub fn transform(ns: u64, parent: &str, child: &str, xyz: [f64; 3], yaw: f64) -> Value {
    let p = pose(xyz[0], xyz[1], xyz[2], yaw);
    json!({
        "timestamp": time(ns),
        "parent_frame_id": parent,
        "child_frame_id": child,
        "translation": p["position"],
        "rotation": p["orientation"],
    })
}

/// A scene entity with no primitives yet; `add` fills one kind.
pub fn entity(ns: u64, frame: &str, id: &str) -> Value {
    json!({
        "timestamp": time(ns),
        "frame_id": frame,
        "id": id,
        "lifetime": { "sec": 0, "nsec": 0 },
        "frame_locked": false,
        "metadata": [],
        "arrows": [], "cubes": [], "spheres": [], "cylinders": [],
        "lines": [], "triangles": [], "texts": [], "models": [],
    })
}

pub fn add(entity: &mut Value, kind: &str, primitive: Value) {
    if let Some(list) = entity.get_mut(kind).and_then(Value::as_array_mut) {
        list.push(primitive);
    }
}

/// 0 LINE_STRIP, 1 LINE_LOOP, 2 LINE_LIST.
pub fn line(kind: u8, points: &[[f64; 3]], thickness: f64, c: Rgba) -> Value {
    let points: Vec<Value> = points
        .iter()
        .map(|p| json!({ "x": p[0], "y": p[1], "z": p[2] }))
        .collect();
    json!({
        "type": kind,
        "pose": pose(0.0, 0.0, 0.0, 0.0),
        "thickness": thickness,
        "scale_invariant": false,
        "points": points,
        "color": color(c),
        "colors": [],
        "indices": [],
    })
}

pub fn sphere(at: [f64; 3], diameter: f64, c: Rgba) -> Value {
    json!({
        "pose": pose(at[0], at[1], at[2], 0.0),
        "size": { "x": diameter, "y": diameter, "z": diameter },
        "color": color(c),
    })
}

pub fn text(at: [f64; 3], text: &str, font_size: f64, c: Rgba) -> Value {
    json!({
        "pose": pose(at[0], at[1], at[2], 0.0),
        "billboard": true,
        "font_size": font_size,
        "scale_invariant": true,
        "color": color(c),
        "text": text,
    })
}

/// Every entity of the topic created before `ns` goes (type 1, ALL).
pub fn delete_all(ns: u64) -> Value {
    json!({ "timestamp": time(ns), "type": 1, "id": "" })
}

pub fn scene_update(deletions: Vec<Value>, entities: Vec<Value>) -> Value {
    json!({ "deletions": deletions, "entities": entities })
}
