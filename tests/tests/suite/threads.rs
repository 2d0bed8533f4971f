//! Results are bitwise identical for 1 and 2 threads (gather loops, fixed neighbour order).

use slidewave_cases::{benchmark_dam_break, dam_break_3d};
use slidewave_core::{Real, Scene, Simulation, build};
use slidewave_tests::assert_bitwise_equal;

fn steps<T: Real, const D: usize>(scene: &Scene, threads: usize, n: u64) -> Simulation<T, D> {
    let mut sim = build::<T, D>(scene).expect("builds");
    // Step by hand in a pool of the given size (the runner does the same per step).
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("pool");
    pool.install(|| {
        for _ in 0..n {
            sim.step(f64::INFINITY).expect("healthy");
        }
    });
    sim
}

fn identical<T: Real, const D: usize>(scene: &Scene) {
    let a = steps::<T, D>(scene, 1, 200);
    let b = steps::<T, D>(scene, 2, 200);
    assert_eq!(a.steps, 200);
    assert!(
        a.fluid.len() > 2 * 256,
        "enough particles to split the work"
    );
    assert_bitwise_equal(&a, &b);
}

#[test]
fn one_and_two_threads_are_bitwise_identical_2d() {
    let scene = benchmark_dam_break(0.02);
    identical::<f64, 2>(&scene);
    identical::<f32, 2>(&scene);
}

#[test]
fn one_and_two_threads_are_bitwise_identical_3d() {
    let scene = dam_break_3d(0.04, 1.0);
    identical::<f64, 3>(&scene);
    identical::<f32, 3>(&scene);
}

#[test]
fn one_and_two_threads_are_bitwise_identical_with_the_walk_by_cell() {
    let mut scene = benchmark_dam_break(0.02);
    scene.numerics.pair_loops = slidewave_core::scene::PairLoops::Cells;
    identical::<f64, 2>(&scene);
    identical::<f32, 2>(&scene);
}
