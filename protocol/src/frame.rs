//! Frame layout and the two-phase frame reader.
//!
//! ```text
//! u32 LE length of what follows | u16 LE header length | header | payload
//! ```
//! A header length of 0 marks a control frame: the payload is then a
//! [`Control`](crate::Control) or a handshake record.

use bytes::{Buf, BufMut, Bytes, BytesMut};
use serde::Serialize;

use crate::codec::{self, CodecError};
use crate::header::HeaderRef;

/// Default largest frame accepted (length field value), 16 MiB.
pub const DEFAULT_MAX_FRAME: usize = 16 * 1024 * 1024;
/// Bytes before the header: u32 length + u16 header length.
pub const PREFIX_LEN: usize = 6;
/// The fixed-width end of an encoded header, after its names: seq u64,
/// stamp u64, schema u32 (protocol 2; docs/wire-protocol.md).
pub const HEADER_TAIL: usize = 20;
/// Where the stamp starts, counted back from the header's end.
const STAMP_FROM_END: usize = 12;

/// A protocol violation in the byte stream. "Not yet complete" is not one.
#[derive(Debug, thiserror::Error, Clone, PartialEq, Eq)]
pub enum FrameError {
    #[error("frame length {len} exceeds the maximum {max}")]
    TooLarge { len: usize, max: usize },
    #[error("frame length {len} is too short to hold a header length")]
    TooShort { len: usize },
    #[error("header length {header_len} exceeds frame length {len}")]
    HeaderOverrun { header_len: usize, len: usize },
    #[error(transparent)]
    Codec(#[from] CodecError),
}

/// One complete frame, length prefix included, exactly as on the wire.
/// Cloning shares the buffer: the hub forwards one copy to every receiver.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Frame {
    bytes: Bytes,
}

impl Frame {
    /// The frame as sent on the wire.
    pub fn as_bytes(&self) -> &Bytes {
        &self.bytes
    }

    pub fn into_bytes(self) -> Bytes {
        self.bytes
    }

    /// Total length on the wire.
    pub fn wire_len(&self) -> usize {
        self.bytes.len()
    }

    fn header_len(&self) -> usize {
        u16::from_le_bytes([self.bytes[4], self.bytes[5]]) as usize
    }

    pub fn is_control(&self) -> bool {
        self.header_len() == 0
    }

    pub fn header_bytes(&self) -> &[u8] {
        &self.bytes[PREFIX_LEN..PREFIX_LEN + self.header_len()]
    }

    pub fn payload(&self) -> &[u8] {
        &self.bytes[PREFIX_LEN + self.header_len()..]
    }

    /// The payload as a shared slice of the frame (no copy).
    pub fn payload_bytes(&self) -> Bytes {
        self.bytes.slice(PREFIX_LEN + self.header_len()..)
    }

    /// Decodes the header borrowing from the frame. Fails on a control frame.
    pub fn header(&self) -> Result<HeaderRef<'_>, CodecError> {
        if self.is_control() {
            return Err(CodecError::Decode {
                what: "header",
                reason: "control frame has no header".into(),
            });
        }
        crate::header_codec::decode(self.header_bytes())
    }

    /// The header's names (name, source and dest as encoded), without its
    /// fixed-width tail (seq, stamp, schema); `None` for a header too short
    /// to have one (a control frame). Two headers with equal names bytes
    /// decode alike but for seq, stamp and schema: a reader that checked one
    /// need not decode the other, and a cache keyed by them finds a frame's
    /// route with one compare instead of a decode.
    pub fn header_names(&self) -> Option<&[u8]> {
        let h = self.header_bytes();
        h.len()
            .checked_sub(HEADER_TAIL)
            .filter(|n| *n > 0)
            .map(|n| &h[..n])
    }

    /// Appends this frame to `out` with its header stamp set to `stamp`:
    /// the stamp's eight bytes patched in place, the same bytes as decoding
    /// the header and encoding it again with the new stamp. Fails on a
    /// header too short to hold one (a control frame).
    pub fn restamp_into(&self, out: &mut BytesMut, stamp: u64) -> Result<(), CodecError> {
        if self.header_names().is_none() {
            return Err(CodecError::Encode {
                what: "header",
                reason: "no message header to re-stamp".into(),
            });
        }
        let at = out.len() + PREFIX_LEN + self.header_len() - STAMP_FROM_END;
        out.extend_from_slice(&self.bytes);
        out[at..at + 8].copy_from_slice(&stamp.to_le_bytes());
        Ok(())
    }

    /// Wraps bytes that hold exactly one frame (no copy): the lengths are
    /// checked as `split_frame` checks them.
    pub fn from_wire(bytes: Bytes, max: usize) -> Result<Frame, FrameError> {
        if bytes.len() < PREFIX_LEN {
            return Err(FrameError::TooShort { len: bytes.len() });
        }
        let len = u32::from_le_bytes([bytes[0], bytes[1], bytes[2], bytes[3]]) as usize;
        if len > max {
            return Err(FrameError::TooLarge { len, max });
        }
        if len + 4 > bytes.len() {
            return Err(FrameError::TooShort { len: bytes.len() });
        }
        if len + 4 < bytes.len() {
            return Err(CodecError::Trailing {
                what: "frame",
                used: len + 4,
                trailing: bytes.len() - len - 4,
            }
            .into());
        }
        let header_len = u16::from_le_bytes([bytes[4], bytes[5]]) as usize;
        if header_len + 2 > len {
            return Err(FrameError::HeaderOverrun { header_len, len });
        }
        Ok(Frame { bytes })
    }
}

/// Phase one checks that a whole frame is buffered, phase two cuts it out.
/// Returns `Ok(None)` while incomplete. The length is checked against `max`
/// before any buffer grows.
pub fn split_frame(buf: &mut BytesMut, max: usize) -> Result<Option<Frame>, FrameError> {
    if buf.len() < 4 {
        return Ok(None);
    }
    let len = u32::from_le_bytes([buf[0], buf[1], buf[2], buf[3]]) as usize;
    if len > max {
        return Err(FrameError::TooLarge { len, max });
    }
    if len < 2 {
        return Err(FrameError::TooShort { len });
    }
    let total = 4 + len;
    if buf.len() < total {
        buf.reserve(total - buf.len());
        return Ok(None);
    }
    let header_len = u16::from_le_bytes([buf[4], buf[5]]) as usize;
    if header_len + 2 > len {
        return Err(FrameError::HeaderOverrun { header_len, len });
    }
    Ok(Some(Frame {
        bytes: buf.split_to(total).freeze(),
    }))
}

/// Writes the length fields over the 6 reserved bytes at `start`.
fn patch_prefix(out: &mut BytesMut, start: usize, header_len: usize) -> Result<(), CodecError> {
    let len = out.len() - start - 4;
    let header_len = u16::try_from(header_len).map_err(|_| CodecError::Encode {
        what: "header",
        reason: format!("header of {header_len} bytes exceeds u16"),
    })?;
    let len = u32::try_from(len).map_err(|_| CodecError::Encode {
        what: "frame",
        reason: format!("frame of {len} bytes exceeds u32"),
    })?;
    out[start..start + 4].copy_from_slice(&len.to_le_bytes());
    out[start + 4..start + 6].copy_from_slice(&header_len.to_le_bytes());
    Ok(())
}

/// Appends a message frame with a serialisable payload to `out`.
pub fn encode_message<T: Serialize + ?Sized>(
    out: &mut BytesMut,
    header: &HeaderRef<'_>,
    payload: &T,
) -> Result<(), CodecError> {
    let start = out.len();
    out.put_bytes(0, PREFIX_LEN);
    let header_len = crate::header_codec::encode(out, header);
    let result = codec::encode_into(payload, out, "payload")
        .and_then(|_| patch_prefix(out, start, header_len));
    if result.is_err() {
        out.truncate(start);
    }
    result
}

/// Appends a message frame whose payload is already encoded.
pub fn encode_message_raw(
    out: &mut BytesMut,
    header: &HeaderRef<'_>,
    payload: &[u8],
) -> Result<(), CodecError> {
    let start = out.len();
    out.put_bytes(0, PREFIX_LEN);
    let header_len = crate::header_codec::encode(out, header);
    out.put_slice(payload);
    let result = patch_prefix(out, start, header_len);
    if result.is_err() {
        out.truncate(start);
    }
    result
}

/// Appends a control frame: header length 0, then `raw` bytes (if any) and
/// the encoded body.
pub fn encode_control_with<T: Serialize + ?Sized>(
    out: &mut BytesMut,
    raw_prefix: &[u8],
    body: &T,
) -> Result<(), CodecError> {
    let start = out.len();
    out.put_bytes(0, PREFIX_LEN);
    out.put_slice(raw_prefix);
    let result = codec::encode_into(body, out, "control").and_then(|_| patch_prefix(out, start, 0));
    if result.is_err() {
        out.truncate(start);
    }
    result
}

/// Builds one message frame as its own buffer.
pub fn message_frame<T: Serialize + ?Sized>(
    header: &HeaderRef<'_>,
    payload: &T,
) -> Result<Frame, CodecError> {
    let mut out = BytesMut::with_capacity(64);
    encode_message(&mut out, header, payload)?;
    Ok(Frame {
        bytes: out.freeze(),
    })
}

/// Cuts every complete frame out of `buf` (used by tests and tools).
pub fn split_all(buf: &mut BytesMut, max: usize) -> Result<Vec<Frame>, FrameError> {
    let mut frames = Vec::new();
    while let Some(frame) = split_frame(buf, max)? {
        frames.push(frame);
    }
    Ok(frames)
}

/// Reads the u32 length at the front of a buffer, if four bytes are there.
pub fn peek_len(buf: &[u8]) -> Option<usize> {
    let mut b = buf;
    (b.len() >= 4).then(|| b.get_u32_le() as usize)
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// A message frame with stamp `seq * 1000` and a 3-byte payload.
    pub(crate) fn frame(
        name: &str,
        source: &str,
        dest: Option<&str>,
        seq: u64,
        schema: u32,
    ) -> Frame {
        let header = HeaderRef {
            name,
            source,
            dest,
            seq,
            stamp: seq * 1000,
            schema,
        };
        message_frame(&header, &[1u8, 2, 3][..]).expect("a frame")
    }

    #[test]
    fn header_names_ignore_seq_stamp_and_schema_and_tell_routes_apart() {
        let a = frame("DEPTH", "sonar", None, 1, 7);
        assert_eq!(
            a.header_names(),
            frame("DEPTH", "sonar", None, 99, 8).header_names()
        );
        let others = [
            frame("DEPTHS", "sonar", None, 1, 7),
            frame("DEPTH", "sonars", None, 1, 7),
            frame("DEPTH", "sonar", Some("nav"), 1, 7),
            frame("DEPTH", "sona", Some("r"), 1, 7),
        ];
        for other in &others {
            assert_ne!(
                a.header_names(),
                other.header_names(),
                "{:?}",
                other.header()
            );
        }
        assert_ne!(
            others[2].header_names(),
            frame("DEPTH", "sonar", Some("nab"), 1, 7).header_names()
        );
        // The header decodes to what the names bytes stand for.
        let h = a.header().expect("header");
        assert_eq!((h.name, h.source, h.dest), ("DEPTH", "sonar", None));
    }

    #[test]
    fn a_control_frame_has_no_header_names() {
        let mut out = BytesMut::new();
        encode_control_with(&mut out, &[], &5u32).expect("encoded");
        let frame = split_all(&mut out, usize::MAX).expect("valid").remove(0);
        assert!(frame.is_control());
        assert_eq!(frame.header_names(), None);
    }
}
