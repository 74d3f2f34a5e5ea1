//! The geometric projection filter (thesis 4.6-4.9, Fig. 4.10): the RMF stage fed by
//! the ACRM pairer, and the projection stage run by the scheduler. Fusion never waits
//! for a projection: [`Gpf::observe`] does O(1) work per ACRM observation, and
//! [`Gpf::project_if_due`] is a separate call the owner makes when it suits it.

use serde::{Deserialize, Serialize};

use crate::acrm::{AcrmObservation, AcrmPairer, OdoMark, PairingRule};
use crate::constraints::{ExternalConstraint, LoopRule};
use crate::error::GpfError;
use crate::observation::{LandmarkId, VlmObservation};
use crate::projection::{project_submap, ConstrainedMap, DEFAULT_RANK_TOL};
use crate::rmf::{Rmf, RmfUpdate};
use crate::scheduler::{SchedulePolicy, Scheduler};

/// GPF configuration.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GpfConfig {
    /// Which VLM observations may be paired (4.3.8).
    pub pairing: PairingRule,
    /// Loop rule for the constraint equation.
    pub loop_rule: LoopRule,
    /// When to project.
    pub schedule: SchedulePolicy,
    /// Landmarks of the sub-map to constrain (None: the whole map).
    pub submap: Option<Vec<LandmarkId>>,
    /// External constraints (4.10.2).
    pub externals: Vec<ExternalConstraint>,
    /// Relative pivot tolerance of the rank-revealing factorisation.
    pub rank_tol: f64,
}

impl Default for GpfConfig {
    fn default() -> Self {
        Self {
            pairing: PairingRule::default(),
            loop_rule: LoopRule::CycleBasis,
            schedule: SchedulePolicy::default(),
            submap: None,
            externals: Vec::new(),
            rank_tol: DEFAULT_RANK_TOL,
        }
    }
}

/// The GPF: RMF + pairer + scheduled projection.
#[derive(Clone, Debug)]
pub struct Gpf {
    cfg: GpfConfig,
    rmf: Rmf,
    pairer: AcrmPairer,
    scheduler: Scheduler,
    latest: Option<ConstrainedMap>,
    buf: Vec<AcrmObservation>,
    projections: u64,
}

impl Gpf {
    /// A GPF with `cfg`.
    pub fn new(cfg: GpfConfig) -> Result<Self, GpfError> {
        if !(cfg.pairing.simultaneity >= 0.0 && cfg.pairing.simultaneity.is_finite()) {
            return Err(GpfError::Config("pairing.simultaneity must be >= 0".into()));
        }
        if !(cfg.pairing.max_bridge_gap >= 0.0 && cfg.pairing.max_bridge_gap.is_finite()) {
            return Err(GpfError::Config(
                "pairing.max_bridge_gap must be >= 0".into(),
            ));
        }
        if cfg
            .pairing
            .max_bridge_range
            .is_some_and(|r| !(r > 0.0 && r.is_finite()))
        {
            return Err(GpfError::Config(
                "pairing.max_bridge_range must be > 0".into(),
            ));
        }
        if !(cfg.rank_tol > 0.0 && cfg.rank_tol < 1.0) {
            return Err(GpfError::Config("rank_tol must be in (0, 1)".into()));
        }
        if let SchedulePolicy::EverySeconds { seconds } = cfg.schedule {
            if !(seconds > 0.0 && seconds.is_finite()) {
                return Err(GpfError::Config("schedule period must be > 0".into()));
            }
        }
        Ok(Self {
            pairer: AcrmPairer::new(cfg.pairing),
            scheduler: Scheduler::new(cfg.schedule),
            cfg,
            rmf: Rmf::new(),
            latest: None,
            buf: Vec::new(),
            projections: 0,
        })
    }

    /// The configuration.
    pub fn config(&self) -> &GpfConfig {
        &self.cfg
    }

    /// The unconstrained relative map.
    pub fn rmf(&self) -> &Rmf {
        &self.rmf
    }

    /// The most recent constrained map, if a projection has run.
    pub fn latest(&self) -> Option<&ConstrainedMap> {
        self.latest.as_ref()
    }

    /// Projections run so far.
    pub fn projections(&self) -> u64 {
        self.projections
    }

    /// The vehicle moved during an interval ending at `t` (see [`AcrmPairer`]).
    pub fn note_motion(&mut self, t: f64) {
        self.pairer.note_motion(t);
    }

    /// Adds a VLM observation of landmark `id`; fuses the ACRM observations it
    /// completes. Returns the RMF updates made.
    pub fn observe(
        &mut self,
        id: LandmarkId,
        obs: &VlmObservation,
    ) -> Result<Vec<RmfUpdate>, GpfError> {
        self.buf.clear();
        self.pairer.push(id, *obs, &mut self.buf)?;
        let mut ups = Vec::with_capacity(self.buf.len());
        for k in 0..self.buf.len() {
            let z = self.buf[k];
            ups.push(self.fuse(&z)?);
        }
        Ok(ups)
    }

    /// Adds a VLM observation of landmark `id` (with the vehicle's dead-reckoned mark,
    /// if any) to the pairer and returns the ACRM observations it completes, without
    /// fusing them: the owner gates them and calls [`Gpf::fuse`].
    pub fn pair(
        &mut self,
        id: LandmarkId,
        obs: &VlmObservation,
        odo: Option<OdoMark>,
    ) -> Result<Vec<AcrmObservation>, GpfError> {
        let mut out = Vec::new();
        self.pairer.push_with_odometry(id, *obs, odo, &mut out)?;
        Ok(out)
    }

    /// Bridged ACRM observations formed so far.
    pub fn bridges(&self) -> u64 {
        self.pairer.bridges()
    }

    /// Fuses one ACRM observation directly.
    pub fn fuse(&mut self, z: &AcrmObservation) -> Result<RmfUpdate, GpfError> {
        let u = self.rmf.update(z)?;
        self.scheduler.observed();
        Ok(u)
    }

    /// Asks for a projection at the next [`Gpf::project_if_due`].
    pub fn request_projection(&mut self) {
        self.scheduler.request();
    }

    /// Runs the projection if the schedule says so; returns the new map if it ran.
    pub fn project_if_due(&mut self, t: f64) -> Result<Option<&ConstrainedMap>, GpfError> {
        if !self.scheduler.due(t) {
            return Ok(None);
        }
        self.project_now(t).map(Some)
    }

    /// Runs the projection now over the configured sub-map.
    pub fn project_now(&mut self, t: f64) -> Result<&ConstrainedMap, GpfError> {
        let cm = project_submap(
            &self.rmf,
            self.cfg.submap.as_deref(),
            self.cfg.loop_rule,
            &self.cfg.externals,
            self.cfg.rank_tol,
        )?;
        self.scheduler.done(t);
        self.projections += 1;
        Ok(self.latest.insert(cm))
    }
}
