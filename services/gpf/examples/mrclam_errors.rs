//! Where each filter's error lies on the MRCLAM dataset 6 robots (the diagnosis in
//! docs/mapping.md): per landmark, the error after the best rigid fit of the whole map,
//! and the RMSE after fitting each of the room's two landmark clusters on its own
//! (south: truth y < 0, north: y > 0; the camera never sees both together). A map whose
//! clusters are each right but whose whole is not is wrong in the link between them.
//!
//!     cargo run -p oberon-gpf --example mrclam_errors -- tests/data/mrclam6 1.0 [ROBOTS]
//!
//! Heading: ground truth + N(0, sigma) (the second argument, degrees); range/bearing
//! sigmas 0.15 m / 0.05 rad; default settings; ROBOTS e.g. `1,2` (default all five).
use std::collections::HashMap;
use std::path::Path;

use nalgebra::Vector2;
use oberon_gpf::absolute::AbsoluteLandmark;
use oberon_gpf::baseline::run_and_score;
use oberon_gpf::defaults::config_for;
use oberon_gpf::metrics::{fit_rigid, matched, rmse};
use oberon_gpf::mrclam;
use oberon_gpf::observation::LandmarkId;
use oberon_gpf::offline::{run_offline, Event};

type Truth = HashMap<LandmarkId, Vector2<f64>>;

/// RMSE after the best rigid fit of the landmarks `keep` selects (NaN if none).
fn fitted(lm: &[AbsoluteLandmark], truth: &Truth, keep: &dyn Fn(&Vector2<f64>) -> bool) -> f64 {
    let pairs: Vec<_> = matched(lm, truth)
        .into_iter()
        .filter(|m| keep(&m.2))
        .map(|m| (m.1, m.2))
        .collect();
    fit_rigid(&pairs)
        .and_then(|tf| rmse(&pairs, Some(&tf)))
        .unwrap_or(f64::NAN)
}

fn report(name: &str, lm: &[AbsoluteLandmark], truth: &Truth) {
    let m = matched(lm, truth);
    let pairs: Vec<_> = m.iter().map(|x| (x.1, x.2)).collect();
    let Some(tf) = fit_rigid(&pairs) else {
        println!("  {name}: no landmarks");
        return;
    };
    let mut errs: Vec<(LandmarkId, Vector2<f64>)> =
        m.iter().map(|x| (x.0, tf.apply(x.1) - x.2)).collect();
    errs.sort_by_key(|e| e.0);
    let list: Vec<String> = errs
        .iter()
        .map(|(id, e)| format!("{id}:{:+.2},{:+.2}", e.x, e.y))
        .collect();
    println!(
        "  {name}: all {:.3} south {:.3} north {:.3} [m] | {}",
        rmse(&pairs, Some(&tf)).unwrap_or(f64::NAN),
        fitted(lm, truth, &|p| p.y < 0.0),
        fitted(lm, truth, &|p| p.y > 0.0),
        list.join(" ")
    );
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let dir = args.get(1).map_or("tests/data/mrclam6", |s| s.as_str());
    let deg: f64 = args.get(2).map_or(Ok(1.0), |s| s.parse())?;
    let robots: Vec<usize> = match args.get(3) {
        Some(s) => s.split(',').map(str::parse).collect::<Result<_, _>>()?,
        None => (1..=5).collect(),
    };
    for r in robots {
        let ev: Vec<Event> = mrclam::dev_set_events(Path::new(dir), r, deg)?;
        let truth: Truth = ev
            .iter()
            .filter_map(|e| match *e {
                Event::LandmarkTruth { id, x, y } => Some((id, Vector2::new(x, y))),
                _ => None,
            })
            .collect();
        let out = run_offline(&ev, &config_for(&ev))?;
        let (b, _) = run_and_score(&ev)?;
        println!(
            "robot {r}: {} ACRM observations, {} bridged, {} component(s)",
            out.stats.acrm_obs, out.stats.acrm_bridged, out.gpf.components
        );
        report("GPF", &out.gpf.landmarks, &truth);
        report("AMF", &out.amf.landmarks, &truth);
        report("baseline", &b.landmarks, &truth);
    }
    Ok(())
}
