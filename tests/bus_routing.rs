//! End to end: broadcast, filters, point to point, FIFO, schema checks,
//! through a real `oberon hub` process.

mod common;

use std::collections::BTreeSet;
use std::time::Duration;

use common::{within, Hub};
use oberon_client::{CommsEvent, RecvError};
use oberon_protocol::payloads::{Depth, Heading, VsiQuery, DEPTH, HEADING, VSI_QUERY};
use oberon_protocol::Payload;

fn heading(h: f64) -> Heading {
    Heading {
        heading: h,
        sigma: 0.01,
    }
}

#[tokio::test]
async fn broadcast_reaches_every_matching_process_once_and_never_the_sender() {
    let hub = Hub::start();
    let publisher = hub.client("sampler").await;
    let mut own = publisher.subscribe(&HEADING);
    own.ready().await;
    let mut subs = Vec::new();
    for name in ["pid", "psd", "logger"] {
        let c = hub.client(name).await;
        // Two overlapping filters: still one copy.
        let mut a = c.subscribe(&HEADING);
        let mut b = c.subscribe_raw("HEAD*");
        a.ready().await;
        b.ready().await;
        subs.push((c, a, b));
    }
    for i in 0..10 {
        publisher
            .publish(&HEADING, &heading(i as f64))
            .await
            .expect("publish");
    }
    for (_c, a, b) in &mut subs {
        for i in 0..10 {
            let msg = within("heading", a.recv())
                .await
                .expect("open")
                .expect("typed");
            assert_eq!(msg.value.heading, i as f64);
            assert_eq!(msg.header.source, "sampler");
            let raw = within("raw heading", b.recv())
                .await
                .expect("open")
                .expect("raw");
            assert_eq!(raw.header().seq, msg.header.seq);
        }
    }
    // Nothing came back to the sender.
    assert!(tokio::time::timeout(Duration::from_millis(300), own.recv())
        .await
        .is_err());
}

#[tokio::test]
async fn filters_by_name_glob_and_by_source() {
    let hub = Hub::start();
    let sampler = hub.client("sampler").await;
    let sonar = hub.client("sonar").await;
    let watcher = hub.client("watcher").await;
    let mut by_name = watcher.subscribe_raw("HEAD*");
    let mut by_source = watcher.subscribe_raw("*").from("sampler");
    by_name.ready().await;
    by_source.ready().await;
    // Both filters live on one process, so each frame arrives once and is
    // handed to each local subscription that matches.
    sampler.publish(&HEADING, &heading(1.0)).await.expect("pub");
    sampler
        .publish(
            &DEPTH,
            &Depth {
                depth: 2.0,
                sigma: 0.1,
            },
        )
        .await
        .expect("pub");
    sonar.publish(&HEADING, &heading(3.0)).await.expect("pub");
    sonar
        .publish(
            &DEPTH,
            &Depth {
                depth: 4.0,
                sigma: 0.1,
            },
        )
        .await
        .expect("pub");
    let mut got_name = BTreeSet::new();
    for _ in 0..2 {
        let m = within("by name", by_name.recv())
            .await
            .expect("open")
            .expect("ok");
        got_name.insert((m.header().name.to_owned(), m.header().source.to_owned()));
    }
    assert_eq!(
        got_name,
        BTreeSet::from([
            ("HEADING".into(), "sampler".into()),
            ("HEADING".into(), "sonar".into())
        ])
    );
    let mut got_source = BTreeSet::new();
    for _ in 0..2 {
        let m = within("by source", by_source.recv())
            .await
            .expect("open")
            .expect("ok");
        got_source.insert((m.header().name.to_owned(), m.header().source.to_owned()));
    }
    assert_eq!(
        got_source,
        BTreeSet::from([
            ("DEPTH".into(), "sampler".into()),
            ("HEADING".into(), "sampler".into())
        ])
    );
    assert!(
        tokio::time::timeout(Duration::from_millis(300), by_source.recv())
            .await
            .is_err()
    );
}

#[tokio::test]
async fn point_to_point_ignores_filters_and_unknown_destination_is_an_error() {
    let hub = Hub::start();
    let asker = hub.client("pid").await;
    let vsi = hub.client("vsi").await;
    let bystander = hub.client("psd").await;
    // vsi's filter excludes the asker's source: a direct message comes anyway.
    let mut vsi_in = vsi.subscribe(&VSI_QUERY).from("nobody");
    let mut bystander_in = bystander.subscribe(&VSI_QUERY);
    vsi_in.ready().await;
    bystander_in.ready().await;
    let query = VsiQuery {
        variable: "HEADING".into(),
    };
    asker
        .send_to("vsi", &VSI_QUERY, &query)
        .await
        .expect("send");
    let got = within("direct", vsi_in.recv())
        .await
        .expect("open")
        .expect("typed");
    assert_eq!(got.value, query);
    assert_eq!(got.header.dest.as_deref(), Some("vsi"));
    assert!(
        tokio::time::timeout(Duration::from_millis(300), bystander_in.recv())
            .await
            .is_err()
    );

    let mut events = asker.events();
    let seq = asker
        .send_to("ghost", &VSI_QUERY, &query)
        .await
        .expect("send");
    let error = within("delivery error", async {
        loop {
            if let Ok(CommsEvent::DeliveryError { seq, dest, reason }) = events.recv().await {
                return (seq, dest, reason);
            }
        }
    })
    .await;
    assert_eq!(error.0, seq);
    assert_eq!(error.1, "ghost");
    assert!(error.2.contains("ghost"), "{}", error.2);
}

#[tokio::test]
async fn order_is_fifo_per_source_and_receiver_under_a_flood() {
    let hub = Hub::start();
    let publisher = hub.client("sampler").await;
    // A receiver that wants everything asks for a queue that holds a burst
    // (as the logger does); a smaller one would see counted drops instead.
    let receiver = oberon_client::Comms::connect(hub.opts("logger").queue(1 << 20, 1 << 30))
        .await
        .expect("connect");
    let mut sub = receiver.subscribe(&HEADING).from("sampler");
    sub.ready().await;
    const N: u64 = 20_000;
    let flood = tokio::spawn(async move {
        for i in 0..N {
            publisher
                .publish(&HEADING, &heading(i as f64))
                .await
                .expect("publish");
        }
        publisher
    });
    for i in 0..N {
        let m = within("flood", sub.recv())
            .await
            .expect("open")
            .expect("typed");
        assert_eq!(m.value.heading, i as f64, "message {i} out of order");
        assert_eq!(m.header.seq, i);
    }
    let publisher = flood.await.expect("flood task");
    // Backpressure slowed the flood; nothing was dropped for anyone.
    assert_eq!(receiver.dropped(), 0);
    drop(publisher);
}

#[tokio::test]
async fn a_frame_of_another_schema_is_an_error_item_not_garbage() {
    let hub = Hub::start();
    let publisher = hub.client("sampler").await;
    let receiver = hub.client("pid").await;
    let mut sub = receiver.subscribe(&HEADING);
    sub.ready().await;
    let depth_bytes = oberon_protocol::codec::encode_to_vec(
        &Depth {
            depth: 1.0,
            sigma: 0.1,
        },
        "test",
    )
    .expect("enc");
    publisher
        .publish_raw("HEADING", None, Depth::SCHEMA, &depth_bytes)
        .await
        .expect("pub");
    publisher
        .publish(&HEADING, &heading(7.0))
        .await
        .expect("pub");
    let first = within("mismatch", sub.recv()).await.expect("open");
    match first {
        Err(RecvError::SchemaMismatch { expected, got, .. }) => {
            assert_eq!(expected, Heading::SCHEMA);
            assert_eq!(got, Depth::SCHEMA);
        }
        other => panic!("expected a schema mismatch, got {other:?}"),
    }
    let second = within("next", sub.recv())
        .await
        .expect("open")
        .expect("typed");
    assert_eq!(second.value.heading, 7.0);
}

#[tokio::test]
async fn callback_form_receives_messages() {
    let hub = Hub::start();
    let publisher = hub.client("sampler").await;
    let receiver = hub.client("psd").await;
    let (tx, mut rx) = tokio::sync::mpsc::unbounded_channel();
    let mut sub = receiver.subscribe(&HEADING).from("sampler");
    sub.ready().await;
    let _task = sub.callback(move |m| {
        let _ = tx.send(m.map(|m| m.value.heading));
    });
    publisher
        .publish(&HEADING, &heading(0.25))
        .await
        .expect("pub");
    let got = within("callback", rx.recv())
        .await
        .expect("sent")
        .expect("typed");
    assert_eq!(got, 0.25);
}
