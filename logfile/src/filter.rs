//! Which messages a tool or playback takes: name globs to keep (`--only`),
//! name globs to drop (`--exclude`), source globs to keep (`--from`).

use oberon_protocol::glob::{glob_match, is_valid_glob};

use crate::LogError;

#[derive(Debug, Clone, Default)]
pub struct Selection {
    pub only: Vec<String>,
    pub exclude: Vec<String>,
    pub from: Vec<String>,
}

impl Selection {
    /// Checks every glob; an empty list means "all" (or "none" to exclude).
    pub fn new(
        only: Vec<String>,
        exclude: Vec<String>,
        from: Vec<String>,
    ) -> Result<Self, LogError> {
        for g in only.iter().chain(&exclude).chain(&from) {
            if !is_valid_glob(g) {
                return Err(LogError::BadGlob { glob: g.clone() });
            }
        }
        Ok(Selection {
            only,
            exclude,
            from,
        })
    }

    pub fn matches(&self, name: &str, source: &str) -> bool {
        (self.only.is_empty() || self.only.iter().any(|g| glob_match(g, name)))
            && !self.exclude.iter().any(|g| glob_match(g, name))
            && (self.from.is_empty() || self.from.iter().any(|g| glob_match(g, source)))
    }
}
