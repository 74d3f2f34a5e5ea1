//! `oberon map run FILE [--json] [--plot DIR]` (`--input FILE` too).

use std::fmt::Write as _;
use std::path::PathBuf;

use anyhow::Context;
use clap::Args;
use oberon_gpf::mapper::History;
use oberon_gpf::offline::{OfflineConfig, OfflineResult};
use oberon_gpf::{ConstraintCounts, Event};

use super::baseline::Baseline;
use super::execute::execute;
use super::filter_args::{BaselineKind, FilterArgs};
use serde_json::{json, Value};

#[derive(Debug, Args)]
pub struct RunArgs {
    /// JSONL event file (see docs/mapping.md) or an MCAP log of the suite.
    #[arg(value_name = "FILE", conflicts_with = "input")]
    pub file: Option<PathBuf>,
    /// The same as FILE (the older spelling).
    #[arg(long, short = 'i', required_unless_present_any = ["print_config", "file"])]
    pub input: Option<PathBuf>,
    /// Print one JSON document instead of text.
    #[arg(long)]
    pub json: bool,
    /// Write SVG figures into this directory.
    #[arg(long)]
    pub plot: Option<PathBuf>,
    /// Print the configuration in use as JSON (a starting point for --config) and exit;
    /// with --input, the one chosen for that input.
    #[arg(long)]
    pub print_config: bool,
    /// Also run a reference filter on the same events and report the ratios to it:
    /// `ekf` is the textbook EKF-SLAM of `oberon_gpf::baseline` (labelled input with
    /// odometry and truth).
    #[arg(long, value_enum)]
    pub baseline: Option<BaselineKind>,
    #[command(flatten)]
    pub filter: FilterArgs,
}

pub fn run(mut args: RunArgs) -> anyhow::Result<()> {
    // Files are positional everywhere; --input stays as an alias.
    args.input = args.input.take().or(args.file.take());
    if args.print_config {
        let events = match &args.input {
            Some(p) if !super::input::is_mcap(p)? => super::input::read_events(p)?,
            _ => Vec::new(),
        };
        let cfg = args.filter.config(&events)?;
        println!("{}", serde_json::to_string_pretty(&cfg)?);
        return Ok(());
    }
    let input = args
        .input
        .as_ref()
        .context("map run: --input FILE is required")?;
    let x = execute(input, &args.filter)?;
    let baseline = match args.baseline {
        Some(BaselineKind::Ekf) => Some(
            Baseline::run(&x.events).with_context(|| format!("map run: {}", input.display()))?,
        ),
        None => None,
    };
    let figures = match &args.plot {
        Some(dir) => super::plot::write_all(dir, &x.events, &x.result, &x.history)?,
        None => Vec::new(),
    };
    if args.json {
        let mut doc = document(input, &x.config, &x.events, &x.result, &x.history)?;
        if let Some(b) = &baseline {
            doc["baseline"] = b.json(&x.result);
        }
        if let Some((scale, mission)) = &x.log {
            doc["log"] = json!({ "time_scale": scale, "mission": mission });
        }
        println!("{}", serde_json::to_string(&doc)?);
    } else {
        print!("{}", text(input, &x.result, &x.history));
        if let Some(b) = &baseline {
            print!("{}", b.text(&x.result));
        }
        for f in &figures {
            println!("wrote {}", f.display());
        }
    }
    Ok(())
}

/// The Table 6.2 columns of `c` under the thesis's names, plus the rest of the counts.
pub fn table_6_2(c: &ConstraintCounts) -> Value {
    json!({
        "states": c.states,
        "landmarks": c.landmarks,
        "possible_constraints": c.possible_triangles,
        "constraints_used": c.loops_used,
        "landmarks_in_loops": c.landmarks_in_loops,
        "constrained_states": c.constrained_states,
        "external": c.external,
        "rows": c.rows,
        "rank": c.rank,
    })
}

/// The `--json` document.
pub fn document(
    input: &std::path::Path,
    cfg: &OfflineConfig,
    events: &[Event],
    res: &OfflineResult,
    hist: &History,
) -> anyhow::Result<Value> {
    let mut constraints = table_6_2(&res.gpf.constraints);
    constraints["loop_rule"] = serde_json::to_value(cfg.gpf.loop_rule)?;
    constraints["history"] = hist
        .projections
        .iter()
        .map(|p| {
            let mut v = table_6_2(&p.counts);
            v["k"] = json!(p.k);
            v["t"] = json!(p.t);
            v
        })
        .collect();
    Ok(json!({
        "input": input.display().to_string(),
        "events": events.len(),
        "config": cfg,
        "gpf": {
            "landmarks": res.gpf.landmarks,
            "relative": res.gpf.relative,
            "constraints": constraints,
            "max_loop_residual": res.gpf.max_loop_residual,
            "projections": res.gpf.projections,
            "seed": res.gpf.seed,
            "unreachable": res.gpf.unreachable,
            "components": res.gpf.components,
            "track": res.gpf.track,
        },
        "amf": {
            "landmarks": res.amf.landmarks,
            "track": res.amf.track,
        },
        "metrics": res.metrics,
        "stats": res.stats,
    }))
}

fn opt(v: Option<f64>) -> String {
    v.map_or_else(|| "-".into(), |x| format!("{x:.3}"))
}

fn ids(v: &[u32]) -> String {
    let s: Vec<String> = v.iter().map(u32::to_string).collect();
    format!("[{}]", s.join(","))
}

/// The text report.
pub fn text(input: &std::path::Path, res: &OfflineResult, hist: &History) -> String {
    let mut o = String::new();
    let s = &res.stats;
    let _ = writeln!(
        o,
        "{}: {} landmark observations ({} without heading), {} ACRM observations, {} AMF updates, {} AMF rejected, {} ambiguous, {} tentative",
        input.display(),
        s.landmark_obs,
        s.no_heading,
        s.acrm_obs,
        s.amf_updates,
        s.amf_rejected,
        s.ambiguous,
        s.tentative
    );
    let _ = writeln!(
        o,
        "GPF: {} relative states, {} projections, max loop residual {:.2e}, seed {}",
        res.gpf.relative.len(),
        res.gpf.projections,
        res.gpf.max_loop_residual,
        res.gpf
            .seed
            .map_or_else(|| "-".to_string(), |s| s.to_string())
    );
    let _ = writeln!(
        o,
        "GPF: {} ACRM observations bridged through odometry; its gates rejected {} ACRM and {} landmark observations; {} observations skipped by max_landmarks",
        s.acrm_bridged, s.acrm_rejected, s.gpf_rejected, s.capped
    );
    if res.gpf.components > 1 {
        let _ = writeln!(
            o,
            "GPF: the map network has {} components; only the seed's is placed",
            res.gpf.components
        );
    }
    if !res.gpf.unreachable.is_empty() {
        let mut u = res.gpf.unreachable.clone();
        u.sort_unstable();
        let _ = writeln!(
            o,
            "GPF: landmarks {} share no relative state path with the seed (another component of the map network), so they have no absolute position",
            ids(&u)
        );
    }
    // Table 6.2: at (up to) eight projections spread over the run, and at the end
    let _ = writeln!(o, "\nGPF parameters (thesis Table 6.2)");
    let _ = writeln!(
        o,
        "{:>7} {:>7} {:>9} {:>9} {:>11}  landmarks in loops",
        "k", "states", "possible", "used", "constrained"
    );
    let n = hist.projections.len();
    let step = n.div_ceil(8).max(1);
    let mut rows: Vec<(String, &ConstraintCounts)> = hist
        .projections
        .iter()
        .enumerate()
        .filter(|(i, _)| i % step == 0)
        .map(|(_, p)| (p.k.to_string(), &p.counts))
        .collect();
    rows.push(("final".into(), &res.gpf.constraints));
    for (k, c) in rows {
        let _ = writeln!(
            o,
            "{:>7} {:>7} {:>9} {:>9} {:>11}  {}",
            k,
            c.states,
            c.possible_triangles,
            c.loops_used,
            c.constrained_states,
            ids(&c.landmarks_in_loops)
        );
    }
    let _ = writeln!(
        o,
        "(possible = 3-loops present; used = loops in C by the rule in use; rank {} of {} rows)",
        res.gpf.constraints.rank, res.gpf.constraints.rows
    );
    let _ = writeln!(
        o,
        "\n{:>5} {:>9} {:>9} {:>9} {:>9}   {:>9} {:>9} {:>9} {:>9}",
        "id", "gpf x", "gpf y", "sx", "sy", "amf x", "amf y", "sx", "sy"
    );
    let mut all: Vec<u32> = res
        .gpf
        .landmarks
        .iter()
        .map(|l| l.id)
        .chain(res.amf.landmarks.iter().map(|l| l.id))
        .collect();
    all.sort_unstable();
    all.dedup();
    for id in all {
        let g = res.gpf.landmarks.iter().find(|l| l.id == id);
        let a = res.amf.landmarks.iter().find(|l| l.id == id);
        let cell = |l: Option<&oberon_gpf::AbsoluteLandmark>| match l {
            Some(l) => format!(
                "{:>9.3} {:>9.3} {:>9.3} {:>9.3}",
                l.x,
                l.y,
                l.cov[0].max(0.0).sqrt(),
                l.cov[3].max(0.0).sqrt()
            ),
            None => format!("{:>9} {:>9} {:>9} {:>9}", "-", "-", "-", "-"),
        };
        let _ = writeln!(o, "{id:>5} {}   {}", cell(g), cell(a));
    }
    if let Some(m) = &res.metrics {
        let _ = writeln!(
            o,
            "\nagainst truth ({} landmarks compared)",
            m.gpf.landmarks.max(m.amf.landmarks)
        );
        let _ = writeln!(o, "{:<34} {:>9} {:>9}", "", "GPF", "AMF");
        let _ = writeln!(
            o,
            "{:<34} {:>9} {:>9}",
            "landmark RMSE raw [m]",
            opt(m.gpf.rmse_raw),
            opt(m.amf.rmse_raw)
        );
        let _ = writeln!(
            o,
            "{:<34} {:>9} {:>9}",
            format!(
                "RMSE at the seed {} [m]",
                m.gpf
                    .seed
                    .map_or_else(|| "-".to_string(), |s| s.to_string())
            ),
            opt(m.gpf.rmse_seed_aligned),
            opt(m.amf.rmse_seed_aligned)
        );
        let _ = writeln!(
            o,
            "{:<34} {:>9} {:>9}",
            "largest error at the seed [m]",
            opt(m.gpf.max_seed_aligned),
            opt(m.amf.max_seed_aligned)
        );
        let _ = writeln!(
            o,
            "{:<34} {:>9} {:>9}",
            "landmark RMSE aligned [m]",
            opt(m.gpf.rmse_aligned),
            opt(m.amf.rmse_aligned)
        );
        let _ = writeln!(
            o,
            "{:<34} {:>9} {:>9}",
            "largest aligned error [m]",
            opt(m.gpf.max_aligned),
            opt(m.amf.max_aligned)
        );
        let _ = writeln!(
            o,
            "{:<34} {:>9} {:>9}",
            "mean landmark NEES",
            opt(m.gpf.nees_mean),
            opt(m.amf.nees_mean)
        );
        let _ = writeln!(
            o,
            "{:<34} {:>9} {:>9}",
            "vehicle track RMSE [m]",
            opt(m.gpf_track_rmse),
            opt(m.amf_track_rmse)
        );
        let _ = writeln!(
            o,
            "relative-length error: constrained {} m, unconstrained {} m ({} pairs)",
            opt(m.gpf_relative_length_error_mean),
            opt(m.rmf_relative_length_error_mean),
            m.pairs_compared
        );
        let _ = writeln!(
            o,
            "AMF vs GPF relative lengths on the same pairs: {} m mean difference",
            opt(m.amf_gpf_length_diff_mean)
        );
    }
    o
}
