//! RMF update time against map size (thesis 4.2: O(1) per update, storage linear in
//! the number of states). Run: `cargo bench -p oberon-gpf --bench rmf`.

use criterion::{black_box, criterion_group, criterion_main, BenchmarkId, Criterion};
use nalgebra::{Matrix2, Vector2};
use oberon_gpf::{AcrmObservation, Rmf};

/// A chain of `n` states p_r(k, k+1).
fn chain(n: u32) -> Rmf {
    let mut rmf = Rmf::new();
    for k in 0..n {
        let z = AcrmObservation {
            i: k,
            j: k + 1,
            z_r: Vector2::new(1.0, 0.5),
            R_r: Matrix2::new(0.04, 0.01, 0.01, 0.05),
            t: 0.0,
        };
        if rmf.update(&z).is_err() {
            panic!("building the map failed");
        }
    }
    rmf
}

fn rmf_update(c: &mut Criterion) {
    let mut g = c.benchmark_group("rmf_update");
    for n in [10u32, 100, 1_000, 10_000, 100_000] {
        let mut rmf = chain(n);
        let mut k = 0u32;
        g.bench_with_input(BenchmarkId::from_parameter(n), &n, |b, &n| {
            b.iter(|| {
                // an update of an existing state, spread over the map
                k = (k.wrapping_mul(2_654_435_761).wrapping_add(1)) % n;
                let z = AcrmObservation {
                    i: k,
                    j: k + 1,
                    z_r: Vector2::new(1.01, 0.49),
                    R_r: Matrix2::new(0.04, 0.01, 0.01, 0.05),
                    t: 1.0,
                };
                black_box(rmf.update(black_box(&z)).is_ok())
            })
        });
    }
    g.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(30).warm_up_time(std::time::Duration::from_millis(500)).measurement_time(std::time::Duration::from_secs(2));
    targets = rmf_update
}
criterion_main!(benches);
