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
//!
//! It is an `oberon_app::App` ([`Psd`]): frames arrive in its inbox, the
//! web server and its browser sessions are its own tasks.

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

use std::any::Any;
use std::future::IntoFuture;
use std::net::{SocketAddr, ToSocketAddrs};
use std::sync::atomic::AtomicU64;
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use oberon_app::{AppError, Context, Mail};
use oberon_client::RawMessage;
use tokio::net::TcpListener;
use tokio::sync::watch;
use tokio::task::JoinHandle;

// The token policy and the bounded listener are shared with the Foxglove
// server (tools/foxglove), so that both check a browser the same way.
pub use auth::{random_token, Auth};
pub use conn::{BoundedListener, Limits, Peer, DEFAULT_MAX_CONNECTIONS, DEFAULT_REQUEST_TIMEOUT};

use crate::bus::{lock, Event};

/// The default page address: loopback only.
pub const DEFAULT_LISTEN: &str = "127.0.0.1:8080";
/// How long a stopping display waits for browsers to close.
const CLOSE_WAIT: Duration = Duration::from_secs(2);

/// The display's settings (flags and the mission's `[psd]`).
#[derive(Debug, Clone)]
pub struct Settings {
    /// The hub's address, shown on the page.
    pub hub: String,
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
}

/// Settings whose listen address resolved and passed the token policy:
/// checked before the display joins the hub.
#[derive(Debug)]
pub struct Checked {
    settings: Settings,
    addrs: Vec<SocketAddr>,
    auth: auth::Auth,
}

impl Settings {
    /// Resolves the listen address and checks the policy (another address
    /// than loopback needs a token).
    pub fn check(self) -> Result<Checked, Error> {
        let addrs: Vec<SocketAddr> = self
            .listen
            .to_socket_addrs()
            .map_err(|source| Error::Resolve {
                listen: self.listen.clone(),
                source,
            })?
            .collect();
        if addrs.is_empty() {
            return Err(Error::Resolve {
                listen: self.listen.clone(),
                source: std::io::Error::other("resolves to no address"),
            });
        }
        let auth =
            auth::Auth::new(self.token.clone(), &addrs).ok_or_else(|| Error::NeedsToken {
                addr: self.listen.clone(),
            })?;
        Ok(Checked {
            settings: self,
            addrs,
            auth,
        })
    }
}

/// The display as an app: the bus side ingests every frame into the state
/// in the app's loop; the web server and one task per browser read it.
#[derive(Debug)]
pub struct Psd {
    state: Arc<Mutex<state::State>>,
    addr: SocketAddr,
    token: String,
    stop: watch::Sender<bool>,
    server: JoinHandle<()>,
    link_events: JoinHandle<()>,
}

impl Psd {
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
        format!("http://{shown}/?token={}", self.token)
    }
}

impl oberon_app::App for Psd {
    type Settings = Checked;

    /// Binds the page's address, starts serving, and prints
    /// `psd: open URL` on stdout as its first line (the launcher and the
    /// tests read it).
    async fn start(c: Checked, ctx: &mut Context) -> Result<Psd, AppError> {
        let first = c.addrs[0];
        let listener = TcpListener::bind(first)
            .await
            .map_err(|e| ctx.fail(format!("cannot listen on {first}: {e}")))?;
        let addr = listener
            .local_addr()
            .map_err(|e| ctx.fail(format!("cannot listen on {first}: {e}")))?;
        let origins = origin::Origins::new(&c.settings.listen, addr, &c.settings.allow_origins);
        tracing::debug!("pages allowed from {:?}", origins.list());
        let state = Arc::new(Mutex::new(state::State::new(&c.settings.hub)));
        lock(&state).link.connected = true;
        let (stop, stopping) = watch::channel(false);
        let token = c.auth.token().to_owned();
        let web = server::App {
            state: state.clone(),
            auth: c.auth,
            comms: ctx.comms().clone(),
            origins,
            stop: stopping.clone(),
            next_browser: Arc::new(AtomicU64::new(0)),
        };
        let service = server::router(web).into_make_service_with_connect_info::<conn::Peer>();
        let mut graceful = stopping;
        let listener = conn::BoundedListener::new(listener, c.settings.limits);
        let serve = axum::serve(listener, service)
            .with_graceful_shutdown(async move { bus::stopped(&mut graceful).await })
            .into_future();
        let events = ctx.events();
        let server = tokio::spawn(async move {
            if let Err(e) = serve.await {
                let _ = events
                    .send(Box::new(Event::ServeFailed(e.to_string())))
                    .await;
            }
        });
        let link_events = bus::forward_link_events(ctx.comms(), ctx.events());
        ctx.subscribe_raw("*");
        // Handled once the subscription is in place.
        let _ = ctx.events().try_send(Box::new(Event::Ready));
        let psd = Psd {
            state,
            addr,
            token,
            stop,
            server,
            link_events,
        };
        let mut out = std::io::stdout().lock();
        let _ = std::io::Write::write_fmt(&mut out, format_args!("psd: open {}\n", psd.url()));
        let _ = std::io::Write::flush(&mut out);
        Ok(psd)
    }

    async fn on_mail(&mut self, _ctx: &mut Context, mail: &Mail) -> Result<(), AppError> {
        let msg = RawMessage {
            frame: mail.frame().clone(),
        };
        lock(&self.state).ingest(&msg, Instant::now());
        Ok(())
    }

    async fn on_event(
        &mut self,
        ctx: &mut Context,
        event: Box<dyn Any + Send>,
    ) -> Result<(), AppError> {
        let Ok(event) = event.downcast::<Event>() else {
            return Ok(());
        };
        match *event {
            // The hub's window at once rather than within the second.
            Event::Ready => ctx.comms().request_status(),
            Event::Link(ev) => bus::link_event(&self.state, ctx.comms(), ev),
            Event::ServeFailed(e) => return Err(ctx.fail(format!("the web server failed: {e}"))),
        }
        Ok(())
    }

    async fn on_stop(&mut self, _ctx: &mut Context) -> Result<(), AppError> {
        tracing::info!("stopping");
        let _ = self.stop.send(true);
        // Browsers are told to close; do not wait on one that hangs.
        oberon_app::task::finish_or_abort(&mut self.server, CLOSE_WAIT).await;
        self.link_events.abort();
        Ok(())
    }
}

impl Drop for Psd {
    fn drop(&mut self) {
        self.server.abort();
        self.link_events.abort();
    }
}
