//! Issue 15 item 7: a hostile or simply large input stays bounded. 1500 distinct labels
//! (each seen once, the vehicle never moving, so every pair is "held still") once took
//! 37 s and 243 MB; with `max_landmarks` (default 300) each filter maps at most that
//! many landmarks and skips the rest (counted), so the AMF's dense covariance stays
//! under (3 + 2 * 300)^2 doubles (2.9 MB) and the run takes well under a second.

use std::time::Instant;

use oberon_gpf::offline::{run_offline, Event, OfflineConfig};
use oberon_gpf::vocabulary::DEFAULT_MAX_LANDMARKS;

fn hostile(n: u32) -> Vec<Event> {
    let mut ev = vec![Event::Heading {
        t: 0.0,
        psi: 0.0,
        sigma: 0.01,
    }];
    for k in 0..n {
        let a = f64::from(k) * 2.399_963; // golden angle: spread bearings
        ev.push(Event::Landmark {
            t: 0.1 * f64::from(k + 1),
            range: 1.0 + f64::from(k % 50) * 0.1,
            bearing: a.sin() * 3.0,
            sigma_range: 0.1,
            sigma_bearing: 0.05,
            label: Some(k + 1),
        });
    }
    ev
}

#[test]
fn fifteen_hundred_distinct_labels_stay_fast_and_small() {
    let ev = hostile(1500);
    let t0 = Instant::now();
    let r = run_offline(&ev, &OfflineConfig::default()).expect("run");
    let took = t0.elapsed().as_secs_f64();
    assert!(took < 10.0, "took {took:.1} s");
    assert_eq!(r.amf.landmarks.len(), DEFAULT_MAX_LANDMARKS);
    assert!(r.gpf.relative.len() <= DEFAULT_MAX_LANDMARKS);
    // both filters skipped the landmarks beyond the cap, and said so
    assert_eq!(r.stats.capped, 2 * (1500 - DEFAULT_MAX_LANDMARKS));
}

#[test]
fn the_cap_is_a_setting() {
    let ev = hostile(50);
    let cfg = OfflineConfig {
        max_landmarks: 10,
        ..OfflineConfig::default()
    };
    let r = run_offline(&ev, &cfg).expect("run");
    assert_eq!(r.amf.landmarks.len(), 10);
    assert_eq!(r.stats.capped, 2 * 40);
}
