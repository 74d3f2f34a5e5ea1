//! End to end: the vehicle suite flies. With mission time at 4x, the helm
//! takes the vehicle to the first waypoints (checked against the sim's
//! SIM_TRUTH, which only the sim knows) and holds depth within 0.2 m; the sim's
//! odometer publishes ODOMETRY at its mission rate, the true surge plus its noise.

mod suite_support;

use std::time::Duration;

use oberon_client::{Comms, Options};
use oberon_protocol::payloads::{
    PidMode, PidSetpoint, ODOMETRY, PID_SETPOINT, PID_STATUS, SIM_TRUTH,
};
use suite_support::{mission, Launch};

/// The first two waypoints of missions/test-fast.toml, and its depth.
const WAYPOINTS: [[f64; 2]; 2] = [[9.0, 3.0], [9.0, 7.0]];
const DEPTH: f64 = 1.0;
const TIME_SCALE: f64 = 4.0;

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn the_vehicle_reaches_the_first_waypoints_and_holds_depth() {
    let mut l = Launch::start(&[&mission("test-fast.toml")]);
    l.wait_vehicle();
    let comms = Comms::connect(Options::new("observer", &l.hub))
        .await
        .expect("connect");
    let mut truths = comms.subscribe(&SIM_TRUTH).from("sim");
    let mut statuses = comms.subscribe(&PID_STATUS).from("pid");
    let mut odometry = comms.subscribe(&ODOMETRY).from("sim");
    odometry.ready().await;
    truths.ready().await;
    statuses.ready().await;

    // Follow the truth: each waypoint in turn comes within 1 m (the helm's
    // radius is 0.75 m on its dead reckoning).
    let mut next = 0;
    let mut first_stamp = None;
    let mut reached_at = Vec::new();
    let mut depth_errors = Vec::new();
    // odometer speed minus the latest true surge, and the odometry stamps
    let (mut last_surge, mut speed_errors, mut odo_stamps) = (None, Vec::new(), Vec::new());
    let flight = async {
        loop {
            let m = tokio::select! {
                m = truths.recv() => m,
                Some(o) = odometry.recv() => {
                    let o = o.expect("ODOMETRY decodes");
                    assert!(o.value.stamp > 0 && o.value.stamp <= o.header.stamp);
                    odo_stamps.push(o.value.stamp);
                    if let Some(u) = last_surge {
                        speed_errors.push(o.value.v - u);
                    }
                    continue;
                }
            };
            let Some(m) = m else { break };
            let t = m.expect("SIM_TRUTH decodes");
            last_surge = Some(t.value.surge);
            let stamp = t.header.stamp;
            let start = *first_stamp.get_or_insert(stamp);
            // Mission seconds since the first truth.
            let mission_t = (stamp - start) as f64 * 1e-9 * TIME_SCALE;
            let v = t.value;
            if next < WAYPOINTS.len() {
                let [x, y] = WAYPOINTS[next];
                if (v.x - x).hypot(v.y - y) < 1.0 {
                    reached_at.push(mission_t);
                    next += 1;
                }
            }
            // Steady state: from 30 mission seconds on (the dive from the
            // surface takes about 10 s), over 20 mission seconds.
            if mission_t > 30.0 {
                depth_errors.push((v.depth - DEPTH).abs());
            }
            if next == WAYPOINTS.len() && mission_t > 50.0 {
                return;
            }
        }
    };
    if tokio::time::timeout(Duration::from_secs(60), flight)
        .await
        .is_err()
    {
        panic!(
            "timed out: reached {reached_at:?} of {WAYPOINTS:?}; output:\n{}",
            l.dump()
        );
    }
    assert_eq!(reached_at.len(), 2, "{reached_at:?}");
    // 10 Hz of mission time (missions/test-fast.toml keeps the sim's default)
    let span = (odo_stamps[odo_stamps.len() - 1] - odo_stamps[0]) as f64 * 1e-9 * TIME_SCALE;
    let rate = (odo_stamps.len() - 1) as f64 / span;
    assert!((5.0..15.0).contains(&rate), "ODOMETRY at {rate:.1} Hz");
    let n = speed_errors.len() as f64;
    let mean = speed_errors.iter().sum::<f64>() / n;
    let rms = (speed_errors.iter().map(|e| e * e).sum::<f64>() / n).sqrt();
    assert!(
        mean.abs() < 0.01 && rms < 0.05,
        "odometer - surge: mean {mean:.4}, rms {rms:.4} m/s"
    );
    assert!(reached_at[0] < reached_at[1]);
    assert!(depth_errors.len() > 100, "{} samples", depth_errors.len());
    let worst = depth_errors.iter().cloned().fold(0.0, f64::max);
    assert!(
        worst < 0.2,
        "depth off by up to {worst:.3} m in steady state"
    );

    // The pid reports helm mode past the first waypoint, with its thrusters running.
    let status = tokio::time::timeout(Duration::from_secs(10), async {
        loop {
            let s = statuses
                .recv()
                .await
                .expect("PID_STATUS")
                .expect("decodes")
                .value;
            if s.waypoint.is_some_and(|w| w >= 1) && s.stopped.is_none() {
                return s;
            }
        }
    })
    .await
    .expect("PID_STATUS past waypoint 0");
    assert_eq!(status.mode, PidMode::Helm);
    assert!((status.depth_setpoint - DEPTH).abs() < 1e-12);

    // Manual mode at run time: the operator's heading is taken and held.
    let west = std::f64::consts::PI;
    comms
        .publish(
            &PID_SETPOINT,
            &PidSetpoint {
                mode: Some(PidMode::Manual),
                heading: Some(west),
                surge: Some(0.0),
                depth: None,
            },
        )
        .await
        .expect("publish");
    let turned = tokio::time::timeout(Duration::from_secs(30), async {
        let mut manual = false;
        loop {
            tokio::select! {
                Some(Ok(s)) = statuses.recv() => {
                    manual = s.value.mode == PidMode::Manual && s.value.heading_setpoint == west;
                }
                Some(Ok(t)) = truths.recv() => {
                    let off = (t.value.psi - west).rem_euclid(std::f64::consts::TAU);
                    let off = off.min(std::f64::consts::TAU - off);
                    if manual && off < 3f64.to_radians() && t.value.surge.abs() < 0.05 {
                        return;
                    }
                }
            }
        }
    })
    .await;
    assert!(
        turned.is_ok(),
        "the vehicle did not turn to the manual heading"
    );
}
