//! Pairwise terms, one function each, with the equation they implement. `f` is F(r) = W'(r)/r
//! (non-positive), `r` = x_a - x_b, `r2` = |r|^2, so grad_a W_ab = f r.

use crate::real::{Real, Vector};

/// Pressure acceleration (symmetric form, conserves momentum):
/// a_a += -m_b (p_a + p_b) / (rho_a rho_b) grad_a W_ab, written with V_b = m_b / rho_b.
#[inline(always)]
pub fn pressure<T: Real, const D: usize>(
    vol_b: T,
    p_a: T,
    p_b: T,
    inv_rho_a: T,
    f: T,
    r: &Vector<T, D>,
) -> Vector<T, D> {
    r * (-(vol_b * (p_a + p_b) * inv_rho_a) * f)
}

/// Laminar viscosity of Morris, Fox & Zhu (1997), eq. 8:
/// a_a += m_b (mu_a + mu_b) / (rho_a rho_b) (x_ab . grad_a W_ab) / (r^2 + eps^2) v_ab,
/// with x_ab . grad_a W_ab = f r^2, eps^2 = 0.01 h^2 and V_b = m_b / rho_b; `inv_r2e` is
/// 1 / (r^2 + eps^2).
#[allow(clippy::too_many_arguments)]
#[inline(always)]
pub fn laminar<T: Real, const D: usize>(
    vol_b: T,
    mu_sum: T,
    inv_rho_a: T,
    f: T,
    r2: T,
    inv_r2e: T,
    v_ab: &Vector<T, D>,
) -> Vector<T, D> {
    v_ab * laminar_rate(vol_b, mu_sum, inv_rho_a, f, r2, inv_r2e)
}

/// The scalar factor of `laminar` (1/s, non-positive): a_a += rate v_ab. The implicit viscous
/// step builds its matrix from the same factor.
#[inline(always)]
pub fn laminar_rate<T: Real>(vol_b: T, mu_sum: T, inv_rho_a: T, f: T, r2: T, inv_r2e: T) -> T {
    vol_b * mu_sum * inv_rho_a * f * r2 * inv_r2e
}

/// Monaghan (1992) artificial viscosity: for approaching pairs (v_ab . x_ab < 0),
/// Pi_ab = -alpha c0 mu_ab / rho_mean with mu_ab = h v_ab . x_ab / (r^2 + eps^2), and
/// a_a += -m_b Pi_ab grad_a W_ab. `alpha_c0_h` is alpha c0 h and `inv_r2e` 1 / (r^2 + eps^2).
#[allow(clippy::too_many_arguments)]
#[inline(always)]
pub fn artificial<T: Real, const D: usize>(
    m_b: T,
    rho_a: T,
    rho_b: T,
    alpha_c0_h: T,
    f: T,
    r: &Vector<T, D>,
    inv_r2e: T,
    v_ab: &Vector<T, D>,
) -> Vector<T, D> {
    let vr = v_ab.dot(r);
    if vr >= T::zero() {
        return Vector::zeros();
    }
    let pi = -alpha_c0_h * vr * inv_r2e * T::of(2.0) / (rho_a + rho_b);
    r * (-m_b * pi * f)
}

/// Wall repulsion of seed eq. 11 (Monaghan 1994, Lennard-Jones form, n1 = 12, n2 = 4), as an
/// acceleration on the fluid particle: D [(r0/r)^12 - (r0/r)^4] x_ab / r^2 for r < r0, else 0.
#[inline(always)]
pub fn repulsion<T: Real, const D: usize>(
    strength: T,
    r0: T,
    r: &Vector<T, D>,
    r2: T,
) -> Vector<T, D> {
    if r2 >= r0 * r0 || r2 == T::zero() {
        return Vector::zeros();
    }
    let q2 = r0 * r0 / r2;
    let q4 = q2 * q2;
    let q12 = q4 * q4 * q4;
    r * (strength * (q12 - q4) / r2)
}

/// Every fluid-wall (contact) term of the momentum pass added to `acc`, the acceleration of
/// fluid particle a from wall particle w, in this order: the dummy-wall pressure (when
/// `dummy` and p_w >= 0), the no-slip laminar viscosity with mu_a + mu_a and the wall's viscous velocity
/// (when `laminar`; `v_aw` = v_a - v_w,visc), and the repulsion. The momentum pass and the
/// body-force pass (its reaction) share it, so a body feels exactly what the fluid does.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
pub fn wall_contact<T: Real, const D: usize>(
    acc: &mut Vector<T, D>,
    dummy: bool,
    laminar: bool,
    vol_w: T,
    p_a: T,
    p_w: T,
    inv_rho_a: T,
    mu_a: T,
    f: T,
    r: &Vector<T, D>,
    r2: T,
    eps2: T,
    v_aw: &Vector<T, D>,
    strength: T,
    r0: T,
) {
    // A wall particle with negative pressure stands above the water (dummy_walls): no
    // pressure term, as from the air there.
    if dummy && p_w >= T::zero() {
        *acc += pressure(vol_w, p_a, p_w, inv_rho_a, f, r);
    }
    if laminar {
        let inv_r2e = T::one() / (r2 + eps2);
        *acc += self::laminar(vol_w, mu_a + mu_a, inv_rho_a, f, r2, inv_r2e, v_aw);
    }
    *acc += repulsion(strength, r0, r, r2);
}

/// Continuity (seed section 2.2): drho_a/dt += rho_a V_b (v_a - v_b) . grad_a W_ab, V_b = m_b / rho_b.
#[inline(always)]
pub fn continuity<T: Real, const D: usize>(
    rho_a: T,
    vol_b: T,
    v_ab: &Vector<T, D>,
    f: T,
    r: &Vector<T, D>,
) -> T {
    rho_a * vol_b * v_ab.dot(r) * f
}

/// delta-SPH density diffusion (Molteni & Colagrossi 2009) with the hydrostatic part removed
/// (after Fourtakas et al. 2019): drho_a/dt += 2 delta h c0 psi_ab F_ab V_b with
/// psi_ab = (rho_a - rho_b) - (drho/dz)_H . x_ab, where the hydrostatic density gradient of the
/// Tait fluid is drho/dz = rho g / c(rho)^2, c(rho)^2 = c0^2 (rho/rho0)^6, taken at the pair's
/// mean density. `coef` is 2 delta h c0 and `hydro` is rho0 / c0^2. With the local sound speed
/// (rather than c0) psi vanishes for the discrete model's exact hydrostatic column
/// (ANALYTICAL.md section 1), so still water stays still.
// A pair formula takes its operands directly; bundling them would hide the equation.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
pub fn diffusion<T: Real, const D: usize>(
    coef: T,
    rho_a: T,
    rho_b: T,
    rho0: T,
    hydro: T,
    g: &Vector<T, D>,
    r: &Vector<T, D>,
    f: T,
    vol_b: T,
) -> T {
    let x = rho0 * T::of(2.0) / (rho_a + rho_b); // rho0 / rho_mean
    let x2 = x * x;
    let psi = (rho_a - rho_b) - hydro * x2 * x2 * x * g.dot(r);
    coef * psi * f * vol_b
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector2;

    #[test]
    fn repulsion_vanishes_at_r0_and_pushes_apart_inside() {
        let r0 = 0.01f64;
        assert_eq!(
            repulsion(10.0f64, r0, &Vector2::new(0.0, r0), r0 * r0),
            Vector2::zeros()
        );
        let r = Vector2::new(0.0, 0.5 * r0);
        let a = repulsion(10.0, r0, &r, r.norm_squared());
        assert!(a[1] > 0.0 && a[0] == 0.0);
    }

    #[test]
    fn diffusion_is_zero_for_the_hydrostatic_difference() {
        use crate::eos::{Tait, hydrostatic_density};
        let (rho0, c0, g) = (1000.0f64, 20.0f64, Vector2::new(0.0f64, -9.81));
        let b = Tait::<f64>::new(rho0, c0).b;
        let dz = 0.02;
        let hydro = rho0 / (c0 * c0);
        let r = Vector2::new(0.0, dz); // a above b
        for depth in [0.1, 1.0, 3.0] {
            let rho_a = hydrostatic_density(rho0, b, 9.81, depth);
            let rho_b = hydrostatic_density(rho0, b, 9.81, depth + dz);
            let plain = diffusion(1.0, rho_a, rho_b, rho0, 0.0, &g, &r, -1.0, 1.0);
            let corrected = diffusion(1.0, rho_a, rho_b, rho0, hydro, &g, &r, -1.0, 1.0);
            // The correction removes the hydrostatic difference to second order in dz.
            assert!(
                corrected.abs() < 1e-3 * plain.abs(),
                "depth {depth}: {corrected} vs {plain}"
            );
        }
        // and it raises a density below its neighbour's
        let d: f64 = diffusion(
            1.0,
            999.0,
            1001.0,
            1000.0,
            0.0,
            &g,
            &Vector2::new(0.01, 0.0),
            -1.0,
            1.0,
        );
        assert!(d > 0.0);
    }
}
