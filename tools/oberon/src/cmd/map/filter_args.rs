//! The filter settings that `map run` and `map plot` share, as flags, and
//! the mapper configuration they make for an input.

use std::path::PathBuf;

use anyhow::Context;
use clap::{Args, ValueEnum};
use oberon_gpf::motion::OdometryNoise;
use oberon_gpf::offline::{OfflineConfig, SeedPolicy};
use oberon_gpf::{Event, LoopRule, SchedulePolicy};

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
    /// time-based random walk (`--q-xy`), no bridging, the stated range sigma and no
    /// range-bias state, as before issue 15.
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
                cfg.amf.range_bias_sigma = None;
                cfg.range_noise = None;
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
