//! The thesis's pool trial end to end (issue 5 item 13): the real suite (hub, sim,
//! sampler, vsi, pid, sonar, gpf and the logger) runs the whole 11-waypoint circuit
//! under `oberon launch`, with mission time 4x the wall clock
//! (missions/test-map-pool.toml; every process honours the time scale), so the
//! circuit's ~233 s of mission time take about a minute. Then `oberon map run` on the
//! log the logger wrote gives the maps the live mapper computed (the mapper fed the
//! same messages in the same order computes the same maps: tests/log_mapper_replay.rs)
//! with the truth from SIM_WORLD, and the test checks the thesis's figures:
//! - the GPF's absolute landmarks within 0.3 m of the truth after alignment at the
//!   seed (the map translated so that the seed landmark lies on its true position);
//! - AMF and GPF relative-state lengths within 0.15 m of each other on average (the
//!   thesis saw about 0.10 m on its real data, 6.5.3);
//! - the Table 6.2 columns (states, possible constraints, constraints used, landmarks
//!   in loops, constrained states) in both the text and the JSON output;
//! - and the live process's last published GPF map (MAP_ABSOLUTE, as a display sees
//!   it during the trial) within the same 0.3 m at the seed.

#[path = "suite_support/mod.rs"]
mod suite_support;

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Duration;

use oberon_client::{Comms, Options};
use oberon_protocol::payloads::{MapAbsolute, MapFilter, MAP_ABSOLUTE};
use serde_json::Value;
use suite_support::{mission, Launch, OBERON};

fn map_run(log: &Path, json: bool) -> String {
    let mut args = vec!["map", "run", "--input", log.to_str().expect("utf-8")];
    if json {
        args.push("--json");
    }
    let out = Command::new(OBERON)
        .args(&args)
        .env("RUST_LOG", "warn")
        .output()
        .expect("run oberon map run");
    assert!(
        out.status.success(),
        "oberon {args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).expect("utf-8")
}

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

fn the_log(dir: &Path) -> PathBuf {
    let logs: Vec<PathBuf> = std::fs::read_dir(dir)
        .expect("log dir")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "mcap"))
        .collect();
    assert_eq!(logs.len(), 1, "one log expected: {logs:?}");
    logs[0].clone()
}

/// The targets' true positions: the log's first SIM_WORLD (what `map run` uses).
fn the_truth(log: &Path) -> std::collections::HashMap<u64, (f64, f64)> {
    let out = Command::new(OBERON)
        .args([
            "log",
            "export",
            log.to_str().expect("utf-8"),
            "--only",
            "SIM_WORLD",
        ])
        .env("RUST_LOG", "warn")
        .output()
        .expect("run oberon log export");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8_lossy(&out.stdout);
    let line = text.lines().next().expect("a SIM_WORLD");
    let v: Value = serde_json::from_str(line).expect("a JSON line");
    v["payload"]["landmarks"]
        .as_array()
        .expect("landmarks")
        .iter()
        .map(|l| (l["id"].as_u64().expect("id"), (f(&l["x"]), f(&l["y"]))))
        .collect()
}

#[test]
fn the_pool_trial_maps_the_ring_within_the_thesis_bounds() {
    let dir = std::env::temp_dir().join(format!("oberon-pool-trial-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let mut launch = Launch::start(&[
        &mission("test-map-pool.toml"),
        "--log-dir",
        dir.to_str().expect("utf-8"),
    ]);
    launch.wait_hub();
    // the live gpf's GPF maps, as a display would see them, until the hub goes away
    let live = std::sync::Arc::new(std::sync::Mutex::new(None::<MapAbsolute>));
    let watcher = {
        let (live, hub) = (live.clone(), launch.hub.clone());
        std::thread::spawn(move || {
            let rt = tokio::runtime::Builder::new_current_thread()
                .enable_all()
                .build()
                .expect("runtime");
            rt.block_on(async move {
                let opts = Options::new("watcher", &hub).reconnect(false);
                let Ok(comms) = Comms::connect(opts).await else {
                    return;
                };
                let mut abs = comms.subscribe(&MAP_ABSOLUTE).from("gpf");
                abs.ready().await;
                while let Some(Ok(m)) = abs.recv().await {
                    if m.value.filter == MapFilter::Gpf {
                        *live.lock().expect("lock") = Some(m.value);
                    }
                }
            });
        })
    };
    // 250 s of mission time at 4x: about 63 s
    let status = launch.wait_exit(Duration::from_secs(300));
    let _ = watcher.join();
    assert!(status.success(), "launch: {status}\n{}", launch.dump());
    let out = launch.stdout_text();
    assert!(out.contains("duration reached"), "{out}");
    let log = the_log(&dir);

    let doc: Value = serde_json::from_str(&map_run(&log, true)).expect("one JSON document");
    assert_eq!(doc["log"]["time_scale"], 4.0, "the mission in the log");
    let gpf = &doc["gpf"];
    let m = &doc["metrics"];
    println!("pool trial metrics: {m:#}");

    // Table 6.2 in the JSON: the final projection and one row per projection
    let c = &gpf["constraints"];
    println!(
        "{:>6} {:>7} {:>9} {:>9} {:>11}  landmarks in loops",
        "k", "states", "possible", "used", "constrained"
    );
    let history = c["history"].as_array().expect("projection history");
    assert!(history.len() >= 5, "projections: {}", history.len());
    for row in history.iter().chain(std::iter::once(c)) {
        for key in [
            "states",
            "possible_constraints",
            "constraints_used",
            "landmarks_in_loops",
            "constrained_states",
        ] {
            assert!(!row[key].is_null(), "{key} missing in {row}");
        }
        println!(
            "{:>6} {:>7} {:>9} {:>9} {:>11}  {}",
            row["k"].as_u64().map_or("final".into(), |k| k.to_string()),
            row["states"],
            row["possible_constraints"],
            row["constraints_used"],
            row["constrained_states"],
            row["landmarks_in_loops"]
        );
    }
    // The map network grows as the vehicle goes round: states and constraints never
    // fall, and at the end every one of the six targets is in a loop.
    for w in history.windows(2) {
        for key in ["states", "constraints_used"] {
            assert!(w[1][key].as_u64() >= w[0][key].as_u64(), "{key}: {w:?}");
        }
    }
    let in_loops: Vec<u64> = c["landmarks_in_loops"]
        .as_array()
        .expect("landmarks in loops")
        .iter()
        .filter_map(Value::as_u64)
        .collect();
    assert!(
        (1..=6).all(|id| in_loops.contains(&id)),
        "targets in loops: {in_loops:?}"
    );
    let states = c["states"].as_u64().expect("states");
    assert_eq!(
        Some(states as usize),
        gpf["relative"].as_array().map(Vec::len)
    );
    assert!(c["constraints_used"].as_u64().expect("used") >= 5, "{c}");
    assert!(f(&gpf["max_loop_residual"]) < 1e-9);

    // Every target mapped by the GPF, compared after alignment at the seed.
    assert_eq!(m["gpf"]["landmarks"], 6, "{m}");
    assert_eq!(m["gpf"]["seed"], gpf["seed"], "{m}");
    let at_seed = f(&m["gpf"]["max_seed_aligned"]);
    assert!(
        at_seed < 0.3,
        "GPF landmark {at_seed} m from the truth at the seed"
    );
    // AMF and GPF relative lengths on the same pairs: more target pairs than the 5 of a
    // spanning tree of the six, since the targets are in loops
    assert!(m["pairs_compared"].as_u64().expect("pairs") >= 6, "{m}");
    let diff = f(&m["amf_gpf_length_diff_mean"]);
    assert!(
        diff < 0.15,
        "AMF vs GPF relative lengths differ by {diff} m"
    );

    // The live process's last GPF map meets the same bound at the seed (it is the map
    // of its last scheduled projection, a little before the end of the log).
    let live = live
        .lock()
        .expect("lock")
        .clone()
        .expect("a GPF MAP_ABSOLUTE from the live gpf");
    let truth = the_truth(&log);
    let seed = u32::try_from(gpf["seed"].as_u64().expect("seed")).expect("u32");
    let s = live
        .landmarks
        .iter()
        .find(|l| l.id == seed)
        .expect("the seed in the live map");
    let ts = truth[&u64::from(seed)];
    let (dx, dy) = (ts.0 - s.x, ts.1 - s.y);
    let mut compared = 0;
    for l in &live.landmarks {
        if let Some(t) = truth.get(&u64::from(l.id)) {
            let e = (l.x + dx - t.0).hypot(l.y + dy - t.1);
            println!("live GPF landmark {} at the seed: {e:.3} m", l.id);
            assert!(e < 0.3, "live GPF landmark {} {e} m from the truth", l.id);
            compared += 1;
        }
    }
    assert_eq!(compared, 6, "live map {live:?}");

    // the text report prints Table 6.2 and the same figures
    let text = map_run(&log, false);
    println!("{text}");
    assert!(text.contains("Table 6.2"), "{text}");
    for col in [
        "states",
        "possible",
        "used",
        "constrained",
        "landmarks in loops",
    ] {
        assert!(text.contains(col), "no {col} column in {text}");
    }
    let fin = text
        .lines()
        .find(|l| l.trim_start().starts_with("final"))
        .unwrap_or_else(|| panic!("no final row in {text}"));
    let cols: Vec<&str> = fin.split_whitespace().collect();
    assert_eq!(cols[1], states.to_string(), "{fin}");
    assert_eq!(cols[3], c["constraints_used"].to_string(), "{fin}");
    assert!(text.contains("largest error at the seed"), "{text}");
    let _ = std::fs::remove_dir_all(&dir);
}
