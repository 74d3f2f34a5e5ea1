//! Decoding a whole raw capture, and the `--json` report of it.

use std::fmt;
use std::str::FromStr;

use serde::Serialize;

use crate::decoder::{Decoder, Framer, Item, Undecodable};
use crate::imagenex::Imagenex881Framer;
use crate::packet::Packet;
use crate::seanet::SeaNetFramer;

/// Wire protocols a capture can be in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
pub enum Protocol {
    #[serde(rename = "seanet")]
    SeaNet,
    #[serde(rename = "imagenex881")]
    Imagenex881,
}

impl Protocol {
    pub fn name(self) -> &'static str {
        match self {
            Protocol::SeaNet => "seanet",
            Protocol::Imagenex881 => "imagenex881",
        }
    }
}

impl fmt::Display for Protocol {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown sonar protocol {0:?} (expected seanet or imagenex881)")]
pub struct UnknownProtocol(pub String);

impl FromStr for Protocol {
    type Err = UnknownProtocol;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "seanet" => Ok(Protocol::SeaNet),
            "imagenex881" => Ok(Protocol::Imagenex881),
            other => Err(UnknownProtocol(other.to_string())),
        }
    }
}

/// A packet and where it was in the capture.
#[derive(Debug, Clone, PartialEq)]
pub struct DecodedPacket {
    pub offset: u64,
    pub len: usize,
    pub packet: Packet,
}

impl fmt::Display for DecodedPacket {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "@{} {}", self.offset, self.packet)
    }
}

/// Everything found in a capture, in stream order within each list.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct CaptureReport {
    pub bytes: u64,
    pub packets: Vec<DecodedPacket>,
    pub undecodable: Vec<Undecodable>,
}

impl CaptureReport {
    pub fn undecodable_bytes(&self) -> u64 {
        self.undecodable.iter().map(|u| u.len as u64).sum()
    }
}

fn collect<F: Framer>(framer: F, bytes: &[u8]) -> CaptureReport
where
    for<'a> Packet: From<&'a F::Frame>,
{
    let mut dec = Decoder::new(framer);
    dec.push(bytes);
    dec.finish();
    let mut report = CaptureReport {
        bytes: bytes.len() as u64,
        ..CaptureReport::default()
    };
    while let Some(item) = dec.next_item() {
        match item {
            Item::Frame { offset, len, frame } => report.packets.push(DecodedPacket {
                offset,
                len,
                packet: Packet::from(&frame),
            }),
            Item::Undecodable(u) => report.undecodable.push(u),
        }
    }
    report
}

/// Decode a raw capture of one protocol. Undecodable stretches are skipped,
/// resynchronising on the next header, and reported with their offsets.
pub fn decode_capture(protocol: Protocol, bytes: &[u8]) -> CaptureReport {
    match protocol {
        Protocol::SeaNet => collect(SeaNetFramer::default(), bytes),
        Protocol::Imagenex881 => collect(Imagenex881Framer::default(), bytes),
    }
}

#[derive(Serialize)]
struct JsonPacket {
    offset: u64,
    kind: crate::packet::PacketKind,
    head: u8,
    status: u8,
    bearing_deg: Option<f64>,
    range_m: Option<f64>,
    /// Number of echo bins, not the bins themselves.
    bins: usize,
}

#[derive(Serialize)]
struct JsonReport<'a> {
    protocol: Protocol,
    bytes: u64,
    packets: Vec<JsonPacket>,
    undecodable: &'a [Undecodable],
}

/// The `oberon sonar decode --json` document: `protocol`, `bytes`, a
/// `packets` array (`offset`, `kind`, `head`, `status`, `bearing_deg`,
/// `range_m`, `bins` = number of echo bins) and an `undecodable` array
/// (`offset`, `len`, `reason`).
pub fn report_json(protocol: Protocol, report: &CaptureReport) -> serde_json::Value {
    let doc = JsonReport {
        protocol,
        bytes: report.bytes,
        packets: report
            .packets
            .iter()
            .map(|d| JsonPacket {
                offset: d.offset,
                kind: d.packet.kind,
                head: d.packet.head,
                status: d.packet.status,
                bearing_deg: d.packet.bearing_deg,
                range_m: d.packet.range_m,
                bins: d.packet.bins.len(),
            })
            .collect(),
        undecodable: &report.undecodable,
    };
    // Serialising these plain structs to a Value cannot fail (no maps with
    // non-string keys, no failing Serialize impls); keep a fallback anyway.
    serde_json::to_value(&doc).unwrap_or_else(|e| serde_json::json!({ "error": e.to_string() }))
}
