//! Writes frames into an MCAP log (see [`crate::format`]).
//!
//! Flushing ends the current chunk (`mcap::Writer::flush` finishes the
//! chunk and flushes the stream), so everything written before a flush is
//! in complete, CRC-checked chunks on disk: a SIGKILL loses at most what
//! came after the last flush.

use std::collections::hash_map::DefaultHasher;
use std::collections::{BTreeMap, HashMap};
use std::fs::File;
use std::hash::{Hash, Hasher};
use std::io::{BufWriter, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;

use mcap::records::{MessageHeader, Metadata};
use oberon_protocol::payloads::payload_codec;
use oberon_protocol::Frame;

use crate::format::{self, MESSAGE_ENCODING, META_GAP, PROFILE, SCHEMA_ENCODING};
use crate::gap::{Gap, PendingGap};
use crate::LogError;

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
    /// zstd worker threads; 0 compresses on the writing thread.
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
    id: u16,
}

/// Tracks the stream position, so that size rotation can use the file's
/// real (compressed) size without a syscall.
#[derive(Debug)]
pub struct PosWriter<W> {
    inner: W,
    pos: u64,
    end: Arc<AtomicU64>,
}

impl<W> PosWriter<W> {
    pub fn new(inner: W, end: Arc<AtomicU64>) -> Self {
        PosWriter { inner, pos: 0, end }
    }
}

impl<W: Write> Write for PosWriter<W> {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        let n = self.inner.write(buf)?;
        self.pos += n as u64;
        self.end.fetch_max(self.pos, Ordering::Relaxed);
        Ok(n)
    }

    fn flush(&mut self) -> std::io::Result<()> {
        self.inner.flush()
    }
}

impl<W: Seek> Seek for PosWriter<W> {
    fn seek(&mut self, to: SeekFrom) -> std::io::Result<u64> {
        self.pos = self.inner.seek(to)?;
        Ok(self.pos)
    }

    fn stream_position(&mut self) -> std::io::Result<u64> {
        Ok(self.pos)
    }
}

/// An open log.
pub struct LogWriter<W: Write + Seek> {
    mcap: Option<mcap::Writer<PosWriter<W>>>,
    path: PathBuf,
    channels: HashMap<u64, Vec<ChannelEntry>>,
    schemas: HashMap<u32, u16>,
    last_seq: HashMap<String, u64>,
    stats: WriteStats,
    failed: bool,
    end: Arc<AtomicU64>,
    gap: Option<PendingGap>,
    /// The newest header stamp logged: where a gap starts.
    last_stamp: Option<u64>,
}

impl<W: Write + Seek> std::fmt::Debug for LogWriter<W> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("LogWriter")
            .field("path", &self.path)
            .field("stats", &self.stats)
            .finish_non_exhaustive()
    }
}

fn key(name: &str, source: &str, schema: u32) -> u64 {
    let mut h = DefaultHasher::new();
    name.hash(&mut h);
    source.hash(&mut h);
    schema.hash(&mut h);
    h.finish()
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
        let stats = self.finish_inner()?;
        if let Some(mcap) = self.mcap.take() {
            let file = mcap
                .into_inner()
                .inner
                .into_inner()
                .map_err(|e| LogError::io(&self.path, "cannot write", e.into_error()))?;
            file.sync_all()
                .map_err(|e| LogError::io(&self.path, "cannot sync", e))?;
        }
        Ok(stats)
    }
}

impl<W: Write + Seek> LogWriter<W> {
    /// Starts a log on `out`; `path` only names it in errors.
    pub fn new(out: W, path: &Path, opts: &WriterOptions) -> Result<Self, LogError> {
        let end = Arc::new(AtomicU64::new(0));
        let mcap = mcap::WriteOptions::new()
            .profile(PROFILE)
            .library(format!(
                "oberon-logger/{} mcap-rust/{}",
                format::WRITER_VERSION,
                mcap::VERSION
            ))
            .compression(match opts.compression {
                Compression::None => None,
                Compression::Zstd => Some(mcap::Compression::Zstd),
                Compression::Lz4 => Some(mcap::Compression::Lz4),
            })
            .compression_level(opts.compression_level)
            .compression_threads(opts.compression_threads)
            .chunk_size(Some(opts.chunk_size))
            .create(PosWriter::new(out, end.clone()))
            .map_err(|e| LogError::mcap(path, "cannot start", e))?;
        Ok(LogWriter {
            mcap: Some(mcap),
            path: path.to_owned(),
            channels: HashMap::new(),
            schemas: HashMap::new(),
            last_seq: HashMap::new(),
            stats: WriteStats::default(),
            failed: false,
            end,
            gap: None,
            last_stamp: None,
        })
    }

    pub fn path(&self) -> &Path {
        &self.path
    }

    pub fn stats(&self) -> &WriteStats {
        &self.stats
    }

    /// Bytes in the file so far (compressed, as they reach the stream),
    /// for size rotation.
    pub fn file_size(&self) -> u64 {
        self.end.load(Ordering::Relaxed)
    }

    fn mcap(&mut self) -> Result<&mut mcap::Writer<PosWriter<W>>, LogError> {
        if self.failed {
            return Err(LogError::Failed {
                path: self.path.display().to_string(),
            });
        }
        self.mcap.as_mut().ok_or_else(|| LogError::Failed {
            path: self.path.display().to_string(),
        })
    }

    fn check<T>(&mut self, what: &'static str, r: mcap::McapResult<T>) -> Result<T, LogError> {
        r.map_err(|e| {
            self.failed = true;
            LogError::mcap(&self.path, what, e)
        })
    }

    /// Writes a metadata record (a name and string pairs).
    pub fn write_metadata(
        &mut self,
        name: &str,
        pairs: BTreeMap<String, String>,
    ) -> Result<(), LogError> {
        let record = Metadata {
            name: name.to_owned(),
            metadata: pairs,
        };
        let r = self.mcap()?.write_metadata(&record);
        self.check("cannot write metadata to", r)
    }

    fn schema_id(&mut self, schema: u32) -> Result<u16, LogError> {
        if let Some(&id) = self.schemas.get(&schema) {
            return Ok(id);
        }
        let type_name = payload_codec(schema).map_or("unknown", |c| c.type_name);
        let data = serde_json::json!({"type_name": type_name, "schema_id": schema}).to_string();
        let r = self
            .mcap()?
            .add_schema(type_name, SCHEMA_ENCODING, data.as_bytes());
        let id = self.check("cannot add a schema to", r)?;
        self.schemas.insert(schema, id);
        Ok(id)
    }

    fn channel_id(&mut self, name: &str, source: &str, schema: u32) -> Result<u16, LogError> {
        let k = key(name, source, schema);
        if let Some(list) = self.channels.get(&k) {
            if let Some(e) = list
                .iter()
                .find(|e| e.schema == schema && e.name == name && e.source == source)
            {
                return Ok(e.id);
            }
        }
        let schema_id = self.schema_id(schema)?;
        let mut meta = BTreeMap::new();
        meta.insert("source".to_owned(), source.to_owned());
        meta.insert("schema_id".to_owned(), schema.to_string());
        let r = self
            .mcap()?
            .add_channel(schema_id, name, MESSAGE_ENCODING, &meta);
        let id = self.check("cannot add a channel to", r)?;
        self.channels.entry(k).or_default().push(ChannelEntry {
            name: name.to_owned(),
            source: source.to_owned(),
            schema,
            id,
        });
        Ok(id)
    }

    /// Logs one message frame received at `log_time` (ns since the epoch).
    /// Control frames and frames whose header does not decode are refused.
    pub fn write_frame(&mut self, log_time: u64, frame: &Frame) -> Result<(), LogError> {
        let header = frame.header().map_err(|e| LogError::BadFrame {
            reason: e.to_string(),
        })?;
        let channel_id = self.channel_id(header.name, header.source, header.schema)?;
        let msg = MessageHeader {
            channel_id,
            // MCAP's sequence is u32: the low bits; the full u64 is in the frame.
            sequence: header.seq as u32,
            log_time,
            publish_time: header.stamp,
        };
        if let Some(gap) = &mut self.gap {
            gap.saw(header.source, header.seq);
        }
        self.last_stamp = Some(
            self.last_stamp
                .map_or(header.stamp, |s| s.max(header.stamp)),
        );
        match self.last_seq.get_mut(header.source) {
            Some(last) => {
                if header.seq > *last + 1 {
                    *self
                        .stats
                        .seq_gaps
                        .entry(header.source.to_owned())
                        .or_default() += header.seq - *last - 1;
                }
                *last = header.seq;
            }
            None => {
                self.last_seq.insert(header.source.to_owned(), header.seq);
            }
        }
        let r = self.mcap()?.write_to_known_channel(&msg, frame.as_bytes());
        self.check("cannot write to", r)?;
        self.stats.messages += 1;
        self.stats.bytes += frame.wire_len() as u64;
        self.stats.first_log_time.get_or_insert(log_time);
        self.stats.last_log_time = Some(log_time);
        Ok(())
    }

    /// The link to the hub broke at `at` (ns): opens a gap from the newest
    /// frame logged (its stamp: the receive time of what a stalled logger
    /// reads late says nothing of the hole), remembering where every
    /// source's seq stood. A gap still open is written first.
    pub fn begin_gap(&mut self, at: u64, reason: &str) -> Result<Option<Gap>, LogError> {
        let written = self.settle_gap(true)?;
        let start = self.last_stamp.map_or(at, |s| s.min(at));
        self.gap = Some(PendingGap::open(start, reason, &self.last_seq));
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

    /// Ends the current chunk and pushes it to the OS.
    pub fn flush(&mut self) -> Result<(), LogError> {
        let r = self.mcap()?.flush();
        self.check("cannot flush", r)
    }

    fn finish_inner(&mut self) -> Result<WriteStats, LogError> {
        // A gap still open is recorded with what is known.
        self.settle_gap(true)?;
        let r = self.mcap()?.finish();
        self.check("cannot finish", r)?;
        Ok(self.stats.clone())
    }

    /// Writes the summary; the caller keeps the stream.
    pub fn finish(mut self) -> Result<(WriteStats, W), LogError> {
        let stats = self.finish_inner()?;
        let mcap = self.mcap.take().ok_or_else(|| LogError::Failed {
            path: self.path.display().to_string(),
        })?;
        Ok((stats, mcap.into_inner().inner))
    }
}
