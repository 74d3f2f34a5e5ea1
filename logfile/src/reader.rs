//! Reads a log record by record, surviving damage: a file cut short by a
//! crash yields every complete chunk; a chunk that fails its length, its
//! decompression or its CRC is reported and skipped, and reading resumes
//! at the next record that looks like a chunk. Nothing in the file can
//! make it panic or allocate more than the file holds.

use std::collections::{BTreeMap, VecDeque};
use std::io::{Read, Seek, SeekFrom};

use bytes::Bytes;
use mcap::records::Record;
use oberon_protocol::codec::Layout;
use oberon_protocol::header_memo::HeaderMemo;
use oberon_protocol::upgrade::frame_from_v1;
use oberon_protocol::{Frame, PROTOCOL_VERSION};

use crate::format::META_LOG;

use crate::LogError;

/// Largest frame the reader accepts (the hub's limit is configurable; a
/// logged frame can never exceed what MCAP's u64 lengths and a chunk hold).
pub const MAX_FRAME: usize = 1 << 30;
/// A chunk claiming to decompress to more than this is taken as damaged.
const MAX_CHUNK: u64 = 1 << 30;
const MAGIC: &[u8] = mcap::MAGIC;
const OP_CHUNK: u8 = 0x06;
const OP_METADATA: u8 = 0x0C;
const OP_DATA_END: u8 = 0x0F;
const OP_FOOTER: u8 = 0x02;
const OP_HEADER: u8 = 0x01;
const OP_MESSAGE: u8 = 0x05;
const OP_MESSAGE_INDEX: u8 = 0x07;

/// One logged message.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct LogRecord {
    /// Receive time at the logger, ns since the epoch.
    pub log_time: u64,
    /// The header stamp.
    pub publish_time: u64,
    /// The frame as received; from a protocol-1 log, the same message
    /// rewritten in this build's protocol (`oberon_protocol::upgrade`).
    pub frame: Frame,
}

/// Something wrong in the file that the reader stepped over.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Problem {
    /// Byte offset in the file.
    pub offset: u64,
    pub what: String,
}

impl std::fmt::Display for Problem {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "at byte {}: {}", self.offset, self.what)
    }
}

/// What the reader has found about the file besides messages.
#[derive(Debug, Clone, Default)]
pub struct ReadState {
    /// Metadata records in file order.
    pub metadata: Vec<(String, BTreeMap<String, String>)>,
    /// True once the DataEnd record (written on a clean close) was read.
    pub clean_end: bool,
    /// Messages whose frame is damaged, skipped.
    pub bad_messages: u64,
    /// Chunks skipped as damaged.
    pub bad_chunks: u64,
    /// Bytes of the file skipped as damaged or incomplete.
    pub skipped_bytes: u64,
    /// The wire protocol of the logged frames, from the log's metadata
    /// (this build's when the log does not say).
    pub protocol: u16,
}

/// Iterates the messages of a log; `Err` items report damage and the
/// iteration goes on after them.
pub struct LogReader<R: Read + Seek> {
    src: R,
    len: u64,
    pos: u64,
    pending: VecDeque<Result<LogRecord, Problem>>,
    done: bool,
    body: Vec<u8>,
    /// Where `src` stands when known: a read that starts there needs no
    /// seek (a seek empties a `BufReader`, which then reads its whole
    /// buffer again for each record).
    src_at: Option<u64>,
    state: ReadState,
}

impl<R: Read + Seek> std::fmt::Debug for LogReader<R> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("LogReader")
            .field("len", &self.len)
            .field("pos", &self.pos)
            .field("state", &self.state)
            .finish_non_exhaustive()
    }
}

impl LogReader<std::io::BufReader<std::fs::File>> {
    /// Opens a log file; fails only when it is not an MCAP file at all.
    pub fn open(path: &std::path::Path) -> Result<Self, LogError> {
        let file = std::fs::File::open(path).map_err(|e| LogError::io(path, "cannot open", e))?;
        LogReader::new(std::io::BufReader::with_capacity(1 << 20, file))
            .map_err(|e| e.in_file(path))
    }
}

impl<'a> LogReader<std::io::Cursor<&'a [u8]>> {
    pub fn from_bytes(bytes: &'a [u8]) -> Result<Self, LogError> {
        LogReader::new(std::io::Cursor::new(bytes))
    }
}

impl<R: Read + Seek> LogReader<R> {
    pub fn new(mut src: R) -> Result<Self, LogError> {
        let io = |e: std::io::Error| LogError::NotLog {
            path: String::new(),
            reason: e.to_string(),
        };
        let len = src.seek(SeekFrom::End(0)).map_err(io)?;
        src.seek(SeekFrom::Start(0)).map_err(io)?;
        let mut magic = [0u8; 8];
        if len < 8 || src.read_exact(&mut magic).is_err() || magic != MAGIC {
            return Err(LogError::NotLog {
                path: String::new(),
                reason: "it does not start with the MCAP magic".into(),
            });
        }
        let mut reader = LogReader {
            src,
            len,
            pos: 8,
            pending: VecDeque::new(),
            done: false,
            body: Vec::new(),
            src_at: None,
            state: ReadState {
                protocol: PROTOCOL_VERSION,
                ..ReadState::default()
            },
        };
        if let Some(protocol) = reader.leading_protocol() {
            reader.state.protocol = protocol;
        }
        Ok(reader)
    }

    /// The protocol named by the logger's metadata record, which it writes
    /// before any message: known before a seek skips past it. Looks at the
    /// first few records only.
    fn leading_protocol(&mut self) -> Option<u16> {
        let mut at = 8;
        for _ in 0..16 {
            let (op, len) = self.record_prefix(at)?;
            match op {
                OP_METADATA if len <= self.len - at - 9 && len < (1 << 24) => {
                    self.read_exact_at(at + 9, len as usize).ok()?;
                    let parsed = crate::records::parse_record(OP_METADATA, &self.body);
                    if let Ok(Record::Metadata(m)) = parsed {
                        if m.name == META_LOG {
                            return m.metadata.get("protocol").and_then(|v| v.parse().ok());
                        }
                    }
                }
                OP_CHUNK | OP_MESSAGE | OP_DATA_END => return None,
                _ => {}
            }
            at = at.checked_add(9)?.checked_add(len)?;
        }
        None
    }

    /// The MCAP profile of the file's header record (`oberon` for ours),
    /// `None` when the header is missing or damaged.
    pub fn profile(&mut self) -> Option<String> {
        let (op, len) = self.record_prefix(8)?;
        if op != OP_HEADER || len > (1 << 16) || len > self.len - 17 {
            return None;
        }
        self.read_exact_at(17, len as usize).ok()?;
        match crate::records::parse_record(OP_HEADER, &self.body) {
            Ok(Record::Header(h)) => Some(h.profile),
            _ => None,
        }
    }

    pub fn state(&self) -> &ReadState {
        &self.state
    }

    /// File length in bytes.
    pub fn len(&self) -> u64 {
        self.len
    }

    pub fn is_empty(&self) -> bool {
        self.len <= 8
    }

    /// Offset of the next record, for progress.
    pub fn position(&self) -> u64 {
        self.pos
    }

    /// Continues at `offset` (a chunk start from the index).
    pub fn seek_to(&mut self, offset: u64) {
        if offset >= 8 && offset <= self.len {
            self.pos = offset;
            self.pending.clear();
        }
    }

    fn problem(&mut self, offset: u64, what: String) {
        self.pending.push_back(Err(Problem { offset, what }));
    }

    /// Reads `n` bytes at `offset` into `body` (by `read_to_end`, which
    /// fills the spare capacity without zeroing it first).
    fn read_exact_at(&mut self, offset: u64, n: usize) -> std::io::Result<()> {
        self.body.clear();
        self.body.reserve(n);
        if self.src_at.take() != Some(offset) {
            self.src.seek(SeekFrom::Start(offset))?;
        }
        let got = (&mut self.src).take(n as u64).read_to_end(&mut self.body)?;
        if got < n {
            return Err(std::io::ErrorKind::UnexpectedEof.into());
        }
        self.src_at = Some(offset + n as u64);
        Ok(())
    }

    /// Reads the op and length at `offset`, if nine bytes are there.
    fn record_prefix(&mut self, offset: u64) -> Option<(u8, u64)> {
        if self.len.saturating_sub(offset) < 9 {
            return None;
        }
        self.read_exact_at(offset, 9).ok()?;
        let op = self.body[0];
        let mut l = [0u8; 8];
        l.copy_from_slice(&self.body[1..9]);
        Some((op, u64::from_le_bytes(l)))
    }

    /// Reads the next record into `pending`; false when there is none.
    fn step(&mut self) -> bool {
        if self.done {
            return false;
        }
        let start = self.pos;
        let remaining = self.len - start;
        if remaining == 0 {
            // A record boundary but no DataEnd: the writer never closed it
            // (a crash or a kill after a flush). Everything was read.
            self.done = true;
            self.problem(
                start,
                "the log ends without its summary: it was not closed (crash or kill); every complete chunk was read".into(),
            );
            return true;
        }
        let Some((op, len)) = self.record_prefix(start) else {
            if !self.at_end_magic(start) {
                self.state.skipped_bytes += remaining;
                self.problem(
                    start,
                    format!("the file ends inside a record ({remaining} bytes left over: cut short, e.g. by a crash)"),
                );
            }
            self.done = true;
            return true;
        };
        if len > remaining - 9 {
            if self.at_end_magic(start) {
                self.done = true;
                return false;
            }
            self.problem(
                start,
                format!(
                    "record 0x{op:02x} claims {len} bytes but only {} remain (cut short, or a damaged length)",
                    remaining - 9
                ),
            );
            self.resync(start + 1);
            return true;
        }
        let next = start + 9 + len;
        match op {
            OP_CHUNK | OP_METADATA => {
                if let Err(e) = self.read_exact_at(start + 9, len as usize) {
                    self.problem(start, format!("cannot read a record: {e}"));
                    self.done = true;
                    return true;
                }
                if op == OP_CHUNK {
                    self.chunk(start, len);
                } else {
                    self.metadata(start);
                }
                self.pos = next;
            }
            OP_DATA_END if len == 4 && self.data_end_fits(start) => {
                // The summary follows: the index, not messages.
                self.state.clean_end = true;
                self.done = true;
            }
            // Only the last record before the closing magic is the footer: a
            // damaged opcode that reads as one must not end the reading quietly.
            OP_FOOTER if len == 20 && next + 8 == self.len => self.done = true,
            OP_HEADER if start == 8 => self.pos = next,
            OP_MESSAGE_INDEX | OP_MESSAGE => {
                // Small records; read and parse them so that a damaged
                // chunk opcode is not skipped silently as one of these.
                if len > 64 << 20 {
                    self.problem(start, format!("record 0x{op:02x} of {len} bytes skipped"));
                } else if let Err(e) = self.read_exact_at(start + 9, len as usize) {
                    self.problem(start, format!("cannot read a record: {e}"));
                    self.done = true;
                    return true;
                } else if op == OP_MESSAGE {
                    self.loose_message(start);
                } else if let Err(e) = crate::records::check_lengths(op, &self.body) {
                    // Its lengths are all a message index's layout has.
                    self.problem(start, format!("damaged message index skipped: {e}"));
                }
                self.pos = next;
            }
            _ => {
                // Our writer puts nothing else in the data section.
                self.problem(
                    start,
                    format!("unexpected record 0x{op:02x} of {len} bytes skipped"),
                );
                self.pos = next;
            }
        }
        true
    }

    /// A message outside any chunk (not written by our logger, but valid MCAP).
    fn loose_message(&mut self, start: u64) {
        let parsed = match crate::records::parse_record(OP_MESSAGE, &self.body) {
            Ok(Record::Message { header, data }) => frame_record(
                self.state.protocol,
                header.log_time,
                header.publish_time,
                Bytes::copy_from_slice(&data),
                &mut HeaderMemo::default(),
            ),
            Ok(_) => Err("not a message".to_owned()),
            Err(e) => Err(e.to_string()),
        };
        match parsed {
            Ok(rec) => self.pending.push_back(Ok(rec)),
            Err(e) => {
                self.state.bad_messages += 1;
                self.problem(start, format!("message skipped: {e}"));
            }
        }
    }

    /// A real DataEnd ends where the footer says the summary starts (or
    /// right before the footer): a damaged opcode elsewhere is not an end.
    fn data_end_fits(&mut self, start: u64) -> bool {
        const TAIL: u64 = 1 + 8 + 20 + 8;
        let end = start + 9 + 4;
        if self.len < TAIL || end > self.len - TAIL {
            return false;
        }
        let footer_at = self.len - TAIL;
        if self.read_exact_at(footer_at, TAIL as usize).is_err()
            || self.body[0] != OP_FOOTER
            || &self.body[29..] != MAGIC
        {
            return false;
        }
        let mut s = [0u8; 8];
        s.copy_from_slice(&self.body[9..17]);
        let summary_start = u64::from_le_bytes(s);
        if summary_start == 0 {
            end == footer_at
        } else {
            end == summary_start
        }
    }

    fn at_end_magic(&mut self, offset: u64) -> bool {
        self.len - offset == 8 && self.read_exact_at(offset, 8).is_ok() && self.body == MAGIC
    }

    fn metadata(&mut self, start: u64) {
        match crate::records::parse_record(OP_METADATA, &self.body) {
            Ok(Record::Metadata(m)) => {
                if m.name == META_LOG {
                    let logged = m.metadata.get("protocol").and_then(|v| v.parse().ok());
                    self.state.protocol = logged.unwrap_or(PROTOCOL_VERSION);
                }
                self.state.metadata.push((m.name, m.metadata));
            }
            Ok(_) => {}
            Err(e) => self.problem(start, format!("damaged metadata record: {e}")),
        }
    }

    fn chunk(&mut self, start: u64, len: u64) {
        let body = std::mem::take(&mut self.body);
        let before = self.pending.len();
        let result = decode_chunk(&body, self.state.protocol, start, &mut self.pending);
        self.body = body;
        match result {
            Ok(bad) => self.state.bad_messages += bad,
            Err(reason) => {
                self.pending.truncate(before);
                self.state.bad_chunks += 1;
                self.state.skipped_bytes += 9 + len;
                self.problem(start, format!("chunk of {len} bytes skipped: {reason}"));
            }
        }
    }

    /// Looks for the next plausible chunk (or DataEnd) after damage.
    fn resync(&mut self, from: u64) {
        let mut offset = from;
        let mut window = vec![0u8; 64 * 1024];
        while offset + 9 <= self.len {
            let n = ((self.len - offset) as usize).min(window.len());
            self.src_at = None;
            if self.src.seek(SeekFrom::Start(offset)).is_err()
                || self.src.read_exact(&mut window[..n]).is_err()
            {
                break;
            }
            for (i, &b) in window[..n].iter().enumerate() {
                let at = offset + i as u64;
                if (b == OP_CHUNK || b == OP_DATA_END) && self.plausible(at) {
                    self.state.skipped_bytes += at - from + 1;
                    self.pos = at;
                    return;
                }
            }
            offset += n as u64;
        }
        self.state.skipped_bytes += self.len.saturating_sub(from - 1);
        self.done = true;
    }

    fn plausible(&mut self, at: u64) -> bool {
        let Some((op, len)) = self.record_prefix(at) else {
            return false;
        };
        if len > self.len - at - 9 {
            return false;
        }
        if op == OP_DATA_END {
            return len == 4;
        }
        // A chunk header: 4 u64 + u32 + string, then the compressed size.
        let head = (len as usize).min(256);
        if self.read_exact_at(at + 9, head).is_err() || head < 40 {
            return false;
        }
        let b = &self.body;
        let u64_at = |i: usize| {
            let mut x = [0u8; 8];
            x.copy_from_slice(&b[i..i + 8]);
            u64::from_le_bytes(x)
        };
        let (t0, t1, usize_) = (u64_at(0), u64_at(8), u64_at(16));
        let clen = u32::from_le_bytes([b[28], b[29], b[30], b[31]]) as usize;
        if t0 > t1 || usize_ > MAX_CHUNK || clen > 8 || 32 + clen + 8 > head {
            return false;
        }
        let comp = &b[32..32 + clen];
        if !matches!(comp, b"" | b"zstd" | b"lz4") {
            return false;
        }
        let csize = u64_at(32 + clen);
        csize == len - (32 + clen as u64 + 8)
    }
}

/// A logged frame checked: it splits as one frame and its header is valid.
/// `data` is shared with the rest of its chunk, not copied; a frame of a
/// protocol-1 log is rewritten in this build's protocol. `checked` holds
/// the last header decoded and validated: a frame with the same names is
/// as valid (`HeaderMemo`), so a run of frames of one channel decodes and
/// validates one header.
fn frame_record(
    protocol: u16,
    log_time: u64,
    publish_time: u64,
    data: Bytes,
    checked: &mut HeaderMemo,
) -> Result<LogRecord, String> {
    let mut frame = Frame::from_wire(data, MAX_FRAME).map_err(|e| e.to_string())?;
    match Layout::of_protocol(protocol) {
        Some(Layout::Fixint) => {}
        Some(Layout::Varint) => {
            frame = frame_from_v1(&frame, MAX_FRAME).map_err(|e| e.to_string())?;
        }
        None => {
            return Err(format!(
                "the log is of protocol {protocol}, which this build does not read"
            ))
        }
    }
    let (header, same) = checked.header(&frame).map_err(|e| e.to_string())?;
    if !same {
        if let Err(e) = header.validate() {
            // Not a header to vouch for the next ones.
            checked.forget();
            return Err(e.to_string());
        }
    }
    Ok(LogRecord {
        log_time,
        publish_time,
        frame,
    })
}

/// Decompresses one chunk body (of the chunk record at `start`) and
/// appends its messages to `out`, each damaged one as a problem in its
/// place; returns how many were damaged. A chunk that fails as a whole
/// (length, decompression, CRC, a record cut short) is `Err`, and what it
/// appended must be dropped.
///
/// The CRC is checked before any message is taken (a chunk that fails it
/// yields nothing: its frames cannot be trusted), and every length inside
/// is capped, so a damaged length cannot make it allocate without bound.
/// This is playback's hot path, so the records inside are cut out here
/// rather than through mcap's general reader: the frames are slices of the
/// one decompressed buffer.
fn decode_chunk(
    body: &[u8],
    protocol: u16,
    start: u64,
    out: &mut VecDeque<Result<LogRecord, Problem>>,
) -> Result<u64, String> {
    let Record::Chunk { header, data } = crate::records::parse_record(OP_CHUNK, body)? else {
        return Err("not a chunk".into());
    };
    // Our chunks hold about the chunk size plus one frame (at most the
    // hub's 16 MiB): allow generously more, never unbounded.
    let limit = (body.len() as u64)
        .saturating_mul(64)
        .clamp(64 << 20, MAX_CHUNK);
    if header.uncompressed_size > limit {
        return Err(format!(
            "it claims {} bytes uncompressed from {}",
            header.uncompressed_size,
            body.len()
        ));
    }
    let size = header.uncompressed_size as usize;
    let records: Vec<u8> = match header.compression.as_str() {
        "" => data.into_owned(),
        "zstd" => zstd::bulk::decompress(&data, size)
            .map_err(|e| format!("zstd decompression failed: {e}"))?,
        "lz4" => crate::lz4_frame::decompress(&data, size)?,
        other => return Err(format!("compression {other:?} is not supported")),
    };
    if records.len() != size {
        return Err(format!(
            "it decompresses to {} bytes, not the {size} it claims",
            records.len()
        ));
    }
    if header.uncompressed_crc != 0 && crc32fast::hash(&records) != header.uncompressed_crc {
        return Err("its CRC does not match its contents".into());
    }
    let records = Bytes::from(records);
    let mut bad = 0;
    let mut damaged = |i: usize, reason: String| {
        bad += 1;
        Err(Problem {
            offset: start,
            what: format!("message {i} of the chunk skipped: {reason}"),
        })
    };
    let mut checked = HeaderMemo::default();
    let mut i = 0;
    let mut at = 0usize;
    while at < records.len() {
        let Some((op, len)) = chunk_record_prefix(&records[at..]) else {
            return Err(format!("a record inside is cut short at byte {at}"));
        };
        let body_at = at + 9;
        let body_end = body_at + len;
        if op == OP_MESSAGE {
            i += 1;
            // channel u16, sequence u32, log time u64, publish time u64, data.
            if len < 22 {
                out.push_back(damaged(
                    i,
                    format!("a message record of {len} bytes is too short"),
                ));
            } else {
                let m = &records[body_at..body_end];
                let log_time = u64_le(&m[6..14]);
                let publish_time = u64_le(&m[14..22]);
                let rec = frame_record(
                    protocol,
                    log_time,
                    publish_time,
                    records.slice(body_at + 22..body_end),
                    &mut checked,
                );
                out.push_back(rec.or_else(|e| damaged(i, e)));
            }
        }
        at = body_end;
    }
    Ok(bad)
}

/// The opcode and length of the record at the start of `rest`, if its
/// prefix and body fit in `rest`.
fn chunk_record_prefix(rest: &[u8]) -> Option<(u8, usize)> {
    let op = *rest.first()?;
    let len = usize::try_from(u64_le(rest.get(1..9)?)).ok()?;
    (len <= rest.len() - 9).then_some((op, len))
}

fn u64_le(b: &[u8]) -> u64 {
    let mut a = [0u8; 8];
    a.copy_from_slice(&b[..8]);
    u64::from_le_bytes(a)
}

impl<R: Read + Seek> Iterator for LogReader<R> {
    type Item = Result<LogRecord, Problem>;

    fn next(&mut self) -> Option<Self::Item> {
        loop {
            if let Some(item) = self.pending.pop_front() {
                return Some(item);
            }
            if !self.step() {
                return None;
            }
        }
    }
}
