//! `oberon topic hz NAME_GLOB...`: the rate of each name (and source) over
//! a sliding window, with the min, max and standard deviation of the
//! interval, like `ros2 topic hz`. Intervals come from the messages' own
//! header stamps, so the hub's and this tool's scheduling do not show.

use std::collections::{BTreeMap, VecDeque};
use std::time::Duration;

use clap::Args;
use oberon_client::Comms;

use super::{seconds, Common};
use crate::cmd::pipe::Out;

#[derive(Debug, Args)]
pub struct HzArgs {
    #[command(flatten)]
    pub common: Common,
    /// Message names to measure (globs; or --only).
    #[arg(value_name = "NAME_GLOB", required_unless_present = "only")]
    pub name_globs: Vec<String>,
    #[command(flatten)]
    pub filters: crate::cmd::name_globs::LiveFilters,
    /// Seconds of messages the figures are over.
    #[arg(long, default_value_t = 5.0)]
    pub window: f64,
    /// Seconds between reports.
    #[arg(long, default_value_t = 1.0)]
    pub every: f64,
    /// Exit after this many seconds (after a last report).
    #[arg(long)]
    pub duration: Option<f64>,
}

/// The figures of one (name, source) over the window.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Figures {
    pub name: String,
    pub source: String,
    pub rate_hz: f64,
    pub min_s: f64,
    pub max_s: f64,
    pub std_s: f64,
    pub messages: usize,
    pub window_s: f64,
}

/// Stamps (ns) within the window, oldest first.
fn figures(name: &str, source: &str, stamps: &VecDeque<u64>) -> Option<Figures> {
    if stamps.len() < 2 {
        return None;
    }
    let gaps: Vec<f64> = stamps
        .iter()
        .zip(stamps.iter().skip(1))
        .map(|(a, b)| b.saturating_sub(*a) as f64 / 1e9)
        .collect();
    let n = gaps.len() as f64;
    let mean = gaps.iter().sum::<f64>() / n;
    let var = gaps.iter().map(|g| (g - mean).powi(2)).sum::<f64>() / n;
    let span = (stamps.back()? - stamps.front()?) as f64 / 1e9;
    Some(Figures {
        name: name.to_owned(),
        source: source.to_owned(),
        rate_hz: if mean > 0.0 {
            1.0 / mean
        } else {
            f64::INFINITY
        },
        min_s: gaps.iter().cloned().fold(f64::INFINITY, f64::min),
        max_s: gaps.iter().cloned().fold(0.0, f64::max),
        std_s: var.sqrt(),
        messages: stamps.len(),
        window_s: span,
    })
}

pub fn run(args: HzArgs, me: &str) -> anyhow::Result<()> {
    args.filters.check(&args.name_globs)?;
    let window = seconds("window", args.window)?;
    let every = seconds("every", args.every)?;
    let duration = args.duration.map(|d| seconds("duration", d)).transpose()?;
    let opts = args.common.client.options(me)?.queue(1 << 16, 256 << 20);
    crate::runtime::block_on(measure(args, opts, window, every, duration))?
}

async fn measure(
    args: HzArgs,
    opts: oberon_client::Options,
    window: Duration,
    every: Duration,
    duration: Option<Duration>,
) -> anyhow::Result<()> {
    let comms = Comms::connect(opts).await?;
    let mut rx = crate::cmd::name_globs::subscribe(&comms, &args.name_globs, &args.filters).await?;
    let window_ns = window.as_nanos() as u64;
    let mut stamps: BTreeMap<(String, String), VecDeque<u64>> = BTreeMap::new();
    let mut tick = tokio::time::interval_at(tokio::time::Instant::now() + every, every);
    let end = duration.map(|d| tokio::time::Instant::now() + d);
    let stop = crate::runtime::until(end);
    tokio::pin!(stop);
    let shutdown = crate::runtime::shutdown_signal();
    tokio::pin!(shutdown);
    let mut out = Out::stdout();
    loop {
        let last = tokio::select! {
            m = rx.recv() => {
                let Some(m) = m else { anyhow::bail!("the hub closed the connection") };
                let Ok(m) = m else { continue };
                let h = m.header();
                let q = stamps.entry((h.name.to_owned(), h.source.to_owned())).or_default();
                q.push_back(h.stamp);
                while q.front().is_some_and(|t| h.stamp.saturating_sub(*t) > window_ns) {
                    q.pop_front();
                }
                continue;
            }
            _ = tick.tick() => false,
            _ = &mut stop => true,
            _ = &mut shutdown => true,
        };
        report(&mut out, &stamps, args.common.json)?;
        if last {
            return Ok(());
        }
    }
}

fn report(
    out: &mut Out,
    stamps: &BTreeMap<(String, String), VecDeque<u64>>,
    json: bool,
) -> anyhow::Result<()> {
    for ((name, source), q) in stamps {
        let Some(f) = figures(name, source, q) else {
            continue;
        };
        if json {
            out.line(&serde_json::to_string(&f)?)?;
        } else {
            out.line(&format!(
                "{:<20} {:<10} {:>8.2} Hz  min {:.4} s  max {:.4} s  std {:.4} s  ({} msgs over {:.1} s)",
                f.name, f.source, f.rate_hz, f.min_s, f.max_s, f.std_s, f.messages, f.window_s
            ))?;
        }
    }
    out.flush()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn figures_of_a_steady_stream() {
        let q: VecDeque<u64> = [0u64, 100, 200, 310, 400]
            .iter()
            .map(|ms| ms * 1_000_000)
            .collect();
        let f = figures("X", "s", &q).expect("figures");
        assert!((f.rate_hz - 10.0).abs() < 1e-9);
        assert!((f.min_s - 0.09).abs() < 1e-9 && (f.max_s - 0.11).abs() < 1e-9);
        assert!(f.std_s > 0.0);
        assert!(figures("X", "s", &VecDeque::from(vec![1])).is_none());
    }
}
