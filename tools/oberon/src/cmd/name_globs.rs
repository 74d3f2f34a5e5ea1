//! Message-name globs as an operator types them: a glob that can never
//! match a message name is an error saying why, and several globs are
//! merged into one stream of messages (each message once). The live
//! commands take them as the log tools do: `--only`, `--exclude`, `--from`.

use anyhow::bail;
use clap::Args;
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

/// The name and source filters of a live command, spelt as the log tools
/// spell them.
#[derive(Debug, Clone, Default, Args)]
pub struct LiveFilters {
    /// Only message names matching this glob (repeatable; the same as a
    /// positional NAME_GLOB where the command takes one).
    #[arg(long, value_name = "NAME_GLOB")]
    pub only: Vec<String>,
    /// Leave out message names matching this glob (repeatable).
    #[arg(long, value_name = "NAME_GLOB")]
    pub exclude: Vec<String>,
    /// Only messages from sources matching this glob (repeatable; default:
    /// every source).
    #[arg(long, value_name = "SOURCE_GLOB")]
    pub from: Vec<String>,
}

impl LiveFilters {
    /// The name globs: `positional` and `--only`, or `*` with neither.
    pub fn names(&self, positional: &[String]) -> Vec<String> {
        let names: Vec<String> = positional.iter().chain(&self.only).cloned().collect();
        if names.is_empty() {
            vec!["*".to_owned()]
        } else {
            names
        }
    }

    /// Checks every glob, naming the bad one and why.
    pub fn check(&self, positional: &[String]) -> anyhow::Result<()> {
        for g in self.names(positional).iter().chain(&self.exclude) {
            check(g)?;
        }
        for g in &self.from {
            check_source(g)?;
        }
        Ok(())
    }

    fn sources(&self) -> Vec<String> {
        if self.from.is_empty() {
            vec!["*".to_owned()]
        } else {
            self.from.clone()
        }
    }
}

/// What [`subscribe`] yields.
pub type Item = Result<RawMessage, RecvError>;

/// Subscribes to every name glob of `positional` and `filters` from every
/// source glob, once they are checked, and returns when every subscription
/// is in place. A message that several pairs match comes once: from the
/// first pair that does; one `--exclude` matches is left out.
pub async fn subscribe(
    comms: &Comms,
    positional: &[String],
    filters: &LiveFilters,
) -> anyhow::Result<mpsc::UnboundedReceiver<Item>> {
    filters.check(positional)?;
    let pairs: Vec<(String, String)> = filters
        .names(positional)
        .into_iter()
        .flat_map(|n| filters.sources().into_iter().map(move |s| (n.clone(), s)))
        .collect();
    let (tx, rx) = mpsc::unbounded_channel();
    for (k, (glob, from)) in pairs.iter().enumerate() {
        let mut sub = comms.subscribe_raw(glob).from(from);
        sub.ready().await;
        let earlier = pairs[..k].to_vec();
        let exclude = filters.exclude.clone();
        let tx = tx.clone();
        tokio::spawn(async move {
            while let Some(item) = sub.recv().await {
                if let Ok(m) = &item {
                    let h = m.header();
                    let seen = |(n, s): &(String, String)| {
                        glob_match(n, h.name) && glob_match(s, h.source)
                    };
                    if earlier.iter().any(seen) || exclude.iter().any(|g| glob_match(g, h.name)) {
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
