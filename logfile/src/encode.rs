//! MCAP records laid out into byte buffers (MCAP spec, "Records"), for the
//! writer's own chunk path: the mcap crate's writer pays a streaming
//! compressor call, a binrw record write and a map update per message,
//! which at the hub's full rate was most of the logger's time.
//!
//! Every function appends one whole record (opcode, u64 length, body).

use std::collections::BTreeMap;

pub const OP_HEADER: u8 = 0x01;
pub const OP_FOOTER: u8 = 0x02;
pub const OP_SCHEMA: u8 = 0x03;
pub const OP_CHANNEL: u8 = 0x04;
pub const OP_MESSAGE: u8 = 0x05;
pub const OP_CHUNK: u8 = 0x06;
pub const OP_MESSAGE_INDEX: u8 = 0x07;
pub const OP_CHUNK_INDEX: u8 = 0x08;
pub const OP_STATISTICS: u8 = 0x0B;
pub const OP_METADATA: u8 = 0x0C;
pub const OP_METADATA_INDEX: u8 = 0x0D;
pub const OP_SUMMARY_OFFSET: u8 = 0x0E;
pub const OP_DATA_END: u8 = 0x0F;

/// Bytes of a Message record before its data.
pub const MESSAGE_HEAD: usize = 1 + 8 + 2 + 4 + 8 + 8;

/// Starts a record of `op`; [`end`] fills in its length.
fn begin(out: &mut Vec<u8>, op: u8) -> usize {
    out.push(op);
    out.extend_from_slice(&0u64.to_le_bytes());
    out.len()
}

fn end(out: &mut [u8], body: usize) {
    let len = (out.len() - body) as u64;
    out[body - 8..body].copy_from_slice(&len.to_le_bytes());
}

fn u16le(out: &mut Vec<u8>, v: u16) {
    out.extend_from_slice(&v.to_le_bytes());
}

fn u32le(out: &mut Vec<u8>, v: u32) {
    out.extend_from_slice(&v.to_le_bytes());
}

fn u64le(out: &mut Vec<u8>, v: u64) {
    out.extend_from_slice(&v.to_le_bytes());
}

/// A string: u32 length, then UTF-8.
fn str(out: &mut Vec<u8>, s: &str) {
    u32le(out, s.len() as u32);
    out.extend_from_slice(s.as_bytes());
}

/// A map or array: u32 byte length, then what `fill` appends.
fn sized(out: &mut Vec<u8>, fill: impl FnOnce(&mut Vec<u8>)) {
    let at = out.len();
    u32le(out, 0);
    fill(out);
    let len = (out.len() - at - 4) as u32;
    out[at..at + 4].copy_from_slice(&len.to_le_bytes());
}

fn str_map(out: &mut Vec<u8>, map: &BTreeMap<String, String>) {
    sized(out, |out| {
        for (k, v) in map {
            str(out, k);
            str(out, v);
        }
    });
}

pub fn header(out: &mut Vec<u8>, profile: &str, library: &str) {
    let b = begin(out, OP_HEADER);
    str(out, profile);
    str(out, library);
    end(out, b);
}

pub fn schema(out: &mut Vec<u8>, id: u16, name: &str, encoding: &str, data: &[u8]) {
    let b = begin(out, OP_SCHEMA);
    u16le(out, id);
    str(out, name);
    str(out, encoding);
    u32le(out, data.len() as u32);
    out.extend_from_slice(data);
    end(out, b);
}

pub fn channel(
    out: &mut Vec<u8>,
    id: u16,
    schema_id: u16,
    topic: &str,
    encoding: &str,
    meta: &BTreeMap<String, String>,
) {
    let b = begin(out, OP_CHANNEL);
    u16le(out, id);
    u16le(out, schema_id);
    str(out, topic);
    str(out, encoding);
    str_map(out, meta);
    end(out, b);
}

/// A Message record: written field by field, with no length pass, as it
/// runs once per logged frame.
pub fn message(
    out: &mut Vec<u8>,
    channel: u16,
    sequence: u32,
    log: u64,
    publish: u64,
    data: &[u8],
) {
    out.reserve(MESSAGE_HEAD + data.len());
    out.push(OP_MESSAGE);
    u64le(out, (MESSAGE_HEAD - 9 + data.len()) as u64);
    u16le(out, channel);
    u32le(out, sequence);
    u64le(out, log);
    u64le(out, publish);
    out.extend_from_slice(data);
}

pub fn metadata(out: &mut Vec<u8>, name: &str, meta: &BTreeMap<String, String>) {
    let b = begin(out, OP_METADATA);
    str(out, name);
    str_map(out, meta);
    end(out, b);
}

/// What a Chunk record says of its records.
#[derive(Debug, Clone, Copy)]
pub struct ChunkHead<'a> {
    pub start: u64,
    pub end: u64,
    pub uncompressed_size: u64,
    pub crc: u32,
    pub compression: &'a str,
    pub records_len: u64,
}

/// A Chunk record up to its records, which the caller writes after it.
pub fn chunk_head(out: &mut Vec<u8>, h: &ChunkHead<'_>) {
    out.push(OP_CHUNK);
    let len = 8 + 8 + 8 + 4 + 4 + h.compression.len() as u64 + 8 + h.records_len;
    u64le(out, len);
    u64le(out, h.start);
    u64le(out, h.end);
    u64le(out, h.uncompressed_size);
    u32le(out, h.crc);
    str(out, h.compression);
    u64le(out, h.records_len);
}

pub fn message_index(out: &mut Vec<u8>, channel: u16, entries: &[(u64, u64)]) {
    let b = begin(out, OP_MESSAGE_INDEX);
    u16le(out, channel);
    sized(out, |out| {
        for &(time, offset) in entries {
            u64le(out, time);
            u64le(out, offset);
        }
    });
    end(out, b);
}

/// A Chunk Index record's fields.
#[derive(Debug, Clone)]
pub struct ChunkIndex<'a> {
    pub start: u64,
    pub end: u64,
    pub offset: u64,
    pub length: u64,
    pub index_offsets: &'a [(u16, u64)],
    pub index_length: u64,
    pub compression: &'a str,
    pub compressed_size: u64,
    pub uncompressed_size: u64,
}

pub fn chunk_index(out: &mut Vec<u8>, c: &ChunkIndex<'_>) {
    let b = begin(out, OP_CHUNK_INDEX);
    u64le(out, c.start);
    u64le(out, c.end);
    u64le(out, c.offset);
    u64le(out, c.length);
    sized(out, |out| {
        for &(channel, offset) in c.index_offsets {
            u16le(out, channel);
            u64le(out, offset);
        }
    });
    u64le(out, c.index_length);
    str(out, c.compression);
    u64le(out, c.compressed_size);
    u64le(out, c.uncompressed_size);
    end(out, b);
}

/// A Statistics record's fields.
#[derive(Debug, Clone, Default)]
pub struct Statistics {
    pub messages: u64,
    pub schemas: u16,
    pub channels: u32,
    pub metadata: u32,
    pub chunks: u32,
    pub start: u64,
    pub end: u64,
    /// Messages per channel id.
    pub per_channel: Vec<u64>,
}

pub fn statistics(out: &mut Vec<u8>, s: &Statistics) {
    let b = begin(out, OP_STATISTICS);
    u64le(out, s.messages);
    u16le(out, s.schemas);
    u32le(out, s.channels);
    u32le(out, 0); // attachments
    u32le(out, s.metadata);
    u32le(out, s.chunks);
    u64le(out, s.start);
    u64le(out, s.end);
    sized(out, |out| {
        for (id, &n) in s.per_channel.iter().enumerate() {
            if n > 0 {
                u16le(out, id as u16);
                u64le(out, n);
            }
        }
    });
    end(out, b);
}

pub fn metadata_index(out: &mut Vec<u8>, offset: u64, length: u64, name: &str) {
    let b = begin(out, OP_METADATA_INDEX);
    u64le(out, offset);
    u64le(out, length);
    str(out, name);
    end(out, b);
}

pub fn summary_offset(out: &mut Vec<u8>, op: u8, start: u64, length: u64) {
    let b = begin(out, OP_SUMMARY_OFFSET);
    out.push(op);
    u64le(out, start);
    u64le(out, length);
    end(out, b);
}

pub fn data_end(out: &mut Vec<u8>, crc: u32) {
    let b = begin(out, OP_DATA_END);
    u32le(out, crc);
    end(out, b);
}

/// The Footer up to its CRC (which covers the summary and these bytes).
pub fn footer_head(out: &mut Vec<u8>, summary_start: u64, summary_offset_start: u64) {
    out.push(OP_FOOTER);
    u64le(out, 20);
    u64le(out, summary_start);
    u64le(out, summary_offset_start);
}

#[cfg(test)]
mod tests {
    use super::*;
    use mcap::records::Record;

    fn parse(bytes: &[u8]) -> Record<'_> {
        let len = u64::from_le_bytes(bytes[1..9].try_into().expect("8")) as usize;
        assert_eq!(len, bytes.len() - 9, "the length field");
        crate::records::parse_record(bytes[0], &bytes[9..]).expect("parses")
    }

    #[test]
    fn records_parse_back_as_mcap_reads_them() {
        let mut b = Vec::new();
        message(&mut b, 3, 7, 11, 13, b"abc");
        let Record::Message { header, data } = parse(&b) else {
            panic!("not a message")
        };
        assert_eq!((header.channel_id, header.sequence), (3, 7));
        assert_eq!((header.log_time, header.publish_time), (11, 13));
        assert_eq!(&*data, b"abc");

        let mut meta = BTreeMap::new();
        meta.insert("k".to_owned(), "v".to_owned());
        let mut b = Vec::new();
        channel(&mut b, 2, 1, "NAV_X", "enc", &meta);
        let Record::Channel(c) = parse(&b) else {
            panic!("not a channel")
        };
        assert_eq!((c.id, c.schema_id, c.topic.as_str()), (2, 1, "NAV_X"));
        assert_eq!(c.metadata, meta);

        let mut b = Vec::new();
        let offsets = [(2u16, 99u64)];
        chunk_index(
            &mut b,
            &ChunkIndex {
                start: 1,
                end: 2,
                offset: 3,
                length: 4,
                index_offsets: &offsets,
                index_length: 5,
                compression: "lz4",
                compressed_size: 6,
                uncompressed_size: 7,
            },
        );
        let Record::ChunkIndex(c) = parse(&b) else {
            panic!("not a chunk index")
        };
        assert_eq!(c.message_index_offsets.get(&2), Some(&99));
        assert_eq!((c.compression.as_str(), c.uncompressed_size), ("lz4", 7));

        let mut b = Vec::new();
        statistics(
            &mut b,
            &Statistics {
                messages: 5,
                per_channel: vec![0, 5],
                ..Statistics::default()
            },
        );
        let Record::Statistics(s) = parse(&b) else {
            panic!("not statistics")
        };
        assert_eq!(s.message_count, 5);
        assert_eq!(s.channel_message_counts.get(&1), Some(&5));
        assert_eq!(s.channel_message_counts.get(&0), None);
    }
}
