//! The frame codec: encoding a 100 B message and reading frames back
//! (split + borrowed header decode), the work done per message on each hop.

use bytes::BytesMut;
use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use oberon_protocol::frame::{encode_message_raw, split_frame};
use oberon_protocol::payloads::Heading;
use oberon_protocol::{codec, HeaderRef};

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

criterion_group!(benches, codec_bench);
criterion_main!(benches);
