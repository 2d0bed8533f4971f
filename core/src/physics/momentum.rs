//! Momentum pass: pressure, body force, laminar and artificial viscosity over inner pairs;
//! dummy-wall pressure, wall viscosity (no-slip) and the wall repulsion over contact pairs.

use super::pair::{ContactTerms, WallPair};
use super::{Contact, Inner, MIN_CHUNK, pair};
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
    /// Repulsion range r0 of static wall particles.
    pub r0: T,
    /// Repulsion range r0 of body shell particles.
    pub r0_body: T,
    /// Repulsion range r0 of body keel particles (those without mass).
    pub r0_keel: T,
    /// Index of the first body particle among the wall particles (static walls come first).
    pub first_body: usize,
    /// Sound speed c0 (the Riemann interface pressure).
    pub c0: T,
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

/// Pressure scheme of the momentum pass (its `SCHEME` parameter): the symmetric pressure
/// term alone.
pub const PLAIN: u8 = 0;
/// The symmetric pressure term with Monaghan's artificial viscosity.
pub const ARTIFICIAL: u8 = 1;
/// The Riemann interface pressure of Zhang, Hu & Adams (2017) in place of both.
pub const RIEMANN: u8 = 2;

/// Acceleration of every fluid particle into `out`.
///
/// `LAMINAR`: Morris viscosity (fluid and walls): 0 off, 1 with mu_a + mu_b, 2 with twice the
/// harmonic mean 4 mu_a mu_b / (mu_a + mu_b) for pairs of two materials; `SCHEME`: [`PLAIN`],
/// [`ARTIFICIAL`] or [`RIEMANN`]; `DUMMY`: wall particles enter the pressure sum with their
/// extrapolated pressure. The wall repulsion always acts where walls exist.
pub fn run<T: Real, const D: usize, const LAMINAR: u8, const SCHEME: u8, const DUMMY: bool>(
    c: &MomentumConsts<T, D>,
    inner: Inner<'_, T, D>,
    contact: Contact<'_, T, D>,
    out: &mut [Vector<T, D>],
) {
    let (fluid, walls) = (inner.fluid, contact.walls);
    debug_assert_eq!(inner.pairs.len(), fluid.pos.len());
    let mu_sum = mu_sum::<T, LAMINAR>;
    let static_terms = ContactTerms {
        dummy: DUMMY,
        laminar: LAMINAR > 0,
        eps2: c.eps2,
        strength: c.repulsion,
        r0: c.r0,
        riemann_c0: (SCHEME == RIEMANN).then_some(c.c0),
    };
    let body_terms = ContactTerms {
        r0: c.r0_body,
        ..static_terms
    };
    let keel_terms = ContactTerms {
        r0: c.r0_keel,
        ..static_terms
    };
    out.par_iter_mut()
        .enumerate()
        .with_min_len(MIN_CHUNK)
        .for_each(|(a, out)| {
            let va = fluid.vel[a];
            let rho_a = fluid.rho[a];
            let inv_rho_a = T::one() / rho_a;
            let p_a = fluid.pres[a];
            let mu_a = fluid.visc[a];
            let mat_a = fluid.material[a];
            let mut acc = c.gravity - c.pressure_gradient * inv_rho_a;
            for p in inner.pairs.of(a) {
                let (b, r, dist, f) = (p.b(), p.r, p.dist, p.f);
                let vol_b = fluid.vol[b];
                let v_ab = va - fluid.vel[b];
                if SCHEME == RIEMANN {
                    // Two particles at one point (a splash in f32) have no pair direction.
                    let approach = if dist > T::zero() {
                        -v_ab.dot(&r) / dist
                    } else {
                        T::zero()
                    };
                    let p_star = pair::riemann_pressure(
                        p_a,
                        fluid.pres[b],
                        rho_a,
                        fluid.rho[b],
                        c.c0,
                        approach,
                    );
                    acc += pair::pressure(vol_b, p_star, p_star, inv_rho_a, f, &r);
                } else {
                    acc += pair::pressure(vol_b, p_a, fluid.pres[b], inv_rho_a, f, &r);
                }
                if LAMINAR > 0 || SCHEME == ARTIFICIAL {
                    let r2 = p.r2();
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
                    if SCHEME == ARTIFICIAL {
                        acc += pair::artificial(
                            fluid.mass[b],
                            (rho_a, fluid.rho[b]),
                            c.alpha_c0_h,
                            &pair::PairGeometry { r, dist, f },
                            inv_r2e,
                            &v_ab,
                        );
                    }
                }
            }
            for p in contact.pairs.of(a) {
                let (w, r) = (p.b(), p.r);
                // No-slip: the wall particle's viscous velocity (its own for repulsive walls).
                let pair = WallPair {
                    vol_w: walls.vol[w],
                    p_a,
                    p_w: walls.pres[w],
                    inv_rho_a,
                    mu_a,
                    f: p.f,
                    r,
                    r2: p.r2(),
                    v_visc: va - walls.vel_visc[w],
                    rho_a,
                    rho_w: walls.rho[w],
                    // Only the Riemann wall term reads the normal: no loads for the others.
                    approach: if SCHEME == RIEMANN {
                        (walls.vel[w] - va).dot(&walls.normal[w])
                    } else {
                        T::zero()
                    },
                    has_normal: SCHEME == RIEMANN && walls.normal[w].norm_squared() > T::zero(),
                };
                let terms = if w < c.first_body {
                    &static_terms
                } else if walls.mass[w] == T::zero() {
                    &keel_terms
                } else {
                    &body_terms
                };
                pair::wall_contact(&mut acc, terms, &pair);
            }
            *out = acc;
        });
}
