//! Issue 6 item 4, the mapper's part: "the mapper run offline on the log and the mapper
//! fed by the replay give the same maps".
//!
//! Part of the suite runs live with the logger (the pool trial at 4x for 80 s of
//! mission time: hub, logger, sim, sampler, vsi, pid, sonar, gpf). Then
//! (a) `oberon map run --input LOG --json`, and
//! (b) a fresh hub, a fresh `oberon gpf` with the same mission, and
//!     `oberon play LOG --rate 0 --original-stamps` playing only the mapper's inputs
//!     (LANDMARK_OBS, HEADING, THRUSTER_CMD, ODOMETRY); on SIGTERM the gpf takes in what the hub
//!     routed to it, projects once more and publishes its final MAP_RELATIVE and
//!     MAP_ABSOLUTE (gpf and amf).
//!
//! The maps must be equal exactly: the same landmark ids, the same positions and
//! covariances bit for bit, the same relative states, unconstrained and constrained.
//! That holds because both run the same feed (services/gpf/src/feed.rs) on the same
//! messages in the same order (the hub's order, which the logger records and the
//! replay keeps), time every message by its header stamp (kept by
//! `--original-stamps`), and schedule projections on those alone (every N ACRM
//! observations or T seconds of stamp time), never on the wall clock. JSON carries
//! f64 exactly (shortest round-trip form), so equality of the numbers is exact.

#[path = "suite_support/mod.rs"]
mod suite_support;

mod common;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Duration;

use common::{within, Hub, Proc};
use oberon_protocol::payloads::{
    MapAbsolute, MapFilter, MapRelative, HUB_STATUS, MAP_ABSOLUTE, MAP_RELATIVE,
};
use serde_json::Value;
use suite_support::{mission, Launch, OBERON};

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

fn cov(v: &Value) -> [f64; 4] {
    let a = v.as_array().expect("cov");
    assert_eq!(a.len(), 4);
    [f(&a[0]), f(&a[1]), f(&a[2]), f(&a[3])]
}

/// id -> (x, y, cov) of a JSON landmark array.
fn json_landmarks(v: &Value) -> BTreeMap<u32, ([f64; 2], [f64; 4])> {
    v.as_array()
        .expect("landmarks")
        .iter()
        .map(|l| {
            let id = u32::try_from(l["id"].as_u64().expect("id")).expect("u32 id");
            (id, ([f(&l["x"]), f(&l["y"])], cov(&l["cov"])))
        })
        .collect()
}

fn wire_landmarks(m: &MapAbsolute) -> BTreeMap<u32, ([f64; 2], [f64; 4])> {
    m.landmarks
        .iter()
        .map(|l| (l.id, ([l.x, l.y], l.cov)))
        .collect()
}

type Rel = BTreeMap<(u32, u32), ([f64; 2], [f64; 4])>;

/// (i, j) -> (estimate, cov), unconstrained and constrained, of `gpf.relative`.
fn json_relative(v: &Value) -> (Rel, Rel) {
    let (mut u, mut c) = (Rel::new(), Rel::new());
    for s in v.as_array().expect("relative") {
        let ij = (
            u32::try_from(s["i"].as_u64().expect("i")).expect("u32"),
            u32::try_from(s["j"].as_u64().expect("j")).expect("u32"),
        );
        u.insert(ij, ([f(&s["x"]), f(&s["y"])], cov(&s["cov"])));
        let k = &s["constrained"];
        c.insert(ij, ([f(&k["x"]), f(&k["y"])], cov(&k["cov"])));
    }
    (u, c)
}

fn wire_relative(m: &MapRelative) -> (Rel, Rel) {
    let conv = |v: &[oberon_protocol::payloads::RelativeState]| -> Rel {
        v.iter()
            .map(|s| ((s.i, s.j), (s.estimate, s.cov)))
            .collect()
    };
    (conv(&m.unconstrained), conv(&m.constrained))
}

/// Largest absolute difference between two maps with the same keys.
fn max_diff<K: Ord + std::fmt::Debug>(
    what: &str,
    a: &BTreeMap<K, ([f64; 2], [f64; 4])>,
    b: &BTreeMap<K, ([f64; 2], [f64; 4])>,
) -> f64 {
    assert_eq!(
        a.keys().collect::<Vec<_>>(),
        b.keys().collect::<Vec<_>>(),
        "{what}: different landmarks or states"
    );
    a.iter()
        .zip(b.values())
        .flat_map(|((_, (p, c)), (q, d))| {
            p.iter()
                .chain(c)
                .zip(q.iter().chain(d))
                .map(|(x, y)| (x - y).abs())
                .collect::<Vec<_>>()
        })
        .fold(0.0, f64::max)
}

fn the_log(dir: &Path) -> PathBuf {
    std::fs::read_dir(dir)
        .expect("log dir")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .find(|p| p.extension().is_some_and(|x| x == "mcap"))
        .expect("an .mcap log")
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn the_mapper_offline_on_the_log_and_fed_by_the_replay_give_the_same_maps() {
    let dir = std::env::temp_dir().join(format!("oberon-log-mapper-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let mission_file = mission("test-map-pool.toml");
    // 80 s of mission time at 4x: about 20 s, a few scans at several waypoints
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
    let log_s = log.to_str().expect("utf-8");

    // (a) offline
    let out = Command::new(OBERON)
        .args(["map", "run", "--input", log_s, "--json"])
        .env("RUST_LOG", "warn")
        .output()
        .expect("run map run");
    assert!(
        out.status.success(),
        "map run: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let doc: Value = serde_json::from_slice(&out.stdout).expect("JSON");
    let offline_gpf = json_landmarks(&doc["gpf"]["landmarks"]);
    let offline_amf = json_landmarks(&doc["amf"]["landmarks"]);
    let (offline_u, offline_c) = json_relative(&doc["gpf"]["relative"]);
    assert!(offline_gpf.len() >= 3, "too little mapped: {offline_gpf:?}");
    assert!(offline_c.len() >= 3, "too little mapped: {offline_c:?}");

    // issue 15 item 6: the mapper times each observation by the sonar's computed stamp
    // (mid-valley), carried in LANDMARK_OBS.stamp, not by the publish time
    let export = Command::new(OBERON)
        .args(["log", "export", log_s, "--only", "LANDMARK_OBS"])
        .output()
        .expect("run log export");
    assert!(
        export.status.success(),
        "log export: {}",
        String::from_utf8_lossy(&export.stderr)
    );
    let scale = doc["log"]["time_scale"].as_f64().expect("time scale");
    let (mut stamps, mut earlier) = (Vec::new(), 0usize);
    for line in String::from_utf8_lossy(&export.stdout).lines() {
        let m: Value = serde_json::from_str(line).expect("export line");
        let obs = m["payload"]["stamp"].as_u64().expect("payload stamp");
        let header = m["stamp"].as_u64().expect("header stamp");
        assert!(obs > 0 && obs <= header, "stamp {obs} vs header {header}");
        earlier += usize::from(obs < header);
        stamps.push(obs as f64 * 1e-9 * scale);
    }
    assert!(earlier > 0, "no observation stamped before its publication");
    let track = doc["amf"]["track"].as_array().expect("amf.track");
    assert!(!track.is_empty());
    for p in track {
        let t = f(&p["t"]);
        assert!(
            stamps.contains(&t),
            "AMF observation time {t} is no sonar stamp"
        );
    }

    // (b) the replay into a fresh hub and a fresh gpf
    let hub = Hub::start();
    let watcher = hub.client("watcher").await;
    let mut rel = watcher.subscribe(&MAP_RELATIVE).from("gpf");
    let mut abs = watcher.subscribe(&MAP_ABSOLUTE).from("gpf");
    let mut status = watcher.subscribe(&HUB_STATUS).from("commhub");
    rel.ready().await;
    abs.ready().await;
    status.ready().await;
    let mut gpf = Proc::spawn(&["gpf", "--hub", &hub.addr, "--mission", &mission_file]);
    // play only once the gpf's subscription is in the hub's table
    within("the gpf to subscribe", async {
        loop {
            let s = status
                .recv()
                .await
                .expect("open")
                .expect("HUB_STATUS")
                .value;
            if s.processes
                .iter()
                .any(|p| p.name == "gpf" && !p.subscriptions.is_empty())
            {
                return;
            }
        }
    })
    .await;
    let play = Command::new(OBERON)
        .args([
            "play",
            log_s,
            "--hub",
            &hub.addr,
            "--rate",
            "0",
            "--original-stamps",
            "--only",
            "LANDMARK_OBS",
            "--only",
            "HEADING",
            "--only",
            "THRUSTER_CMD",
            "--only",
            "ODOMETRY",
        ])
        .env("RUST_LOG", "warn")
        .output()
        .expect("run play");
    assert!(
        play.status.success(),
        "play: {}",
        String::from_utf8_lossy(&play.stderr)
    );
    // play exits once the hub has routed everything it sent (its close is a barrier)
    let term = Command::new("kill")
        .args(["-TERM", &gpf.pid().to_string()])
        .status()
        .expect("kill");
    assert!(term.success());
    let (mut last_rel, mut last_gpf, mut last_amf) = (None, None, None);
    within("the gpf's final maps and its exit", async {
        loop {
            tokio::select! {
                Some(m) = rel.recv() => last_rel = Some(m.expect("MAP_RELATIVE").value),
                Some(m) = abs.recv() => {
                    let m = m.expect("MAP_ABSOLUTE").value;
                    match m.filter {
                        MapFilter::Gpf => last_gpf = Some(m),
                        MapFilter::Amf => last_amf = Some(m),
                    }
                }
                _ = tokio::time::sleep(Duration::from_millis(50)) => {
                    if let Some(code) = gpf.child.try_wait().expect("wait") {
                        assert!(code.success(), "gpf exited with {code}");
                        // what it published before exiting is in our queue: drain it
                        assert!(watcher.barrier(Duration::from_secs(5)).await);
                        while let Ok(Some(m)) =
                            tokio::time::timeout(Duration::from_millis(200), rel.recv()).await
                        {
                            last_rel = Some(m.expect("MAP_RELATIVE").value);
                        }
                        while let Ok(Some(m)) =
                            tokio::time::timeout(Duration::from_millis(200), abs.recv()).await
                        {
                            let m = m.expect("MAP_ABSOLUTE").value;
                            match m.filter {
                                MapFilter::Gpf => last_gpf = Some(m),
                                MapFilter::Amf => last_amf = Some(m),
                            }
                        }
                        return;
                    }
                }
            }
        }
    })
    .await;
    let replay_rel = last_rel.expect("a MAP_RELATIVE from the replayed gpf");
    let (replay_u, replay_c) = wire_relative(&replay_rel);
    let replay_gpf = wire_landmarks(&last_gpf.expect("a gpf MAP_ABSOLUTE"));
    let replay_amf = wire_landmarks(&last_amf.expect("an amf MAP_ABSOLUTE"));
    assert_eq!(
        u64::from(replay_rel.loops_used),
        doc["gpf"]["constraints"]["constraints_used"]
            .as_u64()
            .expect("constraints used")
    );
    let diffs = [
        (
            "GPF landmarks",
            max_diff("GPF landmarks", &offline_gpf, &replay_gpf),
        ),
        (
            "AMF landmarks",
            max_diff("AMF landmarks", &offline_amf, &replay_amf),
        ),
        ("RMF states", max_diff("RMF states", &offline_u, &replay_u)),
        (
            "constrained states",
            max_diff("constrained states", &offline_c, &replay_c),
        ),
    ];
    println!(
        "{} GPF landmarks, {} AMF landmarks, {} relative states; largest differences: {diffs:?}",
        offline_gpf.len(),
        offline_amf.len(),
        offline_u.len()
    );
    for (what, d) in diffs {
        assert!(d == 0.0, "{what} differ by up to {d}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}
