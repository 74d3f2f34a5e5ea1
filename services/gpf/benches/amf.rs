//! AMF (EKF-SLAM) update time against the number of landmarks: O(n^2) per update
//! (thesis 2.8). Run: `cargo bench -p oberon-gpf --bench amf`.

use criterion::{black_box, criterion_group, criterion_main, BenchmarkId, Criterion};
use oberon_gpf::{Amf, AmfConfig, VlmObservation};

fn obs_of(x: f64, y: f64) -> VlmObservation {
    VlmObservation {
        t: 0.0,
        range: x.hypot(y),
        bearing: y.atan2(x),
        sigma_range: 0.1,
        sigma_bearing: 0.02,
        heading: 0.0,
        sigma_heading: 0.01,
        heading_stamp: 0.0,
        label: None,
    }
}

/// Landmarks on a spiral around the vehicle at the origin.
fn position(k: u32) -> (f64, f64) {
    let a = f64::from(k) * 0.7;
    let r = 2.0 + f64::from(k) * 0.05;
    (r * a.cos(), r * a.sin())
}

fn amf_update(c: &mut Criterion) {
    let mut g = c.benchmark_group("amf_update");
    for n in [10u32, 30, 100, 300, 1000] {
        let mut amf = match Amf::new(AmfConfig::default()) {
            Ok(a) => a,
            Err(e) => panic!("{e}"),
        };
        for k in 0..n {
            let (x, y) = position(k);
            if let Err(e) = amf.add_landmark(k, &obs_of(x, y)) {
                panic!("{e}");
            }
        }
        let mut k = 0u32;
        g.bench_with_input(BenchmarkId::from_parameter(n), &n, |b, &n| {
            b.iter(|| {
                k = (k + 7) % n;
                let (x, y) = position(k);
                black_box(amf.update(k, black_box(&obs_of(x + 0.01, y))).is_ok())
            })
        });
    }
    g.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20).warm_up_time(std::time::Duration::from_millis(500)).measurement_time(std::time::Duration::from_secs(2));
    targets = amf_update
}
criterion_main!(benches);
