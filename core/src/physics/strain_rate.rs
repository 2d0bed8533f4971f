//! Strain-rate pass and Bingham effective viscosity (only in scenes with a Bingham material).
//!
//! Velocity gradient (gather form): (grad v)_a = sum_b V_b (v_b - v_a) (x) grad_a W_ab, over fluid
//! neighbours and wall particles (walls with their no-slip velocity, so a Bingham mass feels
//! the bed). Rate of strain D = (L + L^T) / 2, gamma_dot = sqrt(2 D:D).
//! Effective viscosity (the Bingham law regularised after Papanastasiou 1987):
//! eta_eff = eta + tau_y (1 - exp(-m gamma_dot)) / gamma_dot, capped at eta_max; its limit at
//! gamma_dot -> 0 is eta + tau_y m.
//!
//! A granular material's yield stress depends on the particle's effective pressure,
//! tau_y = c + mu p', p' = max(0, p_a - p_w(z_a)) (`scene::Friction`): the soil's
//! pressure less the hydrostatic pore-water pressure below the still-water level. mu is
//! tan(phi), or with a rate dependence (`scene::MuI`) the mu(I) of Jop, Forterre & Pouliquen
//! (2006) at the particle's own gamma_dot and p'. Under water
//! p_a is the total pressure (the phases' pressures are continuous at the interface), so p' is
//! the grains' buoyant weight per area in a mass at rest.
//!
//! p_a there is not the particle's own pressure but its neighbours' mean (`grain_pressure`).
//! A weakly compressible pressure carries acoustic noise of the order of rho c0 |dv|, as large
//! as p' itself in a thin moving slide, and the clip at p' = 0 rectifies it, so that the
//! friction of the mean was that of a larger pressure. Measured on NTHMP benchmark 4 at 1 cm
//! (0.5 s after the release): the beads' mean of max(0, p - p_w) was 107 Pa against the mean
//! p - p_w of 44 Pa. The neighbours are those of the same material, each pressure carried to
//! the particle's height along the material's own hydrostatic gradient,
//! p_b + rho_b |g| (z_b - z_a), so that a mass at rest under a level surface gives p_a exactly,
//! also where the neighbourhood is one-sided (at the bed, at the surface of the mass). In a
//! layer on a slope of angle theta the pressure grows by rho |g| cos^2(theta) per metre of
//! height, not rho |g|, so there a one-sided mean is off by rho |g| sin^2(theta) times the
//! neighbours' mean height above the particle: at the bed of the benchmark's 35 degree slope
//! at 1 cm about +60 Pa, against 400-600 Pa of p' there at rest (both estimated, not
//! measured). (A least-squares
//! plane through the neighbours, exact on a slope too, was tried and not kept. Where a
//! deposit thins to one or two particles it extrapolates its noise: a collapsed column crept
//! on at 0.023 m/s at 0.6 s. Kept within two spreads of the neighbours, it gave benchmark 4's
//! WG1 at 1 cm a crest of 0.26 cm and a trough of -0.23 cm, against 0.22 / -0.24 with the
//! particle's own pressure and 0.29 / -0.32 with this mean, and benchmark 5's WG1 a Pearson
//! of 0.83.) The weights are
//! V_b (-x_ab . grad_a W_ab) = -V_b r W'(r) >= 0, the factor of the Morris viscosity that the
//! pair lists hold, so the mean needs no kernel value of its own.

use super::{Contact, Inner, MIN_CHUNK};
use crate::real::Real;
use nalgebra::SMatrix;
use rayon::prelude::*;

/// Bingham constants of a material in the simulation's precision.
#[derive(Clone, Copy, Debug)]
pub struct BinghamParams<T> {
    /// Plastic viscosity eta (Pa s).
    pub eta: T,
    /// Yield stress tau_y (Pa).
    pub tau_y: T,
    /// Papanastasiou exponent m (s).
    pub m: T,
    /// Cap eta_max (Pa s).
    pub eta_max: T,
    /// Coulomb friction of a granular material (None: tau_y is constant).
    pub friction: Option<FrictionParams<T>>,
}

/// A granular material's pressure-dependent yield, tau_y = c + tan(phi) p'
/// (`scene::Friction`), in the simulation's precision.
#[derive(Clone, Copy, Debug)]
pub struct FrictionParams<T> {
    /// tan(phi).
    pub tan_phi: T,
    /// Still-water level (m, last axis) and rho_w |g_z| (Pa/m) of the pore water; None in air.
    pub pore: Option<(T, T)>,
    /// |g_z| (m/s2): the neighbours' pressures are carried to the particle's height along it
    /// (`grain_pressure`); zero where gravity has no downward part.
    pub g_down: T,
    /// The rate dependence of the friction (`scene::MuI`); None: tan(phi) at every rate.
    pub mu_i: Option<MuIParams<T>>,
}

/// `scene::MuI` in the simulation's precision.
#[derive(Clone, Copy, Debug)]
pub struct MuIParams<T> {
    /// d sqrt(rho_s), so that I = gamma_dot d sqrt(rho_s) / sqrt(p').
    pub d_sqrt_rho: T,
    /// mu_2 - mu_s.
    pub rise: T,
    /// I_0.
    pub i0: T,
}

impl<T: Real> MuIParams<T> {
    /// mu(I) - mu_s at shear rate `gamma_dot` (1/s) and effective pressure `p_eff` (Pa):
    /// (mu_2 - mu_s) I / (I + I_0), its numerator and denominator multiplied by sqrt(p') so
    /// that it stays finite as p' -> 0 (I -> infinity, mu -> mu_2) and is 0 at rest.
    #[inline(always)]
    pub fn rise_at(&self, gamma_dot: T, p_eff: T) -> T {
        let num = gamma_dot * self.d_sqrt_rho;
        let den = num + self.i0 * p_eff.sqrt();
        if den > T::zero() {
            self.rise * num / den
        } else {
            T::zero()
        }
    }
}

impl<T: Real> FrictionParams<T> {
    /// Effective pressure p' = max(0, p - p_w) (Pa) at pressure `p` and height `z`.
    #[inline(always)]
    pub fn effective_pressure(&self, p: T, z: T) -> T {
        let pw = match self.pore {
            Some((level, rho_g)) if z < level => rho_g * (level - z),
            _ => T::zero(),
        };
        let e = p - pw;
        if e > T::zero() { e } else { T::zero() }
    }
}

/// The pressure that sets a granular particle's friction: the weighted mean of its
/// same-material neighbours' pressures, each carried to the particle's height along the
/// material's hydrostatic gradient, sum_b w_b (p_b + rho_b g_down (z_b - z_a)) / sum_b w_b
/// (see the module doc). `neighbours` yields (w_b, p_b, rho_b, z_b); without any (or with
/// zero total weight) the particle's own pressure `p_a`.
#[inline(always)]
pub fn grain_pressure<T: Real>(
    p_a: T,
    z_a: T,
    g_down: T,
    neighbours: impl Iterator<Item = (T, T, T, T)>,
) -> T {
    let (mut sum_w, mut sum_p) = (T::zero(), T::zero());
    for (w, p_b, rho_b, z_b) in neighbours {
        sum_w += w;
        sum_p += w * (p_b + rho_b * g_down * (z_b - z_a));
    }
    if sum_w > T::zero() {
        sum_p / sum_w
    } else {
        p_a
    }
}

impl<T: Real> BinghamParams<T> {
    /// Yield stress (Pa) of a particle at pressure `p` (Pa) and height `z` (m), shearing at
    /// `gamma_dot` (1/s): c + mu p' with mu = tan(phi), or mu(I) with a rate dependence.
    #[inline(always)]
    pub fn yield_stress(&self, p: T, z: T, gamma_dot: T) -> T {
        match &self.friction {
            Some(f) => {
                let p_eff = f.effective_pressure(p, z);
                let mu = match &f.mu_i {
                    Some(m) => f.tan_phi + m.rise_at(gamma_dot, p_eff),
                    None => f.tan_phi,
                };
                self.tau_y + mu * p_eff
            }
            None => self.tau_y,
        }
    }

    /// Effective viscosity at shear rate `gamma_dot` (1/s) with the material's constant
    /// yield stress.
    #[inline(always)]
    pub fn effective(&self, gamma_dot: T) -> T {
        self.effective_at(self.tau_y, gamma_dot)
    }

    /// Effective viscosity at shear rate `gamma_dot` (1/s) and yield stress `tau_y` (Pa).
    #[inline(always)]
    pub fn effective_at(&self, tau_y: T, gamma_dot: T) -> T {
        let x = self.m * gamma_dot;
        // For small m gamma_dot use the series (1 - e^-x)/gamma_dot = m (1 - x/2 + x^2/6): no
        // cancellation and no division by a vanishing rate.
        let plastic = if x < T::of(1e-4) {
            tau_y * self.m * (T::one() - x * T::of(0.5) + x * x / T::of(6.0))
        } else {
            tau_y * (T::one() - (-x).exp()) / gamma_dot
        };
        let eta = self.eta + plastic;
        if eta > self.eta_max {
            self.eta_max
        } else {
            eta
        }
    }
}

/// gamma_dot of every fluid particle; Bingham particles' viscosity set to eta_eff.
pub fn run<T: Real, const D: usize>(
    bingham: &[Option<BinghamParams<T>>],
    inner: Inner<'_, T, D>,
    contact: Contact<'_, T, D>,
    shear: &mut [T],
    visc: &mut [T],
) {
    let (fluid, walls) = (inner.fluid, contact.walls);
    shear
        .par_iter_mut()
        .zip(visc.par_iter_mut())
        .enumerate()
        .with_min_len(MIN_CHUNK)
        .for_each(|(a, (g_out, mu_out))| {
            let va = fluid.vel[a];
            let mut l = SMatrix::<T, D, D>::zeros();
            for p in inner.pairs.of(a, fluid.pos[a], fluid.pos) {
                let b = p.b();
                l += (fluid.vel[b] - va) * (p.r * (fluid.vol[b] * p.f)).transpose();
            }
            for p in contact.pairs.of(a, fluid.pos[a], walls.pos) {
                let w = p.b();
                l += (walls.vel_visc[w] - va) * (p.r * (walls.vol[w] * p.f)).transpose();
            }
            let d = (l + l.transpose()) * T::of(0.5);
            let gamma = (d.component_mul(&d).sum() * T::of(2.0)).sqrt();
            *g_out = gamma;
            let mat_a = fluid.material[a];
            if let Some(bp) = &bingham[mat_a as usize] {
                let z_a = fluid.pos[a][D - 1];
                let p = match &bp.friction {
                    Some(fr) => grain_pressure(
                        fluid.pres[a],
                        z_a,
                        fr.g_down,
                        inner
                            .pairs
                            .of(a, fluid.pos[a], fluid.pos)
                            .filter(|p| fluid.material[p.b()] == mat_a)
                            .map(|p| {
                                let b = p.b();
                                let w = -(p.f * p.r2()) * fluid.vol[b];
                                (w, fluid.pres[b], fluid.rho[b], fluid.pos[b][D - 1])
                            }),
                    ),
                    None => fluid.pres[a],
                };
                *mu_out = bp.effective_at(bp.yield_stress(p, z_a, gamma), gamma);
            }
        });
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn papanastasiou_limits() {
        let b = BinghamParams::<f64> {
            eta: 0.15,
            tau_y: 750.0,
            m: 100.0,
            eta_max: 1e9,
            friction: None,
        };
        // gamma_dot -> 0: eta + tau_y m
        assert!((b.effective(0.0) - (0.15 + 75000.0)).abs() < 1e-6);
        // large rate: eta + tau_y / gamma_dot
        let g = 1e3;
        assert!((b.effective(g) - (0.15 + 750.0 / g)).abs() < 1e-9);
        // both sides of the series switch (m gamma_dot = 1e-4) against the exact law written
        // with expm1, which has no cancellation
        for g in [1e-8f64, 0.5e-6, 0.999e-6, 1.001e-6, 2e-6, 1e-2] {
            let exact = 0.15 + 750.0 * (-(-100.0 * g).exp_m1()) / g;
            assert!(
                (b.effective(g) - exact).abs() <= 1e-9 * exact,
                "gamma_dot {g}: {} vs {exact}",
                b.effective(g)
            );
        }
        let capped = BinghamParams {
            eta_max: 1000.0,
            ..b
        };
        assert_eq!(capped.effective(0.0), 1000.0);
    }

    #[test]
    fn grain_pressure_averages_out_noise_and_is_exact_in_a_mass_at_rest() {
        let (rho, g) = (1951.0, 9.81);
        // A mass at rest under a level surface: p = p_a - rho g (z - z_a). Neighbours in the
        // particle's own row and above it only (a particle on the bed): the mean is p_a
        // exactly, where the plain mean of their pressures is 132 Pa lower.
        let (p_a, z_a) = (800.0, 0.1);
        let at_rest = |z: f64| p_a - rho * g * (z - z_a);
        let one_sided = [(0.3, 0.1), (0.3, 0.1), (0.5, 0.11), (0.2, 0.12)]
            .map(|(w, z)| (w, at_rest(z), rho, z));
        let plain = one_sided.iter().map(|n| n.0 * n.1).sum::<f64>() / 1.3;
        assert!(p_a - plain > 130.0, "{plain}");
        let p = grain_pressure(p_a, z_a, g, one_sided.into_iter());
        assert!((p - p_a).abs() < 1e-9, "{p}");
        // Noise of +-600 Pa in pairs of equal weight, and +600 Pa on the particle itself
        // (which has no weight): the mean is p_a.
        let noisy = [
            (0.4, 0.11, 600.0),
            (0.4, 0.09, -600.0),
            (0.2, 0.12, 600.0),
            (0.2, 0.08, -600.0),
        ]
        .map(|(w, z, n)| (w, at_rest(z) + n, rho, z));
        let p = grain_pressure(p_a + 600.0, z_a, g, noisy.into_iter());
        assert!((p - p_a).abs() < 1e-9, "{p}");
        // No neighbours of its material: its own pressure.
        assert_eq!(grain_pressure(p_a, z_a, g, std::iter::empty()), p_a);
    }

    #[test]
    fn granular_yield_stress_follows_the_effective_pressure() {
        let rho_g = 1000.0 * 9.81;
        let b = BinghamParams::<f64> {
            eta: 0.1,
            tau_y: 50.0,
            m: 100.0,
            eta_max: 1e5,
            friction: Some(FrictionParams {
                tan_phi: 30f64.to_radians().tan(),
                pore: Some((1.0, rho_g)),
                g_down: 9.81,
                mu_i: None,
            }),
        };
        let tan_phi = 30f64.to_radians().tan();
        // 0.4 m under the water line: p_w = 0.4 rho_w g; the rest of p is the grains'.
        let p = 0.4 * rho_g + 2000.0;
        assert!((b.yield_stress(p, 0.6, 1.0) - (50.0 + tan_phi * 2000.0)).abs() < 1e-9);
        // Less pressure than the pore water carries: no friction, the cohesion alone.
        assert_eq!(b.yield_stress(0.2 * rho_g, 0.6, 1.0), 50.0);
        // Above the water line the grains carry the whole pressure.
        assert!((b.yield_stress(300.0, 1.2, 1.0) - (50.0 + tan_phi * 300.0)).abs() < 1e-9);
        // Dry: the whole pressure, negative pressure clamped.
        let dry = BinghamParams {
            friction: Some(FrictionParams {
                tan_phi,
                pore: None,
                g_down: 9.81,
                mu_i: None,
            }),
            ..b
        };
        assert!((dry.yield_stress(p, 0.6, 1.0) - (50.0 + tan_phi * p)).abs() < 1e-9);
        assert_eq!(dry.yield_stress(-10.0, 0.6, 1.0), 50.0);
        // The viscosity is the Bingham law's at that yield stress.
        let tau = dry.yield_stress(p, 0.6, 1.0);
        assert_eq!(
            dry.effective_at(tau, 2.0),
            BinghamParams {
                tau_y: tau,
                friction: None,
                ..b
            }
            .effective(2.0)
        );
    }

    #[test]
    fn mu_of_i_rises_from_the_static_friction_to_its_limit() {
        // Jop et al. (2006) glass beads: mu_s = tan 20.9, mu_2 = tan 32.76, I_0 = 0.279;
        // d = 0.5 mm, rho_s = 2500 kg/m3.
        let (mu_s, mu_2, i0, d, rho_s) = (
            20.9f64.to_radians().tan(),
            32.76f64.to_radians().tan(),
            0.279f64,
            0.5e-3f64,
            2500.0f64,
        );
        let b = BinghamParams::<f64> {
            eta: 0.0,
            tau_y: 0.0,
            m: 100.0,
            eta_max: 1e5,
            friction: Some(FrictionParams {
                tan_phi: mu_s,
                pore: None,
                g_down: 9.81,
                mu_i: Some(MuIParams {
                    d_sqrt_rho: d * rho_s.sqrt(),
                    rise: mu_2 - mu_s,
                    i0,
                }),
            }),
        };
        let p = 400.0;
        // The shear rate at which I = I_0: mu halfway between mu_s and mu_2.
        let rate_at = |i: f64| i * (p / rho_s).sqrt() / d;
        let mu = |gamma: f64| b.yield_stress(p, 0.0, gamma) / p;
        assert_eq!(mu(0.0), mu_s);
        assert!((mu(rate_at(i0)) - 0.5 * (mu_s + mu_2)).abs() < 1e-12);
        let i = 0.05;
        let expected = mu_s + (mu_2 - mu_s) / (i0 / i + 1.0);
        assert!((mu(rate_at(i)) - expected).abs() < 1e-12);
        assert!((mu(rate_at(1e6)) - mu_2).abs() < 1e-6);
        // No effective pressure: no friction, and nothing undefined at rest.
        assert_eq!(b.yield_stress(-5.0, 0.0, 10.0), 0.0);
        assert_eq!(b.yield_stress(0.0, 0.0, 0.0), 0.0);
        let f32_mu = MuIParams::<f32> {
            d_sqrt_rho: (d * rho_s.sqrt()) as f32,
            rise: (mu_2 - mu_s) as f32,
            i0: i0 as f32,
        }
        .rise_at(rate_at(i) as f32, p as f32);
        assert!((f32_mu as f64 - (expected - mu_s)).abs() < 1e-6, "{f32_mu}");
    }
}
