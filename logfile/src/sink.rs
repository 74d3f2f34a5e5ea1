//! The writer's second thread: it compresses each finished chunk and
//! writes it, its message indexes and the metadata records to the stream,
//! and at the end the summary section, while the writing thread encodes
//! the next chunk (compression pipelined with encoding).
//!
//! Chunks are compressed in one call each (no streaming compressor call
//! per message), lz4 without a content checksum: the chunk's CRC covers
//! the same bytes. Buffers go back to the encoder for reuse, so a steady
//! flood allocates nothing.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::mpsc::{Receiver, Sender};
use std::sync::Arc;

use crate::encode::{self, ChunkHead, ChunkIndex, Statistics};
use crate::writer::Compression;
use crate::LogError;

/// A chunk's records, uncompressed, and what indexes them.
#[derive(Debug, Default)]
pub struct Chunk {
    pub data: Vec<u8>,
    /// (log time, offset in `data`) of each message, by channel id.
    pub index: Vec<Vec<(u64, u64)>>,
    pub start: u64,
    pub end: u64,
    pub messages: u64,
}

impl Chunk {
    pub fn clear(&mut self) {
        self.data.clear();
        for entries in &mut self.index {
            entries.clear();
        }
        self.start = u64::MAX;
        self.end = 0;
        self.messages = 0;
    }
}

/// What the encoder asks of the sink, in file order.
#[derive(Debug)]
pub enum Job {
    /// Bytes written as they are (the magic and the Header record).
    Raw(Vec<u8>),
    /// A Metadata record, indexed in the summary under `name`.
    Metadata(String, Vec<u8>),
    Chunk(Chunk),
    /// Push everything to the stream; answer on the ack channel.
    Flush,
    /// Write the data end and the summary, then stop.
    Finish(Summary),
}

/// The summary's parts that the encoder knows.
#[derive(Debug)]
pub struct Summary {
    /// Schema and Channel records, each group laid out.
    pub schemas: Vec<u8>,
    pub channels: Vec<u8>,
    pub stats: Statistics,
}

/// The sink's state on its thread.
pub struct Sink<W: Write> {
    out: W,
    path: PathBuf,
    pos: u64,
    /// The stream's length, for size rotation.
    end: Arc<AtomicU64>,
    compression: Compression,
    zstd: Option<zstd::bulk::Compressor<'static>>,
    lz4_level: u32,
    compressed: Vec<u8>,
    head: Vec<u8>,
    chunk_indexes: Vec<u8>,
    metadata_indexes: Vec<u8>,
    chunks: u32,
    metadata: u32,
    offsets: Vec<(u16, u64)>,
}

/// Builds the zstd context once per file (its tables are reused per chunk).
fn zstd_context(level: u32, threads: u32) -> std::io::Result<zstd::bulk::Compressor<'static>> {
    let level = if level == 0 { 3 } else { level as i32 };
    let mut z = zstd::bulk::Compressor::new(level)?;
    if threads > 0 {
        z.set_parameter(zstd::zstd_safe::CParameter::NbWorkers(threads))?;
    }
    Ok(z)
}

impl<W: Write> Sink<W> {
    pub fn new(
        out: W,
        path: &Path,
        end: Arc<AtomicU64>,
        compression: Compression,
        level: u32,
        threads: u32,
    ) -> Result<Self, LogError> {
        let zstd = match compression {
            Compression::Zstd => Some(
                zstd_context(level, threads)
                    .map_err(|e| LogError::io(path, "cannot set up zstd for", e))?,
            ),
            _ => None,
        };
        Ok(Sink {
            out,
            path: path.to_owned(),
            pos: 0,
            end,
            compression,
            zstd,
            lz4_level: level,
            compressed: Vec::new(),
            head: Vec::new(),
            chunk_indexes: Vec::new(),
            metadata_indexes: Vec::new(),
            chunks: 0,
            metadata: 0,
            offsets: Vec::new(),
        })
    }

    /// Runs jobs until `Finish` (then gives the stream back) or the
    /// channel closes; buffers go back on `recycle`, flushes are answered
    /// on `acks`.
    pub fn run(
        mut self,
        jobs: Receiver<Job>,
        recycle: Sender<Chunk>,
        acks: Sender<()>,
    ) -> Result<Option<W>, LogError> {
        while let Ok(job) = jobs.recv() {
            match job {
                Job::Raw(bytes) => self.write(&bytes)?,
                Job::Metadata(name, bytes) => {
                    encode::metadata_index(
                        &mut self.metadata_indexes,
                        self.pos,
                        bytes.len() as u64,
                        &name,
                    );
                    self.metadata += 1;
                    self.write(&bytes)?;
                }
                Job::Chunk(mut chunk) => {
                    self.chunk(&chunk)?;
                    chunk.clear();
                    let _ = recycle.send(chunk);
                }
                Job::Flush => {
                    self.flush()?;
                    let _ = acks.send(());
                }
                Job::Finish(summary) => {
                    self.summary(summary)?;
                    self.flush()?;
                    return Ok(Some(self.out));
                }
            }
        }
        // The encoder went away without finishing: what is written stays.
        self.flush()?;
        Ok(None)
    }

    fn write(&mut self, bytes: &[u8]) -> Result<(), LogError> {
        self.out
            .write_all(bytes)
            .map_err(|e| LogError::io(&self.path, "cannot write", e))?;
        self.pos += bytes.len() as u64;
        self.end.store(self.pos, Ordering::Relaxed);
        Ok(())
    }

    fn flush(&mut self) -> Result<(), LogError> {
        self.out
            .flush()
            .map_err(|e| LogError::io(&self.path, "cannot flush", e))
    }

    /// Compresses `self.compressed` from `data` (lz4 frame or zstd frame).
    fn compress(&mut self, data: &[u8]) -> std::io::Result<()> {
        self.compressed.clear();
        match self.compression {
            Compression::None => {}
            Compression::Lz4 => {
                let mut enc = lz4::EncoderBuilder::new()
                    .level(self.lz4_level)
                    .block_size(lz4::BlockSize::Max64KB)
                    .block_checksum(lz4::liblz4::BlockChecksum::NoBlockChecksum)
                    .checksum(lz4::ContentChecksum::NoChecksum)
                    .build(std::mem::take(&mut self.compressed))?;
                enc.write_all(data)?;
                let (out, r) = enc.finish();
                self.compressed = out;
                r?;
            }
            Compression::Zstd => {
                if let Some(z) = &mut self.zstd {
                    self.compressed
                        .reserve(zstd::zstd_safe::compress_bound(data.len()));
                    z.compress_to_buffer(data, &mut self.compressed)?;
                }
            }
        }
        Ok(())
    }

    fn chunk(&mut self, chunk: &Chunk) -> Result<(), LogError> {
        if chunk.data.is_empty() {
            return Ok(());
        }
        let data = &chunk.data;
        let crc = crc32fast::hash(data);
        self.compress(data)
            .map_err(|e| LogError::io(&self.path, "cannot compress a chunk of", e))?;
        let name = match self.compression {
            Compression::None => "",
            Compression::Lz4 => "lz4",
            Compression::Zstd => "zstd",
        };
        let compressed = std::mem::take(&mut self.compressed);
        let records: &[u8] = if name.is_empty() { data } else { &compressed };
        let records_len = records.len() as u64;
        let start = if chunk.messages == 0 { 0 } else { chunk.start };
        let end = if chunk.messages == 0 { 0 } else { chunk.end };
        let mut head = std::mem::take(&mut self.head);
        head.clear();
        encode::chunk_head(
            &mut head,
            &ChunkHead {
                start,
                end,
                uncompressed_size: data.len() as u64,
                crc,
                compression: name,
                records_len,
            },
        );
        let offset = self.pos;
        let r = self.write(&head).and_then(|()| self.write(records));
        self.compressed = compressed;
        r?;
        let length = self.pos - offset;
        // The message indexes, after the chunk.
        head.clear();
        self.offsets.clear();
        let index_start = self.pos;
        for (id, entries) in chunk.index.iter().enumerate() {
            if !entries.is_empty() {
                self.offsets
                    .push((id as u16, index_start + head.len() as u64));
                encode::message_index(&mut head, id as u16, entries);
            }
        }
        let r = self.write(&head);
        let index_length = head.len() as u64;
        self.head = head;
        r?;
        encode::chunk_index(
            &mut self.chunk_indexes,
            &ChunkIndex {
                start,
                end,
                offset,
                length,
                index_offsets: &self.offsets,
                index_length,
                compression: name,
                compressed_size: records_len,
                uncompressed_size: data.len() as u64,
            },
        );
        self.chunks += 1;
        Ok(())
    }

    /// Data End, the summary section (grouped, with its offsets), the
    /// footer with the summary's CRC, and the closing magic.
    fn summary(&mut self, s: Summary) -> Result<(), LogError> {
        let mut out = Vec::new();
        encode::data_end(&mut out, 0);
        self.write(&out)?;
        let summary_start = self.pos;
        let mut sum = Vec::new();
        let mut groups = Vec::new();
        let mut stats = s.stats;
        stats.chunks = self.chunks;
        stats.metadata = self.metadata;
        let mut st = Vec::new();
        encode::statistics(&mut st, &stats);
        for (op, group) in [
            (encode::OP_SCHEMA, &s.schemas),
            (encode::OP_CHANNEL, &s.channels),
            (encode::OP_STATISTICS, &st),
            (encode::OP_CHUNK_INDEX, &self.chunk_indexes),
            (encode::OP_METADATA_INDEX, &self.metadata_indexes),
        ] {
            if !group.is_empty() {
                groups.push((op, summary_start + sum.len() as u64, group.len() as u64));
                sum.extend_from_slice(group);
            }
        }
        if groups.is_empty() {
            // No summary section: the footer says so with zeros.
            encode::footer_head(&mut sum, 0, 0);
            sum.extend_from_slice(&0u32.to_le_bytes());
        } else {
            let offsets_start = summary_start + sum.len() as u64;
            for (op, start, len) in groups {
                encode::summary_offset(&mut sum, op, start, len);
            }
            encode::footer_head(&mut sum, summary_start, offsets_start);
            let crc = crc32fast::hash(&sum);
            sum.extend_from_slice(&crc.to_le_bytes());
        }
        sum.extend_from_slice(mcap::MAGIC);
        self.write(&sum)
    }
}
