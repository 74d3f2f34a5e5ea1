//! Shared fixtures for the integration tests.
#![allow(dead_code)]

use oberon_sonar::synth::{synth_ping, Noise, Pose, Target, World};
use oberon_sonar::{
    LandmarkObs, Ping, ProcessingConfig, ScanConfig, ScanHead, SonarProcessor, SynthConfig,
};
use rand::rngs::StdRng;
use rand::{RngCore, SeedableRng};

/// `rand` generators as the crate's noise source.
pub struct Rand(pub StdRng);

impl Rand {
    pub fn seeded(seed: u64) -> Self {
        Self(StdRng::seed_from_u64(seed))
    }
}

impl Noise for Rand {
    fn next_u64(&mut self) -> u64 {
        self.0.next_u64()
    }
}

/// The thesis's pool (50 m x 20 m) with six targets in a ring.
pub fn pool_with_ring(cx: f64, cy: f64, radius: f64) -> World {
    let targets = (0..6)
        .map(|i| {
            let a = f64::from(i) * std::f64::consts::TAU / 6.0 + 0.2;
            Target {
                id: i + 1,
                x: cx + radius * a.cos(),
                y: cy + radius * a.sin(),
            }
        })
        .collect();
    World {
        width: 50.0,
        height: 20.0,
        targets,
    }
}

pub struct ScanResult {
    pub landmarks: Vec<LandmarkObs>,
    pub principal_returns: usize,
    pub pings: usize,
    pub turn_ns: u64,
}

impl ScanResult {
    /// Landmarks observed during turn `k` (by their time stamp). Turn 0 is a
    /// warm-up: a landmark straddling the start bearing is only seen from
    /// turn 1 on, as on a head that has been scanning all along.
    pub fn in_turn(&self, k: u64) -> Vec<LandmarkObs> {
        let (t0, t1) = (k * self.turn_ns, (k + 1) * self.turn_ns);
        self.landmarks
            .iter()
            .copied()
            .filter(|o| o.stamp_ns >= t0 && o.stamp_ns < t1)
            .collect()
    }
}

/// Run `turns` full turns of the head (plus a little overlap so that a
/// landmark straddling the last turn's end is completed) from a fixed pose.
pub fn scan(world: &World, pose: &Pose, seed: u64, turns: u64) -> ScanResult {
    let scan_cfg = ScanConfig::default();
    let synth_cfg = SynthConfig::default();
    let mut head = ScanHead::new(&scan_cfg).expect("scan config");
    let mut proc = SonarProcessor::new(&ProcessingConfig::default()).expect("processing config");
    let mut rng = Rand::seeded(seed);
    let mut bins = vec![0u8; scan_cfg.bins];
    let overlap = (20.0f64.to_radians() / head.step()).ceil() as usize;
    let pings = head.pings_per_scan() * turns as usize + overlap;
    let dt_ns = (head.ping_interval_s() * 1e9).round() as u64;
    let mut landmarks = Vec::new();
    let mut principal_returns = 0;
    for i in 0..pings {
        let bearing = oberon_sonar::scan::units_to_rad(head.advance());
        synth_ping(
            world,
            pose,
            bearing,
            scan_cfg.max_range_m,
            &synth_cfg,
            &mut rng,
            &mut bins,
        );
        let ping = Ping {
            stamp_ns: i as u64 * dt_ns,
            bearing,
            max_range_m: scan_cfg.max_range_m,
            bins: &bins,
            heading: pose.psi,
            heading_sigma: 0.01,
        };
        if proc.process(&ping, |o| landmarks.push(o)).is_some() {
            principal_returns += 1;
        }
    }
    proc.flush(|o| landmarks.push(o));
    ScanResult {
        landmarks,
        principal_returns,
        pings,
        turn_ns: dt_ns * head.pings_per_scan() as u64,
    }
}

/// Index and distance of the nearest of `points` to `p`.
pub fn nearest(points: &[(f64, f64)], p: (f64, f64)) -> (usize, f64) {
    points
        .iter()
        .enumerate()
        .map(|(i, q)| (i, (q.0 - p.0).hypot(q.1 - p.1)))
        .fold((usize::MAX, f64::INFINITY), |best, c| {
            if c.1 < best.1 {
                c
            } else {
                best
            }
        })
}
