//! 2.5-D vehicle dynamics: surge from port + starboard, yaw from their
//! difference, heave from the vertical thruster; linear plus quadratic drag;
//! thrust limits; a slightly buoyant hull. Position and heading follow by
//! kinematics in the pool frame (x along the pool, y across it, psi
//! anticlockwise from x, depth positive down).

use oberon_protocol::payloads::{SimTruth, ThrusterCmd};
use oberon_protocol::units::de as units;
use oberon_protocol::units::wrap_pi;
use serde::{Deserialize, Serialize};

/// Physical constants of the vehicle (Oberon-sized; SI units).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct VehicleParams {
    /// Surge mass including added mass, kg.
    pub mass: f64,
    /// Yaw inertia including added inertia, kg m^2.
    pub inertia: f64,
    /// Heave mass including added mass, kg.
    pub heave_mass: f64,
    /// Thrust of one horizontal thruster at full demand, N.
    pub thrust: f64,
    /// Thrust of the vertical thrusters at full demand, N.
    pub vertical_thrust: f64,
    /// Lever arm of each horizontal thruster from the centre line, m.
    #[serde(deserialize_with = "units::metres")]
    pub half_beam: f64,
    /// Surge drag: linear (N s/m) and quadratic (N s^2/m^2).
    pub surge_drag: [f64; 2],
    /// Yaw drag: linear (N m s) and quadratic (N m s^2).
    pub yaw_drag: [f64; 2],
    /// Heave drag: linear and quadratic.
    pub heave_drag: [f64; 2],
    /// Net upward force at rest, N (positive: the hull floats up).
    pub buoyancy: f64,
}

impl Default for VehicleParams {
    fn default() -> Self {
        VehicleParams {
            mass: 100.0,
            inertia: 15.0,
            heave_mass: 120.0,
            thrust: 20.0,
            vertical_thrust: 25.0,
            half_beam: 0.3,
            surge_drag: [20.0, 100.0],
            yaw_drag: [8.0, 15.0],
            heave_drag: [40.0, 150.0],
            buoyancy: 2.0,
        }
    }
}

impl VehicleParams {
    pub(crate) fn check(&self) -> Result<(), (&'static str, String)> {
        let positive = [
            ("mass", self.mass),
            ("inertia", self.inertia),
            ("heave_mass", self.heave_mass),
            ("thrust", self.thrust),
            ("vertical_thrust", self.vertical_thrust),
            ("half_beam", self.half_beam),
        ];
        for (key, v) in positive {
            if !(v.is_finite() && v > 0.0) {
                return Err((key, format!("must be a positive number, not {v}")));
            }
        }
        for (key, pair) in [
            ("surge_drag", self.surge_drag),
            ("yaw_drag", self.yaw_drag),
            ("heave_drag", self.heave_drag),
        ] {
            if pair.iter().any(|d| !(d.is_finite() && *d >= 0.0)) || pair[0] + pair[1] <= 0.0 {
                return Err((
                    key,
                    format!("must be two drag coefficients >= 0, not {pair:?}"),
                ));
            }
        }
        if !self.buoyancy.is_finite() {
            return Err(("buoyancy", "must be a number".into()));
        }
        Ok(())
    }

    /// Steady surge speed for a surge force `f`: solves f = d1 u + d2 u |u|.
    pub fn steady_speed(&self, force: f64) -> f64 {
        let [d1, d2] = self.surge_drag;
        let f = force.abs();
        let u = if d2 > 0.0 {
            (-d1 + (d1 * d1 + 4.0 * d2 * f).sqrt()) / (2.0 * d2)
        } else {
            f / d1
        };
        u.copysign(force)
    }
}

/// Thruster demands, each clamped to -1..1 (NaN counts as 0).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Thrust {
    pub port: f64,
    pub starboard: f64,
    pub vertical: f64,
}

fn clamp_unit(v: f64) -> f64 {
    if v.is_nan() {
        0.0
    } else {
        v.clamp(-1.0, 1.0)
    }
}

impl Thrust {
    pub fn from_cmd(cmd: &ThrusterCmd) -> Thrust {
        Thrust {
            port: clamp_unit(cmd.port),
            starboard: clamp_unit(cmd.starboard),
            vertical: clamp_unit(cmd.vertical),
        }
    }
}

/// The vehicle's true state and the pool it swims in.
#[derive(Debug, Clone)]
pub struct Vehicle {
    pub params: VehicleParams,
    pub x: f64,
    pub y: f64,
    pub depth: f64,
    pub psi: f64,
    /// Surge, yaw rate and heave rate.
    pub u: f64,
    pub r: f64,
    pub w: f64,
    /// Pool length, width and depth.
    pub pool: [f64; 3],
}

/// Integration step: small against the fastest time constant (~0.3 s).
const MAX_STEP: f64 = 0.005;
/// The hull's half length: how close its centre gets to a wall.
const WALL_MARGIN: f64 = 0.4;

impl Vehicle {
    /// A vehicle at rest at (x, y, depth) with heading psi.
    pub fn new(params: VehicleParams, start: [f64; 4], pool: [f64; 3]) -> Vehicle {
        Vehicle {
            params,
            x: start[0],
            y: start[1],
            depth: start[2],
            psi: start[3],
            u: 0.0,
            r: 0.0,
            w: 0.0,
            pool,
        }
    }

    /// The vehicle where an earlier sim's last truth left it: position,
    /// heading, surge and yaw rate (SIM_TRUTH has no heave rate: it starts
    /// at 0). None for a truth with a non-finite value; a position outside
    /// the pool is moved to its edge.
    pub fn resumed(params: VehicleParams, truth: &SimTruth, pool: [f64; 3]) -> Option<Vehicle> {
        let t = truth;
        if ![t.x, t.y, t.depth, t.psi, t.surge, t.yaw_rate]
            .iter()
            .all(|v| v.is_finite())
        {
            return None;
        }
        let mut v = Vehicle::new(params, [t.x, t.y, t.depth, wrap_pi(t.psi)], pool);
        v.u = t.surge;
        v.r = t.yaw_rate;
        v.keep_in_pool();
        Some(v)
    }

    /// Advances `dt` seconds under constant `thrust`.
    pub fn advance(&mut self, thrust: Thrust, dt: f64) {
        if !(dt.is_finite() && dt > 0.0) {
            return;
        }
        let steps = (dt / MAX_STEP).ceil().max(1.0);
        let h = dt / steps;
        for _ in 0..steps as u64 {
            self.step(thrust, h);
        }
    }

    fn step(&mut self, t: Thrust, h: f64) {
        let p = &self.params;
        let drag = |d: [f64; 2], v: f64| d[0] * v + d[1] * v * v.abs();
        // Surge force from both thrusters; yaw moment from their
        // difference (more starboard thrust turns anticlockwise).
        let surge_force = p.thrust * (t.port + t.starboard);
        let yaw_moment = p.thrust * p.half_beam * (t.starboard - t.port);
        // Depth is positive down: positive vertical demand dives, buoyancy lifts.
        let heave_force = p.vertical_thrust * t.vertical - p.buoyancy;
        // Semi-implicit Euler: velocities first, then positions with them.
        self.u += h * (surge_force - drag(p.surge_drag, self.u)) / p.mass;
        self.r += h * (yaw_moment - drag(p.yaw_drag, self.r)) / p.inertia;
        self.w += h * (heave_force - drag(p.heave_drag, self.w)) / p.heave_mass;
        self.psi = wrap_pi(self.psi + h * self.r);
        self.x += h * self.u * self.psi.cos();
        self.y += h * self.u * self.psi.sin();
        self.depth += h * self.w;
        self.keep_in_pool();
    }

    /// The pool's walls, floor and surface stop the vehicle.
    fn keep_in_pool(&mut self) {
        let [length, width, depth] = self.pool;
        let (cx, cy) = (
            self.x.clamp(WALL_MARGIN, length - WALL_MARGIN),
            self.y.clamp(WALL_MARGIN, width - WALL_MARGIN),
        );
        if cx != self.x || cy != self.y {
            self.x = cx;
            self.y = cy;
            self.u = 0.0;
        }
        if self.depth < 0.0 {
            self.depth = 0.0;
            self.w = self.w.max(0.0);
        } else if self.depth > depth {
            self.depth = depth;
            self.w = self.w.min(0.0);
        }
    }

    pub fn truth(&self) -> SimTruth {
        SimTruth {
            x: self.x,
            y: self.y,
            depth: self.depth,
            psi: self.psi,
            surge: self.u,
            yaw_rate: self.r,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn vehicle() -> Vehicle {
        Vehicle::new(
            VehicleParams::default(),
            [5.0, 3.0, 1.0, 0.0],
            [50.0, 20.0, 2.0],
        )
    }

    #[test]
    fn full_surge_reaches_the_steady_speed_along_the_heading() {
        let mut v = vehicle();
        let t = Thrust {
            port: 1.0,
            starboard: 1.0,
            vertical: 0.0,
        };
        v.advance(t, 20.0);
        let expected = v.params.steady_speed(2.0 * v.params.thrust);
        assert!((v.u - expected).abs() < 1e-3, "{} vs {expected}", v.u);
        assert!(v.x > 10.0 && (v.y - 3.0).abs() < 1e-9 && v.psi.abs() < 1e-12);
    }

    #[test]
    fn more_starboard_thrust_turns_anticlockwise() {
        let mut v = vehicle();
        let t = Thrust {
            port: -0.3,
            starboard: 0.3,
            vertical: 0.0,
        };
        v.advance(t, 1.0);
        assert!(v.r > 0.0 && v.psi > 0.0);
        assert!(v.u.abs() < 1e-12, "a pure turn does not surge");
    }

    #[test]
    fn buoyancy_lifts_and_the_surface_stops_it() {
        let mut v = vehicle();
        v.advance(Thrust::default(), 120.0);
        assert_eq!(v.depth, 0.0);
        v.advance(
            Thrust {
                vertical: 1.0,
                ..Thrust::default()
            },
            60.0,
        );
        assert_eq!(v.depth, 2.0, "full down thrust ends on the floor");
    }

    #[test]
    fn walls_stop_the_vehicle() {
        let mut v = vehicle();
        v.psi = std::f64::consts::PI;
        let t = Thrust {
            port: 1.0,
            starboard: 1.0,
            vertical: 0.0,
        };
        v.advance(t, 60.0);
        assert!((v.x - WALL_MARGIN).abs() < 1e-9);
    }

    #[test]
    fn bad_commands_are_clamped() {
        let t = Thrust::from_cmd(&ThrusterCmd {
            port: f64::NAN,
            starboard: 7.0,
            vertical: -3.0,
        });
        assert_eq!((t.port, t.starboard, t.vertical), (0.0, 1.0, -1.0));
    }

    #[test]
    fn a_resumed_vehicle_carries_on_from_the_truth() {
        let mut v = vehicle();
        v.advance(
            Thrust {
                port: 1.0,
                starboard: 0.8,
                vertical: 0.5,
            },
            5.0,
        );
        let r = Vehicle::resumed(v.params, &v.truth(), v.pool).expect("finite");
        assert_eq!(r.truth(), v.truth());
        let bad = SimTruth {
            x: f64::NAN,
            ..v.truth()
        };
        assert!(Vehicle::resumed(v.params, &bad, v.pool).is_none());
        let outside = SimTruth {
            x: -40.0,
            depth: 9.0,
            ..v.truth()
        };
        let r = Vehicle::resumed(v.params, &outside, v.pool).expect("finite");
        assert_eq!((r.x, r.depth), (WALL_MARGIN, v.pool[2]));
    }
}
