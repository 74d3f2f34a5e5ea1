//! Issue 19 item 6, one flag grammar: the live tools take `--only`,
//! `--exclude` and (repeatable) `--from` as the log tools do, beside their
//! positional globs; a command with nothing to select says so.

mod common;

use std::collections::BTreeSet;
use std::time::Duration;

use common::{run_oberon as oberon, run_oberon_async, Hub};
use oberon_protocol::payloads::{Depth, Heading, YawRate, DEPTH, HEADING, YAW_RATE};
use serde_json::Value;

/// `oberon spy --json ARGS...`: the (name, source) of every line.
async fn spy(args: Vec<String>) -> Vec<(String, String)> {
    let mut full = strings(&["spy", "--json", "--duration", "20"]);
    full.extend(args);
    let out = run_oberon_async(full).await;
    assert!(
        out.status.success(),
        "spy: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout)
        .lines()
        .map(|l| {
            let v: Value = serde_json::from_str(l).expect("a JSON line");
            (
                v["name"].as_str().expect("name").to_owned(),
                v["source"].as_str().expect("source").to_owned(),
            )
        })
        .collect()
}

fn strings(v: &[&str]) -> Vec<String> {
    v.iter().map(|s| (*s).to_owned()).collect()
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn spy_takes_only_exclude_and_several_from() {
    let hub = Hub::start();
    let mut publishers = Vec::new();
    for name in ["alpha", "beta", "gamma"] {
        let c = hub.client(name).await;
        publishers.push(tokio::spawn(async move {
            loop {
                let h = Heading {
                    heading: 1.0,
                    sigma: 0.1,
                };
                let _ = c.publish(&HEADING, &h).await;
                let d = Depth {
                    depth: 2.0,
                    sigma: 0.1,
                };
                let _ = c.publish(&DEPTH, &d).await;
                let _ = c.publish(&YAW_RATE, &YawRate { rate: 0.0 }).await;
                tokio::time::sleep(Duration::from_millis(10)).await;
            }
        }));
    }

    let seen = spy(strings(&[
        "--hub",
        &hub.addr,
        "--count",
        "30",
        "--only",
        "HEADING",
        "--only",
        "DEPTH",
        "--exclude",
        "DEPTH",
        "--from",
        "alpha",
        "--from",
        "beta",
    ]))
    .await;
    assert_eq!(seen.len(), 30);
    let names: BTreeSet<&str> = seen.iter().map(|(n, _)| n.as_str()).collect();
    let sources: BTreeSet<&str> = seen.iter().map(|(_, s)| s.as_str()).collect();
    assert_eq!(names, BTreeSet::from(["HEADING"]), "{seen:?}");
    assert_eq!(sources, BTreeSet::from(["alpha", "beta"]), "{seen:?}");

    // a positional glob and --only add up
    let seen = spy(strings(&[
        "--hub", &hub.addr, "--count", "30", "HEADING", "--only", "DEPTH", "--from", "gamma",
    ]))
    .await;
    let names: BTreeSet<&str> = seen.iter().map(|(n, _)| n.as_str()).collect();
    assert_eq!(names, BTreeSet::from(["DEPTH", "HEADING"]), "{seen:?}");
    assert!(seen.iter().all(|(_, s)| s == "gamma"), "{seen:?}");
    for p in publishers {
        p.abort();
    }
}

#[test]
fn a_live_tool_names_a_glob_that_can_never_match_and_hz_wants_a_name() {
    let bad = oberon(&["spy", "--hub", "127.0.0.1:1", "--exclude", "heading"]);
    assert!(!bad.status.success());
    let err = String::from_utf8_lossy(&bad.stderr);
    assert!(
        err.contains("never match") && err.contains("HEADING"),
        "{err}"
    );
    let none = oberon(&["topic", "hz", "--hub", "127.0.0.1:1"]);
    assert!(!none.status.success());
    let err = String::from_utf8_lossy(&none.stderr);
    assert!(err.contains("NAME_GLOB"), "{err}");
}
