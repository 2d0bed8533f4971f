//! Momentum pass: pressure, body force, laminar and artificial viscosity over inner pairs;
//! dummy-wall pressure, wall viscosity (no-slip) and the wall repulsion over contact pairs.

use super::{FluidView, MIN_CHUNK, WallView, pair};
use crate::grid::CellGrid;
use crate::kernel::Kernel;
use crate::real::{Real, Vector};
use rayon::prelude::*;

/// Constants of the momentum pass.
#[derive(Clone, Copy, Debug)]
pub struct MomentumConsts<T: Real, const D: usize> {
    /// Body acceleration (m/s2).
    pub gravity: Vector<T, D>,
    /// Background pressure gradient (Pa/m): acceleration -grad p / rho_a.
    pub pressure_gradient: Vector<T, D>,
    /// 0.01 h^2, the regulariser of the viscous terms.
    pub eps2: T,
    /// alpha c0 h of the artificial viscosity.
    pub alpha_c0_h: T,
    /// Repulsion strength D (m2/s2).
    pub repulsion: T,
    /// Repulsion range r0.
    pub r0: T,
}

/// mu_a + mu_b for mode 1 and within a material; for mode 2 across materials twice the
/// harmonic mean, 4 mu_a mu_b / (mu_a + mu_b).
#[inline(always)]
pub(crate) fn mu_sum<T: Real, const MODE: u8>(a: T, b: T, same_material: bool) -> T {
    if MODE == 2 && !same_material {
        let s = a + b;
        if s > T::zero() {
            T::of(4.0) * a * b / s
        } else {
            T::zero()
        }
    } else {
        a + b
    }
}

/// Acceleration of every fluid particle into `out`.
///
/// `LAMINAR`: Morris viscosity (fluid and walls): 0 off, 1 with mu_a + mu_b, 2 with twice the
/// harmonic mean 4 mu_a mu_b / (mu_a + mu_b) for pairs of two materials (DESIGN section 3);
/// `ARTIFICIAL`: Monaghan viscosity between fluid particles; `DUMMY`: wall particles enter the pressure sum with their extrapolated pressure.
/// The wall repulsion always acts where walls exist.
#[allow(clippy::too_many_arguments)]
pub fn run<
    T: Real,
    K: Kernel<T>,
    const D: usize,
    const LAMINAR: u8,
    const ARTIFICIAL: bool,
    const DUMMY: bool,
>(
    kernel: &K,
    c: &MomentumConsts<T, D>,
    fluid: FluidView<'_, T, D>,
    fgrid: &CellGrid<T, D>,
    walls: WallView<'_, T, D>,
    wgrid: &CellGrid<T, D>,
    out: &mut [Vector<T, D>],
) {
    let mu_sum = mu_sum::<T, LAMINAR>;
    out.par_iter_mut()
        .enumerate()
        .with_min_len(MIN_CHUNK)
        .for_each(|(a, out)| {
            let xa = fluid.pos[a];
            let va = fluid.vel[a];
            let rho_a = fluid.rho[a];
            let inv_rho_a = T::one() / rho_a;
            let p_a = fluid.pres[a];
            let mu_a = fluid.visc[a];
            let mat_a = fluid.material[a];
            let mut acc = c.gravity - c.pressure_gradient * inv_rho_a;
            fgrid.for_each_neighbour(&xa, fluid.pos, |b, r, r2| {
                if b == a {
                    return;
                }
                let f = kernel.f(r2.sqrt());
                let vol_b = fluid.vol[b];
                acc += pair::pressure(vol_b, p_a, fluid.pres[b], inv_rho_a, f, &r);
                if LAMINAR > 0 || ARTIFICIAL {
                    let v_ab = va - fluid.vel[b];
                    let inv_r2e = T::one() / (r2 + c.eps2);
                    if LAMINAR > 0 {
                        acc += pair::laminar(
                            vol_b,
                            mu_sum(mu_a, fluid.visc[b], fluid.material[b] == mat_a),
                            inv_rho_a,
                            f,
                            r2,
                            inv_r2e,
                            &v_ab,
                        );
                    }
                    if ARTIFICIAL {
                        acc += pair::artificial(
                            fluid.mass[b],
                            rho_a,
                            fluid.rho[b],
                            c.alpha_c0_h,
                            f,
                            &r,
                            inv_r2e,
                            &v_ab,
                        );
                    }
                }
            });
            wgrid.for_each_neighbour(&xa, walls.pos, |w, r, r2| {
                // No-slip: the wall particle's viscous velocity (its own for repulsive walls).
                pair::wall_contact(
                    &mut acc,
                    DUMMY,
                    LAMINAR > 0,
                    walls.vol[w],
                    p_a,
                    walls.pres[w],
                    inv_rho_a,
                    mu_a,
                    kernel.f(r2.sqrt()),
                    &r,
                    r2,
                    c.eps2,
                    &(va - walls.vel_visc[w]),
                    c.repulsion,
                    c.r0,
                );
            });
            *out = acc;
        });
}
