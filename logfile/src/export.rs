//! Export: one decoded line per message with units (`log cat`), JSON
//! Lines, and MCAP with JSON messages and the catalogue's strict JSON
//! Schemas for Foxglove and the `mcap` Python library.
//!
//! A JSONL line is `{"t", "name", "source", "dest", "seq", "stamp",
//! "schema", "payload"}`: `t` and `stamp` in ns since the epoch, `payload`
//! decoded. When a payload cannot be decoded (unknown schema) or its JSON
//! would not give back the very bytes, the line also carries
//! `payload_hex`, which import prefers: export then import is exact.
//!
//! A frame whose schema id is not in the catalogue, or whose payload does
//! not decode as its type, is never decoded as something else: MCAP export
//! writes it raw, with its header, on a channel of its own ([`RawFrame`]).

use std::collections::{BTreeMap, HashMap};
use std::io::{Seek, Write};
use std::path::Path;

use oberon_protocol::catalogue::schema::{self, FieldDoc};
use oberon_protocol::payloads::payload_codec;
use oberon_protocol::{units, HeaderRef};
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

/// The fields (with units) of each payload type seen, read once from its
/// schema, for showing values with their units.
#[derive(Debug, Default)]
pub struct FieldUnits {
    by_schema: HashMap<u32, Vec<FieldDoc>>,
}

impl FieldUnits {
    /// `value` (a payload of `schema_id`) as `field=value unit` pairs.
    pub fn show(&mut self, schema_id: u32, value: &Value) -> String {
        let fields = self.by_schema.entry(schema_id).or_insert_with(|| {
            payload_codec(schema_id).map_or_else(Vec::new, |c| schema::fields(&(c.json_schema)()))
        });
        let unit_of = |path: &str| {
            fields
                .iter()
                .find(|f| f.path == path)
                .and_then(|f| f.unit.clone())
        };
        units::with_units(value, &unit_of)
    }
}

/// One human line for `log cat`: the payload's values with their units.
pub fn cat_line(rec: &LogRecord, h: &HeaderRef<'_>, units: &mut FieldUnits) -> String {
    let (decoded, _) = payload_json(h.schema, rec.frame.payload());
    let payload = match decoded {
        Some(v) => units.show(h.schema, &v),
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
        writeln!(out, "{line}").map_err(|source| LogError::Output { source })
    })
}

/// The MCAP schema name of frames exported undecoded.
pub const RAW_FRAME: &str = "RawFrame";

/// The JSON Schema of a frame exported undecoded: its header and its
/// payload in hex.
pub fn raw_frame_schema() -> Value {
    json!({
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "title": RAW_FRAME,
        "description": "A frame whose schema id is not in the catalogue, or whose payload does not decode as its type: its header and its payload bytes, undecoded.",
        "type": "object",
        "properties": {
            "header": {
                "type": "object",
                "properties": {
                    "name": {"type": "string"},
                    "source": {"type": "string"},
                    "dest": {"type": ["string", "null"]},
                    "seq": {"type": "integer", "minimum": 0},
                    "stamp": {"type": "integer", "minimum": 0, "description": "Unit: ns."},
                    "schema": {"type": "integer", "minimum": 0}
                },
                "required": ["name", "source", "dest", "seq", "stamp", "schema"],
                "additionalProperties": false
            },
            "payload_hex": {"type": "string", "pattern": "^([0-9a-f]{2})*$"}
        },
        "required": ["header", "payload_hex"],
        "additionalProperties": false
    })
}

/// A frame exported undecodable, as [`raw_frame_schema`] describes it.
pub fn raw_frame(h: &HeaderRef<'_>, payload: &[u8]) -> Value {
    json!({
        "header": {
            "name": h.name,
            "source": h.source,
            "dest": h.dest,
            "seq": h.seq,
            "stamp": h.stamp,
            "schema": h.schema,
        },
        "payload_hex": to_hex(payload),
    })
}

/// Writes MCAP with `json` message encoding and `jsonschema` schemas: each
/// channel (name, source, payload type) carries its type's strict schema
/// from the catalogue, each message its decoded payload. A frame the
/// catalogue cannot decode goes, raw and with its header, to a channel
/// of schema [`RAW_FRAME`].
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
    let mcap_err = |e| LogError::mcap(out_name, "cannot write", e);
    // One MCAP schema per payload type (and one for raw frames).
    let mut schemas: HashMap<Option<u32>, u16> = HashMap::new();
    let mut channels: HashMap<(String, String, u32, bool), u16> = HashMap::new();
    let report = for_each(path, selection, |rec, h| {
        let payload = rec.frame.payload();
        let codec = payload_codec(h.schema);
        let decoded = codec.and_then(|c| (c.to_json)(payload).ok());
        let raw = decoded.is_none();
        let value = decoded.unwrap_or_else(|| raw_frame(h, payload));
        let k = (h.name.to_owned(), h.source.to_owned(), h.schema, raw);
        let channel = match channels.get(&k) {
            Some(&id) => id,
            None => {
                let (key, type_name, schema) = match codec.filter(|_| !raw) {
                    Some(c) => (Some(c.schema), c.type_name, (c.json_schema)()),
                    None => (None, RAW_FRAME, raw_frame_schema()),
                };
                let sid = match schemas.get(&key) {
                    Some(&sid) => sid,
                    None => {
                        let sid = writer
                            .add_schema(type_name, "jsonschema", schema.to_string().as_bytes())
                            .map_err(mcap_err)?;
                        schemas.insert(key, sid);
                        sid
                    }
                };
                let mut meta = BTreeMap::new();
                meta.insert("source".to_owned(), h.source.to_owned());
                meta.insert("schema_id".to_owned(), h.schema.to_string());
                let id = writer
                    .add_channel(sid, h.name, "json", &meta)
                    .map_err(mcap_err)?;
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
            .map_err(mcap_err)
    })?;
    writer
        .finish()
        .map_err(|e| LogError::mcap(out_name, "cannot finish", e))?;
    Ok(report)
}
