//! End to end in the library: a simulated SeaKing scan of the thesis's pool
//! through principal returns and point landmark extraction.

mod common;

use common::{nearest, pool_with_ring, scan};
use oberon_sonar::synth::Pose;

/// From the centre of the ring every corner is beyond 20 m: only the six
/// targets are point-like. In a full turn each must be extracted exactly
/// once and project (with the true pose) within 0.5 m of where it is.
#[test]
fn one_turn_from_inside_the_ring_sees_each_target_once() {
    let world = pool_with_ring(25.0, 10.0, 6.0);
    let targets: Vec<(f64, f64)> = world.targets.iter().map(|t| (t.x, t.y)).collect();
    for (seed, pose) in [
        (
            1,
            Pose {
                x: 24.0,
                y: 9.0,
                psi: 0.3,
            },
        ),
        (
            2,
            Pose {
                x: 26.0,
                y: 10.5,
                psi: -2.0,
            },
        ),
        (
            3,
            Pose {
                x: 25.0,
                y: 10.0,
                psi: 1.0,
            },
        ),
    ] {
        let r = scan(&world, &pose, seed, 2);
        let mut seen = vec![0; targets.len()];
        for o in &r.in_turn(1) {
            let p = o.project_from(pose.x, pose.y);
            let (i, d) = nearest(&targets, p);
            assert!(
                d < 0.5,
                "seed {seed}: landmark {o:?} projects to {p:?}, {d:.2} m from target {i}"
            );
            seen[i] += 1;
        }
        assert_eq!(seen, vec![1; 6], "seed {seed}: {:#?}", r.landmarks);
        assert!(r.principal_returns > 0 && r.principal_returns < r.pings);
    }
}

/// Near a corner the corner is a genuine point reflector (thesis 6.2.1:
/// returns "only for angles of incidence close to zero or near corners"), so
/// a landmark there is allowed; nothing else may appear, and every target
/// within range must be seen once per turn unless a nearer target hides
/// part of it (a partly hidden target cannot be measured without bias, and
/// thesis 6.2.2 asks for spatially distinct landmarks).
#[test]
fn from_near_a_corner_only_targets_and_corners_are_landmarks() {
    let world = pool_with_ring(14.0, 9.0, 5.0);
    let targets: Vec<(f64, f64)> = world.targets.iter().map(|t| (t.x, t.y)).collect();
    let corners = world.corners().to_vec();
    let pose = Pose {
        x: 6.0,
        y: 4.0,
        psi: 0.1,
    };
    for seed in 10..13 {
        let r = scan(&world, &pose, seed, 2);
        let mut seen = vec![0; targets.len()];
        for o in &r.in_turn(1) {
            let p = o.project_from(pose.x, pose.y);
            let (i, d) = nearest(&targets, p);
            if d < 0.5 {
                seen[i] += 1;
                continue;
            }
            let (_, dc) = nearest(&corners, p);
            assert!(dc < 0.75, "seed {seed}: spurious landmark {o:?} at {p:?}");
        }
        for (i, t) in targets.iter().enumerate() {
            let range = (t.0 - pose.x).hypot(t.1 - pose.y);
            if range < 19.0 && !partly_hidden(&targets, i, &pose) {
                assert_eq!(
                    seen[i], 1,
                    "seed {seed}: target {i} at {range:.1} m seen {} times",
                    seen[i]
                );
            }
        }
    }
}

/// Every later turn sees every target once again, and nothing else appears,
/// even in the warm-up turn.
#[test]
fn each_turn_sees_each_target_again() {
    let world = pool_with_ring(25.0, 10.0, 6.0);
    let targets: Vec<(f64, f64)> = world.targets.iter().map(|t| (t.x, t.y)).collect();
    let pose = Pose {
        x: 25.5,
        y: 9.5,
        psi: 0.0,
    };
    let r = scan(&world, &pose, 7, 4);
    for o in &r.landmarks {
        let (_, d) = nearest(&targets, o.project_from(pose.x, pose.y));
        assert!(d < 0.5, "{o:?}");
    }
    for k in 1..4 {
        let mut seen = vec![0; targets.len()];
        for o in &r.in_turn(k) {
            seen[nearest(&targets, o.project_from(pose.x, pose.y)).0] += 1;
        }
        assert_eq!(seen, vec![1; 6], "turn {k}");
    }
}

/// Is a nearer target within a few beam widths of target `i`'s bearing?
fn partly_hidden(targets: &[(f64, f64)], i: usize, pose: &Pose) -> bool {
    let polar = |t: &(f64, f64)| {
        (
            (t.0 - pose.x).hypot(t.1 - pose.y),
            (t.1 - pose.y).atan2(t.0 - pose.x),
        )
    };
    let (r, b) = polar(&targets[i]);
    targets.iter().enumerate().any(|(j, t)| {
        let (rj, bj) = polar(t);
        j != i && rj < r && oberon_protocol::units::wrap_pi(bj - b).abs() < 8f64.to_radians()
    })
}
