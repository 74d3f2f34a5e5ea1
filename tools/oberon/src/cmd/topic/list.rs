//! `oberon topic list`: every name seen on the hub over a short window,
//! with its publishers (the sources seen), subscribers (the hub's filter
//! table), rate and bandwidth.

use std::collections::{BTreeMap, BTreeSet};
use std::time::Instant;

use clap::Args;
use oberon_client::Comms;

use super::{seconds, subscribers_of, Common};
use crate::cmd::msg::table;
use crate::cmd::pipe::Out;

#[derive(Debug, Args)]
pub struct ListArgs {
    #[command(flatten)]
    pub common: Common,
    /// Seconds to watch the traffic for rates and publishers.
    #[arg(long, default_value_t = 2.0)]
    pub window: f64,
}

#[derive(Debug, Default)]
struct Seen {
    sources: BTreeSet<String>,
    messages: u64,
    bytes: u64,
}

pub fn run(args: ListArgs, me: &str) -> anyhow::Result<()> {
    let window = seconds("window", args.window)?;
    let opts = args
        .common
        .client
        .options(me)?
        .reconnect(false)
        .queue(1 << 16, 256 << 20);
    let hub = opts.hub.clone();
    let (seen, status, elapsed) = crate::runtime::block_on(async move {
        let comms = Comms::connect(opts).await?;
        let mut sub = comms.subscribe_raw("*");
        sub.ready().await;
        let started = Instant::now();
        let mut seen: BTreeMap<String, Seen> = BTreeMap::new();
        let stop = tokio::time::sleep(window);
        tokio::pin!(stop);
        loop {
            tokio::select! {
                m = sub.recv() => match m {
                    Some(Ok(m)) => {
                        let h = m.header();
                        let e = seen.entry(h.name.to_owned()).or_default();
                        e.messages += 1;
                        e.bytes += m.frame.wire_len() as u64;
                        if !e.sources.contains(h.source) {
                            e.sources.insert(h.source.to_owned());
                        }
                    }
                    Some(Err(_)) => {}
                    None => anyhow::bail!("the hub at {hub} closed the connection"),
                },
                _ = &mut stop => break,
            }
        }
        let elapsed = started.elapsed().as_secs_f64().max(1e-9);
        let status = crate::cmd::status::fetch_on(&comms, &hub).await?;
        Ok((seen, status, elapsed))
    })??;
    let mut out = Out::stdout();
    if args.common.json {
        let rows: Vec<serde_json::Value> = seen
            .iter()
            .map(|(name, s)| {
                serde_json::json!({
                    "name": name,
                    "publishers": s.sources,
                    "subscribers": subscribers_of(&status, name, me),
                    "rate_hz": s.messages as f64 / elapsed,
                    "bandwidth_bytes_per_s": s.bytes as f64 / elapsed,
                    "messages": s.messages,
                })
            })
            .collect();
        let doc = serde_json::json!({ "window_s": elapsed, "topics": rows });
        out.line(&serde_json::to_string_pretty(&doc)?)?;
    } else {
        let rows: Vec<Vec<String>> = seen
            .iter()
            .map(|(name, s)| {
                let subs = subscribers_of(&status, name, me);
                vec![
                    name.clone(),
                    format!("{:.1}", s.messages as f64 / elapsed),
                    bandwidth(s.bytes as f64 / elapsed),
                    s.sources.iter().cloned().collect::<Vec<_>>().join(","),
                    if subs.is_empty() {
                        "-".into()
                    } else {
                        subs.join(",")
                    },
                ]
            })
            .collect();
        let text = table(
            &["NAME", "HZ", "BANDWIDTH", "PUBLISHERS", "SUBSCRIBERS"],
            &rows,
        );
        out.text(&text)?;
        out.line(&format!(
            "({} names over {elapsed:.1} s; names not published in that window are not listed)",
            seen.len()
        ))?;
    }
    out.flush()
}

fn bandwidth(b: f64) -> String {
    format!("{}B/s", crate::cmd::status::si(b))
}
