//! Options the vehicle processes (sim, sampler, vsi, pid) share: the hub,
//! the mission file their section comes from, and their name on the bus.

use std::path::PathBuf;

use clap::Args;

use super::mission::{self, Mission};
use crate::cmd::client_args::ClientArgs;

#[derive(Debug, Clone, Args)]
pub struct VehicleArgs {
    #[command(flatten)]
    pub client: ClientArgs,
    /// Mission file to take settings from; default: the embedded pool trial.
    #[arg(long, env = "OBERON_MISSION")]
    pub mission: Option<PathBuf>,
    /// Name on the bus (default: the subcommand's name).
    #[arg(long)]
    pub name: Option<String>,
}

impl VehicleArgs {
    pub fn name_or(&self, default: &str) -> String {
        self.name.clone().unwrap_or_else(|| default.to_owned())
    }

    pub fn mission(&self) -> anyhow::Result<Mission> {
        Ok(mission::load(self.mission.as_deref())?)
    }
}
