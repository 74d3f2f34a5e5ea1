//! Message-name globs as an operator types them: a glob that can never
//! match a message name is an error saying why, and several globs are
//! merged into one stream of messages (each message once).

use anyhow::bail;
use oberon_client::{Comms, RawMessage, RecvError};
use oberon_protocol::glob::{glob_match, is_valid_glob};
use tokio::sync::mpsc;

/// Fails for a glob that is malformed or can never match a message name
/// (`[A-Z0-9_]{1,64}`), naming the reason and, for lower case, the fix.
pub fn check(glob: &str) -> anyhow::Result<()> {
    if !is_valid_glob(glob) {
        let bad: String = glob
            .chars()
            .filter(|c| !(c.is_ascii_alphanumeric() || matches!(c, '_' | '-' | '*' | '?')))
            .collect();
        if glob.is_empty() || glob.len() > 64 {
            bail!("name glob {glob:?}: a glob is 1 to 64 characters");
        }
        bail!(
            "name glob {glob:?}: {bad:?} cannot be in a glob (letters, digits, _, - and the wildcards * and ?)"
        );
    }
    if glob.bytes().any(|b| b.is_ascii_lowercase()) {
        bail!(
            "name glob {glob:?} can never match: message names are upper case ([A-Z0-9_]); did you mean {:?}?",
            glob.to_ascii_uppercase()
        );
    }
    if glob.contains('-') {
        bail!(
            "name glob {glob:?} can never match: message names have no '-' ([A-Z0-9_]); did you mean {:?}?",
            glob.replace('-', "_")
        );
    }
    Ok(())
}

/// Checks a source glob (process names are `[a-z0-9_-]`).
pub fn check_source(glob: &str) -> anyhow::Result<()> {
    if !is_valid_glob(glob) {
        bail!("source glob {glob:?}: a glob is 1 to 64 of letters, digits, _, -, * and ?");
    }
    if glob.bytes().any(|b| b.is_ascii_uppercase()) {
        bail!(
            "source glob {glob:?} can never match: process names are lower case; did you mean {:?}?",
            glob.to_ascii_lowercase()
        );
    }
    Ok(())
}

/// What [`subscribe`] yields.
pub type Item = Result<RawMessage, RecvError>;

/// Subscribes to every glob (from sources matching `from`) once they are
/// checked, and returns when every subscription is in place. A message
/// that several globs match comes once: from the first glob that does.
pub async fn subscribe(
    comms: &Comms,
    globs: &[String],
    from: &str,
) -> anyhow::Result<mpsc::UnboundedReceiver<Item>> {
    for g in globs {
        check(g)?;
    }
    check_source(from)?;
    let (tx, rx) = mpsc::unbounded_channel();
    for (k, glob) in globs.iter().enumerate() {
        let mut sub = comms.subscribe_raw(glob).from(from);
        sub.ready().await;
        let earlier: Vec<String> = globs[..k].to_vec();
        let tx = tx.clone();
        tokio::spawn(async move {
            while let Some(item) = sub.recv().await {
                if let Ok(m) = &item {
                    let name = m.header().name;
                    if earlier.iter().any(|g| glob_match(g, name)) {
                        continue;
                    }
                }
                if tx.send(item).is_err() {
                    return;
                }
            }
        });
    }
    Ok(rx)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn globs_that_cannot_match_say_why() {
        assert!(check("HEAD*").is_ok());
        let e = check("heading").expect_err("lower case").to_string();
        assert!(
            e.contains("never match") && e.contains("\"HEADING\""),
            "{e}"
        );
        let e = check("HEAD.ING").expect_err("a dot").to_string();
        assert!(e.contains("\".\" cannot be in a glob"), "{e}");
        assert!(check("PID-STATUS").is_err());
        assert!(check_source("Sampler").is_err());
        assert!(check_source("sam*").is_ok());
    }
}
