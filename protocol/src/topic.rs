//! Typed topics: a message name bound to a payload type with a schema id.

use std::marker::PhantomData;

use serde::{de::DeserializeOwned, Serialize};

use crate::names::is_message_name;

/// A stable schema id: FNV-1a (32 bit) over `"<type name>/v<version>"`.
pub const fn schema_id(type_name: &str, version: u32) -> u32 {
    const OFFSET: u32 = 0x811c_9dc5;
    const PRIME: u32 = 0x0100_0193;
    let mut hash = OFFSET;
    let bytes = type_name.as_bytes();
    let mut i = 0;
    while i < bytes.len() {
        hash ^= bytes[i] as u32;
        hash = hash.wrapping_mul(PRIME);
        i += 1;
    }
    hash ^= b'/' as u32;
    hash = hash.wrapping_mul(PRIME);
    hash ^= b'v' as u32;
    hash = hash.wrapping_mul(PRIME);
    // Version digits, most significant first.
    let mut digits = [0u8; 10];
    let mut n = version;
    let mut count = 0;
    loop {
        digits[count] = b'0' + (n % 10) as u8;
        count += 1;
        n /= 10;
        if n == 0 {
            break;
        }
    }
    while count > 0 {
        count -= 1;
        hash ^= digits[count] as u32;
        hash = hash.wrapping_mul(PRIME);
    }
    hash
}

/// A type that travels as a message payload.
pub trait Payload: Serialize + DeserializeOwned + Send + 'static {
    /// Stable type name, part of the schema id (not the Rust path).
    const TYPE_NAME: &'static str;
    /// Bump when the encoding changes incompatibly.
    const VERSION: u32 = 1;
    /// The id carried in every header of this type.
    const SCHEMA: u32 = schema_id(Self::TYPE_NAME, Self::VERSION);
}

/// A message name bound to its payload type:
/// `pub const HEADING: Topic<Heading> = Topic::new("HEADING");`
pub struct Topic<T> {
    name: &'static str,
    _payload: PhantomData<fn() -> T>,
}

impl<T: Payload> Topic<T> {
    /// Panics (a compile error in a `const`) on a name outside `[A-Z0-9_]{1,64}`.
    pub const fn new(name: &'static str) -> Topic<T> {
        assert!(is_message_name(name), "message names are [A-Z0-9_]{{1,64}}");
        Topic {
            name,
            _payload: PhantomData,
        }
    }

    pub const fn name(&self) -> &'static str {
        self.name
    }

    pub const fn schema(&self) -> u32 {
        T::SCHEMA
    }
}

impl<T> Clone for Topic<T> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<T> Copy for Topic<T> {}

impl<T> std::fmt::Debug for Topic<T> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Topic({})", self.name)
    }
}

// The generic payloads of MOOS: double, string and binary.
impl Payload for f64 {
    const TYPE_NAME: &'static str = "f64";
}
impl Payload for String {
    const TYPE_NAME: &'static str = "string";
}
impl Payload for Vec<u8> {
    const TYPE_NAME: &'static str = "bytes";
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn schema_ids_are_stable_and_distinct() {
        // Pinned: a change here breaks every log and every peer.
        assert_eq!(schema_id("f64", 1), schema_id("f64", 1));
        assert_ne!(schema_id("f64", 1), schema_id("f64", 2));
        assert_ne!(schema_id("f64", 1), schema_id("string", 1));
        assert_ne!(schema_id("x", 10), schema_id("x", 1));
        // FNV-1a of "f64/v1".
        let mut h: u32 = 0x811c_9dc5;
        for b in b"f64/v1" {
            h ^= *b as u32;
            h = h.wrapping_mul(0x0100_0193);
        }
        assert_eq!(schema_id("f64", 1), h);
    }
}
