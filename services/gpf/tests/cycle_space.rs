//! The fast projection in landmark coordinates (`project_cycle_space`) against the
//! general constrained solve of eq. 4.34-4.37 (`project`): the same map on random
//! networks, including disconnected ones and trees.

mod common;

use oberon_gpf::constraints::{form_loops, loop_rows, LoopRule};
use oberon_gpf::projection::{project, project_cycle_space, DEFAULT_RANK_TOL};
use proptest::prelude::*;

fn random_edges(seed: u64, n: u32, extra: usize, components: u32) -> Vec<(u32, u32)> {
    use rand::{Rng, SeedableRng};
    let mut rng = rand::rngs::StdRng::seed_from_u64(seed);
    // a spanning forest: landmark j joins an earlier landmark of its own component
    let comp = |x: u32| x % components;
    let mut e: Vec<(u32, u32)> = Vec::new();
    for j in components..n {
        let cands: Vec<u32> = (0..j).filter(|&a| comp(a) == comp(j)).collect();
        e.push((cands[rng.gen_range(0..cands.len())], j));
    }
    for _ in 0..extra {
        let a = rng.gen_range(0..n);
        let b = rng.gen_range(0..n);
        let (a, b) = (a.min(b), a.max(b));
        if a != b && comp(a) == comp(b) && !e.contains(&(a, b)) {
            e.push((a, b));
        }
    }
    e
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]
    #[test]
    fn landmark_coordinates_give_the_constrained_solve(
        seed in 0u64..10_000, n in 2u32..14, extra in 0usize..25, components in 1u32..3,
    ) {
        let edges = random_edges(seed, n.max(components + 1), extra, components);
        let (_, states) = common::relative_map(seed, n.max(components + 1) as usize, &edges);
        let (loops, counts) = form_loops(&states, LoopRule::CycleBasis);
        let rows = loop_rows(&loops);
        let mut counts = counts;
        counts.rows = rows.len();
        let a = project(states.clone(), &rows, counts.clone(), DEFAULT_RANK_TOL).expect("general");
        let b = project_cycle_space(states.clone(), &rows, counts).expect("fast");
        prop_assert_eq!(a.counts.rank, b.counts.rank);
        let scale = a.P_rc.amax().max(1e-12);
        for k in 0..states.len() {
            prop_assert!((a.p_rc[k] - b.p_rc[k]).norm() < 1e-7, "state {}: {} vs {}", k, a.p_rc[k], b.p_rc[k]);
        }
        prop_assert!((&a.P_rc - &b.P_rc).amax() < 1e-7 * scale, "P_rc differs by {}", (&a.P_rc - &b.P_rc).amax());
        prop_assert!(b.max_residual < 1e-9);
    }
}
