//! The logger process: subscribe to everything with a large queue and
//! write every frame, as received, to an MCAP file in the log directory.
//!
//! Receiving runs on the async task; writing and compressing run on a
//! thread of their own, so the two share the machine's cores. Frames go
//! to that thread in batches of what arrived together, and the log time
//! (receive time) of a batch's frames is the moment it was taken. The file is
//! flushed (chunk closed and handed to the OS) every `flush_interval`, so
//! a SIGKILL loses at most that much. A write error (disk full...) is
//! published in LOGGER_STATUS and ends the process with an error.
//!
//! Losses are never silent: the logger asks the hub for a long ping
//! timeout (a short stall costs nothing), and when its link breaks anyway
//! it writes a gap record (`oberon_logfile::gap`) with the span, the hub's
//! count of frames it discarded and each source's skipped seq numbers,
//! and counts gaps and frames lost in LOGGER_STATUS and the end record.

use std::collections::BTreeMap;
use std::future::Future;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use oberon_client::{Comms, CommsEvent, Options};
use oberon_protocol::payloads::{LoggerStatus, LOGGER_STATUS};
use oberon_protocol::{now_ns, Frame};
use tokio::sync::broadcast::error::RecvError;
use tokio::sync::mpsc;

use oberon_logfile::format::{self, compact_time, rfc3339, META_END, META_LOG, META_MISSION};
use oberon_logfile::writer::{LogWriter, WriterOptions};
use oberon_logfile::LogError;

use crate::Error;

/// How the logger runs.
#[derive(Debug, Clone)]
pub struct LoggerConfig {
    /// Connection options; the name is usually `logger`.
    pub opts: Options,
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
}

impl LoggerConfig {
    pub fn new(opts: Options, log_dir: impl Into<PathBuf>) -> LoggerConfig {
        LoggerConfig {
            // The hub keeps up to a million frames / 1 GiB for us.
            opts: opts
                .queue(1 << 20, 1 << 30)
                .subscription_capacity(1 << 13)
                .hub_ping_timeout(Some(DEFAULT_PING_TIMEOUT)),
            log_dir: log_dir.into(),
            mission: None,
            flush_interval: Duration::from_secs(1),
            status_interval: Duration::from_secs(1),
            rotate_bytes: None,
            rotate_after: None,
            writer: WriterOptions::default(),
            prefix: "oberon".into(),
        }
    }
}

/// The ping timeout the logger asks of the hub: a stall shorter than this
/// (a SIGSTOP, a slow disk) costs its queue nothing.
pub const DEFAULT_PING_TIMEOUT: Duration = Duration::from_secs(30);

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

#[derive(Debug, Default)]
struct Shared {
    messages: AtomicU64,
    bytes: AtomicU64,
    drops: AtomicU64,
    gaps: AtomicU64,
    lost: AtomicU64,
    file: Mutex<String>,
    files: Mutex<Vec<PathBuf>>,
    error: Mutex<Option<String>>,
}

fn lock<T>(m: &Mutex<T>) -> std::sync::MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|p| p.into_inner())
}

enum Cmd {
    /// Frames taken from the subscription together, their receive time,
    /// and their share of the in-process byte budget (released once
    /// written). Batches keep the hand-over to the writing thread off the
    /// per-frame path.
    Frames(u64, Vec<Frame>, tokio::sync::OwnedSemaphorePermit),
    Flush,
    /// The link broke at this time (after every frame it brought).
    GapBegin(u64, String),
    /// Connected again at this time.
    GapEnd(u64),
    /// The hub's count of frames it discarded when it closed the link.
    HubDiscarded(u64),
}

/// Frames handed to the writing thread at once, at most.
const BATCH: usize = 1024;

/// Bytes of frames between receiving and writing, at most: the hub queues
/// the rest for us (up to its 1 GiB), and drops and counts beyond that.
const BUFFER_BYTES: u32 = 256 << 20;

/// A free file name for a log started at `ns`.
fn file_name(dir: &Path, prefix: &str, ns: u64) -> PathBuf {
    let base = format!("{prefix}-{}", compact_time(ns));
    let mut path = dir.join(format!("{base}.mcap"));
    let mut n = 2;
    while path.exists() {
        path = dir.join(format!("{base}-{n}.mcap"));
        n += 1;
    }
    path
}

struct FileWriter<'a> {
    cfg: &'a LoggerConfig,
    shared: &'a Shared,
    log: LogWriter<std::io::BufWriter<std::fs::File>>,
    opened: Instant,
    last_flush: Instant,
    dirty: bool,
    part: u32,
}

impl<'a> FileWriter<'a> {
    fn open(
        cfg: &'a LoggerConfig,
        shared: &'a Shared,
        part: u32,
        previous: Option<&Path>,
    ) -> Result<Self, LogError> {
        let start = now_ns();
        let path = file_name(&cfg.log_dir, &cfg.prefix, start);
        let mut log = LogWriter::create(&path, &cfg.writer)?;
        let mut meta = BTreeMap::new();
        meta.insert(
            "writer".to_owned(),
            format!("oberon-logger {}", format::WRITER_VERSION),
        );
        meta.insert("mcap".to_owned(), format::MCAP_VERSION.to_owned());
        meta.insert(
            "protocol".to_owned(),
            oberon_protocol::PROTOCOL_VERSION.to_string(),
        );
        meta.insert("hub".to_owned(), cfg.opts.hub.clone());
        meta.insert("process".to_owned(), cfg.opts.name.clone());
        meta.insert("start".to_owned(), start.to_string());
        meta.insert("start_utc".to_owned(), rfc3339(start));
        meta.insert("part".to_owned(), part.to_string());
        if let Some(p) = previous {
            meta.insert("previous".to_owned(), p.display().to_string());
        }
        log.write_metadata(META_LOG, meta)?;
        if let Some((mpath, text)) = &cfg.mission {
            let mut m = BTreeMap::new();
            m.insert("path".to_owned(), mpath.display().to_string());
            m.insert("text".to_owned(), text.clone());
            log.write_metadata(META_MISSION, m)?;
        }
        log.flush()?;
        *lock(&shared.file) = path.display().to_string();
        lock(&shared.files).push(path.clone());
        tracing::info!(file = %path.display(), "logging");
        Ok(FileWriter {
            cfg,
            shared,
            log,
            opened: Instant::now(),
            last_flush: Instant::now(),
            dirty: false,
            part,
        })
    }

    fn write(&mut self, log_time: u64, frame: &Frame) -> Result<(), LogError> {
        if frame.is_control() {
            return Ok(());
        }
        self.log.write_frame(log_time, frame)?;
        self.dirty = true;
        self.shared.messages.fetch_add(1, Ordering::Relaxed);
        self.shared
            .bytes
            .fetch_add(frame.wire_len() as u64, Ordering::Relaxed);
        Ok(())
    }

    /// Flushes if the interval has passed: once per batch, not per frame.
    fn flush_if_due(&mut self) -> Result<(), LogError> {
        if self.last_flush.elapsed() >= self.cfg.flush_interval {
            self.flush()?;
        }
        Ok(())
    }

    fn flush(&mut self) -> Result<(), LogError> {
        if self.dirty {
            self.log.flush()?;
            self.dirty = false;
        }
        self.last_flush = Instant::now();
        Ok(())
    }

    fn rotation_due(&self) -> bool {
        self.cfg
            .rotate_bytes
            .is_some_and(|b| self.log.file_size() >= b)
            || self
                .cfg
                .rotate_after
                .is_some_and(|d| self.opened.elapsed() >= d)
    }

    /// Writes the open gap's record once it has settled (or now).
    fn settle_gap(&mut self, force: bool) -> Result<(), LogError> {
        if let Some(gap) = self.log.settle_gap(force)? {
            self.dirty = true;
            self.shared.lost.fetch_add(gap.lost(), Ordering::Relaxed);
            tracing::warn!(
                lost = gap.lost(),
                hub_discarded = ?gap.hub_discarded,
                seq_missing = gap.seq_missing(),
                "gap recorded: {}",
                gap.reason
            );
        }
        Ok(())
    }

    fn close(mut self) -> Result<PathBuf, LogError> {
        self.settle_gap(true)?;
        let stats = self.log.stats().clone();
        let end = now_ns();
        let mut meta = BTreeMap::new();
        meta.insert("messages".to_owned(), stats.messages.to_string());
        meta.insert("bytes".to_owned(), stats.bytes.to_string());
        meta.insert(
            "drops".to_owned(),
            self.shared.drops.load(Ordering::Relaxed).to_string(),
        );
        meta.insert("end".to_owned(), end.to_string());
        meta.insert("end_utc".to_owned(), rfc3339(end));
        meta.insert(
            "seq_gaps".to_owned(),
            serde_json::to_string(&stats.seq_gaps).unwrap_or_default(),
        );
        // Gap records in this file and the frames they lost.
        meta.insert("gaps".to_owned(), stats.gaps.to_string());
        meta.insert("lost".to_owned(), stats.lost.to_string());
        self.log.write_metadata(META_END, meta)?;
        let path = self.log.path().to_owned();
        self.log.close()?;
        tracing::info!(file = %path.display(), messages = stats.messages, "closed");
        Ok(path)
    }
}

/// The writing thread: frames in, files out, until the channel closes.
fn write_loop(
    cfg: &LoggerConfig,
    shared: &Shared,
    mut rx: mpsc::Receiver<Cmd>,
) -> Result<(), LogError> {
    std::fs::create_dir_all(&cfg.log_dir)
        .map_err(|e| LogError::io(&cfg.log_dir, "cannot create the directory of", e))?;
    let mut part = 1;
    let mut file = FileWriter::open(cfg, shared, part, None)?;
    while let Some(cmd) = rx.blocking_recv() {
        match cmd {
            Cmd::Frames(t, frames, _permit) => {
                for frame in &frames {
                    file.write(t, frame)?;
                }
                file.settle_gap(false)?;
                file.flush_if_due()?;
            }
            Cmd::Flush => {
                file.settle_gap(false)?;
                file.flush()?;
            }
            Cmd::GapBegin(at, reason) => {
                if file.log.begin_gap(at, &reason)?.is_some() {
                    tracing::warn!("a gap began before the last one settled");
                }
                shared.gaps.fetch_add(1, Ordering::Relaxed);
            }
            Cmd::GapEnd(at) => file.log.end_gap(at),
            Cmd::HubDiscarded(count) => {
                if !file.log.gap_hub_discarded(count) {
                    tracing::warn!(count, "the hub discarded frames outside a gap");
                }
            }
        }
        if file.rotation_due() {
            let _ = file.part;
            let closed = file.close()?;
            part += 1;
            file = FileWriter::open(cfg, shared, part, Some(&closed))?;
        }
    }
    file.close()?;
    Ok(())
}

/// Runs the logger until `shutdown` completes (then closes the file with
/// its summary) or a write error stops it.
pub async fn run(
    cfg: LoggerConfig,
    shutdown: impl Future<Output = ()>,
) -> Result<LoggerSummary, Error> {
    let process = cfg.opts.name.clone();
    let bus = |reason: String| Error::Bus {
        process: process.clone(),
        reason,
    };
    let comms = Comms::connect(cfg.opts.clone())
        .await
        .map_err(|e| bus(e.to_string()))?;
    let mut sub = comms.subscribe_raw("*");
    sub.ready().await;
    let shared = Arc::new(Shared::default());
    let (tx, rx) = mpsc::channel::<Cmd>(1 << 12);
    let budget = Arc::new(tokio::sync::Semaphore::new(BUFFER_BYTES as usize));
    let thread = {
        let (cfg, shared) = (cfg.clone(), shared.clone());
        std::thread::Builder::new()
            .name("logger-writer".into())
            .spawn(move || {
                let r = write_loop(&cfg, &shared, rx);
                if let Err(e) = &r {
                    *lock(&shared.error) = Some(e.to_string());
                }
                r
            })
            .map_err(|e| bus(format!("cannot start the writer thread: {e}")))?
    };
    let mut events = comms.events();
    let mut tick = tokio::time::interval(cfg.status_interval.min(cfg.flush_interval));
    let mut last_status = Instant::now();
    tokio::pin!(shutdown);
    let status = |error: String| LoggerStatus {
        file: lock(&shared.file).clone(),
        messages: shared.messages.load(Ordering::Relaxed),
        bytes: shared.bytes.load(Ordering::Relaxed),
        drops: shared.drops.load(Ordering::Relaxed),
        error,
        gaps: shared.gaps.load(Ordering::Relaxed),
        lost: shared.lost.load(Ordering::Relaxed),
    };
    let mut failed = false;
    let mut disconnected = false;
    let mut batch = Vec::with_capacity(BATCH);
    loop {
        tokio::select! {
            biased;
            _ = &mut shutdown => break,
            n = sub.recv_many(&mut batch, BATCH) => match n {
                Ok(0) => break,
                Ok(_) => {
                    let t = now_ns();
                    let bytes: usize = batch.iter().map(Frame::wire_len).sum();
                    let share = (bytes.min(BUFFER_BYTES as usize) as u32).max(1);
                    let Ok(permit) = budget.clone().acquire_many_owned(share).await else {
                        failed = true;
                        break;
                    };
                    let frames = std::mem::replace(&mut batch, Vec::with_capacity(BATCH));
                    if tx.send(Cmd::Frames(t, frames, permit)).await.is_err() {
                        failed = true;
                        break;
                    }
                }
                Err(e) => tracing::warn!("{e}"),
            },
            // Biased: the subscription is empty when an event is taken, so
            // a gap begins after every frame the broken link brought.
            ev = events.recv() => {
                let cmd = match ev {
                    Ok(CommsEvent::Dropped { .. }) => None,
                    Ok(CommsEvent::Disconnected { reason }) => {
                        disconnected = true;
                        Some(Cmd::GapBegin(now_ns(), reason))
                    }
                    Ok(CommsEvent::Connected) if disconnected => {
                        disconnected = false;
                        Some(Cmd::GapEnd(now_ns()))
                    }
                    Ok(CommsEvent::Discarded { count, .. }) => Some(Cmd::HubDiscarded(count)),
                    Ok(_) => None,
                    Err(RecvError::Lagged(n)) => {
                        tracing::warn!("{n} link events missed: a gap may go unrecorded");
                        None
                    }
                    Err(RecvError::Closed) => None,
                };
                shared.drops.store(comms.dropped(), Ordering::Relaxed);
                if let Some(cmd) = cmd {
                    if tx.send(cmd).await.is_err() {
                        failed = true;
                        break;
                    }
                }
            }
            _ = tick.tick() => {
                shared.drops.store(comms.dropped(), Ordering::Relaxed);
                if lock(&shared.error).is_some() || tx.send(Cmd::Flush).await.is_err() {
                    failed = true;
                    break;
                }
                if last_status.elapsed() >= cfg.status_interval {
                    last_status = Instant::now();
                    let _ = comms.publish(&LOGGER_STATUS, &status(String::new())).await;
                }
            }
        }
    }
    drop(sub);
    drop(tx);
    let joined = tokio::task::spawn_blocking(move || thread.join()).await;
    let result = match joined {
        Ok(Ok(r)) => r.map_err(Error::from),
        _ => Err(bus("the writer thread panicked".into())),
    };
    let summary = LoggerSummary {
        files: lock(&shared.files).clone(),
        messages: shared.messages.load(Ordering::Relaxed),
        bytes: shared.bytes.load(Ordering::Relaxed),
        drops: shared.drops.load(Ordering::Relaxed),
        gaps: shared.gaps.load(Ordering::Relaxed),
        lost: shared.lost.load(Ordering::Relaxed),
    };
    match result {
        Ok(()) if !failed => {
            let _ = comms.publish(&LOGGER_STATUS, &status(String::new())).await;
            comms.close().await;
            Ok(summary)
        }
        Ok(()) => Err(bus("the writer stopped".into())),
        Err(e) => {
            let reason = e.to_string();
            tracing::error!("{reason}");
            let _ = comms.publish(&LOGGER_STATUS, &status(reason)).await;
            comms.close().await;
            Err(e)
        }
    }
}
