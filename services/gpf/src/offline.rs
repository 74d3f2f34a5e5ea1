//! The offline runner: feeds a time-ordered event stream through the GPF and the AMF
//! side by side (one [`Mapper`]) and returns both maps, for `oberon map run`. The
//! events, configuration and results are in [`crate::vocabulary`] (re-exported here).
//!
//! Motion: the odometry rate `(v, w)` holds until the next odometry event. While it is
//! non-zero the vehicle is moving: the AMF predicts with process noise and the ACRM
//! pairer stops pairing across the move. Truth events are used only for metrics (and,
//! with `initial_from_truth`, for the initial vehicle pose).

use crate::error::GpfError;
use crate::mapper::{History, Mapper};
pub use crate::vocabulary::{
    AmfOutput, Event, GpfOutput, Metrics, OfflineConfig, OfflineResult, RunStats, SeedPolicy,
    TrackPoint,
};

/// Runs both filters over `events` (sorted by time here, stably; landmark truth first)
/// through a [`Mapper`].
pub fn run_offline(events: &[Event], cfg: &OfflineConfig) -> Result<OfflineResult, GpfError> {
    run_offline_with_history(events, cfg, false).map(|r| r.0)
}

/// [`run_offline`], also returning the [`History`] when `record` is set (for figures).
pub fn run_offline_with_history(
    events: &[Event],
    cfg: &OfflineConfig,
    record: bool,
) -> Result<(OfflineResult, History), GpfError> {
    let mut evs: Vec<&Event> = events.iter().collect();
    for e in &evs {
        if let Some(t) = e.time() {
            if !t.is_finite() {
                return Err(GpfError::InvalidObservation("event time not finite".into()));
            }
        }
    }
    evs.sort_by(|a, b| {
        a.time()
            .unwrap_or(f64::NEG_INFINITY)
            .total_cmp(&b.time().unwrap_or(f64::NEG_INFINITY))
    });
    let initial = if cfg.initial_from_truth {
        evs.iter().find_map(|e| match **e {
            Event::Truth { x, y, psi, .. } => Some([x, y, psi]),
            _ => None,
        })
    } else {
        None
    };
    let mut m = Mapper::new(cfg, initial, record)?;
    for e in evs {
        m.push(e)?;
    }
    m.finish()
}
