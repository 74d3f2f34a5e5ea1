//! `oberon bench scale`: latency and lossless throughput of one pair
//! through the hub while N other connections are subscribed and idle, the
//! hub has seen K distinct names, and every process holds F filters. One
//! factor moves at a time from a base point (the smallest non-zero N, the
//! smallest K and F): a full grid would take an hour on this machine.

use std::path::Path;

use anyhow::Context;

use super::hub_roles::{connect, ready};
use super::procs::Children;
use super::stats::{aggregate_rate, SinkReport};
use super::{BenchArgs, Role, RoleArgs};

/// One point of the sweep.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Point {
    pub processes: usize,
    pub names: usize,
    pub filters: usize,
}

/// What one point measured, as `--json` prints it.
#[derive(Debug, Clone, serde::Serialize)]
pub struct ScaleResult {
    /// Which factor this point varies: `processes`, `names` or `filters`
    /// (the base point is listed under each).
    pub sweep: &'static str,
    pub processes: usize,
    pub names: usize,
    pub filters: usize,
    pub size_bytes: usize,
    pub p50_us: f64,
    pub p99_us: f64,
    pub msgs_per_s: f64,
    pub lost: u64,
}

/// The points of the three sweeps, each with the factor it varies.
pub fn sweeps(args: &BenchArgs) -> Vec<(&'static str, Point)> {
    let n0 = args.processes.iter().copied().filter(|&n| n > 0).min();
    let base = Point {
        processes: n0.unwrap_or(0),
        names: args.names.iter().copied().min().unwrap_or(10),
        filters: args.filters.iter().copied().min().unwrap_or(1),
    };
    let mut out = Vec::new();
    for &processes in &args.processes {
        out.push(("processes", Point { processes, ..base }));
    }
    for &names in &args.names {
        out.push(("names", Point { names, ..base }));
    }
    for &filters in &args.filters {
        out.push(("filters", Point { filters, ..base }));
    }
    out
}

/// Measures every point, each on a hub of its own; the base point once,
/// reported under every sweep.
pub fn run(args: &BenchArgs) -> anyhow::Result<Vec<ScaleResult>> {
    let mut measured: Vec<(Point, ScaleResult)> = Vec::new();
    let mut out = Vec::new();
    for (sweep, point) in sweeps(args) {
        let result = match measured.iter().find(|(p, _)| *p == point) {
            Some((_, r)) => r.clone(),
            None => {
                eprintln!(
                    "bench scale: N={} K={} F={}",
                    point.processes, point.names, point.filters
                );
                let r = measure(args, point)?;
                measured.push((point, r.clone()));
                r
            }
        };
        out.push(ScaleResult { sweep, ..result });
    }
    Ok(out)
}

fn measure(args: &BenchArgs, point: Point) -> anyhow::Result<ScaleResult> {
    let mut children = Children::default();
    let hub = children.hub(&[])?;
    let (n, k, f) = (
        point.processes.to_string(),
        point.names.to_string(),
        point.filters.to_string(),
    );
    let crowd = children.role(
        Role::Crowd,
        &["--hub", &hub, "--peers", &n, "--count", &k, "--filters", &f],
    )?;
    children.wait_ready(crowd)?;
    let on_hub = ["--hub", hub.as_str(), "--filters", f.as_str()];

    let echo = children.role(Role::Echo, &on_hub)?;
    children.wait_ready(echo)?;
    let (size, iterations) = (args.size.to_string(), args.iterations.to_string());
    let mut ping_args = on_hub.to_vec();
    ping_args.extend(["--sizes", &size, "--iterations", &iterations]);
    let ping = children.role(Role::Ping, &ping_args)?;
    let lines = children.json_lines(ping)?;
    let line = lines
        .first()
        .context("bench scale: the ping printed nothing")?;
    let (p50_us, p99_us) = (
        line["p50_us"].as_f64().context("p50_us")?,
        line["p99_us"].as_f64().context("p99_us")?,
    );

    let mut sink_args = on_hub.to_vec();
    sink_args.extend(["--id", "0"]);
    let sink = children.role(Role::Sink, &sink_args)?;
    children.wait_ready(sink)?;
    let count = args.count.to_string();
    let mut flood_args = on_hub.to_vec();
    flood_args.extend(["--count", &count, "--size", &size, "--peers", "1"]);
    let flood = children.role(Role::Flood, &flood_args)?;
    children.json_lines(flood)?;
    let reports: Vec<SinkReport> = children
        .json_lines(sink)?
        .last()
        .map(|l| serde_json::from_value(l.clone()))
        .transpose()?
        .into_iter()
        .collect();
    let (received, msgs_per_s) = aggregate_rate(&reports);
    Ok(ScaleResult {
        sweep: "",
        processes: point.processes,
        names: point.names,
        filters: point.filters,
        size_bytes: args.size,
        p50_us,
        p99_us,
        msgs_per_s,
        lost: args.count.saturating_sub(received),
    })
}

/// Name `i` of the K the hub is shown.
fn scale_name(i: usize) -> String {
    format!("SCALE_{i}")
}

/// The crowd role: `--peers` connections, each with `--filters` exact-name
/// filters spread over `--count` names, then one message under each of the
/// names; ready once the hub has routed them all; then idle until killed.
pub async fn crowd(args: RoleArgs) -> anyhow::Result<()> {
    let names = (args.count as usize).max(1);
    let mut held = Vec::with_capacity(args.peers);
    for i in 0..args.peers {
        let comms = connect(&format!("bench-crowd-{i}"), &args, false).await?;
        let mut inbox = comms.inbox();
        for j in 0..args.filters {
            inbox.add(&scale_name((i * args.filters + j) % names), "*")?;
        }
        held.push((comms, inbox));
    }
    let mut connections = Vec::with_capacity(held.len());
    for (comms, inbox) in held {
        anyhow::ensure!(inbox.ready().await, "bench crowd: a filter was not applied");
        connections.push(comms);
        // The crowd reads what its filters take, so no queue fills at the hub.
        let mut inbox = inbox;
        tokio::spawn(async move { while inbox.recv().await.is_some() {} });
    }
    let namer = connect("bench-crowd-namer", &args, false).await?;
    for i in 0..names {
        namer
            .publish_raw(&scale_name(i), None, super::hub_roles::RAW, &[0])
            .await?;
    }
    anyhow::ensure!(
        namer.barrier(std::time::Duration::from_secs(30)).await,
        "bench crowd: the hub did not answer after the names"
    );
    ready();
    std::future::pending::<()>().await;
    Ok(())
}

/// `filters - 1` filters that match nothing the bench sends, held as long
/// as the returned inbox lives: the measured pair holds F filters too.
pub fn extra_filters(
    comms: &oberon_client::Comms,
    filters: usize,
) -> anyhow::Result<oberon_client::Inbox> {
    let mut inbox = comms.inbox();
    for j in 1..filters {
        inbox.add(&format!("SCALE_PAIR_{j}"), "*")?;
    }
    Ok(inbox)
}

/// The figure: latency (p50, p99) and throughput against each factor.
pub fn plot(path: &Path, results: &[ScaleResult]) -> anyhow::Result<()> {
    super::scale_plot::write(path, results)
}
