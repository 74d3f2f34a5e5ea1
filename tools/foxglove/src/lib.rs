//! oberon-foxglove: the suite in Foxglove. A live server speaking the
//! Foxglove WebSocket protocol (`foxglove.websocket.v1` and
//! `foxglove.sdk.v1`) that advertises every bus message as a `json`
//! channel with the catalogue's JSON Schema, plus derived 3D-scene
//! channels in the official `foxglove.*` JSON Schemas; and the MCAP export
//! of a log with the same channels. The scene is computed in one place
//! (`scene`) for both.
//!
//! It is a bus client like any other, an app on the framework
//! (oberon-app: one inbox, APP_STATUS once a second); it must not compute what the
//! suite's processes own (no filtering, no control): the scene is a
//! drawing of what is on the bus. Clients may publish PID_SETPOINT and
//! PID_GAINS only, with the token. It must never let a client slow the
//! bus side: each client has its own bounded queue and is dropped when it
//! fills.

mod app;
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

use std::net::SocketAddr;

use oberon_psd::Auth;
use tokio::net::TcpListener;

pub use app::Foxglove;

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

/// `oberon foxglove`'s settings: the mission's `[foxglove]` and its flags.
#[derive(Debug, Clone)]
pub struct Settings {
    /// `HOST:PORT`; port 0 takes a free port.
    pub listen: String,
    /// The token clients must show to publish (and, off loopback, to
    /// connect); `None` on loopback makes one up.
    pub token: Option<String>,
    pub limits: Limits,
}

/// Why the server cannot start (the app's error names the process).
#[derive(Debug, thiserror::Error)]
pub enum Error {
    #[error("refusing to listen on non-loopback {addr} without a token (give --token-file)")]
    NeedsToken { addr: String },
    #[error("bad listen address {listen:?}: {source}")]
    Resolve {
        listen: String,
        #[source]
        source: std::io::Error,
    },
    #[error("cannot listen on {addr}: {source}")]
    Bind {
        addr: String,
        #[source]
        source: std::io::Error,
    },
}

/// The listening socket and the token guarding it.
#[derive(Debug)]
struct Bound {
    listener: TcpListener,
    addr: SocketAddr,
    auth: Auth,
}

impl Settings {
    async fn bind(&self) -> Result<Bound, Error> {
        let addrs: Vec<SocketAddr> = tokio::net::lookup_host(&self.listen)
            .await
            .map_err(|source| Error::Resolve {
                listen: self.listen.clone(),
                source,
            })?
            .collect();
        let Some(&first) = addrs.first() else {
            return Err(Error::Resolve {
                listen: self.listen.clone(),
                source: std::io::Error::other("resolves to no address"),
            });
        };
        let auth = Auth::new(self.token.clone(), &addrs).ok_or_else(|| Error::NeedsToken {
            addr: self.listen.clone(),
        })?;
        let bind_err = |source| Error::Bind {
            addr: first.to_string(),
            source,
        };
        let listener = TcpListener::bind(first).await.map_err(bind_err)?;
        let addr = listener.local_addr().map_err(bind_err)?;
        Ok(Bound {
            listener,
            addr,
            auth,
        })
    }
}

/// The URL to paste into Foxglove (Open connection -> Foxglove WebSocket).
fn url(addr: SocketAddr, auth: &Auth) -> String {
    let mut shown = addr;
    if shown.ip().is_unspecified() {
        shown.set_ip(if shown.is_ipv4() {
            std::net::Ipv4Addr::LOCALHOST.into()
        } else {
            std::net::Ipv6Addr::LOCALHOST.into()
        });
    }
    format!("ws://{shown}/?token={}", auth.token())
}
