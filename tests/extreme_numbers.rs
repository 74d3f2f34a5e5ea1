//! Extreme numbers from a mission or a flag are clear errors that name the
//! key or the flag, never a panic (exit 101) or a process that dies on
//! every restart while the launcher reports success.

mod common;

use common::{run_oberon as oberon, Hub};

const MISSION: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/missions/test-fast.toml");

/// Fails unless the command was refused (not a panic) naming `want`.
fn refused(args: &[&str], want: &str) {
    let out = oberon(args);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(
        out.status.code(),
        Some(1),
        "{args:?} must fail cleanly: {err}"
    );
    assert!(!err.contains("panicked"), "{args:?}: {err}");
    assert!(err.contains(want), "{args:?}: expected {want:?} in {err}");
}

#[test]
fn extreme_mission_numbers_are_refused_at_load_naming_the_key() {
    for (set, key) in [
        ("mission.duration=1e300", "duration"),
        ("mission.time_scale=1e-300", "time_scale"),
        ("launch.stop_timeout=1e300", "stop_timeout"),
        ("launch.start_interval=1e300", "start_interval"),
        ("process.sim.backoff=1e300", "backoff"),
        ("sim.truth_rate=1e-300", "truth_rate"),
        ("sim.truth_rate=1e300", "truth_rate"),
        ("sampler.heading_rate=1e-300", "heading_rate"),
        ("pid.reply_timeout_ms=1e300", "reply_timeout_ms"),
    ] {
        refused(&["launch", MISSION, "--check", "--set", set], key);
    }
    refused(
        &["launch", MISSION, "--check", "--duration", "1e300"],
        "--duration",
    );
}

#[test]
fn extreme_flags_are_refused_naming_the_flag() {
    refused(
        &["hub", "--listen", "127.0.0.1:0", "--ping-timeout", "1e300"],
        "--ping-timeout",
    );
    refused(
        &["hub", "--listen", "127.0.0.1:0", "--max-frame", "0"],
        "--max-frame",
    );
    refused(
        &[
            "hub",
            "--listen",
            "127.0.0.1:0",
            "--max-frame",
            "4294967296",
        ],
        "--max-frame",
    );
    let dir = std::env::temp_dir().join(format!("oberon-extreme-{}", std::process::id()));
    let dir = dir.to_str().expect("utf-8").to_owned();
    refused(
        &["logger", "--log-dir", &dir, "--flush-interval", "1e300"],
        "--flush-interval",
    );
    refused(
        &["logger", "--log-dir", &dir, "--rotate-after", "1e300"],
        "--rotate-after",
    );
    let hub = Hub::start();
    for d in ["1e300", "inf"] {
        refused(&["spy", "--hub", &hub.addr, "--duration", d], "--duration");
    }
    let _ = std::fs::remove_dir_all(&dir);
}
