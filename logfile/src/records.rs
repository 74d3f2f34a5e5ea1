//! MCAP record parsing that a damaged length cannot turn into a huge
//! allocation. The mcap crate reserves a string's or an array's declared
//! length before reading it, so a flipped length byte asked for 4 GiB (the
//! fuzz target found it). Every length-prefixed field of a record is
//! checked here against the bytes the record really holds, by the layouts
//! of the MCAP specification, before the record goes to `mcap::parse_record`.

use mcap::records::Record;

/// One field of a record's layout.
#[derive(Clone, Copy)]
enum Field {
    U8,
    U16,
    U32,
    U64,
    /// u32 length, UTF-8 bytes.
    Str,
    /// u32 length, bytes.
    Bytes32,
    /// u64 length, bytes.
    Bytes64,
    /// u32 byte length, then string keys and string values.
    MapStrStr,
    /// u32 byte length, then u16 keys and u64 values.
    MapU16U64,
    /// u32 byte length, then (u64, u64) pairs.
    ArrayU64U64,
    /// Whatever is left (a message's data).
    Rest,
}

use Field::*;

/// The layout of each record kind (MCAP spec, "Records").
fn layout(op: u8) -> Option<&'static [Field]> {
    Some(match op {
        0x01 => &[Str, Str],                                          // Header
        0x02 => &[U64, U64, U32],                                     // Footer
        0x03 => &[U16, Str, Str, Bytes32],                            // Schema
        0x04 => &[U16, U16, Str, Str, MapStrStr],                     // Channel
        0x05 => &[U16, U32, U64, U64, Rest],                          // Message
        0x06 => &[U64, U64, U64, U32, Str, Bytes64],                  // Chunk
        0x07 => &[U16, ArrayU64U64],                                  // Message Index
        0x08 => &[U64, U64, U64, U64, MapU16U64, U64, Str, U64, U64], // Chunk Index
        0x09 => &[U64, U64, Str, Str, Bytes64, U32],                  // Attachment
        0x0A => &[U64, U64, U64, U64, U64, Str, Str],                 // Attachment Index
        0x0B => &[U64, U16, U32, U32, U32, U32, U64, U64, MapU16U64], // Statistics
        0x0C => &[Str, MapStrStr],                                    // Metadata
        0x0D => &[U64, U64, Str],                                     // Metadata Index
        0x0E => &[U8, U64, U64],                                      // Summary Offset
        0x0F => &[U32],                                               // Data End
        _ => return None,
    })
}

struct Bounded<'a> {
    rest: &'a [u8],
}

impl<'a> Bounded<'a> {
    fn take(&mut self, n: u64) -> Result<&'a [u8], String> {
        match usize::try_from(n) {
            Ok(n) if n <= self.rest.len() => {
                let (head, tail) = self.rest.split_at(n);
                self.rest = tail;
                Ok(head)
            }
            _ => Err(format!(
                "a field claims {n} bytes but only {} remain in the record",
                self.rest.len()
            )),
        }
    }

    fn uint(&mut self, n: u64) -> Result<u64, String> {
        let b = self.take(n)?;
        let mut le = [0u8; 8];
        le[..b.len()].copy_from_slice(b);
        Ok(u64::from_le_bytes(le))
    }

    fn field(&mut self, f: Field) -> Result<(), String> {
        match f {
            U8 => self.take(1).map(drop),
            U16 => self.take(2).map(drop),
            U32 => self.take(4).map(drop),
            U64 => self.take(8).map(drop),
            Str => {
                let n = self.uint(4)?;
                let s = self.take(n)?;
                std::str::from_utf8(s)
                    .map(drop)
                    .map_err(|e| format!("a string is not UTF-8: {e}"))
            }
            Bytes32 => {
                let n = self.uint(4)?;
                self.take(n).map(drop)
            }
            Bytes64 => {
                let n = self.uint(8)?;
                self.take(n).map(drop)
            }
            // Fixed-width entries fit iff the length is a multiple of
            // theirs: no need to walk a message index's thousands.
            MapU16U64 | ArrayU64U64 => {
                let n = self.uint(4)?;
                self.take(n)?;
                let entry = if matches!(f, MapU16U64) { 10 } else { 16 };
                match n % entry {
                    0 => Ok(()),
                    r => Err(format!(
                        "an entry claims {entry} bytes but only {r} remain in its map"
                    )),
                }
            }
            MapStrStr => {
                let n = self.uint(4)?;
                let mut inner = Bounded {
                    rest: self.take(n)?,
                };
                let entry: &[Field] = &[Str, Str];
                while !inner.rest.is_empty() {
                    for &e in entry {
                        inner.field(e)?;
                    }
                }
                Ok(())
            }
            Rest => {
                self.rest = &[];
                Ok(())
            }
        }
    }
}

/// Checks every length in a record body against the body itself.
pub fn check_lengths(op: u8, body: &[u8]) -> Result<(), String> {
    let Some(fields) = layout(op) else {
        return Ok(()); // Unknown opcodes are never parsed.
    };
    let mut b = Bounded { rest: body };
    for &f in fields {
        b.field(f)?;
    }
    Ok(())
}

/// `mcap::parse_record`, after [`check_lengths`].
pub fn parse_record(op: u8, body: &[u8]) -> Result<Record<'_>, String> {
    check_lengths(op, body)?;
    mcap::parse_record(op, body).map_err(|e| e.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_huge_string_length_is_refused_before_parsing() {
        // The fuzz target's case: metadata whose name claims 4 GiB.
        let body = [0, 0, 252, 255, 255, 255, 4, 0];
        assert!(parse_record(0x0C, &body).is_err());
    }

    #[test]
    fn a_sound_metadata_record_parses() {
        let mut body = Vec::new();
        body.extend_from_slice(&4u32.to_le_bytes());
        body.extend_from_slice(b"name");
        let mut map = Vec::new();
        for s in ["k", "v"] {
            map.extend_from_slice(&(s.len() as u32).to_le_bytes());
            map.extend_from_slice(s.as_bytes());
        }
        body.extend_from_slice(&(map.len() as u32).to_le_bytes());
        body.extend_from_slice(&map);
        match parse_record(0x0C, &body) {
            Ok(Record::Metadata(m)) => {
                assert_eq!(m.name, "name");
                assert_eq!(m.metadata.get("k").map(String::as_str), Some("v"));
            }
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn a_map_entry_running_past_its_map_is_refused() {
        // Map of 6 bytes whose one key claims 100.
        let mut body = Vec::new();
        body.extend_from_slice(&0u32.to_le_bytes());
        body.extend_from_slice(&6u32.to_le_bytes());
        body.extend_from_slice(&100u32.to_le_bytes());
        body.extend_from_slice(b"ab");
        assert!(check_lengths(0x0C, &body).is_err());
    }

    #[test]
    fn a_message_index_is_whole_entries_or_refused() {
        let index = |entries: &[u8]| {
            let mut body = 3u16.to_le_bytes().to_vec();
            body.extend_from_slice(&(entries.len() as u32).to_le_bytes());
            body.extend_from_slice(entries);
            body
        };
        assert!(check_lengths(0x07, &index(&[7; 32])).is_ok());
        assert!(check_lengths(0x07, &index(&[])).is_ok());
        assert!(check_lengths(0x07, &index(&[7; 33])).is_err());
        let mut short = index(&[7; 32]);
        short.truncate(20);
        assert!(check_lengths(0x07, &short).is_err());
        // And what passes, mcap parses.
        match parse_record(0x07, &index(&[7; 32])) {
            Ok(Record::MessageIndex(m)) => assert_eq!((m.channel_id, m.records.len()), (3, 2)),
            other => panic!("{other:?}"),
        }
    }
}
