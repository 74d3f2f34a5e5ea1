//! The frame codec: encoding a 100 B message and reading frames back
//! (split + borrowed header decode), the work done per message on each hop.

use bytes::BytesMut;
use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use oberon_protocol::codec::Layout;
use oberon_protocol::frame::{encode_message_raw, split_frame};
use oberon_protocol::payloads::{Heading, LandmarkObs, SonarPing};
use oberon_protocol::{codec, Header, HeaderRef};

fn header(seq: u64) -> HeaderRef<'static> {
    HeaderRef {
        name: "HEADING",
        source: "sampler",
        dest: None,
        seq,
        stamp: 1_700_000_000_000_000_000,
        schema: 1,
    }
}

fn codec_bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("codec");
    group.throughput(Throughput::Elements(1000));
    let payload = vec![0u8; 100];
    let mut out = BytesMut::with_capacity(256 * 1024);
    group.bench_function("encode_1000x100B", |b| {
        b.iter(|| {
            out.clear();
            for i in 0..1000 {
                encode_message_raw(&mut out, &header(i), &payload).expect("encode");
            }
            out.len()
        })
    });
    let mut wire = BytesMut::new();
    for i in 0..1000 {
        encode_message_raw(&mut wire, &header(i), &payload).expect("encode");
    }
    let wire = wire.freeze();
    group.bench_function("split_and_decode_header_1000x100B", |b| {
        b.iter(|| {
            let mut buf = BytesMut::from(&wire[..]);
            let mut n = 0u64;
            while let Ok(Some(frame)) = split_frame(&mut buf, 1 << 24) {
                n += frame.header().map(|h| h.seq).unwrap_or(0);
            }
            n
        })
    });
    let heading = codec::encode_to_vec(
        &Heading {
            heading: 1.0,
            sigma: 0.1,
        },
        "p",
    )
    .expect("enc");
    group.bench_function("decode_heading_payload_x1000", |b| {
        b.iter(|| {
            let mut sum = 0.0;
            for _ in 0..1000 {
                let h: Heading = codec::decode_exact(&heading, "p").expect("dec");
                sum += h.heading;
            }
            sum
        })
    });
    group.finish();
}

/// What protocol 2's fixed-int layout costs against protocol 1's varint
/// layout: bytes per message (printed once) and encode + decode time.
fn layout_bench(c: &mut Criterion) {
    let obs = LandmarkObs {
        range: 4.5,
        bearing: -0.25,
        sigma_range: 0.1,
        sigma_bearing: 0.02,
        heading: 1.0,
        sigma_heading: 0.01,
        label: Some(3),
        stamp: 1_797_449_192_817_106_713,
    };
    let ping = SonarPing {
        bearing: 0.3,
        max_range: 30.0,
        bins: (0..400).map(|i| (i % 200) as u8).collect(),
    };
    let head = header(123_456);
    let mut group = c.benchmark_group("layout");
    group.throughput(Throughput::Elements(1));
    for layout in [Layout::Varint, Layout::Fixint] {
        let tag = match layout {
            Layout::Varint => "v1_varint",
            Layout::Fixint => "v2_fixint",
        };
        let sizes = [
            (
                "header",
                codec::encode_to_vec_in(layout, &head, "h")
                    .expect("enc")
                    .len(),
            ),
            (
                "LandmarkObs",
                codec::encode_to_vec_in(layout, &obs, "p")
                    .expect("enc")
                    .len(),
            ),
            (
                "SonarPing400",
                codec::encode_to_vec_in(layout, &ping, "p")
                    .expect("enc")
                    .len(),
            ),
        ];
        println!("bytes {tag}: {sizes:?}");
        group.bench_function(format!("{tag}/header+LandmarkObs"), |b| {
            b.iter(|| {
                let h = codec::encode_to_vec_in(layout, &head, "h").expect("enc");
                let p = codec::encode_to_vec_in(layout, &obs, "p").expect("enc");
                let back: Header = codec::decode_exact_in(layout, &h, "h").expect("dec");
                let o: LandmarkObs = codec::decode_exact_in(layout, &p, "p").expect("dec");
                back.seq as f64 + o.range
            })
        });
        group.bench_function(format!("{tag}/SonarPing400"), |b| {
            b.iter(|| {
                let p = codec::encode_to_vec_in(layout, &ping, "p").expect("enc");
                let back: SonarPing = codec::decode_exact_in(layout, &p, "p").expect("dec");
                back.bins.len()
            })
        });
    }
    group.finish();
}

criterion_group!(benches, codec_bench, layout_bench);
criterion_main!(benches);
