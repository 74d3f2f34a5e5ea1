//! The per-ping pipeline: principal return (6.2.1), then landmarks (6.2.2).

use crate::config::ProcessingConfig;
use crate::error::ConfigError;
use crate::landmarks::{LandmarkExtractor, LandmarkObs, ReturnSample};
use crate::principal::{PrincipalDetector, PrincipalReturn};

/// One ping as the processing sees it (the SONAR_PING payload plus the
/// heading the vehicle had when it was taken).
#[derive(Debug, Clone, Copy)]
pub struct Ping<'a> {
    pub stamp_ns: u64,
    /// Head bearing, vehicle frame, radians.
    pub bearing: f64,
    /// W.
    pub max_range_m: f64,
    pub bins: &'a [u8],
    pub heading: f64,
    pub heading_sigma: f64,
}

#[derive(Debug)]
pub struct SonarProcessor {
    principal: PrincipalDetector,
    landmarks: LandmarkExtractor,
}

impl SonarProcessor {
    pub fn new(cfg: &ProcessingConfig) -> Result<Self, ConfigError> {
        Ok(Self {
            principal: PrincipalDetector::new(&cfg.principal)?,
            landmarks: LandmarkExtractor::new(&cfg.landmarks)?,
        })
    }

    /// Process one ping: returns its principal return (PRINCIPAL_RETURN) if
    /// any, and passes any landmark observations (LANDMARK_OBS) to
    /// `on_landmark`. Allocation-free.
    pub fn process<F: FnMut(LandmarkObs)>(
        &mut self,
        ping: &Ping<'_>,
        on_landmark: F,
    ) -> Option<PrincipalReturn> {
        let pr = self.principal.detect(ping.bins, ping.max_range_m);
        let sample = ReturnSample {
            stamp_ns: ping.stamp_ns,
            bearing: ping.bearing,
            range_m: pr.map(|p| p.range_m),
            max_range_m: ping.max_range_m,
            heading: ping.heading,
            heading_sigma: ping.heading_sigma,
        };
        self.landmarks.push(&sample, on_landmark);
        pr
    }

    /// End of data: emit the landmarks still held for clustering.
    pub fn flush<F: FnMut(LandmarkObs)>(&mut self, on_landmark: F) {
        self.landmarks.flush(on_landmark);
    }

    pub fn principal(&self) -> &PrincipalDetector {
        &self.principal
    }
}
