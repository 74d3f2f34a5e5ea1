//! `oberon topic list|hz|echo|info` and `spy` with several globs, against
//! a launched suite (issue 19, item 1); closed pipes end quietly (item 3).

mod common;
#[path = "suite_support/mod.rs"]
mod suite;

use std::io::Read;
use std::process::{Command, Stdio};
use std::time::Duration;

use common::{run_oberon_async, text, Scratch};
use oberon_client::{Comms, Options};
use oberon_protocol::payloads::HEADING;
use suite::{mission, Launch};

fn args(v: &[&str]) -> Vec<String> {
    v.iter().map(|s| s.to_string()).collect()
}

/// The sampler's HEADING rate from its own stamps over `window`.
async fn stamped_rate(hub: &str, window: Duration) -> f64 {
    let comms = Comms::connect(Options::new("rate-probe", hub))
        .await
        .expect("connect");
    let mut sub = comms.subscribe(&HEADING).from("sampler");
    sub.ready().await;
    let mut stamps = Vec::new();
    let end = tokio::time::Instant::now() + window;
    while let Ok(Some(Ok(m))) = tokio::time::timeout_at(end, sub.recv()).await {
        stamps.push(m.header.stamp);
    }
    assert!(stamps.len() > 10, "the sampler publishes HEADING");
    let span = (stamps[stamps.len() - 1] - stamps[0]) as f64 / 1e9;
    (stamps.len() - 1) as f64 / span
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn topic_tools_against_a_launched_suite() {
    let mut launch = Launch::start(&[&mission("test-suite.toml")]);
    launch.wait_hub();
    launch.wait_started("sampler");
    launch.wait_started("pid");
    let hub = launch.hub.clone();
    tokio::time::sleep(Duration::from_secs(1)).await;

    // hz: the tool's figure from a 5 s window against the test's own
    // measure from the message stamps over the same stretch.
    let hz = tokio::spawn(run_oberon_async(args(&[
        "topic",
        "hz",
        "HEADING",
        "--from",
        "sampler",
        "--hub",
        &hub,
        "--window",
        "5",
        "--duration",
        "5.5",
        "--json",
    ])));
    let measured = stamped_rate(&hub, Duration::from_secs(5)).await;
    let out = hz.await.expect("join");
    assert!(out.status.success(), "hz: {}", text(&out.stderr));
    let last = text(&out.stdout)
        .lines()
        .rfind(|l| l.contains("\"HEADING\""))
        .map(str::to_owned)
        .expect("an hz report for HEADING");
    let fig: serde_json::Value = serde_json::from_str(&last).expect("json");
    let rate = fig["rate_hz"].as_f64().expect("rate");
    assert!(
        (rate - measured).abs() / measured < 0.10,
        "topic hz says {rate:.2} Hz, the stamps say {measured:.2} Hz"
    );
    assert!(
        (rate - 30.0).abs() / 30.0 < 0.10,
        "the sampler's nominal 30 Hz, got {rate:.2}"
    );
    assert!(fig["min_s"].as_f64() <= fig["max_s"].as_f64() && fig["std_s"].as_f64() >= Some(0.0));

    // list: HEADING with its publisher, the VSI among its subscribers.
    let out = run_oberon_async(args(&[
        "topic", "list", "--hub", &hub, "--json", "--window", "1.5",
    ]))
    .await;
    assert!(out.status.success(), "list: {}", text(&out.stderr));
    let doc: serde_json::Value = serde_json::from_slice(&out.stdout).expect("json");
    let topics = doc["topics"].as_array().expect("topics");
    let heading = topics
        .iter()
        .find(|t| t["name"] == "HEADING")
        .expect("HEADING listed");
    assert_eq!(heading["publishers"], serde_json::json!(["sampler"]));
    let subs = heading["subscribers"].as_array().expect("subscribers");
    assert!(
        subs.iter().any(|s| s == "vsi"),
        "the VSI stores HEADING: {subs:?}"
    );
    assert!(heading["rate_hz"].as_f64().is_some_and(|r| r > 20.0));
    assert!(heading["bandwidth_bytes_per_s"]
        .as_f64()
        .is_some_and(|b| b > 0.0));
    assert!(topics.iter().any(|t| t["name"] == "THRUSTER_CMD"));

    // echo: the whole payload, and one field of it.
    let out = run_oberon_async(args(&[
        "topic",
        "echo",
        "PID_STATUS",
        "--hub",
        &hub,
        "--count",
        "1",
    ]))
    .await;
    assert!(out.status.success(), "echo: {}", text(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("one JSON payload");
    assert!(
        v["output"]["port"].is_number() && v.get("mode").is_some(),
        "{v}"
    );
    let out = run_oberon_async(args(&[
        "topic",
        "echo",
        "PID_STATUS",
        "--hub",
        &hub,
        "--count",
        "2",
        "--field",
        "output.port",
    ]))
    .await;
    assert!(out.status.success(), "echo --field: {}", text(&out.stderr));
    let lines: Vec<String> = text(&out.stdout).lines().map(str::to_owned).collect();
    assert_eq!(lines.len(), 2);
    assert!(lines.iter().all(|l| l.parse::<f64>().is_ok()), "{lines:?}");

    // info: the catalogue's schema with who publishes and subscribes now.
    let out = run_oberon_async(args(&[
        "topic", "info", "HEADING", "--hub", &hub, "--json", "--window", "1",
    ]))
    .await;
    assert!(out.status.success(), "info: {}", text(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("json");
    assert_eq!(v["type"], "Heading");
    assert_eq!(v["live_publishers"], serde_json::json!(["sampler"]));
    assert!(v["subscribers"]
        .as_array()
        .expect("subs")
        .iter()
        .any(|s| s == "vsi"));
    assert!(v["fields"]
        .as_array()
        .expect("fields")
        .iter()
        .any(|f| f["unit"] == "rad"));

    // spy: several globs, each message once.
    let out = run_oberon_async(args(&[
        "spy",
        "HEADING",
        "DEPTH",
        "HEAD*",
        "--hub",
        &hub,
        "--json",
        "--duration",
        "1.5",
    ]))
    .await;
    assert!(out.status.success(), "spy: {}", text(&out.stderr));
    let mut seen = std::collections::BTreeMap::<(String, u64), u32>::new();
    for l in text(&out.stdout).lines() {
        let v: serde_json::Value = serde_json::from_str(l).expect("json line");
        let key = (
            v["name"].as_str().unwrap_or("").to_owned(),
            v["seq"].as_u64().unwrap_or(0),
        );
        *seen.entry(key).or_default() += 1;
    }
    assert!(seen.keys().any(|(n, _)| n == "HEADING") && seen.keys().any(|(n, _)| n == "DEPTH"));
    assert!(
        seen.values().all(|c| *c == 1),
        "a message matched by two globs shows once"
    );

    // A glob that can never match is refused, saying why.
    let out = run_oberon_async(args(&["spy", "heading", "--hub", &hub, "--duration", "1"])).await;
    assert!(!out.status.success());
    let err = text(&out.stderr);
    assert!(
        err.contains("never match") && err.contains("\"HEADING\""),
        "{err}"
    );
}

#[test]
fn log_cat_into_head_exits_0_with_nothing_on_stderr() {
    let scratch = Scratch::new("cat-pipe");
    let log = scratch.path("run.mcap");
    // Enough lines that the pipe closes while cat still writes.
    common::heading_log(&log, 20_000, 1);
    for cmd in [vec!["log", "cat"], vec!["log", "export"]] {
        let mut child = Command::new(common::OBERON)
            .args(&cmd)
            .arg(&log)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .expect("spawn");
        // `| head -1`: read one line, then close the pipe.
        let mut stdout = child.stdout.take().expect("stdout");
        let mut first = Vec::new();
        let mut b = [0u8; 1];
        while stdout.read_exact(&mut b).is_ok() && b[0] != b'\n' {
            first.push(b[0]);
        }
        drop(stdout);
        let status = child.wait().expect("wait");
        let mut err = String::new();
        let _ = child
            .stderr
            .take()
            .expect("stderr")
            .read_to_string(&mut err);
        assert!(!first.is_empty(), "{cmd:?} printed a first line");
        assert!(status.success(), "{cmd:?} | head -1 exited {status}: {err}");
        assert!(err.is_empty(), "{cmd:?} | head -1 said: {err}");
    }
}
