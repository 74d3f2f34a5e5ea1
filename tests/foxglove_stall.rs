//! A Foxglove client that subscribes to everything and then never reads,
//! while the suite runs and a flooder adds 32 KB messages: the server's
//! memory stays bounded (VmRSS of the `oberon foxglove` process), the
//! client is dropped and counted, and other clients keep being served.

mod foxglove_support;
mod suite_support;

use std::collections::BTreeMap;
use std::time::{Duration, Instant};

use foxglove_support::{node, rss_kb, urls};
use oberon_client::{Comms, Options};
use oberon_protocol::payloads::KeyValues;
use oberon_protocol::Topic;
use suite_support::Launch;

const FLOOD: Topic<KeyValues> = Topic::new("FOXTEST_FLOOD");

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_client_that_never_reads_is_dropped_and_memory_stays_bounded() {
    let dir = std::env::temp_dir().join(format!("oberon-foxglove-stall-{}", std::process::id()));
    let logs = dir.display().to_string();
    let mut l = Launch::start(&[
        "--set",
        "foxglove.listen=127.0.0.1:0",
        "--set",
        "psd.listen=127.0.0.1:0",
        "--set",
        "mission.duration=120",
        "--log-dir",
        &logs,
    ]);
    l.wait_hub();
    let line = l.wait_line("the Foxglove URL", Duration::from_secs(30), |l| {
        l.contains("foxglove | foxglove: open ws://")
    });
    let (url, _) = urls(&line);
    let pid = l
        .started()
        .into_iter()
        .find(|(n, _)| n == "foxglove")
        .map(|(_, p)| p)
        .expect("the foxglove process's pid");
    let base = rss_kb(pid).expect("VmRSS");

    // The flood first, so that its channel is in the client's first advertise.
    let flooder = Comms::connect(Options::new("fox-test-flood", &l.hub))
        .await
        .expect("join");
    let mut fields = BTreeMap::new();
    fields.insert("blob".to_owned(), "x".repeat(32 * 1024));
    let value = KeyValues { fields };
    flooder.publish(&FLOOD, &value).await.expect("publish");
    tokio::time::sleep(Duration::from_millis(500)).await;
    let flood = tokio::spawn(async move {
        let end = Instant::now() + Duration::from_secs(25);
        let mut n = 0u64;
        while Instant::now() < end {
            flooder.publish(&FLOOD, &value).await.expect("publish");
            n += 1;
            if n % 16 == 0 {
                tokio::time::sleep(Duration::from_millis(5)).await;
            }
        }
        n
    });
    let u = url.clone();
    let stall =
        tokio::task::spawn_blocking(move || node(&["stall", &u, "30"], Duration::from_secs(60)));

    // Memory sampled on a thread of its own until the drop is reported
    // and for five seconds more.
    let sampling = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(true));
    let sampler = {
        let on = sampling.clone();
        std::thread::spawn(move || {
            let mut peak = base;
            while on.load(std::sync::atomic::Ordering::Relaxed) {
                if let Some(kb) = rss_kb(pid) {
                    peak = peak.max(kb);
                }
                std::thread::sleep(Duration::from_millis(200));
            }
            peak
        })
    };
    let start = Instant::now();
    let line = tokio::task::block_in_place(|| {
        l.wait_line(
            "the stalled client to be dropped",
            Duration::from_secs(40),
            |l| l.contains("dropped client"),
        )
    });
    let dropped_at = start.elapsed();
    assert!(line.contains("1 client(s) dropped so far"), "{line}");
    tokio::time::sleep(Duration::from_secs(5)).await;
    sampling.store(false, std::sync::atomic::Ordering::Relaxed);
    let peak = sampler.join().expect("sampler");
    // Bounded: the client's queue (16 MiB), the socket's write buffer
    // (16 MiB) and the bus side's queue, not the flood's size.
    let sent = flood.await.expect("flood");
    let grown_mb = peak.saturating_sub(base) / 1024;
    eprintln!(
        "stall: dropped after {dropped_at:?}; VmRSS {base} kB at start, peak {peak} kB (+{grown_mb} MB); {sent} flood messages of 32 KB ({} MB)",
        sent * 32 / 1024
    );
    assert!(
        sent * 32 / 1024 > 2 * grown_mb + 64,
        "the flood was too small to prove a bound"
    );
    assert!(grown_mb < 96, "VmRSS grew by {grown_mb} MB");
    // Others are still served.
    let u = url.clone();
    let s = tokio::task::spawn_blocking(move || node(&["sdk", &u, "3"], Duration::from_secs(30)))
        .await
        .expect("node");
    assert!(s["counts"]["/HEADING"].as_u64().unwrap_or(0) > 0, "{s}");
    let _ = stall.await;
    let _ = std::fs::remove_dir_all(&dir);
}
