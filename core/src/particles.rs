//! Particle stores as structures of arrays.

use crate::physics::shifting::Shift;
use crate::real::{Real, Vector};
use rayon::prelude::*;

/// Applies a generic function to every per-particle array of a [`FluidParticles`]: the one
/// list of its fields, so that reordering and removal cannot forget one.
macro_rules! for_each_array {
    ($s:expr, $apply:ident, $arg:expr) => {{
        $apply(&mut $s.pos, $arg);
        $apply(&mut $s.vel, $arg);
        $apply(&mut $s.rho, $arg);
        $apply(&mut $s.pres, $arg);
        $apply(&mut $s.mass, $arg);
        $apply(&mut $s.vol, $arg);
        $apply(&mut $s.visc, $arg);
        $apply(&mut $s.shear, $arg);
        $apply(&mut $s.acc, $arg);
        $apply(&mut $s.drho, $arg);
        $apply(&mut $s.shift, $arg);
        $apply(&mut $s.moved, $arg);
        $apply(&mut $s.surface, $arg);
        $apply(&mut $s.material, $arg);
        $apply(&mut $s.id, $arg);
    }};
}

/// Fluid particles. `vel` holds v^n at the start of a step and the half-step velocity between
/// the kick and the second kick (see `sim::Simulation::step`).
#[derive(Clone, Debug, Default)]
pub struct FluidParticles<T: Real, const D: usize> {
    /// Positions (m).
    pub pos: Vec<Vector<T, D>>,
    /// Velocities (m/s).
    pub vel: Vec<Vector<T, D>>,
    /// Densities (kg/m3).
    pub rho: Vec<T>,
    /// Pressures from the equation of state (Pa).
    pub pres: Vec<T>,
    /// Masses (kg; kg/m in 2D).
    pub mass: Vec<T>,
    /// Volumes m / rho, refreshed with the pressure so the passes need no division.
    pub vol: Vec<T>,
    /// Dynamic viscosity used in the laminar term (Pa s): the material's, or the Bingham
    /// effective viscosity of the last strain-rate pass.
    pub visc: Vec<T>,
    /// Shear rate gamma_dot = sqrt(2 D:D) of the last strain-rate pass (1/s; 0 without soil).
    pub shear: Vec<T>,
    /// Accelerations from the last momentum pass (m/s2).
    pub acc: Vec<Vector<T, D>>,
    /// Density rates from the last continuity pass (kg/m3/s).
    pub drho: Vec<T>,
    /// Particle shifting: the shift and density change per metre travelled found by the last
    /// continuity pass (zero when shifting is off), applied in the next drift.
    pub shift: Vec<Shift<T, D>>,
    /// Particle shifting with `ShiftDensity::Volume`: the shift of the last drift over its dt
    /// (m/s), which the next continuity pass adds to the particle's velocity (zero otherwise).
    pub moved: Vec<Vector<T, D>>,
    /// Particle shifting: on the free surface at the last continuity pass (its shift's flag,
    /// kept apart so that the next pass can read the neighbours' flags while it writes).
    pub surface: Vec<bool>,
    /// Material index per particle.
    pub material: Vec<u16>,
    /// Stable particle id (the index at build time), kept through reordering.
    pub id: Vec<u32>,
    /// Mixed precision: the positions kept in f64 (None: off). Each drift adds the step's
    /// displacement, computed in the solver's precision, to these, and `pos` is their rounding
    /// (see `Simulation::keep_positions_in_f64`).
    pub pos_hi: Option<Vec<Vector<f64, D>>>,
}

impl<T: Real, const D: usize> FluidParticles<T, D> {
    /// Number of particles.
    pub fn len(&self) -> usize {
        self.pos.len()
    }

    /// True when there are no particles.
    pub fn is_empty(&self) -> bool {
        self.pos.is_empty()
    }

    /// Reorders every array by `order` (new index i takes old index `order[i]`).
    pub fn permute(&mut self, order: &[u32]) {
        fn apply<X: Copy + Send + Sync>(v: &mut Vec<X>, order: &[u32]) {
            let old = std::mem::take(v);
            v.par_extend(
                order
                    .par_iter()
                    .with_min_len(1024)
                    .map(|&i| old[i as usize]),
            );
        }
        for_each_array!(self, apply, order);
        if let Some(hi) = self.pos_hi.as_mut() {
            apply(hi, order);
        }
    }

    /// Removes the particles at `indices` (increasing, no repeats) from every array, keeping
    /// the others in their order, so that what follows does not depend on how many threads
    /// found them.
    pub fn remove(&mut self, indices: &[usize]) {
        fn apply<X: Copy>(v: &mut Vec<X>, indices: &[usize]) {
            let mut next = indices.iter().copied().peekable();
            let mut kept = 0;
            for i in 0..v.len() {
                if next.peek() == Some(&i) {
                    next.next();
                } else {
                    v[kept] = v[i];
                    kept += 1;
                }
            }
            v.truncate(kept);
        }
        debug_assert!(indices.windows(2).all(|w| w[0] < w[1]));
        for_each_array!(self, apply, indices);
        if let Some(hi) = self.pos_hi.as_mut() {
            apply(hi, indices);
        }
    }
}

/// Wall (boundary) particles: the static walls first, then the particles of each rigid body
/// (see `bodies::Body::first`), which move with their body.
#[derive(Clone, Debug, Default)]
pub struct WallParticles<T: Real, const D: usize> {
    /// Positions (m).
    pub pos: Vec<Vector<T, D>>,
    /// The wall's velocity at the particle (m/s).
    pub vel: Vec<Vector<T, D>>,
    /// The wall's acceleration at the particle (m/s2; zero for static walls), which enters
    /// the dummy-wall pressure extrapolation.
    pub acc: Vec<Vector<T, D>>,
    /// Mass (reference density times dp^D).
    pub mass: Vec<T>,
    /// Pressure extrapolated from the fluid (dummy model; 0 otherwise) (Pa).
    pub pres: Vec<T>,
    /// Density from the extrapolated pressure (dummy model; rho0 otherwise) (kg/m3).
    pub rho: Vec<T>,
    /// Volume m / rho.
    pub vol: Vec<T>,
    /// Velocity that the viscous term sees: 2 v_wall - v_fluid (dummy), else v_wall (m/s).
    pub vel_visc: Vec<Vector<T, D>>,
    /// Unit normal of the nearest wall surface, pointing out of the solid into the fluid side:
    /// the gradient of the walls' signed distance at the particle. Zero for body particles
    /// (their pair terms take no normal).
    pub normal: Vec<Vector<T, D>>,
}

impl<T: Real, const D: usize> WallParticles<T, D> {
    /// Number of particles.
    pub fn len(&self) -> usize {
        self.pos.len()
    }

    /// True when there are no wall particles.
    pub fn is_empty(&self) -> bool {
        self.pos.is_empty()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn removal_keeps_the_others_in_order_in_every_array() {
        let mut f = FluidParticles::<f64, 2>::default();
        for i in 0..6u32 {
            let x = i as f64;
            f.pos.push(Vector::from_element(x));
            f.vel.push(Vector::from_element(-x));
            f.rho.push(1000.0 + x);
            f.pres.push(x);
            f.mass.push(x);
            f.vol.push(x);
            f.visc.push(x);
            f.shear.push(x);
            f.acc.push(Vector::from_element(x));
            f.drho.push(x);
            f.shift.push(Shift {
                dir: Vector::from_element(x),
                drho: x,
                surface: false,
            });
            f.moved.push(Vector::from_element(2.0 * x));
            f.surface.push(i == 4);
            f.material.push(i as u16);
            f.id.push(10 + i);
        }
        f.pos_hi = Some(f.pos.clone());
        f.remove(&[0, 3, 5]);
        assert_eq!(f.pos_hi.as_ref().map(|h| h[1][0]), Some(2.0));
        assert_eq!(f.id, vec![11, 12, 14]);
        assert_eq!(f.material, vec![1, 2, 4]);
        assert_eq!(f.rho, vec![1001.0, 1002.0, 1004.0]);
        assert_eq!(f.shift[2].dir[0], 4.0);
        assert_eq!(f.shift[1].drho, 2.0);
        assert_eq!(f.moved[1][0], 4.0);
        assert_eq!(f.surface, vec![false, false, true]);
        assert_eq!(f.vel[0][1], -1.0);
        assert!([f.pres.len(), f.acc.len(), f.drho.len(), f.vol.len()] == [3; 4]);
    }
}
