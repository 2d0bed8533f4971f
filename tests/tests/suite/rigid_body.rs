//! Rigid bodies in still water: the fluid's force on a body at rest is Archimedes' buoyancy,
//! and a body released from rest falls with the buoyancy-reduced, added-mass acceleration
//! a0 = g (gamma - 1) / (gamma + Cm), gamma = rho_body / rho_water, with Cm = 1 for a circular
//! cylinder (2D disc) and Cm = 1/2 for a sphere (ideal-flow added mass: the slide equation of Watts 1998
//! with the slope at 90 degrees and no drag at the start).

use slidewave_cases::hydrostatic_tank;
use slidewave_core::Real;
use slidewave_core::build;
use slidewave_core::runner::{RunOptions, run};
use slidewave_core::scene::{BodyMotion, Gauge, RegionShape, RigidBody, Scene};
use slidewave_tests::{advance, csv_with_header, least_squares_slope};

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

/// The tank of [`tank_with_body`] with its body a plate tilted by 30 degrees in the x-z
/// plane (2D: a rectangle 0.2 m by 0.06 m; 3D: 0.16 m by 0.06 m across, 0.16 m along y): a
/// body on which the falling flow turns (the ideal-flow moment of a plate moving obliquely,
/// Lamb 1932 section 124), so that the torque it reports is not the lattice's noise.
fn tank_with_tilted_plate(dim: usize, dp: f64) -> Scene {
    let (mut s, _) = tank_with_body(dim, dp);
    let (centre, half_l, half_t, tilt) = if dim == 2 {
        ((0.5, 0.4), 0.1, 0.03, 30f64.to_radians())
    } else {
        ((0.25, 0.25), 0.08, 0.03, 30f64.to_radians())
    };
    let (c, sn) = (tilt.cos(), tilt.sin());
    let corners = [
        (-half_l, -half_t),
        (half_l, -half_t),
        (half_l, half_t),
        (-half_l, half_t),
    ]
    .map(|(u, w)| [centre.0 + u * c - w * sn, centre.1 + u * sn + w * c])
    .to_vec();
    s.bodies[0].shape = if dim == 2 {
        RegionShape::Polygon(corners)
    } else {
        RegionShape::ExtrudedPolygon {
            polygon: corners,
            y: [0.25 - half_l, 0.25 + half_l],
        }
    };
    s
}

/// The track gauge's force and torque columns, read back from gauges.csv, against Newton's
/// laws for the free body: between rows k - 1 and k (dt_k apart), m (V_k - V_{k-1}) / dt_k
/// = F_k + m g with F_k the row's mean force, and over the run sum_k tau_k dt_k = I omega
/// for a planar body (rotation about the normal of the plane, so I omega x omega vanishes).
/// The two sides differ by the half step by which the kick-drift-kick's velocity lags the
/// end-of-step force the record sums: dt / (2 dt_k) times the change of the force over a
/// row. That is largest in the first row, where the fluid's force rises from buoyancy
/// (0.5 m g) to about 0.7 m g as the pressure that carries the added mass forms: with dt
/// about 1e-4 s (2D) and 2e-4 s (3D) and rows 2.5 ms apart, 0.4% and 0.8% of m g (measured:
/// 0.55% and 0.86%; under 0.3% in every later row). So the bound is 1% of m g. The torque
/// integral carries the same lag on a signal that starts from zero: measured 0.7% (2D) and
/// 0.3% (3D) from I omega; bound 10%.
fn track_force_keeps_newtons_law<T: Real, const D: usize>(scene: Scene) {
    let dir = std::env::temp_dir().join(format!(
        "slidewave-track-force-{}-{}d-{}",
        std::process::id(),
        D,
        T::NAME
    ));
    let _ = std::fs::remove_dir_all(&dir);
    let mut sim = build::<T, D>(&scene).expect("scene builds");
    let (mass, inertia) = (sim.bodies[0].mass, sim.bodies[0].inertia);
    let mut opts = RunOptions::for_scene(&scene, Some(dir.clone()), 2);
    opts.until = 0.02;
    opts.vtk_every = None;
    opts.gauges = vec![Gauge::Track(0)];
    opts.gauge_every = Some(0.0025);
    if let Err(e) = run(&mut sim, &opts, &mut |_| {}) {
        panic!("the run stopped: {e}");
    }
    let (mut rows, header) = csv_with_header(&dir.join("gauges.csv"));
    let col = |name: &str| {
        header
            .iter()
            .position(|h| h == name)
            .unwrap_or_else(|| panic!("no column {name} in {header:?}"))
    };
    let axes: &[&str] = if D == 3 {
        &["x", "y", "z"]
    } else {
        &["x", "z"]
    };
    let speeds: &[&str] = if D == 3 {
        &["u", "v", "w"]
    } else {
        &["u", "w"]
    };
    let unit = if D == 3 { "N" } else { "N/m" };
    let vel: Vec<usize> = speeds
        .iter()
        .map(|v| col(&format!("ball velocity {v} [m/s]")))
        .collect();
    let force: Vec<usize> = axes
        .iter()
        .map(|a| col(&format!("ball force {a} [{unit}]")))
        .collect();
    // The turn is about y (in 2D about the normal of the plane, positive from x to z).
    let torque = col(if D == 3 {
        "ball torque y [N m]"
    } else {
        "ball torque [N m/m]"
    });
    let rows: Vec<Vec<f64>> = rows
        .records()
        .map(|r| {
            r.expect("a row")
                .iter()
                .map(|x| x.parse::<f64>().expect("a number"))
                .collect()
        })
        .collect();
    assert!(rows.len() >= 8, "{} rows", rows.len());
    let weight = mass * G;
    let mut worst: f64 = 0.0;
    let mut angular = 0.0;
    for k in 1..rows.len() {
        let dt = rows[k][0] - rows[k - 1][0];
        for d in 0..D {
            let g = if d == D - 1 { -G } else { 0.0 };
            let newton = mass * (rows[k][vel[d]] - rows[k - 1][vel[d]]) / dt - mass * g;
            worst = worst.max((newton - rows[k][force[d]]).abs() / weight);
        }
        angular += rows[k][torque] * dt;
    }
    let lift = rows.last().expect("rows")[force[D - 1]];
    let b = &sim.bodies[0];
    let axis = if D == 3 { 1 } else { 2 };
    let spin = inertia[(axis, axis)] * b.state.omega[axis];
    println!(
        "{D}D {}: {} rows; worst gap to Newton's law {:.3}% of m g; last force z {lift:.4} {unit} \
         (m g {weight:.4}); sum tau dt {angular:.4e} against I omega {spin:.4e}",
        T::NAME,
        rows.len(),
        100.0 * worst
    );
    let _ = std::fs::remove_dir_all(&dir);
    assert!(
        worst < 0.01,
        "the force columns miss Newton's law by {worst} m g"
    );
    assert!(
        (angular - spin).abs() <= 0.1 * spin.abs(),
        "the torque column's integral {angular} against I omega {spin}"
    );
}

#[test]
fn track_force_keeps_newtons_law_2d_f64() {
    track_force_keeps_newtons_law::<f64, 2>(tank_with_tilted_plate(2, 0.01));
}

#[test]
fn track_force_keeps_newtons_law_2d_f32() {
    track_force_keeps_newtons_law::<f32, 2>(tank_with_tilted_plate(2, 0.01));
}

#[test]
fn track_force_keeps_newtons_law_3d_f64() {
    track_force_keeps_newtons_law::<f64, 3>(tank_with_tilted_plate(3, 0.02));
}

#[test]
fn track_force_keeps_newtons_law_3d_f32() {
    track_force_keeps_newtons_law::<f32, 3>(tank_with_tilted_plate(3, 0.02));
}
