//! The logger's writing thread: batches of frames in, MCAP files out,
//! with rotation, flushes, gap records and the end record of each file.
//! It runs on a thread of its own so that encoding shares the machine's
//! cores with receiving; the log writer compresses and writes each chunk
//! on a further thread (`oberon_logfile`'s sink), pipelined with encoding.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Mutex;
use std::time::{Duration, Instant};

use oberon_logfile::format::{self, compact_time, rfc3339, META_END, META_LOG, META_MISSION};
use oberon_logfile::writer::{LogWriter, WriterOptions};
use oberon_logfile::LogError;
use oberon_protocol::payloads::LoggerStatus;
use oberon_protocol::{now_ns, Frame};
use tokio::sync::mpsc;

/// What the writing thread needs to know: where and how to write, and what
/// to put in each file's first record.
#[derive(Debug, Clone)]
pub struct WriteConfig {
    pub log_dir: PathBuf,
    /// The mission file's path and text, stored as metadata.
    pub mission: Option<(PathBuf, String)>,
    pub flush_interval: Duration,
    /// Start a new file after this many bytes on disk.
    pub rotate_bytes: Option<u64>,
    /// Start a new file after this long.
    pub rotate_after: Option<Duration>,
    pub writer: WriterOptions,
    /// File names are `<prefix>-<UTC start>.mcap`.
    pub prefix: String,
    /// The hub's address and the logger's name, stored as metadata.
    pub hub: String,
    pub process: String,
}

/// Counters the receiving side reads while the thread writes.
#[derive(Debug, Default)]
pub struct Shared {
    pub messages: AtomicU64,
    pub bytes: AtomicU64,
    pub drops: AtomicU64,
    pub gaps: AtomicU64,
    pub lost: AtomicU64,
    pub file: Mutex<String>,
    pub files: Mutex<Vec<PathBuf>>,
    pub error: Mutex<Option<String>>,
}

impl Shared {
    /// LOGGER_STATUS now, with `error` (empty when all is well).
    pub fn status(&self, error: String) -> LoggerStatus {
        LoggerStatus {
            file: lock(&self.file).clone(),
            messages: self.messages.load(Ordering::Relaxed),
            bytes: self.bytes.load(Ordering::Relaxed),
            drops: self.drops.load(Ordering::Relaxed),
            error,
            gaps: self.gaps.load(Ordering::Relaxed),
            lost: self.lost.load(Ordering::Relaxed),
        }
    }

    pub fn error(&self) -> Option<String> {
        lock(&self.error).clone()
    }

    pub fn files(&self) -> Vec<PathBuf> {
        lock(&self.files).clone()
    }
}

pub fn lock<T>(m: &Mutex<T>) -> std::sync::MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|p| p.into_inner())
}

/// What the receiving side sends the writing thread.
#[derive(Debug)]
pub enum Cmd {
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
    cfg: &'a WriteConfig,
    shared: &'a Shared,
    log: LogWriter<std::io::BufWriter<std::fs::File>>,
    opened: Instant,
    last_flush: Instant,
    dirty: bool,
}

impl<'a> FileWriter<'a> {
    fn open(
        cfg: &'a WriteConfig,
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
        meta.insert("hub".to_owned(), cfg.hub.clone());
        meta.insert("process".to_owned(), cfg.process.clone());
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
pub fn write_loop(
    cfg: &WriteConfig,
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
            let closed = file.close()?;
            part += 1;
            file = FileWriter::open(cfg, shared, part, Some(&closed))?;
        }
    }
    file.close()?;
    Ok(())
}
