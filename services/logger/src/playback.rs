//! The playback engine: when each logged frame goes out, and with which
//! stamp. Time comes from a [`Clock`] so that tests drive it (a fake clock
//! makes the spacing checks exact and instant); frames go to a [`Sink`].
//!
//! Frame i is due at `t_a + (log_i - log_a) / rate` on the clock, where
//! `log_i` is its receive time in the log and `(log_a, t_a)` the anchor:
//! the first frame played and the clock then. A pause shifts `t_a` by its
//! length, a rate change re-anchors at the log time reached, a seek
//! re-anchors at the next frame. Rate 0 sends as fast as the sink takes
//! frames, in batches of up to [`BATCH`] frames (or [`BATCH_BYTES`]) that
//! share one clock read (stamped 1 ns apart, in order). Commands (pause, seek, step, rate) come on a channel
//! and take effect at once, also in the middle of a wait (at rate 0:
//! before the next batch).

use std::future::Future;
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use oberon_protocol::header_memo::HeaderMemo;
use oberon_protocol::Frame;
use tokio::sync::mpsc;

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

/// At rate 0, frames handed to the sink at once: one lock of the outbox,
/// one clock read (stamped 1 ns apart) and, through the client's direct
/// write, about one socket write for the lot. Bounded in bytes: at the
/// hub's 2 M frames/s of 100 B a batch is about 0.8 ms of playing.
pub const BATCH: usize = 4096;
/// ... or fewer, when they hold this many bytes.
pub const BATCH_BYTES: usize = 256 * 1024;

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

/// Where played frames go: frames as logged, in order (one at a time at a
/// rate, a batch at rate 0), and the new header stamp of the first when
/// re-stamping (the next ones 1 ns apart).
pub trait Sink {
    fn send(
        &mut self,
        frames: &[Frame],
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

/// What the keys and PLAYBACK_CONTROL ask of a playing engine.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Command {
    Pause,
    Resume,
    TogglePause,
    /// To this many seconds from the log's start.
    Seek(f64),
    /// By this many seconds from the position (negative: back).
    SeekBy(f64),
    /// A new speed (0: as fast as possible); a negative or non-finite one
    /// is ignored (the senders check it first).
    Rate(f64),
    /// While paused: send the next frame and stay paused.
    Step,
}

/// Where playback is, for the progress bar, PLAYBACK_STATUS and
/// PLAYBACK_CLOCK.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Progress {
    /// Seconds of log played in this pass (from the log's start).
    pub position_s: f64,
    pub duration_s: f64,
    pub sent: u64,
    pub paused: bool,
    /// The speed now.
    pub rate: f64,
    /// Log time of the position, ns since the epoch.
    pub log_time: u64,
    /// (log time, clock) the schedule is anchored at, while one is.
    pub anchor: Option<(u64, u64)>,
    pub passes: u64,
    pub problems: u64,
    pub finished: bool,
}

impl Progress {
    /// The log's time at clock time `now`: it runs at the rate from the
    /// anchor while playing and stands still while paused.
    pub fn log_time_at(&self, now: u64) -> u64 {
        match self.anchor {
            Some((log_a, t_a)) if !self.paused && self.rate > 0.0 && !self.finished => {
                let run = (now.saturating_sub(t_a) as f64 * self.rate) as u64;
                self.log_time.max(log_a.saturating_add(run))
            }
            _ => self.log_time,
        }
    }
}

/// What the outside sees and steers while playing.
#[derive(Debug)]
pub struct Controls {
    /// Commands; `None` (or a closed channel) when nothing steers.
    pub commands: Option<mpsc::UnboundedReceiver<Command>>,
    /// Start paused (then only a command resumes).
    pub paused: bool,
    /// Updated after every frame (every [`PROGRESS_EVERY`] at rate 0).
    pub progress: Arc<Mutex<Progress>>,
}

impl Controls {
    /// Nothing steers: play from start to end.
    pub fn none(progress: Arc<Mutex<Progress>>) -> Controls {
        Controls {
            commands: None,
            paused: false,
            progress,
        }
    }
}

/// The engine's steering state between frames.
struct Steer {
    commands: Option<mpsc::UnboundedReceiver<Command>>,
    paused: bool,
    /// Clock when the pause began.
    since: u64,
    rate: f64,
    anchor: Option<(u64, u64)>,
    /// A step was asked for while paused.
    step: bool,
    /// A seek was asked for: the log time to go on from.
    seek: Option<u64>,
}

impl Steer {
    /// The next command; never completes once nothing can send one.
    async fn next(&mut self) -> Command {
        if let Some(rx) = &mut self.commands {
            if let Some(c) = rx.recv().await {
                return c;
            }
        }
        self.commands = None;
        std::future::pending().await
    }

    fn try_next(&mut self) -> Option<Command> {
        self.commands.as_mut()?.try_recv().ok()
    }

    /// The log time reached at clock `now`, `last` that of the last frame sent.
    fn log_now(&self, now: u64, last: u64) -> u64 {
        match self.anchor {
            Some((log_a, t_a)) if self.rate > 0.0 => {
                let at = if self.paused { self.since } else { now };
                let run = (at.saturating_sub(t_a) as f64 * self.rate) as u64;
                last.max(log_a.saturating_add(run))
            }
            _ => last,
        }
    }

    /// `(lo, hi)` bound a seek (the log's start, the selection's end).
    fn apply(&mut self, cmd: Command, now: u64, last: u64, (lo, hi): (u64, u64)) {
        let clamp = |t: f64| t.clamp(lo as f64, hi as f64) as u64;
        match cmd {
            Command::Pause if !self.paused => {
                self.paused = true;
                self.since = now;
            }
            Command::Resume if self.paused => {
                self.paused = false;
                if let Some((log_a, t_a)) = self.anchor {
                    self.anchor = Some((log_a, t_a.saturating_add(now.saturating_sub(self.since))));
                }
            }
            Command::TogglePause => {
                let next = if self.paused {
                    Command::Resume
                } else {
                    Command::Pause
                };
                self.apply(next, now, last, (lo, hi));
            }
            Command::Step if self.paused => self.step = true,
            Command::Rate(r) if r.is_finite() && r >= 0.0 => {
                let at = if self.paused { self.since } else { now };
                self.anchor = (self.rate > 0.0 && self.anchor.is_some())
                    .then(|| (self.log_now(now, last), at));
                self.rate = r;
            }
            Command::Seek(s) if s.is_finite() => self.seek = Some(clamp(lo as f64 + s * 1e9)),
            Command::SeekBy(d) if d.is_finite() => {
                self.seek = Some(clamp(self.log_now(now, last) as f64 + d * 1e9));
            }
            _ => {}
        }
    }
}

/// Whether frames are played: not the hub's, and selected. Decided once
/// per run of frames with equal names bytes (a flood repeats one channel),
/// so most frames are not decoded again here: the reader checked them.
struct Choice<'a> {
    selection: &'a Selection,
    /// The header last decided on, and whether it plays.
    last: HeaderMemo,
    plays: bool,
}

impl Choice<'_> {
    fn plays(&mut self, frame: &Frame) -> bool {
        let Ok((h, same)) = self.last.header(frame) else {
            return false;
        };
        if !same {
            self.plays = h.source != HUB_SOURCE && self.selection.matches(h.name, h.source);
        }
        self.plays
    }
}

/// Frames waiting for the sink (at a rate, at most the one due now).
#[derive(Default)]
struct Batch {
    frames: Vec<Frame>,
    bytes: usize,
}

impl Batch {
    fn push(&mut self, frame: Frame) {
        self.bytes += frame.wire_len();
        self.frames.push(frame);
    }

    fn is_full(&self) -> bool {
        self.frames.len() >= BATCH || self.bytes >= BATCH_BYTES
    }

    /// Hands the frames to the sink, re-stamped with one clock read;
    /// returns how many went.
    async fn flush(
        &mut self,
        clock: &impl Clock,
        sink: &mut impl Sink,
        restamp: bool,
    ) -> Result<u64, String> {
        if self.frames.is_empty() {
            return Ok(0);
        }
        let stamp = restamp.then(|| clock.wall_ns());
        sink.send(&self.frames, stamp).await?;
        let n = self.frames.len() as u64;
        self.frames.clear();
        self.bytes = 0;
        Ok(n)
    }
}

/// Plays the log. `open(t)` yields the records of one pass from log time
/// `t` on (called again for each loop and each seek; earlier records it
/// yields are skipped); `(log_start, log_end)` bound the log's time (from
/// the index or a first scan). Returns the progress at the end; `Err` is
/// the sink's or `open`'s.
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
    F: FnMut(u64) -> Result<I, String>,
{
    let Controls {
        commands,
        paused,
        progress,
    } = controls;
    let begin = log_start.saturating_add((opts.start_s.max(0.0) * 1e9) as u64);
    let stop = match opts.duration_s {
        Some(d) => begin.saturating_add((d.max(0.0) * 1e9) as u64).min(log_end),
        None => log_end,
    };
    let total = stop.saturating_sub(log_start) as f64 / 1e9;
    let mut steer = Steer {
        commands,
        paused,
        since: clock.now(),
        rate: opts.rate,
        anchor: None,
        step: false,
        seek: None,
    };
    // At rate 0 the progress is shared every PROGRESS_EVERY frames, not on
    // each: its lock would be a good part of the per-frame cost.
    let mut unshared: u64 = 0;
    let mut last = begin;
    let update = |f: &mut dyn FnMut(&mut Progress)| {
        let mut p = progress.lock().unwrap_or_else(|e| e.into_inner());
        f(&mut p);
        p.clone()
    };
    let share = |steer: &Steer, last: u64, unshared: &mut u64| {
        let sent = std::mem::take(unshared);
        update(&mut |p| {
            p.sent += sent;
            p.paused = steer.paused;
            p.rate = steer.rate;
            p.anchor = steer.anchor;
            p.log_time = last;
            p.position_s = last.saturating_sub(log_start) as f64 / 1e9;
        });
    };
    update(&mut |p| p.duration_s = total);
    share(&steer, last, &mut unshared);
    let mut choice = Choice {
        selection: &opts.selection,
        last: HeaderMemo::default(),
        plays: false,
    };
    let mut batch = Batch::default();
    let mut from = begin;
    'pass: loop {
        let records = open(from)?;
        steer.anchor = None;
        let mut played = false;
        for item in records {
            let rec = match item {
                Ok(r) => r,
                Err(p) => {
                    on_problem(&p);
                    update(&mut |pr| pr.problems += 1);
                    continue;
                }
            };
            if rec.log_time < from {
                continue;
            }
            if rec.log_time > stop {
                break;
            }
            if !choice.plays(&rec.frame) {
                continue;
            }
            // Wait for this frame's turn, obeying commands meanwhile. At
            // rate 0 the batch is empty whenever a command is applied (they
            // are looked for before each batch), so nothing is held back
            // by a pause or a seek.
            while steer.seek.is_none() && !steer.step {
                let cmd = if steer.paused {
                    share(&steer, last, &mut unshared);
                    Some(steer.next().await)
                } else if steer.rate > 0.0 {
                    let now = clock.now();
                    let (log_a, t_a) = *steer.anchor.get_or_insert((rec.log_time, now));
                    let wait = rec.log_time.saturating_sub(log_a) as f64 / steer.rate;
                    let due = t_a.saturating_add(wait as u64);
                    if due <= now {
                        break;
                    }
                    // A command already waiting goes first.
                    tokio::select! {
                        biased;
                        c = steer.next() => Some(c),
                        _ = clock.sleep_until(due) => None,
                    }
                } else if batch.frames.is_empty() {
                    steer.try_next()
                } else {
                    None
                };
                let Some(cmd) = cmd else { break };
                steer.apply(cmd, clock.now(), last, (log_start, stop));
                share(&steer, last, &mut unshared);
            }
            if let Some(t) = steer.seek.take() {
                unshared += batch.flush(clock, sink, opts.restamp).await?;
                from = t;
                last = t;
                share(&steer, last, &mut unshared);
                continue 'pass;
            }
            batch.push(rec.frame);
            played = true;
            last = rec.log_time;
            if steer.rate > 0.0 || steer.step || batch.is_full() {
                unshared += batch.flush(clock, sink, opts.restamp).await?;
            }
            if steer.step {
                // Stay paused; the schedule starts again from the next frame.
                steer.step = false;
                steer.anchor = None;
                steer.since = clock.now();
            }
            if steer.rate > 0.0 || unshared >= PROGRESS_EVERY {
                share(&steer, last, &mut unshared);
            }
        }
        unshared += batch.flush(clock, sink, opts.restamp).await?;
        share(&steer, last, &mut unshared);
        update(&mut |p| p.passes += 1);
        // Nothing selected: looping would spin.
        if !opts.looping || !played {
            break;
        }
        from = begin;
    }
    Ok(update(&mut |p| p.finished = true))
}
