//! Heinrich's (1992) rigid block, `scenarios/heinrich-1992-block.sw` at its own spacing
//! (0.02 m), against the figures reported for that experiment: after the acceleration phase
//! the block moves at about 0.6 m/s, it reaches the foot of the slope at about 1.0 s, and the
//! largest run-up is about 0.10 m.
//!
//! The 0.6 m/s and the 1.0 s agree with each other only as the horizontal velocity: the toe
//! travels 0.707 m along the slope, which at 0.6 m/s along the slope would take over 1.2 s
//! without the acceleration phase. So the test reads 0.6 m/s as the horizontal component
//! (and prints the speed along the slope). Run-up: the highest water particle above the
//! still-water line on the 45 degree slope (x below the still shoreline at 0.3 m), at any
//! sample (every 10 ms) of the scenario's 2 s: the backwash behind the block runs up the slope
//! after the block has stopped and peaks at about 1.65 s.

use slidewave_core::Real;
use slidewave_core::build;
use slidewave_tests::{advance, load_scenario};

struct Figures {
    terminal_u: f64,
    terminal_along: f64,
    arrival: f64,
    run_up: f64,
}

fn heinrich<T: Real>() -> Figures {
    let scene = load_scenario("heinrich-1992-block.sw", None);
    let mut sim = build::<T, 2>(&scene).expect("builds");
    let level = 1.0;
    let shoreline = 0.3;
    let (mut t, dt) = (0.0, 0.01);
    let mut speeds = Vec::new();
    let mut arrival = f64::NAN;
    let mut run_up = f64::NEG_INFINITY;
    while t < scene.duration - 1e-9 {
        t += dt;
        advance(&mut sim, t, 2);
        let b = &sim.bodies[0];
        speeds.push((t, b.state.velocity[0], b.state.speed));
        if b.stopped() && arrival.is_nan() {
            arrival = t;
        }
        let top = sim
            .fluid
            .pos
            .iter()
            .filter(|p| p[0].to_f64() < shoreline)
            .map(|p| p[1].to_f64() - level)
            .fold(f64::NEG_INFINITY, f64::max);
        run_up = run_up.max(top);
    }
    // After the acceleration phase: 0.5 s to the last sample before the block stops.
    let end = if arrival.is_nan() { t } else { arrival - dt };
    let window: Vec<&(f64, f64, f64)> = speeds
        .iter()
        .filter(|s| s.0 >= 0.5 - 1e-9 && s.0 <= end + 1e-9)
        .collect();
    let n = window.len().max(1) as f64;
    let f = Figures {
        terminal_u: window.iter().map(|s| s.1).sum::<f64>() / n,
        terminal_along: window.iter().map(|s| s.2).sum::<f64>() / n,
        arrival,
        run_up,
    };
    println!(
        "Heinrich {}: horizontal velocity 0.5 s to arrival {:.4} m/s (along the slope {:.4}), \
         reaches the foot at {:.2} s, largest run-up {:.4} m; {} steps",
        T::NAME,
        f.terminal_u,
        f.terminal_along,
        f.arrival,
        f.run_up,
        sim.steps
    );
    f
}

fn check(f: &Figures) {
    assert!(
        (f.terminal_u / 0.6 - 1.0).abs() < 0.15,
        "terminal {}",
        f.terminal_u
    );
    assert!(
        (f.arrival / 1.0 - 1.0).abs() < 0.15,
        "arrival {}",
        f.arrival
    );
    assert!((f.run_up / 0.10 - 1.0).abs() < 0.30, "run-up {}", f.run_up);
}

#[test]
fn heinrich_block_matches_the_reported_figures_f64() {
    check(&heinrich::<f64>());
}

#[test]
fn heinrich_block_matches_the_reported_figures_f32() {
    check(&heinrich::<f32>());
}
