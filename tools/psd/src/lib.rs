//! oberon-psd: the Principal Systems Display of the thesis (section 5.6),
//! in a browser. A bus client like any other (so it works the same during
//! playback) that serves one page, its script and style embedded in the
//! binary (no CDN: machines in the field have no internet), live over a
//! WebSocket: the hub's window, time histories of heading, depth and
//! thruster commands against their set points, the sonar scan as a polar
//! image, the relative and absolute maps with 1-sigma ellipses, a spy
//! table, and controls for set points, gains and helm mode.
//!
//! It binds loopback by default; another address needs a token, and every
//! control action needs it always (see `auth`). It must not compute
//! anything the suite's processes own (no filtering, no control): it shows
//! what is on the bus and sends PID_SETPOINT and PID_GAINS, nothing else.

mod auth;
mod bus;
mod conn;
mod control;
mod origin;
mod ring;
mod server;
mod spy;
mod state;
mod view;

use std::future::{Future, IntoFuture};
use std::net::SocketAddr;
use std::sync::atomic::AtomicU64;
use std::sync::{Arc, Mutex};
use std::time::Duration;

use oberon_client::{Comms, ConnectError, Options};
use tokio::net::TcpListener;
use tokio::sync::watch;

// The token policy and the bounded listener are shared with the Foxglove
// server (tools/foxglove), so that both check a browser the same way.
pub use auth::{random_token, Auth};
pub use conn::{BoundedListener, Limits, Peer, DEFAULT_MAX_CONNECTIONS, DEFAULT_REQUEST_TIMEOUT};

/// The default page address: loopback only.
pub const DEFAULT_LISTEN: &str = "127.0.0.1:8080";

#[derive(Debug, Clone)]
pub struct Config {
    /// How to join the hub (the name is the display's on the bus).
    pub comms: Options,
    /// Where to serve the page, `HOST:PORT`.
    pub listen: String,
    /// The token browsers must show; `None` on loopback makes one up.
    pub token: Option<String>,
    /// Page origins allowed besides the listen address's own.
    pub allow_origins: Vec<String>,
    /// Connection limit and request deadline.
    pub limits: Limits,
}

#[derive(Debug, thiserror::Error)]
pub enum Error {
    #[error("psd: refusing to listen on non-loopback {addr} without a token (give --token-file)")]
    NeedsToken { addr: String },
    #[error("psd: bad listen address {listen:?}")]
    Resolve {
        listen: String,
        #[source]
        source: std::io::Error,
    },
    #[error("psd: cannot listen on {addr}")]
    Bind {
        addr: String,
        #[source]
        source: std::io::Error,
    },
    #[error(transparent)]
    Connect(#[from] ConnectError),
    #[error("psd: the web server failed")]
    Serve(#[source] std::io::Error),
}

/// A display bound to its address and joined to the hub, not yet serving.
#[derive(Debug)]
pub struct Psd {
    listener: TcpListener,
    addr: SocketAddr,
    auth: auth::Auth,
    comms: Comms,
    hub: String,
    origins: origin::Origins,
    limits: Limits,
}

impl Psd {
    /// Checks the policy, binds the page's address and joins the hub.
    pub async fn bind(config: Config) -> Result<Psd, Error> {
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
        let auth = auth::Auth::new(config.token, &addrs).ok_or_else(|| Error::NeedsToken {
            addr: config.listen.clone(),
        })?;
        let listener = TcpListener::bind(first)
            .await
            .map_err(|source| Error::Bind {
                addr: first.to_string(),
                source,
            })?;
        let addr = listener.local_addr().map_err(|source| Error::Bind {
            addr: first.to_string(),
            source,
        })?;
        let origins = origin::Origins::new(&config.listen, addr, &config.allow_origins);
        tracing::debug!("psd: pages allowed from {:?}", origins.list());
        let hub = config.comms.hub.clone();
        let comms = Comms::connect(config.comms).await?;
        Ok(Psd {
            hub,
            origins,
            limits: config.limits,
            listener,
            addr,
            auth,
            comms,
        })
    }

    pub fn local_addr(&self) -> SocketAddr {
        self.addr
    }

    /// The address to open, with the token (as Jupyter prints it).
    pub fn url(&self) -> String {
        let mut shown = self.addr;
        if shown.ip().is_unspecified() {
            // All interfaces: this machine's loopback works locally; from
            // elsewhere the operator uses the machine's own name.
            shown.set_ip(if shown.is_ipv4() {
                std::net::Ipv4Addr::LOCALHOST.into()
            } else {
                std::net::Ipv6Addr::LOCALHOST.into()
            });
        }
        format!("http://{shown}/?token={}", self.auth.token())
    }

    /// Serves until `shutdown` completes.
    pub async fn run(self, shutdown: impl Future<Output = ()>) -> Result<(), Error> {
        let state = Arc::new(Mutex::new(state::State::new(&self.hub)));
        let (stop_tx, stop) = watch::channel(false);
        let bus = tokio::spawn(bus::run(self.comms.clone(), state.clone(), stop.clone()));
        let app = server::App {
            state,
            auth: self.auth,
            comms: self.comms,
            origins: self.origins,
            stop: stop.clone(),
            next_browser: Arc::new(AtomicU64::new(0)),
        };
        let service = server::router(app).into_make_service_with_connect_info::<conn::Peer>();
        let mut graceful = stop.clone();
        let listener = conn::BoundedListener::new(self.listener, self.limits);
        let serve = axum::serve(listener, service)
            .with_graceful_shutdown(async move { bus::stopped(&mut graceful).await })
            .into_future();
        tokio::pin!(serve);
        tokio::pin!(shutdown);
        let result = tokio::select! {
            r = &mut serve => r,
            _ = &mut shutdown => {
                tracing::info!("psd: stopping");
                let _ = stop_tx.send(true);
                // Browsers are told to close; do not wait on one that hangs.
                match tokio::time::timeout(Duration::from_secs(2), &mut serve).await {
                    Ok(r) => r,
                    Err(_) => Ok(()),
                }
            }
        };
        let _ = stop_tx.send(true);
        let _ = bus.await;
        result.map_err(Error::Serve)
    }
}
