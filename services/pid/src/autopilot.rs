//! The control law without the bus: set points from the operator or the
//! helm, the yaw and depth loops, thruster mixing and the stale-data stop.
//! `run` feeds it readings from the VSI; tests feed it the sim directly.

use oberon_protocol::payloads::{PidAxis, PidGains, PidMode, PidSetpoint, PidStatus, ThrusterCmd};

use oberon_protocol::units::wrap_pi;

use crate::control::Pid;
use crate::helm::{DeadReckoning, Helm};
use crate::settings::Settings;

/// Fresh heading (rad) and depth (m), or why there are none.
pub type Reading = Result<Sensed, String>;

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sensed {
    pub heading: f64,
    pub depth: f64,
}

#[derive(Debug, Clone)]
pub struct Autopilot {
    pub mode: PidMode,
    heading_pid: Pid,
    depth_pid: Pid,
    pub helm: Helm,
    pub dr: DeadReckoning,
    surge_limit: f64,
    heading_sp: f64,
    depth_sp: f64,
    surge_sp: f64,
    heading_error: f64,
    depth_error: f64,
    output: ThrusterCmd,
    stopped: Option<String>,
    /// Mission seconds since start.
    t: f64,
    last_heading: f64,
}

impl Autopilot {
    pub fn new(s: &Settings) -> Autopilot {
        let start_heading = wrap_pi(s.helm.start_heading_deg.to_radians());
        let depth_sp = if s.mode == PidMode::Helm {
            s.helm.depth
        } else {
            s.depth
        };
        Autopilot {
            mode: s.mode,
            heading_pid: Pid::new(s.heading_loop),
            depth_pid: Pid::with_derivative_filter(s.depth_loop, s.depth_derivative_filter),
            helm: Helm::new(s.helm.clone()),
            dr: DeadReckoning::new(s.helm.model, s.helm.start),
            surge_limit: s.surge_limit,
            heading_sp: wrap_pi(s.heading_deg.to_radians()),
            depth_sp,
            surge_sp: s.surge.clamp(-s.surge_limit, s.surge_limit),
            heading_error: 0.0,
            depth_error: 0.0,
            output: ThrusterCmd::default(),
            stopped: None,
            t: 0.0,
            last_heading: start_heading,
        }
    }

    /// Operator set points. Heading or surge without a mode take manual
    /// control (as the PSD's joystick did); depth applies in every mode.
    pub fn apply_setpoint(&mut self, sp: &PidSetpoint) {
        let mode = match sp.mode {
            Some(mode) => mode,
            None if sp.heading.is_some() || sp.surge.is_some() => PidMode::Manual,
            None => self.mode,
        };
        if mode == PidMode::Manual && self.mode != PidMode::Manual {
            // Taking over from the helm: hold the present heading, stop surging.
            self.surge_sp = 0.0;
        }
        self.mode = mode;
        if let Some(h) = sp.heading.filter(|h| h.is_finite()) {
            self.heading_sp = wrap_pi(h);
        }
        if let Some(d) = sp.depth.filter(|d| d.is_finite()) {
            self.depth_sp = d.max(0.0);
        }
        if let Some(s) = sp.surge.filter(|s| s.is_finite()) {
            self.surge_sp = s.clamp(-self.surge_limit, self.surge_limit);
        }
    }

    /// New gains; negative or non-finite gains are refused with a reason.
    pub fn apply_gains(&mut self, g: &PidGains) -> Result<(), String> {
        if [g.kp, g.ki, g.kd]
            .iter()
            .any(|k| !(k.is_finite() && *k >= 0.0))
        {
            return Err(format!(
                "gains must be finite and >= 0, got kp {} ki {} kd {}",
                g.kp, g.ki, g.kd
            ));
        }
        let pid = match g.axis {
            PidAxis::Heading => &mut self.heading_pid,
            PidAxis::Depth => &mut self.depth_pid,
        };
        pid.set_gains(g.kp, g.ki, g.kd);
        Ok(())
    }

    /// One control step `dt` mission seconds after the last one.
    pub fn step(&mut self, reading: Reading, dt: f64) -> ThrusterCmd {
        let dt = if dt.is_finite() { dt.max(0.0) } else { 0.0 };
        self.t += dt;
        let sensed = match (self.mode, reading) {
            (PidMode::Off, _) => Err("mode off".to_owned()),
            (_, Err(why)) => Err(why),
            (_, Ok(s)) => Ok(s),
        };
        let sensed = match sensed {
            Ok(s) => s,
            Err(why) => {
                // Stop the thrusters; forget the integrals so that nothing
                // wound up while stopped kicks when data returns.
                self.heading_pid.reset();
                self.depth_pid.reset();
                self.output = ThrusterCmd::default();
                self.dr.advance(0.0, self.last_heading, dt);
                self.stopped = Some(why);
                return self.output;
            }
        };
        self.stopped = None;
        self.last_heading = sensed.heading;
        let pos = [self.dr.x, self.dr.y];
        let (heading_sp, surge_sp) = match self.mode {
            PidMode::Helm => {
                let d = self.helm.demand(pos, sensed.heading, self.t);
                (
                    d.heading,
                    d.surge.clamp(-self.surge_limit, self.surge_limit),
                )
            }
            _ => (self.heading_sp, self.surge_sp),
        };
        if self.mode == PidMode::Helm {
            self.heading_sp = heading_sp;
            self.surge_sp = surge_sp;
        }
        self.heading_error = wrap_pi(heading_sp - sensed.heading);
        self.depth_error = self.depth_sp - sensed.depth;
        let yaw = self.heading_pid.step_angle(heading_sp, sensed.heading, dt);
        let vertical = self
            .depth_pid
            .step_measured(self.depth_sp, sensed.depth, dt);
        // Mixing: yaw has priority; the surge shares what is left so that
        // neither thruster saturates and the turn is never lost.
        let room = (1.0 - yaw.abs()).max(0.0);
        let surge = surge_sp.clamp(-room, room);
        self.output = ThrusterCmd {
            port: surge - yaw,
            starboard: surge + yaw,
            vertical,
        };
        self.dr.advance(surge, sensed.heading, dt);
        self.output
    }

    pub fn stopped(&self) -> Option<&str> {
        self.stopped.as_deref()
    }

    pub fn status(&self) -> PidStatus {
        PidStatus {
            mode: self.mode,
            heading_setpoint: self.heading_sp,
            depth_setpoint: self.depth_sp,
            surge_setpoint: self.surge_sp,
            heading_error: self.heading_error,
            depth_error: self.depth_error,
            output: self.output,
            waypoint: (self.mode == PidMode::Helm)
                .then_some(self.helm.index as u32)
                .filter(|_| self.helm.waypoint().is_some()),
            stopped: self.stopped.clone(),
        }
    }
}
