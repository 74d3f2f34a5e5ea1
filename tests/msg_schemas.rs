//! The catalogue's JSON Schemas hold for real traffic and refuse what they
//! should: a pool-trial log exported with `--format mcap-json` validates
//! message by message with Python's standard `jsonschema` validator (zero
//! failures), while a message with an extra or a missing field fails, and
//! a frame of a schema id outside the catalogue is exported raw with its
//! header.

mod common;
mod suite_support;

use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Duration;

use common::Scratch;
use oberon_logfile::{LogWriter, WriterOptions};
use oberon_protocol::catalogue;
use oberon_protocol::frame::message_frame;
use oberon_protocol::payloads::{
    Heading, LandmarkObs, PidMode, PidStatus, ThrusterCmd, HEADING, LANDMARK_OBS, PID_STATUS,
};
use oberon_protocol::{HeaderRef, Payload, Topic};
use serde_json::Value;
use suite_support::{mission, Launch, OBERON};

fn export_mcap_json(log: &Path, out: &Path) {
    let run = Command::new(OBERON)
        .args(["log", "export", "--format", "mcap-json", "-o"])
        .args([out, log])
        .env("RUST_LOG", "warn")
        .output()
        .expect("run oberon");
    assert!(
        run.status.success(),
        "export: {}",
        String::from_utf8_lossy(&run.stderr)
    );
}

/// Runs tests/python/validate_mcap_json.py on an exported file.
fn validate(file: &Path, mutate: bool) -> Value {
    common::python_with("mcap.reader", "mcap");
    common::python_with("jsonschema", "jsonschema");
    let script = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/python/validate_mcap_json.py"
    );
    let mut cmd = Command::new("python3");
    cmd.arg(script).arg(file);
    if mutate {
        cmd.arg("--mutate");
    }
    let out = cmd.output().expect("python3");
    assert!(
        out.status.success(),
        "the validator failed (pip install mcap jsonschema; .ci/run does it): {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("one JSON summary")
}

#[test]
fn a_pool_trial_log_validates_against_the_catalogue_schemas() {
    let scratch = Scratch::new("msg-schemas-trial");
    // 40 s of mission time at 4x: every process of the trial publishes
    // (the logger records broadcasts: VSI_QUERY and VSI_REPLY, point to
    // point, are not in it).
    let mut launch = Launch::start(&[
        &mission("test-map-pool.toml"),
        "--duration",
        "40",
        "--log-dir",
        scratch.0.to_str().expect("utf-8"),
    ]);
    let status = launch.wait_exit(Duration::from_secs(120));
    assert!(status.success(), "launch: {status}\n{}", launch.dump());
    let logs: Vec<PathBuf> = std::fs::read_dir(&scratch.0)
        .expect("log dir")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "mcap"))
        .collect();
    assert_eq!(logs.len(), 1, "one log expected: {logs:?}");
    let exported = scratch.0.join("trial.json.mcap");
    export_mcap_json(&logs[0], &exported);

    let summary = validate(&exported, false);
    println!("validation: {summary}");
    assert_eq!(summary["failures"], Value::Array(vec![]), "{summary}");
    assert!(
        summary["messages"].as_u64().expect("count") > 1000,
        "{summary}"
    );
    // Every channel carries its catalogue type's schema, none inferred or raw.
    let channels = summary["channels"].as_object().expect("channels");
    for (name, schema_name) in channels {
        let m =
            catalogue::message(name).unwrap_or_else(|| panic!("{name} is not in the catalogue"));
        assert_eq!(schema_name, m.codec.type_name, "{name}");
    }
    for name in [
        "SIM_TRUTH",
        "SIM_WORLD",
        "HEADING",
        "YAW_RATE",
        "DEPTH",
        "SONAR_PING",
        "PRINCIPAL_RETURN",
        "LANDMARK_OBS",
        "THRUSTER_CMD",
        "PID_STATUS",
        "MAP_RELATIVE",
        "MAP_ABSOLUTE",
        "VEHICLE_POSE",
        "HUB_PROCESS_JOINED",
        "HUB_STATUS",
    ] {
        assert!(
            channels.contains_key(name),
            "no {name} in the trial: {summary}"
        );
    }
}

fn write<T: Payload>(w: &mut LogWriter<BufWriter<File>>, t: u64, topic: &Topic<T>, value: &T) {
    let header = HeaderRef {
        name: topic.name(),
        source: "test",
        dest: None,
        seq: t,
        stamp: t,
        schema: T::SCHEMA,
    };
    let frame = message_frame(&header, value).expect("frame");
    w.write_frame(t, &frame).expect("write");
}

#[test]
fn an_extra_or_missing_field_fails_and_unknown_schemas_stay_raw() {
    let scratch = Scratch::new("msg-schemas-strict");
    let log = scratch.0.join("a.mcap");
    let mut w = LogWriter::create(&log, &WriterOptions::default()).expect("create log");
    let t0 = 1_800_000_000_000_000_000u64;
    write(
        &mut w,
        t0,
        &HEADING,
        &Heading {
            heading: 1.0,
            sigma: 0.1,
        },
    );
    for (i, label) in [Some(3), None].into_iter().enumerate() {
        let obs = LandmarkObs {
            range: 4.0,
            bearing: 0.5,
            sigma_range: 0.1,
            sigma_bearing: 0.02,
            heading: 1.0,
            sigma_heading: 0.01,
            label,
            stamp: t0 + i as u64,
        };
        write(&mut w, t0 + 1 + i as u64, &LANDMARK_OBS, &obs);
    }
    let status = PidStatus {
        mode: PidMode::Helm,
        heading_setpoint: 1.0,
        depth_setpoint: 1.0,
        surge_setpoint: 0.5,
        heading_error: 0.1,
        depth_error: 0.0,
        output: ThrusterCmd {
            port: 0.1,
            starboard: 0.2,
            vertical: 0.0,
        },
        waypoint: Some(2),
        stopped: None,
    };
    write(&mut w, t0 + 3, &PID_STATUS, &status);
    // A frame of a schema id this build does not know.
    let unknown = HeaderRef {
        name: "HEADING",
        source: "future",
        dest: None,
        seq: 9,
        stamp: t0 + 4,
        schema: 0xdead_beef,
    };
    let frame = message_frame(
        &unknown,
        &Heading {
            heading: 2.0,
            sigma: 0.0,
        },
    )
    .expect("frame");
    w.write_frame(t0 + 4, &frame).expect("write");
    w.close().expect("close");
    let exported = scratch.0.join("a.json.mcap");
    export_mcap_json(&log, &exported);

    let summary = validate(&exported, true);
    println!("validation: {summary}");
    assert_eq!(summary["messages"], 5, "{summary}");
    assert_eq!(summary["failures"], Value::Array(vec![]), "{summary}");
    assert!(
        summary["mutations"].as_u64().expect("count") >= 30,
        "{summary}"
    );
    assert_eq!(
        summary["mutations_accepted"],
        Value::Array(vec![]),
        "the schemas accept a message with an extra or a missing field"
    );
    // The unknown frame kept its header and its bytes, undecoded.
    let script = r#"
import json, sys
from mcap.reader import make_reader
with open(sys.argv[1], "rb") as f:
    for schema, channel, message in make_reader(f).iter_messages():
        if schema.name == "RawFrame":
            print(json.dumps(json.loads(message.data)))
"#;
    let out = Command::new("python3")
        .args(["-c", script])
        .arg(&exported)
        .output()
        .expect("python3");
    let text = String::from_utf8_lossy(&out.stdout);
    let raw: Vec<Value> = text
        .lines()
        .map(|l| serde_json::from_str(l).expect("json"))
        .collect();
    assert_eq!(
        raw.len(),
        1,
        "{text} {}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(raw[0]["header"]["schema"], 0xdead_beefu32);
    assert_eq!(raw[0]["header"]["source"], "future");
    assert!(raw[0].get("heading").is_none(), "decoded as something else");
    assert!(!raw[0]["payload_hex"].as_str().unwrap_or("").is_empty());
}
