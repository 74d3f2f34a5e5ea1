//! Leave-one-out tuning of the defaults on the MRCLAM dataset 6 robots (the table in
//! docs/mapping.md): the odometry noise, the AMF's range-bias prior, the GPF's bridge
//! range and gap and its learnt bearing variance; for each held-out robot the grid point
//! is chosen on the other four and then scored on the held-out one.
//!
//!     cargo run -p oberon-gpf --example mrclam_tune -- tests/data/mrclam6 1.0
//!
//! Heading: ground truth + N(0, sigma) (the second argument, degrees); range/bearing
//! sigmas 0.15 m / 0.05 rad. Choice rule on the four: every run maps >= 14 landmarks
//! with both filters and no landmark is > 0.5 m off after alignment, the median mean
//! NEES of both filters lies in [0.5, 6]; among those (or, if none, among all, with a
//! penalty) the smallest sum of the two filters' median aligned RMSE.
use std::path::Path;

use oberon_gpf::defaults::config_for;
use oberon_gpf::motion::OdometryNoise;
use oberon_gpf::mrclam;
use oberon_gpf::offline::OfflineConfig;
use oberon_gpf::offline::{run_offline, Event};
use oberon_gpf::sensor_noise::AdaptiveBearing;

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

/// One grid point: odometry noise, range-bias prior, bridge range and gap, the
/// learnt bearing variance (floor, gain; `None`: off).
#[derive(Clone, Copy)]
struct Point {
    noise: OdometryNoise,
    bias: f64,
    bridge_range: f64,
    gap: f64,
    bearing: Option<(f64, f64)>,
}

impl Point {
    /// The point's columns of the table.
    fn cells(&self) -> String {
        let bearing = self
            .bearing
            .map_or("off".into(), |(f, g)| format!("{f}, {g}"));
        format!(
            "{:.0e} | {:.0e} | {} | {} | {} | {bearing}",
            self.noise.k_d, self.noise.k_xy_turn, self.bias, self.bridge_range, self.gap
        )
    }

    fn apply(&self, cfg: &mut OfflineConfig) {
        cfg.odometry = Some(self.noise);
        cfg.amf.range_bias_sigma = Some(self.bias);
        cfg.gpf.pairing.max_bridge_range = Some(self.bridge_range);
        cfg.gpf.pairing.max_bridge_gap = self.gap;
        cfg.adaptive_bearing = self.bearing.map(|(floor, gain)| AdaptiveBearing {
            floor,
            gain,
            with_range: false,
        });
    }
}

fn score_one(ev: &[Event], p: &Point) -> Score {
    let mut cfg = config_for(ev);
    p.apply(&mut cfg);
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
}

/// The five robots, two at a time (the machine has two cores).
fn score(runs: &[Vec<Event>], p: Point) -> Vec<Score> {
    std::thread::scope(|s| {
        let hs: Vec<_> = runs
            .iter()
            .map(|ev| s.spawn(move || score_one(ev, &p)))
            .collect();
        hs.into_iter().map(|h| h.join().expect("thread")).collect()
    })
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
        .map(|r| mrclam::dev_set_events(Path::new(&dir), r, hs).expect("dataset"))
        .collect();
    let mut grid = Vec::new();
    let bearings = [None, Some((0.04, 0.02)), Some((0.04, 0.05))];
    for k_d in [1e-3, 3e-3] {
        for k_xy_turn in [0.0, 2e-3] {
            for bias in [0.1, 0.2] {
                for bridge_range in [3.0, 3.5] {
                    for gap in [40.0, 60.0] {
                        for bearing in bearings {
                            let p = Point {
                                noise: OdometryNoise {
                                    k_d,
                                    k_lat: k_d,
                                    k_xy_turn,
                                    ..OdometryNoise::default()
                                },
                                bias,
                                bridge_range,
                                gap,
                                bearing,
                            };
                            grid.push((p, score(&runs, p)));
                        }
                    }
                }
            }
        }
    }
    println!("| held out | k_d = k_lat | k_xy_turn | range bias sigma [m] | bridge range [m] | gap [s] | bearing floor, gain | objective on the four | GPF RMSE | AMF RMSE | GPF NEES | AMF NEES |");
    println!("|---|---|---|---|---|---|---|---|---|---|---|---|");
    for out in 0..5 {
        let (o, p, s) = grid
            .iter()
            .map(|(p, s)| {
                let four: Vec<&Score> = s
                    .iter()
                    .enumerate()
                    .filter(|(k, _)| *k != out)
                    .map(|x| x.1)
                    .collect();
                (objective(&four), p, s[out])
            })
            .min_by(|a, b| a.0.total_cmp(&b.0))
            .expect("grid");
        println!(
            "| Robot{} | {} | {:.3} | {:.3} | {:.3} | {:.2} | {:.2} |",
            out + 1,
            p.cells(),
            o,
            s.g,
            s.a,
            s.gn,
            s.an
        );
    }
    let (o, p) = grid
        .iter()
        .map(|(p, s)| (objective(&s.iter().collect::<Vec<_>>()), p))
        .min_by(|a, b| a.0.total_cmp(&b.0))
        .expect("grid");
    println!("all five: | {} | objective {o:.3}", p.cells());
}
