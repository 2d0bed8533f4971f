//! Implicit laminar viscosity: one backward-Euler step of the Morris et al. (1997) viscous term,
//! solved by preconditioned conjugate gradients (faer).
//!
//! The explicit viscous limit dt <= C h^2 rho / eta makes a soil with eta_max = 1e3..1e5 Pa s
//! take hundreds of times more steps than the CFL limit. Split off the laminar term and solve
//!   v_a - dt sum_b k_ab (v_b - v_a) - dt sum_w k_aw (v~_w - v_a) = v*_a
//! with the Morris coefficient (eq. 8 of Morris, Fox & Zhu 1997, as in `pair::laminar`)
//!   k_ab = m_b mu_ab / (rho_a rho_b) (-F_ab) r^2 / (r^2 + eps^2) >= 0,
//! mu_ab = mu_a + mu_b (twice the harmonic mean across materials). Multiplied by m_a the system
//! is symmetric, since m_a k_ab = m_b k_ba, and positive definite (diagonally dominant with the
//! mass on the diagonal), so CG applies; the Jacobi preconditioner is the inverse diagonal.
//! Wall particles enter with their no-slip velocity v~_w taken from the state before the solve
//! (the Adami extrapolation is lagged), which keeps the operator symmetric; at steady state the
//! implicit and explicit terms have the same fixed point.
//!
//! Each velocity component is one solve with the same matrix. Rows are assembled and the matrix
//! is applied row by row in parallel, and the CG reductions run sequentially (faer `Par::Seq`),
//! so the result does not depend on the thread count.

use super::momentum::mu_sum;
use super::{Contact, Inner, pair};
use crate::real::{Real, Vector};
use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::matrix_free::conjugate_gradient::{
    CgParams, conjugate_gradient, conjugate_gradient_scratch,
};
use faer::matrix_free::{InitialGuessStatus, LinOp};
use faer::reborrow::ReborrowMut;
use faer::sparse::{SparseRowMat, SparseRowMatRef, SymbolicSparseRowMat};
use faer::{Col, Mat, MatMut, MatRef, Par};
use rayon::prelude::*;
use serde::Serialize;

/// Rows assembled per rayon task.
const ROWS_PER_TASK: usize = 1024;

/// Relative tolerance of each solve: the residual norm against the norm of the whole
/// right-hand side (all components), so that a component that is nearly zero everywhere is not
/// solved to noise. It is raised to the residual that storing the answer in the solver's
/// precision can cause, u || |A| |v*| || (u the unit roundoff, `Real::UNIT_ROUNDOFF`): below
/// that, CG iterations are undone by the rounding. It is the worst case (every rounding
/// error of one sign); a typical rounding leaves a few times less. In f64 that floor lies far
/// below 1e-9; in f32 it binds: on a stiff soil (eta_max = 1e5 Pa s) f32 solves needed 2.2
/// to 2.6 times the f64 iterations without it and 1.5 to 1.9 times with it, and stop at
/// residuals of up to 1.6e-5 of the right-hand side.
pub const TOLERANCE: f64 = 1e-9;

/// Most CG iterations per solve.
pub const MAX_ITERATIONS: usize = 2000;

/// Statistics of the implicit solves over a run (reported in run.json).
#[derive(Clone, Debug, Default, Serialize)]
pub struct SolveStats {
    /// Linear solves (one per velocity component per step).
    pub solves: u64,
    /// CG iterations, summed.
    pub iterations: u64,
    /// Most iterations of one solve.
    pub max_iterations: usize,
    /// Largest final residual relative to the right-hand side.
    pub max_residual: f64,
    /// Solves that stopped at the iteration limit or broke down (their last iterate is kept).
    pub failed: u64,
    /// Wall-clock seconds spent assembling the systems.
    pub assembly_seconds: f64,
    /// Wall-clock seconds spent in CG.
    pub cg_seconds: f64,
}

/// The assembled system: mass-weighted matrix M (I + dt K), its inverse diagonal, and the
/// right-hand sides (one column per component).
struct System {
    matrix: SparseRowMat<u32, f64>,
    inv_diag: Col<f64>,
    rhs: Mat<f64>,
    /// Per component j, || |A| |v*_j| ||_2: over u, the most residual that rounding each
    /// velocity by u |v| can cause.
    rounding: Vec<f64>,
}

/// Applies a CSR matrix row by row in parallel (each row is a fixed-order sum).
#[derive(Debug)]
struct ParallelCsr<'a>(SparseRowMatRef<'a, u32, f64>);

impl ParallelCsr<'_> {
    fn apply_column(&self, out: &mut [f64], x: &[f64]) {
        let m = self.0;
        let (ptr, cols, vals) = (m.symbolic().row_ptr(), m.symbolic().col_idx(), m.val());
        out.par_iter_mut()
            .enumerate()
            .with_min_len(ROWS_PER_TASK)
            .for_each(|(i, o)| {
                let mut s = 0.0;
                for k in ptr[i] as usize..ptr[i + 1] as usize {
                    s += vals[k] * x[cols[k] as usize];
                }
                *o = s;
            });
    }
}

impl LinOp<f64> for ParallelCsr<'_> {
    fn apply_scratch(&self, _rhs_ncols: usize, _par: Par) -> StackReq {
        StackReq::EMPTY
    }

    fn nrows(&self) -> usize {
        self.0.nrows()
    }

    fn ncols(&self) -> usize {
        self.0.ncols()
    }

    fn apply(&self, mut out: MatMut<'_, f64>, rhs: MatRef<'_, f64>, _par: Par, _st: &mut MemStack) {
        let n = self.0.nrows();
        for j in 0..rhs.ncols() {
            let x = rhs.col(j);
            let y = out.rb_mut().col_mut(j);
            if let (Some(x), Some(y)) = (x.try_as_col_major(), y.try_as_col_major_mut()) {
                self.apply_column(y.as_slice_mut(), x.as_slice());
            } else {
                // faer's work vectors are contiguous; this path is for strided views.
                let xs: Vec<f64> = (0..n).map(|i| rhs[(i, j)]).collect();
                let mut ys = vec![0.0; n];
                self.apply_column(&mut ys, &xs);
                for (i, v) in ys.into_iter().enumerate() {
                    out[(i, j)] = v;
                }
            }
        }
    }

    fn conj_apply(&self, out: MatMut<'_, f64>, rhs: MatRef<'_, f64>, par: Par, st: &mut MemStack) {
        // Real and symmetric.
        self.apply(out, rhs, par, st);
    }
}

/// Assembles the system for the current positions, densities and viscosities, with the fluid
/// view's velocities as v*. None when it has more entries than 32-bit indices hold.
fn assemble<T: Real, const D: usize, const MODE: u8>(
    eps2: T,
    dt: f64,
    inner: Inner<'_, T, D>,
    contact: Contact<'_, T, D>,
) -> Option<System> {
    let (fluid, walls) = (inner.fluid, contact.walls);
    let n = fluid.pos.len();
    let inv_r2e = |r2: T| T::one() / (r2 + eps2);
    struct Chunk<const D: usize> {
        counts: Vec<u32>,
        cols: Vec<u32>,
        vals: Vec<f64>,
        diag: Vec<f64>,
        rhs: Vec<[f64; D]>,
        abs_rows: Vec<[f64; D]>,
    }
    let starts: Vec<usize> = (0..n).step_by(ROWS_PER_TASK).collect();
    let chunks: Vec<Chunk<D>> = starts
        .par_iter()
        .map(|&start| {
            let end = (start + ROWS_PER_TASK).min(n);
            let mut c = Chunk {
                counts: Vec::with_capacity(end - start),
                cols: Vec::new(),
                vals: Vec::new(),
                diag: Vec::with_capacity(end - start),
                rhs: Vec::with_capacity(end - start),
                abs_rows: Vec::with_capacity(end - start),
            };
            for a in start..end {
                let m_a = fluid.mass[a].to_f64();
                let inv_rho_a = T::one() / fluid.rho[a];
                let mu_a = fluid.visc[a];
                let mat_a = fluid.material[a];
                let before = c.cols.len();
                let mut diag = m_a;
                let mut rhs = [0.0; D];
                let mut abs_row = [0.0; D];
                for (r, v) in rhs.iter_mut().zip(fluid.vel[a].iter()) {
                    *r = m_a * v.to_f64();
                }
                for p in inner.pairs.of(a, fluid.pos[a], fluid.pos) {
                    let (b, f, r2) = (p.b(), p.f, p.r2());
                    let mu = mu_sum::<T, MODE>(mu_a, fluid.visc[b], fluid.material[b] == mat_a);
                    let rate = pair::laminar_rate(fluid.vol[b], mu, inv_rho_a, f, r2, inv_r2e(r2));
                    let k = -dt * m_a * rate.to_f64();
                    c.cols.push(b as u32);
                    c.vals.push(-k);
                    diag += k;
                    for (s, v) in abs_row.iter_mut().zip(fluid.vel[b].iter()) {
                        *s += k.abs() * v.to_f64().abs();
                    }
                }
                for p in contact.pairs.of(a, fluid.pos[a], walls.pos) {
                    let (w, f, r2) = (p.b(), p.f, p.r2());
                    let rate = pair::laminar_rate(
                        walls.vol[w],
                        mu_a + mu_a,
                        inv_rho_a,
                        f,
                        r2,
                        inv_r2e(r2),
                    );
                    let k = -dt * m_a * rate.to_f64();
                    diag += k;
                    for (r, v) in rhs.iter_mut().zip(walls.vel_visc[w].iter()) {
                        *r += k * v.to_f64();
                    }
                }
                c.cols.push(a as u32);
                c.vals.push(diag);
                c.counts.push((c.cols.len() - before) as u32);
                c.diag.push(diag);
                c.rhs.push(rhs);
                for (s, v) in abs_row.iter_mut().zip(fluid.vel[a].iter()) {
                    *s += diag.abs() * v.to_f64().abs();
                }
                c.abs_rows.push(abs_row);
            }
            c
        })
        .collect();

    let nnz: usize = chunks.iter().map(|c| c.cols.len()).sum();
    if nnz > u32::MAX as usize {
        return None;
    }
    let mut row_ptr: Vec<u32> = Vec::with_capacity(n + 1);
    let mut cols = Vec::with_capacity(nnz);
    let mut vals = Vec::with_capacity(nnz);
    let mut inv_diag = Col::<f64>::zeros(n);
    let mut rhs = Mat::<f64>::zeros(n, D);
    let mut rounding = vec![0.0; D];
    row_ptr.push(0);
    let mut row = 0;
    for c in chunks {
        for (((&count, &d), r), a) in c.counts.iter().zip(&c.diag).zip(&c.rhs).zip(&c.abs_rows) {
            row_ptr.push(row_ptr[row] + count);
            inv_diag[row] = 1.0 / d;
            for (j, v) in r.iter().enumerate() {
                rhs[(row, j)] = *v;
            }
            for (s, v) in rounding.iter_mut().zip(a) {
                *s += v * v;
            }
            row += 1;
        }
        cols.extend_from_slice(&c.cols);
        vals.extend_from_slice(&c.vals);
    }
    let symbolic = SymbolicSparseRowMat::new_unsorted_checked(n, n, row_ptr, None, cols);
    Some(System {
        matrix: SparseRowMat::new(symbolic, vals),
        inv_diag,
        rhs,
        rounding: rounding.into_iter().map(f64::sqrt).collect(),
    })
}

/// Largest number of matrix entries the 32-bit indices hold; the builder refuses scenes whose
/// estimate (`entries_estimate`) exceeds it.
pub const MAX_ENTRIES: u64 = u32::MAX as u64;

/// Estimated matrix entries for `n` particles at rest spacing with the kernel support radius
/// `support_over_dp` (in spacings), with 50% margin for compression within the density band: n times the lattice
/// points in the support ball plus the diagonal.
pub fn entries_estimate(n: u64, support_over_dp: f64, dim: usize) -> u64 {
    let ball = if dim == 2 {
        std::f64::consts::PI * support_over_dp.powi(2)
    } else {
        4.0 / 3.0 * std::f64::consts::PI * support_over_dp.powi(3)
    };
    (n as f64 * (1.5 * ball + 1.0)).min(u64::MAX as f64) as u64
}

/// The velocities after the backward-Euler viscous step of length `dt`, starting from the fluid
/// view's velocities v* (the state after the explicit forces); `MODE` is the laminar mode of
/// the momentum pass (1: mu_a + mu_b; 2: harmonic mean across materials).
pub fn solve<T: Real, const D: usize, const MODE: u8>(
    eps2: T,
    dt: f64,
    inner: Inner<'_, T, D>,
    contact: Contact<'_, T, D>,
    stats: &mut SolveStats,
) -> Vec<Vector<T, D>> {
    let fluid = inner.fluid;
    let n = fluid.pos.len();
    let clock = std::time::Instant::now();
    let Some(sys) = assemble::<T, D, MODE>(eps2, dt, inner, contact) else {
        // Refused at build time by `entries_estimate`; counted, never silent.
        stats.failed += 1;
        return fluid.vel.to_vec();
    };
    stats.assembly_seconds += clock.elapsed().as_secs_f64();
    let clock = std::time::Instant::now();
    let op = ParallelCsr(sys.matrix.as_ref());
    let precond = sys.inv_diag.as_diagonal();
    let b_norm = sys.rhs.norm_l2();
    let params = CgParams {
        initial_guess: InitialGuessStatus::MaybeNonZero,
        abs_tolerance: TOLERANCE * b_norm,
        rel_tolerance: 0.0,
        max_iters: MAX_ITERATIONS,
        ..Default::default()
    };
    let mut mem = MemBuffer::new(conjugate_gradient_scratch(precond, &op, 1, Par::Seq));
    let mut out: Vec<Vector<T, D>> = fluid.vel.to_vec();
    let mut x = Mat::<f64>::zeros(n, 1);
    for j in 0..D {
        for (i, v) in fluid.vel.iter().enumerate() {
            x[(i, 0)] = v[j].to_f64();
        }
        let params = CgParams {
            abs_tolerance: params.abs_tolerance.max(T::UNIT_ROUNDOFF * sys.rounding[j]),
            ..params
        };
        let b = sys.rhs.as_ref().subcols(j, 1);
        let stack = MemStack::new(&mut mem);
        let result =
            conjugate_gradient(x.as_mut(), precond, &op, b, params, |_| {}, Par::Seq, stack);
        stats.solves += 1;
        match result {
            Ok(info) => {
                stats.iterations += info.iter_count as u64;
                stats.max_iterations = stats.max_iterations.max(info.iter_count);
                let rel = if b_norm > 0.0 {
                    info.abs_residual / b_norm
                } else {
                    0.0
                };
                stats.max_residual = stats.max_residual.max(rel);
            }
            Err(_) => {
                stats.failed += 1;
                stats.iterations += MAX_ITERATIONS as u64;
                stats.max_iterations = MAX_ITERATIONS;
            }
        }
        for (i, v) in out.iter_mut().enumerate() {
            v[j] = T::of(x[(i, 0)]);
        }
    }
    stats.cg_seconds += clock.elapsed().as_secs_f64();
    out
}
