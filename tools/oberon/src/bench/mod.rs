//! `oberon bench`: latency, throughput and fan-out through a real hub and
//! real client processes on loopback, with a bare zenoh peer pair measured
//! in the same run as the baseline.

mod hub_roles;
mod procs;
pub mod stats;
mod tls_certs;
mod zenoh_roles;

use anyhow::Context;
use clap::{Args, ValueEnum};

use procs::{free_port, Children};
use stats::{aggregate_rate, BenchResult, SinkReport};

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Pattern {
    Latency,
    Throughput,
    Fanout,
    All,
}

/// What to measure: through one hub, over bare zenoh (the baseline), or
/// TCP client -> hub -> zenoh -> hub -> TCP client (the bridge).
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Transports {
    /// hub and zenoh
    Both,
    Hub,
    Zenoh,
    Bridge,
    /// Comms over zenoh without a hub
    Comms,
    /// hub, zenoh, bridge and comms
    All,
    /// hub over plain TCP and over TLS, side by side (a throwaway
    /// certificate made with the openssl command line tool)
    Tls,
}

impl Transports {
    fn list(self) -> &'static [&'static str] {
        match self {
            Transports::Both => &["hub", "zenoh"],
            Transports::Hub => &["hub"],
            Transports::Zenoh => &["zenoh"],
            Transports::Bridge => &["bridge"],
            Transports::Comms => &["comms"],
            Transports::All => &["hub", "zenoh", "bridge", "comms"],
            Transports::Tls => &["hub", "tls"],
        }
    }
}

#[derive(Debug, Args)]
pub struct BenchArgs {
    pub pattern: Pattern,
    /// Print `{"results": [...]}`.
    #[arg(long)]
    pub json: bool,
    #[arg(long, value_enum, default_value = "both")]
    pub transport: Transports,
    /// Messages per throughput or fan-out run.
    #[arg(long, default_value_t = 1_000_000)]
    pub count: u64,
    /// Round trips per latency size (fewer for large sizes).
    #[arg(long, default_value_t = 10_000)]
    pub iterations: usize,
    /// Latency payload sizes, bytes.
    #[arg(long, value_delimiter = ',', default_value = "8,100,1000,10000,100000")]
    pub sizes: Vec<usize>,
    /// Payload size for throughput and fan-out, bytes.
    #[arg(long, default_value_t = 100)]
    pub size: usize,
    /// Receivers in the fan-out pattern.
    #[arg(long, default_value_t = 8)]
    pub subscribers: usize,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Role {
    Echo,
    Ping,
    Sink,
    Flood,
    ZenohEcho,
    ZenohPing,
    ZenohSink,
    ZenohFlood,
    /// Publishes BENCH_TICK (payload: the tick number, u64 LE) at --rate Hz.
    Ticker,
}

/// A bench role, run by `oberon bench-role` in its own process.
#[derive(Debug, Clone, Args)]
pub struct RoleArgs {
    pub role: Role,
    #[arg(long, default_value = oberon_client::DEFAULT_HUB)]
    pub hub: String,
    #[arg(long)]
    pub endpoint: Option<String>,
    /// Comms over zenoh without a hub: listen here.
    #[arg(long)]
    pub zenoh_listen: Option<String>,
    /// Comms over zenoh without a hub: connect here.
    #[arg(long)]
    pub zenoh_connect: Option<String>,
    #[arg(long, default_value_t = 100)]
    pub size: usize,
    #[arg(long, value_delimiter = ',', default_value = "100")]
    pub sizes: Vec<usize>,
    #[arg(long, default_value_t = 1000)]
    pub count: u64,
    #[arg(long, default_value_t = 1000)]
    pub iterations: usize,
    #[arg(long, default_value_t = 0)]
    pub id: usize,
    #[arg(long, default_value_t = 1)]
    pub peers: usize,
    /// Ticks per second (ticker).
    #[arg(long, default_value_t = 100.0)]
    pub rate: f64,
    /// TLS to the hub, checked against this CA.
    #[arg(long)]
    pub tls_ca: Option<std::path::PathBuf>,
}

pub fn run_role(args: RoleArgs) -> anyhow::Result<()> {
    let _log = crate::logging::init("bench");
    let needs_zenoh_runtime = args.zenoh_listen.is_some()
        || args.zenoh_connect.is_some()
        || matches!(
            args.role,
            Role::ZenohEcho | Role::ZenohPing | Role::ZenohSink | Role::ZenohFlood
        );
    let role = async move {
        match args.role {
            Role::Echo => hub_roles::echo(args).await,
            Role::Ping => hub_roles::ping(args).await,
            Role::Sink => hub_roles::sink(args).await,
            Role::Flood => hub_roles::flood(args).await,
            Role::ZenohEcho => zenoh_roles::echo(args).await,
            Role::ZenohPing => zenoh_roles::ping(args).await,
            Role::ZenohSink => zenoh_roles::sink(args).await,
            Role::ZenohFlood => zenoh_roles::flood(args).await,
            Role::Ticker => hub_roles::ticker(args).await,
        }
    };
    if !needs_zenoh_runtime {
        return crate::runtime::block_on(role)?;
    }
    // zenoh needs a multi-thread runtime.
    let runtime = tokio::runtime::Builder::new_multi_thread()
        .worker_threads(1)
        .enable_all()
        .build()?;
    runtime.block_on(role)
}

pub fn run(args: BenchArgs) -> anyhow::Result<()> {
    let _log = crate::logging::init("bench");
    let mut results = Vec::new();
    let patterns: &[Pattern] = match args.pattern {
        Pattern::All => &[Pattern::Latency, Pattern::Throughput, Pattern::Fanout],
        Pattern::Latency => &[Pattern::Latency],
        Pattern::Throughput => &[Pattern::Throughput],
        Pattern::Fanout => &[Pattern::Fanout],
    };
    for &pattern in patterns {
        match pattern {
            Pattern::Latency => {
                for transport in args.transport.list() {
                    results.extend(latency(&args, transport)?);
                }
            }
            Pattern::Throughput | Pattern::Fanout => {
                let subscribers = if pattern == Pattern::Fanout {
                    args.subscribers
                } else {
                    1
                };
                for transport in args.transport.list() {
                    results.push(flood(&args, transport, subscribers)?);
                }
            }
            Pattern::All => {}
        }
    }
    if args.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&serde_json::json!({ "results": results }))?
        );
    } else {
        print_table(&results);
    }
    Ok(())
}

fn latency_record(transport: &str, line: &serde_json::Value) -> anyhow::Result<BenchResult> {
    Ok(BenchResult {
        pattern: "latency".into(),
        transport: transport.into(),
        size_bytes: line["size"].as_u64().context("size")? as usize,
        p50_us: line["p50_us"].as_f64(),
        p99_us: line["p99_us"].as_f64(),
        samples: line["samples"].as_u64(),
        ..BenchResult::default()
    })
}

fn sizes_arg(args: &BenchArgs) -> String {
    args.sizes
        .iter()
        .map(|s| s.to_string())
        .collect::<Vec<_>>()
        .join(",")
}

/// Where the roles of one transport meet: the arguments of the sending
/// side and of the receiving side (two bridged hubs for "bridge").
fn meeting_point(
    children: &mut Children,
    transport: &str,
) -> anyhow::Result<(Vec<String>, Vec<String>)> {
    Ok(match transport {
        "hub" => {
            let hub = vec!["--hub".into(), children.hub(&[])?];
            (hub.clone(), hub)
        }
        "tls" => {
            let certs = tls_certs::ThrowawayCerts::make()?;
            let (cert, key) = (
                certs.cert.display().to_string(),
                certs.key.display().to_string(),
            );
            let addr = children.hub(&["--tls-cert", &cert, "--tls-key", &key])?;
            let hub = vec![
                "--hub".into(),
                addr,
                "--tls-ca".into(),
                certs.ca.display().to_string(),
            ];
            children.keep(certs);
            (hub.clone(), hub)
        }
        "bridge" => {
            let zenoh = format!("tcp/127.0.0.1:{}", free_port()?);
            let sender =
                children.hub(&["--zenoh", "--domain", "bench", "--zenoh-listen", &zenoh])?;
            let receiver =
                children.hub(&["--zenoh", "--domain", "bench", "--zenoh-connect", &zenoh])?;
            (vec!["--hub".into(), sender], vec!["--hub".into(), receiver])
        }
        "comms" => {
            // The flood listens and its sinks connect (latency swaps them).
            let endpoint = format!("tcp/127.0.0.1:{}", free_port()?);
            (
                vec!["--zenoh-listen".into(), endpoint.clone()],
                vec!["--zenoh-connect".into(), endpoint],
            )
        }
        _ => {
            let endpoint = vec![
                "--endpoint".into(),
                format!("tcp/127.0.0.1:{}", free_port()?),
            ];
            (endpoint.clone(), endpoint)
        }
    })
}

fn with_args<'a>(base: &'a [String], extra: &[&'a str]) -> Vec<&'a str> {
    base.iter()
        .map(String::as_str)
        .chain(extra.iter().copied())
        .collect()
}

fn latency(args: &BenchArgs, transport: &str) -> anyhow::Result<Vec<BenchResult>> {
    let mut children = Children::default();
    let (mut sender, mut receiver) = meeting_point(&mut children, transport)?;
    if transport == "comms" {
        // The echo starts first, so it is the one that listens.
        std::mem::swap(&mut sender, &mut receiver);
    }
    let (echo_role, ping_role) = match transport {
        "zenoh" => (Role::ZenohEcho, Role::ZenohPing),
        _ => (Role::Echo, Role::Ping),
    };
    let echo = children.role(echo_role, &with_args(&receiver, &[]))?;
    children.wait_ready(echo)?;
    let (sizes, iterations) = (sizes_arg(args), args.iterations.to_string());
    let ping = children.role(
        ping_role,
        &with_args(&sender, &["--sizes", &sizes, "--iterations", &iterations]),
    )?;
    children
        .json_lines(ping)?
        .iter()
        .map(|line| latency_record(transport, line))
        .collect()
}

fn flood_record(args: &BenchArgs, transport: &str, sinks: &[SinkReport]) -> BenchResult {
    let (received, rate) = aggregate_rate(sinks);
    let expected = args.count * sinks.len() as u64;
    let fanout = sinks.len() > 1;
    BenchResult {
        pattern: if fanout { "fanout" } else { "throughput" }.into(),
        transport: transport.into(),
        size_bytes: args.size,
        msgs_per_s: (!fanout).then_some(rate),
        deliveries_per_s: fanout.then_some(rate),
        lost: Some(expected.saturating_sub(received)),
        subscribers: Some(sinks.len() as u32),
        ..BenchResult::default()
    }
}

fn sink_reports(children: &mut Children, sinks: Vec<usize>) -> anyhow::Result<Vec<SinkReport>> {
    sinks
        .into_iter()
        .map(|s| {
            let lines = children.json_lines(s)?;
            let line = lines.last().context("sink printed no report")?;
            Ok(serde_json::from_value(line.clone())?)
        })
        .collect()
}

/// One publisher flooding `subscribers` sinks; each sink reports its count.
fn flood(args: &BenchArgs, transport: &str, subscribers: usize) -> anyhow::Result<BenchResult> {
    let mut children = Children::default();
    let (sender, receiver) = meeting_point(&mut children, transport)?;
    let (count, size, peers) = (
        args.count.to_string(),
        args.size.to_string(),
        subscribers.to_string(),
    );
    let flood_args = with_args(
        &sender,
        &["--count", &count, "--size", &size, "--peers", &peers],
    );
    // Over zenoh the flood listens and waits for its sinks; through a hub
    // the sinks subscribe first.
    let zenoh_flood = match transport {
        "zenoh" => Some(children.role(Role::ZenohFlood, &flood_args)?),
        "comms" => Some(children.role(Role::Flood, &flood_args)?),
        _ => None,
    };
    let mut sinks = Vec::new();
    for id in 0..subscribers {
        let role = if transport == "zenoh" {
            Role::ZenohSink
        } else {
            Role::Sink
        };
        let id = id.to_string();
        let sink = children.role(role, &with_args(&receiver, &["--id", &id]))?;
        children.wait_ready(sink)?;
        sinks.push(sink);
    }
    let flood = match zenoh_flood {
        Some(f) => f,
        None => children.role(Role::Flood, &flood_args)?,
    };
    children.json_lines(flood)?;
    let reports = sink_reports(&mut children, sinks)?;
    Ok(flood_record(args, transport, &reports))
}

fn print_table(results: &[BenchResult]) {
    println!(
        "{:<11} {:<6} {:>8} {:>9} {:>9} {:>14} {:>8}",
        "pattern", "via", "bytes", "p50 us", "p99 us", "msgs/s", "lost"
    );
    for r in results {
        let rate = r.msgs_per_s.or(r.deliveries_per_s);
        println!(
            "{:<11} {:<6} {:>8} {:>9} {:>9} {:>14} {:>8}",
            r.pattern,
            r.transport,
            r.size_bytes,
            r.p50_us.map(|v| format!("{v:.1}")).unwrap_or_default(),
            r.p99_us.map(|v| format!("{v:.1}")).unwrap_or_default(),
            rate.map(|v| format!("{v:.0}")).unwrap_or_default(),
            r.lost.map(|v| v.to_string()).unwrap_or_default(),
        );
    }
}
