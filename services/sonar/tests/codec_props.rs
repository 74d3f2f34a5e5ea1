//! Codec properties: encode/decode round trips, no panic on hostile bytes,
//! resynchronisation after garbage, chunking independence.

use oberon_sonar::decoder::{decode_all, Decoder, Framer, Item};
use oberon_sonar::imagenex::{self, Imagenex881Framer, ReturnData, ReturnKind, SwitchData};
use oberon_sonar::seanet::{self, Alive, Body, HeadData, Message, SeaNetFramer};
use oberon_sonar::FrameError;
use proptest::prelude::*;

fn head_data() -> impl Strategy<Value = HeadData> {
    (
        (
            any::<u16>(),
            any::<u8>(),
            any::<u8>(),
            any::<u8>(),
            any::<u16>(),
            any::<u16>(),
        ),
        (
            any::<u32>(),
            any::<u8>(),
            any::<u16>(),
            any::<u8>(),
            any::<u8>(),
            any::<u16>(),
        ),
        (
            any::<u16>(),
            any::<u16>(),
            any::<u16>(),
            any::<u8>(),
            0u16..6400,
        ),
        prop::collection::vec(any::<u8>(), 0..600),
    )
        .prop_map(|(a, b, c, data)| HeadData {
            total_bytes: a.0,
            device_type: a.1,
            head_status: a.2,
            sweep_code: a.3,
            hd_ctrl: a.4,
            range_scale: a.5,
            txn: b.0,
            gain: b.1,
            slope: b.2,
            ad_span: b.3,
            ad_low: b.4,
            heading_offset: b.5,
            ad_interval: c.0,
            left_limit: c.1,
            right_limit: c.2,
            steps: c.3,
            bearing: c.4,
            data,
        })
}

fn body() -> impl Strategy<Value = Body> {
    prop_oneof![
        head_data().prop_map(Body::HeadData),
        (any::<u8>(), any::<u32>(), any::<u16>(), any::<u8>()).prop_map(
            |(r, t, m, h)| Body::Alive(Alive {
                reserved: r,
                head_time_ms: t,
                motor_position: m,
                head_info: h,
            })
        ),
        (
            any::<u8>().prop_filter("ids with their own body type", |i| *i
                != seanet::id::HEAD_DATA
                && *i != seanet::id::ALIVE),
            prop::collection::vec(any::<u8>(), 0..64)
        )
            .prop_map(|(id, bytes)| Body::Other { id, bytes }),
    ]
}

fn message() -> impl Strategy<Value = Message> {
    (
        any::<u8>(),
        any::<u8>(),
        any::<u8>(),
        any::<u8>(),
        any::<u8>(),
        body(),
    )
        .prop_map(|(tx, rx, count, seq, node, body)| Message {
            tx_node: tx,
            rx_node: rx,
            count,
            seq,
            node,
            body,
        })
}

fn switch_data() -> impl Strategy<Value = SwitchData> {
    (
        (
            prop::sample::select(imagenex::RANGES_M.to_vec()),
            0u8..0x80,
            any::<bool>(),
            any::<bool>(),
            any::<bool>(),
        ),
        (
            0u8..=40,
            0u8..=3,
            any::<u8>(),
            0u8..=120,
            0u8..=120,
            0u8..=8,
        ),
        (
            1u8..=255,
            0u8..=250,
            0u8..0x80,
            prop::sample::select(vec![25u8, 50]),
            prop::sample::select(vec![4u8, 8]),
        ),
        (any::<bool>(), 0u8..=253, 0u8..=200),
    )
        .prop_map(|(a, b, c, d)| SwitchData {
            range_m: a.0,
            head_id: a.1,
            reverse: a.2,
            hold: a.3,
            master: a.4,
            start_gain_db: b.0,
            logf: b.1,
            absorption: b.2,
            train_angle: b.3,
            sector_width: b.4,
            step_size: b.5,
            pulse_length: c.0,
            profile_min_range: c.1,
            calibrate: c.2,
            data_points: c.3,
            data_bits: c.4,
            profile: d.0,
            switch_delay: d.1,
            frequency: d.2,
        })
}

fn return_data() -> impl Strategy<Value = ReturnData> {
    (
        prop::sample::select(vec![ReturnKind::Imx, ReturnKind::Igx, ReturnKind::Ipx]),
        (
            any::<u8>(),
            any::<u8>(),
            0u16..=imagenex::HEAD_POSITION_MAX,
            any::<bool>(),
            any::<u8>(),
        ),
        0u16..=imagenex::U14_MAX,
        prop::collection::vec(any::<u8>(), 0..600),
    )
        .prop_map(|(kind, h, profile_range, echo)| ReturnData {
            kind,
            head_id: h.0,
            serial_status: h.1,
            head_position: h.2,
            clockwise: h.3,
            range_m: h.4,
            profile_range,
            echo,
        })
}

/// Decode in chunks of the given sizes (cycled), as a serial port would deliver.
fn decode_chunked<F: Framer>(framer: F, bytes: &[u8], chunks: &[usize]) -> Vec<Item<F::Frame>> {
    let mut dec = Decoder::new(framer);
    let mut out = Vec::new();
    let mut rest = bytes;
    let mut sizes = chunks.iter().cycle();
    while !rest.is_empty() {
        let n = sizes.next().copied().unwrap_or(1).clamp(1, rest.len());
        dec.push(&rest[..n]);
        rest = &rest[n..];
        while let Some(i) = dec.next_item() {
            out.push(i);
        }
    }
    dec.finish();
    while let Some(i) = dec.next_item() {
        out.push(i);
    }
    out
}

/// Every byte is either in a frame or in an undecodable stretch, in order.
fn assert_covers<F>(items: &[Item<F>], len: usize) {
    let mut at = 0u64;
    for i in items {
        let (o, l) = match i {
            Item::Frame { offset, len, .. } => (*offset, *len),
            Item::Undecodable(u) => (u.offset, u.len),
        };
        assert_eq!(o, at, "gap or overlap in {:?}", (o, l));
        at += l as u64;
    }
    assert_eq!(at, len as u64);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn seanet_round_trip(m in message()) {
        let bytes = m.encode().expect("encodes");
        prop_assert_eq!(Message::decode(&bytes), Ok(m));
    }

    #[test]
    fn switch_data_round_trip(s in switch_data()) {
        let bytes = s.encode().expect("valid fields encode");
        prop_assert_eq!(SwitchData::decode(&bytes), Ok(s));
    }

    #[test]
    fn imagenex_return_round_trip(r in return_data()) {
        let bytes = r.encode().expect("encodes");
        prop_assert_eq!(ReturnData::decode(&bytes), Ok(r));
    }

    #[test]
    fn random_bytes_never_panic(bytes in prop::collection::vec(any::<u8>(), 0..4096),
                                chunks in prop::collection::vec(1usize..300, 1..8)) {
        let a = decode_chunked(SeaNetFramer::default(), &bytes, &chunks);
        assert_covers(&a, bytes.len());
        let b = decode_chunked(Imagenex881Framer::default(), &bytes, &chunks);
        assert_covers(&b, bytes.len());
    }

    #[test]
    fn headers_with_random_tails_never_panic(tail in prop::collection::vec(any::<u8>(), 0..700), which in 0u8..4) {
        let mut bytes = match which {
            0 => b"@".to_vec(),
            1 => b"IMX".to_vec(),
            2 => vec![0xFE, 0x44],
            _ => b"@002B".to_vec(),
        };
        bytes.extend_from_slice(&tail);
        assert_covers(&decode_all(SeaNetFramer::default(), &bytes), bytes.len());
        assert_covers(&decode_all(Imagenex881Framer::default(), &bytes), bytes.len());
    }

    /// Garbage without sync bytes between packets: every packet comes back
    /// at its offset, the garbage is reported exactly, however it is chunked.
    #[test]
    fn seanet_resynchronises_after_garbage(
        msgs in prop::collection::vec((message(), prop::collection::vec(any::<u8>().prop_filter("no sync", |b| *b != b'@'), 0..40)), 1..6),
        chunks in prop::collection::vec(1usize..200, 1..5),
    ) {
        let mut stream = Vec::new();
        let mut expect = Vec::new();
        for (m, junk) in &msgs {
            stream.extend_from_slice(junk);
            expect.push((stream.len() as u64, junk.len(), m.clone()));
            stream.extend_from_slice(&m.encode().expect("encodes"));
        }
        let items = decode_chunked(SeaNetFramer::default(), &stream, &chunks);
        assert_covers(&items, stream.len());
        let frames: Vec<(u64, Message)> = items.iter().filter_map(|i| match i {
            Item::Frame { offset, frame, .. } => Some((*offset, frame.clone())),
            _ => None,
        }).collect();
        let want: Vec<(u64, Message)> = expect.iter().map(|(o, _, m)| (*o, m.clone())).collect();
        prop_assert_eq!(frames, want);
        let junk_items = items.iter().filter(|i| matches!(i, Item::Undecodable(_))).count();
        prop_assert_eq!(junk_items, expect.iter().filter(|e| e.1 > 0).count());
    }

    #[test]
    fn imagenex_resynchronises_after_garbage(
        frames in prop::collection::vec((return_data(), prop::collection::vec(any::<u8>().prop_filter("no sync", |b| *b != b'I' && *b != 0xFE), 0..40)), 1..6),
    ) {
        let mut stream = Vec::new();
        let mut offsets = Vec::new();
        for (r, junk) in &frames {
            stream.extend_from_slice(junk);
            offsets.push(stream.len() as u64);
            stream.extend_from_slice(&r.encode().expect("encodes"));
        }
        let items = decode_all(Imagenex881Framer::default(), &stream);
        assert_covers(&items, stream.len());
        let got: Vec<u64> = items.iter().filter_map(|i| match i {
            Item::Frame { offset, .. } => Some(*offset),
            _ => None,
        }).collect();
        prop_assert_eq!(got, offsets);
    }
}

fn head_data_packet(bearing: u16, bins: &[u8]) -> Vec<u8> {
    let m = Message::new(
        2,
        255,
        2,
        Body::HeadData(HeadData::from_ping(bearing, 16, 20.0, bins)),
    );
    m.encode().expect("encodes")
}

#[test]
fn truncated_and_corrupted_packets_are_skipped_and_reported() {
    let a = head_data_packet(100, &[1; 50]);
    let b = head_data_packet(116, &[2; 50]);
    let c = head_data_packet(132, &[3; 50]);
    let mut stream = Vec::new();
    stream.extend_from_slice(&a[..30]); // truncated by a reconnect
    let b_at = stream.len() as u64;
    stream.extend_from_slice(&b);
    let bad_at = stream.len() as u64;
    let mut bad = c.clone();
    bad[3] = b'F'; // hex length no longer matches the binary length
    stream.extend_from_slice(&bad);
    stream.extend_from_slice(b"\r\nnoise@@@");
    let c_at = stream.len() as u64;
    stream.extend_from_slice(&c);

    let items = decode_all(SeaNetFramer::default(), &stream);
    assert_covers(&items, stream.len());
    let summary: Vec<(bool, u64)> = items
        .iter()
        .map(|i| match i {
            Item::Frame { offset, .. } => (true, *offset),
            Item::Undecodable(u) => (false, u.offset),
        })
        .collect();
    assert_eq!(
        summary,
        vec![(false, 0), (true, b_at), (false, bad_at), (true, c_at)]
    );
    let Item::Undecodable(u) = &items[2] else {
        panic!("expected undecodable")
    };
    assert!(
        matches!(u.reason, FrameError::LengthMismatch { .. }),
        "{u:?}"
    );
    assert_eq!(u.len as u64, c_at - bad_at);
}
