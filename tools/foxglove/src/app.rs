//! The server as an app on the framework: the inbox takes everything on
//! the bus (`*` from `*`) and hands each frame to the router at once; the
//! WebSocket server runs in a task of its own; a tick logs the counts and
//! puts dropped clients in APP_STATUS's warnings.

use std::any::Any;
use std::future::IntoFuture;
use std::net::SocketAddr;
use std::sync::Arc;
use std::time::Duration;

use oberon_app::{AppError, Context, Mail, Tick};
use oberon_client::{Options, RawMessage};
use oberon_psd::BoundedListener;
use tokio::task::JoinHandle;
use tokio_util::sync::CancellationToken;

use crate::bus::{Report, REPORT_EVERY_S};
use crate::router::Shared;
use crate::scene::Scene;
use crate::{server, url, Settings};

/// How long the clients get to close at shutdown.
const CLOSE_WAIT: Duration = Duration::from_secs(2);

/// What the server's task sends into the app's loop.
#[derive(Debug)]
enum Event {
    ServeFailed(String),
}

/// `oberon foxglove`, joined to the hub and serving.
#[derive(Debug)]
pub struct Foxglove {
    shared: Arc<Shared>,
    scene: Scene,
    addr: SocketAddr,
    url: String,
    stop: CancellationToken,
    server: JoinHandle<()>,
    report: Report,
}

impl Foxglove {
    pub fn local_addr(&self) -> SocketAddr {
        self.addr
    }

    /// The URL to paste into Foxglove (Open connection -> Foxglove WebSocket).
    pub fn url(&self) -> &str {
        &self.url
    }
}

impl oberon_app::App for Foxglove {
    type Settings = Settings;

    /// The bus side must not drop frames before the router sees them.
    fn options(options: Options) -> Options {
        options.queue(1 << 14, 64 << 20)
    }

    /// Binds, starts serving, and prints `foxglove: open URL ...` on
    /// stdout as its first line (the launcher and the tests read it).
    async fn start(settings: Settings, ctx: &mut Context) -> Result<Foxglove, AppError> {
        let bound = settings.bind().await.map_err(|e| ctx.fail(e))?;
        let url = url(bound.addr, &bound.auth);
        let shared = Arc::new(Shared::new(settings.limits));
        let stop = CancellationToken::new();
        let web = server::App {
            shared: shared.clone(),
            auth: bound.auth,
            comms: ctx.comms().clone(),
            stop: stop.clone(),
        };
        let service = server::router(web).into_make_service_with_connect_info::<oberon_psd::Peer>();
        let listener = BoundedListener::new(bound.listener, settings.limits.connections);
        let graceful = stop.clone();
        let serve = axum::serve(listener, service)
            .with_graceful_shutdown(async move { graceful.cancelled().await })
            .into_future();
        let events = ctx.events();
        let server = tokio::spawn(async move {
            if let Err(e) = serve.await {
                let _ = events
                    .send(Box::new(Event::ServeFailed(e.to_string())))
                    .await;
            }
        });
        ctx.subscribe_raw("*");
        // Ticks are in mission seconds: this many make REPORT_EVERY_S wall.
        ctx.every(REPORT_EVERY_S * ctx.clock().scale());
        let mut out = std::io::stdout().lock();
        let _ = std::io::Write::write_fmt(
            &mut out,
            format_args!(
                "foxglove: open {url} in Foxglove (Open connection -> Foxglove WebSocket)\n"
            ),
        );
        let _ = std::io::Write::flush(&mut out);
        Ok(Foxglove {
            shared,
            scene: Scene::new(),
            addr: bound.addr,
            url,
            stop,
            server,
            report: Report::new(),
        })
    }

    async fn on_mail(&mut self, _ctx: &mut Context, mail: &Mail) -> Result<(), AppError> {
        let msg = RawMessage {
            frame: mail.frame().clone(),
        };
        self.shared.on_frame(&mut self.scene, &msg);
        Ok(())
    }

    async fn on_tick(&mut self, ctx: &mut Context, _tick: Tick) -> Result<(), AppError> {
        let dropped = self.report.log(&self.shared);
        if dropped > 0 {
            ctx.warn(format!(
                "{dropped} Foxglove client(s) dropped as too slow in the last {REPORT_EVERY_S} s"
            ));
        }
        Ok(())
    }

    async fn on_event(
        &mut self,
        ctx: &mut Context,
        event: Box<dyn Any + Send>,
    ) -> Result<(), AppError> {
        match event.downcast::<Event>().map(|e| *e) {
            Ok(Event::ServeFailed(e)) => Err(ctx.fail(format!("the WebSocket server failed: {e}"))),
            Err(_) => Ok(()),
        }
    }

    async fn on_stop(&mut self, _ctx: &mut Context) -> Result<(), AppError> {
        tracing::info!("foxglove: stopping");
        self.stop.cancel();
        // Clients are told to close; do not wait on one that hangs.
        if tokio::time::timeout(CLOSE_WAIT, &mut self.server)
            .await
            .is_err()
        {
            self.server.abort();
        }
        Ok(())
    }
}

impl Drop for Foxglove {
    fn drop(&mut self) {
        self.stop.cancel();
        self.server.abort();
    }
}
