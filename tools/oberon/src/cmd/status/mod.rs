//! `oberon status`: the CommHub window, once or live (`--watch`).

mod tui;
mod view_state;
mod watch;

use std::io::IsTerminal;
use std::time::Duration;

use anyhow::Context;
use clap::Args;
use oberon_client::Comms;
use std::collections::BTreeMap;

use oberon_protocol::payloads::{AppStatus, HubStatus, ProcessStatus, APP_STATUS, HUB_STATUS};

use super::client_args::ClientArgs;

#[derive(Debug, Args)]
pub struct StatusArgs {
    #[command(flatten)]
    pub client: ClientArgs,
    /// Print one JSON document.
    #[arg(long, conflicts_with = "watch")]
    pub json: bool,
    /// Keep watching: a live view in a terminal (q quits), or one table per
    /// HUB_STATUS when the output is not a terminal.
    #[arg(long)]
    pub watch: bool,
}

pub fn run(args: StatusArgs) -> anyhow::Result<()> {
    let name = super::tool_name("status");
    if args.watch {
        // The full-screen view owns the terminal: log lines go to a file.
        let full_screen = std::io::stdout().is_terminal();
        let log_file = full_screen.then(|| std::env::temp_dir().join(format!("oberon-{name}.log")));
        let _log = match &log_file {
            Some(f) => crate::logging::init_to_file(&name, f)?,
            None => crate::logging::init(&name),
        };
        let opts = args.client.options(&name)?;
        let log_file = log_file.map(|f| f.display().to_string());
        return crate::runtime::block_on(watch::run(opts, name, log_file))?;
    }
    let _log = crate::logging::init(&name);
    let opts = args.client.options(&name)?.reconnect(false);
    let (mut status, apps) = crate::runtime::block_on(fetch_with_apps(opts, &name))??;
    if args.json {
        // JSON escapes control characters itself.
        println!(
            "{}",
            serde_json::to_string_pretty(&json(&status, &apps, &name))?
        );
    } else {
        view_state::sanitise(&mut status);
        print!("{}", table(&status, &name));
        print!("{}", apps_table(&apps));
    }
    Ok(())
}

/// Longest wait for every process's APP_STATUS (they come once a second).
const APP_WAIT: Duration = Duration::from_millis(1500);

/// The hub's status, and the latest APP_STATUS of each process on the
/// App framework (those that send none, such as the hub, are absent).
async fn fetch_with_apps(
    opts: oberon_client::Options,
    me: &str,
) -> anyhow::Result<(HubStatus, BTreeMap<String, AppStatus>)> {
    let hub = opts.hub.clone();
    let comms = Comms::connect(opts).await?;
    let mut reports = comms.subscribe(&APP_STATUS);
    reports.ready().await;
    let status = fetch_on(&comms, &hub).await?;
    let wanted: Vec<&str> = status
        .processes
        .iter()
        .map(|p| p.name.as_str())
        .filter(|n| *n != me)
        .collect();
    let mut apps = BTreeMap::new();
    let collect = async {
        while let Some(Ok(m)) = reports.recv().await {
            apps.insert(m.header.source.clone(), m.value);
            if wanted.iter().all(|n| apps.contains_key(*n)) {
                break;
            }
        }
    };
    let _ = tokio::time::timeout(APP_WAIT, collect).await;
    Ok((status, apps))
}

/// The apps' health, one line each.
fn apps_table(apps: &BTreeMap<String, AppStatus>) -> String {
    use std::fmt::Write;
    let mut out = String::new();
    if apps.is_empty() {
        return out;
    }
    let _ = writeln!(
        out,
        "\n{:<20} {:>14} {:>8} {:>10} {:>10} {:>6} {:>8}  warnings",
        "app", "ticks/s (want)", "mail/s", "p50 us", "max us", "inbox", "bad"
    );
    for (name, a) in apps {
        let warnings: Vec<String> = a
            .warnings
            .iter()
            .map(|w| oberon_protocol::names::printable(w, 120))
            .collect();
        let _ = writeln!(
            out,
            "{:<20} {:>14} {:>8} {:>10.0} {:>10.0} {:>6} {:>8}  {}",
            oberon_protocol::names::printable(name, 32),
            format!("{:.1} ({:.1})", a.tick_rate, a.tick_rate_wanted),
            si(a.mail_rate),
            a.handler_p50,
            a.handler_max,
            a.inbox_depth,
            a.bad_mail,
            warnings.join("; ")
        );
    }
    out
}

/// Asks the hub for its status on `comms` and waits for the reply
/// addressed to us.
pub async fn fetch_on(comms: &Comms, hub: &str) -> anyhow::Result<HubStatus> {
    let mut replies = comms.subscribe(&HUB_STATUS).from("commhub");
    replies.ready().await;
    comms.request_status();
    let wait = async {
        while let Some(msg) = replies.recv().await {
            let msg = msg?;
            if msg.header.dest.is_some() {
                return Ok(msg.value);
            }
        }
        anyhow::bail!("the hub at {hub} closed the connection")
    };
    tokio::time::timeout(Duration::from_secs(5), wait)
        .await
        .context("no HUB_STATUS reply within 5 s")?
}

fn json(status: &HubStatus, apps: &BTreeMap<String, AppStatus>, me: &str) -> serde_json::Value {
    let processes: Vec<serde_json::Value> = status
        .processes
        .iter()
        .filter(|p| p.name != me)
        .map(|p| {
            serde_json::json!({
                "name": p.name,
                "address": p.address,
                "since": p.since,
                "version": p.version,
                "replay": p.replay,
                "msgs_in_per_s": p.msgs_in_per_s,
                "msgs_out_per_s": p.msgs_out_per_s,
                "bytes_in_per_s": p.bytes_in_per_s,
                "bytes_out_per_s": p.bytes_out_per_s,
                "msgs_in_per_s_10s": p.msgs_in_per_s_10s,
                "msgs_out_per_s_10s": p.msgs_out_per_s_10s,
                "bytes_in_per_s_10s": p.bytes_in_per_s_10s,
                "bytes_out_per_s_10s": p.bytes_out_per_s_10s,
                "msgs_in": p.msgs_in,
                "msgs_out": p.msgs_out,
                "drops": p.drops,
                "queued_frames": p.queued_frames,
                "subscriptions": p.subscriptions.iter().map(|s| serde_json::json!({
                    "name": s.name, "source": s.source
                })).collect::<Vec<_>>(),
                // The process's own health (APP_STATUS), null when it sends none.
                "app": apps.get(&p.name),
            })
        })
        .collect();
    serde_json::json!({
        "hub": {
            "version": status.hub_version,
            "listen": status.listen,
            "started": status.started,
            "now": status.now,
            "frames_routed": status.frames_routed,
        },
        "processes": processes,
        "incidents": status.recent_incidents,
    })
}

/// Human-readable age such as `3m12s`.
pub fn age(now_ns: u64, since_ns: u64) -> String {
    let s = now_ns.saturating_sub(since_ns) / 1_000_000_000;
    match s {
        0..=59 => format!("{s}s"),
        60..=3599 => format!("{}m{:02}s", s / 60, s % 60),
        _ => format!("{}h{:02}m", s / 3600, (s % 3600) / 60),
    }
}

/// Rates with SI prefixes, as a column should show them.
pub fn si(v: f64) -> String {
    if v >= 1e6 {
        format!("{:.1}M", v / 1e6)
    } else if v >= 1e3 {
        format!("{:.1}k", v / 1e3)
    } else {
        format!("{v:.0}")
    }
}

/// A process's filters as `NAME` or `NAME@SOURCE`, space-separated.
pub fn filters(p: &ProcessStatus) -> String {
    let subs: Vec<String> = p
        .subscriptions
        .iter()
        .map(|s| {
            if s.source == "*" {
                s.name.clone()
            } else {
                format!("{}@{}", s.name, s.source)
            }
        })
        .collect();
    subs.join(" ")
}

pub fn table(status: &HubStatus, me: &str) -> String {
    use std::fmt::Write;
    let mut out = String::new();
    let _ = writeln!(
        out,
        "CommHub {} on {}, up {}, {} frames routed",
        status.hub_version,
        status.listen,
        age(status.now, status.started),
        status.frames_routed
    );
    let _ = writeln!(
        out,
        "{:<20} {:<22} {:>7} {:>8} {:>8} {:>9} {:>9} {:>7}  subscriptions",
        "process", "address", "since", "sent/s", "recv/s", "B/s sent", "B/s recv", "drops"
    );
    for p in status.processes.iter().filter(|p| p.name != me) {
        let _ = writeln!(
            out,
            "{:<20} {:<22} {:>7} {:>8} {:>9} {:>9} {:>9} {:>7}  {}",
            p.name,
            p.address,
            age(status.now, p.since),
            si(p.msgs_in_per_s),
            si(p.msgs_out_per_s),
            si(p.bytes_in_per_s),
            si(p.bytes_out_per_s),
            p.drops,
            filters(p)
        );
    }
    for i in &status.recent_incidents {
        let _ = writeln!(out, "closed {} ({}): {}", i.process, i.address, i.reason);
    }
    out
}
