//! Pair lists: the neighbours of every fluid particle, found once per step and read by every
//! pass at those positions (continuity, strain rate, momentum, implicit viscosity).
//!
//! Before, each pass walked the cell grid itself and recomputed r, |r| and F(|r|) for every
//! pair: the search and the kernel took about 70% of a step, and continuity and momentum did
//! both at the same positions. A list stores, per pair, the neighbour's index and
//! F_ab = W'(r)/r, in the order the grid visits them, so every sum adds the same terms in the
//! same order as the grid walk did: results are bitwise those of the walk, and do not depend
//! on the thread count (each particle's list is built by one task, in grid order).
//!
//! x_ab is not stored: a pass reads the pairs through [`PairList::of`], which takes it again
//! from the positions the list was built at, as x_a - x_b - shift (the periodic image's
//! shift, kept per pair only in a chunk that has one), the same operations as the build and so
//! the same bits. Every pass gathers b's velocity or volume anyway, and the positions sit
//! beside them in the cache, while a stored x_ab made the list 2 to 2.5 times larger;
//! once the lists outgrow the cache, the passes wait on the memory that streams them.
//!
//! With a skin (`skin`) the grid walk runs only now and then: it gathers every particle's
//! candidates within the support plus the skin, and each step lists the pairs among them
//! (`PairList::refresh_two`), which tests about half the candidates the walk does and skips
//! the walk's bookkeeping. The pairs are then in the candidates' order, the grid's at the
//! gather, which depends on the positions at the gather and not on how the work is split.
//!
//! The list is cut into chunks of [`CHUNK`] particles, each built by one task into its own
//! buffers (kept from step to step, so a step allocates nothing once the lists have grown),
//! which leaves no serial phase in the build.
//!
//! Each pair is listed, and its terms are evaluated, once from each of its particles. Each
//! could be evaluated once for both, the fluid terms being antisymmetric. That was built and
//! measured, and it was slower. It split every particle's candidates into b > a and b < a,
//! with a slot per upper candidate that its mirror names. The momentum pass then evaluated
//! a pair's term at its upper entry, stored it, and read it back at the lower entry
//! (`slidewave bench --spacings 0.01 --threads 1 --rounds 3` against this build, on a 2-core
//! AMD EPYC of family 26):
//! - particle-steps/s 0.84x in f32 and 0.75x in f64, and 0.92x / 0.79x when each chunk's
//!   terms were read back right after they were written;
//! - the momentum pass ran 13% fewer instructions, but the refresh ran 21-26% more, and
//!   the first-level cache misses rose by half. The stored terms are 16 bytes a pair in
//!   2D f64, written and read once per step: more than the evaluation they replace costs on
//!   a core that runs these passes at about five instructions per cycle.
//!
//! Nor do the pair loops pay for explicit vector gathers on that CPU. A standalone probe (not
//! kept) ran the momentum pass's fluid-pair terms (pressure, laminar and artificial
//! viscosity, x_ab from the positions, F_ab from the list) for 23,000 particles of a 2D
//! lattice at h = 1.5 dp, 25.5 pairs each in cell order, scalar against AVX-512 with one
//! particle's pairs 16 (f32) or 8 (f64) to a register and every neighbour field gathered
//! (`_mm512_mask_i32gather_ps/pd`). Best of 12 rounds of 50 passes each, in three sittings
//! with this machine's other runs paused: f32 0.95x, 1.10x and 1.22x; f64 0.88x, 0.68x and
//! 0.98x. The scalar loop took about 4 ns a pair in either precision. So the nine gathers a
//! pair needs cost about what the packed arithmetic saves, and f32 stays at f64's pace.
//!
//! A walk by cell does pay there, and it is the lead for f32 at 1.5 times f64. With the
//! particles sorted in the grid's order, each row of five half-support cells along x is one
//! contiguous range of indices, so a pass can read the candidates' fields with plain vector
//! loads and no list. Every candidate of the row is evaluated, with the kernel in the loop.
//! The kernel's clamp makes F zero beyond the support, and a lane past the row's end gets
//! F = 0 too, so nothing branches and nothing is compacted. A second standalone probe (not
//! kept) ran the same momentum terms for the same 23,000 particles. Per particle it walks
//! 54.8 candidates for 25.5 pairs (five rows of cells of h; 78.6 candidates with three rows
//! of cells of 2h). It keeps one partial sum per lane and adds the lanes at the end, so the
//! order of the sums still depends only on the positions. The loop is plain Rust, compiled
//! inside a `#[target_feature]` function: LLVM vectorises it there without intrinsics.
//! Against the list's scalar loop, with F read from the list (so the list's build is not
//! counted), in six sittings (one outlier of the list's timing left out):
//! - 2D f32: AVX-512, 16 lanes, 2.2-2.8x, and 2.1-2.4x with positions and velocities as
//!   plain [T; 2] pairs; AVX2, 8 lanes, 1.1-1.7x;
//! - 2D f64: AVX-512, 8 lanes, 1.1-1.7x, and 0.9-1.5x with [T; 2] pairs; AVX2 0.24-0.34x
//!   and the baseline x86-64 build (SSE2) 0.25-0.5x, so f64 needs AVX-512;
//! - 3D (23,040 particles, 94.6 pairs each, without the project's row trimming), AVX-512:
//!   f32 1.3-2.7x the f32 list, whose own timing in that probe (not in the project's
//!   `bench`) was slower than f64's; f64 0.7-1.0x.
//!
//! The continuity pass's terms as the dam break runs them (the density rate, delta-SPH, the
//! shift's concentration and density-gradient sums and its surface flag), 2D, with [T; 2]
//! pairs, in three sittings: f32 AVX-512 1.9-2.1x, AVX2 1.3-1.4x; f64 AVX-512 0.9-1.2x,
//! AVX2 0.7x. The lanes must be plain named arrays there: a first form that summed each
//! lane's terms through a small array did not vectorise (f64 0.1x).
//!
//! The gain survives the project's own types if the neighbours' positions and velocities
//! are read per axis. A third probe wrote the momentum loop with `WendlandC2::f`, the `pair`
//! functions and `Vector<T, D>` values built per lane, over 16 (f32) or 8 (f64) lanes, each
//! window of the row taken as fixed-size arrays, the last window of a row shifted back to
//! end at the row's end with the lanes already done masked by a comparison of floats. With
//! the positions and velocities read as the project's `Vector<T, D>` arrays, LLVM used
//! 256-bit vectors for f32, and the loop ran at 1.2-1.4x (f32) and 1.3-1.6x (f64); with
//! every lane's field read by index, at 0.2x. With per-axis copies of the positions and
//! velocities, it ran at 2.1-2.2x (f32) and 1.5-1.8x (f64), in three sittings.
//!
//! Where the 2D step's time goes today (`slidewave bench --spacings 0.01 --threads 1
//! --until 0.05`, f32 / f64): the lists' gather and refresh 27 / 30%, continuity 35 / 33%,
//! momentum 30 / 28%, walls 2%, the rest 5-7%. A walk by cell drops the refresh. If the
//! grid and the reorder keep 5% of the step, f32's step would take about 0.44 of today's
//! (2.3 times the particle-steps/s) and f64's 0.6 to 0.8 with the walk, or today's with
//! the list kept, so f32 would run at 1.5 to 2.6 times f64 in 2D on AVX-512, against 1.13
//! in the same run (2.66e6 / 2.35e6 particle-steps/s counting the walls). The solver's
//! momentum pass now walks at the probes' speed (below); the continuity pass does not walk
//! yet, and while it reads the list the refresh stays. To make the walk the default, every
//! test's figures must be measured again, since the sums add the same terms in another
//! order.
//!
//! Built into the solver's momentum pass (`walk`, `set pair_loops cells`), it first did not
//! pay. The 2D dam break of 4 m x 3 m at 0.02 m, to 0.3 s, one thread, against the list in
//! the same sitting:
//! - with each particle's rows found by the grid's walk at every step, from its position at
//!   the gather, in the skin's grid (cells of half the support plus the skin: 81 candidates a
//!   particle): the whole step 0.92-0.99x in f64 and 0.89-1.12x in f32 (two runs each); the
//!   momentum pass, from `perf`, 0.9x in f32;
//! - from the support's grid, reordered every step (55 candidates, as in the probes): the
//!   momentum pass 1.0x in f64 and 1.17x in f32 (`perf`);
//! - with the rows stored at the gather (the grid's walk, with its setup, left out of the
//!   step): the momentum pass 1.4x in f32 and 1.06x in f64;
//! - with the stored rows cut to their first and last particle within reach (as kept): 1.9x
//!   in f32 and 1.5x in f64, the probes' speed; the whole step 1.06x and 1.09x.
//!
//! On the way, the kernel read through a reference compiled to a masked gather of its
//! constant; a copy of the kernel mended it (the f64 step went from 0.86x to the first
//! figures above).

use crate::grid::CellGrid;
use crate::kernel::Kernel;
use crate::real::{Real, Vector};
use rayon::prelude::*;

/// log2 of the particles per chunk (64, as `physics::MIN_CHUNK`).
const CHUNK_BITS: u32 = 6;
/// Particles per chunk (and per build task).
pub const CHUNK: usize = 1 << CHUNK_BITS;

/// One pair a-b as a pass reads it ([`PairList::of`]).
#[derive(Clone, Copy, Debug)]
pub struct Pair<T: Real, const D: usize> {
    /// x_ab = x_a - x_b, with the periodic image of b next to a (m).
    pub r: Vector<T, D>,
    /// F_ab = W'(|x_ab|) / |x_ab|, so that grad_a W_ab = F_ab x_ab.
    pub f: T,
    /// Index of b in its particle set.
    pub other: u32,
}

impl<T: Real, const D: usize> Pair<T, D> {
    /// |x_ab|^2, as the grid walk computes it (the same value, bit for bit).
    #[inline(always)]
    pub fn r2(&self) -> T {
        self.r.norm_squared()
    }

    /// |x_ab| (m), as the list's kernel took it: sqrt of [`Pair::r2`].
    #[inline(always)]
    pub fn dist(&self) -> T {
        self.r2().sqrt()
    }

    /// Index of b.
    #[inline(always)]
    pub fn b(&self) -> usize {
        self.other as usize
    }
}

/// What the list keeps of a pair: F_ab and b.
#[derive(Clone, Copy, Debug, Default)]
struct Entry<T: Real> {
    f: T,
    other: u32,
}

/// A candidate in the compaction: |x_ab|^2, b, and the index of its image shift.
#[derive(Clone, Copy, Debug, Default)]
struct Slot<T: Real> {
    r2: T,
    other: u32,
    img: u8,
}

#[derive(Clone, Debug, Default)]
struct Chunk<T: Real, const D: usize> {
    /// start[k]..start[k + 1] indexes `entries` for the chunk's k-th particle.
    start: Vec<u32>,
    entries: Vec<Entry<T>>,
    /// Per entry, the index into `pair_shifts` of its image shift; empty where the chunk
    /// has no shift but zero (`pair_shifts.len() == 1`).
    img: Vec<u8>,
    /// Image shifts `img` indexes (the first is zero).
    pair_shifts: Vec<Vector<T, D>>,
    /// Candidates of the particle being listed (reused; see `build`).
    scratch: Vec<Slot<T>>,
    /// Verlet candidates: cand_start[k]..cand_start[k + 1] indexes `cand` and `cand_img`.
    cand_start: Vec<u32>,
    cand: Vec<u32>,
    cand_img: Vec<u8>,
    /// Image shifts `cand_img` indexes (the first is zero).
    shifts: Vec<Vector<T, D>>,
}

/// The index of `shift` in `shifts`, added if new (at most 3^D shifts: a linear search).
#[inline(always)]
fn shift_index<T: Real, const D: usize>(shifts: &mut Vec<Vector<T, D>>, shift: Vector<T, D>) -> u8 {
    shifts.iter().position(|s| *s == shift).unwrap_or_else(|| {
        shifts.push(shift);
        shifts.len() - 1
    }) as u8
}

/// The set a list's neighbours come from.
struct Set<'a, T: Real, const D: usize> {
    grid: &'a CellGrid<T, D>,
    others: &'a [Vector<T, D>],
    /// `others` is the listed set itself: a particle is not its own neighbour.
    same_set: bool,
}

impl<T: Real, const D: usize> Chunk<T, D> {
    /// Lists the neighbours in `set` of the `c`-th chunk of `xs`.
    fn fill<K: Kernel<T>>(
        &mut self,
        kernel: &K,
        xs: &[Vector<T, D>],
        c: usize,
        set: &Set<'_, T, D>,
    ) {
        let chunk = self;
        let (grid, others, same_set) = (set.grid, set.others, set.same_set);
        let support2 = grid.support2();
        let n = xs.len();
        chunk.start.clear();
        chunk.entries.clear();
        chunk.img.clear();
        chunk.pair_shifts.clear();
        chunk.pair_shifts.push(Vector::<T, D>::zeros());
        chunk.start.push(0);
        let first = c * CHUNK;
        for (a, x) in xs
            .iter()
            .enumerate()
            .take((first + CHUNK).min(n))
            .skip(first)
        {
            // No candidate at all (most fluid particles in the wall grid): no walk.
            if !grid.reaches_any(x) {
                chunk.start.push(chunk.entries.len() as u32);
                continue;
            }
            // Every candidate is written to the next free slot of `scratch`, and the
            // slot is kept only when the candidate is inside the support: a compaction
            // with no branch on the cut-off test, which about half the candidates fail
            // in no order a branch predictor could learn.
            let mut kept = 0usize;
            let scratch = &mut chunk.scratch;
            let shifts = &mut chunk.pair_shifts;
            let x = *x;
            grid.for_each_run(&x, |run, shift| {
                if scratch.len() < kept + run.len() {
                    scratch.resize(kept + run.len(), Slot::default());
                }
                let img = shift_index(shifts, shift);
                // Locals, so that the stores below cannot make the compiler reload
                // them through the closure's references.
                let slots = &mut scratch[kept..kept + run.len()];
                let (x, others, support2) = (x, others, support2);
                let own = if same_set { a as u32 } else { u32::MAX };
                let mut k = 0usize;
                for &b in run {
                    // x - (x_b + shift): the image of b next to x.
                    let r = x - others[b as usize] - shift;
                    let r2 = r.norm_squared();
                    slots[k] = Slot { r2, other: b, img };
                    k += usize::from((r2 < support2) & (b != own));
                }
                kept += k;
            });
            // The walk's chunk keeps every pair's image (a shift may turn up only at the
            // chunk's last particle); `of` reads them only where one is not zero.
            chunk.close_particle(kernel, kept, true);
        }
    }

    /// Ends the list of the particle whose candidates fill the first `kept` slots of
    /// `scratch`: the kernel for the kept pairs only, in a loop without the cut-off, onto
    /// the chunk's list, with their images where `with_img`.
    #[inline(always)]
    fn close_particle<K: Kernel<T>>(&mut self, kernel: &K, kept: usize, with_img: bool) {
        let slots = &self.scratch[..kept];
        self.entries.extend(slots.iter().map(|s| Entry {
            f: kernel.f(s.r2.sqrt()),
            other: s.other,
        }));
        if with_img {
            self.img.extend(slots.iter().map(|s| s.img));
        }
        self.start.push(self.entries.len() as u32);
    }
}

/// Writes every candidate b of `cand` (its image x_b + shift(j) for the j-th, of index
/// `img(j)`) to the next free slot of `slots` with |x - (x_b + shift)|^2, keeping the slot
/// only when the candidate lies strictly within `support2`: the branch-free compaction of
/// [`Chunk::fill`]. Returns the number kept.
#[inline(always)]
fn compact<T: Real, const D: usize>(
    slots: &mut [Slot<T>],
    x: Vector<T, D>,
    others: &[Vector<T, D>],
    cand: &[u32],
    (shift, img): (impl Fn(usize) -> Vector<T, D>, impl Fn(usize) -> u8),
    support2: T,
) -> usize {
    let mut kept = 0usize;
    for (j, &b) in cand.iter().enumerate() {
        let r = x - others[b as usize] - shift(j);
        let r2 = r.norm_squared();
        slots[kept] = Slot {
            r2,
            other: b,
            img: img(j),
        };
        kept += usize::from(r2 < support2);
    }
    kept
}

impl<T: Real, const D: usize> Chunk<T, D> {
    /// Keeps, for every particle of the `c`-th chunk of `xs`, its candidates in `set`: the
    /// particles strictly within `set.grid`'s support (the kernel's plus the skin), in the
    /// grid's visiting order, each with the index of its periodic image shift.
    fn gather(&mut self, xs: &[Vector<T, D>], c: usize, set: &Set<'_, T, D>) {
        let (grid, others, same_set) = (set.grid, set.others, set.same_set);
        let reach2 = grid.support2();
        self.cand_start.clear();
        self.cand.clear();
        self.cand_img.clear();
        self.shifts.clear();
        self.shifts.push(Vector::<T, D>::zeros());
        self.cand_start.push(0);
        let first = c * CHUNK;
        let (cand, img, shifts) = (&mut self.cand, &mut self.cand_img, &mut self.shifts);
        for (a, x) in xs
            .iter()
            .enumerate()
            .take((first + CHUNK).min(xs.len()))
            .skip(first)
        {
            if grid.reaches_any(x) {
                let own = if same_set { a as u32 } else { u32::MAX };
                grid.for_each_run(x, |run, shift| {
                    let k = shift_index(shifts, shift);
                    for &b in run {
                        let r = x - others[b as usize] - shift;
                        if r.norm_squared() < reach2 && b != own {
                            cand.push(b);
                            img.push(k);
                        }
                    }
                });
            }
            self.cand_start.push(cand.len() as u32);
        }
    }

    /// Lists the pairs of the `c`-th chunk of `xs` with `others` strictly within the kernel's
    /// support (`support2`, squared) from the candidates of the last [`Chunk::gather`], in
    /// their order, as [`Chunk::fill`] does from the grid: the same terms, computed the same
    /// way (x - (x_b + shift), then the compaction, then the kernel on the kept pairs).
    fn refresh<K: Kernel<T>>(
        &mut self,
        kernel: &K,
        xs: &[Vector<T, D>],
        c: usize,
        others: &[Vector<T, D>],
        support2: T,
    ) {
        self.start.clear();
        self.entries.clear();
        self.img.clear();
        self.pair_shifts.clone_from(&self.shifts);
        self.start.push(0);
        let first = c * CHUNK;
        let count = self.cand_start.len().saturating_sub(1);
        // Without a periodic image (most chunks) the shift is zero, and x - x_b - 0 is
        // x - x_b to the bit: the loop leaves out the shift's lookup, and the list its
        // images.
        let unshifted = self.shifts.len() == 1;
        for k in 0..count {
            let x = xs[first + k];
            let (s, e) = (self.cand_start[k] as usize, self.cand_start[k + 1] as usize);
            if self.scratch.len() < e - s {
                self.scratch.resize(e - s, Slot::default());
            }
            let slots = &mut self.scratch[..e - s];
            let cand = &self.cand[s..e];
            let kept = if unshifted {
                compact(
                    slots,
                    x,
                    others,
                    cand,
                    (|_| Vector::<T, D>::zeros(), |_| 0),
                    support2,
                )
            } else {
                let (img, shifts) = (&self.cand_img[s..e], &self.shifts);
                compact(
                    slots,
                    x,
                    others,
                    cand,
                    (|j| shifts[img[j] as usize], |j| img[j]),
                    support2,
                )
            };
            self.close_particle(kernel, kept, !unshifted);
        }
    }
}

/// The pairs of one particle, as [`PairList::of`] gives them: x_ab taken again from the
/// positions, F_ab and b from the list.
#[derive(Clone, Debug)]
pub struct Pairs<'a, T: Real, const D: usize> {
    entries: std::slice::Iter<'a, Entry<T>>,
    /// The entries' images, in step with `entries`, or empty where every shift is zero.
    img: std::slice::Iter<'a, u8>,
    shifts: &'a [Vector<T, D>],
    x: Vector<T, D>,
    others: &'a [Vector<T, D>],
}

impl<T: Real, const D: usize> Iterator for Pairs<'_, T, D> {
    type Item = Pair<T, D>;

    #[inline(always)]
    fn next(&mut self) -> Option<Pair<T, D>> {
        let e = self.entries.next()?;
        let xb = self.others[e.other as usize];
        // The build's x - (x_b + shift), operation for operation.
        let r = match self.img.next() {
            Some(&k) => self.x - xb - self.shifts[k as usize],
            None => self.x - xb,
        };
        Some(Pair {
            r,
            f: e.f,
            other: e.other,
        })
    }

    #[inline(always)]
    fn size_hint(&self) -> (usize, Option<usize>) {
        self.entries.size_hint()
    }
}

impl<T: Real, const D: usize> ExactSizeIterator for Pairs<'_, T, D> {}

/// The pairs of one particle set (the fluid) with another (the fluid itself, or the walls)
/// within the kernel support.
#[derive(Clone, Debug, Default)]
pub struct PairList<T: Real, const D: usize> {
    chunks: Vec<Chunk<T, D>>,
    len: usize,
}

impl<T: Real, const D: usize> PairList<T, D> {
    /// Finds, for every position of `xs`, the particles of `others` (sorted into `grid`)
    /// strictly within the kernel's support, in the grid's visiting order. With `same_set`
    /// (`others` is `xs`) a particle is not its own neighbour.
    pub fn build<K: Kernel<T>>(
        &mut self,
        kernel: &K,
        xs: &[Vector<T, D>],
        grid: &CellGrid<T, D>,
        others: &[Vector<T, D>],
        same_set: bool,
    ) {
        self.resize(xs.len());
        let set = Set {
            grid,
            others,
            same_set,
        };
        self.chunks
            .par_iter_mut()
            .enumerate()
            .for_each(|(c, chunk)| chunk.fill(kernel, xs, c, &set));
    }

    /// Builds `self` as `build(kernel, xs, grid, xs, true)` (the neighbours of `xs` among
    /// themselves) and `other` as `build(kernel, xs, other_grid, other_xs, false)` in one
    /// parallel pass: one task fills both lists' chunks of the same particles, which saves
    /// a fork and join per step.
    #[allow(clippy::too_many_arguments)]
    pub fn build_two<K: Kernel<T>>(
        &mut self,
        other: &mut PairList<T, D>,
        kernel: &K,
        xs: &[Vector<T, D>],
        grid: &CellGrid<T, D>,
        other_grid: &CellGrid<T, D>,
        other_xs: &[Vector<T, D>],
    ) {
        self.for_each_chunk_of_two(other, xs, (grid, other_grid, other_xs), |chunk, c, set| {
            chunk.fill(kernel, xs, c, set);
        });
    }

    /// Gathers the Verlet candidates (`skin`) of `xs` among themselves into `self`, from
    /// `grid`, and among `other_xs` into `other`, from `other_grid`: both grids of the
    /// kernel's support plus the skin, sorted at the current positions. The lists themselves
    /// come from [`PairList::refresh_two`].
    pub fn gather_two(
        &mut self,
        other: &mut PairList<T, D>,
        xs: &[Vector<T, D>],
        grid: &CellGrid<T, D>,
        other_grid: &CellGrid<T, D>,
        other_xs: &[Vector<T, D>],
    ) {
        self.for_each_chunk_of_two(other, xs, (grid, other_grid, other_xs), |chunk, c, set| {
            chunk.gather(xs, c, set);
        });
    }

    /// Runs `op(chunk, c, set)` on every chunk c of `self` with `xs` itself as the set (from
    /// `grid`) and on the same chunk of `other` with `other_xs` (from `other_grid`), one task
    /// for both: a fork and join less per step than two parallel loops.
    fn for_each_chunk_of_two<F>(
        &mut self,
        other: &mut PairList<T, D>,
        xs: &[Vector<T, D>],
        (grid, other_grid, other_xs): (&CellGrid<T, D>, &CellGrid<T, D>, &[Vector<T, D>]),
        op: F,
    ) where
        F: Fn(&mut Chunk<T, D>, usize, &Set<'_, T, D>) + Sync + Send,
    {
        self.resize(xs.len());
        other.resize(xs.len());
        let same = Set {
            grid,
            others: xs,
            same_set: true,
        };
        let set = Set {
            grid: other_grid,
            others: other_xs,
            same_set: false,
        };
        self.chunks
            .par_iter_mut()
            .zip(other.chunks.par_iter_mut())
            .enumerate()
            .for_each(|(c, (a, b))| {
                op(a, c, &same);
                op(b, c, &set);
            });
    }

    /// Lists the pairs of `xs` (into `self`) and of `xs` with `other_xs` (into `other`)
    /// strictly within the kernel's support, `support2` squared, from the candidates of the
    /// last [`PairList::gather_two`], which must still hold every such pair (`skin`).
    pub fn refresh_two<K: Kernel<T>>(
        &mut self,
        other: &mut PairList<T, D>,
        kernel: &K,
        xs: &[Vector<T, D>],
        other_xs: &[Vector<T, D>],
        support2: T,
    ) {
        self.chunks
            .par_iter_mut()
            .zip(other.chunks.par_iter_mut())
            .enumerate()
            .for_each(|(c, (a, b))| {
                a.refresh(kernel, xs, c, xs, support2);
                b.refresh(kernel, xs, c, other_xs, support2);
            });
    }

    fn resize(&mut self, n: usize) {
        self.len = n;
        self.chunks.resize_with(n.div_ceil(CHUNK), Default::default);
    }

    /// The pairs of particle `a`, at `x_a` (its position when the list was built) with
    /// `others`, the set the list was built with at the same positions: x_ab comes from
    /// them.
    #[inline(always)]
    pub fn of<'a>(
        &'a self,
        a: usize,
        x_a: Vector<T, D>,
        others: &'a [Vector<T, D>],
    ) -> Pairs<'a, T, D> {
        let (chunk, span) = self.span(a);
        Pairs {
            entries: chunk.entries[span.clone()].iter(),
            img: if chunk.pair_shifts.len() > 1 {
                chunk.img[span].iter()
            } else {
                [].iter()
            },
            shifts: &chunk.pair_shifts,
            x: x_a,
            others,
        }
    }

    /// The indices b of particle `a`'s pairs.
    #[inline(always)]
    pub fn others_of(&self, a: usize) -> impl Iterator<Item = usize> + '_ {
        let (chunk, span) = self.span(a);
        chunk.entries[span].iter().map(|e| e.other as usize)
    }

    /// Particle `a`'s chunk and the range of its entries there.
    #[inline(always)]
    fn span(&self, a: usize) -> (&Chunk<T, D>, std::ops::Range<usize>) {
        let chunk = &self.chunks[a >> CHUNK_BITS];
        let k = a & (CHUNK - 1);
        (chunk, chunk.start[k] as usize..chunk.start[k + 1] as usize)
    }

    /// Number of particles the list was built for.
    pub fn len(&self) -> usize {
        self.len
    }

    /// True when it was built for no particle.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Number of pairs.
    pub fn pairs(&self) -> usize {
        self.chunks.iter().map(|c| c.entries.len()).sum()
    }

    /// Bytes the list holds (its buffers' capacities, the build's scratch and the Verlet
    /// candidates included).
    pub fn bytes(&self) -> usize {
        self.chunks
            .iter()
            .map(|c| {
                c.entries.capacity() * std::mem::size_of::<Entry<T>>()
                    + c.scratch.capacity() * std::mem::size_of::<Slot<T>>()
                    + (c.start.capacity() + c.cand_start.capacity() + c.cand.capacity())
                        * std::mem::size_of::<u32>()
                    + c.img.capacity()
                    + c.cand_img.capacity()
                    + (c.shifts.capacity() + c.pair_shifts.capacity())
                        * std::mem::size_of::<Vector<T, D>>()
            })
            .sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kernel::WendlandC2;

    /// The list holds exactly what the grid walk visits, in its order, with the walk's r2.
    fn matches_the_walk<T: Real, const D: usize>() {
        let h = 0.026;
        let kernel = WendlandC2::<T>::new(h, D);
        let support = 2.0 * h;
        let mut grid = CellGrid::<T, D>::new(&[0.0; D], &[0.3; D], &[true; D], support);
        // A lattice with a deterministic jitter, more particles than one chunk.
        let per_axis = if D == 2 { 30 } else { 9 };
        let total = (0..D).fold(1usize, |n, _| n * per_axis);
        let xs: Vec<Vector<T, D>> = (0..total)
            .map(|i| {
                let mut rest = i;
                Vector::<T, D>::from_fn(|_, _| {
                    let k = rest % per_axis;
                    rest /= per_axis;
                    let jitter = ((i * 7919 + k * 104_729) % 1000) as f64 * 1e-6;
                    T::of((k as f64 + 0.5) * 0.3 / per_axis as f64 + jitter)
                })
            })
            .collect();
        grid.rebuild(&xs);
        let mut list = PairList::<T, D>::default();
        list.build(&kernel, &xs, &grid, &xs, true);
        assert_eq!(list.len(), xs.len());
        assert!(xs.len() > CHUNK);
        let mut count = 0;
        for (a, x) in xs.iter().enumerate() {
            let mut walk = Vec::new();
            grid.for_each_neighbour(x, &xs, |b, r, r2| {
                if b != a {
                    walk.push((b, r, r2));
                }
            });
            let got: Vec<_> = list.of(a, *x, &xs).collect();
            assert_eq!(got.len(), walk.len(), "particle {a}");
            for (p, (b, r, r2)) in got.iter().zip(&walk) {
                assert_eq!(p.b(), *b);
                assert_eq!(p.r, *r);
                assert_eq!(p.r2().to_f64().to_bits(), r2.to_f64().to_bits());
                assert_eq!(p.dist(), r2.sqrt());
                assert_eq!(p.f, kernel.f(r2.sqrt()));
            }
            count += walk.len();
        }
        assert_eq!(list.pairs(), count);
        assert!(list.bytes() >= count * std::mem::size_of::<Entry<T>>());
        // A rebuild for fewer particles drops the rest.
        list.build(&kernel, &xs[..10], &grid, &xs, true);
        assert_eq!(list.len(), 10);
        assert_eq!(list.of(9, xs[9], &xs).len(), {
            let mut n = 0;
            grid.for_each_neighbour(&xs[9], &xs, |b, _, _| n += usize::from(b != 9));
            n
        });
        // Both lists in one pass are the two lists built one after the other.
        let walls: Vec<Vector<T, D>> = xs
            .iter()
            .step_by(3)
            .map(|x| x.map(|c| c * T::of(0.9)))
            .collect();
        let mut wall_grid = CellGrid::<T, D>::new(&[0.0; D], &[0.3; D], &[true; D], support);
        wall_grid.rebuild(&walls);
        // A slab of walls in a grid that skips the particles with none in reach gives what
        // the full walk gives.
        let slab: Vec<Vector<T, D>> = walls
            .iter()
            .filter(|x| x[0] < T::of(0.05))
            .copied()
            .collect();
        let mut reach_grid = wall_grid.clone();
        reach_grid.track_reach();
        reach_grid.rebuild(&slab);
        wall_grid.rebuild(&slab);
        let (mut skipping, mut walking) = (PairList::default(), PairList::default());
        skipping.build(&kernel, &xs, &reach_grid, &slab, false);
        walking.build(&kernel, &xs, &wall_grid, &slab, false);
        let near = (0..xs.len())
            .filter(|&a| walking.others_of(a).next().is_some())
            .count();
        assert!(near > 0 && near < xs.len(), "{near} of {}", xs.len());
        for (a, &x) in xs.iter().enumerate() {
            let (p, q) = (skipping.of(a, x, &slab), walking.of(a, x, &slab));
            assert_eq!(p.len(), q.len());
            for (p, q) in p.zip(q) {
                assert_eq!((p.b(), p.r, p.f), (q.b(), q.r, q.f));
            }
        }
        wall_grid.rebuild(&walls);
        let (mut inner, mut contact) = (PairList::default(), PairList::default());
        inner.build_two(&mut contact, &kernel, &xs, &grid, &wall_grid, &walls);
        list.build(&kernel, &xs, &grid, &xs, true);
        let mut alone = PairList::default();
        alone.build(&kernel, &xs, &wall_grid, &walls, false);
        assert!(contact.pairs() > 0);
        for a in 0..xs.len() {
            for (two, one, others) in [(&inner, &list, &xs), (&contact, &alone, &walls)] {
                let (p, q) = (two.of(a, xs[a], others), one.of(a, xs[a], others));
                assert_eq!(p.len(), q.len());
                for (p, q) in p.zip(q) {
                    assert_eq!((p.b(), p.r, p.f), (q.b(), q.r, q.f));
                }
            }
        }
    }

    #[test]
    fn the_list_is_the_grid_walk() {
        matches_the_walk::<f64, 2>();
        matches_the_walk::<f32, 2>();
        matches_the_walk::<f64, 3>();
        matches_the_walk::<f32, 3>();
    }
}
