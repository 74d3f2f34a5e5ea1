//! `oberon sampler`: gyro and pressure sensor (the mission's `[sampler]`).

use clap::Args;

use super::launch::VehicleArgs;

#[derive(Debug, Args)]
pub struct SamplerArgs {
    #[command(flatten)]
    pub common: VehicleArgs,
}

pub fn run(args: SamplerArgs) -> anyhow::Result<()> {
    let name = args.common.name_or("sampler");
    let _log = crate::logging::init(&name);
    let mission = args.common.mission()?;
    let config = oberon_sampler::Config {
        comms: args.common.client.options(&name)?,
        time_scale: mission.info.time_scale,
        settings: mission.sampler,
    };
    crate::runtime::block_on(oberon_sampler::run(
        config,
        crate::runtime::shutdown_signal(),
    ))??;
    Ok(())
}
