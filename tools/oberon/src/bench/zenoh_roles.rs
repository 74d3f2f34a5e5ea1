//! The baseline: the same patterns over a bare zenoh peer pair (tcp on
//! loopback, multicast scouting off, explicit endpoints), each role its own
//! OS process. Zenoh needs a multi-thread runtime.

use std::collections::HashSet;
use std::time::{Duration, Instant};

use anyhow::Context;
use oberon_protocol::now_ns;
use zenoh::qos::CongestionControl;

use super::hub_roles::{iterations_for, ready, report, report_latency};
use super::stats::{SinkReport, SINK_BATCH};
use super::RoleArgs;

fn zerr(e: zenoh::Error) -> anyhow::Error {
    anyhow::anyhow!("zenoh: {e}")
}

async fn open(listen: Option<&str>, connect: Option<&str>) -> anyhow::Result<zenoh::Session> {
    let mut config = zenoh::Config::default();
    let set = |c: &mut zenoh::Config, k: &str, v: &str| c.insert_json5(k, v).map_err(zerr);
    set(&mut config, "mode", r#""peer""#)?;
    set(&mut config, "scouting/multicast/enabled", "false")?;
    if let Some(ep) = listen {
        set(&mut config, "listen/endpoints", &format!(r#"["{ep}"]"#))?;
    } else {
        set(&mut config, "listen/endpoints", "[]")?;
    }
    if let Some(ep) = connect {
        set(&mut config, "connect/endpoints", &format!(r#"["{ep}"]"#))?;
    }
    zenoh::open(config).await.map_err(zerr)
}

fn endpoint(args: &RoleArgs) -> anyhow::Result<&str> {
    args.endpoint.as_deref().context("--endpoint is required")
}

pub async fn echo(args: RoleArgs) -> anyhow::Result<()> {
    let session = open(Some(endpoint(&args)?), None).await?;
    let pings = session
        .declare_subscriber("oberon/bench/ping")
        .await
        .map_err(zerr)?;
    let pong = session
        .declare_publisher("oberon/bench/pong")
        .congestion_control(CongestionControl::Block)
        .express(true)
        .await
        .map_err(zerr)?;
    ready();
    while let Ok(sample) = pings.recv_async().await {
        if sample.payload().is_empty() {
            break;
        }
        pong.put(sample.payload().clone()).await.map_err(zerr)?;
    }
    Ok(())
}

pub async fn ping(args: RoleArgs) -> anyhow::Result<()> {
    let session = open(None, Some(endpoint(&args)?)).await?;
    let pongs = session
        .declare_subscriber("oberon/bench/pong")
        .await
        .map_err(zerr)?;
    let ping = session
        .declare_publisher("oberon/bench/ping")
        .congestion_control(CongestionControl::Block)
        .express(true)
        .await
        .map_err(zerr)?;
    // Routes take a moment to form: ping until the first pong comes back.
    let deadline = Instant::now() + Duration::from_secs(10);
    loop {
        ping.put(vec![1u8]).await.map_err(zerr)?;
        if tokio::time::timeout(Duration::from_millis(100), pongs.recv_async())
            .await
            .is_ok()
        {
            break;
        }
        anyhow::ensure!(Instant::now() < deadline, "zenoh echo never answered");
    }
    while pongs.try_recv().ok().flatten().is_some() {}
    for &size in &args.sizes {
        let payload = vec![0x5au8; size.max(1)];
        let iterations = iterations_for(size, args.iterations);
        let mut rtts = Vec::with_capacity(iterations);
        for i in 0..(iterations + iterations / 10) {
            let t0 = Instant::now();
            ping.put(payload.clone()).await.map_err(zerr)?;
            tokio::time::timeout(Duration::from_secs(5), pongs.recv_async())
                .await
                .context("no zenoh pong within 5 s")?
                .map_err(zerr)?;
            if i >= iterations / 10 {
                rtts.push(t0.elapsed().as_nanos() as u64);
            }
        }
        report_latency(size, &mut rtts)?;
    }
    ping.put(Vec::<u8>::new()).await.map_err(zerr)?;
    tokio::time::sleep(Duration::from_millis(100)).await;
    Ok(())
}

/// Counts data until the end marker (or 3 s of silence); answers hellos.
pub async fn sink(args: RoleArgs) -> anyhow::Result<()> {
    let session = open(None, Some(endpoint(&args)?)).await?;
    let data = session
        .declare_subscriber("oberon/bench/data")
        .await
        .map_err(zerr)?;
    let control = session
        .declare_subscriber("oberon/bench/hello")
        .await
        .map_err(zerr)?;
    let ack_key = format!("oberon/bench/ack/{}", args.id);
    let mut r = SinkReport::default();
    ready();
    loop {
        tokio::select! {
            hello = control.recv_async() => {
                if hello.is_ok() {
                    session.put(&ack_key, vec![1u8]).await.map_err(zerr)?;
                }
            }
            sample = tokio::time::timeout(Duration::from_secs(3), data.recv_async()) => {
                let Ok(Ok(sample)) = sample else { break };
                // Drain what is waiting, as the hub's sink does (SINK_BATCH).
                let now = now_ns();
                let mut end = sample.payload().is_empty();
                let mut n = u64::from(!end);
                while !end && n < SINK_BATCH as u64 {
                    match data.try_recv() {
                        Ok(Some(next)) if next.payload().is_empty() => end = true,
                        Ok(Some(_)) => n += 1,
                        _ => break,
                    }
                }
                r.count(n, now);
                if end {
                    break;
                }
            }
        }
    }
    report(&r)
}

/// Waits until every sink has answered, then floods with Block congestion
/// control and batching (express off), as zenoh's own throughput test does.
pub async fn flood(args: RoleArgs) -> anyhow::Result<()> {
    let session = open(Some(endpoint(&args)?), None).await?;
    let acks = session
        .declare_subscriber("oberon/bench/ack/*")
        .await
        .map_err(zerr)?;
    let data = session
        .declare_publisher("oberon/bench/data")
        .congestion_control(CongestionControl::Block)
        .express(false)
        .await
        .map_err(zerr)?;
    let mut seen = HashSet::new();
    let deadline = Instant::now() + Duration::from_secs(20);
    while seen.len() < args.peers {
        session
            .put("oberon/bench/hello", vec![1u8])
            .await
            .map_err(zerr)?;
        while let Ok(Ok(sample)) =
            tokio::time::timeout(Duration::from_millis(20), acks.recv_async()).await
        {
            seen.insert(sample.key_expr().as_str().to_owned());
        }
        anyhow::ensure!(
            Instant::now() < deadline,
            "only {} of {} zenoh sinks answered",
            seen.len(),
            args.peers
        );
    }
    // Let the data route settle on every sink before timing.
    tokio::time::sleep(Duration::from_millis(200)).await;
    let payload = zenoh::bytes::ZBytes::from(vec![0xa5u8; args.size]);
    let start = now_ns();
    for _ in 0..args.count {
        data.put(payload.clone()).await.map_err(zerr)?;
    }
    let end = now_ns();
    for _ in 0..3 {
        data.put(Vec::<u8>::new()).await.map_err(zerr)?;
    }
    tokio::time::sleep(Duration::from_millis(500)).await;
    report(&serde_json::json!({"sent": args.count, "start_ns": start, "end_ns": end}))
}
