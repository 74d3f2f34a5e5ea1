//! The zenoh key expressions of OberonSuite (DESIGN.md; issue 7):
//!
//! ```text
//! oberon/<domain>/msg/<NAME>/<source>          broadcast
//! oberon/<domain>/to/<dest>/<NAME>/<source>    point to point
//! oberon/<domain>/alive/<process>              liveliness token of a process
//! ```
//! The sample payload is the frame exactly as on TCP (length prefix
//! included), so any zenoh program can read and write it.

/// The key a frame is published under.
pub fn message_key(domain: &str, name: &str, source: &str, dest: Option<&str>) -> String {
    match dest {
        None => format!("oberon/{domain}/msg/{name}/{source}"),
        Some(dest) => format!("oberon/{domain}/to/{dest}/{name}/{source}"),
    }
}

/// Everything of a domain's messages, for a bridge.
pub fn all_messages(domain: &str) -> String {
    format!("oberon/{domain}/**")
}

pub fn alive_key(domain: &str, process: &str) -> String {
    format!("oberon/{domain}/alive/{process}")
}

pub fn all_alive(domain: &str) -> String {
    format!("oberon/{domain}/alive/*")
}

/// The process named by a liveliness key of this domain.
pub fn alive_process<'a>(domain: &str, key: &'a str) -> Option<&'a str> {
    key.strip_prefix("oberon/")?
        .strip_prefix(domain)?
        .strip_prefix("/alive/")
        .filter(|p| oberon_protocol::names::is_process_name(p))
}

/// A domain is one key chunk: no `/`, no wildcards.
pub fn is_valid_domain(domain: &str) -> bool {
    !domain.is_empty()
        && domain.len() <= 64
        && domain
            .bytes()
            .all(|b| b.is_ascii_alphanumeric() || b == b'_' || b == b'-')
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keys_follow_the_documented_scheme() {
        assert_eq!(
            message_key("pool", "HEADING", "sampler", None),
            "oberon/pool/msg/HEADING/sampler"
        );
        assert_eq!(
            message_key("pool", "VSI_QUERY", "pid", Some("vsi")),
            "oberon/pool/to/vsi/VSI_QUERY/pid"
        );
        assert_eq!(
            alive_process("pool", &alive_key("pool", "sonar")),
            Some("sonar")
        );
        assert_eq!(alive_process("pool", "oberon/other/alive/sonar"), None);
        assert_eq!(alive_process("pool", "oberon/pool/alive/Bad Name"), None);
        assert!(is_valid_domain("pool-trial"));
        assert!(!is_valid_domain("a/b") && !is_valid_domain("*") && !is_valid_domain(""));
    }
}
