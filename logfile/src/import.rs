//! Import: JSON Lines (as `log export --format jsonl` writes them) back to
//! an MCAP log, exactly: the same frames, the same log times.

use std::collections::BTreeMap;
use std::io::BufRead;
use std::path::Path;

use bytes::BytesMut;
use oberon_protocol::frame::encode_message_raw;
use oberon_protocol::payloads::{message_info, payload_codec};
use oberon_protocol::{Frame, HeaderRef};
use serde_json::Value;

use crate::export::from_hex;
use crate::reader::MAX_FRAME;
use crate::writer::{LogWriter, WriteStats, WriterOptions};
use crate::LogError;

fn bad(file: &Path, line: usize, reason: impl Into<String>) -> LogError {
    LogError::BadLine {
        file: file.display().to_string(),
        line,
        reason: reason.into(),
    }
}

/// Builds the frame of one JSONL object; the error is the reason.
pub fn frame_of(v: &Value) -> Result<(u64, Frame), String> {
    let field = |k: &str| v.get(k).ok_or_else(|| format!("no key {k:?}"));
    let u64_of = |k: &str| {
        field(k)?
            .as_u64()
            .ok_or_else(|| format!("{k:?} is not an unsigned integer"))
    };
    let str_of = |k: &str| {
        field(k)?
            .as_str()
            .ok_or_else(|| format!("{k:?} is not a string"))
    };
    let t = u64_of("t")?;
    let name = str_of("name")?;
    let source = str_of("source")?;
    let dest = match v.get("dest") {
        None | Some(Value::Null) => None,
        Some(Value::String(s)) => Some(s.as_str()),
        Some(_) => return Err("\"dest\" is neither null nor a string".into()),
    };
    let seq = u64_of("seq")?;
    let stamp = u64_of("stamp")?;
    let schema = match v.get("schema") {
        Some(s) => u32::try_from(s.as_u64().ok_or("\"schema\" is not an integer")?)
            .map_err(|_| "\"schema\" exceeds u32")?,
        None => message_info(name)
            .map(|m| m.codec.schema)
            .ok_or_else(|| format!("no \"schema\" and {name} is not a known message"))?,
    };
    let payload = match v.get("payload_hex") {
        Some(Value::String(h)) => from_hex(h).ok_or("\"payload_hex\" is not hex")?,
        Some(_) => return Err("\"payload_hex\" is not a string".into()),
        None => {
            let codec = payload_codec(schema)
                .ok_or_else(|| format!("unknown schema {schema:#010x} and no \"payload_hex\""))?;
            (codec.from_json)(field("payload")?.clone())
                .map_err(|e| format!("payload of {name}: {e}"))?
        }
    };
    let header = HeaderRef {
        name,
        source,
        dest,
        seq,
        stamp,
        schema,
    };
    header.validate().map_err(|e| e.to_string())?;
    let mut buf = BytesMut::new();
    encode_message_raw(&mut buf, &header, &payload).map_err(|e| e.to_string())?;
    let frame = Frame::from_wire(buf.freeze(), MAX_FRAME).map_err(|e| e.to_string())?;
    Ok((t, frame))
}

/// Reads `input` (JSONL) and writes the log `output` (never overwriting).
pub fn import_jsonl(input: &Path, output: &Path) -> Result<WriteStats, LogError> {
    let file = std::fs::File::open(input).map_err(|e| LogError::io(input, "cannot open", e))?;
    let mut writer = LogWriter::create(output, &WriterOptions::default())?;
    let mut meta = BTreeMap::new();
    meta.insert("imported_from".to_owned(), input.display().to_string());
    meta.insert(
        "writer".to_owned(),
        crate::format::WRITER_VERSION.to_owned(),
    );
    meta.insert(
        "protocol".to_owned(),
        oberon_protocol::PROTOCOL_VERSION.to_string(),
    );
    writer.write_metadata(crate::format::META_LOG, meta)?;
    for (i, line) in std::io::BufReader::new(file).lines().enumerate() {
        let line = line.map_err(|e| LogError::io(input, "cannot read", e))?;
        if line.trim().is_empty() {
            continue;
        }
        let v: Value = serde_json::from_str(&line).map_err(|e| bad(input, i + 1, e.to_string()))?;
        let (t, frame) = frame_of(&v).map_err(|e| bad(input, i + 1, e))?;
        writer.write_frame(t, &frame)?;
    }
    writer.close()
}
