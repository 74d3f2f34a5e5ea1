//! `oberon play FILE...`: re-send logs through the hub as if live, steered
//! by keys on a terminal and, with `--remote`, by PLAYBACK_CONTROL.

use std::io::{IsTerminal, Read};
use std::path::PathBuf;
use std::time::Duration;

use clap::Args;
use indicatif::{ProgressBar, ProgressStyle};
use oberon_app::Setup;
use oberon_logger::play::{PlayConfig, Playback};
use oberon_logger::playback::{Command, PlayOptions};
use tokio::sync::mpsc::UnboundedSender;

use super::client_args::ClientArgs;
use super::log::Filters;

#[derive(Debug, Args)]
pub struct PlayArgs {
    /// The logs (.mcap) or folders of logs to play, as one timeline in time order.
    #[arg(required = true)]
    pub files: Vec<PathBuf>,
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
    /// Start paused: space resumes on a terminal, PLAYBACK_CONTROL with --remote.
    #[arg(long)]
    pub paused: bool,
    /// Obey PLAYBACK_CONTROL messages from the bus (pause, resume, seek, rate, step).
    #[arg(long)]
    pub remote: bool,
    /// Publish the log's time as PLAYBACK_CLOCK, at --clock-hz.
    #[arg(long)]
    pub clock: bool,
    /// How often PLAYBACK_CLOCK goes out with --clock.
    #[arg(long, default_value_t = 10.0, value_name = "HZ")]
    pub clock_hz: f64,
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

/// The engine command of a key (arrows arrive as ESC [ C / ESC [ D).
struct Keys {
    escape: u8,
}

const KEY_HELP: &str = "space pause  ←/→ 10 s  . step  +/- rate";

impl Keys {
    fn command(&mut self, b: u8) -> Option<Command> {
        match (self.escape, b) {
            (0, 0x1b) => self.escape = 1,
            (1, b'[') => self.escape = 2,
            (2, b'C') => return self.reset(Command::SeekBy(10.0)),
            (2, b'D') => return self.reset(Command::SeekBy(-10.0)),
            (1 | 2, _) => self.escape = 0,
            (_, b' ') => return Some(Command::TogglePause),
            (_, b'.' | b's') => return Some(Command::Step),
            (_, b'l') => return Some(Command::SeekBy(10.0)),
            (_, b'h') => return Some(Command::SeekBy(-10.0)),
            _ => {}
        }
        None
    }

    fn reset(&mut self, c: Command) -> Option<Command> {
        self.escape = 0;
        Some(c)
    }
}

/// Reads keys until stdin ends; `+`/`-` double and halve the rate.
fn read_keys(commands: UnboundedSender<Command>, rate: f64) {
    let mut rate = if rate > 0.0 { rate } else { 1.0 };
    let mut keys = Keys { escape: 0 };
    let mut byte = [0u8; 1];
    let mut stdin = std::io::stdin();
    while stdin.read_exact(&mut byte).is_ok() {
        let cmd = match byte[0] {
            b'+' | b'=' => {
                rate = (rate * 2.0).min(64.0);
                Some(Command::Rate(rate))
            }
            b'-' => {
                rate = (rate / 2.0).max(1.0 / 64.0);
                Some(Command::Rate(rate))
            }
            b => keys.command(b),
        };
        if let Some(c) = cmd {
            if commands.send(c).is_err() {
                return;
            }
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
    anyhow::ensure!(
        args.clock_hz.is_finite() && (0.1..=1000.0).contains(&args.clock_hz),
        "--clock-hz must be between 0.1 and 1000, not {}",
        args.clock_hz
    );
    let interactive = std::io::stdin().is_terminal();
    anyhow::ensure!(
        !args.paused || interactive || args.remote,
        "--paused needs a terminal on stdin (space resumes) or --remote (PLAYBACK_CONTROL resumes): nothing could resume playback"
    );
    let opts = PlayOptions {
        rate: args.rate,
        start_s: args.start,
        duration_s: args.duration,
        looping: args.looping,
        restamp: !args.original_stamps,
        selection: args.filters.selection()?,
    };
    let mut cfg =
        PlayConfig::new(&args.client.hub, &args.files, opts).map_err(anyhow::Error::msg)?;
    cfg.force = args.force;
    cfg.paused = args.paused;
    cfg.remote = args.remote;
    cfg.clock_interval = args
        .clock
        .then(|| Duration::from_secs_f64(1.0 / args.clock_hz));
    let progress = cfg.progress.clone();
    let _raw = interactive.then(RawTerminal::enter);
    if interactive {
        // The thread ends with the process.
        let commands = cfg.commands();
        let rate = args.rate;
        std::thread::spawn(move || read_keys(commands, rate));
    }
    // Hidden by indicatif itself when stderr is not a terminal.
    let bar = ProgressBar::new(1000);
    bar.set_style(
        ProgressStyle::with_template("{spinner} [{bar:40}] {msg}")
            .unwrap_or_else(|_| ProgressStyle::default_bar())
            .progress_chars("=> "),
    );
    let files = match args.files.as_slice() {
        [one] => one.display().to_string(),
        many => format!("{} files", many.len()),
    };
    // Wall time: the playback's own pace comes from its engine's clock.
    let setup = Setup::new(args.client.options(&args.name)?, 1.0);
    let shown = progress.clone();
    let result = crate::runtime::block_on(async move {
        let run = oberon_app::run::<Playback>(setup, cfg, crate::runtime::shutdown_signal());
        tokio::pin!(run);
        let mut tick = tokio::time::interval(Duration::from_millis(100));
        loop {
            tokio::select! {
                r = &mut run => break r,
                _ = tick.tick() => {
                    let p = shown.lock().unwrap_or_else(|e| e.into_inner()).clone();
                    if p.duration_s > 0.0 {
                        bar.set_position(((p.position_s / p.duration_s) * 1000.0).clamp(0.0, 1000.0) as u64);
                    }
                    let speed = if p.rate == 0.0 { "max".to_owned() } else { format!("{}x", p.rate) };
                    bar.set_message(format!(
                        "{:.1}/{:.1} s  {speed}  {} sent{}  ({KEY_HELP})",
                        p.position_s, p.duration_s, p.sent,
                        if p.paused { "  PAUSED" } else { "" }
                    ));
                }
            }
        }
    })?;
    result?;
    let progress = progress.lock().unwrap_or_else(|e| e.into_inner()).clone();
    eprintln!("oberon play: {} messages from {files}", progress.sent);
    // Ended by a signal before anything was due is not an empty selection.
    anyhow::ensure!(
        progress.sent > 0 || !progress.finished,
        "nothing played from {files}: --start, --duration and the filters select no message"
    );
    Ok(())
}
