//! `oberon bench`: latency, throughput and fan-out through a real hub and
//! real client processes on loopback, with a bare zenoh peer pair measured
//! in the same run as the baseline.

mod floor;
mod hub_roles;
mod procs;
mod scale;
mod scale_plot;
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
    /// One pair's latency and throughput against N idle processes, K
    /// names and F filters per process (not part of `all`).
    Scale,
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
    /// What to measure: latency, throughput, fanout, all (the three), or scale.
    pub pattern: Pattern,
    /// Print `{"results": [...]}`.
    #[arg(long)]
    pub json: bool,
    /// Which paths: hub, zenoh, bridge (hub -> zenoh -> hub), comms (Comms over zenoh), tls, both or all.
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
    /// Latency: also run the same ping-pong through a minimal blocking
    /// relay (in Rust, and its C twin when `cc` is present) and print each
    /// transport's p50 and p99 over the floor's.
    #[arg(long)]
    pub floor: bool,
    /// Scale: idle subscribed connections beside the measured pair.
    #[arg(long, value_delimiter = ',', default_value = "0,10,100,1000")]
    pub processes: Vec<usize>,
    /// Scale: distinct names the hub is shown before the pair runs.
    #[arg(long, value_delimiter = ',', default_value = "10,1000,100000")]
    pub names: Vec<usize>,
    /// Scale: filters every process holds.
    #[arg(long, value_delimiter = ',', default_value = "1,10,100")]
    pub filters: Vec<usize>,
    /// Scale: write the figure here (SVG).
    #[arg(long)]
    pub plot: Option<std::path::PathBuf>,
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
    /// The latency floor's blocking relay, echo and ping (floor.rs).
    FloorRelay,
    FloorEcho,
    FloorPing,
    /// `--peers` idle connections with `--filters` filters each over
    /// `--count` names (bench scale).
    Crowd,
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
    /// Filters the role holds (bench scale): the ones it needs, and as
    /// many more that match nothing.
    #[arg(long, default_value_t = 1)]
    pub filters: usize,
    /// TLS to the hub, checked against this CA.
    #[arg(long)]
    pub tls_ca: Option<std::path::PathBuf>,
}

pub fn run_role(args: RoleArgs) -> anyhow::Result<()> {
    let _log = crate::logging::init("bench");
    match args.role {
        Role::FloorRelay => return floor::relay(args),
        Role::FloorEcho => return floor::echo(args),
        Role::FloorPing => return floor::ping(args),
        _ => {}
    }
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
            Role::Crowd => scale::crowd(args).await,
            Role::FloorRelay | Role::FloorEcho | Role::FloorPing => {
                unreachable!("blocking roles return above")
            }
        }
    };
    if !needs_zenoh_runtime {
        return crate::runtime::block_on_task(role)?;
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
    let mut ratios = Vec::new();
    let patterns: &[Pattern] = match args.pattern {
        Pattern::All => &[Pattern::Latency, Pattern::Throughput, Pattern::Fanout],
        Pattern::Latency => &[Pattern::Latency],
        Pattern::Throughput => &[Pattern::Throughput],
        Pattern::Fanout => &[Pattern::Fanout],
        Pattern::Scale => return run_scale(&args),
    };
    for &pattern in patterns {
        match pattern {
            Pattern::Latency => {
                let mut ours = Vec::new();
                for transport in args.transport.list() {
                    ours.extend(latency(&args, transport, None)?);
                }
                if args.floor {
                    let floors = floor_latency(&args)?;
                    ratios = floor_ratios(&ours, &floors);
                    ours.extend(floors);
                }
                results.extend(ours);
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
            Pattern::All | Pattern::Scale => {}
        }
    }
    if args.json {
        let mut doc = serde_json::json!({ "results": results });
        if args.floor {
            doc["floor_ratios"] = serde_json::to_value(&ratios)?;
        }
        println!("{}", serde_json::to_string_pretty(&doc)?);
    } else {
        print_table(&results);
        print_ratios(&ratios);
    }
    Ok(())
}

fn run_scale(args: &BenchArgs) -> anyhow::Result<()> {
    let results = scale::run(args)?;
    if let Some(path) = &args.plot {
        scale::plot(path, &results)?;
        eprintln!("bench scale: wrote {}", path.display());
    }
    if args.json {
        let doc = serde_json::json!({ "scale": results });
        println!("{}", serde_json::to_string_pretty(&doc)?);
    } else {
        println!(
            "{:<10} {:>6} {:>7} {:>4} {:>9} {:>9} {:>12} {:>6}",
            "sweep", "N", "K", "F", "p50 us", "p99 us", "msgs/s", "lost"
        );
        for r in &results {
            println!(
                "{:<10} {:>6} {:>7} {:>4} {:>9.1} {:>9.1} {:>12.0} {:>6}",
                r.sweep, r.processes, r.names, r.filters, r.p50_us, r.p99_us, r.msgs_per_s, r.lost
            );
        }
    }
    Ok(())
}

/// The floor through the Rust relay, then through the C twin if `cc`
/// builds it (in a directory removed afterwards).
fn floor_latency(args: &BenchArgs) -> anyhow::Result<Vec<BenchResult>> {
    let mut out = latency(args, "floor", None)?;
    let dir = std::env::temp_dir().join(format!("oberon-bench-floor-{}", std::process::id()));
    std::fs::create_dir_all(&dir).with_context(|| format!("cannot create {}", dir.display()))?;
    let c = floor::build_c_relay(&dir);
    let result = match &c {
        Some(exe) => latency(args, "floor-c", Some(exe)),
        None => Ok(Vec::new()),
    };
    let _ = std::fs::remove_dir_all(&dir);
    out.extend(result?);
    Ok(out)
}

/// Each transport's p50 and p99 over the Rust floor's at the same size,
/// and the C floor's over the Rust floor's (the twins should agree).
fn floor_ratios(ours: &[BenchResult], floors: &[BenchResult]) -> Vec<FloorRatio> {
    let mut out = Vec::new();
    for f in floors.iter().filter(|f| f.transport == "floor") {
        let rows = ours
            .iter()
            .chain(floors.iter().filter(|c| c.transport == "floor-c"));
        for r in rows.filter(|r| r.size_bytes == f.size_bytes) {
            if let (Some(p50), Some(p99), Some(f50), Some(f99)) =
                (r.p50_us, r.p99_us, f.p50_us, f.p99_us)
            {
                out.push(FloorRatio {
                    transport: r.transport.clone(),
                    size_bytes: r.size_bytes,
                    p50_over_floor: p50 / f50,
                    p99_over_floor: p99 / f99,
                });
            }
        }
    }
    out
}

#[derive(Debug, serde::Serialize)]
struct FloorRatio {
    transport: String,
    size_bytes: usize,
    p50_over_floor: f64,
    p99_over_floor: f64,
}

fn print_ratios(ratios: &[FloorRatio]) {
    if ratios.is_empty() {
        return;
    }
    println!(
        "\n{:<8} {:>8} {:>12} {:>12}",
        "over floor", "bytes", "p50 ratio", "p99 ratio"
    );
    for r in ratios {
        println!(
            "{:<8} {:>8} {:>12.2} {:>12.2}",
            r.transport, r.size_bytes, r.p50_over_floor, r.p99_over_floor
        );
    }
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

fn latency(
    args: &BenchArgs,
    transport: &str,
    c_relay: Option<&std::path::Path>,
) -> anyhow::Result<Vec<BenchResult>> {
    let mut children = Children::default();
    let (mut sender, mut receiver) = if transport.starts_with("floor") {
        let relay = vec!["--hub".into(), children.relay(c_relay)?];
        (relay.clone(), relay)
    } else {
        meeting_point(&mut children, transport)?
    };
    if transport == "comms" {
        // The echo starts first, so it is the one that listens.
        std::mem::swap(&mut sender, &mut receiver);
    }
    let (echo_role, ping_role) = match transport {
        "zenoh" => (Role::ZenohEcho, Role::ZenohPing),
        "floor" | "floor-c" => (Role::FloorEcho, Role::FloorPing),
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
