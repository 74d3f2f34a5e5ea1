//! Extreme numbers from a mission or a flag are clear errors that name the
//! key or the flag, never a panic (exit 101) or a process that dies on
//! every restart while the launcher reports success.

mod common;

use common::{run_oberon as oberon, Hub, OBERON};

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

/// Every numeric key of a mission: the pool trial's, the example's
/// `[app.watchdog]`, and the keys the pool trial leaves at their defaults
/// (odometry, resume, join watch, restarts, the mapper's).
fn numeric_keys() -> Vec<(&'static str, String)> {
    fn walk(prefix: &str, v: &toml::Value, out: &mut Vec<String>) {
        match v {
            toml::Value::Integer(_) | toml::Value::Float(_) => out.push(prefix.to_owned()),
            toml::Value::Table(t) => {
                for (k, v) in t {
                    let key = if prefix.is_empty() {
                        k.clone()
                    } else {
                        format!("{prefix}.{k}")
                    };
                    walk(&key, v, out);
                }
            }
            // Arrays of numbers are set whole; of arrays, their first element.
            toml::Value::Array(a) => match a.first() {
                Some(toml::Value::Integer(_) | toml::Value::Float(_)) => {
                    out.push(prefix.to_owned())
                }
                Some(first @ toml::Value::Array(_)) => walk(&format!("{prefix}[0]"), first, out),
                Some(toml::Value::Table(_)) if prefix == "process" => {
                    for (i, p) in a.iter().enumerate() {
                        walk(&format!("process[{i}]"), p, out);
                    }
                }
                _ => {}
            },
            _ => {}
        }
    }
    let mut keys = Vec::new();
    let pool: toml::Value = toml::from_str(oberon_mission::embedded::POOL_TRIAL).expect("TOML");
    let mut pool_keys = Vec::new();
    walk("", &pool, &mut pool_keys);
    keys.extend(pool_keys.into_iter().map(|k| ("pool-trial", k)));
    let own = std::fs::read_to_string(OWN_APP).expect("example-own-app.toml");
    let own: toml::Value = toml::from_str(&own).expect("TOML");
    let mut own_keys = Vec::new();
    walk("", &own, &mut own_keys);
    keys.extend(
        own_keys
            .into_iter()
            .filter(|k| k.starts_with("app."))
            .map(|k| ("own-app", k)),
    );
    for k in [
        "launch.join_timeout",
        "process[1].backoff",
        "process[1].backoff_max",
        "process[1].max_restarts",
        "sim.checkpoint_rate",
        "sim.resume_wait_ms",
        "sim.odometry_seed",
        "gpf.project_every",
        "gpf.start",
        "gpf.start_sigma",
        "gpf.seed",
    ] {
        keys.push(("pool-trial", k.to_owned()));
    }
    keys
}

const OWN_APP: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/missions/example-own-app.toml");

const EXTREMES: [&str; 5] = ["1e300", "1e-300", "inf", "nan", "0"];

/// `KEY=VALUE` with every number of the key's value replaced by `x`.
fn set_to(base: &str, key: &str, x: &str) -> String {
    let text = match base {
        "own-app" => std::fs::read_to_string(OWN_APP).expect("read"),
        _ => oberon_mission::embedded::POOL_TRIAL.to_owned(),
    };
    let doc: toml::Value = toml::from_str(&text).expect("TOML");
    // The current value's shape: a number, or an array of numbers.
    let mut v = Some(&doc);
    for part in key.split('.') {
        let (name, index) = match part.split_once('[') {
            Some((n, i)) => (n, i.trim_end_matches(']').parse::<usize>().ok()),
            None => (part, None),
        };
        v = v.and_then(|v| v.get(name));
        if let Some(i) = index {
            v = v.and_then(|v| v.get(i));
        }
    }
    match v {
        Some(toml::Value::Array(a)) => {
            format!("{key}=[{}]", vec![x; a.len()].join(", "))
        }
        _ if key == "gpf.start" => format!("{key}=[{x}, {x}]"),
        _ if key == "gpf.seed" => format!("{key}={{landmark = 1, x = {x}, y = {x}, var = {x}}}"),
        _ => format!("{key}={x}"),
    }
}

/// The `oberon` subcommand that reads a section, None for the launcher's.
fn owner(key: &str) -> Option<&str> {
    let section = key.split(['.', '[']).next()?;
    ["sim", "sampler", "vsi", "pid", "sonar", "gpf", "app"]
        .contains(&section)
        .then_some(section)
}

#[test]
fn every_numeric_key_takes_extremes_with_a_clear_error_or_runs() {
    use oberon_mission::{overrides::parse_arg, parse_with, Origin};
    let keys = numeric_keys();
    assert!(keys.len() > 80, "{} keys: {keys:?}", keys.len());
    let dir = std::env::temp_dir().join(format!("oberon-extreme-keys-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    // Accepted at load: the process that reads the section must run with it.
    let mut accepted = Vec::new();
    let mut unnamed = Vec::new();
    for (base, key) in &keys {
        let text = match *base {
            "own-app" => std::fs::read_to_string(OWN_APP).expect("read"),
            _ => oberon_mission::embedded::POOL_TRIAL.to_owned(),
        };
        for x in EXTREMES {
            let set = set_to(base, key, x);
            let arg = parse_arg(&set).expect("KEY=VALUE");
            let origin = Origin::File(dir.join("m.toml"));
            let loaded = std::panic::catch_unwind(|| parse_with(&text, origin, &[arg]))
                .unwrap_or_else(|_| panic!("--set {set}: the mission loader panicked"));
            match loaded {
                Err(e) => {
                    let e = e.to_string();
                    // The key, or another of its section that the value
                    // contradicts (a pool too small for the targets).
                    let section = key.split(['[', '.']).next().unwrap_or("");
                    if !(e.contains(key.as_str()) || e.contains(&format!("key `{section}."))) {
                        unnamed.push(format!("--set {set}: the error does not name the key: {e}"));
                    }
                }
                Ok(m) => {
                    if let Some(owner) = owner(key) {
                        accepted.push((owner.to_owned(), set, m.effective));
                    }
                }
            }
        }
    }
    let hub = Hub::start();
    let mut failures = unnamed;
    // A user's app checks its own section when it starts (the launcher
    // cannot know its keys): each runs alone, as it has one name.
    let (apps, builtin): (Vec<_>, Vec<_>) = accepted.iter().partition(|(o, _, _)| o == "app");
    let batches = builtin.chunks(6).chain(apps.chunks(1));
    for batch in batches {
        let mut running = Vec::new();
        for (i, &(owner, set, effective)) in batch.iter().enumerate() {
            let file = dir.join(format!("{owner}-{i}.toml"));
            std::fs::write(&file, effective).expect("write");
            let file = file.display().to_string();
            let (program, name) = match owner.as_str() {
                "app" => (watchdog_bin(), "watchdog".to_owned()),
                o => (OBERON.into(), format!("x{i}-{o}")),
            };
            let mut cmd = std::process::Command::new(program);
            if owner != "app" {
                cmd.arg(owner);
            }
            let child = cmd
                .args(["--hub", &hub.addr, "--mission", &file, "--name", &name])
                .env("RUST_LOG", "warn")
                .env_remove("OBERON_MISSION")
                .stdin(std::process::Stdio::null())
                .stdout(std::process::Stdio::null())
                .stderr(std::process::Stdio::piped())
                .spawn()
                .expect("spawn the process");
            running.push((owner.as_str(), set.clone(), child));
        }
        std::thread::sleep(std::time::Duration::from_secs(3));
        for (owner, set, mut child) in running {
            let exited = child.try_wait().expect("try_wait");
            if exited.is_none() {
                let _ = child.kill();
            }
            let out = child.wait_with_output().expect("wait");
            let err = String::from_utf8_lossy(&out.stderr);
            let setting = set.split('=').next().and_then(|k| k.rsplit('.').next());
            let refused_clearly = owner == "app"
                && exited.is_some_and(|s| s.code() == Some(1))
                && setting.is_some_and(|k| err.contains(k));
            if err.contains("panicked") || (exited.is_some() && !refused_clearly) {
                failures.push(format!("--set {set}: {exited:?}: {err}"));
            }
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
    assert!(
        failures.is_empty(),
        "{} of {} accepted extremes do not run:\n{}",
        failures.len(),
        accepted.len(),
        failures.join("\n")
    );
}

fn watchdog_bin() -> std::path::PathBuf {
    std::path::Path::new(OBERON)
        .parent()
        .expect("the binary's folder")
        .join("examples/depth_watchdog")
}
