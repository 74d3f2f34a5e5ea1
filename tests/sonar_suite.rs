//! End to end in the suite: the sonar's point landmarks, projected with the
//! true pose, fall on real point reflectors, and every target is seen in
//! each full scan it is in range of (issue 4's acceptance checks).
//! The pool's corners are real point reflectors too (a corner returns like
//! a post, thesis 6.2.2); they count as reflectors, but not as targets.

#[path = "suite_support/mod.rs"]
mod suite_support;

use std::f64::consts::PI;
use std::time::{Duration, Instant};

use oberon_client::{Comms, Options};
use oberon_protocol::payloads::{
    LandmarkObs, SimTruth, SimWorld, LANDMARK_OBS, SIM_TRUTH, SIM_WORLD, SONAR_PING,
};
use oberon_sonar::synth::wall_hit;
use oberon_sonar::{Pose, SonarConfig, World};
use suite_support::{mission, Launch};

/// What the test saw, each with its header stamp (ns; every process runs on
/// this machine, so the stamps share one clock).
#[derive(Default)]
struct Record {
    truths: Vec<(u64, SimTruth)>,
    /// Head bearings of the pings, vehicle frame.
    pings: Vec<(u64, f64)>,
    observations: Vec<(u64, LandmarkObs)>,
}

impl Record {
    /// The truth nearest in time to `stamp` (SIM_TRUTH comes at 50 Hz).
    fn truth_at(&self, stamp: u64) -> Option<&SimTruth> {
        let i = self.truths.partition_point(|(s, _)| *s < stamp);
        [i.checked_sub(1), Some(i)]
            .into_iter()
            .flatten()
            .filter_map(|j| self.truths.get(j))
            .min_by_key(|(s, _)| s.abs_diff(stamp))
            .map(|(_, t)| t)
    }
}

fn wrap_pi(a: f64) -> f64 {
    (a + PI).rem_euclid(2.0 * PI) - PI
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn landmark_observations_fall_on_the_real_targets() {
    let mut launch = Launch::start(&[&mission("test-sonar.toml"), "--duration", "60"]);
    launch.wait_hub();
    launch.wait_started("sonar");
    let comms = Comms::connect(Options::new("checker", &launch.hub).queue(1 << 16, 1 << 28))
        .await
        .expect("connect");
    let mut truths = comms.subscribe(&SIM_TRUTH).from("sim");
    let mut worlds = comms.subscribe(&SIM_WORLD).from("sim");
    let mut pings = comms.subscribe(&SONAR_PING).from("sonar");
    let mut observations = comms.subscribe(&LANDMARK_OBS).from("sonar");
    truths.ready().await;
    worlds.ready().await;
    pings.ready().await;
    observations.ready().await;
    let world: SimWorld = tokio::time::timeout(Duration::from_secs(10), worlds.recv())
        .await
        .expect("SIM_WORLD within 10 s")
        .expect("open")
        .expect("typed")
        .value;
    assert_eq!(world.landmarks.len(), 6);

    // Five full scans (3 s each).
    let mut truth: Option<SimTruth> = None;
    let mut errors = Vec::new();
    let mut labels = std::collections::BTreeSet::new();
    let mut record = Record::default();
    let end = Instant::now() + Duration::from_secs(15);
    while Instant::now() < end && errors.len() < 400 {
        tokio::select! {
            t = truths.recv() => {
                let t = t.expect("open").expect("typed");
                record.truths.push((t.header.stamp, t.value));
                truth = Some(t.value);
            }
            p = pings.recv() => {
                let p = p.expect("open").expect("typed");
                record.pings.push((p.header.stamp, p.value.bearing));
            }
            o = observations.recv() => {
                let o = o.expect("open").expect("typed");
                record.observations.push((o.header.stamp, o.value));
                let o = o.value;
                let Some(t) = truth else { continue };
                let a = t.psi + o.bearing;
                let (x, y) = (t.x + o.range * a.cos(), t.y + o.range * a.sin());
                let corners = [
                    (0.0, 0.0),
                    (world.pool_length, 0.0),
                    (world.pool_length, world.pool_width),
                    (0.0, world.pool_width),
                ];
                let nearest = world
                    .landmarks
                    .iter()
                    .map(|l| (l.x, l.y))
                    .chain(corners)
                    .map(|(px, py)| (px - x).hypot(py - y))
                    .fold(f64::INFINITY, f64::min);
                errors.push(nearest);
                if let Some(label) = o.label {
                    labels.insert(label);
                }
            }
            _ = tokio::time::sleep(Duration::from_secs(1)) => {}
        }
    }
    assert!(
        errors.len() >= 12,
        "too few landmark observations: {}",
        errors.len()
    );
    let good = errors.iter().filter(|&&e| e <= 0.5).count();
    let share = good as f64 / errors.len() as f64;
    eprintln!(
        "{good} of {} observations within 0.5 m of a reflector; targets labelled {labels:?}",
        errors.len()
    );
    assert!(
        share >= 0.9,
        "only {:.0}% within 0.5 m: {errors:?}",
        share * 100.0
    );
    // From near (10, 4) targets 3 and 4 are beyond the 20 m range and 5 sits
    // behind 6 on the same line of sight: 1, 2 and 6 are the visible ones.
    assert!(
        [1, 2, 6].iter().all(|id| labels.contains(id)),
        "targets seen: {labels:?}"
    );
    every_target_is_seen_in_each_full_scan_it_is_in_range_of(&world, &record);
}

/// "Every target is seen in each full scan it is in range of."
///
/// Full scan: the pings between two wraps of the head bearing through 0
/// (the partial scans before the first wrap and after the last are left
/// out). The sweep of a target in a scan: the pings of that scan whose
/// beam axis, turned into the world with the true heading at the ping's
/// time, passes within half a beam width (1.5 degrees) of the target. A
/// scan in which the vehicle's own turning carried the target past the
/// 0-bearing seam has no sweep, or two half ones, and is not checked
/// (counted and printed).
///
/// In range, at every ping of the sweep (from the true pose then):
/// - range between 2 m (past the 0.8 m blanking and the ringing) and
///   W - 1 m (the echo and the FIR need a few bins inside the ping);
/// - spatially distinct (thesis 6.2.2): no other reflector (target or pool
///   corner) within 10 degrees of bearing that is nearer than the target's
///   range + 1.5 m (it would hide or merge with the target, as 6 hides 5
///   from near (10, 4)), and no wall at near-normal incidence (under 18
///   degrees, where the tiles return, thesis 6.2.1) within 1.5 m behind it
///   (no steep edges to make a valley);
/// - the sweep ends at least 0.5 s before the recording does, so that the
///   observation (held for clustering for about 0.1 s) had time to come.
///
/// Seen: a LANDMARK_OBS stamped between the sweep's first ping and 0.5 s
/// after its last whose point, projected from the true pose at the sweep's
/// middle ping, lies within 1 m of the target.
fn every_target_is_seen_in_each_full_scan_it_is_in_range_of(world: &SimWorld, r: &Record) {
    let cfg = SonarConfig::default();
    let max_range = cfg.scan.max_range_m;
    let half_beam = (cfg.synth.beam_width_deg / 2.0).to_radians();
    let synth_world = World {
        width: world.pool_length,
        height: world.pool_width,
        targets: Vec::new(),
    };
    let corners = [
        (0.0, 0.0),
        (world.pool_length, 0.0),
        (world.pool_length, world.pool_width),
        (0.0, world.pool_width),
    ];
    let wraps: Vec<usize> = (1..r.pings.len())
        .filter(|&i| r.pings[i].1 < r.pings[i - 1].1)
        .collect();
    let last_stamp = r.pings.last().map(|p| p.0).unwrap_or(0);
    let mut checked = Vec::new();
    let mut missed = Vec::new();
    let mut skipped = Vec::new();
    for (scan, w) in wraps.windows(2).enumerate() {
        let scan_pings = &r.pings[w[0]..w[1]];
        for l in &world.landmarks {
            let mut sweep = Vec::new();
            let mut in_range = true;
            for &(stamp, bearing) in scan_pings {
                let Some(t) = r.truth_at(stamp) else { continue };
                let (dx, dy) = (l.x - t.x, l.y - t.y);
                let theta = dy.atan2(dx);
                if wrap_pi(theta - (t.psi + bearing)).abs() > half_beam {
                    continue;
                }
                sweep.push(stamp);
                let range = dx.hypot(dy);
                let hidden = world
                    .landmarks
                    .iter()
                    .filter(|o| o.id != l.id)
                    .map(|o| (o.x, o.y))
                    .chain(corners)
                    .any(|(ox, oy)| {
                        let (ex, ey) = (ox - t.x, oy - t.y);
                        wrap_pi(ey.atan2(ex) - theta).abs() < 10f64.to_radians()
                            && ex.hypot(ey) < range + 1.5
                    });
                let pose = Pose {
                    x: t.x,
                    y: t.y,
                    psi: t.psi,
                };
                let wall_behind = wall_hit(&synth_world, &pose, theta)
                    .is_some_and(|(d, inc)| inc < 18f64.to_radians() && d - range < 1.5);
                if !(2.0..=max_range - 1.0).contains(&range) || hidden || wall_behind {
                    in_range = false;
                }
            }
            let (Some(&first), Some(&last)) = (sweep.first(), sweep.last()) else {
                skipped.push((scan, l.id, "not swept in this scan"));
                continue;
            };
            if !in_range {
                skipped.push((scan, l.id, "out of range or not distinct"));
                continue;
            }
            if last + 500_000_000 > last_stamp {
                skipped.push((scan, l.id, "swept too near the end of the recording"));
                continue;
            }
            let mid = sweep[sweep.len() / 2];
            let Some(t) = r.truth_at(mid) else { continue };
            let seen = r.observations.iter().any(|(stamp, o)| {
                let a = t.psi + o.bearing;
                let (x, y) = (t.x + o.range * a.cos(), t.y + o.range * a.sin());
                *stamp >= first && *stamp <= last + 500_000_000 && (x - l.x).hypot(y - l.y) <= 1.0
            });
            let range = ((l.x - t.x).hypot(l.y - t.y) * 10.0).round() / 10.0;
            checked.push((scan, l.id, range, seen));
            if !seen {
                missed.push((scan, l.id, range));
            }
        }
    }
    eprintln!(
        "{} full scans; (scan, target, range m, seen) checked: {checked:?}; not checked: {skipped:?}",
        wraps.len().saturating_sub(1)
    );
    // Four full scans with targets 1 and 6 in range in each: at least 4
    // pairs, so that the check cannot pass on nothing.
    assert!(
        checked.len() >= 4,
        "only {} (scan, target) pairs in range to check: {checked:?}, skipped {skipped:?}",
        checked.len()
    );
    assert!(
        missed.is_empty(),
        "targets in range but not seen in a full scan (scan, target, range m): {missed:?}"
    );
}
