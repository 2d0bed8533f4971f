//! The simulation state and its time step.
//!
//! One step (kick-drift-kick, position Verlet in the density; Monaghan 2005, section 6):
//!   v^{n+1/2} = v^n + dt/2 a^n
//!   x^{n+1}   = x^n + dt v^{n+1/2}
//!   pairs     <- every fluid particle's neighbours at x^{n+1} (`pairs`, read by every pass
//!                at these positions)
//!   rho^{n+1} = rho^n + dt D(x^{n+1}, v^{n+1/2})          (continuity pass)
//!   walls     <- extrapolated from (rho^{n+1}, v^{n+1/2})   (dummy walls only)
//!   a^{n+1}   = a(x^{n+1}, rho^{n+1}, v^{n+1/2})           (momentum pass)
//!   v^{n+1}   = v^{n+1/2} + dt/2 a^{n+1}
//! Density is advanced like a position, with the mid-step velocity, which makes the
//! acoustic part of the scheme the symplectic Stormer-Verlet method. With particle shifting
//! the drift adds the shift found by the previous step's continuity pass
//! (`physics::shifting`): x^{n+1} = x^n + dt v^{n+1/2} + delta r^n, and the density its
//! Taylor correction delta r^n . grad rho^n before the continuity pass, or, with
//! `ShiftDensity::Volume`, the continuity pass takes each particle's velocity as
//! v^{n+1/2} + delta r^n / dt, the velocity it moved at.

use crate::bodies::Body;
use crate::eos::Tait;
use crate::exclusion::{Excluded, Exclusions, Reason};
use crate::grid::CellGrid;
use crate::health::{self, Fault, HealthError, HealthInput};
use crate::kernel::Kernel;
use crate::pairs::PairList;
use crate::particles::{FluidParticles, WallParticles};
use crate::phase_times::{Phase, PhaseTimes};
use crate::physics::body_force::{self, BodyForceConsts};
use crate::physics::continuity::{self, ContinuityConsts};
use crate::physics::implicit_viscosity::{self, SolveStats};
use crate::physics::momentum::{self, MomentumConsts};
use crate::physics::strain_rate::{self, BinghamParams};
use crate::physics::{Contact, FluidView, Inner, WallView, const_dispatch, dummy_walls, shifting};
use crate::plan::ModelPlan;
use crate::real::{Real, Vector};
use crate::resolution::{KernelVisitor, Resolution};
use crate::skin::Skin;
use crate::timestep::{DtCandidates, DtLimit, DtStats};
use crate::walk::{self, WalkState};
use nalgebra::Vector3;
use rayon::prelude::*;
use std::marker::PhantomData;
use std::time::Instant;

/// Resolved numerical parameters in the simulation's precision.
#[derive(Clone, Debug)]
pub struct Params<T: Real, const D: usize> {
    /// Spacing, smoothing length and kernel.
    pub resolution: Resolution,
    /// Equation of state (shared stiffness B).
    pub eos: Tait<T>,
    /// Reference density per material (kg/m3).
    pub rho0: Vec<T>,
    /// Material names, in the scene's order.
    pub material_names: Vec<String>,
    /// Where the domain's side walls stop (m; `scene::WallHeight`).
    pub side_wall_top: f64,
    /// Bingham constants per material (None: Newtonian).
    pub bingham: Vec<Option<BinghamParams<T>>>,
    /// rho0 / c_m^2 per material, with c_m^2 = gamma B / rho0 = c0^2 rho_ref / rho0 the
    /// material's own sound speed under the common stiffness B (`eos::Tait`): the hydrostatic
    /// density gradient of the density diffusion.
    pub hydro: Vec<T>,
    /// Body acceleration (m/s2).
    pub gravity: Vector<T, D>,
    /// Background pressure gradient (Pa/m), acting as -grad p / rho_a.
    pub pressure_gradient: Vector<T, D>,
    /// Vertical part of the body acceleration, the only part a still fluid can balance by a
    /// pressure gradient (so the only part removed from the density diffusion).
    pub hydro_gravity: Vector<T, D>,
    /// 2 delta h c0.
    pub diffusion: T,
    /// alpha c0 h.
    pub alpha_c0_h: T,
    /// K |g_z| h of `set own_pressure_cap K` (m2/s2; 0 without it): times rho_a, the cap on a
    /// particle's own pressure in the pressure term's zeroth-order part
    /// (`momentum::own_pressure`).
    pub own_cap: T,
    /// Wall repulsion strength D (m2/s2).
    pub repulsion: T,
    /// Wall repulsion range r0 (m) of static wall particles: dp for repulsive walls (Monaghan
    /// 1994); 0.75 dp for the backstop of dummy walls, so that it only acts on a particle
    /// that has come a quarter spacing closer than the rest distance. (With r0 = dp the
    /// backstop switches on at the rest distance of fluid and wall, and a still column
    /// bounces on it: a measured 3% to 13% growing pressure oscillation over 3 s in the 3D
    /// tank.)
    pub repulsion_range: T,
    /// The backstop's range r0 (m) from a rigid body's shell particles: dp for repulsive
    /// walls, 0.5 dp with dummy walls. Shorter than a static wall's because the water beside
    /// a moving body is disordered: in the flow past a towed body (0.02 m) 13.6% of the
    /// water's particles within 0.1 m of it have a water neighbour nearer than 0.75 dp and
    /// 0.3% one nearer than 0.5 dp (`towed_drag::towed_flow_separations`). A backstop at
    /// 0.75 dp from the body then throws back water at separations the flow takes among its
    /// own particles, and it made a fifth of a towed body's drag (53.4 N/m against 48.4 N/m
    /// at 0.5 dp) and most of what held the free Enet & Grilli slide back (1.454 m at 2 s
    /// against the laboratory's 1.880 m). The static walls' backstop does not enter that
    /// drag (the bed's at 0.25 dp leaves it unchanged), so theirs stays at 0.75 dp.
    pub body_repulsion_range: T,
    /// The backstop's range r0 (m) from a rigid body's keel particles (those without mass,
    /// which act by the backstop alone): as a static wall's, 0.75 dp with dummy walls. The
    /// keel lifts the water on the bed in the body's path; its range does not move the free
    /// Enet & Grilli slide (1.430 m at 2 s at 0.25 dp).
    pub keel_repulsion_range: T,
    /// Largest kinematic viscosity (m2/s).
    pub nu_max: f64,
    /// dt coefficients: CFL, force, viscous.
    pub dt_coef: [f64; 3],
    /// Lower corner of the box a particle must stay in: the domain grown by one spacing.
    pub domain_min: Vector<T, D>,
    /// Upper corner of that box.
    pub domain_max: Vector<T, D>,
    /// Allowed rho / rho0.
    pub density_band: [f64; 2],
    /// Reorder particles every so many steps.
    pub reorder_every: u64,
    /// Expected largest speed used for c0 (m/s).
    pub max_speed: f64,
    /// Reference density for wall particles (first material's).
    pub wall_rho0: T,
    /// A h of particle shifting (m): the shifting coefficient times h.
    pub shift_coef_h: T,
    /// Largest shift per step (m).
    pub max_shift: T,
}

/// The fluid's accelerations two ways (`Simulation::momentum_by_walk_and_list`).
pub type AccelerationPair<T, const D: usize> = (Vec<Vector<T, D>>, Vec<Vector<T, D>>);

/// A runnable simulation generic over precision `T` and dimension `D`.
#[derive(Clone, Debug)]
pub struct Simulation<T: Real, const D: usize> {
    /// Scene name.
    pub name: String,
    /// Fluid particles.
    pub fluid: FluidParticles<T, D>,
    /// Wall particles.
    pub walls: WallParticles<T, D>,
    /// Parameters.
    pub params: Params<T, D>,
    /// Which terms run.
    pub plan: ModelPlan,
    pub(crate) fluid_grid: CellGrid<T, D>,
    pub(crate) wall_grid: CellGrid<T, D>,
    /// Every fluid particle's fluid neighbours at the current positions (`pairs`).
    pub(crate) inner_pairs: PairList<T, D>,
    /// Every fluid particle's wall neighbours at the current positions.
    pub(crate) contact_pairs: PairList<T, D>,
    /// When the pair lists' Verlet candidates are gathered again (`skin`); None: the grid
    /// walk every step.
    pub(crate) skin: Option<Skin<T, D>>,
    /// The walk by cell's copies and readiness (`walk`; unused with the lists).
    pub(crate) walk: WalkState<T, D>,
    /// Simulated time (s).
    pub time: f64,
    /// Steps taken.
    pub steps: u64,
    /// dt and limit for the next step.
    pub next_dt: (f64, DtLimit),
    /// Statistics of the steps taken.
    pub dt_stats: DtStats,
    /// Statistics of the implicit viscous solves (empty when viscosity is explicit).
    pub viscous_stats: SolveStats,
    /// Rigid bodies; their particles are the wall store's last ones.
    pub bodies: Vec<Body>,
    /// The particles excluded so far (left the domain or the density band).
    pub exclusions: Exclusions,
    /// Wall time per phase of the steps this process took (`phase_times`).
    pub phase_times: PhaseTimes,
}

impl<T: Real, const D: usize> Simulation<T, D> {
    /// Number of fluid plus wall particles.
    pub fn particle_count(&self) -> usize {
        self.fluid.len() + self.walls.len()
    }

    fn fluid_view(&self) -> FluidView<'_, T, D> {
        let f = &self.fluid;
        FluidView {
            pos: &f.pos,
            vel: &f.vel,
            rho: &f.rho,
            pres: &f.pres,
            mass: &f.mass,
            vol: &f.vol,
            visc: &f.visc,
            material: &f.material,
            surface: &f.surface,
            moved: &f.moved,
        }
    }

    /// The fluid-fluid relation the passes walk.
    fn inner(&self) -> Inner<'_, T, D> {
        Inner {
            fluid: self.fluid_view(),
            grid: &self.fluid_grid,
            pairs: &self.inner_pairs,
        }
    }

    /// The fluid-wall relation the passes walk.
    fn contact(&self) -> Contact<'_, T, D> {
        Contact {
            walls: wall_view(&self.walls),
            grid: &self.wall_grid,
            pairs: &self.contact_pairs,
        }
    }

    /// The pair lists the last step's passes read: every fluid particle's fluid neighbours and
    /// its wall neighbours (`pairs`), refreshed from the Verlet candidates when there is a skin.
    pub fn pair_lists(&self) -> (&PairList<T, D>, &PairList<T, D>) {
        (&self.inner_pairs, &self.contact_pairs)
    }

    /// The pair lists that a walk of the cell grids finds at the current positions, as
    /// [`Simulation::pair_lists`] holds them: what the Verlet refresh must reproduce (a check;
    /// it walks the grids as sorted at the last step).
    pub fn walked_pair_lists(&self) -> (PairList<T, D>, PairList<T, D>) {
        self.params.resolution.with_kernel(Walk(self))
    }

    /// Bytes held by the pair lists (they grow and shrink with the number of pairs; about
    /// 40 bytes a pair in 2D f64, 20 in 2D f32, 48 and 24 in 3D), their Verlet candidates
    /// (5 bytes each), the skin's grids and positions, and with `set pair_loops cells` the
    /// walk's rows and per-axis copies (`walk`).
    pub fn pair_list_bytes(&self) -> usize {
        self.inner_pairs.bytes()
            + self.contact_pairs.bytes()
            + self.skin.as_ref().map_or(0, Skin::bytes)
            + self.walk.bytes()
    }

    /// Pressures (Tait) and volumes from densities.
    fn update_pressure(&mut self) {
        let eos = self.params.eos;
        let rho0 = &self.params.rho0;
        let FluidParticles {
            rho,
            pres,
            vol,
            mass,
            material,
            ..
        } = &mut self.fluid;
        pres.par_iter_mut()
            .zip(vol.par_iter_mut())
            .zip(rho.par_iter())
            .zip(mass.par_iter())
            .zip(material.par_iter())
            .with_min_len(1024)
            .for_each(|((((p, v), &r), &m), &mat)| {
                *p = eos.pressure(r, rho0[mat as usize]);
                *v = m / r;
            });
    }

    /// After the continuity pass: rho += drho dt, then pressures and volumes as in
    /// [`Simulation::update_pressure`], and with shifting the surface flags of the pass, in
    /// one parallel loop (one fork and join instead of three).
    fn advance_density(&mut self, dt: T) {
        let eos = self.params.eos;
        let rho0 = &self.params.rho0;
        let shifting = self.plan.shifting;
        let FluidParticles {
            rho,
            drho,
            pres,
            vol,
            mass,
            material,
            surface,
            shift,
            ..
        } = &mut self.fluid;
        pres.par_iter_mut()
            .zip(vol.par_iter_mut())
            .zip(rho.par_iter_mut())
            .zip(surface.par_iter_mut())
            .zip(drho.par_iter())
            .zip(mass.par_iter())
            .zip(material.par_iter())
            .zip(shift.par_iter())
            .with_min_len(1024)
            .for_each(|(((((((p, v), r), f), &d), &m), &mat), sh)| {
                *r += d * dt;
                *p = eos.pressure(*r, rho0[mat as usize]);
                *v = m / *r;
                if shifting {
                    *f = sh.surface;
                }
            });
    }

    fn with_kernel<R>(&mut self, f: impl FnOnce(&mut Self, &dyn KernelDispatch<T, D>) -> R) -> R {
        let resolution = self.params.resolution;
        resolution.with_kernel(WithDispatch(self, f, PhantomData))
    }

    /// Wall states (dummy walls), effective viscosities (Bingham) and accelerations for the
    /// current positions, densities and velocities: the second half of every step.
    fn forces(&mut self) {
        self.wall_states();
        self.accelerations();
    }

    /// The dummy walls' pressures, densities and viscous velocities (Adami et al. 2012).
    fn wall_states(&mut self) {
        if self.plan.dummy_walls() {
            self.with_kernel(|s, k| k.walls(s));
        }
    }

    /// Effective viscosities (Bingham) and accelerations, the wall states set.
    fn accelerations(&mut self) {
        if self.plan.bingham {
            self.strain_rate();
        }
        self.momentum();
    }

    /// Computes accelerations (and wall states) for the current state; called once by the
    /// builder so the first kick has a^0, and usable after external changes to the state.
    pub fn prime(&mut self) {
        crate::instances::prime(self)
    }

    /// [`Simulation::prime`], in this type (see [`crate::instances`]).
    pub(crate) fn prime_here(&mut self) {
        self.forget_candidates();
        self.fluid_grid.rebuild(&self.fluid.pos);
        self.with_kernel(|s, k| k.find_pairs(s));
        self.update_pressure();
        self.forces();
        if !self.bodies.is_empty() {
            let t = self.time;
            self.with_kernel(|s, k| k.body_forces(s, t));
        }
        self.next_dt = self.dt_limits().choose();
    }

    /// Sorts both grids at the current positions (after a checkpoint's state is restored).
    pub(crate) fn regrid(&mut self) {
        self.forget_candidates();
        self.fluid_grid.rebuild(&self.fluid.pos);
        self.wall_grid.rebuild(&self.walls.pos);
    }

    /// The pair lists' Verlet candidates no longer belong to the particles (reordered,
    /// excluded, restored, written to a checkpoint): the next step gathers them again.
    pub fn forget_candidates(&self) {
        if let Some(v) = &self.skin {
            v.forget();
        }
    }

    /// How many times the pair lists' Verlet candidates were gathered (None: no skin, the
    /// grid walk every step).
    pub fn candidate_gathers(&self) -> Option<u64> {
        self.skin.as_ref().map(Skin::gathers)
    }

    /// Moves every body's particles (position, velocity, acceleration) to its current state
    /// and re-sorts the wall grid.
    fn place_body_particles(&mut self) {
        let w = &mut self.walls;
        for b in &self.bodies {
            for k in 0..b.len() {
                let (p, v, a) = b.particle(k);
                let i = b.first + k;
                w.pos[i] = Vector::<T, D>::from_fn(|d, _| T::of(p[d]));
                self.fluid_grid.wrap(&mut w.pos[i]);
                w.vel[i] = Vector::<T, D>::from_fn(|d, _| T::of(v[d]));
                w.acc[i] = Vector::<T, D>::from_fn(|d, _| T::of(a[d]));
            }
        }
        self.wall_grid.rebuild(&self.walls.pos);
    }

    /// Largest speed of a body particle (m/s), bounded by |V| + |omega| max |r|.
    fn body_speed(&self) -> f64 {
        self.bodies
            .iter()
            .map(|b| {
                let reach = b.local.iter().map(|r| r.norm()).fold(0.0, f64::max);
                b.state.velocity.norm() + b.state.omega.norm() * reach
            })
            .fold(0.0, f64::max)
    }

    /// The three dt limits for the current velocities and accelerations.
    pub fn dt_limits(&self) -> DtCandidates {
        let (vmax2, amax2) = self.speed_maxima();
        self.limits_from(vmax2, amax2)
    }

    /// The largest |v|^2 and |a|^2 of the fluid particles.
    fn speed_maxima(&self) -> (f64, f64) {
        self.fluid
            .vel
            .par_iter()
            .zip(self.fluid.acc.par_iter())
            .with_min_len(1024)
            .map(|(v, a)| (v.norm_squared().to_f64(), a.norm_squared().to_f64()))
            .reduce(|| (0.0, 0.0), |x, y| (x.0.max(y.0), x.1.max(y.1)))
    }

    /// The dt limits for fluid maxima |v|^2 = `vmax2` and |a|^2 = `amax2`.
    fn limits_from(&self, vmax2: f64, amax2: f64) -> DtCandidates {
        let h = self.params.resolution.h();
        let c0 = self.params.eos.c0.to_f64();
        let [ccfl, cf, cv] = self.params.dt_coef;
        let amax = amax2.sqrt();
        let vmax = vmax2.sqrt().max(self.body_speed());
        DtCandidates {
            cfl: ccfl * h / (c0 + vmax),
            force: if amax > 0.0 {
                cf * (h / amax).sqrt()
            } else {
                f64::INFINITY
            },
            viscous: if self.params.nu_max > 0.0 && self.plan.viscous_dt_limit() {
                cv * h * h / self.params.nu_max
            } else {
                f64::INFINITY
            },
        }
    }

    /// Mixed precision: from now on the fluid's positions are kept in f64 as well, and each
    /// drift adds the step's displacement (v dt and the shift, computed in `T`) to those, so
    /// that a small displacement is not lost to the rounding of a large coordinate (in f32 a
    /// coordinate near 4 m has a spacing of 4.8e-7 m, against v dt ~ 1e-4 m in a dam break).
    /// The sums over pairs stay in `T`, with `pos` the rounding of the f64 positions. Time is
    /// f64 in every precision.
    pub fn keep_positions_in_f64(&mut self) {
        let hi = self
            .fluid
            .pos
            .iter()
            .map(|x| x.map(|c| c.to_f64()))
            .collect();
        self.fluid.pos_hi = Some(hi);
    }

    /// True when the positions are kept in f64 ([`Simulation::keep_positions_in_f64`]).
    pub fn positions_in_f64(&self) -> bool {
        self.fluid.pos_hi.is_some()
    }

    /// The kick and drift of [`Simulation::step`] with the positions kept in f64.
    fn kick_and_drift_f64(&mut self, dt: T, half: T) {
        let FluidParticles {
            pos,
            pos_hi,
            vel,
            acc,
            rho,
            shift,
            ..
        } = &mut self.fluid;
        let Some(hi) = pos_hi.as_mut() else { return };
        let grid = &self.fluid_grid;
        let (shifting, volume) = (self.plan.shifting, self.plan.shift_volume);
        let max_shift = self.params.max_shift;
        pos.par_iter_mut()
            .zip(hi.par_iter_mut())
            .zip(vel.par_iter_mut())
            .zip(acc.par_iter())
            .zip(rho.par_iter_mut())
            .zip(shift.par_iter())
            .with_min_len(1024)
            .for_each(|(((((x, h), v), a), r), s)| {
                *v += a * half;
                *h += (*v * dt).map(|c| c.to_f64());
                if shifting {
                    let (dx, drho) = s.step(v.norm() * dt, max_shift);
                    *h += dx.map(|c| c.to_f64());
                    if !volume {
                        *r += drho;
                    }
                }
                grid.wrap_f64(h);
                *x = h.map(T::of);
                // A position just below a periodic end in f64 can round onto it in T.
                grid.wrap(x);
            });
    }

    /// With the shift's volume form (`scene::ShiftDensity::Volume`): each particle's shift
    /// in the drift just done, over `dt`, into `moved` for the continuity pass (zero for an
    /// empty step). The shift is found again as the drift found it, from the same half-step
    /// velocity, so that the drift of the default form carries no extra array.
    fn record_shift_velocities(&mut self, dt: T) {
        let max_shift = self.params.max_shift;
        let FluidParticles {
            vel, shift, moved, ..
        } = &mut self.fluid;
        moved
            .par_iter_mut()
            .zip(vel.par_iter())
            .zip(shift.par_iter())
            .with_min_len(1024)
            .for_each(|((m, v), s)| {
                *m = if dt > T::zero() {
                    s.step(v.norm() * dt, max_shift).0 / dt
                } else {
                    Vector::zeros()
                };
            });
    }

    /// Advances one step, at most to `t_end`. Returns the dt taken, or the health error of the
    /// resulting state (the state is then left as it is, for inspection).
    pub fn step(&mut self, t_end: f64) -> Result<f64, Box<HealthError>> {
        crate::instances::step(self, t_end)
    }

    /// [`Simulation::step`], in this type (see [`crate::instances`]).
    pub(crate) fn step_here(&mut self, t_end: f64) -> Result<f64, Box<HealthError>> {
        let (mut dt_f, mut limit) = self.next_dt;
        if self.time + dt_f >= t_end {
            dt_f = (t_end - self.time).max(0.0);
            limit = DtLimit::End;
        } else if self.time + 1.5 * dt_f > t_end {
            // Split what is left into two even steps rather than leave a sliver.
            dt_f = 0.5 * (t_end - self.time);
            limit = DtLimit::End;
        }
        let dt = T::of(dt_f);
        let half = T::of(0.5 * dt_f);
        let mut clock = Instant::now();

        // Kick and drift.
        if self.fluid.pos_hi.is_some() {
            self.kick_and_drift_f64(dt, half);
        } else {
            let FluidParticles {
                pos,
                vel,
                acc,
                rho,
                shift,
                ..
            } = &mut self.fluid;
            let grid = &self.fluid_grid;
            let (shifting, volume) = (self.plan.shifting, self.plan.shift_volume);
            let max_shift = self.params.max_shift;
            pos.par_iter_mut()
                .zip(vel.par_iter_mut())
                .zip(acc.par_iter())
                .zip(rho.par_iter_mut())
                .zip(shift.par_iter())
                .with_min_len(1024)
                .for_each(|((((x, v), a), r), s)| {
                    *v += a * half;
                    *x += *v * dt;
                    if shifting {
                        let (dx, drho) = s.step(v.norm() * dt, max_shift);
                        *x += dx;
                        if !volume {
                            *r += drho;
                        }
                    }
                    grid.wrap(x);
                });
        }
        if self.plan.shifting && self.plan.shift_volume {
            self.record_shift_velocities(dt);
        }
        clock = self.phase_times.lap(Phase::Integrate, clock);
        // With a skin the fluid is reordered when its candidates are gathered again (`skin`).
        let reorder = match &self.skin {
            Some(v) => self.params.reorder_every > 0 && !v.holds(&self.fluid.pos, &self.walls.pos),
            None => {
                self.params.reorder_every > 0
                    && self.steps.is_multiple_of(self.params.reorder_every)
            }
        };
        if reorder {
            // The walk by cell needs the fluid numbered in the order of the grid that gathers
            // the candidates, so that each of its rows is a contiguous range (`walk`).
            let order = match self.skin.as_mut().filter(|_| self.plan.walk_cells) {
                Some(v) => {
                    v.fluid_grid.rebuild(&self.fluid.pos);
                    v.fluid_grid.order().to_vec()
                }
                None => {
                    self.fluid_grid.rebuild(&self.fluid.pos);
                    self.fluid_grid.order().to_vec()
                }
            };
            self.fluid.permute(&order);
            self.forget_candidates();
        }
        self.fluid_grid.rebuild(&self.fluid.pos);
        clock = self.phase_times.lap(Phase::Neighbours, clock);
        let t_new = self.time + dt_f;
        if !self.bodies.is_empty() {
            for b in &mut self.bodies {
                b.kick(0.5 * dt_f, self.time);
                b.drift(dt_f, t_new);
            }
            self.place_body_particles();
            clock = self.phase_times.lap(Phase::Bodies, clock);
        }
        self.with_kernel(|s, k| k.find_pairs(s));
        clock = self.phase_times.lap(Phase::Neighbours, clock);

        // Density, pressure, walls, accelerations.
        self.continuity();
        self.advance_density(dt);
        clock = self.phase_times.lap(Phase::Continuity, clock);
        self.wall_states();
        clock = self.phase_times.lap(Phase::Walls, clock);
        self.accelerations();
        clock = self.phase_times.lap(Phase::Forces, clock);
        if !self.bodies.is_empty() {
            self.with_kernel(|s, k| k.body_forces(s, t_new));
            for b in &mut self.bodies {
                b.kick(0.5 * dt_f, t_new);
            }
            clock = self.phase_times.lap(Phase::Bodies, clock);
        }

        // Second kick.
        {
            let FluidParticles { vel, acc, .. } = &mut self.fluid;
            vel.par_iter_mut()
                .zip(acc.par_iter())
                .with_min_len(1024)
                .for_each(|(v, a)| *v += a * half);
        }
        clock = self.phase_times.lap(Phase::Integrate, clock);
        if self.plan.implicit_viscosity {
            self.implicit_viscosity(dt_f);
            if !self.bodies.is_empty() {
                self.with_kernel(|s, k| k.implicit_body_reaction(s, dt_f));
            }
            clock = self.phase_times.lap(Phase::Viscosity, clock);
        }
        for b in &mut self.bodies {
            b.record_load(dt_f);
        }
        self.time += dt_f;
        self.steps += 1;
        self.dt_stats.record(dt_f, limit);
        // A step that stops the run still counts its health check.
        let health = self.health(dt_f, limit);
        if let Ok((vmax2, amax2)) = health {
            self.next_dt = self.limits_from(vmax2, amax2).choose();
        }
        self.phase_times.lap(Phase::Health, clock);
        health?;
        Ok(dt_f)
    }

    /// The health check at the end of a step: a NaN or infinite value stops the run; particles
    /// outside the domain or the density band are excluded (`exclusion`), and the run stops
    /// once their mass passes the limit or no fluid is left. Returns the largest |v|^2 and
    /// |a|^2 of the particles left (found in the same pass when none was excluded).
    fn health(&mut self, dt: f64, limit: DtLimit) -> Result<(f64, f64), Box<HealthError>> {
        let input = HealthInput {
            pos: &self.fluid.pos,
            vel: &self.fluid.vel,
            rho: &self.fluid.rho,
            material: &self.fluid.material,
            rho0: &self.params.rho0,
            min: self.params.domain_min,
            max: self.params.domain_max,
            band: self.params.density_band,
        };
        let (found, mut vmax2, mut amax2) = health::sweep(&input, &self.fluid.acc);
        let state = |f: &FluidParticles<T, D>, i: usize| {
            (
                f.pos[i].iter().map(|c| c.to_f64()).collect::<Vec<_>>(),
                f.vel[i].iter().map(|c| c.to_f64()).collect::<Vec<_>>(),
            )
        };
        // The stop's report: the fault, the particle it names, and when.
        let stop = |fault, particle, (position, velocity): (Vec<f64>, Vec<f64>)| {
            Box::new(HealthError {
                fault,
                particle,
                position,
                velocity,
                time: self.time,
                step: self.steps,
                dt,
                limit: format!("{limit:?}").to_lowercase(),
            })
        };
        if let Some(i) = found.not_finite {
            return Err(stop(
                Fault::NotFinite,
                self.fluid.id[i],
                state(&self.fluid, i),
            ));
        }
        if !found.exclude.is_empty() {
            let mut indices = Vec::with_capacity(found.exclude.len());
            for (i, fault) in &found.exclude {
                let Some(reason) = Reason::of(fault) else {
                    continue;
                };
                let (position, velocity) = state(&self.fluid, *i);
                let f = &self.fluid;
                self.exclusions.record(Excluded {
                    id: f.id[*i],
                    material: f.material[*i] as usize,
                    time: self.time,
                    step: self.steps,
                    position,
                    velocity,
                    density: f.rho[*i].to_f64(),
                    mass: f.mass[*i].to_f64(),
                    reason,
                });
                indices.push(*i);
            }
            self.fluid.remove(&indices);
            self.forget_candidates();
            // The gauges of this step and the next step's sums must not see them.
            self.fluid_grid.rebuild(&self.fluid.pos);
            (vmax2, amax2) = self.speed_maxima();
        }
        if self.exclusions.over_limit() || self.fluid.is_empty() {
            let e = &self.exclusions;
            let (particle, position, velocity) = e.last.as_ref().map_or_else(
                || (0, Vec::new(), Vec::new()),
                |l| (l.id, l.position.clone(), l.velocity.clone()),
            );
            let fault = Fault::ExcludedMass {
                fraction: e.fraction(),
                limit: e.limit,
                out_of_domain: e.out_of_domain,
                density: e.density,
                band: self.params.density_band,
            };
            return Err(stop(fault, particle, (position, velocity)));
        }
        Ok((vmax2, amax2))
    }

    /// The continuity pass (and with shifting the shifts) at the current pair lists.
    fn continuity(&mut self) {
        let consts = ContinuityConsts {
            diffusion: self.params.diffusion,
            hydro: &self.params.hydro,
            rho0: &self.params.rho0,
            gravity: self.params.hydro_gravity,
            shift_coef_h: self.params.shift_coef_h,
            c0: self.params.eos.c0,
        };
        // The output arrays are taken out of the store so the view can borrow the rest.
        let mut drho = std::mem::take(&mut self.fluid.drho);
        let mut shift = std::mem::take(&mut self.fluid.shift);
        let (out, sh) = (&mut drho, &mut shift);
        let (inner, contact) = (self.inner(), self.contact());
        let p = &self.plan;
        let diffusion = p.continuity_diffusion();
        const_dispatch!(continuity::run::<T, D>[
            diffusion => [continuity::NO_DIFFUSION, continuity::DELTA_SPH, continuity::RIEMANN],
            p.dummy_walls() => [false, true],
            p.shift_mode() => [continuity::NO_SHIFT, continuity::SHIFT_TAYLOR, continuity::SHIFT_VOLUME]
        ](&consts, inner, contact, out, sh));
        self.fluid.drho = drho;
        self.fluid.shift = shift;
    }

    /// The strain-rate pass and the Bingham viscosities.
    fn strain_rate(&mut self) {
        let mut shear = std::mem::take(&mut self.fluid.shear);
        let mut visc = std::mem::take(&mut self.fluid.visc);
        strain_rate::run(
            &self.params.bingham,
            self.inner(),
            self.contact(),
            &mut shear,
            &mut visc,
        );
        self.fluid.shear = shear;
        self.fluid.visc = visc;
    }

    /// The momentum pass: every fluid particle's acceleration.
    fn momentum(&mut self) {
        if self.walks() {
            self.with_kernel(|s, k| k.momentum_walk(s));
            return;
        }
        let consts = self.momentum_consts();
        let mut acc = std::mem::take(&mut self.fluid.acc);
        let out = &mut acc;
        let (inner, contact) = (self.inner(), self.contact());
        let p = &self.plan;
        let (laminar, scheme) = (p.momentum_laminar(), p.momentum_scheme());
        const_dispatch!(momentum::run::<T, D>[
            laminar => [0, 1, 2],
            scheme => [momentum::PLAIN, momentum::ARTIFICIAL, momentum::RIEMANN],
            p.dummy_walls() => [false, true]
        ](&consts, inner, contact, out));
        self.fluid.acc = acc;
    }

    /// The fluid's accelerations at the current state by the walk by cell and by the pair
    /// lists, for a check; the state is left as it was. None where the walk does not run
    /// (`set pair_loops cells` not given, no AVX-512, or the fluid not yet in the walk's
    /// order: until the first gather after the build).
    pub fn momentum_by_walk_and_list(&mut self) -> Option<AccelerationPair<T, D>> {
        if !self.walks() {
            return None;
        }
        let kept = self.fluid.acc.clone();
        self.momentum();
        let walked = self.fluid.acc.clone();
        self.plan.walk_cells = false;
        self.momentum();
        self.plan.walk_cells = true;
        let listed = std::mem::replace(&mut self.fluid.acc, kept);
        Some((walked, listed))
    }

    /// Whether the momentum pass takes the walk by cell (`walk`): asked for, on a CPU with
    /// the units, the fluid numbered in the skin grid's order, enough particles for a window,
    /// and no own-pressure cap (whose correction reads the list).
    fn walks(&self) -> bool {
        self.plan.walk_cells
            && self.walk.ready
            && self.walk.row_start.len() == self.fluid.len() + 1
            && self.skin.is_some()
            && self.fluid.len() >= 16
            && self.params.own_cap == T::zero()
            && walk::vector_units()
    }

    /// The momentum pass's constants.
    fn momentum_consts(&self) -> MomentumConsts<T, D> {
        MomentumConsts {
            gravity: self.params.gravity,
            pressure_gradient: self.params.pressure_gradient,
            eps2: T::of(self.params.resolution.eps2()),
            alpha_c0_h: self.params.alpha_c0_h,
            own_cap: self.params.own_cap,
            repulsion: self.params.repulsion,
            r0: self.params.repulsion_range,
            r0_body: self.params.body_repulsion_range,
            r0_keel: self.params.keel_repulsion_range,
            first_body: self.bodies.first().map_or(self.walls.len(), |b| b.first),
            c0: self.params.eos.c0,
        }
    }

    /// The implicit viscous step over `dt`.
    fn implicit_viscosity(&mut self, dt: f64) {
        let eps2 = T::of(self.params.resolution.eps2());
        let mut stats = std::mem::take(&mut self.viscous_stats);
        let (inner, contact) = (self.inner(), self.contact());
        let mode = self.plan.laminar_mode();
        let vel = const_dispatch!(implicit_viscosity::solve::<T, D>[mode => [1, 2]](
            eps2, dt, inner, contact, &mut stats
        ));
        self.fluid.vel = vel;
        self.viscous_stats = stats;
    }

    /// Front position along x (m): the largest particle x plus half a spacing (the particle's
    /// extent), so that the initial front of a column of width a is exactly a.
    pub fn front(&self) -> f64 {
        self.fluid
            .pos
            .iter()
            .map(|p| p[0].to_f64())
            .fold(f64::NEG_INFINITY, f64::max)
            + 0.5 * self.params.resolution.dp
    }

    /// Front of the Bingham (soil) materials along x (m): the largest x of their particles plus
    /// half a spacing; None when the scene has no Bingham material.
    pub fn slide_front(&self) -> Option<f64> {
        let soil: Vec<bool> = self.params.bingham.iter().map(Option::is_some).collect();
        self.fluid
            .pos
            .iter()
            .zip(&self.fluid.material)
            .filter(|(_, m)| soil[**m as usize])
            .map(|(p, _)| p[0].to_f64())
            .reduce(f64::max)
            .map(|x| x + 0.5 * self.params.resolution.dp)
    }

    /// The smallest kernel fill trace(L) / D over the fluid (`physics::shifting`): below
    /// `shifting::ON_SURFACE` the fluid has a free surface.
    pub fn least_fill(&mut self) -> f64 {
        self.with_kernel(|s, k| k.least_fill(s))
    }

    /// Largest particle speed (m/s).
    pub fn max_speed(&self) -> f64 {
        self.fluid
            .vel
            .par_iter()
            .map(|v| v.norm().to_f64())
            .reduce(|| 0.0, f64::max)
    }
}

/// Runs the passes with a concrete kernel; the model plan picks the monomorphised pass here,
/// once per pass, never inside the loops.
trait KernelDispatch<T: Real, const D: usize> {
    fn find_pairs(&self, s: &mut Simulation<T, D>);
    fn least_fill(&self, s: &Simulation<T, D>) -> f64;
    fn walls(&self, s: &mut Simulation<T, D>);
    fn body_forces(&self, s: &mut Simulation<T, D>, time: f64);
    fn implicit_body_reaction(&self, s: &mut Simulation<T, D>, dt: f64);
    fn momentum_walk(&self, s: &mut Simulation<T, D>);
}

struct Dispatch<K>(K);

/// Runs a closure of the simulation with the [`KernelDispatch`] of the resolution's kernel.
struct WithDispatch<'a, S, F, R>(&'a mut S, F, PhantomData<fn() -> R>);

impl<T: Real, const D: usize, F, R> KernelVisitor<T> for WithDispatch<'_, Simulation<T, D>, F, R>
where
    F: FnOnce(&mut Simulation<T, D>, &dyn KernelDispatch<T, D>) -> R,
{
    type Output = R;
    fn visit<K: Kernel<T>>(self, kernel: K) -> R {
        (self.1)(self.0, &Dispatch(kernel))
    }
}

impl<T: Real, K: Kernel<T>, const D: usize> KernelDispatch<T, D> for Dispatch<K> {
    /// The momentum pass with the walk by cell (`Simulation::walks` holds).
    fn momentum_walk(&self, s: &mut Simulation<T, D>) {
        let consts = s.momentum_consts();
        let mut axes = std::mem::take(&mut s.walk.axes);
        axes.fill(&s.fluid.pos, &s.fluid.vel);
        let mut acc = std::mem::take(&mut s.fluid.acc);
        let out = &mut acc;
        let (inner, contact) = (s.inner(), s.contact());
        let walk = momentum::WalkView {
            axes: &axes,
            row_start: &s.walk.row_start,
            rows: &s.walk.rows,
            shifts: &s.walk.shifts,
        };
        let p = &s.plan;
        let (laminar, scheme) = (p.momentum_laminar(), p.momentum_scheme());
        const_dispatch!(momentum::run_walk::<T, K, D>[
            laminar => [0, 1, 2],
            scheme => [momentum::PLAIN, momentum::ARTIFICIAL, momentum::RIEMANN],
            p.dummy_walls() => [false, true]
        ](&consts, &self.0, inner, contact, walk, out));
        s.fluid.acc = acc;
        s.walk.axes = axes;
    }

    /// The pair lists at the current positions; the grids must be sorted at them.
    fn find_pairs(&self, s: &mut Simulation<T, D>) {
        if let Some(mut v) = s.skin.take() {
            if !v.holds(&s.fluid.pos, &s.walls.pos) {
                v.regather(&s.fluid.pos, &s.walls.pos);
                if s.plan.walk_cells {
                    s.walk.gather(&v.fluid_grid, &s.fluid.pos);
                }
                s.inner_pairs.gather_two(
                    &mut s.contact_pairs,
                    &s.fluid.pos,
                    &v.fluid_grid,
                    &v.wall_grid,
                    &s.walls.pos,
                );
            }
            s.inner_pairs.refresh_two(
                &mut s.contact_pairs,
                &self.0,
                &s.fluid.pos,
                &s.walls.pos,
                s.fluid_grid.support2(),
            );
            s.skin = Some(v);
            return;
        }
        s.inner_pairs.build_two(
            &mut s.contact_pairs,
            &self.0,
            &s.fluid.pos,
            &s.fluid_grid,
            &s.wall_grid,
            &s.walls.pos,
        );
    }

    fn least_fill(&self, s: &Simulation<T, D>) -> f64 {
        shifting::least_fill(&self.0, s.inner(), s.contact())
    }

    fn walls(&self, s: &mut Simulation<T, D>) {
        let static_count = s.bodies.first().map_or(s.walls.len(), |b| b.first);
        let mut walls = std::mem::take(&mut s.walls);
        dummy_walls::run(
            &self.0,
            &s.params.eos,
            s.params.wall_rho0,
            &s.params.gravity,
            s.inner(),
            &s.contact_pairs,
            &mut walls,
            static_count,
        );
        s.walls = walls;
    }

    /// Fluid force and torque on every body, summed over its particles in index order (f64),
    /// then the body's accelerations. With implicit viscosity the viscous reaction is not in
    /// this sum: `implicit_body_reaction` gives it after the implicit step.
    fn body_forces(&self, s: &mut Simulation<T, D>, time: f64) {
        let consts = BodyForceConsts {
            eps2: T::of(s.params.resolution.eps2()),
            repulsion: s.params.repulsion,
            r0: s.params.body_repulsion_range,
            r0_keel: s.params.keel_repulsion_range,
        };
        let gravity = Vector3::from_fn(|d, _| {
            if d < D {
                s.params.gravity[d].to_f64()
            } else {
                0.0
            }
        });
        let (laminar, dummy) = (s.plan.explicit_laminar(), s.plan.dummy_walls());
        let loads = self.body_loads(s, &consts, laminar, dummy, true);
        for (b, (force, torque, still)) in s.bodies.iter_mut().zip(loads) {
            b.accelerate_in_water(force, still, torque, gravity, time);
        }
    }

    /// The reaction of the implicit viscous step on every body: the no-slip laminar term at the
    /// velocities the step produced, the term the fluid felt from the body's particles over
    /// the step, taken by the bodies as an impulse (force times dt).
    fn implicit_body_reaction(&self, s: &mut Simulation<T, D>, dt: f64) {
        // Only the laminar term: no pressure, no repulsion (strength zero).
        let consts = BodyForceConsts {
            eps2: T::of(s.params.resolution.eps2()),
            repulsion: T::zero(),
            r0: s.params.body_repulsion_range,
            r0_keel: s.params.keel_repulsion_range,
        };
        let loads = self.body_loads(s, &consts, true, false, false);
        for (b, (force, torque, _)) in s.bodies.iter_mut().zip(loads) {
            b.take_impulse(force, torque, dt);
        }
    }
}

impl<K> Dispatch<K> {
    /// Force and torque (about the centre of mass) of the fluid on each body from the contact
    /// terms chosen by `laminar` and `dummy`, summed over the body's particles in index order,
    /// and, with `still_part` for a body in still water, the still water's part of the force
    /// (`body_force::run`; zero otherwise).
    fn body_loads<T: Real, const D: usize>(
        &self,
        s: &Simulation<T, D>,
        consts: &BodyForceConsts<T>,
        laminar: bool,
        dummy: bool,
        still_part: bool,
    ) -> Vec<(Vector3<f64>, Vector3<f64>, Vector3<f64>)>
    where
        K: Kernel<T>,
    {
        let inner = s.inner();
        let walls = wall_view(&s.walls);
        let k = &self.0;
        s.bodies
            .iter()
            .map(|b| {
                let range = b.first..b.first + b.len();
                let mut out = vec![[Vector::<T, D>::zeros(); 2]; b.len()];
                let still = b
                    .still
                    .as_ref()
                    .filter(|_| still_part)
                    .map(|w| (T::of(w.level), T::of(w.rho_g)));
                const_dispatch!(body_force::run::<T, K, D>[
                    laminar => [false, true],
                    dummy => [false, true]
                ](k, consts, inner, walls, range, still, &mut out));
                let embed = |f: &Vector<T, D>| {
                    Vector3::from_fn(|d, _| if d < D { f[d].to_f64() } else { 0.0 })
                };
                let mut force = Vector3::zeros();
                let mut torque = Vector3::zeros();
                let mut still_force = Vector3::zeros();
                for (kk, [f, fs]) in out.iter().enumerate() {
                    let f = embed(f);
                    let r = b.state.rotation * b.local[kk];
                    force += f;
                    torque += r.cross(&f);
                    still_force += embed(fs);
                }
                (force, torque, still_force)
            })
            .collect()
    }
}

fn wall_view<T: Real, const D: usize>(w: &WallParticles<T, D>) -> WallView<'_, T, D> {
    WallView {
        pos: &w.pos,
        vel: &w.vel,
        mass: &w.mass,
        vol: &w.vol,
        pres: &w.pres,
        rho: &w.rho,
        vel_visc: &w.vel_visc,
        normal: &w.normal,
    }
}

/// The pair lists of a grid walk at a simulation's positions ([`Simulation::walked_pair_lists`]).
struct Walk<'a, T: Real, const D: usize>(&'a Simulation<T, D>);

impl<T: Real, const D: usize> KernelVisitor<T> for Walk<'_, T, D> {
    type Output = (PairList<T, D>, PairList<T, D>);
    fn visit<K: Kernel<T>>(self, kernel: K) -> Self::Output {
        let s = self.0;
        let (mut inner, mut contact) = (PairList::default(), PairList::default());
        inner.build_two(
            &mut contact,
            &kernel,
            &s.fluid.pos,
            &s.fluid_grid,
            &s.wall_grid,
            &s.walls.pos,
        );
        (inner, contact)
    }
}
