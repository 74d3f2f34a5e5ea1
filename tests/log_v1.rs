//! A log written before wire protocol 2 (tests/data/v1, varint layout)
//! still reads and plays: the reader rewrites its frames in this build's
//! protocol, so export gives back exactly what the old build exported, and
//! playback delivers the same values to a protocol-2 subscriber.

mod common;

use std::path::Path;
use std::process::{Command, Stdio};

use common::{within, Hub, OBERON};
use oberon_protocol::payloads::HEADING;
use serde_json::Value;

const LOG: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/tests/data/v1/pool-trial-v1.mcap"
);
const OLD_EXPORT: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/tests/data/v1/pool-trial-v1.jsonl"
);

fn lines(text: &str) -> Vec<Value> {
    text.lines()
        .filter(|l| !l.trim().is_empty())
        .map(|l| serde_json::from_str(l).expect("a JSON line"))
        .collect()
}

#[test]
fn a_protocol_1_log_exports_what_the_protocol_1_build_exported() {
    let out = Command::new(OBERON)
        .args([
            "log",
            "export",
            LOG,
            "--format",
            "jsonl",
            "--exclude",
            "SONAR_PING",
        ])
        .stdin(Stdio::null())
        .output()
        .expect("run oberon log export");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let now = lines(&String::from_utf8_lossy(&out.stdout));
    let then = lines(&std::fs::read_to_string(OLD_EXPORT).expect("old export"));
    assert_eq!(now.len(), then.len(), "every message, none lost or added");
    assert!(now.len() > 2000, "the fixture has its messages");
    for (i, (a, b)) in now.iter().zip(&then).enumerate() {
        assert_eq!(a, b, "message {i} differs");
    }
}

#[test]
fn log_info_names_the_protocol_of_the_log() {
    let out = Command::new(OBERON)
        .args(["log", "info", LOG])
        .output()
        .expect("run oberon log info");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("oberon.log.protocol = 1"), "{text}");
    assert!(text.contains("HEADING"), "{text}");
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_protocol_1_log_plays_to_a_protocol_2_subscriber() {
    let then = lines(&std::fs::read_to_string(OLD_EXPORT).expect("old export"));
    let expected: Vec<(u64, f64, f64)> = then
        .iter()
        .filter(|m| m["name"] == "HEADING")
        .map(|m| {
            let p = &m["payload"];
            (
                m["seq"].as_u64().expect("seq"),
                p["heading"].as_f64().expect("heading"),
                p["sigma"].as_f64().expect("sigma"),
            )
        })
        .collect();
    assert!(expected.len() > 400);

    let hub = Hub::start();
    let watcher = hub.client("watcher").await;
    let mut sub = watcher.subscribe(&HEADING).from("sampler");
    sub.ready().await;
    let addr = hub.addr.clone();
    let play = tokio::task::spawn_blocking(move || {
        Command::new(OBERON)
            .args([
                "play", LOG, "--hub", &addr, "--rate", "0", "--only", "HEADING",
            ])
            .stdin(Stdio::null())
            .env("RUST_LOG", "warn")
            .output()
            .expect("run oberon play")
    });
    for (seq, heading, sigma) in &expected {
        let msg = within("a replayed HEADING", sub.recv())
            .await
            .expect("frame")
            .expect("decodes as a protocol-2 Heading");
        assert_eq!(msg.header.seq, *seq);
        assert_eq!((msg.value.heading, msg.value.sigma), (*heading, *sigma));
    }
    let out = play.await.expect("join");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(Path::new(LOG).exists());
}
