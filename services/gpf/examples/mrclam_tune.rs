//! Leave-one-out tuning of the default odometry noise and bridge gap on the MRCLAM
//! dataset 6 robots (the table in docs/mapping.md): for each held-out robot the grid point
//! is chosen on the other four and then scored on the held-out one.
//!
//!     cargo run --release -p oberon-gpf --example mrclam_tune -- tests/data/mrclam6 1.0
//!
//! Heading: ground truth + N(0, sigma) (the second argument, degrees); range/bearing
//! sigmas 0.15 m / 0.05 rad. Choice rule on the four: every run maps >= 14 landmarks
//! with both filters and no landmark is > 0.5 m off after alignment, the median mean
//! NEES of both filters lies in [0.5, 6]; among those (or, if none, among all, with a
//! penalty) the smallest sum of the two filters' median aligned RMSE.
use std::path::Path;

use oberon_gpf::defaults::config_for;
use oberon_gpf::motion::OdometryNoise;
use oberon_gpf::mrclam::{self, ImportOptions};
use oberon_gpf::offline::{run_offline, Event};

#[derive(Clone, Copy)]
struct Score {
    g: f64,
    a: f64,
    gn: f64,
    an: f64,
    ok: bool,
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

fn score(runs: &[Vec<Event>], noise: OdometryNoise, gap: f64) -> Vec<Score> {
    runs.iter()
        .map(|ev| {
            let mut cfg = config_for(ev);
            cfg.odometry = Some(noise);
            cfg.gpf.pairing.max_bridge_gap = gap;
            let m = run_offline(ev, &cfg).expect("run").metrics.expect("truth");
            let ok = m.gpf.landmarks >= 14
                && m.amf.landmarks >= 14
                && m.gpf.max_aligned.unwrap_or(9.0) <= 0.5
                && m.amf.max_aligned.unwrap_or(9.0) <= 0.5;
            Score {
                g: m.gpf.rmse_aligned.unwrap_or(9.0),
                a: m.amf.rmse_aligned.unwrap_or(9.0),
                gn: m.gpf.nees_mean.unwrap_or(99.0),
                an: m.amf.nees_mean.unwrap_or(99.0),
                ok,
            }
        })
        .collect()
}

fn objective(s: &[&Score]) -> f64 {
    let g = median(s.iter().map(|x| x.g).collect());
    let a = median(s.iter().map(|x| x.a).collect());
    let gn = median(s.iter().map(|x| x.gn).collect());
    let an = median(s.iter().map(|x| x.an).collect());
    let nees_ok = (0.5..=6.0).contains(&gn) && (0.5..=6.0).contains(&an);
    let all_ok = s.iter().all(|x| x.ok);
    g + a + if nees_ok { 0.0 } else { 1.0 } + if all_ok { 0.0 } else { 1.0 }
}

fn main() {
    let dir = std::env::args()
        .nth(1)
        .unwrap_or("tests/data/mrclam6".into());
    let hs: f64 = std::env::args()
        .nth(2)
        .and_then(|s| s.parse().ok())
        .unwrap_or(1.0);
    let runs: Vec<Vec<Event>> = (1..=5)
        .map(|r| {
            let ds = mrclam::load(Path::new(&dir), &format!("Robot{r}")).expect("load");
            let opt = ImportOptions {
                heading_sigma: hs.to_radians(),
                sigma_range: 0.15,
                sigma_bearing: 0.05,
                ..Default::default()
            };
            mrclam::to_events(&ds, &opt).expect("events")
        })
        .collect();
    let mut grid = Vec::new();
    for k_d in [1e-4, 1e-3, 1e-2] {
        for k_xy_turn in [0.0, 1e-3, 3e-3, 1e-2] {
            for gap in [10.0, 20.0, 40.0] {
                let n = OdometryNoise {
                    k_d,
                    k_lat: k_d / 10.0,
                    k_xy_turn,
                    ..OdometryNoise::default()
                };
                grid.push((n, gap, score(&runs, n, gap)));
            }
        }
    }
    println!("| held out | k_d | k_xy_turn | gap [s] | objective on the four | GPF RMSE | AMF RMSE | GPF NEES | AMF NEES |");
    println!("|---|---|---|---|---|---|---|---|---|");
    for out in 0..5 {
        let best = grid
            .iter()
            .map(|(n, gap, s)| {
                let four: Vec<&Score> = s
                    .iter()
                    .enumerate()
                    .filter(|(k, _)| *k != out)
                    .map(|x| x.1)
                    .collect();
                (objective(&four), n, gap, s[out])
            })
            .min_by(|a, b| a.0.total_cmp(&b.0))
            .expect("grid");
        let (o, n, gap, s) = best;
        println!(
            "| Robot{} | {:.0e} | {:.0e} | {} | {:.3} | {:.3} | {:.3} | {:.2} | {:.2} |",
            out + 1,
            n.k_d,
            n.k_xy_turn,
            gap,
            o,
            s.g,
            s.a,
            s.gn,
            s.an
        );
    }
    let all = grid
        .iter()
        .map(|(n, gap, s)| (objective(&s.iter().collect::<Vec<_>>()), n, gap))
        .min_by(|a, b| a.0.total_cmp(&b.0))
        .expect("grid");
    println!(
        "all five: k_d {:.0e} k_xy_turn {:.0e} gap {} objective {:.3}",
        all.1.k_d, all.1.k_xy_turn, all.2, all.0
    );
}
