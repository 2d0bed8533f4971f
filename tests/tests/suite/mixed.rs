//! Mixed precision (`Simulation::keep_positions_in_f64`): f32 sums over pairs, positions
//! kept in f64.
//!
//! The exact check: a uniform stream in a box periodic on both axes, no gravity, far from the
//! origin (x near 100 m, where an f32 coordinate has a spacing of 7.6e-6 m against a step
//! u dt of about 6e-5 m). Every pair term vanishes (equal velocities, equal densities, zero
//! pressure), so each particle must travel x0 + u t exactly, and the only error is how a
//! precision adds up the steps. Also: the state is bitwise the same for one and two threads,
//! and a checkpoint of a mixed run restores its f64 positions.

use slidewave_core::checkpoint::{self, RunPosition, fingerprint};
use slidewave_core::scene::{Aabb, RegionShape};
use slidewave_core::{Real, Scene, Simulation, build};
use slidewave_tests::{advance, assert_bitwise_equal, load_scenario};

const ORIGIN: f64 = 100.0;
const SIZE: f64 = 0.1;

fn stream() -> Scene {
    let mut scene = slidewave_cases::hydrostatic_tank(2, 0.005, SIZE, SIZE, 0.2);
    scene.name = "uniform-stream".into();
    scene.domain = Aabb::new(&[ORIGIN, 0.0], &[ORIGIN + SIZE, SIZE]);
    scene.periodic = vec![true, true];
    scene.gravity = vec![0.0, 0.0];
    scene.walls.clear();
    scene.regions[0].shape = RegionShape::BelowLevel(SIZE);
    scene.numerics.max_speed = Some(1.0);
    scene
}

/// The largest distance (m) of a particle from x0 + u t, taken across the period; with
/// `hi`, of the f64 positions.
fn stream_error<T: Real>(mixed: bool) -> (f64, f64, u64) {
    let scene = stream();
    let mut sim = build::<T, 2>(&scene).expect("builds");
    assert!(
        !sim.plan.shifting,
        "a filled periodic box has no free surface"
    );
    if mixed {
        sim.keep_positions_in_f64();
    }
    let u = [T::of(0.37), T::of(0.11)];
    for v in sim.fluid.vel.iter_mut() {
        v[0] = u[0];
        v[1] = u[1];
    }
    let start: Vec<(u32, [f64; 2])> = sim
        .fluid
        .id
        .iter()
        .zip(&sim.fluid.pos)
        .map(|(&i, x)| (i, [x[0].to_f64(), x[1].to_f64()]))
        .collect();
    let rep = advance(&mut sim, 0.2, 2);
    let away = |sim: &Simulation<T, 2>, k: usize, x: [f64; 2]| -> f64 {
        let i = sim.fluid.id[k];
        let x0 = start.iter().find(|s| s.0 == i).expect("same particles").1;
        (0..2)
            .map(|d| {
                let moved = x0[d] + u[d].to_f64() * sim.time;
                let e = (x[d] - moved).rem_euclid(SIZE);
                e.min(SIZE - e)
            })
            .fold(0.0, f64::max)
    };
    let lo = (0..sim.fluid.len())
        .map(|k| {
            let x = sim.fluid.pos[k];
            away(&sim, k, [x[0].to_f64(), x[1].to_f64()])
        })
        .fold(0.0, f64::max);
    let hi = match &sim.fluid.pos_hi {
        Some(h) => (0..sim.fluid.len())
            .map(|k| away(&sim, k, [h[k][0], h[k][1]]))
            .fold(0.0, f64::max),
        None => lo,
    };
    assert!(
        sim.fluid.vel.iter().all(|v| v[0] == u[0] && v[1] == u[1]),
        "no pair term acts on a uniform stream"
    );
    (lo, hi, rep.steps)
}

#[test]
fn f64_positions_carry_a_uniform_stream_exactly() {
    let (f64_err, _, steps) = stream_error::<f64>(false);
    let (f32_err, _, _) = stream_error::<f32>(false);
    let (mixed_pos, mixed_hi, _) = stream_error::<f32>(true);
    println!(
        "uniform stream at x = {ORIGIN} m, {steps} steps to 0.2 s: largest position error f64 {f64_err:.2e} m, f32 {f32_err:.2e} m, mixed {mixed_hi:.2e} m (its f32 rounding {mixed_pos:.2e} m)"
    );
    assert!(f64_err < 1e-10, "f64: {f64_err:.2e}");
    // Mixed: the steps are f32 products v dt (relative error 6e-8 each, 0.074 m in all) and
    // dt rounded to f32 (the same): some 1e-8 m; the bound allows ten times that.
    assert!(mixed_hi < 1e-7, "mixed: {mixed_hi:.2e}");
    // Its f32 positions are the rounding of those: within one f32 spacing at 100 m.
    assert!(
        mixed_pos < 7.7e-6 + mixed_hi,
        "mixed rounding: {mixed_pos:.2e}"
    );
    // f32 alone loses up to half a spacing (3.8e-6 m) per step: it must be far worse.
    assert!(
        f32_err > 10.0 * mixed_pos,
        "f32 {f32_err:.2e} against mixed {mixed_pos:.2e}"
    );
}

#[test]
fn a_mixed_run_is_the_same_on_one_and_two_threads_and_restores_from_a_checkpoint() {
    let scene = load_scenario("dam-break-2d.sw", Some(0.05));
    let mixed = |threads: usize, until: f64| {
        let mut sim = build::<f32, 2>(&scene).expect("builds");
        sim.keep_positions_in_f64();
        advance(&mut sim, until, threads);
        sim
    };
    let (one, two) = (mixed(1, 0.15), mixed(2, 0.15));
    assert_bitwise_equal(&one, &two);

    let dir = std::env::temp_dir().join(format!("slidewave-mixed-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("tmp");
    checkpoint::write(
        &dir,
        &one,
        fingerprint(&scene),
        "{}",
        &RunPosition::default(),
    )
    .expect("write");
    let loaded = checkpoint::read(&dir.join(checkpoint::FILE)).expect("reads");
    let mut back = build::<f32, 2>(&scene).expect("builds");
    back.keep_positions_in_f64();
    loaded
        .restore(&mut back, fingerprint(&scene))
        .expect("restores");
    assert_bitwise_equal(&one, &back);
    // A run without f64 positions does not take it.
    let mut plain = build::<f32, 2>(&scene).expect("builds");
    let err = loaded.restore(&mut plain, fingerprint(&scene)).unwrap_err();
    assert!(err.to_string().contains("mixed precision"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}
