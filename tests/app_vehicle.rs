//! End to end: two behaviour defects of the vehicle processes (issue 14),
//! on real processes launched from a mission.
//! - Holding depth, the depth loop must not flip the vertical thruster at
//!   almost every command (its D term acted on 10 Hz noisy depth).
//! - A SIGKILLed sim restarted by the launcher resumes where the vehicle
//!   was, not at the mission start.

mod suite_support;

use std::time::Duration;

use oberon_client::{Comms, Options};
use oberon_protocol::payloads::{SIM_TRUTH, THRUSTER_CMD};
use suite_support::{kill, mission, Launch};

/// missions/test-fast.toml runs mission time at 4x.
const TIME_SCALE: f64 = 4.0;
/// Commands counted while holding depth (7 mission seconds at 20 Hz).
const COMMANDS: usize = 140;
/// Measured with this test: the unfiltered loop (d9ba653) made 61 sign
/// changes of the vertical command in 140 commands; with the derivative
/// low-passed (two stages, 0.8 s in all) 0, 0 and 2 in three runs. The
/// bound sits well below the first and clear of the second.
const MAX_SIGN_CHANGES: usize = 15;

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn holding_depth_does_not_flip_the_vertical_thruster() {
    let mut l = Launch::start(&[&mission("test-fast.toml")]);
    l.wait_vehicle();
    let comms = Comms::connect(Options::new("observer", &l.hub))
        .await
        .expect("connect");
    let mut commands = comms.subscribe(&THRUSTER_CMD).from("pid");
    commands.ready().await;

    let recorded = tokio::time::timeout(Duration::from_secs(60), async {
        let mut first_stamp = None;
        let mut vertical = Vec::new();
        while let Some(m) = commands.recv().await {
            let m = m.expect("THRUSTER_CMD decodes");
            let start = *first_stamp.get_or_insert(m.header.stamp);
            let mission_t = (m.header.stamp - start) as f64 * 1e-9 * TIME_SCALE;
            // The dive to 1 m takes about 10 mission seconds: count after
            // 20, when the depth is held.
            if mission_t > 20.0 {
                vertical.push(m.value.vertical);
                if vertical.len() == COMMANDS {
                    return vertical;
                }
            }
        }
        panic!("THRUSTER_CMD stream ended");
    })
    .await
    .unwrap_or_else(|_| panic!("timed out; output:\n{}", l.dump()));

    let flips = sign_changes(&recorded);
    eprintln!("{flips} sign changes of the vertical command in {COMMANDS} commands");
    assert!(
        flips <= MAX_SIGN_CHANGES,
        "{flips} sign changes in {COMMANDS} commands (bound {MAX_SIGN_CHANGES}): {recorded:?}"
    );
    // The loop still acts: it holds the vehicle against its buoyancy, not
    // with the thruster off.
    assert!(recorded.iter().any(|v| v.abs() > 1e-3), "{recorded:?}");
}

/// Sign changes between consecutive non-zero values.
fn sign_changes(values: &[f64]) -> usize {
    let signs: Vec<bool> = values
        .iter()
        .filter(|v| **v != 0.0)
        .map(|v| *v > 0.0)
        .collect();
    signs.windows(2).filter(|w| w[0] != w[1]).count()
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_restarted_sim_resumes_where_the_vehicle_was() {
    let mut l = Launch::start(&[&mission("test-fast.toml")]);
    l.wait_hub();
    let sim = l.wait_started("sim");
    for name in ["sampler", "vsi", "pid"] {
        l.wait_started(name);
    }
    let comms = Comms::connect(Options::new("observer", &l.hub))
        .await
        .expect("connect");
    let mut truths = comms.subscribe(&SIM_TRUTH).from("sim");
    truths.ready().await;

    // Fly until the vehicle is well away from its start (5, 3).
    let before = tokio::time::timeout(Duration::from_secs(40), async {
        loop {
            let t = truths.recv().await.expect("SIM_TRUTH").expect("decodes");
            if (t.value.x - 5.0).hypot(t.value.y - 3.0) > 2.5 {
                return t;
            }
        }
    })
    .await
    .unwrap_or_else(|_| panic!("the vehicle did not move; output:\n{}", l.dump()));

    kill("-KILL", sim);
    l.wait_line("the restart notice", Duration::from_secs(20), |line| {
        line.contains("sim killed by SIGKILL; restarting")
    });
    let again = l.wait_started("sim");
    assert_ne!(again, sim);

    // The last truth of the killed sim, then the first of the new one: the
    // stamps tell them apart (the gap spans the kill and the restart).
    let mut last = before;
    let first = tokio::time::timeout(Duration::from_secs(20), async {
        loop {
            let t = truths.recv().await.expect("SIM_TRUTH").expect("decodes");
            let gap = seconds_between(last.header.stamp, t.header.stamp);
            if gap > 0.15 {
                return t;
            }
            last = t;
        }
    })
    .await
    .unwrap_or_else(|_| panic!("no SIM_TRUTH after the restart; output:\n{}", l.dump()));

    let gap = seconds_between(last.header.stamp, first.header.stamp) * TIME_SCALE;
    let jump = (first.value.x - last.value.x).hypot(first.value.y - last.value.y);
    // The vehicle's top speed is 0.54 m/s (2 x 20 N of thrust against the
    // sim's drag of 20 u + 100 u|u|); at most that over the mission time of
    // the gap, plus a margin for the step that stamps the first truth.
    let explained = 0.6 * gap + 0.1;
    eprintln!("a jump of {jump:.3} m over a gap of {gap:.2} mission seconds");
    assert!(
        jump <= explained,
        "the vehicle jumped {jump:.2} m from ({:.2}, {:.2}) to ({:.2}, {:.2}) over {gap:.2} \
         mission seconds (at most {explained:.2} m explained); output:\n{}",
        last.value.x,
        last.value.y,
        first.value.x,
        first.value.y,
        l.dump()
    );
    let dd = (first.value.depth - last.value.depth).abs();
    // Heave tops out at 0.3 m/s (25 N against 40 w + 150 w|w|).
    assert!(dd <= 0.3 * gap + 0.1, "depth jumped {dd:.2} m");
}

/// Wall seconds from stamp `a` to stamp `b` (negative if `b` is earlier).
fn seconds_between(a: u64, b: u64) -> f64 {
    (b as i128 - a as i128) as f64 * 1e-9
}
