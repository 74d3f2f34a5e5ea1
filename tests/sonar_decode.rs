//! `oberon sonar decode` on a raw SeaNet capture with garbage inside.

use std::process::Command;

use oberon_sonar::seanet::{Body, HeadData, Message};

#[test]
fn decode_reports_packets_and_skips_garbage_with_its_offset() {
    let bins: Vec<u8> = (0..200).map(|i| (i % 251) as u8).collect();
    // Bearing 1600 of 6400 sixteenths of a gradian = 90 degrees.
    let ping = Message::new(
        2,
        255,
        2,
        Body::HeadData(HeadData::from_ping(1600, 16, 20.0, &bins)),
    );
    let mut capture = ping.encode().expect("encode");
    let garbage_at = capture.len();
    capture.extend_from_slice(b"\x00\xffnot a packet\x13\x37");
    let second_at = capture.len();
    capture.extend(ping.encode().expect("encode"));
    let dir = std::env::temp_dir().join(format!("oberon-sonar-decode-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    let file = dir.join("capture.bin");
    std::fs::write(&file, &capture).expect("write");

    let out = Command::new(env!("CARGO_BIN_EXE_oberon"))
        .args([
            "sonar",
            "decode",
            file.to_str().expect("utf8"),
            "--protocol",
            "seanet",
            "--json",
        ])
        .output()
        .expect("run");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let doc: serde_json::Value = serde_json::from_slice(&out.stdout).expect("one JSON document");
    let packets = doc["packets"].as_array().expect("packets");
    assert_eq!(packets.len(), 2);
    for p in packets {
        for key in ["kind", "head", "status", "bearing_deg", "range_m", "bins"] {
            assert!(p.get(key).is_some(), "missing {key} in {p}");
        }
        assert_eq!(p["kind"], "mtHeadData");
        assert_eq!(p["bins"], 200);
        assert!((p["bearing_deg"].as_f64().expect("bearing") - 90.0).abs() < 1e-9);
        assert!((p["range_m"].as_f64().expect("range") - 20.0).abs() < 1e-9);
    }
    assert_eq!(packets[1]["offset"], second_at);
    let junk = doc["undecodable"].as_array().expect("undecodable");
    assert_eq!(junk.len(), 1);
    assert_eq!(junk[0]["offset"], garbage_at);

    let text = Command::new(env!("CARGO_BIN_EXE_oberon"))
        .args([
            "sonar",
            "decode",
            file.to_str().expect("utf8"),
            "--protocol",
            "seanet",
        ])
        .output()
        .expect("run");
    let text = String::from_utf8_lossy(&text.stdout);
    assert!(
        text.contains("mtHeadData") && text.contains("undecodable"),
        "{text}"
    );
    let bad = Command::new(env!("CARGO_BIN_EXE_oberon"))
        .args([
            "sonar",
            "decode",
            file.to_str().expect("utf8"),
            "--protocol",
            "nmea",
        ])
        .output()
        .expect("run");
    assert!(!bad.status.success());
    let _ = std::fs::remove_dir_all(&dir);
}
