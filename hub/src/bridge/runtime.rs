//! The layout of zenoh's own threads in a bridged hub.
//!
//! zenoh 1.10 runs five tokio runtimes (`zenoh-runtime`: app, acc, tx, rx
//! with two workers, net). A link's socket is registered with the reactor
//! of the runtime that opened it (acc or net) while its reader runs on rx,
//! so each arriving batch woke one thread to wake another, and rx's two
//! workers woke each other. Handing acc and net over to a one-worker rx
//! removes those hops: on this 2-core machine wake-ups per bridged round
//! trip fell from 14.5 to 9.9, the p50 13 % and the CPU per message 18 %
//! (docs/performance.md, "The zenoh bridge's speed", round 3).

/// `ZENOH_RUNTIME` (zenoh's RON syntax) for a bridged hub.
pub const LAYOUT: &str = "(rx: (worker_threads: 1), acc: (handover: rx), net: (handover: rx))";

/// zenoh's environment variable for its runtimes.
pub const VAR: &str = "ZENOH_RUNTIME";

/// Sets `ZENOH_RUNTIME` to [`LAYOUT`] unless the user set it (theirs wins).
/// zenoh reads it once, when its first runtime starts: call this before
/// any zenoh use and while the process has a single thread (changing the
/// environment races with other threads reading it).
pub fn use_hub_layout() -> bool {
    if std::env::var_os(VAR).is_some() {
        return false;
    }
    std::env::set_var(VAR, LAYOUT);
    true
}
