//! One module per subcommand.

pub mod client_args;
pub mod foxglove;
pub mod gpf;
pub mod hub;
pub mod launch;
pub mod log;
pub mod logger;
pub mod map;
pub mod msg;
pub mod pid;
pub mod play;
pub mod psd;
pub mod publish;
pub mod sampler;
pub mod sim;
pub mod sonar;
pub mod spy;
pub mod status;
pub mod vsi;

use std::path::PathBuf;

use anyhow::Context;

/// Reads a token file, trimming the trailing newline editors add.
pub fn read_token(path: Option<&PathBuf>) -> anyhow::Result<Option<String>> {
    let Some(path) = path else {
        return Ok(None);
    };
    let text = std::fs::read_to_string(path)
        .with_context(|| format!("cannot read token file {}", path.display()))?;
    let token = text.trim().to_owned();
    anyhow::ensure!(!token.is_empty(), "token file {} is empty", path.display());
    Ok(Some(token))
}

/// A process name unique to this invocation, such as `spy-4711`.
pub fn tool_name(prefix: &str) -> String {
    format!("{prefix}-{}", std::process::id())
}
