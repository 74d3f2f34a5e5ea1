//! What an OberonSuite log file looks like: the names every writer and
//! reader of this crate agree on.
//!
//! A log is an MCAP file (profile `oberon`):
//! - one channel per (message name, source, schema): topic = the message
//!   name, channel metadata `source` and `schema_id`;
//! - message encoding `oberon-bincode`; the message data is the *whole
//!   wire frame* exactly as the hub delivered it (length prefix, header,
//!   payload), so dest, the u64 seq, the stamp and the schema id survive
//!   and playback re-sends the very bytes;
//! - log time = the logger's receive time, publish time = the header
//!   stamp, MCAP sequence = the low 32 bits of the header seq (the full
//!   u64 is in the frame);
//! - a schema record per payload type: name = the payload type name
//!   (`Heading`...) or `unknown`, encoding `oberon-schema-id`, data = JSON
//!   `{"type_name":..,"schema_id":..}`;
//! - metadata `oberon.log` (writer version, hub, start time, process),
//!   `oberon.mission` (the mission file's path and text) and, when closed
//!   cleanly, `oberon.log.end` (counts, drops, sequence gaps, gaps and
//!   frames lost); one `oberon.gap` per time the logger lost its link
//!   (`crate::gap`);
//! - zstd-compressed chunks, message indexes, chunk indexes, statistics
//!   and a summary; a chunk ends at the chunk size or at each flush.

/// The MCAP message encoding of a logged frame.
pub const MESSAGE_ENCODING: &str = "oberon-bincode";
/// The MCAP schema encoding of our schema records.
pub const SCHEMA_ENCODING: &str = "oberon-schema-id";
/// The MCAP profile of our files.
pub const PROFILE: &str = "oberon";
/// Metadata record written when the file is opened.
pub const META_LOG: &str = "oberon.log";
/// Metadata record with the mission file.
pub const META_MISSION: &str = "oberon.mission";
/// Metadata record written when the file is closed cleanly.
pub const META_END: &str = "oberon.log.end";
/// Metadata record of a gap: the logger lost its link and frames with it
/// (`crate::gap`).
pub const META_GAP: &str = "oberon.gap";
/// Source of the hub's own messages: never replayed (the live hub makes
/// its own, and refuses anyone sending as `commhub`).
pub const HUB_SOURCE: &str = "commhub";
/// The version of this crate, written into every log.
pub const WRITER_VERSION: &str = env!("CARGO_PKG_VERSION");
/// The version of the mcap crate that writes the container.
pub const MCAP_VERSION: &str = mcap::VERSION;

/// `2026-12-14T19:27:19.123Z` for `ns` since the UNIX epoch.
pub fn rfc3339(ns: u64) -> String {
    let (y, mo, d, h, mi, s) = civil(ns / 1_000_000_000);
    let ms = (ns / 1_000_000) % 1000;
    format!("{y:04}-{mo:02}-{d:02}T{h:02}:{mi:02}:{s:02}.{ms:03}Z")
}

/// `20261214T192719Z`, for file names.
pub fn compact_time(ns: u64) -> String {
    let (y, mo, d, h, mi, s) = civil(ns / 1_000_000_000);
    format!("{y:04}{mo:02}{d:02}T{h:02}{mi:02}{s:02}Z")
}

/// UTC calendar fields of a UNIX time (Howard Hinnant's days-to-civil).
fn civil(secs: u64) -> (i64, u32, u32, u32, u32, u32) {
    let days = (secs / 86_400) as i64;
    let rem = secs % 86_400;
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = (doy - (153 * mp + 2) / 5 + 1) as u32;
    let m = if mp < 10 { mp + 3 } else { mp - 9 } as u32;
    let y = yoe + era * 400 + i64::from(m <= 2);
    (
        y,
        m,
        d,
        (rem / 3600) as u32,
        ((rem % 3600) / 60) as u32,
        (rem % 60) as u32,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn civil_dates() {
        assert_eq!(rfc3339(0), "1970-01-01T00:00:00.000Z");
        // 2000-03-01 (after a leap day), 951868800 s.
        assert_eq!(rfc3339(951_868_800_000_000_000), "2000-03-01T00:00:00.000Z");
        assert_eq!(compact_time(1_797_276_439_000_000_000), "20261214T192719Z");
    }
}
