//! Force of the fluid on rigid-body particles: the reaction of every fluid-wall pair term of
//! the momentum pass (pressure of dummy walls, no-slip laminar viscosity, the repulsive
//! backstop), F_w = -sum_a m_a a_aw, so momentum is conserved pair by pair. Each body
//! particle gathers over its own fluid neighbours (thread-count independent); the per-body
//! sums are then taken in particle order by the caller.

use super::pair::{ContactTerms, WallPair};
use super::{Inner, MIN_CHUNK, WallView, pair};
use crate::kernel::Kernel;
use crate::real::{Real, Vector};
use rayon::prelude::*;
use std::ops::Range;

/// Constants of the pass (those of the momentum pass's contact terms).
#[derive(Clone, Copy, Debug)]
pub struct BodyForceConsts<T: Real> {
    /// 0.01 h^2, the regulariser of the viscous term.
    pub eps2: T,
    /// Repulsion strength D (m2/s2).
    pub repulsion: T,
    /// Repulsion range r0 (m) of shell particles.
    pub r0: T,
    /// Repulsion range r0 (m) of keel particles (those without mass).
    pub r0_keel: T,
}

/// Force (N; N/m in 2D) on each wall particle of `range` into `out` (one per particle), and
/// beside it the part of the dummy-wall pressure reaction that the still water alone gives:
/// the same pairs' pressure term with p_a and p_w replaced by rho_w |g| (level - z)+ at the
/// fluid and the wall particle, `still` = (level, rho_w |g|) (zero without it). The pressure
/// term is linear in (p_a, p_w), so the force less that part is the kernel sum of what the
/// pressure departs from still water (`bodies::StillWater`).
/// `LAMINAR`: the no-slip viscous reaction; `DUMMY`: the dummy-wall pressure reaction.
pub fn run<T: Real, K: Kernel<T>, const D: usize, const LAMINAR: bool, const DUMMY: bool>(
    kernel: &K,
    c: &BodyForceConsts<T>,
    inner: Inner<'_, T, D>,
    walls: WallView<'_, T, D>,
    range: Range<usize>,
    still: Option<(T, T)>,
    out: &mut [[Vector<T, D>; 2]],
) {
    let fluid = inner.fluid;
    let shell = ContactTerms {
        dummy: DUMMY,
        laminar: LAMINAR,
        eps2: c.eps2,
        strength: c.repulsion,
        r0: c.r0,
        // Body particles have no normal: the fluid feels the plain wall term from them.
        riemann_c0: None,
    };
    let keel = ContactTerms {
        r0: c.r0_keel,
        ..shell
    };
    out.par_iter_mut()
        .zip(range.into_par_iter())
        .with_min_len(MIN_CHUNK)
        .for_each(|(out, w)| {
            let xw = walls.pos[w];
            let contact = if walls.mass[w] == T::zero() {
                &keel
            } else {
                &shell
            };
            let mut force = Vector::<T, D>::zeros();
            let mut still_force = Vector::<T, D>::zeros();
            let hydro = |z: T| match still {
                Some((level, rho_g)) if z < level => rho_g * (level - z),
                _ => T::zero(),
            };
            let p_still_w = hydro(xw[D - 1]);
            inner
                .grid
                .for_each_neighbour(&xw, fluid.pos, |a, r_wa, r2| {
                    // The momentum pass's pair vector is x_a - x_w.
                    let mut acc = Vector::<T, D>::zeros();
                    let pair = WallPair {
                        vol_w: walls.vol[w],
                        p_a: fluid.pres[a],
                        p_w: walls.pres[w],
                        inv_rho_a: T::one() / fluid.rho[a],
                        mu_a: fluid.visc[a],
                        f: kernel.f(r2.sqrt()),
                        r: -r_wa,
                        r2,
                        v_visc: fluid.vel[a] - walls.vel_visc[w],
                        rho_a: fluid.rho[a],
                        rho_w: walls.rho[w],
                        approach: T::zero(),
                        has_normal: false,
                    };
                    pair::wall_contact(&mut acc, contact, &pair);
                    force -= acc * fluid.mass[a];
                    // The pairs the pressure term took (`wall_contact`'s condition).
                    if DUMMY && still.is_some() && pair.p_w >= T::zero() {
                        let p_still_a = hydro(fluid.pos[a][D - 1]);
                        still_force -= pair::pressure(
                            pair.vol_w,
                            p_still_a,
                            p_still_w,
                            pair.inv_rho_a,
                            pair.f,
                            &pair.r,
                        ) * fluid.mass[a];
                    }
                });
            *out = [force, still_force];
        });
}
