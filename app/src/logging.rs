//! One tracing set-up for every process: stderr, `RUST_LOG` honoured, and
//! the process name on every line.

use std::io::IsTerminal;

use tracing_subscriber::EnvFilter;

/// Installs the subscriber; returns a guard that keeps the process span
/// entered (every process runs on one thread, so the span covers it all).
pub fn init(process: &str) -> tracing::span::EnteredSpan {
    let filter = EnvFilter::try_from_default_env().unwrap_or_else(|_| EnvFilter::new("info"));
    let _ = tracing_subscriber::fmt()
        .with_env_filter(filter)
        .with_writer(std::io::stderr)
        .with_target(false)
        .with_ansi(std::io::stderr().is_terminal())
        .try_init();
    tracing::info_span!("oberon", process = %process).entered()
}
