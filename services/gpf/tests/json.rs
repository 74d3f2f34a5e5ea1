//! The JSONL input format (the issue's one object per line) and the JSON output of an
//! offline run; and the incremental mapper against the batch runner.

use oberon_gpf::mapper::Mapper;
use oberon_gpf::offline::{run_offline, Event, OfflineConfig};

#[test]
fn every_event_type_of_the_format_parses() {
    let lines = [
        r#"{"t":1.5,"type":"landmark","range":4.0,"bearing":0.25,"sigma_range":0.1,"sigma_bearing":0.02,"label":7}"#,
        r#"{"t":1.5,"type":"landmark","range":4.0,"bearing":0.25,"sigma_range":0.1,"sigma_bearing":0.02}"#,
        r#"{"t":1.5,"type":"landmark","range":4.0,"bearing":0.25,"sigma_range":0.1,"sigma_bearing":0.02,"label":null}"#,
        r#"{"t":1.0,"type":"heading","psi":0.3,"sigma":0.01}"#,
        r#"{"t":2.0,"type":"odometry","v":0.5,"w":-0.1}"#,
        r#"{"t":2.0,"type":"truth","x":1.0,"y":2.0,"psi":0.3}"#,
        r#"{"type":"landmark_truth","id":7,"x":3.0,"y":4.0}"#,
        r#"{"t":3.0,"type":"moving","moving":true}"#,
    ];
    let ev: Vec<Event> = lines
        .iter()
        .map(|l| serde_json::from_str(l).unwrap_or_else(|e| panic!("{l}: {e}")))
        .collect();
    assert!(matches!(ev[0], Event::Landmark { label: Some(7), t, .. } if t == 1.5));
    assert!(matches!(ev[1], Event::Landmark { label: None, .. }));
    assert!(matches!(ev[2], Event::Landmark { label: None, .. }));
    assert!(matches!(ev[3], Event::Heading { psi, sigma, .. } if psi == 0.3 && sigma == 0.01));
    assert!(matches!(ev[4], Event::Odometry { v, w, .. } if v == 0.5 && w == -0.1));
    assert!(matches!(ev[5], Event::Truth { x, .. } if x == 1.0));
    assert!(matches!(ev[6], Event::LandmarkTruth { id: 7, .. }));
    assert_eq!(ev[6].time(), None);
    assert!(matches!(ev[7], Event::Moving { moving: true, t } if t == 3.0));
    // and back: the same objects
    for (l, e) in lines.iter().zip(&ev).take(1) {
        let a: serde_json::Value = serde_json::from_str(l).expect("json");
        assert_eq!(serde_json::to_value(e).expect("ser"), a);
    }
}

#[test]
fn bad_events_are_errors() {
    for l in [
        r#"{"t":1,"type":"sonar","range":1}"#,
        r#"{"t":1,"type":"heading","psi":0.3}"#,
        r#"{"t":1,"type":"landmark","range":"far","bearing":0,"sigma_range":1,"sigma_bearing":1}"#,
        r#"{"type":"truth","x":1,"y":2,"psi":0}"#,
    ] {
        assert!(serde_json::from_str::<Event>(l).is_err(), "{l} parsed");
    }
}

fn small_run() -> Vec<Event> {
    let mut ev = vec![Event::Heading {
        t: 0.0,
        psi: 0.1,
        sigma: 0.01,
    }];
    let lms = [
        (1u32, 5.0, 1.0),
        (2, 3.0, 4.0),
        (3, -2.0, 5.0),
        (4, 6.0, -3.0),
    ];
    for scan in 0..6 {
        let t = 0.5 * f64::from(scan);
        for k in 0..4 {
            let (id, x, y) = lms[(k + scan as usize) % 4];
            ev.push(Event::Landmark {
                t: t + 0.01 * k as f64,
                range: f64::hypot(x, y),
                bearing: f64::atan2(y, x) - 0.1,
                sigma_range: 0.1,
                sigma_bearing: 0.02,
                label: Some(id),
            });
        }
    }
    ev.extend(
        lms.iter()
            .map(|&(id, x, y)| Event::LandmarkTruth { id, x, y }),
    );
    ev
}

#[test]
fn the_result_serialises_with_the_documented_keys() {
    let res = run_offline(&small_run(), &OfflineConfig::default()).expect("run");
    let v = serde_json::to_value(&res).expect("serialise");
    for k in ["landmarks", "relative", "constraints", "track"] {
        assert!(v["gpf"].get(k).is_some(), "gpf.{k}");
    }
    assert!(v["amf"]["landmarks"].is_array());
    let l = &v["gpf"]["landmarks"][0];
    assert!(l["id"].is_u64() && l["x"].is_f64() && l["cov"].as_array().map(Vec::len) == Some(4));
    let r = &v["gpf"]["relative"][0];
    for k in ["i", "j", "x", "y", "cov"] {
        assert!(r.get(k).is_some(), "relative.{k}");
    }
    assert!(r["constrained"]["cov"].is_array());
    assert!(v["metrics"]["gpf"]["rmse_aligned"].is_f64());
    // the configuration round-trips, so `map run --config` can read `--print-config`
    let cfg = OfflineConfig::default();
    let back: OfflineConfig =
        serde_json::from_value(serde_json::to_value(&cfg).expect("ser")).expect("de");
    assert_eq!(back, cfg);
}

#[test]
fn the_incremental_mapper_gives_the_batch_result() {
    let ev = small_run();
    let cfg = OfflineConfig::default();
    let batch = run_offline(&ev, &cfg).expect("batch");
    // the mapper fed one event at a time, in time order (landmark truth first)
    let mut sorted = ev.clone();
    sorted.sort_by(|a, b| {
        a.time()
            .unwrap_or(f64::NEG_INFINITY)
            .total_cmp(&b.time().unwrap_or(f64::NEG_INFINITY))
    });
    let mut m = Mapper::new(&cfg, None, true).expect("mapper");
    let mut projected = 0;
    for e in &sorted {
        projected += usize::from(m.push(e).expect("step").projected);
    }
    let (inc, hist) = m.finish().expect("finish");
    assert_eq!(
        serde_json::to_value(&inc).expect("ser"),
        serde_json::to_value(&batch).expect("ser")
    );
    // the history holds one record per projection (the scheduled ones and the final)
    assert_eq!(hist.projections.len(), projected + 1);
    assert_eq!(hist.rmf_det.len(), batch.stats.acrm_obs);
}

/// A `moving` interval between two observations stops the pairer from pairing them
/// (4.3.8), as odometry would; without it they pair as taken while held still.
#[test]
fn moving_events_end_the_held_still_window() {
    let obs = |t: f64, id: u32, x: f64, y: f64| Event::Landmark {
        t,
        range: f64::hypot(x, y),
        bearing: f64::atan2(y, x),
        sigma_range: 0.1,
        sigma_bearing: 0.02,
        label: Some(id),
    };
    let still = vec![
        Event::Heading {
            t: 0.0,
            psi: 0.0,
            sigma: 0.01,
        },
        obs(0.0, 1, 4.0, 1.0),
        obs(1.5, 2, 2.0, 5.0),
    ];
    let mut moved = still.clone();
    moved.push(Event::Moving {
        t: 0.5,
        moving: true,
    });
    moved.push(Event::Moving {
        t: 1.0,
        moving: false,
    });
    let cfg = OfflineConfig::default();
    assert_eq!(run_offline(&still, &cfg).expect("run").stats.acrm_obs, 1);
    assert_eq!(run_offline(&moved, &cfg).expect("run").stats.acrm_obs, 0);
}
