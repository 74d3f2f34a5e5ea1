//! Mission files as the launcher reads them: a whole mission text parsed
//! and checked (every section, every `--set KEY=VALUE` override), errors
//! naming file:line:col and key. A library of its own so that the `oberon`
//! binary and the fuzz target (fuzz/fuzz_targets/mission.rs) run the same
//! code. It reads no file but the mission itself (certificate and key files
//! are read on request, by `check_files`), starts nothing, and never
//! depends on the `oberon` binary: the launcher uses it, not the reverse.

pub mod embedded;
pub mod gpf;
pub mod link_tls;
pub mod machine;
pub mod mission;
pub mod overrides;
pub mod process_spec;

pub use mission::{load, load_with, parse, parse_with, Mission, MissionError, Origin};
