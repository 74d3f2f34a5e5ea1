//! The message header's bytes, written out by hand: the same layout as
//! bincode 2 `legacy()` in serde mode gives [`HeaderRef`] (codec.rs names
//! the encoding), without serde's per-field dispatch. Every message is
//! framed and routed through here, so this is the per-message path of the
//! hub and of every client; a test checks it against bincode byte for byte.
//!
//! Layout: name, source (u64 LE length + UTF-8), dest (u8 0 = none, 1 =
//! some + string), seq u64 LE, stamp u64 LE, schema u32 LE.

use bytes::{BufMut, BytesMut};

use crate::codec::CodecError;
use crate::header::HeaderRef;

/// Appends `header`; returns its length in bytes.
pub(crate) fn encode(out: &mut BytesMut, header: &HeaderRef<'_>) -> usize {
    let start = out.len();
    let dest_len = header.dest.map_or(0, |d| 8 + d.len());
    out.reserve(8 + header.name.len() + 8 + header.source.len() + 1 + dest_len + 20);
    put_str(out, header.name);
    put_str(out, header.source);
    match header.dest {
        None => out.put_u8(0),
        Some(dest) => {
            out.put_u8(1);
            put_str(out, dest);
        }
    }
    out.put_u64_le(header.seq);
    out.put_u64_le(header.stamp);
    out.put_u32_le(header.schema);
    out.len() - start
}

fn put_str(out: &mut BytesMut, s: &str) {
    out.put_u64_le(s.len() as u64);
    out.put_slice(s.as_bytes());
}

/// Decodes a header that fills all of `bytes`, borrowing its strings.
pub(crate) fn decode(bytes: &[u8]) -> Result<HeaderRef<'_>, CodecError> {
    let mut r = Cursor { bytes, at: 0 };
    let name = r.str()?;
    let source = r.str()?;
    let dest = match r.take(1)?[0] {
        0 => None,
        1 => Some(r.str()?),
        tag => return Err(bad(format!("option tag {tag} is neither 0 nor 1"))),
    };
    let seq = r.u64()?;
    let stamp = r.u64()?;
    let schema = u32::from_le_bytes(r.take(4)?.try_into().expect("4 bytes"));
    if r.at != bytes.len() {
        return Err(CodecError::Trailing {
            what: "header",
            used: r.at,
            trailing: bytes.len() - r.at,
        });
    }
    Ok(HeaderRef {
        name,
        source,
        dest,
        seq,
        stamp,
        schema,
    })
}

fn bad(reason: String) -> CodecError {
    CodecError::Decode {
        what: "header",
        reason,
    }
}

struct Cursor<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl<'a> Cursor<'a> {
    fn take(&mut self, n: usize) -> Result<&'a [u8], CodecError> {
        let left = self.bytes.len() - self.at;
        if n > left {
            return Err(bad(format!(
                "unexpected end: {n} bytes wanted at offset {}, {left} left",
                self.at
            )));
        }
        let taken = &self.bytes[self.at..self.at + n];
        self.at += n;
        Ok(taken)
    }

    fn u64(&mut self) -> Result<u64, CodecError> {
        Ok(u64::from_le_bytes(
            self.take(8)?.try_into().expect("8 bytes"),
        ))
    }

    fn str(&mut self) -> Result<&'a str, CodecError> {
        // A length beyond the bytes left fails in `take`, before any use.
        let len = usize::try_from(self.u64()?).unwrap_or(usize::MAX);
        let raw = self.take(len)?;
        std::str::from_utf8(raw).map_err(|e| bad(format!("string is not UTF-8: {e}")))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::codec;
    use proptest::prelude::*;

    fn header<'a>(name: &'a str, source: &'a str, dest: Option<&'a str>) -> HeaderRef<'a> {
        HeaderRef {
            name,
            source,
            dest,
            seq: 0x0102_0304_0506_0708,
            stamp: u64::MAX - 3,
            schema: 0xdead_beef,
        }
    }

    proptest! {
        #[test]
        fn encodes_as_bincode_does(
            name in "\\PC{0,70}",
            source in "\\PC{0,40}",
            dest in proptest::option::of("\\PC{0,40}"),
            seq: u64,
            stamp: u64,
            schema: u32,
        ) {
            let h = HeaderRef { name: &name, source: &source, dest: dest.as_deref(), seq, stamp, schema };
            let mut ours = BytesMut::new();
            let len = encode(&mut ours, &h);
            let theirs = codec::encode_to_vec(&h, "header").expect("bincode");
            prop_assert_eq!(&ours[..], &theirs[..]);
            prop_assert_eq!(len, theirs.len());
            prop_assert_eq!(decode(&theirs).expect("decode"), h);
        }

        #[test]
        fn accepts_and_refuses_what_bincode_does(bytes in proptest::collection::vec(any::<u8>(), 0..80)) {
            let ours = decode(&bytes).ok();
            let theirs: Option<HeaderRef<'_>> = codec::borrow_decode_exact(&bytes, "header").ok();
            prop_assert_eq!(ours, theirs);
        }

        #[test]
        fn every_cut_or_corruption_of_a_header_matches_bincode(cut in 0usize..60, at in 0usize..60, byte: u8) {
            let h = header("BENCH_PING", "bench-ping", Some("bench-echo"));
            let mut bytes = codec::encode_to_vec(&h, "header").expect("bincode");
            if at < bytes.len() {
                bytes[at] = byte;
            }
            bytes.truncate(bytes.len().saturating_sub(cut));
            let ours = decode(&bytes).ok();
            let theirs: Option<HeaderRef<'_>> = codec::borrow_decode_exact(&bytes, "header").ok();
            prop_assert_eq!(ours, theirs);
        }
    }

    #[test]
    fn errors_name_what_is_wrong() {
        let h = header("A", "b", None);
        let mut bytes = codec::encode_to_vec(&h, "header").expect("bincode");
        bytes.push(0);
        let e = decode(&bytes).expect_err("trailing");
        assert!(matches!(e, CodecError::Trailing { trailing: 1, .. }), "{e}");
        bytes[16 + 1 + 1] = 7; // the dest tag, after "A" and "b"
        let e = decode(&bytes[..bytes.len() - 1]).expect_err("tag");
        assert!(e.to_string().contains("option tag 7"), "{e}");
        let e = decode(&[0xff; 8]).expect_err("huge length");
        assert!(e.to_string().contains("unexpected end"), "{e}");
    }
}
