//! The bus front end ([`oberon_gpf::Feed`]): frames are timed by their stamps times
//! the mission's time scale, decoded by name and schema, and give exactly what the
//! typed calls give; truth never touches the filters; bad frames are counted.

use oberon_gpf::{Feed, FeedConfig, SchedulePolicy};
use oberon_protocol::payloads::{
    Heading, LandmarkObs, Odometry, SimTruth, ThrusterCmd, HEADING, LANDMARK_OBS, ODOMETRY,
    SIM_TRUTH, THRUSTER_CMD,
};
use oberon_protocol::{codec, HeaderRef};

const TARGETS: [(u32, f64, f64); 4] = [
    (1, 12.0, 4.0),
    (2, 10.0, 9.0),
    (3, 4.0, 11.0),
    (4, 14.0, -2.0),
];

fn obs(k: usize, at: (f64, f64), psi: f64) -> LandmarkObs {
    let (id, x, y) = TARGETS[k];
    let (dx, dy) = (x - at.0, y - at.1);
    LandmarkObs {
        range: dx.hypot(dy),
        bearing: dy.atan2(dx) - psi,
        sigma_range: 0.1,
        sigma_bearing: 0.02,
        heading: psi,
        sigma_heading: 0.01,
        label: Some(id),
        stamp: 0,
    }
}

/// A message of the scenario: (stamp ns, what).
enum Msg {
    Obs(LandmarkObs),
    Heading(Heading),
    Thrust(ThrusterCmd),
    Truth(SimTruth),
}

/// Scans from (5, 3), a move (thrust for 0.5 stamp s), scans from (6, 3).
fn scenario() -> Vec<(u64, Msg)> {
    let mut v = Vec::new();
    let mut t = 1_700_000_000_000_000_000u64;
    let mut step = |dt_ms: u64| {
        t += dt_ms * 1_000_000;
        t
    };
    for (at, scans) in [((5.0, 3.0), 6), ((6.0, 3.0), 6)] {
        for s in 0..scans {
            let h = Heading {
                heading: 0.3,
                sigma: 0.01,
            };
            v.push((step(20), Msg::Heading(h)));
            let truth = SimTruth {
                x: at.0,
                y: at.1,
                depth: 1.0,
                psi: 0.3,
                surge: 0.0,
                yaw_rate: 0.0,
            };
            v.push((step(1), Msg::Truth(truth)));
            for k in [[0, 1, 2, 3], [0, 2, 1, 3], [0, 3, 1, 2]][s % 3] {
                v.push((step(2), Msg::Obs(obs(k, at, 0.3))));
            }
            v.push((step(100), Msg::Heading(h)));
        }
        for _ in 0..10 {
            let c = ThrusterCmd {
                port: 0.5,
                starboard: 0.5,
                vertical: 0.0,
            };
            v.push((step(50), Msg::Thrust(c)));
        }
    }
    v
}

fn config(scale: f64) -> FeedConfig {
    let mut cfg = FeedConfig {
        time_scale: scale,
        ..FeedConfig::default()
    };
    cfg.mapper.amf.x0 = [5.0, 3.0];
    cfg.mapper.gpf.schedule = SchedulePolicy::EverySeconds { seconds: 1.0 };
    cfg
}

fn header(name: &'static str, schema: u32, stamp: u64) -> HeaderRef<'static> {
    HeaderRef {
        name,
        source: "test",
        dest: None,
        seq: 0,
        stamp,
        schema,
    }
}

fn by_frames(cfg: FeedConfig) -> Feed {
    let mut feed = Feed::new(cfg, None, false).expect("feed");
    let mut out = Vec::new();
    for (stamp, m) in scenario() {
        let (h, bytes) = match &m {
            Msg::Obs(o) => (
                header("LANDMARK_OBS", LANDMARK_OBS.schema(), stamp),
                codec::encode_to_vec(o, "obs"),
            ),
            Msg::Heading(x) => (
                header("HEADING", HEADING.schema(), stamp),
                codec::encode_to_vec(x, "heading"),
            ),
            Msg::Thrust(x) => (
                header("THRUSTER_CMD", THRUSTER_CMD.schema(), stamp),
                codec::encode_to_vec(x, "thrust"),
            ),
            Msg::Truth(x) => (
                header("SIM_TRUTH", SIM_TRUTH.schema(), stamp),
                codec::encode_to_vec(x, "truth"),
            ),
        };
        feed.frame(&h, &bytes.expect("encodes"), &mut out);
    }
    feed
}

fn maps(feed: Feed) -> String {
    let (res, _) = feed.finish().expect("finish");
    serde_json::to_string(&(&res.gpf.landmarks, &res.gpf.relative, &res.amf.landmarks))
        .expect("json")
}

#[test]
fn frames_give_what_the_typed_calls_give_at_mission_time() {
    for scale in [1.0, 4.0] {
        let framed = by_frames(config(scale));
        assert_eq!(framed.observations, 12 * 4);
        assert_eq!(framed.rejected, 0);
        let mut typed = Feed::new(config(scale), None, false).expect("feed");
        let mut out = Vec::new();
        for (stamp, m) in scenario() {
            let t = typed.time(stamp);
            assert_eq!(t, stamp as f64 * 1e-9 * scale);
            match &m {
                Msg::Obs(o) => typed.landmark(t, o, &mut out),
                Msg::Heading(h) => typed.heading(t, h, &mut out),
                Msg::Thrust(c) => typed.thrust(t, c, &mut out),
                Msg::Truth(_) => {}
            }
        }
        let (a, b) = (maps(framed), maps(typed));
        assert!(a.contains("\"id\":4"), "{a}");
        assert_eq!(a, b, "time scale {scale}");
    }
}

#[test]
fn truth_never_changes_the_maps() {
    let mut with = config(4.0);
    with.truth = true;
    let (a, b) = (by_frames(with), by_frames(config(4.0)));
    assert_eq!(maps(a), maps(b));
}

#[test]
fn the_time_scale_changes_the_schedule() {
    // a 1 s projection period: in mission time at 4x there are more projections per
    // stamp second than at 1x
    let (slow, fast) = (by_frames(config(1.0)), by_frames(config(4.0)));
    let (ps, pf) = (
        slow.mapper().gpf().projections(),
        fast.mapper().gpf().projections(),
    );
    assert!(pf > ps, "projections at 1x {ps}, at 4x {pf}");
}

#[test]
fn bad_frames_are_counted_and_other_names_ignored() {
    let mut feed = Feed::new(config(1.0), None, false).expect("feed");
    let mut out = Vec::new();
    let o = codec::encode_to_vec(&obs(0, (5.0, 3.0), 0.3), "obs").expect("encodes");
    // the wrong schema, a truncated payload, a name the mapper does not use
    assert!(!feed.frame(&header("LANDMARK_OBS", 1, 1), &o, &mut out));
    assert!(!feed.frame(
        &header("LANDMARK_OBS", LANDMARK_OBS.schema(), 2),
        &o[..o.len() - 1],
        &mut out
    ));
    assert_eq!(feed.rejected, 2);
    assert!(!feed.frame(&header("SONAR_PING", 7, 3), &[1, 2, 3], &mut out));
    assert!(!feed.frame(&header("SIM_TRUTH", SIM_TRUTH.schema(), 4), &[], &mut out));
    assert_eq!(feed.rejected, 2);
    assert_eq!(feed.observations, 0);
    assert!(out.is_empty());
}

/// Issue 15 item 6: a LANDMARK_OBS is timed by its own stamp (the sonar's mid-valley
/// time), not by the header stamp (the publish time); without a stamp, by the header.
#[test]
fn an_observation_is_timed_by_its_own_stamp() {
    let cfg = config(4.0);
    let mut feed = Feed::new(cfg, None, false).expect("feed");
    let mut out = Vec::new();
    // one burst published at 10 s, seen at 8.25 s, 8.5 s and (no stamp) the header
    let stamps = [8_250_000_000u64, 8_500_000_000, 0];
    for (k, &s) in stamps.iter().enumerate() {
        let o = LandmarkObs {
            stamp: s,
            ..obs(k, (5.0, 3.0), 0.3)
        };
        let h = header("LANDMARK_OBS", LANDMARK_OBS.schema(), 10_000_000_000);
        let bytes = codec::encode_to_vec(&o, "obs").expect("encodes");
        assert!(feed.frame(&h, &bytes, &mut out));
    }
    let (res, _) = feed.finish().expect("finish");
    let times: Vec<f64> = res.amf.track.iter().map(|p| p.t).collect();
    // mission time = stamp [s] x the time scale (4)
    assert_eq!(times, [8.25 * 4.0, 8.5 * 4.0, 10.0 * 4.0]);
    // a stamp later than the header is impossible: it is clamped to the header
    let mut feed = Feed::new(config(1.0), None, false).expect("feed");
    let o = LandmarkObs {
        stamp: 11_000_000_000,
        ..obs(0, (5.0, 3.0), 0.3)
    };
    feed.landmark(10.0, &o, &mut out);
    let (res, _) = feed.finish().expect("finish");
    assert_eq!(res.amf.track[0].t, 10.0);
}

/// ODOMETRY drives the motion model as the JSONL `odometry` event does: the rate holds
/// from its own stamp (not the header's) until the next one, and once odometry has
/// arrived THRUSTER_CMD no longer says when the vehicle moves.
#[test]
fn odometry_frames_drive_the_motion_model_from_their_own_stamps() {
    let mut feed = Feed::new(config(1.0), None, false).expect("feed");
    let mut out = Vec::new();
    let s = |secs: f64| (secs * 1e9) as u64;
    let mut frame = |feed: &mut Feed, name: &'static str, schema: u32, at: f64, b: Vec<u8>| {
        assert!(
            feed.frame(&header(name, schema, s(at)), &b, &mut out),
            "{name}"
        );
    };
    let heading = Heading {
        heading: 0.0,
        sigma: 0.01,
    };
    let hb = codec::encode_to_vec(&heading, "heading").expect("encodes");
    frame(&mut feed, "HEADING", HEADING.schema(), 10.0, hb.clone());
    // measured at 11 s, published at 11.2 s: 0.5 m/s along the heading from 11 s on
    let go = Odometry {
        v: 0.5,
        w: 0.0,
        stamp: s(11.0),
    };
    let gb = codec::encode_to_vec(&go, "odometry").expect("encodes");
    frame(&mut feed, "ODOMETRY", ODOMETRY.schema(), 11.2, gb);
    let stop = Odometry {
        v: 0.0,
        w: 0.0,
        stamp: s(13.0),
    };
    let sb = codec::encode_to_vec(&stop, "odometry").expect("encodes");
    frame(&mut feed, "ODOMETRY", ODOMETRY.schema(), 13.0, sb);
    let (p, c) = feed.mapper().amf().vehicle();
    assert!(
        (p.x - 6.0).abs() < 1e-12 && (p.y - 3.0).abs() < 1e-12,
        "{p}"
    );
    assert!(
        c[(0, 0)] > config(1.0).mapper.amf.sigma0_xy.powi(2),
        "noise grows with the move"
    );
    // held still by the odometry: thrusting changes nothing any more
    let thrust = ThrusterCmd {
        port: 0.8,
        starboard: 0.8,
        vertical: 0.0,
    };
    let tb = codec::encode_to_vec(&thrust, "thrust").expect("encodes");
    for k in 0..10 {
        frame(
            &mut feed,
            "THRUSTER_CMD",
            THRUSTER_CMD.schema(),
            13.0 + 0.1 * k as f64,
            tb.clone(),
        );
    }
    frame(&mut feed, "HEADING", HEADING.schema(), 20.0, hb);
    let (p2, c2) = feed.mapper().amf().vehicle();
    assert_eq!(
        (p2, c2),
        (p, c),
        "THRUSTER_CMD ignored once ODOMETRY arrives"
    );
    assert_eq!(feed.rejected, 0);
}
