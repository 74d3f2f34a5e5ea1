//! The live Foxglove server in a launched suite (the default mission),
//! driven by real clients: the official `@foxglove/ws-protocol` client on
//! Node (foxglove.websocket.v1) and a raw client offering only
//! foxglove.sdk.v1. They get serverInfo and the advertisements, decode a
//! HEADING, the pool's six targets and the transforms; every message
//! validates against its advertised schema (ajv; the official Foxglove
//! JSON Schemas for the scene, the catalogue's for the bus); every frame
//! the scene uses is reachable from `world`; PID_SETPOINT published with
//! the token reaches the hub, without it is refused; hostile input gets
//! error statuses and leaves the connection and the server working.

mod foxglove_support;
mod suite_support;

use std::collections::BTreeSet;
use std::time::Duration;

use foxglove_support::{node, urls};
use oberon_client::{Comms, Options};
use oberon_foxglove::scene::Derived;
use oberon_protocol::payloads::{MESSAGES, PID_SETPOINT};
use serde_json::Value;
use suite_support::Launch;

fn topics(v: &Value) -> BTreeSet<String> {
    v.as_array()
        .map(|a| {
            a.iter()
                .filter_map(|t| t.as_str().map(str::to_owned))
                .collect()
        })
        .unwrap_or_default()
}

fn count(r: &Value, topic: &str) -> u64 {
    r["counts"][topic].as_u64().unwrap_or(0)
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_launched_suite_in_foxglove() {
    let dir = std::env::temp_dir().join(format!("oberon-foxglove-live-{}", std::process::id()));
    let logs = dir.display().to_string();
    let mut l = Launch::start(&[
        "--set",
        "foxglove.listen=127.0.0.1:0",
        "--set",
        "psd.listen=127.0.0.1:0",
        "--set",
        "mission.duration=90",
        "--log-dir",
        &logs,
    ]);
    l.wait_hub();
    let line = l.wait_line("the Foxglove URL", Duration::from_secs(30), |l| {
        l.contains("foxglove | foxglove: open ws://")
    });
    let (url, bare) = urls(&line);
    assert!(url.contains("?token=") && !bare.ends_with(":0/"), "{line}");
    let watcher = Comms::connect(Options::new("fox-test-watch", &l.hub))
        .await
        .expect("join the hub");
    let mut setpoints = watcher.subscribe(&PID_SETPOINT);
    setpoints.ready().await;

    let (u, b) = (url.clone(), bare.clone());
    let r =
        tokio::task::spawn_blocking(move || node(&["live", &u, &b, "10"], Duration::from_secs(40)))
            .await
            .expect("node");
    let caps = &r["serverInfo"]["capabilities"];
    assert!(
        caps.as_array()
            .is_some_and(|c| c.iter().any(|c| c == "clientPublish")),
        "{r}"
    );
    let got = topics(&r["topics"]);
    for m in MESSAGES {
        assert!(
            got.contains(&format!("/{}", m.name)),
            "/{} not advertised: {got:?}",
            m.name
        );
    }
    for d in Derived::ALL {
        assert!(got.contains(d.topic()), "{} not advertised", d.topic());
    }
    for t in [
        "/HEADING",
        "/scene/world",
        "/tf",
        "/scene/sonar/ping",
        "/SIM_WORLD",
    ] {
        assert!(count(&r, t) > 0, "nothing on {t}: {}", r["counts"]);
    }
    assert_eq!(
        r["invalid"],
        serde_json::json!([]),
        "messages that fail their schema"
    );
    assert!(
        r["validated"].as_u64().unwrap_or(0) > 200,
        "{}",
        r["validated"]
    );
    // The six targets, where SIM_WORLD puts them.
    let targets = r["targets"]
        .as_array()
        .expect("a SceneUpdate of /scene/world");
    assert_eq!(targets.len(), 6, "{targets:?}");
    let world = r["world"].as_array().expect("SIM_WORLD");
    assert_eq!(world.len(), 6);
    for w in world {
        let id = format!("target/{}", w["id"]);
        let t = targets.iter().find(|t| t["id"] == id.as_str()).expect(&id);
        assert_eq!((&t["x"], &t["y"]), (&w["x"], &w["y"]), "{id}");
    }
    // The scene is coherent: every frame used hangs off `world`.
    assert!(
        topics(&r["frames"]).contains("vehicle_truth"),
        "{}",
        r["frames"]
    );
    assert_eq!(
        r["unreachable"],
        serde_json::json!([]),
        "transforms {}",
        r["transforms"]
    );
    // Publishing: with the token it reaches the hub, without it is refused.
    assert_eq!(r["published"], true);
    let sp = tokio::time::timeout(Duration::from_secs(10), setpoints.recv())
        .await
        .expect("PID_SETPOINT within 10 s")
        .expect("a subscription")
        .expect("a setpoint");
    assert_eq!(sp.header.source, "foxglove");
    assert_eq!(sp.value.heading, Some(0.785));
    let refused = r["refusedWithoutToken"]
        .as_array()
        .expect("the tokenless client's statuses");
    assert!(
        refused
            .iter()
            .any(|s| s["level"] == 2 && s["message"].as_str().unwrap_or("").contains("token")),
        "{refused:?}"
    );
    let own = r["statuses"].as_array().map(Vec::len).unwrap_or(0);
    assert_eq!(
        own, 0,
        "the client with the token got statuses: {}",
        r["statuses"]
    );

    // A client offering only foxglove.sdk.v1: the same channels, ids picked
    // by the server, the same messages.
    let u = url.clone();
    let s = tokio::task::spawn_blocking(move || node(&["sdk", &u, "4"], Duration::from_secs(30)))
        .await
        .expect("node");
    assert_eq!(s["protocol"], "foxglove.sdk.v1");
    let sdk_topics = topics(&s["topics"]);
    assert!(got.is_subset(&sdk_topics), "{got:?} vs {sdk_topics:?}");
    assert!(
        s["responses"][0]["subscriptions"]
            .as_array()
            .is_some_and(|a| a.len() == 3),
        "{s}"
    );
    for t in ["/HEADING", "/scene/world", "/tf"] {
        assert!(count(&s, t) > 0, "sdk.v1: nothing on {t}: {s}");
    }
    assert_eq!(s["invalid"], 0);

    // Hostile input: an error status each, the connection keeps working,
    // an oversized frame closes only its own connection.
    let u = url.clone();
    let h = tokio::task::spawn_blocking(move || node(&["hostile", &u], Duration::from_secs(30)))
        .await
        .expect("node");
    let errors: Vec<&str> = h["statuses"]
        .as_array()
        .expect("statuses")
        .iter()
        .filter(|s| s["level"] == 2)
        .filter_map(|s| s["message"].as_str())
        .collect();
    for want in [
        "not JSON",
        "unknown or unsupported op",
        "`op`",
        "no channel 999999",
        "`id`",
        "must be an array",
        "opcode 7",
        "5-byte header",
        "not advertised",
        "only /PID_SETPOINT",
    ] {
        assert!(
            errors.iter().any(|e| e.contains(want)),
            "no error about {want:?}: {errors:?}"
        );
    }
    assert!(
        h["afterwards"].as_u64().unwrap_or(0) > 0,
        "no HEADING after the hostile input: {h}"
    );
    assert!(
        !h["closedBig"].is_null(),
        "the oversized frame's connection stayed open: {h}"
    );
    // And the server still serves everyone.
    let u = url.clone();
    let again =
        tokio::task::spawn_blocking(move || node(&["sdk", &u, "2"], Duration::from_secs(30)))
            .await
            .expect("node");
    assert!(count(&again, "/HEADING") > 0, "{again}");
    let _ = std::fs::remove_dir_all(&dir);
}
