//! Hard cases that must run to their end: the 2D dam break through impact, run-up on the far
//! wall, overturning and re-entry (to 2.5 s), a dam break onto a box on the floor (to 2 s) and
//! a layer four particles thick flowing down a slope. Splashes are excluded
//! (`exclusion`), particle shifting keeps the particles spread; the run must not stop.
//!
//! Each leg of 0.25 s prints the excluded count and mass, the largest speed and the fluid's
//! energy (kinetic + potential + elastic, of the live particles). Besides running to the end,
//! the cases assert that the energy never grows by more than 1% of the initial potential
//! energy above its start (the scheme only dissipates, and excluded particles take their
//! energy with them) and that the excluded mass stays under 2% (the thin layer: 5%, see
//! `THIN_LAYER_EXCLUDED`).
//!
//! The default suite runs them at 0.04 m (25 particles across the column's width); the
//! ignored `_fine` tests run the dam break at 0.02 m and 0.01 m, as the table asks.

use slidewave_cases::dam_break_2d;
use slidewave_core::scene::{Aabb, RegionShape, Scene, Wall};
use slidewave_core::{Real, build};
use slidewave_tests::{advance, energy};

/// What a hard case measured.
struct Figures {
    ran_to: f64,
    steps: u64,
    excluded: usize,
    excluded_fraction: f64,
    largest_speed: f64,
    largest_gain: f64,
    seconds: f64,
}

fn run_hard<T: Real>(label: &str, scene: &Scene) -> Figures {
    let clock = std::time::Instant::now();
    let mut sim = build::<T, 2>(scene).expect("builds");
    let e0 = energy(&sim);
    let mut largest_speed = 0.0f64;
    let mut largest_gain = f64::NEG_INFINITY;
    let mut t = 0.0;
    eprintln!(
        "{label} {} dp {}: {} fluid particles; t, excluded (mass %), largest speed m/s, kinetic / potential / elastic / total energy J/m",
        T::NAME,
        scene.spacing,
        sim.fluid.len()
    );
    while t < scene.duration - 1e-9 {
        t = (t + 0.25).min(scene.duration);
        advance(&mut sim, t, 2);
        let e = energy(&sim);
        let v = sim.max_speed();
        largest_speed = largest_speed.max(v);
        largest_gain = largest_gain.max((e.total() - e0.total()) / e0.potential);
        eprintln!(
            "  t = {:.2} s: excluded {} ({:.3}%), speed {v:.2}, energy {:.1} / {:.1} / {:.2} / {:.1}",
            sim.time,
            sim.exclusions.total(),
            100.0 * sim.exclusions.fraction(),
            e.kinetic,
            e.potential,
            e.elastic,
            e.total()
        );
    }
    let f = Figures {
        ran_to: sim.time,
        steps: sim.steps,
        excluded: sim.exclusions.total(),
        excluded_fraction: sim.exclusions.fraction(),
        largest_speed,
        largest_gain,
        seconds: clock.elapsed().as_secs_f64(),
    };
    eprintln!(
        "| {label} | {} | {} | {:.2} s | {} | {:.3}% | {:.2} m/s | {:+.4} | {} | {:.0} s |",
        T::NAME,
        scene.spacing,
        f.ran_to,
        f.excluded,
        100.0 * f.excluded_fraction,
        f.largest_speed,
        f.largest_gain,
        f.steps,
        f.seconds
    );
    f
}

/// The excluded-mass bound of the dam breaks: splashes, not a failing run. At 0.04 m one
/// particle is 0.08% of the dam break's water, and the runs exclude 0 to 3 of them (the tips
/// of thin jets whose density falls below the band).
const DAM_BREAK_EXCLUDED: f64 = 0.02;

/// The thin layer's bound: the default `max_excluded` (5%), the limit at which a run stops.
/// Its 320 particles (one is 0.31% of the mass) thin out at the front until some leave the
/// density band, and which ones do is chaotic: one build with the particles reordered every
/// 25 (the default), 24, 26 or 10 steps, a change of summation order only, excluded 3, 12, 6
/// and 7 particles in f32 and 5, 5, 8 and 9 in f64 (0.9% to 3.7%). A 2% bound measured the
/// summation order, not the scheme.
const THIN_LAYER_EXCLUDED: f64 = 0.05;

fn check(f: &Figures, scene: &Scene, excluded_bound: f64) {
    assert!(
        (f.ran_to - scene.duration).abs() < 1e-9,
        "ran to {}",
        f.ran_to
    );
    assert!(
        f.excluded_fraction < excluded_bound,
        "{:.3}% of the mass excluded",
        100.0 * f.excluded_fraction
    );
    assert!(
        f.largest_gain < 0.01,
        "the energy grew by {:.4} of the initial potential energy",
        f.largest_gain
    );
}

/// The standard dam break's 1 m x 2 m column in a 4 m wide tank whose walls are 10 m high,
/// run to `until`. The run-up's thin jet on the far wall climbs about 8.5 m (at 0.02 m; the
/// particles that left 5 m walls rose at up to 8.3 m/s): over the standard tank's 3 m walls
/// 1% of the water leaves by 1 s at 0.02 m, over 5 m walls 2.2% by 1.65 s, which would
/// measure the walls' height rather than the scheme's robustness.
fn dam_break(dp: f64, until: f64) -> Scene {
    dam_break_2d(dp, 1.0, 2.0, 4.0, 10.0, until)
}

/// The dam break with a box 0.2 m wide and 0.4 m high on the floor at x = 2.0 m.
fn dam_break_onto_a_box(dp: f64, until: f64) -> Scene {
    let mut s = dam_break(dp, until);
    s.name = "dam-break-box".into();
    s.walls
        .push(Wall::Box(Aabb::new(&[2.0, -0.1], &[2.2, 0.4])));
    s
}

/// A layer four particles thick released on a 20 degree slope: a bed polyline under a
/// polygon region of that thickness, in a tank whose floor catches it.
fn thin_layer_on_a_slope(dp: f64, until: f64) -> Scene {
    let mut s = dam_break(dp, until);
    s.name = "thin-layer".into();
    let slope = 20f64.to_radians();
    let (x0, z0) = (0.0, 1.5);
    let x1 = z0 / slope.tan();
    let bed = vec![[x0 - 0.2, z0 + 0.2 * slope.tan()], [x1, 0.0], [4.2, 0.0]];
    s.walls.push(Wall::Polyline(bed));
    // The layer: from x = 0.1 to 1.6 m along the bed, 4 dp thick (vertical thickness
    // 4 dp / cos 20).
    let t = 4.0 * dp / slope.cos();
    let zb = |x: f64| z0 - x * slope.tan();
    s.regions[0].shape = RegionShape::Polygon(vec![
        [0.1, zb(0.1)],
        [1.6, zb(1.6)],
        [1.6, zb(1.6) + t],
        [0.1, zb(0.1) + t],
    ]);
    s
}

#[test]
fn dam_break_runs_through_impact_and_overturning_f64() {
    let s = dam_break(0.04, 2.5);
    check(&run_hard::<f64>("dam break", &s), &s, DAM_BREAK_EXCLUDED);
}

#[test]
fn dam_break_runs_through_impact_and_overturning_f32() {
    let s = dam_break(0.04, 2.5);
    check(&run_hard::<f32>("dam break", &s), &s, DAM_BREAK_EXCLUDED);
}

#[test]
fn dam_break_onto_a_box_runs_to_2_s_f64() {
    let s = dam_break_onto_a_box(0.04, 2.0);
    check(
        &run_hard::<f64>("dam break onto a box", &s),
        &s,
        DAM_BREAK_EXCLUDED,
    );
}

#[test]
fn dam_break_onto_a_box_runs_to_2_s_f32() {
    let s = dam_break_onto_a_box(0.04, 2.0);
    check(
        &run_hard::<f32>("dam break onto a box", &s),
        &s,
        DAM_BREAK_EXCLUDED,
    );
}

#[test]
fn a_thin_layer_runs_down_a_slope_f64() {
    let s = thin_layer_on_a_slope(0.02, 1.5);
    check(
        &run_hard::<f64>("thin layer on a slope", &s),
        &s,
        THIN_LAYER_EXCLUDED,
    );
}

#[test]
fn a_thin_layer_runs_down_a_slope_f32() {
    let s = thin_layer_on_a_slope(0.02, 1.5);
    check(
        &run_hard::<f32>("thin layer on a slope", &s),
        &s,
        THIN_LAYER_EXCLUDED,
    );
}

#[test]
#[ignore = "long (dam break to 2.5 s at 0.02 m and 0.01 m in f64 and f32: 53 minutes on 2 cores beside other runs)"]
fn dam_break_runs_through_impact_and_overturning_fine() {
    for dp in [0.02, 0.01] {
        let s = dam_break(dp, 2.5);
        check(&run_hard::<f64>("dam break", &s), &s, DAM_BREAK_EXCLUDED);
        check(&run_hard::<f32>("dam break", &s), &s, DAM_BREAK_EXCLUDED);
    }
}

#[test]
#[ignore = "long (dam break onto a box to 2 s at 0.02 m in f64 and f32: 6 minutes on 2 cores beside other runs)"]
fn dam_break_onto_a_box_runs_to_2_s_fine() {
    let s = dam_break_onto_a_box(0.02, 2.0);
    check(
        &run_hard::<f64>("dam break onto a box", &s),
        &s,
        DAM_BREAK_EXCLUDED,
    );
    check(
        &run_hard::<f32>("dam break onto a box", &s),
        &s,
        DAM_BREAK_EXCLUDED,
    );
}
