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
    /// K |g_z| h of the own-pressure cap ([`own_pressure`]; 0: off).
    pub own_cap: T,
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

/// Kernel fill trace(L) / D (1 in a full kernel, about 0.6 on a free surface) at or above
/// which a particle's own pressure is capped ([`own_pressure`]): the fill below which the
/// shifting pass counts a particle as near a free surface.
pub const CAP_FILL: f64 = super::shifting::NEAR_SURFACE;

/// The pressure a particle carries in the zeroth-order part of the symmetric pressure term.
///
/// The symmetric term splits as
///   -sum_b V_b (p_a + p_b) / rho_a grad_a W_ab
///     = -sum_b V_b (p_b - p_a) / rho_a grad_a W_ab - 2 p_a / rho_a sum_b V_b grad_a W_ab.
/// The first part is the pressure gradient; the second vanishes in a full, ordered kernel and
/// otherwise pushes the particle towards an even spacing with a strength that grows with its
/// own pressure. Deep in the fluid that strength resists the rearrangements of the particles
/// that a slow flow needs (measured on the lock exchange of the suite: a uniform 4 kPa added
/// to every pressure, which leaves the physics of a closed box as it is, slows the heavy
/// current threefold and the light one twofold).
///
/// With `set own_pressure_cap K` a particle with a full kernel keeps
/// P_a = clamp(p_a, 0, K rho_a |g| h) there in place of p_a, the same for all its pairs, fluid
/// and wall, so that the zeroth-order part stays balanced. Full means
/// `fill` = trace(L) = -sum_b V_b F_ab |x_ab|^2 of at least [`CAP_FILL`] D, counting the fluid
/// and the wall particles whose pressure term runs. A particle near a free surface keeps p_a:
/// there its zeroth-order part carries the pressure of the missing exterior. The lower clamp
/// is the tensile-instability control of Sun et al. (2017, delta-plus-SPH).
///
/// What it changes: the pair force is no longer antisymmetric where the cap acts, so momentum
/// is conserved only to the order of the kernel's disorder there; and the lattice is held
/// less stiffly (the 2D still tank of the suite at K = 1: worst particle pressure error 3.4%
/// against 0.85% without; at K = 3: 0.75%).
#[inline(always)]
pub fn own_pressure<T: Real>(p_a: T, cap: T, fill: T, dim: usize) -> T {
    if fill >= T::of(CAP_FILL * dim as f64) {
        p_a.min(cap).max(T::zero())
    } else {
        p_a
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
            for p in inner.pairs.of(a, fluid.pos[a], fluid.pos) {
                let (b, r, f) = (p.b(), p.r, p.f);
                let vol_b = fluid.vol[b];
                let v_ab = va - fluid.vel[b];
                if SCHEME == RIEMANN {
                    // Two particles at one point (a splash in f32) have no pair direction.
                    let dist = p.dist();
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
                            &pair::PairGeometry { r, f },
                            inv_r2e,
                            &v_ab,
                        );
                    }
                }
            }
            for p in contact.pairs.of(a, fluid.pos[a], walls.pos) {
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
            if SCHEME != RIEMANN && c.own_cap > T::zero() {
                acc += own_pressure_correction::<T, D, DUMMY>(c, inner, contact, a, p_a, inv_rho_a);
            }
            *out = acc;
        });
}

/// The change `own_pressure` makes to particle a's acceleration: the sums above took p_a in
/// the zeroth-order part, which should have carried P_a, so this adds
/// 2 (p_a - P_a) / rho_a sum_b V_b grad_a W_ab over the pairs whose pressure term ran (fluid,
/// and dummy-wall particles with p_w >= 0, as `pair::wall_contact`). A second walk over the
/// pairs, so scenes without the cap pay nothing in the main loop.
fn own_pressure_correction<T: Real, const D: usize, const DUMMY: bool>(
    c: &MomentumConsts<T, D>,
    inner: Inner<'_, T, D>,
    contact: Contact<'_, T, D>,
    a: usize,
    p_a: T,
    inv_rho_a: T,
) -> Vector<T, D> {
    let (fluid, walls) = (inner.fluid, contact.walls);
    let mut grad = Vector::<T, D>::zeros();
    let mut fill = T::zero();
    for p in inner.pairs.of(a, fluid.pos[a], fluid.pos) {
        let vol_f = fluid.vol[p.b()] * p.f;
        grad += p.r * vol_f;
        fill -= vol_f * p.r2();
    }
    for p in contact.pairs.of(a, fluid.pos[a], walls.pos) {
        let w = p.b();
        let vol_f = walls.vol[w] * p.f;
        // Only the wall particles whose pressure term ran fill the kernel: a repulsive wall,
        // or a dummy one above the water, is to the pressure term what a free surface is.
        if DUMMY && walls.pres[w] >= T::zero() {
            grad += p.r * vol_f;
            fill -= vol_f * p.r2();
        }
    }
    let own = own_pressure(p_a, c.own_cap * fluid.rho[a], fill, D);
    grad * (T::of(2.0) * (p_a - own) * inv_rho_a)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn own_pressure_is_capped_only_in_a_full_kernel() {
        let full = 2.0; // 2D, fill 1
        assert_eq!(own_pressure(100.0f64, 300.0, full, 2), 100.0);
        assert_eq!(own_pressure(900.0f64, 300.0, full, 2), 300.0);
        assert_eq!(own_pressure(-50.0f64, 300.0, full, 2), 0.0);
        // Near a free surface (fill 0.9 < CAP_FILL) the particle keeps its own pressure.
        assert_eq!(own_pressure(900.0f64, 300.0, 1.8, 2), 900.0);
        assert_eq!(own_pressure(-50.0f32, 300.0, 2.7, 3), -50.0);
    }
}
