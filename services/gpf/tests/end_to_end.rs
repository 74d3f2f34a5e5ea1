//! End-to-end runs: a synthetic pool trial with known landmarks, and real MRCLAM data.

mod common;

use std::collections::HashMap;
use std::path::Path;

use nalgebra::Vector2;
use oberon_gpf::mrclam::{self, ImportOptions};
use oberon_gpf::offline::{run_offline, OfflineConfig, SeedPolicy};
use oberon_gpf::{AmfConfig, AssociationConfig, GpfError, LabelPolicy, LoopRule, SchedulePolicy};

fn pool_cfg(labels: LabelPolicy, rule: LoopRule) -> OfflineConfig {
    let mut cfg = OfflineConfig {
        amf: AmfConfig {
            x0: [5.0, 3.0],
            sigma0_xy: 0.3_f64.sqrt(),
            q_xy: 0.02,
            ..AmfConfig::default()
        },
        association: AssociationConfig {
            labels,
            ..AssociationConfig::default()
        },
        seed: SeedPolicy::FirstSeen,
        ..OfflineConfig::default()
    };
    cfg.gpf.loop_rule = rule;
    cfg
}

#[test]
fn synthetic_pool_trial_recovers_the_landmarks() {
    let sim = common::pool_world(9, 0.05, 0.01, 0.01, 8);
    for (labels, rule) in [
        (LabelPolicy::Trust, LoopRule::CycleBasis),
        (LabelPolicy::Trust, LoopRule::Triangles),
        (LabelPolicy::Ignore, LoopRule::CycleBasis),
    ] {
        let mut res = run_offline(&sim.events, &pool_cfg(labels, rule)).expect("run");
        if labels == LabelPolicy::Ignore {
            // association gave its own ids: name each mapped landmark after the nearest
            // true one (landmarks are about 7 m apart), each true one used once
            for map in [&mut res.gpf.landmarks, &mut res.amf.landmarks] {
                let mut used = std::collections::HashSet::new();
                for l in map.iter_mut() {
                    let p = Vector2::new(l.x, l.y);
                    let (id, d) = sim
                        .landmarks
                        .iter()
                        .map(|(id, t)| (*id, (t - p).norm()))
                        .min_by(|a, b| a.1.total_cmp(&b.1))
                        .expect("landmarks");
                    assert!(
                        d < 1.0 && used.insert(id),
                        "unlabeled landmark {} is {d} m from {id}",
                        l.id
                    );
                    l.id = id;
                }
            }
            let truth: HashMap<u32, Vector2<f64>> = sim.landmarks.iter().copied().collect();
            let m = res.metrics.as_mut().expect("metrics");
            m.gpf = oberon_gpf::metrics::map_errors(&res.gpf.landmarks, &truth);
            m.amf = oberon_gpf::metrics::map_errors(&res.amf.landmarks, &truth);
        }
        let m = res.metrics.expect("metrics");
        println!("{labels:?} {rule:?}: {m:?}\n{:?}", res.stats);
        assert!(res.gpf.max_loop_residual < 1e-9);
        assert_eq!(
            m.gpf.landmarks, 6,
            "{labels:?}: GPF must map all six landmarks"
        );
        assert_eq!(
            m.amf.landmarks, 6,
            "{labels:?}: AMF must map all six landmarks"
        );
        // shape (after rigid alignment) within 0.1 m, frame within 1 m
        assert!(
            m.gpf.rmse_aligned.expect("rmse") < 0.1,
            "GPF aligned {:?}",
            m.gpf.rmse_aligned
        );
        assert!(
            m.amf.rmse_aligned.expect("rmse") < 0.1,
            "AMF aligned {:?}",
            m.amf.rmse_aligned
        );
        assert!(m.gpf.rmse_raw.expect("rmse") < 1.0 && m.amf.rmse_raw.expect("rmse") < 1.0);
        assert!(m.amf_gpf_length_diff_mean.expect("diff") < 0.15);
        // the projection improves the relative lengths on average (labelled ids only)
        if labels == LabelPolicy::Trust {
            assert!(
                m.gpf_relative_length_error_mean
                    <= m.rmf_relative_length_error_mean.map(|e| e * 1.05)
            );
        }
        assert!(!res.gpf.track.is_empty());
        assert!(m.gpf_track_rmse.expect("track") < 0.5);
    }
}

#[test]
fn mrclam_bad_lines_name_file_and_line() {
    let dir = Path::new("/nonexistent");
    let ok_bar = "# c\n 6 63\n";
    let ok_lm = " 6 1.0 2.0 0.0 0.0\n";
    let bad_meas = "# header\n1.0 63 2.0 0.1\n1.1 63 two 0.1\n";
    let e = mrclam::parse(dir, "Robot1", ok_bar, ok_lm, bad_meas, "", "").expect_err("bad");
    match &e {
        GpfError::Parse { file, line, .. } => {
            assert!(file.ends_with("Robot1_Measurement.dat"));
            assert_eq!(*line, 3);
        }
        other => panic!("wrong error {other}"),
    }
    assert!(e.to_string().contains("Robot1_Measurement.dat:3"));
    let short = "1.0 2.0\n";
    let e = mrclam::parse(dir, "Robot1", ok_bar, ok_lm, "", short, "").expect_err("bad");
    assert!(e.to_string().contains("Robot1_Odometry.dat:1"), "{e}");
    assert!(matches!(
        mrclam::load(dir, "Robot1"),
        Err(GpfError::Io { .. })
    ));
}

/// Real data: UTIAS MRCLAM dataset 6, robot 1 (Leung et al., IJRR 2011). No compass:
/// the heading is the Vicon ground truth plus N(0, 0.01 rad) noise.
#[test]
fn mrclam_first_minutes() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/mrclam6");
    let ds = mrclam::load(&dir, "Robot1").expect("load");
    assert_eq!(ds.landmarks.len(), 15);
    // measurement noise of the camera, from the residuals against the truth
    let truth: HashMap<u32, Vector2<f64>> = ds
        .landmarks
        .iter()
        .map(|l| (l.id, Vector2::new(l.x, l.y)))
        .collect();
    let (mut er, mut eb) = (Vec::new(), Vec::new());
    for m in &ds.measurements {
        if let (Some(p), Some(l)) = (ds.pose_at(m.t), truth.get(&m.subject)) {
            let d = l - Vector2::new(p.x, p.y);
            er.push(m.range - d.norm());
            eb.push(oberon_gpf::observation::wrap_angle(
                m.bearing - (d.y.atan2(d.x) - p.theta),
            ));
        }
    }
    let rms = |v: &[f64]| (v.iter().map(|x| x * x).sum::<f64>() / v.len() as f64).sqrt();
    println!(
        "MRCLAM6 robot 1: {} landmark measurements, residual rms range {:.3} m, bearing {:.3} rad",
        er.len(),
        rms(&er),
        rms(&eb)
    );
    let opt = ImportOptions {
        heading_sigma: 0.01,
        sigma_range: 0.15,
        sigma_bearing: 0.05,
        duration: Some(600.0),
        ..ImportOptions::default()
    };
    let events = mrclam::to_events(&ds, &opt).expect("events");
    let mut cfg = OfflineConfig {
        initial_from_truth: true,
        amf: AmfConfig {
            sigma0_xy: 0.05,
            q_xy: 0.002,
            gate_probability: 0.999,
            ..AmfConfig::default()
        },
        ..OfflineConfig::default()
    };
    cfg.gpf.schedule = SchedulePolicy::EverySeconds { seconds: 30.0 };
    let res = run_offline(&events, &cfg).expect("run");
    let m = res.metrics.clone().expect("metrics");
    println!("stats {:?}", res.stats);
    println!("constraints {:?}", res.gpf.constraints);
    println!("metrics {m:#?}");
    assert!(res.gpf.max_loop_residual < 1e-9);
    assert!(
        m.gpf.landmarks >= 6,
        "GPF mapped {} landmarks",
        m.gpf.landmarks
    );
    assert!(
        m.amf.landmarks >= 8,
        "AMF mapped {} landmarks",
        m.amf.landmarks
    );
    // bounds: the camera's range residuals are 0.12 m rms (printed above) and each
    // landmark is seen tens of times, so the aligned map error should be well below the
    // single-observation error; 0.2 m leaves room for the odometry drift of the AMF and
    // the common heading error of the GPF (measured: about 0.065 m for both)
    assert!(
        m.gpf.rmse_aligned.expect("rmse") < 0.2,
        "GPF {:?}",
        m.gpf.rmse_aligned
    );
    assert!(
        m.amf.rmse_aligned.expect("rmse") < 0.2,
        "AMF {:?}",
        m.amf.rmse_aligned
    );
    assert!(m.amf_gpf_length_diff_mean.expect("diff") < 0.15);
}
