//! `oberon vsi`: the blackboard (the mission's `[vsi]`).

use clap::Args;

use super::launch::VehicleArgs;

#[derive(Debug, Args)]
pub struct VsiArgs {
    #[command(flatten)]
    pub common: VehicleArgs,
}

pub fn run(args: VsiArgs) -> anyhow::Result<()> {
    let name = args.common.name_or("vsi");
    let _log = crate::logging::init(&name);
    let mission = super::launch::mission::load(args.common.mission.as_deref())?;
    let config = oberon_vsi::Config {
        comms: args.common.client.options(&name)?,
        time_scale: mission.info.time_scale,
        settings: mission.vsi,
    };
    crate::runtime::block_on(oberon_vsi::run(config, crate::runtime::shutdown_signal()))??;
    Ok(())
}
