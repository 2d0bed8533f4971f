//! Start-up plane Poiseuille flow (Morris, Fox & Zhu 1997), periodic in x, no-slip walls,
//! against the series solution of ANALYTICAL.md section 2.

use slidewave_core::cases::Poiseuille;
use slidewave_core::{Real, build};
use slidewave_tests::advance;

/// Relative L2 error of the velocity profile at time `t` (all particles against the series).
fn profile_error<T: Real>(across: usize, t: f64) -> f64 {
    let case = Poiseuille::MORRIS;
    let scene = case.scene(across, 16, t);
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
