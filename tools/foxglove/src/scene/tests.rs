use serde_json::json;

use super::*;

fn all(_: Derived) -> bool {
    true
}

#[test]
fn world_gives_the_pool_and_one_entity_per_target() {
    let mut s = Scene::new();
    let w = json!({"pool_length": 50.0, "pool_width": 20.0, "landmarks": [
        {"id": 1, "x": 10.0, "y": 5.0}, {"id": 2, "x": 20.0, "y": 15.0}]});
    let out = s.ingest("SIM_WORLD", 7, &w, all);
    assert_eq!(out.len(), 1);
    assert_eq!(out[0].derived, Derived::World);
    let ents = out[0].value["entities"].as_array().expect("entities");
    assert_eq!(ents.len(), 3);
    assert_eq!(ents[2]["id"], "target/2");
    assert_eq!(ents[2]["spheres"][0]["pose"]["position"]["x"], 20.0);
    assert_eq!(ents[2]["spheres"][0]["pose"]["position"]["y"], 15.0);
    // Nothing wanted: nothing built.
    assert!(s.ingest("SIM_WORLD", 8, &w, |_| false).is_empty());
}

#[test]
fn poses_give_transforms_tracks_and_the_scan_lands_in_the_world() {
    let mut s = Scene::new();
    s.ingest("HEADING", 1, &json!({"heading": 0.0, "sigma": 0.1}), all);
    let out = s.ingest(
        "VEHICLE_POSE",
        2,
        &json!({"filter": "gpf", "x": 3.0, "y": 4.0, "cov": [1.0, 0.0, 0.0, 1.0]}),
        all,
    );
    let kinds: Vec<Derived> = out.iter().map(|o| o.derived).collect();
    assert_eq!(kinds, vec![Derived::Transforms, Derived::TrackGpf]);
    assert_eq!(out[0].value["transforms"][0]["child_frame_id"], VEHICLE_GPF);
    // No truth: the scan uses the GPF's pose; range 2 straight ahead.
    let out = s.ingest(
        "PRINCIPAL_RETURN",
        3,
        &json!({"bearing": 0.0, "range": 2.0}),
        all,
    );
    let sph = &out[0].value["entities"][0]["spheres"][0]["pose"]["position"];
    assert_eq!(
        (sph["x"].as_f64(), sph["y"].as_f64()),
        (Some(5.0), Some(4.0))
    );
    // A full turn later the return has left the scan.
    for k in 1..=5 {
        s.ingest(
            "SONAR_PING",
            4,
            &json!({"bearing": 1.6 * k as f64, "max_range": 10.0, "bins": [0, 9]}),
            all,
        );
    }
    let out = s.ingest(
        "PRINCIPAL_RETURN",
        3_100_000_000,
        &json!({"bearing": 8.0, "range": 1.0}),
        all,
    );
    assert_eq!(
        out[0].value["entities"][0]["spheres"]
            .as_array()
            .map(Vec::len),
        Some(1)
    );
    // The scan is sent at most every SCAN_EVERY_NS.
    let soon = s.ingest(
        "PRINCIPAL_RETURN",
        3_200_000_000,
        &json!({"bearing": 8.0, "range": 1.0}),
        all,
    );
    assert!(soon.is_empty());
}

#[test]
fn a_ping_is_a_point_per_echo() {
    let mut s = Scene::new();
    let ping = json!({"bearing": 0.0, "max_range": 4.0, "bins": [0, 10, 0, 200]});
    assert!(
        s.ingest("SONAR_PING", 9, &ping, all).is_empty(),
        "no pose yet, no frame"
    );
    s.ingest(
        "VEHICLE_POSE",
        8,
        &json!({"filter": "gpf", "x": 1.0, "y": 1.0, "cov": [1.0, 0.0, 0.0, 1.0]}),
        all,
    );
    let out = s.ingest(
        "SONAR_PING",
        9,
        &json!({"bearing": 0.0, "max_range": 4.0, "bins": [0, 10, 0, 200]}),
        all,
    );
    assert_eq!(out[0].value["frame_id"], VEHICLE_GPF);
    let data = out[0].value["data"].as_str().expect("base64");
    assert_eq!(
        data.len(),
        12,
        "one point of 9 bytes in base64: 10 is below 200/16"
    );
    assert!(s
        .ingest(
            "SONAR_PING",
            9,
            &json!({"bearing": 0.0, "max_range": 4.0, "bins": "x"}),
            all
        )
        .is_empty());
}

#[test]
fn relative_states_hang_off_the_absolute_maps() {
    let mut s = Scene::new();
    let rel = json!({"unconstrained": [], "loops_used": 1, "constrained": [
        {"i": 1, "j": 2, "estimate": [1.0, 2.0], "cov": [0.1, 0.0, 0.0, 0.1]},
        {"i": 7, "j": 2, "estimate": [1.0, 2.0], "cov": [0.1, 0.0, 0.0, 0.1]}]});
    let out = s.ingest("MAP_RELATIVE", 1, &rel, all);
    assert_eq!(out[0].value["entities"], json!([]), "nothing placed yet");
    s.ingest(
        "MAP_ABSOLUTE",
        2,
        &json!({"filter": "amf", "landmarks": [
        {"id": 1, "x": 10.0, "y": 5.0, "cov": [0.1, 0.0, 0.0, 0.1]}]}),
        all,
    );
    let out = s.ingest("MAP_RELATIVE", 3, &rel, all);
    let pts = &out[0].value["entities"][0]["lines"][0]["points"];
    assert_eq!(
        pts.as_array().map(Vec::len),
        Some(2),
        "only the state whose i is placed"
    );
    assert_eq!((&pts[1]["x"], &pts[1]["y"]), (&json!(11.0), &json!(7.0)));
}
