//! The playback process, an app on the framework: re-send one or several
//! logs through the hub under the original sources (a replay connection),
//! with the original spacing, steered by keys (through
//! [`PlayConfig::commands`]) and, with `remote`, by PLAYBACK_CONTROL
//! messages; with a clock interval it publishes the log's time as
//! PLAYBACK_CLOCK.
//!
//! The engine ([`crate::playback`]) keeps its own clock and paced send
//! loop and runs as a task of the app; the framework gives the process
//! its settings, signals, ticks for the status messages and APP_STATUS.
//!
//! Frames from `commhub` are never replayed (the live hub makes its own).
//! Before sending, the hub's status is asked for: a logged source that is
//! connected live is refused unless forced, so that nobody receives two
//! vehicles at once by mistake.

use std::any::Any;
use std::collections::BTreeSet;
use std::path::PathBuf;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Mutex};
use std::time::Duration;

use oberon_app::{App, AppError, Context, Mail, Tick, TickId};
use oberon_client::{Comms, CommsEvent, Options};
use oberon_protocol::payloads::{
    PlaybackClock, PlaybackCommand, PlaybackControl, PlaybackStatus, HUB_STATUS, PLAYBACK_CLOCK,
    PLAYBACK_CONTROL, PLAYBACK_STATUS,
};
use oberon_protocol::Frame;
use tokio::sync::mpsc;

use crate::playback::{self, Clock, Command, Controls, PlayOptions, Progress, RealClock, Sink};
use crate::timeline::Timeline;
use oberon_logfile::format::HUB_SOURCE;

/// How the playback process runs.
#[derive(Debug)]
pub struct PlayConfig {
    /// The hub's address, for messages.
    pub hub: String,
    /// The logs, played as one timeline (opened before joining the hub, so
    /// that a bad file is refused without one).
    pub timeline: Timeline,
    pub play: PlayOptions,
    /// Replay even sources that are live on the hub.
    pub force: bool,
    /// Start paused.
    pub paused: bool,
    /// Obey PLAYBACK_CONTROL from the bus.
    pub remote: bool,
    /// Publish PLAYBACK_CLOCK this often, when set.
    pub clock_interval: Option<Duration>,
    /// Shared with the progress bar.
    pub progress: Arc<Mutex<Progress>>,
    pub status_interval: Duration,
    commands_tx: mpsc::UnboundedSender<Command>,
    commands_rx: Option<mpsc::UnboundedReceiver<Command>>,
}

impl PlayConfig {
    /// Opens the logs and files and folders `files`; refuses a start past
    /// their end.
    pub fn new(
        hub: impl Into<String>,
        files: &[PathBuf],
        play: PlayOptions,
    ) -> Result<PlayConfig, String> {
        let timeline = Timeline::open(files).map_err(|e| e.to_string())?;
        let length_s = timeline.end().saturating_sub(timeline.start()) as f64 / 1e9;
        if play.start_s > length_s {
            return Err(format!(
                "--start {} s is past the end of {} ({length_s:.1} s long): nothing to play",
                play.start_s,
                timeline.describe()
            ));
        }
        let (commands_tx, commands_rx) = mpsc::unbounded_channel();
        Ok(PlayConfig {
            hub: hub.into(),
            timeline,
            play,
            force: false,
            paused: false,
            remote: false,
            clock_interval: None,
            progress: Arc::default(),
            status_interval: Duration::from_secs(1),
            commands_tx,
            commands_rx: Some(commands_rx),
        })
    }

    /// Where keys send their commands.
    pub fn commands(&self) -> mpsc::UnboundedSender<Command> {
        self.commands_tx.clone()
    }
}

/// The engine's command for a PLAYBACK_CONTROL, or why it is refused.
pub fn command_of(c: &PlaybackControl) -> Result<Command, String> {
    let v = c.value;
    Ok(match c.command {
        PlaybackCommand::Pause => Command::Pause,
        PlaybackCommand::Resume => Command::Resume,
        PlaybackCommand::Step => Command::Step,
        PlaybackCommand::Seek if v.is_finite() && v >= 0.0 => Command::Seek(v),
        PlaybackCommand::SeekBy if v.is_finite() => Command::SeekBy(v),
        PlaybackCommand::Rate if v.is_finite() && v >= 0.0 => Command::Rate(v),
        other => return Err(format!("{other:?} with value {v} ignored: out of range")),
    })
}

struct CommsSink {
    comms: Comms,
}

impl Sink for CommsSink {
    async fn send(&mut self, frames: &[Frame], stamp: Option<u64>) -> Result<(), String> {
        self.comms
            .send_frames(frames, stamp)
            .await
            .map_err(|e| e.to_string())
    }
}

/// Names of the processes connected to the hub now.
async fn live_processes(comms: &Comms) -> Result<BTreeSet<String>, String> {
    let mut replies = comms.subscribe(&HUB_STATUS).from(HUB_SOURCE);
    replies.ready().await;
    comms.request_status();
    let wait = async {
        while let Some(msg) = replies.recv().await {
            let msg = msg.map_err(|e| e.to_string())?;
            if msg.header.dest.is_some() {
                return Ok(msg.value.processes.into_iter().map(|p| p.name).collect());
            }
        }
        Err("the hub closed the connection".to_owned())
    };
    tokio::time::timeout(Duration::from_secs(5), wait)
        .await
        .map_err(|_| "no HUB_STATUS reply within 5 s".to_owned())?
}

/// Refuses sources that are live on the hub unless forced.
async fn refuse_live(comms: &Comms, cfg: &PlayConfig) -> Result<(), String> {
    let process = comms.name();
    let live = live_processes(comms).await?;
    let channels = cfg.timeline.channels();
    let clash: BTreeSet<&str> = channels
        .iter()
        .filter(|(n, s)| s != HUB_SOURCE && cfg.play.selection.matches(n, s))
        .map(|(_, s)| s.as_str())
        .filter(|s| *s != process && live.contains(*s))
        .collect();
    if clash.is_empty() {
        return Ok(());
    }
    let names: Vec<&str> = clash.into_iter().collect();
    let one = names.len() == 1;
    Err(format!(
        "{} {} live on the hub at {}: replaying would duplicate {}; stop {} or pass --force",
        names.join(", "),
        if one { "is" } else { "are" },
        cfg.hub,
        if one { "it" } else { "them" },
        if one { "it" } else { "them" },
    ))
}

/// The engine task ended (an `on_event` item).
struct Played(Result<Progress, String>);

/// The playback process on the bus.
#[derive(Debug)]
pub struct Playback {
    described: String,
    progress: Arc<Mutex<Progress>>,
    commands: mpsc::UnboundedSender<Command>,
    clock: RealClock,
    status_tick: TickId,
    clock_tick: Option<TickId>,
    engine: tokio::task::JoinHandle<()>,
    watcher: tokio::task::JoinHandle<()>,
    undelivered: Arc<AtomicU64>,
}

impl App for Playback {
    type Settings = PlayConfig;

    fn options(_cfg: &PlayConfig, options: Options) -> Options {
        options.replay(true)
    }

    async fn start(mut cfg: PlayConfig, ctx: &mut Context) -> Result<Self, AppError> {
        let comms = ctx.comms().clone();
        if !cfg.force {
            refuse_live(&comms, &cfg).await.map_err(|e| ctx.fail(e))?;
        }
        if cfg.remote {
            ctx.subscribe(&PLAYBACK_CONTROL);
        }
        let status_tick = ctx.every(cfg.status_interval.as_secs_f64());
        let clock_tick = cfg.clock_interval.map(|i| ctx.every(i.as_secs_f64()));
        let timeline = cfg.timeline;
        let (log_start, log_end) = (timeline.start(), timeline.end());
        let described = timeline.describe();
        let clock = RealClock::default();
        let controls = Controls {
            commands: cfg.commands_rx.take(),
            paused: cfg.paused,
            progress: cfg.progress.clone(),
        };
        let engine = {
            let (clock, events, described) = (clock.clone(), ctx.events(), described.clone());
            let mut sink = CommsSink {
                comms: comms.clone(),
            };
            let opts = cfg.play.clone();
            tokio::spawn(async move {
                let open = |from: u64| Ok::<_, String>(timeline.records_from(from));
                let r = playback::play(
                    &clock,
                    &mut sink,
                    &opts,
                    (log_start, log_end),
                    open,
                    controls,
                    |p| tracing::warn!(file = %described, "{p}"),
                )
                .await;
                let _ = events.send(Box::new(Played(r))).await;
            })
        };
        let undelivered = Arc::new(AtomicU64::new(0));
        let watcher = tokio::spawn(count_undelivered(comms.events(), undelivered.clone()));
        Ok(Playback {
            described,
            progress: cfg.progress,
            commands: cfg.commands_tx,
            clock,
            status_tick,
            clock_tick,
            engine,
            watcher,
            undelivered,
        })
    }

    async fn on_mail(&mut self, ctx: &mut Context, mail: &Mail) -> Result<(), AppError> {
        let Some(control) = mail.get(&PLAYBACK_CONTROL) else {
            return Ok(());
        };
        if !(control.target.is_empty() || control.target == ctx.name()) {
            return Ok(());
        }
        match command_of(control) {
            Ok(c) => {
                tracing::info!(from = %mail.source(), "PLAYBACK_CONTROL {c:?}");
                let _ = self.commands.send(c);
            }
            Err(e) => ctx.warn(format!("PLAYBACK_CONTROL from {}: {e}", mail.source())),
        }
        Ok(())
    }

    async fn on_tick(&mut self, ctx: &mut Context, tick: Tick) -> Result<(), AppError> {
        let p = self.snapshot();
        if tick.id == self.status_tick {
            let _ = ctx.publish(&PLAYBACK_STATUS, &self.status(&p)).await;
        } else if Some(tick.id) == self.clock_tick {
            let now = PlaybackClock {
                log_time: p.log_time_at(self.clock.now()),
                rate: p.rate,
                paused: p.paused,
            };
            let _ = ctx.publish(&PLAYBACK_CLOCK, &now).await;
        }
        Ok(())
    }

    async fn on_event(
        &mut self,
        ctx: &mut Context,
        event: Box<dyn Any + Send>,
    ) -> Result<(), AppError> {
        let Ok(played) = event.downcast::<Played>() else {
            return Ok(());
        };
        let progress = played.0.map_err(|e| ctx.fail(e))?;
        *self.progress.lock().unwrap_or_else(|e| e.into_inner()) = progress;
        ctx.stop();
        Ok(())
    }

    async fn on_stop(&mut self, ctx: &mut Context) -> Result<(), AppError> {
        // Ended by a signal: the engine stops where it is.
        self.engine.abort();
        self.watcher.abort();
        let p = self.snapshot();
        let _ = ctx.publish(&PLAYBACK_STATUS, &self.status(&p)).await;
        let undelivered = self.undelivered.load(Ordering::Relaxed);
        if undelivered > 3 {
            tracing::warn!(
                "{undelivered} frames were not delivered (their destination is not connected)"
            );
        }
        Ok(())
    }
}

impl Playback {
    fn snapshot(&self) -> Progress {
        self.progress
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .clone()
    }

    fn status(&self, p: &Progress) -> PlaybackStatus {
        PlaybackStatus {
            file: self.described.clone(),
            position_s: p.position_s,
            duration_s: p.duration_s,
            rate: p.rate,
            paused: p.paused,
            sent: p.sent,
        }
    }
}

/// Counts frames the hub could not deliver (their destination is gone);
/// the first few are logged.
async fn count_undelivered(
    mut events: tokio::sync::broadcast::Receiver<CommsEvent>,
    count: Arc<AtomicU64>,
) {
    use tokio::sync::broadcast::error::RecvError;
    loop {
        match events.recv().await {
            Ok(CommsEvent::DeliveryError { dest, reason, .. }) => {
                if count.fetch_add(1, Ordering::Relaxed) < 3 {
                    tracing::warn!(%dest, "not delivered: {reason}");
                }
            }
            Ok(_) | Err(RecvError::Lagged(_)) => {}
            Err(RecvError::Closed) => return,
        }
    }
}
