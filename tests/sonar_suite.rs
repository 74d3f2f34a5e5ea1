//! End to end in the suite: the sonar's point landmarks, projected with the
//! true pose, fall on real point reflectors (issue 4's acceptance check).
//! The pool's corners are real point reflectors too (a corner returns like
//! a post, thesis 6.2.2); they count as reflectors, but not as targets.

#[path = "suite_support/mod.rs"]
mod suite_support;

use std::time::{Duration, Instant};

use oberon_protocol::payloads::{SimTruth, SimWorld, LANDMARK_OBS, SIM_TRUTH, SIM_WORLD};
use oberon_protocol::{Comms, Options};
use suite_support::{mission, Launch};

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
    let mut observations = comms.subscribe(&LANDMARK_OBS).from("sonar");
    truths.ready().await;
    worlds.ready().await;
    observations.ready().await;
    let world: SimWorld = tokio::time::timeout(Duration::from_secs(10), worlds.recv())
        .await
        .expect("SIM_WORLD within 10 s")
        .expect("open")
        .expect("typed")
        .value;
    assert_eq!(world.landmarks.len(), 6);

    // Four full scans (3 s each) after the first observation.
    let mut truth: Option<SimTruth> = None;
    let mut errors = Vec::new();
    let mut labels = std::collections::BTreeSet::new();
    let end = Instant::now() + Duration::from_secs(12);
    while Instant::now() < end && errors.len() < 400 {
        tokio::select! {
            t = truths.recv() => truth = Some(t.expect("open").expect("typed").value),
            o = observations.recv() => {
                let o = o.expect("open").expect("typed").value;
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
}
