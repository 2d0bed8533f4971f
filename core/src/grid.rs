//! Uniform cell grid for the neighbour search: cells of at least half the kernel support,
//! counting sort of particles by cell, and a gather loop over the 5^D cells around a point.
//! Periodic axes wrap with the image shift applied to the neighbour's position.
//!
//! Half-support cells: the 5^D block covers (5/4)^D of the support's square or cube where 3^D
//! cells of the full support cover (6/4)^D, so a walk tests 31% fewer candidates in 2D and
//! 42% fewer in 3D, for 5^(D-1) runs of cells along x instead of 3^(D-1). In 3D each run is
//! cut to the cells the support reaches (`CellGrid::for_each_run`), a third fewer again.
//!
//! The order in which neighbours are visited depends only on positions (cells in a fixed order,
//! particles in a cell by index), so sums are identical for any number of threads.

use crate::real::{Real, Vector};
use rayon::prelude::*;

/// Cells visited on each side of a point's cell along each axis (cells are half the support).
const REACH: usize = 2;

/// What the walk's trimming leaves on the safe side, in cells: far more than the rounding of a
/// position's cell coordinate (about 1e-7 of the coordinate in f32, so 1e-4 cells on a grid
/// a thousand cells long) and of the cut-off test.
const TRIM_MARGIN: f64 = 0.01;

/// Cell grid over a box, rebuilt from positions with a counting sort.
#[derive(Clone, Debug)]
pub struct CellGrid<T: Real, const D: usize> {
    origin: Vector<T, D>,
    inv_cell: Vector<T, D>,
    dims: [usize; D],
    strides: [usize; D],
    periodic: [bool; D],
    period: Vector<T, D>,
    support2: T,
    /// The support (m), for the walk's trimming.
    support_f64: f64,
    /// Cell size along each axis (m), for the walk's trimming.
    cell: [f64; D],
    /// cell_start[c]..cell_start[c + 1] indexes `sorted` for the particles of cell c.
    cell_start: Vec<u32>,
    /// Particle indices ordered by cell (stable within a cell).
    sorted: Vec<u32>,
    cell_of: Vec<u32>,
    /// With [`CellGrid::track_reach`]: per cell, whether a walk from it has a candidate.
    reached: Option<Vec<bool>>,
    /// What `new` was given (box corners, periodic axes), for [`CellGrid::with_support`].
    bounds: (Vec<f64>, Vec<f64>, Vec<bool>),
}

impl<T: Real, const D: usize> CellGrid<T, D> {
    /// Grid covering `[min, max]` with cells of at least half of `support`. A periodic axis is
    /// divided into whole cells over exactly its length (at least five, so that no neighbour
    /// is visited twice; the scene makes such an axis three supports long or more); other
    /// axes get two margin cells on each side.
    pub fn new(min: &[f64], max: &[f64], periodic: &[bool], support: f64) -> Self {
        let cell = 0.5 * support;
        let mut origin = Vector::<T, D>::zeros();
        let mut inv_cell = Vector::<T, D>::zeros();
        let mut period = Vector::<T, D>::zeros();
        let mut dims = [1usize; D];
        let mut sizes = [cell; D];
        let mut per = [false; D];
        for d in 0..D {
            let len = max[d] - min[d];
            if periodic.get(d).copied().unwrap_or(false) {
                let n = ((len / cell).floor() as usize).max(REACH * 2 + 1);
                dims[d] = n;
                origin[d] = T::of(min[d]);
                inv_cell[d] = T::of(n as f64 / len);
                sizes[d] = len / n as f64;
                period[d] = T::of(len);
                per[d] = true;
            } else {
                let n = (len / cell).ceil() as usize + 2 * REACH;
                dims[d] = n;
                origin[d] = T::of(min[d] - REACH as f64 * cell);
                inv_cell[d] = T::of(1.0 / cell);
            }
        }
        let mut strides = [1usize; D];
        for d in 1..D {
            strides[d] = strides[d - 1] * dims[d - 1];
        }
        let ncells = strides[D - 1] * dims[D - 1];
        CellGrid {
            origin,
            inv_cell,
            dims,
            strides,
            periodic: per,
            period,
            support2: T::of(support * support),
            support_f64: support,
            cell: sizes,
            cell_start: vec![0; ncells + 1],
            sorted: Vec::new(),
            cell_of: Vec::new(),
            reached: None,
            bounds: (min.to_vec(), max.to_vec(), periodic.to_vec()),
        }
    }

    /// Whether every cell is at least half the support wide, so that the 5^D block covers
    /// the support. Only a periodic axis shorter than 2.5 supports falls short (its cells
    /// divide its length into five).
    pub fn covers_its_support(&self) -> bool {
        self.cell
            .iter()
            .all(|&c| c >= 0.5 * self.support_f64 * (1.0 - 1e-12))
    }

    /// Bytes held by the grid's arrays.
    pub fn bytes(&self) -> usize {
        (self.cell_start.capacity() + self.sorted.capacity() + self.cell_of.capacity())
            * std::mem::size_of::<u32>()
            + self.reached.as_ref().map_or(0, Vec::capacity)
    }

    /// An empty grid over the same box for another support (reach tracking kept).
    pub fn with_support(&self, support: f64) -> Self {
        let mut g = Self::new(&self.bounds.0, &self.bounds.1, &self.bounds.2, support);
        if self.reached.is_some() {
            g.track_reach();
        }
        g
    }

    /// From the next [`CellGrid::rebuild`] on, keeps for every cell whether a walk from it
    /// meets any particle ([`CellGrid::reaches_any`]). For the wall grid, where most fluid
    /// particles have no wall within reach: their walk over 5^D empty cells is skipped. It
    /// costs one pass over the 5^D cells around each occupied cell per rebuild.
    pub fn track_reach(&mut self) {
        self.reached.get_or_insert_with(Vec::new);
    }

    /// False only when the grid tracks its reach and a walk from `x` would meet no particle
    /// (so [`CellGrid::for_each_run`] would give only empty runs).
    #[inline(always)]
    pub fn reaches_any(&self, x: &Vector<T, D>) -> bool {
        self.reached
            .as_ref()
            .is_none_or(|reached| reached[self.cell_index(x)])
    }

    /// Marks every cell within the walk's reach of an occupied cell: along each axis at most
    /// [`REACH`] cells away, across the seam of a periodic axis, as the walk goes.
    fn mark_reach(&mut self) {
        let Some(mut reached) = self.reached.take() else {
            return;
        };
        reached.clear();
        reached.resize(self.cells(), false);
        let side = 2 * REACH + 1;
        let block = side.pow(D as u32);
        for c in 0..self.cells() {
            if self.cell_start[c] == self.cell_start[c + 1] {
                continue;
            }
            let coord: [usize; D] = std::array::from_fn(|d| (c / self.strides[d]) % self.dims[d]);
            'block: for k in 0..block {
                let mut index = 0;
                let mut rest = k;
                for (d, &at) in coord.iter().enumerate() {
                    let n = self.dims[d] as isize;
                    let mut q = at as isize + (rest % side) as isize - REACH as isize;
                    rest /= side;
                    if q < 0 || q >= n {
                        if !self.periodic[d] {
                            continue 'block;
                        }
                        q = q.rem_euclid(n);
                    }
                    index += q as usize * self.strides[d];
                }
                reached[index] = true;
            }
        }
        self.reached = Some(reached);
    }

    /// Number of cells.
    pub fn cells(&self) -> usize {
        self.cell_start.len() - 1
    }

    #[inline(always)]
    fn coord(&self, x: &Vector<T, D>) -> [usize; D] {
        std::array::from_fn(|d| {
            // Truncation is floor for the non-negative values of in-range points; the cast
            // saturates negatives and NaN to 0 and the min clamps the top, so out-of-range
            // points land in an edge cell (the health check reports them).
            let c = ((x[d] - self.origin[d]) * self.inv_cell[d]).to_f64();
            (c as usize).min(self.dims[d] - 1)
        })
    }

    /// Linear cell index of a position.
    #[inline(always)]
    pub fn cell_index(&self, x: &Vector<T, D>) -> usize {
        let c = self.coord(x);
        (0..D).map(|d| c[d] * self.strides[d]).sum()
    }

    /// Counting sort of `positions` by cell: particles ordered by cell, and by index within
    /// a cell.
    ///
    /// That order is unique, so it does not depend on how the work is split: the cells are
    /// cut into one contiguous range per thread, and each task counts, sums and scatters the
    /// particles of its own range into its own part of `sorted` (it reads every particle's
    /// cell twice, but zeroes and sums only its cells, which outnumber the particles in a
    /// tank with air above the water). No phase of it is serial but the sum of one total
    /// per task.
    pub fn rebuild(&mut self, positions: &[Vector<T, D>]) {
        let n = positions.len();
        let mut cell_of = std::mem::take(&mut self.cell_of);
        cell_of.clear();
        cell_of.par_extend(
            positions
                .par_iter()
                .with_min_len(1024)
                .map(|x| self.cell_index(x) as u32),
        );
        let ncells = self.cells();
        let per = ncells.div_ceil(rayon::current_num_threads().max(1)).max(1);
        let (starts, end) = self.cell_start.split_at_mut(ncells);
        // Per range: the count of each cell, turned into its start within the range.
        let totals: Vec<u32> = starts
            .par_chunks_mut(per)
            .enumerate()
            .map(|(k, local)| {
                local.fill(0);
                let c0 = k * per;
                for &c in &cell_of {
                    let j = (c as usize).wrapping_sub(c0);
                    if j < local.len() {
                        local[j] += 1;
                    }
                }
                let mut run = 0u32;
                for s in local.iter_mut() {
                    let count = *s;
                    *s = run;
                    run += count;
                }
                run
            })
            .collect();
        self.sorted.resize(n, 0);
        let mut parts = Vec::with_capacity(totals.len());
        let mut rest = &mut self.sorted[..];
        let mut base = 0u32;
        for &t in &totals {
            let (part, tail) = std::mem::take(&mut rest).split_at_mut(t as usize);
            parts.push((base, part));
            rest = tail;
            base += t;
        }
        starts
            .par_chunks_mut(per)
            .zip(parts.into_par_iter())
            .enumerate()
            .for_each(|(k, (local, (base, out)))| {
                let c0 = k * per;
                // Scatter with the starts as cursors: each ends at the next cell's start.
                for (i, &c) in cell_of.iter().enumerate() {
                    let j = (c as usize).wrapping_sub(c0);
                    if j < local.len() {
                        out[local[j] as usize] = i as u32;
                        local[j] += 1;
                    }
                }
                for j in (1..local.len()).rev() {
                    local[j] = local[j - 1] + base;
                }
                local[0] = base;
            });
        end[0] = n as u32;
        self.cell_of = cell_of;
        self.mark_reach();
    }

    /// Particle indices in cell order (a permutation for reordering the particle store).
    pub fn order(&self) -> &[u32] {
        &self.sorted
    }

    /// Calls `f(b, r_ab, r2)` for every particle b of `positions` within the support of `x`
    /// (strictly closer than the support), where r_ab = x - x_b with periodic images resolved.
    /// `positions` must be the slice the grid was last rebuilt from. The point itself is
    /// included when it is in `positions` (r2 = 0); callers skip it.
    #[inline(always)]
    pub fn for_each_neighbour<F>(&self, x: &Vector<T, D>, positions: &[Vector<T, D>], mut f: F)
    where
        F: FnMut(usize, Vector<T, D>, T),
    {
        let support2 = self.support2;
        self.for_each_run(x, |run, shift| {
            for &b in run {
                let b = b as usize;
                // x - (x_b + shift): the image of b next to x.
                let r = x - positions[b] - shift;
                let r2 = r.norm_squared();
                if r2 < support2 {
                    f(b, r, r2);
                }
            }
        });
    }

    /// The squared kernel support the walk keeps pairs within (strictly).
    #[inline(always)]
    pub fn support2(&self) -> T {
        self.support2
    }

    /// The walk's trimming table for `x` in cell `c`: `gap2[d][o + REACH]` is the squared
    /// distance (m^2) from x to the band of cells at offset o along axis d, less
    /// [`TRIM_MARGIN`] of a cell, and zero for x's own cell. False (no trimming) when x lies
    /// outside its cell, i.e. outside the grid, clamped into an edge cell.
    #[inline(always)]
    fn gaps(&self, x: &Vector<T, D>, c: &[usize; D], gap2: &mut [[f64; 2 * REACH + 1]; D]) -> bool {
        for (d, g) in gap2.iter_mut().enumerate() {
            // Where x lies in its cell along d (0..1), as `coord` computes it.
            let frac = ((x[d] - self.origin[d]) * self.inv_cell[d]).to_f64() - c[d] as f64;
            if !(0.0..1.0).contains(&frac) {
                return false;
            }
            for (k, g) in g.iter_mut().enumerate() {
                let o = k as isize - REACH as isize;
                let cells = match o {
                    0 => 0.0,
                    o if o < 0 => frac - (o + 1) as f64 - TRIM_MARGIN,
                    o => o as f64 - frac - TRIM_MARGIN,
                };
                let m = cells.max(0.0) * self.cell[d];
                *g = m * m;
            }
        }
        true
    }

    /// Calls `f(run, shift)` for every run of candidate neighbours of `x`, in the order
    /// [`CellGrid::for_each_neighbour`] visits them: `run` holds particle indices (in the
    /// order of `sorted`), and `shift` is the periodic image shift, so that a candidate b's
    /// image next to x is x_b + shift. Candidates may lie outside the support.
    ///
    /// In 3D each row of cells along x is trimmed to the cells that the support reaches: a
    /// row whose band lies a support or more from `x` across the other axes is left empty,
    /// and a cell at either end of a row whose nearest point lies a support or more from `x`
    /// is left out (by a hundredth of a cell on the safe side, so no neighbour is lost to
    /// rounding). A cell left out holds only particles that the cut-off test rejects, so the
    /// neighbours, and their order, are those of the whole 5^3 block, and the walk tests
    /// about a third fewer candidates. A point outside the grid (clamped into an edge cell)
    /// walks the whole block, and so does every 2D walk: there trimming would leave out 14%
    /// of the candidates, too few to pay for the trimming.
    #[inline(always)]
    pub fn for_each_run<F>(&self, x: &Vector<T, D>, mut f: F)
    where
        F: FnMut(&[u32], Vector<T, D>),
    {
        let c = self.coord(x);
        // In 2D the trimming leaves out too few candidates (14%) to pay for itself (measured
        // 3-6% slower), so it is compiled for 3D only.
        let mut gap2 = [[0f64; 2 * REACH + 1]; D];
        let trim = D >= 3 && self.gaps(x, &c, &mut gap2);
        // Cells adjacent along x are adjacent in memory, so each row of up to five cells
        // along x is one contiguous run of `sorted`; only the 5^(D-1) rows are enumerated.
        let nx = self.dims[0] as isize;
        let cx = c[0] as isize;
        // Runs along x as (first cell, last cell, shift along x, offset of the first cell):
        // one run, or two when a periodic x axis wraps.
        let reach = REACH as isize;
        let mut runs = [(0usize, 0usize, T::zero(), 0isize); 2 * REACH + 1];
        let mut nruns = 0;
        if self.periodic[0] {
            for dx in -reach..=reach {
                let mut cd = cx + dx;
                let mut sh = T::zero();
                if cd < 0 {
                    cd += nx;
                    sh = -self.period[0];
                } else if cd >= nx {
                    cd -= nx;
                    sh = self.period[0];
                }
                // Merge with the previous run when contiguous and unshifted alike.
                if nruns > 0 && runs[nruns - 1].1 + 1 == cd as usize && runs[nruns - 1].2 == sh {
                    runs[nruns - 1].1 = cd as usize;
                } else {
                    runs[nruns] = (cd as usize, cd as usize, sh, dx);
                    nruns += 1;
                }
            }
        } else {
            let first = (cx - reach).max(0);
            runs[0] = (
                first as usize,
                (cx + reach).min(nx - 1) as usize,
                T::zero(),
                first - cx,
            );
            nruns = 1;
        }
        let support2 = self.support_f64 * self.support_f64;
        let mut off = [0usize; D]; // offsets of axes 1.. as 0..=2 REACH meaning -REACH..=REACH
        'rows: loop {
            let mut row = 0usize;
            let mut shift = Vector::<T, D>::zeros();
            let mut valid = true;
            let mut across2 = 0.0;
            for d in 1..D {
                let n = self.dims[d] as isize;
                let o = off[d] as isize - reach;
                across2 += gap2[d][off[d]];
                let mut cd = c[d] as isize + o;
                if cd < 0 || cd >= n {
                    if self.periodic[d] {
                        shift[d] = if cd < 0 {
                            -self.period[d]
                        } else {
                            self.period[d]
                        };
                        cd = cd.rem_euclid(n);
                    } else {
                        valid = false;
                    }
                }
                row += cd.max(0) as usize * self.strides[d];
            }
            // The offsets along x the support reaches in this row, counted without branches
            // (which way they go depends on where x lies in its cell, in no order a branch
            // predictor could learn): the gaps grow away from x's own column, so each end
            // moves in by the number of its cells out of reach. A row out of reach across
            // the other axes gets lo = 1 > hi: empty runs.
            let (mut lo, mut hi) = (-reach, reach);
            if trim {
                let gx = &gap2[0];
                let out = |g: f64| isize::from(across2 + g >= support2);
                let row_out = isize::from(across2 >= support2);
                lo += (0..REACH).map(|k| out(gx[k])).sum::<isize>() + row_out;
                hi -= (REACH + 1..=2 * REACH).map(|k| out(gx[k])).sum::<isize>();
            }
            if valid {
                for &(first, last, sx, dx) in &runs[..nruns] {
                    let end = dx + (last - first) as isize;
                    // b = a - 1 where nothing is left: an empty run, without a branch.
                    let a = dx.max(lo).min(end + 1);
                    let b = end.min(hi).max(a - 1);
                    shift[0] = sx;
                    let (s, e) = (
                        self.cell_start[row + first + (a - dx) as usize] as usize,
                        self.cell_start[row + first + (b + 1 - dx) as usize] as usize,
                    );
                    f(&self.sorted[s..e], shift);
                }
            }
            let mut d = 1;
            loop {
                if d == D {
                    break 'rows;
                }
                off[d] += 1;
                if off[d] <= 2 * REACH {
                    break;
                }
                off[d] = 0;
                d += 1;
            }
        }
    }

    /// [`CellGrid::wrap`] for a position kept in f64 (mixed precision).
    pub fn wrap_f64(&self, x: &mut Vector<f64, D>) {
        for d in 0..D {
            if self.periodic[d] {
                let l = self.period[d].to_f64();
                let o = self.origin[d].to_f64();
                if x[d] < o {
                    x[d] += l;
                } else if x[d] >= o + l {
                    x[d] -= l;
                }
            }
        }
    }

    /// Wraps a position into the periodic axes' range.
    #[inline(always)]
    pub fn wrap(&self, x: &mut Vector<T, D>) {
        for d in 0..D {
            if self.periodic[d] {
                let l = self.period[d];
                let o = self.origin[d];
                if x[d] < o {
                    x[d] += l;
                } else if x[d] >= o + l {
                    x[d] -= l;
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Small deterministic generator (xorshift) so the test needs no extra crate.
    struct Rng(u64);
    impl Rng {
        fn next(&mut self) -> f64 {
            self.0 ^= self.0 << 13;
            self.0 ^= self.0 >> 7;
            self.0 ^= self.0 << 17;
            (self.0 >> 11) as f64 / (1u64 << 53) as f64
        }
    }

    fn brute<T: Real, const D: usize>(
        x: &Vector<T, D>,
        pos: &[Vector<T, D>],
        support: f64,
        period: &[Option<f64>],
    ) -> Vec<usize> {
        let mut out = Vec::new();
        for (b, xb) in pos.iter().enumerate() {
            let mut r2 = 0.0;
            for d in 0..D {
                let mut dx = x[d].to_f64() - xb[d].to_f64();
                if let Some(l) = period[d] {
                    dx -= l * (dx / l).round();
                }
                r2 += dx * dx;
            }
            if r2 < support * support {
                out.push(b);
            }
        }
        out
    }

    fn check<T: Real, const D: usize>(seed: u64, periodic: bool, on_edges: bool) {
        let mut rng = Rng(seed);
        let (lo, hi, support) = (0.0, 1.0, 0.13);
        let per: Vec<bool> = (0..D).map(|d| periodic && d == 0).collect();
        let period: Vec<Option<f64>> = per
            .iter()
            .map(|&p| if p { Some(hi - lo) } else { None })
            .collect();
        let mut grid = CellGrid::<T, D>::new(&[lo; D], &[hi; D], &per, support);
        let pos: Vec<Vector<T, D>> = (0..600)
            .map(|i| {
                Vector::<T, D>::from_fn(|_, _| {
                    let u = rng.next();
                    if on_edges && i % 2 == 0 {
                        // exactly on cell boundaries and at the support distance grid
                        T::of((u * 7.0).floor() * support)
                    } else {
                        T::of(lo + u * (hi - lo) * 0.999)
                    }
                })
            })
            .collect();
        grid.rebuild(&pos);
        for x in &pos {
            let mut got = Vec::new();
            grid.for_each_neighbour(x, &pos, |b, r, r2| {
                assert!((r.norm_squared() - r2).abs() <= T::of(1e-6));
                got.push(b);
            });
            got.sort();
            let want = brute(x, &pos, support, &period);
            // A pair exactly at the support radius may fall either way after rounding; allow
            // only pairs whose distance is within rounding of the support to differ.
            let sym: Vec<usize> = got
                .iter()
                .filter(|b| !want.contains(b))
                .chain(want.iter().filter(|b| !got.contains(b)))
                .copied()
                .collect();
            for b in sym {
                let r = brute(x, &pos[b..=b], support * (1.0 + 1e-5), &period).len()
                    - brute(x, &pos[b..=b], support * (1.0 - 1e-5), &period).len();
                assert_eq!(r, 1, "neighbour {b} of {x:?} differs from brute force");
            }
        }
    }

    #[test]
    fn neighbours_match_brute_force() {
        for seed in [1u64, 7, 99] {
            check::<f64, 2>(seed, false, false);
            check::<f64, 3>(seed, false, false);
            check::<f32, 2>(seed, false, false);
            check::<f32, 3>(seed, false, false);
            check::<f64, 2>(seed, true, false);
            check::<f32, 3>(seed, true, false);
            check::<f64, 2>(seed, false, true);
            check::<f64, 3>(seed, true, true);
            check::<f32, 2>(seed, true, true);
        }
    }

    /// `reaches_any` is false only where the walk meets no candidate: a few clusters of
    /// particles (one across a periodic seam), probed on a fine lattice of points, some
    /// outside the box.
    fn reach_is_the_walk<const D: usize>(periodic: bool) {
        let mut rng = Rng(11);
        let per: Vec<bool> = (0..D).map(|d| periodic && d == 0).collect();
        let mut grid = CellGrid::<f64, D>::new(&[0.0; D], &[1.0; D], &per, 0.13);
        grid.track_reach();
        let centres = [[0.02; 3], [0.5, 0.9, 0.3], [0.97, 0.1, 0.8]];
        let pos: Vec<Vector<f64, D>> = (0..60)
            .map(|i| {
                let c = centres[i % 3];
                Vector::<f64, D>::from_fn(|d, _| c[d] + 0.03 * (rng.next() - 0.5))
            })
            .collect();
        grid.rebuild(&pos);
        let steps: usize = if D == 2 { 60 } else { 24 };
        let total = steps.pow(D as u32);
        let (mut with, mut without) = (0, 0);
        for k in 0..total {
            let mut rest = k;
            let x = Vector::<f64, D>::from_fn(|_, _| {
                let i = rest % steps;
                rest /= steps;
                -0.1 + 1.2 * i as f64 / (steps - 1) as f64
            });
            let mut candidates = 0;
            grid.for_each_run(&x, |run, _| candidates += run.len());
            // The reach covers the whole 5^D block, the walk only the cells the support
            // reaches in it: a point out of reach has no candidate.
            assert!(grid.reaches_any(&x) || candidates == 0, "at {x:?}");
            if candidates > 0 {
                with += 1;
            } else {
                without += 1;
            }
        }
        assert!(with > 0 && without > 0, "{with} {without}");
        // A grid that does not track its reach walks everywhere.
        let mut plain = CellGrid::<f64, D>::new(&[0.0; D], &[1.0; D], &per, 0.13);
        plain.rebuild(&pos);
        assert!(plain.reaches_any(&Vector::<f64, D>::from_element(0.5)));
    }

    /// The trimmed 3D walk tests fewer candidates than the whole 5^3 block holds (a uniform
    /// cloud: about a third fewer), the 2D walk all of the 5^2 block, and both find the same
    /// neighbours in the same order as a walk over the whole block.
    fn trimmed_walk<T: Real, const D: usize>() {
        let mut rng = Rng(5);
        let support = 0.1;
        let mut grid = CellGrid::<T, D>::new(&[0.0; D], &[1.0; D], &[false; D], support);
        let n = if D == 2 { 4000 } else { 20000 };
        let pos: Vec<Vector<T, D>> = (0..n)
            .map(|_| Vector::<T, D>::from_fn(|_, _| T::of(rng.next())))
            .collect();
        grid.rebuild(&pos);
        let (mut trimmed, mut block) = (0usize, 0usize);
        for x in pos.iter().take(500) {
            let cx = grid.coord(x);
            // The whole block's candidates in the walk's order: rows along the last axes,
            // cells along x, particles in cell order.
            let mut whole = Vec::new();
            for &b in &grid.sorted {
                let cb = grid.coord(&pos[b as usize]);
                if (0..D).all(|d| cb[d].abs_diff(cx[d]) <= REACH) {
                    whole.push(((1..D).rev().map(|d| cb[d]).collect::<Vec<_>>(), cb[0], b));
                }
            }
            whole.sort();
            block += whole.len();
            let mut walked = Vec::new();
            grid.for_each_run(x, |run, _| walked.extend_from_slice(run));
            trimmed += walked.len();
            let keep = |b: &u32| (*x - pos[*b as usize]).norm_squared() < grid.support2;
            let want: Vec<u32> = whole.iter().map(|w| w.2).filter(keep).collect();
            let got: Vec<u32> = walked.iter().copied().filter(keep).collect();
            assert_eq!(got, want, "at {x:?}");
        }
        let ratio = trimmed as f64 / block as f64;
        if D == 2 {
            assert_eq!(trimmed, block);
        } else {
            assert!(ratio < 0.75, "{trimmed} of {block} candidates ({ratio:.3})");
        }
    }

    #[test]
    fn the_walk_skips_the_cells_out_of_reach() {
        trimmed_walk::<f64, 2>();
        trimmed_walk::<f32, 2>();
        trimmed_walk::<f64, 3>();
        trimmed_walk::<f32, 3>();
    }

    #[test]
    fn the_reach_is_where_the_walk_meets_particles() {
        reach_is_the_walk::<2>(false);
        reach_is_the_walk::<2>(true);
        reach_is_the_walk::<3>(false);
        reach_is_the_walk::<3>(true);
    }

    /// The sort in one range per thread gives the unique (cell, index) order, the same for
    /// any thread count, and the cell starts that go with it.
    #[test]
    fn the_sort_is_by_cell_then_index_for_any_thread_count() {
        let mut rng = Rng(7);
        // Some particles outside the box land in its edge cells.
        let pos: Vec<Vector<f64, 2>> = (0..2000)
            .map(|_| Vector::<f64, 2>::from_fn(|_, _| -0.1 + 1.2 * rng.next()))
            .collect();
        let sorted_with = |threads: usize| {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .expect("a pool");
            let mut grid = CellGrid::<f64, 2>::new(&[0.0; 2], &[1.0; 2], &[false; 2], 0.13);
            pool.install(|| grid.rebuild(&pos));
            (grid.sorted.clone(), grid.cell_start.clone())
        };
        let mut grid = CellGrid::<f64, 2>::new(&[0.0; 2], &[1.0; 2], &[false; 2], 0.13);
        let mut expected: Vec<(usize, u32)> = pos
            .iter()
            .enumerate()
            .map(|(i, x)| (grid.cell_index(x), i as u32))
            .collect();
        expected.sort_unstable();
        let expected_order: Vec<u32> = expected.iter().map(|e| e.1).collect();
        grid.rebuild(&pos);
        for c in 0..grid.cells() {
            let members =
                &grid.sorted[grid.cell_start[c] as usize..grid.cell_start[c + 1] as usize];
            assert!(
                members
                    .iter()
                    .all(|&i| grid.cell_index(&pos[i as usize]) == c)
            );
        }
        for threads in [1, 2, 3, 8] {
            let (order, starts) = sorted_with(threads);
            assert_eq!(order, expected_order, "{threads} threads");
            assert_eq!(starts, grid.cell_start, "{threads} threads");
        }
    }
}
