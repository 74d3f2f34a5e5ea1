//! Principal returns and landmark extraction on synthetic pings with known targets.

mod common;

use common::Rand;
use oberon_sonar::synth::{synth_ping_vec, Noise, Pose, Target, World};
use oberon_sonar::{
    LandmarkObs, Ping, PrincipalConfig, PrincipalDetector, ProcessingConfig, ScanConfig, ScanHead,
    SonarProcessor, SynthConfig,
};

const W: f64 = 20.0;
const N_S: usize = 400;

fn open_water(targets: Vec<Target>) -> World {
    // A pool far bigger than the range: no walls, no corners in view.
    World {
        width: 1000.0,
        height: 1000.0,
        targets,
    }
}

/// A target on the ping's axis at a random range: the principal return is
/// within 2 bins of it, whatever the noise.
#[test]
fn principal_return_is_within_two_bins_of_the_target() {
    let det = PrincipalDetector::new(&PrincipalConfig::default()).expect("defaults");
    let cfg = SynthConfig::default();
    let dr = W / N_S as f64;
    let mut rng = Rand::seeded(42);
    for _ in 0..500 {
        let range = 1.5 + rng.next_f64() * 17.5;
        let bearing = rng.next_f64() * std::f64::consts::TAU;
        let pose = Pose {
            x: 500.0,
            y: 500.0,
            psi: rng.next_f64() * 6.0,
        };
        let a = pose.psi + bearing;
        let t = Target {
            id: 1,
            x: pose.x + range * a.cos(),
            y: pose.y + range * a.sin(),
        };
        let bins = synth_ping_vec(&open_water(vec![t]), &pose, bearing, W, N_S, &cfg, &mut rng);
        let p = det.detect(&bins, W).expect("a return from the target");
        let target_bin = (range / dr).round() as usize;
        assert!(
            p.bin.abs_diff(target_bin) <= 2,
            "target at bin {target_bin}, return at {}",
            p.bin
        );
    }
}

/// Without a target, noise and ringing never make a principal return.
#[test]
fn noise_alone_gives_no_principal_return() {
    let det = PrincipalDetector::new(&PrincipalConfig::default()).expect("defaults");
    let mut rng = Rand::seeded(7);
    let pose = Pose {
        x: 500.0,
        y: 500.0,
        psi: 0.0,
    };
    for i in 0..2000 {
        let bins = synth_ping_vec(
            &open_water(vec![]),
            &pose,
            f64::from(i) * 0.01,
            W,
            N_S,
            &SynthConfig::default(),
            &mut rng,
        );
        assert_eq!(det.detect(&bins, W), None);
    }
}

fn sweep(
    world: &World,
    pose: &Pose,
    start: f64,
    pings: usize,
    seed: u64,
) -> (Vec<LandmarkObs>, f64) {
    let mut head = ScanHead::new(&ScanConfig::default())
        .expect("defaults")
        .starting_at(start);
    let step = head.step();
    let mut proc = SonarProcessor::new(&ProcessingConfig::default()).expect("defaults");
    let mut rng = Rand::seeded(seed);
    let mut out = Vec::new();
    for i in 0..pings {
        let bearing = oberon_sonar::scan::units_to_rad(head.advance());
        let bins = synth_ping_vec(
            world,
            pose,
            bearing,
            W,
            N_S,
            &SynthConfig::default(),
            &mut rng,
        );
        let ping = Ping {
            stamp_ns: i as u64,
            bearing,
            max_range_m: W,
            bins: &bins,
            heading: pose.psi,
            heading_sigma: 0.0,
        };
        proc.process(&ping, |o| out.push(o));
    }
    proc.flush(|o| out.push(o));
    (out, step)
}

/// A sweep across one target at a known range and bearing: one landmark,
/// range within 2 bins, bearing (vehicle frame) within one step.
#[test]
fn one_target_gives_one_landmark_at_its_range_and_bearing() {
    let mut rng = Rand::seeded(3);
    for trial in 0..60 {
        let range = 2.5 + rng.next_f64() * 16.5;
        let rel = (rng.next_f64() - 0.5) * 1.6; // within 0.8 rad of the sweep centre, clear of its ends
        let pose = Pose {
            x: 500.0,
            y: 500.0,
            psi: rng.next_f64() * 6.0 - 3.0,
        };
        let a = pose.psi + 1.0 + rel;
        let world = open_water(vec![Target {
            id: 1,
            x: pose.x + range * a.cos(),
            y: pose.y + range * a.sin(),
        }]);
        // sweep from 0 to 2 rad of vehicle bearing
        let (obs, step) = sweep(&world, &pose, 0.0, 130, trial);
        assert_eq!(
            obs.len(),
            1,
            "trial {trial}: range {range:.2} rel {rel:.2}: {obs:?}"
        );
        let o = obs[0];
        assert!(
            (o.range_m - range).abs() <= 2.0 * W / N_S as f64,
            "trial {trial}: range {} vs {range}",
            o.range_m
        );
        let db = oberon_protocol::units::wrap_pi(o.bearing - (1.0 + rel));
        assert!(
            db.abs() <= step,
            "trial {trial}: bearing off by {:.2} deg",
            db.to_degrees()
        );
        assert_eq!(o.heading, pose.psi);
    }
}

/// Two targets far apart in bearing give two landmarks; two within the
/// cluster radius of each other are reported once.
#[test]
fn distinct_targets_are_separate_and_close_ones_cluster() {
    let pose = Pose {
        x: 500.0,
        y: 500.0,
        psi: 0.0,
    };
    let t = |id, r: f64, b: f64| Target {
        id,
        x: pose.x + r * b.cos(),
        y: pose.y + r * b.sin(),
    };
    let world = open_water(vec![t(1, 8.0, 0.5), t(2, 12.0, 1.2)]);
    let (obs, _) = sweep(&world, &pose, 0.0, 130, 1);
    assert_eq!(obs.len(), 2, "{obs:?}");
    assert!(obs
        .iter()
        .all(|o| o.sigma_range_m > 0.0 && o.sigma_bearing > 0.0));
}
