//! `oberon hub`: the CommHub.

use std::io::Write;
use std::path::PathBuf;
use std::time::Duration;

use anyhow::Context;
use clap::Args;
use oberon_client::{ZenohAuth, ZenohTls};
use oberon_hub::bridge::BridgeConfig;
use oberon_hub::{Hub, HubConfig, HubTls, ReplayRule};

#[derive(Debug, Args)]
pub struct HubArgs {
    /// Address to listen on; a non-loopback address needs --token-file.
    #[arg(long, default_value = oberon_client::DEFAULT_HUB)]
    pub listen: String,
    /// File holding the token every client must present.
    #[arg(long)]
    pub token_file: Option<PathBuf>,
    /// The hub's certificate chain (PEM, leaf first): TLS on every TCP
    /// connection from its first byte; clients need --tls-ca.
    #[arg(long, requires = "tls_key")]
    pub tls_cert: Option<PathBuf>,
    /// The private key (PEM) of --tls-cert.
    #[arg(long, requires = "tls_cert")]
    pub tls_key: Option<PathBuf>,
    /// Mutual TLS: every client must present a certificate signed by this
    /// CA (PEM).
    #[arg(long, requires = "tls_cert")]
    pub tls_client_ca: Option<PathBuf>,
    /// Largest frame accepted, bytes.
    #[arg(long, default_value_t = oberon_protocol::DEFAULT_MAX_FRAME)]
    pub max_frame: usize,
    /// Seconds of silence after which a link is taken as dead (at least 2:
    /// the hub pings every second).
    #[arg(long, default_value_t = 5.0)]
    pub ping_timeout: f64,
    /// The longest ping timeout a client may ask for (the logger asks for
    /// 30 s, so that a short stall does not cost its queue), seconds.
    #[arg(long, default_value_t = HubConfig::default().max_ping_timeout.as_secs_f64())]
    pub max_ping_timeout: f64,
    /// Bytes queued for all receivers together (a client's queue request
    /// is capped by it too).
    #[arg(long, default_value_t = HubConfig::default().queue_budget)]
    pub queue_budget: usize,
    /// Seconds a frame may take from its first byte to its last.
    #[arg(long, default_value_t = HubConfig::default().frame_deadline.as_secs_f64())]
    pub frame_deadline: f64,
    /// Subscription filters one process may hold.
    #[arg(long, default_value_t = HubConfig::default().max_subscriptions)]
    pub max_subscriptions: usize,
    /// Connections open at once.
    #[arg(long, default_value_t = HubConfig::default().max_connections)]
    pub max_connections: usize,
    /// Connections still in the handshake at once.
    #[arg(long, default_value_t = HubConfig::default().max_handshakes)]
    pub max_handshakes: usize,
    /// Who may replay (send under other processes' names): `off`; `on`
    /// (never under a process live on this hub); `live` (live ones too).
    /// Default: `live` without a token, `off` with one.
    #[arg(long, value_parser = parse_replay)]
    pub replay: Option<ReplayRule>,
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
    #[command(flatten)]
    pub security: ZenohSecurityArgs,
}

/// TLS and user/password authentication of the zenoh links (issue 7).
/// Passwords come from files only, never from the command line.
#[derive(Debug, Clone, Default, Args)]
pub struct ZenohSecurityArgs {
    /// CA certificate (PEM) that signed the other machines' certificates;
    /// checked when connecting to tls/ endpoints.
    #[arg(long, requires = "zenoh")]
    pub zenoh_tls_ca: Option<PathBuf>,
    /// This machine's certificate (PEM), presented on tls/ listen endpoints
    /// (and when connecting, with --zenoh-tls-mtls).
    #[arg(long, requires_all = ["zenoh", "zenoh_tls_key"])]
    pub zenoh_tls_cert: Option<PathBuf>,
    /// The private key (PEM) of --zenoh-tls-cert.
    #[arg(long, requires_all = ["zenoh", "zenoh_tls_cert"])]
    pub zenoh_tls_key: Option<PathBuf>,
    /// Mutual TLS: connecting machines must present a certificate signed by
    /// --zenoh-tls-ca too.
    #[arg(long, requires = "zenoh")]
    pub zenoh_tls_mtls: bool,
    /// Do not check that a peer's certificate names the host connected to.
    #[arg(long, requires = "zenoh")]
    pub zenoh_tls_no_verify_name: bool,
    /// User name this machine presents when it connects (zenoh usrpwd).
    #[arg(long, requires_all = ["zenoh", "zenoh_password_file"])]
    pub zenoh_user: Option<String>,
    /// File holding the password of --zenoh-user.
    #[arg(long, requires_all = ["zenoh", "zenoh_user"])]
    pub zenoh_password_file: Option<PathBuf>,
    /// File of `user:password` lines: the machines allowed to connect here.
    #[arg(long, requires = "zenoh")]
    pub zenoh_users_file: Option<PathBuf>,
}

impl ZenohSecurityArgs {
    /// The TLS settings, if any TLS flag was given.
    pub fn tls(&self) -> Option<ZenohTls> {
        let any = self.zenoh_tls_ca.is_some()
            || self.zenoh_tls_cert.is_some()
            || self.zenoh_tls_mtls
            || self.zenoh_tls_no_verify_name;
        any.then(|| ZenohTls {
            ca: self.zenoh_tls_ca.clone(),
            cert: self.zenoh_tls_cert.clone(),
            key: self.zenoh_tls_key.clone(),
            mtls: self.zenoh_tls_mtls,
            verify_name: !self.zenoh_tls_no_verify_name,
        })
    }

    /// The user/password settings, if any was given.
    pub fn auth(&self) -> Option<ZenohAuth> {
        let any = self.zenoh_user.is_some() || self.zenoh_users_file.is_some();
        any.then(|| ZenohAuth {
            user: self.zenoh_user.clone(),
            password_file: self.zenoh_password_file.clone(),
            users_file: self.zenoh_users_file.clone(),
        })
    }
}

fn parse_replay(text: &str) -> Result<ReplayRule, String> {
    match text {
        "off" => Ok(ReplayRule::Off),
        "on" => Ok(ReplayRule::On),
        "live" => Ok(ReplayRule::Live),
        other => Err(format!("{other:?} is not off, on or live")),
    }
}

pub fn run(args: HubArgs) -> anyhow::Result<()> {
    let _log = crate::logging::init("commhub");
    // The hub pings every second; a link needs a second chance to answer.
    anyhow::ensure!(
        args.ping_timeout.is_finite()
            && args.ping_timeout >= 2.0
            && args.ping_timeout <= oberon_protocol::units::MAX_SECONDS,
        "commhub: --ping-timeout must be at least 2 seconds (twice the ping interval) and at \
         most {:e}, not {}",
        oberon_protocol::units::MAX_SECONDS,
        args.ping_timeout
    );
    // Granted in ms as a u32.
    anyhow::ensure!(
        args.max_ping_timeout.is_finite()
            && args.max_ping_timeout >= 2.0
            && args.max_ping_timeout <= 3600.0,
        "commhub: --max-ping-timeout must be within [2, 3600] seconds, not {}",
        args.max_ping_timeout
    );
    // Sent to clients as a u32 in the welcome; below 1 KiB no hello fits.
    anyhow::ensure!(
        (1024..=u32::MAX as usize).contains(&args.max_frame),
        "commhub: --max-frame must be within [1024, {}] bytes, not {}",
        u32::MAX,
        args.max_frame
    );
    let frame_deadline = Duration::try_from_secs_f64(args.frame_deadline)
        .ok()
        .filter(|d| !d.is_zero() && *d <= Duration::from_secs(3600))
        .with_context(|| {
            format!(
                "commhub: --frame-deadline must be more than 0 and at most 3600 seconds, not {}",
                args.frame_deadline
            )
        })?;
    for (flag, value) in [
        ("--queue-budget", args.queue_budget),
        ("--max-subscriptions", args.max_subscriptions),
        ("--max-connections", args.max_connections),
        ("--max-handshakes", args.max_handshakes),
    ] {
        anyhow::ensure!(value > 0, "commhub: {flag} must be at least 1, not 0");
    }
    let config = HubConfig {
        listen: args.listen.clone(),
        token: super::read_token(args.token_file.as_ref())?,
        max_frame: args.max_frame,
        ping_timeout: Duration::from_secs_f64(args.ping_timeout),
        max_ping_timeout: Duration::from_secs_f64(args.max_ping_timeout),
        queue_budget: args.queue_budget,
        frame_deadline,
        max_subscriptions: args.max_subscriptions,
        max_connections: args.max_connections,
        max_handshakes: args.max_handshakes,
        replay: args.replay.unwrap_or_default(),
        tls: match (&args.tls_cert, &args.tls_key) {
            (Some(cert), Some(key)) => Some(HubTls {
                cert: cert.clone(),
                key: key.clone(),
                client_ca: args.tls_client_ca.clone(),
            }),
            _ => None,
        },
        zenoh: args.zenoh.then(|| BridgeConfig {
            mode: args.zenoh_mode.clone(),
            connect: args.zenoh_connect.clone(),
            listen: args.zenoh_listen.clone(),
            domain: args.domain.clone(),
            multicast: args.zenoh_multicast,
            lease_ms: args.zenoh_lease_ms,
            tls: args.security.tls(),
            auth: args.security.auth(),
        }),
        ..HubConfig::default()
    };
    if !args.zenoh {
        return crate::runtime::block_on(serve(config))?;
    }
    // Before any thread starts: zenoh reads it when its first runtime does.
    if oberon_hub::bridge::runtime::use_hub_layout() {
        tracing::debug!(
            "zenoh bridge: {}={}",
            oberon_hub::bridge::runtime::VAR,
            oberon_hub::bridge::runtime::LAYOUT
        );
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
