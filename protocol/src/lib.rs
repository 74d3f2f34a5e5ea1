//! oberon-protocol: the OberonSuite wire format.
//!
//! It holds the header, the frame codec (the only code that names the
//! encoding), the handshake and control frames, name and source globs,
//! typed topics with schema ids, the zenoh key scheme, the payload of
//! every message in docs/design.md's table, and unit-suffixed quantities.
//! It must not do I/O or depend on a runtime or a transport (no tokio, no
//! zenoh): file tools, fuzzers and other-language generators depend on it
//! alone. The client is `oberon-client`; routing belongs to `oberon-hub`.

pub mod catalogue;
pub mod codec;
pub mod control;
pub mod frame;
pub mod glob;
pub mod handshake;
pub mod header;
mod header_codec;
pub mod header_memo;
pub mod names;
pub mod payloads;
pub mod topic;
pub mod units;
pub mod upgrade;
pub mod zenoh_keys;

pub use control::{Control, Hello, HelloReply, Overflow, RefuseReason, PROTOCOL_VERSION};
pub use frame::{Frame, FrameError, DEFAULT_MAX_FRAME};
pub use header::{now_ns, Header, HeaderRef};
pub use topic::{schema_id, Payload, Topic};
