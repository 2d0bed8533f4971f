//! A body feels exactly the viscous terms the fluid feels from it, whether the laminar term is
//! summed explicitly or solved by the implicit step.
//!
//! - The exact check: a free disc coasting through a viscous fluid in a doubly periodic box
//!   keeps the momentum of fluid and body together. Measured drift after 0.1 s, as a fraction
//!   of the disc's initial momentum: explicit 4e-16 (f64) and 1.1e-8 (f32); implicit 3.6e-10
//!   (f64, the CG tolerance is 1e-9) and 2.2e-8 (f32). Before the body took the implicit
//!   step's reaction (it took the explicit viscous term at the velocities before the step)
//!   the implicit drift was 7.5e-2 in both precisions.
//! - The shear flow: a square block held at rest in the middle of the periodic channel of
//!   Morris et al. (1997) (the plane Poiseuille start-up, L = 1 mm, nu = 1e-6 m2/s,
//!   F = 2e-4 m/s2, 20 particles across), run to 1 s with the same dt, takes the same drag
//!   with both schemes. The two are not equal to the solver tolerance: the flow past the
//!   block rearranges the particles slowly (the drag moves by 2% between 0.25 s and 2 s), and
//!   the two integrations part by their O(dt) difference in that drift. Measured gap
//!   2.8e-3 at 1 s (1.0e-3 to 2.8e-3 between 0.25 s and 2 s; 1.5e-3 before the fix, so this
//!   case does not tell the two apart, the momentum check does); the bound is 5e-3.

use slidewave_cases::Poiseuille;
use slidewave_core::scene::{
    Aabb, BodyMotion, PrescribedLaw, RegionShape, RigidBody, ViscousSolver,
};
use slidewave_core::{Real, build};
use slidewave_tests::advance;

/// The drag (N/m) on the block at `t` with the given viscous solver, and the steps taken.
fn drag<T: Real>(solver: ViscousSolver, t: f64) -> (f64, u64) {
    let case = Poiseuille::MORRIS;
    let across = 20;
    let cells_x = 24;
    let mut scene = case.scene(across, cells_x, t);
    let (l, dp) = (case.width, case.width / across as f64);
    let lx = cells_x as f64 * dp;
    scene.name = "block-in-a-channel".into();
    scene.numerics.viscous_solver = solver;
    // The same dt for both (acoustic, about half the explicit viscous limit), so that the two
    // runs differ only in how the laminar term is integrated.
    scene.numerics.cfl *= 0.005;
    scene.bodies.push(RigidBody {
        name: "block".into(),
        density: 1000.0,
        shape: RegionShape::Box(Aabb::new(
            &[0.5 * lx - 3.0 * dp, 0.5 * l - 3.0 * dp],
            &[0.5 * lx + 3.0 * dp, 0.5 * l + 3.0 * dp],
        )),
        motion: BodyMotion::Prescribed {
            direction: vec![1.0, 0.0],
            law: PrescribedLaw::Series {
                time: vec![0.0, 10.0],
                displacement: vec![0.0, 0.0],
            },
        },
    });
    let mut sim = build::<T, 2>(&scene).expect("builds");
    assert_eq!(
        sim.plan.implicit_viscosity,
        solver == ViscousSolver::Implicit
    );
    let rep = advance(&mut sim, t, 2);
    (sim.bodies[0].force[0], rep.steps)
}

fn same_drag<T: Real>() {
    let t = 1.0;
    let (explicit, n_e) = drag::<T>(ViscousSolver::Explicit, t);
    let (implicit, n_i) = drag::<T>(ViscousSolver::Implicit, t);
    let gap = (implicit - explicit).abs() / explicit.abs();
    eprintln!(
        "block in a channel {}: drag {explicit:.6e} N/m explicit ({n_e} steps), {implicit:.6e} N/m implicit ({n_i} steps), gap {gap:.2e}",
        T::NAME
    );
    assert!(
        explicit > 0.0,
        "the flow drags the block downstream: {explicit}"
    );
    assert!(
        gap <= 5e-3,
        "explicit {explicit:e} against implicit {implicit:e}: gap {gap:.2e}"
    );
}

#[test]
fn a_body_takes_the_same_drag_with_explicit_and_implicit_viscosity_f64() {
    same_drag::<f64>();
}

#[test]
fn a_body_takes_the_same_drag_with_explicit_and_implicit_viscosity_f32() {
    same_drag::<f32>();
}

/// Momentum of the fluid and the bodies together (kg m/s; per metre in 2D), x and y.
fn momentum<T: Real>(sim: &slidewave_core::Simulation<T, 2>) -> [f64; 2] {
    let mut p = [0.0; 2];
    for (m, v) in sim.fluid.mass.iter().zip(&sim.fluid.vel) {
        for (pd, vd) in p.iter_mut().zip(v.iter()) {
            *pd += m.to_f64() * vd.to_f64();
        }
    }
    for b in &sim.bodies {
        p[0] += b.mass * b.state.velocity.x;
        p[1] += b.mass * b.state.velocity.y;
    }
    p
}

/// A free disc coasting through a viscous fluid in a box periodic in both axes, no gravity:
/// every force is a pair force between fluid particles or between a fluid particle and the
/// body, so the momentum of fluid and body together stays what it was, to the rounding of
/// the sums and the CG tolerance. This holds only when the body takes the reaction of the
/// viscous term the fluid actually felt: with the implicit step that is the term at the
/// velocities after the step (before this was so, the body took the explicit term at the
/// velocities before it; the drift of that is printed by `momentum_drift`).
fn momentum_drift<T: Real>(solver: ViscousSolver) -> f64 {
    let (size, dp, nu) = (0.1, 0.005, 1e-2);
    let mut scene = slidewave_cases::hydrostatic_tank(2, dp, size, size, 0.1);
    scene.name = format!("coasting-disc-{solver:?}").to_lowercase();
    scene.domain = Aabb::new(&[0.0, 0.0], &[size, size]);
    scene.periodic = vec![true, true];
    scene.gravity = vec![0.0, 0.0];
    scene.walls.clear();
    scene.regions[0].shape = RegionShape::BelowLevel(size);
    scene.fluids[0].viscosity = nu * scene.fluids[0].density;
    scene.numerics.max_speed = Some(0.1);
    scene.numerics.viscous_solver = solver;
    scene.bodies.push(RigidBody {
        name: "disc".into(),
        density: 1000.0,
        shape: RegionShape::Circle {
            centre: [0.5 * size, 0.5 * size],
            radius: 0.02,
        },
        motion: BodyMotion::Free,
    });
    let mut sim = build::<T, 2>(&scene).expect("builds");
    assert_eq!(
        sim.plan.implicit_viscosity,
        solver == ViscousSolver::Implicit
    );
    let v0 = 0.01;
    sim.bodies[0].state.velocity.x = v0;
    let start = momentum(&sim);
    let body_momentum = sim.bodies[0].mass * v0;
    let rep = advance(&mut sim, 0.1, 2);
    let end = momentum(&sim);
    let drift = (end[0] - start[0]).hypot(end[1] - start[1]) / body_momentum;
    eprintln!(
        "coasting disc {} {solver:?}: {} steps, body speed {:.5} m/s (from {v0}), momentum drift {drift:.2e} of the body's start",
        T::NAME,
        rep.steps,
        sim.bodies[0].state.velocity.x,
    );
    // The drag must have acted, or the test shows nothing.
    assert!(
        sim.bodies[0].state.velocity.x < 0.9 * v0,
        "{}",
        sim.bodies[0].state.velocity.x
    );
    drift
}

#[test]
fn fluid_and_body_keep_their_momentum_with_implicit_viscosity_f64() {
    let explicit = momentum_drift::<f64>(ViscousSolver::Explicit);
    let implicit = momentum_drift::<f64>(ViscousSolver::Implicit);
    assert!(explicit <= 1e-12, "explicit: drift {explicit:.2e}");
    // Ten times the CG tolerance.
    assert!(implicit <= 1e-8, "implicit: drift {implicit:.2e}");
}

#[test]
fn fluid_and_body_keep_their_momentum_with_implicit_viscosity_f32() {
    let explicit = momentum_drift::<f32>(ViscousSolver::Explicit);
    let implicit = momentum_drift::<f32>(ViscousSolver::Implicit);
    // f32 rounding of a few hundred velocities, with a margin of about 50.
    assert!(explicit <= 1e-6, "explicit: drift {explicit:.2e}");
    assert!(implicit <= 1e-6, "implicit: drift {implicit:.2e}");
}
