//! The zenoh key expressions of OberonSuite (docs/wire-protocol.md, "Zenoh"):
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
    let mut key = String::new();
    write_message_key(&mut key, domain, name, source, dest);
    key
}

/// `message_key` into `out` (cleared first): a sender that reuses one
/// buffer allocates nothing per frame.
pub fn write_message_key(
    out: &mut String,
    domain: &str,
    name: &str,
    source: &str,
    dest: Option<&str>,
) {
    out.clear();
    out.push_str("oberon/");
    out.push_str(domain);
    match dest {
        None => out.push_str("/msg/"),
        Some(dest) => {
            out.push_str("/to/");
            out.push_str(dest);
            out.push('/');
        }
    }
    out.push_str(name);
    out.push('/');
    out.push_str(source);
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
        .filter(|p| crate::names::is_process_name(p))
}

/// The key expression a subscription's globs select: a whole-chunk `*`
/// stays `*`; a partial glob becomes zenoh's `$*` (and `?` too, which zenoh
/// lacks: the client then filters by the glob itself).
pub fn glob_to_chunk(glob: &str) -> String {
    if glob == "*" || !glob.contains(['*', '?']) {
        return glob.to_owned();
    }
    let mut out = String::new();
    for c in glob.chars() {
        if c == '*' || c == '?' {
            if !out.ends_with("$*") {
                out.push_str("$*");
            }
        } else {
            out.push(c);
        }
    }
    out
}

/// The key expression of a broadcast subscription.
pub fn subscription_key(domain: &str, name_glob: &str, source_glob: &str) -> String {
    format!(
        "oberon/{domain}/msg/{}/{}",
        glob_to_chunk(name_glob),
        glob_to_chunk(source_glob)
    )
}

/// Everything addressed to one process.
pub fn direct_key(domain: &str, process: &str) -> String {
    format!("oberon/{domain}/to/{process}/**")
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
        assert_eq!(glob_to_chunk("*"), "*");
        assert_eq!(glob_to_chunk("HEAD*"), "HEAD$*");
        assert_eq!(glob_to_chunk("H?AD**"), "H$*AD$*");
        assert_eq!(
            subscription_key("d", "HEADING", "s*"),
            "oberon/d/msg/HEADING/s$*"
        );
        assert!(!is_valid_domain("a/b") && !is_valid_domain("*") && !is_valid_domain(""));
    }
}
