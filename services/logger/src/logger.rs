//! The logger process, an app on the framework: subscribe to everything
//! with a large queue and write every frame, as received, to an MCAP file
//! in the log directory.
//!
//! Receiving runs on a task of its own ([`crate::receive`]); encoding on a
//! thread of its own ([`crate::log_files`]), and compressing and writing
//! on the log writer's sink thread, so the three share the machine's cores. The log time (receive time) of a batch's
//! frames is the moment it was taken. The file is flushed (chunk closed
//! and handed to the OS) every `flush_interval`, so a SIGKILL loses at most
//! that much. A write error (disk full...) is published in LOGGER_STATUS
//! and ends the process with an error.
//!
//! Losses are never silent: the logger asks the hub for a long ping
//! timeout (a short stall costs nothing), and when its link breaks anyway
//! it writes a gap record (`oberon_logfile::gap`) with the span, the hub's
//! count of frames it discarded and each source's skipped seq numbers,
//! and counts gaps and frames lost in LOGGER_STATUS and the end record.

use std::any::Any;
use std::path::PathBuf;
use std::sync::atomic::Ordering;
use std::sync::{Arc, Mutex};
use std::time::Duration;

use oberon_app::{App, AppError, Context};
use oberon_client::Options;
use oberon_logfile::writer::WriterOptions;
use oberon_protocol::payloads::LOGGER_STATUS;
use tokio::sync::{mpsc, oneshot};

use crate::log_files::{self, lock, Shared, WriteConfig};
use crate::receive::{Receiver, Stopped};

/// The ping timeout the logger asks of the hub: a stall shorter than this
/// (a SIGSTOP, a slow disk) costs its queue nothing.
pub const DEFAULT_PING_TIMEOUT: Duration = Duration::from_secs(30);

/// How the logger runs: its files, and what it asks of the hub.
#[derive(Debug, Clone)]
pub struct LoggerSettings {
    pub log_dir: PathBuf,
    /// The mission file's path and text, stored as metadata.
    pub mission: Option<(PathBuf, String)>,
    pub flush_interval: Duration,
    pub status_interval: Duration,
    /// Start a new file after this many bytes on disk.
    pub rotate_bytes: Option<u64>,
    /// Start a new file after this long.
    pub rotate_after: Option<Duration>,
    pub writer: WriterOptions,
    /// File names are `<prefix>-<UTC start>.mcap`.
    pub prefix: String,
    /// The hub's address, stored as metadata.
    pub hub: String,
    /// The queue asked of the hub, frames and bytes (its budget caps it).
    pub queue_frames: u32,
    pub queue_bytes: u64,
    /// How long the hub may hear nothing before it closes the link.
    pub ping_timeout: Duration,
    /// What the run wrote, filled in when it ends.
    pub summary: Arc<Mutex<LoggerSummary>>,
}

impl LoggerSettings {
    pub fn new(log_dir: impl Into<PathBuf>, hub: impl Into<String>) -> LoggerSettings {
        LoggerSettings {
            log_dir: log_dir.into(),
            hub: hub.into(),
            mission: None,
            flush_interval: Duration::from_secs(1),
            status_interval: Duration::from_secs(1),
            rotate_bytes: None,
            rotate_after: None,
            writer: WriterOptions::default(),
            prefix: "oberon".into(),
            // The hub keeps up to a million frames / 1 GiB for us.
            queue_frames: 1 << 20,
            queue_bytes: 1 << 30,
            ping_timeout: DEFAULT_PING_TIMEOUT,
            summary: Arc::default(),
        }
    }
}

/// What a run wrote.
#[derive(Debug, Clone, Default)]
pub struct LoggerSummary {
    pub files: Vec<PathBuf>,
    pub messages: u64,
    pub bytes: u64,
    pub drops: u64,
    pub gaps: u64,
    pub lost: u64,
}

/// The receiving task ended by itself (an `on_event` item).
struct ReceiveEnded;

/// The logger on the bus.
#[derive(Debug)]
pub struct Logger {
    shared: Arc<Shared>,
    summary: Arc<Mutex<LoggerSummary>>,
    stop: Option<oneshot::Sender<()>>,
    receiving: Option<tokio::task::JoinHandle<Stopped>>,
    writing: Option<std::thread::JoinHandle<Result<(), oberon_logfile::LogError>>>,
}

impl App for Logger {
    type Settings = LoggerSettings;

    fn options(s: &LoggerSettings, options: Options) -> Options {
        options
            .queue(s.queue_frames, s.queue_bytes)
            .subscription_capacity(1 << 13)
            .hub_ping_timeout(Some(s.ping_timeout))
    }

    async fn start(s: LoggerSettings, ctx: &mut Context) -> Result<Self, AppError> {
        let comms = ctx.comms().clone();
        let mut sub = comms.subscribe_raw("*");
        sub.ready().await;
        let shared = Arc::new(Shared::default());
        let (tx, rx) = mpsc::channel(1 << 12);
        let cfg = WriteConfig {
            log_dir: s.log_dir,
            mission: s.mission,
            flush_interval: s.flush_interval,
            rotate_bytes: s.rotate_bytes,
            rotate_after: s.rotate_after,
            writer: s.writer,
            prefix: s.prefix,
            hub: s.hub,
            process: ctx.name().to_owned(),
        };
        let writing = {
            let shared = shared.clone();
            std::thread::Builder::new()
                .name("logger-writer".into())
                .spawn(move || {
                    let r = log_files::write_loop(&cfg, &shared, rx);
                    if let Err(e) = &r {
                        *lock(&shared.error) = Some(e.to_string());
                    }
                    r
                })
                .map_err(|e| ctx.fail(format!("cannot start the writer thread: {e}")))?
        };
        let receiver = Receiver {
            comms,
            sub,
            tx,
            shared: shared.clone(),
            flush_interval: s.flush_interval,
            status_interval: s.status_interval,
        };
        let (stop, stopped) = oneshot::channel();
        let events = ctx.events();
        let receiving = tokio::spawn(async move {
            let r = receiver.run(stopped).await;
            if r.is_err() {
                let _ = events.send(Box::new(ReceiveEnded)).await;
            }
            r
        });
        Ok(Logger {
            shared,
            summary: s.summary,
            stop: Some(stop),
            receiving: Some(receiving),
            writing: Some(writing),
        })
    }

    async fn on_event(
        &mut self,
        ctx: &mut Context,
        event: Box<dyn Any + Send>,
    ) -> Result<(), AppError> {
        if event.downcast_ref::<ReceiveEnded>().is_some() {
            return self.finish(ctx).await;
        }
        Ok(())
    }

    async fn on_stop(&mut self, ctx: &mut Context) -> Result<(), AppError> {
        self.finish(ctx).await
    }
}

impl Logger {
    /// Stops receiving (after what the hub had routed), closes the file
    /// with its end record, publishes the last LOGGER_STATUS.
    async fn finish(&mut self, ctx: &mut Context) -> Result<(), AppError> {
        if self.writing.is_none() {
            return Ok(()); // finished already (on an error event)
        }
        if let Some(stop) = self.stop.take() {
            let _ = stop.send(());
        }
        let received = match self.receiving.take() {
            Some(task) => task
                .await
                .unwrap_or_else(|_| Err("the receiving task panicked".into())),
            None => Ok(()),
        };
        let written = match self.writing.take() {
            Some(thread) => match tokio::task::spawn_blocking(move || thread.join()).await {
                Ok(Ok(r)) => r.map_err(|e| e.to_string()),
                _ => Err("the writer thread panicked".into()),
            },
            None => Ok(()),
        };
        let s = &self.shared;
        *lock(&self.summary) = LoggerSummary {
            files: s.files(),
            messages: s.messages.load(Ordering::Relaxed),
            bytes: s.bytes.load(Ordering::Relaxed),
            drops: s.drops.load(Ordering::Relaxed),
            gaps: s.gaps.load(Ordering::Relaxed),
            lost: s.lost.load(Ordering::Relaxed),
        };
        // A write error is the cause when both failed.
        let error = written.and(received).err();
        let status = s.status(error.clone().unwrap_or_default());
        let _ = ctx.publish(&LOGGER_STATUS, &status).await;
        match error {
            None => {
                ctx.stop();
                Ok(())
            }
            Some(e) => Err(ctx.fail(e)),
        }
    }
}
