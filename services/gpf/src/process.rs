//! The `gpf` bus process: the only part of this crate that talks to the bus.
//!
//! It subscribes to LANDMARK_OBS (range, bearing, sigmas and the heading at that time),
//! HEADING (the gyro's integrated heading) and THRUSTER_CMD, feeds a [`Mapper`] with
//! them, and publishes what changed:
//! - MAP_RELATIVE (unconstrained and constrained states) after every projection;
//! - MAP_ABSOLUTE with `filter: gpf` after every projection whose map holds the seed,
//!   and with `filter: amf` after every projection and at most once per
//!   [`ProcessConfig::amf_map_period`] of message time on AMF updates;
//! - VEHICLE_POSE with `filter: gpf` for every vehicle fix (one per scan with mapped
//!   landmarks) and with `filter: amf` after every AMF update.
//!
//! Time is the header stamp of each message (seconds since the UNIX epoch). The suite
//! publishes no odometry message, so motion comes from THRUSTER_CMD: the vehicle counts
//! as moving while the surge demand `(port + starboard) / 2` exceeds
//! [`ProcessConfig::moving_threshold`] in magnitude and for [`ProcessConfig::settle`]
//! seconds after (move-then-stop, 6.3.2; the differential that holds the heading at a
//! waypoint is not a move). That tells the AMF when to add process noise (with no
//! displacement known, a random walk of [`ProcessConfig::new`]'s `q_xy`, sized for the
//! vehicle's speed) and the ACRM pairer not to pair across a move (4.3.8).
//!
//! Bad messages (wrong schema, invalid numbers) are logged and skipped, never fatal.

use std::future::Future;

use oberon_protocol::payloads::{
    AbsoluteLandmark as WireLandmark, Heading, LandmarkObs, MapAbsolute, MapFilter, MapRelative,
    RelativeState as WireRelative, ThrusterCmd, VehiclePose, HEADING, LANDMARK_OBS, MAP_ABSOLUTE,
    MAP_RELATIVE, THRUSTER_CMD, VEHICLE_POSE,
};
use oberon_protocol::{Comms, ConnectError, Message, Options, PublishError};

use crate::absolute::AbsoluteLandmark;
use crate::mapper::{Mapper, Step};
use crate::observation::VlmObservation;
use crate::offline::OfflineConfig;
use crate::GpfError;

/// Configuration of the bus process.
#[derive(Debug, Clone)]
pub struct ProcessConfig {
    /// How to join the hub (name `gpf` by convention).
    pub options: Options,
    /// The filters' settings.
    pub mapper: OfflineConfig,
    /// |surge demand| = |port + starboard| / 2 above which the vehicle moves (0..1).
    pub moving_threshold: f64,
    /// Seconds after the last moving command until the vehicle counts as still.
    pub settle: f64,
    /// Least message time between two AMF maps published on AMF updates [s].
    pub amf_map_period: f64,
}

impl ProcessConfig {
    /// Defaults for `options`. With no odometry the AMF's position random walk while
    /// moving must cover the unknown displacement: 0.25 m^2/s (about 0.5 m/s).
    pub fn new(options: Options) -> Self {
        let mut mapper = OfflineConfig::default();
        mapper.amf.q_xy = 0.25;
        Self {
            options,
            mapper,
            moving_threshold: 0.05,
            settle: 2.0,
            amf_map_period: 1.0,
        }
    }
}

/// What the process did, returned on shutdown.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Summary {
    /// LANDMARK_OBS messages received.
    pub observations: u64,
    /// Messages skipped as invalid.
    pub rejected: u64,
    /// Projections run.
    pub projections: u64,
    /// Messages published.
    pub published: u64,
}

/// Why the process stopped.
#[derive(Debug, thiserror::Error)]
pub enum ProcessError {
    /// The hub refused or could not be reached.
    #[error("gpf: cannot join the hub: {0}")]
    Connect(#[from] ConnectError),
    /// Publishing failed.
    #[error("gpf: cannot publish {name}: {source}")]
    Publish {
        /// Message name.
        name: &'static str,
        /// The cause.
        #[source]
        source: PublishError,
    },
    /// The configuration is invalid.
    #[error("gpf: {0}")]
    Config(#[from] GpfError),
}

fn seconds(stamp_ns: u64) -> f64 {
    stamp_ns as f64 * 1e-9
}

fn wire_landmarks(ls: &[AbsoluteLandmark]) -> Vec<WireLandmark> {
    ls.iter()
        .map(|l| WireLandmark {
            id: l.id,
            x: l.x,
            y: l.y,
            cov: l.cov,
        })
        .collect()
}

/// The mapper plus the bus-facing state.
struct Live {
    cfg: ProcessConfig,
    mapper: Mapper,
    comms: Comms,
    summary: Summary,
    last_heading: Option<(f64, f64)>, // value, time
    moving: bool,
    last_active: f64,
    last_amf_map: f64,
}

impl Live {
    async fn publish_step(&mut self, step: Step) -> Result<(), ProcessError> {
        if step.projected {
            self.publish_maps().await?;
        }
        if let Some(f) = step.gpf_fix {
            self.send_pose(MapFilter::Gpf, f.x, f.y, f.cov).await?;
        }
        if step.amf_updated {
            let (p, c) = self.mapper.amf().vehicle();
            self.send_pose(MapFilter::Amf, p.x, p.y, crate::linalg::cov4(&c))
                .await?;
        }
        Ok(())
    }

    async fn send_pose(
        &mut self,
        filter: MapFilter,
        x: f64,
        y: f64,
        cov: [f64; 4],
    ) -> Result<(), ProcessError> {
        let v = VehiclePose { filter, x, y, cov };
        self.comms
            .publish(&VEHICLE_POSE, &v)
            .await
            .map_err(|source| ProcessError::Publish {
                name: "VEHICLE_POSE",
                source,
            })?;
        self.summary.published += 1;
        Ok(())
    }

    async fn send_amf_map(&mut self) -> Result<(), ProcessError> {
        let m = MapAbsolute {
            filter: MapFilter::Amf,
            landmarks: wire_landmarks(&self.mapper.amf().landmarks()),
        };
        self.comms
            .publish(&MAP_ABSOLUTE, &m)
            .await
            .map_err(|source| ProcessError::Publish {
                name: "MAP_ABSOLUTE",
                source,
            })?;
        self.summary.published += 1;
        Ok(())
    }

    /// MAP_RELATIVE, the GPF's absolute map and the AMF's map.
    async fn publish_maps(&mut self) -> Result<(), ProcessError> {
        self.summary.projections = self.mapper.gpf().projections();
        let unconstrained: Vec<WireRelative> = self
            .mapper
            .gpf()
            .rmf()
            .states()
            .iter()
            .map(|s| WireRelative {
                i: s.i,
                j: s.j,
                estimate: [s.p_r.x, s.p_r.y],
                cov: crate::linalg::cov4(&s.P_r),
            })
            .collect();
        let (constrained, loops_used) = match self.mapper.gpf().latest() {
            Some(cm) => (
                cm.output()
                    .iter()
                    .map(|s| WireRelative {
                        i: s.i,
                        j: s.j,
                        estimate: [s.constrained.x, s.constrained.y],
                        cov: s.constrained.cov,
                    })
                    .collect(),
                u32::try_from(cm.counts.loops_used).unwrap_or(u32::MAX),
            ),
            None => (Vec::new(), 0),
        };
        let rel = MapRelative {
            unconstrained,
            constrained,
            loops_used,
        };
        self.comms
            .publish(&MAP_RELATIVE, &rel)
            .await
            .map_err(|source| ProcessError::Publish {
                name: "MAP_RELATIVE",
                source,
            })?;
        self.summary.published += 1;
        if let Some(m) = self.mapper.absolute() {
            let m = MapAbsolute {
                filter: MapFilter::Gpf,
                landmarks: wire_landmarks(&m.landmarks),
            };
            self.comms
                .publish(&MAP_ABSOLUTE, &m)
                .await
                .map_err(|source| ProcessError::Publish {
                    name: "MAP_ABSOLUTE",
                    source,
                })?;
            self.summary.published += 1;
        }
        self.send_amf_map().await
    }

    /// Ends the move `settle` seconds after the last moving command, whichever
    /// message shows that time has passed.
    async fn settle(&mut self, t: f64) -> Result<(), ProcessError> {
        if self.moving && t - self.last_active >= self.cfg.settle {
            let at = self.last_active + self.cfg.settle;
            match self.mapper.set_moving(at, false) {
                Ok(step) => {
                    self.moving = false;
                    self.publish_step(step).await?;
                }
                Err(e) => self.skip("the end of a move", &e),
            }
        }
        Ok(())
    }

    fn skip(&mut self, what: &str, e: &dyn std::fmt::Display) {
        self.summary.rejected += 1;
        tracing::warn!("gpf: skipping {what}: {e}");
    }

    async fn on_landmark(&mut self, msg: Message<LandmarkObs>) -> Result<(), ProcessError> {
        self.summary.observations += 1;
        let t = seconds(msg.header.stamp);
        self.settle(t).await?;
        let o = msg.value;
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
                self.publish_step(step).await?;
                if amf_due {
                    self.last_amf_map = t;
                    self.send_amf_map().await?;
                }
            }
            Err(e) => self.skip(&format!("LANDMARK_OBS from {}", msg.header.source), &e),
        }
        Ok(())
    }

    async fn on_heading(&mut self, msg: Message<Heading>) -> Result<(), ProcessError> {
        let t = seconds(msg.header.stamp);
        self.settle(t).await?;
        let h = msg.value;
        let r = self
            .mapper
            .advance(t)
            .and_then(|s| self.mapper.heading(t, h.heading, h.sigma).map(|_| s));
        match r {
            Ok(step) => {
                self.last_heading = Some((h.heading, t));
                self.publish_step(step).await?;
            }
            Err(e) => self.skip(&format!("HEADING from {}", msg.header.source), &e),
        }
        Ok(())
    }

    async fn on_thrust(&mut self, msg: Message<ThrusterCmd>) -> Result<(), ProcessError> {
        let t = seconds(msg.header.stamp);
        let c = msg.value;
        let active = (0.5 * (c.port + c.starboard)).abs() > self.cfg.moving_threshold;
        if !active {
            return self.settle(t).await;
        }
        self.last_active = t;
        match self.mapper.set_moving(t, true) {
            Ok(step) => {
                self.moving = true;
                self.publish_step(step).await?;
            }
            Err(e) => self.skip(&format!("THRUSTER_CMD from {}", msg.header.source), &e),
        }
        Ok(())
    }
}

/// Runs the mapper on the bus until `shutdown` completes, then projects once more,
/// publishes the final maps and returns what it did.
pub async fn run(
    cfg: ProcessConfig,
    shutdown: impl Future<Output = ()>,
) -> Result<Summary, ProcessError> {
    let mapper = Mapper::new(&cfg.mapper, None, false)?;
    // poll `shutdown` from the start, so that a signal during the connection counts
    tokio::pin!(shutdown);
    let setup = async {
        let comms = Comms::connect(cfg.options.clone()).await?;
        let mut obs = comms.subscribe(&LANDMARK_OBS);
        let mut heading = comms.subscribe(&HEADING);
        let mut thrust = comms.subscribe(&THRUSTER_CMD);
        obs.ready().await;
        heading.ready().await;
        thrust.ready().await;
        Ok::<_, ProcessError>((comms, obs, heading, thrust))
    };
    let (comms, mut obs, mut heading, mut thrust) = tokio::select! {
        r = setup => r?,
        _ = &mut shutdown => return Ok(Summary::default()),
    };
    tracing::info!("gpf: mapping on {}", cfg.options.hub);
    let mut live = Live {
        cfg,
        mapper,
        comms,
        summary: Summary::default(),
        last_heading: None,
        moving: false,
        last_active: f64::NEG_INFINITY,
        last_amf_map: f64::NEG_INFINITY,
    };
    loop {
        tokio::select! {
            _ = &mut shutdown => break,
            m = obs.recv() => match m {
                Some(Ok(m)) => live.on_landmark(m).await?,
                Some(Err(e)) => live.skip("a LANDMARK_OBS frame", &e),
                None => break,
            },
            m = heading.recv() => match m {
                Some(Ok(m)) => live.on_heading(m).await?,
                Some(Err(e)) => live.skip("a HEADING frame", &e),
                None => break,
            },
            m = thrust.recv() => match m {
                Some(Ok(m)) => live.on_thrust(m).await?,
                Some(Err(e)) => live.skip("a THRUSTER_CMD frame", &e),
                None => break,
            },
        }
    }
    match live.mapper.project_now() {
        Ok(Some(_)) => live.publish_maps().await?,
        Ok(None) => {}
        Err(e) => live.skip("the final projection", &e),
    }
    live.summary.projections = live.mapper.gpf().projections();
    let summary = live.summary;
    let _ = live.comms.barrier(std::time::Duration::from_secs(2)).await;
    live.comms.close().await;
    tracing::info!("gpf: stopped: {summary:?}");
    Ok(summary)
}
