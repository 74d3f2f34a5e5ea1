//! The message catalogue: one machine-readable contract for every message
//! of the suite. The table itself is in `payloads` (one line per message,
//! with its topic); this module holds what is derived from it:
//!
//! - [`schema`]: a strict JSON Schema per payload type (schemars), with each
//!   field's unit and meaning taken from the payload's doc comments;
//! - [`layout`]: the exact binary layout of every payload type, header and
//!   control frame (serde-reflection), for other languages and for the
//!   golden copy that guards the contract;
//! - look-ups by name and schema id, and the nearest known names.

pub mod layout;
pub mod schema;
pub mod trace;

use crate::payloads::{self, MessageInfo, PayloadCodec, MESSAGES, PAYLOAD_TYPES};

/// Every message of the suite, in the table's order.
pub fn messages() -> &'static [MessageInfo] {
    MESSAGES
}

/// Every payload type this build knows (the generic ones included).
pub fn payload_types() -> &'static [PayloadCodec] {
    PAYLOAD_TYPES
}

/// The catalogue entry of a message name.
pub fn message(name: &str) -> Option<&'static MessageInfo> {
    payloads::message_info(name)
}

/// The payload type of a schema id, when this build knows it.
pub fn payload_type(schema: u32) -> Option<&'static PayloadCodec> {
    payloads::payload_codec(schema)
}

/// Up to `n` known message names closest to `name` (edit distance, then
/// alphabetical), for "did you mean" errors.
pub fn nearest_names(name: &str, n: usize) -> Vec<&'static str> {
    let wanted = name.to_ascii_uppercase();
    let mut scored: Vec<(usize, &'static str)> = MESSAGES
        .iter()
        .map(|m| (edit_distance(&wanted, m.name), m.name))
        .collect();
    scored.sort();
    scored.into_iter().take(n).map(|(_, name)| name).collect()
}

/// Levenshtein distance over bytes (names are ASCII).
fn edit_distance(a: &str, b: &str) -> usize {
    let (a, b) = (a.as_bytes(), b.as_bytes());
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.iter().enumerate() {
        let mut diagonal = row[0];
        row[0] = i + 1;
        for (j, cb) in b.iter().enumerate() {
            let substitute = diagonal + usize::from(ca != cb);
            diagonal = row[j + 1];
            row[j + 1] = substitute.min(row[j] + 1).min(diagonal + 1);
        }
    }
    row[b.len()]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nearest_names_find_a_typo() {
        assert_eq!(nearest_names("HEDING", 1), ["HEADING"]);
        assert_eq!(nearest_names("pid_setpont", 1), ["PID_SETPOINT"]);
        assert_eq!(edit_distance("", "ABC"), 3);
        assert_eq!(edit_distance("ABC", "ABC"), 0);
    }

    #[test]
    fn every_message_has_publishers_rate_and_summary() {
        for m in messages() {
            assert!(!m.publishers.is_empty(), "{}", m.name);
            assert!(!m.rate.is_empty(), "{}", m.name);
            assert!(!m.summary.is_empty(), "{}", m.name);
            assert_eq!(
                payload_type(m.codec.schema).map(|c| c.type_name),
                Some(m.codec.type_name)
            );
        }
    }
}
