//! Bench roles that talk through the CommHub, each its own OS process.

use std::io::Write;
use std::time::{Duration, Instant};

use anyhow::Context;
use oberon_client::{Comms, Options, RawMessage, RawSubscription, TlsOptions, ZenohOptions};
use oberon_protocol::now_ns;

use super::stats::{one_way_us, SinkReport, SINK_BATCH};
use super::RoleArgs;

/// Schema id of raw bench bytes (not a bincode type).
pub(crate) const RAW: u32 = oberon_protocol::schema_id("bench-raw", 1);

pub(crate) fn ready() {
    println!("ready");
    let _ = std::io::stdout().flush();
}

/// Reports a ping role's one-way latency at `size` from its round trips.
pub(crate) fn report_latency(size: usize, rtts_ns: &mut [u64]) -> anyhow::Result<()> {
    let (p50, p99) = one_way_us(rtts_ns);
    report(
        &serde_json::json!({"size": size, "p50_us": p50, "p99_us": p99, "samples": rtts_ns.len()}),
    )
}

pub(crate) fn report<T: serde::Serialize>(value: &T) -> anyhow::Result<()> {
    println!("{}", serde_json::to_string(value)?);
    std::io::stdout().flush()?;
    Ok(())
}

pub(crate) async fn connect(name: &str, args: &RoleArgs, big_queue: bool) -> anyhow::Result<Comms> {
    let mut opts = Options::new(name, &args.hub)
        .reconnect(false)
        .outbox_bytes(4 << 20)
        .tls(args.tls_ca.as_ref().map(TlsOptions::new));
    if args.zenoh_listen.is_some() || args.zenoh_connect.is_some() {
        let mut z = ZenohOptions::new("bench");
        z.listen = args.zenoh_listen.iter().cloned().collect();
        z.connect = args.zenoh_connect.iter().cloned().collect();
        opts = opts.zenoh(z);
    }
    if big_queue {
        opts = opts.queue(1 << 22, 1 << 30).subscription_capacity(1 << 16);
    }
    Ok(Comms::connect(opts).await?)
}

/// Answers every BENCH_PING with a BENCH_PONG carrying the same bytes.
pub async fn echo(args: RoleArgs) -> anyhow::Result<()> {
    let comms = connect("bench-echo", &args, false).await?;
    let _extra = super::scale::extra_filters(&comms, args.filters)?;
    let mut pings = comms.subscribe_raw("BENCH_*");
    pings.ready().await;
    ready();
    while let Some(msg) = pings.recv().await {
        let msg = msg?;
        if msg.header().name == "BENCH_STOP" {
            break;
        }
        comms
            .publish_raw("BENCH_PONG", Some("bench-ping"), RAW, msg.payload())
            .await?;
    }
    Ok(())
}

/// Round trips of each size; prints one `{size, rtts}` record per size.
pub async fn ping(args: RoleArgs) -> anyhow::Result<()> {
    let comms = connect("bench-ping", &args, false).await?;
    let _extra = super::scale::extra_filters(&comms, args.filters)?;
    let mut pongs = comms.subscribe_raw("BENCH_PONG");
    pongs.ready().await;
    // Across a bridge the echo is known only once its token arrives: probe.
    let deadline = Instant::now() + Duration::from_secs(10);
    loop {
        comms
            .publish_raw("BENCH_PING", Some("bench-echo"), RAW, &[1])
            .await?;
        if let Ok(Some(_)) = tokio::time::timeout(Duration::from_millis(100), pongs.recv()).await {
            break;
        }
        anyhow::ensure!(Instant::now() < deadline, "bench-echo never answered");
    }
    while let Ok(Some(_)) = tokio::time::timeout(Duration::from_millis(50), pongs.recv()).await {}
    let mut limit = PongLimit::new(Duration::from_secs(5));
    for &size in &args.sizes {
        let payload = vec![0x5au8; size];
        let iterations = iterations_for(size, args.iterations);
        let mut rtts = Vec::with_capacity(iterations);
        for i in 0..(iterations + iterations / 10) {
            let t0 = Instant::now();
            comms
                .publish_raw("BENCH_PING", Some("bench-echo"), RAW, &payload)
                .await?;
            let reply = limit.recv(&mut pongs, t0).await?;
            anyhow::ensure!(reply.payload().len() == size, "pong of wrong size");
            // The first tenth warms caches and the TCP windows.
            if i >= iterations / 10 {
                rtts.push(t0.elapsed().as_nanos() as u64);
            }
        }
        report_latency(size, &mut rtts)?;
    }
    comms
        .publish_raw("BENCH_STOP", Some("bench-echo"), RAW, &[])
        .await?;
    comms.close().await;
    Ok(())
}

/// A pong must come within `limit` of its ping. One timer serves the whole
/// run, re-armed only when it fires, instead of a timeout set and dropped
/// per round trip: that would be the harness's cost, not the bus's.
struct PongLimit {
    limit: Duration,
    timer: std::pin::Pin<Box<tokio::time::Sleep>>,
}

impl PongLimit {
    fn new(limit: Duration) -> PongLimit {
        PongLimit {
            limit,
            timer: Box::pin(tokio::time::sleep(limit)),
        }
    }

    async fn recv(
        &mut self,
        pongs: &mut RawSubscription,
        sent: Instant,
    ) -> anyhow::Result<RawMessage> {
        loop {
            tokio::select! {
                biased;
                reply = pongs.recv() => return Ok(reply.context("hub closed")??),
                () = self.timer.as_mut() => {
                    let due = sent + self.limit;
                    anyhow::ensure!(Instant::now() < due, "no pong within {} s", self.limit.as_secs());
                    self.timer.as_mut().reset(due.into());
                }
            }
        }
    }
}

/// Fewer round trips for big messages keep the run short.
pub fn iterations_for(size: usize, base: usize) -> usize {
    match size {
        0..=1024 => base,
        1025..=16384 => base / 2,
        _ => base / 5,
    }
    .max(10)
}

/// Counts BENCH_DATA until BENCH_END (or 3 s of silence).
pub async fn sink(args: RoleArgs) -> anyhow::Result<()> {
    let name = format!("bench-sink-{}", args.id);
    let comms = connect(&name, &args, true).await?;
    let _extra = super::scale::extra_filters(&comms, args.filters)?;
    let mut data = comms.subscribe_raw("BENCH_*").from("bench-flood");
    data.ready().await;
    ready();
    let mut r = SinkReport::default();
    let mut batch = Vec::with_capacity(SINK_BATCH);
    loop {
        batch.clear();
        match tokio::time::timeout(
            Duration::from_secs(3),
            data.recv_many(&mut batch, SINK_BATCH),
        )
        .await
        {
            Ok(Ok(n)) if n > 0 => {}
            Ok(Err(e)) => return Err(e.into()),
            _ => break,
        }
        let now = now_ns();
        let mut data_frames = 0;
        let mut end = false;
        for frame in &batch {
            match frame.header()?.name {
                "BENCH_END" => end = true,
                "BENCH_PROBE" => {
                    comms
                        .publish_raw("BENCH_READY", Some("bench-flood"), RAW, &[])
                        .await?;
                }
                _ => data_frames += 1,
            }
        }
        r.count(data_frames, now);
        if end {
            break;
        }
    }
    report(&r)
}

/// Publishes `count` messages of `size` bytes as fast as backpressure allows.
pub async fn flood(args: RoleArgs) -> anyhow::Result<()> {
    let comms = connect("bench-flood", &args, false).await?;
    let _extra = super::scale::extra_filters(&comms, args.filters)?;
    // Every sink must be reachable (across a bridge, routes take a moment).
    let mut ready = comms.subscribe_raw("BENCH_READY");
    ready.ready().await;
    let mut answered = std::collections::HashSet::new();
    let deadline = Instant::now() + Duration::from_secs(20);
    while answered.len() < args.peers {
        comms.publish_raw("BENCH_PROBE", None, RAW, &[]).await?;
        while let Ok(Some(m)) = tokio::time::timeout(Duration::from_millis(50), ready.recv()).await
        {
            answered.insert(m?.header().source.to_owned());
        }
        anyhow::ensure!(
            Instant::now() < deadline,
            "only {} of {} sinks answered",
            answered.len(),
            args.peers
        );
    }
    drop(ready);
    let payload = vec![0xa5u8; args.size];
    let start = now_ns();
    for _ in 0..args.count {
        comms.publish_raw("BENCH_DATA", None, RAW, &payload).await?;
    }
    comms.publish_raw("BENCH_END", None, RAW, &[]).await?;
    let end = now_ns();
    comms.close().await;
    report(&serde_json::json!({"sent": args.count, "start_ns": start, "end_ns": end}))
}

/// A paced source for link tests: `count` ticks at `rate` Hz, each carrying
/// its number, so a receiver can count what a network cut lost.
pub async fn ticker(args: RoleArgs) -> anyhow::Result<()> {
    anyhow::ensure!(
        args.rate > 0.0 && args.rate.is_finite(),
        "--rate must be positive"
    );
    let comms = connect("bench-ticker", &args, false).await?;
    ready();
    let mut interval = tokio::time::interval(Duration::from_secs_f64(1.0 / args.rate));
    for tick in 0..args.count {
        interval.tick().await;
        comms
            .publish_raw("BENCH_TICK", None, RAW, &tick.to_le_bytes())
            .await?;
    }
    comms.close().await;
    Ok(())
}
