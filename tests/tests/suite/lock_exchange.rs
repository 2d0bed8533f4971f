//! Two-phase gravity current: the full-depth lock exchange in a closed channel (Boussinesq,
//! 1050 against 1000 kg/m3, depth H = 0.2 m, the lock 0.4 m from the left wall of a 1.6 m
//! channel). After the release both fronts run at a constant speed, U = Fr sqrt(g' H) with
//! g' = g (rho_1 - rho_2) / rho_2: the energy-conserving current of half the depth has
//! Fr = 1/2 (Benjamin 1968), and Shin, Dalziel & Linden (2004, J. Fluid Mech. 521) measure
//! a few percent less at high Reynolds number. This checks the multiphase coupling on a flow
//! that the density difference alone drives, as it drives a slide of soil under water.
//!
//! The front: the largest x of the heavy fluid in the lowest quarter of the depth (and the
//! smallest x of the light fluid in the highest quarter); its speed is the slope of the
//! position between 1 s and 3 s (the light front reaches the left wall after 3.2 s).
//!
//! Measured by this test at 1 cm (20 particles over the depth): Fr = 0.314 (heavy) and
//! 0.405 (light) in f64, 0.317 and 0.415 in f32; at 5 mm 0.388 and 0.422 (f64). Before the
//! lighter fluid's density diffusion took its own sound speed (`sim::Params::hydro`) they
//! were 0.326 / 0.417, 0.314 / 0.413 and 0.392 / 0.416. The light current runs under the
//! lid: at 1 cm it ran at 0.363 (f64) while the lid's wall particles, whose extrapolated
//! pressure is negative there, took no part in the pressure term and so left a free surface
//! under the lid (`dummy_walls`: a wall that faces down now keeps its term, with p_w >= 0). Before that change, by CLI runs of the same scene with
//! fronts read from snapshots every 0.25 s (f64): 0.305 and 0.33 at 1 cm, 0.377 and 0.39 at
//! 5 mm, and at 1 cm with one setting changed: no artificial viscosity 0.35 / 0.38, the
//! Riemann scheme 0.34 / 0.40, particle shifting 0.30 / 0.38 (at 5 mm 0.38 / 0.41), no
//! density diffusion 0.30 / 0.34, h = 2 dp 0.41 / 0.35, h = 1.2 dp the heavy current nearly
//! stops (0.08 / 0.28). So the current runs 15-35% slow at the spacings that slide scenes
//! afford, and no setting brings it to the experiment: the ignored test states the gap, the
//! default one guards the coarse figure.
//!
//! What holds the heavy current back is the pressure it carries. A closed box's flow does not
//! change when a uniform pressure is added, but the simulated one does: with 1, 2 and 4 kPa
//! added to every pressure in the momentum pass (a probe, not kept), the fronts at 1 cm run
//! at 0.272 / 0.335, 0.239 / 0.277 and 0.111 / 0.170 (heavy / light), and with 1 kPa taken
//! away at 0.307 / 0.381. The part of the symmetric pressure term that grows with the
//! particle's own pressure holds the particles to an even spacing, and so resists the
//! rearrangements of the collapsing column (already at 0.5 s, while the interface is still
//! smooth, the exchange flow at the lock runs at 0.066 against 0.105 m/s with 4 kPa added).
//! Simple shear is not resisted: in a periodic channel 0.2 m deep sheared at 1.5 /s, with
//! one fluid or two, the shear decays by the same 10% in 2 s with gravity (pressure up to
//! 2 kPa) and without. `set own_pressure_cap 3` caps that part in the fluid's interior
//! (`momentum::own_pressure`): the heavy front then runs at 0.450, the light one at 0.384
//! (0.442 / 0.396 before the diffusion's change).

use slidewave_core::{Real, build};
use slidewave_tests::{advance, compile_scenario};

const SCENE: &str = r#"
scenario "lock-exchange"
dimension 2
spacing 1 cm
duration 3.0 s
domain (0, 0) (1.6 m, 0.2 m) walls left right bottom top
material light { newtonian density 1000 kg/m3 viscosity 1.0e-3 Pa.s }
material heavy { newtonian density 1050 kg/m3 viscosity 1.0e-3 Pa.s }
region heavy box (0, 0) (0.4 m, 0.2 m)
region light box (0.4 m, 0) (1.6 m, 0.2 m)
"#;
const DEPTH: f64 = 0.2;

/// Front Froude numbers (heavy, light) at `spacing`, the scene with `extra` lines added.
fn froude<T: Real>(spacing: f64, extra: &str) -> (f64, f64) {
    let scene = compile_scenario(
        "lock-exchange.sw",
        &format!("{SCENE}{extra}"),
        Some(spacing),
    );
    let heavy = scene
        .fluids
        .iter()
        .position(|f| f.name == "heavy")
        .expect("heavy") as u16;
    let mut sim = build::<T, 2>(&scene).expect("builds");
    let fronts = |sim: &slidewave_core::Simulation<T, 2>| {
        let (mut h, mut l) = (f64::NEG_INFINITY, f64::INFINITY);
        for (p, &m) in sim.fluid.pos.iter().zip(&sim.fluid.material) {
            let (x, z) = (p[0].to_f64(), p[1].to_f64());
            if m == heavy && z < 0.25 * DEPTH {
                h = h.max(x);
            } else if m != heavy && z > 0.75 * DEPTH {
                l = l.min(x);
            }
        }
        (h, l)
    };
    advance(&mut sim, 1.0, 2);
    let (h1, l1) = fronts(&sim);
    advance(&mut sim, 3.0, 2);
    let (h3, l3) = fronts(&sim);
    let scale = (9.81 * 0.05 * DEPTH).sqrt();
    let fr = ((h3 - h1) / 2.0 / scale, (l1 - l3) / 2.0 / scale);
    eprintln!(
        "lock exchange {} at {spacing} m: front Froude numbers {:.3} (heavy) and {:.3} (light); Benjamin 0.5",
        T::NAME,
        fr.0,
        fr.1
    );
    fr
}

/// At 1 cm the heavy front must run at 0.29 sqrt(g' H) at least and the light one at 0.38
/// (measured 0.314 / 0.405 in f64, 0.317 / 0.415 in f32; the light guard fails if the lid
/// turns back into a free surface, 0.363 then): a guard against the coupling getting
/// slower, not the experiment's figure.
fn coarse<T: Real>() {
    let (h, l) = froude::<T>(0.01, "");
    assert!(h >= 0.29 && l >= 0.38, "Froude numbers {h:.3}, {l:.3}");
}

#[test]
fn lock_exchange_fronts_move_f64() {
    coarse::<f64>();
}

#[test]
#[ignore = "CI budget: the f64 run is in the default suite"]
fn lock_exchange_fronts_move_f32() {
    coarse::<f32>();
}

/// The experiment's speed within 10% (Fr >= 0.45 for both fronts) at 5 mm.
#[test]
#[ignore = "does not match yet (5 mm, f64: Fr 0.388 heavy, 0.422 light against 0.5; about 3 minutes on two cores)"]
fn lock_exchange_fronts_match_the_energy_conserving_speed() {
    let (h, l) = froude::<f64>(0.005, "");
    assert!(h >= 0.45 && l >= 0.45, "Froude numbers {h:.3}, {l:.3}");
}

/// With `set own_pressure_cap 3` (`momentum::own_pressure`) the heavy current is no longer
/// held back by the pressure it carries deep down: at 1 cm Fr = 0.450 (heavy) and 0.384
/// (light) in f64, against 0.314 / 0.405 without (before the lighter fluid's diffusion took
/// its own sound speed: 0.442 / 0.396, 0.440 / 0.390 in f32, against 0.326 / 0.417). The
/// light current, under the lid where the pressure is low, is not helped (a little slowed):
/// what holds it back is something else. (Before the lid kept its pressure term: 0.433 /
/// 0.347.) The guards are set below the measured figures. At 5 mm (a probe, f64, 163 s on
/// two cores) the cap gives 0.493 (heavy) and 0.421 (light) against 0.388 / 0.422 without
/// (`lock_exchange_fronts_match_the_energy_conserving_speed`): the heavy front within 2% of
/// Benjamin's 0.5, the light one where it was.
fn capped<T: Real>() {
    let (h, l) = froude::<T>(0.01, "set own_pressure_cap 3\n");
    assert!(h >= 0.41 && l >= 0.36, "Froude numbers {h:.3}, {l:.3}");
}

#[test]
fn lock_exchange_heavy_front_with_the_own_pressure_cap_f64() {
    capped::<f64>();
}

#[test]
#[ignore = "CI budget: the f64 run is in the default suite"]
fn lock_exchange_heavy_front_with_the_own_pressure_cap_f32() {
    capped::<f32>();
}
