//! Continuity pass with density diffusion (inner pairs) and dummy walls (contact pairs).

use super::{FluidView, MIN_CHUNK, WallView, pair};
use crate::grid::CellGrid;
use crate::kernel::Kernel;
use crate::real::{Real, Vector};
use rayon::prelude::*;

/// Constants of the continuity pass.
#[derive(Clone, Copy, Debug)]
pub struct ContinuityConsts<'a, T: Real, const D: usize> {
    /// 2 delta h c0 (density diffusion).
    pub diffusion: T,
    /// rho0 / c0^2 per material (hydrostatic part of the diffusion).
    pub hydro: &'a [T],
    /// rho0 per material.
    pub rho0: &'a [T],
    /// Vertical body acceleration (the hydrostatic part of the diffusion).
    pub gravity: Vector<T, D>,
}

/// drho_a/dt for every fluid particle into `out`.
///
/// `DIFFUSION`: delta-SPH within a phase; `DUMMY`: walls take part as particles moving with
/// the wall's velocity and with the density of their extrapolated pressure (Adami et al. 2012).
#[allow(clippy::too_many_arguments)]
pub fn run<T: Real, K: Kernel<T>, const D: usize, const DIFFUSION: bool, const DUMMY: bool>(
    kernel: &K,
    c: &ContinuityConsts<'_, T, D>,
    fluid: FluidView<'_, T, D>,
    fgrid: &CellGrid<T, D>,
    walls: WallView<'_, T, D>,
    wgrid: &CellGrid<T, D>,
    out: &mut [T],
) {
    out.par_iter_mut()
        .enumerate()
        .with_min_len(MIN_CHUNK)
        .for_each(|(a, out)| {
            let xa = fluid.pos[a];
            let va = fluid.vel[a];
            let rho_a = fluid.rho[a];
            let mat_a = fluid.material[a];
            let hydro = c.hydro[mat_a as usize];
            let rho0 = c.rho0[mat_a as usize];
            let mut d = T::zero();
            fgrid.for_each_neighbour(&xa, fluid.pos, |b, r, r2| {
                if b == a {
                    return;
                }
                let f = kernel.f(r2.sqrt());
                let vol_b = fluid.vol[b];
                d += pair::continuity(rho_a, vol_b, &(va - fluid.vel[b]), f, &r);
                if DIFFUSION && fluid.material[b] == mat_a {
                    d += pair::diffusion(
                        c.diffusion,
                        rho_a,
                        fluid.rho[b],
                        rho0,
                        hydro,
                        &c.gravity,
                        &r,
                        f,
                        vol_b,
                    );
                }
            });
            if DUMMY {
                wgrid.for_each_neighbour(&xa, walls.pos, |w, r, r2| {
                    let f = kernel.f(r2.sqrt());
                    let vol_w = walls.vol[w];
                    d += pair::continuity(rho_a, vol_w, &(va - walls.vel[w]), f, &r);
                });
            }
            *out = d;
        });
}
