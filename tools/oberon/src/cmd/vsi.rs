//! `oberon vsi`: the blackboard (the mission's `[vsi]`).

use clap::Args;

use super::launch::{run_builtin, VehicleArgs};

#[derive(Debug, Args)]
pub struct VsiArgs {
    #[command(flatten)]
    pub common: VehicleArgs,
}

pub fn run(args: VsiArgs) -> anyhow::Result<()> {
    run_builtin::<oberon_vsi::Vsi>(&args.common, "vsi", |m| Ok(m.vsi.clone()))
}
