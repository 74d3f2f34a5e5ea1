//! The log tools and playback options on real processes: reliability
//! (SIGKILL, damage, full disk; issue 6 item 6), export/import round trips,
//! the Python `mcap` reader, refusal of live sources, filters and stamps.

mod common;

use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::Duration;

use common::{run_oberon as oberon, text, within, Hub, Scratch};
use oberon_logfile::{Compression, LogReader, LogWriter, WriterOptions};
use oberon_protocol::frame::message_frame;
use oberon_protocol::payloads::{Heading, LoggerStatus, HEADING};
use oberon_protocol::{HeaderRef, Payload, Topic};

/// `oberon play LOG --hub ADDR --rate 0 EXTRA...`, off the test's runtime.
async fn play_at_full_speed(log: &Path, hub: &str, extra: &[&str]) -> Output {
    let mut args: Vec<String> = [
        "play",
        log.to_str().expect("utf-8"),
        "--hub",
        hub,
        "--rate",
        "0",
    ]
    .iter()
    .map(|a| a.to_string())
    .collect();
    args.extend(extra.iter().map(|a| a.to_string()));
    tokio::task::spawn_blocking(move || {
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        oberon(&args)
    })
    .await
    .expect("join")
}

/// A log of `n` HEADING frames from `sources` in turn, 10 ms apart.
fn make_log(path: &Path, sources: &[&str], n: u64) {
    let opts = WriterOptions {
        chunk_size: 4096,
        ..WriterOptions::default()
    };
    let mut w = LogWriter::create(path, &opts).expect("create log");
    let t0 = 1_800_000_000_000_000_000u64;
    for i in 0..n {
        let source = sources[(i as usize) % sources.len()];
        let header = HeaderRef {
            name: "HEADING",
            source,
            dest: None,
            seq: i / sources.len() as u64,
            stamp: t0 + i * 10_000_000 - 1_000,
            schema: Heading::SCHEMA,
        };
        let frame = message_frame(
            &header,
            &Heading {
                heading: i as f64 * 0.1,
                sigma: 0.01,
            },
        )
        .expect("frame");
        w.write_frame(t0 + i * 10_000_000, &frame).expect("write");
    }
    w.close().expect("close");
}

/// The middle of the body of the first MCAP chunk record (opcode 0x06)
/// that starts after `offset`, walking the records from the magic.
fn chunk_middle_after(bytes: &[u8], offset: usize) -> usize {
    let mut at = 8;
    while at + 9 <= bytes.len() {
        let op = bytes[at];
        let len = u64::from_le_bytes(bytes[at + 1..at + 9].try_into().expect("8 bytes")) as usize;
        if op == 0x06 && at >= offset && len > 64 {
            return at + 9 + len / 2;
        }
        at += 9 + len;
    }
    panic!("no chunk after byte {offset}");
}

fn count(path: &Path) -> (usize, usize) {
    let (mut ok, mut bad) = (0, 0);
    for item in LogReader::open(path).expect("open") {
        match item {
            Ok(_) => ok += 1,
            Err(_) => bad += 1,
        }
    }
    (ok, bad)
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn sigkill_then_recovery_yields_every_frame_up_to_the_last_flush() {
    let scratch = Scratch::new("log-kill");
    let hub = Hub::start();
    let dir = scratch.path("logs");
    let started = common::start_logger(
        &hub,
        "watcher",
        &[
            "--log-dir",
            dir.to_str().expect("utf-8"),
            "--flush-interval",
            "0.2",
        ],
    )
    .await;
    let (mut status, mut logger) = (started.status, started.proc);
    let sampler = hub.client("sampler").await;
    const N: u64 = 3000;
    for i in 0..N {
        sampler
            .publish(
                &HEADING,
                &Heading {
                    heading: i as f64,
                    sigma: 0.0,
                },
            )
            .await
            .expect("publish");
    }
    assert!(sampler.barrier(Duration::from_secs(5)).await);
    // Wait until the logger says it has written them all...
    within("the logger to write every frame", async {
        loop {
            let s: LoggerStatus = status.recv().await.expect("status").expect("decodes").value;
            if s.messages >= N {
                break;
            }
        }
    })
    .await;
    // ...and past one more flush interval (0.2 s) plus a status period.
    tokio::time::sleep(Duration::from_millis(1200)).await;
    // Then kill it mid-write: a flood is going on.
    let flood = tokio::spawn({
        let sampler = sampler.clone();
        async move {
            for i in N..N + 200_000 {
                if sampler
                    .publish(
                        &HEADING,
                        &Heading {
                            heading: i as f64,
                            sigma: 0.0,
                        },
                    )
                    .await
                    .is_err()
                {
                    break;
                }
            }
        }
    });
    tokio::time::sleep(Duration::from_millis(300)).await;
    logger.kill9();
    flood.abort();

    let file = std::fs::read_dir(&dir)
        .expect("log dir")
        .next()
        .expect("one log")
        .expect("entry")
        .path();
    let (ok, _) = count(&file);
    assert!(
        ok as u64 >= N,
        "the killed log yields {ok} frames, fewer than the {N} flushed"
    );

    let out = oberon(&["log", "recover", file.to_str().expect("utf-8")]);
    assert!(
        out.status.success(),
        "recover failed: {}",
        text(&out.stderr)
    );
    let recovered = oberon_logfile::recover::default_output(&file);
    // The recovered file is a clean log: summary, index, every frame in order.
    let info = oberon(&["log", "info", recovered.to_str().expect("utf-8"), "--json"]);
    assert!(info.status.success(), "{}", text(&info.stderr));
    let info: serde_json::Value = serde_json::from_slice(&info.stdout).expect("info json");
    assert_eq!(info["indexed"], true, "the recovered file has its index");
    let mut seqs = Vec::new();
    for item in LogReader::open(&recovered).expect("open recovered") {
        let rec = item.expect("the recovered file is undamaged");
        let h = rec.frame.header().expect("header");
        if h.source == "sampler" {
            seqs.push(h.seq);
        }
    }
    assert!(seqs.len() as u64 >= N);
    // Every frame up to the last flush, in order, without a hole.
    assert!(
        seqs.iter().enumerate().all(|(i, s)| *s == i as u64),
        "the recovered frames are not a gap-free prefix"
    );
    assert_eq!(info["messages"].as_u64(), Some(ok as u64));
}

#[test]
fn truncated_and_flipped_files_are_reported_and_skipped() {
    let scratch = Scratch::new("log-damage");
    let good = scratch.path("good.mcap");
    make_log(&good, &["sampler"], 2000);
    let bytes = std::fs::read(&good).expect("read");
    let (all, _) = count(&good);
    assert_eq!(all, 2000);

    // Truncated in the middle: earlier chunks are read, the cut is reported.
    let cut = scratch.path("cut.mcap");
    std::fs::write(&cut, &bytes[..bytes.len() / 2]).expect("write");
    let (ok, bad) = count(&cut);
    assert!(
        ok > 0 && ok < 2000 && bad >= 1,
        "truncated: {ok} read, {bad} reported"
    );
    let out = oberon(&["log", "info", cut.to_str().expect("utf-8")]);
    assert!(
        out.status.success(),
        "info on a truncated file: {}",
        text(&out.stderr)
    );
    assert!(text(&out.stdout).contains("not closed cleanly"));
    assert!(
        text(&out.stdout).contains("damage"),
        "{}",
        text(&out.stdout)
    );

    // Bytes flipped in the middle of a chunk: that chunk is skipped, the
    // rest is read, and the CLI reports it without panicking.
    let mut flipped = bytes.clone();
    let mid = chunk_middle_after(&bytes, bytes.len() / 3);
    for b in &mut flipped[mid..mid + 16] {
        *b ^= 0x5a;
    }
    let flip = scratch.path("flip.mcap");
    std::fs::write(&flip, &flipped).expect("write");
    let (ok, bad) = count(&flip);
    assert!(
        bad >= 1 && ok > 1000 && ok < 2000,
        "flipped: {ok} read, {bad} reported"
    );
    let out = oberon(&["log", "cat", flip.to_str().expect("utf-8")]);
    assert!(
        out.status.success(),
        "cat on a damaged file: {}",
        text(&out.stderr)
    );
    assert_eq!(text(&out.stdout).lines().count(), ok);
    assert!(
        text(&out.stderr).contains("skipped"),
        "{}",
        text(&out.stderr)
    );

    // Not a log at all: a clear error naming the file.
    let junk = scratch.path("junk.mcap");
    std::fs::write(&junk, b"hello").expect("write");
    let out = oberon(&["log", "info", junk.to_str().expect("utf-8")]);
    assert!(!out.status.success());
    assert!(
        text(&out.stderr).contains("junk.mcap"),
        "{}",
        text(&out.stderr)
    );
}

/// A 1 MiB tmpfs, unmounted on drop.
struct SmallFs(PathBuf);

impl SmallFs {
    fn mount(dir: &Path) -> Option<SmallFs> {
        let root = Command::new("id")
            .arg("-u")
            .output()
            .ok()
            .is_some_and(|o| text(&o.stdout).trim() == "0");
        if !root {
            return None;
        }
        std::fs::create_dir_all(dir).ok()?;
        let ok = Command::new("mount")
            .args(["-t", "tmpfs", "-o", "size=1m", "tmpfs", dir.to_str()?])
            .stderr(Stdio::null())
            .status()
            .ok()?
            .success();
        ok.then(|| SmallFs(dir.to_owned()))
    }
}

impl Drop for SmallFs {
    fn drop(&mut self) {
        let _ = Command::new("umount").arg(&self.0).status();
    }
}

const BLOB: Topic<Vec<u8>> = Topic::new("BLOB");

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_full_disk_is_a_clear_error_on_the_bus_and_in_the_exit_status() {
    let scratch = Scratch::new("log-full");
    // Needs root for the mount (CI runs as root); the writer path alone is
    // also tested on /dev/full in services/logger/tests/writer.rs.
    let fs = SmallFs::mount(&scratch.path("small"))
        .expect("cannot mount a 1 MiB tmpfs: this test needs root");
    let hub = Hub::start();
    let started = common::start_logger(
        &hub,
        "watcher",
        &[
            "--log-dir",
            fs.0.to_str().expect("utf-8"),
            "--flush-interval",
            "0.2",
        ],
    )
    .await;
    let (mut status, mut logger) = (started.status, started.proc);
    let src = hub.client("blobs").await;
    // Incompressible 100 KB payloads: 3 MB overflow the 1 MiB file system.
    let mut lcg: u64 = 99;
    for _ in 0..30 {
        let blob: Vec<u8> = (0..100_000)
            .map(|_| {
                lcg = lcg
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                (lcg >> 56) as u8
            })
            .collect();
        src.publish(&BLOB, &blob).await.expect("publish");
    }
    let error = within("a LOGGER_STATUS with the error", async {
        loop {
            let s: LoggerStatus = status.recv().await.expect("status").expect("decodes").value;
            if !s.error.is_empty() {
                break s.error;
            }
        }
    })
    .await;
    assert!(
        error.contains("No space left on device"),
        "unclear error: {error}"
    );
    let code = tokio::task::spawn_blocking(move || {
        let status = logger.child.wait().expect("wait");
        let mut stderr = String::new();
        if let Some(mut e) = logger.child.stderr.take() {
            let _ = e.read_to_string(&mut stderr);
        }
        (status, stderr)
    })
    .await
    .expect("join");
    assert!(
        !code.0.success(),
        "the logger must exit non-zero on a full disk"
    );
    assert!(
        code.1.contains("No space left on device"),
        "stderr: {}",
        code.1
    );
    drop(fs);
}

#[test]
fn export_import_round_trip_is_exact_and_mcap_json_opens_in_python() {
    let scratch = Scratch::new("log-export");
    let log = scratch.path("a.mcap");
    make_log(&log, &["sampler", "sonar"], 500);
    let jsonl = scratch.path("a.jsonl");
    let out = oberon(&[
        "log",
        "export",
        log.to_str().expect("utf-8"),
        "--format",
        "jsonl",
        "-o",
        jsonl.to_str().expect("utf-8"),
    ]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let first: serde_json::Value = serde_json::from_str(
        std::fs::read_to_string(&jsonl)
            .expect("jsonl")
            .lines()
            .next()
            .expect("a line"),
    )
    .expect("json");
    for key in ["t", "name", "source", "dest", "seq", "stamp", "payload"] {
        assert!(first.get(key).is_some(), "jsonl line lacks {key}: {first}");
    }
    assert_eq!(first["payload"]["sigma"], 0.01);
    // stdout without -o gives the same lines.
    let out2 = oberon(&["log", "export", log.to_str().expect("utf-8")]);
    assert_eq!(
        text(&out2.stdout),
        std::fs::read_to_string(&jsonl).expect("jsonl")
    );

    let back = scratch.path("b.mcap");
    let out = oberon(&[
        "log",
        "import",
        jsonl.to_str().expect("utf-8"),
        back.to_str().expect("utf-8"),
    ]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let frames = |p: &Path| -> Vec<(u64, Vec<u8>)> {
        LogReader::open(p)
            .expect("open")
            .map(|r| r.expect("undamaged"))
            .map(|r| (r.log_time, r.frame.as_bytes().to_vec()))
            .collect()
    };
    assert_eq!(
        frames(&log),
        frames(&back),
        "export then import is not exact"
    );

    let json_mcap = scratch.path("a.json.mcap");
    let out = oberon(&[
        "log",
        "export",
        log.to_str().expect("utf-8"),
        "--format",
        "mcap-json",
        "-o",
        json_mcap.to_str().expect("utf-8"),
    ]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    // The `mcap` Python library, installed on first use.
    common::python_with("mcap.reader", "mcap");
    let script = r#"
import json, sys
from mcap.reader import make_reader
n = 0
with open(sys.argv[1], "rb") as f:
    r = make_reader(f)
    for schema, channel, message in r.iter_messages():
        assert channel.message_encoding == "json", channel.message_encoding
        assert schema.encoding == "jsonschema", schema.encoding
        json.loads(schema.data)
        v = json.loads(message.data)
        assert "heading" in v and "sigma" in v, v
        n += 1
print(n)
"#;
    let py = Command::new("python3")
        .args(["-c", script, json_mcap.to_str().expect("utf-8")])
        .output()
        .expect("python3");
    assert!(
        py.status.success(),
        "the Python mcap reader failed (is `pip install mcap` done? .ci/run does it): {}",
        text(&py.stderr)
    );
    assert_eq!(text(&py.stdout).trim(), "500");
}

#[test]
fn logs_of_every_compression_open_in_the_python_mcap_reader() {
    let scratch = Scratch::new("log-compressions");
    common::python_with("mcap.reader", "mcap");
    let script = r#"
import sys
from mcap.reader import make_reader
n = 0
with open(sys.argv[1], "rb") as f:
    for schema, channel, message in make_reader(f).iter_messages():
        assert channel.topic == "HEADING", channel.topic
        n += 1
print(n)
"#;
    for compression in [Compression::Lz4, Compression::Zstd, Compression::None] {
        let path = scratch.path(&format!("{compression:?}.mcap"));
        let opts = WriterOptions {
            chunk_size: 4096,
            compression,
            ..WriterOptions::default()
        };
        let mut w = LogWriter::create(&path, &opts).expect("create");
        let sampler = HeaderRef {
            name: "HEADING",
            source: "sampler",
            dest: None,
            seq: 0,
            stamp: 0,
            schema: <Heading as Payload>::SCHEMA,
        };
        for i in 0..3000u64 {
            let header = HeaderRef {
                seq: i,
                stamp: i,
                ..sampler
            };
            let value = Heading {
                heading: i as f64,
                sigma: 0.0,
            };
            let frame = message_frame(&header, &value).expect("frame");
            w.write_frame(1_000 + i, &frame).expect("write");
        }
        w.close().expect("close");
        let py = Command::new("python3")
            .args(["-c", script, path.to_str().expect("utf-8")])
            .output()
            .expect("python3");
        assert!(
            py.status.success(),
            "the Python mcap reader failed on {compression:?}: {}",
            text(&py.stderr)
        );
        assert_eq!(text(&py.stdout).trim(), "3000", "{compression:?}");
    }
}

#[test]
fn log_cat_shows_each_value_with_its_unit() {
    let scratch = Scratch::new("log-cat-units");
    let log = scratch.path("a.mcap");
    make_log(&log, &["sampler"], 3);
    let out = oberon(&["log", "cat", log.to_str().expect("utf-8")]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let lines = text(&out.stdout);
    assert_eq!(lines.lines().count(), 3, "{lines}");
    for (i, line) in lines.lines().enumerate() {
        let heading = format!("heading={} rad", serde_json::json!(i as f64 * 0.1));
        assert!(line.contains(&heading), "{heading:?} not in {line:?}");
        assert!(line.contains("sigma=0.01 rad"), "{line}");
    }
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn playback_refuses_live_sources_unless_forced_and_keeps_stamps_on_request() {
    let scratch = Scratch::new("log-play");
    let log = scratch.path("a.mcap");
    make_log(&log, &["sampler", "sonar"], 40);
    let hub = Hub::start();
    let _live = hub.client("sampler").await;
    let watcher = hub.client("watcher").await;
    let mut sub = watcher.subscribe(&HEADING).from("sonar");
    sub.ready().await;

    let out = play_at_full_speed(&log, &hub.addr, &[]).await;
    assert!(!out.status.success(), "a live source must be refused");
    assert!(
        text(&out.stderr).contains("sampler is live"),
        "{}",
        text(&out.stderr)
    );

    // Only sonar (--from), at full speed, with the recorded stamps.
    let out = play_at_full_speed(&log, &hub.addr, &["--from", "son*", "--original-stamps"]).await;
    assert!(out.status.success(), "{}", text(&out.stderr));
    let t0 = 1_800_000_000_000_000_000u64;
    for i in 0..20u64 {
        let msg = within("a replayed sonar frame", sub.recv())
            .await
            .expect("frame")
            .expect("decodes");
        assert_eq!(msg.header.seq, i);
        assert_eq!(
            msg.header.stamp,
            t0 + (2 * i + 1) * 10_000_000 - 1_000,
            "--original-stamps keeps the stamp"
        );
    }

    // --force replays over the live sampler.
    let mut all = watcher.subscribe(&HEADING).from("sampler");
    all.ready().await;
    let before = oberon_protocol::now_ns();
    let out = play_at_full_speed(&log, &hub.addr, &["--force", "--only", "HEAD*"]).await;
    assert!(out.status.success(), "{}", text(&out.stderr));
    // Re-stamped to now (the default): at rate 0 a batch shares one clock
    // read, and its frames are stamped 1 ns apart, in order.
    let mut last = before;
    for i in 0..20u64 {
        let msg = within("a forced sampler frame", all.recv())
            .await
            .expect("frame")
            .expect("decodes");
        assert_eq!((msg.header.source.as_str(), msg.header.seq), ("sampler", i));
        assert!(
            msg.header.stamp > last && msg.header.stamp <= oberon_protocol::now_ns(),
            "frame {i}: stamp {} not after {last} or in the future",
            msg.header.stamp
        );
        last = msg.header.stamp;
    }
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn rotation_closes_each_file_cleanly_with_the_mission() {
    let scratch = Scratch::new("log-rotate");
    let mission = scratch.path("trial.toml");
    std::fs::write(&mission, "# a mission\nduration = 3\n").expect("mission");
    let hub = Hub::start();
    let dir = scratch.path("logs");
    let started = common::start_logger(
        &hub,
        "watcher",
        &[
            "--log-dir",
            dir.to_str().expect("utf-8"),
            "--mission",
            mission.to_str().expect("utf-8"),
            "--rotate-after",
            "0.5",
            "--flush-interval",
            "0.1",
        ],
    )
    .await;
    let logger = started.proc;
    let sampler = hub.client("sampler").await;
    for i in 0..160u32 {
        sampler
            .publish(
                &HEADING,
                &Heading {
                    heading: f64::from(i),
                    sigma: 0.0,
                },
            )
            .await
            .expect("publish");
        tokio::time::sleep(Duration::from_millis(10)).await;
    }
    assert!(sampler.barrier(Duration::from_secs(5)).await);
    tokio::time::sleep(Duration::from_millis(300)).await;
    let pid = logger.pid().to_string();
    assert!(Command::new("kill")
        .args(["-TERM", &pid])
        .status()
        .expect("kill")
        .success());
    let mut logger = logger;
    assert!(
        tokio::task::spawn_blocking(move || logger.child.wait().expect("wait"))
            .await
            .expect("join")
            .success()
    );

    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .expect("dir")
        .map(|e| e.expect("entry").path())
        .collect();
    files.sort();
    assert!(
        files.len() >= 3,
        "rotation every 0.5 s over ~2 s gave {} files",
        files.len()
    );
    let mut total = 0;
    for f in &files {
        let out = oberon(&["log", "info", f.to_str().expect("utf-8"), "--json"]);
        assert!(out.status.success(), "{}", text(&out.stderr));
        let info: serde_json::Value = serde_json::from_slice(&out.stdout).expect("json");
        assert_eq!(
            info["indexed"],
            true,
            "{} was not closed cleanly",
            f.display()
        );
        assert_eq!(
            info["metadata"]["oberon.mission"]["text"],
            "# a mission\nduration = 3\n"
        );
        assert!(info["metadata"]["oberon.log"]["hub"].as_str() == Some(hub.addr.as_str()));
        for c in info["channels"].as_array().expect("channels") {
            if c["source"] == "sampler" {
                total += c["count"].as_u64().expect("count");
            }
        }
    }
    assert_eq!(total, 160, "every message is in exactly one file");
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn log_info_calls_point_to_point_skips_what_they_are() {
    use oberon_protocol::payloads::{VsiQuery, VSI_QUERY};
    let scratch = Scratch::new("log-p2p");
    let hub = Hub::start();
    let dir = scratch.path("logs");
    let args = [
        "--log-dir",
        dir.to_str().expect("utf-8"),
        "--flush-interval",
        "0.1",
    ];
    let logger = common::start_logger(&hub, "watcher", &args).await.proc;
    let pid = hub.client("pid").await;
    let _vsi = hub.client("vsi").await;
    // Each broadcast is followed by a query to the VSI: a seq the logger never sees.
    for i in 0..20u32 {
        let h = Heading {
            heading: f64::from(i),
            sigma: 0.0,
        };
        pid.publish(&HEADING, &h).await.expect("publish");
        let q = VsiQuery {
            variable: "HEADING".into(),
        };
        pid.send_to("vsi", &VSI_QUERY, &q).await.expect("send_to");
    }
    assert!(pid.barrier(Duration::from_secs(5)).await);
    tokio::time::sleep(Duration::from_millis(300)).await;
    assert!(Command::new("kill")
        .args(["-TERM", &logger.pid().to_string()])
        .status()
        .expect("kill")
        .success());
    let mut logger = logger;
    let ok = tokio::task::spawn_blocking(move || logger.child.wait().expect("wait"))
        .await
        .expect("join");
    assert!(ok.success());
    let file = std::fs::read_dir(&dir)
        .expect("dir")
        .next()
        .expect("a log")
        .expect("entry")
        .path();
    let out = oberon(&["log", "info", file.to_str().expect("utf-8")]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let info = text(&out.stdout);
    assert!(
        info.contains("seq skips: 19 point-to-point, not logged (pid: 19)"),
        "{info}"
    );
    assert!(
        !info.lines().any(|l| l.starts_with("lost")),
        "no loss reported: {info}"
    );
}
