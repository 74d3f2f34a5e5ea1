//! `oberon log export FILE --format foxglove -o OUT.mcap` on the log of a
//! launched pool trial: the official `mcap` reader (Python) opens it; every
//! json channel validates (ajv) against its catalogue schema, every derived
//! channel against the official Foxglove JSON Schemas of
//! `@foxglove/schemas` (not our embedded copy, which must equal them); the
//! scene is coherent as it is live.

mod common;
mod foxglove_support;
mod suite_support;

use std::process::Command;
use std::time::Duration;

use common::{python_with, Scratch, OBERON};
use foxglove_support::{js_dir, node_script, npm_ready};
use oberon_foxglove::scene::Derived;
use oberon_protocol::payloads::message_info;
use serde_json::Value;
use suite_support::Launch;

#[test]
fn an_exported_trial_opens_with_the_scene() {
    python_with("mcap", "mcap");
    npm_ready();
    let dir = Scratch::new("foxglove-export");
    let logs = dir.path("logs");
    let logs_arg = logs.display().to_string();
    let mut l = Launch::start(&[
        "--set",
        "foxglove.listen=127.0.0.1:0",
        "--set",
        "psd.listen=127.0.0.1:0",
        "--set",
        "mission.duration=80",
        "--set",
        "mission.time_scale=4",
        "--log-dir",
        &logs_arg,
    ]);
    let status = l.wait_exit(Duration::from_secs(90));
    assert!(status.success(), "{}", l.dump());
    let log = std::fs::read_dir(&logs)
        .expect("the log dir")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .find(|p| p.extension().is_some_and(|x| x == "mcap"))
        .expect("a log");
    let out = dir.path("trial.foxglove.mcap");

    let no_out = Command::new(OBERON)
        .args(["log", "export"])
        .arg(&log)
        .args(["--format", "foxglove"])
        .output()
        .expect("run oberon");
    assert!(!no_out.status.success());
    assert!(String::from_utf8_lossy(&no_out.stderr).contains("needs an output file"));
    let export = Command::new(OBERON)
        .args(["log", "export"])
        .arg(&log)
        .args(["--format", "foxglove", "-o"])
        .arg(&out)
        .output()
        .expect("run oberon");
    let said = String::from_utf8_lossy(&export.stderr);
    assert!(export.status.success(), "{said}");
    assert!(said.contains("derived scene messages"), "{said}");

    // Read with the official reader (Python mcap), validate with ajv.
    let work = dir.path("check");
    std::fs::create_dir_all(&work).expect("mkdir");
    let check = Command::new("python3")
        .arg(js_dir().join("check_mcap.py"))
        .arg(&out)
        .arg(&work)
        .output()
        .expect("python3 check_mcap.py");
    assert!(
        check.status.success(),
        "{}",
        String::from_utf8_lossy(&check.stderr)
    );
    let r: Value = serde_json::from_slice(&check.stdout).expect("a JSON summary");
    // One message broken on purpose: the validation can fail.
    let schemas_file = std::fs::read_to_string(work.join("schemas.json")).expect("schemas.json");
    let ids: Value = serde_json::from_str(&schemas_file).expect("JSON");
    let scene_id = ids
        .as_object()
        .and_then(|o| o.iter().find(|(_, v)| v["name"] == "foxglove.SceneUpdate"))
        .map(|(k, _)| k.clone())
        .expect("a SceneUpdate schema");
    let mut lines = std::fs::OpenOptions::new()
        .append(true)
        .open(work.join("messages.jsonl"))
        .expect("messages.jsonl");
    std::io::Write::write_all(
        &mut lines,
        format!("{{\"s\": {scene_id}, \"t\": \"/broken\", \"d\": {{\"deletions\": []}}}}\n")
            .as_bytes(),
    )
    .expect("append");
    let v = node_script(
        "validate.js",
        &[&work.display().to_string()],
        Duration::from_secs(120),
    );
    let messages: u64 = r["counts"]
        .as_object()
        .expect("counts")
        .values()
        .filter_map(Value::as_u64)
        .sum();
    assert_eq!(
        v["invalid"], 1,
        "only the broken one fails: {}",
        v["errors"]
    );
    assert_eq!(v["errors"][0]["topic"], "/broken");
    assert_eq!(
        v["validated"].as_u64(),
        Some(messages),
        "every message validated"
    );
    assert!(messages > 5000, "{messages}");
    assert_eq!(
        v["embedded_differs"],
        serde_json::json!([]),
        "the embedded schemas are the official ones"
    );
    assert_eq!(v["official_used"].as_array().map(Vec::len), Some(4));
    assert_eq!(r["encodings"], serde_json::json!(["json"]));
    assert_eq!(r["schema_encodings"], serde_json::json!(["jsonschema"]));
    assert_eq!(r["log_times_sorted"], true);
    let schemas = r["schemas"].as_object().expect("schemas");
    for d in [
        Derived::Transforms,
        Derived::World,
        Derived::MapAmf,
        Derived::SonarPing,
        Derived::Scan,
        Derived::TrackAmf,
    ] {
        assert!(
            r["counts"][d.topic()].as_u64().unwrap_or(0) > 0,
            "nothing on {}: {}",
            d.topic(),
            r["counts"]
        );
        assert_eq!(schemas[d.topic()], d.schema_name());
    }
    // One relative map drawn per MAP_RELATIVE (projections are rare in a
    // short trial, there may be none).
    let n = |t: &str| r["counts"][t].as_u64().unwrap_or(0);
    assert_eq!(n("/scene/map/relative"), n("/MAP_RELATIVE"));
    assert_eq!(n("/scene/world"), n("/SIM_WORLD"));
    // Bus channels: /<NAME> with the catalogue's type.
    let mut bus = 0;
    for (topic, schema) in schemas {
        if let Some(info) = topic.strip_prefix('/').and_then(message_info) {
            assert_eq!(schema, info.codec.type_name, "{topic}");
            bus += 1;
        }
    }
    assert!(bus >= 12, "{schemas:?}");
    // Coherent: frames hang off world; targets where SIM_WORLD puts them.
    let transforms = r["transforms"].as_object().expect("transforms");
    for f in r["frames"].as_array().expect("frames") {
        let f = f.as_str().unwrap_or_default();
        assert!(
            f == "world" || transforms.get(f).is_some_and(|p| p == "world"),
            "frame {f} is not reachable: {transforms:?}"
        );
    }
    let targets = r["targets"].as_array().expect("targets");
    let world = r["world"].as_array().expect("SIM_WORLD");
    assert_eq!((targets.len(), world.len()), (6, 6));
    for w in world {
        let id = format!("target/{}", w["id"]);
        let t = targets.iter().find(|t| t["id"] == id.as_str()).expect(&id);
        assert_eq!((&t["x"], &t["y"]), (&w["x"], &w["y"]));
    }
}
