//! oberon-hub: the CommHub. It accepts processes over TCP, routes their
//! CMessages by broadcast and point to point through per-process filters,
//! manages joins and leaves, and publishes its own status.
//!
//! All routing state is one router behind a lock (`router.rs`): a link's
//! reader routes its own frames under it and writes to idle receivers;
//! the event task (spawned, never the `block_on` future) handles joins,
//! leaves, the bridge and the tick. `link.rs` reads and writes,
//! `queue.rs` bounds every receiver. The hub decodes headers only and
//! forwards frame bytes unchanged. It must not decode payloads.

pub mod bridge;
mod events;
mod fasthash;
mod gates;
/// The criterion bench's driver of the real router; not part of the
/// hub's API (enabled by the `bench-harness` feature the bench asks for).
#[cfg(any(test, feature = "bench-harness"))]
pub mod harness;
mod link;
mod queue;
mod route_memo;
mod router;
mod status;
pub mod table;
mod tls;

pub use queue::{Batch, Budget, LinkQueue};
pub use status::{Counters, RateWindow, Rates};
pub use tls::HubTls;

use std::future::Future;
use std::net::SocketAddr;
use std::sync::Arc;
use std::time::Duration;

use oberon_protocol::DEFAULT_MAX_FRAME;
use tokio::net::TcpListener;
use tokio::sync::mpsc;

/// The shortest ping timeout: the hub pings every second and a link
/// needs a second chance to answer.
pub const MIN_PING_TIMEOUT: Duration = Duration::from_secs(2);

/// How the hub runs.
#[derive(Debug, Clone)]
pub struct HubConfig {
    pub listen: String,
    /// Required of every client when set; required to be set for any
    /// non-loopback listen address.
    pub token: Option<String>,
    pub max_frame: usize,
    /// A link silent for this long is dead.
    pub ping_timeout: Duration,
    /// The longest ping timeout a client may ask for (`Control::PingTimeout`);
    /// requests are clamped to [`MIN_PING_TIMEOUT`, this].
    pub max_ping_timeout: Duration,
    /// Upper bounds on the queue a client may ask for.
    pub max_queue_frames: u32,
    pub max_queue_bytes: u64,
    /// Bytes queued for all receivers together; a client's queue request
    /// is capped by it too.
    pub queue_budget: usize,
    /// A frame once begun must be whole within this.
    pub frame_deadline: Duration,
    /// Filters one process may hold.
    pub max_subscriptions: usize,
    /// Connections open at once, and of them still in the handshake.
    pub max_connections: usize,
    pub max_handshakes: usize,
    /// Who may replay (send under other sources).
    pub replay: ReplayRule,
    /// Bridge TCP and zenoh both ways (issue 7).
    pub zenoh: Option<bridge::BridgeConfig>,
    /// TLS on every TCP connection, from its first byte.
    pub tls: Option<HubTls>,
}

impl Default for HubConfig {
    fn default() -> HubConfig {
        HubConfig {
            listen: oberon_client::DEFAULT_HUB.to_owned(),
            token: None,
            max_frame: DEFAULT_MAX_FRAME,
            ping_timeout: Duration::from_secs(5),
            max_ping_timeout: Duration::from_secs(120),
            max_queue_frames: 1 << 22,
            max_queue_bytes: 1 << 30,
            queue_budget: 512 << 20,
            frame_deadline: oberon_client::reader::DEFAULT_FRAME_DEADLINE,
            max_subscriptions: 1024,
            max_connections: 4096,
            max_handshakes: 2048,
            replay: ReplayRule::Auto,
            zenoh: None,
            tls: None,
        }
    }
}

/// Whether the hub grants the replay a client asks for in its hello.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ReplayRule {
    /// `Live` without a token (a loopback hub, as before), `Off` with one.
    #[default]
    Auto,
    /// Replay hellos are refused.
    Off,
    /// Granted, but never under the name of a process live on the hub.
    On,
    /// Granted, live sources included (`oberon play --force`).
    Live,
}

impl ReplayRule {
    /// The rule in force once `Auto` is resolved against the token.
    pub fn resolve(self, token: bool) -> ReplayRule {
        match (self, token) {
            (ReplayRule::Auto, false) => ReplayRule::Live,
            (ReplayRule::Auto, true) => ReplayRule::Off,
            (rule, _) => rule,
        }
    }
}

#[derive(Debug, thiserror::Error)]
pub enum HubError {
    #[error("commhub: cannot listen on {addr}")]
    Bind {
        addr: String,
        #[source]
        source: std::io::Error,
    },
    #[error(
        "commhub: refusing to listen on non-loopback {addr} without a token (give --token-file)"
    )]
    TokenRequired { addr: String },
    #[error("commhub: {0}")]
    Zenoh(String),
    #[error("commhub: TLS settings")]
    Tls(#[from] oberon_client::TlsError),
}

/// A hub bound to its address, not yet serving.
#[derive(Debug)]
pub struct Hub {
    listener: TcpListener,
    config: Arc<HubConfig>,
    local_addr: SocketAddr,
    zenoh: Option<zenoh::Session>,
    tls: Option<Arc<tls::Acceptor>>,
}

impl Hub {
    pub async fn bind(mut config: HubConfig) -> Result<Hub, HubError> {
        config.replay = config.replay.resolve(config.token.is_some());
        let bind_err = |source| HubError::Bind {
            addr: config.listen.clone(),
            source,
        };
        let addrs: Vec<SocketAddr> = tokio::net::lookup_host(&config.listen)
            .await
            .map_err(bind_err)?
            .collect();
        if config.token.is_none() && addrs.iter().any(|a| !a.ip().is_loopback()) {
            return Err(HubError::TokenRequired {
                addr: config.listen.clone(),
            });
        }
        // The files are read before the port is taken: a bad one fails here.
        let tls = match &config.tls {
            Some(t) => Some(Arc::new(tls::Acceptor::new(t)?)),
            None => None,
        };
        let listener = TcpListener::bind(&addrs[..]).await.map_err(bind_err)?;
        if tls.is_none() && addrs.iter().any(|a| !a.ip().is_loopback()) {
            tracing::warn!(
                listen = %config.listen,
                "listening off loopback without TLS: the token and every message travel in \
                 clear; give --tls-cert and --tls-key"
            );
        }

        let local_addr = listener.local_addr().map_err(bind_err)?;
        let zenoh = match &config.zenoh {
            Some(z) => Some(bridge::open(z).await.map_err(HubError::Zenoh)?),
            None => None,
        };
        Ok(Hub {
            listener,
            config: Arc::new(config),
            local_addr,
            zenoh,
            tls,
        })
    }

    pub fn local_addr(&self) -> SocketAddr {
        self.local_addr
    }

    /// Serves until `shutdown` completes; then every link is closed.
    pub async fn run(self, shutdown: impl Future<Output = ()>) {
        let (events_tx, events_rx) = mpsc::channel(1024);
        let budget = Arc::new(Budget::new(self.config.queue_budget));
        let mut bridge_end = None;
        let mut bridge_start = None;
        if let (Some(session), Some(zconfig)) = (self.zenoh, self.config.zenoh.clone()) {
            let queue = Arc::new(LinkQueue::with_budget(
                1 << 20,
                self.config.queue_budget,
                oberon_protocol::Overflow::DropOldest,
                budget.clone(),
            ));
            let (commands_tx, commands_rx) = mpsc::unbounded_channel();
            bridge_end = Some(events::BridgeEnd {
                queue: queue.clone(),
                commands: commands_tx,
            });
            bridge_start = Some((session, zconfig, queue, commands_rx));
        }
        let router = Arc::new(std::sync::Mutex::new(router::Router::new(
            self.local_addr.to_string(),
            bridge_end,
            self.config.clone(),
        )));
        if let Some((session, zconfig, queue, commands_rx)) = bridge_start {
            // The bridge routes zenoh's frames itself, under the router's lock.
            let (events, router) = (events_tx.clone(), router.clone());
            let max_frame = self.config.max_frame;
            tokio::spawn(async move {
                let reason = bridge::run(
                    session,
                    zconfig,
                    max_frame,
                    queue,
                    router,
                    events,
                    commands_rx,
                )
                .await;
                tracing::error!("{reason}");
            });
        }
        let gates = Arc::new(gates::Gates::default());
        // The router is a task of its own, not part of this future: on a
        // current-thread runtime a reader waking a spawned task goes to
        // the run queue, while waking the `block_on` future costs a
        // non-blocking poll of the driver (an `epoll_wait`) first, on
        // every frame (docs/performance.md, "Wake-ups per hop").
        let (stop_tx, stop_rx) = tokio::sync::oneshot::channel::<()>();
        let shared = router.clone();
        let router = tokio::spawn(router::run(router, events_rx, async {
            let _ = stop_rx.await;
        }));
        tokio::pin!(shutdown);
        let accept = async {
            loop {
                match self.listener.accept().await {
                    Ok((stream, peer)) => {
                        let Some(pass) = gates.admit(&self.config) else {
                            gates::turn_away(stream, peer, &gates);
                            continue;
                        };
                        let context = link::Context {
                            config: self.config.clone(),
                            events: events_tx.clone(),
                            budget: budget.clone(),
                            tls: self.tls.clone(),
                            router: shared.clone(),
                        };
                        tokio::spawn(link::serve(stream, context, pass));
                    }
                    Err(e) => {
                        // Out of descriptors and the like: wait, don't spin.
                        tracing::warn!("accept failed: {e}");
                        tokio::time::sleep(Duration::from_millis(100)).await;
                    }
                }
            }
        };
        tokio::select! {
            _ = &mut shutdown => {}
            _ = accept => {}
        }
        // The router closes every link's queue on its way out.
        let _ = stop_tx.send(());
        let _ = router.await;
    }
}

/// Binds and serves: `run(config, shutdown)` as every process exposes it.
pub async fn run(config: HubConfig, shutdown: impl Future<Output = ()>) -> Result<(), HubError> {
    let hub = Hub::bind(config).await?;
    tracing::info!(listen = %hub.local_addr(), "commhub listening");
    hub.run(shutdown).await;
    Ok(())
}
