//! Still water in a tank closed by a lid and filled to it (2D and 3D, f32 and f64): the lid's
//! wall particles face down, so they keep their pressure term with p_w clamped at zero
//! (`physics::dummy_walls`), where before their negative extrapolated pressure took them out
//! of it and the water under the lid met a free surface.
//!
//! Figures, in rho0 g dp, sampled eleven times from the middle of the run to its end: the
//! offset, the mean over the fluid of p - rho0 g (H - z), and its spread in time (the
//! standard deviation of that mean over the samples); and the largest speed at the end over
//! sqrt(g H). Measured (2D: 1 m x 0.5 m at 2 cm for 3 s; 3D: 0.3 x 0.2 x 0.3 m at 2.5 cm for
//! 2 s), and in the last column the same with the lid's wall particles left out of the
//! pressure term where their pressure is negative (the rule before):
//!
//! | tank | precision | offset | spread | largest speed | lid left out: offset, spread, speed |
//! |---|---|---|---|---|---|
//! | 2D, 2 cm | f64 | +1.17 | 0.051 | 0.49% | +0.49, 0.223, 9.8% |
//! | 2D, 2 cm | f32 | +1.16 | 0.033 | 0.78% | +0.57, 0.267, 9.4% |
//! | 3D, 2.5 cm | f64 | +0.88 | 0.007 | 0.19% | +1.00, 1.024, 14.3% |
//! | 3D, 2.5 cm | f32 | +0.87 | 0.005 | 0.20% | +0.76, 0.352, 23.1% |
//! | 2D, 1 cm (ignored) | f64 | +1.08 | 0.055 | 0.82% | +0.61, 0.221, 4.7% |
//!
//! With the lid out of the pressure term the water under it kept moving: speeds of 5-23% of
//! sqrt(g H) and a pressure that swung by a quarter to one rho0 g dp. The offset that remains
//! is the clamp's: the hydrostatic extrapolation asks for p_w = p_f - rho0 g dz < 0 at the
//! lid, zero pushes the water down harder, and the closed tank compresses until its pressure
//! is about one rho0 g dp above the fill's; in spacings it stays put from 2 cm to 1 cm, so
//! in pascals it halves with the spacing. The bounds: offset within 1.5 rho0 g dp, spread
//! under 0.1 rho0 g dp and largest speed under 1% of sqrt(g H) (the open tank's bound in
//! `hydrostatic`); the last two fail on the old rule in every row.

use slidewave_core::{Real, build};
use slidewave_tests::{advance, compile_scenario};

const RHO0: f64 = 1000.0;
const G: f64 = 9.81;

struct Still {
    offset: f64,
    spread: f64,
    rel_speed: f64,
}

/// Runs the closed tank of `size` (its last component the height H, filled to the lid) at
/// `spacing` for `duration`.
fn closed_tank<T: Real, const D: usize>(size: &[f64; D], spacing: f64, duration: f64) -> Still {
    let h = size[D - 1];
    let point = |v: &[f64]| {
        let c: Vec<String> = v.iter().map(|x| format!("{x} m")).collect();
        format!("({})", c.join(", "))
    };
    let sides = if D == 2 {
        "left right bottom top"
    } else {
        "left right front back bottom top"
    };
    let src = format!(
        "scenario \"closed-tank\"\ndimension {D}\nspacing {spacing} m\nduration {duration} s\n\
         domain {} {} walls {sides}\n\
         material water {{ newtonian density 1000 kg/m3 viscosity 1.0e-3 Pa.s }}\n\
         water level {h} m\n",
        point(&[0.0; D]),
        point(size)
    );
    let scene = compile_scenario("closed-tank.sw", &src, None);
    let mut sim = build::<T, D>(&scene).expect("builds");
    let offset_now = |sim: &slidewave_core::Simulation<T, D>| {
        let sum: f64 = sim
            .fluid
            .pos
            .iter()
            .zip(&sim.fluid.pres)
            .map(|(x, p)| p.to_f64() - RHO0 * G * (h - x[D - 1].to_f64()))
            .sum();
        sum / sim.fluid.len() as f64 / (RHO0 * G * spacing)
    };
    let samples = 10;
    advance(&mut sim, 0.5 * duration, 2);
    let mut offsets = Vec::with_capacity(samples + 1);
    offsets.push(offset_now(&sim));
    for k in 1..=samples {
        advance(
            &mut sim,
            0.5 * duration * (1.0 + k as f64 / samples as f64),
            2,
        );
        offsets.push(offset_now(&sim));
    }
    let n = offsets.len() as f64;
    let offset = offsets.iter().sum::<f64>() / n;
    let spread = (offsets.iter().map(|o| (o - offset).powi(2)).sum::<f64>() / n).sqrt();
    let rel_speed = sim.max_speed() / (G * h).sqrt();
    eprintln!(
        "closed tank {D}D {} at {spacing} m: {} particles, pressure offset {offset:+.3} rho0 g dp, spread in time {spread:.3} rho0 g dp, max speed / sqrt(g H) = {rel_speed:.5}",
        T::NAME,
        sim.fluid.len()
    );
    Still {
        offset,
        spread,
        rel_speed,
    }
}

fn assert_still(s: &Still) {
    assert!(
        s.offset.abs() <= 1.5,
        "pressure offset {:+.3} rho0 g dp",
        s.offset
    );
    assert!(s.spread <= 0.1, "spread {:.3} rho0 g dp", s.spread);
    assert!(
        s.rel_speed < 0.01,
        "largest speed {:.5} sqrt(gH)",
        s.rel_speed
    );
}

#[test]
fn closed_tank_stays_still_2d_f64() {
    assert_still(&closed_tank::<f64, 2>(&[1.0, 0.5], 0.02, 3.0));
}

#[test]
fn closed_tank_stays_still_2d_f32() {
    assert_still(&closed_tank::<f32, 2>(&[1.0, 0.5], 0.02, 3.0));
}

#[test]
fn closed_tank_stays_still_3d_f64() {
    assert_still(&closed_tank::<f64, 3>(&[0.3, 0.2, 0.3], 0.025, 2.0));
}

#[test]
fn closed_tank_stays_still_3d_f32() {
    assert_still(&closed_tank::<f32, 3>(&[0.3, 0.2, 0.3], 0.025, 2.0));
}

#[test]
#[ignore = "for the note: the 2D tank at 1 cm (about a minute on two cores)"]
fn closed_tank_stays_still_2d_fine_f64() {
    assert_still(&closed_tank::<f64, 2>(&[1.0, 0.5], 0.01, 3.0));
}
