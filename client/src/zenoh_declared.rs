//! Received zenoh keys declared on the receiving session, so that zenoh's
//! router caches their data route: for a key it holds no declared resource
//! for, zenoh 1.10 (`get_data_route`) matches every sample against the
//! whole key tree again. Used by the hub's bridge and by `Comms` over zenoh.

use std::collections::HashMap;

use zenoh::key_expr::KeyExpr;

/// Keys kept at most; past this the set starts again (names and sources are
/// few in practice; this bounds a pathological sender).
const KEPT: usize = 4096;

/// The keys this session has declared, by name.
#[derive(Debug, Default)]
pub struct DeclaredKeys {
    by_key: HashMap<String, KeyExpr<'static>>,
    /// The key seen last: a run of samples on one key is checked with a
    /// compare instead of a hash (SipHash here was 1.6 % of a bridged hub).
    last: String,
}

impl DeclaredKeys {
    /// Declares `key` on `session` the first time it is seen.
    pub async fn declare(&mut self, session: &zenoh::Session, key: &KeyExpr<'_>) {
        if self.last == key.as_str() {
            return;
        }
        if !self.by_key.contains_key(key.as_str()) {
            if self.by_key.len() >= KEPT {
                self.by_key.clear();
            }
            match session.declare_keyexpr(key.clone().into_owned()).await {
                Ok(declared) => {
                    self.by_key.insert(key.as_str().to_owned(), declared);
                }
                // Only the route cache is lost: the sample itself is routed anyway.
                Err(e) => {
                    tracing::debug!("zenoh: cannot declare {key}: {e}");
                    return;
                }
            }
        }
        self.last.clear();
        self.last.push_str(key.as_str());
    }
}
