//! Issue 19 item 2: apps on the replay's clock (`--clock playback` following
//! `oberon play --clock`).
//!
//! A short log is made with the suite (the pool trial at time scale 4, 80 s of
//! mission time: 20 s of log). Then, each on a fresh hub:
//! 1. the sampler, a built-in app whose DEPTH goes out on a 10 Hz tick, runs
//!    with `--clock playback`: fed SIM_TRUTH without a clock it publishes
//!    nothing (its clock waits); under a 4x replay with `--clock` it publishes
//!    10 DEPTH per mission second of *log* time (40 per log second), counted
//!    against the log times PLAYBACK_CLOCK carries, which on the mission clock
//!    would be a quarter of that; paused over the bus it publishes none, and
//!    resumed it goes on;
//! 2. the mapper (`oberon gpf --clock playback`) fed the mapper's inputs by a
//!    replay with `--clock --original-stamps` at 1x and at 4x publishes the
//!    same final MAP_ABSOLUTE, gpf and amf, bit for bit. The mapper times
//!    messages by their header stamps and schedules on them alone, so with
//!    the original stamps it is deterministic on the message order: this
//!    shows that the followed clock leaves that intact at 4x (the mapper has
//!    no ticks; the sampler's part is what shows ticks on log time).

#[path = "suite_support/mod.rs"]
mod suite_support;

mod common;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Duration;

use common::{within, Hub, Proc};
use oberon_client::Comms;
use oberon_protocol::payloads::{
    MapAbsolute, MapFilter, PlaybackCommand, PlaybackControl, ProcessStatus, DEPTH, HUB_STATUS,
    MAP_ABSOLUTE, PLAYBACK_CLOCK, PLAYBACK_CONTROL,
};
use suite_support::{mission, Launch, OBERON};

/// The mission's `[sampler] depth_rate` (Hz of mission time) and `time_scale`.
const DEPTH_HZ: f64 = 10.0;
const TIME_SCALE: f64 = 4.0;

fn the_log(dir: &Path) -> PathBuf {
    std::fs::read_dir(dir)
        .expect("log dir")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .find(|p| p.extension().is_some_and(|x| x == "mcap"))
        .expect("an .mcap log")
}

/// Waits until the hub lists process `name` subscribed to `topic` (besides
/// the PLAYBACK_CLOCK its followed clock subscribes to first; the gpf
/// subscribes to its inputs in one go, ODOMETRY last).
async fn subscribed(watcher: &Comms, name: &str, topic: &str) {
    let mut status = watcher.subscribe(&HUB_STATUS).from("commhub");
    within(&format!("{name} to subscribe to {topic}"), async {
        loop {
            let s = status
                .recv()
                .await
                .expect("open")
                .expect("HUB_STATUS")
                .value;
            let subscribed = |p: &ProcessStatus| {
                p.name == name && p.subscriptions.iter().any(|s| s.name == topic)
            };
            if s.processes.iter().any(subscribed) {
                return;
            }
        }
    })
    .await;
}

fn play(log: &str, hub: &str, extra: &[&str]) -> std::process::Output {
    let out = Command::new(OBERON)
        .args(["play", log, "--hub", hub])
        .args(extra)
        .env("RUST_LOG", "warn")
        .output()
        .expect("run play");
    assert!(
        out.status.success(),
        "play {extra:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

async fn the_sampler_ticks_on_log_time(log: &str, mission_file: &str) {
    let hub = Hub::start();
    let watcher = hub.client("watcher").await;
    let mut depth = watcher.subscribe(&DEPTH).from("sampler");
    let mut clock = watcher.subscribe(&PLAYBACK_CLOCK);
    depth.ready().await;
    clock.ready().await;
    let _sampler = Proc::spawn(&[
        "sampler",
        "--hub",
        &hub.addr,
        "--mission",
        mission_file,
        "--clock",
        "playback",
    ]);
    subscribed(&watcher, "sampler", "SIM_TRUTH").await;

    // truth but no clock: the sampler's ticks wait
    play(
        log,
        &hub.addr,
        &["--only", "SIM_TRUTH", "--rate", "0", "--duration", "2"],
    );
    let early = tokio::time::timeout(Duration::from_millis(1500), depth.recv()).await;
    assert!(early.is_err(), "DEPTH before any PLAYBACK_CLOCK: {early:?}");

    let _play = Proc::spawn(&[
        "play",
        log,
        "--hub",
        &hub.addr,
        "--only",
        "SIM_TRUTH",
        "--rate",
        "4",
        "--clock",
        "--clock-hz",
        "20",
        "--remote",
    ]);
    // from one clock message to one about 4 log seconds later
    let first = within("a running PLAYBACK_CLOCK", async {
        loop {
            let c = clock.recv().await.expect("open").expect("clock").value;
            if !c.paused && c.rate == 4.0 {
                return c.log_time;
            }
        }
    })
    .await;
    while let Ok(Some(_)) = tokio::time::timeout(Duration::ZERO, depth.recv()).await {}
    let (mut n, mut last) = (0u64, first);
    within("4 s of log time", async {
        while last - first < 4_000_000_000 {
            tokio::select! {
                Some(d) = depth.recv() => { d.expect("DEPTH"); n += 1; }
                Some(c) = clock.recv() => last = c.expect("clock").value.log_time,
            }
        }
    })
    .await;
    let log_s = (last - first) as f64 * 1e-9;
    let want = log_s * TIME_SCALE * DEPTH_HZ;
    println!("{n} DEPTH over {log_s:.3} s of log time at 4x, {want:.1} on log time");
    assert!(
        (n as f64 - want).abs() <= 0.15 * want,
        "{n} DEPTH over {log_s:.3} s of log time; on log time {want:.1}"
    );

    // paused over the bus: the clock stands still and no tick fires
    let control = |command| PlaybackControl {
        target: String::new(),
        command,
        value: 0.0,
    };
    watcher
        .publish(&PLAYBACK_CONTROL, &control(PlaybackCommand::Pause))
        .await
        .expect("pause");
    let held = within("a paused PLAYBACK_CLOCK", async {
        loop {
            let c = clock.recv().await.expect("open").expect("clock").value;
            if c.paused {
                return c.log_time;
            }
        }
    })
    .await;
    tokio::time::sleep(Duration::from_millis(300)).await;
    while let Ok(Some(_)) = tokio::time::timeout(Duration::ZERO, depth.recv()).await {}
    let mut paused_depth = 0u64;
    let quiet = tokio::time::sleep(Duration::from_millis(1500));
    tokio::pin!(quiet);
    loop {
        tokio::select! {
            _ = &mut quiet => break,
            Some(_) = depth.recv() => paused_depth += 1,
            Some(c) = clock.recv() => {
                assert_eq!(c.expect("clock").value.log_time, held, "the log's time moved while paused");
            }
        }
    }
    assert_eq!(paused_depth, 0, "DEPTH while the replay was paused");

    watcher
        .publish(&PLAYBACK_CONTROL, &control(PlaybackCommand::Resume))
        .await
        .expect("resume");
    within("DEPTH after resuming", depth.recv())
        .await
        .expect("open")
        .expect("DEPTH");
}

/// The gpf's final MAP_ABSOLUTE (gpf, amf) after a replay of the mapper's
/// inputs at `rate`.
async fn final_maps(log: &str, mission_file: &str, rate: &str) -> (MapAbsolute, MapAbsolute) {
    let hub = Hub::start();
    let watcher = hub.client("watcher").await;
    let mut abs = watcher.subscribe(&MAP_ABSOLUTE).from("gpf");
    abs.ready().await;
    let mut gpf = Proc::spawn(&[
        "gpf",
        "--hub",
        &hub.addr,
        "--mission",
        mission_file,
        "--clock",
        "playback",
    ]);
    subscribed(&watcher, "gpf", "ODOMETRY").await;
    play(
        log,
        &hub.addr,
        &[
            "--rate",
            rate,
            "--clock",
            "--original-stamps",
            "--only",
            "LANDMARK_OBS",
            "--only",
            "HEADING",
            "--only",
            "THRUSTER_CMD",
            "--only",
            "ODOMETRY",
        ],
    );
    // play exits once the hub routed what it sent; the gpf then drains,
    // projects once more and publishes its final maps
    let term = Command::new("kill")
        .args(["-TERM", &gpf.pid().to_string()])
        .status()
        .expect("kill");
    assert!(term.success());
    let (mut last_gpf, mut last_amf) = (None, None);
    within("the gpf's exit", async {
        loop {
            if let Some(code) = gpf.child.try_wait().expect("wait") {
                assert!(code.success(), "gpf exited with {code}");
                return;
            }
            tokio::time::sleep(Duration::from_millis(50)).await;
        }
    })
    .await;
    assert!(watcher.barrier(Duration::from_secs(5)).await);
    while let Ok(Some(m)) = tokio::time::timeout(Duration::from_millis(200), abs.recv()).await {
        let m = m.expect("MAP_ABSOLUTE").value;
        match m.filter {
            MapFilter::Gpf => last_gpf = Some(m),
            MapFilter::Amf => last_amf = Some(m),
        }
    }
    (
        last_gpf.expect("a gpf MAP_ABSOLUTE"),
        last_amf.expect("an amf MAP_ABSOLUTE"),
    )
}

fn landmarks(m: &MapAbsolute) -> BTreeMap<u32, [u64; 6]> {
    m.landmarks
        .iter()
        .map(|l| {
            let [a, b, c, d] = l.cov;
            (l.id, [l.x, l.y, a, b, c, d].map(f64::to_bits))
        })
        .collect()
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn apps_started_with_clock_playback_run_on_the_replays_log_time() {
    let dir = std::env::temp_dir().join(format!("oberon-clock-replay-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let mission_file = mission("test-map-pool.toml");
    let mut launch = Launch::start(&[
        &mission_file,
        "--duration",
        "80",
        "--log-dir",
        dir.to_str().expect("utf-8"),
    ]);
    let status = launch.wait_exit(Duration::from_secs(120));
    assert!(status.success(), "launch: {status}\n{}", launch.dump());
    let log = the_log(&dir);
    let log = log.to_str().expect("utf-8");

    the_sampler_ticks_on_log_time(log, &mission_file).await;

    let (gpf_1x, amf_1x) = final_maps(log, &mission_file, "1").await;
    let (gpf_4x, amf_4x) = final_maps(log, &mission_file, "4").await;
    println!(
        "{} GPF landmarks, {} AMF landmarks",
        gpf_1x.landmarks.len(),
        amf_1x.landmarks.len()
    );
    assert!(gpf_1x.landmarks.len() >= 3, "too little mapped: {gpf_1x:?}");
    assert_eq!(
        landmarks(&gpf_1x),
        landmarks(&gpf_4x),
        "GPF maps at 1x and 4x"
    );
    assert_eq!(
        landmarks(&amf_1x),
        landmarks(&amf_4x),
        "AMF maps at 1x and 4x"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// `[launch] clock` reaches every process as OBERON_CLOCK, and a process's
/// own `env` wins.
#[test]
fn the_launchers_clock_key_is_handed_down() {
    let dir = std::env::temp_dir().join(format!("oberon-clock-key-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    let probe = |name: &str, env: &str| {
        format!(
            "[[process]]\nname = \"{name}\"\ncommand = [\"sh\", \"-c\", \"echo clock=$OBERON_CLOCK\"]\nrestart = \"never\"\n{env}\n"
        )
    };
    let text = format!(
        "[mission]\nname = \"t\"\nduration = 20.0\n\n[launch]\nstop_timeout = 1.0\njoin_timeout = 0.0\nclock = \"playback\"\n\n{}{}",
        probe("follows", ""),
        probe("own", "env = { OBERON_CLOCK = \"mission\" }"),
    );
    let file = dir.join("m.toml");
    std::fs::write(&file, text).expect("write");
    let mut l = Launch::start(&[file.to_str().expect("utf-8")]);
    let status = l.wait_exit(Duration::from_secs(30));
    assert!(status.success(), "{}", l.dump());
    let out = l.stdout_text();
    let said = |name: &str| {
        out.lines()
            .find_map(|line| line.trim_start().strip_prefix(&format!("{name} | ")))
            .map(str::to_owned)
    };
    assert_eq!(said("follows").as_deref(), Some("clock=playback"), "{out}");
    assert_eq!(said("own").as_deref(), Some("clock=mission"), "{out}");

    std::fs::write(
        &file,
        "[mission]\nname = \"t\"\n\n[launch]\nclock = \"log\"\n",
    )
    .expect("write");
    let bad = Command::new(OBERON)
        .args(["launch", file.to_str().expect("utf-8"), "--check"])
        .output()
        .expect("launch --check");
    let err = String::from_utf8_lossy(&bad.stderr);
    assert!(!bad.status.success() && err.contains("clock"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}
