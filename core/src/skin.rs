//! Verlet neighbour candidates (Verlet 1967; the "skin" of molecular dynamics' neighbour
//! lists): when to walk the grid again.
//!
//! A gather keeps, for every fluid particle, the fluid and wall particles within the kernel's
//! support plus a skin s. A pair that was not a candidate was at least support + s apart,
//! and is now at least support + s - (d_a + d_b) apart, where d is how far each particle has
//! moved since. So while d_a + d_b < s for every pair the candidates hold every pair within
//! the support, and each step lists its pairs from them (`pairs::PairList::refresh_two`).
//! The check bounds d_a + d_b by d_fluid + max(d_fluid, d_wall), the largest moves of a fluid
//! and of a wall particle, less 1% of s for rounding (far more than the rounding of the
//! positions and of the cut-off tests). A particle that wraps across a periodic seam moves
//! by the period, which forces a gather, so a candidate's image shift stays right.
//!
//! The candidates are gathered anew when the check fails, and whenever the particles are no
//! longer those gathered: reordered, excluded, restored from a checkpoint, or written to one
//! (so that the run and its restart gather at the same step and stay bitwise identical).
//! The fluid is reordered by cell at each gather rather than every `reorder_every` steps: a
//! reorder renumbers the particles, which would force a gather of its own.
//!
//! The skin trades the walk's cost for the candidates' count. The walk's block of 5^D cells
//! of half the support holds about 2.0 (2D) and 2.5 (3D, after its trimming) times the
//! particles within the support; with s = 0.6 dp and h = 1.5 dp the candidates are
//! (3.6 / 3)^D of them, 1.44 in 2D and 1.73 in 3D, tested in one loop per particle.
//! Measured with `slidewave bench --baseline-binary` against the walk every step (one
//! sitting each, ratios of particle-steps/s):
//!
//! | case | threads | f32 | f64 |
//! |---|---|---|---|
//! | 2D dam break, dp 0.02 | 1 | 1.15 | 1.24 |
//! | 2D dam break, dp 0.01 | 1 | 1.26 | 1.13 |
//! | 2D dam break, dp 0.01 | 2 | 1.31 | 1.15 |
//! | 3D dam break, dp 0.02, to 0.1 s | 1 | 1.35 | 1.20 |
//!
//! A first version (with a shift lookup for every candidate, and the reorder every 25 steps
//! forcing a gather of its own) gave at dp 0.02 in 2D 1.15 / 1.02 with s = 0.6 dp and
//! 1.07 / 1.03 with s = 1.0 dp, where the candidates are 1.78 times the neighbours and the
//! gathers 27% fewer (80 against 110 over the run's 1,731 steps). The pair lists' bytes grow
//! by the candidates (5 bytes each): `check` gives 9.1 MB for the bundled 2D dam break where
//! the walk every step took 7.2 MB.

use crate::grid::CellGrid;
use crate::real::{Real, Vector};
use rayon::prelude::*;
use std::sync::atomic::{AtomicBool, Ordering};

/// When the Verlet candidates must be gathered again, and the grids of the widened support
/// that gather them.
#[derive(Debug)]
pub struct Skin<T: Real, const D: usize> {
    /// The skin s (m).
    skin: f64,
    /// The fluid, sorted into cells of half the support plus the skin (at the last gather).
    pub(crate) fluid_grid: CellGrid<T, D>,
    /// The walls, likewise.
    pub(crate) wall_grid: CellGrid<T, D>,
    fluid_at: Vec<Vector<T, D>>,
    wall_at: Vec<Vector<T, D>>,
    /// The candidates belong to the particles as they are (see the module doc). Atomic so
    /// that writing a checkpoint, which reads the simulation, can clear it.
    fresh: AtomicBool,
    gathers: u64,
}

impl<T: Real, const D: usize> Clone for Skin<T, D> {
    fn clone(&self) -> Self {
        Skin {
            skin: self.skin,
            fluid_grid: self.fluid_grid.clone(),
            wall_grid: self.wall_grid.clone(),
            fluid_at: self.fluid_at.clone(),
            wall_at: self.wall_at.clone(),
            fresh: AtomicBool::new(self.fresh.load(Ordering::Relaxed)),
            gathers: self.gathers,
        }
    }
}

/// The largest |now_i - then_i| (m).
fn largest_move<T: Real, const D: usize>(now: &[Vector<T, D>], then: &[Vector<T, D>]) -> f64 {
    now.par_iter()
        .zip(then.par_iter())
        .with_min_len(4096)
        .map(|(a, b)| (a - b).norm_squared().to_f64())
        .reduce(|| 0.0, f64::max)
        .sqrt()
}

impl<T: Real, const D: usize> Skin<T, D> {
    /// A skin of `skin` m around `support` (m), with grids over the box of `fluid_grid` and
    /// `wall_grid`. None where a periodic axis is too short for a walk of the widened
    /// support (its grid would need cells smaller than half of it): there the pairs are
    /// found by the grid walk every step.
    pub fn new(
        fluid_grid: &CellGrid<T, D>,
        wall_grid: &CellGrid<T, D>,
        support: f64,
        skin: f64,
    ) -> Option<Self> {
        let widened = support + skin;
        let fluid_grid = fluid_grid.with_support(widened);
        if skin <= 0.0 || !fluid_grid.covers_its_support() {
            return None;
        }
        Some(Skin {
            skin,
            fluid_grid,
            wall_grid: wall_grid.with_support(widened),
            fluid_at: Vec::new(),
            wall_at: Vec::new(),
            fresh: AtomicBool::new(false),
            gathers: 0,
        })
    }

    /// Whether the last gather's candidates still hold every pair within the support.
    pub fn holds(&self, fluid: &[Vector<T, D>], walls: &[Vector<T, D>]) -> bool {
        if !self.fresh.load(Ordering::Relaxed)
            || fluid.len() != self.fluid_at.len()
            || walls.len() != self.wall_at.len()
        {
            return false;
        }
        let d_fluid = largest_move(fluid, &self.fluid_at);
        let d_wall = largest_move(walls, &self.wall_at);
        d_fluid + d_fluid.max(d_wall) < 0.99 * self.skin
    }

    /// Sorts the widened grids at the current positions and keeps the positions: the caller
    /// gathers the candidates from these grids.
    pub fn regather(&mut self, fluid: &[Vector<T, D>], walls: &[Vector<T, D>]) {
        self.fluid_grid.rebuild(fluid);
        self.wall_grid.rebuild(walls);
        self.fluid_at.clear();
        self.fluid_at.extend_from_slice(fluid);
        self.wall_at.clear();
        self.wall_at.extend_from_slice(walls);
        self.fresh.store(true, Ordering::Relaxed);
        self.gathers += 1;
    }

    /// The candidates no longer belong to the particles: the next step gathers.
    pub fn forget(&self) {
        self.fresh.store(false, Ordering::Relaxed);
    }

    /// Gathers so far.
    pub fn gathers(&self) -> u64 {
        self.gathers
    }

    /// Bytes held: the positions at the gather and the widened grids' arrays.
    pub fn bytes(&self) -> usize {
        (self.fluid_at.capacity() + self.wall_at.capacity()) * std::mem::size_of::<Vector<T, D>>()
            + self.fluid_grid.bytes()
            + self.wall_grid.bytes()
    }
}
