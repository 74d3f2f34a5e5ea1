//! `oberon spy`: live messages, decoded where the type is known and shown
//! with their units, with the rate of each name (as MOOS's uXMS); `--json`
//! keeps the payload as JSON (SI units and radians).

use std::collections::BTreeMap;
use std::io::Write;
use std::time::{Duration, Instant};

use clap::Args;
use oberon_client::{Comms, RawMessage};
use oberon_logfile::export::{to_hex, FieldUnits};
use oberon_protocol::payloads::payload_to_json;

use super::client_args::ClientArgs;

#[derive(Debug, Args)]
pub struct SpyArgs {
    #[command(flatten)]
    pub client: ClientArgs,
    /// Message names to show (globs, default every name; a message matching
    /// several shows once).
    #[arg(value_name = "NAME_GLOB")]
    pub name_globs: Vec<String>,
    #[command(flatten)]
    pub filters: super::name_globs::LiveFilters,
    /// One JSON object per line.
    #[arg(long)]
    pub json: bool,
    /// Exit after this many messages.
    #[arg(long)]
    pub count: Option<u64>,
    /// Exit after this many seconds.
    #[arg(long)]
    pub duration: Option<f64>,
}

/// Messages per second of one name over the last whole second.
#[derive(Debug)]
struct NameRate {
    window_start: Instant,
    in_window: u64,
    rate: f64,
    total: u64,
}

impl NameRate {
    fn new(now: Instant) -> NameRate {
        NameRate {
            window_start: now,
            in_window: 0,
            rate: 0.0,
            total: 0,
        }
    }

    fn hit(&mut self, now: Instant) -> f64 {
        let elapsed = now - self.window_start;
        if elapsed >= Duration::from_secs(1) {
            self.rate = self.in_window as f64 / elapsed.as_secs_f64();
            self.window_start = now;
            self.in_window = 0;
        }
        self.in_window += 1;
        self.total += 1;
        self.rate
    }
}

pub fn run(args: SpyArgs) -> anyhow::Result<()> {
    let name = super::tool_name("spy");
    let _log = crate::logging::init(&name);
    let opts = args.client.options(&name)?.queue(1 << 16, 256 << 20);
    crate::runtime::block_on(spy(args, opts))?
}

async fn spy(args: SpyArgs, opts: oberon_client::Options) -> anyhow::Result<()> {
    args.filters.check(&args.name_globs)?;
    let comms = Comms::connect(opts).await?;
    let mut sub = super::name_globs::subscribe(&comms, &args.name_globs, &args.filters).await?;
    let started = Instant::now();
    let mut rates: BTreeMap<String, NameRate> = BTreeMap::new();
    let deadline = match args.duration {
        Some(s) => {
            let s = oberon_protocol::units::check_seconds(s, true)
                .map_err(|e| anyhow::anyhow!("spy: --duration must be a time: {e}"))?;
            Some(tokio::time::Instant::now() + Duration::from_secs_f64(s))
        }
        None => None,
    };
    let stop = crate::runtime::until(deadline);
    tokio::pin!(stop);
    let shutdown = crate::runtime::shutdown_signal();
    tokio::pin!(shutdown);
    let mut stdout = std::io::stdout().lock();
    let mut seen = 0u64;
    let mut units = FieldUnits::default();
    loop {
        let msg = tokio::select! {
            m = sub.recv() => m,
            _ = &mut stop => break,
            _ = &mut shutdown => break,
        };
        let Some(msg) = msg else { break };
        let msg = msg?;
        let now = Instant::now();
        let header = msg.header();
        let rate = rates
            .entry(header.name.to_owned())
            .or_insert_with(|| NameRate::new(now))
            .hit(now);
        let line = if args.json {
            json_line(&msg, rate)
        } else {
            text_line(&msg, rate, started, &mut units)
        };
        // A closed pipe (spy | head) ends the spy quietly.
        if writeln!(stdout, "{line}").is_err() {
            return Ok(());
        }
        let _ = stdout.flush();
        seen += 1;
        if args.count.is_some_and(|c| seen >= c) {
            break;
        }
    }
    if !args.json {
        let elapsed = started.elapsed().as_secs_f64().max(1e-9);
        let _ = writeln!(stdout, "--- {seen} messages in {elapsed:.1} s");
        for (name, r) in &rates {
            let _ = writeln!(
                stdout,
                "{name:<24} {:>8} msgs {:>9.1}/s",
                r.total,
                r.total as f64 / elapsed
            );
        }
    }
    Ok(())
}

fn json_line(msg: &RawMessage, rate: f64) -> String {
    let h = msg.header();
    // Outside the catalogue (or not decodable): raw, never as another type.
    let payload = payload_to_json(h.name, h.schema, msg.payload()).unwrap_or_else(
        |e| serde_json::json!({ "undecoded": e, "payload_hex": to_hex(msg.payload()) }),
    );
    serde_json::json!({
        "name": h.name,
        "source": h.source,
        "dest": h.dest,
        "seq": h.seq,
        "stamp": h.stamp,
        "schema": h.schema,
        "rate": rate,
        "payload": payload,
    })
    .to_string()
}

/// Payload bytes a text line shows of a frame it cannot decode.
const RAW_SHOWN: usize = 64;

fn text_line(msg: &RawMessage, rate: f64, started: Instant, units: &mut FieldUnits) -> String {
    let h = msg.header();
    let payload = match payload_to_json(h.name, h.schema, msg.payload()) {
        Ok(v) => {
            let mut s = units.show(h.schema, &v);
            if s.len() > 200 {
                let mut cut = 200;
                while !s.is_char_boundary(cut) {
                    cut -= 1;
                }
                s.truncate(cut);
                s.push_str("...");
            }
            s
        }
        Err(e) => {
            let raw = msg.payload();
            let shown = &raw[..raw.len().min(RAW_SHOWN)];
            let more = if raw.len() > RAW_SHOWN { "..." } else { "" };
            format!("<{e}> {}{more}", to_hex(shown))
        }
    };
    format!(
        "{:>9.3} {:<20} {:>10} -> {:<10} #{:<7} {:>7.1}/s {}",
        started.elapsed().as_secs_f64(),
        h.name,
        h.source,
        h.dest.unwrap_or("*"),
        h.seq,
        rate,
        payload
    )
}
