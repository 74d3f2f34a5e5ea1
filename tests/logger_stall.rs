//! End to end (issue 16, defect 4): a stalled logger never loses data
//! silently. A real hub, a real `oberon logger` and a publisher of 64 KiB
//! frames at 100 Hz; the logger is SIGSTOPped for longer than the hub's
//! ping timeout and then SIGCONTed.
//!
//! - With a short ping timeout the hub closes the link and discards the
//!   queue: HUB_STATUS counts the drops for the logger and lists the
//!   incident, the log has a gap record whose span and per-source count
//!   match the publisher's missing seq range, LOGGER_STATUS reports it and
//!   `oberon log info` prints it as a loss.
//! - With the longer timeout the logger asks for (30 s) the same stall
//!   costs nothing: every seq is in the log.

mod common;

use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Duration;

use common::{start_logger, within, Hub, LoggerUnderTest, Scratch, OBERON};
use oberon_client::Comms;
use oberon_logfile::format::META_END;
use oberon_logfile::info::log_info;
use oberon_logfile::LogReader;
use oberon_protocol::payloads::{HubStatus, LoggerStatus, HUB_STATUS};
use tokio::sync::watch;

const PUBLISHER: &str = "bulkpub";
const NAME: &str = "BULK_DATA";
/// Enough bytes per second that the socket buffers cannot hide the stall:
/// the hub's queue must hold frames when it closes the link. 12.8 MB/s:
/// at half this rate the socket buffers (the logger's receive buffer may
/// grow to 32 MiB on this kernel) held the 2 s before the close in 2 of 15
/// runs, so the hub had nothing queued to count as lost.
const PAYLOAD: usize = 64 * 1024;
const PERIOD: Duration = Duration::from_millis(5);
/// Longer than the hub's 2 s ping timeout, shorter than the logger's 30 s.
const STALL: Duration = Duration::from_secs(5);

fn signal(signal: &str, pid: u32) {
    let ok = Command::new("kill")
        .args([signal, &pid.to_string()])
        .status()
        .expect("kill");
    assert!(ok.success(), "kill {signal} {pid}");
}

/// Publishes until told to stop; returns how many it sent.
fn publish(comms: Comms, mut stop: watch::Receiver<bool>) -> tokio::task::JoinHandle<u64> {
    tokio::spawn(async move {
        let payload = vec![0x5a; PAYLOAD];
        let mut tick = tokio::time::interval(PERIOD);
        let mut sent = 0;
        loop {
            tokio::select! {
                _ = tick.tick() => {
                    comms
                        .publish_raw(NAME, None, 0x0b01_0b01, &payload)
                        .await
                        .expect("publish");
                    sent += 1;
                }
                _ = stop.changed() => break,
            }
        }
        comms.close().await;
        sent
    })
}

/// SIGTERM, then the files the logger printed.
fn stop_logger(logger: LoggerUnderTest) -> Vec<PathBuf> {
    let mut proc = logger.proc;
    signal("-TERM", proc.pid());
    let (mut stdout, mut stderr) = (String::new(), String::new());
    if let Some(mut s) = proc.child.stdout.take() {
        let _ = s.read_to_string(&mut stdout);
    }
    if let Some(mut s) = proc.child.stderr.take() {
        let _ = s.read_to_string(&mut stderr);
    }
    let status = proc.child.wait().expect("wait for the logger");
    assert!(status.success(), "logger failed: {stderr}");
    stdout.lines().map(PathBuf::from).collect()
}

/// (seq, publish stamp) of every frame from the publisher, in log order.
fn publisher_frames(files: &[PathBuf]) -> Vec<(u64, u64)> {
    let mut out = Vec::new();
    for file in files {
        for rec in LogReader::open(file).expect("open log") {
            let rec = rec.expect("an undamaged log");
            let h = rec.frame.header().expect("header");
            if h.source == PUBLISHER {
                out.push((h.seq, rec.publish_time));
            }
        }
    }
    out
}

/// The next HUB_STATUS that satisfies `pred`.
async fn hub_status_where(hub: &Hub, pred: impl Fn(&HubStatus) -> bool) -> HubStatus {
    let probe = hub.client("probe").await;
    let mut status = probe.subscribe(&HUB_STATUS);
    status.ready().await;
    within("a matching HUB_STATUS", async {
        loop {
            let s = status.recv().await.expect("open").expect("typed").value;
            if pred(&s) {
                return s;
            }
        }
    })
    .await
}

async fn logger_status_where(
    logger: &mut LoggerUnderTest,
    what: &str,
    pred: impl Fn(&LoggerStatus) -> bool,
) -> LoggerStatus {
    tokio::time::timeout(Duration::from_secs(30), async {
        loop {
            let s = logger.status.recv().await.expect("open").expect("typed");
            if pred(&s.value) {
                return s.value;
            }
        }
    })
    .await
    .unwrap_or_else(|_| panic!("no LOGGER_STATUS with {what}"))
}

fn log_info_text(file: &Path) -> String {
    let out = Command::new(OBERON)
        .args(["log", "info"])
        .arg(file)
        .output()
        .expect("oberon log info");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// Runs the stall: publisher on, logger stopped for `STALL`, resumed, and
/// a few seconds more so that it reconnects and settles. Returns the logger.
async fn stall(hub: &Hub, logger_args: &[&str], dir: &Scratch) -> (LoggerUnderTest, u64) {
    let log_dir = dir.0.to_str().expect("utf-8");
    let mut args = vec!["--log-dir", log_dir, "--flush-interval", "0.2"];
    args.extend_from_slice(logger_args);
    let logger = start_logger(hub, "watch", &args).await;
    let (stop_tx, stop_rx) = watch::channel(false);
    let publisher = publish(hub.client(PUBLISHER).await, stop_rx);
    tokio::time::sleep(Duration::from_secs(1)).await;
    signal("-STOP", logger.proc.pid());
    tokio::time::sleep(STALL).await;
    signal("-CONT", logger.proc.pid());
    tokio::time::sleep(Duration::from_secs(4)).await;
    let _ = stop_tx.send(true);
    let sent = publisher.await.expect("publisher");
    (logger, sent)
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_stall_past_the_ping_timeout_is_counted_recorded_and_reported_as_a_loss() {
    let hub = Hub::start_with(&["--listen", "127.0.0.1:0", "--ping-timeout", "2"]);
    let dir = Scratch::new("logger-stall-loss");
    let (mut logger, sent) = stall(&hub, &["--ping-timeout", "2"], &dir).await;

    // The hub counted what it threw away, for the logger's name.
    let status = hub_status_where(&hub, |s| {
        s.processes
            .iter()
            .any(|p| p.name == "logger" && p.drops > 0)
    })
    .await;
    let row = status
        .processes
        .iter()
        .find(|p| p.name == "logger")
        .expect("logger row");
    let incident = status
        .recent_incidents
        .iter()
        .find(|i| i.process == "logger")
        .unwrap_or_else(|| panic!("no incident for the logger: {status:?}"));
    assert!(
        incident.reason.contains("queued frames discarded"),
        "{incident:?}"
    );

    let reported =
        logger_status_where(&mut logger, "a settled gap", |s| s.gaps == 1 && s.lost > 0).await;
    assert!(reported.drops > 0, "{reported:?}");
    let files = stop_logger(logger);
    assert_eq!(files.len(), 1, "{files:?}");

    // The publisher's seq numbers in the log: one hole, nothing else.
    let frames = publisher_frames(&files);
    let holes: Vec<(usize, u64)> = frames
        .windows(2)
        .enumerate()
        .filter(|(_, w)| w[1].0 != w[0].0 + 1)
        .map(|(i, w)| (i, w[1].0 - w[0].0 - 1))
        .collect();
    assert_eq!(
        holes.len(),
        1,
        "one hole in the publisher's seqs: {holes:?}"
    );
    let (at, missing) = holes[0];
    let (before, after) = (frames[at], frames[at + 1]);
    assert!(missing > 0);
    assert_eq!(frames.len() as u64 + missing, sent, "the rest is all there");

    let info = log_info(&files[0], false).expect("log info");
    assert_eq!(info.gaps.len(), 1, "{:?}", info.gaps);
    let gap = &info.gaps[0];
    let source = gap
        .sources
        .get(PUBLISHER)
        .expect("the publisher in the gap");
    assert_eq!(source.after, before.0);
    assert_eq!(source.resumed, Some(after.0));
    assert_eq!(source.missing(), missing);
    let hub_discarded = gap.hub_discarded.expect("the hub told its count");
    assert!(hub_discarded > 0, "{gap:?}");
    assert!(row.drops >= hub_discarded, "{row:?} vs {gap:?}");
    assert!(gap.lost() >= missing);
    // The span covers the hole: from the last frame before (its stamp) to
    // the reconnection, before the first frame after was sent.
    let end = gap.end.expect("reconnected");
    assert!(before.1 <= gap.start && gap.start < after.1, "{gap:?}");
    assert!(end <= after.1 + 1_000_000_000, "{gap:?} vs {after:?}");
    assert!(
        gap.duration_s() >= 2.0,
        "longer than the ping timeout: {gap:?}"
    );
    assert_eq!(reported.lost, gap.lost());
    let end_record = &info.metadata[META_END];
    assert_eq!(end_record["gaps"], "1");
    assert_eq!(end_record["lost"], gap.lost().to_string());

    let text = log_info_text(&files[0]);
    let line = format!(
        "lost:      {} frames in 1 gap (logger disconnected)",
        gap.lost()
    );
    assert!(text.contains(&line), "{line:?} not in:\n{text}");
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn the_logger_s_longer_ping_timeout_survives_the_same_stall_with_no_loss() {
    let hub = Hub::start_with(&["--listen", "127.0.0.1:0", "--ping-timeout", "2"]);
    let dir = Scratch::new("logger-stall-kept");
    // The logger's default: it asks the hub for 30 s.
    let (mut logger, sent) = stall(&hub, &[], &dir).await;

    let status = hub_status_where(&hub, |s| s.processes.iter().any(|p| p.name == "logger")).await;
    let row = status
        .processes
        .iter()
        .find(|p| p.name == "logger")
        .expect("logger row");
    assert_eq!(row.drops, 0, "{row:?} {:?}", status.recent_incidents);
    assert!(
        !status
            .recent_incidents
            .iter()
            .any(|i| i.process == "logger"),
        "{status:?}"
    );
    let reported = logger_status_where(&mut logger, "any status", |_| true).await;
    assert_eq!((reported.gaps, reported.lost, reported.drops), (0, 0, 0));
    let files = stop_logger(logger);

    let frames = publisher_frames(&files);
    assert_eq!(frames.len() as u64, sent, "every frame is in the log");
    assert!(
        frames.windows(2).all(|w| w[1].0 == w[0].0 + 1),
        "contiguous seqs"
    );
    let info = log_info(&files[0], false).expect("log info");
    assert!(info.gaps.is_empty(), "{:?}", info.gaps);
    assert_eq!(info.metadata[META_END]["gaps"], "0");
    assert!(!log_info_text(&files[0]).contains("lost:"));
}
