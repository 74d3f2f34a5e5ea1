//! Codec tier: round trips, properties and hostile input for frames,
//! headers, control frames and the handshake.

use bytes::BytesMut;
use oberon_protocol::codec::{self, CodecError};
use oberon_protocol::control::{
    Control, HandshakeError, Hello, HelloReply, Overflow, RefuseReason,
};
use oberon_protocol::frame::{
    encode_message, encode_message_raw, message_frame, split_all, split_frame, Frame, FrameError,
};
use oberon_protocol::payloads::{self, Heading, LandmarkObs, SonarPing};
use oberon_protocol::{HeaderRef, Payload};
use proptest::prelude::*;

const MAX: usize = 1 << 20;

fn header<'a>(name: &'a str, source: &'a str, dest: Option<&'a str>, seq: u64) -> HeaderRef<'a> {
    HeaderRef {
        name,
        source,
        dest,
        seq,
        stamp: 1_700_000_000_000_000_000,
        schema: Heading::SCHEMA,
    }
}

#[test]
fn a_message_frame_round_trips() {
    let h = header("HEADING", "sampler", Some("vsi"), 7);
    let value = Heading {
        heading: 1.25,
        sigma: 0.5,
    };
    let frame = message_frame(&h, &value).expect("encode");
    let mut buf = BytesMut::from(&frame.as_bytes()[..]);
    let back = split_frame(&mut buf, MAX)
        .expect("valid")
        .expect("complete");
    assert!(buf.is_empty());
    assert_eq!(back.header().expect("header"), h);
    let decoded: Heading = codec::decode_exact(back.payload(), "payload").expect("payload");
    assert_eq!(decoded, value);
}

#[test]
fn an_incomplete_frame_is_not_an_error_and_grows_nothing_early() {
    let frame =
        message_frame(&header("HEADING", "sampler", None, 1), &Heading::default()).expect("enc");
    let bytes = frame.as_bytes();
    for cut in 0..bytes.len() {
        let mut buf = BytesMut::from(&bytes[..cut]);
        assert_eq!(split_frame(&mut buf, MAX), Ok(None), "cut at {cut}");
    }
}

#[test]
fn a_huge_length_is_rejected_before_any_allocation() {
    let mut buf = BytesMut::with_capacity(8);
    buf.extend_from_slice(&u32::MAX.to_le_bytes());
    let before = buf.capacity();
    assert_eq!(
        split_frame(&mut buf, MAX),
        Err(FrameError::TooLarge {
            len: u32::MAX as usize,
            max: MAX
        })
    );
    assert_eq!(
        buf.capacity(),
        before,
        "no buffer growth for a hostile length"
    );
}

#[test]
fn a_header_length_past_the_frame_and_a_too_short_frame_are_rejected() {
    let mut buf = BytesMut::new();
    buf.extend_from_slice(&4u32.to_le_bytes());
    buf.extend_from_slice(&100u16.to_le_bytes());
    buf.extend_from_slice(&[0, 0]);
    assert!(matches!(
        split_frame(&mut buf, MAX),
        Err(FrameError::HeaderOverrun { .. })
    ));
    let mut short = BytesMut::from(&1u32.to_le_bytes()[..]);
    assert!(matches!(
        split_frame(&mut short, MAX),
        Err(FrameError::TooShort { len: 1 })
    ));
}

#[test]
fn a_truncated_header_and_trailing_bytes_are_rejected() {
    let h = header("HEADING", "sampler", None, 3);
    let full = codec::encode_to_vec(&h, "header").expect("enc");
    let truncated = &full[..full.len() - 2];
    assert!(codec::borrow_decode_exact::<HeaderRef>(truncated, "header").is_err());
    let mut padded = full.clone();
    padded.push(0);
    assert!(matches!(
        codec::borrow_decode_exact::<HeaderRef>(&padded, "header"),
        Err(CodecError::Trailing { trailing: 1, .. })
    ));
    let payload = codec::encode_to_vec(&Heading::default(), "p").expect("enc");
    let mut long = payload.clone();
    long.extend_from_slice(&[1, 2, 3]);
    assert!(matches!(
        codec::decode_exact::<Heading>(&long, "payload"),
        Err(CodecError::Trailing { trailing: 3, .. })
    ));
}

#[test]
fn wrong_magic_and_wrong_version_are_named() {
    let hello = Hello {
        name: "sonar".into(),
        version: "1".into(),
        token: None,
        replay: false,
        queue_frames: 1,
        queue_bytes: 1,
        overflow: Overflow::DropOldest,
    };
    let mut good = BytesMut::new();
    hello.encode(&mut good).expect("enc");
    let frame = Frame::from_wire(good.clone().freeze(), MAX).expect("frame");
    assert_eq!(Hello::decode(&frame).expect("decodes"), hello);

    let mut bad = good.clone();
    bad[6] = b'X';
    let frame = Frame::from_wire(bad.freeze(), MAX).expect("frame");
    assert!(matches!(
        Hello::decode(&frame),
        Err(HandshakeError::BadMagic(_))
    ));

    // A protocol-1 peer and a later one are both named, with our version.
    for peer in [1, 3] {
        let mut other = BytesMut::new();
        oberon_protocol::control::encode_hello_with_version(&mut other, &hello, peer).expect("enc");
        let frame = Frame::from_wire(other.freeze(), MAX).expect("frame");
        assert_eq!(
            Hello::decode(&frame),
            Err(HandshakeError::Version { peer, ours: 2 })
        );
    }

    let message =
        message_frame(&header("HEADING", "sampler", None, 1), &Heading::default()).expect("enc");
    assert_eq!(Hello::decode(&message), Err(HandshakeError::NotControl));
}

#[test]
fn control_frames_and_replies_round_trip() {
    let controls = [
        Control::Subscribe {
            id: 3,
            name: "HEAD*".into(),
            source: "sampler".into(),
        },
        Control::Unsubscribe { id: 3 },
        Control::StatusRequest,
        Control::Ping { nonce: 99 },
        Control::Pong { nonce: 99 },
        Control::DeliveryError {
            seq: 5,
            dest: "vsi".into(),
            reason: "gone".into(),
        },
        Control::Dropped { count: 12 },
    ];
    let mut buf = BytesMut::new();
    for c in &controls {
        c.encode(&mut buf).expect("enc");
    }
    let frames = split_all(&mut buf, MAX).expect("valid");
    let back: Vec<Control> = frames
        .iter()
        .map(|f| Control::decode(f).expect("dec"))
        .collect();
    assert_eq!(back, controls);
    // A control frame has no header to re-stamp or names to compare.
    assert!(frames[0].header_names().is_none());
    assert!(frames[0].restamp_into(&mut BytesMut::new(), 1).is_err());
    let reply = HelloReply::Refused {
        reason: RefuseReason::NameInUse,
        message: "taken".into(),
    };
    let mut buf = BytesMut::new();
    reply.encode(&mut buf).expect("enc");
    let frame = split_frame(&mut buf, MAX).expect("ok").expect("complete");
    assert_eq!(HelloReply::decode(&frame).expect("dec"), reply);
}

#[test]
fn every_registered_message_round_trips_through_json() {
    use payloads::*;
    fn json<T: serde::Serialize>(v: T) -> serde_json::Value {
        serde_json::to_value(v).expect("serialise")
    }
    let samples: Vec<(&str, serde_json::Value)> = vec![
        ("SIM_TRUTH", json(SimTruth::default())),
        (
            "SIM_WORLD",
            json(SimWorld {
                pool_length: 50.0,
                pool_width: 20.0,
                landmarks: vec![WorldLandmark {
                    id: 1,
                    x: 2.0,
                    y: 3.0,
                }],
            }),
        ),
        ("YAW_RATE", json(YawRate::default())),
        ("HEADING", json(Heading::default())),
        (
            "ODOMETRY",
            json(Odometry {
                v: 0.5,
                w: -0.1,
                stamp: 1_700_000_000_000_000_000,
            }),
        ),
        ("DEPTH", json(Depth::default())),
        (
            "SONAR_PING",
            json(SonarPing {
                bearing: 0.1,
                max_range: 20.0,
                bins: vec![1, 2, 3],
            }),
        ),
        ("PRINCIPAL_RETURN", json(PrincipalReturn::default())),
        (
            "LANDMARK_OBS",
            json(LandmarkObs {
                label: Some(2),
                ..LandmarkObs::default()
            }),
        ),
        (
            "VSI_QUERY",
            json(VsiQuery {
                variable: "HEADING".into(),
            }),
        ),
        (
            "VSI_REPLY",
            json(VsiReply {
                payload: vec![9, 8],
                ..VsiReply::default()
            }),
        ),
        (
            "PID_SETPOINT",
            json(PidSetpoint {
                heading: Some(1.0),
                mode: Some(PidMode::Helm),
                ..PidSetpoint::default()
            }),
        ),
        (
            "PID_GAINS",
            json(PidGains {
                axis: PidAxis::Depth,
                kp: 1.0,
                ki: 0.1,
                kd: 0.0,
            }),
        ),
        ("THRUSTER_CMD", json(ThrusterCmd::default())),
        (
            "PID_STATUS",
            json(PidStatus {
                stopped: Some("stale".into()),
                ..PidStatus::default()
            }),
        ),
        (
            "MAP_RELATIVE",
            json(MapRelative {
                constrained: vec![RelativeState::default()],
                ..MapRelative::default()
            }),
        ),
        (
            "MAP_ABSOLUTE",
            json(MapAbsolute {
                filter: MapFilter::Gpf,
                landmarks: vec![AbsoluteLandmark::default()],
            }),
        ),
        (
            "VEHICLE_POSE",
            json(VehiclePose {
                filter: MapFilter::Amf,
                x: 1.0,
                y: 2.0,
                cov: [1.0, 0.0, 0.0, 1.0],
            }),
        ),
        ("HUB_PROCESS_JOINED", json(HubProcessJoined::default())),
        ("HUB_PROCESS_LEFT", json(HubProcessLeft::default())),
        (
            "HUB_STATUS",
            json(HubStatus {
                processes: vec![ProcessStatus::default()],
                ..HubStatus::default()
            }),
        ),
        ("LOGGER_STATUS", json(LoggerStatus::default())),
        ("PLAYBACK_STATUS", json(PlaybackStatus::default())),
        (
            "APP_STATUS",
            json(AppStatus {
                warnings: vec!["slow".into()],
                ..AppStatus::default()
            }),
        ),
        (
            "ALARM",
            json(Alarm {
                level: AlarmLevel::Critical,
                what: "depth 3.2 m, limit 3 m".into(),
                value: 3.2,
            }),
        ),
        (
            "PLAYBACK_CONTROL",
            json(PlaybackControl {
                target: "playback".into(),
                command: PlaybackCommand::SeekBy,
                value: -10.0,
            }),
        ),
        (
            "PLAYBACK_CLOCK",
            json(PlaybackClock {
                log_time: 1_800_000_000_000_000_000,
                rate: 4.0,
                paused: false,
            }),
        ),
    ];
    // A message added to the table must be added here too.
    assert_eq!(samples.len(), MESSAGES.len());
    for (name, sample) in samples {
        let info = message_info(name).unwrap_or_else(|| panic!("{name} is registered"));
        let bytes =
            (info.codec.from_json)(sample.clone()).unwrap_or_else(|e| panic!("{name}: {e}"));
        let back = (info.codec.to_json)(&bytes).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(back, sample, "{name}");
    }
}

fn name_strategy() -> impl Strategy<Value = String> {
    "[A-Z_][A-Z0-9_]{0,63}"
}
fn process_strategy() -> impl Strategy<Value = String> {
    "[a-z0-9_-]{1,32}"
}

proptest! {
    #[test]
    fn frames_round_trip_in_any_split(
        name in name_strategy(),
        source in process_strategy(),
        dest in proptest::option::of(process_strategy()),
        seq in any::<u64>(),
        bins in proptest::collection::vec(any::<u8>(), 0..2000),
        bearing in -10.0f64..10.0,
        cut in 0usize..4000,
    ) {
        let h = HeaderRef { name: &name, source: &source, dest: dest.as_deref(), seq, stamp: seq ^ 0xabc, schema: SonarPing::SCHEMA };
        let ping = SonarPing { bearing, max_range: 20.0, bins };
        let obs = LandmarkObs { range: 3.0, bearing, label: Some(4), ..LandmarkObs::default() };
        let mut wire = BytesMut::new();
        encode_message(&mut wire, &h, &ping).expect("enc");
        encode_message(&mut wire, &h, &obs).expect("enc");
        // Deliver the stream in two arbitrary pieces.
        let cut = cut.min(wire.len());
        let mut buf = BytesMut::from(&wire[..cut]);
        let mut frames = split_all(&mut buf, MAX).expect("valid prefix");
        buf.extend_from_slice(&wire[cut..]);
        frames.extend(split_all(&mut buf, MAX).expect("valid rest"));
        prop_assert!(buf.is_empty());
        prop_assert_eq!(frames.len(), 2);
        prop_assert_eq!(frames[0].header().expect("h"), h);
        let back: SonarPing = codec::decode_exact(frames[0].payload(), "p").expect("p");
        prop_assert_eq!(back, ping);
        let back: LandmarkObs = codec::decode_exact(frames[1].payload(), "p").expect("p");
        prop_assert_eq!(back, obs);
    }

    /// The in-place re-stamp gives the very bytes of decoding the header
    /// and encoding it again with the new stamp; equal names bytes mean
    /// equal names.
    #[test]
    fn a_restamp_in_place_equals_a_re_encode(
        name in name_strategy(),
        source in process_strategy(),
        dest in proptest::option::of(process_strategy()),
        seq in any::<u64>(),
        stamp in any::<u64>(),
        schema in any::<u32>(),
        payload in proptest::collection::vec(any::<u8>(), 0..300),
        other in name_strategy(),
    ) {
        let h = HeaderRef { name: &name, source: &source, dest: dest.as_deref(), seq, stamp: seq ^ 0xabc, schema };
        let mut wire = BytesMut::new();
        encode_message_raw(&mut wire, &h, &payload).expect("enc");
        let frame = Frame::from_wire(wire.freeze(), MAX).expect("frame");
        let mut patched = BytesMut::from(&b"ahead"[..]);
        frame.restamp_into(&mut patched, stamp).expect("restamp");
        let mut encoded = BytesMut::from(&b"ahead"[..]);
        encode_message_raw(&mut encoded, &HeaderRef { stamp, ..h }, &payload).expect("enc");
        prop_assert_eq!(&patched[..], &encoded[..]);

        let same = HeaderRef { seq: !seq, stamp, schema: !schema, ..h };
        let renamed = HeaderRef { name: &other, ..h };
        let names = |h: &HeaderRef<'_>| {
            message_frame(h, &payload).expect("enc").header_names().expect("names").to_vec()
        };
        prop_assert_eq!(names(&same), names(&h));
        prop_assert_eq!(names(&renamed) == names(&h), other == name);
    }

    #[test]
    fn random_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..512)) {
        let mut buf = BytesMut::from(&bytes[..]);
        while let Ok(Some(frame)) = split_frame(&mut buf, MAX) {
            let _ = frame.header().map(|h| h.validate());
            let _ = Control::decode(&frame);
            let _ = Hello::decode(&frame);
            let _ = HelloReply::decode(&frame);
            for codec in payloads::PAYLOAD_TYPES {
                let _ = (codec.to_json)(frame.payload());
            }
            let _ = frame.header_names();
            let _ = frame.restamp_into(&mut BytesMut::new(), 1);
        }
        for codec in payloads::PAYLOAD_TYPES {
            let _ = (codec.to_json)(&bytes);
        }
    }
}
