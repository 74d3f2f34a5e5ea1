//! `oberon map run --baseline ekf`: the textbook EKF-SLAM of `oberon_gpf::baseline` on
//! the same events, its errors against truth and the GPF's and AMF's ratios to it.

use std::fmt::Write as _;

use oberon_gpf::baseline::{run_and_score, BaselineResult};
use oberon_gpf::metrics::MapErrors;
use oberon_gpf::offline::OfflineResult;
use oberon_gpf::Event;
use serde_json::{json, Value};

/// The baseline's map and its errors.
pub struct Baseline {
    pub result: BaselineResult,
    pub errors: MapErrors,
}

fn ratio(a: Option<f64>, b: Option<f64>) -> Option<f64> {
    match (a, b) {
        (Some(a), Some(b)) if b > 0.0 => Some(a / b),
        _ => None,
    }
}

impl Baseline {
    /// Runs it over `events` (needs labels, odometry and a truth pose).
    pub fn run(events: &[Event]) -> anyhow::Result<Self> {
        let (result, errors) = run_and_score(events)?;
        Ok(Self { result, errors })
    }

    /// GPF and AMF aligned RMSE over the baseline's.
    fn ratios(&self, res: &OfflineResult) -> (Option<f64>, Option<f64>) {
        let m = res.metrics.as_ref();
        let b = self.errors.rmse_aligned;
        (
            ratio(m.and_then(|m| m.gpf.rmse_aligned), b),
            ratio(m.and_then(|m| m.amf.rmse_aligned), b),
        )
    }

    /// The `baseline` member of the `--json` document.
    pub fn json(&self, res: &OfflineResult) -> Value {
        let (g, a) = self.ratios(res);
        json!({
            "kind": "ekf",
            "landmarks": self.result.landmarks,
            "updates": self.result.updates,
            "rejected": self.result.rejected,
            "metrics": self.errors,
            "ratio_gpf": g,
            "ratio_amf": a,
        })
    }

    /// The text report's baseline lines.
    pub fn text(&self, res: &OfflineResult) -> String {
        let f = |v: Option<f64>| v.map_or_else(|| "-".into(), |x| format!("{x:.3}"));
        let (g, a) = self.ratios(res);
        let mut o = String::new();
        let _ = writeln!(
            o,
            "\nbaseline ekf (textbook EKF-SLAM): {} landmarks, RMSE aligned {} m, largest {} m, mean NEES {}; {} updates, {} rejected",
            self.errors.landmarks,
            f(self.errors.rmse_aligned),
            f(self.errors.max_aligned),
            f(self.errors.nees_mean),
            self.result.updates,
            self.result.rejected
        );
        let _ = writeln!(
            o,
            "aligned RMSE over the baseline's: GPF {}, AMF {}",
            f(g),
            f(a)
        );
        o
    }
}
