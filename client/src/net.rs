//! Socket helpers shared by the client and the hub.

use std::io::ErrorKind;

use tokio::net::tcp::OwnedWriteHalf;

/// Writes all of `buf` through a socket half that others may also write to
/// with `try_write` (hence `&self`, not the `AsyncWrite` of `&mut self`).
pub async fn write_all_shared(socket: &OwnedWriteHalf, mut buf: &[u8]) -> std::io::Result<()> {
    while !buf.is_empty() {
        match socket.try_write(buf) {
            Ok(0) => return Err(ErrorKind::WriteZero.into()),
            Ok(n) => buf = &buf[n..],
            Err(e) if e.kind() == ErrorKind::WouldBlock => socket.writable().await?,
            Err(e) => return Err(e),
        }
    }
    Ok(())
}
