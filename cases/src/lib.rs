//! Standard scenes built in code, and the analytical solutions they are checked against: the
//! benchmark dam break (a 1 m x 2 m column in a 4 m x 3 m tank), the Martin & Moyce column, a
//! hydrostatic tank, start-up plane Poiseuille flow (Morris, Fox & Zhu 1997), Bingham plane
//! Poiseuille flow, a Bingham layer on an incline and a 3D dam break. The command line's
//! `example` and `bench` and the tests use these; scenario files describe the same. They live
//! outside the core so that its public API is the solver's alone.

use slidewave_core::scene::{
    Aabb, FluidMaterial, FluidRegion, Numerics, OutputSettings, RegionShape, Scene, Wall,
};

/// Water at 20 C: 1000 kg/m3, 1.0e-3 Pa s unless a case says otherwise.
pub fn water(viscosity: f64) -> FluidMaterial {
    FluidMaterial {
        name: "water".into(),
        density: 1000.0,
        viscosity,
        bingham: None,
    }
}

/// Solid boxes around the inner box `[0, size]` on every side except the top (last axis),
/// `thick` deep, reaching `top` above the floor.
pub fn open_tank(size: &[f64], top: f64, thick: f64) -> Vec<Wall> {
    let dim = size.len();
    let mut walls = Vec::new();
    let mut lo = vec![-thick; dim];
    let mut hi: Vec<f64> = size.iter().map(|s| s + thick).collect();
    hi[dim - 1] = 0.0;
    walls.push(Wall::Box(Aabb::new(&lo, &hi))); // floor
    for d in 0..dim - 1 {
        for side in [0, 1] {
            lo = vec![-thick; dim];
            hi = size.iter().map(|s| s + thick).collect();
            hi[dim - 1] = top;
            if side == 0 {
                hi[d] = 0.0;
            } else {
                lo[d] = size[d];
            }
            walls.push(Wall::Box(Aabb::new(&lo, &hi)));
        }
    }
    walls
}

/// 2D dam break: a water column `width` x `height` against the left wall of an open tank
/// `tank_w` x `tank_h`. With width 1, height 2, tank 4 x 3 this is the standard benchmark
/// reported by other SPH codes; the column is Martin & Moyce's n^2 = 2 geometry.
pub fn dam_break_2d(
    spacing: f64,
    width: f64,
    height: f64,
    tank_w: f64,
    tank_h: f64,
    duration: f64,
) -> Scene {
    let thick = 4.0 * spacing;
    Scene {
        name: "dam-break-2d".into(),
        dimension: 2,
        spacing,
        duration,
        gravity: vec![0.0, -9.81],
        domain: Aabb::new(&[0.0, 0.0], &[tank_w, tank_h]),
        periodic: vec![false, false],
        pressure_gradient: Vec::new(),
        fluids: vec![water(1.0e-3)],
        regions: vec![FluidRegion {
            material: 0,
            shape: RegionShape::Box(Aabb::new(&[0.0, 0.0], &[width, height])),
        }],
        domain_walls: Vec::new(),
        walls: open_tank(&[tank_w, tank_h], tank_h, thick),
        bodies: Vec::new(),
        numerics: Numerics::default(),
        output: OutputSettings::default(),
    }
}

/// The benchmark dam break (1 m x 2 m column, 4 m x 3 m tank) at a given spacing, run to 0.2 s.
pub fn benchmark_dam_break(spacing: f64) -> Scene {
    let mut s = dam_break_2d(spacing, 1.0, 2.0, 4.0, 3.0, 0.2);
    s.name = format!("dam-break-bench-dp{spacing}");
    s
}

/// The 3D benchmark dam break: `dam_break_3d` run to 0.2 s (about 100,000 particles at
/// 0.015 m: 38,000 fluid in the column, the rest in the tank's walls).
pub fn benchmark_dam_break_3d(spacing: f64) -> Scene {
    let mut s = dam_break_3d(spacing, 0.2);
    s.name = format!("dam-break-3d-bench-dp{spacing}");
    s
}

/// 3D dam break: column `[0, 0.4] x [0, 0.4] x [0, 0.8]` m in an open tank 1.6 x 0.4 x 1.0 m.
pub fn dam_break_3d(spacing: f64, duration: f64) -> Scene {
    let size = [1.6, 0.4, 1.0];
    Scene {
        name: "dam-break-3d".into(),
        dimension: 3,
        spacing,
        duration,
        gravity: vec![0.0, 0.0, -9.81],
        domain: Aabb::new(&[0.0, 0.0, 0.0], &size),
        periodic: vec![false; 3],
        pressure_gradient: Vec::new(),
        fluids: vec![water(1.0e-3)],
        regions: vec![FluidRegion {
            material: 0,
            shape: RegionShape::Box(Aabb::new(&[0.0, 0.0, 0.0], &[0.4, 0.4, 0.8])),
        }],
        domain_walls: Vec::new(),
        walls: open_tank(&size, size[2], 4.0 * spacing),
        bodies: Vec::new(),
        numerics: Numerics::default(),
        output: OutputSettings::default(),
    }
}

/// Still water of depth `depth` in a tank `width` wide (2D) or `width` x `width` (3D).
pub fn hydrostatic_tank(
    dimension: usize,
    spacing: f64,
    width: f64,
    depth: f64,
    duration: f64,
) -> Scene {
    let mut size = vec![width; dimension];
    size[dimension - 1] = 2.0 * depth;
    let mut g = vec![0.0; dimension];
    g[dimension - 1] = -9.81;
    Scene {
        name: format!("hydrostatic-{dimension}d"),
        dimension,
        spacing,
        duration,
        gravity: g,
        domain: Aabb::new(&vec![0.0; dimension], &size),
        periodic: vec![false; dimension],
        pressure_gradient: Vec::new(),
        fluids: vec![water(1.0e-3)],
        regions: vec![FluidRegion {
            material: 0,
            shape: RegionShape::BelowLevel(depth),
        }],
        domain_walls: Vec::new(),
        walls: open_tank(&size, size[dimension - 1], 4.0 * spacing),
        bodies: Vec::new(),
        numerics: Numerics::default(),
        output: OutputSettings::default(),
    }
}

/// Parameters of the start-up plane Poiseuille case of Morris, Fox & Zhu (1997).
#[derive(Clone, Copy, Debug)]
pub struct Poiseuille {
    /// Channel width L (m).
    pub width: f64,
    /// Kinematic viscosity nu (m2/s).
    pub nu: f64,
    /// Driving body force F (m/s2).
    pub force: f64,
    /// Density (kg/m3).
    pub rho: f64,
}

impl Poiseuille {
    /// Morris et al. 1997: L = 1 mm, nu = 1e-6 m2/s, F = 2e-4 m/s2, rho = 1000 kg/m3.
    pub const MORRIS: Poiseuille = Poiseuille {
        width: 1e-3,
        nu: 1e-6,
        force: 2e-4,
        rho: 1000.0,
    };

    /// Start-up series solution (Morris, Fox & Zhu 1997, eq. 22) at height y and time t, `terms` odd modes.
    pub fn velocity(&self, y: f64, t: f64, terms: usize) -> f64 {
        let (l, nu, f) = (self.width, self.nu, self.force);
        let pi = std::f64::consts::PI;
        let mut u = f * y * (l - y) / (2.0 * nu);
        for n in 0..terms {
            let k = (2 * n + 1) as f64;
            u -= 4.0 * f * l * l / (nu * pi.powi(3) * k.powi(3))
                * (k * pi * y / l).sin()
                * (-k * k * pi * pi * nu * t / (l * l)).exp();
        }
        u
    }

    /// Peak steady velocity F L^2 / (8 nu) (m/s).
    pub fn peak(&self) -> f64 {
        self.force * self.width * self.width / (8.0 * self.nu)
    }

    /// The scene: periodic in x over `cells_x` spacings, `across` particles across the channel.
    pub fn scene(&self, across: usize, cells_x: usize, duration: f64) -> Scene {
        let dp = self.width / across as f64;
        let lx = cells_x as f64 * dp;
        let thick = 4.0 * dp;
        Scene {
            name: "poiseuille-2d".into(),
            dimension: 2,
            spacing: dp,
            duration,
            gravity: vec![self.force, 0.0],
            domain: Aabb::new(&[0.0, 0.0], &[lx, self.width]),
            periodic: vec![true, false],
            pressure_gradient: Vec::new(),
            fluids: vec![FluidMaterial {
                name: "fluid".into(),
                density: self.rho,
                viscosity: self.nu * self.rho,
                bingham: None,
            }],
            regions: vec![FluidRegion {
                material: 0,
                shape: RegionShape::BelowLevel(self.width),
            }],
            domain_walls: Vec::new(),
            walls: vec![
                Wall::Box(Aabb::new(&[-lx, -thick], &[2.0 * lx, 0.0])),
                Wall::Box(Aabb::new(
                    &[-lx, self.width],
                    &[2.0 * lx, self.width + thick],
                )),
            ],
            bodies: Vec::new(),
            numerics: Numerics {
                max_speed: Some(self.peak()),
                artificial_viscosity: 0.0,
                ..Numerics::default()
            },
            output: OutputSettings::default(),
        }
    }
}

/// Steady plane Poiseuille flow of a Bingham fluid (plug of half-width tau_y / G): walls at y = 0 and
/// y = 2h, driving gradient G = rho F along x, periodic in x.
#[derive(Clone, Copy, Debug)]
pub struct BinghamPoiseuille {
    /// Half-width h (m).
    pub half_width: f64,
    /// Density (kg/m3).
    pub rho: f64,
    /// Plastic viscosity mu_p (Pa s).
    pub mu: f64,
    /// Yield stress tau_y (Pa).
    pub tau_y: f64,
    /// Body force F (m/s2); G = rho F.
    pub force: f64,
    /// Papanastasiou m (s).
    pub m: f64,
    /// Viscosity cap (Pa s).
    pub eta_max: f64,
}

impl BinghamPoiseuille {
    /// G = rho F (Pa/m).
    pub fn gradient(&self) -> f64 {
        self.rho * self.force
    }

    /// Plug half-width y0 = tau_y / G (m).
    pub fn plug_half_width(&self) -> f64 {
        self.tau_y / self.gradient()
    }

    /// Plug velocity u_p = G (h - y0)^2 / (2 mu_p) (m/s).
    pub fn plug_velocity(&self) -> f64 {
        let (h, y0) = (self.half_width, self.plug_half_width());
        self.gradient() * (h - y0).powi(2) / (2.0 * self.mu)
    }

    /// Centre-line velocity of the steady flow of the regularised law itself (m/s): the shear
    /// stress is G |y|, the shear rate solves tau = eta_eff(gamma_dot) gamma_dot (Papanastasiou,
    /// capped at eta_max; monotone, so bisection), and u(0) = integral of gamma_dot from the
    /// centre to the wall (midpoint rule, 4000 intervals; converged to 1e-6 relative). This is
    /// what the discrete model should converge to; `plug_velocity` is the ideal Bingham limit
    /// m -> infinity, which the regularised law misses by about tau_y / (G h m) relative.
    pub fn regularised_centre_velocity(&self) -> f64 {
        let law = slidewave_core::physics::strain_rate::BinghamParams::<f64> {
            eta: self.mu,
            tau_y: self.tau_y,
            m: self.m,
            eta_max: self.eta_max,
            friction: None,
        };
        let rate = |tau: f64| {
            let (mut lo, mut hi) = (0.0, tau / self.mu + 1.0);
            for _ in 0..100 {
                let mid = 0.5 * (lo + hi);
                if law.effective(mid) * mid > tau {
                    hi = mid;
                } else {
                    lo = mid;
                }
            }
            0.5 * (lo + hi)
        };
        let n = 4000;
        let dy = self.half_width / n as f64;
        (0..n)
            .map(|i| rate(self.gradient() * (i as f64 + 0.5) * dy) * dy)
            .sum()
    }

    /// Exact velocity at distance `y` from the centre line (m/s).
    pub fn velocity(&self, y: f64) -> f64 {
        let (h, y0, g) = (self.half_width, self.plug_half_width(), self.gradient());
        let y = y.abs();
        if y <= y0 {
            self.plug_velocity()
        } else {
            g / (2.0 * self.mu) * ((h * h - y * y) - 2.0 * y0 * (h - y))
        }
    }

    /// The scene with `across` particles over the channel width 2h, 16 spacings long in x.
    pub fn scene(&self, across: usize, duration: f64) -> Scene {
        let width = 2.0 * self.half_width;
        let mut s = Poiseuille {
            width,
            nu: self.mu / self.rho,
            force: self.force,
            rho: self.rho,
        }
        .scene(across, 16, duration);
        s.name = "bingham-poiseuille-2d".into();
        s.fluids[0].name = "soil".into();
        s.fluids[0].bingham = Some(slidewave_core::scene::Bingham {
            yield_stress: self.tau_y,
            regularisation: self.m,
            max_viscosity: self.eta_max,
            friction: None,
        });
        s.numerics.max_speed = Some(self.plug_velocity());
        s
    }
}

/// A Bingham soil layer of uniform thickness under water on an infinite incline (arrest test),
/// in a frame tilted with the slope: periodic along it (x), bed at z = 0, gravity
/// (g sin theta, -g cos theta), and the hydrostatic pressure gradient rho_w g sin theta along
/// the slope that a periodic box cannot carry applied as a background gradient, so the water is
/// at rest and the soil is driven by (rho_s - rho_w) g sin theta. The basal shear stress of a
/// layer of thickness H is (rho_s - rho_w) g sin theta H; the layer yields where it exceeds
/// tau_y, above the critical thickness tau_y / ((rho_s - rho_w) g sin theta).
#[derive(Clone, Copy, Debug)]
pub struct BinghamIncline {
    /// Slope angle (degrees).
    pub slope_deg: f64,
    /// Soil density (kg/m3).
    pub rho_soil: f64,
    /// Water density (kg/m3).
    pub rho_water: f64,
    /// Plastic viscosity (Pa s).
    pub eta: f64,
    /// Yield stress (Pa).
    pub tau_y: f64,
    /// Papanastasiou m (s).
    pub m: f64,
    /// Viscosity cap (Pa s).
    pub eta_max: f64,
    /// Water depth above the soil (m).
    pub water_depth: f64,
    /// Particle spacing (m).
    pub dp: f64,
    /// Length of the periodic box along the slope, in spacings.
    pub cells_x: usize,
}

impl BinghamIncline {
    /// Critical thickness tau_y / ((rho_s - rho_w) g sin theta) (m), g = 9.81 m/s2.
    pub fn critical_thickness(&self) -> f64 {
        self.tau_y / ((self.rho_soil - self.rho_water) * 9.81 * self.slope_deg.to_radians().sin())
    }

    /// The scene with a soil layer `thickness` thick (rounded to whole spacings).
    pub fn scene(&self, thickness: f64, duration: f64) -> Scene {
        let dp = self.dp;
        let lx = self.cells_x as f64 * dp;
        let soil = (thickness / dp).round() * dp;
        let top = soil + self.water_depth;
        let th = self.slope_deg.to_radians();
        let g = 9.81;
        Scene {
            name: "bingham-incline-2d".into(),
            dimension: 2,
            spacing: dp,
            duration,
            gravity: vec![g * th.sin(), -g * th.cos()],
            domain: Aabb::new(&[0.0, 0.0], &[lx, top + 4.0 * dp]),
            periodic: vec![true, false],
            pressure_gradient: vec![self.rho_water * g * th.sin(), 0.0],
            fluids: vec![
                FluidMaterial {
                    name: "water".into(),
                    density: self.rho_water,
                    viscosity: 1e-3,
                    bingham: None,
                },
                FluidMaterial {
                    name: "soil".into(),
                    density: self.rho_soil,
                    viscosity: self.eta,
                    bingham: Some(slidewave_core::scene::Bingham {
                        yield_stress: self.tau_y,
                        regularisation: self.m,
                        max_viscosity: self.eta_max,
                        friction: None,
                    }),
                },
            ],
            regions: vec![
                FluidRegion {
                    material: 1,
                    shape: RegionShape::Box(Aabb::new(&[0.0, 0.0], &[lx, soil])),
                },
                FluidRegion {
                    material: 0,
                    shape: RegionShape::BelowLevel(top),
                },
            ],
            domain_walls: Vec::new(),
            walls: vec![Wall::Box(Aabb::new(&[-lx, -4.0 * dp], &[2.0 * lx, 0.0]))],
            bodies: Vec::new(),
            numerics: Numerics {
                viscous_solver: slidewave_core::scene::ViscousSolver::Implicit,
                ..Numerics::default()
            },
            output: OutputSettings::default(),
        }
    }

    /// The incline with a granular soil instead (`scene::Friction`): yield stress
    /// `tau_y` + tan(`friction_deg`) p', with the water above as the pore water (hydrostatic
    /// from the level the lattice fills, normal to the bed in this tilted frame).
    pub fn granular_scene(&self, thickness: f64, duration: f64, friction_deg: f64) -> Scene {
        let mut s = self.scene(thickness, duration);
        s.name = "granular-incline-2d".into();
        let soil = (thickness / self.dp).round() * self.dp;
        let level = slidewave_core::geometry::filled_level(soil + self.water_depth, self.dp);
        if let Some(b) = s.fluids[1].bingham.as_mut() {
            b.friction = Some(slidewave_core::scene::Friction {
                angle_deg: friction_deg,
                pore_water: Some(slidewave_core::scene::PoreWater {
                    level,
                    density: self.rho_water,
                }),
                mu_i: None,
            });
        }
        s
    }
}

/// A dry granular column `width` wide and `height` high at the left wall of a tank on a flat
/// floor, released at t = 0: the column collapse of Lube et al. (2005) and Lajeunesse et al.
/// (2004), whose final runout (L_f - L_0) / L_0 depends on the aspect ratio a = H_0 / L_0
/// alone (1.2 a for a < 1.8 in Lube et al.'s two-dimensional experiments). Cohesionless,
/// friction angle `friction_deg`, bulk density 1550 kg/m3 (dry glass beads or sand),
/// plastic viscosity `eta`, m = 100 s and eta_max = 1e5 Pa s, implicit viscosity.
pub fn granular_column(
    spacing: f64,
    width: f64,
    height: f64,
    friction_deg: f64,
    eta: f64,
    duration: f64,
) -> Scene {
    let tank = [width * 6.0, height * 1.5];
    let mut s = dam_break_2d(spacing, width, height, tank[0], tank[1], duration);
    s.name = "granular-column-2d".into();
    s.fluids[0] = FluidMaterial {
        name: "beads".into(),
        density: 1550.0,
        viscosity: eta,
        bingham: Some(slidewave_core::scene::Bingham {
            yield_stress: 0.0,
            regularisation: 100.0,
            max_viscosity: 1e5,
            friction: Some(slidewave_core::scene::Friction {
                angle_deg: friction_deg,
                pore_water: None,
                mu_i: None,
            }),
        }),
    };
    s.numerics.viscous_solver = slidewave_core::scene::ViscousSolver::Implicit;
    s
}

#[cfg(test)]
mod tests {
    use super::BinghamPoiseuille;

    fn channel(tau_y: f64, m: f64, eta_max: f64) -> BinghamPoiseuille {
        BinghamPoiseuille {
            half_width: 0.05,
            rho: 1000.0,
            mu: 1.0,
            tau_y,
            force: 0.1,
            m,
            eta_max,
        }
    }

    #[test]
    fn regularised_solution_has_the_right_limits() {
        // No yield stress: Newtonian G h^2 / (2 mu).
        let c = channel(0.0, 100.0, 1e9);
        let newtonian = c.gradient() * 0.05f64.powi(2) / 2.0;
        assert!((c.regularised_centre_velocity() - newtonian).abs() < 1e-6 * newtonian);
        // m -> infinity: the ideal Bingham plug velocity, approached like 1/m.
        let gap = |m: f64| {
            let c = channel(2.0, m, 1e12);
            (c.regularised_centre_velocity() - c.plug_velocity()) / c.plug_velocity()
        };
        let (g100, g1e4) = (gap(100.0), gap(1e4));
        assert!(g100 > 0.0 && g1e4 > 0.0, "the regularised plug is faster");
        assert!(g1e4 < 1e-4, "gap at m = 1e4: {g1e4}");
        assert!((g100 / g1e4 - 100.0).abs() < 5.0, "1/m: {g100} vs {g1e4}");
    }
}
