//! `oberon map run --input FILE [--json] [--plot DIR]`.

use std::fmt::Write as _;
use std::path::PathBuf;

use anyhow::Context;
use clap::{Args, ValueEnum};
use oberon_gpf::mapper::History;
use oberon_gpf::motion::OdometryNoise;
use oberon_gpf::offline::{run_offline_with_history, OfflineConfig, OfflineResult, SeedPolicy};
use oberon_gpf::{ConstraintCounts, Event, LoopRule, SchedulePolicy};

use super::baseline::Baseline;
use serde_json::{json, Value};

use crate::cmd::gpf::Labels;

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum BaselineKind {
    /// Textbook EKF-SLAM (unicycle odometry, known labels, 99.9 % gate, Joseph form).
    Ekf,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Rule {
    /// An independent cycle basis (E - V + c loops).
    CycleBasis,
    /// Every 3-loop (the thesis's rule).
    Triangles,
}

/// The filter settings `run` and `plot` share.
#[derive(Debug, Clone, Args)]
pub struct FilterArgs {
    /// Landmark labels: trust them (the default), or ignore them and associate by NIS
    /// gating.
    #[arg(long, value_enum)]
    pub labels: Option<Labels>,
    /// Loops that constrain the relative map (default: cycle-basis).
    #[arg(long, value_enum)]
    pub loop_rule: Option<Rule>,
    /// Project after every N fused ACRM observations (default 20).
    #[arg(long, conflicts_with = "project_seconds")]
    pub project_every: Option<u64>,
    /// Project every S seconds of input time instead.
    #[arg(long)]
    pub project_seconds: Option<f64>,
    /// Start the AMF (and the GPF's dead reckoning) at the first truth pose.
    #[arg(long)]
    pub init_from_truth: bool,
    /// AMF initial position sigma per axis [m].
    #[arg(long)]
    pub sigma0: Option<f64>,
    /// AMF position random-walk density while moving [m^2/s].
    #[arg(long)]
    pub q_xy: Option<f64>,
    /// Dead-reckoning noise density of the GPF's own vehicle estimate, used to gate
    /// unlabelled observations between vehicle fixes [m^2/s] (default 0.05).
    #[arg(long)]
    pub gpf_track_q: Option<f64>,
    /// NIS gate probability (AMF and association).
    #[arg(long)]
    pub gate: Option<f64>,
    /// Odometry error model K_D,K_LAT,K_TURN,K_DRIFT,K_XY_TURN (m^2/m, m^2/m,
    /// rad^2/rad, rad^2/m, m^2/rad) for the AMF's prediction and the GPF's dead
    /// reckoning (default: chosen from the input); `none`: the position model with the
    /// time-based random walk (`--q-xy`) and no bridging, as before issue 15.
    #[arg(long, value_parser = parse_noise)]
    pub odometry_noise: Option<NoiseArg>,
    /// Longest time between the two observations of a GPF pairing bridged by odometry
    /// [s]; 0 turns bridging off.
    #[arg(long)]
    pub bridge_gap: Option<f64>,
    /// Seed landmark of the GPF's absolute map as ID,X,Y,VAR (default: first seen).
    #[arg(long, value_parser = parse_seed)]
    pub seed: Option<SeedPolicy>,
    /// Full configuration as JSON (see --print-config); flags above override it.
    #[arg(long)]
    pub config: Option<PathBuf>,
}

fn parse_seed(s: &str) -> Result<SeedPolicy, String> {
    let v: Vec<&str> = s.split(',').collect();
    if v.len() != 4 {
        return Err("expected ID,X,Y,VAR".into());
    }
    let f = |k: usize| {
        v[k].trim()
            .parse::<f64>()
            .map_err(|e| format!("{}: {e}", v[k]))
    };
    Ok(SeedPolicy::Fixed {
        landmark: v[0].trim().parse().map_err(|e| format!("{}: {e}", v[0]))?,
        x: f(1)?,
        y: f(2)?,
        var: f(3)?,
    })
}

/// `--odometry-noise`: a model, or none.
#[derive(Debug, Clone, Copy)]
pub struct NoiseArg(Option<OdometryNoise>);

fn parse_noise(s: &str) -> Result<NoiseArg, String> {
    if s == "none" {
        return Ok(NoiseArg(None));
    }
    let v: Vec<f64> = s
        .split(',')
        .map(|x| x.trim().parse::<f64>().map_err(|e| format!("{x}: {e}")))
        .collect::<Result<_, _>>()?;
    let [k_d, k_lat, k_turn, k_drift, k_xy_turn] = v[..] else {
        return Err("expected K_D,K_LAT,K_TURN,K_DRIFT,K_XY_TURN".into());
    };
    let n = OdometryNoise {
        k_d,
        k_lat,
        k_turn,
        k_drift,
        k_xy_turn,
    };
    n.validate().map_err(|e| e.to_string())?;
    Ok(NoiseArg(Some(n)))
}

impl FilterArgs {
    /// The settings for a JSONL input: the defaults chosen from what `events` carry
    /// ([`oberon_gpf::defaults`]), then the flags.
    pub fn config(&self, events: &[Event]) -> anyhow::Result<OfflineConfig> {
        self.apply(oberon_gpf::defaults::config_for(events))
    }

    /// `base` (or the `--config` file instead), then the flags.
    pub fn apply(&self, base: OfflineConfig) -> anyhow::Result<OfflineConfig> {
        let mut cfg = match &self.config {
            Some(p) => {
                let text = std::fs::read_to_string(p)
                    .with_context(|| format!("map: cannot read {}", p.display()))?;
                serde_json::from_str(&text)
                    .with_context(|| format!("map: bad configuration {}", p.display()))?
            }
            None => base,
        };
        if let Some(l) = self.labels {
            cfg.association.labels = l.into();
        }
        if let Some(r) = self.loop_rule {
            cfg.gpf.loop_rule = match r {
                Rule::CycleBasis => LoopRule::CycleBasis,
                Rule::Triangles => LoopRule::Triangles,
            };
        }
        if let Some(n) = self.project_every {
            anyhow::ensure!(n >= 1, "map: --project-every must be at least 1");
            cfg.gpf.schedule = SchedulePolicy::EveryObservations { n };
        }
        if let Some(s) = self.project_seconds {
            anyhow::ensure!(
                s > 0.0 && s.is_finite(),
                "map: --project-seconds must be > 0"
            );
            cfg.gpf.schedule = SchedulePolicy::EverySeconds { seconds: s };
        }
        cfg.initial_from_truth |= self.init_from_truth;
        if let Some(s) = self.sigma0 {
            anyhow::ensure!(s > 0.0 && s.is_finite(), "map: --sigma0 must be > 0");
            cfg.amf.sigma0_xy = s;
        }
        if let Some(q) = self.q_xy {
            anyhow::ensure!(q >= 0.0 && q.is_finite(), "map: --q-xy must be >= 0");
            cfg.amf.q_xy = q;
        }
        if let Some(q) = self.gpf_track_q {
            anyhow::ensure!(q >= 0.0 && q.is_finite(), "map: --gpf-track-q must be >= 0");
            cfg.gpf_track_q = q;
        }
        if let Some(g) = self.gate {
            anyhow::ensure!(g > 0.0 && g < 1.0, "map: --gate must be in (0, 1)");
            cfg.amf.gate_probability = g;
            cfg.association.gate_probability = g;
        }
        if let Some(s) = self.seed {
            cfg.seed = s;
        }
        match self.odometry_noise {
            Some(NoiseArg(Some(n))) => cfg.odometry = Some(n),
            Some(NoiseArg(None)) => {
                cfg.odometry = None;
                cfg.amf.odometry = None;
                cfg.amf.model = oberon_gpf::VehicleModel::Position;
            }
            None => {}
        }
        if let Some(g) = self.bridge_gap {
            anyhow::ensure!(g >= 0.0 && g.is_finite(), "map: --bridge-gap must be >= 0");
            cfg.gpf.pairing.max_bridge_gap = g;
            cfg.gpf.pairing.bridge = g > 0.0;
        }
        Ok(cfg)
    }
}

#[derive(Debug, Args)]
pub struct RunArgs {
    /// JSONL event file (see docs/mapping.md) or an MCAP log of the suite.
    #[arg(long, short = 'i', required_unless_present = "print_config")]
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

/// One run: the input's events (for a log, its truth), both filters' results, the
/// history, and the settings used.
pub struct Executed {
    pub events: Vec<Event>,
    pub result: OfflineResult,
    pub history: History,
    pub config: OfflineConfig,
    /// For a log: the mission time scale and where the mission came from.
    pub log: Option<(f64, Option<String>)>,
}

/// Reads the input and runs both filters: a JSONL file through the offline runner
/// (events sorted by time), a log of the suite through the live process's feed (see
/// [`super::log_input`]).
pub fn execute(input: &std::path::Path, filter: &FilterArgs) -> anyhow::Result<Executed> {
    if super::input::is_mcap(input)? {
        let r = super::log_input::run_log(input, filter)?;
        if !r.notes.damaged.is_empty() || r.notes.undecodable > 0 {
            eprintln!(
                "map run: {}: {} damaged parts skipped, {} messages not decodable",
                input.display(),
                r.notes.damaged.len(),
                r.notes.undecodable
            );
        }
        return Ok(Executed {
            events: r.events,
            result: r.result,
            history: r.history,
            config: r.config.mapper,
            log: Some((r.config.time_scale, r.mission)),
        });
    }
    let events = super::input::read_events(input)?;
    let cfg = filter.config(&events)?;
    let (result, history) = run_offline_with_history(&events, &cfg, true)
        .with_context(|| format!("map run: {}", input.display()))?;
    Ok(Executed {
        events,
        result,
        history,
        config: cfg,
        log: None,
    })
}

pub fn run(args: RunArgs) -> anyhow::Result<()> {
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
