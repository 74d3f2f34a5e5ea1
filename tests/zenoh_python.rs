//! A plain zenoh program (Python, eclipse-zenoh from PyPI; `.ci/run`
//! installs it) talks to the suite through a bridged hub using only the
//! documented key and frame scheme.

mod common;

use std::io::{BufRead, BufReader};
use std::process::{Command, Stdio};
use std::time::Duration;

use common::{free_port, within, Hub};
use oberon_protocol::payloads::{Heading, HEADING};
use oberon_protocol::{Payload, Topic};

const PY_NOTE: Topic<String> = Topic::new("PY_NOTE");

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_python_zenoh_client_reads_and_writes_frames_by_the_documented_scheme() {
    common::python_with("zenoh", "eclipse-zenoh==1.10.2");
    let port = free_port();
    let endpoint = format!("tcp/127.0.0.1:{port}");
    let hub = Hub::start_with(&[
        "--listen",
        "127.0.0.1:0",
        "--zenoh",
        "--domain",
        "pytest",
        "--zenoh-listen",
        &endpoint,
    ]);
    let script = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/python/zenoh_peer.py");
    let mut python = common::Proc {
        child: Command::new("python3")
            .args([script, &endpoint, "pytest"])
            .stdout(Stdio::piped())
            .stderr(Stdio::inherit())
            .spawn()
            .expect("run python3"),
    };
    let stdout = python.child.stdout.take().expect("stdout");
    let sampler = hub.client("sampler").await;
    let listener = hub.client("listener").await;
    let mut notes = listener.subscribe(&PY_NOTE).from("py-client");
    notes.ready().await;

    let reader = tokio::task::spawn_blocking(move || {
        let mut line = String::new();
        BufReader::new(stdout).read_line(&mut line).map(|_| line)
    });
    // Publish until the Python side has its first sample and answers.
    let line = within("python to decode a HEADING", async {
        loop {
            sampler
                .publish(
                    &HEADING,
                    &Heading {
                        heading: 1.25,
                        sigma: 0.5,
                    },
                )
                .await
                .expect("pub");
            tokio::time::sleep(Duration::from_millis(100)).await;
            if reader.is_finished() {
                return reader.await.expect("join").expect("read");
            }
        }
    })
    .await;
    let seen: serde_json::Value = serde_json::from_str(&line).expect("python printed JSON");
    assert_eq!(seen["key"], "oberon/pytest/msg/HEADING/sampler");
    assert_eq!(seen["name"], "HEADING");
    assert_eq!(seen["source"], "sampler");
    assert_eq!(seen["dest"], serde_json::Value::Null);
    assert_eq!(seen["schema"].as_u64(), Some(u64::from(Heading::SCHEMA)));
    assert_eq!(
        seen["heading_schema"], seen["schema"],
        "the documented schema hash"
    );
    assert_eq!(seen["heading"], 1.25);
    assert_eq!(seen["sigma"], 0.5);

    let note = within("a frame built in Python", notes.recv())
        .await
        .expect("open")
        .expect("typed");
    assert_eq!(note.value, "hello from python");
    assert_eq!(note.header.source, "py-client");
}
