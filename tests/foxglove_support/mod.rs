//! Helpers for tests/foxglove_*.rs: the Node test clients of
//! tests/foxglove_js (installed with `npm ci` on first use, serialised by
//! a lock file), their results, and the URL a launched suite's Foxglove
//! server prints.
#![allow(dead_code)]

use std::path::PathBuf;
use std::process::{Command, Stdio};
use std::time::Duration;

use serde_json::Value;

pub fn js_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/foxglove_js")
}

/// `npm ci` in tests/foxglove_js when its node_modules is missing.
pub fn npm_ready() {
    let dir = js_dir();
    let ready = || dir.join("node_modules/@foxglove/ws-protocol").exists();
    if ready() {
        return;
    }
    let lock = std::env::temp_dir().join("oberon-tests-npm.lock");
    let script = "test -d node_modules/@foxglove/ws-protocol || npm ci --no-audit --no-fund";
    let status = Command::new("flock")
        .arg(&lock)
        .args(["sh", "-c", script])
        .current_dir(&dir)
        .status();
    assert!(
        matches!(status, Ok(s) if s.success()) && ready(),
        "npm ci in {} failed (Node 20 and npm are needed; .ci/run installs them)",
        dir.display()
    );
}

/// Runs `node client.js ARGS...` and returns its `RESULT` object.
pub fn node(args: &[&str], timeout: Duration) -> Value {
    node_script("client.js", args, timeout)
}

/// Runs `node SCRIPT ARGS...` in tests/foxglove_js; its `RESULT` object.
pub fn node_script(script: &str, args: &[&str], timeout: Duration) -> Value {
    npm_ready();
    let mut child = Command::new("node")
        .arg(script)
        .args(args)
        .current_dir(js_dir())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("run node");
    let deadline = std::time::Instant::now() + timeout;
    while child.try_wait().expect("wait node").is_none() {
        if std::time::Instant::now() > deadline {
            let _ = child.kill();
            panic!("node {script} {args:?} did not finish within {timeout:?}");
        }
        std::thread::sleep(Duration::from_millis(50));
    }
    let out = child.wait_with_output().expect("node output");
    let stdout = String::from_utf8_lossy(&out.stdout);
    let line = stdout
        .lines()
        .find_map(|l| l.strip_prefix("RESULT "))
        .unwrap_or_else(|| {
            panic!(
                "node {script} {args:?} gave no result:\n{stdout}\n{}",
                String::from_utf8_lossy(&out.stderr)
            )
        });
    serde_json::from_str(line).expect("the result is JSON")
}

/// The `ws://...` URL, with and without its token, from a line
/// `foxglove: open ws://ADDR/?token=T in Foxglove ...`.
pub fn urls(line: &str) -> (String, String) {
    let url = line
        .split("open ")
        .nth(1)
        .and_then(|r| r.split_whitespace().next())
        .unwrap_or_else(|| panic!("no URL in {line:?}"))
        .to_owned();
    let bare = url.split('?').next().unwrap_or_default().to_owned();
    (url, bare)
}

/// VmRSS of a process, kB.
pub fn rss_kb(pid: u32) -> Option<u64> {
    let status = std::fs::read_to_string(format!("/proc/{pid}/status")).ok()?;
    let line = status.lines().find(|l| l.starts_with("VmRSS:"))?;
    line.split_whitespace().nth(1)?.parse().ok()
}
