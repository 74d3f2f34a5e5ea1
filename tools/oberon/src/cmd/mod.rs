//! One module per subcommand.

pub use oberon_app::args as client_args;
pub mod connect_hint;
pub mod foxglove;
pub mod gpf;
pub mod hub;
pub mod launch;
pub mod log;
pub mod logger;
pub mod map;
pub mod msg;
pub mod msg_gen;
pub mod name_globs;
pub mod pid;
pub mod pipe;
pub mod play;
pub mod psd;
pub mod publish;
pub mod sampler;
pub mod sim;
pub mod sonar;
pub mod spy;
pub mod status;
pub mod topic;
pub mod vsi;

use std::path::PathBuf;

/// Reads a token file, trimming the trailing newline editors add.
pub fn read_token(path: Option<&PathBuf>) -> anyhow::Result<Option<String>> {
    oberon_app::args::read_token(path.map(PathBuf::as_path)).map_err(anyhow::Error::msg)
}

/// A process name unique to this invocation, such as `spy-4711`.
pub fn tool_name(prefix: &str) -> String {
    format!("{prefix}-{}", std::process::id())
}
