//! The odometer: what a DVL (or wheel encoders) measures of the vehicle's
//! motion, the true forward speed and rate of turn plus white noise, at the
//! instant it samples them. It sees only the vehicle's velocities, never its
//! position, so a mapper that integrates it dead-reckons as it would with a
//! real one.

use oberon_protocol::payloads::{Odometry, SimTruth};
use rand::rngs::StdRng;
use rand::SeedableRng;
use rand_distr::{Distribution, Normal};

/// A noisy odometer.
#[derive(Debug)]
pub struct Odometer {
    v: Normal<f64>,
    w: Normal<f64>,
    rng: StdRng,
}

impl Odometer {
    /// An odometer with white noise of `sigma_v` [m/s] on the speed and
    /// `sigma_w` [rad/s] on the rate of turn, or `None` when a sigma is
    /// negative or not finite.
    pub fn new(sigma_v: f64, sigma_w: f64, seed: u64) -> Option<Odometer> {
        if !(sigma_v >= 0.0 && sigma_w >= 0.0) {
            return None;
        }
        Some(Odometer {
            v: Normal::new(0.0, sigma_v).ok()?,
            w: Normal::new(0.0, sigma_w).ok()?,
            rng: StdRng::seed_from_u64(seed),
        })
    }

    /// The measurement of the vehicle in `truth`, taken at `stamp` [ns since the epoch].
    pub fn measure(&mut self, truth: &SimTruth, stamp: u64) -> Odometry {
        Odometry {
            v: truth.surge + self.v.sample(&mut self.rng),
            w: truth.yaw_rate + self.w.sample(&mut self.rng),
            stamp,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn noise_has_the_stated_spread_around_the_truth() {
        let mut o = Odometer::new(0.01, 0.002, 7).expect("valid sigmas");
        let truth = SimTruth {
            surge: 0.5,
            yaw_rate: 0.1,
            ..SimTruth::default()
        };
        let n = 20_000;
        let (mut sv, mut sv2, mut sw2) = (0.0, 0.0, 0.0);
        for k in 0..n {
            let m = o.measure(&truth, k);
            assert_eq!(m.stamp, k);
            sv += m.v - 0.5;
            sv2 += (m.v - 0.5).powi(2);
            sw2 += (m.w - 0.1).powi(2);
        }
        let n = n as f64;
        assert!((sv / n).abs() < 1e-3, "mean speed error {}", sv / n);
        assert!(((sv2 / n).sqrt() - 0.01).abs() < 5e-4);
        assert!(((sw2 / n).sqrt() - 0.002).abs() < 1e-4);
        assert!(Odometer::new(-1.0, 0.0, 1).is_none());
        assert!(Odometer::new(f64::NAN, 0.0, 1).is_none());
    }
}
