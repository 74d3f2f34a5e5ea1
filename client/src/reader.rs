//! Reading frames from a byte stream: the one reader that the client's and
//! the hub's read loops use, in the handshake and in the main loop alike.
//!
//! Two phases (docs/style.md 2): [`FrameReader::next_buffered`] cuts a whole
//! frame out of what has arrived ("incomplete" is not an error, a protocol
//! violation is); [`FrameReader::fill`] reads more. The length is checked
//! against the maximum before the buffer grows for it, and a frame once
//! begun must be whole within the frame deadline, however the peer drips it.

use std::io;
use std::pin::Pin;
use std::time::{Duration, Instant};

use bytes::BytesMut;
use oberon_protocol::frame::{split_frame, Frame, FrameError};
use tokio::io::{AsyncRead, AsyncReadExt};
use tokio::time::Sleep;

/// Bytes the buffer keeps free before a read; reads are at least this big.
const READ_CHUNK: usize = 64 * 1024;
const MIN_FREE: usize = 4096;
/// Frames up to this size get their whole room when their length is read.
const RESERVE_WHOLE: usize = 1 << 20;
/// How long a frame may take from its first byte to its last by default:
/// 16 MiB at 2 MB/s; a peer that drips a frame slower is cut off.
pub const DEFAULT_FRAME_DEADLINE: Duration = Duration::from_secs(10);

/// Why no frame could be read.
#[derive(Debug, thiserror::Error)]
pub enum ReadError {
    /// The peer closed the stream at a frame boundary.
    #[error("closed by peer")]
    Closed,
    /// The peer closed the stream inside a frame.
    #[error("closed by peer inside a frame ({buffered} bytes of it received)")]
    ClosedInFrame { buffered: usize },
    #[error("read failed: {0}")]
    Io(#[from] io::Error),
    /// Nothing arrived for this long.
    #[error("nothing received for {:.1} s", .0.as_secs_f64())]
    Idle(Duration),
    #[error("malformed frame: {0}")]
    Frame(#[from] FrameError),
    /// A frame was begun and not finished within the deadline.
    #[error("a frame begun {:.1} s ago is still incomplete ({buffered} bytes of it received)", .deadline.as_secs_f64())]
    FrameDeadline { deadline: Duration, buffered: usize },
}

/// A stream and the bytes read from it that are not yet a whole frame.
#[derive(Debug)]
pub struct FrameReader<R> {
    stream: R,
    buf: BytesMut,
    max_frame: usize,
    frame_deadline: Duration,
    /// When the first byte of the incomplete frame in `buf` was seen.
    begun: Option<Instant>,
    /// When the last read returned: bytes left after a frame arrived then,
    /// so the clock is read once per read, not once per frame.
    last_read: Instant,
    /// The last read took all the room it was given: more may be waiting.
    filled: bool,
    /// One timer for every wait, armed at or before the wait's end and
    /// re-armed only when it fires early: no timer is set and dropped
    /// per read on the message path.
    timer: Option<Pin<Box<Sleep>>>,
}

impl<R: AsyncRead + Unpin> FrameReader<R> {
    pub fn new(stream: R, max_frame: usize) -> FrameReader<R> {
        FrameReader::with_buffer(stream, BytesMut::with_capacity(READ_CHUNK), max_frame)
    }

    /// Continues with bytes already read from `stream` (after a handshake
    /// read on the unsplit socket, say).
    pub fn with_buffer(stream: R, buf: BytesMut, max_frame: usize) -> FrameReader<R> {
        let now = Instant::now();
        let begun = (!buf.is_empty()).then_some(now);
        FrameReader {
            stream,
            buf,
            max_frame,
            frame_deadline: DEFAULT_FRAME_DEADLINE,
            begun,
            last_read: now,
            filled: false,
            timer: None,
        }
    }

    /// Sets how long a frame may take once begun.
    pub fn with_frame_deadline(mut self, deadline: Duration) -> FrameReader<R> {
        self.frame_deadline = deadline;
        self
    }

    /// Changes the largest frame accepted (the hub reads the hello with a
    /// small one, then the data frames with the configured one).
    pub fn set_max_frame(&mut self, max_frame: usize) {
        self.max_frame = max_frame;
    }

    /// The bytes read and not yet taken as a frame (what a peer that is not
    /// a hub answered, after a handshake error).
    pub fn buffered(&self) -> &[u8] {
        &self.buf
    }

    /// The stream and the bytes read ahead of the last frame.
    pub fn into_parts(self) -> (R, BytesMut) {
        (self.stream, self.buf)
    }

    /// A whole frame already buffered, if there is one.
    pub fn next_buffered(&mut self) -> Result<Option<Frame>, FrameError> {
        if self
            .pending_len()
            .is_some_and(|total| self.buf.len() < total)
        {
            // Not whole yet (and not oversize): leave the buffer's growth
            // to `fill`, which follows the bytes that actually arrive.
            return Ok(None);
        }
        let frame = split_frame(&mut self.buf, self.max_frame)?;
        if frame.is_some() {
            // What follows the frame arrived with it: its clock starts now.
            self.begun = (!self.buf.is_empty()).then_some(self.last_read);
        }
        Ok(frame)
    }

    /// The whole wire length of the frame begun in the buffer, when its
    /// length prefix is in and within the maximum.
    fn pending_len(&self) -> Option<usize> {
        let prefix: [u8; 4] = self.buf.get(..4)?.try_into().ok()?;
        let len = u32::from_le_bytes(prefix) as usize;
        (len <= self.max_frame).then_some(4 + len)
    }

    /// Room for the next read. A frame up to `RESERVE_WHOLE` is given its
    /// room at once; a bigger one grows with what has arrived (doubling),
    /// so a peer must send bytes to make the buffer hold them.
    fn make_room(&mut self) {
        if self.buf.capacity() - self.buf.len() >= MIN_FREE {
            return;
        }
        let len = self.buf.len();
        let want = match self.pending_len() {
            Some(total) if total <= RESERVE_WHOLE => total.saturating_sub(len),
            Some(total) => total.saturating_sub(len).min(len.max(READ_CHUNK)),
            None => READ_CHUNK.min(self.max_frame),
        };
        self.buf.reserve(want.max(MIN_FREE));
    }

    /// Reads what has arrived, waiting at most `idle` for it, and never
    /// past the deadline of a frame already begun.
    pub async fn fill(&mut self, idle: Duration) -> Result<(), ReadError> {
        self.make_room();
        let mut wait = idle;
        let mut by_deadline = false;
        if let Some(begun) = self.begun {
            let left = self.frame_deadline.saturating_sub(begun.elapsed());
            if left < wait {
                wait = left;
                by_deadline = true;
            }
        }
        // TLS reports a close without close_notify as UnexpectedEof: still a
        // close (frames delimit themselves, so a cut one is seen below).
        let room = self.buf.capacity() - self.buf.len();
        let end = tokio::time::Instant::now() + wait;
        let timer = self
            .timer
            .get_or_insert_with(|| Box::pin(tokio::time::sleep_until(end)));
        if timer.deadline() > end {
            timer.as_mut().reset(end);
        }
        let read = loop {
            tokio::select! {
                biased;
                read = self.stream.read_buf(&mut self.buf) => break Ok(read),
                () = timer.as_mut() => {
                    if tokio::time::Instant::now() >= end {
                        break Err(());
                    }
                    // Armed for an earlier wait that ended in a read.
                    timer.as_mut().reset(end);
                }
            }
        };
        let read = match read {
            Ok(Err(e)) if e.kind() == io::ErrorKind::UnexpectedEof => Ok(Ok(0)),
            other => other,
        };
        match read {
            Ok(Ok(0)) if self.buf.is_empty() => Err(ReadError::Closed),
            Ok(Ok(0)) => Err(ReadError::ClosedInFrame {
                buffered: self.buf.len(),
            }),
            Ok(Ok(n)) => {
                self.filled = n == room;
                self.last_read = Instant::now();
                self.begun.get_or_insert(self.last_read);
                Ok(())
            }
            Ok(Err(e)) => Err(ReadError::Io(e)),
            Err(_) if by_deadline => Err(ReadError::FrameDeadline {
                deadline: self.frame_deadline,
                buffered: self.buf.len(),
            }),
            Err(_) => Err(ReadError::Idle(idle)),
        }
    }

    /// Whether the last [`fill`](Self::fill) took all the room it had: a
    /// sign that more bytes were waiting (a flood), which a reader may use
    /// to batch before it writes.
    pub fn last_read_filled(&self) -> bool {
        self.filled
    }

    /// The next frame, reading as needed; `idle` bounds each wait.
    pub async fn read_frame(&mut self, idle: Duration) -> Result<Frame, ReadError> {
        loop {
            if let Some(frame) = self.next_buffered()? {
                return Ok(frame);
            }
            self.fill(idle).await?;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use oberon_protocol::control::Control;

    fn ping_bytes(n: usize) -> Vec<u8> {
        let mut out = BytesMut::new();
        for nonce in 0..n as u64 {
            Control::Ping { nonce }.encode(&mut out).expect("encode");
        }
        out.to_vec()
    }

    #[tokio::test]
    async fn frames_then_clean_close() {
        let bytes = ping_bytes(3);
        let mut reader = FrameReader::new(&bytes[..], 1024);
        for _ in 0..3 {
            let frame = reader
                .read_frame(Duration::from_secs(1))
                .await
                .expect("frame");
            assert!(frame.is_control());
        }
        let end = reader.read_frame(Duration::from_secs(1)).await;
        assert!(matches!(end, Err(ReadError::Closed)), "{end:?}");
    }

    #[tokio::test]
    async fn close_inside_a_frame_is_not_clean() {
        let bytes = ping_bytes(1);
        let mut reader = FrameReader::new(&bytes[..bytes.len() - 1], 1024);
        let end = reader.read_frame(Duration::from_secs(1)).await;
        assert!(
            matches!(end, Err(ReadError::ClosedInFrame { .. })),
            "{end:?}"
        );
    }

    #[tokio::test]
    async fn a_dripped_frame_misses_its_deadline_though_bytes_keep_coming() {
        let bytes = ping_bytes(1);
        let (mut tx, rx) = tokio::io::duplex(64);
        let mut reader = FrameReader::new(rx, 1024).with_frame_deadline(Duration::from_millis(300));
        let drip = tokio::spawn(async move {
            use tokio::io::AsyncWriteExt;
            for b in &bytes[..bytes.len() - 1] {
                if tx.write_all(&[*b]).await.is_err() {
                    return;
                }
                tokio::time::sleep(Duration::from_millis(100)).await;
            }
            tokio::time::sleep(Duration::from_secs(5)).await;
        });
        let end = reader.read_frame(Duration::from_secs(1)).await;
        assert!(
            matches!(end, Err(ReadError::FrameDeadline { .. })),
            "{end:?}"
        );
        drip.abort();
    }

    #[tokio::test]
    async fn the_one_timer_serves_each_wait_in_full_after_a_shorter_one() {
        use tokio::io::AsyncWriteExt;
        let (mut tx, rx) = tokio::io::duplex(64);
        let mut reader = FrameReader::new(rx, 1024);
        // A wait that a read ends early leaves the timer armed for it.
        tx.write_all(&[0]).await.expect("write");
        reader
            .fill(Duration::from_millis(50))
            .await
            .expect("a byte");
        // The next, longer wait must not end when the old one would have.
        let t0 = Instant::now();
        let end = reader.fill(Duration::from_millis(300)).await;
        let waited = t0.elapsed();
        assert!(matches!(end, Err(ReadError::Idle(_))), "{end:?}");
        assert!(waited >= Duration::from_millis(300), "{waited:?}");
        // And a shorter wait after a longer one ends on time.
        tx.write_all(&[1]).await.expect("write");
        reader.fill(Duration::from_secs(5)).await.expect("a byte");
        let t0 = Instant::now();
        let end = reader.fill(Duration::from_millis(100)).await;
        assert!(matches!(end, Err(ReadError::Idle(_))), "{end:?}");
        assert!(t0.elapsed() < Duration::from_secs(2), "{:?}", t0.elapsed());
        drop(tx);
    }

    #[tokio::test]
    async fn a_promised_length_does_not_grow_the_buffer_before_the_bytes_come() {
        let mut bytes = (16u32 << 20).to_le_bytes().to_vec();
        bytes.extend_from_slice(&[0; 100]);
        let mut reader = FrameReader::new(&bytes[..], 32 << 20);
        let end = reader.read_frame(Duration::from_secs(1)).await;
        assert!(
            matches!(end, Err(ReadError::ClosedInFrame { buffered: 104 })),
            "{end:?}"
        );
        assert!(reader.buf.capacity() < 1 << 20, "{}", reader.buf.capacity());
    }

    #[tokio::test]
    async fn oversize_length_is_refused_before_reading_it() {
        let bytes = [0xff, 0xff, 0xff, 0x7f, 0, 0];
        let mut reader = FrameReader::new(&bytes[..], 1024);
        let end = reader.read_frame(Duration::from_secs(1)).await;
        assert!(
            matches!(end, Err(ReadError::Frame(FrameError::TooLarge { .. }))),
            "{end:?}"
        );
    }
}
