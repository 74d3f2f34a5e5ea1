//! Validation of message and process names (docs/wire-protocol.md, "Names and globs").

/// Longest message name on the wire.
pub const MAX_MESSAGE_NAME: usize = 64;
/// Longest process name on the wire.
pub const MAX_PROCESS_NAME: usize = 32;

/// The hub's own source name for the events it publishes.
pub const HUB_SOURCE: &str = "commhub";

/// A message name is `[A-Z0-9_]{1,64}`.
pub const fn is_message_name(name: &str) -> bool {
    let bytes = name.as_bytes();
    if bytes.is_empty() || bytes.len() > MAX_MESSAGE_NAME {
        return false;
    }
    let mut i = 0;
    while i < bytes.len() {
        let b = bytes[i];
        if !(b.is_ascii_uppercase() || b.is_ascii_digit() || b == b'_') {
            return false;
        }
        i += 1;
    }
    true
}

/// A process name is `[a-z0-9_-]{1,32}`.
pub const fn is_process_name(name: &str) -> bool {
    let bytes = name.as_bytes();
    if bytes.is_empty() || bytes.len() > MAX_PROCESS_NAME {
        return false;
    }
    let mut i = 0;
    while i < bytes.len() {
        let b = bytes[i];
        if !(b.is_ascii_lowercase() || b.is_ascii_digit() || b == b'_' || b == b'-') {
            return false;
        }
        i += 1;
    }
    true
}

/// `text` fit for a log line or a terminal: control characters and
/// quotes escaped, cut to `max` characters (a peer's name, version or
/// reason cannot forge a line or drive the terminal).
pub fn printable(text: &str, max: usize) -> String {
    let mut out = String::new();
    for (i, c) in text.chars().enumerate() {
        if i == max {
            out.push_str("...");
            break;
        }
        if c.is_control() || c == '\\' || c == '"' {
            out.extend(c.escape_default());
        } else {
            out.push(c);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn printable_escapes_control_characters() {
        assert_eq!(printable("a\nb\x1b]0;x\x07", 64), "a\\nb\\u{1b}]0;x\\u{7}");
        assert_eq!(printable("abcdef", 3), "abc...");
        assert_eq!(printable("sampler", 32), "sampler");
    }

    #[test]
    fn message_names() {
        assert!(is_message_name("HEADING"));
        assert!(is_message_name("HUB_STATUS_2"));
        assert!(!is_message_name(""));
        assert!(!is_message_name("heading"));
        assert!(!is_message_name("A-B"));
        assert!(is_message_name(&"A".repeat(64)));
        assert!(!is_message_name(&"A".repeat(65)));
    }

    #[test]
    fn process_names() {
        assert!(is_process_name("sampler"));
        assert!(is_process_name("spy-1234_a"));
        assert!(!is_process_name("Sampler"));
        assert!(!is_process_name("a b"));
        assert!(!is_process_name(&"a".repeat(33)));
    }
}
