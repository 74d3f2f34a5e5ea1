//! `oberon hub`: the CommHub.

use std::io::Write;
use std::path::PathBuf;
use std::time::Duration;

use anyhow::Context;
use clap::Args;
use oberon_hub::{Hub, HubConfig};

#[derive(Debug, Args)]
pub struct HubArgs {
    /// Address to listen on; a non-loopback address needs --token-file.
    #[arg(long, default_value = oberon_protocol::DEFAULT_HUB)]
    pub listen: String,
    /// File holding the token every client must present.
    #[arg(long)]
    pub token_file: Option<PathBuf>,
    /// Largest frame accepted, bytes.
    #[arg(long, default_value_t = oberon_protocol::DEFAULT_MAX_FRAME)]
    pub max_frame: usize,
    /// Seconds of silence after which a link is taken as dead (at least 2:
    /// the hub pings every second).
    #[arg(long, default_value_t = 5.0)]
    pub ping_timeout: f64,
}

pub fn run(args: HubArgs) -> anyhow::Result<()> {
    let _log = crate::logging::init("commhub");
    // The hub pings every second; a link needs a second chance to answer.
    anyhow::ensure!(
        args.ping_timeout.is_finite() && args.ping_timeout >= 2.0,
        "commhub: --ping-timeout must be at least 2 seconds (twice the ping interval), not {}",
        args.ping_timeout
    );
    let config = HubConfig {
        listen: args.listen.clone(),
        token: super::read_token(args.token_file.as_ref())?,
        max_frame: args.max_frame,
        ping_timeout: Duration::from_secs_f64(args.ping_timeout),
        ..HubConfig::default()
    };
    crate::runtime::block_on(async move {
        let hub = Hub::bind(config).await?;
        // Tests and the launcher read this line to learn a port-0 address.
        println!("commhub listening on {}", hub.local_addr());
        std::io::stdout().flush().context("stdout")?;
        tracing::info!(listen = %hub.local_addr(), "commhub listening");
        hub.run(crate::runtime::shutdown_signal()).await;
        tracing::info!("commhub stopped");
        Ok(())
    })?
}
