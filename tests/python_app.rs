//! The Python app skeleton (oberon.app) on a real hub, started with the
//! launcher's environment: strict settings from its mission section with
//! FILE:LINE:COL errors, one inbox of typed mail (a HEADING of the wrong
//! schema is bad mail, never handed over), ticks in mission time
//! (time_scale), and SIGTERM: the inbox drains, on_stop runs, exit 0.

mod common;
mod python_support;

use std::process::Stdio;
use std::time::Duration;

use common::{within, Hub, Scratch};
use oberon_protocol::payloads::{Depth, Heading, HEADING};
use oberon_protocol::{codec, Payload, Topic};
use python_support::python;

const PROBE_TICK: Topic<f64> = Topic::new("PROBE_TICK");
const PROBE_ECHO: Topic<f64> = Topic::new("PROBE_ECHO");

#[test]
fn app_settings_are_strict_and_errors_name_file_line_and_key() {
    let out = python("client_settings.py", &[]).output().expect("python3");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8_lossy(&out.stdout);
    let line = |case: &str| {
        text.lines()
            .find(|l| l.starts_with(&format!("{case}: ")))
            .unwrap_or_else(|| panic!("no {case} in {text}"))
            .to_owned()
    };
    assert_eq!(line("good"), "good: Settings(max_depth=3.0, tick_rate=1.0)");
    assert_eq!(
        line("unknown"),
        "unknown: unknown.toml:6:3: key `app.watchdog.max_depht`: unknown field, expected one of max_depth, tick_rate"
    );
    assert!(line("type")
        .starts_with("type: type.toml:2:1: key `app.watchdog.max_depth`: expected float"));
    assert!(line("missing").contains("key `app.watchdog.max_depth`: missing"));
    assert!(line("syntax").contains("syntax.toml") && line("syntax").contains("line 1"));
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_python_app_ticks_in_mission_time_takes_typed_mail_and_stops_cleanly() {
    let scratch = Scratch::new("python-app");
    let mission = scratch.path("mission.toml");
    std::fs::write(
        &mission,
        "[mission]\nname = \"probe\"\ntime_scale = 4.0\n\n[app.probe]\ngain = 2.0\nlabel = \"p1\"\ntick = 1.0\n",
    )
    .expect("mission");
    let hub = Hub::start();
    let rust = hub.client("rust-peer").await;
    let mut ticks = rust.subscribe(&PROBE_TICK).from("probe");
    let mut echoes = rust.subscribe(&PROBE_ECHO).from("probe");
    ticks.ready().await;
    echoes.ready().await;
    let child = python("client_app.py", &[])
        .env("OBERON_HUB", &hub.addr)
        .env("OBERON_NAME", "probe")
        .env("OBERON_MISSION", &mission)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("python3");

    // Ticks: one per mission second, four per wall second at time_scale 4.
    let first = within("the first tick", ticks.recv())
        .await
        .expect("stream")
        .expect("typed");
    let start = std::time::Instant::now();
    let mut last = first.value;
    let mut count = 0;
    while start.elapsed() < Duration::from_secs(2) {
        let t = within("ticks", ticks.recv())
            .await
            .expect("stream")
            .expect("typed");
        assert!(t.value > last, "{} after {last}", t.value);
        last = t.value;
        count += 1;
    }
    assert!(
        (5..=11).contains(&count),
        "{count} ticks in 2 wall seconds at 4x"
    );
    assert!(
        (last - first.value - count as f64).abs() < 0.5,
        "mission seconds {first:?} -> {last}"
    );

    // Good mail is handed over typed; a HEADING carrying a Depth is bad mail.
    let depth = codec::encode_to_vec(
        &Depth {
            depth: 1.0,
            sigma: 0.1,
        },
        "depth",
    )
    .expect("encode");
    rust.publish_raw("HEADING", None, Depth::SCHEMA, &depth)
        .await
        .expect("raw");
    rust.publish(
        &HEADING,
        &Heading {
            heading: 0.75,
            sigma: 0.0,
        },
    )
    .await
    .expect("publish");
    let echo = within("the echo", echoes.recv())
        .await
        .expect("stream")
        .expect("typed");
    assert_eq!(echo.value, 1.5, "gain 2 from [app.probe]");

    let pid = child.id().to_string();
    let status = std::process::Command::new("kill")
        .args(["-TERM", &pid])
        .status()
        .expect("kill");
    assert!(status.success());
    let out = tokio::task::block_in_place(|| child.wait_with_output()).expect("wait");
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stdout}{stderr}");
    assert!(stdout.contains("started p1 gain 2.0 scale 4.0"), "{stdout}");
    assert!(stdout.contains("stopped after 1 mails"), "{stdout}");
    assert!(
        stderr.contains("bad mail: HEADING from rust-peer"),
        "{stderr}"
    );
    rust.close().await;
}
