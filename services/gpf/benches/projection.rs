//! Projection time (eq. 4.34-4.36) against sub-map size, three ways:
//! - `projection_cycle_basis`: what the GPF runs (`project_submap` with the cycle
//!   basis: the equivalent solve in landmark coordinates);
//! - `projection_cycle_basis_constraint_solve`: the same rows through the general
//!   constrained solve with `C P_r C^T` (used when there are external constraints);
//! - `projection_triangles`: the thesis's rule, every 3-loop, through the general solve
//!   with its rank-revealing factorisation.
//!
//! The map network is a band: landmark k has relative states to k+1, k+2 and k+3
//! (each landmark seen with its near neighbours), so n landmarks give 3n - 6 states,
//! 3n - 9 triangles (linearly dependent) and 2n - 5 independent loops.
//! Run: `cargo bench -p oberon-gpf --bench projection`.

use criterion::{black_box, criterion_group, criterion_main, BenchmarkId, Criterion};
use nalgebra::{Matrix2, Vector2};
use oberon_gpf::constraints::{form_loops, loop_rows};
use oberon_gpf::projection::{project, project_submap, DEFAULT_RANK_TOL};
use oberon_gpf::{AcrmObservation, LoopRule, Rmf};

fn band(n: u32) -> Rmf {
    let p = |k: u32| Vector2::new(f64::from(k), (f64::from(k) * 0.9).sin() * 3.0);
    let mut rmf = Rmf::new();
    for k in 0..n {
        for d in 1..=3 {
            if k + d < n {
                // a slightly inconsistent observation, so that the loops do not close
                let noise = Vector2::new(0.01 * f64::from(k % 5), -0.01 * f64::from(d));
                let z = AcrmObservation {
                    i: k,
                    j: k + d,
                    z_r: p(k + d) - p(k) + noise,
                    R_r: Matrix2::new(0.04, 0.005, 0.005, 0.05),
                    t: 0.0,
                };
                if let Err(e) = rmf.update(&z) {
                    panic!("{e}");
                }
            }
        }
    }
    rmf
}

fn projection(c: &mut Criterion) {
    for (name, rule) in [
        ("projection_cycle_basis", LoopRule::CycleBasis),
        ("projection_triangles", LoopRule::Triangles),
    ] {
        let mut g = c.benchmark_group(name);
        for n in [10u32, 25, 50, 100, 200] {
            let rmf = band(n);
            g.bench_with_input(BenchmarkId::from_parameter(n), &n, |b, _| {
                b.iter(|| {
                    black_box(
                        project_submap(black_box(&rmf), None, rule, &[], DEFAULT_RANK_TOL).is_ok(),
                    )
                })
            });
        }
        g.finish();
    }
    let mut g = c.benchmark_group("projection_cycle_basis_constraint_solve");
    for n in [10u32, 25, 50, 100, 200] {
        let rmf = band(n);
        let states = rmf.states().to_vec();
        let (loops, counts) = form_loops(&states, LoopRule::CycleBasis);
        let rows = loop_rows(&loops);
        g.bench_with_input(BenchmarkId::from_parameter(n), &n, |b, _| {
            b.iter(|| {
                black_box(
                    project(
                        states.clone(),
                        black_box(&rows),
                        counts.clone(),
                        DEFAULT_RANK_TOL,
                    )
                    .is_ok(),
                )
            })
        });
    }
    g.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10).warm_up_time(std::time::Duration::from_millis(500)).measurement_time(std::time::Duration::from_secs(2));
    targets = projection
}
criterion_main!(benches);
