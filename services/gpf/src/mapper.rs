//! The incremental mapper: one event at a time through the GPF and the AMF side by
//! side. [`crate::offline::run_offline`] drives it over a sorted event list; the bus
//! process (`crate::process`) drives it live, message by message. Both therefore
//! compute the same maps from the same inputs.
//!
//! Motion (move-then-stop, 6.3.2): the odometry rate `(v, w)` holds until the next
//! odometry event, and an external "moving" flag ([`Mapper::set_moving`]) covers
//! sources with no odometry. While the vehicle moves the AMF predicts with process
//! noise and the ACRM pairer stops pairing across the move (4.3.8).

use std::collections::{HashMap, HashSet};

use nalgebra::{Matrix2, Vector2};
use serde::{Deserialize, Serialize};

use crate::absolute::{AbsoluteMap, Seed, Traversal, VehicleFix};
use crate::acrm::{AcrmObservation, OdoMark};
use crate::amf::{Amf, AmfConfig, AmfOutcome, VehicleModel};
use crate::association::{range_bearing_candidate, Association, Associator, LabelPolicy};
use crate::constraints::ConstraintCounts;
use crate::error::GpfError;
use crate::evaluate::run_metrics;
use crate::gpf::Gpf;
use crate::observation::{LandmarkId, VlmObservation};
use crate::sensor_noise::BearingScale;
use crate::vocabulary::{Event, OfflineConfig, OfflineResult, RunStats, SeedPolicy, TrackPoint};

/// A covariance determinant at a time, for the determinant-evolution figures
/// (thesis Figs. 6.31-6.33).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct DetSample {
    /// Time [s].
    pub t: f64,
    /// Start landmark (the landmark itself for AMF samples).
    pub i: LandmarkId,
    /// End landmark (equal to `i` for AMF samples).
    pub j: LandmarkId,
    /// Determinant [m^4].
    pub det: f64,
}

/// The Table 6.2 columns at one projection.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ProjectionRecord {
    /// Time [s].
    pub t: f64,
    /// ACRM observations fused so far (the thesis's k).
    pub k: usize,
    /// Counts of that projection.
    pub counts: ConstraintCounts,
    /// Largest loop residual after it.
    pub max_residual: f64,
}

/// What happened while the run went on (only kept when asked for).
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub struct History {
    /// det P_r(i,j) after each RMF update.
    pub rmf_det: Vec<DetSample>,
    /// det P_rc(i,j) of every constrained state at each projection.
    pub gpf_det: Vec<DetSample>,
    /// det P_r(i,j) - det P_rc(i,j) of every constrained state at each projection
    /// (never negative, eq. 4.40; Fig. 6.33).
    #[serde(default)]
    pub det_diff: Vec<DetSample>,
    /// det P_nn of the updated AMF landmark after each AMF update.
    pub amf_det: Vec<DetSample>,
    /// One record per projection.
    pub projections: Vec<ProjectionRecord>,
}

/// What one step changed, so that a live owner knows what to publish.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Step {
    /// A projection ran (the constrained map and maybe the GPF absolute map changed).
    pub projected: bool,
    /// A scan was closed and gave this GPF vehicle fix.
    pub gpf_fix: Option<VehicleFix>,
    /// The AMF fused or initialised a landmark.
    pub amf_updated: bool,
}

impl Step {
    fn merge(&mut self, o: Step) {
        self.projected |= o.projected;
        self.gpf_fix = o.gpf_fix.or(self.gpf_fix);
        self.amf_updated |= o.amf_updated;
    }
}

/// The GPF side's vehicle estimate for gating: the last fix, dead-reckoned since.
#[derive(Clone, Copy, Debug)]
struct GpfTrack {
    p: Vector2<f64>,
    cov: Matrix2<f64>,
}

/// Both filters, their associators and the glue between them.
#[derive(Debug)]
pub struct Mapper {
    cfg: OfflineConfig,
    amf_cfg: AmfConfig,
    amf: Amf,
    gpf: Gpf,
    assoc_amf: Associator,
    assoc_gpf: Associator,
    out: OfflineResult,
    heading: Option<(f64, f64, f64)>, // psi, sigma, stamp
    v: f64,
    w: f64,
    moving_flag: bool,
    t_now: Option<f64>,
    seed: Option<Seed>,
    abs_map: Option<AbsoluteMap>,
    gpf_extra: HashMap<LandmarkId, (Vector2<f64>, Matrix2<f64>)>,
    /// Landmarks the GPF has taken observations of (at most `max_landmarks`).
    gpf_ids: HashSet<LandmarkId>,
    /// The GPF's best sighting of each landmark not yet in its absolute map.
    gpf_sighted: HashMap<LandmarkId, (Vector2<f64>, Matrix2<f64>)>,
    track: GpfTrack,
    /// Cumulative dead reckoning from the odometry, for bridged ACRM observations.
    odo: OdoMark,
    has_odometry: bool,
    /// chi-square gate of the GPF's ACRM observations against its map.
    acrm_gate: f64,
    scan: Vec<(LandmarkId, VlmObservation)>,
    scan_t: f64,
    record: bool,
    history: History,
    truth_track: Vec<(f64, Vector2<f64>)>,
    truth_lm: HashMap<LandmarkId, Vector2<f64>>,
    /// With labels ignored: the sensor labels seen per associated landmark, so that
    /// the metrics can name each associated landmark by its majority label.
    votes_amf: HashMap<LandmarkId, HashMap<LandmarkId, u32>>,
    votes_gpf: HashMap<LandmarkId, HashMap<LandmarkId, u32>>,
    /// The GPF's bearing variance learnt from its innovations (`cfg.adaptive_bearing`).
    bearing: Option<BearingScale>,
}

/// The majority label of each associated landmark.
fn majority(
    votes: &HashMap<LandmarkId, HashMap<LandmarkId, u32>>,
) -> HashMap<LandmarkId, LandmarkId> {
    votes
        .iter()
        .filter_map(|(&id, v)| {
            v.iter()
                .max_by_key(|&(&label, &n)| (n, std::cmp::Reverse(label)))
                .map(|(&label, _)| (id, label))
        })
        .collect()
}

impl Mapper {
    /// A mapper with `cfg`; `initial` overrides the AMF's initial pose `[x, y, psi]`.
    /// With `record` it keeps a [`History`] (memory linear in the updates).
    pub fn new(
        cfg: &OfflineConfig,
        initial: Option<[f64; 3]>,
        record: bool,
    ) -> Result<Self, GpfError> {
        let mut amf_cfg = cfg.amf;
        if let Some(m) = &cfg.range_noise {
            m.validate()?;
        }
        if let Some(m) = &cfg.adaptive_bearing {
            m.validate()?;
        }
        if let Some(o) = cfg.odometry {
            o.validate()?;
            amf_cfg.odometry = Some(o);
        }
        if let Some([x, y, psi]) = initial {
            amf_cfg.x0 = [x, y];
            amf_cfg.psi0 = psi;
        }
        let seed = match cfg.seed {
            SeedPolicy::FirstSeen => None,
            SeedPolicy::Fixed {
                landmark,
                x,
                y,
                var,
            } => {
                if !(x.is_finite() && y.is_finite() && var.is_finite() && var >= 0.0) {
                    return Err(GpfError::Config("seed position or variance invalid".into()));
                }
                Some(Seed {
                    landmark,
                    p: Vector2::new(x, y),
                    P: Matrix2::identity() * var,
                })
            }
        };
        let p0 = Vector2::new(amf_cfg.x0[0], amf_cfg.x0[1]);
        Ok(Self {
            amf: Amf::new(amf_cfg)?,
            gpf: Gpf::new(cfg.gpf.clone())?,
            assoc_amf: Associator::new(cfg.association)?,
            assoc_gpf: Associator::new(cfg.association)?,
            track: GpfTrack {
                p: p0,
                cov: Matrix2::identity() * amf_cfg.sigma0_xy.powi(2),
            },
            odo: OdoMark {
                p: Vector2::zeros(),
                C: Matrix2::zeros(),
            },
            has_odometry: false,
            acrm_gate: crate::linalg::chi2_gate_2dof(cfg.gpf_gate_probability)?,
            cfg: cfg.clone(),
            amf_cfg,
            out: OfflineResult::default(),
            heading: None,
            v: 0.0,
            w: 0.0,
            moving_flag: false,
            t_now: None,
            seed,
            abs_map: None,
            gpf_extra: HashMap::new(),
            gpf_sighted: HashMap::new(),
            gpf_ids: HashSet::new(),
            scan: Vec::new(),
            scan_t: f64::NAN,
            record,
            history: History::default(),
            truth_track: Vec::new(),
            truth_lm: HashMap::new(),
            votes_amf: HashMap::new(),
            votes_gpf: HashMap::new(),
            bearing: cfg.adaptive_bearing.map(BearingScale::new),
        })
    }

    /// The GPF.
    pub fn gpf(&self) -> &Gpf {
        &self.gpf
    }

    /// The AMF.
    pub fn amf(&self) -> &Amf {
        &self.amf
    }

    /// The GPF's current absolute map, once the seed is in a projected map.
    pub fn absolute(&self) -> Option<&AbsoluteMap> {
        self.abs_map.as_ref()
    }

    /// Counters so far.
    pub fn stats(&self) -> &RunStats {
        &self.out.stats
    }

    /// The history kept so far (empty unless recording).
    pub fn history(&self) -> &History {
        &self.history
    }

    /// Sets the external move-then-stop flag (for sources without odometry). Motion is
    /// accounted from the current time on.
    pub fn set_moving(&mut self, t: f64, moving: bool) -> Result<Step, GpfError> {
        let s = self.advance(t)?;
        self.moving_flag = moving;
        Ok(s)
    }

    fn moving(&self) -> bool {
        self.moving_flag || self.v.abs() > self.cfg.still_v || self.w.abs() > self.cfg.still_w
    }

    /// Advances the motion model to `t` and closes the current scan if `t` is past it.
    pub fn advance(&mut self, t: f64) -> Result<Step, GpfError> {
        if !t.is_finite() {
            return Err(GpfError::InvalidObservation("event time not finite".into()));
        }
        let mut step = Step::default();
        if let Some(t0) = self.t_now {
            let dt = t - t0;
            if dt > 0.0 && self.moving() {
                let (psi, sig) = self.heading.map_or((0.0, 0.0), |h| (h.0, h.1));
                if self.v.abs() > self.cfg.still_v || self.w.abs() > self.cfg.still_w {
                    self.amf
                        .predict_odometry(self.v, self.w, dt, psi, sig * sig)?;
                } else {
                    // moving with no odometry: a random walk of the position
                    self.amf.predict_move(
                        Vector2::zeros(),
                        Matrix2::identity() * (self.amf_cfg.q_xy * dt),
                    )?;
                }
                self.gpf.note_motion(t);
                let (s, c) = psi.sin_cos();
                let d = Vector2::new(c, s) * (self.v * dt);
                match self.cfg.odometry.filter(|_| self.has_odometry) {
                    Some(n) => {
                        let q = n.step_xy(self.v * dt, self.w * dt, psi, sig * sig);
                        self.odo.p += d;
                        self.odo.C += q;
                        self.track.p += d;
                        self.track.cov += q;
                    }
                    None => {
                        self.track.p += d;
                        self.track.cov += Matrix2::identity() * (self.cfg.gpf_track_q * dt);
                    }
                }
            }
        }
        if self.t_now.is_none_or(|t0| t > t0) {
            self.t_now = Some(t);
        }
        if !self.scan.is_empty() && (t - self.scan_t).abs() > self.cfg.gpf.pairing.simultaneity {
            step.gpf_fix = self.finish_scan()?;
        }
        Ok(step)
    }

    fn finish_scan(&mut self) -> Result<Option<VehicleFix>, GpfError> {
        let mut fix = None;
        if let Some(m) = &self.abs_map {
            if let Some(f) = m.vehicle_fix(self.scan_t, &self.scan)? {
                self.track.p = Vector2::new(f.x, f.y);
                self.track.cov = Matrix2::new(f.cov[0], f.cov[1], f.cov[2], f.cov[3]);
                self.out.gpf.track.push(f);
                fix = Some(f);
            }
        }
        self.scan.clear();
        Ok(fix)
    }

    /// Feeds one event.
    pub fn push(&mut self, e: &Event) -> Result<Step, GpfError> {
        let Some(t) = e.time() else {
            if let Event::LandmarkTruth { id, x, y } = *e {
                self.truth_lm.insert(id, Vector2::new(x, y));
            }
            return Ok(Step::default());
        };
        let mut step = self.advance(t)?;
        match *e {
            Event::Heading { t, psi, sigma } => self.heading(t, psi, sigma)?,
            Event::Odometry { v, w, .. } => {
                if !(v.is_finite() && w.is_finite()) {
                    return Err(GpfError::InvalidObservation(format!(
                        "bad odometry at t={t}"
                    )));
                }
                self.v = v;
                self.w = w;
                self.has_odometry = true;
            }
            Event::Moving { moving, .. } => self.moving_flag = moving,
            Event::Truth { x, y, .. } => self.truth_track.push((t, Vector2::new(x, y))),
            Event::LandmarkTruth { .. } => {}
            Event::Landmark {
                t,
                range,
                bearing,
                sigma_range,
                sigma_bearing,
                label,
            } => {
                let Some((psi, sig, stamp)) = self.heading else {
                    self.out.stats.landmark_obs += 1;
                    self.out.stats.no_heading += 1;
                    return Ok(step);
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
                step.merge(self.observe_inner(obs)?);
            }
        }
        Ok(step)
    }

    /// A ground-truth vehicle position (metrics only: it does not advance the filters,
    /// so that a run with truth computes the same maps as one without).
    pub fn truth_pose(&mut self, t: f64, p: Vector2<f64>) {
        if t.is_finite() && p.x.is_finite() && p.y.is_finite() {
            self.truth_track.push((t, p));
        }
    }

    /// A ground-truth landmark position (metrics only).
    pub fn truth_landmark(&mut self, id: LandmarkId, p: Vector2<f64>) {
        if p.x.is_finite() && p.y.is_finite() {
            self.truth_lm.insert(id, p);
        }
    }

    /// A heading sample (the gyro's integrated heading and its sigma).
    pub fn heading(&mut self, t: f64, psi: f64, sigma: f64) -> Result<(), GpfError> {
        if !(psi.is_finite() && sigma.is_finite() && sigma >= 0.0) {
            return Err(GpfError::InvalidObservation(format!(
                "bad heading at t={t}"
            )));
        }
        self.heading = Some((psi, sigma, t));
        if self.cfg.amf_uses_heading && self.amf_cfg.model == VehicleModel::Pose && sigma > 0.0 {
            self.amf.update_heading(psi, sigma)?;
        }
        Ok(())
    }

    /// A VLM observation that carries its own heading (as LANDMARK_OBS does).
    pub fn observe(&mut self, obs: VlmObservation) -> Result<Step, GpfError> {
        let mut step = self.advance(obs.t)?;
        step.merge(self.observe_inner(obs)?);
        Ok(step)
    }

    fn observe_inner(&mut self, obs: VlmObservation) -> Result<Step, GpfError> {
        let mut step = Step::default();
        self.out.stats.landmark_obs += 1;
        obs.validate()?;
        let obs = self.cfg.range_noise.map_or(obs, |m| m.apply(&obs));
        let (t, label) = (obs.t, obs.label);
        // ---- AMF ----
        let a = self.assoc_amf.associate(
            label,
            &self.amf.candidates(&obs),
            self.amf.world_point(&obs),
        )?;
        let amf_id = match a {
            Association::Labelled(id) | Association::Confirmed { id, .. }
                if !self.amf.has(id) && self.amf.landmark_ids().len() >= self.cfg.max_landmarks =>
            {
                self.out.stats.capped += 1;
                None
            }
            Association::Labelled(id)
            | Association::Matched { id, .. }
            | Association::Confirmed { id, .. } => Some(id),
            Association::Ambiguous(_) => {
                self.out.stats.ambiguous += 1;
                None
            }
            Association::Tentative { .. } => {
                self.out.stats.tentative += 1;
                None
            }
        };
        let ignored = self.cfg.association.labels == LabelPolicy::Ignore;
        if let (true, Some(id), Some(l)) = (ignored, amf_id, label) {
            *self.votes_amf.entry(id).or_default().entry(l).or_default() += 1;
        }
        if let Some(id) = amf_id {
            match self.amf.observe(id, &obs)? {
                AmfOutcome::Updated { .. } => {
                    self.out.stats.amf_updates += 1;
                    step.amf_updated = true;
                }
                AmfOutcome::Initialised => {
                    self.out.stats.amf_initialised += 1;
                    step.amf_updated = true;
                }
                AmfOutcome::Rejected { .. } => self.out.stats.amf_rejected += 1,
            }
            if self.record && step.amf_updated {
                if let Some((_, c)) = self.amf.landmark(id) {
                    self.history.amf_det.push(DetSample {
                        t,
                        i: id,
                        j: id,
                        det: c.determinant(),
                    });
                }
            }
            let (p, c) = self.amf.vehicle();
            self.out.amf.track.push(TrackPoint {
                t,
                x: p.x,
                y: p.y,
                cov: crate::linalg::cov4(&c),
            });
        }
        // ---- GPF ----
        let world = self.world_point(&obs);
        let gid = if self.cfg.association.labels == LabelPolicy::Trust && label.is_some() {
            label
        } else {
            let veh = (self.track.p, self.track.cov);
            let mut cands = Vec::new();
            if let Some(m) = &self.abs_map {
                for l in &m.landmarks {
                    if let Some((p, c)) = m.get(l.id) {
                        cands.extend(range_bearing_candidate(l.id, veh, (p, c), &obs));
                    }
                }
            }
            for (&id, &(p, c)) in &self.gpf_extra {
                if self.abs_map.as_ref().is_none_or(|m| m.get(id).is_none()) {
                    cands.extend(range_bearing_candidate(id, veh, (p, c), &obs));
                }
            }
            match self.assoc_gpf.associate(None, &cands, world)? {
                Association::Matched { id, .. } | Association::Labelled(id) => Some(id),
                Association::Confirmed { id, p } => {
                    self.gpf_extra.insert(id, (p, world.1));
                    Some(id)
                }
                Association::Ambiguous(_) => {
                    self.out.stats.ambiguous += 1;
                    None
                }
                Association::Tentative { .. } => {
                    self.out.stats.tentative += 1;
                    None
                }
            }
        };
        let Some(gid) = gid else { return Ok(step) };
        if !self.gpf_ids.contains(&gid) {
            if self.gpf_ids.len() >= self.cfg.max_landmarks {
                self.out.stats.capped += 1;
                return Ok(step);
            }
            self.gpf_ids.insert(gid);
        }
        if !self.vlm_admissible(gid, &obs)? {
            self.out.stats.gpf_rejected += 1;
            return Ok(step);
        }
        if let (true, Some(l)) = (ignored, label) {
            *self.votes_gpf.entry(gid).or_default().entry(l).or_default() += 1;
        }
        if self.seed.is_none() {
            // default seed: the first landmark seen, where the vehicle estimate and
            // this observation put it
            self.seed = Some(Seed {
                landmark: gid,
                p: world.0,
                P: world.1,
            });
        }
        let odo = (self.has_odometry && self.cfg.odometry.is_some()).then_some(self.odo);
        let mut ups = Vec::new();
        let bridges_before = self.gpf.bridges();
        let rel_obs = self.bearing.map_or(obs, |b| b.apply(&obs));
        let zs = self.gpf.pair(gid, &rel_obs, odo)?;
        // the pairer emits this push's bridges first, then its simultaneous pairing
        let bridged = (self.gpf.bridges() - bridges_before) as usize;
        for (k, z) in zs.iter().enumerate() {
            let nis = self.acrm_nis(z)?;
            if nis.is_none_or(|n| n <= self.acrm_gate) {
                // learnt against the relative state only, so that the relative map does
                // not depend on how the projection placed the absolute one
                if let (Some(b), true) = (&mut self.bearing, k >= bridged) {
                    if let Some(n) = relative_nis(self.gpf.rmf(), z)? {
                        b.learn(n);
                    }
                }
                ups.push(self.gpf.fuse(z)?);
            } else {
                self.out.stats.acrm_rejected += 1;
            }
        }
        self.out.stats.acrm_obs += ups.len();
        self.out.stats.acrm_bridged = self.gpf.bridges() as usize;
        if self.record {
            for u in &ups {
                let s = &self.gpf.rmf().states()[u.state];
                self.history.rmf_det.push(DetSample {
                    t,
                    i: s.i,
                    j: s.j,
                    det: s.P_r.determinant(),
                });
            }
        }
        self.scan.push((gid, obs));
        self.scan_t = t;
        if self.gpf.project_if_due(t)?.is_some() {
            let _current = self.after_projection(t)?;
            step.projected = true;
        }
        Ok(step)
    }

    /// The gate of a VLM observation of a landmark the GPF's absolute map holds: its
    /// NIS (eq. 2.30 linearised, [`range_bearing_candidate`]) from the GPF's own vehicle
    /// estimate, dead-reckoned since its last fix, as the AMF gates its observations.
    fn vlm_admissible(&mut self, id: LandmarkId, obs: &VlmObservation) -> Result<bool, GpfError> {
        let veh = (self.track.p, self.track.cov);
        if let Some(lm) = self.abs_map.as_ref().and_then(|m| m.get(id)) {
            return match range_bearing_candidate(id, veh, lm, obs) {
                Some(c) => Ok(crate::linalg::nis(&c.nu, &c.s)? <= self.acrm_gate),
                None => Ok(true),
            };
        }
        // not placed yet: against its best earlier sighting from the same vehicle
        // estimate (keeps a misread label from founding a relative state metres off)
        let (p, c) = self.world_point(obs);
        let ok = match self.gpf_sighted.get(&id) {
            Some((q, qc)) => crate::linalg::nis(&(p - q), &(c + qc))? <= self.acrm_gate,
            None => true,
        };
        if ok
            && self
                .gpf_sighted
                .get(&id)
                .is_none_or(|(_, qc)| c.trace() < qc.trace())
        {
            self.gpf_sighted.insert(id, (p, c));
        }
        Ok(ok)
    }

    /// The NIS of an ACRM observation (thesis 2.7 applied to `z_r(i,j)`), its gate:
    /// against `p_j - p_i` predicted from the GPF's absolute map (with the joint
    /// covariance), or from the relative state `p_r(i,j)` when the absolute map does
    /// not hold both. With neither it is `None` (admitted). The gate catches a misread
    /// label, which the RMF would otherwise fuse as a relative state metres off.
    #[allow(non_snake_case)]
    fn acrm_nis(&self, z: &AcrmObservation) -> Result<Option<f64>, GpfError> {
        let from_map = self.abs_map.as_ref().and_then(|m| {
            let a = m.landmarks.iter().position(|l| l.id == z.i)?;
            let b = m.landmarks.iter().position(|l| l.id == z.j)?;
            let (la, lb) = (&m.landmarks[a], &m.landmarks[b]);
            let blk = |r: usize, c: usize| m.joint.fixed_view::<2, 2>(2 * r, 2 * c).into_owned();
            let P = blk(a, a) + blk(b, b) - blk(a, b) - blk(b, a);
            Some((Vector2::new(lb.x - la.x, lb.y - la.y), P))
        });
        match from_map {
            Some((p, P)) => {
                let S = crate::linalg::sym2(&(P + z.R_r));
                Ok(Some(crate::linalg::nis(&(z.z_r - p), &S)?))
            }
            None => relative_nis(self.gpf.rmf(), z),
        }
    }

    /// The observed point in world coordinates from the GPF's vehicle estimate.
    fn world_point(&self, obs: &VlmObservation) -> (Vector2<f64>, Matrix2<f64>) {
        let th = obs.global_bearing();
        let (s, c) = th.sin_cos();
        let r = obs.range;
        let g = Matrix2::new(c, -r * s, s, r * c);
        let rr = Matrix2::new(
            obs.sigma_range.powi(2),
            0.0,
            0.0,
            obs.global_bearing_variance(),
        );
        (
            self.track.p + Vector2::new(r * c, r * s),
            self.track.cov + g * rr * g.transpose(),
        )
    }

    /// Records the projection and re-deduces the absolute map; true if the seed was
    /// in the projected map (so that the absolute map is current).
    fn after_projection(&mut self, t: f64) -> Result<bool, GpfError> {
        let Some(cm) = self.gpf.latest() else {
            return Ok(false);
        };
        if self.record {
            self.history.projections.push(ProjectionRecord {
                t,
                k: self.out.stats.acrm_obs,
                counts: cm.counts.clone(),
                max_residual: cm.max_residual,
            });
            for (k, s) in cm.states.iter().enumerate() {
                let det = cm.P_rc_block(k, k).determinant();
                self.history.gpf_det.push(DetSample {
                    t,
                    i: s.i,
                    j: s.j,
                    det,
                });
                self.history.det_diff.push(DetSample {
                    t,
                    i: s.i,
                    j: s.j,
                    det: s.P_r.determinant() - det,
                });
            }
        }
        if let Some(sd) = &self.seed {
            if cm
                .states
                .iter()
                .any(|s| s.i == sd.landmark || s.j == sd.landmark)
            {
                self.abs_map = Some(AbsoluteMap::from_constrained(
                    cm,
                    sd,
                    Traversal::BreadthFirst,
                )?);
                return Ok(true);
            }
        }
        Ok(false)
    }

    /// Runs a projection now (on request), whatever the schedule says. `None` when
    /// the map is empty, else whether the absolute map is current.
    pub fn project_now(&mut self) -> Result<Option<bool>, GpfError> {
        if self.gpf.rmf().states().is_empty() {
            return Ok(None);
        }
        let t = self.t_now.unwrap_or(0.0);
        self.gpf.request_projection();
        self.gpf.project_now(t)?;
        self.after_projection(t).map(Some)
    }

    /// The seed landmark in use.
    pub fn seed(&self) -> Option<LandmarkId> {
        self.seed.map(|s| s.landmark)
    }

    /// Closes the last scan, runs a final projection and returns every output, with
    /// metrics when truth was given.
    pub fn finish(mut self) -> Result<(OfflineResult, History), GpfError> {
        if !self.scan.is_empty() {
            self.finish_scan()?;
        }
        let projected = self.project_now()?;
        let mut out = std::mem::take(&mut self.out);
        if let Some(current) = projected {
            if let Some(cm) = self.gpf.latest() {
                out.gpf.relative = cm.output();
                out.gpf.constraints = cm.counts.clone();
                out.gpf.max_loop_residual = cm.max_residual;
            }
            if let (true, Some(m)) = (current, &self.abs_map) {
                out.gpf.landmarks = m.landmarks.clone();
                out.gpf.unreachable = m.unreachable.clone();
            }
        }
        out.gpf.projections = self.gpf.projections();
        out.gpf.components = self.gpf.rmf().network().component_count();
        out.gpf.seed = self.seed();
        out.amf.landmarks = self.amf.landmarks();
        if !self.truth_lm.is_empty() {
            if self.votes_amf.is_empty() && self.votes_gpf.is_empty() {
                out.metrics = Some(run_metrics(&out, &self.truth_lm, &self.truth_track));
            } else {
                // labels were ignored by the filters: name each associated landmark by
                // the labels of the observations associated with it, for the metrics only
                let (ma, mg) = (majority(&self.votes_amf), majority(&self.votes_gpf));
                let mut named = out.clone();
                for l in &mut named.amf.landmarks {
                    l.id = ma.get(&l.id).copied().unwrap_or(LandmarkId::MAX);
                }
                for l in &mut named.gpf.landmarks {
                    l.id = mg.get(&l.id).copied().unwrap_or(LandmarkId::MAX);
                }
                named.gpf.seed = named
                    .gpf
                    .seed
                    .map(|s| mg.get(&s).copied().unwrap_or(LandmarkId::MAX));
                for r in &mut named.gpf.relative {
                    r.i = mg.get(&r.i).copied().unwrap_or(LandmarkId::MAX);
                    r.j = mg.get(&r.j).copied().unwrap_or(LandmarkId::MAX);
                }
                out.metrics = Some(run_metrics(&named, &self.truth_lm, &self.truth_track));
            }
        }
        Ok((out, self.history))
    }
}

/// The NIS of an ACRM observation against its relative state `p_r(i,j)` (thesis 2.7),
/// `None` while the state does not exist.
#[allow(non_snake_case)]
fn relative_nis(rmf: &crate::rmf::Rmf, z: &AcrmObservation) -> Result<Option<f64>, GpfError> {
    let Some(s) = rmf.state(z.i, z.j) else {
        return Ok(None);
    };
    let sign = if s.i == z.i { 1.0 } else { -1.0 };
    let S = crate::linalg::sym2(&(s.P_r + z.R_r));
    Ok(Some(crate::linalg::nis(&(z.z_r - s.p_r * sign), &S)?))
}
