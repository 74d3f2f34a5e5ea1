//! End to end: refusals, permissions, slow and dead peers, restarts and
//! hostile bytes, through real `oberon` processes.

mod common;

use std::time::Duration;

use bytes::BytesMut;
use common::{free_port, within, Hub, Proc};
use oberon_client::{Comms, CommsEvent, ConnectError, Options};
use oberon_protocol::control::{encode_hello_with_version, Hello, HelloReply};
use oberon_protocol::frame::split_frame;
use oberon_protocol::payloads::{
    Heading, HubProcessLeft, HubStatus, HEADING, HUB_PROCESS_JOINED, HUB_PROCESS_LEFT, HUB_STATUS,
};
use oberon_protocol::{HeaderRef, Overflow, Payload, RefuseReason};
use tokio::io::{AsyncReadExt, AsyncWriteExt};
use tokio::net::TcpStream;

fn heading(h: f64) -> Heading {
    Heading {
        heading: h,
        sigma: 0.01,
    }
}

fn hello(name: &str) -> Hello {
    Hello {
        name: name.into(),
        version: "test".into(),
        token: None,
        replay: false,
        queue_frames: 64,
        queue_bytes: 1 << 20,
        overflow: Overflow::DropOldest,
    }
}

/// Opens a raw connection and completes a handshake by hand.
async fn raw_client(addr: &str, hello_frame: BytesMut) -> (TcpStream, HelloReply) {
    let mut stream = TcpStream::connect(addr).await.expect("connect");
    stream.write_all(&hello_frame).await.expect("write hello");
    let mut buf = BytesMut::new();
    let frame = loop {
        if let Some(f) = split_frame(&mut buf, 1 << 20).expect("valid reply") {
            break f;
        }
        let n = stream.read_buf(&mut buf).await.expect("read");
        assert!(n > 0, "hub closed before replying");
    };
    (stream, HelloReply::decode(&frame).expect("reply decodes"))
}

async fn next_left(
    sub: &mut oberon_client::Subscription<HubProcessLeft>,
    name: &str,
) -> HubProcessLeft {
    within("HUB_PROCESS_LEFT", async {
        loop {
            let m = sub.recv().await.expect("open").expect("typed");
            if m.value.name == name {
                return m.value;
            }
        }
    })
    .await
}

#[tokio::test]
async fn a_second_process_with_a_taken_name_is_refused() {
    let hub = Hub::start();
    let _first = hub.client("sonar").await;
    match Comms::connect(hub.opts("sonar")).await {
        Err(ConnectError::Refused {
            reason, message, ..
        }) => {
            assert_eq!(reason, RefuseReason::NameInUse);
            assert!(message.contains("sonar"), "{message}");
        }
        other => panic!("expected refusal, got {other:?}"),
    }
    match Comms::connect(hub.opts("commhub")).await {
        Err(ConnectError::Refused { reason, .. }) => assert_eq!(reason, RefuseReason::BadName),
        other => panic!("expected refusal, got {other:?}"),
    }
}

#[tokio::test]
async fn a_closed_process_name_may_connect_again_at_once() {
    let hub = Hub::start();
    // close() returns once the hub has let go of the name: a reconnect
    // right after it is never refused, however the two processes' threads
    // are scheduled.
    for round in 0..30 {
        let comms = match Comms::connect(hub.opts("again")).await {
            Ok(comms) => comms,
            Err(e) => panic!("round {round}: the closed name was still taken: {e}"),
        };
        comms
            .publish(&HEADING, &heading(round as f64))
            .await
            .expect("published");
        comms.close().await;
    }
}

#[tokio::test]
async fn only_a_replay_connection_may_send_under_another_source() {
    let hub = Hub::start();
    let watcher = hub.client("pid").await;
    let mut sub = watcher.subscribe(&HEADING).from("sampler");
    sub.ready().await;
    let payload = oberon_protocol::codec::encode_to_vec(&heading(1.0), "test").expect("enc");
    let forged = HeaderRef {
        name: "HEADING",
        source: "sampler",
        dest: None,
        seq: 41,
        stamp: 1,
        schema: Heading::SCHEMA,
    };

    let impostor = hub.client("impostor").await;
    let mut events = impostor.events();
    impostor
        .send_with_header(&forged, &payload)
        .await
        .expect("queued");
    let refused = within("delivery error", async {
        loop {
            if let Ok(CommsEvent::DeliveryError { seq, reason, .. }) = events.recv().await {
                return (seq, reason);
            }
        }
    })
    .await;
    assert_eq!(refused.0, 41);
    assert!(refused.1.contains("replay"), "{}", refused.1);
    assert!(tokio::time::timeout(Duration::from_millis(300), sub.recv())
        .await
        .is_err());

    let player = Comms::connect(hub.opts("playback").replay(true))
        .await
        .expect("replay connect");
    player
        .send_with_header(&forged, &payload)
        .await
        .expect("queued");
    let m = within("replayed", sub.recv())
        .await
        .expect("open")
        .expect("typed");
    assert_eq!(m.header.source, "sampler");
    assert_eq!(m.header.seq, 41);
}

#[tokio::test]
async fn a_slow_receiver_does_not_stall_others_and_its_drops_are_counted() {
    let hub = Hub::start();
    let publisher = hub.client("sonar").await;
    // Never reads: a one-slot subscription and a 32-frame hub queue.
    let slow = Comms::connect(hub.opts("slow").queue(32, 1 << 20).subscription_capacity(1))
        .await
        .expect("connect");
    let mut slow_sub = slow.subscribe_raw("SONAR_DATA");
    slow_sub.ready().await;
    let fast = Comms::connect(hub.opts("fast").queue(1 << 20, 1 << 30))
        .await
        .expect("connect");
    let mut fast_sub = fast.subscribe_raw("SONAR_DATA");
    fast_sub.ready().await;
    let status = hub.client("watcher").await;
    let mut statuses = status.subscribe(&HUB_STATUS);
    statuses.ready().await;

    const N: u64 = 20_000;
    let blob = vec![7u8; 1000];
    let fast_reader = tokio::spawn(async move {
        let mut got = 0u64;
        while got < N {
            let m = within("fast receiver", fast_sub.recv())
                .await
                .expect("open")
                .expect("raw");
            assert_eq!(
                m.header().seq,
                got,
                "fast receiver lost or reordered a frame"
            );
            got += 1;
        }
        got
    });
    for _ in 0..N {
        publisher
            .publish_raw("SONAR_DATA", None, 1, &blob)
            .await
            .expect("publish");
    }
    assert_eq!(fast_reader.await.expect("reader"), N);

    let drops = within("drops in HUB_STATUS", async {
        loop {
            let s: HubStatus = statuses.recv().await.expect("open").expect("typed").value;
            if let Some(p) = s.processes.iter().find(|p| p.name == "slow") {
                if p.drops > 0 {
                    return p.drops;
                }
            }
        }
    })
    .await;
    assert!(drops > 0 && drops < N, "drops {drops}");
    // The slow receiver, once it reads, is told about its loss.
    let mut events = slow.events();
    drop(slow_sub);
    let mut sub2 = slow.subscribe_raw("NOTHING");
    let _ = tokio::time::timeout(Duration::from_millis(10), sub2.recv()).await;
    let told = within("Dropped notice", async {
        loop {
            if slow.dropped() > 0 {
                return slow.dropped();
            }
            let _ = tokio::time::timeout(Duration::from_millis(100), events.recv()).await;
        }
    })
    .await;
    assert!(told > 0);
}

#[tokio::test]
async fn a_client_killed_with_sigkill_leaves_and_nothing_else_changes() {
    let hub = Hub::start();
    let watcher = hub.client("watcher").await;
    let mut joined = watcher.subscribe(&HUB_PROCESS_JOINED);
    let mut left = watcher.subscribe(&HUB_PROCESS_LEFT);
    joined.ready().await;
    left.ready().await;
    let publisher = hub.client("sampler").await;
    let mut sub = watcher.subscribe(&HEADING);
    sub.ready().await;

    let mut spy = Proc::spawn(&["spy", "--hub", &hub.addr]);
    let spy_name = format!("spy-{}", spy.pid());
    within("spy joins", async {
        loop {
            let m = joined.recv().await.expect("open").expect("typed");
            if m.value.name == spy_name {
                break;
            }
        }
    })
    .await;
    spy.kill9();
    let gone = next_left(&mut left, &spy_name).await;
    assert!(!gone.reason.is_empty());

    publisher
        .publish(&HEADING, &heading(5.0))
        .await
        .expect("pub");
    let m = within("traffic after the kill", sub.recv())
        .await
        .expect("open")
        .expect("typed");
    assert_eq!(m.value.heading, 5.0);
}

#[tokio::test]
async fn clients_reconnect_and_resubscribe_after_a_hub_restart() {
    let port = free_port();
    let listen = format!("127.0.0.1:{port}");
    let mut hub = Hub::start_with(&["--listen", &listen]);
    let publisher = hub.client("sampler").await;
    let receiver = hub.client("pid").await;
    let mut sub = receiver.subscribe(&HEADING).from("sampler");
    sub.ready().await;
    publisher
        .publish(&HEADING, &heading(1.0))
        .await
        .expect("pub");
    assert_eq!(
        within("before", sub.recv())
            .await
            .expect("open")
            .expect("ok")
            .value
            .heading,
        1.0
    );

    hub.proc.kill9();
    within("both notice", async {
        while publisher.is_connected() || receiver.is_connected() {
            tokio::time::sleep(Duration::from_millis(20)).await;
        }
    })
    .await;
    hub = Hub::start_with(&["--listen", &listen]);
    assert!(publisher.wait_connected(common::WAIT).await);
    assert!(receiver.wait_connected(common::WAIT).await);
    // Re-subscription is asynchronous: keep publishing until one arrives.
    let got = within("after restart", async {
        loop {
            publisher
                .publish(&HEADING, &heading(2.0))
                .await
                .expect("pub");
            if let Ok(Some(m)) = tokio::time::timeout(Duration::from_millis(100), sub.recv()).await
            {
                return m.expect("typed").value.heading;
            }
        }
    })
    .await;
    assert_eq!(got, 2.0);
    drop(hub);
}

#[tokio::test]
async fn a_malformed_frame_closes_only_its_own_connection() {
    let hub = Hub::start();
    let watcher = hub.client("watcher").await;
    let mut left = watcher.subscribe(&HUB_PROCESS_LEFT);
    left.ready().await;
    let publisher = hub.client("sampler").await;
    let mut sub = watcher.subscribe(&HEADING);
    sub.ready().await;

    for (name, junk) in [
        ("oversized", {
            let mut b = BytesMut::new();
            b.extend_from_slice(&u32::MAX.to_le_bytes());
            b
        }),
        ("badheader", {
            let mut b = BytesMut::new();
            b.extend_from_slice(&7u32.to_le_bytes());
            b.extend_from_slice(&5u16.to_le_bytes());
            b.extend_from_slice(&[0xff; 5]);
            b
        }),
    ] {
        let mut frame = BytesMut::new();
        hello(name).encode(&mut frame).expect("enc");
        let (mut stream, reply) = raw_client(&hub.addr, frame).await;
        assert!(matches!(reply, HelloReply::Welcome { .. }), "{reply:?}");
        stream.write_all(&junk).await.expect("write junk");
        let gone = next_left(&mut left, name).await;
        assert!(
            gone.reason.contains("malformed"),
            "{name}: reason {:?}",
            gone.reason
        );
        // The hub closed the socket.
        let mut rest = Vec::new();
        let _ = within("close", stream.read_to_end(&mut rest)).await;
    }
    publisher
        .publish(&HEADING, &heading(3.0))
        .await
        .expect("pub");
    assert_eq!(
        within("others unaffected", sub.recv())
            .await
            .expect("open")
            .expect("ok")
            .value
            .heading,
        3.0
    );
    let status = oberon_cli_status(&hub.addr);
    assert!(
        status.contains("malformed"),
        "status shows the incident: {status}"
    );
}

fn oberon_cli_status(addr: &str) -> String {
    let out = std::process::Command::new(common::OBERON)
        .args(["status", "--hub", addr, "--json"])
        .output()
        .expect("run status");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

#[tokio::test]
async fn a_protocol_mismatch_says_which_side_to_upgrade() {
    let hub = Hub::start();
    let mut frame = BytesMut::new();
    encode_hello_with_version(&mut frame, &hello("future"), 3).expect("enc");
    let (_stream, reply) = raw_client(&hub.addr, frame).await;
    match reply {
        HelloReply::Refused { reason, message } => {
            assert_eq!(reason, RefuseReason::ProtocolMismatch { client: 3, hub: 2 });
            assert!(message.contains("upgrade the hub"), "{message}");
        }
        other => panic!("expected refusal, got {other:?}"),
    }
}

/// A protocol-1 client (varint layout, the suite before protocol 2) is
/// refused at the handshake and told to upgrade; nothing it sends is read
/// as protocol 2.
#[tokio::test]
async fn a_protocol_1_client_is_told_to_upgrade() {
    let hub = Hub::start();
    let body = oberon_protocol::codec::encode_to_vec_in(
        oberon_protocol::codec::Layout::Varint,
        &hello("old-helm"),
        "hello",
    )
    .expect("enc");
    let mut payload = b"OBRN".to_vec();
    payload.extend_from_slice(&1u16.to_le_bytes());
    payload.extend_from_slice(&body);
    let mut frame = BytesMut::new();
    frame.extend_from_slice(&(2 + payload.len() as u32).to_le_bytes());
    frame.extend_from_slice(&0u16.to_le_bytes());
    frame.extend_from_slice(&payload);
    let (_stream, reply) = raw_client(&hub.addr, frame).await;
    match reply {
        HelloReply::Refused { reason, message } => {
            assert_eq!(reason, RefuseReason::ProtocolMismatch { client: 1, hub: 2 });
            assert!(message.contains("upgrade the client"), "{message}");
        }
        other => panic!("expected refusal, got {other:?}"),
    }
}

#[tokio::test]
async fn a_peer_that_stops_answering_pings_is_dropped() {
    let hub = Hub::start_with(&["--listen", "127.0.0.1:0", "--ping-timeout", "2"]);
    let watcher = Comms::connect(hub.opts("watcher")).await.expect("connect");
    let mut left = watcher.subscribe(&HUB_PROCESS_LEFT);
    left.ready().await;
    let mut frame = BytesMut::new();
    hello("silent").encode(&mut frame).expect("enc");
    let (_stream, reply) = raw_client(&hub.addr, frame).await;
    assert!(matches!(reply, HelloReply::Welcome { .. }));
    let gone = next_left(&mut left, "silent").await;
    assert!(gone.reason.contains("ping timeout"), "{:?}", gone.reason);
}

#[tokio::test]
async fn non_loopback_needs_a_token_and_a_wrong_token_is_refused() {
    let out = std::process::Command::new(common::OBERON)
        .args(["hub", "--listen", "0.0.0.0:0"])
        .output()
        .expect("run hub");
    assert!(!out.status.success(), "hub must refuse to start");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("token"), "{err}");

    let dir = std::env::temp_dir().join(format!("oberon-token-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    let token_file = dir.join("token");
    std::fs::write(&token_file, "s3cret\n").expect("write token");
    let hub = Hub::start_with(&[
        "--listen",
        "127.0.0.1:0",
        "--token-file",
        token_file.to_str().expect("utf8"),
    ]);
    let wrong =
        Comms::connect(Options::new("intruder", &hub.addr).token(Some("guess".into()))).await;
    match wrong {
        Err(ConnectError::Refused { reason, .. }) => assert_eq!(reason, RefuseReason::AuthFailed),
        other => panic!("expected auth refusal, got {other:?}"),
    }
    let none = Comms::connect(Options::new("anonymous", &hub.addr)).await;
    assert!(matches!(
        none,
        Err(ConnectError::Refused {
            reason: RefuseReason::AuthFailed,
            ..
        })
    ));
    let right =
        Comms::connect(Options::new("friend", &hub.addr).token(Some("s3cret".into()))).await;
    assert!(right.is_ok(), "{right:?}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[tokio::test]
async fn without_reconnect_a_lost_hub_ends_every_subscription() {
    let mut hub = Hub::start();
    let client = Comms::connect(hub.opts("oneshot").reconnect(false))
        .await
        .expect("connect");
    let mut sub = client.subscribe(&HEADING);
    sub.ready().await;
    hub.proc.kill9();
    assert!(within("the stream to end", sub.recv()).await.is_none());
    let late = client.subscribe(&HEADING).recv().await;
    assert!(
        late.is_none(),
        "a subscription made after the end ends at once"
    );
    let err = client
        .publish(&HEADING, &heading(0.0))
        .await
        .expect_err("closed");
    assert!(err.to_string().contains("closed"), "{err}");
}
