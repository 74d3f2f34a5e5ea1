//! A bad mission file: which file, line, column and key, and what is wrong.

use std::fmt;

/// A bad mission file: where and what.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct MissionError {
    pub file: String,
    pub line: Option<u32>,
    pub column: Option<u32>,
    pub key: Option<String>,
    /// The `--set KEY` that wrote the bad value, when one did.
    pub set: Option<String>,
    pub message: String,
}

impl MissionError {
    /// An error about the whole file (unreadable, not TOML).
    pub fn file(file: impl Into<String>, message: impl Into<String>) -> MissionError {
        MissionError {
            file: file.into(),
            line: None,
            column: None,
            key: None,
            set: None,
            message: message.into(),
        }
    }
}

impl fmt::Display for MissionError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.file)?;
        if let Some(l) = self.line {
            write!(f, ":{l}")?;
            if let Some(c) = self.column {
                write!(f, ":{c}")?;
            }
        }
        write!(f, ": ")?;
        match (&self.set, &self.key) {
            (Some(set), Some(k)) if k != set => write!(f, "--set {set}: key `{k}`: ")?,
            (Some(set), _) => write!(f, "--set {set}: ")?,
            (None, Some(k)) => write!(f, "key `{k}`: ")?,
            (None, None) => {}
        }
        write!(f, "{}", self.message)
    }
}

impl std::error::Error for MissionError {}

/// 1-based line and column, as an error carries them.
pub fn lines(text: &str, offset: usize) -> (u32, u32) {
    let (l, c) = super::locate::line_col(text, offset);
    let cap = |n: usize| u32::try_from(n).unwrap_or(u32::MAX);
    (cap(l), cap(c))
}

/// "unknown field `x`, expected ..." names the key even without a span.
pub fn unknown_field(message: &str) -> Option<String> {
    let rest = message.split("unknown field `").nth(1)?;
    Some(rest.split('`').next()?.to_owned())
}
