//! `oberon gpf`: the mapper process (GPF and AMF side by side) on the bus.

use std::path::Path;

use clap::{Args, ValueEnum};
use oberon_app::mission;
use oberon_gpf::offline::{OfflineConfig, SeedPolicy};
use oberon_gpf::process::Gpf;
use oberon_gpf::{FeedConfig, LabelPolicy, LoopRule, SchedulePolicy};
use serde::Deserialize;

use super::launch::{run_builtin, VehicleArgs};

/// How the sensor's landmark labels are used.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Labels {
    /// Use the label as the landmark's identity.
    Trust,
    /// Associate by NIS gating as if there were no labels.
    Ignore,
}

impl From<Labels> for LabelPolicy {
    fn from(l: Labels) -> Self {
        match l {
            Labels::Trust => LabelPolicy::Trust,
            Labels::Ignore => LabelPolicy::Ignore,
        }
    }
}

/// The mission (`--mission`, default: the embedded pool trial) sets the labels, the
/// seed, the loop rule, the projection schedule and the vehicle's start in its
/// optional `[gpf]` table (else the start is `[pid.helm].start`).
#[derive(Debug, Args)]
pub struct GpfArgs {
    #[command(flatten)]
    pub common: VehicleArgs,
    /// Landmark labels: trust them (the default), or ignore them and associate by NIS
    /// gating. Overrides the mission's `labels`.
    #[arg(long, value_enum)]
    pub labels: Option<Labels>,
}

pub use oberon_mission::gpf::MissionGpf;

/// Only `[pid.helm].start`, the dead-reckoning origin the mission states.
#[derive(Debug, Default, Deserialize)]
struct MissionHelm {
    #[serde(default)]
    start: Option<[f64; 2]>,
}

/// Parses the `[gpf]` table of a mission's text (absent: defaults) and its checked
/// time scale; the start falls back to `[pid.helm].start`. `origin` names the file in
/// errors, which carry its line and key.
pub fn parse_mission(text: &str, origin: &str) -> anyhow::Result<MissionGpf> {
    let mut g: MissionGpf = mission::section(text, origin, &["gpf"])?;
    g.time_scale = Some(mission::time_scale(text, origin)?);
    if g.start.is_none() {
        g.start = mission::section::<MissionHelm>(text, origin, &["pid", "helm"])?.start;
    }
    Ok(g)
}

/// Applies a mission's `[gpf]` table and its time scale to `cfg`.
pub fn apply_mission_feed(cfg: &mut FeedConfig, m: &MissionGpf, file: &Path) -> anyhow::Result<()> {
    // Checked by `parse_mission` as the launcher checks it.
    if let Some(s) = m.time_scale {
        cfg.time_scale = s;
    }
    apply_mission(&mut cfg.mapper, m, file)
}

/// Applies a mission's `[gpf]` table to `cfg`.
pub fn apply_mission(cfg: &mut OfflineConfig, m: &MissionGpf, file: &Path) -> anyhow::Result<()> {
    let bad = |key: &str, what: &str| anyhow::anyhow!("{}: [gpf] {key}: {what}", file.display());
    // The same check the launcher makes when the mission loads.
    m.check().map_err(|(key, what)| bad(key, &what))?;
    if let Some(l) = &m.labels {
        cfg.association.labels = if l == "ignore" {
            LabelPolicy::Ignore
        } else {
            LabelPolicy::Trust
        };
    }
    if let Some(r) = &m.loop_rule {
        cfg.gpf.loop_rule = if r == "triangles" {
            LoopRule::Triangles
        } else {
            LoopRule::CycleBasis
        };
    }
    match (m.project_every, m.project_seconds) {
        (Some(n), _) => cfg.gpf.schedule = SchedulePolicy::EveryObservations { n },
        (None, Some(seconds)) => cfg.gpf.schedule = SchedulePolicy::EverySeconds { seconds },
        (None, None) => {}
    }
    if let Some(s) = &m.seed {
        cfg.seed = SeedPolicy::Fixed {
            landmark: s.landmark,
            x: s.x,
            y: s.y,
            var: s.var,
        };
    }
    if let Some(start) = m.start {
        cfg.amf.x0 = start;
    }
    if let Some(s) = m.start_sigma {
        cfg.amf.sigma0_xy = s;
    }
    Ok(())
}

pub fn run(args: GpfArgs) -> anyhow::Result<()> {
    run_builtin::<Gpf>(&args.common, "gpf", |m| {
        let origin = m.origin.to_string();
        let mut feed = FeedConfig::default();
        let g = parse_mission(&m.effective, &origin)?;
        apply_mission_feed(&mut feed, &g, Path::new(&origin))?;
        if let Some(l) = args.labels {
            feed.mapper.association.labels = l.into();
        }
        Ok(feed)
    })
}
