//! `oberon launch`: runs a mission (as MOOS's pAntler does): the hub, then
//! every process of the mission file, each a separate OS process (this
//! binary re-executed, or any program the mission names); their output
//! prefixed with their names; restarts per policy; a summary at the end.
//! `--set KEY=VALUE` overrides a key of the mission for one run; `--check`
//! prints the mission as it would run and starts nothing.

mod child;
mod effective;
mod joins;
// The mission's parsing and checking is a library (the fuzz target uses it).
pub use oberon_mission::{embedded, link_tls, machine, mission, overrides, process_spec};
mod process_args;
mod program;
mod summary;
mod supervisor;
mod sys;

use std::path::PathBuf;
use std::time::Duration;

use anyhow::Context;
use clap::Args;

pub use process_args::{run_builtin, VehicleArgs};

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
    /// The address the hub listens on and every child is given (default:
    /// the --only machine's `hub`, else [launch].hub, else 127.0.0.1:7500;
    /// port 0 takes a free port).
    #[arg(long, env = "OBERON_HUB")]
    pub hub: Option<String>,
    /// Token file for the hub (needed to listen off loopback); handed to
    /// the hub and, as OBERON_TOKEN_FILE, to every child.
    #[arg(long, env = "OBERON_TOKEN_FILE")]
    pub token_file: Option<PathBuf>,
    /// Run one machine's share of the mission: a `[[machine]]` name (its
    /// hub, zenoh bridge and groups) or a process group; the hub always
    /// starts.
    #[arg(long)]
    pub only: Option<String>,
    /// Set a mission key for this run, checked as if the file said it
    /// (repeatable): psd.listen=127.0.0.1:0, mission.time_scale=4,
    /// process.sim.enabled=false, process[2].env.RUST_LOG=debug. VALUE is
    /// a TOML value, or else a string.
    #[arg(long = "set", value_name = "KEY=VALUE", value_parser = overrides::parse_arg)]
    pub set: Vec<overrides::SetArg>,
    /// Print the mission as it will run (overrides applied, each process's
    /// command line) and exit without starting anything; the exit status
    /// says whether the mission is good.
    #[arg(long)]
    pub check: bool,
}

pub fn run(args: LaunchArgs) -> anyhow::Result<()> {
    let _log = crate::logging::init("launch");
    let mut mission = mission::load_with(args.mission.as_deref(), &args.set)?;
    let machine = select(&mut mission, args.only.as_deref())?;
    let exe = std::env::current_exe().context("cannot find the oberon binary to re-execute")?;
    // Every program is found before anything starts.
    let programs = program::resolve_all(&mission, &exe)?;
    let mission_path = match &args.mission {
        Some(p) => Some(
            std::fs::canonicalize(p)
                .with_context(|| format!("cannot resolve the mission path {}", p.display()))?,
        ),
        None => None,
    };
    if let Some(d) = args.duration {
        oberon_protocol::units::check_seconds(d, false)
            .map_err(|e| anyhow::anyhow!("--duration must be a time: {e}"))?;
    }
    let duration = args.duration.or(mission.info.duration);
    let wall_duration = duration.map(|d| Duration::from_secs_f64(d / mission.info.time_scale));
    let log_dir = args
        .log_dir
        .clone()
        .unwrap_or_else(|| PathBuf::from(&mission.launch.log_dir));
    let token_file = args
        .token_file
        .clone()
        .or_else(|| machine.as_ref().and_then(|m| m.token_file.clone()));
    let token_file = match &token_file {
        Some(p) => {
            // Read it now so that a bad file fails here, not in every child.
            let token = crate::cmd::read_token(Some(p))?;
            let abs = std::fs::canonicalize(p)
                .with_context(|| format!("cannot resolve the token file {}", p.display()))?;
            Some((abs, token))
        }
        None => None,
    };
    let tls = link_tls(&mission, machine.as_ref())?;
    let hub = match (&args.hub, machine.as_ref().and_then(|m| m.hub.clone())) {
        (Some(h), _) => h.clone(),
        (None, Some(h)) => h,
        (None, None) => mission
            .launch
            .hub
            .clone()
            .unwrap_or_else(|| oberon_client::DEFAULT_HUB.to_owned()),
    };
    if args.check {
        let plan = effective::Check {
            mission: &mission,
            programs: &programs,
            hub: &hub,
            token_file: token_file.as_ref().map(|(p, _)| p.as_path()),
            tls: tls.as_ref(),
            log_dir: &log_dir,
            duration,
        };
        print!("{}", plan.render());
        return Ok(());
    }
    let wants_log_dir = mission.processes.iter().any(|p| p.enabled && p.log_dir);
    if wants_log_dir {
        std::fs::create_dir_all(&log_dir)
            .with_context(|| format!("cannot create the log directory {}", log_dir.display()))?;
    }
    let log_dir = std::fs::canonicalize(&log_dir).unwrap_or(log_dir);
    // With overrides the processes read the mission as it runs, not the file.
    let written = effective::File::write(&mission)?;
    let wants_mission = mission.processes.iter().any(|p| p.enabled && p.mission);
    let (mission_path, mission_file) = match (&written, mission_path, wants_mission) {
        (Some(w), _, _) => (Some(w.path().to_owned()), Some(w.path().to_owned())),
        (None, Some(p), _) => (Some(p.clone()), Some(p)),
        (None, None, false) => (None, None),
        (None, None, true) => {
            // The embedded mission has no file: keep a copy with the logs.
            std::fs::create_dir_all(&log_dir)
                .with_context(|| format!("cannot create {}", log_dir.display()))?;
            let copy = log_dir.join("pool-trial.toml");
            std::fs::write(&copy, embedded::POOL_TRIAL)
                .with_context(|| format!("cannot write {}", copy.display()))?;
            (None, Some(copy))
        }
    };
    let hub_zenoh = machine
        .as_ref()
        .and_then(|m| m.zenoh.as_ref())
        .map(|z| z.hub_args())
        .unwrap_or_default();
    let plan = supervisor::Plan {
        exe,
        hub,
        hub_zenoh,
        mission,
        programs,
        mission_path,
        mission_file,
        token_file,
        tls,
        log_dir,
        wall_duration,
    };
    let report =
        crate::runtime::block_on(supervisor::run(plan, crate::runtime::shutdown_signal()))??;
    drop(written);
    print!("{}", report.render());
    let failures = report.failures();
    anyhow::ensure!(
        failures == 0,
        "{failures} process(es) of the mission failed"
    );
    Ok(())
}

/// The TLS of the hub link: the machine's table, else `[launch.tls]`; its
/// files are read now, so that a bad one fails before anything starts.
fn link_tls(
    mission: &mission::Mission,
    machine: Option<&machine::MachineSpec>,
) -> anyhow::Result<Option<link_tls::LinkTls>> {
    let from_machine = machine.and_then(|m| {
        let i = mission.machines.iter().position(|x| x.name == m.name)?;
        Some((m.tls.clone()?, format!("machine[{i}].tls")))
    });
    let Some((tls, key)) =
        from_machine.or_else(|| Some((mission.launch.tls.clone()?, "launch.tls".to_owned())))
    else {
        return Ok(None);
    };
    tls.check_files()
        .map_err(|(k, m)| mission.error_at(&format!("{key}.{k}"), m))?;
    Ok(Some(tls))
}

/// Applies `--only NAME`: a machine runs its groups with its hub settings;
/// a bare group runs its processes under a plain hub. Returns the machine.
fn select(
    mission: &mut mission::Mission,
    only: Option<&str>,
) -> anyhow::Result<Option<machine::MachineSpec>> {
    let Some(only) = only else {
        if !mission.machines.is_empty() {
            let names: Vec<&str> = mission.machines.iter().map(|m| m.name.as_str()).collect();
            tracing::info!(
                "{} places processes on machines {}: running them all here under one hub (--only MACHINE runs one machine's share)",
                mission.origin,
                names.join(", ")
            );
        }
        return Ok(None);
    };
    let by_name = mission.machines.iter().position(|m| m.name == only);
    let by_group = mission
        .machines
        .iter()
        .position(|m| m.groups().iter().any(|g| g == only));
    let (machine, groups) = match (by_name, by_group) {
        (Some(i), _) => (Some(i), mission.machines[i].groups()),
        (None, Some(i)) => (Some(i), vec![only.to_owned()]),
        (None, None) => (None, vec![only.to_owned()]),
    };
    let in_group = |p: &mission::ProcessSpec| {
        p.group
            .as_ref()
            .is_some_and(|g| groups.iter().any(|x| x == g))
    };
    // A machine may run its hub alone (a base station bridging to zenoh);
    // a bare group with no process is a typo.
    anyhow::ensure!(
        machine.is_some() || mission.processes.iter().any(in_group),
        "--only {only}: no process of {} is in group {only:?} and no machine is named so",
        mission.origin
    );
    // Processes of other groups run on other machines: keep them out.
    for p in mission.processes.iter_mut().filter(|p| !in_group(p)) {
        p.enabled = false;
    }
    let Some(i) = machine else { return Ok(None) };
    let spec = mission.machines[i].clone();
    if let Some(z) = &spec.zenoh {
        z.check_files()
            .map_err(|(k, m)| mission.error_at(&format!("machine[{i}].zenoh.{k}"), m))?;
    }
    if let Some(t) = &spec.token_file {
        crate::cmd::read_token(Some(t))
            .map_err(|e| mission.error_at(&format!("machine[{i}].token_file"), format!("{e:#}")))?;
    }
    Ok(Some(spec))
}
