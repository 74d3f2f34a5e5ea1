//! Ping synthesis for the `sim` back end: a pure function of the world, the
//! vehicle pose, the head bearing and a noise source.
//!
//! The model follows what thesis 6.2 shows of real SeaKing pings in a pool:
//! transducer ringing in the first bins (Figure 6.1), about 4 bits of noise,
//! strong compact returns from the artificial targets, tiled walls that only
//! return near normal incidence or at corners (6.2.1, Figure 6.4), and
//! multipath echoes after the wall (Figure 6.2).
//!
//! Frames: world x, y in metres with the pool occupying [0, width] x
//! [0, height]; the vehicle heading psi and the head bearing are radians,
//! counter-clockwise from the world x axis and from the bow respectively.

use serde::{Deserialize, Serialize};

use crate::config::SynthConfig;
use oberon_protocol::units::wrap_pi;

/// Source of randomness. Kept to one method so that callers can plug in any
/// generator (the crate does not depend on `rand`).
pub trait Noise {
    fn next_u64(&mut self) -> u64;

    /// Uniform in [0, 1).
    fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// Uniform in 0..=max.
    fn below_or_eq(&mut self, max: u8) -> u8 {
        ((self.next_u64() >> 32) % (u64::from(max) + 1)) as u8
    }
}

/// SplitMix64: small, fast, good enough for noise, reproducible from a seed.
#[derive(Debug, Clone)]
pub struct SplitMix64 {
    state: u64,
}

impl SplitMix64 {
    pub fn new(seed: u64) -> Self {
        Self { state: seed }
    }
}

impl Noise for SplitMix64 {
    fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Target {
    pub id: u32,
    pub x: f64,
    pub y: f64,
}

/// The pool and its point targets (as SIM_WORLD carries them).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct World {
    pub width: f64,
    pub height: f64,
    pub targets: Vec<Target>,
}

impl World {
    pub fn corners(&self) -> [(f64, f64); 4] {
        [
            (0.0, 0.0),
            (self.width, 0.0),
            (self.width, self.height),
            (0.0, self.height),
        ]
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Pose {
    pub x: f64,
    pub y: f64,
    pub psi: f64,
}

/// Echo shape of a compact reflector, bins relative to its range: the echo
/// starts at the two-way travel time and lasts as long as the transmit
/// pulse (a few bins). Targets are treated as points at their centre.
const PULSE: [(isize, f64); 4] = [(0, 0.45), (1, 1.0), (2, 0.7), (3, 0.3)];
/// Multipath echoes are smeared over more bins.
const SMEAR: [(isize, f64); 7] = [
    (-2, 0.3),
    (-1, 0.6),
    (0, 0.9),
    (1, 1.0),
    (2, 0.8),
    (3, 0.5),
    (4, 0.25),
];
/// FWHM to Gaussian sigma.
const FWHM_TO_SIGMA: f64 = 2.354_820_045;

fn add_shape(bins: &mut [u8], center_bin: f64, amplitude: f64, shape: &[(isize, f64)]) {
    if !(center_bin.is_finite() && amplitude > 0.0) {
        return;
    }
    let c = center_bin.round() as isize;
    for &(off, w) in shape {
        let i = c + off;
        if i < 0 {
            continue;
        }
        if let Some(b) = bins.get_mut(i as usize) {
            let add = (amplitude * w).round().clamp(0.0, 255.0) as u8;
            *b = b.saturating_add(add);
        }
    }
}

/// Synthesise one ping into `bins` (N_s = `bins.len()`, bin n at range
/// n * max_range / N_s as in thesis 6.2). Allocation-free.
pub fn synth_ping<N: Noise + ?Sized>(
    world: &World,
    pose: &Pose,
    head_bearing: f64,
    max_range_m: f64,
    cfg: &SynthConfig,
    rng: &mut N,
    bins: &mut [u8],
) {
    let n_s = bins.len();
    if n_s == 0 || !(max_range_m.is_finite() && max_range_m > 0.0) {
        bins.fill(0);
        return;
    }
    let dr = max_range_m / n_s as f64;

    // Background: about 4 bits of noise, and rare impulsive spikes that the
    // FIR of 6.2.1 exists to reject.
    for b in bins.iter_mut() {
        *b = rng.below_or_eq(cfg.noise_max);
        if rng.next_f64() < cfg.spike_probability {
            *b = b.saturating_add(rng.below_or_eq(cfg.spike_max));
        }
    }

    // Ringing of the transducer after the transmit pulse: a phantom return
    // at zero range decaying to the noise floor over `ringing_m`.
    let ring_bins = (cfg.ringing_m / dr).ceil() as usize;
    for (i, b) in bins.iter_mut().take(ring_bins).enumerate() {
        let a = cfg.ringing_amplitude * (-3.0 * i as f64 / ring_bins.max(1) as f64).exp();
        *b = b.saturating_add(a.round().clamp(0.0, 255.0) as u8);
    }

    let phi = pose.psi + head_bearing;
    let sigma_beam = cfg.beam_width_deg.to_radians() / FWHM_TO_SIGMA;
    let point = |bins: &mut [u8], x: f64, y: f64, radius: f64, amplitude: f64| {
        let (dx, dy) = (x - pose.x, y - pose.y);
        let r = dx.hypot(dy);
        if !(r > 0.0 && r < max_range_m) {
            return;
        }
        // A target of finite radius is hit while any of it is in the beam.
        let half = (radius / r).min(1.0).asin();
        let off = (wrap_pi(dy.atan2(dx) - phi).abs() - half).max(0.0);
        let g = (-0.5 * (off / sigma_beam).powi(2)).exp();
        if g > 0.02 {
            add_shape(bins, r / dr, amplitude * g, &PULSE);
        }
    };
    for t in &world.targets {
        point(bins, t.x, t.y, cfg.target_radius_m, cfg.target_amplitude);
    }
    // Corners are retro-reflectors: bright from any angle.
    for (cx, cy) in world.corners() {
        point(bins, cx, cy, 0.0, cfg.corner_amplitude);
    }

    if let Some((d, incidence)) = wall_hit(world, pose, phi) {
        if d < max_range_m {
            // Smooth tiles reflect specularly: only near normal incidence
            // does energy come back.
            let sigma_w = cfg.wall_incidence_sigma_deg.to_radians();
            let a = cfg.wall_amplitude * (-0.5 * (incidence / sigma_w).powi(2)).exp();
            if a >= 1.0 {
                add_shape(bins, d / dr, a, &PULSE);
                // Hall of mirrors: the pulse comes back again from further
                // bounces, and reverberation fills the bins after the wall.
                let mut echo = a;
                for k in 2..=3 {
                    echo *= cfg.multipath_gain;
                    add_shape(bins, k as f64 * d / dr, echo, &SMEAR);
                }
                let first = ((d + 0.3) / dr).ceil() as usize;
                let reverb_max = (0.4 * a).clamp(0.0, 255.0) as u8;
                for b in bins.iter_mut().skip(first) {
                    if rng.next_f64() < cfg.reverb_probability {
                        *b = b.saturating_add(rng.below_or_eq(reverb_max));
                    }
                }
            }
        }
    }
}

/// First pool wall along direction `phi` from inside the pool: distance and
/// angle of incidence (0 = normal). None if the vehicle is not in the pool.
pub fn wall_hit(world: &World, pose: &Pose, phi: f64) -> Option<(f64, f64)> {
    let (w, h) = (world.width, world.height);
    if !(pose.x > 0.0 && pose.x < w && pose.y > 0.0 && pose.y < h) {
        return None;
    }
    let (c, s) = (phi.cos(), phi.sin());
    let mut best: Option<(f64, f64)> = None;
    let mut consider = |t: f64, cos_incidence: f64| {
        if t > 0.0 && best.is_none_or(|(bt, _)| t < bt) {
            best = Some((t, cos_incidence.clamp(0.0, 1.0).acos()));
        }
    };
    if c > 1e-12 {
        consider((w - pose.x) / c, c);
    } else if c < -1e-12 {
        consider(-pose.x / c, -c);
    }
    if s > 1e-12 {
        consider((h - pose.y) / s, s);
    } else if s < -1e-12 {
        consider(-pose.y / s, -s);
    }
    best
}

/// Convenience: synthesise into a new vector of `n_bins`.
pub fn synth_ping_vec<N: Noise + ?Sized>(
    world: &World,
    pose: &Pose,
    head_bearing: f64,
    max_range_m: f64,
    n_bins: usize,
    cfg: &SynthConfig,
    rng: &mut N,
) -> Vec<u8> {
    let mut bins = vec![0u8; n_bins];
    synth_ping(world, pose, head_bearing, max_range_m, cfg, rng, &mut bins);
    bins
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pool() -> World {
        World {
            width: 50.0,
            height: 20.0,
            targets: vec![Target {
                id: 1,
                x: 15.0,
                y: 10.0,
            }],
        }
    }

    #[test]
    fn target_on_axis_gives_a_strong_compact_return() {
        let pose = Pose {
            x: 10.0,
            y: 10.0,
            psi: 0.0,
        };
        let mut rng = SplitMix64::new(1);
        let bins = synth_ping_vec(
            &pool(),
            &pose,
            0.0,
            20.0,
            400,
            &SynthConfig::default(),
            &mut rng,
        );
        // 5 m at 0.05 m a bin: the echo starts at bin 100
        assert!(bins[101] >= 200, "{:?}", &bins[95..105]);
        assert!(bins[99] < 50 && bins[105] < 50);
        // ringing at the start
        assert!(bins[0] > 200 && bins[2] > 100);
    }

    #[test]
    fn walls_return_only_near_normal_incidence() {
        let world = World {
            targets: vec![],
            ..pool()
        };
        let pose = Pose {
            x: 10.0,
            y: 5.0,
            psi: 0.0,
        };
        let cfg = SynthConfig::default();
        let mut rng = SplitMix64::new(2);
        // straight down at the y = 0 wall, 5 m: bin 100, multipath at 10 m
        let normal = synth_ping_vec(
            &world,
            &pose,
            -std::f64::consts::FRAC_PI_2,
            20.0,
            400,
            &cfg,
            &mut rng,
        );
        assert!(normal[101] > 150);
        assert!(normal[200] > 60, "multipath after the wall");
        // 45 degrees off normal: nothing beyond noise after the ringing
        let oblique = synth_ping_vec(
            &world,
            &pose,
            -std::f64::consts::FRAC_PI_4,
            20.0,
            400,
            &cfg,
            &mut rng,
        );
        let loud = oblique[20..].iter().filter(|&&b| b > 100).count();
        assert_eq!(loud, 0);
    }

    #[test]
    fn same_seed_same_ping() {
        let pose = Pose {
            x: 10.0,
            y: 10.0,
            psi: 0.3,
        };
        let cfg = SynthConfig::default();
        let a = synth_ping_vec(
            &pool(),
            &pose,
            1.0,
            20.0,
            300,
            &cfg,
            &mut SplitMix64::new(9),
        );
        let b = synth_ping_vec(
            &pool(),
            &pose,
            1.0,
            20.0,
            300,
            &cfg,
            &mut SplitMix64::new(9),
        );
        assert_eq!(a, b);
    }
}
