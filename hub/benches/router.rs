//! The router's per-frame path: header decode, checks, table lookup and
//! queue pushes, for 1 and 8 receivers.

use criterion::{criterion_group, criterion_main, BatchSize, Criterion, Throughput};
use oberon_hub::harness::RouterHarness;
use oberon_protocol::frame::message_frame;
use oberon_protocol::HeaderRef;

fn frames(n: usize) -> Vec<oberon_protocol::Frame> {
    let payload = [0u8; 100];
    (0..n)
        .map(|i| {
            let h = HeaderRef {
                name: "BENCH_DATA",
                source: "flood",
                dest: None,
                seq: i as u64,
                stamp: 0,
                schema: 1,
            };
            message_frame(&h, &payload[..]).expect("encode")
        })
        .collect()
}

fn route(c: &mut Criterion) {
    const BATCH: usize = 1000;
    let mut group = c.benchmark_group("router");
    for receivers in [1usize, 8] {
        group.throughput(Throughput::Elements((BATCH * receivers) as u64));
        let mut harness = RouterHarness::new("flood", receivers, "BENCH_*");
        group.bench_function(format!("broadcast_100B_to_{receivers}"), |b| {
            b.iter_batched(
                || frames(BATCH),
                |batch| {
                    harness.route(batch);
                    harness.drain()
                },
                BatchSize::SmallInput,
            )
        });
    }
    group.finish();
}

criterion_group!(benches, route);
criterion_main!(benches);
