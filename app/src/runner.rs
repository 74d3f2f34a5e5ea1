//! The loop every app runs in: connect, start, then one select over the
//! shutdown signal, the health report, the ticks, the app's own events and
//! the inbox; at shutdown drain the inbox, stop, close the link.

use std::any::Any;
use std::future::Future;
use std::process::ExitCode;
use std::sync::Arc;
use std::time::Duration;

use clap::Parser;
use oberon_client::Subscription;
use oberon_client::{Comms, Inbox, Options};
use oberon_protocol::frame::Frame;
use oberon_protocol::payloads::{PlaybackClock, APP_STATUS, PLAYBACK_CLOCK};
use serde::de::DeserializeOwned;
use tokio::sync::mpsc;
use tokio::time::{Instant, MissedTickBehavior};
use tracing::Instrument;

use crate::app::App;
use crate::args::{ClockSource, StandardArgs};
use crate::clock::{Clock, ScaledClock};
use crate::context::Context;
use crate::error::AppError;
use crate::follow::FollowedClock;
use crate::health::Health;
use crate::mail;
use crate::mission;
use crate::ticks::Timers;

/// Events queued from the app's own tasks before their senders wait.
const EVENT_QUEUE: usize = 1024;
/// Longest wait for the hub at shutdown to learn what it had routed.
const DRAIN_WAIT: Duration = Duration::from_secs(2);
/// How often APP_STATUS goes out (wall time).
const REPORT_EVERY: Duration = Duration::from_secs(1);
/// How long a followed clock waits for PLAYBACK_CLOCK before it warns.
const CLOCK_PATIENCE: Duration = Duration::from_secs(5);

/// What an app is started with besides its settings.
#[derive(Debug, Clone)]
pub struct Setup {
    pub options: Options,
    pub clock: Arc<dyn Clock>,
    /// The clock fed from PLAYBACK_CLOCK, when `clock` is it.
    pub follow: Option<Arc<FollowedClock>>,
}

impl Setup {
    /// Wall time at `time_scale` mission seconds per second.
    pub fn new(options: Options, time_scale: f64) -> Setup {
        Setup {
            options,
            clock: Arc::new(ScaledClock::new(time_scale)),
            follow: None,
        }
    }

    /// Mission time from `source`, for a mission at `time_scale`.
    pub fn with_clock(options: Options, time_scale: f64, source: ClockSource) -> Setup {
        match source {
            ClockSource::Mission => Setup::new(options, time_scale),
            ClockSource::Playback => {
                let follow = Arc::new(FollowedClock::new(time_scale));
                Setup {
                    options,
                    clock: follow.clone(),
                    follow: Some(follow),
                }
            }
        }
    }
}

/// Runs `A` until `shutdown` completes or a hook fails.
pub async fn run<A: App>(
    setup: Setup,
    settings: A::Settings,
    shutdown: impl Future<Output = ()>,
) -> Result<(), AppError> {
    let name = setup.options.name.clone();
    let shutdown = crate::signal::arm(shutdown).await;
    let comms = Comms::connect(A::options(setup.options)).await?;
    let follow = match setup.follow {
        Some(clock) => {
            tracing::info!(
                "mission time follows PLAYBACK_CLOCK (oberon play --clock); ticks wait for it"
            );
            let mut sub = comms.subscribe(&PLAYBACK_CLOCK);
            sub.ready().await;
            Some(Follow {
                clock,
                sub,
                warned: false,
            })
        }
        None => None,
    };
    let (events_tx, events_rx) = mpsc::channel(EVENT_QUEUE);
    let mut ctx = Context::new(name, comms.clone(), setup.clock, events_tx);
    let app = A::start(settings, &mut ctx).await?;
    let mut running = Running {
        inbox: comms.inbox(),
        timers: Timers::default(),
        health: Health::new(),
        events: events_rx,
        follow,
    };
    running.sync(&mut ctx).await?;
    let result = running.run(app, &mut ctx, shutdown).await;
    drop(running);
    comms.close().await;
    result
}

/// Parses the standard flags, reads `[app.<name>]` of the mission, and
/// runs `A` on one thread until SIGINT or SIGTERM: a user program's `main`.
pub fn main<A: App>(default_name: &str) -> ExitCode
where
    A::Settings: DeserializeOwned,
{
    #[derive(Parser)]
    struct Cli {
        #[command(flatten)]
        standard: StandardArgs,
    }
    let args = Cli::parse().standard;
    let name = args.name_or(default_name);
    let _log = crate::logging::init(&name);
    match start_main::<A>(&args, &name) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            tracing::error!("{e}");
            ExitCode::FAILURE
        }
    }
}

fn start_main<A: App>(args: &StandardArgs, name: &str) -> Result<(), AppError>
where
    A::Settings: DeserializeOwned,
{
    let in_mission = |e| AppError::Mission {
        process: name.to_owned(),
        source: Box::new(e),
    };
    let (time_scale, settings) = match &args.mission {
        Some(path) => {
            let text = mission::read(path).map_err(in_mission)?;
            let file = path.display().to_string();
            let scale = mission::time_scale(&text, &file).map_err(in_mission)?;
            (
                scale,
                mission::section(&text, &file, &["app", name]).map_err(in_mission)?,
            )
        }
        None => (
            1.0,
            mission::section("", "(no mission)", &["app", name]).map_err(in_mission)?,
        ),
    };
    let options = args
        .client
        .options(name)
        .map_err(|e| AppError::failed(name, e))?;
    let runtime = tokio::runtime::Builder::new_current_thread()
        .enable_all()
        .build()
        .map_err(|e| AppError::failed(name, format!("cannot start the tokio runtime: {e}")))?;
    runtime.block_on(run::<A>(
        Setup::with_clock(options, time_scale, args.clock),
        settings,
        crate::signal::shutdown_signal(),
    ))
}

struct Running {
    inbox: Inbox,
    timers: Timers,
    health: Health,
    events: mpsc::Receiver<Box<dyn Any + Send>>,
    follow: Option<Follow>,
}

/// A followed clock and the PLAYBACK_CLOCK messages it is fed from.
struct Follow {
    clock: Arc<FollowedClock>,
    sub: Subscription<PlaybackClock>,
    warned: bool,
}

/// The next PLAYBACK_CLOCK (pending for ever without a followed clock, or
/// once the link closed: the inbox reports that).
async fn next_clock(
    follow: &mut Option<Follow>,
) -> Result<PlaybackClock, oberon_client::RecvError> {
    match follow {
        Some(f) => match f.sub.recv().await {
            Some(m) => m.map(|m| m.value),
            None => std::future::pending().await,
        },
        None => std::future::pending().await,
    }
}

impl Running {
    async fn run<A: App>(
        &mut self,
        mut app: A,
        ctx: &mut Context,
        shutdown: impl Future<Output = ()>,
    ) -> Result<(), AppError> {
        let mut report = tokio::time::interval_at(Instant::now() + REPORT_EVERY, REPORT_EVERY);
        report.set_missed_tick_behavior(MissedTickBehavior::Delay);
        let clock = ctx.clock().clone();
        tokio::pin!(shutdown);
        while !ctx.stop {
            tokio::select! {
                biased;
                _ = &mut shutdown => break,
                _ = report.tick() => self.report(ctx).await,
                m = next_clock(&mut self.follow) => match (m, &self.follow) {
                    (Ok(m), Some(f)) => f.clock.update(&m, Instant::now()),
                    (Ok(_), None) => {}
                    (Err(e), _) => ctx.warn(e),
                },
                tick = self.timers.next(clock.as_ref()) => {
                    self.health.tick();
                    let began = Instant::now();
                    app.on_tick(ctx, tick)
                        .instrument(tracing::debug_span!("tick", id = tick.id.0))
                        .await?;
                    self.health.handled(began.elapsed());
                }
                Some(event) = self.events.recv() => {
                    let began = Instant::now();
                    app.on_event(ctx, event).instrument(tracing::debug_span!("event")).await?;
                    self.health.handled(began.elapsed());
                }
                frame = self.inbox.recv() => match frame {
                    Some(frame) => self.deliver(&mut app, ctx, frame).await?,
                    None => return Err(ctx.fail("the link to the hub is closed for good")),
                },
            }
            self.sync(ctx).await?;
        }
        self.drain(&mut app, ctx).await?;
        app.on_stop(ctx).await
    }

    /// Handles what the hub routed to the app before now: everything ahead
    /// of the answer to a ping. Bounded under a flood: what arrives after
    /// the answer is not waited for.
    async fn drain<A: App>(&mut self, app: &mut A, ctx: &mut Context) -> Result<(), AppError> {
        let comms = ctx.comms().clone();
        let barrier = comms.barrier(DRAIN_WAIT);
        tokio::pin!(barrier);
        loop {
            tokio::select! {
                biased;
                _ = &mut barrier => break,
                frame = self.inbox.recv() => match frame {
                    Some(frame) => self.deliver(app, ctx, frame).await?,
                    None => return Ok(()),
                },
            }
        }
        // Frames ahead of the answer are queued before it completes.
        for _ in 0..self.inbox.len() {
            match self.inbox.try_recv() {
                Some(frame) => self.deliver(app, ctx, frame).await?,
                None => break,
            }
        }
        Ok(())
    }

    async fn deliver<A: App>(
        &mut self,
        app: &mut A,
        ctx: &mut Context,
        frame: Frame,
    ) -> Result<(), AppError> {
        match mail::sort(ctx.name(), &ctx.interests, frame) {
            Ok(Some(mail)) => {
                self.health.mail(self.inbox.len());
                let began = Instant::now();
                let span = tracing::debug_span!("mail", name = mail.name(), source = mail.source());
                app.on_mail(ctx, &mail).instrument(span).await?;
                self.health.handled(began.elapsed());
            }
            Ok(None) => {}
            Err(e) => {
                self.health.bad_mail();
                ctx.warn(e);
            }
        }
        Ok(())
    }

    /// Registers the subscriptions and ticks a hook added.
    async fn sync(&mut self, ctx: &mut Context) -> Result<(), AppError> {
        if ctx.registered < ctx.interests.len() {
            for interest in &ctx.interests[ctx.registered..] {
                self.inbox.add(&interest.name, &interest.source)?;
            }
            ctx.registered = ctx.interests.len();
            self.inbox.ready().await;
        }
        if let Some(bad) = ctx
            .tick_periods
            .iter()
            .find(|p| !(p.is_finite() && **p > 0.0))
        {
            return Err(ctx.fail(format!("a tick period must be a positive time, not {bad}")));
        }
        self.timers.sync(&ctx.tick_periods, ctx.clock().as_ref());
        Ok(())
    }

    async fn report(&mut self, ctx: &mut Context) {
        if let Some(f) = &mut self.follow {
            if !f.warned && !f.clock.started() && self.health.uptime() >= CLOCK_PATIENCE {
                f.warned = true;
                ctx.warn("no PLAYBACK_CLOCK yet (is `oberon play --clock` running?): mission time stands at 0 and ticks wait");
            }
        }
        let dropped = ctx.comms().dropped();
        let wanted = self.timers.wanted_rate(ctx.clock().as_ref());
        let status = self.health.report(&mut ctx.warnings, wanted, dropped);
        if let Err(e) = ctx.comms().publish(&APP_STATUS, &status).await {
            tracing::debug!("APP_STATUS not sent: {e}");
        }
    }
}
