//! AMF (EKF-SLAM) and data-association properties (thesis ch. 2, 2.7).

use nalgebra::{Matrix2, Vector2};
use oberon_gpf::{
    Amf, AmfConfig, AmfOutcome, Association, AssociationConfig, Associator, Candidate, LabelPolicy,
    VehicleModel, VlmObservation,
};
use rand::{Rng, SeedableRng};
use rand_distr::{Distribution, Normal};

fn observe(
    v: Vector2<f64>,
    psi: f64,
    p: Vector2<f64>,
    t: f64,
    noise: (f64, f64),
) -> VlmObservation {
    let d = p - v;
    VlmObservation {
        t,
        range: d.norm() + noise.0,
        bearing: d.y.atan2(d.x) - psi + noise.1,
        sigma_range: 0.1,
        sigma_bearing: 0.02,
        heading: psi,
        sigma_heading: 0.01,
        heading_stamp: t,
        label: None,
    }
}

fn min_eig_ratio(p: &nalgebra::DMatrix<f64>) -> (f64, f64) {
    let asym = (p - p.transpose()).amax();
    let e = p.clone().symmetric_eigen().eigenvalues;
    let max = e.iter().cloned().fold(0.0, f64::max);
    (asym, e.iter().cloned().fold(f64::INFINITY, f64::min) / max)
}

#[test]
fn p_stays_symmetric_psd_over_a_long_random_run() {
    for model in [VehicleModel::Position, VehicleModel::Pose] {
        let mut rng = rand::rngs::StdRng::seed_from_u64(42);
        let n = Normal::new(0.0, 1.0).expect("normal");
        let lms: Vec<Vector2<f64>> = (0..12)
            .map(|_| Vector2::new(rng.gen_range(-15.0..15.0), rng.gen_range(-15.0..15.0)))
            .collect();
        let cfg = AmfConfig {
            model,
            sigma0_psi: 0.01,
            gate_probability: 0.9999,
            ..AmfConfig::default()
        };
        let mut amf = Amf::new(cfg).expect("amf");
        let (mut v, mut psi) = (Vector2::new(0.0, 0.0), 0.0_f64);
        for step in 0..3000 {
            let t = step as f64 * 0.1;
            let (sp, w) = (rng.gen_range(0.0..1.0), rng.gen_range(-0.3..0.3));
            v += Vector2::new(psi.cos(), psi.sin()) * sp * 0.1;
            psi += w * 0.1;
            amf.predict_odometry(sp, w, 0.1, psi, 1e-4)
                .expect("predict");
            let k = rng.gen_range(0..lms.len());
            let o = observe(
                v,
                psi,
                lms[k],
                t,
                (0.1 * n.sample(&mut rng), 0.02 * n.sample(&mut rng)),
            );
            amf.observe(k as u32, &o).expect("observe");
            if step % 10 == 0 {
                amf.update_heading(psi + 0.01 * n.sample(&mut rng), 0.01)
                    .expect("heading");
            }
            if step % 500 == 0 {
                let (asym, ratio) = min_eig_ratio(amf.covariance());
                assert!(asym == 0.0, "{model:?}: P not symmetric ({asym})");
                assert!(ratio > -1e-12, "{model:?}: P not psd (min/max eig {ratio})");
            }
        }
        let (asym, ratio) = min_eig_ratio(amf.covariance());
        assert!(
            asym == 0.0 && ratio > -1e-12,
            "{model:?}: final P {asym} {ratio}"
        );
        assert_eq!(amf.landmark_ids().len(), 12);
    }
}

#[test]
fn landmark_determinants_never_rise_and_relative_errors_shrink_without_process_noise() {
    let mut rng = rand::rngs::StdRng::seed_from_u64(3);
    let n = Normal::new(0.0, 1.0).expect("normal");
    let lms = [
        Vector2::new(5.0, 1.0),
        Vector2::new(-3.0, 6.0),
        Vector2::new(2.0, -7.0),
    ];
    let mut amf = Amf::new(AmfConfig {
        gate_probability: 0.9999,
        ..AmfConfig::default()
    })
    .expect("amf");
    let v = Vector2::new(0.0, 0.0);
    let mut dets = [f64::INFINITY; 3];
    let mut rel_err = Vec::new();
    for step in 0..2000 {
        let k = step % 3;
        let o = observe(
            v,
            0.0,
            lms[k],
            step as f64,
            (0.1 * n.sample(&mut rng), 0.02 * n.sample(&mut rng)),
        );
        amf.observe(k as u32, &o).expect("observe");
        for (j, d) in dets.iter_mut().enumerate() {
            if let Some((_, c)) = amf.landmark(j as u32) {
                // Theorem 2.1
                assert!(
                    c.determinant() <= *d * (1.0 + 1e-9),
                    "det of landmark {j} rose"
                );
                *d = c.determinant();
            }
        }
        if step >= 3 && step % 100 == 2 {
            let (a, _) = amf.landmark(0).expect("l0");
            let (b, _) = amf.landmark(1).expect("l1");
            rel_err.push(((b - a) - (lms[1] - lms[0])).norm());
        }
    }
    // Theorem 2.2: with no process noise the relative error shrinks towards zero
    let first = rel_err[0];
    let last = *rel_err.last().expect("errors");
    assert!(
        last < 0.05 && last < first,
        "relative error {first} -> {last}"
    );
}

#[test]
fn nis_gate_rejects_an_outlier() {
    let mut amf = Amf::new(AmfConfig::default()).expect("amf");
    let v = Vector2::new(0.0, 0.0);
    let p = Vector2::new(6.0, 2.0);
    for k in 0..20 {
        amf.observe(1, &observe(v, 0.0, p, k as f64, (0.0, 0.0)))
            .expect("observe");
    }
    let before = amf.state().clone();
    let bad = observe(v, 0.0, p + Vector2::new(3.0, -2.0), 21.0, (0.0, 0.0));
    match amf.observe(1, &bad).expect("observe") {
        AmfOutcome::Rejected { nis } => assert!(nis > amf.gate()),
        other => panic!("outlier accepted: {other:?}"),
    }
    assert_eq!(
        &before,
        amf.state(),
        "a rejected observation changes nothing"
    );
    let good = observe(v, 0.0, p, 22.0, (0.05, 0.01));
    assert!(matches!(
        amf.observe(1, &good).expect("observe"),
        AmfOutcome::Updated { .. }
    ));
}

#[test]
fn association_matches_rejects_ambiguity_and_confirms_after_m() {
    let cfg = AssociationConfig {
        labels: LabelPolicy::Ignore,
        confirm_after: 3,
        ..AssociationConfig::default()
    };
    let mut a = Associator::new(cfg).expect("assoc");
    let s = Matrix2::identity() * 0.01;
    let near = Candidate {
        id: 1,
        nu: Vector2::new(0.05, 0.0),
        s,
    };
    let far = Candidate {
        id: 2,
        nu: Vector2::new(3.0, 0.0),
        s,
    };
    let world = (Vector2::new(0.0, 0.0), Matrix2::identity() * 0.01);
    assert_eq!(
        a.associate(Some(7), &[near, far], world).expect("a"),
        Association::Matched { id: 1, nis: 0.25 }
    );
    let twin = Candidate {
        id: 3,
        nu: Vector2::new(-0.05, 0.0),
        s,
    };
    assert!(matches!(
        a.associate(None, &[near, twin], world).expect("a"),
        Association::Ambiguous(_)
    ));
    // nothing in the gate: tentative, confirmed on the third sighting
    let w = (Vector2::new(10.0, 10.0), Matrix2::identity() * 0.01);
    assert_eq!(
        a.associate(None, &[far], w).expect("a"),
        Association::Tentative { sightings: 1 }
    );
    assert_eq!(
        a.associate(None, &[far], w).expect("a"),
        Association::Tentative { sightings: 2 }
    );
    assert!(matches!(
        a.associate(None, &[far], w).expect("a"),
        Association::Confirmed { id: 1000, .. }
    ));
    // trusted labels win
    let mut t = Associator::new(AssociationConfig::default()).expect("assoc");
    assert_eq!(
        t.associate(Some(7), &[near], world).expect("a"),
        Association::Labelled(7)
    );
}

/// Seen along a quarter circle with every range 0.2 m long, the plain AMF puts the
/// landmark off its truth and is over-confident; with a range-bias state it estimates
/// the bias and the landmark, and its error is within its covariance.
#[test]
fn a_range_bias_state_estimates_a_landmarks_range_bias() {
    let truth = Vector2::new(0.0, 0.0);
    let run = |bias_sigma: Option<f64>| {
        let cfg = AmfConfig {
            x0: [3.0, 0.0],
            sigma0_xy: 0.01,
            range_bias_sigma: bias_sigma,
            ..AmfConfig::default()
        };
        let mut amf = Amf::new(cfg).expect("amf");
        let mut rng = rand::rngs::StdRng::seed_from_u64(3);
        let (nr, nb) = (
            Normal::new(0.0, 0.05).expect("normal"),
            Normal::new(0.0, 0.005).expect("normal"),
        );
        let mut at = Vector2::new(3.0, 0.0);
        for k in 0..=60 {
            let th = std::f64::consts::FRAC_PI_2 * k as f64 / 60.0;
            let next = Vector2::new(3.0 * th.cos(), 3.0 * th.sin());
            amf.predict_move(next - at, Matrix2::identity() * 1e-6)
                .expect("move");
            at = next;
            let noise = (0.2 + nr.sample(&mut rng), nb.sample(&mut rng));
            amf.observe(1, &observe(at, 0.0, truth, k as f64, noise))
                .expect("observe");
        }
        let (p, c) = amf.landmark(1).expect("mapped");
        let e = p - truth;
        let nees = e.dot(&(c.try_inverse().expect("pd") * e));
        let bias = amf.state()[amf.state().len() - 1];
        (e.norm(), nees, bias)
    };
    let (e0, nees0, _) = run(None);
    let (e1, nees1, b) = run(Some(0.3));
    assert!(e0 > 0.1, "plain AMF error {e0:.3} m");
    assert!(nees0 > 13.8, "plain AMF NEES {nees0:.1}");
    assert!(e1 < 0.05, "with the bias state: error {e1:.3} m");
    assert!(nees1 < 13.8, "with the bias state: NEES {nees1:.1}");
    assert!((b - 0.2).abs() < 0.05, "estimated bias {b:.3} m");
}

/// An admitted observation far out in the innovation's tail pulls the Huber-weighted
/// AMF less than the plain one.
#[test]
fn huber_weights_pull_less_on_a_tail_observation() {
    let v = Vector2::new(0.0, 0.0);
    let p = Vector2::new(6.0, 2.0);
    let shift = |huber_k: Option<f64>| {
        let mut amf = Amf::new(AmfConfig {
            huber_k,
            ..AmfConfig::default()
        })
        .expect("amf");
        for k in 0..20 {
            amf.observe(1, &observe(v, 0.0, p, k as f64, (0.0, 0.0)))
                .expect("observe");
        }
        let before = amf.landmark(1).expect("mapped").0;
        // 3 sigma long in range: inside the 99 % gate, outside Huber's k = 1.5
        let tail = observe(v, 0.0, p, 21.0, (0.3, 0.0));
        assert!(matches!(
            amf.observe(1, &tail).expect("observe"),
            AmfOutcome::Updated { .. }
        ));
        (amf.landmark(1).expect("mapped").0 - before).norm()
    };
    let (plain, huber) = (shift(None), shift(Some(1.5)));
    assert!(
        huber < 0.8 * plain,
        "Huber {huber:.4} m vs plain {plain:.4} m"
    );
    assert!(huber > 0.0);
}
