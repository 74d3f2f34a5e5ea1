//! What every back end does with a ping: publish it (SONAR_PING), run the
//! thesis's processing on it (`processor`: principal return 6.2.1, point
//! landmarks 6.2.2) and publish the results (PRINCIPAL_RETURN, LANDMARK_OBS).
//! The sim, serial and file back ends share this; only where the bins come
//! from differs.

use std::f64::consts::PI;

use oberon_app::{AppError, Context};
use oberon_protocol::now_ns;
use oberon_protocol::payloads::{self, LANDMARK_OBS, PRINCIPAL_RETURN, SONAR_PING};

use crate::config::ProcessingConfig;
use crate::landmarks::LandmarkObs;
use crate::processor::{Ping, SonarProcessor};
use crate::setup::Error;

/// A heading nobody has measured: 0 with a sigma of pi (anything).
pub const UNKNOWN_HEADING: (f64, f64) = (0.0, PI);

/// The processing of one sonar and the latest HEADING it stamps on its
/// observations (the sampler's estimate, as on the real vehicle).
#[derive(Debug)]
pub struct PingOutput {
    processor: SonarProcessor,
    heading: Option<(f64, f64)>,
    found: Vec<LandmarkObs>,
    warned_no_heading: bool,
}

impl PingOutput {
    pub fn new(processing: &ProcessingConfig) -> Result<Self, Error> {
        Ok(Self {
            processor: SonarProcessor::new(processing)?,
            heading: None,
            found: Vec::new(),
            warned_no_heading: false,
        })
    }

    /// A HEADING arrived: (heading, sigma).
    pub fn set_heading(&mut self, heading: f64, sigma: f64) {
        self.heading = Some((heading, sigma));
    }

    /// The latest HEADING (heading, sigma), if one has arrived.
    pub fn heading(&self) -> Option<(f64, f64)> {
        self.heading
    }

    /// The latest HEADING, or [`UNKNOWN_HEADING`] (said once in the log).
    pub fn heading_or_unknown(&mut self) -> (f64, f64) {
        match self.heading {
            Some(h) => h,
            None => {
                if !self.warned_no_heading {
                    self.warned_no_heading = true;
                    tracing::warn!(
                        "no HEADING on the bus yet: observations carry heading 0 with sigma pi"
                    );
                }
                UNKNOWN_HEADING
            }
        }
    }

    /// Publish one ping and what the processing finds in it. `bearing` is
    /// the head bearing in the vehicle frame (radians), `heading` the
    /// vehicle's (heading, sigma) when the ping was taken; `label` may name
    /// the true target of an observation (only a simulation can).
    pub async fn ping(
        &mut self,
        ctx: &Context,
        bearing: f64,
        max_range_m: f64,
        bins: &[u8],
        heading: (f64, f64),
        label: impl FnMut(&LandmarkObs) -> Option<u32>,
    ) -> Result<(), AppError> {
        let stamp_ns = now_ns();
        ctx.publish(
            &SONAR_PING,
            &payloads::SonarPing {
                bearing,
                max_range: max_range_m,
                bins: bins.to_vec(),
            },
        )
        .await?;
        let ping = Ping {
            stamp_ns,
            bearing,
            max_range_m,
            bins,
            heading: heading.0,
            heading_sigma: heading.1,
        };
        let mut found = std::mem::take(&mut self.found);
        let principal = self.processor.process(&ping, |obs| found.push(obs));
        if let Some(p) = principal {
            ctx.publish(
                &PRINCIPAL_RETURN,
                &payloads::PrincipalReturn {
                    bearing,
                    range: p.range_m,
                },
            )
            .await?;
        }
        let result = publish_found(ctx, &mut found, label).await;
        self.found = found;
        result
    }

    /// End of data: publish the landmarks still held for clustering.
    pub async fn flush(
        &mut self,
        ctx: &Context,
        label: impl FnMut(&LandmarkObs) -> Option<u32>,
    ) -> Result<(), AppError> {
        let mut found = std::mem::take(&mut self.found);
        self.processor.flush(|obs| found.push(obs));
        let result = publish_found(ctx, &mut found, label).await;
        self.found = found;
        result
    }
}

async fn publish_found(
    ctx: &Context,
    found: &mut Vec<LandmarkObs>,
    mut label: impl FnMut(&LandmarkObs) -> Option<u32>,
) -> Result<(), AppError> {
    for obs in found.drain(..) {
        let message = payloads::LandmarkObs {
            range: obs.range_m,
            bearing: obs.bearing,
            sigma_range: obs.sigma_range_m,
            sigma_bearing: obs.sigma_bearing,
            heading: obs.heading,
            sigma_heading: obs.sigma_heading,
            label: label(&obs),
            stamp: obs.stamp_ns,
        };
        ctx.publish(&LANDMARK_OBS, &message).await?;
    }
    Ok(())
}
