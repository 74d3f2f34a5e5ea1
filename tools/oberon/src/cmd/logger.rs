//! `oberon logger`: the DataLogger process, on the App framework.

use std::path::PathBuf;
use std::time::Duration;

use anyhow::Context;
use clap::Args;
use oberon_app::Setup;
use oberon_logfile::Compression;
use oberon_logger::logger::{self, Logger, LoggerSettings};

use super::launch::VehicleArgs;

#[derive(Debug, Args)]
pub struct LoggerArgs {
    /// The hub, the name (`logger`) and the mission, stored in the log's
    /// metadata.
    #[command(flatten)]
    pub common: VehicleArgs,
    /// Directory for the log files (one per run, named by start time).
    #[arg(long, default_value = "logs")]
    pub log_dir: PathBuf,
    /// Seconds between flushes: a SIGKILL loses at most this much.
    #[arg(long, default_value_t = 1.0)]
    pub flush_interval: f64,
    /// Start a new file after this size (e.g. 500M, 2G).
    #[arg(long, value_parser = parse_size)]
    pub rotate_size: Option<u64>,
    /// Start a new file after this many seconds.
    #[arg(long)]
    pub rotate_after: Option<f64>,
    /// Uncompressed bytes per chunk (e.g. 1M).
    #[arg(long, value_parser = parse_size, default_value = "1M")]
    pub chunk_size: u64,
    /// Chunk compression: zstd (smallest files), lz4 (faster to write), or
    /// none (largest files).
    #[arg(long, default_value = "zstd", value_parser = ["zstd", "lz4", "none"])]
    pub compression: String,
    /// Seconds the hub may hear nothing from the logger before it closes
    /// the link and discards the logger's queue: a shorter stall (SIGSTOP,
    /// a slow disk) loses nothing. The hub caps it (its
    /// --max-ping-timeout, 120 s by default); at least 2.
    #[arg(long, default_value_t = logger::DEFAULT_PING_TIMEOUT.as_secs_f64())]
    pub ping_timeout: f64,
    /// zstd level (1 fastest ... 19; 0 = zstd's default, 3).
    #[arg(long, default_value_t = 0, value_parser = clap::value_parser!(u32).range(0..=19))]
    pub zstd_level: u32,
}

/// `123`, `64k`, `500M`, `2G` (powers of 1024).
pub fn parse_size(s: &str) -> Result<u64, String> {
    let s = s.trim();
    let (num, mul) = match s.chars().last().map(|c| c.to_ascii_uppercase()) {
        Some('K') => (&s[..s.len() - 1], 1u64 << 10),
        Some('M') => (&s[..s.len() - 1], 1 << 20),
        Some('G') => (&s[..s.len() - 1], 1 << 30),
        _ => (s, 1),
    };
    let n: f64 = num
        .parse()
        .map_err(|_| format!("{s:?} is not a size such as 500M"))?;
    if !(n.is_finite() && n > 0.0) {
        return Err(format!("{s:?} must be positive"));
    }
    Ok((n * mul as f64) as u64)
}

fn seconds(what: &str, s: f64) -> anyhow::Result<Duration> {
    let s = oberon_protocol::units::check_seconds(s, false)
        .map_err(|e| anyhow::anyhow!("{what} must be a time: {e}"))?;
    Ok(Duration::from_secs_f64(s))
}

/// The logger's settings from its flags (and the mission file's text).
fn settings(args: &LoggerArgs) -> anyhow::Result<LoggerSettings> {
    let mut s = LoggerSettings::new(&args.log_dir, &args.common.client.hub);
    if let Some(path) = &args.common.mission {
        let text = std::fs::read_to_string(path)
            .with_context(|| format!("cannot read mission file {}", path.display()))?;
        s.mission = Some((path.clone(), text));
    }
    s.flush_interval = seconds("--flush-interval", args.flush_interval)?;
    s.ping_timeout = seconds("--ping-timeout", args.ping_timeout)?;
    anyhow::ensure!(
        s.ping_timeout >= oberon_hub::MIN_PING_TIMEOUT,
        "--ping-timeout must be at least {} s (the hub pings every second), not {}",
        oberon_hub::MIN_PING_TIMEOUT.as_secs(),
        args.ping_timeout
    );
    s.rotate_bytes = args.rotate_size;
    s.rotate_after = args
        .rotate_after
        .map(|v| seconds("--rotate-after", v))
        .transpose()?;
    s.writer.chunk_size = args.chunk_size;
    s.writer.compression = match args.compression.as_str() {
        "lz4" => Compression::Lz4,
        "none" => Compression::None,
        _ => Compression::Zstd,
    };
    s.writer.compression_level = args.zstd_level;
    Ok(s)
}

/// Unlike the other built-in processes the logger does not check the
/// mission: it records the text as it is, and a mission it could refuse
/// must not cost the log.
pub fn run(args: LoggerArgs) -> anyhow::Result<()> {
    let name = args.common.name_or("logger");
    let _log = crate::logging::init(&name);
    let settings = settings(&args).map_err(|e| anyhow::anyhow!("{name}: {e:#}"))?;
    let summary = settings.summary.clone();
    // Wall time: the logger has no ticks of its own.
    let setup = Setup::new(args.common.client.options(&name)?, 1.0);
    crate::runtime::block_on(oberon_app::run::<Logger>(
        setup,
        settings,
        crate::runtime::shutdown_signal(),
    ))??;
    let summary = summary.lock().unwrap_or_else(|e| e.into_inner()).clone();
    for f in &summary.files {
        println!("{}", f.display());
    }
    tracing::info!(
        messages = summary.messages,
        bytes = summary.bytes,
        drops = summary.drops,
        gaps = summary.gaps,
        lost = summary.lost,
        "logger done"
    );
    Ok(())
}
