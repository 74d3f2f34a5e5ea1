//! oberon-foxglove: the suite in Foxglove. A live server speaking the
//! Foxglove WebSocket protocol (`foxglove.websocket.v1` and
//! `foxglove.sdk.v1`) that advertises every bus message as a `json`
//! channel with the catalogue's JSON Schema, plus derived 3D-scene
//! channels in the official `foxglove.*` JSON Schemas; and the MCAP export
//! of a log with the same channels. The scene is computed in one place
//! (`scene`) for both.
//!
//! It is a bus client like any other; it must not compute what the
//! suite's processes own (no filtering, no control): the scene is a
//! drawing of what is on the bus. Clients may publish PID_SETPOINT and
//! PID_GAINS only, with the token. It must never let a client slow the
//! bus side: each client has its own bounded queue and is dropped when it
//! fills.

mod bus;
pub mod channels;
pub mod export;
mod publish;
mod router;
pub mod scene;
mod schemas;
mod server;
mod session;
pub mod wire;

use std::future::{Future, IntoFuture};
use std::net::SocketAddr;
use std::sync::Arc;
use std::time::Duration;

use oberon_client::{Comms, ConnectError, Options};
use oberon_psd::{Auth, BoundedListener};
use tokio::net::TcpListener;
use tokio_util::sync::CancellationToken;

/// The default address: loopback, Foxglove's usual port.
pub const DEFAULT_LISTEN: &str = "127.0.0.1:8765";

/// The server's bounds (docs/limits.md, "Foxglove").
#[derive(Debug, Clone, Copy)]
pub struct Limits {
    /// Connected Foxglove clients at most; one more is refused (503).
    pub max_clients: usize,
    /// Subscriptions one client may hold.
    pub max_subscriptions: usize,
    /// Largest WebSocket message (and frame) a client may send, bytes.
    pub max_message: usize,
    /// Messages queued to one client before it is dropped.
    pub queue_messages: usize,
    /// Bytes queued to one client before it is dropped.
    pub queue_bytes: usize,
    /// Open TCP connections and the upgrade request's deadline (the PSD's).
    pub connections: oberon_psd::Limits,
}

impl Default for Limits {
    fn default() -> Self {
        Limits {
            max_clients: 16,
            max_subscriptions: 256,
            max_message: 64 * 1024,
            queue_messages: 4096,
            queue_bytes: 16 << 20,
            connections: oberon_psd::Limits {
                max_connections: 64,
                request_timeout: oberon_psd::DEFAULT_REQUEST_TIMEOUT,
            },
        }
    }
}

#[derive(Debug, Clone)]
pub struct Config {
    pub comms: Options,
    /// `HOST:PORT`; port 0 takes a free port.
    pub listen: String,
    /// The token clients must show to publish (and, off loopback, to
    /// connect); `None` on loopback makes one up.
    pub token: Option<String>,
    pub limits: Limits,
}

#[derive(Debug, thiserror::Error)]
pub enum Error {
    #[error(
        "foxglove: refusing to listen on non-loopback {addr} without a token (give --token-file)"
    )]
    NeedsToken { addr: String },
    #[error("foxglove: bad listen address {listen:?}")]
    Resolve {
        listen: String,
        #[source]
        source: std::io::Error,
    },
    #[error("foxglove: cannot listen on {addr}")]
    Bind {
        addr: String,
        #[source]
        source: std::io::Error,
    },
    #[error(transparent)]
    Connect(#[from] ConnectError),
    #[error("foxglove: the WebSocket server failed")]
    Serve(#[source] std::io::Error),
}

/// A server bound to its address and joined to the hub, not yet serving.
#[derive(Debug)]
pub struct Foxglove {
    listener: TcpListener,
    addr: SocketAddr,
    auth: Auth,
    comms: Comms,
    limits: Limits,
}

impl Foxglove {
    pub async fn bind(config: Config) -> Result<Foxglove, Error> {
        let addrs: Vec<SocketAddr> = tokio::net::lookup_host(&config.listen)
            .await
            .map_err(|source| Error::Resolve {
                listen: config.listen.clone(),
                source,
            })?
            .collect();
        let Some(&first) = addrs.first() else {
            return Err(Error::Resolve {
                listen: config.listen.clone(),
                source: std::io::Error::other("resolves to no address"),
            });
        };
        let auth = Auth::new(config.token, &addrs).ok_or_else(|| Error::NeedsToken {
            addr: config.listen.clone(),
        })?;
        let bind_err = |source| Error::Bind {
            addr: first.to_string(),
            source,
        };
        let listener = TcpListener::bind(first).await.map_err(bind_err)?;
        let addr = listener.local_addr().map_err(bind_err)?;
        // The bus side must not drop frames before the router sees them.
        let comms = Comms::connect(config.comms.queue(1 << 14, 64 << 20)).await?;
        Ok(Foxglove {
            listener,
            addr,
            auth,
            comms,
            limits: config.limits,
        })
    }

    pub fn local_addr(&self) -> SocketAddr {
        self.addr
    }

    /// The URL to paste into Foxglove (Open connection -> Foxglove WebSocket).
    pub fn url(&self) -> String {
        let mut shown = self.addr;
        if shown.ip().is_unspecified() {
            shown.set_ip(if shown.is_ipv4() {
                std::net::Ipv4Addr::LOCALHOST.into()
            } else {
                std::net::Ipv6Addr::LOCALHOST.into()
            });
        }
        format!("ws://{shown}/?token={}", self.auth.token())
    }

    /// Serves until `shutdown` completes.
    pub async fn run(self, shutdown: impl Future<Output = ()>) -> Result<(), Error> {
        let shared = Arc::new(router::Shared::new(self.limits));
        let stop = CancellationToken::new();
        let bus = tokio::spawn(bus::run(self.comms.clone(), shared.clone(), stop.clone()));
        let app = server::App {
            shared,
            auth: self.auth,
            comms: self.comms,
            stop: stop.clone(),
        };
        let service = server::router(app).into_make_service_with_connect_info::<oberon_psd::Peer>();
        let listener = BoundedListener::new(self.listener, self.limits.connections);
        let graceful = stop.clone();
        let serve = axum::serve(listener, service)
            .with_graceful_shutdown(async move { graceful.cancelled().await })
            .into_future();
        tokio::pin!(serve);
        tokio::pin!(shutdown);
        let result = tokio::select! {
            r = &mut serve => r,
            _ = &mut shutdown => {
                tracing::info!("foxglove: stopping");
                stop.cancel();
                match tokio::time::timeout(Duration::from_secs(2), &mut serve).await {
                    Ok(r) => r,
                    Err(_) => Ok(()),
                }
            }
        };
        stop.cancel();
        let _ = bus.await;
        result.map_err(Error::Serve)
    }
}
