//! The playback engine on a fake clock: spacing, rate, start, duration,
//! loop, pause, stamps and filters, exactly and instantly.

#[path = "../../../logfile/tests/support/mod.rs"]
mod support;

use std::cell::{Cell, RefCell};
use std::rc::Rc;
use std::sync::{Arc, Mutex};

use oberon_logfile::{LogReader, LogRecord, Problem, Selection};
use oberon_logger::playback::Command;
use oberon_logger::playback::{play, Clock, Controls, PlayOptions, Progress, Sink};
use oberon_protocol::Frame;
use support::{frame, log_bytes};
use tokio::sync::mpsc;

/// Virtual time: sleeping jumps the clock forward.
#[derive(Debug, Clone, Default)]
struct FakeClock {
    now: Rc<Cell<u64>>,
}

impl Clock for FakeClock {
    fn now(&self) -> u64 {
        self.now.get()
    }
    async fn sleep_until(&self, t: u64) {
        if t > self.now.get() {
            self.now.set(t);
        }
    }
    fn wall_ns(&self) -> u64 {
        7_000_000_000 + self.now.get()
    }
}

/// (clock time, source, seq, stamp) of a frame sent.
type Sent = (u64, String, u64, Option<u64>);

/// Records every frame sent.
struct Recorder {
    clock: FakeClock,
    sent: Rc<RefCell<Vec<Sent>>>,
}

impl Sink for Recorder {
    async fn send(&mut self, frames: &[Frame], stamp: Option<u64>) -> Result<(), String> {
        for frame in frames {
            let h = frame.header().map_err(|e| e.to_string())?;
            self.sent
                .borrow_mut()
                .push((self.clock.now(), h.source.to_owned(), h.seq, stamp));
        }
        Ok(())
    }
}

/// Log times 0, 10, 30, 60, 100 ... ms (growing gaps) from two sources,
/// plus hub frames that must never be replayed.
fn sample() -> (Vec<u8>, u64, u64) {
    let mut frames = Vec::new();
    let mut t = 1_000_000_000u64;
    for i in 0..20u64 {
        let src = if i % 2 == 0 { "sampler" } else { "sonar" };
        frames.push((t, frame("HEADING", src, i, 111, i as f64)));
        frames.push((t + 1, frame("HUB_STATUS", "commhub", i, 1, 0.0)));
        t += 10_000_000 * (i + 1);
    }
    let end = frames.last().map(|f| f.0).unwrap_or(0);
    (log_bytes(&frames, 600), 1_000_000_000, end)
}

/// Steering for a run: a command channel and whether it starts paused.
struct Steering {
    commands: Option<mpsc::UnboundedReceiver<Command>>,
    paused: bool,
}

fn unpaused() -> Steering {
    Steering {
        commands: None,
        paused: false,
    }
}

async fn run(opts: PlayOptions, steering: Steering) -> (Vec<Sent>, Progress) {
    let clock = FakeClock::default();
    clock.now.set(5_000);
    run_on(clock, opts, steering).await
}

async fn run_on(clock: FakeClock, opts: PlayOptions, steering: Steering) -> (Vec<Sent>, Progress) {
    let (bytes, start, end) = sample();
    let sent = Rc::new(RefCell::new(Vec::new()));
    let mut sink = Recorder {
        clock: clock.clone(),
        sent: sent.clone(),
    };
    let open = |_| -> Result<std::vec::IntoIter<Result<LogRecord, Problem>>, String> {
        let r: Vec<_> = LogReader::from_bytes(&bytes)
            .map_err(|e| e.to_string())?
            .collect();
        Ok(r.into_iter())
    };
    let progress = Arc::new(Mutex::new(Progress::default()));
    let p = play(
        &clock,
        &mut sink,
        &opts,
        (start, end),
        open,
        Controls {
            commands: steering.commands,
            paused: steering.paused,
            progress,
        },
        |p| panic!("{p}"),
    )
    .await
    .expect("plays");
    let out = sent.borrow().clone();
    (out, p)
}

fn gaps(sent: &[Sent]) -> Vec<u64> {
    sent.windows(2).map(|w| w[1].0 - w[0].0).collect()
}

/// The recorded gaps of the sample: 10, 20, 30 ... ms.
fn recorded(n: usize) -> Vec<u64> {
    (1..=n as u64).map(|i| 10_000_000 * i).collect()
}

#[tokio::test(flavor = "current_thread")]
async fn original_spacing_at_1x_and_scaled_by_rate() {
    let (sent, p) = run(PlayOptions::default(), unpaused()).await;
    assert_eq!(sent.len(), 20, "hub frames are never replayed");
    assert!(sent.iter().all(|s| s.1 != "commhub"));
    assert_eq!(
        gaps(&sent),
        recorded(19),
        "spacing at 1x is the recorded spacing"
    );
    assert_eq!(sent[0].0, 5_000, "the first frame goes at once");
    assert!(p.finished && p.sent == 20 && p.passes == 1);

    let (sent, _) = run(
        PlayOptions {
            rate: 2.0,
            ..PlayOptions::default()
        },
        unpaused(),
    )
    .await;
    let half: Vec<u64> = recorded(19).iter().map(|g| g / 2).collect();
    assert_eq!(gaps(&sent), half);

    let (sent, _) = run(
        PlayOptions {
            rate: 0.0,
            ..PlayOptions::default()
        },
        unpaused(),
    )
    .await;
    assert_eq!(sent.len(), 20);
    assert!(gaps(&sent).iter().all(|g| *g == 0), "rate 0 never waits");
}

#[tokio::test(flavor = "current_thread")]
async fn restamps_to_now_unless_original_stamps() {
    let (sent, _) = run(PlayOptions::default(), unpaused()).await;
    assert!(
        sent.iter().all(|s| s.3 == Some(7_000_000_000 + s.0)),
        "stamped with the wall clock at send"
    );
    let (sent, _) = run(
        PlayOptions {
            restamp: false,
            ..PlayOptions::default()
        },
        unpaused(),
    )
    .await;
    assert!(
        sent.iter().all(|s| s.3.is_none()),
        "original stamps: the frame goes unchanged"
    );
}

#[tokio::test(flavor = "current_thread")]
async fn start_duration_and_loop() {
    // Log offsets of frame i: 10 ms * i(i+1)/2. --start 0.5 s begins at
    // frame 10 (0.55 s); --duration 1.0 ends at 1.5 s, after frame 16 (1.36 s).
    let opts = PlayOptions {
        start_s: 0.5,
        duration_s: Some(1.0),
        ..PlayOptions::default()
    };
    let (sent, p) = run(opts, unpaused()).await;
    let seqs: Vec<u64> = sent.iter().map(|s| s.2).collect();
    assert_eq!(seqs, (10..=16).collect::<Vec<_>>());
    assert_eq!(gaps(&sent), recorded(16)[10..].to_vec());
    assert!((p.duration_s - 1.5).abs() < 1e-9);

    let opts = PlayOptions {
        looping: true,
        rate: 0.0,
        start_s: 1.8,
        ..PlayOptions::default()
    };
    // Looping forever: stop after a few passes by counting in a sink that fails.
    let (bytes, start, end) = sample();
    let clock = FakeClock::default();
    let mut n = 0;
    struct Stop<'a>(&'a mut u32);
    impl Sink for Stop<'_> {
        async fn send(&mut self, frames: &[Frame], _: Option<u64>) -> Result<(), String> {
            *self.0 += frames.len() as u32;
            if *self.0 == 9 {
                Err("enough".into())
            } else {
                Ok(())
            }
        }
    }
    let open = |_| -> Result<std::vec::IntoIter<Result<LogRecord, Problem>>, String> {
        Ok(LogReader::from_bytes(&bytes)
            .map_err(|e| e.to_string())?
            .collect::<Vec<_>>()
            .into_iter())
    };
    let progress = Arc::new(Mutex::new(Progress::default()));
    let r = play(
        &clock,
        &mut Stop(&mut n),
        &opts,
        (start, end),
        open,
        Controls::none(progress.clone()),
        |_| {},
    )
    .await;
    assert_eq!(r, Err("enough".into()));
    // From 1.8 s the log holds only frame 19 (1.9 s; 18 is at 1.71 s):
    // one frame per pass, so 8 whole passes before the 9th send fails.
    let p = progress.lock().expect("progress").clone();
    assert_eq!(p.passes, 8, "the loop restarts at --start each pass");
}

#[tokio::test(flavor = "current_thread")]
async fn filters_select_by_name_and_source() {
    let sel = Selection::new(vec![], vec![], vec!["son*".into()]).expect("globs");
    let (sent, _) = run(
        PlayOptions {
            selection: sel,
            ..PlayOptions::default()
        },
        unpaused(),
    )
    .await;
    assert_eq!(sent.len(), 10);
    assert!(sent.iter().all(|s| s.1 == "sonar"));
    let sel = Selection::new(vec![], vec!["HEAD*".into()], vec![]).expect("globs");
    let (sent, _) = run(
        PlayOptions {
            selection: sel,
            ..PlayOptions::default()
        },
        unpaused(),
    )
    .await;
    assert!(sent.is_empty());
}

/// Runs with commands sent by `script` on a local task (which may move
/// the fake clock between them).
async fn steered<Fut>(
    opts: PlayOptions,
    paused: bool,
    script: impl FnOnce(FakeClock, mpsc::UnboundedSender<Command>) -> Fut,
) -> (Vec<Sent>, Progress)
where
    Fut: std::future::Future<Output = ()> + 'static,
{
    let local = tokio::task::LocalSet::new();
    local
        .run_until(async move {
            let clock = FakeClock::default();
            let (tx, rx) = mpsc::unbounded_channel();
            let driver = tokio::task::spawn_local(script(clock.clone(), tx));
            let steering = Steering {
                commands: Some(rx),
                paused,
            };
            let r = run_on(clock, opts, steering).await;
            driver.abort();
            r
        })
        .await
}

#[tokio::test(flavor = "current_thread")]
async fn a_pause_shifts_the_schedule_and_keeps_the_spacing() {
    let (sent, _) = steered(PlayOptions::default(), true, |c, tx| async move {
        // While paused, 5 s pass; then play resumes.
        tokio::task::yield_now().await;
        c.now.set(c.now.get() + 5_000_000_000);
        tx.send(Command::Resume).expect("resume");
        std::future::pending::<()>().await;
    })
    .await;
    assert_eq!(sent.len(), 20);
    assert_eq!(sent[0].0, 5_000_000_000, "nothing is sent while paused");
    assert_eq!(
        gaps(&sent),
        recorded(19),
        "spacing after a pause is unchanged"
    );
}

#[tokio::test(flavor = "current_thread")]
async fn step_sends_one_frame_and_stays_paused() {
    let (sent, p) = steered(PlayOptions::default(), true, |c, tx| async move {
        for _ in 0..3 {
            tokio::task::yield_now().await;
            tx.send(Command::Step).expect("step");
            tokio::task::yield_now().await;
        }
        // Still paused after three steps: a long time passes with nothing sent.
        c.now.set(c.now.get() + 60_000_000_000);
        tokio::task::yield_now().await;
        tx.send(Command::Resume).expect("resume");
        std::future::pending::<()>().await;
    })
    .await;
    let seqs: Vec<u64> = sent.iter().map(|s| s.2).collect();
    assert_eq!(
        seqs,
        (0..20).collect::<Vec<_>>(),
        "steps neither skip nor repeat"
    );
    assert!(sent[..3].iter().all(|s| s.0 == 0), "the steps go at once");
    assert_eq!(sent[3].0, 60_000_000_000, "the fourth waits for the resume");
    assert_eq!(
        gaps(&sent)[3..],
        recorded(19)[3..],
        "then the recorded spacing"
    );
    assert!(p.finished && !p.paused);
}

#[tokio::test(flavor = "current_thread")]
async fn seek_jumps_forward_and_back() {
    // Frame i is at 10 ms * i(i+1)/2: frame 10 at 0.55 s, frame 15 at 1.2 s.
    let (sent, p) = steered(
        PlayOptions {
            rate: 0.0,
            ..PlayOptions::default()
        },
        true,
        |_, tx| async move {
            tx.send(Command::Seek(1.0)).expect("seek");
            tx.send(Command::Step).expect("step");
            tokio::task::yield_now().await;
            tx.send(Command::SeekBy(-0.7)).expect("seek back");
            tx.send(Command::Resume).expect("resume");
            std::future::pending::<()>().await;
        },
    )
    .await;
    let seqs: Vec<u64> = sent.iter().map(|s| s.2).collect();
    // The step sends frame 14 (1.05 s); 1.05 - 0.7 = 0.35 s is before frame 8 (0.36 s).
    let mut want = vec![14];
    want.extend(8..20);
    assert_eq!(seqs, want);
    assert!(p.finished);
}

#[tokio::test(flavor = "current_thread")]
async fn a_rate_change_rescales_the_rest() {
    let (sent, _) = steered(PlayOptions::default(), false, |_, tx| {
        // Waiting when the engine waits for its second frame.
        tx.send(Command::Rate(2.0)).expect("rate");
        async move { std::future::pending::<()>().await }
    })
    .await;
    assert_eq!(sent.len(), 20);
    let half: Vec<u64> = recorded(19).iter().map(|g| g / 2).collect();
    assert_eq!(gaps(&sent), half, "the whole log at 2x");
}

#[tokio::test(flavor = "current_thread")]
async fn the_log_clock_runs_at_the_rate_and_stops_when_paused() {
    let mut p = Progress {
        rate: 4.0,
        log_time: 1_000,
        anchor: Some((1_000, 10)),
        ..Progress::default()
    };
    assert_eq!(
        p.log_time_at(10 + 250),
        2_000,
        "4x: 250 ns of clock is 1000 of log"
    );
    p.paused = true;
    assert_eq!(
        p.log_time_at(10 + 250),
        1_000,
        "paused: the log's time stands"
    );
}

/// (clock time, seqs, stamp, bytes) of each batch handed to the sink.
type Batches = Rc<RefCell<Vec<(u64, Vec<u64>, Option<u64>, usize)>>>;

/// Records batches; during the first one it asks for a pause, as keys or
/// PLAYBACK_CONTROL would while the engine plays flat out.
struct BatchRecorder {
    clock: FakeClock,
    batches: Batches,
    pause: Option<mpsc::UnboundedSender<Command>>,
}

impl Sink for BatchRecorder {
    async fn send(&mut self, frames: &[Frame], stamp: Option<u64>) -> Result<(), String> {
        if let Some(tx) = self.pause.take() {
            tx.send(Command::Pause).map_err(|e| e.to_string())?;
        }
        let seqs = frames
            .iter()
            .map(|f| f.header().map(|h| h.seq).map_err(|e| e.to_string()))
            .collect::<Result<_, _>>()?;
        let bytes = frames.iter().map(Frame::wire_len).sum();
        self.batches
            .borrow_mut()
            .push((self.clock.now(), seqs, stamp, bytes));
        Ok(())
    }
}

#[tokio::test(flavor = "current_thread")]
async fn rate_0_sends_batches_with_one_stamp_and_obeys_commands_between_them() {
    use oberon_logger::playback::{BATCH, BATCH_BYTES};
    let n = 3 * BATCH as u64 + 5;
    let input: Vec<_> = (0..n)
        .map(|i| {
            (
                1_000_000_000 + i * 1_000,
                frame("HEADING", "sampler", i, 1, 0.0),
            )
        })
        .collect();
    let bytes = log_bytes(&input, 2_000);
    let frame_len = input[0].1.wire_len();
    let local = tokio::task::LocalSet::new();
    let batches = local
        .run_until(async move {
            let clock = FakeClock::default();
            let (tx, rx) = mpsc::unbounded_channel();
            let batches = Batches::default();
            let mut sink = BatchRecorder {
                clock: clock.clone(),
                batches: batches.clone(),
                pause: Some(tx.clone()),
            };
            // Runs once the engine waits, paused: 5 s pass, then it resumes.
            let c = clock.clone();
            let driver = tokio::task::spawn_local(async move {
                c.now.set(c.now.get() + 5_000_000_000);
                tx.send(Command::Resume).expect("resume");
                std::future::pending::<()>().await;
            });
            let open = |_| LogReader::from_bytes(&bytes).map_err(|e| e.to_string());
            let p = play(
                &clock,
                &mut sink,
                &PlayOptions {
                    rate: 0.0,
                    ..PlayOptions::default()
                },
                (input[0].0, input[input.len() - 1].0),
                open,
                Controls {
                    commands: Some(rx),
                    paused: false,
                    progress: Arc::default(),
                },
                |p| panic!("{p}"),
            )
            .await
            .expect("plays");
            driver.abort();
            assert_eq!(p.sent, n);
            batches.take()
        })
        .await;
    let seqs: Vec<u64> = batches.iter().flat_map(|b| b.1.clone()).collect();
    assert_eq!(seqs, (0..n).collect::<Vec<_>>(), "in order, none lost");
    assert!(batches
        .iter()
        .all(|b| b.1.len() <= BATCH && b.3 < BATCH_BYTES + frame_len));
    assert!(
        batches[0].1.len() == BATCH || batches[0].3 >= BATCH_BYTES,
        "flat out, full batches"
    );
    assert!(
        batches.iter().all(|b| b.2 == Some(7_000_000_000 + b.0)),
        "one stamp per batch, the wall clock when it goes"
    );
    // The pause asked for during the first batch holds the second.
    assert_eq!(batches[0].0, 0);
    assert!(
        batches[1..].iter().all(|b| b.0 == 5_000_000_000),
        "after the first batch nothing goes until the resume: {:?}",
        batches.iter().map(|b| b.0).collect::<Vec<_>>()
    );
}
