//! What the suite's bus messages mean to the [`Mapper`], message by message: the one
//! front end that both the live `gpf` process ([`crate::process`]) and `oberon map run`
//! over a log of the suite use. Fed the same messages in the same order, the two
//! therefore compute the same maps, bit for bit.
//!
//! - LANDMARK_OBS: one VLM observation, with the heading it carries;
//! - HEADING: the gyro's integrated heading (the AMF's psi in the pose model);
//! - ODOMETRY: the odometer's speed and rate of turn, timed by its own `stamp`, used
//!   exactly as the JSONL `odometry` event offline (held until the next one); once
//!   one has arrived, the odometry says when the vehicle moves and THRUSTER_CMD no
//!   longer does;
//! - THRUSTER_CMD: the vehicle counts as moving while the surge demand
//!   `(port + starboard) / 2` exceeds [`FeedConfig::moving_threshold`] in magnitude and
//!   for [`FeedConfig::settle`] seconds after (move-then-stop, 6.3.2; the differential
//!   that holds the heading at a waypoint is not a move); the end of a move is noted by
//!   whichever message shows that the settle time has passed;
//! - SIM_TRUTH, SIM_WORLD: ground truth for the metrics, only when
//!   [`FeedConfig::truth`] is set (offline); they never touch the filters.
//!
//! # Time, and the projection schedule
//! Time is the header stamp of each message in seconds since the UNIX epoch, times the
//! mission's `time_scale` (so that a mission run faster than the wall clock keeps its
//! mission-time periods: the settle time, the AMF's process noise per second, the
//! pairing window and a `project_seconds` schedule). Nothing here reads a clock, so the
//! projection schedule ([`crate::scheduler`]) is a function of the messages alone:
//! every N fused ACRM observations, or every T seconds of *stamp* time. A replay with
//! the original stamps (`oberon play --original-stamps`) gives the same schedule as the
//! live run; a re-stamped replay gives the same schedule too when it counts
//! observations, and one shifted by the replay's timing jitter when it counts seconds.
//!
//! Pure: no I/O, no clock, no async; bad messages are errors for the caller to count
//! and skip.

use nalgebra::Vector2;
use oberon_protocol::payloads::{
    Heading, LandmarkObs, LandmarkObsV1, Odometry, SimTruth, SimWorld, ThrusterCmd, HEADING,
    LANDMARK_OBS, ODOMETRY, SIM_TRUTH, SIM_WORLD, THRUSTER_CMD,
};
use oberon_protocol::{codec, HeaderRef, Payload, Topic};

use crate::absolute::VehicleFix;
use crate::error::GpfError;
use crate::mapper::{History, Mapper, Step};
use crate::observation::VlmObservation;
use crate::vocabulary::{Event, OfflineConfig, OfflineResult};

/// How bus messages drive the mapper.
#[derive(Debug, Clone, PartialEq)]
pub struct FeedConfig {
    /// The filters' settings.
    pub mapper: OfflineConfig,
    /// |surge demand| = |port + starboard| / 2 above which the vehicle moves (0..1).
    pub moving_threshold: f64,
    /// Mission seconds after the last moving command until the vehicle counts as still.
    pub settle: f64,
    /// Least mission time between two AMF maps published on AMF updates [s].
    pub amf_map_period: f64,
    /// Mission seconds per stamp second (the mission's `time_scale`).
    pub time_scale: f64,
    /// Keep SIM_TRUTH and SIM_WORLD for the metrics (offline only: memory grows with
    /// the truth track).
    pub truth: bool,
}

impl Default for FeedConfig {
    /// The live process's defaults. With no odometry the AMF's position random walk
    /// while moving must cover the unknown displacement: 0.25 m^2/s (about 0.5 m/s).
    /// With ODOMETRY on the bus: the odometry error model of the offline defaults, and
    /// "held still" below 2 cm/s and 0.6 deg/s, above an odometer's noise at rest.
    /// Neither changes anything until an ODOMETRY arrives.
    fn default() -> Self {
        let mut mapper = OfflineConfig::default();
        mapper.amf.q_xy = 0.25;
        mapper.odometry = Some(crate::motion::OdometryNoise::default());
        mapper.still_v = 0.02;
        mapper.still_w = 0.01;
        Self {
            mapper,
            moving_threshold: 0.05,
            settle: 2.0,
            amf_map_period: 1.0,
            time_scale: 1.0,
            truth: false,
        }
    }
}

/// What a message changed, for a live owner to publish.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Output {
    /// A projection ran: MAP_RELATIVE, the GPF's absolute map and the AMF's map.
    Maps,
    /// A GPF vehicle fix.
    GpfPose(VehicleFix),
    /// The AMF updated: its vehicle pose.
    AmfPose,
    /// The AMF's map (at most once per [`FeedConfig::amf_map_period`]).
    AmfMap,
}

/// The mapper behind the bus messages.
#[derive(Debug)]
pub struct Feed {
    cfg: FeedConfig,
    mapper: Mapper,
    last_heading: Option<(f64, f64)>, // value, time
    moving: bool,
    last_active: f64,
    last_amf_map: f64,
    /// An ODOMETRY has arrived: motion comes from it, not from THRUSTER_CMD.
    odometry: bool,
    /// LANDMARK_OBS messages seen.
    pub observations: u64,
    /// Messages (or their consequences) skipped as invalid.
    pub rejected: u64,
}

fn decode<T: Payload>(topic: &Topic<T>, h: &HeaderRef<'_>, payload: &[u8]) -> Result<T, GpfError> {
    if h.schema != topic.schema() {
        return Err(GpfError::InvalidObservation(format!(
            "{} from {}: schema {:#x}, expected {:#x}",
            h.name,
            h.source,
            h.schema,
            topic.schema()
        )));
    }
    decode_exact(h, payload)
}

fn decode_exact<T: Payload>(h: &HeaderRef<'_>, payload: &[u8]) -> Result<T, GpfError> {
    codec::decode_exact::<T>(payload, "payload")
        .map_err(|e| GpfError::InvalidObservation(format!("{} from {}: {e}", h.name, h.source)))
}

impl Feed {
    /// The messages the feed reads on the bus (SIM_TRUTH and SIM_WORLD only offline).
    pub const INPUTS: &'static [&'static str] =
        &["LANDMARK_OBS", "HEADING", "THRUSTER_CMD", "ODOMETRY"];

    /// A feed with `cfg`; `initial` overrides the AMF's initial pose `[x, y, psi]`;
    /// with `record` the mapper keeps its [`History`] (for figures).
    pub fn new(cfg: FeedConfig, initial: Option<[f64; 3]>, record: bool) -> Result<Self, GpfError> {
        if !(cfg.time_scale.is_finite() && cfg.time_scale > 0.0) {
            return Err(GpfError::Config("time_scale must be > 0".into()));
        }
        Ok(Self {
            mapper: Mapper::new(&cfg.mapper, initial, record)?,
            cfg,
            last_heading: None,
            moving: false,
            last_active: f64::NEG_INFINITY,
            last_amf_map: f64::NEG_INFINITY,
            odometry: false,
            observations: 0,
            rejected: 0,
        })
    }

    /// The mapper.
    pub fn mapper(&self) -> &Mapper {
        &self.mapper
    }

    /// The mapper, for a projection on request.
    pub fn mapper_mut(&mut self) -> &mut Mapper {
        &mut self.mapper
    }

    /// Mission time [s] of a header stamp [ns since the epoch].
    pub fn time(&self, stamp_ns: u64) -> f64 {
        stamp_ns as f64 * 1e-9 * self.cfg.time_scale
    }

    /// Closes the last scan, projects once more and returns every output.
    pub fn finish(self) -> Result<(OfflineResult, History), GpfError> {
        self.mapper.finish()
    }

    fn push_step(step: Step, out: &mut Vec<Output>) {
        if step.projected {
            out.push(Output::Maps);
        }
        if let Some(f) = step.gpf_fix {
            out.push(Output::GpfPose(f));
        }
        if step.amf_updated {
            out.push(Output::AmfPose);
        }
    }

    fn skip(&mut self, what: &str, e: &GpfError) {
        self.rejected += 1;
        tracing::warn!("gpf: skipping {what}: {e}");
    }

    /// Ends the move `settle` seconds after the last moving command.
    fn settle(&mut self, t: f64, out: &mut Vec<Output>) {
        if self.moving && t - self.last_active >= self.cfg.settle {
            let at = self.last_active + self.cfg.settle;
            match self.mapper.set_moving(at, false) {
                Ok(step) => {
                    self.moving = false;
                    Self::push_step(step, out);
                }
                Err(e) => self.skip("the end of a move", &e),
            }
        }
    }

    /// One frame of any name: the mapper's inputs are used (and truth when configured),
    /// the rest ignored. Returns whether the frame was used; a bad frame of a used name
    /// is counted, logged and skipped.
    pub fn frame(&mut self, h: &HeaderRef<'_>, payload: &[u8], out: &mut Vec<Output>) -> bool {
        let t = self.time(h.stamp);
        let r = match h.name {
            "LANDMARK_OBS" if h.schema == LandmarkObsV1::SCHEMA => {
                // A log recorded before LandmarkObs version 2.
                decode_exact::<LandmarkObsV1>(h, payload)
                    .map(|o| self.landmark(t, &LandmarkObs::from(o), out))
            }
            "LANDMARK_OBS" => decode(&LANDMARK_OBS, h, payload).map(|o| self.landmark(t, &o, out)),
            "HEADING" => decode(&HEADING, h, payload).map(|v| self.heading(t, &v, out)),
            "THRUSTER_CMD" => decode(&THRUSTER_CMD, h, payload).map(|c| self.thrust(t, &c, out)),
            "ODOMETRY" => decode(&ODOMETRY, h, payload).map(|o| self.odometry(t, &o, out)),
            "SIM_TRUTH" if self.cfg.truth => {
                decode(&SIM_TRUTH, h, payload).map(|v: SimTruth| self.truth_pose(t, &v))
            }
            "SIM_WORLD" if self.cfg.truth => {
                decode(&SIM_WORLD, h, payload).map(|w: SimWorld| self.truth_world(&w))
            }
            _ => return false,
        };
        match r {
            Ok(()) => true,
            Err(e) => {
                self.skip(&format!("a {} frame", h.name), &e);
                false
            }
        }
    }

    /// A LANDMARK_OBS received at mission time `t_recv` (its header stamp). The
    /// observation is timed by its own `stamp` when it carries one (the sonar's
    /// mid-valley time), else by the header stamp; a stamp after the header's is
    /// impossible and replaced by it, so that time never runs ahead of the bus.
    pub fn landmark(&mut self, t_recv: f64, o: &LandmarkObs, out: &mut Vec<Output>) {
        self.observations += 1;
        let t = if o.stamp > 0 {
            self.time(o.stamp).min(t_recv)
        } else {
            t_recv
        };
        self.settle(t_recv, out);
        // Two observations referenced to the same HEADING sample share its error (the
        // ACRM covariance adds the cross term); otherwise the heading is its own sample.
        let heading_stamp = match self.last_heading {
            Some((h, th)) if h == o.heading => th,
            _ => t,
        };
        let obs = VlmObservation {
            t,
            range: o.range,
            bearing: o.bearing,
            sigma_range: o.sigma_range,
            sigma_bearing: o.sigma_bearing,
            heading: o.heading,
            sigma_heading: o.sigma_heading,
            heading_stamp,
            label: o.label,
        };
        match self.mapper.observe(obs) {
            Ok(step) => {
                let amf_due = step.amf_updated
                    && !step.projected
                    && t - self.last_amf_map >= self.cfg.amf_map_period;
                Self::push_step(step, out);
                if amf_due {
                    self.last_amf_map = t;
                    out.push(Output::AmfMap);
                }
            }
            Err(e) => self.skip("a LANDMARK_OBS", &e),
        }
    }

    /// A HEADING at mission time `t`.
    pub fn heading(&mut self, t: f64, h: &Heading, out: &mut Vec<Output>) {
        self.settle(t, out);
        let r = self
            .mapper
            .advance(t)
            .and_then(|s| self.mapper.heading(t, h.heading, h.sigma).map(|_| s));
        match r {
            Ok(step) => {
                self.last_heading = Some((h.heading, t));
                Self::push_step(step, out);
            }
            Err(e) => self.skip("a HEADING", &e),
        }
    }

    /// An ODOMETRY received at mission time `t_recv`, timed by its own `stamp` (never
    /// later than `t_recv`), as a JSONL `odometry` event. The first one ends any move
    /// begun by THRUSTER_CMD: from then on the odometry alone says when the vehicle moves.
    pub fn odometry(&mut self, t_recv: f64, o: &Odometry, out: &mut Vec<Output>) {
        let t = if o.stamp > 0 {
            self.time(o.stamp).min(t_recv)
        } else {
            t_recv
        };
        if !self.odometry {
            self.odometry = true;
            if self.moving {
                self.moving = false;
                match self.mapper.set_moving(t, false) {
                    Ok(step) => Self::push_step(step, out),
                    Err(e) => return self.skip("an ODOMETRY", &e),
                }
            }
        }
        match self.mapper.push(&Event::Odometry { t, v: o.v, w: o.w }) {
            Ok(step) => Self::push_step(step, out),
            Err(e) => self.skip("an ODOMETRY", &e),
        }
    }

    /// A THRUSTER_CMD at mission time `t` (ignored once ODOMETRY arrives).
    pub fn thrust(&mut self, t: f64, c: &ThrusterCmd, out: &mut Vec<Output>) {
        if self.odometry {
            return;
        }
        let active = (0.5 * (c.port + c.starboard)).abs() > self.cfg.moving_threshold;
        if !active {
            return self.settle(t, out);
        }
        self.last_active = t;
        match self.mapper.set_moving(t, true) {
            Ok(step) => {
                self.moving = true;
                Self::push_step(step, out);
            }
            Err(e) => self.skip("a THRUSTER_CMD", &e),
        }
    }

    fn truth_pose(&mut self, t: f64, v: &SimTruth) {
        self.mapper.truth_pose(t, Vector2::new(v.x, v.y));
    }

    fn truth_world(&mut self, w: &SimWorld) {
        for l in &w.landmarks {
            self.mapper.truth_landmark(l.id, Vector2::new(l.x, l.y));
        }
    }
}
