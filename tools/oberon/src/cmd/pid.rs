//! `oberon pid`: yaw and depth PID with the waypoint helm (the mission's `[pid]`).

use clap::Args;

use super::launch::VehicleArgs;

#[derive(Debug, Args)]
pub struct PidArgs {
    #[command(flatten)]
    pub common: VehicleArgs,
}

pub fn run(args: PidArgs) -> anyhow::Result<()> {
    let name = args.common.name_or("pid");
    let _log = crate::logging::init(&name);
    let mission = super::launch::mission::load(args.common.mission.as_deref())?;
    let config = oberon_pid::Config {
        comms: args.common.client.options(&name)?,
        time_scale: mission.info.time_scale,
        settings: mission.pid,
    };
    crate::runtime::block_on(oberon_pid::run(config, crate::runtime::shutdown_signal()))??;
    Ok(())
}
