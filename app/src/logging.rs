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

/// As [`init`], but into `path` (created or appended): for the full-screen
/// views, where a line on stderr would land across the screen.
pub fn init_to_file(
    process: &str,
    path: &std::path::Path,
) -> std::io::Result<tracing::span::EnteredSpan> {
    let file = std::fs::OpenOptions::new()
        .create(true)
        .append(true)
        .open(path)
        .map_err(|e| {
            std::io::Error::new(
                e.kind(),
                format!("cannot open the log file {}: {e}", path.display()),
            )
        })?;
    let filter = EnvFilter::try_from_default_env().unwrap_or_else(|_| EnvFilter::new("info"));
    let _ = tracing_subscriber::fmt()
        .with_env_filter(filter)
        .with_writer(std::sync::Mutex::new(file))
        .with_target(false)
        .with_ansi(false)
        .try_init();
    Ok(tracing::info_span!("oberon", process = %process).entered())
}
