//! End to end: `Comms` over zenoh without a hub, alone and beside a
//! bridged hub's TCP processes.

mod common;

use std::time::Duration;

use common::{free_port, within, Hub};
use oberon_client::{Comms, ConnectError, Options, ZenohOptions};
use oberon_protocol::payloads::{Heading, VsiQuery, HEADING, HUB_PROCESS_JOINED, VSI_QUERY};
use oberon_protocol::RefuseReason;

fn heading(h: f64) -> Heading {
    Heading {
        heading: h,
        sigma: 0.0,
    }
}

fn zopts(name: &str, listen: Option<&str>, connect: Option<&str>) -> Options {
    let mut z = ZenohOptions::new("ztest");
    z.listen = listen.map(|e| vec![e.to_owned()]).unwrap_or_default();
    z.connect = connect.map(|e| vec![e.to_owned()]).unwrap_or_default();
    Options::new(name, "unused").zenoh(z)
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn two_processes_on_zenoh_alone_publish_filter_and_send_point_to_point() {
    let endpoint = format!("tcp/127.0.0.1:{}", free_port());
    let sampler = Comms::connect(zopts("sampler", Some(&endpoint), None))
        .await
        .expect("sampler");
    let pid = Comms::connect(zopts("pid", None, Some(&endpoint)))
        .await
        .expect("pid");
    let mut headings = pid.subscribe(&HEADING).from("sampler");
    headings.ready().await;
    let mut others = pid.subscribe(&HEADING).from("sonar");
    others.ready().await;
    common::until_heard(&sampler, &mut headings).await;
    for i in 0..20 {
        sampler
            .publish(&HEADING, &heading(i as f64))
            .await
            .expect("pub");
    }
    for i in 0..20 {
        let m = within("heading", headings.recv())
            .await
            .expect("open")
            .expect("typed");
        assert_eq!(m.value.heading, i as f64);
        assert_eq!(m.header.source, "sampler");
    }
    assert!(
        tokio::time::timeout(Duration::from_millis(300), others.recv())
            .await
            .is_err()
    );

    let mut queries = sampler.subscribe(&VSI_QUERY);
    queries.ready().await;
    let q = VsiQuery {
        variable: "HEADING".into(),
    };
    pid.send_to("sampler", &VSI_QUERY, &q).await.expect("send");
    let got = within("direct", queries.recv())
        .await
        .expect("open")
        .expect("typed");
    assert_eq!(got.value, q);
    assert_eq!(got.header.dest.as_deref(), Some("sampler"));

    // The name check asks the peers reached at join time.
    match Comms::connect(zopts("sampler", None, Some(&endpoint))).await {
        Err(ConnectError::Refused { reason, .. }) => assert_eq!(reason, RefuseReason::NameInUse),
        other => panic!("a second sampler must be refused, got {other:?}"),
    }
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_zenoh_process_and_a_tcp_process_meet_through_a_bridged_hub() {
    let endpoint = format!("tcp/127.0.0.1:{}", free_port());
    let hub = Hub::start_with(&[
        "--listen",
        "127.0.0.1:0",
        "--zenoh",
        "--domain",
        "ztest",
        "--zenoh-listen",
        &endpoint,
    ]);
    let watcher = hub.client("watcher").await;
    let mut joined = watcher.subscribe(&HUB_PROCESS_JOINED);
    joined.ready().await;
    let remote = Comms::connect(zopts("base-station", None, Some(&endpoint)))
        .await
        .expect("zenoh");
    within("the hub sees the zenoh process", async {
        loop {
            let m = joined.recv().await.expect("open").expect("typed");
            if m.value.name == "base-station" {
                assert_eq!(m.value.address, "zenoh");
                return;
            }
        }
    })
    .await;
    // TCP -> zenoh, by broadcast and point to point.
    let sampler = hub.client("sampler").await;
    let mut heard = remote.subscribe(&HEADING).from("sampler");
    heard.ready().await;
    common::until_heard(&sampler, &mut heard).await;
    sampler.publish(&HEADING, &heading(7.0)).await.expect("pub");
    assert_eq!(
        within("tcp to zenoh", heard.recv())
            .await
            .expect("open")
            .expect("ok")
            .value
            .heading,
        7.0
    );
    let mut asked = remote.subscribe(&VSI_QUERY);
    asked.ready().await;
    sampler
        .send_to(
            "base-station",
            &VSI_QUERY,
            &VsiQuery {
                variable: "DEPTH".into(),
            },
        )
        .await
        .expect("send");
    let q = within("direct tcp to zenoh", asked.recv())
        .await
        .expect("open")
        .expect("typed");
    assert_eq!(q.header.source, "sampler");
    // zenoh -> TCP.
    let mut back = sampler.subscribe(&HEADING).from("base-station");
    back.ready().await;
    common::until_heard(&remote, &mut back).await;
    remote.publish(&HEADING, &heading(8.0)).await.expect("pub");
    assert_eq!(
        within("zenoh to tcp", back.recv())
            .await
            .expect("open")
            .expect("ok")
            .value
            .heading,
        8.0
    );
}
