//! Options every client subcommand shares.

use std::path::PathBuf;

use clap::Args;
use oberon_client::Options;

#[derive(Debug, Clone, Args)]
pub struct ClientArgs {
    /// CommHub address.
    #[arg(long, env = "OBERON_HUB", default_value = oberon_client::DEFAULT_HUB)]
    pub hub: String,
    /// File holding the hub's token, when it has one.
    #[arg(long, env = "OBERON_TOKEN_FILE")]
    pub token_file: Option<PathBuf>,
}

impl ClientArgs {
    pub fn options(&self, name: &str) -> anyhow::Result<Options> {
        Ok(Options::new(name, &self.hub).token(super::read_token(self.token_file.as_ref())?))
    }
}
