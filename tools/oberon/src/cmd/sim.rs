//! `oberon sim`: the world and the vehicle (the mission's `[sim]`).

use clap::Args;

use super::launch::VehicleArgs;

#[derive(Debug, Args)]
pub struct SimArgs {
    #[command(flatten)]
    pub common: VehicleArgs,
}

pub fn run(args: SimArgs) -> anyhow::Result<()> {
    let name = args.common.name_or("sim");
    let _log = crate::logging::init(&name);
    let mission = super::launch::mission::load(args.common.mission.as_deref())?;
    let config = oberon_sim::Config {
        comms: args.common.client.options(&name)?,
        time_scale: mission.info.time_scale,
        settings: mission.sim,
    };
    crate::runtime::block_on(oberon_sim::run(config, crate::runtime::shutdown_signal()))??;
    Ok(())
}
