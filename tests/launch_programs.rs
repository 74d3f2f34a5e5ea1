//! End to end: missions launch any program (`command`), launch-time
//! `--set` overrides, `--check`, ports 0, and the Python example. Every
//! test runs the real `oberon launch` on ports it picks.

mod psd_support;
mod suite_support;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::time::Duration;

use oberon_client::{Comms, Options};
use oberon_protocol::Topic;
use suite_support::{free_port, mission, proc_stat, still_running, Launch, OBERON};

/// A folder of its own for a test's mission files; removed on drop.
struct Dir(PathBuf);

impl Dir {
    fn new(tag: &str) -> Dir {
        let d = std::env::temp_dir().join(format!("oberon-launch-{tag}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).expect("temp dir");
        Dir(d)
    }

    fn write(&self, name: &str, text: &str) -> String {
        let path = self.0.join(name);
        std::fs::write(&path, text).expect("write");
        path.display().to_string()
    }
}

impl Drop for Dir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

fn chmod(path: &Path, mode: u32) {
    use std::os::unix::fs::PermissionsExt;
    std::fs::set_permissions(path, std::fs::Permissions::from_mode(mode)).expect("chmod");
}

/// `oberon launch ARGS...` run to its end (it must end by itself quickly).
fn launch_output(args: &[&str]) -> Output {
    Command::new(OBERON)
        .arg("launch")
        .args(args)
        .env("RUST_LOG", "warn")
        .env_remove("OBERON_HUB")
        .env_remove("OBERON_MISSION")
        .output()
        .expect("run oberon launch")
}

fn text(out: &[u8]) -> String {
    String::from_utf8_lossy(out).into_owned()
}

/// The summary row of `name`: the name, then its pids (not `|`, as in the
/// process's own prefixed lines).
fn row<'a>(out: &'a str, name: &str) -> &'a str {
    out.lines()
        .find(|l| {
            let mut words = l.split_whitespace();
            l.starts_with(name) && words.next() == Some(name) && words.next() != Some("|")
        })
        .unwrap_or_else(|| panic!("no summary row for {name}:\n{out}"))
}

const HEAD: &str = "[mission]\nname = \"t\"\nduration = 20.0\n\n[launch]\nstop_timeout = 1.0\nstart_interval = 0.0\n";

#[test]
fn a_missing_or_unexecutable_command_is_refused_at_load_and_nothing_starts() {
    let dir = Dir::new("bad-command");
    let hub = format!("127.0.0.1:{}", free_port());
    let mission = dir.write(
        "m.toml",
        &format!("{HEAD}\n[[process]]\nname = \"sim\"\nargs = [\"sim\"]\n\n[[process]]\nname = \"mine\"\ncommand = [\"./tools/mine.sh\", \"--fast\"]\n"),
    );
    let want = format!("{mission}:15:12: key `process[1].command[0]`");
    for check in [false, true] {
        let mut args = vec![mission.as_str(), "--hub", &hub];
        if check {
            args.push("--check");
        }
        let out = launch_output(&args);
        let err = text(&out.stderr);
        assert!(!out.status.success(), "{err}");
        assert!(err.contains(&want), "--check {check}: {err}");
        assert!(err.contains("tools/mine.sh: No such file"), "{err}");
        assert!(
            !text(&out.stdout).contains("started"),
            "{}",
            text(&out.stdout)
        );
    }
    // Nothing listens: the hub never started.
    assert!(std::net::TcpStream::connect(&hub).is_err());

    // There but not executable.
    std::fs::create_dir_all(dir.0.join("tools")).expect("dir");
    let script = dir.0.join("tools/mine.sh");
    std::fs::write(&script, "#!/bin/sh\nexit 0\n").expect("write");
    chmod(&script, 0o644);
    let out = launch_output(&[&mission, "--hub", &hub]);
    let err = text(&out.stderr);
    assert!(
        err.contains(&want) && err.contains("is not executable (mode 644"),
        "{err}"
    );
    assert!(!text(&out.stdout).contains("started"));
    // Executable: the mission checks.
    chmod(&script, 0o755);
    let out = launch_output(&[&mission, "--hub", &hub, "--check"]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    assert!(
        text(&out.stdout).contains(&format!("{} --fast", script.display())),
        "{}",
        text(&out.stdout)
    );

    // A program not on PATH, and both args and command.
    for (file, process, place, what) in [
        (
            "m2.toml",
            "command = [\"no-such-program-oberon\"]",
            "11:12: key `process[0].command[0]`",
            "`no-such-program-oberon` is not an executable in any of the",
        ),
        (
            "m3.toml",
            "args = [\"sim\"]\ncommand = [\"sh\"]",
            "12:1: key `process[0].command`",
            "not both",
        ),
    ] {
        let mission = dir.write(
            file,
            &format!("{HEAD}\n[[process]]\nname = \"mine\"\n{process}\n"),
        );
        let err = text(&launch_output(&[&mission, "--hub", &hub]).stderr);
        assert!(
            err.contains(&format!("{mission}:{place}")) && err.contains(what),
            "{err}"
        );
    }
}

/// A `command` that prints what the launcher handed it: its environment
/// and lines of the mission file it was given.
const PROBE: &str = r#"
[[process]]
name = "probe"
command = ["sh", "-c", "echo name=$OBERON_NAME hub=$OBERON_HUB greeting=$GREETING; grep -E '^(time_scale|truth_rate)' \"$OBERON_MISSION\"; pwd"]
restart = "never"
env = { GREETING = "hi" }

[sim]
truth_rate = 50.0
"#;

#[test]
fn set_reaches_the_processes_and_an_unknown_key_is_refused() {
    let dir = Dir::new("set");
    let mission = dir.write(
        "m.toml",
        &format!("[mission]\nname = \"t\"\nduration = 20.0\ntime_scale = 1.0\n\n[launch]\nstop_timeout = 1.0\njoin_timeout = 0.0\n{PROBE}"),
    );
    let mission_text = std::fs::read_to_string(&mission).expect("read");
    let sets = [
        "--set",
        "mission.time_scale=4",
        "--set",
        "sim.truth_rate=25",
        "--set",
        "process.probe.env.GREETING=hello",
    ];
    let mut l = Launch::start(&[&[mission.as_str()], &sets[..]].concat());
    let status = l.wait_exit(Duration::from_secs(30));
    let out = l.stdout_text();
    assert!(status.success(), "{}", l.dump());
    assert!(out.contains("ended: every process ended"), "{out}");
    let probe: Vec<&str> = out
        .lines()
        .filter_map(|line| line.trim_start().strip_prefix("probe | "))
        .collect();
    assert!(
        probe.contains(&format!("name=probe hub={} greeting=hello", l.hub).as_str()),
        "{probe:?}"
    );
    // The process read the mission as it runs, overrides written in.
    assert!(probe.contains(&"time_scale = 4"), "{probe:?}");
    assert!(probe.contains(&"truth_rate = 25"), "{probe:?}");
    // A command runs in its mission's folder.
    let folder = std::fs::canonicalize(&dir.0).expect("canonical");
    assert!(
        probe.contains(&folder.display().to_string().as_str()),
        "{probe:?}"
    );
    assert!(row(&out, "probe").ends_with("exited 0"), "{out}");
    // The file as written is untouched.
    assert_eq!(
        std::fs::read_to_string(&mission).expect("read"),
        mission_text
    );

    // --check prints it as it will run, and starts nothing.
    let out = launch_output(&[&mission, "--check", "--set", "mission.time_scale=4"]);
    let stdout = text(&out.stdout);
    assert!(out.status.success(), "{}", text(&out.stderr));
    assert!(stdout.contains("# --set mission.time_scale=4"), "{stdout}");
    assert!(stdout.contains("\ntime_scale = 4\n"), "{stdout}");
    assert!(stdout.contains("(5 s wall at time scale 4)"), "{stdout}");
    assert!(!stdout.contains("started"), "{stdout}");

    // Unknown keys and bad values are refused naming the --set.
    for (set, want) in [
        ("psd.lisen=127.0.0.1:0", "--set psd.lisen: unknown field `lisen`"),
        ("mission.time_scale=0", "--set mission.time_scale: must be in (0, 100]"),
        ("sim.truth_rate=fast", "--set sim.truth_rate: \"fast\" is not a number with an optional unit"),
        ("process.nobody.enabled=false", "--set process.nobody.enabled=false: none of the 1 [[process]] tables has name = \"nobody\""),
    ] {
        for check in [false, true] {
            let mut args = vec![mission.as_str(), "--set", set];
            if check {
                args.push("--check");
            }
            let out = launch_output(&args);
            let err = text(&out.stderr);
            assert!(!out.status.success(), "{set}: {err}");
            assert!(err.contains(want), "{set}: {err}");
            assert!(!text(&out.stdout).contains("started"), "{set}");
        }
    }
}

#[test]
fn the_first_error_quotes_the_processs_last_stderr_line() {
    let dir = Dir::new("stderr");
    let mission = dir.write(
        "m.toml",
        &format!("{HEAD}\n[[process]]\nname = \"fragile\"\ncommand = [\"sh\", \"-c\", \"echo starting; echo 'sensor: /dev/ttyUSB9 is gone' >&2; exit 3\"]\nrestart = \"never\"\n"),
    );
    let mut l = Launch::start(&[&mission]);
    let status = l.wait_exit(Duration::from_secs(30));
    let out = l.stdout_text();
    assert!(!status.success(), "{}", l.dump());
    assert!(
        row(&out, "fragile").ends_with("exited with code 3"),
        "{out}"
    );
    assert!(
        out.contains("first error: [fragile] exited with code 3; its last stderr line: sensor: /dev/ttyUSB9 is gone"),
        "{out}"
    );
}

#[test]
fn a_program_that_never_joins_the_hub_is_reported_and_stops_with_its_children() {
    let dir = Dir::new("never-joins");
    let mission = dir.write(
        "m.toml",
        "[mission]\nname = \"t\"\nduration = 3.0\n\n[launch]\nstop_timeout = 1.0\njoin_timeout = 1.0\n\n[[process]]\nname = \"idle\"\ncommand = [\"sh\", \"-c\", \"sleep 30 & echo child=$!; wait\"]\n",
    );
    let mut l = Launch::start(&[&mission]);
    let child = l.wait_line("the program's child", Duration::from_secs(20), |line| {
        line.contains("idle | child=")
    });
    let child: u32 = child
        .split("child=")
        .nth(1)
        .and_then(|p| p.trim().parse().ok())
        .expect("a pid");
    let (child_start, _) = proc_stat(child).expect("the program's child runs");
    let warning = l.wait_line("the join warning", Duration::from_secs(20), |line| {
        line.contains("warning: idle (pid ")
    });
    assert!(
        warning.contains("has not joined the hub within 1 s")
            && warning.contains("OBERON_NAME=idle"),
        "{warning}"
    );
    let status = l.wait_exit(Duration::from_secs(30));
    let out = l.stdout_text();
    assert!(status.success(), "a warning is no failure:\n{}", l.dump());
    assert!(
        row(&out, "idle").ends_with("(never joined the hub)"),
        "{out}"
    );
    // Stopping a program stops what it started (its process group).
    assert!(
        !still_running(child, child_start),
        "pid {child} outlived the mission"
    );
    assert!(
        out.lines()
            .any(|line| line.starts_with("warning: idle (pid ") && line.contains("has not joined")),
        "{out}"
    );
}

/// The example mission's `--set`s for a test: free ports, and the Rust
/// example as `cargo test` built it (debug, beside the oberon binary)
/// where the mission names the release build.
fn example_sets() -> Vec<String> {
    let watchdog = watchdog_bin();
    assert!(
        watchdog.exists(),
        "{} is missing: cargo test builds the examples",
        watchdog.display()
    );
    vec![
        "--set".into(),
        "psd.listen=127.0.0.1:0".into(),
        "--set".into(),
        format!("process[6].command=[{:?}]", watchdog.display().to_string()),
    ]
}

/// The first message `topic` from `source`, within 20 s.
async fn first_from<T: oberon_protocol::Payload>(hub: &str, topic: &Topic<T>, source: &str) -> T {
    let comms = Comms::connect(Options::new("first-reader", hub))
        .await
        .expect("connect to the launched hub");
    let mut sub = comms.subscribe(topic).from(source);
    sub.ready().await;
    let value = tokio::time::timeout(Duration::from_secs(20), sub.recv())
        .await
        .unwrap_or_else(|_| panic!("no {} from {source} within 20 s", topic.name()))
        .expect("the subscription ended")
        .expect("decodes")
        .value;
    comms.close().await;
    value
}

/// Waits for a HELM_NOTE from `helm` that counts headings: the Python
/// program decoded HEADING frames and its own frames decode here.
async fn helm_note(hub: &str, me: &str) -> String {
    const HELM_NOTE: Topic<String> = Topic::new("HELM_NOTE");
    let comms = Comms::connect(Options::new(me, hub))
        .await
        .expect("connect to the launched hub");
    let mut notes = comms.subscribe(&HELM_NOTE).from("helm");
    notes.ready().await;
    let note = tokio::time::timeout(Duration::from_secs(20), async {
        loop {
            match notes.recv().await {
                Some(Ok(m)) => {
                    let count: u64 = m
                        .value
                        .split(' ')
                        .next()
                        .and_then(|n| n.parse().ok())
                        .unwrap_or(0);
                    if count > 0 {
                        return m.value;
                    }
                }
                Some(Err(e)) => panic!("a HELM_NOTE that does not decode: {e}"),
                None => panic!("the subscription ended"),
            }
        }
    })
    .await
    .expect("a HELM_NOTE counting headings within 20 s");
    comms.close().await;
    note
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn the_example_mission_runs_the_suite_the_rust_app_and_the_python_program() {
    use oberon_protocol::payloads::{AlarmLevel, ALARM, APP_STATUS};
    let example = mission("example-own-app.toml");
    let mut args = vec![example];
    args.extend(example_sets());
    // The vehicle dives to 1 m: a 0.5 m limit makes the watchdog speak.
    args.extend(["--set".into(), "app.watchdog.max_depth=0.5".into()]);
    args.extend(["--duration".into(), "8".into()]);
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    let mut l = Launch::start(&args);
    l.wait_hub();
    let helm = l.wait_started("helm");
    let note = helm_note(&l.hub, "note-reader").await;
    assert!(note.contains("headings, last "), "{note}");
    // The Rust app on the framework: its health, and its alarm.
    let status = first_from(&l.hub, &APP_STATUS, "watchdog").await;
    assert!(
        status.tick_rate_wanted > 1.9,
        "two ticks a second: {status:?}"
    );
    let alarm = tokio::time::timeout(Duration::from_secs(20), async {
        loop {
            let a = first_from(&l.hub, &ALARM, "watchdog").await;
            if a.level == AlarmLevel::Critical {
                return a;
            }
        }
    })
    .await
    .expect("a critical ALARM once the vehicle is below 0.5 m");
    assert!(
        alarm.value > 0.5 && alarm.what.contains("limit 0.5 m"),
        "{alarm:?}"
    );
    let status = tokio::task::block_in_place(|| l.wait_exit(Duration::from_secs(40)));
    let out = l.stdout_text();
    assert!(status.success(), "{}", l.dump());
    // Separate OS processes, each in the summary.
    let mut pids = Vec::new();
    for name in [
        "commhub", "sim", "sampler", "vsi", "pid", "psd", "helm", "watchdog",
    ] {
        let r = row(&out, name);
        assert!(r.ends_with("exited 0"), "{r}");
        pids.push(r.split_whitespace().nth(1).expect("pid").to_owned());
    }
    pids.sort();
    pids.dedup();
    assert_eq!(pids.len(), 8, "{out}");
    assert!(row(&out, "helm").contains(&helm.to_string()), "{out}");
    let helm_out: u64 = row(&out, "helm")
        .split_whitespace()
        .nth(3)
        .and_then(|n| n.parse().ok())
        .expect("helm's msgs out");
    assert!(helm_out >= 3, "a note a second for 8 s: {out}");
    assert!(out.contains("helm | helm.py: joined the hub"), "{out}");
    assert!(!out.contains("has not joined"), "{out}");
}

/// The psd's address from the URL it prints, and the status of a GET of
/// its page.
fn psd_page(l: &mut Launch) -> (String, u16) {
    let line = l.wait_line("the psd's URL", Duration::from_secs(20), |line| {
        line.contains("psd | psd: open http://")
    });
    let url = line.split("open http://").nth(1).expect("url").trim();
    let (addr, path) = url.split_at(url.find('/').expect("a path"));
    let (status, _) = psd_support::http_get(addr, path);
    (addr.to_owned(), status)
}

#[test]
fn two_suites_run_side_by_side_on_ports_0() {
    let example = mission("example-own-app.toml");
    let mut args = vec![example];
    args.extend(example_sets());
    args.extend([
        "--set".into(),
        "launch.hub=127.0.0.1:0".into(),
        "--set".into(),
        "mission.duration=6".into(),
    ]);
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    // No --hub: the mission's [launch].hub, set to port 0, is used.
    let mut a = Launch::start_on(&args, None);
    let mut b = Launch::start_on(&args, None);
    a.wait_hub();
    b.wait_hub();
    assert_ne!(a.hub, b.hub);
    assert!(
        !a.hub.ends_with(":0") && !b.hub.ends_with(":0"),
        "{} {}",
        a.hub,
        b.hub
    );
    let (page_a, status_a) = psd_page(&mut a);
    let (page_b, status_b) = psd_page(&mut b);
    assert_ne!(page_a, page_b);
    // The psd read `--set psd.listen` from the mission it was handed: the
    // file says 127.0.0.1:8080.
    for page in [&page_a, &page_b] {
        assert!(
            page.starts_with("127.0.0.1:") && !page.ends_with(":8080"),
            "{page}"
        );
    }
    assert!(
        !page_a.ends_with(":0") && !page_b.ends_with(":0"),
        "{page_a} {page_b}"
    );
    assert_eq!((status_a, status_b), (200, 200));
    for l in [&mut a, &mut b] {
        let status = l.wait_exit(Duration::from_secs(40));
        let out = l.stdout_text();
        assert!(status.success(), "{}", l.dump());
        assert!(
            out.contains("ended: duration reached (6 s of mission time)"),
            "{out}"
        );
        assert!(out.contains(&format!("hub: {}", l.hub)), "{out}");
        for name in ["commhub", "sim", "sampler", "vsi", "pid", "psd", "helm"] {
            assert!(row(&out, name).ends_with("exited 0"), "{out}");
        }
    }
}

/// Path of the Rust example as `cargo test` builds it.
fn watchdog_bin() -> PathBuf {
    Path::new(OBERON)
        .parent()
        .expect("the binary's folder")
        .join("examples/depth_watchdog")
}

#[test]
fn an_app_section_must_belong_to_a_process_and_the_app_checks_its_own_keys() {
    // The launcher: [app.NAME] of no [[process]] NAME is refused at load.
    let example = mission("example-own-app.toml");
    let mut args = vec![example.clone()];
    args.extend(example_sets());
    args.extend([
        "--set".into(),
        "app.watchdgo.max_depth=1".into(),
        "--check".into(),
    ]);
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    let out = launch_output(&args);
    let err = text(&out.stderr);
    assert!(!out.status.success(), "{err}");
    assert!(
        err.contains("app.watchdgo") && err.contains("no [[process]] is named"),
        "{err}"
    );

    // The app: a misspelt key of its own section names the file, line and key.
    let dir = Dir::new("app-section");
    let file = dir.write(
        "m.toml",
        "[mission]\nname = \"m\"\n\n[app.watchdog]\nmax_depth = 3.0\nmax_silense = 2.0\n",
    );
    let out = Command::new(watchdog_bin())
        .env("OBERON_MISSION", &file)
        .env("OBERON_NAME", "watchdog")
        .env("OBERON_HUB", "127.0.0.1:1")
        .output()
        .expect("run the example");
    let err = text(&out.stderr);
    assert!(!out.status.success(), "{err}");
    assert!(err.contains(&format!("{file}:6:")), "{err}");
    assert!(err.contains("key `app.watchdog.max_silense`"), "{err}");
    assert!(err.contains("watchdog: "), "the process is named: {err}");
}

/// The (name, app) of every process in `oberon status --json`.
fn status_apps(hub: &str) -> Vec<(String, serde_json::Value)> {
    let out = Command::new(OBERON)
        .args(["status", "--json", "--hub", hub])
        .env("RUST_LOG", "warn")
        .output()
        .expect("run oberon status");
    assert!(out.status.success(), "{}", text(&out.stderr));
    let doc: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON");
    doc["processes"]
        .as_array()
        .expect("processes")
        .iter()
        .map(|p| {
            (
                p["name"].as_str().unwrap_or("").to_owned(),
                p["app"].clone(),
            )
        })
        .collect()
}

#[test]
fn status_json_shows_every_app_s_health() {
    let test_suite = mission("test-suite.toml");
    let mut l = Launch::start(&[&test_suite, "--duration", "30"]);
    l.wait_vehicle();
    // Every process reports once a second; give a slow machine a few tries.
    let mut last = String::new();
    for _ in 0..10 {
        let apps = status_apps(&l.hub);
        let all = ["sim", "sampler", "vsi", "pid"].iter().all(|n| {
            apps.iter()
                .any(|(name, app)| name == n && app["uptime"].as_f64().is_some_and(|t| t > 0.0))
        });
        if all {
            return;
        }
        last = format!("{apps:?}");
        std::thread::sleep(Duration::from_millis(500));
    }
    panic!("no APP_STATUS for every process in status --json: {last}");
}

#[test]
fn status_json_shows_the_foxglove_server_s_health() {
    // The test suite plus `oberon foxglove` on a free port.
    let dir = Dir::new("foxglove-status");
    let suite = std::fs::read_to_string(mission("test-suite.toml")).expect("test-suite.toml");
    let file = dir.write(
        "suite-foxglove.toml",
        &format!(
            "{suite}\n[[process]]\nname = \"foxglove\"\nargs = [\"foxglove\"]\nbackoff = 0.2\n\n\
             [foxglove]\nlisten = \"127.0.0.1:0\"\n"
        ),
    );
    let mut l = Launch::start(&[&file, "--duration", "30"]);
    l.wait_vehicle();
    l.wait_line("the Foxglove URL", Duration::from_secs(30), |l| {
        l.contains("foxglove | foxglove: open ws://")
    });
    let mut last = String::new();
    for _ in 0..20 {
        let apps = status_apps(&l.hub);
        // Its inbox takes everything on the bus: the vehicle's messages count.
        let fox = apps.iter().find(|(name, app)| {
            name == "foxglove"
                && app["uptime"].as_f64().is_some_and(|t| t > 0.0)
                && app["mail"].as_u64().is_some_and(|n| n > 0)
        });
        if fox.is_some() {
            return;
        }
        last = format!("{apps:?}");
        std::thread::sleep(Duration::from_millis(500));
    }
    panic!("no APP_STATUS with mail for foxglove in status --json: {last}");
}
