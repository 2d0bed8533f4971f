//! `build::<T, D>(&Scene)`: validates the scene, places particles, resolves parameters,
//! derives the model plan and primes the first accelerations.

use crate::bodies::Body;
use crate::eos::{Tait, hydrostatic_density};
use crate::exclusion::Exclusions;
use crate::geometry::{FluidSeed, filled_level, place_fluid, place_walls, wall_distance};
use crate::grid::CellGrid;
use crate::pairs::PairList;
use crate::particles::{FluidParticles, WallParticles};
use crate::phase_times::PhaseTimes;
use crate::physics::implicit_viscosity::{self, SolveStats};
use crate::physics::shifting::{MAX_SHIFT, Shift};
use crate::physics::strain_rate::{BinghamParams, FrictionParams, MuIParams};
use crate::plan::{ModelPlan, StepLimits};
use crate::real::{Real, Vector, vector_from};
use crate::scene::{Friction, Scene, SceneError, Wall, WallHeight, WallModel};
use crate::shapes::RegionShape;
use crate::sim::{Params, Simulation};
use crate::skin::Skin;
use crate::timestep::{DtLimit, DtStats};
use nalgebra::Vector3;
use thiserror::Error;

/// Why a scene could not be built.
#[derive(Debug, Error, PartialEq)]
pub enum BuildError {
    /// The scene failed validation.
    #[error(transparent)]
    Scene(#[from] SceneError),
    /// The solver's dimension does not match the scene.
    #[error("the scene is {scene}D but the solver was built for {solver}D")]
    Dimension {
        /// Scene dimension.
        scene: usize,
        /// Solver dimension.
        solver: usize,
    },
    /// No lattice point of any region is inside the domain and outside the walls.
    #[error(
        "no fluid particle could be placed: every region is outside the domain or inside a wall"
    )]
    NoFluidParticles,
    /// The implicit viscous system would exceed its 32-bit indices.
    #[error(
        "the implicit viscous step would need about {entries} matrix entries, more than its {limit} limit; use `set viscosity explicit` or a coarser spacing"
    )]
    ImplicitTooLarge {
        /// Estimated entries.
        entries: u64,
        /// Limit.
        limit: u64,
    },
    /// `set wall_height` puts the side walls' top below the fluid's.
    #[error(
        "the side walls would end at {wall} m, below the fluid's top at {fluid} m: the water would pour over them; set wall_height above {fluid} m, or `set wall_height reach`"
    )]
    WallsBelowFluid {
        /// Where the walls would end (m).
        wall: f64,
        /// The fluid's initial top (m).
        fluid: f64,
    },
    /// A rigid body's shape holds no lattice point.
    #[error(
        "rigid body {0} holds no particle at this spacing: make it larger than a spacing or use a finer spacing"
    )]
    EmptyBody(String),
    /// More materials than the particle store can index.
    #[error("{0} fluid materials; at most 65535 are supported")]
    TooManyMaterials(usize),
}

/// Height (m) at which the domain's side walls stop: [`WallHeight`]. `Reach` falls back to
/// `Top` for a closed tank (a `top` wall), and when gravity does not point straight down
/// (the estimate assumes a flow driven by its own weight).
fn side_wall_top<const D: usize>(scene: &Scene, seeds: &[FluidSeed<D>]) -> Result<f64, BuildError> {
    let depth = scene.resolution().wall_depth();
    let full = scene.domain.max[D - 1] + depth;
    let lid = scene
        .domain_walls
        .iter()
        .any(|w| w.axis == D - 1 && w.upper);
    let g = &scene.gravity;
    let straight_down = g[D - 1] < 0.0 && g[..D - 1].iter().all(|c| *c == 0.0);
    let z_low = seeds
        .iter()
        .map(|s| s.pos[D - 1])
        .fold(f64::INFINITY, f64::min)
        - 0.5 * scene.spacing;
    let z_top = seeds
        .iter()
        .map(|s| s.surface)
        .chain(
            scene
                .bodies
                .iter()
                .map(|b| b.shape.bounds(&scene.domain).max[D - 1]),
        )
        .fold(f64::NEG_INFINITY, f64::max);
    match scene.numerics.wall_height {
        WallHeight::Top => Ok(full),
        WallHeight::At(z) if z < z_top => Err(BuildError::WallsBelowFluid {
            wall: z,
            fluid: z_top,
        }),
        WallHeight::At(z) => Ok(z.min(full)),
        WallHeight::Reach if lid || !straight_down => Ok(full),
        WallHeight::Reach => Ok((2.0 * z_top - z_low + depth).min(full)),
    }
}

/// Builds a runnable simulation from a scene. See the module documentation.
pub fn build<T: Real, const D: usize>(scene: &Scene) -> Result<Simulation<T, D>, BuildError> {
    crate::instances::build(scene)
}

/// [`build`], in this type (see [`crate::instances`]).
pub(crate) fn build_here<T: Real, const D: usize>(
    scene: &Scene,
) -> Result<Simulation<T, D>, BuildError> {
    if scene.dimension != D {
        return Err(BuildError::Dimension {
            scene: scene.dimension,
            solver: D,
        });
    }
    scene.validate()?;
    if scene.fluids.len() > u16::MAX as usize {
        return Err(BuildError::TooManyMaterials(scene.fluids.len()));
    }
    let seeds = place_fluid::<D>(scene);
    if seeds.is_empty() {
        return Err(BuildError::NoFluidParticles);
    }
    let side_wall_top = side_wall_top::<D>(scene, &seeds)?;
    let mut wall_pos = place_walls::<D>(scene, side_wall_top);
    let up = Vector3::from_fn(|d, _| if d == D - 1 { 1.0 } else { 0.0 });
    let resolution = scene.resolution();
    let depth = resolution.wall_depth();
    let solid = scene.solid_walls();
    let mut bodies = Vec::with_capacity(scene.bodies.len());
    for spec in &scene.bodies {
        let (body, parts) = Body::new(
            spec,
            &scene.domain,
            scene.spacing,
            depth,
            wall_pos.len(),
            up,
            &|p: &[f64]| {
                let p = Vector::<f64, D>::from_fn(|d, _| p[d]);
                solid.iter().any(|w| wall_distance(w, &p) < 0.0)
            },
        );
        // A shape too small for the lattice has no shell particles (a keel alone is no body).
        if body.len() == body.keel || body.volume <= 0.0 {
            return Err(BuildError::EmptyBody(spec.name.clone()));
        }
        wall_pos.extend(parts.iter().map(|p| Vector::<f64, D>::from_fn(|d, _| p[d])));
        let mut body = body;
        if let Some((level, rho_g)) = still_water::<D>(scene) {
            let support = crate::kernel::SUPPORT_OVER_H * resolution.h();
            body.lie_in_still_water(spec, &scene.domain, (scene.spacing, support), level, rho_g);
        }
        bodies.push(body);
    }
    let n = &scene.numerics;
    let dp = scene.spacing;
    let h = resolution.h();
    let cell = dp.powi(D as i32);

    // Speed scale: the free-fall speed over the fluid's height unless the scene gives one.
    let g_down = (-scene.gravity[D - 1]).max(0.0);
    let z_min = seeds
        .iter()
        .map(|s| s.pos[D - 1])
        .fold(f64::INFINITY, f64::min)
        - 0.5 * dp;
    let z_top = seeds
        .iter()
        .map(|s| s.surface)
        .fold(f64::NEG_INFINITY, f64::max);
    let max_speed = n
        .max_speed
        .unwrap_or_else(|| (2.0 * g_down * (z_top - z_min).max(dp)).sqrt());
    let c0 = n.sound_speed_factor * max_speed;
    let rho_ref = scene.fluids.iter().map(|f| f.density).fold(0.0, f64::max);
    let eos = Tait::<T>::new(rho_ref, c0);
    let b = eos.b.to_f64();

    let mut fluid = FluidParticles::<T, D>::default();
    for (i, s) in seeds.iter().enumerate() {
        let mat = &scene.fluids[s.material];
        let rho = if g_down > 0.0 {
            // Depth of this material that weighs as much as what is above the particle.
            let over = s.above.map_or(0.0, |(level, m)| {
                (level - s.surface) * scene.fluids[m].density / mat.density
            });
            hydrostatic_density(mat.density, b, g_down, s.surface - s.pos[D - 1] + over)
        } else {
            mat.density
        };
        fluid.pos.push(vector_from::<T, D>(s.pos.as_slice()));
        fluid.vel.push(Vector::zeros());
        fluid.rho.push(T::of(rho));
        fluid.pres.push(T::zero());
        fluid.mass.push(T::of(rho * cell));
        fluid.vol.push(T::of(cell));
        fluid.visc.push(T::of(mat.viscosity));
        fluid.shear.push(T::zero());
        fluid.acc.push(Vector::zeros());
        fluid.drho.push(T::zero());
        fluid.shift.push(Shift::default());
        fluid.moved.push(Vector::zeros());
        fluid.surface.push(false);
        fluid.material.push(s.material as u16);
        fluid.id.push(i as u32);
    }

    let wall_rho0 = scene.fluids[0].density;
    let nw = wall_pos.len();
    let static_walls = bodies.first().map_or(nw, |b| b.first);
    let normal_solid = solids_for_normals(scene);
    let normal = wall_pos
        .iter()
        .enumerate()
        .map(|(w, p)| {
            if w < static_walls {
                vector_from::<T, D>(wall_normal(&normal_solid, p, scene.spacing).as_slice())
            } else {
                Vector::zeros()
            }
        })
        .collect();
    let mut walls = WallParticles::<T, D> {
        pos: wall_pos
            .iter()
            .map(|p| vector_from::<T, D>(p.as_slice()))
            .collect(),
        vel: vec![Vector::zeros(); nw],
        acc: vec![Vector::zeros(); nw],
        mass: vec![T::of(wall_rho0 * cell); nw],
        pres: vec![T::zero(); nw],
        rho: vec![T::of(wall_rho0); nw],
        vol: vec![T::of(cell); nw],
        vel_visc: vec![Vector::zeros(); nw],
        normal,
    };
    // Keel particles act by the repulsive backstop alone (`bodies` module, `shell::keel_points`): without mass
    // and volume they drop out of every pressure, viscous and continuity sum.
    for body in &bodies {
        let end = body.first + body.len();
        for w in end - body.keel..end {
            walls.mass[w] = T::zero();
            walls.vol[w] = T::zero();
        }
    }

    let fluid_grid = CellGrid::<T, D>::new(
        &scene.domain.min,
        &scene.domain.max,
        &scene.periodic,
        resolution.support(),
    );
    let mut wall_grid = fluid_grid.clone();
    wall_grid.track_reach();
    wall_grid.rebuild(&walls.pos);

    let nu_max = scene
        .fluids
        .iter()
        .map(|f| f.bingham.map_or(f.viscosity, |b| b.max_viscosity) / f.density)
        .fold(0.0, f64::max);
    // The walls' backstop ranges (`Params::repulsion_range`, `body_repulsion_range`,
    // `keel_repulsion_range`): a keel's is a static wall's.
    let (static_range, shell_range) = match n.wall_model {
        WallModel::Repulsive => (dp, dp),
        WallModel::Dummy => (0.75 * dp, 0.5 * dp),
    };
    let params = Params::<T, D> {
        resolution,
        eos,
        rho0: scene.fluids.iter().map(|f| T::of(f.density)).collect(),
        material_names: scene.fluids.iter().map(|f| f.name.clone()).collect(),
        bingham: scene
            .fluids
            .iter()
            .map(|f| {
                f.bingham.map(|b| BinghamParams {
                    eta: T::of(f.viscosity),
                    tau_y: T::of(b.yield_stress),
                    m: T::of(b.regularisation),
                    eta_max: T::of(b.max_viscosity),
                    friction: b.friction.map(|fr| friction_params(&fr, &scene.gravity)),
                })
            })
            .collect(),
        // Under the common stiffness a material lighter than the heaviest has the faster
        // sound speed c_m^2 = c0^2 rho_ref / rho0_m, and its hydrostatic density gradient is
        // rho g / c_m^2 (written so that the heaviest material's factor is exactly 1).
        hydro: scene
            .fluids
            .iter()
            .map(|f| T::of(f.density / (c0 * c0) * (f.density / rho_ref)))
            .collect(),
        gravity: vector_from::<T, D>(&scene.gravity),
        pressure_gradient: if scene.pressure_gradient.is_empty() {
            Vector::zeros()
        } else {
            vector_from::<T, D>(&scene.pressure_gradient)
        },
        hydro_gravity: Vector::<T, D>::from_fn(|d, _| {
            if d == D - 1 {
                T::of(scene.gravity[D - 1])
            } else {
                T::zero()
            }
        }),
        diffusion: T::of(2.0 * n.delta * h * c0),
        alpha_c0_h: T::of(n.artificial_viscosity * c0 * h),
        own_cap: T::of(
            n.own_pressure_cap
                .map_or(0.0, |k| k * scene.gravity[D - 1].abs() * h),
        ),
        repulsion: T::of(n.wall_repulsion.unwrap_or(max_speed * max_speed)),
        repulsion_range: T::of(static_range),
        body_repulsion_range: T::of(shell_range),
        keel_repulsion_range: T::of(static_range),
        nu_max,
        dt_coef: [n.cfl, n.force_coef, n.viscous_coef],
        // A particle counts as lost once it is a spacing beyond the domain (past the centre of
        // a wall's first particle layer when the wall face is the domain's edge).
        domain_min: vector_from::<T, D>(&scene.domain.min)
            - Vector::<T, D>::from_element(T::of(dp)),
        domain_max: vector_from::<T, D>(&scene.domain.max)
            + Vector::<T, D>::from_element(T::of(dp)),
        density_band: n.density_band,
        reorder_every: n.reorder_every,
        max_speed,
        side_wall_top,
        wall_rho0: T::of(wall_rho0),
        shift_coef_h: T::of(n.shifting_coef * h),
        max_shift: T::of(MAX_SHIFT * dp),
    };
    let mut plan = ModelPlan::for_scene(
        scene,
        StepLimits {
            viscous: if nu_max > 0.0 {
                n.viscous_coef * h * h / nu_max
            } else {
                f64::INFINITY
            },
            acoustic: n.cfl * h / c0,
        },
    );
    plan.body_spacings = bodies.iter().map(|b| b.thickness(dp) / dp).collect();
    plan.body_still_water = bodies.iter().map(|b| b.still.is_some()).collect();
    if plan.implicit_viscosity {
        let entries = implicit_viscosity::entries_estimate(
            fluid.len() as u64,
            resolution.support_over_dp(),
            D,
        );
        if entries > implicit_viscosity::MAX_ENTRIES {
            return Err(BuildError::ImplicitTooLarge {
                entries,
                limit: implicit_viscosity::MAX_ENTRIES,
            });
        }
    }
    let mut initial_mass = vec![0.0; scene.fluids.len()];
    for (m, &mat) in fluid.mass.iter().zip(&fluid.material) {
        initial_mass[mat as usize] += m.to_f64();
    }
    let exclusions = Exclusions::new(initial_mass, n.max_excluded);
    let mut sim = Simulation {
        name: scene.name.clone(),
        fluid,
        walls,
        params,
        plan,
        fluid_grid,
        wall_grid,
        inner_pairs: PairList::default(),
        contact_pairs: PairList::default(),
        skin: None,
        walk: Default::default(),
        time: 0.0,
        steps: 0,
        next_dt: (0.0, DtLimit::Cfl),
        dt_stats: DtStats::default(),
        viscous_stats: SolveStats::default(),
        bodies,
        exclusions,
        phase_times: PhaseTimes::default(),
    };
    let plan = sim.plan.clone().with_free_surface(scene, || {
        sim.fluid_grid.rebuild(&sim.fluid.pos);
        sim.least_fill()
    });
    sim.plan = plan;
    sim.skin = Skin::new(
        &sim.fluid_grid,
        &sim.wall_grid,
        resolution.support(),
        scene.numerics.neighbour_skin * resolution.dp,
    );
    sim.prime();
    Ok(sim)
}

/// The solids whose surface gives the wall normals: the domain walls as half-spaces past
/// their faces (boxes reaching far outside the domain, so that a particle in a wall's outer
/// layer still takes the normal of the face the fluid sees), then the scene's walls.
fn solids_for_normals(scene: &Scene) -> Vec<Wall> {
    let extent: f64 = scene
        .domain
        .min
        .iter()
        .zip(&scene.domain.max)
        .map(|(lo, hi)| hi - lo)
        .sum();
    scene.solid_walls_with(10.0 * extent + 1.0)
}

/// Unit normal of the solid at wall particle `p`, pointing into the fluid side: the central
/// difference gradient (step dp / 100) of the union's signed distance, the smallest over
/// the walls (negative inside). Zero where the gradient vanishes. A particle deeper than half
/// a scene wall's thickness takes the far face's normal; the walls the language and the
/// cases build are at least the kernel's reach thick, so the particles the fluid sees take
/// the near face's.
fn wall_normal<const D: usize>(solid: &[Wall], p: &Vector<f64, D>, dp: f64) -> Vector<f64, D> {
    let sd = |q: &Vector<f64, D>| {
        solid
            .iter()
            .map(|w| wall_distance(w, q))
            .fold(f64::INFINITY, f64::min)
    };
    let e = 0.01 * dp;
    let g = Vector::<f64, D>::from_fn(|d, _| {
        let mut hi = *p;
        let mut lo = *p;
        hi[d] += e;
        lo[d] -= e;
        (sd(&hi) - sd(&lo)) / (2.0 * e)
    });
    let n = g.norm();
    if n.is_finite() && n > 1e-6 {
        g / n
    } else {
        Vector::zeros()
    }
}

/// A granular material's friction in the solver's precision: tan(phi), the pore water's
/// level with rho_w |g_z| (no pore pressure where gravity has no downward part) and |g_z|.
fn friction_params<T: Real>(f: &Friction, gravity: &[f64]) -> FrictionParams<T> {
    let g_down = -gravity.last().copied().unwrap_or(0.0);
    FrictionParams {
        tan_phi: T::of(f.angle_deg.to_radians().tan()),
        pore: f
            .pore_water
            .filter(|_| g_down > 0.0)
            .map(|w| (T::of(w.level), T::of(w.density * g_down))),
        g_down: T::of(g_down.max(0.0)),
        mu_i: f.mu_i.map(|m| MuIParams {
            d_sqrt_rho: T::of(m.grain_diameter * m.grain_density.sqrt()),
            rise: T::of(m.limit_angle_deg.to_radians().tan() - f.angle_deg.to_radians().tan()),
            i0: T::of(m.i0),
        }),
    }
}

/// The still water of a scene for sliding bodies (`bodies::StillWater`): the level the lattice
/// filled of its highest `water level` region (the level the initial pressure starts from) and
/// that water's rho |g| (Pa/m); None without such a region or where gravity is not along the
/// last axis (the still water's pressure is then not a function of height alone).
fn still_water<const D: usize>(scene: &Scene) -> Option<(f64, f64)> {
    let g = &scene.gravity;
    if g[D - 1] >= 0.0 || (0..D - 1).any(|d| g[d] != 0.0) {
        return None;
    }
    scene
        .regions
        .iter()
        .filter_map(|r| match r.shape {
            RegionShape::BelowLevel(level) => Some((
                filled_level(level, scene.spacing),
                scene.fluids[r.material].density * -g[D - 1],
            )),
            _ => None,
        })
        .max_by(|a, b| a.0.total_cmp(&b.0))
}
