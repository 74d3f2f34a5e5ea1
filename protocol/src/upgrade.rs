//! Protocol-1 frames (logs written before wire protocol 2) rewritten in
//! this build's layout: the header and the payload are decoded in the
//! varint layout and encoded again, field by field, through the payload
//! type the schema id names. A payload whose type this build does not
//! know cannot be converted and is refused, never passed on as garbage.

use bytes::BytesMut;

use crate::catalogue;
use crate::codec::{self, CodecError, Layout};
use crate::frame::{encode_message_raw, Frame, FrameError};
use crate::header::Header;

/// Why a protocol-1 frame could not be rewritten.
#[derive(Debug, thiserror::Error, Clone, PartialEq, Eq)]
pub enum UpgradeError {
    #[error("a protocol-1 control frame has no place in a log")]
    Control,
    #[error("protocol-1 header: {0}")]
    Header(CodecError),
    #[error("{name}: unknown schema {schema:#010x}, cannot convert its protocol-1 payload")]
    UnknownSchema { name: String, schema: u32 },
    #[error("{name}: protocol-1 payload: {reason}")]
    Payload { name: String, reason: String },
    #[error(transparent)]
    Frame(#[from] FrameError),
}

/// The same message as a frame of this build's protocol.
pub fn frame_from_v1(frame: &Frame, max_frame: usize) -> Result<Frame, UpgradeError> {
    if frame.is_control() {
        return Err(UpgradeError::Control);
    }
    let header: Header = codec::decode_exact_in(Layout::Varint, frame.header_bytes(), "header")
        .map_err(UpgradeError::Header)?;
    let Some(payload_type) = catalogue::payload_type(header.schema) else {
        return Err(UpgradeError::UnknownSchema {
            name: header.name,
            schema: header.schema,
        });
    };
    let payload =
        (payload_type.upgrade_v1)(frame.payload()).map_err(|reason| UpgradeError::Payload {
            name: header.name.clone(),
            reason,
        })?;
    let mut out = BytesMut::with_capacity(frame.wire_len() + 32);
    encode_message_raw(&mut out, &header.as_ref(), &payload).map_err(FrameError::Codec)?;
    Ok(Frame::from_wire(out.freeze(), max_frame)?)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::header::HeaderRef;
    use crate::payloads::{Heading, LandmarkObsV1};
    use crate::topic::Payload;

    /// A frame as protocol 1 laid it out.
    fn v1_frame<T: serde::Serialize>(header: &HeaderRef<'_>, payload: &T) -> Frame {
        let h = codec::encode_to_vec_in(Layout::Varint, header, "header").expect("header");
        let p = codec::encode_to_vec_in(Layout::Varint, payload, "payload").expect("payload");
        let mut bytes = Vec::new();
        bytes.extend_from_slice(&((2 + h.len() + p.len()) as u32).to_le_bytes());
        bytes.extend_from_slice(&(h.len() as u16).to_le_bytes());
        bytes.extend_from_slice(&h);
        bytes.extend_from_slice(&p);
        Frame::from_wire(bytes.into(), 1 << 20).expect("frame")
    }

    fn header(name: &'static str, schema: u32) -> HeaderRef<'static> {
        HeaderRef {
            name,
            source: "sonar",
            dest: None,
            seq: 300,
            stamp: 1_797_449_192_817_106_713,
            schema,
        }
    }

    #[test]
    fn a_v1_frame_becomes_the_same_message_in_v2() {
        // A protocol-1 log holds LandmarkObs as version 1 laid it out.
        let obs = LandmarkObsV1 {
            range: 4.5,
            bearing: -0.25,
            sigma_range: 0.1,
            sigma_bearing: 0.02,
            heading: 1.0,
            sigma_heading: 0.01,
            label: Some(3),
        };
        let old = v1_frame(&header("LANDMARK_OBS", LandmarkObsV1::SCHEMA), &obs);
        let new = frame_from_v1(&old, 1 << 20).expect("upgrades");
        assert_ne!(old.as_bytes(), new.as_bytes(), "the layouts differ");
        let h = new.header().expect("v2 header");
        assert_eq!(h, header("LANDMARK_OBS", LandmarkObsV1::SCHEMA));
        let back: LandmarkObsV1 = codec::decode_exact(new.payload(), "payload").expect("v2");
        assert_eq!(back, obs);
    }

    #[test]
    fn unknown_schema_and_garbage_are_refused() {
        let old = v1_frame(&header("MINE", 0xdead_beef), &1.5f64);
        assert!(matches!(
            frame_from_v1(&old, 1 << 20),
            Err(UpgradeError::UnknownSchema { .. })
        ));
        let short = v1_frame(&header("HEADING", Heading::SCHEMA), &1.5f64);
        assert!(matches!(
            frame_from_v1(&short, 1 << 20),
            Err(UpgradeError::Payload { .. })
        ));
    }
}
