//! `oberon launch`: runs a mission (as MOOS's pAntler does): the hub, then
//! every process of the mission file, each a separate OS process
//! re-executing this binary; their output prefixed with their names;
//! restarts per policy; a summary at the end.

mod child;
pub mod locate;
pub mod mission;
mod process_args;
mod summary;
mod supervisor;
mod sys;

use std::path::PathBuf;
use std::time::Duration;

use anyhow::Context;
use clap::Args;

pub use process_args::VehicleArgs;

#[derive(Debug, Args)]
pub struct LaunchArgs {
    /// Mission file (TOML); default: the embedded missions/pool-trial.toml.
    pub mission: Option<PathBuf>,
    /// End the mission after this many seconds of mission time
    /// (overrides [mission].duration).
    #[arg(long)]
    pub duration: Option<f64>,
    /// Directory for processes that write logs (overrides [launch].log_dir).
    #[arg(long)]
    pub log_dir: Option<PathBuf>,
    /// The address the hub listens on and every child is given.
    #[arg(long, env = "OBERON_HUB", default_value = oberon_protocol::DEFAULT_HUB)]
    pub hub: String,
    /// Token file for the hub (needed to listen off loopback); handed to
    /// the hub and, as OBERON_TOKEN_FILE, to every child.
    #[arg(long, env = "OBERON_TOKEN_FILE")]
    pub token_file: Option<PathBuf>,
    /// Start only the processes of this group (one machine's share of a
    /// mission); the hub always starts.
    #[arg(long)]
    pub only: Option<String>,
}

pub fn run(args: LaunchArgs) -> anyhow::Result<()> {
    let _log = crate::logging::init("launch");
    let mut mission = mission::load(args.mission.as_deref())?;
    if let Some(group) = &args.only {
        let in_group = |p: &mission::ProcessSpec| p.group.as_deref() == Some(group.as_str());
        anyhow::ensure!(
            mission.processes.iter().any(in_group),
            "--only {group}: no process of {} is in group {group:?}",
            mission.origin
        );
        // Processes of other groups run on other machines: keep them out.
        for p in mission.processes.iter_mut().filter(|p| !in_group(p)) {
            p.enabled = false;
        }
    }
    let mission_path = match &args.mission {
        Some(p) => Some(
            std::fs::canonicalize(p)
                .with_context(|| format!("cannot resolve the mission path {}", p.display()))?,
        ),
        None => None,
    };
    if let Some(d) = args.duration {
        anyhow::ensure!(
            d.is_finite() && d > 0.0,
            "--duration must be a positive number of seconds, not {d}"
        );
    }
    let duration = args.duration.or(mission.info.duration);
    let wall_duration = duration.map(|d| Duration::from_secs_f64(d / mission.info.time_scale));
    let log_dir = args
        .log_dir
        .clone()
        .unwrap_or_else(|| PathBuf::from(&mission.launch.log_dir));
    if mission.processes.iter().any(|p| p.enabled && p.log_dir) {
        std::fs::create_dir_all(&log_dir)
            .with_context(|| format!("cannot create the log directory {}", log_dir.display()))?;
    }
    let log_dir = std::fs::canonicalize(&log_dir).unwrap_or(log_dir);
    let wants_mission = mission.processes.iter().any(|p| p.enabled && p.mission);
    let mission_file = match (&mission_path, wants_mission) {
        (Some(p), _) => Some(p.clone()),
        (None, false) => None,
        (None, true) => {
            // The embedded mission has no file: keep a copy with the logs.
            std::fs::create_dir_all(&log_dir)
                .with_context(|| format!("cannot create {}", log_dir.display()))?;
            let copy = log_dir.join("pool-trial.toml");
            std::fs::write(&copy, mission::POOL_TRIAL)
                .with_context(|| format!("cannot write {}", copy.display()))?;
            Some(copy)
        }
    };
    let token_file = match &args.token_file {
        Some(p) => {
            // Read it now so that a bad file fails here, not in every child.
            let token = crate::cmd::read_token(Some(p))?;
            let abs = std::fs::canonicalize(p)
                .with_context(|| format!("cannot resolve the token file {}", p.display()))?;
            Some((abs, token))
        }
        None => None,
    };
    let exe = std::env::current_exe().context("cannot find the oberon binary to re-execute")?;
    let plan = supervisor::Plan {
        exe,
        hub: args.hub.clone(),
        mission,
        mission_path,
        mission_file,
        token_file,
        log_dir,
        wall_duration,
    };
    let report =
        crate::runtime::block_on(supervisor::run(plan, crate::runtime::shutdown_signal()))??;
    print!("{}", report.render());
    let failures = report.failures();
    anyhow::ensure!(
        failures == 0,
        "{failures} process(es) of the mission failed"
    );
    Ok(())
}
