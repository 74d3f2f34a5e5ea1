//! End to end: `oberon launch` runs a mission as separate OS processes.
//! Every process joins, HEADING arrives at 30 Hz, the mission ends by
//! itself with a summary, a signal stops it gracefully, bad missions are
//! refused with file, line and key.

mod suite_support;

use std::time::Duration;

use oberon_client::{Comms, Options};
use oberon_protocol::payloads::{DEPTH, HEADING, HUB_STATUS, SIM_WORLD};
use suite_support::{mission, proc_stat, still_running, Launch, OBERON};

async fn observer(hub: &str, name: &str) -> Comms {
    Comms::connect(Options::new(name, hub))
        .await
        .expect("connect to the launched hub")
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn every_process_joins_and_heading_is_30_hz() {
    let mut l = Launch::start(&[&mission("test-suite.toml")]);
    l.wait_vehicle();
    let comms = observer(&l.hub, "observer").await;
    // Every process of the mission shows in the hub's status.
    let mut statuses = comms.subscribe(&HUB_STATUS).from("commhub");
    statuses.ready().await;
    let joined = tokio::time::timeout(Duration::from_secs(20), async {
        loop {
            comms.request_status();
            while let Some(Ok(m)) = statuses.recv().await {
                if m.header.dest.is_none() {
                    continue;
                }
                let names: Vec<String> = m.value.processes.iter().map(|p| p.name.clone()).collect();
                if ["sim", "sampler", "vsi", "pid"]
                    .iter()
                    .all(|n| names.iter().any(|p| p == n))
                {
                    return names;
                }
                break;
            }
            tokio::time::sleep(Duration::from_millis(200)).await;
        }
    })
    .await
    .expect("every process joins within 20 s");
    assert!(joined.len() >= 5, "{joined:?}");

    // HEADING's rate, counted by its stamps over a 3 s window (the
    // sampler's own clock, so the test machine's load does not count).
    let mut headings = comms.subscribe(&HEADING).from("sampler");
    let mut depths = comms.subscribe(&DEPTH).from("sampler");
    let mut worlds = comms.subscribe(&SIM_WORLD).from("sim");
    headings.ready().await;
    depths.ready().await;
    worlds.ready().await;
    let mut stamps = Vec::new();
    let mut depth_stamps = Vec::new();
    let mut world = None;
    let collect = async {
        loop {
            tokio::select! {
                Some(Ok(m)) = headings.recv() => {
                    stamps.push(m.header.stamp);
                    if stamps[stamps.len() - 1] - stamps[0] > 4_500_000_000 && world.is_some() {
                        break;
                    }
                }
                Some(Ok(m)) = depths.recv() => depth_stamps.push(m.header.stamp),
                Some(Ok(m)) = worlds.recv() => world = Some(m.value),
            }
        }
    };
    tokio::time::timeout(Duration::from_secs(30), collect)
        .await
        .expect("4.5 s of HEADING and a SIM_WORLD within 30 s");
    let t0 = stamps[0] + 1_000_000_000;
    let window = |v: &[u64]| {
        v.iter()
            .filter(|s| (t0..t0 + 3_000_000_000).contains(*s))
            .count()
    };
    let count = window(&stamps);
    let rate = count as f64 / 3.0;
    eprintln!("HEADING: {count} in 3 s of sampler stamps = {rate:.1} Hz");
    assert!(
        (27.0..=33.0).contains(&rate),
        "HEADING at {rate} Hz ({count} in 3 s)"
    );
    let depth_rate = window(&depth_stamps) as f64 / 3.0;
    assert!(
        (9.0..=11.0).contains(&depth_rate),
        "DEPTH at {depth_rate} Hz"
    );
    // The pool trial's world: 50 m x 20 m, six targets with ids 1..6.
    let world = world.expect("SIM_WORLD");
    assert_eq!((world.pool_length, world.pool_width), (50.0, 20.0));
    let ids: Vec<u32> = world.landmarks.iter().map(|l| l.id).collect();
    assert_eq!(ids, [1, 2, 3, 4, 5, 6]);
    // Headings are angles in (-pi, pi] with a growing sigma.
    let m = headings.recv().await.expect("more").expect("typed");
    assert!(m.value.heading > -std::f64::consts::PI && m.value.heading <= std::f64::consts::PI);
    assert!(m.value.sigma > 0.0);
}

#[test]
fn a_mission_ends_by_itself_with_its_summary() {
    let logs = std::env::temp_dir().join(format!("oberon-suite-logs-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&logs);
    let logs_arg = logs.display().to_string();
    let mut l = Launch::start(&[&mission("test-policies.toml"), "--log-dir", &logs_arg]);
    let status = l.wait_exit(Duration::from_secs(60));
    let out = l.stdout_text();
    // `crashy` gave up and `once` failed: the launcher says so in its status.
    assert!(
        !status.success(),
        "failures make the exit status non-zero:\n{}",
        l.dump()
    );
    assert!(
        out.contains("ended: duration reached (3 s of mission time)"),
        "{out}"
    );
    for row in ["commhub", "logger", "sim", "crashy", "once"] {
        assert!(
            out.lines().any(|line| line.starts_with(row)),
            "summary row for {row}:\n{out}"
        );
    }
    assert!(
        !out.lines().any(|line| line.starts_with("dormant")),
        "disabled processes do not start"
    );
    let crashy = out
        .lines()
        .find(|line| line.starts_with("crashy"))
        .expect("crashy row");
    assert!(crashy.contains("gave up"), "{crashy}");
    let restarts: Vec<&str> = crashy.split_whitespace().collect();
    assert_eq!(restarts[2], "2", "crashy was restarted twice: {crashy}");
    let once = out
        .lines()
        .find(|line| line.starts_with("once"))
        .expect("once row");
    assert!(once.contains("exited with code 2"), "{once}");
    assert!(out.contains("restarts: 2"), "{out}");
    let routed = out
        .lines()
        .find_map(|line| line.strip_prefix("messages routed: "))
        .expect("messages routed line");
    let n: u64 = routed
        .split(' ')
        .next()
        .and_then(|n| n.parse().ok())
        .expect("a count");
    assert!(n > 50, "the sim published for 3 s: {routed}");
    // The logger was given --log-dir and --mission; the summary says where the log went.
    let log_line = out
        .lines()
        .find(|line| line.starts_with("log: "))
        .expect("log line");
    assert!(
        log_line.contains(&logs_arg) && log_line.contains(".mcap"),
        "{log_line}"
    );
    assert!(
        l.stdout_text()
            .contains(&format!("--log-dir {logs_arg} --mission ")),
        "{out}"
    );
    let mcaps = std::fs::read_dir(&logs)
        .expect("log dir")
        .filter(|e| {
            e.as_ref()
                .is_ok_and(|e| e.path().extension().is_some_and(|x| x == "mcap"))
        })
        .count();
    assert_eq!(mcaps, 1);
    // Children's lines carry their names: the bad flag's complaint is crashy's.
    assert!(
        l.seen.iter().any(|(e, line)| *e
            && line.trim_start().starts_with("crashy | ")
            && line.contains("no-such-flag")),
        "{}",
        l.dump()
    );
    assert!(
        out.contains("first error: [crashy]") || out.contains("first error: [once]"),
        "{out}"
    );
    let _ = std::fs::remove_dir_all(&logs);
}

#[test]
fn sigterm_stops_every_child_gracefully_and_prints_the_summary() {
    let mut l = Launch::start(&[&mission("test-suite.toml")]);
    l.wait_hub();
    let pids: Vec<u32> = ["sim", "sampler", "vsi", "pid"]
        .iter()
        .map(|n| l.wait_started(n))
        .collect();
    std::thread::sleep(Duration::from_secs(2));
    let starts: Vec<(u32, u64)> = l
        .started()
        .iter()
        .map(|(_, pid)| (*pid, proc_stat(*pid).expect("child runs").0))
        .collect();
    assert_eq!(starts.len(), 5, "hub and four processes");
    l.signal("-TERM");
    let status = l.wait_exit(Duration::from_secs(30));
    let out = l.stdout_text();
    assert!(status.success(), "{}", l.dump());
    assert!(out.contains("ended: stopped by a signal"), "{out}");
    // Each stopped on SIGTERM by itself (a clean exit), none needed SIGKILL.
    for name in ["sim", "sampler", "vsi", "pid", "commhub"] {
        let row = out
            .lines()
            .find(|line| line.starts_with(name))
            .expect("row");
        assert!(row.ends_with("exited 0"), "{row}");
    }
    assert!(!out.contains("killing it"), "{out}");
    for (pid, start) in starts {
        assert!(
            !still_running(pid, start),
            "pid {pid} outlived the launcher"
        );
    }
    assert!(pids.iter().all(|p| *p > 0));
}

#[test]
fn bad_missions_name_file_line_and_key() {
    let dir = std::env::temp_dir().join(format!("oberon-suite-bad-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let path = dir.join("bad.toml");
    std::fs::write(
        &path,
        "[mission]\nname = \"bad\"\n\n[[process]]\nname = \"sim\"\nargs = [\"sim\"]\nrestart = \"always\"\n",
    )
    .expect("write");
    let out = std::process::Command::new(OBERON)
        .args([
            "launch",
            &path.display().to_string(),
            "--hub",
            "127.0.0.1:1",
        ])
        .output()
        .expect("run");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success());
    let want = format!("{}:7:11: key `process[0].restart`", path.display());
    assert!(err.contains(&want), "{err}");
    std::fs::write(
        &path,
        "[mission]\nname = \"bad\"\n\n[pid.helm]\nradius = -2.0\nhold = 1.0\n",
    )
    .expect("write");
    let out = std::process::Command::new(OBERON)
        .args([
            "sim",
            "--mission",
            &path.display().to_string(),
            "--hub",
            "127.0.0.1:1",
        ])
        .output()
        .expect("run");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success());
    assert!(
        err.contains(&format!(
            "{}:5:1: key `pid.helm.radius`: must be a positive distance",
            path.display()
        )),
        "{err}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn only_starts_one_groups_share_of_the_mission() {
    // The pool trial's processes are in groups "vehicle" and "logging".
    let logs = std::env::temp_dir().join(format!("oberon-suite-only-{}", std::process::id()));
    let logs_arg = logs.display().to_string();
    let mut l = Launch::start(&[
        "--only",
        "logging",
        "--duration",
        "2",
        "--log-dir",
        &logs_arg,
    ]);
    let status = l.wait_exit(Duration::from_secs(60));
    let out = l.stdout_text();
    assert!(status.success(), "{}", l.dump());
    assert!(out.lines().any(|line| line.starts_with("logger")), "{out}");
    for vehicle in ["sim", "sampler", "pid", "sonar", "gpf"] {
        assert!(
            !out.lines().any(|line| line.starts_with(vehicle)),
            "{vehicle} belongs to another machine:\n{out}"
        );
    }
    let _ = std::fs::remove_dir_all(&logs);

    let mut bad = Launch::start(&["--only", "nowhere"]);
    assert!(!bad.wait_exit(Duration::from_secs(30)).success());
    assert!(bad.dump().contains("no process"), "{}", bad.dump());
}
