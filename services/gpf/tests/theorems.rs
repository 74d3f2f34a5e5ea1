//! The thesis's RMF and GPF results as properties (chapters 3 and 4).

mod common;

use nalgebra::{DMatrix, Matrix2, Vector2};
use oberon_gpf::absolute::{AbsoluteMap, Seed, Traversal};
use oberon_gpf::constraints::{external_rows, form_loops, loop_rows, ExternalConstraint, LoopRule};
use oberon_gpf::projection::{project, ConstrainedMap, DEFAULT_RANK_TOL};
use oberon_gpf::{
    acrm_observation, AcrmObservation, AcrmPairer, MapNetwork, PairingPolicy, PairingRule,
    RelativeState, Rmf, SchedulePolicy, Scheduler, VlmObservation,
};
use proptest::prelude::*;

fn constrain(states: &[RelativeState], rule: LoopRule) -> ConstrainedMap {
    let (loops, counts) = form_loops(states, rule);
    project(
        states.to_vec(),
        &loop_rows(&loops),
        counts,
        DEFAULT_RANK_TOL,
    )
    .expect("projection")
}

fn vlm(t: f64, range: f64, bearing: f64, heading: f64) -> VlmObservation {
    VlmObservation {
        t,
        range,
        bearing,
        sigma_range: 0.05,
        sigma_bearing: 0.01,
        heading,
        sigma_heading: 0.02,
        heading_stamp: t,
        label: None,
    }
}

fn acrm(i: u32, j: u32, z: Vector2<f64>, r: Matrix2<f64>) -> AcrmObservation {
    AcrmObservation {
        i,
        j,
        z_r: z,
        R_r: r,
        t: 0.0,
    }
}

/// Sum of the signed constrained states around every loop of `rule`.
fn max_loop_sum(cm: &ConstrainedMap, rule: LoopRule) -> f64 {
    let (loops, _) = form_loops(&cm.states, rule);
    loops
        .iter()
        .map(|l| {
            l.terms
                .iter()
                .map(|&(k, s)| cm.p_rc[k] * s)
                .sum::<Vector2<f64>>()
                .norm()
        })
        .fold(0.0, f64::max)
}

/// Random connected network: a random spanning tree plus extra random edges.
fn random_edges(seed: u64, n: u32, extra: usize) -> Vec<(u32, u32)> {
    use rand::{Rng, SeedableRng};
    let mut rng = rand::rngs::StdRng::seed_from_u64(seed);
    let mut e: Vec<(u32, u32)> = (1..n).map(|j| (rng.gen_range(0..j), j)).collect();
    for _ in 0..extra {
        let a = rng.gen_range(0..n);
        let b = rng.gen_range(0..n);
        let (a, b) = (a.min(b), a.max(b));
        if a != b && !e.contains(&(a, b)) {
            e.push((a, b));
        }
    }
    e
}

#[test]
fn acrm_observation_is_the_landmark_difference() {
    // vehicle at (1, 2) heading 0.3; landmarks at (5, 4) and (-2, 7)
    let v = Vector2::new(1.0, 2.0);
    let psi = 0.3;
    let pi = Vector2::new(5.0, 4.0);
    let pj = Vector2::new(-2.0, 7.0);
    let ob = |p: Vector2<f64>| {
        let d = p - v;
        vlm(1.0, d.norm(), d.y.atan2(d.x) - psi, psi)
    };
    let z = acrm_observation(3, &ob(pi), 9, &ob(pj)).expect("acrm");
    assert!((z.z_r - (pj - pi)).norm() < 1e-12);
    assert!(z.R_r.cholesky().is_some(), "R_r must be positive definite");
    // sharing one heading sample correlates the bearings: the shared-heading
    // covariance differs from the one with independent heading samples
    let mut oj = ob(pj);
    oj.heading_stamp = 2.0;
    let z2 = acrm_observation(3, &ob(pi), 9, &oj).expect("acrm");
    assert!((z.R_r - z2.R_r).norm() > 1e-6);
    assert!(acrm_observation(3, &ob(pi), 3, &ob(pj)).is_err());
}

#[test]
fn pairing_rule_simultaneous_still_and_moved() {
    let mut p = AcrmPairer::new(PairingRule::default());
    let mut out = Vec::new();
    // simultaneous: paired
    p.push(1, vlm(1.0, 5.0, 0.1, 0.0), &mut out).expect("push");
    p.push(2, vlm(1.0, 6.0, 0.5, 0.0), &mut out).expect("push");
    assert_eq!(out.len(), 1);
    // disjoint: a third simultaneous one waits for a partner of its own
    p.push(3, vlm(1.0, 7.0, 0.9, 0.0), &mut out).expect("push");
    assert_eq!(out.len(), 1);
    // held still: a later observation pairs with it
    p.push(4, vlm(5.0, 4.0, -0.5, 0.0), &mut out).expect("push");
    assert_eq!(out.len(), 2);
    assert_eq!((out[1].i, out[1].j), (3, 4));
    // after a move nothing from before pairs
    p.push(5, vlm(6.0, 4.0, -0.9, 0.0), &mut out).expect("push");
    p.note_motion(7.0);
    p.push(6, vlm(8.0, 4.0, 1.5, 0.0), &mut out).expect("push");
    assert_eq!(
        out.len(),
        2,
        "observations across a move must not be paired"
    );
    // without still windows only simultaneous observations pair
    let mut q = AcrmPairer::new(PairingRule {
        use_still_windows: false,
        ..PairingRule::default()
    });
    let mut o2 = Vec::new();
    q.push(1, vlm(1.0, 5.0, 0.1, 0.0), &mut o2).expect("push");
    q.push(2, vlm(2.0, 5.0, 0.3, 0.0), &mut o2).expect("push");
    assert!(o2.is_empty());
    // all pairs: a camera frame with 4 landmarks gives 6 pairs
    let mut a = AcrmPairer::new(PairingRule {
        policy: PairingPolicy::AllPairs,
        ..PairingRule::default()
    });
    let mut o3 = Vec::new();
    for k in 0..4 {
        a.push(k, vlm(1.0, 5.0 + k as f64, 0.2 * k as f64, 0.0), &mut o3)
            .expect("push");
    }
    assert_eq!(o3.len(), 6);
}

#[test]
fn rmf_update_touches_one_state_whatever_the_map_size() {
    for size in [1usize, 10, 3000] {
        let mut rmf = Rmf::new();
        for k in 0..size as u32 {
            rmf.update(&acrm(
                k,
                k + 1,
                Vector2::new(1.0, 0.0),
                Matrix2::identity() * 0.1,
            ))
            .expect("update");
        }
        let before: Vec<RelativeState> = rmf.states().to_vec();
        let touched = rmf.states_touched();
        let u = rmf
            .update(&acrm(
                0,
                1,
                Vector2::new(1.1, 0.1),
                Matrix2::identity() * 0.1,
            ))
            .expect("update");
        assert_eq!(rmf.states_touched() - touched, 1, "size {size}");
        let changed: Vec<usize> = rmf
            .states()
            .iter()
            .zip(&before)
            .enumerate()
            .filter(|(_, (a, b))| a != b)
            .map(|(k, _)| k)
            .collect();
        assert_eq!(
            changed,
            vec![u.state],
            "size {size}: only the observed state changes"
        );
        assert_eq!(rmf.states().len(), size, "storage is one block per state");
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// Theorem 4.1: det P_r(i,j) never rises on an update of that state.
    #[test]
    fn rmf_determinant_never_rises(seed in 0u64..10_000, n in 1usize..40) {
        use rand::SeedableRng;
        let mut rng = rand::rngs::StdRng::seed_from_u64(seed);
        let mut rmf = Rmf::new();
        let mut last = f64::INFINITY;
        for _ in 0..n {
            let r = common::spd(&mut rng, 0.001, 2.0);
            let z = Vector2::new(3.0, -1.0) + Vector2::new(rand::Rng::gen_range(&mut rng, -1.0..1.0), 0.2);
            // observe p_r(7,4) in the reverse orientation half the time
            let obs = if rand::Rng::gen_bool(&mut rng, 0.5) { acrm(4, 7, z, r) } else { acrm(7, 4, -z, r) };
            rmf.update(&obs).expect("update");
            let d = rmf.state(4, 7).expect("state").P_r.determinant();
            prop_assert!(d <= last * (1.0 + 1e-9), "det rose: {} -> {}", last, d);
            last = d;
        }
    }

    /// 4.8.2 and 3.3: after projection every loop sums to zero (below 1e-9).
    #[test]
    fn projection_closes_every_loop(seed in 0u64..10_000, n in 3u32..9, extra in 0usize..20) {
        let edges = random_edges(seed, n, extra);
        let (_, states) = common::relative_map(seed, n as usize, &edges);
        for rule in [LoopRule::Triangles, LoopRule::CycleBasis] {
            let cm = constrain(&states, rule);
            prop_assert!(cm.max_residual < 1e-9, "{:?}: residual {}", rule, cm.max_residual);
            prop_assert!(max_loop_sum(&cm, LoopRule::Triangles) < 1e-9);
        }
        // the cycle basis closes every loop of the network, triangles or not
        let cm = constrain(&states, LoopRule::CycleBasis);
        prop_assert!(max_loop_sum(&cm, LoopRule::CycleBasis) < 1e-9);
    }

    /// 4.8.3 (eq. 4.39-4.40): projection never increases a variance or a block
    /// determinant; 4.8.4 (eq. 4.41): P_rc is singular when there is a loop.
    #[test]
    fn projection_never_increases_uncertainty(seed in 0u64..10_000, n in 3u32..9, extra in 1usize..20) {
        let edges = random_edges(seed, n, extra);
        let (_, states) = common::relative_map(seed, n as usize, &edges);
        let cm = constrain(&states, LoopRule::CycleBasis);
        for (k, s) in states.iter().enumerate() {
            let b = cm.P_rc_block(k, k);
            prop_assert!(b[(0, 0)] <= s.P_r[(0, 0)] * (1.0 + 1e-9) + 1e-15);
            prop_assert!(b[(1, 1)] <= s.P_r[(1, 1)] * (1.0 + 1e-9) + 1e-15);
            prop_assert!(b.determinant() <= s.P_r.determinant() * (1.0 + 1e-9) + 1e-15);
        }
        if cm.counts.loops_used > 0 {
            let eig = cm.P_rc.clone().symmetric_eigen().eigenvalues;
            let max = eig.iter().cloned().fold(0.0, f64::max);
            let zeros = eig.iter().filter(|&&e| e.abs() < 1e-9 * max).count();
            prop_assert_eq!(zeros, cm.counts.rank, "P_rc loses one dimension per independent row");
            let min = eig.iter().cloned().fold(f64::INFINITY, f64::min);
            prop_assert!(min > -1e-9 * max, "P_rc must stay psd");
        }
    }

    /// Triangles and the cycle basis give the same constrained map on complete networks.
    #[test]
    fn triangles_and_cycle_basis_agree(seed in 0u64..10_000, n in 3u32..8) {
        let (_, states) = common::relative_map(seed, n as usize, &common::complete(n));
        let a = constrain(&states, LoopRule::Triangles);
        let b = constrain(&states, LoopRule::CycleBasis);
        prop_assert_eq!(a.counts.rank, b.counts.rank);
        for k in 0..states.len() {
            prop_assert!((a.p_rc[k] - b.p_rc[k]).norm() < 1e-8);
        }
        prop_assert!((&a.P_rc - &b.P_rc).amax() < 1e-9 * b.P_rc.amax().max(1.0));
    }

    /// 4.8.5: absolute positions and covariances from the constrained map do not
    /// depend on the path (breadth-first against depth-first trees).
    #[test]
    fn absolute_map_is_path_independent(seed in 0u64..10_000, n in 3u32..9, extra in 1usize..20) {
        let edges = random_edges(seed, n, extra);
        let (_, states) = common::relative_map(seed, n as usize, &edges);
        let cm = constrain(&states, LoopRule::CycleBasis);
        let sd = Seed { landmark: 0, p: Vector2::new(1.0, 2.0), P: Matrix2::identity() * 0.3 };
        let a = AbsoluteMap::from_constrained(&cm, &sd, Traversal::BreadthFirst).expect("bfs");
        let b = AbsoluteMap::from_constrained(&cm, &sd, Traversal::DepthFirst).expect("dfs");
        prop_assert_eq!(a.landmarks.len(), n as usize);
        for la in &a.landmarks {
            let (pb, cb) = b.get(la.id).expect("landmark");
            let (pa, ca) = a.get(la.id).expect("landmark");
            prop_assert!((pa - pb).norm() < 1e-9);
            prop_assert!((ca - cb).amax() < 1e-9);
            // 4.42: nothing is known better than the seed
            prop_assert!(ca.determinant() >= sd.P.determinant() * (1.0 - 1e-9));
        }
    }
}

#[test]
fn six_landmark_triangles_are_dependent() {
    let (_, states) = common::relative_map(7, 6, &common::complete(6));
    let (loops, counts) = form_loops(&states, LoopRule::Triangles);
    assert_eq!(loops.len(), 20);
    assert_eq!(counts.possible_triangles, 20);
    let cm = constrain(&states, LoopRule::Triangles);
    assert_eq!(cm.counts.rows, 40);
    assert_eq!(cm.counts.rank, 20, "40 rows of rank 20");
    let (basis, _) = form_loops(&states, LoopRule::CycleBasis);
    assert_eq!(basis.len(), 15 - 6 + 1);
}

#[test]
fn cycle_basis_has_e_minus_v_plus_c_loops() {
    // two components: a 4-cycle without chords and a triangle with a tail
    let edges = [
        (0, 1),
        (1, 2),
        (2, 3),
        (3, 0),
        (10, 11),
        (11, 12),
        (12, 10),
        (12, 13),
    ];
    let net = MapNetwork::from_edges(edges);
    assert_eq!(net.component_count(), 2);
    let loops = net.fundamental_cycles();
    assert_eq!(loops.len(), edges.len() - net.vertex_count() + 2);
    // the 4-cycle has no triangle: the thesis's rule leaves it unconstrained
    let (_, states) = common::relative_map(3, 14, &edges);
    let (tri, _) = form_loops(&states, LoopRule::Triangles);
    assert_eq!(tri.len(), 1);
    let cm = constrain(&states, LoopRule::CycleBasis);
    assert_eq!(cm.counts.rank, 4);
    assert!(max_loop_sum(&cm, LoopRule::CycleBasis) < 1e-9);
}

#[test]
fn external_constraints_are_applied() {
    let (lm, states) = common::relative_map(11, 3, &[(0, 1), (1, 2), (0, 2)]);
    let truth12 = lm[2] - lm[1];
    let ext = [ExternalConstraint::KnownRelative {
        i: 1,
        j: 2,
        x: truth12.x,
        y: truth12.y,
    }];
    let (loops, mut counts) = form_loops(&states, LoopRule::CycleBasis);
    let mut rows = loop_rows(&loops);
    rows.extend(external_rows(&states, &ext).expect("rows"));
    counts.rows = rows.len();
    let cm = project(states.clone(), &rows, counts, DEFAULT_RANK_TOL).expect("projection");
    let (k, s) = cm.find(1, 2).expect("state");
    assert!(
        (cm.p_rc[k] * s - truth12).norm() < 1e-9,
        "eq. 4.49 met exactly"
    );
    assert!(
        cm.P_rc_block(k, k).amax() < 1e-9,
        "a known state has no uncertainty left"
    );
    // a known distance between 0 and 2 (no loop needed), linearised: first order
    let d = (lm[2] - lm[0]).norm();
    let ext = [ExternalConstraint::KnownDistance { i: 0, j: 2, d }];
    let rows = external_rows(&states, &ext).expect("rows");
    let (_, counts) = form_loops(&states, LoopRule::CycleBasis);
    let cm = project(states.clone(), &rows, counts, DEFAULT_RANK_TOL).expect("projection");
    let (k, s) = cm.find(0, 2).expect("state");
    let before = (states[k].p_r.norm() - d).abs();
    let after = ((cm.p_rc[k] * s).norm() - d).abs();
    assert!(
        after < before.max(1e-12) * 0.1 + 1e-9,
        "distance error {before} -> {after}"
    );
    // unknown landmark is an error, not a panic
    let bad = [ExternalConstraint::KnownDistance {
        i: 0,
        j: 99,
        d: 1.0,
    }];
    assert!(external_rows(&states, &bad).is_err());
}

#[test]
fn submap_projection_uses_only_its_states() {
    let mut rmf = Rmf::new();
    let (_, states) = common::relative_map(5, 6, &common::complete(6));
    for s in &states {
        rmf.update(&acrm(s.i, s.j, s.p_r, s.P_r)).expect("update");
    }
    let sub = [0u32, 1, 2, 3];
    let cm = oberon_gpf::projection::project_submap(
        &rmf,
        Some(&sub),
        LoopRule::Triangles,
        &[],
        DEFAULT_RANK_TOL,
    )
    .expect("projection");
    assert_eq!(cm.states.len(), 6);
    assert_eq!(cm.counts.possible_triangles, 4);
    assert!(cm.max_residual < 1e-9);
    assert_eq!(cm.P_rc.nrows(), 12);
}

#[test]
fn scheduler_policies() {
    let mut s = Scheduler::new(SchedulePolicy::EveryObservations { n: 3 });
    s.observed();
    s.observed();
    assert!(!s.due(0.0));
    s.observed();
    assert!(s.due(0.0));
    s.done(0.0);
    assert!(!s.due(0.0));
    let mut s = Scheduler::new(SchedulePolicy::EverySeconds { seconds: 10.0 });
    s.done(0.0);
    s.observed();
    assert!(!s.due(5.0));
    assert!(s.due(10.0));
    let mut s = Scheduler::new(SchedulePolicy::OnRequest);
    for _ in 0..100 {
        s.observed();
    }
    assert!(!s.due(1e9));
    s.request();
    assert!(s.due(0.0));
}

#[test]
fn bad_inputs_are_errors() {
    let mut rmf = Rmf::new();
    assert!(rmf
        .update(&acrm(1, 1, Vector2::zeros(), Matrix2::identity()))
        .is_err());
    assert!(rmf
        .update(&acrm(
            1,
            2,
            Vector2::new(f64::NAN, 0.0),
            Matrix2::identity()
        ))
        .is_err());
    assert!(rmf
        .update(&acrm(1, 2, Vector2::zeros(), -Matrix2::identity()))
        .is_err());
    let mut o = vlm(0.0, -1.0, 0.0, 0.0);
    assert!(o.validate().is_err());
    o.range = 1.0;
    o.sigma_range = 0.0;
    assert!(o.validate().is_err());
    let _ = DMatrix::<f64>::zeros(1, 1);
}
