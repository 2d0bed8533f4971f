//! The walk by cell: the momentum pass reads each fluid particle's fluid neighbours straight
//! from the rows of cells around it, a vector of lanes at a time, instead of from its pair
//! list (`set pair_loops cells`; the list is the default).
//!
//! Why: the list's loops are scalar. Each pair gathers its neighbour's fields by index, and
//! gathers in vector registers cost what the packed arithmetic saves (`pairs`' module doc),
//! so f32 runs at f64's pace. With the fluid numbered in the order of the grid that gathers
//! the Verlet candidates (`skin`), each row of cells along x is one contiguous range of
//! indices. The pass then loads 16 (f32) or 8 (f64) neighbours' fields with plain vector
//! loads, evaluates the kernel and the pair terms for all of them, and zeroes the lanes
//! outside the support, outside the row or on the particle itself (F = 0 there, and every
//! term is proportional to F).
//!
//! The rows: at each gather the fluid is renumbered in the order of the skin's grid (cells of
//! half the support plus the skin), and each particle keeps the rows of that grid around its
//! position ([`WalkState::gather`]), each cut to its first and last particle within the
//! support plus the skin. While the skin holds, those rows hold every neighbour within the
//! support (the argument of `skin`). Cut so, a particle's rows hold about 1.5 times its
//! candidates in 2D; uncut (81 candidates a particle in 2D) the walk ran no faster than the
//! list.
//!
//! Where it runs: on a CPU with AVX-512 ([`vector_units`], checked at run time; with 256-bit
//! vectors the walk does not pay in f64 and little in f32, `pairs`' module doc), with a skin,
//! with at least 16 fluid particles and without the own-pressure cap (its correction reads
//! the list). Elsewhere, and at the steps before the first gather after the build, the pass
//! reads the list. Only the momentum pass's fluid-fluid sums take the walk; its wall terms,
//! the continuity pass and every other pass read the lists, which are still built.
//!
//! What it changes in the results: each particle keeps one partial sum per lane and adds the
//! lanes at the end, so its sums depend on the positions alone, not on the threads (the suite's
//! `threads` checks it); but they add the same terms in another order than the list, so the
//! accelerations differ from the list's in the last bits (the suite's `walk_by_cell`), and a
//! run then differs as a chaotic flow does. The renumbering at each gather is in the skin's
//! grid's order rather than the support's, which changes the list's order of summation too.
//!
//! What it gains: the 2D dam break (4 m x 3 m tank, 1 m x 2 m column) at 0.02 m to 0.3 s, one
//! thread, the momentum pass against the list's in the same sitting, from `perf`: 1.9x in f32
//! and 1.5x in f64; the whole step 1.06x and 1.09x, since the continuity pass and the lists'
//! refresh (two thirds of the step) are as they were. At 0.01 m (23,018 particles) to
//! 0.15 s, whole runs of `slidewave run` interleaved, one thread: on a loaded machine (three
//! rounds) f32 1.09x, 1.26x and 1.25x, f64 1.14x, 1.06x and 1.26x; on a steady one (two
//! rounds) f32 1.08x and 1.08x, f64 1.08x and 1.07x. Two threads, two rounds: f32 0.93x and
//! 1.11x, f64 1.02x (and once 1.46x, beside a slow list run). The 3D dam break at 0.025 m
//! (8,192 fluid and 26,808 wall particles) to 0.1 s, one thread, two rounds: f32 0.84x and
//! 1.16x, f64 1.03x and 0.97x, no gain that the noise lets through: there the walls' terms
//! and passes weigh more. The row build at a gather is serial.

use crate::grid::CellGrid;
use crate::real::{Real, Vector};
use rayon::prelude::*;

/// Whether this CPU has the vector units the walk needs (AVX-512 F, DQ and VL, with AVX2
/// and FMA): the passes take the walk only where it does.
pub fn vector_units() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::arch::is_x86_feature_detected!("avx512f")
            && std::arch::is_x86_feature_detected!("avx512dq")
            && std::arch::is_x86_feature_detected!("avx512vl")
            && std::arch::is_x86_feature_detected!("avx2")
            && std::arch::is_x86_feature_detected!("fma")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

/// Per-axis copies of the fluid's positions and velocities, which the walk's windows load
/// (read through `Vector<T, D>` arrays, the loop gave up half its gain: LLVM then packed
/// f32 into 256-bit vectors).
#[derive(Clone, Debug, Default)]
pub struct Axes<T: Real> {
    /// pos[d][i]: coordinate d of particle i (m).
    pub pos: Vec<Vec<T>>,
    /// vel[d][i]: velocity component d of particle i (m/s).
    pub vel: Vec<Vec<T>>,
}

impl<T: Real> Axes<T> {
    /// Copies `pos` and `vel` axis by axis.
    pub fn fill<const D: usize>(&mut self, pos: &[Vector<T, D>], vel: &[Vector<T, D>]) {
        self.pos.resize_with(D, Vec::new);
        self.vel.resize_with(D, Vec::new);
        for (out, src) in [(&mut self.pos, pos), (&mut self.vel, vel)] {
            out.par_iter_mut().enumerate().for_each(|(d, axis)| {
                axis.clear();
                axis.extend(src.iter().map(|x| x[d]));
            });
        }
    }

    /// Bytes held.
    pub fn bytes(&self) -> usize {
        self.pos
            .iter()
            .chain(&self.vel)
            .map(|v| v.capacity() * std::mem::size_of::<T>())
            .sum()
    }
}

/// One row of a particle's walk: the fluid particles first..end (a contiguous range of the
/// grid's order), seen through the periodic image shift of index `shift`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Row {
    /// First particle.
    pub first: u32,
    /// One past the last.
    pub end: u32,
    /// Index into [`WalkState::shifts`].
    pub shift: u8,
}

/// What a simulation keeps for the walk.
#[derive(Clone, Debug, Default)]
pub struct WalkState<T: Real, const D: usize> {
    /// The per-axis copies, refreshed before each pass that walks.
    pub axes: Axes<T>,
    /// The fluid is numbered in the order of the skin's fluid grid as sorted at the last
    /// gather (its order is the identity), and the rows below belong to that gather.
    pub ready: bool,
    /// Particle a's rows are rows[row_start[a]..row_start[a + 1]].
    pub row_start: Vec<u32>,
    /// The rows, cut to the first and last particle within the grid's reach at the gather.
    pub rows: Vec<Row>,
    /// The image shifts the rows index (the first is zero).
    pub shifts: Vec<Vector<T, D>>,
}

impl<T: Real, const D: usize> WalkState<T, D> {
    /// At a gather: whether the fluid at `pos` is numbered in `grid`'s order and, if so,
    /// every particle's rows of `grid` (the skin's, sorted at `pos`), each cut to its first
    /// and last particle within the grid's support. While the skin holds, a row so cut still
    /// holds every neighbour within the kernel's support (`skin`'s argument).
    pub fn gather(&mut self, grid: &CellGrid<T, D>, pos: &[Vector<T, D>]) {
        self.ready = is_identity(grid.order());
        self.row_start.clear();
        self.rows.clear();
        self.shifts.clear();
        self.shifts.push(Vector::zeros());
        if !self.ready {
            return;
        }
        let reach2 = grid.support2();
        let (rows, shifts) = (&mut self.rows, &mut self.shifts);
        self.row_start.push(0);
        for x in pos {
            grid.for_each_run(x, |run, shift| {
                let near = |b: &&u32| (x - pos[**b as usize] - shift).norm_squared() < reach2;
                if let (Some(&first), Some(&last)) = (run.iter().find(near), run.iter().rfind(near))
                {
                    let k = shifts.iter().position(|s| *s == shift).unwrap_or_else(|| {
                        shifts.push(shift);
                        shifts.len() - 1
                    });
                    rows.push(Row {
                        first,
                        end: last + 1,
                        shift: k as u8,
                    });
                }
            });
            self.row_start.push(rows.len() as u32);
        }
    }

    /// Bytes held.
    pub fn bytes(&self) -> usize {
        self.axes.bytes()
            + self.row_start.capacity() * std::mem::size_of::<u32>()
            + self.rows.capacity() * std::mem::size_of::<Row>()
            + self.shifts.capacity() * std::mem::size_of::<Vector<T, D>>()
    }
}

/// Whether `order` (a grid's particles in cell order) is the identity.
fn is_identity(order: &[u32]) -> bool {
    order.iter().enumerate().all(|(i, &o)| o as usize == i)
}

/// `L` consecutive elements of `v` from `start` (the caller keeps start + L <= v.len()).
#[inline(always)]
pub(crate) fn window<E, const L: usize>(v: &[E], start: usize) -> &[E; L] {
    match v[start..].first_chunk::<L>() {
        Some(w) => w,
        None => panic!("a window of {L} from {start} in {} elements", v.len()),
    }
}

/// Lane indices 0, 1, ..., L - 1 as reals, for the lanes' masks (comparisons of floats
/// vectorise where comparisons of indices, 64 bits wide, do not).
#[inline(always)]
pub(crate) fn lane_numbers<T: Real, const L: usize>() -> [T; L] {
    std::array::from_fn(|l| T::of(l as f64))
}

/// The windows over one row `first..end` of a set of `n` particles (n >= L): calls
/// `f(start, lo, hi)` for windows start..start + L that cover the row, each lane l of a
/// window counting when lo <= l < hi (as reals), so that every particle of the row counts
/// exactly once.
#[inline(always)]
pub(crate) fn for_each_window<T: Real, const L: usize>(
    first: usize,
    end: usize,
    n: usize,
    mut f: impl FnMut(usize, T, T),
) {
    let mut j = first;
    while j < end {
        // A window past the set's end is moved back into it; the lanes before j are masked.
        let start = if j + L <= n { j } else { n - L };
        let hi = end.min(start + L);
        f(start, T::of((j - start) as f64), T::of((hi - start) as f64));
        j = hi;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_windows_count_every_particle_of_a_row_once() {
        for n in [8usize, 9, 20, 33] {
            for first in 0..n {
                for end in first..=n {
                    let mut seen = vec![0u32; n];
                    for_each_window::<f64, 8>(first, end, n, |start, lo, hi| {
                        assert!(start + 8 <= n);
                        for l in 0..8 {
                            let x = l as f64;
                            if x >= lo && x < hi {
                                seen[start + l] += 1;
                            }
                        }
                    });
                    for (i, s) in seen.iter().enumerate() {
                        let want = u32::from(i >= first && i < end);
                        assert_eq!(*s, want, "n {n}, row {first}..{end}, particle {i}");
                    }
                }
            }
        }
    }

    #[test]
    fn the_axes_copy_every_component() {
        let pos = vec![
            Vector::<f32, 3>::new(1.0, 2.0, 3.0),
            Vector::<f32, 3>::new(4.0, 5.0, 6.0),
        ];
        let vel = vec![
            Vector::<f32, 3>::new(-1.0, -2.0, -3.0),
            Vector::<f32, 3>::new(0.5, 0.25, 0.0),
        ];
        let mut axes = Axes::default();
        axes.fill(&pos, &vel);
        for d in 0..3 {
            for i in 0..2 {
                assert_eq!(axes.pos[d][i], pos[i][d]);
                assert_eq!(axes.vel[d][i], vel[i][d]);
            }
        }
        assert!(axes.bytes() >= 12 * 4);
    }
}
