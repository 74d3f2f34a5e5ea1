//! The per-robot table of docs/mapping.md: the five MRCLAM dataset 6 robots, each its
//! own run, with the default settings chosen from the input (what `oberon map run
//! --input FILE` uses with no flags) and the textbook baseline in the same run.
//!
//!     cargo run -p oberon-gpf --example mrclam_table -- tests/data/mrclam6 1.0 ['{json patch}']
//!
//! Heading: ground truth + N(0, sigma) (the second argument, degrees); range/bearing
//! sigmas 0.15 m / 0.05 rad. The optional third argument is merged into the default
//! configuration (JSON object, merged key by key), for experiments.
use std::path::Path;

use oberon_gpf::baseline::run_and_score;
use oberon_gpf::defaults::config_for;
use oberon_gpf::mrclam;
use oberon_gpf::offline::{run_offline, Event, OfflineConfig};
use serde_json::Value;

fn merge(into: &mut Value, patch: &Value) {
    match (into, patch) {
        (Value::Object(a), Value::Object(b)) => {
            for (k, v) in b {
                merge(a.entry(k.clone()).or_insert(Value::Null), v);
            }
        }
        (a, b) => *a = b.clone(),
    }
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let dir = args.get(1).map_or("tests/data/mrclam6", |s| s.as_str());
    let deg: f64 = args.get(2).map_or(Ok(1.0), |s| s.parse())?;
    let patch: Value = match args.get(3) {
        Some(s) => serde_json::from_str(s)?,
        None => Value::Null,
    };
    println!("| robot | GPF RMSE [m] | AMF RMSE [m] | baseline RMSE [m] | GPF / baseline | AMF / baseline | landmarks GPF / AMF | largest GPF / AMF [m] | NEES GPF / AMF / baseline |");
    println!("|---|---|---|---|---|---|---|---|---|");
    let mut cols: [Vec<f64>; 7] = Default::default();
    for r in 1..=5 {
        let ev: Vec<Event> = mrclam::dev_set_events(Path::new(dir), r, deg)?;
        let mut cfg = serde_json::to_value(config_for(&ev))?;
        if !patch.is_null() {
            merge(&mut cfg, &patch);
        }
        let cfg: OfflineConfig = serde_json::from_value(cfg)?;
        let m = run_offline(&ev, &cfg)?.metrics.ok_or("no truth")?;
        let (_, b) = run_and_score(&ev)?;
        let (g, a) = (&m.gpf, &m.amf);
        let v = |x: Option<f64>| x.unwrap_or(f64::NAN);
        let row = [
            v(g.rmse_aligned),
            v(a.rmse_aligned),
            v(b.rmse_aligned),
            v(g.nees_mean),
            v(a.nees_mean),
            v(b.nees_mean),
        ];
        println!(
            "| {r} | {:.3} | {:.3} | {:.3} | {:.2} | {:.2} | {} / {} | {:.3} / {:.3} | {:.2} / {:.2} / {:.1} |",
            row[0], row[1], row[2], row[0] / row[2], row[1] / row[2], g.landmarks, a.landmarks,
            v(g.max_aligned), v(a.max_aligned), row[3], row[4], row[5]
        );
        eprintln!(
            "robot {r}: raw RMSE GPF {:.3} AMF {:.3} baseline {:.3}",
            v(g.rmse_raw),
            v(a.rmse_raw),
            v(b.rmse_raw)
        );
        for (k, x) in row.iter().enumerate() {
            cols[k].push(*x);
        }
        cols[6].push(g.landmarks.min(a.landmarks) as f64);
    }
    let md: Vec<f64> = cols.iter().map(|c| median(c.clone())).collect();
    println!(
        "| median | {:.3} | {:.3} | {:.3} | {:.2} | {:.2} | | | {:.2} / {:.2} / {:.1} |",
        md[0],
        md[1],
        md[2],
        md[0] / md[2],
        md[1] / md[2],
        md[3],
        md[4],
        md[5]
    );
    Ok(())
}
