//! Translational slide motion on an incline (Watts 1998, Grilli &
//! Watts 2005): the balance of buoyancy-reduced weight, basal Coulomb friction, added mass and
//! quadratic drag,
//!   (gamma + Cm) rho_w V s'' = (gamma - 1) rho_w V g (sin theta - mu_c cos theta)
//!                              - rho_w Cd A_f s'^2 / 2,
//! has from rest the solution u(t) = u_t tanh(t / t0), s(t) = s0 ln cosh(t / t0), with
//! a0 = g (gamma - 1)(sin theta - mu_c cos theta) / (gamma + Cm),
//! u_t = sqrt(2 (gamma - 1) V g (sin theta - mu_c cos theta) / (Cd A_f)),
//! t0 = u_t / a0 and s0 = u_t^2 / a0.

/// The motion law s(t) = s0 ln cosh(t / t0) given by its initial acceleration and terminal
/// velocity.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SlideLaw {
    /// Initial acceleration a0 (m/s2).
    pub a0: f64,
    /// Terminal velocity u_t (m/s).
    pub u_t: f64,
}

impl SlideLaw {
    /// True when the law does not move (a0 or u_t not positive).
    pub fn at_rest(&self) -> bool {
        !(self.a0 > 0.0 && self.u_t > 0.0)
    }

    /// t0 = u_t / a0 (s).
    pub fn t0(&self) -> f64 {
        self.u_t / self.a0
    }

    /// s0 = u_t^2 / a0 (m).
    pub fn s0(&self) -> f64 {
        self.u_t * self.u_t / self.a0
    }

    /// Displacement along the slope s(t) = s0 ln cosh(t / t0) (m); ln cosh written as
    /// x + ln((1 + e^-2x) / 2) so that it does not overflow for large t.
    pub fn displacement(&self, t: f64) -> f64 {
        if self.at_rest() {
            return 0.0;
        }
        let x = (t / self.t0()).abs();
        self.s0() * (x + (0.5 * (1.0 + (-2.0 * x).exp())).ln())
    }

    /// Velocity u(t) = u_t tanh(t / t0) (m/s).
    pub fn velocity(&self, t: f64) -> f64 {
        if self.at_rest() {
            return 0.0;
        }
        self.u_t * (t / self.t0()).tanh()
    }

    /// Acceleration a(t) = a0 / cosh^2(t / t0) (m/s2).
    pub fn acceleration(&self, t: f64) -> f64 {
        if self.at_rest() {
            return 0.0;
        }
        let c = (t / self.t0()).cosh();
        self.a0 / (c * c)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn law_is_consistent_and_has_its_limits() {
        let law = SlideLaw {
            a0: 1.12,
            u_t: 1.70,
        };
        // s' = u, u' = a by central differences.
        for t in [0.1, 0.5, 1.0, 2.0, 5.0] {
            let e = 1e-5;
            let ds = (law.displacement(t + e) - law.displacement(t - e)) / (2.0 * e);
            let du = (law.velocity(t + e) - law.velocity(t - e)) / (2.0 * e);
            assert!((ds - law.velocity(t)).abs() < 1e-8, "t = {t}");
            assert!((du - law.acceleration(t)).abs() < 1e-6, "t = {t}");
        }
        // Start: s ~ a0 t^2 / 2; late: u -> u_t; no overflow far out.
        assert!((law.displacement(1e-3) - 0.5 * 1.12 * 1e-6).abs() < 1e-12);
        assert!((law.velocity(20.0) - 1.70).abs() < 1e-9);
        assert!(law.displacement(1e4).is_finite());
        // The law with u_t = 1.70 m/s, a0 = 1.12 m/s2: 0.524 m at 1.0 s and 1.79 m at 2.0 s.
        assert!((law.displacement(1.0) - 0.524).abs() < 5e-4);
        assert!((law.displacement(2.0) - 1.79).abs() < 1e-3);
    }

    #[test]
    fn a_law_at_rest_does_not_move() {
        let held = SlideLaw { a0: 0.0, u_t: 0.0 };
        assert!(held.at_rest());
        assert_eq!(held.velocity(1.0), 0.0);
        assert_eq!(held.displacement(3.0), 0.0);
    }
}
