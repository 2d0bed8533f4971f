//! Rigid bodies in still water: the fluid's force on a body at rest is Archimedes' buoyancy,
//! and a body released from rest falls with the buoyancy-reduced, added-mass acceleration
//! a0 = g (gamma - 1) / (gamma + Cm), gamma = rho_body / rho_water, with Cm = 1 for a circular
//! cylinder (2D disc) and Cm = 1/2 for a sphere (ideal-flow added mass: the slide equation of Watts 1998
//! with the slope at 90 degrees and no drag at the start).

use slidewave_cases::hydrostatic_tank;
use slidewave_core::Real;
use slidewave_core::build;
use slidewave_core::scene::{BodyMotion, RegionShape, RigidBody, Scene};
use slidewave_tests::{advance, least_squares_slope};

const G: f64 = 9.81;

/// A tank of still water with a body of density 2000 kg/m3 at its centre.
fn tank_with_body(dim: usize, dp: f64) -> (Scene, f64) {
    let (width, depth, radius) = if dim == 2 {
        (1.0, 0.8, 0.1)
    } else {
        (0.5, 0.5, 0.06)
    };
    let mut s = hydrostatic_tank(dim, dp, width, depth, 0.05);
    s.name = format!("falling-body-{dim}d");
    let shape = if dim == 2 {
        RegionShape::Circle {
            centre: [0.5 * width, 0.5 * depth],
            radius,
        }
    } else {
        RegionShape::Ellipsoid {
            centre: [0.5 * width, 0.5 * width, 0.5 * depth],
            semi_axes: [radius; 3],
        }
    };
    s.bodies.push(RigidBody {
        name: "ball".into(),
        density: 2000.0,
        shape,
        motion: BodyMotion::Free,
    });
    let cm = if dim == 2 { 1.0 } else { 0.5 };
    (s, cm)
}

fn falls_with_added_mass_acceleration<T: Real, const D: usize>(dp: f64) {
    let (scene, cm) = tank_with_body(D, dp);
    let mut sim = build::<T, D>(&scene).expect("scene builds");
    let body = &sim.bodies[0];
    let buoyancy = 1000.0 * G * body.volume;
    let lift = body.force[D - 1];
    println!(
        "{}D {}: fluid force at rest {lift:.4} against buoyancy {buoyancy:.4} ({:+.2}%), {} body particles",
        D,
        T::NAME,
        100.0 * (lift / buoyancy - 1.0),
        body.len()
    );
    assert!(
        (lift / buoyancy - 1.0).abs() < 0.03,
        "buoyancy {lift} vs {buoyancy}"
    );
    // Velocity samples every 2.5 ms. The start acceleration is the least-squares slope of v(t)
    // from 2.5 to 12.5 ms: after the first acoustic transit (the body starts with
    // g (gamma - 1) / gamma until the pressure field that carries the added mass has formed,
    // ~R / c0 = 2.5 ms) and before the tank's acoustic oscillation (period ~45 ms) and the
    // growing resistance of the moving body (printed: the 12.5-50 ms slope) take over.
    let mut samples = Vec::new();
    let mut t = 0.0;
    while t < 0.05 - 1e-9 {
        t += 0.0025;
        advance(&mut sim, t, 2);
        samples.push((t, -sim.bodies[0].state.velocity[D - 1]));
    }
    let slope = |from: f64, to: f64| {
        let fit: Vec<(f64, f64)> = samples
            .iter()
            .copied()
            .filter(|s| s.0 >= from - 1e-9 && s.0 <= to + 1e-9)
            .collect();
        least_squares_slope(&fit)
    };
    let start = slope(0.0025, 0.0125);
    let later = slope(0.0125, 0.05);
    let b = &sim.bodies[0];
    let drop = b.state.start[D - 1] - b.state.centre[D - 1];
    let a_disp = 2.0 * drop / (t * t);
    let gamma = 2.0;
    let a0 = G * (gamma - 1.0) / (gamma + cm);
    let a_no_added = G * (gamma - 1.0) / gamma;
    println!(
        "{}D {}: start acceleration (slope of v, 2.5-12.5 ms) {start:.4} m/s2, with added mass (Cm = {cm}) \
         {a0:.4} ({:+.2}%), without {a_no_added:.4}; later (12.5-50 ms) {later:.4} ({:+.2}%); mean from the drop \
         over {t:.3} s {a_disp:.4}; sideways drift {:.2e} m, turn {:.2e} rad/s",
        D,
        T::NAME,
        100.0 * (start / a0 - 1.0),
        100.0 * (later / a0 - 1.0),
        (0..D - 1)
            .map(|d| (b.state.centre[d] - b.state.start[d]).abs())
            .fold(0.0, f64::max),
        b.state.omega.norm()
    );
    // 8%: the body surface is resolved to about half a spacing (R / dp = 10 in 2D, 3 in 3D),
    // and the first acoustic transit sits inside the window.
    assert!((start / a0 - 1.0).abs() < 0.08, "{start} vs {a0}");
}

#[test]
fn disc_falls_with_added_mass_acceleration_f64() {
    falls_with_added_mass_acceleration::<f64, 2>(0.01);
}

#[test]
fn disc_falls_with_added_mass_acceleration_f32() {
    falls_with_added_mass_acceleration::<f32, 2>(0.01);
}

#[test]
fn sphere_falls_with_added_mass_acceleration_f64() {
    falls_with_added_mass_acceleration::<f64, 3>(0.02);
}

#[test]
fn sphere_falls_with_added_mass_acceleration_f32() {
    falls_with_added_mass_acceleration::<f32, 3>(0.02);
}

#[test]
fn body_motion_does_not_depend_on_the_thread_count() {
    let (scene, _) = tank_with_body(2, 0.02);
    let run = |threads: usize| {
        let mut sim = build::<f64, 2>(&scene).expect("scene builds");
        advance(&mut sim, 0.02, threads);
        let b = &sim.bodies[0];
        (b.state.centre, b.state.velocity, b.state.omega, b.force)
    };
    // Per-particle forces are gathered in parallel and summed in particle order, so the
    // body's state is the same to the last bit on one thread and on two.
    assert_eq!(run(1), run(2));
}
