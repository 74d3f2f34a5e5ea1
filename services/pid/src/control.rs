//! One PID loop with derivative on the measurement (low-passed, so that a
//! noisy sensor does not flip the output at every step), conditional-
//! integration anti-windup and output limits.

use oberon_protocol::units::wrap_pi;
use serde::{Deserialize, Serialize};

/// Gains and limits of one loop (`[pid.heading]`, `[pid.depth]`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LoopSettings {
    pub kp: f64,
    pub ki: f64,
    pub kd: f64,
    /// Output limit: the output stays in -limit..limit (thruster demand).
    pub limit: f64,
    /// Bound on the integral term's contribution to the output.
    pub integral_limit: f64,
}

/// A PID loop's state.
#[derive(Debug, Clone)]
pub struct Pid {
    pub settings: LoopSettings,
    integral: f64,
    last_measurement: Option<f64>,
    last_output: f64,
    /// Time constant of the derivative's low pass, seconds (0: none).
    derivative_filter: f64,
    /// The two stages of the low pass; the second is the derivative used.
    derivative: [f64; 2],
}

impl Pid {
    pub fn new(settings: LoopSettings) -> Pid {
        Pid {
            settings,
            integral: 0.0,
            last_measurement: None,
            last_output: 0.0,
            derivative_filter: 0.0,
            derivative: [0.0; 2],
        }
    }

    /// The loop with its derivative low-passed at time constant `tf`
    /// seconds. A sensor slower than the loop (10 Hz depth in a 20 Hz
    /// loop) makes the raw derivative alternate between 0 and twice the
    /// noise's slope; kd turns that into full thrust one way, then the
    /// other. The low pass averages it over about tf.
    pub fn with_derivative_filter(settings: LoopSettings, tf: f64) -> Pid {
        Pid {
            derivative_filter: if tf.is_finite() { tf.max(0.0) } else { 0.0 },
            ..Pid::new(settings)
        }
    }

    pub fn set_gains(&mut self, kp: f64, ki: f64, kd: f64) {
        self.settings.kp = kp;
        self.settings.ki = ki;
        self.settings.kd = kd;
        self.clamp_integral();
    }

    /// Forgets the integral and the derivative history (after a stop).
    pub fn reset(&mut self) {
        self.integral = 0.0;
        self.last_measurement = None;
        self.last_output = 0.0;
        self.derivative = [0.0; 2];
    }

    pub fn integral_term(&self) -> f64 {
        self.settings.ki * self.integral
    }

    fn clamp_integral(&mut self) {
        let s = &self.settings;
        if s.ki > 0.0 {
            let bound = s.integral_limit / s.ki;
            self.integral = self.integral.clamp(-bound, bound);
        }
    }

    /// One step: `error` is set point minus measurement (already wrapped
    /// for angles), `delta` the change of the measurement since the last
    /// step (wrapped too), `dt` seconds since the last step.
    pub fn step(&mut self, error: f64, measurement_change: Option<f64>, dt: f64) -> f64 {
        let s = self.settings;
        if let Some(d) = measurement_change.filter(|_| dt > 0.0) {
            // Two first-order stages of tf/2 each (backward Euler,
            // y += dt / (tau + dt) * (x - y)): the same lag as one stage of
            // tf, but noise at the sensor's rate falls twice as steeply.
            let alpha = dt / (self.derivative_filter / 2.0 + dt);
            let [first, second] = &mut self.derivative;
            *first += alpha * (-d / dt - *first);
            *second += alpha * (*first - *second);
        }
        let derivative = self.derivative[1];
        // Anti-windup by conditional integration: while the output is
        // saturated, integrate only errors that drive it out of saturation.
        let saturated_high = self.last_output >= s.limit && error > 0.0;
        let saturated_low = self.last_output <= -s.limit && error < 0.0;
        if dt > 0.0 && !(saturated_high || saturated_low) {
            self.integral += error * dt;
            self.clamp_integral();
        }
        let out = s.kp * error + s.ki * self.integral + s.kd * derivative;
        self.last_output = out.clamp(-s.limit, s.limit);
        self.last_output
    }

    /// A step for a scalar measurement: keeps its own history for the derivative.
    pub fn step_measured(&mut self, setpoint: f64, measurement: f64, dt: f64) -> f64 {
        let change = self.last_measurement.map(|m| measurement - m);
        self.last_measurement = Some(measurement);
        self.step(setpoint - measurement, change, dt)
    }

    /// A step for an angle: error and derivative wrapped to (-pi, pi].
    pub fn step_angle(&mut self, setpoint: f64, measurement: f64, dt: f64) -> f64 {
        let change = self.last_measurement.map(|m| wrap_pi(measurement - m));
        self.last_measurement = Some(measurement);
        self.step(wrap_pi(setpoint - measurement), change, dt)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn loop_settings() -> LoopSettings {
        LoopSettings {
            kp: 1.0,
            ki: 0.5,
            kd: 0.0,
            limit: 0.5,
            integral_limit: 0.3,
        }
    }

    #[test]
    fn heading_error_is_wrapped() {
        let mut pid = Pid::new(LoopSettings {
            ki: 0.0,
            limit: 10.0,
            ..loop_settings()
        });
        // Set point 179 deg, heading -179 deg: the short way is 2 deg
        // clockwise (-2 deg), not 358 deg anticlockwise.
        let out = pid.step_angle(179f64.to_radians(), -179f64.to_radians(), 0.05);
        assert!((out - (-2f64).to_radians()).abs() < 1e-9, "{out}");
    }

    #[test]
    fn output_is_limited() {
        let mut pid = Pid::new(loop_settings());
        assert_eq!(pid.step(100.0, None, 0.05), 0.5);
        assert_eq!(pid.step(-100.0, None, 0.05), -0.5);
    }

    #[test]
    fn integral_does_not_wind_up_while_saturated() {
        // No integral bound: only the anti-windup keeps the integral small.
        let mut pid = Pid::new(LoopSettings {
            integral_limit: 1e9,
            ..loop_settings()
        });
        for _ in 0..1000 {
            pid.step(10.0, None, 0.05);
        }
        // Saturated from the first step: nothing integrated after it
        // (without anti-windup the term would be 0.5 * 10 * 50 = 250).
        assert!(pid.integral_term() <= 0.5 * 10.0 * 0.05 + 1e-12);
        // The error reverses: the output leaves saturation at once.
        let out = pid.step(-0.2, None, 0.05);
        assert!(out < 0.5 - 0.4, "{out}");
    }

    #[test]
    fn the_filtered_derivative_follows_a_ramp_and_smooths_a_kick() {
        let pd = LoopSettings {
            kp: 0.0,
            ki: 0.0,
            kd: 1.0,
            limit: 10.0,
            integral_limit: 0.0,
        };
        let mut raw = Pid::new(pd);
        let mut filtered = Pid::with_derivative_filter(pd, 0.5);
        // A measurement that flips by 0.02 at every step, as noise does.
        let mut worst = [0.0f64; 2];
        for i in 0..40 {
            let m = if i % 2 == 0 { 0.0 } else { 0.02 };
            worst[0] = worst[0].max(raw.step_measured(0.0, m, 0.05).abs());
            worst[1] = worst[1].max(filtered.step_measured(0.0, m, 0.05).abs());
        }
        assert!((worst[0] - 0.4).abs() < 1e-9, "{worst:?}");
        assert!(worst[1] < 0.4 / 4.0, "{worst:?}");
        // A steady ramp of 0.1 per second: both settle on -0.1.
        let mut out = 0.0;
        for i in 0..200 {
            out = filtered.step_measured(0.0, 0.005 * i as f64, 0.05);
        }
        assert!((out + 0.1).abs() < 1e-3, "{out}");
    }

    #[test]
    fn integral_is_bounded() {
        let mut pid = Pid::new(LoopSettings {
            limit: 100.0,
            ..loop_settings()
        });
        for _ in 0..10_000 {
            pid.step(0.1, None, 0.05);
        }
        assert!((pid.integral_term() - 0.3).abs() < 1e-12);
    }
}
