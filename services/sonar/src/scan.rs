//! The scanning head's motion: a SeaKing-like head stepping continuously
//! through 360 degrees. Bearings are kept in the head's own 1/16 gradian
//! units so that they never drift and map straight onto mtHeadData.

use crate::config::ScanConfig;
use crate::error::ConfigError;
use crate::seanet::{rad_to_bearing_units, FULL_TURN};

#[derive(Debug, Clone)]
pub struct ScanHead {
    step_units: u16,
    period_s: f64,
    position: u16,
}

impl ScanHead {
    pub fn new(cfg: &ScanConfig) -> Result<Self, ConfigError> {
        cfg.validate()?;
        let step_units = rad_to_bearing_units(cfg.step_deg.to_radians()).max(1);
        Ok(Self {
            step_units,
            period_s: cfg.scan_period_s,
            position: 0,
        })
    }

    /// Start the scan at this bearing (radians, vehicle frame).
    pub fn starting_at(mut self, bearing: f64) -> Self {
        self.position = rad_to_bearing_units(bearing);
        self
    }

    /// Bearing of the next ping, 1/16 gradian.
    pub fn bearing_units(&self) -> u16 {
        self.position
    }

    /// Bearing of the next ping, radians in [0, 2 pi).
    pub fn bearing(&self) -> f64 {
        units_to_rad(self.position)
    }

    pub fn step_units(&self) -> u16 {
        self.step_units
    }

    pub fn step(&self) -> f64 {
        units_to_rad(self.step_units)
    }

    pub fn pings_per_scan(&self) -> usize {
        usize::from(FULL_TURN).div_ceil(usize::from(self.step_units))
    }

    /// Time between pings so that a turn takes the configured period.
    pub fn ping_interval_s(&self) -> f64 {
        self.period_s * f64::from(self.step_units) / f64::from(FULL_TURN)
    }

    /// Return the bearing (1/16 gradian) of this ping and step on.
    pub fn advance(&mut self) -> u16 {
        let b = self.position;
        self.position =
            ((u32::from(self.position) + u32::from(self.step_units)) % u32::from(FULL_TURN)) as u16;
        b
    }
}

/// 1/16 gradian to radians.
pub fn units_to_rad(units: u16) -> f64 {
    f64::from(units % FULL_TURN) * std::f64::consts::TAU / f64::from(FULL_TURN)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn seaking_defaults_turn_in_three_seconds() {
        let mut h = ScanHead::new(&ScanConfig::default()).expect("valid");
        assert_eq!(h.step_units(), 16);
        assert_eq!(h.pings_per_scan(), 400);
        let turn = h.ping_interval_s() * h.pings_per_scan() as f64;
        assert!((turn - 3.0).abs() < 1e-9);
        for _ in 0..400 {
            h.advance();
        }
        assert_eq!(h.bearing_units(), 0);
    }
}
