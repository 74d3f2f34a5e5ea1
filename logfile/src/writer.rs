//! Writes frames into an MCAP log (see [`crate::format`]).
//!
//! The chunk path is our own ([`crate::encode`], [`crate::sink`]): this
//! thread lays each message record into the open chunk's buffer, a thread
//! of the writer's own compresses and writes finished chunks meanwhile.
//! Flushing ends the current chunk and waits until the sink has handed
//! everything to the OS, so everything written before a flush is in
//! complete, CRC-checked chunks on disk: a SIGKILL loses at most what came
//! after the last flush.

use std::collections::hash_map::DefaultHasher;
use std::collections::{BTreeMap, HashMap};
use std::fs::File;
use std::hash::{Hash, Hasher};
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::mpsc;
use std::sync::Arc;
use std::thread::JoinHandle;

use oberon_protocol::header_memo::HeaderMemo;
use oberon_protocol::payloads::payload_codec;
use oberon_protocol::{Frame, HeaderRef};

use crate::encode::{self, Statistics};
use crate::format::{self, MESSAGE_ENCODING, META_GAP, PROFILE, SCHEMA_ENCODING};
use crate::gap::{Gap, PendingGap};
use crate::sink::{Chunk, Job, Sink, Summary};
use crate::LogError;

/// Finished chunks queued for the sink, at most: beyond that the writing
/// thread waits (the sink is the slower one).
const CHUNKS_IN_FLIGHT: usize = 2;

/// Chunk compression, as MCAP names it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Compression {
    None,
    Zstd,
    Lz4,
}

/// How a log is written.
#[derive(Debug, Clone)]
pub struct WriterOptions {
    /// Uncompressed bytes after which a chunk ends (besides each flush).
    pub chunk_size: u64,
    /// How chunks are compressed: zstd (the default) makes the smallest
    /// files, lz4 is faster to write, none costs disk.
    pub compression: Compression,
    /// zstd level, 0 = the library default (3); lz4's is mcap's own.
    pub compression_level: u32,
    /// zstd worker threads besides the sink's own; 0 compresses on the
    /// sink thread alone.
    pub compression_threads: u32,
}

impl Default for WriterOptions {
    fn default() -> Self {
        WriterOptions {
            chunk_size: 1024 * 1024,
            compression: Compression::Zstd,
            compression_level: 0,
            compression_threads: 0,
        }
    }
}

/// What the writer saw, for status messages and the end metadata.
#[derive(Debug, Clone, Default)]
pub struct WriteStats {
    pub messages: u64,
    /// Frame bytes logged (uncompressed).
    pub bytes: u64,
    pub first_log_time: Option<u64>,
    pub last_log_time: Option<u64>,
    /// Missing header seq numbers per source (point-to-point messages to
    /// other processes also leave gaps: the logger never sees them).
    pub seq_gaps: BTreeMap<String, u64>,
    /// Gap records written (the logger lost its link) and their frames lost.
    pub gaps: u64,
    pub lost: u64,
}

#[derive(Debug)]
struct ChannelEntry {
    name: String,
    source: String,
    schema: u32,
    /// Index in `LogWriter::sources`.
    source_at: usize,
}

/// A source's newest seq number, for the seq gap count.
#[derive(Debug)]
struct Source {
    name: String,
    last_seq: u64,
}

fn key(name: &str, source: &str, schema: u32) -> u64 {
    let mut h = DefaultHasher::new();
    name.hash(&mut h);
    source.hash(&mut h);
    schema.hash(&mut h);
    h.finish()
}

type SinkThread<W> = JoinHandle<Result<Option<W>, LogError>>;

/// An open log.
pub struct LogWriter<W: Write + Send + 'static> {
    path: PathBuf,
    chunk_size: usize,
    jobs: Option<mpsc::SyncSender<Job>>,
    recycle: mpsc::Receiver<Chunk>,
    acks: mpsc::Receiver<()>,
    sink: Option<SinkThread<W>>,
    chunk: Chunk,
    /// Channel ids (their index) by a hash of name, source and schema.
    by_key: HashMap<u64, Vec<u16>>,
    channels: Vec<ChannelEntry>,
    /// The channel of the previous frame: floods repeat one.
    last_channel: Option<u16>,
    schemas: HashMap<u32, u16>,
    sources: Vec<Source>,
    source_at: HashMap<String, usize>,
    /// Schema and Channel records, for the summary.
    schema_records: Vec<u8>,
    channel_records: Vec<u8>,
    per_channel: Vec<u64>,
    stats: WriteStats,
    failed: bool,
    end: Arc<AtomicU64>,
    gap: Option<PendingGap>,
    /// The newest header stamp logged: where a gap starts.
    last_stamp: Option<u64>,
    /// Floods repeat one header's names: decoded once.
    memo: HeaderMemo,
}

impl<W: Write + Send + 'static> std::fmt::Debug for LogWriter<W> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("LogWriter")
            .field("path", &self.path)
            .field("stats", &self.stats)
            .finish_non_exhaustive()
    }
}

impl LogWriter<BufWriter<File>> {
    /// Creates `path` (never overwriting an existing file).
    pub fn create(path: &Path, opts: &WriterOptions) -> Result<Self, LogError> {
        let file = File::options()
            .write(true)
            .create_new(true)
            .open(path)
            .map_err(|e| LogError::io(path, "cannot create", e))?;
        LogWriter::new(BufWriter::with_capacity(256 * 1024, file), path, opts)
    }

    /// Closes the file cleanly and syncs it to the disk.
    pub fn close(mut self) -> Result<WriteStats, LogError> {
        let (stats, out) = self.finish_inner()?;
        if let Some(out) = out {
            let file = out
                .into_inner()
                .map_err(|e| LogError::io(&self.path, "cannot write", e.into_error()))?;
            file.sync_all()
                .map_err(|e| LogError::io(&self.path, "cannot sync", e))?;
        }
        Ok(stats)
    }
}

impl<W: Write + Send + 'static> LogWriter<W> {
    /// Starts a log on `out`; `path` only names it in errors.
    pub fn new(out: W, path: &Path, opts: &WriterOptions) -> Result<Self, LogError> {
        let end = Arc::new(AtomicU64::new(0));
        let sink = Sink::new(
            out,
            path,
            end.clone(),
            opts.compression,
            opts.compression_level,
            opts.compression_threads,
        )?;
        let (jobs, jobs_rx) = mpsc::sync_channel(CHUNKS_IN_FLIGHT);
        let (recycle_tx, recycle) = mpsc::channel();
        let (acks_tx, acks) = mpsc::channel();
        let thread = std::thread::Builder::new()
            .name("log-sink".into())
            .spawn(move || sink.run(jobs_rx, recycle_tx, acks_tx))
            .map_err(|e| LogError::io(path, "cannot start the writing thread of", e))?;
        let mut w = LogWriter {
            path: path.to_owned(),
            chunk_size: usize::try_from(opts.chunk_size)
                .unwrap_or(usize::MAX)
                .max(1),
            jobs: Some(jobs),
            recycle,
            acks,
            sink: Some(thread),
            chunk: Chunk::default(),
            by_key: HashMap::new(),
            channels: Vec::new(),
            last_channel: None,
            schemas: HashMap::new(),
            sources: Vec::new(),
            source_at: HashMap::new(),
            schema_records: Vec::new(),
            channel_records: Vec::new(),
            per_channel: Vec::new(),
            stats: WriteStats::default(),
            failed: false,
            end,
            gap: None,
            last_stamp: None,
            memo: HeaderMemo::default(),
        };
        w.chunk.clear();
        let mut start = mcap::MAGIC.to_vec();
        let library = format!(
            "oberon-logger/{} mcap-rust/{}",
            format::WRITER_VERSION,
            mcap::VERSION
        );
        encode::header(&mut start, PROFILE, &library);
        w.send(Job::Raw(start))?;
        Ok(w)
    }

    pub fn path(&self) -> &Path {
        &self.path
    }

    pub fn stats(&self) -> &WriteStats {
        &self.stats
    }

    /// Bytes in the file so far (compressed, as they reach the stream),
    /// for size rotation; chunks still queued for the sink not counted.
    pub fn file_size(&self) -> u64 {
        self.end.load(Ordering::Relaxed)
    }

    /// The sink's error once it has stopped (it only stops on one).
    fn sink_error(&mut self) -> LogError {
        self.failed = true;
        self.jobs = None;
        match self.sink.take().map(JoinHandle::join) {
            Some(Ok(Err(e))) => e,
            Some(Err(_)) => LogError::io(
                &self.path,
                "cannot write",
                std::io::Error::other("the writing thread panicked"),
            ),
            _ => LogError::Failed {
                path: self.path.display().to_string(),
            },
        }
    }

    fn send(&mut self, job: Job) -> Result<(), LogError> {
        if self.failed {
            return Err(LogError::Failed {
                path: self.path.display().to_string(),
            });
        }
        let sent = match &self.jobs {
            Some(jobs) => jobs.send(job).is_ok(),
            None => false,
        };
        if sent {
            Ok(())
        } else {
            Err(self.sink_error())
        }
    }

    /// Hands the open chunk to the sink (if it holds anything) and takes
    /// a spare buffer back.
    fn end_chunk(&mut self) -> Result<(), LogError> {
        if self.chunk.data.is_empty() {
            return Ok(());
        }
        let mut next = self.recycle.try_recv().unwrap_or_default();
        next.clear();
        let full = std::mem::replace(&mut self.chunk, next);
        self.send(Job::Chunk(full))
    }

    /// Writes a metadata record (a name and string pairs), after the open
    /// chunk.
    pub fn write_metadata(
        &mut self,
        name: &str,
        pairs: BTreeMap<String, String>,
    ) -> Result<(), LogError> {
        self.end_chunk()?;
        let mut bytes = Vec::new();
        encode::metadata(&mut bytes, name, &pairs);
        self.send(Job::Metadata(name.to_owned(), bytes))
    }

    fn schema_id(&mut self, schema: u32) -> Result<u16, LogError> {
        if let Some(&id) = self.schemas.get(&schema) {
            return Ok(id);
        }
        // Schema id 0 means "none" in MCAP.
        let Ok(id) = u16::try_from(self.schemas.len() + 1) else {
            return Err(LogError::mcap(
                &self.path,
                "cannot add a schema to",
                mcap::McapError::TooManySchemas,
            ));
        };
        let type_name = payload_codec(schema).map_or("unknown", |c| c.type_name);
        let data = serde_json::json!({"type_name": type_name, "schema_id": schema}).to_string();
        let at = self.chunk.data.len();
        encode::schema(
            &mut self.chunk.data,
            id,
            type_name,
            SCHEMA_ENCODING,
            data.as_bytes(),
        );
        self.schema_records
            .extend_from_slice(&self.chunk.data[at..]);
        self.schemas.insert(schema, id);
        Ok(id)
    }

    fn source_at(&mut self, source: &str) -> usize {
        if let Some(&at) = self.source_at.get(source) {
            return at;
        }
        let at = self.sources.len();
        self.sources.push(Source {
            name: source.to_owned(),
            last_seq: u64::MAX,
        });
        self.source_at.insert(source.to_owned(), at);
        at
    }

    fn channel_id(&mut self, name: &str, source: &str, schema: u32) -> Result<u16, LogError> {
        let same = |e: &ChannelEntry| e.schema == schema && e.name == name && e.source == source;
        if let Some(id) = self.last_channel {
            if same(&self.channels[id as usize]) {
                return Ok(id);
            }
        }
        let k = key(name, source, schema);
        if let Some(ids) = self.by_key.get(&k) {
            if let Some(&id) = ids.iter().find(|&&id| same(&self.channels[id as usize])) {
                self.last_channel = Some(id);
                return Ok(id);
            }
        }
        let Ok(id) = u16::try_from(self.channels.len()) else {
            return Err(LogError::mcap(
                &self.path,
                "cannot add a channel to",
                mcap::McapError::TooManyChannels,
            ));
        };
        let schema_id = self.schema_id(schema)?;
        let mut meta = BTreeMap::new();
        meta.insert("source".to_owned(), source.to_owned());
        meta.insert("schema_id".to_owned(), schema.to_string());
        let at = self.chunk.data.len();
        encode::channel(
            &mut self.chunk.data,
            id,
            schema_id,
            name,
            MESSAGE_ENCODING,
            &meta,
        );
        self.channel_records
            .extend_from_slice(&self.chunk.data[at..]);
        let source_at = self.source_at(source);
        self.channels.push(ChannelEntry {
            name: name.to_owned(),
            source: source.to_owned(),
            schema,
            source_at,
        });
        self.per_channel.push(0);
        self.by_key.entry(k).or_default().push(id);
        self.last_channel = Some(id);
        Ok(id)
    }

    /// Logs one message frame received at `log_time` (ns since the epoch).
    /// Control frames and frames whose header does not decode are refused.
    pub fn write_frame(&mut self, log_time: u64, frame: &Frame) -> Result<(), LogError> {
        if self.failed {
            return Err(LogError::Failed {
                path: self.path.display().to_string(),
            });
        }
        // Taken out for the call, so that the header may borrow it.
        let mut memo = std::mem::take(&mut self.memo);
        let written = match memo.header(frame) {
            Ok((header, _)) => self.write_message(log_time, frame, &header),
            Err(e) => Err(LogError::BadFrame {
                reason: e.to_string(),
            }),
        };
        self.memo = memo;
        written
    }

    fn write_message(
        &mut self,
        log_time: u64,
        frame: &Frame,
        header: &HeaderRef<'_>,
    ) -> Result<(), LogError> {
        let channel = self.channel_id(header.name, header.source, header.schema)?;
        if let Some(gap) = &mut self.gap {
            gap.saw(header.source, header.seq);
        }
        self.last_stamp = Some(
            self.last_stamp
                .map_or(header.stamp, |s| s.max(header.stamp)),
        );
        let source = &mut self.sources[self.channels[channel as usize].source_at];
        // u64::MAX: not seen yet.
        if source.last_seq != u64::MAX && header.seq > source.last_seq + 1 {
            *self.stats.seq_gaps.entry(source.name.clone()).or_default() +=
                header.seq - source.last_seq - 1;
        }
        source.last_seq = header.seq;
        let c = &mut self.chunk;
        let offset = c.data.len() as u64;
        // MCAP's sequence is u32: the low bits; the full u64 is in the frame.
        encode::message(
            &mut c.data,
            channel,
            header.seq as u32,
            log_time,
            header.stamp,
            frame.as_bytes(),
        );
        if c.index.len() <= channel as usize {
            c.index.resize_with(channel as usize + 1, Vec::new);
        }
        c.index[channel as usize].push((log_time, offset));
        c.start = c.start.min(log_time);
        c.end = c.end.max(log_time);
        c.messages += 1;
        self.per_channel[channel as usize] += 1;
        self.stats.messages += 1;
        self.stats.bytes += frame.wire_len() as u64;
        self.stats.first_log_time.get_or_insert(log_time);
        self.stats.last_log_time = Some(log_time);
        if self.chunk.data.len() >= self.chunk_size {
            self.end_chunk()?;
        }
        Ok(())
    }

    fn last_seq(&self) -> HashMap<String, u64> {
        self.sources
            .iter()
            .filter(|s| s.last_seq != u64::MAX)
            .map(|s| (s.name.clone(), s.last_seq))
            .collect()
    }

    /// The link to the hub broke at `at` (ns): opens a gap from the newest
    /// frame logged (its stamp: the receive time of what a stalled logger
    /// reads late says nothing of the hole), remembering where every
    /// source's seq stood. A gap still open is written first.
    pub fn begin_gap(&mut self, at: u64, reason: &str) -> Result<Option<Gap>, LogError> {
        let written = self.settle_gap(true)?;
        let start = self.last_stamp.map_or(at, |s| s.min(at));
        self.gap = Some(PendingGap::open(start, reason, &self.last_seq()));
        Ok(written)
    }

    /// Connected again at `at` (ns).
    pub fn end_gap(&mut self, at: u64) {
        if let Some(gap) = &mut self.gap {
            gap.end(at);
        }
    }

    /// The hub's count of frames it discarded for us, for the open gap.
    /// False when no gap is open.
    pub fn gap_hub_discarded(&mut self, count: u64) -> bool {
        match &mut self.gap {
            Some(gap) => {
                *gap.gap.hub_discarded.get_or_insert(0) += count;
                true
            }
            None => false,
        }
    }

    /// Writes the open gap's record if it has settled (or now, if `force`).
    pub fn settle_gap(&mut self, force: bool) -> Result<Option<Gap>, LogError> {
        if !self.gap.as_ref().is_some_and(|g| force || g.settled()) {
            return Ok(None);
        }
        let Some(pending) = self.gap.take() else {
            return Ok(None);
        };
        let gap = pending.gap;
        self.write_metadata(META_GAP, gap.to_metadata())?;
        self.stats.gaps += 1;
        self.stats.lost += gap.lost();
        Ok(Some(gap))
    }

    /// Ends the current chunk and waits until the sink has pushed
    /// everything to the OS.
    pub fn flush(&mut self) -> Result<(), LogError> {
        self.end_chunk()?;
        self.send(Job::Flush)?;
        match self.acks.recv() {
            Ok(()) => Ok(()),
            Err(_) => Err(self.sink_error()),
        }
    }

    /// The summary, written once; the stream back when the sink gives it.
    fn finish_inner(&mut self) -> Result<(WriteStats, Option<W>), LogError> {
        // A gap still open is recorded with what is known.
        self.settle_gap(true)?;
        self.end_chunk()?;
        let stats = Statistics {
            messages: self.stats.messages,
            schemas: self.schemas.len() as u16,
            channels: self.channels.len() as u32,
            start: self.stats.first_log_time.unwrap_or(0),
            end: self.stats.last_log_time.unwrap_or(0),
            per_channel: std::mem::take(&mut self.per_channel),
            ..Statistics::default()
        };
        let summary = Summary {
            schemas: std::mem::take(&mut self.schema_records),
            channels: std::mem::take(&mut self.channel_records),
            stats,
        };
        self.send(Job::Finish(summary))?;
        self.jobs = None;
        let out = match self.sink.take().map(JoinHandle::join) {
            Some(Ok(r)) => r,
            Some(Err(_)) => Err(LogError::io(
                &self.path,
                "cannot write",
                std::io::Error::other("the writing thread panicked"),
            )),
            None => Err(LogError::Failed {
                path: self.path.display().to_string(),
            }),
        };
        self.failed = true; // nothing more goes in
        Ok((self.stats.clone(), out?))
    }

    /// Writes the summary; the caller keeps the stream.
    pub fn finish(mut self) -> Result<(WriteStats, W), LogError> {
        let (stats, out) = self.finish_inner()?;
        let out = out.ok_or_else(|| LogError::Failed {
            path: self.path.display().to_string(),
        })?;
        Ok((stats, out))
    }
}

impl<W: Write + Send + 'static> Drop for LogWriter<W> {
    /// A writer dropped open still ends its file with a summary, as the
    /// mcap crate's did.
    fn drop(&mut self) {
        if !self.failed && self.sink.is_some() {
            let _ = self.finish_inner();
        }
    }
}
