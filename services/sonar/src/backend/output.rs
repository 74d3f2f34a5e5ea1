//! What every back end does with a ping: publish it (SONAR_PING), run the
//! thesis's processing on it (`processor`: principal return 6.2.1, point
//! landmarks 6.2.2) and publish the results (PRINCIPAL_RETURN, LANDMARK_OBS).
//! The sim, serial and file back ends share this; only where the bins come
//! from differs.

use std::f64::consts::PI;

use oberon_client::{Comms, Options};
use oberon_protocol::now_ns;
use oberon_protocol::payloads::{self, HEADING, LANDMARK_OBS, PRINCIPAL_RETURN, SONAR_PING};
use tokio::sync::watch;
use tokio::task::JoinHandle;

use crate::config::ProcessingConfig;
use crate::landmarks::LandmarkObs;
use crate::processor::{Ping, SonarProcessor};
use crate::setup::Error;

/// A heading nobody has measured: 0 with a sigma of pi (anything).
pub const UNKNOWN_HEADING: (f64, f64) = (0.0, PI);

/// The bus side and the processing of one sonar.
#[derive(Debug)]
pub struct PingOutput {
    comms: Comms,
    processor: SonarProcessor,
    heading: watch::Receiver<Option<(f64, f64)>>,
    heading_task: JoinHandle<()>,
    found: Vec<LandmarkObs>,
    warned_no_heading: bool,
}

impl PingOutput {
    /// Join the bus and follow HEADING (the sampler's estimate, stamped on
    /// each observation as on the real vehicle).
    pub async fn connect(options: Options, processing: &ProcessingConfig) -> Result<Self, Error> {
        let processor = SonarProcessor::new(processing)?;
        let comms = Comms::connect(options).await?;
        let mut headings = comms.subscribe(&HEADING);
        headings.ready().await;
        let (tx, rx) = watch::channel(None);
        let heading_task = tokio::spawn(async move {
            while let Some(m) = headings.recv().await {
                match m {
                    Ok(m) => {
                        tx.send_replace(Some((m.value.heading, m.value.sigma)));
                    }
                    Err(e) => tracing::warn!("ignoring HEADING: {e}"),
                }
            }
        });
        Ok(Self {
            comms,
            processor,
            heading: rx,
            heading_task,
            found: Vec::new(),
            warned_no_heading: false,
        })
    }

    pub fn comms(&self) -> &Comms {
        &self.comms
    }

    /// The latest HEADING (heading, sigma), if one has arrived.
    pub fn heading(&self) -> Option<(f64, f64)> {
        *self.heading.borrow()
    }

    /// The latest HEADING, or [`UNKNOWN_HEADING`] (said once in the log).
    pub fn heading_or_unknown(&mut self) -> (f64, f64) {
        match self.heading() {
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
        bearing: f64,
        max_range_m: f64,
        bins: &[u8],
        heading: (f64, f64),
        label: impl FnMut(&LandmarkObs) -> Option<u32>,
    ) -> Result<(), Error> {
        let stamp_ns = now_ns();
        self.comms
            .publish(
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
            self.comms
                .publish(
                    &PRINCIPAL_RETURN,
                    &payloads::PrincipalReturn {
                        bearing,
                        range: p.range_m,
                    },
                )
                .await?;
        }
        let result = self.publish_found(&mut found, label).await;
        self.found = found;
        result
    }

    /// End of data: publish the landmarks still held for clustering.
    pub async fn flush(
        &mut self,
        label: impl FnMut(&LandmarkObs) -> Option<u32>,
    ) -> Result<(), Error> {
        let mut found = std::mem::take(&mut self.found);
        self.processor.flush(|obs| found.push(obs));
        let result = self.publish_found(&mut found, label).await;
        self.found = found;
        result
    }

    async fn publish_found(
        &self,
        found: &mut Vec<LandmarkObs>,
        mut label: impl FnMut(&LandmarkObs) -> Option<u32>,
    ) -> Result<(), Error> {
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
            self.comms.publish(&LANDMARK_OBS, &message).await?;
        }
        Ok(())
    }

    /// Leave the bus once everything sent has been handled.
    pub async fn close(self) {
        self.heading_task.abort();
        self.comms.close().await;
    }
}
