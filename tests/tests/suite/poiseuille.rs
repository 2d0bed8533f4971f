//! Start-up plane Poiseuille flow (Morris, Fox & Zhu 1997), periodic in x, no-slip walls,
//! against the start-up series solution (Morris, Fox & Zhu 1997, eq. 22).

use slidewave_cases::Poiseuille;
use slidewave_core::scene::Shifting;
use slidewave_core::{Real, build};
use slidewave_tests::advance;

/// Relative L2 error of the velocity profile at time `t` (all particles against the series).
fn profile_error<T: Real>(across: usize, t: f64) -> f64 {
    profile_error_with::<T>(across, t, Shifting::Auto)
}

/// As `profile_error`, with shifting set.
fn profile_error_with<T: Real>(across: usize, t: f64, shifting: Shifting) -> f64 {
    let case = Poiseuille::MORRIS;
    let mut scene = case.scene(across, 16, t);
    scene.numerics.shifting = shifting;
    let mut sim = build::<T, 2>(&scene).expect("builds");
    let rep = advance(&mut sim, t, 2);
    let (mut num, mut den) = (0.0, 0.0);
    for (x, v) in sim.fluid.pos.iter().zip(&sim.fluid.vel) {
        let exact = case.velocity(x[1].to_f64(), t, 200);
        num += (v[0].to_f64() - exact).powi(2);
        den += exact * exact;
    }
    let err = (num / den).sqrt();
    eprintln!(
        "poiseuille {} {across} across, t = {t} s: {} steps ({} limit), relative L2 error {:.5}",
        T::NAME,
        rep.steps,
        rep.dt.governing,
        err
    );
    err
}

#[test]
fn poiseuille_steady_state_f64() {
    // t = 1 s: the slowest mode has decayed to exp(-pi^2 nu t / L^2) = 5e-5.
    let e = profile_error::<f64>(40, 1.0);
    assert!(e <= 0.02, "relative L2 error {e:.5} > 2%");
}

#[test]
fn poiseuille_steady_state_f32() {
    let e = profile_error::<f32>(40, 1.0);
    assert!(e <= 0.02, "relative L2 error {e:.5} > 2%");
}

#[test]
fn poiseuille_start_up_transient_f64() {
    // Early in the start-up (t = 0.05 s, the profile is at about 40% of its steady peak): the
    // transient, not only the steady parabola, must be right.
    let e = profile_error::<f64>(40, 0.05);
    assert!(e <= 0.03, "relative L2 error {e:.5} > 3%");
}

/// The Newtonian channel at Re ~ 125 (width L = 0.1 m, nu = 1e-3 m2/s, F = 1 m/s2: peak
/// velocity F L^2 / (8 nu) = 1.25 m/s, Re = u L / nu = 125, c0 = 12.5 m/s), started from rest,
/// against the series solution at t = 7 s (steady to 0.1%). Without shifting the particles
/// shear into disorder: measured 10.0% (20 across) and 4.7% (40 across), transverse
/// velocities 5.6% and 3.3% of the peak; with shifting 2.5% and 2.0%, 0.03%.
fn channel_error<T: Real>(across: usize, shifting: Shifting) -> (f64, f64) {
    let case = Poiseuille {
        width: 0.1,
        nu: 1e-3,
        force: 1.0,
        rho: 1000.0,
    };
    let t = 7.0;
    let mut scene = case.scene(across, 16, t);
    scene.numerics.shifting = shifting;
    let mut sim = build::<T, 2>(&scene).expect("builds");
    assert_eq!(sim.plan.shifting, shifting == Shifting::On);
    let rep = advance(&mut sim, t, 2);
    let (mut num, mut den, mut cross) = (0.0, 0.0, 0.0f64);
    for (x, v) in sim.fluid.pos.iter().zip(&sim.fluid.vel) {
        let exact = case.velocity(x[1].to_f64(), t, 200);
        num += (v[0].to_f64() - exact).powi(2);
        den += exact * exact;
        cross = cross.max(v[1].to_f64().abs());
    }
    let err = (num / den).sqrt();
    let cross = cross / case.peak();
    eprintln!(
        "channel Re 125 {} {across} across, shifting {shifting:?}, t = {t} s: {} steps, relative L2 error {err:.5}, largest transverse velocity {cross:.4} of the peak",
        T::NAME,
        rep.steps,
    );
    (err, cross)
}

/// The target: within 3% with shifting.
fn channel<T: Real>(across: usize) {
    let (err, _) = channel_error::<T>(across, Shifting::On);
    assert!(err <= 0.03, "relative L2 error {err:.5} > 3%");
}

#[test]
fn channel_re_125_with_shifting_20_across_f64() {
    channel::<f64>(20);
}

#[test]
fn channel_re_125_with_shifting_20_across_f32() {
    channel::<f32>(20);
}

#[test]
#[ignore = "long: 40 across to 7 s, 100,000 steps (about 2 minutes per precision)"]
fn channel_re_125_with_shifting_40_across() {
    channel::<f64>(40);
    channel::<f32>(40);
}

#[test]
#[ignore = "for the record: the channel without shifting (the figures before shifting)"]
fn channel_re_125_without_shifting() {
    for across in [20, 40] {
        channel_error::<f64>(across, Shifting::Off);
    }
}

/// At Re ~ 0.025 (Morris et al.) shifting must not change the result: the particles hardly
/// move, and the shift is proportional to the distance travelled.
fn morris_with_shifting<T: Real>() {
    let off = profile_error_with::<T>(40, 1.0, Shifting::Off);
    let on = profile_error_with::<T>(40, 1.0, Shifting::On);
    eprintln!(
        "poiseuille {}: error {off:.6} without shifting, {on:.6} with",
        T::NAME
    );
    assert!((on - off).abs() <= 0.002, "{on} against {off}");
}

#[test]
fn shifting_leaves_the_slow_channel_alone_f64() {
    morris_with_shifting::<f64>();
}

#[test]
fn shifting_leaves_the_slow_channel_alone_f32() {
    morris_with_shifting::<f32>();
}
