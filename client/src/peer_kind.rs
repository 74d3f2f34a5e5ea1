//! What a peer that is not a hub answered, in words: the first bytes of
//! an HTTP server, a TLS endpoint, an SSH server, or anything else, for
//! the handshake's error instead of a length read out of "HTTP".

/// Bytes looked at; enough for a status line.
const SHOWN: usize = 40;

/// `None` when the bytes may be a hub's (a plausible frame length); else
/// what they look like.
pub(crate) fn not_a_hub(bytes: &[u8], max_frame: usize) -> Option<String> {
    if bytes.is_empty() {
        return None;
    }
    // Up to the first control character (CR, LF, a binary byte).
    let first_line: String = bytes[..bytes.len().min(SHOWN)]
        .iter()
        .take_while(|&&b| (0x20..0x7f).contains(&b))
        .map(|&b| b as char)
        .collect::<String>()
        .trim()
        .to_owned();
    if bytes.starts_with(b"HTTP/") {
        return Some(format!("an HTTP server ({first_line:?})"));
    }
    if bytes.starts_with(b"SSH-") {
        return Some(format!("an SSH server ({first_line:?})"));
    }
    // A TLS record: handshake (0x16) or alert (0x15), version 3.x.
    if bytes.len() >= 2 && matches!(bytes[0], 0x15 | 0x16) && bytes[1] == 0x03 {
        return Some(
            "a TLS server (it wants TLS; a hub with TLS needs the client's TLS options)".into(),
        );
    }
    if bytes.len() >= 4 {
        let len = u32::from_le_bytes([bytes[0], bytes[1], bytes[2], bytes[3]]) as usize;
        if len <= max_frame {
            return None;
        }
    }
    let printable = bytes
        .iter()
        .take(SHOWN)
        .filter(|b| (0x20..0x7f).contains(*b) || b"\r\n\t".contains(b))
        .count();
    if printable * 10 >= bytes.len().min(SHOWN) * 9 {
        Some(format!("a text protocol ({first_line:?})"))
    } else {
        let hex: Vec<String> = bytes.iter().take(8).map(|b| format!("{b:02x}")).collect();
        Some(format!(
            "unknown binary data (first bytes {})",
            hex.join(" ")
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn peers_by_their_first_bytes() {
        let http = not_a_hub(b"HTTP/1.1 400 Bad Request\r\n\r\n", 1 << 24).expect("http");
        assert!(
            http.starts_with("an HTTP server (\"HTTP/1.1 400 Bad Request\")"),
            "{http}"
        );
        assert!(
            not_a_hub(&[0x15, 0x03, 0x03, 0x00, 0x02, 0x02, 0x32], 1 << 24)
                .expect("tls")
                .starts_with("a TLS server")
        );
        assert!(not_a_hub(b"SSH-2.0-OpenSSH_9.2\r\n", 1 << 24)
            .expect("ssh")
            .contains("SSH"));
        assert!(not_a_hub(b"+OK hello there\r\n", 1 << 24)
            .expect("text")
            .starts_with("a text protocol"));
        assert!(not_a_hub(&[0xff; 12], 1 << 24)
            .expect("bin")
            .contains("ff ff"));
        // A small length prefix could be a hub's frame: no verdict.
        assert!(not_a_hub(&[8, 0, 0, 0, 1, 2], 1 << 24).is_none());
    }
}
