//! Header decoding for a stream of frames that mostly repeat one name and
//! source (a flood, a ping-pong, one channel of a log): the names of the
//! last header decoded are kept, and a frame whose names bytes equal them
//! takes only its fixed-width tail (seq, stamp, schema) from its own bytes.
//! Such a frame is as valid as the one checked: its header is the same
//! checked bytes followed by exactly the tail.

use crate::codec::CodecError;
use crate::frame::{Frame, HEADER_TAIL};
use crate::header::HeaderRef;

/// The last header's names, decoded and checked.
#[derive(Debug, Default)]
pub struct HeaderMemo {
    names: Vec<u8>,
    name: String,
    source: String,
    dest: Option<String>,
    /// False until a header was decoded (and after [`HeaderMemo::forget`]).
    held: bool,
}

impl HeaderMemo {
    /// Decodes `frame`'s header; the flag says whether its names are the
    /// last header's (a caller may then reuse what it decided for those).
    pub fn header(&mut self, frame: &Frame) -> Result<(HeaderRef<'_>, bool), CodecError> {
        let same = self.held && frame.header_names() == Some(&self.names[..]);
        if !same {
            let h = frame.header()?;
            self.names.clear();
            self.names
                .extend_from_slice(frame.header_names().unwrap_or_default());
            self.name.clear();
            self.name.push_str(h.name);
            self.source.clear();
            self.source.push_str(h.source);
            self.dest = h.dest.map(str::to_owned);
            self.held = true;
        }
        let (seq, stamp, schema) = tail(frame.header_bytes());
        Ok((
            HeaderRef {
                name: &self.name,
                source: &self.source,
                dest: self.dest.as_deref(),
                seq,
                stamp,
                schema,
            },
            same,
        ))
    }

    /// The next frame is decoded in full.
    pub fn forget(&mut self) {
        self.held = false;
    }
}

/// seq u64, stamp u64, schema u32, little-endian, at the header's end (a
/// decoded header has them, so the slices cannot fail).
fn tail(header: &[u8]) -> (u64, u64, u32) {
    let t = &header[header.len() - HEADER_TAIL..];
    let u64_at = |at: usize| {
        let mut b = [0u8; 8];
        b.copy_from_slice(&t[at..at + 8]);
        u64::from_le_bytes(b)
    };
    let mut schema = [0u8; 4];
    schema.copy_from_slice(&t[16..20]);
    (u64_at(0), u64_at(8), u32::from_le_bytes(schema))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::frame::tests::frame;

    #[test]
    fn gives_what_a_full_decode_gives_and_says_when_the_names_repeat() {
        let frames = [
            frame("DEPTH", "sampler", None, 1, 10),
            frame("DEPTH", "sampler", None, 2, 20),
            frame("DEPTH", "sampler", Some("pid"), 3, 30),
            frame("DEPTH", "sampler", Some("pid"), 4, 40),
            frame("DEPTHS", "ampler", Some("pid"), 5, 50),
            frame("DEPTH", "sampler", None, 6, 60),
        ];
        let mut memo = HeaderMemo::default();
        let mut repeats = Vec::new();
        for f in &frames {
            let (h, same) = memo.header(f).expect("decodes");
            assert_eq!(h, f.header().expect("full decode"));
            repeats.push(same);
        }
        assert_eq!(repeats, [false, true, false, true, false, false]);
        memo.forget();
        assert!(!memo.header(&frames[5]).expect("decodes").1);
    }

    #[test]
    fn a_control_frame_or_a_bad_header_is_an_error_and_not_remembered() {
        let mut memo = HeaderMemo::default();
        let good = frame("A", "b", None, 1, 1);
        memo.header(&good).expect("decodes");
        let mut out = bytes::BytesMut::new();
        crate::control::Control::Ping { nonce: 1 }
            .encode(&mut out)
            .expect("control");
        let control = crate::frame::split_frame(&mut out, 1 << 20)
            .expect("frame")
            .expect("whole");
        assert!(memo.header(&control).is_err());
        assert!(
            memo.header(&good).expect("decodes").1,
            "still the last good one"
        );
    }
}
