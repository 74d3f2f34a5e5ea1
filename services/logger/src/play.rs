//! The playback process: re-send one or several logs through the hub under
//! the original sources (a replay connection), with the original spacing,
//! steered by keys (through [`PlayConfig::commands`]) and, with `remote`,
//! by PLAYBACK_CONTROL messages; with a clock interval it publishes the
//! log's time as PLAYBACK_CLOCK.
//!
//! Frames from `commhub` are never replayed (the live hub makes its own).
//! Before sending, the hub's status is asked for: a logged source that is
//! connected live is refused unless forced, so that nobody receives two
//! vehicles at once by mistake.

use std::collections::BTreeSet;
use std::future::Future;
use std::path::PathBuf;
use std::sync::{Arc, Mutex};
use std::time::Duration;

use oberon_client::{Comms, CommsEvent, Message, Options, RecvError, Subscription};
use oberon_protocol::payloads::{
    PlaybackClock, PlaybackCommand, PlaybackControl, PlaybackStatus, HUB_STATUS, PLAYBACK_CLOCK,
    PLAYBACK_CONTROL, PLAYBACK_STATUS,
};
use oberon_protocol::{Frame, HeaderRef};
use tokio::sync::mpsc;

use crate::playback::{self, Clock, Command, Controls, PlayOptions, Progress, RealClock, Sink};
use crate::timeline::Timeline;
use oberon_logfile::format::HUB_SOURCE;

use crate::Error;

/// How the playback process runs.
#[derive(Debug)]
pub struct PlayConfig {
    /// Connection options; replay permission is set by [`run`].
    pub opts: Options,
    /// Log files and folders, played as one timeline.
    pub files: Vec<PathBuf>,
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
    commands_rx: mpsc::UnboundedReceiver<Command>,
}

impl PlayConfig {
    pub fn new(opts: Options, files: Vec<PathBuf>, play: PlayOptions) -> PlayConfig {
        let (commands_tx, commands_rx) = mpsc::unbounded_channel();
        PlayConfig {
            opts,
            files,
            play,
            force: false,
            paused: false,
            remote: false,
            clock_interval: None,
            progress: Arc::default(),
            status_interval: Duration::from_secs(1),
            commands_tx,
            commands_rx,
        }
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
    async fn send(
        &mut self,
        frame: &Frame,
        header: &HeaderRef<'_>,
        stamp: Option<u64>,
    ) -> Result<(), String> {
        match stamp {
            None => self
                .comms
                .send_frame(frame)
                .await
                .map_err(|e| e.to_string()),
            Some(stamp) => {
                let h = HeaderRef { stamp, ..*header };
                self.comms
                    .send_with_header(&h, frame.payload())
                    .await
                    .map_err(|e| e.to_string())
            }
        }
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

/// The next PLAYBACK_CONTROL; never, without remote control.
async fn next_control(
    sub: &mut Option<Subscription<PlaybackControl>>,
) -> Option<Result<Message<PlaybackControl>, RecvError>> {
    match sub {
        Some(s) => s.recv().await,
        None => std::future::pending().await,
    }
}

/// Refuses sources that are live on the hub unless forced.
async fn refuse_live(comms: &Comms, cfg: &PlayConfig, timeline: &Timeline) -> Result<(), String> {
    let process = cfg.opts.name.as_str();
    let live = live_processes(comms).await?;
    let channels = timeline.channels();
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
        cfg.opts.hub,
        if one { "it" } else { "them" },
        if one { "it" } else { "them" },
    ))
}

/// Plays the logs until they end (or forever with looping) or `shutdown`.
pub async fn run(cfg: PlayConfig, shutdown: impl Future<Output = ()>) -> Result<Progress, Error> {
    let process = cfg.opts.name.clone();
    let bus = |reason: String| Error::Bus {
        process: process.clone(),
        reason,
    };
    let timeline = Timeline::open(&cfg.files)?;
    let (log_start, log_end) = (timeline.start(), timeline.end());
    let length_s = log_end.saturating_sub(log_start) as f64 / 1e9;
    if cfg.play.start_s > length_s {
        return Err(Error::Nothing(format!(
            "--start {} s is past the end of {} ({length_s:.1} s long): nothing to play",
            cfg.play.start_s,
            timeline.describe()
        )));
    }
    let comms = Comms::connect(cfg.opts.clone().replay(true))
        .await
        .map_err(|e| bus(e.to_string()))?;
    if !cfg.force {
        refuse_live(&comms, &cfg, &timeline).await.map_err(&bus)?;
    }
    let mut controls_sub = None;
    if cfg.remote {
        let mut sub = comms.subscribe(&PLAYBACK_CONTROL);
        sub.ready().await;
        controls_sub = Some(sub);
    }
    let clock = RealClock::default();
    let mut sink = CommsSink {
        comms: comms.clone(),
    };
    let described = timeline.describe();
    let open = |from: u64| Ok::<_, String>(timeline.records_from(from));
    let PlayConfig {
        play: play_opts,
        commands_tx,
        commands_rx,
        paused,
        progress,
        status_interval,
        clock_interval,
        ..
    } = cfg;
    let play = playback::play(
        &clock,
        &mut sink,
        &play_opts,
        (log_start, log_end),
        open,
        Controls {
            commands: Some(commands_rx),
            paused,
            progress: progress.clone(),
        },
        |p| tracing::warn!(file = %described, "{p}"),
    );
    tokio::pin!(play);
    tokio::pin!(shutdown);
    let mut tick = tokio::time::interval(status_interval);
    let mut clock_tick = tokio::time::interval(clock_interval.unwrap_or(Duration::from_secs(3600)));
    let mut events = comms.events();
    let mut undelivered = 0u64;
    let snapshot = || progress.lock().unwrap_or_else(|e| e.into_inner()).clone();
    let status = |p: &Progress| PlaybackStatus {
        file: described.clone(),
        position_s: p.position_s,
        duration_s: p.duration_s,
        rate: p.rate,
        paused: p.paused,
        sent: p.sent,
    };
    let result = loop {
        tokio::select! {
            r = &mut play => break r,
            _ = &mut shutdown => break Ok(snapshot()),
            _ = tick.tick() => {
                let _ = comms.publish(&PLAYBACK_STATUS, &status(&snapshot())).await;
            }
            _ = clock_tick.tick(), if clock_interval.is_some() => {
                let p = snapshot();
                let now = PlaybackClock {
                    log_time: p.log_time_at(clock.now()),
                    rate: p.rate,
                    paused: p.paused,
                };
                let _ = comms.publish(&PLAYBACK_CLOCK, &now).await;
            }
            msg = next_control(&mut controls_sub) => match msg {
                Some(Ok(m)) if m.value.target.is_empty() || m.value.target == process => {
                    match command_of(&m.value) {
                        Ok(c) => {
                            tracing::info!(from = %m.header.source, "PLAYBACK_CONTROL {c:?}");
                            let _ = commands_tx.send(c);
                        }
                        Err(e) => tracing::warn!(from = %m.header.source, "PLAYBACK_CONTROL {e}"),
                    }
                }
                Some(Ok(_)) => {}
                Some(Err(e)) => tracing::warn!("{e}"),
                None => break Err("the hub closed the connection".to_owned()),
            },
            ev = events.recv() => {
                if let Ok(CommsEvent::DeliveryError { dest, reason, .. }) = ev {
                    undelivered += 1;
                    if undelivered <= 3 {
                        tracing::warn!(%dest, "not delivered: {reason}");
                    }
                }
            }
        }
    };
    let progress = result.map_err(bus)?;
    let _ = comms.publish(&PLAYBACK_STATUS, &status(&progress)).await;
    comms.close().await;
    if undelivered > 3 {
        tracing::warn!(
            "{undelivered} frames were not delivered (their destination is not connected)"
        );
    }
    Ok(progress)
}
