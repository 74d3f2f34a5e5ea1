//! The summary section at the end of a cleanly closed log: channels,
//! statistics, chunk and metadata indexes. `log info` reads only this (and
//! the few metadata records it points to), so it is quick on any size.

use std::collections::BTreeMap;
use std::io::{Read, Seek, SeekFrom};

use mcap::records::Record;

/// A channel as the summary lists it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct IndexChannel {
    pub id: u16,
    pub name: String,
    pub source: String,
    pub type_name: String,
    pub schema_id: Option<u32>,
}

/// One chunk's place in the file.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct IndexChunk {
    pub offset: u64,
    pub start: u64,
    pub end: u64,
    pub compressed: u64,
    pub uncompressed: u64,
}

/// The parts of the summary we use.
#[derive(Debug, Clone, Default)]
pub struct Index {
    pub channels: Vec<IndexChannel>,
    pub counts: BTreeMap<u16, u64>,
    pub messages: u64,
    pub start: u64,
    pub end: u64,
    pub chunks: Vec<IndexChunk>,
    pub metadata: Vec<(String, BTreeMap<String, String>)>,
}

const FOOTER_LEN: u64 = 1 + 8 + 20;

/// CRC-32 (IEEE), as MCAP uses; summaries are small, a table suffices.
struct Crc32 {
    table: [u32; 256],
    crc: u32,
}

impl Crc32 {
    fn new() -> Crc32 {
        let mut table = [0u32; 256];
        for (i, t) in table.iter_mut().enumerate() {
            let mut c = i as u32;
            for _ in 0..8 {
                c = if c & 1 != 0 {
                    0xEDB8_8320 ^ (c >> 1)
                } else {
                    c >> 1
                };
            }
            *t = c;
        }
        Crc32 { table, crc: !0 }
    }

    fn update(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.crc = self.table[((self.crc ^ u32::from(b)) & 0xFF) as usize] ^ (self.crc >> 8);
        }
    }

    fn finish(&self) -> u32 {
        !self.crc
    }
}
const SUMMARY_LIMIT: u64 = 256 << 20;

/// Reads the summary, or `None` when the file has none (not closed
/// cleanly) or it is damaged: then the caller scans the file.
pub fn read_index<R: Read + Seek>(src: &mut R) -> Option<Index> {
    let len = src.seek(SeekFrom::End(0)).ok()?;
    if len < 8 + FOOTER_LEN + 8 {
        return None;
    }
    let mut tail = [0u8; (FOOTER_LEN + 8) as usize];
    src.seek(SeekFrom::Start(len - FOOTER_LEN - 8)).ok()?;
    src.read_exact(&mut tail).ok()?;
    if &tail[FOOTER_LEN as usize..] != mcap::MAGIC || tail[0] != 0x02 {
        return None;
    }
    let Ok(Record::Footer(footer)) = crate::records::parse_record(0x02, &tail[9..]) else {
        return None;
    };
    let summary_end = len - FOOTER_LEN - 8;
    let start = footer.summary_start;
    if start < 8 || start > summary_end || summary_end - start > SUMMARY_LIMIT {
        return None;
    }
    let mut summary = vec![0u8; (summary_end - start) as usize];
    src.seek(SeekFrom::Start(start)).ok()?;
    src.read_exact(&mut summary).ok()?;
    // The footer's CRC covers the summary and the footer up to the CRC.
    if footer.summary_crc != 0 {
        let mut crc = Crc32::new();
        crc.update(&summary);
        crc.update(&tail[..FOOTER_LEN as usize - 4]);
        if crc.finish() != footer.summary_crc {
            return None;
        }
    }
    let mut index = Index::default();
    let mut schemas: BTreeMap<u16, String> = BTreeMap::new();
    let mut meta_offsets = Vec::new();
    let mut at = 0usize;
    while at + 9 <= summary.len() {
        let op = summary[at];
        let mut l = [0u8; 8];
        l.copy_from_slice(&summary[at + 1..at + 9]);
        let rlen = usize::try_from(u64::from_le_bytes(l)).ok()?;
        let body = summary.get(at + 9..(at + 9).checked_add(rlen)?)?;
        at += 9 + rlen;
        match crate::records::parse_record(op, body).ok()? {
            Record::Schema { header, .. } => {
                schemas.insert(header.id, header.name);
            }
            Record::Channel(c) => index.channels.push(IndexChannel {
                id: c.id,
                name: c.topic,
                source: c.metadata.get("source").cloned().unwrap_or_default(),
                type_name: schemas.get(&c.schema_id).cloned().unwrap_or_default(),
                schema_id: c.metadata.get("schema_id").and_then(|s| s.parse().ok()),
            }),
            Record::Statistics(s) => {
                index.messages = s.message_count;
                index.start = s.message_start_time;
                index.end = s.message_end_time;
                index.counts = s.channel_message_counts;
            }
            Record::ChunkIndex(c) => index.chunks.push(IndexChunk {
                offset: c.chunk_start_offset,
                start: c.message_start_time,
                end: c.message_end_time,
                compressed: c.compressed_size,
                uncompressed: c.uncompressed_size,
            }),
            Record::MetadataIndex(m) => meta_offsets.push((m.offset, m.length)),
            _ => {}
        }
    }
    for (offset, length) in meta_offsets {
        if !(9..=SUMMARY_LIMIT).contains(&length) || offset.checked_add(length)? > len {
            return None;
        }
        let mut rec = vec![0u8; length as usize];
        src.seek(SeekFrom::Start(offset)).ok()?;
        src.read_exact(&mut rec).ok()?;
        if let Ok(Record::Metadata(m)) = crate::records::parse_record(rec[0], &rec[9..]) {
            index.metadata.push((m.name, m.metadata));
        }
    }
    Some(index)
}
