//! The Python package (clients/python) against the real suite: its
//! generated code is not stale; a Python app launched by a mission steers
//! the pid; a Python spy over a pool trial decodes every message as the
//! Rust export does; Python reads a native log as `oberon log cat` does.
//! The package is used from the source tree (PYTHONPATH), with its PyPI
//! dependencies installed on first use; .ci/run installs it with pip too.

mod common;
mod python_support;
mod suite_support;

use std::collections::HashMap;
use std::io::{BufRead, BufReader};
use std::path::PathBuf;
use std::process::{Command, Stdio};
use std::time::Duration;

use common::Scratch;
use oberon_client::{Comms, Options};
use oberon_protocol::payloads::{PidMode, PID_STATUS};
use oberon_protocol::Topic;
use python_support::{assert_generated_up_to_date, python, REPO};
use serde_json::Value;
use suite_support::{mission, Launch, OBERON};

#[test]
fn the_generated_python_is_up_to_date() {
    assert_generated_up_to_date(
        "python",
        "clients/python/oberon",
        "msg gen python clients/python/oberon",
    );
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_python_app_in_a_mission_reads_heading_and_the_pid_obeys_its_setpoint() {
    let scratch = Scratch::new("python-app-mission");
    let file = scratch.path("mission.toml");
    // The app's settings keep their defaults: the launcher does not take
    // `[app.<name>]` sections yet (issue 14), see python_app.rs for them.
    std::fs::write(
        &file,
        format!(
            "[mission]\nname = \"test-python-app\"\ntime_scale = 4.0\n\
             [launch]\nstop_timeout = 2.0\nstart_interval = 0.0\n\
             [[process]]\nname = \"sim\"\nargs = [\"sim\"]\n\
             [[process]]\nname = \"sampler\"\nargs = [\"sampler\"]\n\
             [[process]]\nname = \"vsi\"\nargs = [\"vsi\"]\n\
             [[process]]\nname = \"pid\"\nargs = [\"pid\"]\n\
             [[process]]\nname = \"hold\"\ncommand = [\"python3\", \"{REPO}/examples/heading_hold.py\"]\n\
             env = {{ PYTHONUNBUFFERED = \"1\", PYTHONPATH = \"{REPO}/clients/python\" }}\n"
        ),
    )
    .expect("mission");
    let mut launch = Launch::start(&[file.to_str().expect("utf-8"), "--duration", "60"]);
    launch.wait_hub();
    let comms = Comms::connect(Options::new("python-app-watch", &launch.hub))
        .await
        .expect("connect");
    const HOLD_NOTE: Topic<String> = Topic::new("HOLD_NOTE");
    let mut status = comms.subscribe(&PID_STATUS).from("pid");
    let mut notes = comms.subscribe(&HOLD_NOTE).from("hold");
    let target = 45f64.to_radians();
    let obeyed = tokio::time::timeout(Duration::from_secs(30), async {
        loop {
            let s = status.recv().await.expect("stream").expect("typed");
            if s.value.mode == PidMode::Manual && (s.value.heading_setpoint - target).abs() < 1e-9 {
                return s.value;
            }
        }
    })
    .await
    .unwrap_or_else(|_| panic!("the pid never took the app's setpoint\n{}", launch.dump()));
    assert!((obeyed.depth_setpoint - 1.0).abs() < 1e-9, "{obeyed:?}");
    // The app decoded the sampler's headings (its note counts them).
    let note = tokio::time::timeout(Duration::from_secs(20), async {
        loop {
            let n = notes.recv().await.expect("stream").expect("typed");
            let count: u64 = n
                .value
                .split(' ')
                .next()
                .and_then(|c| c.parse().ok())
                .unwrap_or(0);
            if count > 0 {
                return n.value;
            }
        }
    })
    .await
    .expect("a HOLD_NOTE counting headings");
    assert!(note.contains("headings, error "), "{note}");
    comms.close().await;
    let _ = launch.child.kill();
}

/// A pool trial at 4x with the logger, for `seconds` of mission time;
/// `during` runs once the hub is up. Returns the trial's log.
fn pool_trial(scratch: &Scratch, seconds: &str, during: impl FnOnce(&str)) -> PathBuf {
    let mut launch = Launch::start(&[
        &mission("test-map-pool.toml"),
        "--duration",
        seconds,
        "--log-dir",
        scratch.0.to_str().expect("utf-8"),
    ]);
    launch.wait_hub();
    let hub = launch.hub.clone();
    during(&hub);
    let status = launch.wait_exit(Duration::from_secs(180));
    assert!(status.success(), "launch: {status}\n{}", launch.dump());
    let logs: Vec<PathBuf> = std::fs::read_dir(&scratch.0)
        .expect("log dir")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "mcap"))
        .collect();
    assert_eq!(logs.len(), 1, "one log expected: {logs:?}");
    logs[0].clone()
}

fn jsonl(text: &str) -> Vec<Value> {
    text.lines()
        .filter(|l| l.starts_with('{'))
        .map(|l| serde_json::from_str(l).expect("a JSON line"))
        .collect()
}

fn key(v: &Value) -> (String, String, u64) {
    (
        v["source"].as_str().unwrap_or_default().to_owned(),
        v["name"].as_str().unwrap_or_default().to_owned(),
        v["seq"].as_u64().unwrap_or(u64::MAX),
    )
}

#[test]
fn a_python_spy_over_a_pool_trial_decodes_every_message_as_the_rust_export() {
    let scratch = Scratch::new("python-spy-trial");
    let mut spy = None;
    let log = pool_trial(&scratch, "40", |hub| {
        let mut child = python("client_spy.py", &[hub])
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .expect("python3");
        let mut out = BufReader::new(child.stdout.take().expect("stdout"));
        let mut ready = String::new();
        out.read_line(&mut ready).expect("spy output");
        assert_eq!(ready.trim(), "READY", "the spy did not start");
        // Read as it goes: a full pipe would stall the spy.
        let reader = std::thread::spawn(move || {
            let mut text = String::new();
            std::io::Read::read_to_string(&mut out, &mut text).map(|_| text)
        });
        spy = Some((child, reader));
    });
    let (mut child, reader) = spy.expect("spy");
    let text = reader.join().expect("reader").expect("spy output");
    let status = child.wait().expect("spy exit");
    let mut err = String::new();
    if let Some(mut e) = child.stderr.take() {
        let _ = std::io::Read::read_to_string(&mut e, &mut err);
    }
    assert!(status.success(), "the spy failed: {err}");
    let summary: Value = text
        .lines()
        .filter_map(|l| serde_json::from_str::<Value>(l).ok())
        .find_map(|v| v.get("summary").cloned())
        .expect("the spy's summary");
    assert_eq!(summary["raw"], 0, "{summary}");
    assert_eq!(summary["dropped"], 0, "{summary}");
    let seen = jsonl(&text);
    assert!(seen.len() > 1000, "{summary}");

    let export = Command::new(OBERON)
        .args(["log", "export", "--format", "jsonl"])
        .arg(&log)
        .output()
        .expect("log export");
    assert!(export.status.success());
    let logged = jsonl(&String::from_utf8_lossy(&export.stdout));
    let index: HashMap<_, usize> = logged
        .iter()
        .enumerate()
        .map(|(i, v)| (key(v), i))
        .collect();
    // Each stream's logged span: the spy and the logger join and leave at
    // different moments, so only what the spy heard inside it must be logged.
    let mut span: HashMap<(String, String), (u64, u64)> = HashMap::new();
    for v in &logged {
        let (source, name, seq) = key(v);
        let e = span.entry((source, name)).or_insert((seq, seq));
        e.0 = e.0.min(seq);
        e.1 = e.1.max(seq);
    }
    // Message for message: every decoded value the spy saw equals the
    // export's; between the first and the last it matched, it missed none.
    let mut matched = Vec::new();
    let mut unlogged = Vec::new();
    for v in &seen {
        let Some(&i) = index.get(&key(v)) else {
            let (source, name, seq) = key(v);
            if let Some(&(lo, hi)) = span.get(&(source.clone(), name.clone())) {
                if (lo..=hi).contains(&seq) {
                    unlogged.push(format!("{source}/{name}#{seq}"));
                }
            }
            continue;
        };
        let mut expected = logged[i].clone();
        expected.as_object_mut().expect("object").remove("t");
        let mut got = v.clone();
        // Live messages have no log time.
        assert_eq!(
            got.as_object_mut().expect("object").remove("t"),
            Some(Value::Null)
        );
        assert_eq!(got, expected, "the spy and the export differ");
        matched.push(i);
    }
    assert!(
        unlogged.is_empty(),
        "{} messages the spy heard inside the log's span are not in the log: {:?}",
        unlogged.len(),
        &unlogged[..unlogged.len().min(10)]
    );
    matched.sort_unstable();
    let (first, last) = (matched[0], matched[matched.len() - 1]);
    assert_eq!(
        matched.len(),
        last - first + 1,
        "the spy missed logged messages"
    );
    // The spy joins after the logger (Python's start-up, a second or more
    // on a loaded machine): what it heard must be contiguous and plenty.
    assert!(
        matched.len() > 1000,
        "{} of {}",
        matched.len(),
        logged.len()
    );
    println!(
        "the spy matched {} of {} logged messages",
        matched.len(),
        logged.len()
    );
    let names: std::collections::BTreeSet<&str> =
        seen.iter().filter_map(|v| v["name"].as_str()).collect();
    for name in [
        "SIM_TRUTH",
        "HEADING",
        "SONAR_PING",
        "LANDMARK_OBS",
        "PID_STATUS",
        "MAP_ABSOLUTE",
        "HUB_STATUS",
    ] {
        assert!(names.contains(name), "no {name} among {names:?}");
    }
}

#[test]
fn python_reads_a_native_log_as_log_cat_does() {
    let scratch = Scratch::new("python-log-cat");
    let log = pool_trial(&scratch, "20", |_| {});
    for only in [None, Some("HEADING")] {
        let mut cat = Command::new(OBERON);
        cat.args(["log", "cat"]).arg(&log);
        let mut args = vec![log.to_str().expect("utf-8")];
        if let Some(glob) = only {
            cat.args(["--only", glob]);
            args.push(glob);
        }
        let cat = cat.output().expect("log cat");
        assert!(cat.status.success());
        let expected: Vec<String> = String::from_utf8_lossy(&cat.stdout)
            .lines()
            .map(|l| l.splitn(5, ' ').take(4).collect::<Vec<_>>().join(" "))
            .collect();
        let out = python("client_log_lines.py", &args)
            .output()
            .expect("python3");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(out.status.success(), "{err}");
        assert!(err.contains("raw 0"), "{err}");
        let got: Vec<String> = String::from_utf8_lossy(&out.stdout)
            .lines()
            .map(str::to_owned)
            .collect();
        assert!(expected.len() > 100, "{}", expected.len());
        assert_eq!(got.len(), expected.len(), "{only:?}");
        for (g, e) in got.iter().zip(&expected) {
            assert_eq!(g, e, "{only:?}");
        }
    }
    // The generated runtime's bytes are the Rust encoder's, type by type.
    let out = python("client_reencode.py", &[log.to_str().expect("utf-8")])
        .output()
        .expect("python3");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let summary: Value = serde_json::from_slice(&out.stdout).expect("summary");
    println!("re-encoded byte for byte: {summary}");
    for t in [
        "SimTruth",
        "SimWorld",
        "Heading",
        "SonarPing",
        "LandmarkObs",
        "PidStatus",
        "MapAbsolute",
        "HubStatus",
        "HubProcessJoined",
    ] {
        assert!(
            summary["types"][t].as_u64().unwrap_or(0) > 0,
            "no {t}: {summary}"
        );
    }
}
