//! Processing throughput: one full 360 degree scan of the pool trial (400
//! pings of 400 bins) through the principal-return and landmark stages, on
//! one core. The real head sends tens of pings per second.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use oberon_sonar::{
    synth::synth_ping_vec, Ping, Pose, ScanConfig, SonarConfig, SonarProcessor, SplitMix64, Target,
    World,
};

fn pool() -> World {
    let ring = [
        (20.0, 10.0),
        (22.5, 15.0),
        (27.5, 15.0),
        (30.0, 10.0),
        (27.5, 5.0),
        (22.5, 5.0),
    ];
    World {
        width: 50.0,
        height: 20.0,
        targets: ring
            .iter()
            .enumerate()
            .map(|(i, &(x, y))| Target {
                id: i as u32 + 1,
                x,
                y,
            })
            .collect(),
    }
}

fn processing(c: &mut Criterion) {
    let cfg = SonarConfig::default();
    let scan = ScanConfig::default();
    let world = pool();
    let pose = Pose {
        x: 12.0,
        y: 8.0,
        psi: 0.3,
    };
    let mut rng = SplitMix64::new(7);
    let steps = (360.0 / scan.step_deg).round() as usize;
    let pings: Vec<(f64, Vec<u8>)> = (0..steps)
        .map(|i| {
            let bearing = (i as f64 * scan.step_deg).to_radians();
            let bins = synth_ping_vec(
                &world,
                &pose,
                bearing,
                scan.max_range_m,
                scan.bins,
                &cfg.synth,
                &mut rng,
            );
            (bearing, bins)
        })
        .collect();
    let mut group = c.benchmark_group("sonar");
    group.throughput(Throughput::Elements(pings.len() as u64));
    group.bench_function("process_one_scan_400x400_bins", |b| {
        let mut processor = SonarProcessor::new(&cfg.processing).expect("valid config");
        b.iter(|| {
            let mut landmarks = 0usize;
            for (i, (bearing, bins)) in pings.iter().enumerate() {
                let ping = Ping {
                    stamp_ns: i as u64 * 7_500_000,
                    bearing: *bearing,
                    max_range_m: scan.max_range_m,
                    bins,
                    heading: pose.psi,
                    heading_sigma: 0.01,
                };
                processor.process(&ping, |_| landmarks += 1);
            }
            landmarks
        })
    });
    group.finish();
}

criterion_group!(benches, processing);
criterion_main!(benches);
