//! Issue 15's "Done when" on the dev set: the five robots of UTIAS MRCLAM dataset 6
//! (tests/data/mrclam6, Leung et al., IJRR 2011), each its own run, with the default
//! settings chosen from the input ([`oberon_gpf::defaults::config_for`], what `oberon
//! map run --input FILE` uses with no flags), at heading noise 0.5, 1 and 2 degrees.
//!
//! Heading: there is no compass; **heading = Vicon ground truth + N(0, sigma)**, range
//! and bearing sigmas 0.15 m / 0.05 rad, as the issue prescribes.
//!
//! Asserted on every robot: both filters map at least 14 of the 15 landmarks and no
//! landmark is more than 0.5 m off after rigid alignment. Over the five: the median of
//! the per-run mean landmark NEES lies in [0.5, 6] for both filters, and the textbook
//! baseline's median RMSE is within 10 % of the figure (0.086 m at 1 degree).
//!
//! The RMSE goal: each filter's median aligned RMSE at most the baseline's (about 0.9x
//! for both, docs/mapping.md).

use std::path::Path;

use oberon_gpf::baseline::run_and_score;
use oberon_gpf::defaults::config_for;
use oberon_gpf::mrclam;
use oberon_gpf::offline::{run_offline, Event};

const DATA: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../tests/data/mrclam6");

struct Run {
    gpf: (f64, f64, usize, f64), // aligned RMSE, largest aligned error, landmarks, NEES
    amf: (f64, f64, usize, f64),
    base: f64,
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn events(robot: usize, heading_deg: f64) -> Vec<Event> {
    mrclam::dev_set_events(Path::new(DATA), robot, heading_deg).expect("dataset")
}

fn run(robot: usize, heading_deg: f64) -> Run {
    let ev = events(robot, heading_deg);
    let r = run_offline(&ev, &config_for(&ev)).expect("run");
    let m = r.metrics.expect("truth");
    let pick = |e: &oberon_gpf::metrics::MapErrors| {
        (
            e.rmse_aligned.expect("rmse"),
            e.max_aligned.expect("max"),
            e.landmarks,
            e.nees_mean.expect("nees"),
        )
    };
    let (_, b) = run_and_score(&ev).expect("baseline");
    Run {
        gpf: pick(&m.gpf),
        amf: pick(&m.amf),
        base: b.rmse_aligned.expect("baseline rmse"),
    }
}

fn check(heading_deg: f64) {
    // two robots at a time: the machine has two cores
    let runs: Vec<Run> = std::thread::scope(|s| {
        let hs: Vec<_> = (1..=5)
            .map(|r| s.spawn(move || run(r, heading_deg)))
            .collect();
        hs.into_iter().map(|h| h.join().expect("thread")).collect()
    });
    for (k, r) in runs.iter().enumerate() {
        let who = format!("Robot{} at {heading_deg} deg", k + 1);
        for (name, f) in [("GPF", r.gpf), ("AMF", r.amf)] {
            assert!(f.2 >= 14, "{who}: {name} mapped only {} landmarks", f.2);
            assert!(
                f.1 <= 0.5,
                "{who}: {name} largest aligned error {:.3} m",
                f.1
            );
        }
    }
    let med = |f: &dyn Fn(&Run) -> f64| median(runs.iter().map(f).collect());
    let (gn, an) = (med(&|r| r.gpf.3), med(&|r| r.amf.3));
    assert!(
        (0.5..=6.0).contains(&gn),
        "{heading_deg} deg: GPF median NEES {gn:.2}"
    );
    assert!(
        (0.5..=6.0).contains(&an),
        "{heading_deg} deg: AMF median NEES {an:.2}"
    );
    let (g, a, b) = (med(&|r| r.gpf.0), med(&|r| r.amf.0), med(&|r| r.base));
    assert!(
        g <= b,
        "{heading_deg} deg: GPF median RMSE {g:.3} vs baseline {b:.3} (the issue's goal)"
    );
    assert!(
        a <= b,
        "{heading_deg} deg: AMF median RMSE {a:.3} vs baseline {b:.3} (the issue's goal)"
    );
    if heading_deg == 1.0 {
        assert!(
            (b / 0.086 - 1.0).abs() <= 0.1,
            "baseline median {b:.3} vs the issue's 0.086"
        );
    }
}

#[test]
fn dev_set_at_half_a_degree_of_heading_noise() {
    check(0.5);
}

#[test]
fn dev_set_at_one_degree_of_heading_noise() {
    check(1.0);
}

#[test]
fn dev_set_at_two_degrees_of_heading_noise() {
    check(2.0);
}

/// The GPF's network is connected through odometry bridges on every robot (the camera
/// never sees the two clusters together), and reports it.
#[test]
fn bridges_connect_the_two_clusters() {
    let ev = events(1, 1.0);
    let r = run_offline(&ev, &config_for(&ev)).expect("run");
    assert_eq!(r.gpf.components, 1, "components");
    assert!(r.stats.acrm_bridged > 0);
    let mut cfg = config_for(&ev);
    cfg.gpf.pairing.bridge = false;
    let r = run_offline(&ev, &cfg).expect("run");
    assert_eq!(
        r.gpf.components, 2,
        "without bridges the clusters stay apart"
    );
    assert!(r.gpf.landmarks.len() <= 8);
    // only the seed's component is placed; the other is reported, not guessed
    assert!(!r.gpf.unreachable.is_empty());
    assert!(r
        .gpf
        .landmarks
        .iter()
        .all(|l| !r.gpf.unreachable.contains(&l.id)));
}
