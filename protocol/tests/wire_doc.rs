//! Keeps docs/wire-protocol.md honest: its byte-level examples, its worked
//! schema id and its tables of enum variant indices are checked here
//! against the real encoder. When one of these fails, the document and the
//! code disagree: fix whichever is wrong, never only the test.

use std::collections::BTreeSet;

use bytes::BytesMut;
use oberon_protocol::codec::encode_to_vec;
use oberon_protocol::control::{Control, Hello, HelloReply, Overflow, RefuseReason};
use oberon_protocol::frame::message_frame;
use oberon_protocol::payloads::{Heading, KeyValues, HEADING, MESSAGES};
use oberon_protocol::{HeaderRef, Payload};

/// Cells of the table rows after the marker, backticks trimmed, header
/// and separator rows left out.
fn doc_rows(name: &str) -> Vec<Vec<String>> {
    let rows: Vec<Vec<String>> = section(name)
        .iter()
        .filter(|l| l.starts_with('|'))
        .skip(2)
        .map(|l| {
            l.trim_matches('|')
                .split('|')
                .map(|c| c.trim().trim_matches('`').to_owned())
                .collect()
        })
        .collect();
    assert!(!rows.is_empty(), "{name}: no rows in the table");
    rows
}

fn schema_hex(schema: u32) -> String {
    format!("0x{schema:08x}")
}

const DOC: &str = include_str!("../../docs/wire-protocol.md");

/// The lines after `<!-- wire-doc: NAME -->`, up to the first blank line
/// once something has been read (a fenced block or a table).
fn section(name: &str) -> Vec<&'static str> {
    let marker = format!("<!-- wire-doc: {name} -->");
    let start = DOC
        .find(&marker)
        .unwrap_or_else(|| panic!("docs/wire-protocol.md has no {marker}"));
    let mut lines = Vec::new();
    for line in DOC[start + marker.len()..].lines().skip(1) {
        if line.trim().is_empty() {
            if lines.is_empty() {
                continue;
            }
            break;
        }
        lines.push(line);
    }
    lines
}

/// The bytes of the fenced hex block after the marker: on each line, the
/// hex pairs before the `|` that starts its annotation.
fn doc_bytes(name: &str) -> Vec<u8> {
    let mut bytes = Vec::new();
    for line in section(name) {
        if line.starts_with("```") {
            continue;
        }
        let hex = line.split('|').next().unwrap_or("");
        for pair in hex.split_whitespace() {
            let byte = u8::from_str_radix(pair, 16)
                .unwrap_or_else(|_| panic!("{name}: {pair:?} is not a hex byte in {line:?}"));
            bytes.push(byte);
        }
    }
    assert!(!bytes.is_empty(), "{name}: no bytes in the block");
    bytes
}

/// Rows `| index | `Variant` ... |` of the table after the marker.
fn doc_variants(name: &str) -> Vec<(u32, String)> {
    let mut rows = Vec::new();
    for line in section(name) {
        let cells: Vec<&str> = line.split('|').map(str::trim).collect();
        let (Some(index), Some(variant)) = (cells.get(1), cells.get(2)) else {
            continue;
        };
        let Ok(index) = index.parse::<u32>() else {
            continue; // header and separator rows
        };
        let variant = variant
            .trim_matches('`')
            .split(|c: char| !c.is_ascii_alphanumeric())
            .next()
            .unwrap_or("");
        rows.push((index, variant.to_owned()));
    }
    assert!(!rows.is_empty(), "{name}: no rows in the table");
    rows
}

/// Bytes as the document writes them, 16 to a line, for failure messages.
fn hex_lines(bytes: &[u8]) -> String {
    bytes
        .chunks(16)
        .map(|c| {
            c.iter()
                .map(|b| format!("{b:02x}"))
                .collect::<Vec<_>>()
                .join(" ")
        })
        .collect::<Vec<_>>()
        .join("\n")
}

fn assert_same_bytes(name: &str, actual: &[u8]) {
    let documented = doc_bytes(name);
    assert!(
        documented == actual,
        "docs/wire-protocol.md's {name} example differs from the encoder.\n\
         documented ({} bytes):\n{}\nencoder ({} bytes):\n{}",
        documented.len(),
        hex_lines(&documented),
        actual.len(),
        hex_lines(actual)
    );
}

/// The variant index an enum value is encoded with: the u32 LE in front.
fn variant_index(encoded: &[u8]) -> u32 {
    let first: [u8; 4] = encoded
        .get(..4)
        .and_then(|b| b.try_into().ok())
        .expect("an enum encodes at least its variant index");
    u32::from_le_bytes(first)
}

/// Checks a documented variant table against encoded samples, one per
/// variant (the samples' names come from exhaustive matches, so a new
/// variant does not compile until it is added here and in the document).
fn assert_variants(table: &str, samples: Vec<(&'static str, Vec<u8>)>) {
    let documented = doc_variants(table);
    let names: BTreeSet<&str> = samples.iter().map(|(n, _)| *n).collect();
    let doc_names: BTreeSet<&str> = documented.iter().map(|(_, n)| n.as_str()).collect();
    assert_eq!(doc_names, names, "{table}: documented variants differ");
    for (index, variant) in &documented {
        let encoded = &samples
            .iter()
            .find(|(n, _)| n == variant)
            .expect("every documented variant has a sample")
            .1;
        assert_eq!(
            variant_index(encoded),
            *index,
            "{table}: {variant} is encoded with another index than documented"
        );
    }
}

fn encoded<T: serde::Serialize>(value: &T) -> Vec<u8> {
    encode_to_vec(value, "doc sample").expect("samples encode")
}

#[test]
fn heading_frame_matches_the_document() {
    let header = HeaderRef {
        name: HEADING.name(),
        source: "sampler",
        dest: None,
        seq: 42,
        stamp: 1_797_422_400_000_000_000, // 2026-12-16T12:00:00Z
        schema: Heading::SCHEMA,
    };
    let heading = Heading {
        heading: std::f64::consts::FRAC_PI_2,
        sigma: 0.01,
    };
    let frame = message_frame(&header, &heading).expect("encodes");
    assert_same_bytes("heading-frame", frame.as_bytes());
}

#[test]
fn hello_frame_matches_the_document() {
    let hello = Hello {
        name: "helm".into(),
        version: "0.1.0".into(),
        token: None,
        replay: false,
        queue_frames: 8192,
        queue_bytes: 16 * 1024 * 1024,
        overflow: Overflow::DropOldest,
    };
    let mut out = BytesMut::new();
    hello.encode(&mut out).expect("encodes");
    assert_same_bytes("hello-frame", &out);
}

#[test]
fn subscribe_frame_matches_the_document() {
    let subscribe = Control::Subscribe {
        id: 1,
        name: "HEADING".into(),
        source: "sampler".into(),
    };
    let mut out = BytesMut::new();
    subscribe.encode(&mut out).expect("encodes");
    assert_same_bytes("subscribe-frame", &out);
}

#[test]
fn schema_id_worked_example_matches() {
    // Lines: `HH | 'c' | 0xHASH`: the byte, the character, the hash after it.
    let mut hash: u32 = 0x811c_9dc5;
    let mut text = Vec::new();
    for line in section("schema-steps") {
        if line.starts_with("```") {
            continue;
        }
        let cells: Vec<&str> = line.split('|').map(str::trim).collect();
        let byte = u8::from_str_radix(cells[0], 16).expect("a hex byte first");
        let documented = cells
            .last()
            .and_then(|c| c.strip_prefix("0x"))
            .and_then(|h| u32::from_str_radix(h, 16).ok())
            .unwrap_or_else(|| panic!("schema-steps: no 0x hash at the end of {line:?}"));
        hash ^= u32::from(byte);
        hash = hash.wrapping_mul(0x0100_0193);
        assert_eq!(documented, hash, "schema-steps: wrong hash after {line:?}");
        text.push(byte);
    }
    assert_eq!(text, b"Heading/v1");
    assert_eq!(hash, Heading::SCHEMA);
}

#[test]
fn control_variant_indices_match_the_document() {
    let samples = [
        Control::Subscribe {
            id: 0,
            name: "*".into(),
            source: "*".into(),
        },
        Control::Unsubscribe { id: 0 },
        Control::StatusRequest,
        Control::Ping { nonce: 0 },
        Control::Pong { nonce: 0 },
        Control::DeliveryError {
            seq: 0,
            dest: "x".into(),
            reason: String::new(),
        },
        Control::Dropped { count: 0 },
        Control::PingTimeout { ms: 0 },
        Control::Discarded { count: 0, at: 0 },
    ];
    let named = samples
        .iter()
        .map(|c| {
            let name = match c {
                Control::Subscribe { .. } => "Subscribe",
                Control::Unsubscribe { .. } => "Unsubscribe",
                Control::StatusRequest => "StatusRequest",
                Control::Ping { .. } => "Ping",
                Control::Pong { .. } => "Pong",
                Control::DeliveryError { .. } => "DeliveryError",
                Control::Dropped { .. } => "Dropped",
                Control::PingTimeout { .. } => "PingTimeout",
                Control::Discarded { .. } => "Discarded",
            };
            (name, encoded(c))
        })
        .collect();
    assert_variants("control-variants", named);
}

#[test]
fn handshake_variant_indices_match_the_document() {
    let replies = [
        HelloReply::Welcome {
            hub_version: String::new(),
            max_frame: 0,
            ping_interval_ms: 0,
        },
        HelloReply::Refused {
            reason: RefuseReason::BadHello,
            message: String::new(),
        },
    ];
    let named = replies
        .iter()
        .map(|r| {
            let name = match r {
                HelloReply::Welcome { .. } => "Welcome",
                HelloReply::Refused { .. } => "Refused",
            };
            (name, encoded(r))
        })
        .collect();
    assert_variants("hello-reply-variants", named);

    let reasons = [
        RefuseReason::NameInUse,
        RefuseReason::BadName,
        RefuseReason::ProtocolMismatch { client: 1, hub: 2 },
        RefuseReason::AuthFailed,
        RefuseReason::BadHello,
    ];
    let named = reasons
        .iter()
        .map(|r| {
            let name = match r {
                RefuseReason::NameInUse => "NameInUse",
                RefuseReason::BadName => "BadName",
                RefuseReason::ProtocolMismatch { .. } => "ProtocolMismatch",
                RefuseReason::AuthFailed => "AuthFailed",
                RefuseReason::BadHello => "BadHello",
            };
            (name, encoded(r))
        })
        .collect();
    assert_variants("refuse-reason-variants", named);

    let overflows = [Overflow::DropOldest, Overflow::DropNewest];
    let named = overflows
        .iter()
        .map(|o| {
            let name = match o {
                Overflow::DropOldest => "DropOldest",
                Overflow::DropNewest => "DropNewest",
            };
            (name, encoded(o))
        })
        .collect();
    assert_variants("overflow-variants", named);
}

#[test]
fn message_table_matches_the_code() {
    let rows = doc_rows("schema-ids");
    let documented: BTreeSet<(&str, &str, &str)> = rows
        .iter()
        .map(|r| (r[0].as_str(), r[1].as_str(), r[2].as_str()))
        .collect();
    let ids: Vec<(&str, &str, String)> = MESSAGES
        .iter()
        .map(|m| (m.name, m.codec.type_name, schema_hex(m.codec.schema)))
        .collect();
    let actual: BTreeSet<(&str, &str, &str)> =
        ids.iter().map(|(n, t, s)| (*n, *t, s.as_str())).collect();
    assert_eq!(
        documented, actual,
        "docs/wire-protocol.md's message table (name, type, schema id) differs from MESSAGES"
    );
}

#[test]
fn generic_payload_table_matches_the_code() {
    let rows = doc_rows("generic-schema-ids");
    let documented: BTreeSet<(&str, &str)> = rows
        .iter()
        .map(|r| (r[0].as_str(), r[2].as_str()))
        .collect();
    let ids = [
        (
            <f64 as Payload>::TYPE_NAME,
            schema_hex(<f64 as Payload>::SCHEMA),
        ),
        (String::TYPE_NAME, schema_hex(String::SCHEMA)),
        (
            <Vec<u8> as Payload>::TYPE_NAME,
            schema_hex(<Vec<u8> as Payload>::SCHEMA),
        ),
        (KeyValues::TYPE_NAME, schema_hex(KeyValues::SCHEMA)),
    ];
    let actual: BTreeSet<(&str, &str)> = ids.iter().map(|(t, s)| (*t, s.as_str())).collect();
    assert_eq!(documented, actual, "generic payload table differs");
}

/// A serde-reflection format from the catalogue, spelled as this
/// document spells types (`f64`, `string`, `Option<T>`, `Vec<T>`, `[T; N]`).
fn doc_type(format: &serde_json::Value) -> String {
    use serde_json::Value;
    match format {
        Value::String(primitive) => match primitive.as_str() {
            "STR" => "string".to_owned(),
            other => other.to_lowercase(),
        },
        Value::Object(map) => {
            let (kind, inner) = map.iter().next().expect("a format has one key");
            match kind.as_str() {
                "TYPENAME" => inner.as_str().unwrap_or("?").to_owned(),
                "OPTION" => format!("Option<{}>", doc_type(inner)),
                "SEQ" => format!("Vec<{}>", doc_type(inner)),
                "TUPLEARRAY" => format!("[{}; {}]", doc_type(&inner["CONTENT"]), inner["SIZE"]),
                "MAP" => format!(
                    "BTreeMap<{}, {}>",
                    doc_type(&inner["KEY"]),
                    doc_type(&inner["VALUE"])
                ),
                other => panic!("catalogue: format {other} is not spelled by the document"),
            }
        }
        other => panic!("catalogue: unexpected format {other}"),
    }
}

/// What this build's catalogue says a container is (the layouts that
/// `protocol/catalogue.json` keeps a golden copy of): `field: type` in
/// order, or the enum's variant names by index (lowercased, as serde names
/// them there).
fn catalogue_containers() -> std::collections::BTreeMap<String, Vec<String>> {
    let golden = oberon_protocol::catalogue::layout::golden().expect("every type traces");
    let mut containers = std::collections::BTreeMap::new();
    let types = golden["types"].as_object().expect("types");
    for ty in types.values() {
        let found = ty["layout"]["containers"].as_object().expect("containers");
        for (name, body) in found {
            let entries = if let Some(fields) = body.get("STRUCT").and_then(|f| f.as_array()) {
                fields
                    .iter()
                    .flat_map(|f| f.as_object().expect("a field is one key"))
                    .map(|(field, format)| format!("{field}: {}", doc_type(format)))
                    .collect()
            } else if let Some(variants) = body.get("ENUM").and_then(|v| v.as_object()) {
                let mut by_index: Vec<(u32, String)> = variants
                    .iter()
                    .map(|(i, v)| {
                        let name = v
                            .as_object()
                            .and_then(|o| o.keys().next())
                            .expect("variant");
                        (i.parse().expect("index"), name.to_lowercase())
                    })
                    .collect();
                by_index.sort();
                by_index
                    .into_iter()
                    .map(|(i, n)| format!("{i} {n}"))
                    .collect()
            } else {
                panic!("catalogue: container {name} is neither a struct nor an enum")
            };
            containers.insert(name.clone(), entries);
        }
    }
    containers
}

/// The document's layout list: per `- `Name`:` bullet, its `field: type`
/// code spans in order, or its `N `Variant`` pairs.
fn documented_layouts() -> std::collections::BTreeMap<String, Vec<String>> {
    let mut bullets: Vec<String> = Vec::new();
    for line in section("layouts") {
        let trimmed = line.trim_start();
        if trimmed.starts_with("- `") {
            bullets.push(trimmed[2..].to_owned());
        } else if let Some(last) = bullets.last_mut() {
            last.push(' ');
            last.push_str(trimmed);
        }
    }
    let mut layouts = std::collections::BTreeMap::new();
    for bullet in bullets {
        // Odd segments are code spans.
        let segments: Vec<&str> = bullet.split('`').collect();
        let name = segments[1].to_owned();
        let mut entries = Vec::new();
        for (i, span) in segments.iter().enumerate().skip(3).step_by(2) {
            let span = span.split_whitespace().collect::<Vec<_>>().join(" ");
            let before = segments[i - 1].trim_end();
            if span.contains(": ") {
                entries.push(span);
            } else if let Some(index) = before.rsplit([' ', ',', ':']).next() {
                if index.parse::<u32>().is_ok() {
                    entries.push(format!("{index} {}", span.to_lowercase()));
                }
            }
        }
        assert!(
            layouts.insert(name.clone(), entries).is_none(),
            "{name} twice"
        );
    }
    layouts
}

#[test]
fn payload_layouts_match_the_catalogue() {
    let documented = documented_layouts();
    let golden = catalogue_containers();
    let doc_names: BTreeSet<&String> = documented.keys().collect();
    let golden_names: BTreeSet<&String> = golden.keys().collect();
    assert_eq!(
        doc_names, golden_names,
        "documented payload types differ from the catalogue"
    );
    for (name, entries) in &golden {
        assert_eq!(
            &documented[name], entries,
            "docs/wire-protocol.md's layout of {name} differs from the catalogue"
        );
    }
}
