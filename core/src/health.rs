//! Health checks run after every step. A particle whose position, velocity or density is NaN
//! or infinite stops the run at once (the first such particle, lowest index, is reported). A
//! particle outside the domain or with rho / rho0 outside the allowed band is not a fault of
//! the run but of that particle (a splash, a drop thrown over a wall): it is excluded
//! (`exclusion`), and the run stops only when the excluded mass passes the scene's limit.

use crate::real::{Real, Vector};
use rayon::prelude::*;
use std::fmt;

/// What is wrong with a particle, or with the run.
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
    /// The excluded particles' mass passed the scene's limit (or no fluid is left).
    ExcludedMass {
        /// Excluded mass over the initial fluid mass.
        fraction: f64,
        /// The limit, as a fraction.
        limit: f64,
        /// Particles excluded because they left the domain.
        out_of_domain: usize,
        /// Particles excluded because their density left the band.
        density: usize,
        /// Allowed density band.
        band: [f64; 2],
    },
}

impl Fault {
    /// True for the faults that exclude the particle rather than stop the run.
    pub fn excludes(&self) -> bool {
        matches!(self, Fault::OutOfDomain | Fault::Density { .. })
    }

    /// What to try, for the fault at hand.
    fn hint(&self) -> String {
        match self {
            Fault::NotFinite => "a value that turns infinite within one step means the step was \
                 too long for the forces on that particle: try `set cfl 0.125` and `set force_coef \
                 0.125`; if it happens in the first steps, check that no fluid starts inside a \
                 wall or a body and that the densities and viscosities are in SI units"
                .into(),
            Fault::OutOfDomain => "the particle is excluded and the run goes on".into(),
            Fault::Density { .. } => "the particle is excluded and the run goes on".into(),
            Fault::ExcludedMass {
                out_of_domain,
                density,
                ..
            } => {
                let raise = "or allow more with `set max_excluded 5 %` if the lost fluid does not \
                             matter to the result (excluded.csv lists every excluded particle)";
                if out_of_domain >= density {
                    format!(
                        "most particles left through the domain's bounds: enlarge the domain \
                         where the flow goes (a taller domain for splashes and run-up), {raise}"
                    )
                } else {
                    format!(
                        "most particles were excluded for their density: a stiffer fluid (`set \
                         sound_speed_factor 20`) keeps density changes smaller and a finer \
                         spacing resolves thin jets, {raise}"
                    )
                }
            }
        }
    }
}

impl fmt::Display for Fault {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Fault::NotFinite => write!(f, "has a NaN or infinite value"),
            Fault::OutOfDomain => write!(f, "left the domain"),
            Fault::Density { ratio, band } => write!(
                f,
                "has density ratio rho/rho0 = {ratio:.4}, outside [{}, {}]",
                band[0], band[1]
            ),
            Fault::ExcludedMass {
                fraction,
                limit,
                out_of_domain,
                density,
                band,
            } => write!(
                f,
                "excluded fluid mass reached {:.3}% of the initial fluid mass, above the limit of \
                 {}% ({} particles left the domain, {} left the density band [{}, {}])",
                100.0 * fraction,
                100.0 * limit,
                out_of_domain,
                density,
                band[0],
                band[1]
            ),
        }
    }
}

/// A failed health check: which particle, where, when.
#[derive(Clone, Debug, PartialEq)]
pub struct HealthError {
    /// What is wrong.
    pub fault: Fault,
    /// Stable particle id (for `ExcludedMass`, the last particle excluded).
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
        let state = format!(
            "at t = {:.6} s (step {}), position {:?} m, velocity {:?} m/s; last dt = {:.3e} s ({} limit)",
            self.time, self.step, self.position, self.velocity, self.dt, self.limit
        );
        match &self.fault {
            Fault::ExcludedMass { .. } => write!(
                f,
                "the {}; the last excluded particle was {} {state}. Hint: {}",
                self.fault,
                self.particle,
                self.fault.hint()
            ),
            _ => write!(
                f,
                "particle {} {} {state}. Hint: {}",
                self.particle,
                self.fault,
                self.fault.hint()
            ),
        }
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

/// What a check found.
#[derive(Debug, Default, PartialEq)]
pub struct Findings {
    /// The first particle with a NaN or infinite value: the run must stop.
    pub not_finite: Option<usize>,
    /// The particles to exclude, by increasing index, with their reason.
    pub exclude: Vec<(usize, Fault)>,
}

/// Every unhealthy particle, in index order (the same for any thread count).
pub fn check<T: Real, const D: usize>(h: &HealthInput<'_, T, D>) -> Findings {
    sweep(h, &[]).0
}

/// [`check`], and in the same parallel pass the largest |v|^2 and |a|^2 (m^2/s^2, m^2/s^4)
/// over all particles (the dt limits' inputs; `acc` empty gives 0 for |a|^2). The maxima
/// include the particles found unhealthy: with any finding they must be taken again after
/// the exclusions.
pub fn sweep<T: Real, const D: usize>(
    h: &HealthInput<'_, T, D>,
    acc: &[Vector<T, D>],
) -> (Findings, f64, f64) {
    type Part = (Vec<(usize, Fault)>, f64, f64);
    let (faults, vmax2, amax2) = (0..h.pos.len())
        .into_par_iter()
        .with_min_len(1024)
        .fold(
            || (Vec::new(), 0.0, 0.0),
            |(mut faults, v2, a2): Part, i| {
                if let Some(f) = fault(h, i) {
                    faults.push((i, f));
                }
                let a = acc.get(i).map_or(0.0, |a| a.norm_squared().to_f64());
                (faults, v2.max(h.vel[i].norm_squared().to_f64()), a2.max(a))
            },
        )
        .reduce(
            || (Vec::new(), 0.0, 0.0),
            // In index order: rayon's reduce joins neighbouring parts left to right.
            |(mut fa, va, aa), (fb, vb, ab)| {
                fa.extend(fb);
                (fa, va.max(vb), aa.max(ab))
            },
        );
    (findings(faults), vmax2, amax2)
}

fn findings(faults: Vec<(usize, Fault)>) -> Findings {
    let not_finite = faults
        .iter()
        .find(|(_, f)| *f == Fault::NotFinite)
        .map(|(i, _)| *i);
    let exclude = if not_finite.is_some() {
        Vec::new()
    } else {
        faults
    };
    Findings {
        not_finite,
        exclude,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector2;

    fn input<'a>(
        pos: &'a [Vector2<f64>],
        vel: &'a [Vector2<f64>],
        rho: &'a [f64],
        material: &'a [u16],
    ) -> HealthInput<'a, f64, 2> {
        HealthInput {
            pos,
            vel,
            rho,
            material,
            rho0: &[1000.0],
            min: Vector2::new(0.0, 0.0),
            max: Vector2::new(1.0, 1.0),
            band: [0.7, 1.3],
        }
    }

    #[test]
    fn out_of_domain_and_density_exclude_in_index_order_and_nan_stops() {
        let pos = [
            Vector2::new(0.5, 0.5),
            Vector2::new(0.5, 1.5),
            Vector2::new(0.5, 0.5),
            Vector2::new(0.2, 0.2),
        ];
        let vel = [Vector2::zeros(); 4];
        let rho = [1000.0, 1000.0, 650.0, 1000.0];
        let mat = [0u16; 4];
        let found = check(&input(&pos, &vel, &rho, &mat));
        assert_eq!(found.not_finite, None);
        assert_eq!(found.exclude.len(), 2);
        assert_eq!(found.exclude[0], (1, Fault::OutOfDomain));
        assert_eq!(found.exclude[1].0, 2);
        assert!(matches!(found.exclude[1].1, Fault::Density { .. }));
        let rho = [1000.0, 1000.0, 650.0, f64::NAN];
        let found = check(&input(&pos, &vel, &rho, &mat));
        assert_eq!(found.not_finite, Some(3));
        assert!(found.exclude.is_empty());
    }

    #[test]
    fn each_stop_has_its_own_hint() {
        let mass = |out_of_domain, density| Fault::ExcludedMass {
            fraction: 0.02,
            limit: 0.01,
            out_of_domain,
            density,
            band: [0.7, 1.3],
        };
        let nan = Fault::NotFinite.hint();
        let domain = mass(5, 1).hint();
        let dens = mass(1, 5).hint();
        assert!(nan.contains("cfl") && !nan.contains("max_excluded"));
        assert!(domain.contains("enlarge the domain") && domain.contains("max_excluded"));
        assert!(dens.contains("sound_speed_factor") && !dens.contains("enlarge"));
    }
}
