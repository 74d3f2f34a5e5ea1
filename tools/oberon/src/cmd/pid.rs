//! `oberon pid`: yaw and depth PID with the waypoint helm (the mission's `[pid]`).

use clap::Args;

use super::launch::{run_builtin, VehicleArgs};

#[derive(Debug, Args)]
pub struct PidArgs {
    #[command(flatten)]
    pub common: VehicleArgs,
}

pub fn run(args: PidArgs) -> anyhow::Result<()> {
    run_builtin::<oberon_pid::Controller>(&args.common, "pid", |m| Ok(m.pid.clone()))
}
