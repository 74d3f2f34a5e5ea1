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
//! The inputs come from one subscription to every name, not one per name: separate
//! subscriptions are separate channels, and polling them together would reorder
//! messages of different names. One stream keeps the hub's order, which is the order
//! every receiver (the logger too) gets them in. Time is the header stamp (see
//! [`crate::feed`]), so the maps depend on the messages and their order alone, never on
//! when they arrived: the process fed a replay of a log (with the original stamps)
//! computes what `oberon map run` computes offline on that log. On shutdown the process
//! first takes in everything the hub had already routed to it (a barrier), then
//! projects once more and publishes the final maps.
//!
//! Bad messages (wrong schema, invalid numbers) are logged and skipped, never fatal.

use std::future::Future;

use oberon_client::{Comms, ConnectError, Options, PublishError, RawMessage};
use oberon_protocol::payloads::{
    AbsoluteLandmark as WireLandmark, MapAbsolute, MapFilter, MapRelative,
    RelativeState as WireRelative, VehiclePose, MAP_ABSOLUTE, MAP_RELATIVE, VEHICLE_POSE,
};
use oberon_protocol::{Payload, Topic};

use crate::absolute::AbsoluteLandmark;
use crate::feed::{Feed, FeedConfig, Output};
use crate::GpfError;

/// Configuration of the bus process.
#[derive(Debug, Clone)]
pub struct ProcessConfig {
    /// How to join the hub (name `gpf` by convention).
    pub options: Options,
    /// What the messages mean to the mapper, and the filters' settings.
    pub feed: FeedConfig,
}

impl ProcessConfig {
    /// Defaults for `options` ([`FeedConfig::default`]). The hub-side queue is large
    /// (64 Ki frames, 64 MiB): the process receives every name, and a replay at full
    /// speed must not lose observations while a projection runs.
    pub fn new(options: Options) -> Self {
        Self {
            options: options.queue(65_536, 64 << 20),
            feed: FeedConfig::default(),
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

/// The feed plus the bus-facing state.
struct Live {
    feed: Feed,
    comms: Comms,
    summary: Summary,
    out: Vec<Output>,
}

impl Live {
    async fn on_frame(&mut self, m: &RawMessage) -> Result<(), ProcessError> {
        self.out.clear();
        let mut out = std::mem::take(&mut self.out);
        self.feed.frame(&m.header(), m.payload(), &mut out);
        for o in &out {
            match *o {
                Output::Maps => self.publish_maps().await?,
                Output::GpfPose(f) => self.send_pose(MapFilter::Gpf, f.x, f.y, f.cov).await?,
                Output::AmfPose => {
                    let (p, c) = self.feed.mapper().amf().vehicle();
                    self.send_pose(MapFilter::Amf, p.x, p.y, crate::linalg::cov4(&c))
                        .await?;
                }
                Output::AmfMap => self.send_amf_map().await?,
            }
        }
        self.out = out;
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
        self.send(&VEHICLE_POSE, &v).await
    }

    /// Publishes one message and counts it.
    async fn send<T: Payload>(&mut self, topic: &Topic<T>, value: &T) -> Result<(), ProcessError> {
        self.comms
            .publish(topic, value)
            .await
            .map_err(|source| ProcessError::Publish {
                name: topic.name(),
                source,
            })?;
        self.summary.published += 1;
        Ok(())
    }

    async fn send_amf_map(&mut self) -> Result<(), ProcessError> {
        let m = MapAbsolute {
            filter: MapFilter::Amf,
            landmarks: wire_landmarks(&self.feed.mapper().amf().landmarks()),
        };
        self.send(&MAP_ABSOLUTE, &m).await
    }

    /// MAP_RELATIVE, the GPF's absolute map and the AMF's map.
    async fn publish_maps(&mut self) -> Result<(), ProcessError> {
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
        self.send(&MAP_RELATIVE, &rel).await?;
        if let Some(m) = gpf_map {
            self.send(&MAP_ABSOLUTE, &m).await?;
        }
        self.send_amf_map().await
    }
}

/// Runs the mapper on the bus until `shutdown` completes, then takes in what the hub
/// had already routed to it, projects once more, publishes the final maps and returns
/// what it did.
pub async fn run(
    cfg: ProcessConfig,
    shutdown: impl Future<Output = ()>,
) -> Result<Summary, ProcessError> {
    let feed = Feed::new(cfg.feed.clone(), None, false)?;
    // poll `shutdown` from the start, so that a signal during the connection counts
    tokio::pin!(shutdown);
    let setup = async {
        let comms = Comms::connect(cfg.options.clone()).await?;
        // one stream for every input, in the hub's order (see the module comment)
        let mut all = comms.subscribe_raw("*");
        all.ready().await;
        Ok::<_, ProcessError>((comms, all))
    };
    let (comms, mut all) = tokio::select! {
        r = setup => r?,
        _ = &mut shutdown => return Ok(Summary::default()),
    };
    tracing::info!("gpf: mapping on {}", cfg.options.hub);
    let mut live = Live {
        feed,
        comms,
        summary: Summary::default(),
        out: Vec::new(),
    };
    let mut open = true;
    while open {
        tokio::select! {
            _ = &mut shutdown => break,
            m = all.recv() => match m {
                Some(Ok(m)) => live.on_frame(&m).await?,
                Some(Err(e)) => {
                    live.summary.rejected += 1;
                    tracing::warn!("gpf: skipping a frame: {e}");
                }
                None => open = false,
            },
        }
    }
    if open {
        // Everything the hub routed to us before our Ping is answered is ahead of the
        // Pong: take it in while waiting, then what is already buffered.
        let barrier_comms = live.comms.clone();
        let barrier = barrier_comms.barrier(std::time::Duration::from_secs(2));
        tokio::pin!(barrier);
        loop {
            tokio::select! {
                biased;
                m = all.recv() => match m {
                    Some(Ok(m)) => live.on_frame(&m).await?,
                    Some(Err(_)) => live.summary.rejected += 1,
                    None => break,
                },
                _ = &mut barrier => {
                    while let Ok(Some(m)) =
                        tokio::time::timeout(std::time::Duration::ZERO, all.recv()).await
                    {
                        match m {
                            Ok(m) => live.on_frame(&m).await?,
                            Err(_) => live.summary.rejected += 1,
                        }
                    }
                    break;
                }
            }
        }
    }
    match live.feed.mapper_mut().project_now() {
        Ok(Some(_)) => live.publish_maps().await?,
        Ok(None) => {}
        Err(e) => {
            live.summary.rejected += 1;
            tracing::warn!("gpf: skipping the final projection: {e}");
        }
    }
    live.summary.observations = live.feed.observations;
    live.summary.rejected += live.feed.rejected;
    live.summary.projections = live.feed.mapper().gpf().projections();
    let summary = live.summary;
    let _ = live.comms.barrier(std::time::Duration::from_secs(2)).await;
    live.comms.close().await;
    tracing::info!("gpf: stopped: {summary:?}");
    Ok(summary)
}
