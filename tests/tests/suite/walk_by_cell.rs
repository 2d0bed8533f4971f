//! The walk by cell (`set pair_loops cells`, `slidewave_core::walk`) against the pair lists:
//! step by step, the momentum pass's accelerations by both, in 2D and 3D, f32 and f64, with
//! and without a periodic seam. The two add the same terms in another order, so they agree to
//! the rounding of the sums, not to the bit.
//!
//! The bound: each acceleration is a sum of about 25 (2D) or 100 (3D) pair terms of up to
//! about a hundred times the sum itself (the pressure terms of a particle deep in still water
//! nearly cancel to g), so a reordered sum may move by about n u 100 |a_max|, with u the unit
//! roundoff: 100 n u is 3e-3 (f32, 3D) and 2e-12 (f64, 3D). Across a periodic seam the walk
//! takes x_ab as (x_a - shift) - x_b where the list takes (x_a - x_b) - shift, which rounds
//! at the scale of the coordinates, |x| / dp = 60 times a pair's own. The tests take 5e-3
//! and 1e-11 of the step's largest acceleration. Measured (largest over the steps): 2D 6e-15
//! / 3e-6 (f64 / f32), 1.8e-12 / 8.4e-4 across the seam; 3D 4e-15 / 1.5e-6, 5.4e-13 /
//! 3.1e-4.
//! On a CPU without AVX-512 the walk does not run, and the test checks only that.

use super::verlet_lists::tank;
use slidewave_core::scene::PairLoops;
use slidewave_core::walk::vector_units;
use slidewave_core::{Real, Simulation, build};

fn walk_matches_the_lists<T: Real, const D: usize>(periodic: bool, steps: u64, tol: f64) {
    let mut scene = tank(D, periodic);
    scene.numerics.pair_loops = PairLoops::Cells;
    let mut sim: Simulation<T, D> = build(&scene).expect("builds");
    if periodic {
        for v in &mut sim.fluid.vel {
            v[0] = T::of(2.0);
        }
    }
    // So that the first step gathers, and numbers the fluid in the walk's order.
    sim.forget_candidates();
    let (mut walked, mut worst) = (0u64, 0.0f64);
    for _ in 0..steps {
        sim.step(f64::INFINITY).expect("healthy");
        let Some((walk, list)) = sim.momentum_by_walk_and_list() else {
            continue;
        };
        walked += 1;
        let scale = list.iter().map(|a| a.norm().to_f64()).fold(0.0, f64::max);
        let gap = walk
            .iter()
            .zip(&list)
            .map(|(w, l)| (w - l).norm().to_f64())
            .fold(0.0, f64::max);
        worst = worst.max(gap / scale);
        assert!(
            gap <= tol * scale,
            "step {}: walk and list differ by {gap:.3e} m/s2 of {scale:.3e}",
            sim.steps
        );
    }
    eprintln!(
        "{D}D {} periodic {periodic}: the walk ran at {walked} of {steps} steps, largest gap {worst:.2e} of the largest acceleration",
        T::NAME
    );
    if vector_units() {
        // The first steps after the build read the lists, until a gather numbers the fluid.
        assert!(
            walked * 2 >= steps,
            "the walk ran at {walked} of {steps} steps"
        );
    } else {
        eprintln!("this CPU has no AVX-512: the walk does not run, and the lists were used");
        assert_eq!(walked, 0);
    }
}

#[test]
fn the_walk_gives_the_lists_accelerations_2d() {
    walk_matches_the_lists::<f64, 2>(false, 150, 1e-11);
    walk_matches_the_lists::<f32, 2>(false, 150, 5e-3);
    walk_matches_the_lists::<f64, 2>(true, 150, 1e-11);
    walk_matches_the_lists::<f32, 2>(true, 150, 5e-3);
}

#[test]
fn the_walk_gives_the_lists_accelerations_3d() {
    walk_matches_the_lists::<f64, 3>(false, 40, 1e-11);
    walk_matches_the_lists::<f32, 3>(false, 40, 5e-3);
    walk_matches_the_lists::<f64, 3>(true, 40, 1e-11);
    walk_matches_the_lists::<f32, 3>(true, 40, 5e-3);
}
