//! `decode_capture` and the `--json` document.

use oberon_sonar::imagenex::{ReturnData, ReturnKind};
use oberon_sonar::seanet::{Body, HeadData, Message};
use oberon_sonar::{decode_capture, report_json, Protocol};

#[test]
fn seanet_capture_reports_packets_and_garbage_with_offsets() {
    let mut cap = Vec::new();
    let ping = Message::new(
        2,
        255,
        2,
        Body::HeadData(HeadData::from_ping(1600, 16, 20.0, &[9; 400])),
    );
    cap.extend_from_slice(&ping.encode().expect("encodes"));
    cap.extend_from_slice(b"garbage");
    let alive_at = cap.len();
    let alive = Message::new(
        2,
        255,
        2,
        Body::Other {
            id: 4,
            bytes: vec![0; 3],
        },
    );
    cap.extend_from_slice(&alive.encode().expect("encodes"));

    let report = decode_capture(Protocol::SeaNet, &cap);
    assert_eq!(report.packets.len(), 2);
    assert_eq!(report.undecodable.len(), 1);
    assert_eq!(report.undecodable_bytes(), 7);

    let json = report_json(Protocol::SeaNet, &report);
    assert_eq!(json["protocol"], "seanet");
    let p = &json["packets"][0];
    assert_eq!(p["kind"], "mtHeadData");
    assert_eq!(p["head"], 2);
    assert_eq!(p["status"], 0x10);
    assert_eq!(p["bearing_deg"], 90.0);
    assert_eq!(p["range_m"], 20.0);
    assert_eq!(p["bins"], 400);
    assert_eq!(p["offset"], 0);
    let q = &json["packets"][1];
    assert_eq!(q["kind"], "mtAlive");
    assert_eq!(q["offset"], alive_at);
    assert!(q["bearing_deg"].is_null());
    assert_eq!(q["bins"], 0);
    let u = &json["undecodable"][0];
    assert_eq!(u["len"], 7);
    assert_eq!(u["reason"], "no frame header");
    // the keys the CLI promises, and no others, on every packet
    let keys: Vec<&str> = p
        .as_object()
        .expect("object")
        .keys()
        .map(String::as_str)
        .collect();
    let mut want = vec![
        "bearing_deg",
        "bins",
        "head",
        "kind",
        "offset",
        "range_m",
        "status",
    ];
    want.sort_unstable();
    assert_eq!(keys, want);
}

#[test]
fn imagenex_capture_decodes_replies() {
    let r = ReturnData {
        kind: ReturnKind::Igx,
        head_id: 0x10,
        serial_status: 0x40,
        head_position: 300,
        clockwise: false,
        range_m: 20,
        profile_range: 0,
        echo: vec![5; 500],
    };
    let mut cap = r.encode().expect("encodes");
    cap.extend_from_slice(&r.encode().expect("encodes"));
    let report = decode_capture(Protocol::Imagenex881, &cap);
    assert!(report.undecodable.is_empty());
    let json = report_json(Protocol::Imagenex881, &report);
    assert_eq!(json["packets"][1]["kind"], "IGX");
    assert_eq!(json["packets"][1]["offset"], 513);
    assert_eq!(json["packets"][1]["bearing_deg"], -90.0);
    assert_eq!(json["packets"][1]["bins"], 500);
    assert_eq!("imagenex881".parse::<Protocol>(), Ok(Protocol::Imagenex881));
    assert!("sonar".parse::<Protocol>().is_err());
}
