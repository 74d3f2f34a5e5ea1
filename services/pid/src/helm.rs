//! The helm: steps through the mission's waypoints, move then stop (thesis
//! section 6.3.2): turn to the bearing, surge, stop inside a radius, hold
//! for a time, then the next. Position comes from dead reckoning: the
//! surge model driven by the demanded thrust, along the gyro heading.

use crate::settings::{HelmSettings, ModelSettings};
use oberon_protocol::units::wrap_pi;

/// Where the helm is in its circuit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Phase {
    /// Turning on the spot towards the waypoint.
    Turning,
    /// Surging towards it, steering to the bearing.
    Transit,
    /// Stopped inside the radius until the mission time `until`.
    Holding { until: f64, heading: f64 },
    /// Every waypoint visited: holding the last one.
    Done { heading: f64 },
}

/// What the helm asks of the autopilot.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Demand {
    pub heading: f64,
    pub surge: f64,
}

/// Dead-reckoned position: surge speed from the thrust model, integrated
/// along the indicated heading.
#[derive(Debug, Clone)]
pub struct DeadReckoning {
    model: ModelSettings,
    pub x: f64,
    pub y: f64,
    pub u: f64,
}

impl DeadReckoning {
    pub fn new(model: ModelSettings, start: [f64; 2]) -> DeadReckoning {
        DeadReckoning {
            model,
            x: start[0],
            y: start[1],
            u: 0.0,
        }
    }

    /// Advances `dt` seconds with surge demand `surge` (the mixed, limited
    /// value both horizontal thrusters share) at heading `psi`.
    pub fn advance(&mut self, surge: f64, psi: f64, dt: f64) {
        if !(dt.is_finite() && dt > 0.0) {
            return;
        }
        let m = &self.model;
        let steps = (dt / 0.005).ceil().max(1.0);
        let h = dt / steps;
        for _ in 0..steps as u64 {
            let drag = m.surge_drag[0] * self.u + m.surge_drag[1] * self.u * self.u.abs();
            self.u += h * (2.0 * m.thrust * surge - drag) / m.mass;
            self.x += h * self.u * psi.cos();
            self.y += h * self.u * psi.sin();
        }
    }
}

#[derive(Debug, Clone)]
pub struct Helm {
    pub settings: HelmSettings,
    pub index: usize,
    pub phase: Phase,
}

impl Helm {
    pub fn new(settings: HelmSettings) -> Helm {
        Helm {
            settings,
            index: 0,
            phase: Phase::Turning,
        }
    }

    pub fn waypoint(&self) -> Option<[f64; 2]> {
        self.settings.waypoints.get(self.index).copied()
    }

    pub fn is_done(&self) -> bool {
        matches!(self.phase, Phase::Done { .. })
    }

    /// The demand at mission time `t` for a vehicle at `pos` with heading `psi`.
    pub fn demand(&mut self, pos: [f64; 2], psi: f64, t: f64) -> Demand {
        let s = &self.settings;
        let Some(wp) = self.waypoint() else {
            self.phase = Phase::Done { heading: psi };
            return Demand {
                heading: psi,
                surge: 0.0,
            };
        };
        match self.phase {
            Phase::Done { heading } => {
                return Demand {
                    heading,
                    surge: 0.0,
                }
            }
            Phase::Holding { until, heading } => {
                if t < until {
                    return Demand {
                        heading,
                        surge: 0.0,
                    };
                }
                self.index += 1;
                if self.index >= s.waypoints.len() {
                    self.index = s.waypoints.len() - 1;
                    self.phase = Phase::Done { heading };
                    tracing::info!("helm: circuit complete");
                    return Demand {
                        heading,
                        surge: 0.0,
                    };
                }
                self.phase = Phase::Turning;
                return self.demand(pos, psi, t);
            }
            Phase::Turning | Phase::Transit => {}
        }
        let (dx, dy) = (wp[0] - pos[0], wp[1] - pos[1]);
        let distance = dx.hypot(dy);
        if distance < s.radius {
            tracing::info!(
                waypoint = self.index,
                x = pos[0],
                y = pos[1],
                "helm: waypoint reached, holding"
            );
            self.phase = Phase::Holding {
                until: t + s.hold,
                heading: psi,
            };
            return Demand {
                heading: psi,
                surge: 0.0,
            };
        }
        let bearing = dy.atan2(dx);
        let off = wrap_pi(bearing - psi).abs();
        let threshold = s.turn_threshold_deg.to_radians();
        // Hysteresis: start surging within the threshold, stop and turn
        // again only beyond three times it (after an overshoot).
        self.phase = match self.phase {
            Phase::Turning if off <= threshold => Phase::Transit,
            Phase::Transit if off > 3.0 * threshold => Phase::Turning,
            p => p,
        };
        let surge = if self.phase == Phase::Transit {
            let taper = if s.slow_radius > 0.0 {
                (distance / s.slow_radius).clamp(0.35, 1.0)
            } else {
                1.0
            };
            s.surge * taper
        } else {
            0.0
        };
        Demand {
            heading: bearing,
            surge,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn helm(waypoints: Vec<[f64; 2]>) -> Helm {
        Helm::new(HelmSettings {
            waypoints,
            hold: 2.0,
            ..HelmSettings::default()
        })
    }

    #[test]
    fn turns_before_it_surges() {
        let mut h = helm(vec![[5.0, 10.0]]);
        // Waypoint straight up (+y), vehicle facing +x: turn first.
        let d = h.demand([5.0, 3.0], 0.0, 0.0);
        assert_eq!(d.surge, 0.0);
        assert!((d.heading - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
        let d = h.demand([5.0, 3.0], std::f64::consts::FRAC_PI_2, 0.1);
        assert!(d.surge > 0.0);
    }

    #[test]
    fn stops_inside_the_radius_holds_then_moves_on() {
        let mut h = helm(vec![[10.0, 3.0], [20.0, 3.0]]);
        h.demand([5.0, 3.0], 0.0, 0.0);
        let d = h.demand([9.5, 3.0], 0.0, 1.0);
        assert_eq!(d.surge, 0.0);
        assert!(matches!(h.phase, Phase::Holding { .. }));
        assert_eq!(h.demand([9.5, 3.0], 0.0, 2.9).surge, 0.0);
        assert_eq!(h.index, 0);
        let d = h.demand([9.5, 3.0], 0.0, 3.1);
        assert_eq!(h.index, 1);
        assert!(d.surge > 0.0);
        h.demand([19.6, 3.0], 0.0, 10.0);
        h.demand([19.6, 3.0], 0.0, 20.0);
        assert!(h.is_done());
        assert_eq!(h.index, 1);
    }

    #[test]
    fn dead_reckoning_follows_the_model() {
        let mut dr = DeadReckoning::new(ModelSettings::default(), [0.0, 0.0]);
        dr.advance(1.0, std::f64::consts::FRAC_PI_2, 30.0);
        // Steady speed solves 40 = 20 u + 100 u^2.
        let u = (-20.0 + (400.0f64 + 16_000.0).sqrt()) / 200.0;
        assert!((dr.u - u).abs() < 1e-3);
        assert!(dr.x.abs() < 1e-9 && dr.y > 10.0);
    }
}
