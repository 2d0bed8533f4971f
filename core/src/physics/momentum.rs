//! Momentum pass: pressure, body force, laminar and artificial viscosity over inner pairs;
//! dummy-wall pressure, wall viscosity (no-slip) and the wall repulsion over contact pairs.

use super::pair::{ContactTerms, WallPair};
use super::{Contact, FluidView, Inner, MIN_CHUNK, pair};
use crate::kernel::Kernel;
use crate::real::{Real, Vector};
use crate::walk::{self, Axes, Row};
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
    let fluid = inner.fluid;
    debug_assert_eq!(inner.pairs.len(), fluid.pos.len());
    let terms = contact_terms::<T, D, LAMINAR, SCHEME, DUMMY>(c);
    out.par_iter_mut()
        .enumerate()
        .with_min_len(MIN_CHUNK)
        .for_each(|(a, out)| {
            let own = Own::of(&fluid, a);
            let mut acc = c.gravity - c.pressure_gradient * own.inv_rho;
            for p in inner.pairs.of(a, fluid.pos[a], fluid.pos) {
                let b = Listed {
                    fluid: &fluid,
                    b: p.b(),
                };
                fluid_pair::<T, D, LAMINAR, SCHEME>(&mut acc, c, &own, &b, p.r, p.f);
            }
            add_contact::<T, D, SCHEME>(&mut acc, c, &terms, &own, fluid.pos[a], a, contact);
            if SCHEME != RIEMANN && c.own_cap > T::zero() {
                acc += own_pressure_correction::<T, D, DUMMY>(
                    c,
                    inner,
                    contact,
                    a,
                    own.p,
                    own.inv_rho,
                );
            }
            *out = acc;
        });
}

/// The contact terms of static walls, body shells and body keels, in that order.
fn contact_terms<
    T: Real,
    const D: usize,
    const LAMINAR: u8,
    const SCHEME: u8,
    const DUMMY: bool,
>(
    c: &MomentumConsts<T, D>,
) -> [ContactTerms<T>; 3] {
    let static_terms = ContactTerms {
        dummy: DUMMY,
        laminar: LAMINAR > 0,
        eps2: c.eps2,
        strength: c.repulsion,
        r0: c.r0,
        riemann_c0: (SCHEME == RIEMANN).then_some(c.c0),
    };
    [
        static_terms,
        ContactTerms {
            r0: c.r0_body,
            ..static_terms
        },
        ContactTerms {
            r0: c.r0_keel,
            ..static_terms
        },
    ]
}

/// Adds fluid particle a's wall terms (`pair::wall_contact`) over its contact pairs.
#[inline(always)]
fn add_contact<T: Real, const D: usize, const SCHEME: u8>(
    acc: &mut Vector<T, D>,
    c: &MomentumConsts<T, D>,
    [static_terms, body_terms, keel_terms]: &[ContactTerms<T>; 3],
    own: &Own<T, D>,
    x_a: Vector<T, D>,
    a: usize,
    contact: Contact<'_, T, D>,
) {
    let walls = contact.walls;
    let (va, rho_a, inv_rho_a, p_a, mu_a) = (own.v, own.rho, own.inv_rho, own.p, own.mu);
    for p in contact.pairs.of(a, x_a, walls.pos) {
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
            static_terms
        } else if walls.mass[w] == T::zero() {
            keel_terms
        } else {
            body_terms
        };
        pair::wall_contact(acc, terms, &pair);
    }
}

/// Where the walk by cell (`walk`) finds the fluid's neighbours.
#[derive(Clone, Copy)]
pub struct WalkView<'a, T: Real, const D: usize> {
    /// Per-axis copies of the current positions and velocities.
    pub axes: &'a Axes<T>,
    /// Particle a's rows are rows[row_start[a]..row_start[a + 1]] (`walk::WalkState`).
    pub row_start: &'a [u32],
    /// The rows.
    pub rows: &'a [Row],
    /// The image shifts the rows index.
    pub shifts: &'a [Vector<T, D>],
}

/// [`run`] with the fluid-fluid sums taken by the walk by cell (`walk`) rather than from the
/// pair list: the same terms (`fluid_pair`), with F_ab from `kernel`, added in the walk's
/// order. The caller has checked `walk::vector_units()`, that the rows of `walk` belong to
/// the fluid as it is numbered (`walk::WalkState::gather`), that it holds at least 16
/// particles, and that the own-pressure cap is off.
pub fn run_walk<
    T: Real,
    K: Kernel<T>,
    const D: usize,
    const LAMINAR: u8,
    const SCHEME: u8,
    const DUMMY: bool,
>(
    c: &MomentumConsts<T, D>,
    kernel: &K,
    inner: Inner<'_, T, D>,
    contact: Contact<'_, T, D>,
    walk: WalkView<'_, T, D>,
    out: &mut [Vector<T, D>],
) {
    let terms = contact_terms::<T, D, LAMINAR, SCHEME, DUMMY>(c);
    let fluid = inner.fluid;
    assert!(fluid.pos.len() >= 16 && walk.row_start.len() == fluid.pos.len() + 1);
    assert!(walk::vector_units());
    let lanes_f32 = std::mem::size_of::<T>() == 4;
    out.par_chunks_mut(MIN_CHUNK)
        .enumerate()
        .for_each(|(k, chunk)| {
            let pass = (c, kernel, &terms, fluid, contact, walk);
            // SAFETY: the CPU has the units these functions are compiled for (asserted above
            // through `walk::vector_units`).
            #[cfg(target_arch = "x86_64")]
            unsafe {
                if lanes_f32 {
                    walk_chunk::<T, K, D, LAMINAR, SCHEME, 16>(k * MIN_CHUNK, chunk, pass);
                } else {
                    walk_chunk::<T, K, D, LAMINAR, SCHEME, 8>(k * MIN_CHUNK, chunk, pass);
                }
            }
            #[cfg(not(target_arch = "x86_64"))]
            let _ = (k, chunk, pass, lanes_f32);
        });
}

/// What a chunk of the walk reads.
type WalkPass<'p, 'a, T, K, const D: usize> = (
    &'p MomentumConsts<T, D>,
    &'p K,
    &'p [ContactTerms<T>; 3],
    FluidView<'a, T, D>,
    Contact<'a, T, D>,
    WalkView<'a, T, D>,
);

/// The accelerations of the fluid particles first.. into `out`, `L` lanes at a time.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,avx512dq,avx512vl,avx2,fma")]
unsafe fn walk_chunk<
    T: Real,
    K: Kernel<T>,
    const D: usize,
    const LAMINAR: u8,
    const SCHEME: u8,
    const L: usize,
>(
    first: usize,
    out: &mut [Vector<T, D>],
    (c, kernel, terms, fluid, contact, walk): WalkPass<'_, '_, T, K, D>,
) {
    let n = fluid.pos.len();
    // A copy, so that its constants are locals: read through the reference, a load under
    // the lanes' mask compiles to a gather.
    let kernel = *kernel;
    let lane = walk::lane_numbers::<T, L>();
    for (k, out) in out.iter_mut().enumerate() {
        let a = first + k;
        let own = Own::of(&fluid, a);
        let x_a = fluid.pos[a];
        let mut sums = [[T::zero(); L]; D];
        let rows = &walk.rows[walk.row_start[a] as usize..walk.row_start[a + 1] as usize];
        for row in rows {
            // The image of x_a next to this row's particles.
            let x = x_a - walk.shifts[row.shift as usize];
            walk::for_each_window::<T, L>(
                row.first as usize,
                row.end as usize,
                n,
                |start, lo, hi| {
                    let me = if (start..start + L).contains(&a) {
                        T::of((a - start) as f64)
                    } else {
                        -T::one()
                    };
                    let win = Window::<T, D, L>::at(&fluid, walk.axes, start);
                    for l in 0..L {
                        let r = Vector::<T, D>::from_fn(|d, _| x[d] - win.pos[d][l]);
                        let r2 = r.norm_squared();
                        let f = if lane[l] >= lo && lane[l] < hi && lane[l] != me {
                            kernel.f(r2.sqrt())
                        } else {
                            T::zero()
                        };
                        let mut t = Vector::<T, D>::zeros();
                        fluid_pair::<T, D, LAMINAR, SCHEME>(
                            &mut t,
                            c,
                            &own,
                            &Lane { win: &win, l },
                            r,
                            f,
                        );
                        for d in 0..D {
                            sums[d][l] += t[d];
                        }
                    }
                },
            );
        }
        let mut acc = c.gravity - c.pressure_gradient * own.inv_rho;
        for d in 0..D {
            for s in sums[d] {
                acc[d] += s;
            }
        }
        add_contact::<T, D, SCHEME>(&mut acc, c, terms, &own, x_a, a, contact);
        *out = acc;
    }
}

/// L consecutive fluid particles' fields, from `start`.
struct Window<'a, T: Real, const D: usize, const L: usize> {
    pos: [&'a [T; L]; D],
    vel: [&'a [T; L]; D],
    rho: &'a [T; L],
    pres: &'a [T; L],
    vol: &'a [T; L],
    visc: &'a [T; L],
    mass: &'a [T; L],
    material: &'a [u16; L],
}

impl<'a, T: Real, const D: usize, const L: usize> Window<'a, T, D, L> {
    #[inline(always)]
    fn at(fluid: &FluidView<'a, T, D>, axes: &'a Axes<T>, start: usize) -> Self {
        Window {
            pos: std::array::from_fn(|d| walk::window(&axes.pos[d], start)),
            vel: std::array::from_fn(|d| walk::window(&axes.vel[d], start)),
            rho: walk::window(fluid.rho, start),
            pres: walk::window(fluid.pres, start),
            vol: walk::window(fluid.vol, start),
            visc: walk::window(fluid.visc, start),
            mass: walk::window(fluid.mass, start),
            material: walk::window(fluid.material, start),
        }
    }
}

/// Lane l of a window, as the pair terms read it.
struct Lane<'w, 'a, T: Real, const D: usize, const L: usize> {
    win: &'w Window<'a, T, D, L>,
    l: usize,
}

impl<T: Real, const D: usize, const L: usize> Neighbour<T, D> for Lane<'_, '_, T, D, L> {
    #[inline(always)]
    fn vel(&self) -> Vector<T, D> {
        Vector::<T, D>::from_fn(|d, _| self.win.vel[d][self.l])
    }
    #[inline(always)]
    fn rho(&self) -> T {
        self.win.rho[self.l]
    }
    #[inline(always)]
    fn pres(&self) -> T {
        self.win.pres[self.l]
    }
    #[inline(always)]
    fn vol(&self) -> T {
        self.win.vol[self.l]
    }
    #[inline(always)]
    fn visc(&self) -> T {
        self.win.visc[self.l]
    }
    #[inline(always)]
    fn mass(&self) -> T {
        self.win.mass[self.l]
    }
    #[inline(always)]
    fn material(&self) -> u16 {
        self.win.material[self.l]
    }
}

/// What the fluid-pair terms read of particle a.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Own<T: Real, const D: usize> {
    v: Vector<T, D>,
    rho: T,
    inv_rho: T,
    p: T,
    mu: T,
    material: u16,
}

impl<T: Real, const D: usize> Own<T, D> {
    #[inline(always)]
    pub(crate) fn of(fluid: &FluidView<'_, T, D>, a: usize) -> Self {
        let rho = fluid.rho[a];
        Own {
            v: fluid.vel[a],
            rho,
            inv_rho: T::one() / rho,
            p: fluid.pres[a],
            mu: fluid.visc[a],
            material: fluid.material[a],
        }
    }
}

/// What the fluid-pair terms read of neighbour b, read only where a term needs it: from the
/// fluid's arrays for a listed pair ([`Listed`]), from a window of the walk by cell for a
/// lane (`walk`).
pub(crate) trait Neighbour<T: Real, const D: usize> {
    fn vel(&self) -> Vector<T, D>;
    fn rho(&self) -> T;
    fn pres(&self) -> T;
    fn vol(&self) -> T;
    fn visc(&self) -> T;
    fn mass(&self) -> T;
    fn material(&self) -> u16;
}

/// Neighbour b of a listed pair.
pub(crate) struct Listed<'a, 'f, T: Real, const D: usize> {
    pub(crate) fluid: &'a FluidView<'f, T, D>,
    pub(crate) b: usize,
}

impl<T: Real, const D: usize> Neighbour<T, D> for Listed<'_, '_, T, D> {
    #[inline(always)]
    fn vel(&self) -> Vector<T, D> {
        self.fluid.vel[self.b]
    }
    #[inline(always)]
    fn rho(&self) -> T {
        self.fluid.rho[self.b]
    }
    #[inline(always)]
    fn pres(&self) -> T {
        self.fluid.pres[self.b]
    }
    #[inline(always)]
    fn vol(&self) -> T {
        self.fluid.vol[self.b]
    }
    #[inline(always)]
    fn visc(&self) -> T {
        self.fluid.visc[self.b]
    }
    #[inline(always)]
    fn mass(&self) -> T {
        self.fluid.mass[self.b]
    }
    #[inline(always)]
    fn material(&self) -> u16 {
        self.fluid.material[self.b]
    }
}

/// Adds the fluid pair a-b's terms to `acc`: the pressure term (or the Riemann one), the
/// laminar viscosity and the artificial viscosity, as `LAMINAR` and `SCHEME` select (see
/// [`run`]). `r` = x_a - x_b and `f` = F_ab. Every term is proportional to `f`, so a pair
/// with `f` = 0 adds zeros.
#[inline(always)]
pub(crate) fn fluid_pair<T: Real, const D: usize, const LAMINAR: u8, const SCHEME: u8>(
    acc: &mut Vector<T, D>,
    c: &MomentumConsts<T, D>,
    a: &Own<T, D>,
    b: &impl Neighbour<T, D>,
    r: Vector<T, D>,
    f: T,
) {
    let vol_b = b.vol();
    let v_ab = a.v - b.vel();
    if SCHEME == RIEMANN {
        // Two particles at one point (a splash in f32) have no pair direction.
        let dist = r.norm_squared().sqrt();
        let approach = if dist > T::zero() {
            -v_ab.dot(&r) / dist
        } else {
            T::zero()
        };
        let p_star = pair::riemann_pressure(a.p, b.pres(), a.rho, b.rho(), c.c0, approach);
        *acc += pair::pressure(vol_b, p_star, p_star, a.inv_rho, f, &r);
    } else {
        *acc += pair::pressure(vol_b, a.p, b.pres(), a.inv_rho, f, &r);
    }
    if LAMINAR > 0 || SCHEME == ARTIFICIAL {
        let r2 = r.norm_squared();
        let inv_r2e = T::one() / (r2 + c.eps2);
        if LAMINAR > 0 {
            *acc += pair::laminar(
                vol_b,
                mu_sum::<T, LAMINAR>(a.mu, b.visc(), b.material() == a.material),
                a.inv_rho,
                f,
                r2,
                inv_r2e,
                &v_ab,
            );
        }
        if SCHEME == ARTIFICIAL {
            *acc += pair::artificial(
                b.mass(),
                (a.rho, b.rho()),
                c.alpha_c0_h,
                &pair::PairGeometry { r, f },
                inv_r2e,
                &v_ab,
            );
        }
    }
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
