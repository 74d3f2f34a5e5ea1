//! The offline runner: feeds a time-ordered event stream through the GPF and the AMF
//! side by side and returns both maps, for the future `oberon map run` CLI.
//!
//! [`Event`] deserialises the JSONL input format one object per line, e.g.
//! `{"t":..,"type":"landmark","range":..,"bearing":..,"sigma_range":..,"sigma_bearing":..,"label":..}`,
//! `{"t":..,"type":"heading","psi":..,"sigma":..}`, `{"t":..,"type":"odometry","v":..,"w":..}`,
//! `{"t":..,"type":"truth","x":..,"y":..,"psi":..}`, `{"type":"landmark_truth","id":..,"x":..,"y":..}`.
//!
//! Motion: the odometry rate `(v, w)` holds until the next odometry event. While it is
//! non-zero the vehicle is moving: the AMF predicts with process noise and the ACRM
//! pairer stops pairing across the move. Truth events are used only for metrics (and,
//! with `initial_from_truth`, for the initial vehicle pose).

use std::collections::HashMap;

use nalgebra::{Matrix2, Vector2};
use serde::{Deserialize, Serialize};

use crate::absolute::{AbsoluteLandmark, AbsoluteMap, Seed, Traversal, VehicleFix};
use crate::amf::{Amf, AmfConfig, AmfOutcome, VehicleModel};
use crate::association::{
    range_bearing_candidate, Association, AssociationConfig, Associator, LabelPolicy,
};
use crate::constraints::ConstraintCounts;
use crate::error::GpfError;
use crate::gpf::{Gpf, GpfConfig};
use crate::metrics::{map_errors, MapErrors};
use crate::observation::{LandmarkId, VlmObservation};
use crate::projection::ConstrainedStateOut;

/// One input event.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case")]
pub enum Event {
    /// A range-bearing landmark observation in the vehicle frame.
    Landmark {
        /// Time [s].
        t: f64,
        /// Range [m].
        range: f64,
        /// Bearing [rad].
        bearing: f64,
        /// Range sigma [m].
        sigma_range: f64,
        /// Bearing sigma [rad].
        sigma_bearing: f64,
        /// Sensor label.
        #[serde(default)]
        label: Option<LandmarkId>,
    },
    /// Indicated heading.
    Heading {
        /// Time [s].
        t: f64,
        /// Heading [rad].
        psi: f64,
        /// Its sigma [rad].
        sigma: f64,
    },
    /// Odometry rates, held until the next odometry event.
    Odometry {
        /// Time [s].
        t: f64,
        /// Forward speed [m/s].
        v: f64,
        /// Yaw rate [rad/s].
        w: f64,
    },
    /// Ground-truth pose (metrics only).
    Truth {
        /// Time [s].
        t: f64,
        /// x [m].
        x: f64,
        /// y [m].
        y: f64,
        /// Heading [rad].
        psi: f64,
    },
    /// Ground-truth landmark position (metrics only).
    LandmarkTruth {
        /// Landmark id.
        id: LandmarkId,
        /// x [m].
        x: f64,
        /// y [m].
        y: f64,
    },
}

impl Event {
    /// Event time (`None` for landmark truth).
    pub fn time(&self) -> Option<f64> {
        match *self {
            Event::Landmark { t, .. }
            | Event::Heading { t, .. }
            | Event::Odometry { t, .. }
            | Event::Truth { t, .. } => Some(t),
            Event::LandmarkTruth { .. } => None,
        }
    }
}

/// How the GPF's absolute map is seeded (1.5.2).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, Default)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum SeedPolicy {
    /// The first landmark the GPF sees, placed where the vehicle's initial estimate
    /// (dead-reckoned to that time) and that first observation put it, with that
    /// covariance.
    #[default]
    FirstSeen,
    /// A landmark with a known position and isotropic variance.
    Fixed {
        /// Landmark.
        landmark: LandmarkId,
        /// x [m].
        x: f64,
        /// y [m].
        y: f64,
        /// Variance of each axis [m^2].
        var: f64,
    },
}

/// Offline run configuration.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct OfflineConfig {
    /// GPF settings.
    pub gpf: GpfConfig,
    /// AMF settings.
    pub amf: AmfConfig,
    /// Association settings (shared by both filters, one associator each).
    pub association: AssociationConfig,
    /// GPF seed.
    pub seed: SeedPolicy,
    /// Take the initial vehicle pose from the first truth event.
    pub initial_from_truth: bool,
    /// Speeds below these are "held still": |v| [m/s], |w| [rad/s].
    pub still_v: f64,
    /// See `still_v`.
    pub still_w: f64,
    /// Fuse heading events into the AMF's psi (Pose model only).
    pub amf_uses_heading: bool,
    /// Dead-reckoning noise density of the GPF's vehicle estimate used for gating
    /// between fixes [m^2/s].
    pub gpf_track_q: f64,
}

impl Default for OfflineConfig {
    fn default() -> Self {
        Self {
            gpf: GpfConfig::default(),
            amf: AmfConfig::default(),
            association: AssociationConfig::default(),
            seed: SeedPolicy::FirstSeen,
            initial_from_truth: false,
            still_v: 1e-6,
            still_w: 1e-6,
            amf_uses_heading: true,
            gpf_track_q: 0.05,
        }
    }
}

/// The GPF's results.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub struct GpfOutput {
    /// Absolute landmarks from the final constrained map.
    pub landmarks: Vec<AbsoluteLandmark>,
    /// Every relative state, unconstrained and constrained.
    pub relative: Vec<ConstrainedStateOut>,
    /// Constraint counts of the final projection.
    pub constraints: ConstraintCounts,
    /// Largest loop residual after the final projection.
    pub max_loop_residual: f64,
    /// Vehicle fixes, one per scan with mapped landmarks.
    pub track: Vec<VehicleFix>,
    /// Projections run.
    pub projections: u64,
    /// Seed used.
    pub seed: Option<LandmarkId>,
    /// Landmarks not connected to the seed.
    pub unreachable: Vec<LandmarkId>,
}

/// A vehicle position.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct TrackPoint {
    /// Time [s].
    pub t: f64,
    /// x [m].
    pub x: f64,
    /// y [m].
    pub y: f64,
    /// Covariance, row-major.
    pub cov: [f64; 4],
}

/// The AMF's results.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub struct AmfOutput {
    /// Landmarks.
    pub landmarks: Vec<AbsoluteLandmark>,
    /// Vehicle estimate after each landmark observation.
    pub track: Vec<TrackPoint>,
}

/// Counters of the run.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct RunStats {
    /// Landmark observations read.
    pub landmark_obs: usize,
    /// Observations dropped for lack of a heading.
    pub no_heading: usize,
    /// ACRM observations fused by the RMF.
    pub acrm_obs: usize,
    /// AMF updates.
    pub amf_updates: usize,
    /// AMF observations rejected by the NIS gate.
    pub amf_rejected: usize,
    /// AMF landmarks initialised.
    pub amf_initialised: usize,
    /// Observations rejected as ambiguous (both associators).
    pub ambiguous: usize,
    /// Observations held as tentative (both associators).
    pub tentative: usize,
}

/// Metrics against truth.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub struct Metrics {
    /// GPF absolute landmarks.
    pub gpf: MapErrors,
    /// AMF landmarks.
    pub amf: MapErrors,
    /// Mean | |p_rc(i,j)| - true distance | over constrained states [m].
    pub gpf_relative_length_error_mean: Option<f64>,
    /// The same for the unconstrained RMF states [m].
    pub rmf_relative_length_error_mean: Option<f64>,
    /// Mean | AMF-derived length - GPF constrained length | on the same pairs [m].
    pub amf_gpf_length_diff_mean: Option<f64>,
    /// Pairs compared.
    pub pairs_compared: usize,
    /// Vehicle track RMSE of the GPF fixes against interpolated truth [m].
    pub gpf_track_rmse: Option<f64>,
    /// Vehicle track RMSE of the AMF [m].
    pub amf_track_rmse: Option<f64>,
}

/// Everything a run produces.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub struct OfflineResult {
    /// GPF maps.
    pub gpf: GpfOutput,
    /// AMF map.
    pub amf: AmfOutput,
    /// Metrics, when truth is present.
    pub metrics: Option<Metrics>,
    /// Counters.
    pub stats: RunStats,
}

/// The GPF side's vehicle estimate for gating: the last fix, dead-reckoned since.
#[derive(Clone, Copy, Debug)]
struct GpfTrack {
    p: Vector2<f64>,
    cov: Matrix2<f64>,
}

/// Runs both filters over `events` (sorted by time here, stably; landmark truth first).
#[allow(non_snake_case)]
pub fn run_offline(events: &[Event], cfg: &OfflineConfig) -> Result<OfflineResult, GpfError> {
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
    let mut amf_cfg = cfg.amf;
    let mut truth_track: Vec<(f64, Vector2<f64>)> = Vec::new();
    let mut truth_lm: HashMap<LandmarkId, Vector2<f64>> = HashMap::new();
    for e in &evs {
        match **e {
            Event::Truth { t, x, y, .. } => truth_track.push((t, Vector2::new(x, y))),
            Event::LandmarkTruth { id, x, y } => {
                truth_lm.insert(id, Vector2::new(x, y));
            }
            _ => {}
        }
    }
    if cfg.initial_from_truth {
        if let Some(Event::Truth { x, y, psi, .. }) = evs
            .iter()
            .find(|e| matches!(e, Event::Truth { .. }))
            .map(|e| **e)
        {
            amf_cfg.x0 = [x, y];
            amf_cfg.psi0 = psi;
        }
    }
    let mut amf = Amf::new(amf_cfg)?;
    let mut gpf = Gpf::new(cfg.gpf.clone())?;
    let mut assoc_amf = Associator::new(cfg.association)?;
    let mut assoc_gpf = Associator::new(cfg.association)?;
    let mut out = OfflineResult::default();
    let mut heading: Option<(f64, f64, f64)> = None; // psi, sigma, stamp
    let (mut v, mut w) = (0.0_f64, 0.0_f64);
    let mut t_now: Option<f64> = None;
    let mut seed: Option<Seed> = match cfg.seed {
        SeedPolicy::FirstSeen => None,
        SeedPolicy::Fixed {
            landmark,
            x,
            y,
            var,
        } => Some(Seed {
            landmark,
            p: Vector2::new(x, y),
            P: Matrix2::identity() * var,
        }),
    };
    let mut abs_map: Option<AbsoluteMap> = None;
    let mut gpf_extra: HashMap<LandmarkId, (Vector2<f64>, Matrix2<f64>)> = HashMap::new();
    let p0 = Vector2::new(amf_cfg.x0[0], amf_cfg.x0[1]);
    let mut track = GpfTrack {
        p: p0,
        cov: Matrix2::identity() * amf_cfg.sigma0_xy.powi(2),
    };
    let mut scan: Vec<(LandmarkId, VlmObservation)> = Vec::new();
    let mut scan_t = f64::NAN;
    let tol = cfg.gpf.pairing.simultaneity;

    let finish_scan = |scan: &mut Vec<(LandmarkId, VlmObservation)>,
                       t: f64,
                       abs_map: &Option<AbsoluteMap>,
                       track: &mut GpfTrack,
                       out: &mut OfflineResult|
     -> Result<(), GpfError> {
        if let Some(m) = abs_map {
            if let Some(fix) = m.vehicle_fix(t, scan)? {
                track.p = Vector2::new(fix.x, fix.y);
                track.cov = Matrix2::new(fix.cov[0], fix.cov[1], fix.cov[2], fix.cov[3]);
                out.gpf.track.push(fix);
            }
        }
        scan.clear();
        Ok(())
    };

    for e in evs {
        let Some(t) = e.time() else { continue };
        // advance the motion model to t
        if let Some(t0) = t_now {
            let dt = t - t0;
            let moving = v.abs() > cfg.still_v || w.abs() > cfg.still_w;
            if dt > 0.0 && moving {
                let (psi, sig) = heading.map_or((0.0, 0.0), |h| (h.0, h.1));
                amf.predict_odometry(v, w, dt, psi, sig * sig)?;
                gpf.note_motion(t);
                let (s, c) = psi.sin_cos();
                track.p += Vector2::new(c, s) * (v * dt);
                track.cov += Matrix2::identity() * (cfg.gpf_track_q * dt);
            }
        }
        if t_now.is_none_or(|t0| t > t0) {
            t_now = Some(t);
        }
        if !scan.is_empty() && (t - scan_t).abs() > tol {
            finish_scan(&mut scan, scan_t, &abs_map, &mut track, &mut out)?;
        }
        match *e {
            Event::Heading { t, psi, sigma } => {
                if !(psi.is_finite() && sigma.is_finite() && sigma >= 0.0) {
                    return Err(GpfError::InvalidObservation(format!(
                        "bad heading at t={t}"
                    )));
                }
                heading = Some((psi, sigma, t));
                if cfg.amf_uses_heading && amf_cfg.model == VehicleModel::Pose && sigma > 0.0 {
                    amf.update_heading(psi, sigma)?;
                }
            }
            Event::Odometry { v: nv, w: nw, .. } => {
                if !(nv.is_finite() && nw.is_finite()) {
                    return Err(GpfError::InvalidObservation(format!(
                        "bad odometry at t={t}"
                    )));
                }
                v = nv;
                w = nw;
            }
            Event::Truth { .. } | Event::LandmarkTruth { .. } => {}
            Event::Landmark {
                t,
                range,
                bearing,
                sigma_range,
                sigma_bearing,
                label,
            } => {
                out.stats.landmark_obs += 1;
                let Some((psi, sig, stamp)) = heading else {
                    out.stats.no_heading += 1;
                    continue;
                };
                let obs = VlmObservation {
                    t,
                    range,
                    bearing,
                    sigma_range,
                    sigma_bearing,
                    heading: psi,
                    sigma_heading: sig,
                    heading_stamp: stamp,
                    label,
                };
                obs.validate()?;
                // ---- AMF ----
                let a = assoc_amf.associate(label, &amf.candidates(&obs), amf.world_point(&obs))?;
                let amf_id = match a {
                    Association::Labelled(id) | Association::Matched { id, .. } => Some(id),
                    Association::Confirmed { id, .. } => Some(id),
                    Association::Ambiguous(_) => {
                        out.stats.ambiguous += 1;
                        None
                    }
                    Association::Tentative { .. } => {
                        out.stats.tentative += 1;
                        None
                    }
                };
                if let Some(id) = amf_id {
                    match amf.observe(id, &obs)? {
                        AmfOutcome::Updated { .. } => out.stats.amf_updates += 1,
                        AmfOutcome::Initialised => out.stats.amf_initialised += 1,
                        AmfOutcome::Rejected { .. } => out.stats.amf_rejected += 1,
                    }
                    let (p, c) = amf.vehicle();
                    out.amf.track.push(TrackPoint {
                        t,
                        x: p.x,
                        y: p.y,
                        cov: crate::linalg::cov4(&c),
                    });
                }
                // ---- GPF ----
                let gid = if cfg.association.labels == LabelPolicy::Trust && label.is_some() {
                    label
                } else {
                    let veh = (track.p, track.cov);
                    let mut cands = Vec::new();
                    if let Some(m) = &abs_map {
                        for l in &m.landmarks {
                            if let Some((p, c)) = m.get(l.id) {
                                cands.extend(range_bearing_candidate(l.id, veh, (p, c), &obs));
                            }
                        }
                    }
                    for (&id, &(p, c)) in &gpf_extra {
                        if abs_map.as_ref().is_none_or(|m| m.get(id).is_none()) {
                            cands.extend(range_bearing_candidate(id, veh, (p, c), &obs));
                        }
                    }
                    let th = obs.global_bearing();
                    let (s, c) = th.sin_cos();
                    let g = Matrix2::new(c, -range * s, s, range * c);
                    let r =
                        Matrix2::new(sigma_range.powi(2), 0.0, 0.0, obs.global_bearing_variance());
                    let world = (
                        track.p + Vector2::new(range * c, range * s),
                        track.cov + g * r * g.transpose(),
                    );
                    match assoc_gpf.associate(None, &cands, world)? {
                        Association::Matched { id, .. } | Association::Labelled(id) => Some(id),
                        Association::Confirmed { id, p } => {
                            gpf_extra.insert(id, (p, world.1));
                            Some(id)
                        }
                        Association::Ambiguous(_) => {
                            out.stats.ambiguous += 1;
                            None
                        }
                        Association::Tentative { .. } => {
                            out.stats.tentative += 1;
                            None
                        }
                    }
                };
                let Some(gid) = gid else { continue };
                if seed.is_none() {
                    // default seed: the first landmark seen, where the vehicle estimate
                    // and this observation put it
                    let th = obs.global_bearing();
                    let (s, c) = th.sin_cos();
                    let g = Matrix2::new(c, -range * s, s, range * c);
                    let r =
                        Matrix2::new(sigma_range.powi(2), 0.0, 0.0, obs.global_bearing_variance());
                    seed = Some(Seed {
                        landmark: gid,
                        p: track.p + Vector2::new(range * c, range * s),
                        P: track.cov + g * r * g.transpose(),
                    });
                }
                let ups = gpf.observe(gid, &obs)?;
                out.stats.acrm_obs += ups.len();
                scan.push((gid, obs));
                scan_t = t;
                if let Some(cm) = gpf.project_if_due(t)? {
                    if let Some(sd) = &seed {
                        if cm
                            .states
                            .iter()
                            .any(|s| s.i == sd.landmark || s.j == sd.landmark)
                        {
                            abs_map = Some(AbsoluteMap::from_constrained(
                                cm,
                                sd,
                                Traversal::BreadthFirst,
                            )?);
                        }
                    }
                }
            }
        }
    }
    if !scan.is_empty() {
        finish_scan(&mut scan, scan_t, &abs_map, &mut track, &mut out)?;
    }
    // final projection and outputs
    let t_end = t_now.unwrap_or(0.0);
    if !gpf.rmf().states().is_empty() {
        gpf.request_projection();
        let cm = gpf.project_now(t_end)?;
        out.gpf.relative = cm.output();
        out.gpf.constraints = cm.counts.clone();
        out.gpf.max_loop_residual = cm.max_residual;
        if let Some(sd) = &seed {
            if cm
                .states
                .iter()
                .any(|s| s.i == sd.landmark || s.j == sd.landmark)
            {
                let m = AbsoluteMap::from_constrained(cm, sd, Traversal::BreadthFirst)?;
                out.gpf.landmarks = m.landmarks.clone();
                out.gpf.unreachable = m.unreachable.clone();
            }
        }
    }
    out.gpf.projections = gpf.projections();
    out.gpf.seed = seed.map(|s| s.landmark);
    out.amf.landmarks = amf.landmarks();
    if !truth_lm.is_empty() {
        out.metrics = Some(metrics(&out, &truth_lm, &truth_track));
    }
    Ok(out)
}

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

fn metrics(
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
        gpf: map_errors(&out.gpf.landmarks, truth),
        amf: map_errors(&out.amf.landmarks, truth),
        gpf_relative_length_error_mean: mean(&eg),
        rmf_relative_length_error_mean: mean(&er),
        amf_gpf_length_diff_mean: mean(&ea),
        pairs_compared: eg.len(),
        gpf_track_rmse: track_rmse(&gt, track),
        amf_track_rmse: track_rmse(&at, track),
    }
}
