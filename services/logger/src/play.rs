//! The playback process: re-send a log through the hub under the original
//! sources (a replay connection), with the original spacing.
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

use oberon_client::{Comms, CommsEvent, Options};
use oberon_protocol::payloads::{PlaybackStatus, HUB_STATUS, PLAYBACK_STATUS};
use oberon_protocol::{Frame, HeaderRef};
use tokio::sync::watch;

use crate::playback::{self, PlayOptions, Progress, RealClock, Sink};
use oberon_logfile::format::HUB_SOURCE;
use oberon_logfile::index::read_index;
use oberon_logfile::reader::LogReader;
use oberon_logfile::LogError;

use crate::Error;

/// How the playback process runs.
#[derive(Debug)]
pub struct PlayConfig {
    /// Connection options; replay permission is set by [`run`].
    pub opts: Options,
    pub file: PathBuf,
    pub play: PlayOptions,
    /// Replay even sources that are live on the hub.
    pub force: bool,
    /// True while paused (the CLI toggles it from the keyboard).
    pub paused: watch::Receiver<bool>,
    /// Shared with the progress bar.
    pub progress: Arc<Mutex<Progress>>,
    pub status_interval: Duration,
}

impl PlayConfig {
    pub fn new(opts: Options, file: impl Into<PathBuf>, play: PlayOptions) -> PlayConfig {
        let (_tx, paused) = watch::channel(false);
        PlayConfig {
            opts,
            file: file.into(),
            play,
            force: false,
            paused,
            progress: Arc::default(),
            status_interval: Duration::from_secs(1),
        }
    }
}

/// What a log holds that playback needs before it starts.
#[derive(Debug, Clone, Default)]
pub struct LogExtent {
    pub start: u64,
    pub end: u64,
    /// (name, source) of every channel.
    pub channels: BTreeSet<(String, String)>,
    /// (chunk offset, chunk end time) from the index, for `--start`.
    pub chunks: Vec<(u64, u64)>,
}

/// From the index when the file has one, else by one scan.
pub fn extent(file: &std::path::Path) -> Result<LogExtent, LogError> {
    let mut f = std::fs::File::open(file).map_err(|e| LogError::io(file, "cannot open", e))?;
    if let Some(index) = read_index(&mut f) {
        return Ok(LogExtent {
            start: index.start,
            end: index.end,
            channels: index
                .channels
                .iter()
                .map(|c| (c.name.clone(), c.source.clone()))
                .collect(),
            chunks: index.chunks.iter().map(|c| (c.offset, c.end)).collect(),
        });
    }
    let mut ext = LogExtent {
        start: u64::MAX,
        ..LogExtent::default()
    };
    for rec in LogReader::open(file)?.flatten() {
        if let Ok(h) = rec.frame.header() {
            ext.channels
                .insert((h.name.to_owned(), h.source.to_owned()));
        }
        ext.start = ext.start.min(rec.log_time);
        ext.end = ext.end.max(rec.log_time);
    }
    if ext.start == u64::MAX {
        ext.start = 0;
    }
    Ok(ext)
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

/// Plays the log until it ends (or forever with looping) or `shutdown`.
pub async fn run(cfg: PlayConfig, shutdown: impl Future<Output = ()>) -> Result<Progress, Error> {
    let process = cfg.opts.name.clone();
    let bus = |reason: String| Error::Bus {
        process: process.clone(),
        reason,
    };
    let ext = extent(&cfg.file)?;
    let comms = Comms::connect(cfg.opts.clone().replay(true))
        .await
        .map_err(|e| bus(e.to_string()))?;
    if !cfg.force {
        let live = live_processes(&comms).await.map_err(&bus)?;
        let clash: BTreeSet<&str> = ext
            .channels
            .iter()
            .filter(|(n, s)| s != HUB_SOURCE && cfg.play.selection.matches(n, s))
            .map(|(_, s)| s.as_str())
            .filter(|s| *s != process && live.contains(*s))
            .collect();
        if !clash.is_empty() {
            let names: Vec<&str> = clash.into_iter().collect();
            return Err(bus(format!(
                "{} {} live on the hub at {}: replaying would duplicate {}; stop {} or pass --force",
                names.join(", "),
                if names.len() == 1 { "is" } else { "are" },
                cfg.opts.hub,
                if names.len() == 1 { "it" } else { "them" },
                if names.len() == 1 { "it" } else { "them" },
            )));
        }
    }
    let begin = ext
        .start
        .saturating_add((cfg.play.start_s.max(0.0) * 1e9) as u64);
    // The first chunk that can hold frames at or after the start.
    let seek = ext
        .chunks
        .iter()
        .find(|(_, end)| *end >= begin)
        .map(|(o, _)| *o);
    let file = cfg.file.clone();
    let open = move || {
        let mut r = LogReader::open(&file).map_err(|e| e.to_string())?;
        if let Some(offset) = seek {
            r.seek_to(offset);
        }
        Ok(r)
    };
    let clock = RealClock::default();
    let mut sink = CommsSink {
        comms: comms.clone(),
    };
    let file_name = cfg.file.display().to_string();
    let play = playback::play(
        &clock,
        &mut sink,
        &cfg.play,
        (ext.start, ext.end),
        open,
        playback::Controls {
            paused: cfg.paused.clone(),
            progress: cfg.progress.clone(),
        },
        |p| tracing::warn!(file = %file_name, "{p}"),
    );
    tokio::pin!(play);
    tokio::pin!(shutdown);
    let mut tick = tokio::time::interval(cfg.status_interval);
    let mut events = comms.events();
    let mut undelivered = 0u64;
    let status = |p: &Progress| PlaybackStatus {
        file: cfg.file.display().to_string(),
        position_s: p.position_s,
        duration_s: p.duration_s,
        rate: cfg.play.rate,
        paused: p.paused,
        sent: p.sent,
    };
    let result = loop {
        tokio::select! {
            r = &mut play => break r,
            _ = &mut shutdown => {
                let p = cfg.progress.lock().unwrap_or_else(|e| e.into_inner()).clone();
                break Ok(p);
            }
            _ = tick.tick() => {
                let p = cfg.progress.lock().unwrap_or_else(|e| e.into_inner()).clone();
                let _ = comms.publish(&PLAYBACK_STATUS, &status(&p)).await;
            }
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
