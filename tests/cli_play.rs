//! `oberon play` as an operator uses it, on real processes (issue 19,
//! item 2): rotated parts (and a folder) as one timeline, a non-oberon
//! MCAP refused in one line, selections that select nothing, `--paused`
//! without a terminal, and a remote PLAYBACK_CONTROL obeyed.

mod common;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::time::Duration;

use common::{run_oberon as oberon, run_oberon_async, text, within, Hub, Proc, Scratch};
use oberon_protocol::payloads::{
    Heading, PlaybackCommand, PlaybackControl, HEADING, PLAYBACK_CONTROL, PLAYBACK_STATUS,
};

/// `oberon play LOG --hub HUB EXTRA...`.
async fn play(log: &Path, hub: &str, extra: &[&str]) -> Output {
    let mut args = vec![
        "play".to_owned(),
        s(log),
        "--hub".to_owned(),
        hub.to_owned(),
    ];
    args.extend(extra.iter().map(|a| a.to_string()));
    run_oberon_async(args).await
}

fn s(p: &Path) -> String {
    p.to_str().expect("utf-8 path").to_owned()
}

/// The seqs a subscriber to sampler's HEADING gets until `quiet` passes
/// without one.
fn collect_seqs(
    mut sub: oberon_client::Subscription<Heading>,
    quiet: Duration,
) -> tokio::task::JoinHandle<Vec<u64>> {
    tokio::spawn(async move {
        let mut seqs = Vec::new();
        // The first one may take a while (the player starts); then `quiet`.
        let mut wait = Duration::from_secs(15);
        while let Ok(Some(Ok(m))) = tokio::time::timeout(wait, sub.recv()).await {
            seqs.push(m.header.seq);
            wait = quiet;
        }
        seqs
    })
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn rotated_parts_play_as_one_timeline_with_no_gap_and_no_duplicate() {
    let scratch = Scratch::new("play-parts");
    let dir = scratch.path("logs");
    // A real logger rotating every 0.4 s while 150 messages go by.
    {
        let hub = Hub::start();
        let started = common::start_logger(
            &hub,
            "watcher",
            &[
                "--log-dir",
                &s(&dir),
                "--rotate-after",
                "0.4",
                "--flush-interval",
                "0.1",
            ],
        )
        .await;
        let sampler = hub.client("sampler").await;
        for i in 0..150u32 {
            let value = Heading {
                heading: f64::from(i),
                sigma: 0.0,
            };
            sampler.publish(&HEADING, &value).await.expect("publish");
            tokio::time::sleep(Duration::from_millis(10)).await;
        }
        assert!(sampler.barrier(Duration::from_secs(5)).await);
        tokio::time::sleep(Duration::from_millis(300)).await;
        let mut logger = started.proc;
        let pid = logger.pid().to_string();
        assert!(Command::new("kill")
            .args(["-TERM", &pid])
            .status()
            .expect("kill")
            .success());
        let ok = tokio::task::spawn_blocking(move || logger.child.wait().expect("wait"))
            .await
            .expect("join");
        assert!(ok.success());
    }
    let mut parts: Vec<PathBuf> = std::fs::read_dir(&dir)
        .expect("dir")
        .map(|e| e.expect("entry").path())
        .collect();
    parts.sort();
    assert!(parts.len() >= 3, "rotation gave {} files", parts.len());

    // The parts given in reverse order, and the folder: both play in time order.
    let mut reversed: Vec<String> = parts.iter().rev().map(|p| s(p)).collect();
    for inputs in [std::mem::take(&mut reversed), vec![s(&dir)]] {
        let hub = Hub::start();
        let watcher = hub.client("watcher").await;
        let mut sub = watcher.subscribe(&HEADING).from("sampler");
        sub.ready().await;
        let seqs = collect_seqs(sub, Duration::from_secs(2));
        let mut args: Vec<String> = vec!["play".into()];
        args.extend(inputs.iter().cloned());
        args.extend([
            "--hub".into(),
            hub.addr.clone(),
            "--rate".into(),
            "4".into(),
        ]);
        let out = run_oberon_async(args).await;
        assert!(out.status.success(), "play failed: {}", text(&out.stderr));
        let seqs = seqs.await.expect("collector");
        let first = seqs.first().copied().unwrap_or(0);
        assert_eq!(
            seqs,
            (first..first + 150).collect::<Vec<_>>(),
            "playing {inputs:?}: every message once, in order, across the part boundaries"
        );
    }
}

#[test]
fn a_non_oberon_mcap_is_refused_in_one_line() {
    let scratch = Scratch::new("play-foreign");
    let log = scratch.path("run.mcap");
    common::heading_log(&log, 20, 10);
    let foreign = scratch.path("run-json.mcap");
    let out = oberon(&[
        "log",
        "export",
        &s(&log),
        "--format",
        "mcap-json",
        "-o",
        &s(&foreign),
    ]);
    assert!(out.status.success(), "export: {}", text(&out.stderr));
    // No hub is needed to find out: the port is one nobody listens on.
    let hub = format!("127.0.0.1:{}", common::free_port());
    let out = oberon(&["play", &s(&foreign), "--hub", &hub]);
    assert_eq!(out.status.code(), Some(1));
    let err = text(&out.stderr);
    assert_eq!(err.lines().count(), 1, "one line, not one per frame: {err}");
    assert!(
        err.contains("is not an OberonSuite log") && err.contains("run-json.mcap"),
        "{err}"
    );
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_selection_of_nothing_warns_and_fails() {
    let scratch = Scratch::new("play-nothing");
    let log = scratch.path("run.mcap");
    common::heading_log(&log, 40, 100); // 3.9 s long
    let hub = Hub::start();
    // Past the end: refused before connecting.
    let out = play(&log, &hub.addr, &["--start", "100"]).await;
    assert!(!out.status.success());
    let err = text(&out.stderr);
    assert!(
        err.contains("--start 100 s is past the end") && err.contains("3.9 s long"),
        "{err}"
    );
    // Inside the log but between two messages (at 1.0 s and 1.1 s).
    let out = play(&log, &hub.addr, &["--start", "1.02", "--duration", "0.05"]).await;
    assert!(!out.status.success());
    let err = text(&out.stderr);
    assert!(
        err.contains("nothing played") && err.contains("select no message"),
        "{err}"
    );
    // A filter that matches nothing in the log.
    let out = play(&log, &hub.addr, &["--only", "DEPTH"]).await;
    assert!(!out.status.success(), "{}", text(&out.stderr));
}

#[test]
fn paused_without_a_terminal_is_an_error_unless_remote() {
    let scratch = Scratch::new("play-paused");
    let log = scratch.path("run.mcap");
    common::heading_log(&log, 5, 10);
    let hub = Hub::start();
    let started = std::time::Instant::now();
    let out = oberon(&["play", &s(&log), "--hub", &hub.addr, "--paused"]);
    assert!(!out.status.success());
    assert!(
        started.elapsed() < Duration::from_secs(5),
        "it must not wait"
    );
    let err = text(&out.stderr);
    assert!(
        err.contains("--paused needs a terminal") && err.contains("--remote"),
        "{err}"
    );
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn remote_pause_seek_and_resume_are_obeyed() {
    let scratch = Scratch::new("play-remote");
    let log = scratch.path("run.mcap");
    common::heading_log(&log, 100, 100); // seq i at i * 0.1 s, 9.9 s long
    let hub = Hub::start();
    let watcher = hub.client("watcher").await;
    let mut headings = watcher.subscribe(&HEADING).from("sampler");
    let mut status = watcher.subscribe(&PLAYBACK_STATUS).from("playback");
    headings.ready().await;
    status.ready().await;
    let mut player = Proc::spawn(&[
        "play",
        &s(&log),
        "--hub",
        &hub.addr,
        "--paused",
        "--remote",
        "--rate",
        "2",
    ]);
    // Paused: its status says so, and nothing comes.
    let first = within("a PLAYBACK_STATUS", status.recv())
        .await
        .expect("status")
        .expect("decodes");
    assert!(
        first.value.paused && first.value.sent == 0,
        "{:?}",
        first.value
    );
    assert!(
        tokio::time::timeout(Duration::from_millis(500), headings.recv())
            .await
            .is_err(),
        "nothing is sent while paused"
    );
    let control = |command, value| PlaybackControl {
        target: String::new(),
        command,
        value,
    };
    // Seek to 5 s, resume: play goes on from seq 50.
    watcher
        .publish(&PLAYBACK_CONTROL, &control(PlaybackCommand::Seek, 5.0))
        .await
        .expect("seek");
    watcher
        .publish(&PLAYBACK_CONTROL, &control(PlaybackCommand::Resume, 0.0))
        .await
        .expect("resume");
    let m = within("the first message after the seek", headings.recv())
        .await
        .expect("msg")
        .expect("decodes");
    assert_eq!(
        m.header.seq, 50,
        "seek 5 s starts at the message logged at 5.0 s"
    );
    // Pause again: the flow stops, and the status says where.
    watcher
        .publish(&PLAYBACK_CONTROL, &control(PlaybackCommand::Pause, 0.0))
        .await
        .expect("pause");
    let mut last = m.header.seq;
    while let Ok(Some(Ok(m))) =
        tokio::time::timeout(Duration::from_millis(600), headings.recv()).await
    {
        last = m.header.seq;
    }
    assert!(last < 99, "paused before the end");
    let paused = within("a paused status", async {
        loop {
            let s = status.recv().await.expect("status").expect("decodes");
            if s.value.paused && s.value.sent > 0 {
                return s.value;
            }
        }
    })
    .await;
    assert!(
        (paused.position_s - last as f64 * 0.1).abs() < 1e-6,
        "position {} is that of the last message sent (seq {last})",
        paused.position_s
    );
    // A control for another player is not ours.
    let other = PlaybackControl {
        target: "someone-else".into(),
        command: PlaybackCommand::Resume,
        value: 0.0,
    };
    watcher
        .publish(&PLAYBACK_CONTROL, &other)
        .await
        .expect("other");
    assert!(
        tokio::time::timeout(Duration::from_millis(500), headings.recv())
            .await
            .is_err(),
        "a control for another target is ignored"
    );
    // Resume: it goes on right after where it paused, to the end.
    watcher
        .publish(&PLAYBACK_CONTROL, &control(PlaybackCommand::Resume, 0.0))
        .await
        .expect("resume");
    let mut rest = Vec::new();
    while let Ok(Some(Ok(m))) = tokio::time::timeout(Duration::from_secs(3), headings.recv()).await
    {
        rest.push(m.header.seq);
    }
    assert_eq!(rest, (last + 1..100).collect::<Vec<_>>());
    let code = tokio::task::spawn_blocking(move || player.child.wait().expect("wait"))
        .await
        .expect("join");
    assert!(code.success());
}
