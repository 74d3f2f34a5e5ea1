//! The logger and playback run on the App framework: a launched suite's
//! logger and a playing `oberon play` report APP_STATUS (seen in `oberon
//! status --json`), and a SIGTERM that arrives with a burst still queued
//! at the hub logs every frame of it (the drain before the close).

mod common;
mod suite_support;

use std::process::Command;
use std::time::Duration;

use common::{heading_log, within, Hub, Proc, Scratch};
use oberon_logfile::LogReader;
use oberon_protocol::payloads::{Heading, APP_STATUS, HEADING};
use suite_support::{kill, Launch, OBERON};

/// The "app" object of `name` in `oberon status --json`, once it has one
/// (every app reports once a second; a slow machine gets a few tries).
fn app_in_status(hub: &str, name: &str) -> serde_json::Value {
    let mut last = String::new();
    for _ in 0..20 {
        let out = Command::new(OBERON)
            .args(["status", "--json", "--hub", hub])
            .env("RUST_LOG", "warn")
            .output()
            .expect("run oberon status");
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let doc: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON");
        let app = doc["processes"]
            .as_array()
            .expect("processes")
            .iter()
            .find(|p| p["name"] == name)
            .map(|p| p["app"].clone());
        if let Some(app) = app.filter(|a| a["uptime"].as_f64().is_some_and(|t| t > 0.0)) {
            return app;
        }
        last = doc.to_string();
        std::thread::sleep(Duration::from_millis(500));
    }
    panic!("no APP_STATUS of {name} in status --json: {last}");
}

/// The first .mcap file in `dir`.
fn first_log(dir: &std::path::Path) -> std::path::PathBuf {
    std::fs::read_dir(dir)
        .expect("log dir")
        .flatten()
        .map(|e| e.path())
        .find(|p| p.extension().is_some_and(|x| x == "mcap"))
        .expect("a log file")
}

/// Messages called `name` in the log at `path`.
fn count_named(path: &std::path::Path, name: &str) -> u64 {
    let mut n = 0;
    for item in LogReader::open(path).expect("open log") {
        let rec = item.unwrap_or_else(|p| panic!("damage in {}: {p}", path.display()));
        if rec.frame.header().is_ok_and(|h| h.name == name) {
            n += 1;
        }
    }
    n
}

#[test]
fn a_launched_logger_reports_app_status() {
    let dir = Scratch::new("logger-app-launch");
    let mission = dir.path("m.toml");
    std::fs::write(
        &mission,
        "[mission]\nname = \"t\"\nduration = 30.0\n\n[launch]\nstop_timeout = 2.0\n\
         start_interval = 0.0\n\n[[process]]\nname = \"logger\"\nargs = [\"logger\"]\n\
         log_dir = true\nmission = true\n\n[[process]]\nname = \"sim\"\nargs = [\"sim\"]\n",
    )
    .expect("mission");
    let logs = dir.path("logs").display().to_string();
    let mut l = Launch::start(&[mission.to_str().expect("utf-8"), "--log-dir", &logs]);
    l.wait_hub();
    l.wait_started("logger");
    let app = app_in_status(&l.hub, "logger");
    assert!(app["tick_rate"].as_f64().is_some(), "{app}");
    // Stopped by the launcher, it closes its file with the sim's truth in it.
    l.signal("-INT");
    assert!(
        l.wait_exit(Duration::from_secs(20)).success(),
        "{}",
        l.dump()
    );
    let file = first_log(logs.as_ref());
    let truths = count_named(&file, "SIM_TRUTH");
    assert!(truths > 0, "no SIM_TRUTH in {}", file.display());
}

#[tokio::test(flavor = "current_thread")]
async fn playback_reports_app_status_while_playing() {
    let dir = Scratch::new("logger-app-play");
    let log = dir.path("h.mcap");
    heading_log(&log, 200, 50); // 10 s of log
    let hub = Hub::start();
    let watcher = hub.client("watcher").await;
    let mut status = watcher.subscribe(&APP_STATUS).from("playback");
    status.ready().await;
    let mut play = Proc::spawn(&[
        "play",
        log.to_str().expect("utf-8"),
        "--hub",
        &hub.addr,
        "--loop",
    ]);
    let first = within("playback's APP_STATUS", status.recv())
        .await
        .expect("status")
        .expect("decodes");
    assert!(first.value.uptime > 0.0);
    let addr = hub.addr.clone();
    let app = tokio::task::spawn_blocking(move || app_in_status(&addr, "playback"))
        .await
        .expect("join");
    assert!(app["uptime"].as_f64().is_some_and(|t| t > 0.0), "{app}");
    play.kill9();
}

#[tokio::test(flavor = "current_thread")]
async fn a_sigterm_with_a_burst_queued_logs_every_frame_of_it() {
    let dir = Scratch::new("logger-app-drain");
    let hub = Hub::start();
    let logs = dir.path("logs");
    let mut logger = common::start_logger(
        &hub,
        "watcher",
        &["--log-dir", logs.to_str().expect("utf-8")],
    )
    .await;
    let publisher = hub.client("sampler").await;
    // Stopped, the logger leaves the burst queued at the hub; it wakes to
    // the burst and the SIGTERM at once.
    kill("-STOP", logger.proc.pid());
    const N: u64 = 50_000;
    for i in 0..N {
        let h = Heading {
            heading: i as f64,
            sigma: 0.0,
        };
        publisher.publish(&HEADING, &h).await.expect("publish");
    }
    // Everything is at the hub once a barrier after it returns.
    assert!(publisher.barrier(Duration::from_secs(10)).await);
    kill("-TERM", logger.proc.pid());
    kill("-CONT", logger.proc.pid());
    let status = within("the logger's exit", async {
        tokio::task::spawn_blocking(move || logger.proc.child.wait().expect("wait"))
            .await
            .expect("join")
    })
    .await;
    assert!(status.success(), "the logger failed: {status:?}");
    let file = first_log(logs.as_ref());
    let headings = count_named(&file, "HEADING");
    assert_eq!(headings, N, "frames lost at shutdown in {}", file.display());
}
