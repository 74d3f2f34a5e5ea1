//! The VSI over a real hub (in process, on port 0): it stores what is
//! broadcast and what is sent to it, and answers VSI_QUERY point to point.

use std::time::Duration;

use oberon_client::{Comms, Options};
use oberon_hub::{Hub, HubConfig};
use oberon_protocol::payloads::{Depth, Heading, VsiQuery, DEPTH, HEADING, VSI_QUERY, VSI_REPLY};
use oberon_protocol::Topic;

async fn hub() -> (String, tokio::sync::oneshot::Sender<()>) {
    let hub = Hub::bind(HubConfig {
        listen: "127.0.0.1:0".into(),
        ..HubConfig::default()
    })
    .await
    .expect("bind");
    let addr = hub.local_addr().to_string();
    let (tx, rx) = tokio::sync::oneshot::channel::<()>();
    tokio::spawn(hub.run(async {
        let _ = rx.await;
    }));
    (addr, tx)
}

async fn ask(
    comms: &Comms,
    replies: &mut oberon_client::Subscription<oberon_protocol::payloads::VsiReply>,
    var: &str,
) -> oberon_protocol::payloads::VsiReply {
    comms
        .send_to(
            "vsi",
            &VSI_QUERY,
            &VsiQuery {
                variable: var.into(),
            },
        )
        .await
        .expect("send");
    tokio::time::timeout(Duration::from_secs(5), replies.recv())
        .await
        .expect("a reply within 5 s")
        .expect("open")
        .expect("decodes")
        .value
}

#[tokio::test]
async fn stores_broadcasts_and_fed_variables_and_answers_queries() {
    let (addr, _stop) = hub().await;
    let (stop_vsi, vsi_stopped) = tokio::sync::oneshot::channel::<()>();
    let setup = oberon_app::Setup::new(Options::new("vsi", &addr), 1.0);
    // The app is not Send (it runs on one thread): a local set runs it.
    let local = tokio::task::LocalSet::new();
    local
        .run_until(async {
            let vsi = tokio::task::spawn_local(oberon_app::run::<oberon_vsi::Vsi>(
                setup,
                oberon_vsi::Settings::default(),
                async {
                    let _ = vsi_stopped.await;
                },
            ));
            let sampler = Comms::connect(Options::new("sampler", &addr))
                .await
                .expect("connect");
            let asker = Comms::connect(Options::new("asker", &addr))
                .await
                .expect("connect");
            let mut replies = asker.subscribe(&VSI_REPLY);
            replies.ready().await;

            // Unknown before anything arrives (waits for the vsi to be up).
            let r = loop {
                asker
                    .send_to(
                        "vsi",
                        &VSI_QUERY,
                        &VsiQuery {
                            variable: "HEADING".into(),
                        },
                    )
                    .await
                    .ok();
                if let Ok(Some(Ok(m))) =
                    tokio::time::timeout(Duration::from_millis(200), replies.recv()).await
                {
                    break m.value;
                }
            };
            assert!(!r.found && r.value.is_nan());

            sampler
                .publish(
                    &HEADING,
                    &Heading {
                        heading: 0.7,
                        sigma: 0.01,
                    },
                )
                .await
                .expect("publish");
            sampler
                .publish(
                    &DEPTH,
                    &Depth {
                        depth: 1.2,
                        sigma: 0.02,
                    },
                )
                .await
                .expect("publish");
            // A variable fed point to point, of a generic type.
            const SALINITY: Topic<f64> = Topic::new("SALINITY");
            sampler
                .send_to("vsi", &SALINITY, &35.1)
                .await
                .expect("send");
            sampler.barrier(Duration::from_secs(2)).await;
            tokio::time::sleep(Duration::from_millis(100)).await;

            let h = ask(&asker, &mut replies, "HEADING").await;
            assert!(h.found);
            assert_eq!(
                (h.value, h.sigma, h.source.as_str()),
                (0.7, 0.01, "sampler")
            );
            assert!(h.age >= 0.0 && h.age < 5.0);
            let d = ask(&asker, &mut replies, "DEPTH").await;
            assert_eq!(d.value, 1.2);
            let s = ask(&asker, &mut replies, "SALINITY").await;
            assert!(s.found);
            assert_eq!(s.value, 35.1);
            let n = ask(&asker, &mut replies, "NO_SUCH_THING").await;
            assert!(!n.found);
            assert_eq!(n.variable, "NO_SUCH_THING");

            let _ = stop_vsi.send(());
            tokio::time::timeout(Duration::from_secs(5), vsi)
                .await
                .expect("the vsi stops on shutdown")
                .expect("joins")
                .expect("runs cleanly");
        })
        .await;
}
