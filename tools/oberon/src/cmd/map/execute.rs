//! One mapping run over an input file: a JSONL event file through the
//! offline runner, a log of the suite through the live process's feed.
//! `map run` prints it, `map plot` draws it.

use anyhow::Context;
use oberon_gpf::mapper::History;
use oberon_gpf::offline::{run_offline_with_history, OfflineConfig, OfflineResult};
use oberon_gpf::Event;

use super::filter_args::FilterArgs;

/// One run: the input's events (for a log, its truth), both filters' results, the
/// history, and the settings used.
pub struct Executed {
    pub events: Vec<Event>,
    pub result: OfflineResult,
    pub history: History,
    pub config: OfflineConfig,
    /// For a log: the mission time scale and where the mission came from.
    pub log: Option<(f64, Option<String>)>,
}

/// Reads the input and runs both filters: a JSONL file through the offline runner
/// (events sorted by time), a log of the suite through the live process's feed (see
/// [`super::log_input`]).
pub fn execute(input: &std::path::Path, filter: &FilterArgs) -> anyhow::Result<Executed> {
    if super::input::is_mcap(input)? {
        let r = super::log_input::run_log(input, filter)?;
        if !r.notes.damaged.is_empty() || r.notes.undecodable > 0 {
            eprintln!(
                "map run: {}: {} damaged parts skipped, {} messages not decodable",
                input.display(),
                r.notes.damaged.len(),
                r.notes.undecodable
            );
        }
        return Ok(Executed {
            events: r.events,
            result: r.result,
            history: r.history,
            config: r.config.mapper,
            log: Some((r.config.time_scale, r.mission)),
        });
    }
    let events = super::input::read_events(input)?;
    let cfg = filter.config(&events)?;
    let (result, history) = run_offline_with_history(&events, &cfg, true)
        .with_context(|| format!("map run: {}", input.display()))?;
    Ok(Executed {
        events,
        result,
        history,
        config: cfg,
        log: None,
    })
}
