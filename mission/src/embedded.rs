//! The mission compiled into the binary. A file of its own so that the
//! processes that fall back to it (`oberon gpf`) and the mission parser
//! (which checks their sections) do not import each other.

/// The default mission: the thesis's pool trial.
pub const POOL_TRIAL: &str = include_str!("../../missions/pool-trial.toml");
