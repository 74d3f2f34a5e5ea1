//! `oberon sampler`: gyro and pressure sensor (the mission's `[sampler]`).

use clap::Args;

use super::launch::{run_builtin, VehicleArgs};

#[derive(Debug, Args)]
pub struct SamplerArgs {
    #[command(flatten)]
    pub common: VehicleArgs,
}

pub fn run(args: SamplerArgs) -> anyhow::Result<()> {
    run_builtin::<oberon_sampler::Sampler>(&args.common, "sampler", |m| Ok(m.sampler.clone()))
}
