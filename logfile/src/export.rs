//! Export: one decoded line per message (`log cat`), JSON Lines, and MCAP
//! with JSON messages and JSON Schema schemas for Foxglove and the `mcap`
//! Python library.
//!
//! A JSONL line is `{"t", "name", "source", "dest", "seq", "stamp",
//! "schema", "payload"}`: `t` and `stamp` in ns since the epoch, `payload`
//! decoded. When a payload cannot be decoded (unknown schema) or its JSON
//! would not give back the very bytes, the line also carries
//! `payload_hex`, which import prefers: export then import is exact.

use std::collections::{BTreeMap, HashMap};
use std::io::{Seek, Write};
use std::path::Path;

use oberon_protocol::payloads::payload_codec;
use oberon_protocol::HeaderRef;
use serde_json::{json, Value};

use crate::filter::Selection;
use crate::format::rfc3339;
use crate::reader::{LogReader, LogRecord, Problem};
use crate::LogError;

/// What an export did.
#[derive(Debug, Clone, Default)]
pub struct ExportReport {
    pub messages: u64,
    pub problems: Vec<Problem>,
}

pub fn to_hex(bytes: &[u8]) -> String {
    const HEX: &[u8; 16] = b"0123456789abcdef";
    let mut s = String::with_capacity(bytes.len() * 2);
    for b in bytes {
        s.push(HEX[(b >> 4) as usize] as char);
        s.push(HEX[(b & 15) as usize] as char);
    }
    s
}

pub fn from_hex(s: &str) -> Option<Vec<u8>> {
    let digit = |c: u8| (c as char).to_digit(16).map(|d| d as u8);
    let b = s.as_bytes();
    if b.len() % 2 != 0 {
        return None;
    }
    b.chunks(2)
        .map(|p| Some(digit(p[0])? << 4 | digit(p[1])?))
        .collect()
}

/// The payload as JSON, and whether that JSON encodes back to the same bytes.
pub fn payload_json(schema: u32, payload: &[u8]) -> (Option<Value>, bool) {
    let Some(codec) = payload_codec(schema) else {
        return (None, false);
    };
    match (codec.to_json)(payload) {
        Ok(v) => {
            let exact = (codec.from_json)(v.clone()).is_ok_and(|b| b == payload);
            (Some(v), exact)
        }
        Err(_) => (None, false),
    }
}

/// One JSONL object for a logged message.
pub fn jsonl_value(rec: &LogRecord, h: &HeaderRef<'_>) -> Value {
    let payload = rec.frame.payload();
    let (decoded, exact) = payload_json(h.schema, payload);
    let mut v = json!({
        "t": rec.log_time,
        "name": h.name,
        "source": h.source,
        "dest": h.dest,
        "seq": h.seq,
        "stamp": h.stamp,
        "schema": h.schema,
        "payload": decoded,
    });
    if !exact {
        v["payload_hex"] = Value::String(to_hex(payload));
    }
    v
}

/// One human line for `log cat`.
pub fn cat_line(rec: &LogRecord, h: &HeaderRef<'_>) -> String {
    let (decoded, _) = payload_json(h.schema, rec.frame.payload());
    let payload = match decoded {
        Some(v) => v.to_string(),
        None => format!(
            "<{} bytes, schema {:#010x}>",
            rec.frame.payload().len(),
            h.schema
        ),
    };
    format!(
        "{} {} {}->{} #{} {}",
        rfc3339(rec.log_time),
        h.name,
        h.source,
        h.dest.unwrap_or("*"),
        h.seq,
        payload
    )
}

/// Runs `each` over every selected message of the log at `path`.
pub fn for_each(
    path: &Path,
    selection: &Selection,
    mut each: impl FnMut(&LogRecord, &HeaderRef<'_>) -> Result<(), LogError>,
) -> Result<ExportReport, LogError> {
    let reader = LogReader::open(path)?;
    let mut report = ExportReport::default();
    for item in reader {
        match item {
            Ok(rec) => {
                let Ok(h) = rec.frame.header() else { continue };
                if selection.matches(h.name, h.source) {
                    each(&rec, &h)?;
                    report.messages += 1;
                }
            }
            Err(p) => report.problems.push(p),
        }
    }
    Ok(report)
}

/// Writes JSON Lines to `out`.
pub fn export_jsonl(
    path: &Path,
    selection: &Selection,
    out: &mut dyn Write,
) -> Result<ExportReport, LogError> {
    for_each(path, selection, |rec, h| {
        let line = jsonl_value(rec, h).to_string();
        writeln!(out, "{line}").map_err(|e| LogError::Output {
            reason: e.to_string(),
        })
    })
}

/// A JSON Schema inferred from one value (the first message of a channel).
pub fn infer_schema(v: &Value) -> Value {
    match v {
        Value::Null => json!({}),
        Value::Bool(_) => json!({"type": "boolean"}),
        Value::Number(_) => json!({"type": "number"}),
        Value::String(_) => json!({"type": "string"}),
        Value::Array(a) => match a.first() {
            Some(first) => json!({"type": "array", "items": infer_schema(first)}),
            None => json!({"type": "array"}),
        },
        Value::Object(m) => {
            let props: serde_json::Map<String, Value> = m
                .iter()
                .map(|(k, v)| (k.clone(), infer_schema(v)))
                .collect();
            json!({"type": "object", "properties": props})
        }
    }
}

/// Writes MCAP with `json` message encoding and `jsonschema` schemas.
/// Each message is its decoded payload; one that cannot be decoded is
/// `{"payload_hex": ...}`. The schema of a channel is inferred from its
/// first message (our payload types have no other description at run time).
pub fn export_mcap_json<W: Write + Seek>(
    path: &Path,
    selection: &Selection,
    out: W,
    out_name: &Path,
) -> Result<ExportReport, LogError> {
    let mut writer = mcap::WriteOptions::new()
        .compression(Some(mcap::Compression::Zstd))
        .compression_threads(0)
        .create(out)
        .map_err(|e| LogError::mcap(out_name, "cannot start", e))?;
    let mut channels: HashMap<(String, String, u32), u16> = HashMap::new();
    let report = for_each(path, selection, |rec, h| {
        let payload = rec.frame.payload();
        let value = match payload_json(h.schema, payload).0 {
            Some(v) => v,
            None => json!({"payload_hex": to_hex(payload)}),
        };
        let k = (h.name.to_owned(), h.source.to_owned(), h.schema);
        let channel = match channels.get(&k) {
            Some(&id) => id,
            None => {
                let type_name = payload_codec(h.schema).map_or("unknown", |c| c.type_name);
                let mut schema = infer_schema(&value);
                schema["title"] = Value::String(type_name.to_owned());
                schema["$schema"] = json!("https://json-schema.org/draft/2020-12/schema");
                let sid = writer
                    .add_schema(type_name, "jsonschema", schema.to_string().as_bytes())
                    .map_err(|e| LogError::mcap(out_name, "cannot write", e))?;
                let mut meta = BTreeMap::new();
                meta.insert("source".to_owned(), h.source.to_owned());
                meta.insert("schema_id".to_owned(), h.schema.to_string());
                let id = writer
                    .add_channel(sid, h.name, "json", &meta)
                    .map_err(|e| LogError::mcap(out_name, "cannot write", e))?;
                channels.insert(k, id);
                id
            }
        };
        let header = mcap::records::MessageHeader {
            channel_id: channel,
            sequence: h.seq as u32,
            log_time: rec.log_time,
            publish_time: h.stamp,
        };
        writer
            .write_to_known_channel(&header, value.to_string().as_bytes())
            .map_err(|e| LogError::mcap(out_name, "cannot write", e))
    })?;
    writer
        .finish()
        .map_err(|e| LogError::mcap(out_name, "cannot finish", e))?;
    Ok(report)
}
