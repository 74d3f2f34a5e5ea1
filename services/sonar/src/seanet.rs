//! Tritech SeaNet framing and the messages a SeaKing-like head exchanges.
//!
//! Packet layout, byte offsets from the '@' (0-based; the Tritech manual
//! counts from 1, so its "bytes 41-42" are our 40-41):
//!
//! | offset   | field                                                          |
//! |----------|----------------------------------------------------------------|
//! | 0        | '@' (0x40)                                                     |
//! | 1..5     | length L as 4 ASCII hex digits, most significant first         |
//! | 5..7     | length L again, u16 LE; must equal the hex length              |
//! | 7        | tx node (sender id)                                            |
//! | 8        | rx node (destination id)                                       |
//! | 9        | byte count of the message after this byte (0 in mtHeadData)   |
//! | 10       | message id                                                     |
//! | 11       | message sequence bitset (0x80: last or only packet)            |
//! | 12       | node: the sonar's node id, in both directions                  |
//! | 13..L+5  | message body                                                   |
//! | L+5      | LF (0x0A)                                                      |
//!
//! So a packet is L + 6 bytes long: L counts from the binary length field to
//! the byte before the LF. This matches the reboot command
//! `@0008 08 00 FF 02 03 10 80 02 LF` (14 bytes, count 3 = L - 5).
//!
//! mtHeadData (id 2) body, again as packet offsets; the issue's "bytes 40-41,
//! 42-43, 44" are these packet offsets, i.e. body offsets 27, 29 and 31:
//!
//! | offset | field                                                             |
//! |--------|-------------------------------------------------------------------|
//! | 13-14  | total byte count of device parameters + reply data (u16 LE)       |
//! | 15     | device type (11 = imaging sonar)                                  |
//! | 16     | head status                                                       |
//! | 17     | sweep code                                                        |
//! | 18-19  | HdCtrl bits (bit 0 adc8on: 8-bit bins; else two 4-bit bins a byte)|
//! | 20-21  | range scale: bits 0-13 range x 10, bits 14-15 unit (0 = metres)   |
//! | 22-25  | TxN channel parameters (u32)                                      |
//! | 26     | gain                                                              |
//! | 27-28  | slope                                                             |
//! | 29     | AD span                                                           |
//! | 30     | AD low                                                            |
//! | 31-32  | heading offset (1/16 gradian)                                     |
//! | 33-34  | AD interval (units of 640 ns)                                     |
//! | 35-36  | left limit (1/16 gradian)                                         |
//! | 37-38  | right limit (1/16 gradian)                                        |
//! | 39     | step size (1/16 gradian)                                          |
//! | 40-41  | transducer bearing, 0..6399 in 1/16 gradian                       |
//! | 42-43  | data byte count (dbytes)                                          |
//! | 44..   | dbytes data bytes (the echo bins), then LF                        |
//!
//! mtAlive (id 4) has an 8-byte body, decoded as: reserved byte, head time in
//! ms since midnight (u32 LE), motor position (u16 LE, 1/16 gradian), head
//! info bits. That field split is from memory of the SeaNet low-level
//! protocol sheet and is an assumption; only kind and node are relied on.
//! mtVersionData (id 1) and other messages are kept as raw bodies.
//! Multi-packet mtHeadData (sequence bit 7 clear) is not reassembled.

use crate::decoder::{Framer, Parse};
use crate::error::{EncodeError, FrameError};

pub const SYNC: u8 = b'@';
pub const LF: u8 = 0x0A;
/// Bytes before the message body.
pub const HEADER_LEN: usize = 13;
/// Smallest legal L: a header with an empty body.
pub const MIN_LEN_FIELD: usize = HEADER_LEN - 5;
/// Default cap on L; a 1500-bin 8-bit mtHeadData is about 1540.
pub const DEFAULT_MAX_LEN_FIELD: usize = 16 * 1024;
/// Sequence bitset value of a single-packet message.
pub const SEQ_LAST: u8 = 0x80;
/// One full turn in 1/16 gradian units.
pub const FULL_TURN: u16 = 6400;
/// mtHeadData body bytes before the echo data.
pub const HEAD_DATA_FIXED: usize = 44 - HEADER_LEN;
/// HdCtrl bit: bins are 8-bit (else 4-bit, packed two a byte).
pub const HDCTRL_ADC8ON: u16 = 0x0001;

/// Message ids used here.
pub mod id {
    pub const VERSION_DATA: u8 = 1;
    pub const HEAD_DATA: u8 = 2;
    pub const ALIVE: u8 = 4;
    pub const REBOOT: u8 = 16;
    pub const HEAD_COMMAND: u8 = 19;
    pub const SEND_VERSION: u8 = 23;
    pub const SEND_DATA: u8 = 25;
}

/// Tritech name of a message id, for display.
pub fn message_name(msg_id: u8) -> Option<&'static str> {
    Some(match msg_id {
        0 => "mtNull",
        id::VERSION_DATA => "mtVersionData",
        id::HEAD_DATA => "mtHeadData",
        3 => "mtSpectData",
        id::ALIVE => "mtAlive",
        5 => "mtPrgAck",
        6 => "mtBBUserData",
        id::REBOOT => "mtReBoot",
        id::HEAD_COMMAND => "mtHeadCommand",
        id::SEND_VERSION => "mtSendVersion",
        24 => "mtSendBBUser",
        id::SEND_DATA => "mtSendData",
        _ => return None,
    })
}

/// Bearing in 1/16 gradian to degrees in [0, 360).
pub fn bearing_units_to_deg(units: u16) -> f64 {
    f64::from(units % FULL_TURN) * 360.0 / f64::from(FULL_TURN)
}

/// Radians (any value) to the nearest 1/16 gradian in 0..6400.
pub fn rad_to_bearing_units(rad: f64) -> u16 {
    let turns = rad / std::f64::consts::TAU;
    let units = ((turns - turns.floor()) * f64::from(FULL_TURN)).round() as u32;
    (units % u32::from(FULL_TURN)) as u16
}

/// One SeaNet packet.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Message {
    pub tx_node: u8,
    pub rx_node: u8,
    /// Byte 9 as sent; not checked on decode (heads send 0 in mtHeadData).
    pub count: u8,
    pub seq: u8,
    pub node: u8,
    pub body: Body,
}

#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Body {
    HeadData(HeadData),
    Alive(Alive),
    /// Any other message, body bytes kept as they are.
    Other {
        id: u8,
        bytes: Vec<u8>,
    },
}

/// mtHeadData fields (see the module table for offsets).
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct HeadData {
    pub total_bytes: u16,
    pub device_type: u8,
    pub head_status: u8,
    pub sweep_code: u8,
    pub hd_ctrl: u16,
    pub range_scale: u16,
    pub txn: u32,
    pub gain: u8,
    pub slope: u16,
    pub ad_span: u8,
    pub ad_low: u8,
    pub heading_offset: u16,
    pub ad_interval: u16,
    pub left_limit: u16,
    pub right_limit: u16,
    pub steps: u8,
    pub bearing: u16,
    /// The dbytes data bytes as sent.
    pub data: Vec<u8>,
}

/// mtAlive fields (layout assumed, see module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Alive {
    pub reserved: u8,
    pub head_time_ms: u32,
    pub motor_position: u16,
    pub head_info: u8,
}

const ALIVE_LEN: usize = 8;

impl HeadData {
    /// An 8-bit mtHeadData for one ping, as a SeaKing in metric mode sends it.
    pub fn from_ping(bearing: u16, steps: u8, range_m: f64, bins: &[u8]) -> Self {
        let range_scale = ((range_m * 10.0).round().clamp(0.0, 16383.0)) as u16;
        Self {
            total_bytes: (HEAD_DATA_FIXED + bins.len()).min(usize::from(u16::MAX)) as u16,
            device_type: 11,
            head_status: 0x10,
            sweep_code: 0,
            hd_ctrl: HDCTRL_ADC8ON,
            range_scale,
            txn: 0,
            gain: 84,
            slope: 0,
            ad_span: 255,
            ad_low: 0,
            heading_offset: 0,
            ad_interval: 0,
            left_limit: 0,
            right_limit: FULL_TURN - 1,
            steps,
            bearing: bearing % FULL_TURN,
            data: bins.to_vec(),
        }
    }

    pub fn is_8bit(&self) -> bool {
        self.hd_ctrl & HDCTRL_ADC8ON != 0
    }

    /// Range scale in metres (unit bits ignored: metric heads send 0 there).
    pub fn range_m(&self) -> f64 {
        f64::from(self.range_scale & 0x3FFF) / 10.0
    }

    pub fn bearing_deg(&self) -> f64 {
        bearing_units_to_deg(self.bearing)
    }

    pub fn bin_count(&self) -> usize {
        if self.is_8bit() {
            self.data.len()
        } else {
            self.data.len() * 2
        }
    }

    /// Echo bins as 8-bit amplitudes. 4-bit bins (high nibble first) are
    /// scaled by 17 so that processing thresholds do not depend on the mode.
    pub fn bins(&self) -> Vec<u8> {
        let mut out = Vec::with_capacity(self.bin_count());
        self.bins_into(&mut out);
        out
    }

    pub fn bins_into(&self, out: &mut Vec<u8>) {
        out.clear();
        if self.is_8bit() {
            out.extend_from_slice(&self.data);
        } else {
            for b in &self.data {
                out.push((b >> 4) * 17);
                out.push((b & 0x0F) * 17);
            }
        }
    }

    fn parse(body: &[u8]) -> Result<Self, FrameError> {
        let available = body.len().saturating_sub(HEAD_DATA_FIXED);
        if body.len() < HEAD_DATA_FIXED {
            return Err(FrameError::TooShort {
                len: body.len() + HEADER_LEN + 1,
                min: HEAD_DATA_FIXED + HEADER_LEN + 1,
            });
        }
        let u16_at = |i: usize| u16::from_le_bytes([body[i], body[i + 1]]);
        let dbytes = usize::from(u16_at(29));
        if dbytes != available {
            return Err(FrameError::HeadDataLength { dbytes, available });
        }
        Ok(Self {
            total_bytes: u16_at(0),
            device_type: body[2],
            head_status: body[3],
            sweep_code: body[4],
            hd_ctrl: u16_at(5),
            range_scale: u16_at(7),
            txn: u32::from_le_bytes([body[9], body[10], body[11], body[12]]),
            gain: body[13],
            slope: u16_at(14),
            ad_span: body[16],
            ad_low: body[17],
            heading_offset: u16_at(18),
            ad_interval: u16_at(20),
            left_limit: u16_at(22),
            right_limit: u16_at(24),
            steps: body[26],
            bearing: u16_at(27),
            data: body[HEAD_DATA_FIXED..].to_vec(),
        })
    }

    fn write(&self, out: &mut Vec<u8>) -> Result<(), EncodeError> {
        let dbytes = u16::try_from(self.data.len()).map_err(|_| EncodeError::TooLong {
            what: "mtHeadData data",
            len: self.data.len(),
            max: usize::from(u16::MAX),
        })?;
        out.extend_from_slice(&self.total_bytes.to_le_bytes());
        out.extend_from_slice(&[self.device_type, self.head_status, self.sweep_code]);
        out.extend_from_slice(&self.hd_ctrl.to_le_bytes());
        out.extend_from_slice(&self.range_scale.to_le_bytes());
        out.extend_from_slice(&self.txn.to_le_bytes());
        out.push(self.gain);
        out.extend_from_slice(&self.slope.to_le_bytes());
        out.extend_from_slice(&[self.ad_span, self.ad_low]);
        out.extend_from_slice(&self.heading_offset.to_le_bytes());
        out.extend_from_slice(&self.ad_interval.to_le_bytes());
        out.extend_from_slice(&self.left_limit.to_le_bytes());
        out.extend_from_slice(&self.right_limit.to_le_bytes());
        out.push(self.steps);
        out.extend_from_slice(&self.bearing.to_le_bytes());
        out.extend_from_slice(&dbytes.to_le_bytes());
        out.extend_from_slice(&self.data);
        Ok(())
    }
}

impl Alive {
    fn parse(body: &[u8]) -> Option<Self> {
        if body.len() != ALIVE_LEN {
            return None;
        }
        Some(Self {
            reserved: body[0],
            head_time_ms: u32::from_le_bytes([body[1], body[2], body[3], body[4]]),
            motor_position: u16::from_le_bytes([body[5], body[6]]),
            head_info: body[7],
        })
    }

    fn write(&self, out: &mut Vec<u8>) {
        out.push(self.reserved);
        out.extend_from_slice(&self.head_time_ms.to_le_bytes());
        out.extend_from_slice(&self.motor_position.to_le_bytes());
        out.push(self.head_info);
    }
}

impl Body {
    pub fn id(&self) -> u8 {
        match self {
            Body::HeadData(_) => id::HEAD_DATA,
            Body::Alive(_) => id::ALIVE,
            Body::Other { id, .. } => *id,
        }
    }

    fn encoded_len(&self) -> usize {
        match self {
            Body::HeadData(h) => HEAD_DATA_FIXED + h.data.len(),
            Body::Alive(_) => ALIVE_LEN,
            Body::Other { bytes, .. } => bytes.len(),
        }
    }
}

impl Message {
    /// A single-packet message from `tx_node` to `rx_node`; `node` is the
    /// sonar's node id (the sender for replies, the receiver for commands).
    pub fn new(tx_node: u8, rx_node: u8, node: u8, body: Body) -> Self {
        let len_field = MIN_LEN_FIELD + body.encoded_len();
        // Heads send 0 in mtHeadData ("multi-packet mode not used").
        let count = match body {
            Body::HeadData(_) => 0,
            _ => (len_field - 5).min(255) as u8,
        };
        Self {
            tx_node,
            rx_node,
            count,
            seq: SEQ_LAST,
            node,
            body,
        }
    }

    /// mtSendData: ask head `node` for the next ping; `time_ms` since midnight.
    pub fn send_data(host: u8, node: u8, time_ms: u32) -> Self {
        let body = Body::Other {
            id: id::SEND_DATA,
            bytes: time_ms.to_le_bytes().to_vec(),
        };
        Self::new(host, node, node, body)
    }

    /// A body-less command (mtReBoot, mtSendVersion, ...).
    pub fn command(host: u8, node: u8, msg_id: u8) -> Self {
        let body = Body::Other {
            id: msg_id,
            bytes: Vec::new(),
        };
        Self::new(host, node, node, body)
    }

    pub fn id(&self) -> u8 {
        self.body.id()
    }

    pub fn encode(&self) -> Result<Vec<u8>, EncodeError> {
        let mut out = Vec::with_capacity(HEADER_LEN + 1 + self.body.encoded_len());
        self.encode_into(&mut out)?;
        Ok(out)
    }

    /// Append the packet to `out`; on error `out` is left as it was.
    pub fn encode_into(&self, out: &mut Vec<u8>) -> Result<(), EncodeError> {
        let len_field = MIN_LEN_FIELD + self.body.encoded_len();
        let len16 = u16::try_from(len_field).map_err(|_| EncodeError::TooLong {
            what: "SeaNet packet length",
            len: len_field,
            max: usize::from(u16::MAX),
        })?;
        let start = out.len();
        out.push(SYNC);
        out.extend_from_slice(format!("{len16:04X}").as_bytes());
        out.extend_from_slice(&len16.to_le_bytes());
        out.extend_from_slice(&[
            self.tx_node,
            self.rx_node,
            self.count,
            self.id(),
            self.seq,
            self.node,
        ]);
        let written = match &self.body {
            Body::HeadData(h) => h.write(out),
            Body::Alive(a) => {
                a.write(out);
                Ok(())
            }
            Body::Other { bytes, .. } => {
                out.extend_from_slice(bytes);
                Ok(())
            }
        };
        if let Err(e) = written {
            out.truncate(start);
            return Err(e);
        }
        out.push(LF);
        Ok(())
    }

    /// Decode exactly one packet; trailing bytes are an error.
    pub fn decode(bytes: &[u8]) -> Result<Self, FrameError> {
        match SeaNetFramer::default().parse(bytes) {
            Parse::Frame { frame, len } if len == bytes.len() => Ok(frame),
            Parse::Frame { len, .. } => Err(FrameError::Trailing {
                len: bytes.len() - len,
            }),
            Parse::Incomplete => Err(FrameError::Truncated { have: bytes.len() }),
            Parse::Invalid(e) => Err(e),
        }
    }
}

/// SeaNet framing for the streaming [`Decoder`](crate::decoder::Decoder).
#[derive(Debug, Clone, Copy)]
pub struct SeaNetFramer {
    max_len_field: usize,
}

impl Default for SeaNetFramer {
    fn default() -> Self {
        Self {
            max_len_field: DEFAULT_MAX_LEN_FIELD,
        }
    }
}

impl SeaNetFramer {
    /// Reject packets whose length field exceeds `max` (checked before waiting for them).
    pub fn with_max_len(max: usize) -> Self {
        Self {
            max_len_field: max.max(MIN_LEN_FIELD),
        }
    }
}

fn hex_value(b: u8) -> Option<u16> {
    (b as char).to_digit(16).map(|d| d as u16)
}

impl Framer for SeaNetFramer {
    type Frame = Message;

    fn is_sync(&self, byte: u8) -> bool {
        byte == SYNC
    }

    fn parse(&self, buf: &[u8]) -> Parse<Message> {
        if buf.first() != Some(&SYNC) {
            return Parse::Invalid(FrameError::NoHeader);
        }
        // Reject a bad hex digit as soon as it arrives: garbage '@'s are
        // then dropped without waiting for more bytes.
        let hex_digits = buf.get(1..5).unwrap_or(buf.get(1..).unwrap_or(&[]));
        let mut hex: u16 = 0;
        for &d in hex_digits {
            match hex_value(d) {
                Some(v) => hex = (hex << 4) | v,
                None => return Parse::Invalid(FrameError::BadHexLength),
            }
        }
        let Some(bin) = buf.get(5..7) else {
            return Parse::Incomplete;
        };
        let bin = u16::from_le_bytes([bin[0], bin[1]]);
        if hex != bin {
            return Parse::Invalid(FrameError::LengthMismatch { hex, bin });
        }
        let len_field = usize::from(bin);
        if len_field < MIN_LEN_FIELD {
            return Parse::Invalid(FrameError::TooShort {
                len: len_field,
                min: MIN_LEN_FIELD,
            });
        }
        if len_field > self.max_len_field {
            return Parse::Invalid(FrameError::TooLong {
                len: len_field,
                max: self.max_len_field,
            });
        }
        let total = len_field + 6;
        let Some(packet) = buf.get(..total) else {
            return Parse::Incomplete;
        };
        let last = packet[total - 1];
        if last != LF {
            return Parse::Invalid(FrameError::BadTerminator {
                at: total - 1,
                expected: LF,
                found: last,
            });
        }
        let body_bytes = &packet[HEADER_LEN..total - 1];
        let msg_id = packet[10];
        let body = match msg_id {
            id::HEAD_DATA => match HeadData::parse(body_bytes) {
                Ok(h) => Body::HeadData(h),
                Err(e) => return Parse::Invalid(e),
            },
            id::ALIVE => match Alive::parse(body_bytes) {
                Some(a) => Body::Alive(a),
                None => Body::Other {
                    id: msg_id,
                    bytes: body_bytes.to_vec(),
                },
            },
            _ => Body::Other {
                id: msg_id,
                bytes: body_bytes.to_vec(),
            },
        };
        Parse::Frame {
            frame: Message {
                tx_node: packet[7],
                rx_node: packet[8],
                count: packet[9],
                seq: packet[11],
                node: packet[12],
                body,
            },
            len: total,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Build an mtHeadData packet by hand, byte by byte, independently of the encoder.
    fn hand_built_head_data() -> Vec<u8> {
        let bins = [0u8, 10, 200, 30];
        let l = 44 + bins.len() + 1 - 6; // packet length (data, then LF) minus 6
        let mut p = vec![b'@'];
        p.extend_from_slice(format!("{l:04X}").as_bytes());
        p.extend_from_slice(&(l as u16).to_le_bytes());
        p.extend_from_slice(&[2, 255, 0, 2, 0x80, 2]); // tx rx count id seq node
        p.extend_from_slice(&(31u16 + 4).to_le_bytes()); // 13-14 total bytes
        p.extend_from_slice(&[11, 0x11, 0]); // 15 device, 16 status, 17 sweep
        p.extend_from_slice(&0x0001u16.to_le_bytes()); // 18-19 HdCtrl adc8on
        p.extend_from_slice(&200u16.to_le_bytes()); // 20-21 20.0 m
        p.extend_from_slice(&[0; 4]); // 22-25 TxN
        p.push(84); // 26 gain
        p.extend_from_slice(&[0, 0, 38, 40]); // 27-28 slope, 29 span, 30 low
        p.extend_from_slice(&[0, 0, 104, 0]); // 31-32 heading offset, 33-34 AD interval
        p.extend_from_slice(&[0, 0, 0x3F, 0x19, 16]); // 35-38 limits, 39 steps
        assert_eq!(p.len(), 40);
        p.extend_from_slice(&1600u16.to_le_bytes()); // 40-41 bearing: 90 degrees
        p.extend_from_slice(&4u16.to_le_bytes()); // 42-43 dbytes
        p.extend_from_slice(&bins); // 44..
        p.push(0x0A);
        p
    }

    #[test]
    fn decodes_hand_built_head_data() {
        let p = hand_built_head_data();
        assert_eq!(&p[1..5], b"002B");
        let m = Message::decode(&p).expect("valid packet");
        assert_eq!((m.tx_node, m.rx_node, m.node, m.seq), (2, 255, 2, 0x80));
        let Body::HeadData(h) = &m.body else {
            panic!("not head data: {m:?}")
        };
        assert_eq!(h.device_type, 11);
        assert_eq!(h.head_status, 0x11);
        assert_eq!(h.range_scale, 200);
        assert_eq!(h.range_m(), 20.0);
        assert_eq!(h.bearing, 1600);
        assert_eq!(h.bearing_deg(), 90.0);
        assert_eq!(h.steps, 16);
        assert_eq!(h.ad_interval, 104);
        assert_eq!(h.bins(), vec![0, 10, 200, 30]);
        // and the encoder reproduces the hand-built bytes exactly
        assert_eq!(m.encode().expect("encodes"), p);
    }

    #[test]
    fn four_bit_bins_are_unpacked_high_nibble_first() {
        let h = HeadData {
            hd_ctrl: 0,
            data: vec![0xF0, 0x1E],
            ..HeadData::default()
        };
        assert_eq!(h.bins(), vec![255, 0, 17, 238]);
    }

    #[test]
    fn reboot_command_matches_the_known_bytes() {
        let m = Message::command(255, 2, id::REBOOT);
        let bytes = m.encode().expect("encodes");
        assert_eq!(
            bytes,
            [0x40, b'0', b'0', b'0', b'8', 0x08, 0x00, 0xFF, 0x02, 0x03, 0x10, 0x80, 0x02, 0x0A]
        );
        assert_eq!(Message::decode(&bytes), Ok(m));
    }

    #[test]
    fn send_data_carries_the_time() {
        let m = Message::send_data(255, 2, 0x0102_0304);
        let b = m.encode().expect("encodes");
        assert_eq!(&b[1..5], b"000C");
        assert_eq!(b[9], 7);
        assert_eq!(b[10], id::SEND_DATA);
        assert_eq!(&b[13..17], &[4, 3, 2, 1]);
    }

    #[test]
    fn alive_and_version_decode_as_kind_and_node() {
        let mut p = b"@0010".to_vec();
        p.extend_from_slice(&[0x10, 0, 2, 255, 11, 4, 0x80, 2]);
        p.extend_from_slice(&[0, 0xE8, 0x03, 0, 0, 0x40, 0x06, 0x9D, 0x0A]);
        let m = Message::decode(&p).expect("alive");
        assert_eq!(m.node, 2);
        assert_eq!(
            m.body,
            Body::Alive(Alive {
                reserved: 0,
                head_time_ms: 1000,
                motor_position: 1600,
                head_info: 0x9D
            })
        );
        let v = Message::new(
            2,
            255,
            2,
            Body::Other {
                id: 1,
                bytes: vec![0x11; 12],
            },
        );
        let d = Message::decode(&v.encode().expect("encodes")).expect("version");
        assert_eq!((d.id(), d.node), (id::VERSION_DATA, 2));
    }

    #[test]
    fn rejects_inconsistent_lengths() {
        let mut p = hand_built_head_data();
        p[4] = b'C'; // hex 002C vs binary 0x2B
        assert_eq!(
            Message::decode(&p),
            Err(FrameError::LengthMismatch {
                hex: 0x2C,
                bin: 0x2B
            })
        );
        let mut p = hand_built_head_data();
        p[42] = 5; // dbytes 5, 4 present
        assert_eq!(
            Message::decode(&p),
            Err(FrameError::HeadDataLength {
                dbytes: 5,
                available: 4
            })
        );
        let mut p = hand_built_head_data();
        let n = p.len();
        p[n - 1] = 0x0D;
        assert!(matches!(
            Message::decode(&p),
            Err(FrameError::BadTerminator { .. })
        ));
        assert_eq!(Message::decode(b"@00G"), Err(FrameError::BadHexLength));
    }

    #[test]
    fn bearing_units_round_trip() {
        assert_eq!(rad_to_bearing_units(std::f64::consts::FRAC_PI_2), 1600);
        assert_eq!(rad_to_bearing_units(-std::f64::consts::FRAC_PI_2), 4800);
        assert_eq!(rad_to_bearing_units(std::f64::consts::TAU - 1e-9), 0);
        assert_eq!(bearing_units_to_deg(3200), 180.0);
    }
}
