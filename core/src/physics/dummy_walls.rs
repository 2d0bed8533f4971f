//! Dummy-wall extrapolation (Adami, Hu & Adams 2012, eqs. 22-28): every wall particle takes
//! from its fluid neighbours
//!   p_w = [sum_f p_f W_wf + (g - a_w) . sum_f rho_f x_wf W_wf] / sum_f W_wf,
//! its density from the EOS, and for no-slip the velocity 2 v_w - sum_f v_f W_wf / sum_f W_wf.
//!
//! A static wall particle whose extrapolated pressure is negative lies above the water
//! beside it (about -rho g times its height above the surface): it keeps that negative
//! pressure, and the momentum pass then leaves its pressure term out (`pair::wall_contact`),
//! as the air it stands for would. With the pressure clamped at zero instead, the wall
//! particles above the water pushed the fluid beside the wall down with the fluid's own
//! pressure: in a still tank the surface at a wall sank 0.22 spacings and the tank sloshed.
//!
//! A static wall particle that faces down (a lid, the underside of an overhang: its normal
//! within 60 degrees of gravity) is not above the water it sees, which lies under it: it
//! keeps its pressure term, with p_w clamped at zero. Under the lid of a closed channel the
//! fluid's pressure is close to zero and the extrapolation takes rho g dz off it, so most of
//! the lid read negative; leaving their term out made the lid a free surface (measured on
//! the lock exchange of the suite at 1 cm: the light current under the lid at Fr = 0.363,
//! and 0.417 with the lid's term kept; a still tank closed by a lid moved at 5-23% of
//! sqrt(g H), and stays under 1% with it). The clamp at zero, where the hydrostatic
//! extrapolation asks for less, pushes the water down a little harder than hydrostatics
//! does: a closed tank filled to its lid settles about one rho0 g dp above the fill's
//! pressure (first order in dp; the suite's `closed_tank`). Zero and not the negative
//! extrapolation, because that would hold a lone splash particle up against the ceiling as
//! if a column of water hung from it (reasoned, not measured).
//!
//! Body particles keep p_w >= 0 (a body's wake may hold a negative gauge pressure, which
//! must not switch its wall off). Every wall particle's density, which the continuity pass
//! uses, comes from max(p_w, 0).
//!
//! Only wall particles within the support of some fluid particle have fluid neighbours; the
//! fluid's contact pair list names them, so the others take the no-fluid state without a
//! walk (in the 3D dam break 11,616 wall particles stand beside 2,000 fluid ones, and the
//! walk over all of them took a fifth of a step). The pair criterion is symmetric, so this is
//! the state the walk would give them.

use super::{Inner, MIN_CHUNK};
use crate::eos::Tait;
use crate::kernel::Kernel;
use crate::pairs::PairList;
use crate::particles::WallParticles;
use crate::real::{Real, Vector};
use rayon::prelude::*;
use std::sync::atomic::{AtomicBool, Ordering};

/// Updates `pres`, `rho` and `vel_visc` of every wall particle from the fluid; the first
/// `static_count` are static walls (negative pressure kept, except where they face down),
/// the rest body particles.
/// `contact` is every fluid particle's wall neighbours at the current positions.
#[allow(clippy::too_many_arguments)]
pub fn run<T: Real, K: Kernel<T>, const D: usize>(
    kernel: &K,
    eos: &Tait<T>,
    rho0: T,
    gravity: &Vector<T, D>,
    inner: Inner<'_, T, D>,
    contact: &PairList<T, D>,
    walls: &mut WallParticles<T, D>,
    static_count: usize,
) {
    let fluid = inner.fluid;
    debug_assert_eq!(contact.len(), fluid.pos.len());
    let near: Vec<AtomicBool> = (0..walls.len()).map(|_| AtomicBool::new(false)).collect();
    (0..contact.len())
        .into_par_iter()
        .with_min_len(MIN_CHUNK)
        .for_each(|a| {
            for w in contact.others_of(a) {
                near[w].store(true, Ordering::Relaxed);
            }
        });
    let WallParticles {
        pos,
        vel,
        acc,
        pres,
        rho,
        vol,
        mass,
        vel_visc,
        normal,
        ..
    } = walls;
    let (pos, vel, acc, mass, normal) = (&*pos, &*vel, &*acc, &*mass, &*normal);
    pres.par_iter_mut()
        .zip(rho.par_iter_mut())
        .zip(vol.par_iter_mut())
        .zip(vel_visc.par_iter_mut())
        .enumerate()
        .with_min_len(MIN_CHUNK)
        .for_each(|(w, (((p_out, rho_out), vol_out), v_out))| {
            let mut sw = T::zero();
            let mut sp = T::zero();
            let mut srx = Vector::<T, D>::zeros();
            let mut sv = Vector::<T, D>::zeros();
            if near[w].load(Ordering::Relaxed) {
                inner
                    .grid
                    .for_each_neighbour(&pos[w], fluid.pos, |f, r, r2| {
                        let wk = kernel.w(r2.sqrt());
                        sw += wk;
                        sp += fluid.pres[f] * wk;
                        srx += r * (fluid.rho[f] * wk);
                        sv += fluid.vel[f] * wk;
                    });
            }
            if sw > T::zero() {
                let p = (sp + (gravity - acc[w]).dot(&srx)) / sw;
                let p_plus = if p > T::zero() { p } else { T::zero() };
                *p_out = if w < static_count && !faces_down(&normal[w], gravity) {
                    p
                } else {
                    p_plus
                };
                *rho_out = eos.density(p_plus, rho0);
                *vol_out = mass[w] / *rho_out;
                *v_out = vel[w] * T::of(2.0) - sv / sw;
            } else {
                *p_out = T::zero();
                *rho_out = rho0;
                *vol_out = mass[w] / rho0;
                *v_out = vel[w];
            }
        });
}

/// Whether a wall normal `n` (pointing into the fluid) lies within 60 degrees of `gravity`:
/// n . g >= cos(60 deg) |n| |g|, squared to avoid the roots. False without gravity and for a
/// zero normal.
fn faces_down<T: Real, const D: usize>(n: &Vector<T, D>, gravity: &Vector<T, D>) -> bool {
    let ng = n.dot(gravity);
    ng > T::zero() && ng * ng >= T::of(0.25) * gravity.norm_squared() * n.norm_squared()
}

#[cfg(test)]
mod tests {
    use super::faces_down;
    use crate::real::Vector;

    #[test]
    fn a_lid_faces_down_and_a_floor_or_a_side_wall_does_not() {
        let g = Vector::<f64, 2>::new(0.0, -9.81);
        let at = |deg: f64| {
            let a = deg.to_radians();
            Vector::<f64, 2>::new(a.sin(), -a.cos())
        };
        // Angles from straight down.
        assert!(faces_down(&at(0.0), &g));
        assert!(faces_down(&at(45.0), &g));
        assert!(faces_down(&at(59.0), &g));
        assert!(!faces_down(&at(61.0), &g));
        assert!(!faces_down(&at(90.0), &g));
        assert!(!faces_down(&at(180.0), &g));
        assert!(!faces_down(&Vector::zeros(), &g));
        assert!(!faces_down(&at(0.0), &Vector::zeros()));
        let g3 = Vector::<f32, 3>::new(0.0, 0.0, -9.81);
        assert!(faces_down(&Vector::<f32, 3>::new(0.0, 0.3, -1.0), &g3));
        assert!(!faces_down(&Vector::<f32, 3>::new(1.0, 0.0, -0.2), &g3));
    }
}
