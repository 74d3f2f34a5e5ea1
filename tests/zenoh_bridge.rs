//! End to end: CommHubs bridged through zenoh on loopback (peer mode,
//! explicit tcp/127.0.0.1 endpoints, multicast scouting off).

mod common;

use std::collections::BTreeMap;
use std::time::Duration;

use common::{free_port, within, Hub};
use oberon_protocol::payloads::{Heading, VsiQuery, HEADING, HUB_PROCESS_JOINED, VSI_QUERY};

fn heading(h: f64) -> Heading {
    Heading {
        heading: h,
        sigma: 0.0,
    }
}

fn bridged_hub(listen: Option<u16>, connect: &[u16]) -> Hub {
    let mut args = vec![
        "--listen".to_owned(),
        "127.0.0.1:0".to_owned(),
        "--zenoh".to_owned(),
        "--domain".to_owned(),
        "test".to_owned(),
    ];
    if let Some(port) = listen {
        args.push("--zenoh-listen".into());
        args.push(format!("tcp/127.0.0.1:{port}"));
    }
    for port in connect {
        args.push("--zenoh-connect".into());
        args.push(format!("tcp/127.0.0.1:{port}"));
    }
    let refs: Vec<&str> = args.iter().map(String::as_str).collect();
    Hub::start_with(&refs)
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_subscriber_on_one_hub_receives_a_publisher_on_another_with_filters_intact() {
    let port = free_port();
    let a = bridged_hub(Some(port), &[]);
    let b = bridged_hub(None, &[port]);
    let sampler = a.client("sampler").await;
    let other = a.client("other").await;
    let pid = b.client("pid").await;
    let mut sub = pid.subscribe(&HEADING).from("sampler");
    sub.ready().await;
    common::until_heard(&sampler, &mut sub).await;
    other.publish(&HEADING, &heading(99.0)).await.expect("pub");
    for i in 0..50 {
        sampler
            .publish(&HEADING, &heading(i as f64))
            .await
            .expect("pub");
    }
    for i in 0..50 {
        let m = within("bridged heading", sub.recv())
            .await
            .expect("open")
            .expect("typed");
        assert_eq!(
            m.header.source, "sampler",
            "the source filter holds across the bridge"
        );
        assert_eq!(m.value.heading, i as f64, "FIFO across the bridge");
    }

    // HUB_STATUS on B lists A's processes as on the zenoh side.
    let out = std::process::Command::new(common::OBERON)
        .args(["status", "--json", "--hub", &b.addr])
        .output()
        .expect("status");
    let doc: serde_json::Value = serde_json::from_slice(&out.stdout).expect("json");
    let rows = doc["processes"].as_array().expect("processes");
    assert!(
        rows.iter()
            .any(|p| p["name"] == "sampler" && p["address"] == "zenoh"),
        "{rows:?}"
    );
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn point_to_point_crosses_the_bridge_both_ways() {
    let port = free_port();
    let a = bridged_hub(Some(port), &[]);
    let b = bridged_hub(None, &[port]);
    let watcher = a.client("watcher").await;
    let mut joined = watcher.subscribe(&HUB_PROCESS_JOINED);
    joined.ready().await;
    let vsi = b.client("vsi").await;
    let mut queries = vsi.subscribe(&VSI_QUERY);
    queries.ready().await;
    within("vsi announced on hub A", async {
        loop {
            let m = joined.recv().await.expect("open").expect("typed");
            if m.value.name == "vsi" && m.value.address == "zenoh" {
                return;
            }
        }
    })
    .await;
    let pid = a.client("pid").await;
    let mut answers = pid.subscribe(&VSI_QUERY).from("vsi");
    answers.ready().await;
    let q = VsiQuery {
        variable: "DEPTH".into(),
    };
    pid.send_to("vsi", &VSI_QUERY, &q).await.expect("send");
    let got = within("query across", queries.recv())
        .await
        .expect("open")
        .expect("typed");
    assert_eq!(got.value, q);
    assert_eq!(got.header.source, "pid");
    // And back, to a process that lives only on hub A.
    within("pid announced on hub B", async {
        loop {
            let status = oberon_client::Comms::connect(b.opts("probe"))
                .await
                .expect("probe");
            drop(status);
            let out = std::process::Command::new(common::OBERON)
                .args(["status", "--json", "--hub", &b.addr])
                .output()
                .expect("status");
            if String::from_utf8_lossy(&out.stdout).contains("\"pid\"") {
                return;
            }
            tokio::time::sleep(Duration::from_millis(100)).await;
        }
    })
    .await;
    vsi.send_to("pid", &VSI_QUERY, &q).await.expect("send back");
    let back = within("answer across", answers.recv())
        .await
        .expect("open")
        .expect("typed");
    assert_eq!(back.header.dest.as_deref(), Some("pid"));
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn three_hubs_deliver_once_and_never_loop() {
    let port = free_port();
    let a = bridged_hub(Some(port), &[]);
    let b = bridged_hub(None, &[port]);
    let c = bridged_hub(None, &[port]);
    let publisher = a.client("sampler").await;
    let mut subs = Vec::new();
    for (hub, name) in [(&a, "rx-a"), (&b, "rx-b"), (&c, "rx-c")] {
        let client = hub.client(name).await;
        let mut sub = client.subscribe(&HEADING).from("sampler");
        sub.ready().await;
        subs.push((client, sub));
    }
    for (_, sub) in subs.iter_mut().skip(1) {
        common::until_heard(&publisher, sub).await;
    }
    // Every probe reached every receiver: drain them all.
    tokio::time::sleep(Duration::from_millis(300)).await;
    for (_, sub) in subs.iter_mut() {
        while let Ok(Some(_)) = tokio::time::timeout(Duration::from_millis(100), sub.recv()).await {
        }
    }
    const N: u64 = 200;
    for i in 0..N {
        publisher
            .publish(&HEADING, &heading(i as f64))
            .await
            .expect("pub");
    }
    for (client, sub) in &mut subs {
        let mut counts: BTreeMap<u64, u32> = BTreeMap::new();
        for _ in 0..N {
            let m = within("delivery", sub.recv())
                .await
                .expect("open")
                .expect("typed");
            *counts.entry(m.value.heading as u64).or_default() += 1;
        }
        assert_eq!(
            counts.len() as u64,
            N,
            "{}: every message once",
            client.name()
        );
        assert!(counts.values().all(|&c| c == 1));
        // Nothing more: no duplicate, no echo from another hub.
        let extra = tokio::time::timeout(Duration::from_millis(700), sub.recv()).await;
        assert!(
            extra.is_err(),
            "{}: an extra delivery {extra:?}",
            client.name()
        );
    }
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn the_bridge_recovers_when_a_hub_is_killed_and_restarted() {
    let port = free_port();
    let a = bridged_hub(Some(port), &[]);
    let tcp_port = free_port();
    let start_b = || {
        Hub::start_with(&[
            "--listen",
            &format!("127.0.0.1:{tcp_port}"),
            "--zenoh",
            "--domain",
            "test",
            "--zenoh-connect",
            &format!("tcp/127.0.0.1:{port}"),
        ])
    };
    let mut b = start_b();
    let sampler = a.client("sampler").await;
    let pid = b.client("pid").await;
    let mut sub = pid.subscribe(&HEADING).from("sampler");
    sub.ready().await;
    common::until_heard(&sampler, &mut sub).await;
    b.proc.kill9();
    within("pid notices", async {
        while pid.is_connected() {
            tokio::time::sleep(Duration::from_millis(20)).await;
        }
    })
    .await;
    b = start_b();
    assert!(pid.wait_connected(common::WAIT).await);
    common::until_heard(&sampler, &mut sub).await;
    sampler
        .publish(&HEADING, &heading(42.0))
        .await
        .expect("pub");
    let m = within("after restart", sub.recv())
        .await
        .expect("open")
        .expect("typed");
    assert_eq!(m.value.heading, 42.0);
    drop(b);
}
