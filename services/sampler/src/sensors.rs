//! The sensor models: gyro (rate, bias, white noise, integrated heading)
//! and pressure sensor (depth with white noise).

use oberon_protocol::payloads::{Depth, Heading, SimTruth, YawRate};
use oberon_protocol::units::de as units;
use oberon_protocol::units::wrap_pi;
use rand::rngs::StdRng;
use rand::SeedableRng;
use rand_distr::{Distribution, Normal};
use serde::{Deserialize, Serialize};

/// `[sampler]` in a mission file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Settings {
    /// The process whose SIM_TRUTH is sampled.
    pub sim: String,
    /// HEADING and YAW_RATE rate, Hz (mission time).
    #[serde(deserialize_with = "units::hertz")]
    pub heading_rate: f64,
    /// DEPTH rate, Hz (mission time).
    #[serde(deserialize_with = "units::hertz")]
    pub depth_rate: f64,
    /// Standard deviation of the gyro's white rate noise per sample, rad/s.
    #[serde(deserialize_with = "units::radians_per_second")]
    pub gyro_noise: f64,
    /// The gyro's constant rate bias, rad/s (unknown to the integrator).
    #[serde(deserialize_with = "units::radians_per_second")]
    pub gyro_bias: f64,
    /// Standard deviation of the heading at alignment, rad.
    #[serde(deserialize_with = "units::radians")]
    pub initial_heading_sigma: f64,
    /// Standard deviation of the pressure sensor's depth noise, m.
    #[serde(deserialize_with = "units::metres")]
    pub depth_noise: f64,
    /// Seed of the noise generator, for repeatable runs.
    pub seed: u64,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            sim: "sim".into(),
            heading_rate: 30.0,
            depth_rate: 10.0,
            // A mid-range fibre optic gyro: about 5 deg/h of bias.
            gyro_noise: 0.002,
            gyro_bias: 2.5e-5,
            initial_heading_sigma: 0.001,
            depth_noise: 0.01,
            seed: 1,
        }
    }
}

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{key}: {message}")]
pub struct SettingsError {
    pub key: String,
    pub message: String,
}

impl Settings {
    pub fn validate(&self) -> Result<(), SettingsError> {
        let bad = |key: &str, message: String| SettingsError {
            key: key.into(),
            message,
        };
        for (key, v) in [
            ("heading_rate", self.heading_rate),
            ("depth_rate", self.depth_rate),
        ] {
            if let Err(e) = oberon_protocol::units::check_rate(v) {
                return Err(bad(key, format!("must be a rate in Hz: {e}")));
            }
        }
        for (key, v) in [
            ("gyro_noise", self.gyro_noise),
            ("initial_heading_sigma", self.initial_heading_sigma),
            ("depth_noise", self.depth_noise),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(bad(
                    key,
                    format!("must be a standard deviation >= 0, not {v}"),
                ));
            }
        }
        if !self.gyro_bias.is_finite() {
            return Err(bad("gyro_bias", "must be a number".into()));
        }
        if !oberon_protocol::names::is_process_name(&self.sim) {
            return Err(bad("sim", format!("{:?} is not a process name", self.sim)));
        }
        Ok(())
    }
}

fn normal(sigma: f64) -> Normal<f64> {
    // validate() keeps sigma finite and >= 0, for which Normal cannot fail.
    Normal::new(0.0, sigma).unwrap_or_else(|_| Normal::new(0.0, 0.0).expect("sigma 0 is valid"))
}

/// The gyro and its integrator.
#[derive(Debug)]
pub struct Gyro {
    noise: Normal<f64>,
    noise_sigma: f64,
    bias: f64,
    rng: StdRng,
    /// The true heading at the last sample: the integrator adds the true
    /// change plus the gyro's errors, so the indicated heading's error is
    /// exactly the integrated gyro error.
    last_psi: Option<f64>,
    heading: f64,
    /// Heading error variance, rad^2: grows linearly with time.
    variance: f64,
}

impl Gyro {
    pub fn new(s: &Settings) -> Gyro {
        Gyro {
            noise: normal(s.gyro_noise),
            noise_sigma: s.gyro_noise,
            bias: s.gyro_bias,
            rng: StdRng::seed_from_u64(s.seed),
            last_psi: None,
            heading: 0.0,
            variance: s.initial_heading_sigma.powi(2),
        }
    }

    /// One gyro sample `dt` mission seconds after the previous one.
    pub fn sample(&mut self, truth: &SimTruth, dt: f64) -> (YawRate, Heading) {
        let dt = if dt.is_finite() { dt.max(0.0) } else { 0.0 };
        let error_rate = self.bias + self.noise.sample(&mut self.rng);
        let measured = truth.yaw_rate + error_rate;
        match self.last_psi {
            // Alignment: the first sample takes the true heading.
            None => self.heading = truth.psi,
            Some(prev) => {
                let true_change = wrap_pi(truth.psi - prev);
                self.heading = wrap_pi(self.heading + true_change + error_rate * dt);
                // Integrated white rate noise is a random walk: its variance
                // grows as sigma_g^2 dt per sample, proportional to time.
                self.variance += self.noise_sigma.powi(2) * dt * dt;
            }
        }
        self.last_psi = Some(truth.psi);
        (
            YawRate { rate: measured },
            Heading {
                heading: self.heading,
                sigma: self.variance.sqrt(),
            },
        )
    }
}

/// The pressure sensor: depth with white noise.
#[derive(Debug)]
pub struct PressureSensor {
    noise: Normal<f64>,
    sigma: f64,
    rng: StdRng,
}

impl PressureSensor {
    pub fn new(s: &Settings) -> PressureSensor {
        PressureSensor {
            noise: normal(s.depth_noise),
            sigma: s.depth_noise,
            rng: StdRng::seed_from_u64(s.seed.wrapping_add(0x5eed)),
        }
    }

    pub fn sample(&mut self, truth: &SimTruth) -> Depth {
        Depth {
            depth: truth.depth + self.noise.sample(&mut self.rng),
            sigma: self.sigma,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn still(psi: f64) -> SimTruth {
        SimTruth {
            psi,
            ..SimTruth::default()
        }
    }

    #[test]
    fn heading_sigma_grows_with_time() {
        let s = Settings::default();
        let mut g = Gyro::new(&s);
        let dt = 1.0 / s.heading_rate;
        let (_, h0) = g.sample(&still(0.3), dt);
        assert_eq!(h0.heading, 0.3, "aligned at the first sample");
        let mut sigmas = Vec::new();
        for _ in 0..3000 {
            sigmas.push(g.sample(&still(0.3), dt).1.sigma);
        }
        assert!(sigmas.windows(2).all(|w| w[1] > w[0]));
        // Variance proportional to time: 4x the time, 2x the sigma.
        let (a, b) = (sigmas[749].powi(2), sigmas[2999].powi(2));
        let a0 = s.initial_heading_sigma.powi(2);
        assert!(((b - a0) / (a - a0) - 4.0).abs() < 0.01);
    }

    #[test]
    fn a_still_vehicle_drifts_by_the_bias() {
        let s = Settings {
            gyro_noise: 0.0,
            gyro_bias: 0.001,
            ..Settings::default()
        };
        let mut g = Gyro::new(&s);
        g.sample(&still(0.0), 0.0);
        let mut h = 0.0;
        for _ in 0..300 {
            h = g.sample(&still(0.0), 0.1).1.heading;
        }
        assert!((h - 0.03).abs() < 1e-9, "30 s at 1 mrad/s, got {h}");
    }

    #[test]
    fn integration_follows_turns_across_pi() {
        let s = Settings {
            gyro_noise: 0.0,
            gyro_bias: 0.0,
            ..Settings::default()
        };
        let mut g = Gyro::new(&s);
        let mut psi = 3.0;
        g.sample(&still(psi), 0.0);
        for _ in 0..100 {
            psi = wrap_pi(psi + 0.01);
            let (_, h) = g.sample(&still(psi), 0.1);
            assert!((wrap_pi(h.heading - psi)).abs() < 1e-9);
        }
        assert!(psi < 0.0, "the test crossed pi");
    }

    #[test]
    fn depth_noise_has_the_configured_sigma() {
        let s = Settings::default();
        let mut p = PressureSensor::new(&s);
        let truth = SimTruth {
            depth: 1.0,
            ..SimTruth::default()
        };
        let n = 4000;
        let samples: Vec<f64> = (0..n).map(|_| p.sample(&truth).depth).collect();
        let mean = samples.iter().sum::<f64>() / n as f64;
        let var = samples.iter().map(|d| (d - mean).powi(2)).sum::<f64>() / n as f64;
        assert!((mean - 1.0).abs() < 0.002);
        assert!((var.sqrt() - s.depth_noise).abs() < 0.001);
    }

    #[test]
    fn bad_settings_name_their_key() {
        let s = Settings {
            heading_rate: 0.0,
            ..Settings::default()
        };
        assert_eq!(s.validate().expect_err("invalid").key, "heading_rate");
    }
}
