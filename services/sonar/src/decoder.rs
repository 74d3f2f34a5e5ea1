//! Streaming frame decoder: push bytes in, pull frames or undecodable stretches out.
//!
//! Reading is two-phase (docs/style.md 2): a [`Framer`] first says whether a whole
//! frame has arrived at a sync byte, then parses it. "Incomplete" is not an
//! error. Bytes that cannot start a valid frame are skipped one at a time up to
//! the next sync byte and reported, merged into one [`Undecodable`] per
//! contiguous stretch, just before the next good frame (or at `finish`).

use serde::Serialize;

use crate::error::FrameError;

/// Outcome of trying to parse a frame at the start of a buffer.
#[derive(Debug, Clone, PartialEq)]
pub enum Parse<F> {
    /// More bytes are needed before anything can be decided.
    Incomplete,
    /// A frame of `len` bytes starts the buffer.
    Frame { frame: F, len: usize },
    /// No valid frame starts here.
    Invalid(FrameError),
}

/// One wire format's framing rules.
pub trait Framer {
    type Frame;
    /// Can a frame start on this byte? Used to skip garbage quickly.
    fn is_sync(&self, byte: u8) -> bool;
    /// Parse one frame at `buf[0]`, which is a sync byte. Must never panic.
    fn parse(&self, buf: &[u8]) -> Parse<Self::Frame>;
}

/// A stretch of input that held no decodable frame.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Undecodable {
    /// Stream offset of the first byte of the stretch.
    pub offset: u64,
    /// Number of bytes skipped.
    pub len: usize,
    /// Why the first byte of the stretch could not start a frame.
    #[serde(serialize_with = "crate::packet::serialize_display")]
    pub reason: FrameError,
}

/// What the decoder yields.
#[derive(Debug, Clone, PartialEq)]
pub enum Item<F> {
    Frame { offset: u64, len: usize, frame: F },
    Undecodable(Undecodable),
}

/// Undecodable stretches longer than this are reported without waiting for
/// the next good frame, so a stream of pure noise is still reported.
pub const DEFAULT_MAX_JUNK_RUN: usize = 64 * 1024;

/// Incremental decoder over any [`Framer`].
#[derive(Debug)]
pub struct Decoder<F: Framer> {
    framer: F,
    buf: Vec<u8>,
    /// Start of unconsumed bytes in `buf`.
    pos: usize,
    /// Stream offset of `buf[0]`.
    base: u64,
    junk: Option<Undecodable>,
    ready: Option<Item<F::Frame>>,
    finishing: bool,
    max_junk_run: usize,
}

impl<F: Framer> Decoder<F> {
    pub fn new(framer: F) -> Self {
        Self {
            framer,
            buf: Vec::new(),
            pos: 0,
            base: 0,
            junk: None,
            ready: None,
            finishing: false,
            max_junk_run: DEFAULT_MAX_JUNK_RUN,
        }
    }

    /// Report undecodable runs once they reach `n` bytes even if no frame follows yet.
    pub fn with_max_junk_run(mut self, n: usize) -> Self {
        self.max_junk_run = n.max(1);
        self
    }

    pub fn framer(&self) -> &F {
        &self.framer
    }

    /// Stream offset of the next byte that `push` will append.
    pub fn stream_len(&self) -> u64 {
        self.base + self.buf.len() as u64
    }

    /// Number of bytes held but not yet consumed.
    pub fn buffered(&self) -> usize {
        self.buf.len() - self.pos
    }

    /// Append bytes from the stream.
    pub fn push(&mut self, bytes: &[u8]) {
        // Compact when the consumed prefix dominates: amortised O(n), and the
        // buffer does not grow without bound on a long stream.
        if self.pos > 0 && self.pos >= self.buf.len() / 2 {
            self.buf.drain(..self.pos);
            self.base += self.pos as u64;
            self.pos = 0;
        }
        self.buf.extend_from_slice(bytes);
    }

    /// Declare end of stream: an incomplete frame left at the end is then
    /// reported as undecodable, and the pending stretch is flushed.
    pub fn finish(&mut self) {
        self.finishing = true;
    }

    /// Next frame or undecodable stretch, or `None` if more bytes are needed
    /// (or, after `finish`, if everything has been reported).
    pub fn next_item(&mut self) -> Option<Item<F::Frame>> {
        if let Some(item) = self.ready.take() {
            return Some(item);
        }
        loop {
            let avail = self.buf.get(self.pos..).unwrap_or(&[]);
            if avail.is_empty() {
                return if self.finishing {
                    self.junk.take().map(Item::Undecodable)
                } else {
                    None
                };
            }
            if !self.framer.is_sync(avail[0]) {
                let skip = avail
                    .iter()
                    .position(|&b| self.framer.is_sync(b))
                    .unwrap_or(avail.len());
                self.skip(skip, FrameError::NoHeader);
            } else {
                match self.framer.parse(avail) {
                    Parse::Incomplete if !self.finishing => return None,
                    Parse::Incomplete => {
                        let have = avail.len();
                        self.skip(1, FrameError::Truncated { have });
                    }
                    Parse::Frame { frame, len } => {
                        // A framer that claims more than it was given, or
                        // nothing at all, would corrupt offsets; treat as invalid.
                        if len == 0 || len > avail.len() {
                            self.skip(1, FrameError::Truncated { have: avail.len() });
                            continue;
                        }
                        let offset = self.base + self.pos as u64;
                        self.pos += len;
                        let item = Item::Frame { offset, len, frame };
                        return match self.junk.take() {
                            Some(j) => {
                                self.ready = Some(item);
                                Some(Item::Undecodable(j))
                            }
                            None => Some(item),
                        };
                    }
                    Parse::Invalid(reason) => self.skip(1, reason),
                }
            }
            if self
                .junk
                .as_ref()
                .is_some_and(|j| j.len >= self.max_junk_run)
            {
                return self.junk.take().map(Item::Undecodable);
            }
        }
    }

    fn skip(&mut self, n: usize, reason: FrameError) {
        let offset = self.base + self.pos as u64;
        self.pos += n;
        match &mut self.junk {
            Some(j) => j.len += n,
            None => {
                self.junk = Some(Undecodable {
                    offset,
                    len: n,
                    reason,
                })
            }
        }
    }
}

/// Decode a complete byte slice in one go.
pub fn decode_all<F: Framer>(framer: F, bytes: &[u8]) -> Vec<Item<F::Frame>> {
    let mut dec = Decoder::new(framer);
    dec.push(bytes);
    dec.finish();
    let mut out = Vec::new();
    while let Some(item) = dec.next_item() {
        out.push(item);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Toy framing: 'S', length byte n, n payload bytes.
    struct Toy;
    impl Framer for Toy {
        type Frame = Vec<u8>;
        fn is_sync(&self, b: u8) -> bool {
            b == b'S'
        }
        fn parse(&self, buf: &[u8]) -> Parse<Vec<u8>> {
            let Some(&n) = buf.get(1) else {
                return Parse::Incomplete;
            };
            if n > 10 {
                return Parse::Invalid(FrameError::TooLong {
                    len: n as usize,
                    max: 10,
                });
            }
            let len = 2 + n as usize;
            match buf.get(2..len) {
                Some(p) => Parse::Frame {
                    frame: p.to_vec(),
                    len,
                },
                None => Parse::Incomplete,
            }
        }
    }

    #[test]
    fn garbage_is_merged_and_reported_before_the_next_frame() {
        let items = decode_all(Toy, b"xxS\xffyyS\x02abS\x01");
        assert_eq!(items.len(), 3, "{items:?}");
        assert!(matches!(
            &items[0],
            Item::Undecodable(Undecodable {
                offset: 0,
                len: 6,
                reason: FrameError::NoHeader
            })
        ));
        assert_eq!(
            items[1],
            Item::Frame {
                offset: 6,
                len: 4,
                frame: b"ab".to_vec()
            }
        );
        assert!(matches!(
            &items[2],
            Item::Undecodable(Undecodable {
                offset: 10,
                len: 2,
                reason: FrameError::Truncated { .. }
            })
        ));
    }

    #[test]
    fn byte_by_byte_equals_all_at_once() {
        let input = b"zzS\x03abcS\x0bS\x00qS\x01x";
        let whole = decode_all(Toy, input);
        let mut dec = Decoder::new(Toy);
        let mut split = Vec::new();
        for b in input {
            dec.push(&[*b]);
            while let Some(i) = dec.next_item() {
                split.push(i);
            }
        }
        dec.finish();
        while let Some(i) = dec.next_item() {
            split.push(i);
        }
        assert_eq!(whole, split);
    }
}
