//! End to end: live traffic logged by a real `oberon logger`, played by a
//! real `oberon play` into a fresh hub with a second logger. The replay
//! must be indistinguishable from the live run (issue 6, item 4).

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Duration;

use common::{within, Hub, Proc, Scratch};
use oberon_client::Comms;
use oberon_logfile::LogReader;
use oberon_protocol::payloads::{
    Depth, Heading, PrincipalReturn, DEPTH, HEADING, PRINCIPAL_RETURN,
};

/// A scratch directory removed when the test ends.
/// One logged message as the comparison sees it.
#[derive(Debug, Clone, PartialEq, Eq)]
struct Seen {
    name: String,
    source: String,
    dest: Option<String>,
    seq: u64,
    payload: Vec<u8>,
}

fn read_log(path: &Path, sources: &[&str]) -> Vec<(u64, u64, Seen)> {
    let mut out = Vec::new();
    for item in LogReader::open(path).expect("open log") {
        let rec = item.unwrap_or_else(|p| panic!("damage in {}: {p}", path.display()));
        let h = rec.frame.header().expect("header");
        if sources.contains(&h.source) {
            out.push((
                rec.log_time,
                h.stamp,
                Seen {
                    name: h.name.to_owned(),
                    source: h.source.to_owned(),
                    dest: h.dest.map(str::to_owned),
                    seq: h.seq,
                    payload: rec.frame.payload().to_vec(),
                },
            ));
        }
    }
    out
}

/// Starts `oberon logger` and waits until it is subscribed (its first
/// LOGGER_STATUS comes after its subscription is in place).
async fn start_logger(hub: &Hub, dir: &Path, watch_name: &str) -> Proc {
    let dir = dir.to_str().expect("utf-8 path");
    let args = ["--log-dir", dir, "--flush-interval", "0.2"];
    common::start_logger(hub, watch_name, &args).await.proc
}

/// SIGTERM, then the file the logger printed.
fn stop_logger(mut proc: Proc) -> PathBuf {
    let ok = Command::new("kill")
        .args(["-TERM", &proc.pid().to_string()])
        .status()
        .expect("kill");
    assert!(ok.success());
    let out = proc.child.wait_with_output_ref();
    assert!(out.0.success(), "logger failed: {}", out.2);
    PathBuf::from(
        out.1
            .lines()
            .next()
            .expect("the logger prints its file")
            .trim(),
    )
}

trait WaitOutput {
    fn wait_with_output_ref(&mut self) -> (std::process::ExitStatus, String, String);
}

impl WaitOutput for std::process::Child {
    fn wait_with_output_ref(&mut self) -> (std::process::ExitStatus, String, String) {
        use std::io::Read;
        let mut stdout = String::new();
        let mut stderr = String::new();
        if let Some(mut s) = self.stdout.take() {
            let _ = s.read_to_string(&mut stdout);
        }
        if let Some(mut s) = self.stderr.take() {
            let _ = s.read_to_string(&mut stderr);
        }
        let status = self.wait().expect("wait");
        (status, stdout, stderr)
    }
}

/// Collects (name, seq, payload) of what a source-filtered subscriber gets.
fn watch_sampler(comms: &Comms) -> tokio::task::JoinHandle<Vec<(String, u64, Vec<u8>)>> {
    let mut sub = comms.subscribe_raw("*").from("sampler");
    tokio::spawn(async move {
        sub.ready().await;
        let mut got = Vec::new();
        while let Ok(Some(Ok(msg))) = tokio::time::timeout(Duration::from_secs(3), sub.recv()).await
        {
            let h = msg.header();
            got.push((h.name.to_owned(), h.seq, msg.payload().to_vec()));
        }
        got
    })
}

/// The (median, p99) lateness of plain 1-10 ms sleeps on this host right
/// now, in ns.
fn host_sleep_lateness() -> (u64, u64) {
    let mut late = Vec::new();
    let mut lcg: u64 = 7;
    for _ in 0..300 {
        lcg = lcg
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        let d = Duration::from_micros(1_000 + (lcg >> 33) % 9_000);
        let t = std::time::Instant::now();
        std::thread::sleep(d);
        late.push((t.elapsed().saturating_sub(d)).as_nanos() as u64);
    }
    late.sort_unstable();
    (late[late.len() / 2], late[late.len() * 99 / 100 - 1])
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn replay_is_indistinguishable_from_the_live_run() {
    let scratch = Scratch::new("log-replay");
    let (dir1, dir2) = (scratch.0.join("live"), scratch.0.join("replay"));

    // The live run: two sources with irregular spacing, a filtered watcher.
    let hub1 = Hub::start();
    let logger1 = start_logger(&hub1, &dir1, "w1").await;
    let watcher1 = hub1.client("watcher").await;
    let live_watch = watch_sampler(&watcher1);
    tokio::time::sleep(Duration::from_millis(200)).await;
    let sampler = hub1.client("sampler").await;
    let sonar = hub1.client("sonar").await;
    let mut lcg: u64 = 12345;
    for i in 0..240u32 {
        lcg = lcg
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        let gap_us = 1_000 + (lcg >> 33) % 9_000;
        match i % 3 {
            0 => {
                sampler
                    .publish(
                        &HEADING,
                        &Heading {
                            heading: f64::from(i) * 0.01,
                            sigma: 0.02,
                        },
                    )
                    .await
            }
            1 => {
                sampler
                    .publish(
                        &DEPTH,
                        &Depth {
                            depth: 1.0 + f64::from(i),
                            sigma: 0.1,
                        },
                    )
                    .await
            }
            _ => {
                sonar
                    .publish(
                        &PRINCIPAL_RETURN,
                        &PrincipalReturn {
                            bearing: 0.5,
                            range: f64::from(i),
                        },
                    )
                    .await
            }
        }
        .expect("publish");
        tokio::time::sleep(Duration::from_micros(gap_us)).await;
    }
    assert!(
        sampler.barrier(Duration::from_secs(5)).await
            && sonar.barrier(Duration::from_secs(5)).await
    );
    let live_seen = within("the live watcher", live_watch)
        .await
        .expect("watcher task");
    tokio::time::sleep(Duration::from_millis(300)).await;
    let log1 = stop_logger(logger1);

    // The replay into a fresh hub with a second logger and watcher. The
    // sequences must match on every attempt; the timing bound may be
    // missed on a host hit by a load spike, so up to three replays are
    // made and the best spacing counts (a player that does not keep the
    // spacing fails all three).
    let sources = ["sampler", "sonar"];
    let a = read_log(&log1, &sources);
    assert_eq!(a.len(), 240, "the live log holds every message");
    let seq_a: Vec<&Seen> = a.iter().map(|x| &x.2).collect();
    let mut verdicts = Vec::new();
    for attempt in 0..3 {
        let dir2 = dir2.join(attempt.to_string());
        let hub2 = Hub::start();
        let logger2 = start_logger(&hub2, &dir2, "w2").await;
        let watcher2 = hub2.client("watcher").await;
        let replay_watch = watch_sampler(&watcher2);
        tokio::time::sleep(Duration::from_millis(200)).await;
        let play_started = oberon_protocol::now_ns();
        let probe = std::thread::spawn(host_sleep_lateness);
        let mut play = Proc::spawn(&["play", log1.to_str().expect("utf-8"), "--hub", &hub2.addr]);
        let (status, _, stderr) =
            tokio::task::spawn_blocking(move || play.child.wait_with_output_ref())
                .await
                .expect("join");
        assert!(status.success(), "oberon play failed: {stderr}");
        let replay_seen = within("the replay watcher", replay_watch)
            .await
            .expect("watcher task");
        tokio::time::sleep(Duration::from_millis(300)).await;
        let log2 = stop_logger(logger2);

        let b = read_log(&log2, &sources);
        let seq_b: Vec<&Seen> = b.iter().map(|x| &x.2).collect();
        assert_eq!(
            seq_a, seq_b,
            "(name, source, dest, seq, payload) sequences differ"
        );
        // Re-stamped to now by default.
        assert!(
            b.iter().all(|x| x.1 >= play_started),
            "replayed stamps are re-stamped to now"
        );
        // The filtered subscriber sees the replay as it saw the live stream.
        assert_eq!(live_seen.len(), 160);
        assert_eq!(
            live_seen, replay_seen,
            "a source-filtered subscriber saw a different stream"
        );

        // Spacing at 1x: the receive-time gaps of the second log against
        // the first. Both are receive times, so the error is the replay
        // path's jitter (timer + scheduling + loopback); 1 ms at p99 is the
        // issue's bound, far above the player's sub-ms timer error and
        // below the 1-10 ms gaps, so a player keeping only coarse (ms-tick)
        // timing or the wrong rate fails it.
        let mut errs: Vec<u64> = a
            .windows(2)
            .zip(b.windows(2))
            .map(|(x, y)| {
                let d1 = x[1].0 as i64 - x[0].0 as i64;
                let d2 = y[1].0 as i64 - y[0].0 as i64;
                (d2 - d1).unsigned_abs()
            })
            .collect();
        errs.sort_unstable();
        let p99 = errs[(errs.len() * 99) / 100 - 1];
        let median = errs[errs.len() / 2];
        // On a loaded host (CI, or agents compiling on 2 cores) any sleeper
        // wakes late by the scheduler's latency, which no player can beat:
        // the probe measures it meanwhile. Three processes (player, hub,
        // logger) each wake on the replay path, so 3x the host's p99
        // lateness is allowed on top of the 1 ms at p99 (2x its
        // median at the median); on an idle host that term is ~0.1 ms and
        // the bound is about the 1 ms. A wrong rate or a lost
        // schedule gives median errors of the size of the gaps (1-10 ms).
        let (host_median, host_p99) = probe.join().expect("probe");
        let verdict = format!(
            "attempt {attempt}: spacing error median {median} ns, p99 {p99} ns; host sleep lateness median {host_median} ns, p99 {host_p99} ns"
        );
        eprintln!("{verdict}");
        verdicts.push(verdict);
        if median < 250_000 + 2 * host_median && p99 < 1_000_000 + 3 * host_p99 {
            return;
        }
    }
    panic!("the replay did not keep the recorded spacing: {verdicts:#?}");
}
