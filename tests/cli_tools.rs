//! End to end: `oberon status`, `spy` and `pub` as a user runs them.

mod common;

use std::io::{BufRead, BufReader};
use std::process::Command;
use std::time::Duration;

use common::{within, Hub, Proc, OBERON};
use oberon_protocol::payloads::{PidMode, HEADING, PID_SETPOINT};

fn oberon(args: &[&str]) -> std::process::Output {
    Command::new(OBERON)
        .args(args)
        .env("RUST_LOG", "warn")
        .output()
        .expect("run oberon")
}

#[tokio::test]
async fn status_json_lists_every_process_with_its_window() {
    let hub = Hub::start();
    let sampler = hub.client("sampler").await;
    let pid = hub.client("pid").await;
    let mut sub = pid.subscribe(&HEADING).from("sampler");
    sub.ready().await;
    for i in 0..50 {
        sampler
            .publish(
                &HEADING,
                &oberon_protocol::payloads::Heading {
                    heading: i as f64,
                    sigma: 0.0,
                },
            )
            .await
            .expect("pub");
    }
    // Let one status tick sample the traffic.
    tokio::time::sleep(Duration::from_millis(1200)).await;
    let out = oberon(&["status", "--hub", &hub.addr, "--json"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let doc: serde_json::Value = serde_json::from_slice(&out.stdout).expect("one JSON document");
    let procs = doc["processes"].as_array().expect("processes array");
    let names: Vec<&str> = procs.iter().filter_map(|p| p["name"].as_str()).collect();
    assert!(
        names.contains(&"sampler") && names.contains(&"pid"),
        "{names:?}"
    );
    for p in procs {
        for key in [
            "name",
            "address",
            "since",
            "msgs_in_per_s",
            "msgs_out_per_s",
            "bytes_in_per_s",
            "bytes_out_per_s",
            "drops",
            "subscriptions",
        ] {
            assert!(p.get(key).is_some(), "process {} lacks {key}", p["name"]);
        }
    }
    let pid_row = procs.iter().find(|p| p["name"] == "pid").expect("pid row");
    let subs = pid_row["subscriptions"].as_array().expect("array");
    assert!(
        subs.iter()
            .any(|s| s["name"] == "HEADING" && s["source"] == "sampler"),
        "{subs:?}"
    );
    let sampler_row = procs
        .iter()
        .find(|p| p["name"] == "sampler")
        .expect("sampler row");
    assert!(
        sampler_row["msgs_in_per_s_10s"].as_f64().expect("rate") > 0.0,
        "{sampler_row}"
    );

    let text = oberon(&["status", "--hub", &hub.addr]);
    let text = String::from_utf8_lossy(&text.stdout);
    assert!(
        text.contains("sampler") && text.contains("HEADING@sampler"),
        "{text}"
    );
}

#[tokio::test]
async fn pub_encodes_known_names_and_spy_decodes_them() {
    let hub = Hub::start();
    let mut spy = Proc::spawn(&["spy", "--hub", &hub.addr, "--json", "--count", "2", "PID_*"]);
    let stdout = spy.child.stdout.take().expect("stdout");
    // Wait until the spy has joined before publishing.
    let watcher = hub.client("watcher").await;
    let mut pid_in = watcher.subscribe(&PID_SETPOINT);
    pid_in.ready().await;
    within("spy joins", async {
        loop {
            let s = oberon_client::Comms::connect(hub.opts("probe"))
                .await
                .expect("probe");
            drop(s);
            let status = oberon(&["status", "--hub", &hub.addr, "--json"]);
            if String::from_utf8_lossy(&status.stdout).contains("\"spy-") {
                break;
            }
            tokio::time::sleep(Duration::from_millis(50)).await;
        }
    })
    .await;
    let ok = oberon(&[
        "pub",
        "--hub",
        &hub.addr,
        "PID_SETPOINT",
        "heading=1.25",
        "mode=helm",
    ]);
    assert!(
        ok.status.success(),
        "{}",
        String::from_utf8_lossy(&ok.stderr)
    );
    let typed = within("typed setpoint", pid_in.recv())
        .await
        .expect("open")
        .expect("typed");
    assert_eq!(typed.value.heading, Some(1.25));
    assert_eq!(typed.value.mode, Some(PidMode::Helm));

    let unknown = oberon(&[
        "pub",
        "--hub",
        &hub.addr,
        "--raw",
        "PID_NOTE",
        "text=hello",
        "n=3",
    ]);
    assert!(
        unknown.status.success(),
        "{}",
        String::from_utf8_lossy(&unknown.stderr)
    );

    let lines: Vec<serde_json::Value> = tokio::task::spawn_blocking(move || {
        BufReader::new(stdout)
            .lines()
            .map(|l| serde_json::from_str(&l.expect("line")).expect("json line"))
            .collect()
    })
    .await
    .expect("spy output");
    assert_eq!(lines.len(), 2, "{lines:?}");
    assert_eq!(lines[0]["name"], "PID_SETPOINT");
    assert_eq!(lines[0]["payload"]["heading"], 1.25);
    assert_eq!(lines[0]["payload"]["mode"], "helm");
    assert_eq!(lines[1]["name"], "PID_NOTE");
    assert_eq!(lines[1]["payload"]["fields"]["text"], "hello");
}

#[test]
fn pub_names_a_missing_or_malformed_field() {
    let hub = Hub::start();
    let missing = oberon(&["pub", "--hub", &hub.addr, "HEADING", "heading=1"]);
    assert!(!missing.status.success());
    let err = String::from_utf8_lossy(&missing.stderr);
    assert!(err.contains("HEADING") && err.contains("sigma"), "{err}");
    let bad = oberon(&[
        "pub",
        "--hub",
        &hub.addr,
        "THRUSTER_CMD",
        "port=fast",
        "starboard=0",
        "vertical=0",
    ]);
    assert!(!bad.status.success());
    let err = String::from_utf8_lossy(&bad.stderr);
    assert!(
        err.contains("THRUSTER_CMD") && err.contains("fast"),
        "{err}"
    );
    let unknown_dest = oberon(&[
        "pub",
        "--hub",
        &hub.addr,
        "--to",
        "ghost",
        "HEADING",
        "heading=1",
        "sigma=0",
    ]);
    assert!(!unknown_dest.status.success());
    assert!(String::from_utf8_lossy(&unknown_dest.stderr).contains("ghost"));
}

#[test]
fn spy_exits_cleanly_when_its_hub_is_absent() {
    let port = common::free_port();
    let out = oberon(&["spy", "--hub", &format!("127.0.0.1:{port}"), "--count", "1"]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("cannot reach the hub"), "{err}");
}

#[test]
fn bench_json_reports_every_pattern_for_every_transport() {
    let out = oberon(&[
        "bench",
        "all",
        "--json",
        "--transport",
        "all",
        "--count",
        "2000",
        "--iterations",
        "50",
        "--sizes",
        "8,100",
        "--subscribers",
        "2",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let doc: serde_json::Value = serde_json::from_slice(&out.stdout).expect("one JSON document");
    let results = doc["results"].as_array().expect("results");
    for transport in ["hub", "zenoh", "bridge", "comms"] {
        let of = |pattern: &str| {
            results
                .iter()
                .filter(|r| r["pattern"] == pattern && r["transport"] == transport)
                .collect::<Vec<_>>()
        };
        let latency = of("latency");
        assert_eq!(latency.len(), 2, "{transport}: {results:?}");
        for r in latency {
            assert!(r["p50_us"].as_f64().expect("p50") > 0.0);
            assert!(r["p99_us"].as_f64().expect("p99") >= r["p50_us"].as_f64().expect("p50"));
        }
        let throughput = of("throughput");
        assert_eq!(throughput.len(), 1);
        assert!(throughput[0]["msgs_per_s"].as_f64().expect("rate") > 0.0);
        assert_eq!(throughput[0]["size_bytes"], 100);
        let fanout = of("fanout");
        assert_eq!(fanout.len(), 1);
        assert!(fanout[0]["deliveries_per_s"].as_f64().expect("rate") > 0.0);
        // Through one hub, backpressure and big receive queues lose nothing.
        // Across zenoh (bridge, comms) no such guarantee is made: the count
        // is reported, not asserted.
        if transport == "hub" {
            assert_eq!(throughput[0]["lost"], 0, "hub throughput lost messages");
            assert_eq!(fanout[0]["lost"], 0, "hub fan-out lost messages");
        }
        assert!(
            throughput[0]["lost"].as_u64().is_some(),
            "{transport}: lost is counted"
        );
    }
}

/// A frame whose schema id is not in the catalogue is shown raw with its
/// header, never decoded as something else, even under a known name.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn spy_shows_a_frame_of_an_unknown_schema_raw_with_its_header() {
    let hub = Hub::start();
    let mut spy = Proc::spawn(&[
        "spy", "--hub", &hub.addr, "--json", "--count", "1", "HEADING",
    ]);
    let stdout = spy.child.stdout.take().expect("stdout");
    let publisher = hub.client("stranger").await;
    within("spy joins", async {
        loop {
            let status = oberon(&["status", "--hub", &hub.addr, "--json"]);
            if String::from_utf8_lossy(&status.stdout).contains("\"spy-") {
                break;
            }
            tokio::time::sleep(Duration::from_millis(50)).await;
        }
    })
    .await;
    // Sixteen bytes that would decode as a Heading, under another schema id.
    let payload: Vec<u8> = (1..=16).collect();
    publisher
        .publish_raw("HEADING", None, 0x0bad_cafe, &payload)
        .await
        .expect("publish");
    let line: serde_json::Value = tokio::task::spawn_blocking(move || {
        let mut line = String::new();
        BufReader::new(stdout).read_line(&mut line).expect("line");
        serde_json::from_str(&line).expect("json line")
    })
    .await
    .expect("spy output");
    assert_eq!(line["name"], "HEADING");
    assert_eq!(line["source"], "stranger");
    assert_eq!(line["schema"], 0x0bad_cafe_u32);
    assert!(line["payload"].get("heading").is_none(), "{line}");
    assert_eq!(
        line["payload"]["payload_hex"],
        "0102030405060708090a0b0c0d0e0f10"
    );
    let why = line["payload"]["undecoded"].as_str().unwrap_or("");
    assert!(why.contains("unknown schema 0x0badcafe"), "{line}");
}
