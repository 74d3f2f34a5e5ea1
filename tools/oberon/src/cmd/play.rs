//! `oberon play FILE`: re-send a log through the hub as if live.

use std::io::{IsTerminal, Read};
use std::path::PathBuf;
use std::time::Duration;

use clap::Args;
use indicatif::{ProgressBar, ProgressStyle};
use oberon_logger::play::{self, PlayConfig};
use oberon_logger::playback::PlayOptions;
use tokio::sync::watch;

use super::client_args::ClientArgs;
use super::log::Filters;

#[derive(Debug, Args)]
pub struct PlayArgs {
    /// The log (.mcap) to play.
    pub file: PathBuf,
    #[command(flatten)]
    pub client: ClientArgs,
    #[command(flatten)]
    pub filters: Filters,
    /// Process name on the bus.
    #[arg(long, default_value = "playback")]
    pub name: String,
    /// Speed: 1 = as recorded, 0 = as fast as possible.
    #[arg(long, default_value_t = 1.0)]
    pub rate: f64,
    /// Start again at the end.
    #[arg(long = "loop")]
    pub looping: bool,
    /// Seconds into the log to begin.
    #[arg(long, default_value_t = 0.0)]
    pub start: f64,
    /// Seconds of log to play.
    #[arg(long)]
    pub duration: Option<f64>,
    /// Start paused (space toggles when stdin is a terminal).
    #[arg(long)]
    pub paused: bool,
    /// Keep the recorded header stamps instead of re-stamping to now.
    #[arg(long)]
    pub original_stamps: bool,
    /// Replay sources that are live on the hub.
    #[arg(long)]
    pub force: bool,
}

/// Puts the terminal in character mode (no Enter needed) until dropped.
struct RawTerminal {
    saved: Option<String>,
}

impl RawTerminal {
    fn stty(args: &[&str]) -> Option<String> {
        let out = std::process::Command::new("stty")
            .args(args)
            .stdin(std::process::Stdio::inherit())
            .output()
            .ok()?;
        out.status
            .success()
            .then(|| String::from_utf8_lossy(&out.stdout).trim().to_owned())
    }

    fn enter() -> RawTerminal {
        let saved = Self::stty(&["-g"]);
        if saved.is_some() {
            let _ = Self::stty(&["-icanon", "-echo", "min", "1"]);
        }
        RawTerminal { saved }
    }
}

impl Drop for RawTerminal {
    fn drop(&mut self) {
        if let Some(s) = &self.saved {
            let _ = Self::stty(&[s]);
        }
    }
}

pub fn run(args: PlayArgs) -> anyhow::Result<()> {
    let _log = crate::logging::init(&args.name);
    anyhow::ensure!(
        args.rate.is_finite() && args.rate >= 0.0,
        "--rate must be 0 or more, not {}",
        args.rate
    );
    anyhow::ensure!(
        args.start.is_finite() && args.start >= 0.0,
        "--start must be 0 or more seconds"
    );
    if let Some(d) = args.duration {
        anyhow::ensure!(
            d.is_finite() && d > 0.0,
            "--duration must be a positive number of seconds"
        );
    }
    let opts = PlayOptions {
        rate: args.rate,
        start_s: args.start,
        duration_s: args.duration,
        looping: args.looping,
        restamp: !args.original_stamps,
        selection: args.filters.selection()?,
    };
    let mut cfg = PlayConfig::new(args.client.options(&args.name)?, &args.file, opts);
    cfg.force = args.force;
    let (pause_tx, paused) = watch::channel(args.paused);
    cfg.paused = paused;
    let progress = cfg.progress.clone();
    let interactive = std::io::stdin().is_terminal();
    let _raw = interactive.then(RawTerminal::enter);
    if interactive {
        // Space toggles pause; the thread ends with the process.
        std::thread::spawn(move || {
            let mut byte = [0u8; 1];
            let mut stdin = std::io::stdin();
            while stdin.read_exact(&mut byte).is_ok() {
                if byte[0] == b' ' {
                    pause_tx.send_modify(|p| *p = !*p);
                }
            }
        });
    } else {
        if args.paused {
            tracing::warn!("--paused without a terminal on stdin: nothing can resume playback");
        }
        // Keep the sender alive: the engine waits on it while paused.
        std::mem::forget(pause_tx);
    }
    // Hidden by indicatif itself when stderr is not a terminal.
    let bar = ProgressBar::new(1000);
    bar.set_style(
        ProgressStyle::with_template("{spinner} [{bar:40}] {msg}")
            .unwrap_or_else(|_| ProgressStyle::default_bar())
            .progress_chars("=> "),
    );
    let file = args.file.display().to_string();
    let rate = args.rate;
    let result = crate::runtime::block_on(async move {
        let run = play::run(cfg, crate::runtime::shutdown_signal());
        tokio::pin!(run);
        let mut tick = tokio::time::interval(Duration::from_millis(100));
        loop {
            tokio::select! {
                r = &mut run => break r,
                _ = tick.tick() => {
                    let p = progress.lock().unwrap_or_else(|e| e.into_inner()).clone();
                    if p.duration_s > 0.0 {
                        bar.set_position(((p.position_s / p.duration_s) * 1000.0).clamp(0.0, 1000.0) as u64);
                    }
                    let speed = if rate == 0.0 { "max".to_owned() } else { format!("{rate}x") };
                    bar.set_message(format!(
                        "{:.1}/{:.1} s  {speed}  {} sent{}",
                        p.position_s, p.duration_s, p.sent,
                        if p.paused { "  PAUSED (space resumes)" } else { "" }
                    ));
                }
            }
        }
    })?;
    let progress = result?;
    eprintln!("oberon play: {} messages from {file}", progress.sent);
    Ok(())
}
