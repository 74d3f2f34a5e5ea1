//! FNV-1a hashing for the router's tables. The keys are short message and
//! process names and link ids that this process made or validated, so
//! SipHash's flood resistance buys nothing on the per-frame path; the hub
//! bounds the route cache instead (see `table.rs`).

use std::collections::HashMap;
use std::hash::{BuildHasherDefault, Hasher};

#[derive(Debug, Clone, Copy)]
pub struct Fnv1a(u64);

impl Default for Fnv1a {
    fn default() -> Fnv1a {
        Fnv1a(0xcbf2_9ce4_8422_2325)
    }
}

impl Hasher for Fnv1a {
    fn finish(&self) -> u64 {
        self.0
    }

    fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.0 ^= u64::from(b);
            self.0 = self.0.wrapping_mul(0x0000_0100_0000_01b3);
        }
    }

    fn write_u32(&mut self, n: u32) {
        // One multiply for a link id.
        self.0 = (self.0 ^ u64::from(n)).wrapping_mul(0x0000_0100_0000_01b3);
    }
}

pub type FastMap<K, V> = HashMap<K, V, BuildHasherDefault<Fnv1a>>;
