//! Name and source globs: `*` matches any run of characters, `?` any one.
//! Matching allocates nothing; it is on the hub's per-frame path.

/// True when `text` matches `pattern`.
pub fn glob_match(pattern: &str, text: &str) -> bool {
    let p = pattern.as_bytes();
    let t = text.as_bytes();
    if p == b"*" {
        return true;
    }
    // Iterative matcher with single-star backtracking: linear in practice.
    let (mut pi, mut ti) = (0usize, 0usize);
    let mut star: Option<(usize, usize)> = None;
    while ti < t.len() {
        if pi < p.len() && (p[pi] == b'?' || p[pi] == t[ti]) {
            pi += 1;
            ti += 1;
        } else if pi < p.len() && p[pi] == b'*' {
            star = Some((pi, ti));
            pi += 1;
        } else if let Some((sp, st)) = star {
            pi = sp + 1;
            ti = st + 1;
            star = Some((sp, st + 1));
        } else {
            return false;
        }
    }
    while pi < p.len() && p[pi] == b'*' {
        pi += 1;
    }
    pi == p.len()
}

/// A glob is valid when it is 1..=64 characters of a name plus `*` and `?`.
pub fn is_valid_glob(pattern: &str) -> bool {
    !pattern.is_empty()
        && pattern.len() <= 64
        && pattern
            .bytes()
            .all(|b| b.is_ascii_alphanumeric() || matches!(b, b'_' | b'-' | b'*' | b'?'))
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn examples() {
        assert!(glob_match("*", ""));
        assert!(glob_match("HEAD*", "HEADING"));
        assert!(glob_match("*ING", "HEADING"));
        assert!(glob_match("H?AD*G", "HEADING"));
        assert!(glob_match("HUB_*_JOINED", "HUB_PROCESS_JOINED"));
        assert!(!glob_match("HEAD", "HEADING"));
        assert!(!glob_match("*X", "HEADING"));
        assert!(glob_match("sampler", "sampler"));
        assert!(!glob_match("sampler", "sonar"));
        assert!(glob_match("s*r", "sonar"));
        assert!(glob_match("a*b*c", "axxbyyc"));
        assert!(!glob_match("a*b*c", "axxbyy"));
    }

    proptest! {
        #[test]
        fn literal_matches_itself(s in "[A-Z_]{1,20}") {
            prop_assert!(glob_match(&s, &s));
            let prefix = format!("{}*", &s[..s.len() / 2]);
            prop_assert!(glob_match(&prefix, &s));
        }
    }
}
