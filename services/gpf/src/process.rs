//! The `gpf` bus process: the only part of this crate that talks to the bus.
//!
//! It hands every LANDMARK_OBS, HEADING, ODOMETRY and THRUSTER_CMD to a [`Feed`] (what each
//! message means to the mapper is there, shared with `oberon map run` over a log) and
//! publishes what changed:
//! - MAP_RELATIVE (unconstrained and constrained states) after every projection;
//! - MAP_ABSOLUTE with `filter: gpf` after every projection whose map holds the seed,
//!   and with `filter: amf` after every projection and at most once per
//!   [`FeedConfig::amf_map_period`] of message time on AMF updates;
//! - VEHICLE_POSE with `filter: gpf` for every vehicle fix (one per scan with mapped
//!   landmarks) and with `filter: amf` after every AMF update.
//!
//! # Order and determinism
//! The inputs come through the App framework's one inbox ([`Feed::INPUTS`]), which
//! keeps the hub's order across names: the order every receiver (the logger too) gets
//! them in. Time is the header stamp (see
//! [`crate::feed`]), so the maps depend on the messages and their order alone, never on
//! when they arrived: the process fed a replay of a log (with the original stamps)
//! computes what `oberon map run` computes offline on that log. On shutdown the
//! framework first hands it everything the hub had already routed to it, then the
//! process projects once more and publishes the final maps.
//!
//! Bad messages (wrong schema, invalid numbers) are logged and skipped, never fatal.

use oberon_app::{App, AppError, Context, Mail};
use oberon_client::Options;
use oberon_protocol::frame::Frame;
use oberon_protocol::payloads::{
    AbsoluteLandmark as WireLandmark, MapAbsolute, MapFilter, MapRelative,
    RelativeState as WireRelative, VehiclePose, MAP_ABSOLUTE, MAP_RELATIVE, VEHICLE_POSE,
};
use oberon_protocol::{Payload, Topic};

use crate::absolute::AbsoluteLandmark;
use crate::feed::{Feed, FeedConfig, Output};

/// What the process did, logged on shutdown.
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

/// The mapper on the bus: the feed plus what it published.
#[derive(Debug)]
pub struct Gpf {
    feed: Feed,
    summary: Summary,
    out: Vec<Output>,
}

impl App for Gpf {
    type Settings = FeedConfig;

    /// A large queue at the hub (64 Ki frames, 64 MiB): a replay at full speed must not
    /// lose observations while a projection runs.
    fn options(_cfg: &FeedConfig, options: Options) -> Options {
        options.queue(65_536, 64 << 20)
    }

    async fn start(cfg: FeedConfig, ctx: &mut Context) -> Result<Self, AppError> {
        let feed = Feed::new(cfg, None, false).map_err(|e| ctx.fail(e))?;
        for name in Feed::INPUTS {
            ctx.subscribe_raw(name);
        }
        tracing::info!("mapping on {}", ctx.comms().name());
        Ok(Gpf {
            feed,
            summary: Summary::default(),
            out: Vec::new(),
        })
    }

    async fn on_mail(&mut self, ctx: &mut Context, mail: &Mail) -> Result<(), AppError> {
        self.on_frame(ctx, mail.frame()).await
    }

    /// The final projection and maps, after the inbox drained.
    async fn on_stop(&mut self, ctx: &mut Context) -> Result<(), AppError> {
        match self.feed.mapper_mut().project_now() {
            Ok(Some(_)) => self.publish_maps(ctx).await?,
            Ok(None) => {}
            Err(e) => {
                self.summary.rejected += 1;
                ctx.warn(format!("skipping the final projection: {e}"));
            }
        }
        let s = &mut self.summary;
        s.observations = self.feed.observations;
        s.rejected += self.feed.rejected;
        s.projections = self.feed.mapper().gpf().projections();
        tracing::info!(
            "{} observations, {} projections, {} messages published, {} skipped",
            s.observations,
            s.projections,
            s.published,
            s.rejected
        );
        Ok(())
    }
}

impl Gpf {
    async fn on_frame(&mut self, ctx: &Context, frame: &Frame) -> Result<(), AppError> {
        let Ok(header) = frame.header() else {
            return Ok(());
        };
        self.out.clear();
        let mut out = std::mem::take(&mut self.out);
        self.feed.frame(&header, frame.payload(), &mut out);
        for o in &out {
            match *o {
                Output::Maps => self.publish_maps(ctx).await?,
                Output::GpfPose(f) => self.send_pose(ctx, MapFilter::Gpf, f.x, f.y, f.cov).await?,
                Output::AmfPose => {
                    let (p, c) = self.feed.mapper().amf().vehicle();
                    let cov = crate::linalg::cov4(&c);
                    self.send_pose(ctx, MapFilter::Amf, p.x, p.y, cov).await?;
                }
                Output::AmfMap => self.send_amf_map(ctx).await?,
            }
        }
        self.out = out;
        Ok(())
    }

    async fn send_pose(
        &mut self,
        ctx: &Context,
        filter: MapFilter,
        x: f64,
        y: f64,
        cov: [f64; 4],
    ) -> Result<(), AppError> {
        let v = VehiclePose { filter, x, y, cov };
        self.send(ctx, &VEHICLE_POSE, &v).await
    }

    /// Publishes one message and counts it.
    async fn send<T: Payload>(
        &mut self,
        ctx: &Context,
        topic: &Topic<T>,
        value: &T,
    ) -> Result<(), AppError> {
        ctx.publish(topic, value).await?;
        self.summary.published += 1;
        Ok(())
    }

    async fn send_amf_map(&mut self, ctx: &Context) -> Result<(), AppError> {
        let m = MapAbsolute {
            filter: MapFilter::Amf,
            landmarks: wire_landmarks(&self.feed.mapper().amf().landmarks()),
        };
        self.send(ctx, &MAP_ABSOLUTE, &m).await
    }

    /// MAP_RELATIVE, the GPF's absolute map and the AMF's map.
    async fn publish_maps(&mut self, ctx: &Context) -> Result<(), AppError> {
        let mapper = self.feed.mapper();
        self.summary.projections = mapper.gpf().projections();
        let unconstrained: Vec<WireRelative> = mapper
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
        let (constrained, loops_used) = match mapper.gpf().latest() {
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
        let gpf_map = mapper.absolute().map(|m| MapAbsolute {
            filter: MapFilter::Gpf,
            landmarks: wire_landmarks(&m.landmarks),
        });
        let rel = MapRelative {
            unconstrained,
            constrained,
            loops_used,
        };
        self.send(ctx, &MAP_RELATIVE, &rel).await?;
        if let Some(m) = gpf_map {
            self.send(ctx, &MAP_ABSOLUTE, &m).await?;
        }
        self.send_amf_map(ctx).await
    }
}
