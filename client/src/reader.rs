//! Reading frames from a byte stream: the one reader that the client's and
//! the hub's read loops use, in the handshake and in the main loop alike.
//!
//! Two phases (docs/style.md 2): [`FrameReader::next_buffered`] cuts a whole
//! frame out of what has arrived ("incomplete" is not an error, a protocol
//! violation is); [`FrameReader::fill`] reads more. The length is checked
//! against the maximum before the buffer grows for it.

use std::io;
use std::time::Duration;

use bytes::BytesMut;
use oberon_protocol::frame::{split_frame, Frame, FrameError};
use tokio::io::{AsyncRead, AsyncReadExt};

/// Bytes the buffer keeps free before a read; reads are at least this big.
const READ_CHUNK: usize = 64 * 1024;
const MIN_FREE: usize = 4096;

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
}

/// A stream and the bytes read from it that are not yet a whole frame.
#[derive(Debug)]
pub struct FrameReader<R> {
    stream: R,
    buf: BytesMut,
    max_frame: usize,
}

impl<R: AsyncRead + Unpin> FrameReader<R> {
    pub fn new(stream: R, max_frame: usize) -> FrameReader<R> {
        FrameReader::with_buffer(stream, BytesMut::with_capacity(READ_CHUNK), max_frame)
    }

    /// Continues with bytes already read from `stream` (after a handshake
    /// read on the unsplit socket, say).
    pub fn with_buffer(stream: R, buf: BytesMut, max_frame: usize) -> FrameReader<R> {
        FrameReader {
            stream,
            buf,
            max_frame,
        }
    }

    /// The stream and the bytes read ahead of the last frame.
    pub fn into_parts(self) -> (R, BytesMut) {
        (self.stream, self.buf)
    }

    /// A whole frame already buffered, if there is one.
    pub fn next_buffered(&mut self) -> Result<Option<Frame>, FrameError> {
        split_frame(&mut self.buf, self.max_frame)
    }

    /// Reads what has arrived, waiting at most `idle` for it.
    pub async fn fill(&mut self, idle: Duration) -> Result<(), ReadError> {
        if self.buf.capacity() - self.buf.len() < MIN_FREE {
            self.buf.reserve(READ_CHUNK);
        }
        match tokio::time::timeout(idle, self.stream.read_buf(&mut self.buf)).await {
            Ok(Ok(0)) if self.buf.is_empty() => Err(ReadError::Closed),
            Ok(Ok(0)) => Err(ReadError::ClosedInFrame {
                buffered: self.buf.len(),
            }),
            Ok(Ok(_)) => Ok(()),
            Ok(Err(e)) => Err(ReadError::Io(e)),
            Err(_) => Err(ReadError::Idle(idle)),
        }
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
