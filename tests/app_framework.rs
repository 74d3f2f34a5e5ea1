//! The App framework against a real hub: one inbox in the hub's order across
//! names, decoding once with wrong-schema frames counted and never delivered,
//! ticks on the mission clock, APP_STATUS, and the drain at shutdown.

mod common;

use std::time::Duration;

use common::{within, Hub};
use oberon_app::{App, AppError, Context, Mail, Setup, Tick};
use oberon_protocol::payloads::{Depth, Heading, APP_STATUS, DEPTH, HEADING};
use oberon_protocol::Topic;
use tokio::sync::{mpsc, oneshot};

/// Records what it is handed and reports it when it stops.
struct Recorder {
    seen: Vec<(String, u64)>,
    ticks: u32,
    tick_time: f64,
    done: mpsc::UnboundedSender<Report>,
}

#[derive(Debug)]
struct Report {
    seen: Vec<(String, u64)>,
    ticks: u32,
    tick_time: f64,
    now: f64,
}

impl App for Recorder {
    type Settings = mpsc::UnboundedSender<Report>;

    async fn start(done: Self::Settings, ctx: &mut Context) -> Result<Self, AppError> {
        ctx.subscribe(&HEADING).from("pub*");
        ctx.subscribe(&DEPTH);
        ctx.every(0.5);
        Ok(Recorder {
            seen: Vec::new(),
            ticks: 0,
            tick_time: 0.0,
            done,
        })
    }

    async fn on_mail(&mut self, _ctx: &mut Context, mail: &Mail) -> Result<(), AppError> {
        // The value is there, typed, for the message's own topic only.
        let n = match (mail.get(&HEADING), mail.get(&DEPTH)) {
            (Some(h), None) => h.heading as u64,
            (None, Some(d)) => d.depth as u64,
            other => panic!("mail decoded as {other:?}"),
        };
        self.seen.push((mail.name().to_owned(), n));
        Ok(())
    }

    async fn on_tick(&mut self, _ctx: &mut Context, tick: Tick) -> Result<(), AppError> {
        self.ticks += 1;
        self.tick_time += tick.dt;
        Ok(())
    }

    async fn on_stop(&mut self, ctx: &mut Context) -> Result<(), AppError> {
        let _ = self.done.send(Report {
            seen: std::mem::take(&mut self.seen),
            ticks: self.ticks,
            tick_time: self.tick_time,
            now: ctx.now(),
        });
        Ok(())
    }
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn one_inbox_in_hub_order_bad_schema_counted_ticks_on_mission_time_and_drained() {
    let hub = Hub::start();
    let (done_tx, mut done_rx) = mpsc::unbounded_channel();
    let (stop_tx, stop_rx) = oneshot::channel::<()>();
    let setup = Setup::new(hub.opts("recorder"), 4.0);
    // An app runs on one thread (its futures need not be Send), as a process does.
    let app = std::thread::spawn(move || {
        let rt = tokio::runtime::Builder::new_current_thread()
            .enable_all()
            .build()
            .expect("runtime");
        rt.block_on(oberon_app::run::<Recorder>(setup, done_tx, async {
            let _ = stop_rx.await;
        }))
    });
    let publisher = hub.client("pubber").await;
    let status_reader = hub.client("status-reader").await;
    let mut statuses = status_reader.subscribe(&APP_STATUS).from("recorder");
    statuses.ready().await;
    // Wait until the recorder's filters are in place: its first APP_STATUS.
    within("the recorder's first APP_STATUS", statuses.recv()).await;

    // Interleaved names, and a HEADING name carrying a DEPTH payload.
    let mut sent = Vec::new();
    burst(&publisher, 0..200, &mut sent).await;
    // Wait for a report that saw the whole first burst.
    assert!(publisher.barrier(Duration::from_secs(5)).await);
    let status = within("an APP_STATUS after the burst", async {
        loop {
            let s = statuses.recv().await.expect("open").expect("decodes").value;
            if s.mail >= 200 {
                return s;
            }
        }
    })
    .await;
    // A second burst, and the stop as soon as the hub has routed it: the
    // inbox drains before the app stops.
    burst(&publisher, 200..300, &mut sent).await;
    assert!(publisher.barrier(Duration::from_secs(5)).await);
    stop_tx.send(()).expect("the app runs");
    let report = within("the recorder's report", done_rx.recv())
        .await
        .expect("a report");
    let ended = tokio::task::spawn_blocking(move || app.join())
        .await
        .expect("joined");
    ended.expect("no panic").expect("the app ends cleanly");

    assert_eq!(report.seen.len(), sent.len(), "every message once");
    assert_eq!(report.seen, sent, "in the hub's order");
    assert_eq!(
        status.bad_mail, 4,
        "the four HEADING frames with a Depth payload: {status:?}"
    );
    assert_eq!(status.mail, 200, "{status:?}");
    assert!(
        status.warnings.iter().any(|w| w.contains("schema")),
        "{status:?}"
    );
    assert_eq!(
        status.tick_rate_wanted, 8.0,
        "0.5 mission s at 4x: {status:?}"
    );
    // Ticks are on mission time: their dt add up to the mission time elapsed.
    assert!(report.ticks >= 2, "{report:?}");
    assert!(
        (report.tick_time - report.now).abs() < 0.75,
        "ticks cover the mission time: {report:?}"
    );
}

/// Publishes messages `range`, a third DEPTH and the rest HEADING, with a
/// HEADING carrying a Depth payload every 50; `sent` gets the good ones.
async fn burst(
    publisher: &oberon_client::Comms,
    range: std::ops::Range<u64>,
    sent: &mut Vec<(String, u64)>,
) {
    const FAKE_HEADING: Topic<Depth> = Topic::new("HEADING");
    for i in range {
        if i % 3 == 0 {
            publisher
                .publish(
                    &DEPTH,
                    &Depth {
                        depth: i as f64,
                        sigma: 0.0,
                    },
                )
                .await
                .expect("publish");
            sent.push(("DEPTH".to_owned(), i));
        } else {
            publisher
                .publish(
                    &HEADING,
                    &Heading {
                        heading: i as f64,
                        sigma: 0.0,
                    },
                )
                .await
                .expect("publish");
            sent.push(("HEADING".to_owned(), i));
        }
        if i % 50 == 0 {
            publisher
                .publish(
                    &FAKE_HEADING,
                    &Depth {
                        depth: -1.0,
                        sigma: 0.0,
                    },
                )
                .await
                .expect("publish");
        }
    }
}
