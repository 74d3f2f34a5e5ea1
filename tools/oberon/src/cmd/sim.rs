//! `oberon sim`: the world and the vehicle (the mission's `[sim]`).

use clap::Args;

use super::launch::{run_builtin, VehicleArgs};

#[derive(Debug, Args)]
pub struct SimArgs {
    #[command(flatten)]
    pub common: VehicleArgs,
}

pub fn run(args: SimArgs) -> anyhow::Result<()> {
    run_builtin::<oberon_sim::Sim>(&args.common, "sim", |m| Ok(m.sim.clone()))
}
