//! Health checks run after every step: non-finite values, particles outside the domain,
//! densities outside the allowed band. The first bad particle (lowest index) is reported.

use crate::real::{Real, Vector};
use rayon::prelude::*;
use std::fmt;

/// What went wrong with a particle.
#[derive(Clone, Debug, PartialEq)]
pub enum Fault {
    /// Position, velocity or density is NaN or infinite.
    NotFinite,
    /// The particle left the domain.
    OutOfDomain,
    /// rho / rho0 left the allowed band.
    Density {
        /// rho / rho0.
        ratio: f64,
        /// Allowed band.
        band: [f64; 2],
    },
}

/// A failed health check: which particle, where, when.
#[derive(Clone, Debug, PartialEq)]
pub struct HealthError {
    /// What is wrong.
    pub fault: Fault,
    /// Stable particle id.
    pub particle: u32,
    /// Its position (m).
    pub position: Vec<f64>,
    /// Its velocity (m/s).
    pub velocity: Vec<f64>,
    /// Simulated time (s).
    pub time: f64,
    /// Step number.
    pub step: u64,
    /// The dt of the failed step (s) and the limit that set it.
    pub dt: f64,
    /// Name of the limit that governed that step.
    pub limit: String,
}

impl fmt::Display for HealthError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let what = match &self.fault {
            Fault::NotFinite => "has a NaN or infinite value".to_string(),
            Fault::OutOfDomain => "left the domain".to_string(),
            Fault::Density { ratio, band } => {
                format!(
                    "has density ratio rho/rho0 = {ratio:.4}, outside [{}, {}]",
                    band[0], band[1]
                )
            }
        };
        write!(
            f,
            "particle {} {what} at t = {:.6} s (step {}), position {:?} m, velocity {:?} m/s; last dt = {:.3e} s ({} limit). \
             Hint: a smaller CFL coefficient, a larger sound-speed factor or a finer spacing usually cures this",
            self.particle, self.time, self.step, self.position, self.velocity, self.dt, self.limit
        )
    }
}

impl std::error::Error for HealthError {}

/// Inputs of the check.
pub struct HealthInput<'a, T: Real, const D: usize> {
    /// Positions.
    pub pos: &'a [Vector<T, D>],
    /// Velocities.
    pub vel: &'a [Vector<T, D>],
    /// Densities.
    pub rho: &'a [T],
    /// Material per particle.
    pub material: &'a [u16],
    /// Reference density per material.
    pub rho0: &'a [T],
    /// Domain box.
    pub min: Vector<T, D>,
    /// Domain box.
    pub max: Vector<T, D>,
    /// Allowed rho / rho0.
    pub band: [f64; 2],
}

/// The fault of particle `i`, if it has one (checked in this order).
fn fault<T: Real, const D: usize>(h: &HealthInput<'_, T, D>, i: usize) -> Option<Fault> {
    let x = &h.pos[i];
    if !(x.iter().all(|c| c.finite()) && h.vel[i].iter().all(|c| c.finite()) && h.rho[i].finite()) {
        return Some(Fault::NotFinite);
    }
    if (0..D).any(|d| x[d] < h.min[d] || x[d] > h.max[d]) {
        return Some(Fault::OutOfDomain);
    }
    let ratio = (h.rho[i] / h.rho0[h.material[i] as usize]).to_f64();
    if !(ratio >= h.band[0] && ratio <= h.band[1]) {
        return Some(Fault::Density {
            ratio,
            band: h.band,
        });
    }
    None
}

/// Index and fault of the first unhealthy particle, if any.
pub fn check<T: Real, const D: usize>(h: &HealthInput<'_, T, D>) -> Option<(usize, Fault)> {
    let first = (0..h.pos.len())
        .into_par_iter()
        .with_min_len(1024)
        .position_first(|i| fault(h, i).is_some())?;
    fault(h, first).map(|f| (first, f))
}
