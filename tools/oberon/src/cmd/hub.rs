//! `oberon hub`: the CommHub.

use std::io::Write;
use std::path::PathBuf;
use std::time::Duration;

use anyhow::Context;
use clap::Args;
use oberon_hub::bridge::BridgeConfig;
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
    /// Bridge TCP and zenoh both ways.
    #[arg(long)]
    pub zenoh: bool,
    /// zenoh mode: peer, client or router.
    #[arg(long, default_value = "peer", requires = "zenoh")]
    pub zenoh_mode: String,
    /// zenoh endpoint to connect to, such as tcp/10.0.0.2:7447 (repeatable).
    #[arg(long, requires = "zenoh")]
    pub zenoh_connect: Vec<String>,
    /// zenoh endpoint to listen on, such as tcp/127.0.0.1:7447 (repeatable).
    #[arg(long, requires = "zenoh")]
    pub zenoh_listen: Vec<String>,
    /// Turn zenoh's multicast scouting on (off: explicit endpoints only).
    #[arg(long, requires = "zenoh")]
    pub zenoh_multicast: bool,
    /// zenoh link lease in milliseconds: a peer silent this long is gone
    /// (zenoh's default: 10000).
    #[arg(long, requires = "zenoh")]
    pub zenoh_lease_ms: Option<u64>,
    /// Key prefix chunk that separates suites sharing a zenoh network.
    #[arg(long, default_value = "default", requires = "zenoh")]
    pub domain: String,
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
        zenoh: args.zenoh.then(|| BridgeConfig {
            mode: args.zenoh_mode.clone(),
            connect: args.zenoh_connect.clone(),
            listen: args.zenoh_listen.clone(),
            domain: args.domain.clone(),
            multicast: args.zenoh_multicast,
            lease_ms: args.zenoh_lease_ms,
        }),
        ..HubConfig::default()
    };
    if !args.zenoh {
        return crate::runtime::block_on(serve(config))?;
    }
    // zenoh needs a multi-thread runtime; one worker runs the whole hub.
    let runtime = tokio::runtime::Builder::new_multi_thread()
        .worker_threads(1)
        .enable_all()
        .build()
        .context("cannot start the tokio runtime")?;
    runtime.block_on(async { tokio::spawn(serve(config)).await })?
}

async fn serve(config: HubConfig) -> anyhow::Result<()> {
    let hub = Hub::bind(config).await?;
    // Tests and the launcher read this line to learn a port-0 address.
    println!("commhub listening on {}", hub.local_addr());
    std::io::stdout().flush().context("stdout")?;
    tracing::info!(listen = %hub.local_addr(), "commhub listening");
    hub.run(crate::runtime::shutdown_signal()).await;
    tracing::info!("commhub stopped");
    Ok(())
}
