//! Synthetic worlds shared by the tests: random relative maps and a move-then-stop
//! vehicle observing point landmarks with a range-bearing sensor.
#![allow(dead_code)]

use nalgebra::{Matrix2, Vector2};
use oberon_gpf::offline::Event;
use oberon_gpf::RelativeState;
use rand::{Rng, SeedableRng};
use rand_distr::{Distribution, Normal};

/// A random SPD 2x2 matrix with eigenvalues in [lo, hi].
pub fn spd(rng: &mut impl Rng, lo: f64, hi: f64) -> Matrix2<f64> {
    let a: f64 = rng.gen_range(0.0..std::f64::consts::PI);
    let (s, c) = a.sin_cos();
    let r = Matrix2::new(c, -s, s, c);
    let d = Matrix2::new(rng.gen_range(lo..hi), 0.0, 0.0, rng.gen_range(lo..hi));
    r * d * r.transpose()
}

/// Random landmarks and a relative map over the given edges: true p_j - p_i plus noise
/// of the stated covariance.
pub fn relative_map(
    seed: u64,
    n_landmarks: usize,
    edges: &[(u32, u32)],
) -> (Vec<Vector2<f64>>, Vec<RelativeState>) {
    let mut rng = rand::rngs::StdRng::seed_from_u64(seed);
    let lm: Vec<Vector2<f64>> = (0..n_landmarks)
        .map(|_| Vector2::new(rng.gen_range(-20.0..20.0), rng.gen_range(-20.0..20.0)))
        .collect();
    let states = edges
        .iter()
        .map(|&(i, j)| {
            let p = spd(&mut rng, 0.01, 0.5);
            let l = p.cholesky().expect("spd").l();
            let n = Normal::new(0.0, 1.0).expect("normal");
            let e = l * Vector2::new(n.sample(&mut rng), n.sample(&mut rng));
            RelativeState {
                i,
                j,
                p_r: lm[j as usize] - lm[i as usize] + e,
                P_r: p,
                updates: 1,
            }
        })
        .collect();
    (lm, states)
}

/// All edges of the complete network on n landmarks.
pub fn complete(n: u32) -> Vec<(u32, u32)> {
    let mut e = Vec::new();
    for i in 0..n {
        for j in (i + 1)..n {
            e.push((i, j));
        }
    }
    e
}

/// A pool-like world: landmarks on a ring, a move-then-stop circuit, scans at stops.
pub struct Sim {
    pub landmarks: Vec<(u32, Vector2<f64>)>,
    pub events: Vec<Event>,
    pub start: Vector2<f64>,
}

/// Builds the event stream: at each of `stops` waypoints the vehicle holds still for
/// `scans` scans, each observing every landmark within `max_range` (noisy, one time
/// stamp per scan); between stops it moves at 0.5 m/s (odometry events).
pub fn pool_world(seed: u64, sigma_r: f64, sigma_b: f64, sigma_psi: f64, scans: usize) -> Sim {
    let mut rng = rand::rngs::StdRng::seed_from_u64(seed);
    let nr = Normal::new(0.0, 1.0).expect("normal");
    let centre = Vector2::new(25.0, 10.0);
    let landmarks: Vec<(u32, Vector2<f64>)> = (0..6)
        .map(|k| {
            let a = k as f64 * std::f64::consts::TAU / 6.0;
            (
                k as u32 + 1,
                centre + Vector2::new(8.0 * a.cos(), 6.0 * a.sin()),
            )
        })
        .collect();
    let start = Vector2::new(5.0, 3.0);
    let waypoints = [
        start,
        Vector2::new(12.0, 4.0),
        Vector2::new(20.0, 3.0),
        Vector2::new(30.0, 3.0),
        Vector2::new(38.0, 6.0),
        Vector2::new(40.0, 12.0),
        Vector2::new(34.0, 17.0),
        Vector2::new(25.0, 18.0),
        Vector2::new(16.0, 17.0),
        Vector2::new(10.0, 12.0),
        Vector2::new(12.0, 6.0),
    ];
    let mut ev = Vec::new();
    for (id, p) in &landmarks {
        ev.push(Event::LandmarkTruth {
            id: *id,
            x: p.x,
            y: p.y,
        });
    }
    let mut t = 0.0;
    let mut psi: f64 = 0.0;
    for (k, wp) in waypoints.iter().enumerate() {
        if k > 0 {
            let from = waypoints[k - 1];
            let d: Vector2<f64> = *wp - from;
            psi = d.y.atan2(d.x);
            let speed = 0.5;
            let dur = d.norm() / speed;
            let steps = (dur / 0.1).ceil() as usize;
            let dt = dur / steps as f64;
            for s in 0..steps {
                let p = from + d * (s as f64 / steps as f64);
                ev.push(Event::Truth {
                    t,
                    x: p.x,
                    y: p.y,
                    psi,
                });
                ev.push(Event::Heading {
                    t,
                    psi: psi + sigma_psi * nr.sample(&mut rng),
                    sigma: sigma_psi,
                });
                ev.push(Event::Odometry {
                    t,
                    v: speed,
                    w: 0.0,
                });
                t += dt;
            }
            ev.push(Event::Odometry { t, v: 0.0, w: 0.0 });
        }
        for _ in 0..scans {
            t += 1.0;
            ev.push(Event::Truth {
                t,
                x: wp.x,
                y: wp.y,
                psi,
            });
            ev.push(Event::Heading {
                t,
                psi: psi + sigma_psi * nr.sample(&mut rng),
                sigma: sigma_psi,
            });
            for (id, p) in &landmarks {
                let d: Vector2<f64> = p - wp;
                let r = d.norm();
                if r > 20.0 {
                    continue;
                }
                let b = oberon_gpf::observation::wrap_angle(d.y.atan2(d.x) - psi);
                ev.push(Event::Landmark {
                    t,
                    range: r + sigma_r * nr.sample(&mut rng),
                    bearing: b + sigma_b * nr.sample(&mut rng),
                    sigma_range: sigma_r,
                    sigma_bearing: sigma_b,
                    label: Some(*id),
                });
            }
            t += 1.0;
        }
    }
    Sim {
        landmarks,
        events: ev,
        start,
    }
}
