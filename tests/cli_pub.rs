//! `oberon pub` as a user runs it: unit suffixes, and every refusal exits
//! non-zero naming what was wrong (a send the hub refuses: cli_tools.rs).

mod common;

use std::process::{Command, Output};

use common::{within, Hub};
use oberon_protocol::payloads::{HEADING, PID_SETPOINT};

fn oberon(args: &[&str]) -> Output {
    Command::new(common::OBERON)
        .args(args)
        .env("RUST_LOG", "warn")
        .output()
        .expect("run oberon")
}

fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

#[tokio::test]
async fn heading_in_degrees_arrives_in_radians() {
    let hub = Hub::start();
    let watcher = hub.client("watcher").await;
    let mut headings = watcher.subscribe(&HEADING);
    let mut setpoints = watcher.subscribe(&PID_SETPOINT);
    headings.ready().await;
    setpoints.ready().await;
    // spy shows what arrives with its units.
    let mut spy = common::Proc::spawn(&["spy", "--hub", &hub.addr, "--count", "1", "HEADING"]);
    let spy_out = spy.child.stdout.take().expect("stdout");
    within("spy subscribes", async {
        loop {
            let status = oberon(&["status", "--hub", &hub.addr, "--json"]);
            let doc: serde_json::Value = serde_json::from_slice(&status.stdout).unwrap_or_default();
            let subscribed = doc["processes"].as_array().is_some_and(|ps| {
                ps.iter().any(|p| {
                    p["name"].as_str().is_some_and(|n| n.starts_with("spy-"))
                        && p["subscriptions"]
                            .as_array()
                            .is_some_and(|s| s.iter().any(|s| s["name"] == "HEADING"))
                })
            });
            if subscribed {
                break;
            }
            tokio::time::sleep(std::time::Duration::from_millis(50)).await;
        }
    })
    .await;
    let out = oberon(&[
        "pub",
        "--hub",
        &hub.addr,
        "HEADING",
        "heading=90deg",
        "sigma=0.5deg",
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    let got = within("HEADING", headings.recv())
        .await
        .expect("open")
        .expect("typed");
    assert!(
        (got.value.heading - std::f64::consts::FRAC_PI_2).abs() < 1e-12,
        "{:?}",
        got.value
    );
    assert!((got.value.sigma - 0.5f64.to_radians()).abs() < 1e-12);
    let shown = tokio::task::spawn_blocking(move || {
        let mut text = String::new();
        let _ = std::io::Read::read_to_string(&mut { spy_out }, &mut text);
        text
    })
    .await
    .expect("spy output");
    let pi_2 = serde_json::json!(std::f64::consts::FRAC_PI_2);
    assert!(
        shown.contains(&format!("heading={pi_2} rad")),
        "spy shows no unit: {shown}"
    );
    let out = oberon(&[
        "pub",
        "--hub",
        &hub.addr,
        "PID_SETPOINT",
        "depth=50cm",
        "heading=1.2",
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    let got = within("PID_SETPOINT", setpoints.recv())
        .await
        .expect("open")
        .expect("typed");
    assert_eq!(got.value.depth, Some(0.5));
    assert_eq!(got.value.heading, Some(1.2), "a bare number is radians");
}

#[test]
fn a_unit_of_the_wrong_dimension_is_refused() {
    let hub = Hub::start();
    let out = oberon(&[
        "pub",
        "--hub",
        &hub.addr,
        "HEADING",
        "heading=50cm",
        "sigma=0",
    ]);
    assert!(!out.status.success());
    let err = stderr(&out);
    assert!(
        err.contains("heading") && err.contains("cm") && err.contains("rad"),
        "{err}"
    );
}

#[test]
fn an_unknown_name_lists_the_nearest_and_needs_raw() {
    let hub = Hub::start();
    let out = oberon(&["pub", "--hub", &hub.addr, "PID_SETPIONT", "heading=1"]);
    assert!(!out.status.success(), "a misspelt name must not be sent");
    let err = stderr(&out);
    assert!(
        err.contains("PID_SETPIONT") && err.contains("PID_SETPOINT") && err.contains("--raw"),
        "{err}"
    );
    let raw = oberon(&["pub", "--hub", &hub.addr, "--raw", "MY_NOTE", "text=hi"]);
    assert!(raw.status.success(), "{}", stderr(&raw));
    let raw_known = oberon(&["pub", "--hub", &hub.addr, "--raw", "HEADING", "heading=1"]);
    assert!(!raw_known.status.success());
    assert!(stderr(&raw_known).contains("HEADING"));
}

#[test]
fn an_unknown_field_a_missing_one_or_a_wrong_type_is_named() {
    let hub = Hub::start();
    for (args, names) in [
        (
            &["HEADING", "heading=1", "sigma=0", "colour=red"][..],
            &["HEADING", "colour"][..],
        ),
        (&["HEADING", "heading=1"], &["HEADING", "sigma"]),
        (
            &["THRUSTER_CMD", "port=fast", "starboard=0", "vertical=0"],
            &["THRUSTER_CMD", "port", "fast"],
        ),
        (
            &["PID_SETPOINT", "mode=sideways"],
            &["PID_SETPOINT", "mode", "helm"],
        ),
        (
            &["VSI_QUERY", "variable=1", "extra=2"],
            &["VSI_QUERY", "extra"],
        ),
    ] {
        let mut all = vec!["pub", "--hub", hub.addr.as_str()];
        all.extend_from_slice(args);
        let out = oberon(&all);
        assert!(!out.status.success(), "{args:?} was sent");
        let err = stderr(&out);
        for name in names {
            assert!(err.contains(name), "{args:?}: {name:?} not in {err}");
        }
    }
}
