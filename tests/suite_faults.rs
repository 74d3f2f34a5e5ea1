//! End to end: faults. A process killed with SIGKILL is restarted by the
//! launcher and the suite goes on; the launcher killed with SIGKILL leaves
//! no child running (the kernel kills them: PR_SET_PDEATHSIG).

mod suite_support;

use std::time::{Duration, Instant};

use oberon_client::{Comms, Options};
use oberon_protocol::payloads::{HEADING, PID_STATUS};
use suite_support::{kill, mission, proc_stat, still_running, Launch};

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_killed_process_is_restarted_and_the_suite_goes_on() {
    let mut l = Launch::start(&[&mission("test-suite.toml")]);
    l.wait_hub();
    let sampler = l.wait_started("sampler");
    let vsi = l.wait_started("vsi");
    l.wait_started("pid");
    let comms = Comms::connect(Options::new("observer", &l.hub))
        .await
        .expect("connect");
    let mut headings = comms.subscribe(&HEADING).from("sampler");
    let mut statuses = comms.subscribe(&PID_STATUS).from("pid");
    headings.ready().await;
    statuses.ready().await;
    tokio::time::timeout(Duration::from_secs(20), headings.recv())
        .await
        .expect("HEADING before the kill");

    kill("-KILL", sampler);
    let restarted = l.wait_line("the restart notice", Duration::from_secs(20), |line| {
        line.contains("sampler killed by SIGKILL; restarting")
    });
    assert!(restarted.contains("restart 1 of 5"), "{restarted}");
    let again = l.wait_started("sampler");
    assert_ne!(again, sampler);
    let after = Instant::now();

    // The new sampler publishes and the pid controls again (no stop reason).
    let resumed = tokio::time::timeout(Duration::from_secs(20), async {
        let mut fresh_heading = false;
        let mut controlling = false;
        loop {
            tokio::select! {
                Some(Ok(_)) = headings.recv() => fresh_heading |= after.elapsed() > Duration::from_millis(500),
                Some(Ok(s)) = statuses.recv() => controlling = fresh_heading && s.value.stopped.is_none(),
            }
            if fresh_heading && controlling {
                return;
            }
        }
    })
    .await;
    assert!(
        resumed.is_ok(),
        "the suite did not go on; output:\n{}",
        l.dump()
    );
    assert!(proc_stat(again).is_some(), "the new sampler runs");

    // With the VSI frozen the pid's data grows old: it stops the thrusters
    // and says why in PID_STATUS; once the VSI answers again it controls.
    kill("-STOP", vsi);
    let why = tokio::time::timeout(Duration::from_secs(20), async {
        loop {
            if let Some(Ok(s)) = statuses.recv().await {
                if let Some(why) = s.value.stopped {
                    assert_eq!(
                        (
                            s.value.output.port,
                            s.value.output.starboard,
                            s.value.output.vertical
                        ),
                        (0.0, 0.0, 0.0)
                    );
                    return why;
                }
            }
        }
    })
    .await
    .expect("PID_STATUS says why the thrusters stopped");
    assert!(why.starts_with("no VSI_REPLY from vsi for "), "{why}");
    kill("-CONT", vsi);
    tokio::time::timeout(Duration::from_secs(20), async {
        loop {
            if let Some(Ok(s)) = statuses.recv().await {
                if s.value.stopped.is_none() {
                    return;
                }
            }
        }
    })
    .await
    .expect("control resumes with the restarted vsi");
}

#[test]
fn a_sigkilled_launcher_leaves_no_child_running() {
    let mut l = Launch::start(&[&mission("test-suite.toml")]);
    l.wait_vehicle();
    let children: Vec<(String, u32, u64)> = l
        .started()
        .into_iter()
        .map(|(name, pid)| {
            let (start, state) =
                proc_stat(pid).unwrap_or_else(|| panic!("{name} (pid {pid}) runs"));
            assert_ne!(state, 'Z', "{name} is alive before the kill");
            (name, pid, start)
        })
        .collect();
    assert_eq!(children.len(), 5, "hub and four processes: {children:?}");
    l.signal("-KILL");
    let _ = l.child.wait();
    let deadline = Instant::now() + Duration::from_secs(10);
    loop {
        let alive: Vec<&(String, u32, u64)> = children
            .iter()
            .filter(|(_, pid, start)| still_running(*pid, *start))
            .collect();
        if alive.is_empty() {
            break;
        }
        assert!(
            Instant::now() < deadline,
            "still running after the launcher's SIGKILL: {alive:?}"
        );
        std::thread::sleep(Duration::from_millis(50));
    }
}

#[test]
fn a_child_that_ignores_sigterm_is_killed_after_the_stop_timeout() {
    let mut l = Launch::start(&[&mission("test-suite.toml")]);
    l.wait_hub();
    let sim = l.wait_started("sim");
    for name in ["sampler", "vsi", "pid"] {
        l.wait_started(name);
    }
    // Let every process install its signal handlers first.
    std::thread::sleep(Duration::from_secs(1));
    let start = proc_stat(sim).expect("sim runs").0;
    // A stopped process cannot act on SIGTERM: only SIGKILL ends it.
    kill("-STOP", sim);
    let asked = Instant::now();
    l.signal("-TERM");
    let status = l.wait_exit(Duration::from_secs(30));
    let out = l.stdout_text();
    assert!(status.success(), "{}", l.dump());
    assert!(
        out.contains(&format!(
            "sim (pid {sim}) did not stop within 2 s of SIGTERM: killing it"
        )),
        "{out}"
    );
    let row = out
        .lines()
        .find(|line| line.starts_with("sim "))
        .expect("sim row");
    assert!(row.ends_with("killed by SIGKILL"), "{row}");
    // The others stopped by themselves on SIGTERM.
    for name in ["sampler", "vsi", "pid", "commhub"] {
        let row = out
            .lines()
            .find(|line| line.starts_with(name))
            .expect("row");
        assert!(row.ends_with("exited 0"), "{row}");
    }
    assert!(
        asked.elapsed() >= Duration::from_secs(2),
        "it waited for the stop timeout"
    );
    assert!(!still_running(sim, start));
}
