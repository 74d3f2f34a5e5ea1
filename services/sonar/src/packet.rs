//! Protocol-neutral model of a decoded sonar packet.

use std::fmt;

use serde::{Serialize, Serializer};

use crate::imagenex::{self, ReturnKind};
use crate::seanet::{self, Body};

/// What kind of packet this was, named as the manufacturer names it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum PacketKind {
    /// A SeaNet message, by id (`mtHeadData`, `mtAlive`, ...).
    SeaNet(u8),
    /// An Imagenex 881A reply ('IMX', 'IGX', 'IPX').
    Imagenex(ReturnKind),
    /// An Imagenex 881A switch data command.
    ImagenexSwitch,
}

impl fmt::Display for PacketKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            PacketKind::SeaNet(id) => match seanet::message_name(*id) {
                Some(name) => f.write_str(name),
                None => write!(f, "mt#{id}"),
            },
            PacketKind::Imagenex(k) => f.write_str(k.name()),
            PacketKind::ImagenexSwitch => f.write_str("switch_data"),
        }
    }
}

impl Serialize for PacketKind {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_str(self)
    }
}

/// Serialise any `Display` value as a string.
pub(crate) fn serialize_display<T: fmt::Display, S: Serializer>(
    v: &T,
    s: S,
) -> Result<S::Ok, S::Error> {
    s.collect_str(v)
}

/// One decoded packet: what `oberon sonar decode` prints per packet.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Packet {
    pub kind: PacketKind,
    /// SeaNet node id, or the 881A head id.
    pub head: u8,
    /// mtHeadData head status, mtAlive head info, 881A serial status; else 0.
    pub status: u8,
    /// Transducer bearing: SeaNet 0..360, 881A -180..180 degrees.
    pub bearing_deg: Option<f64>,
    pub range_m: Option<f64>,
    /// Echo bins, 8-bit.
    pub bins: Vec<u8>,
}

impl From<&seanet::Message> for Packet {
    fn from(m: &seanet::Message) -> Self {
        let kind = PacketKind::SeaNet(m.id());
        match &m.body {
            Body::HeadData(h) => Packet {
                kind,
                head: m.node,
                status: h.head_status,
                bearing_deg: Some(h.bearing_deg()),
                range_m: Some(h.range_m()),
                bins: h.bins(),
            },
            Body::Alive(a) => Packet {
                kind,
                head: m.node,
                status: a.head_info,
                bearing_deg: None,
                range_m: None,
                bins: Vec::new(),
            },
            Body::Other { .. } => Packet {
                kind,
                head: m.node,
                status: 0,
                bearing_deg: None,
                range_m: None,
                bins: Vec::new(),
            },
        }
    }
}

impl From<&imagenex::Frame> for Packet {
    fn from(f: &imagenex::Frame) -> Self {
        match f {
            imagenex::Frame::Return(r) => Packet {
                kind: PacketKind::Imagenex(r.kind),
                head: r.head_id,
                status: r.serial_status,
                bearing_deg: Some(r.angle_deg()),
                range_m: Some(f64::from(r.range_m)),
                bins: r.echo.clone(),
            },
            imagenex::Frame::Switch(s) => Packet {
                kind: PacketKind::ImagenexSwitch,
                head: s.head_id,
                status: 0,
                bearing_deg: Some(s.train_angle_deg()),
                range_m: Some(f64::from(s.range_m)),
                bins: Vec::new(),
            },
        }
    }
}

impl fmt::Display for Packet {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{} head {} status {:#04x}",
            self.kind, self.head, self.status
        )?;
        if let Some(b) = self.bearing_deg {
            write!(f, " bearing {b:.3} deg")?;
        }
        if let Some(r) = self.range_m {
            write!(f, " range {r:.1} m")?;
        }
        write!(f, " {} bins", self.bins.len())
    }
}
