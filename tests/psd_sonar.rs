//! The PSD's sonar view draws each target once (issue 14): the suite flies
//! its waypoints with the sim sonar, and over several turns of the head
//! every set of landmarks the PSD sends its browsers to draw holds at most
//! one mark per pool target (the sim sonar labels each with the target it
//! came from). Landmarks of two turns, drawn in the vehicle frame without
//! motion correction, would show a moving vehicle's targets twice.

mod psd_support;
mod suite_support;

use std::collections::{BTreeMap, BTreeSet};
use std::time::Duration;

use psd_support::{ws_connect, ws_next, PsdUrl};
use serde_json::Value;
use suite_support::{mission, Launch};

/// The mission's `sonar.scan.scan_period_s` (the pool trial's default).
const SCAN_PERIOD_S: f64 = 3.0;
/// Turns of the head watched after the first landmark.
const TURNS: f64 = 4.0;

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn the_sonar_view_draws_one_mark_per_target() {
    let mut l = Launch::start(&[&mission("test-psd-sonar.toml"), "--duration", "120"]);
    l.wait_hub();
    let line = l.wait_line("the PSD's URL", Duration::from_secs(60), |l| {
        l.contains("psd | psd: open http://127.0.0.1:")
    });
    let psd = PsdUrl::parse(&line);
    let mut ws = ws_connect(&psd.ws(None)).await;

    let mut targets = 0usize;
    let mut first: Option<f64> = None;
    let mut sets = 0usize;
    let mut labels_seen = BTreeSet::new();
    let mut most_at_once = 0usize;
    let deadline = tokio::time::Instant::now() + Duration::from_secs(90);
    loop {
        assert!(
            tokio::time::Instant::now() < deadline,
            "no {TURNS} turns of landmarks in time: {sets} sets, labels {labels_seen:?}\n{}",
            l.dump()
        );
        let update = ws_next(&mut ws, "an update", |v| v["type"] == "update").await;
        if let Some(world) = update["world"]["landmarks"].as_array() {
            targets = world.len();
        }
        let now = update["now"].as_f64().unwrap_or(0.0);
        let Some(marks) = update["sonar"]["landmarks"].as_array() else {
            if first.is_some_and(|t0| now > t0 + TURNS * SCAN_PERIOD_S) {
                break;
            }
            continue;
        };
        if marks.is_empty() {
            continue;
        }
        first.get_or_insert(now);
        sets += 1;
        // One mark per labelled target in what the view is to draw.
        let mut per_label: BTreeMap<i64, Vec<&Value>> = BTreeMap::new();
        for m in marks {
            let label = m[3].as_f64().unwrap_or(-1.0) as i64;
            if label >= 0 {
                per_label.entry(label).or_default().push(m);
            }
        }
        for (label, ms) in &per_label {
            assert_eq!(
                ms.len(),
                1,
                "target {label} drawn {} times at t {now}: {ms:?}",
                ms.len()
            );
            labels_seen.insert(*label);
        }
        most_at_once = most_at_once.max(per_label.len());
        if first.is_some_and(|t0| now > t0 + TURNS * SCAN_PERIOD_S) {
            break;
        }
    }
    eprintln!("{sets} landmark sets; labels seen {labels_seen:?}; at most {most_at_once} at once; {targets} targets");
    assert!(targets >= 3, "the world has {targets} targets");
    assert!(
        most_at_once <= targets,
        "{most_at_once} labelled marks at once, {targets} targets"
    );
    // Not a vacuous pass: the view showed several targets, and changed
    // many times over the turns.
    assert!(
        labels_seen.len() >= 3 && most_at_once >= 2 && sets >= 10,
        "labels {labels_seen:?}, at most {most_at_once} at once, {sets} sets"
    );
}
