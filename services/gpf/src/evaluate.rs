//! The run's metrics against truth: landmark errors of both maps, relative lengths and
//! track errors ([`crate::vocabulary::Metrics`]). Used by the mapper at the end of a run.

use std::collections::HashMap;

use nalgebra::Vector2;

use crate::metrics::map_errors;
use crate::observation::LandmarkId;
use crate::vocabulary::{Metrics, OfflineResult};

fn interp(track: &[(f64, Vector2<f64>)], t: f64) -> Option<Vector2<f64>> {
    let k = track.partition_point(|p| p.0 <= t);
    if k == 0 || k >= track.len() {
        return None;
    }
    let (a, b) = (track[k - 1], track[k]);
    let u = if b.0 > a.0 {
        (t - a.0) / (b.0 - a.0)
    } else {
        0.0
    };
    Some(a.1 + (b.1 - a.1) * u)
}

fn track_rmse(pts: &[(f64, f64, f64)], truth: &[(f64, Vector2<f64>)]) -> Option<f64> {
    let e: Vec<f64> = pts
        .iter()
        .filter_map(|&(t, x, y)| interp(truth, t).map(|p| (Vector2::new(x, y) - p).norm_squared()))
        .collect();
    (!e.is_empty()).then(|| (e.iter().sum::<f64>() / e.len() as f64).sqrt())
}

pub(crate) fn run_metrics(
    out: &OfflineResult,
    truth: &HashMap<LandmarkId, Vector2<f64>>,
    track: &[(f64, Vector2<f64>)],
) -> Metrics {
    let amf_pos: HashMap<LandmarkId, Vector2<f64>> = out
        .amf
        .landmarks
        .iter()
        .map(|l| (l.id, Vector2::new(l.x, l.y)))
        .collect();
    let (mut eg, mut er, mut ea) = (Vec::new(), Vec::new(), Vec::new());
    for s in &out.gpf.relative {
        let lc = Vector2::new(s.constrained.x, s.constrained.y).norm();
        if let (Some(a), Some(b)) = (truth.get(&s.i), truth.get(&s.j)) {
            let lt = (b - a).norm();
            eg.push((lc - lt).abs());
            er.push((Vector2::new(s.x, s.y).norm() - lt).abs());
        }
        if let (Some(a), Some(b)) = (amf_pos.get(&s.i), amf_pos.get(&s.j)) {
            ea.push(((b - a).norm() - lc).abs());
        }
    }
    let mean = |v: &[f64]| (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64);
    let gt: Vec<_> = out.gpf.track.iter().map(|f| (f.t, f.x, f.y)).collect();
    let at: Vec<_> = out.amf.track.iter().map(|f| (f.t, f.x, f.y)).collect();
    Metrics {
        gpf: map_errors(&out.gpf.landmarks, truth).at_seed(&out.gpf.landmarks, truth, out.gpf.seed),
        amf: map_errors(&out.amf.landmarks, truth).at_seed(&out.amf.landmarks, truth, out.gpf.seed),
        gpf_relative_length_error_mean: mean(&eg),
        rmf_relative_length_error_mean: mean(&er),
        amf_gpf_length_diff_mean: mean(&ea),
        pairs_compared: eg.len(),
        gpf_track_rmse: track_rmse(&gt, track),
        amf_track_rmse: track_rmse(&at, track),
    }
}
