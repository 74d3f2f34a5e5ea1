//! Scratch evaluation over the five MRCLAM robots (development aid).
use std::collections::HashMap;
use std::path::Path;

use nalgebra::Vector2;
use oberon_gpf::baseline::run_baseline;
use oberon_gpf::metrics::map_errors;
use oberon_gpf::mrclam::{self, ImportOptions};
use oberon_gpf::offline::{run_offline, Event};

fn main() {
    let dir = std::env::args()
        .nth(1)
        .unwrap_or("tests/data/mrclam6".into());
    let hs: f64 = std::env::args()
        .nth(2)
        .map(|s| s.parse().unwrap())
        .unwrap_or(1.0);
    for r in 1..=5 {
        let ds = mrclam::load(Path::new(&dir), &format!("Robot{r}")).unwrap();
        let opt = ImportOptions {
            heading_sigma: hs.to_radians(),
            sigma_range: 0.15,
            sigma_bearing: 0.05,
            ..Default::default()
        };
        let ev = mrclam::to_events(&ds, &opt).unwrap();
        let truth: HashMap<u32, Vector2<f64>> = ev
            .iter()
            .filter_map(|e| match *e {
                Event::LandmarkTruth { id, x, y } => Some((id, Vector2::new(x, y))),
                _ => None,
            })
            .collect();
        let t0 = std::time::Instant::now();
        let b = run_baseline(&ev).unwrap();
        let eb = map_errors(&b.landmarks, &truth);
        let tb = t0.elapsed().as_secs_f64();
        let mut cfg = oberon_gpf::defaults::config_for(&ev);
        let env = |k: &str, d: f64| {
            std::env::var(k)
                .ok()
                .and_then(|v| v.parse().ok())
                .unwrap_or(d)
        };
        if let Some(o) = cfg.odometry.as_mut() {
            o.k_d = env("KD", o.k_d);
            o.k_lat = env("KL", o.k_lat);
            o.k_turn = env("KT", o.k_turn);
            o.k_drift = env("KR", o.k_drift);
            o.k_xy_turn = env("KX", o.k_xy_turn);
        }
        cfg.gpf.pairing.max_bridge_gap = env("GAP", cfg.gpf.pairing.max_bridge_gap);
        cfg.gpf_gate_probability = env("GG", cfg.gpf_gate_probability);
        if std::env::var("NOBRIDGE").is_ok() {
            cfg.gpf.pairing.bridge = false;
        }
        if std::env::var("NOSTILL").is_ok() {
            cfg.gpf.pairing.use_still_windows = false;
        }
        let t0 = std::time::Instant::now();
        let o = run_offline(&ev, &cfg).unwrap();
        let m = o.metrics.unwrap();
        let f = |x: Option<f64>| x.map_or("-".to_string(), |v| format!("{v:.3}"));
        println!("R{r} base {:.3} nees {:.1} | gpf {} n{} max {} nees {} comp {} br {} rej {}/{} | amf {} n{} max {} nees {}",
            eb.rmse_aligned.unwrap_or(f64::NAN), eb.nees_mean.unwrap_or(f64::NAN),
            f(m.gpf.rmse_aligned), m.gpf.landmarks, f(m.gpf.max_aligned), f(m.gpf.nees_mean), o.gpf.components, o.stats.acrm_bridged, o.stats.acrm_rejected, o.stats.gpf_rejected,
            f(m.amf.rmse_aligned), m.amf.landmarks, f(m.amf.max_aligned), f(m.amf.nees_mean));
        if std::env::var("V3").is_ok() {
            for (name, lms) in [("gpf", &o.gpf.landmarks), ("amf", &o.amf.landmarks)] {
                let pairs: Vec<_> = lms
                    .iter()
                    .filter_map(|l| Some((Vector2::new(l.x, l.y), *truth.get(&l.id)?)))
                    .collect();
                let tf = oberon_gpf::metrics::fit_rigid(&pairs).unwrap();
                let e: Vec<String> = lms
                    .iter()
                    .map(|l| {
                        format!(
                            "{}:{:.2}",
                            l.id,
                            (tf.apply(Vector2::new(l.x, l.y)) - truth[&l.id]).norm()
                        )
                    })
                    .collect();
                let n = pairs.len() as f64;
                let ce = pairs.iter().map(|p| p.0).sum::<Vector2<f64>>() / n;
                let ct = pairs.iter().map(|p| p.1).sum::<Vector2<f64>>() / n;
                let sc = pairs.iter().map(|p| (p.0 - ce).norm()).sum::<f64>()
                    / pairs.iter().map(|p| (p.1 - ct).norm()).sum::<f64>();
                println!("   {name} scale {sc:.4} {}", e.join(" "));
            }
        }
        if std::env::var("V2").is_ok() {
            let mut v: Vec<(f64, f64, u32, u32, [f64; 4])> = o
                .gpf
                .relative
                .iter()
                .map(|s| {
                    let t = truth[&s.j] - truth[&s.i];
                    (
                        (Vector2::new(s.x, s.y) - t).norm(),
                        (Vector2::new(s.constrained.x, s.constrained.y) - t).norm(),
                        s.i,
                        s.j,
                        s.cov,
                    )
                })
                .collect();
            v.sort_by(|a, b| b.0.total_cmp(&a.0));
            for x in v.iter().filter(|x| (x.2 <= 13) != (x.3 <= 13)).take(8) {
                println!("   {:.3} {:.3} {}-{} {:?}", x.0, x.1, x.2, x.3, x.4);
            }
        }
        if std::env::var("V").is_err() {
            continue;
        }
        println!("R{r} base {:.3} n{} nees {:.2} ({tb:.1}s) | gpf {:?} n{} max {:?} nees {:?} | amf {:?} n{} max {:?} nees {:?} ({:.1}s)",
            eb.rmse_aligned.unwrap_or(f64::NAN), eb.landmarks, eb.nees_mean.unwrap_or(f64::NAN),
            m.gpf.rmse_aligned, m.gpf.landmarks, m.gpf.max_aligned, m.gpf.nees_mean,
            m.amf.rmse_aligned, m.amf.landmarks, m.amf.max_aligned, m.amf.nees_mean, t0.elapsed().as_secs_f64());
    }
}
