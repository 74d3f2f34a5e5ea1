//! The control law closed around the sim's vehicle dynamics, without the
//! bus: step responses settle without sustained oscillation, and the helm
//! flies the pool trial's circuit (from missions/pool-trial.toml).

use oberon_pid::{Autopilot, Sensed, Settings};
use oberon_protocol::payloads::{PidMode, PidSetpoint};
use oberon_protocol::units::wrap_pi;
use oberon_sim::{Thrust, Vehicle, VehicleParams};

const DT: f64 = 0.05;

fn pool_trial() -> (oberon_sim::Settings, Settings) {
    let text = include_str!("../../../missions/pool-trial.toml");
    let doc: toml::Table = toml::from_str(text).expect("the mission parses");
    let sim = doc["sim"].clone().try_into().expect("[sim]");
    let pid = doc["pid"].clone().try_into().expect("[pid]");
    (sim, pid)
}

fn vehicle(depth: f64) -> Vehicle {
    Vehicle::new(
        VehicleParams::default(),
        [5.0, 3.0, depth, 0.0],
        [50.0, 20.0, 2.0],
    )
}

fn sense(v: &Vehicle) -> Sensed {
    Sensed {
        heading: v.psi,
        depth: v.depth,
    }
}

fn fly(pilot: &mut Autopilot, v: &mut Vehicle) {
    let cmd = pilot.step(Ok(sense(v)), DT);
    v.advance(Thrust::from_cmd(&cmd), DT);
}

fn manual(heading: f64, depth: f64) -> Autopilot {
    let s = Settings {
        mode: PidMode::Manual,
        heading_deg: heading.to_degrees(),
        depth,
        ..Settings::default()
    };
    Autopilot::new(&s)
}

/// Largest |error| in each of consecutive windows of `window` seconds.
fn envelope(errors: &[f64], window: f64) -> Vec<f64> {
    errors
        .chunks((window / DT) as usize)
        .map(|c| c.iter().fold(0.0f64, |m, e| m.max(e.abs())))
        .collect()
}

#[test]
fn heading_step_settles_without_sustained_oscillation() {
    let mut v = vehicle(1.0);
    let target = 90f64.to_radians();
    let mut pilot = manual(target, 1.0);
    let mut errors = Vec::new();
    for _ in 0..(60.0 / DT) as usize {
        fly(&mut pilot, &mut v);
        errors.push(wrap_pi(target - v.psi));
    }
    let env = envelope(&errors, 10.0);
    let overshoot = errors.iter().cloned().fold(0.0f64, f64::min).abs();
    assert!(
        overshoot < 10f64.to_radians(),
        "overshoot {:.1} deg",
        overshoot.to_degrees()
    );
    // Settled within 1 deg by 20 s and staying there: no limit cycle.
    for e in &env[2..] {
        assert!(*e < 1f64.to_radians(), "envelope {env:?}");
    }
}

#[test]
fn heading_step_across_pi_takes_the_short_way() {
    let mut v = vehicle(1.0);
    v.psi = 170f64.to_radians();
    let target = -170f64.to_radians();
    let mut pilot = manual(target, 1.0);
    let mut min_psi_abs = f64::MAX;
    for _ in 0..(30.0 / DT) as usize {
        fly(&mut pilot, &mut v);
        min_psi_abs = min_psi_abs.min(v.psi.abs());
    }
    assert!(wrap_pi(target - v.psi).abs() < 1f64.to_radians());
    assert!(
        min_psi_abs > 160f64.to_radians(),
        "it went the long way round"
    );
}

#[test]
fn depth_step_settles_and_holds_against_buoyancy() {
    let mut v = vehicle(0.0);
    let mut pilot = manual(0.0, 1.0);
    let mut errors = Vec::new();
    for _ in 0..(90.0 / DT) as usize {
        fly(&mut pilot, &mut v);
        errors.push(1.0 - v.depth);
    }
    let env = envelope(&errors, 15.0);
    let overshoot = errors.iter().cloned().fold(0.0f64, f64::min).abs();
    assert!(overshoot < 0.2, "overshoot {overshoot} m");
    // Within 2 cm from 30 s on: the integral trims out the buoyancy.
    for e in &env[2..] {
        assert!(*e < 0.02, "envelope {env:?}");
    }
}

#[test]
fn gains_change_at_run_time_and_bad_gains_are_refused() {
    let mut pilot = manual(0.0, 1.0);
    let bad = oberon_protocol::payloads::PidGains {
        axis: oberon_protocol::payloads::PidAxis::Depth,
        kp: -1.0,
        ki: 0.0,
        kd: 0.0,
    };
    assert!(pilot.apply_gains(&bad).is_err());
    let good = oberon_protocol::payloads::PidGains { kp: 2.0, ..bad };
    assert!(pilot.apply_gains(&good).is_ok());
}

#[test]
fn stale_data_stops_the_thrusters_and_says_why() {
    let mut v = vehicle(1.0);
    let mut pilot = manual(1.0, 1.0);
    pilot.apply_setpoint(&PidSetpoint {
        surge: Some(0.5),
        ..PidSetpoint::default()
    });
    for _ in 0..20 {
        fly(&mut pilot, &mut v);
    }
    let cmd = pilot.step(Err("HEADING is 0.80 s old (limit 0.5 s)".into()), DT);
    assert_eq!((cmd.port, cmd.starboard, cmd.vertical), (0.0, 0.0, 0.0));
    let status = pilot.status();
    assert_eq!(
        status.stopped.as_deref(),
        Some("HEADING is 0.80 s old (limit 0.5 s)")
    );
    // Data returns: control resumes and the reason is cleared.
    let cmd = pilot.step(Ok(sense(&v)), DT);
    assert!(cmd.port != 0.0 || cmd.starboard != 0.0);
    assert_eq!(pilot.status().stopped, None);
}

#[test]
fn helm_flies_the_pool_trial_circuit() {
    let (sim, settings) = pool_trial();
    let mut v = Vehicle::new(sim.vehicle, sim.start_state(), sim.pool);
    let mut pilot = Autopilot::new(&settings);
    let waypoints = settings.helm.waypoints.clone();
    let radius = settings.helm.radius;
    let mut reached = vec![None; waypoints.len()];
    let mut t = 0.0;
    let mut index = 0;
    while !pilot.helm.is_done() && t < 600.0 {
        fly(&mut pilot, &mut v);
        t += DT;
        if pilot.helm.index != index || pilot.helm.is_done() {
            let d = (v.x - waypoints[index][0]).hypot(v.y - waypoints[index][1]);
            reached[index] = Some((t, d));
            index = pilot.helm.index;
        }
        // Depth is held throughout the circuit, once dived.
        if t > 30.0 {
            assert!((v.depth - 1.0).abs() < 0.2, "depth {} at {t:.1} s", v.depth);
        }
    }
    eprintln!("waypoints reached (time s, truth distance m): {reached:?}");
    assert!(
        pilot.helm.is_done(),
        "circuit not finished in 600 s: {reached:?}"
    );
    for (i, r) in reached.iter().enumerate() {
        let (_, d) = r.unwrap_or_else(|| panic!("waypoint {i} not reached"));
        // The helm stops on its dead reckoning; the truth is close by.
        assert!(d < radius + 0.5, "waypoint {i}: truth {d:.2} m away");
    }
    // The thesis's move-then-stop circuit, at about 3-4 minutes.
    assert!((150.0..240.0).contains(&t), "circuit took {t:.0} s");
    eprintln!("circuit took {t:.1} s");
}

#[test]
fn taking_manual_control_from_the_helm_stops_the_surge() {
    let (sim, settings) = pool_trial();
    let mut v = Vehicle::new(sim.vehicle, sim.start_state(), sim.pool);
    let mut pilot = Autopilot::new(&settings);
    for _ in 0..(20.0 / DT) as usize {
        fly(&mut pilot, &mut v);
    }
    assert!(
        pilot.status().surge_setpoint > 0.0,
        "the helm is in transit"
    );
    pilot.apply_setpoint(&PidSetpoint {
        mode: Some(PidMode::Manual),
        ..PidSetpoint::default()
    });
    let s = pilot.status();
    assert_eq!(
        (s.mode, s.surge_setpoint, s.waypoint),
        (PidMode::Manual, 0.0, None)
    );
    // A heading alone also takes manual control.
    pilot.apply_setpoint(&PidSetpoint {
        mode: Some(PidMode::Helm),
        ..PidSetpoint::default()
    });
    pilot.apply_setpoint(&PidSetpoint {
        heading: Some(1.0),
        ..PidSetpoint::default()
    });
    assert_eq!(pilot.status().mode, PidMode::Manual);
    assert_eq!(pilot.status().heading_setpoint, 1.0);
}
