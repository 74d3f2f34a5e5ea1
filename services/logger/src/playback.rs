//! The playback engine: when each logged frame goes out, and with which
//! stamp. Time comes from a [`Clock`] so that tests drive it (a fake clock
//! makes the spacing checks exact and instant); frames go to a [`Sink`].
//!
//! Frame i of a pass is due at `t0 + (log_i - log_0) / rate` on the clock,
//! where `log_i` is its receive time in the log, `log_0` that of the first
//! frame played and `t0` the clock when the pass began; a pause shifts
//! `t0` by its length. Rate 0 sends as fast as the sink takes frames.

use std::future::Future;
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use oberon_protocol::{Frame, HeaderRef};
use tokio::sync::watch;

use oberon_logfile::filter::Selection;
use oberon_logfile::format::HUB_SOURCE;
use oberon_logfile::reader::{LogRecord, Problem};

/// Monotonic time in ns, and sleeping until a time on it.
pub trait Clock {
    fn now(&self) -> u64;
    fn sleep_until(&self, t: u64) -> impl Future<Output = ()>;
    /// Wall time for re-stamping, ns since the epoch.
    fn wall_ns(&self) -> u64;
}

/// The real clock. tokio's timer ticks in milliseconds, so it sleeps on
/// tokio until 1.5 ms before the target, yields once (so the link task
/// writes the previous frame), then sleeps the rest on the OS's
/// high-resolution timer: the spacing error stays well under a
/// millisecond without spinning a core. Blocking the (single) runtime
/// thread for under 1.5 ms is harmless in the playback process: nothing
/// else is due before the frame.
#[derive(Debug, Clone)]
pub struct RealClock {
    origin: Instant,
}

impl Default for RealClock {
    fn default() -> Self {
        RealClock {
            origin: Instant::now(),
        }
    }
}

const COARSE_MARGIN: u64 = 1_500_000;

/// Frames between progress updates when playing as fast as possible.
const PROGRESS_EVERY: u64 = 256;

impl Clock for RealClock {
    fn now(&self) -> u64 {
        self.origin.elapsed().as_nanos() as u64
    }

    async fn sleep_until(&self, t: u64) {
        let now = self.now();
        if t > now + COARSE_MARGIN {
            let wake = self.origin + Duration::from_nanos(t - COARSE_MARGIN);
            tokio::time::sleep_until(tokio::time::Instant::from_std(wake)).await;
        }
        tokio::task::yield_now().await;
        let now = self.now();
        if t > now {
            std::thread::sleep(Duration::from_nanos(t - now));
        }
    }

    fn wall_ns(&self) -> u64 {
        oberon_protocol::now_ns()
    }
}

/// Where played frames go: the frame as logged, its header (decoded once
/// by the engine), and the new header stamp when re-stamping.
pub trait Sink {
    fn send(
        &mut self,
        frame: &Frame,
        header: &HeaderRef<'_>,
        stamp: Option<u64>,
    ) -> impl Future<Output = Result<(), String>>;
}

/// How to play.
#[derive(Debug, Clone)]
pub struct PlayOptions {
    /// 1 = as recorded, 2 = twice as fast, 0 = as fast as possible.
    pub rate: f64,
    /// Seconds into the log to begin.
    pub start_s: f64,
    /// Seconds of log to play from the start, all when None.
    pub duration_s: Option<f64>,
    pub looping: bool,
    /// Re-stamp headers to now (the default); false keeps the recorded stamps.
    pub restamp: bool,
    pub selection: Selection,
}

impl Default for PlayOptions {
    fn default() -> Self {
        PlayOptions {
            rate: 1.0,
            start_s: 0.0,
            duration_s: None,
            looping: false,
            restamp: true,
            selection: Selection::default(),
        }
    }
}

/// Where playback is, for the progress bar and PLAYBACK_STATUS.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Progress {
    /// Seconds of log played in this pass (from the log's start).
    pub position_s: f64,
    pub duration_s: f64,
    pub sent: u64,
    pub paused: bool,
    pub passes: u64,
    pub problems: u64,
    pub finished: bool,
}

/// What the outside sees and steers while playing.
#[derive(Debug, Clone)]
pub struct Controls {
    /// True while paused.
    pub paused: watch::Receiver<bool>,
    /// Updated after every frame.
    pub progress: Arc<Mutex<Progress>>,
}

/// Plays the log. `open` yields the records of one pass (called again for
/// each loop); `(log_start, log_end)` bound the log's time (from the index
/// or a first scan). Returns the progress at the end; `Err` is the sink's.
pub async fn play<C, S, I, F>(
    clock: &C,
    sink: &mut S,
    opts: &PlayOptions,
    (log_start, log_end): (u64, u64),
    mut open: F,
    controls: Controls,
    mut on_problem: impl FnMut(&Problem),
) -> Result<Progress, String>
where
    C: Clock,
    S: Sink,
    I: Iterator<Item = Result<LogRecord, Problem>>,
    F: FnMut() -> Result<I, String>,
{
    let Controls {
        mut paused,
        progress,
    } = controls;
    let begin = log_start.saturating_add((opts.start_s.max(0.0) * 1e9) as u64);
    let stop = match opts.duration_s {
        Some(d) => begin.saturating_add((d.max(0.0) * 1e9) as u64).min(log_end),
        None => log_end,
    };
    let total = stop.saturating_sub(log_start) as f64 / 1e9;
    // At rate 0 the progress is shared every PROGRESS_EVERY frames, not on
    // each: its lock would be a good part of the per-frame cost.
    let mut unshared: u64 = 0;
    let mut position_s = 0.0;
    let update = |f: &mut dyn FnMut(&mut Progress)| {
        let mut p = progress.lock().unwrap_or_else(|e| e.into_inner());
        f(&mut p);
        p.clone()
    };
    update(&mut |p| p.duration_s = total);
    loop {
        let records = open()?;
        // (log time of the first frame played, clock when it was due)
        let mut base: Option<(u64, u64)> = None;
        for item in records {
            let rec = match item {
                Ok(r) => r,
                Err(p) => {
                    on_problem(&p);
                    update(&mut |pr| pr.problems += 1);
                    continue;
                }
            };
            if rec.log_time < begin {
                continue;
            }
            if rec.log_time > stop {
                break;
            }
            let Ok(h) = rec.frame.header() else { continue };
            if h.source == HUB_SOURCE || !opts.selection.matches(h.name, h.source) {
                continue;
            }
            let (log0, t0) = *base.get_or_insert_with(|| (rec.log_time, clock.now()));
            if *paused.borrow() {
                let since = clock.now();
                let sent = std::mem::take(&mut unshared);
                update(&mut |p| {
                    p.sent += sent;
                    p.paused = true;
                });
                while *paused.borrow() {
                    if paused.changed().await.is_err() {
                        break;
                    }
                }
                update(&mut |p| p.paused = false);
                let shift = clock.now() - since;
                base = Some((log0, t0 + shift));
            }
            if opts.rate > 0.0 {
                let (log0, t0) = base.unwrap_or((log0, t0));
                let due = t0 + (rec.log_time.saturating_sub(log0) as f64 / opts.rate) as u64;
                // A pause pressed during the wait is honoured at the next frame.
                clock.sleep_until(due).await;
            }
            let stamp = opts.restamp.then(|| clock.wall_ns());
            sink.send(&rec.frame, &h, stamp).await?;
            unshared += 1;
            position_s = rec.log_time.saturating_sub(log_start) as f64 / 1e9;
            if opts.rate > 0.0 || unshared == PROGRESS_EVERY {
                let sent = std::mem::take(&mut unshared);
                update(&mut |p| {
                    p.sent += sent;
                    p.position_s = position_s;
                });
            }
        }
        let sent = std::mem::take(&mut unshared);
        update(&mut |p| {
            p.sent += sent;
            p.position_s = position_s;
            p.passes += 1;
        });
        if !opts.looping {
            break;
        }
        if base.is_none() {
            // Nothing selected: looping would spin.
            break;
        }
    }
    Ok(update(&mut |p| p.finished = true))
}
