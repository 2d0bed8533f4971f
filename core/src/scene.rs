//! `Scene`: the plain-data contract between any front end (the scenario language, a test, a
//! script) and the numeric core. SI units and f64 throughout; the dimension is a value.
//!
//! A scene is checked by [`Scene::validate`] before anything is allocated; `build` calls it.

use crate::kernel::KernelKind;
use crate::resolution::Resolution;
use crate::shapes::clip;
pub use crate::shapes::{Aabb, RegionShape, pitched_axes, point_in_polygon, sech_mound_height};
use serde::{Deserialize, Serialize};
use thiserror::Error;

/// A fluid material: Newtonian, or Bingham when `bingham` is set.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FluidMaterial {
    /// Name used in reports and output.
    pub name: String,
    /// Reference density rho0 (kg/m3).
    pub density: f64,
    /// Dynamic viscosity eta (Pa s), the plastic viscosity of a Bingham material; 0 switches
    /// the laminar term off for a Newtonian material.
    pub viscosity: f64,
    /// Bingham viscoplastic behaviour (tau = eta gamma_dot + tau_y), None for a Newtonian fluid.
    #[serde(default)]
    pub bingham: Option<Bingham>,
}

impl FluidMaterial {
    /// Fresh water near 20 C as the scenes' default: Newtonian, 1000 kg/m3, 1e-3 Pa s.
    pub fn water() -> Self {
        FluidMaterial {
            name: "water".into(),
            density: 1000.0,
            viscosity: 1e-3,
            bingham: None,
        }
    }
}

/// Bingham law tau = eta gamma_dot + tau_y through the Papanastasiou (1987)
/// effective viscosity eta_eff = eta + tau_y (1 - exp(-m gamma_dot)) / gamma_dot, capped at
/// `max_viscosity`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Bingham {
    /// Yield stress tau_y (Pa).
    pub yield_stress: f64,
    /// Papanastasiou exponent m (s); default 100 s.
    pub regularisation: f64,
    /// Cap eta_max of the effective viscosity (Pa s); default 1000 Pa s.
    pub max_viscosity: f64,
    /// A granular material: the yield stress grows with the grains' effective pressure,
    /// tau_y = `yield_stress` + tan(phi) p' (see [`Friction`]); None keeps tau_y constant.
    #[serde(default)]
    pub friction: Option<Friction>,
}

/// Coulomb friction in the yield stress of a granular material: tau_y = c + tan(phi) p',
/// compared with the deviatoric stress |tau| = sqrt(tau:tau / 2) = eta_eff gamma_dot, the static
/// limit mu_s = tan(phi) of the mu(I) rheology of Jop, Forterre & Pouliquen (2006); with
/// `mu_i` the whole law ([`MuI`]). The effective pressure is p' = max(0, p - p_w): the soil's pressure less the pore-water pressure
/// it carries, p_w = rho_w |g_z| (level - z) below the still-water level (hydrostatic; none
/// in air). In simple shear the criterion |tau| > tan(phi) p' is Mohr-Coulomb's on the shear
/// plane, so a cohesionless layer on an infinite slope yields exactly when the slope is steeper
/// than phi, whatever its thickness.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Friction {
    /// Internal friction angle phi (degrees), in (0, 90).
    pub angle_deg: f64,
    /// The water in the grains' pores; None for a dry material (in air).
    pub pore_water: Option<PoreWater>,
    /// The rate dependence of the friction (the mu(I) rheology); None: tan(phi) at every
    /// rate.
    #[serde(default)]
    pub mu_i: Option<MuI>,
}

/// The rate dependence of a granular material's friction, the mu(I) rheology of Jop,
/// Forterre & Pouliquen (2006, Nature 441:727, eqs. 2-3): the friction coefficient grows
/// from its static value mu_s = tan(phi) towards mu_2 with the inertial number
/// I = gamma_dot d / sqrt(p' / rho_s),
///   mu(I) = mu_s + (mu_2 - mu_s) / (I_0 / I + 1),
/// so that the yield stress is tau_y = c + mu(I) p'. The defaults are their glass beads'
/// mu_2 - mu_s = 0.26 (20.9 and 32.76 degrees) and I_0 = 0.279.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct MuI {
    /// Grain diameter d (m).
    pub grain_diameter: f64,
    /// Density of the grains' solid rho_s (kg/m3), not of the mass's bulk.
    pub grain_density: f64,
    /// mu_2 as an angle, atan(mu_2) (degrees), above phi.
    pub limit_angle_deg: f64,
    /// I_0, the inertial number at which mu is halfway from mu_s to mu_2.
    pub i0: f64,
}

impl MuI {
    /// Default mu_2 - mu_s (Jop et al. 2006, glass beads).
    pub const DEFAULT_MU_RISE: f64 = 0.26;
    /// Default I_0 (Jop et al. 2006, glass beads).
    pub const DEFAULT_I0: f64 = 0.279;
}

impl Friction {
    /// Default plastic viscosity of a granular material (Pa s): the rate part of its stress,
    /// small beside the friction of a slide a few centimetres thick or more.
    pub const DEFAULT_VISCOSITY: f64 = 0.1;
    /// Default viscosity cap of a granular material (Pa s). Below yield the regularised law
    /// creeps at gamma_dot ~ tau / eta_max; the Bingham default (1000 Pa s) would let a
    /// heap of beads creep at 0.1-1 s^-1, this one 100 times slower.
    pub const DEFAULT_MAX_VISCOSITY: f64 = 1e5;
}

/// Hydrostatic pore water: p_w = `density` |g_z| (`level` - z) where z < `level`, else 0, with
/// g_z the last (vertical) component of the body acceleration. It ignores the excess pore
/// pressure of a deforming mass and the waves above it.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PoreWater {
    /// Still-water level (m, on the last axis).
    pub level: f64,
    /// Water density (kg/m3).
    pub density: f64,
}

impl Bingham {
    /// Default Papanastasiou exponent m (s).
    pub const DEFAULT_REGULARISATION: f64 = 100.0;
    /// Default viscosity cap eta_max (Pa s).
    pub const DEFAULT_MAX_VISCOSITY: f64 = 1000.0;
}

/// A region filled with one fluid material at rest (hydrostatic when gravity has a vertical part).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FluidRegion {
    /// Index into [`Scene::fluids`].
    pub material: usize,
    /// The region.
    pub shape: RegionShape,
}

/// A solid wall, represented by boundary particles.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Wall {
    /// A solid box (2D or 3D); particles fill its shell to the kernel's depth.
    Box(Aabb),
    /// A 2D polyline (m); the solid lies on the right of the direction of travel, so a bed
    /// given from left to right is solid below. Particles follow the line in layers.
    Polyline(Vec<[f64; 2]>),
    /// A 3D bed z = h(x, y), bilinear between grid nodes, solid below.
    HeightField(HeightField),
}

/// A regular grid of bed heights (m), node (i, j) at (x0 + i dx, y0 + j dy), row-major in x.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct HeightField {
    /// Position of node (0, 0) (m).
    pub origin: [f64; 2],
    /// Node spacing along x and y (m).
    pub cell: [f64; 2],
    /// Node counts along x and y (each >= 2).
    pub nodes: [usize; 2],
    /// Heights, `nodes[0] * nodes[1]` values, index `i + j * nodes[0]` (m).
    pub z: Vec<f64>,
}

impl HeightField {
    /// Bilinear height at (x, y); outside the grid the edge value is extended.
    pub fn height(&self, x: f64, y: f64) -> f64 {
        let [nx, ny] = self.nodes;
        let fx = ((x - self.origin[0]) / self.cell[0]).clamp(0.0, (nx - 1) as f64);
        let fy = ((y - self.origin[1]) / self.cell[1]).clamp(0.0, (ny - 1) as f64);
        let i = (fx.floor() as usize).min(nx - 2);
        let j = (fy.floor() as usize).min(ny - 2);
        let (tx, ty) = (fx - i as f64, fy - j as f64);
        let z = |i: usize, j: usize| self.z[i + j * nx];
        (1.0 - tx) * (1.0 - ty) * z(i, j)
            + tx * (1.0 - ty) * z(i + 1, j)
            + (1.0 - tx) * ty * z(i, j + 1)
            + tx * ty * z(i + 1, j + 1)
    }

    /// Approximate signed distance of (x, y, z) to the bed: vertical offset times the cosine
    /// of the local slope (exact for a plane), negative below the bed.
    pub fn distance(&self, x: f64, y: f64, z: f64) -> f64 {
        let e = 0.25 * self.cell[0].min(self.cell[1]);
        let hx = (self.height(x + e, y) - self.height(x - e, y)) / (2.0 * e);
        let hy = (self.height(x, y + e) - self.height(x, y - e)) / (2.0 * e);
        (z - self.height(x, y)) / (1.0 + hx * hx + hy * hy).sqrt()
    }
}

/// A side of the domain closed by a solid wall: the face normal to `axis` at the domain's
/// lower (`upper` false) or upper bound.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct DomainWall {
    /// Axis the face is normal to (0 x, 1 y, the last axis vertical).
    pub axis: usize,
    /// The face at the domain's maximum along the axis.
    pub upper: bool,
}

/// How walls act on the fluid.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum WallModel {
    /// Lennard-Jones repulsion (Monaghan 1994) along the normal, plus no-slip
    /// through the viscous sum with the wall's velocity. Walls are not in the density and
    /// pressure sums.
    Repulsive,
    /// Dummy particles (Adami, Hu & Adams 2012): wall pressure extrapolated from the fluid with
    /// the hydrostatic correction, walls in the density and pressure sums, no-slip by the
    /// extrapolated velocity 2 v_wall - v_fluid; the repulsion of Monaghan (1994) is kept as a
    /// backstop with range 0.75 dp (0.5 dp from a rigid body's shell: `Params`), so it acts
    /// only on a particle that is passing into the wall.
    #[default]
    Dummy,
}

/// How the laminar viscous term is integrated in time.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum ViscousSolver {
    /// Implicit when the scene has a Bingham material and the explicit viscous limit
    /// C_v h^2 rho / eta_max at the start is smaller than the CFL limit C h / c0, explicit
    /// otherwise (the default).
    #[default]
    Auto,
    /// Explicit, inside the momentum sum; dt obeys the viscous limit.
    Explicit,
    /// Backward Euler, a linear solve after the explicit forces; no viscous dt limit
    /// (`physics::implicit_viscosity`).
    Implicit,
}

/// How high the particles of the domain's side walls (the walls on the horizontal axes)
/// reach. Wall particles no fluid comes near cost a share of every step (in the 3D dam break
/// at 0.02 m they outnumber the fluid two to one), so by default they stop at the highest
/// point the fluid can be expected to reach.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, Default)]
pub enum WallHeight {
    /// Up to z_top + (z_top - z_low) + the wall depth, where z_top is the top of the fluid
    /// (and of the rigid bodies) at the start and z_low the lowest fluid point: a dam-break
    /// front runs at Ritter's 2 sqrt(g H) and runs up a wall to 2 H, the most a flow released
    /// from rest at height H reaches there; the wall depth completes the kernel of a particle
    /// at that height. Never above where `Top` ends. The default. A particle that still
    /// passes over a wall's top leaves the domain and is excluded (and listed), so a scene
    /// that beats the estimate shows it in `excluded.csv`.
    #[default]
    Reach,
    /// Up to the domain top and the wall depth past it.
    Top,
    /// Up to this height (m), and never above where `Top` ends.
    At(f64),
}

/// Whether particle shifting (`physics::shifting`) runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum Shifting {
    /// On when the fluid has a free surface at the start (some particle's kernel is less
    /// than three quarters full), off for closed, filled domains such as a channel (the
    /// default).
    #[default]
    Auto,
    /// Always.
    On,
    /// Never.
    Off,
}

/// How a shifted particle's density follows its shift (`physics::shifting`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum ShiftDensity {
    /// The Taylor correction of Lind et al. (2012), rho_a += delta r_a . grad rho_a: the
    /// density field carried to the particle's new place (the default).
    #[default]
    Taylor,
    /// The room the shift gives: the continuity pass takes each particle's velocity as
    /// v_a + delta r_a / dt, so that the volumes m / rho follow the particles' spacing.
    Volume,
}

/// Where the passes read each fluid particle's fluid neighbours (`walk`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum PairLoops {
    /// From the pair lists (`pairs`; the default).
    #[default]
    List,
    /// The momentum pass walks the rows of cells around each particle, 16 (f32) or 8 (f64)
    /// neighbours at a time, where the CPU has AVX-512 and the fluid is numbered in the
    /// grid's order; elsewhere it reads the lists (`walk`).
    Cells,
}

/// How the pressure term and the density are stabilised.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum PressureScheme {
    /// The symmetric pressure term with Monaghan's artificial viscosity (`artificial_viscosity`)
    /// and delta-SPH density diffusion (`delta`).
    #[default]
    Classic,
    /// The low-dissipation Riemann solver of Zhang, Hu & Adams (2017) in the pressure term
    /// (fluid-fluid pairs, and fluid-wall pairs along the wall normal at static walls) and
    /// its pressure diffusion in the continuity equation, in place of the artificial
    /// viscosity and delta-SPH.
    Riemann,
}

/// Numerical parameters with their documented defaults.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Numerics {
    /// Smoothing length over particle spacing, h / dp (default 1.5: the Wendland C2 gradient of a
    /// linear field on the lattice is then within 0.3%, against 2.6% at 1.3).
    pub h_over_dp: f64,
    /// Kernel (default Wendland C2).
    pub kernel: KernelKind,
    /// Wall model (default dummy particles with repulsive backstop).
    pub wall_model: WallModel,
    /// Time integration of the laminar viscosity (default auto).
    pub viscous_solver: ViscousSolver,
    /// Expected largest flow speed (m/s). Default sqrt(2 g H) with H the fluid's height.
    pub max_speed: Option<f64>,
    /// Ratio c0 / max_speed (default 10: density varies about 1%).
    pub sound_speed_factor: f64,
    /// CFL coefficient: dt <= C h / (c0 + v_max) (default 0.25).
    pub cfl: f64,
    /// Force coefficient: dt <= C sqrt(h / a_max) (default 0.25).
    pub force_coef: f64,
    /// Viscous coefficient: dt <= C h^2 rho / eta (default 0.125).
    pub viscous_coef: f64,
    /// delta-SPH density diffusion coefficient (Molteni & Colagrossi 2009), default 0.1; 0 = off.
    pub delta: f64,
    /// Monaghan artificial viscosity alpha (default 0.01 for water; 0 = off).
    pub artificial_viscosity: f64,
    /// Strength D of the wall repulsion (m2/s2). Default: max_speed^2 (of order g x depth).
    pub wall_repulsion: Option<f64>,
    /// Allowed density band rho / rho0 (default [0.7, 1.3]); a particle outside it is
    /// excluded (`exclusion`).
    pub density_band: [f64; 2],
    /// Largest excluded fraction of the initial fluid mass (default 0.05, 5%): past it the run
    /// stops. 0 stops at the first excluded particle.
    #[serde(default = "default_max_excluded")]
    pub max_excluded: f64,
    /// Pressure term and density stabilisation (default classic).
    #[serde(default)]
    pub pressure_scheme: PressureScheme,
    /// Particle shifting (default auto: on for scenes with a free surface).
    #[serde(default)]
    pub shifting: Shifting,
    /// Shifting coefficient A of delta r = -A h |v| dt grad C (default 2).
    #[serde(default = "default_shifting_coef")]
    pub shifting_coef: f64,
    /// How a shifted particle's density follows its shift (default the Taylor correction).
    #[serde(default)]
    pub shifting_density: ShiftDensity,
    /// Cap K on a particle's own pressure in the pressure term's zeroth-order part, in units
    /// of rho_a |g| h (default none: the symmetric term as it is). See
    /// `physics::momentum::own_pressure`; only with the classic scheme, gravity and no rigid
    /// bodies.
    #[serde(default)]
    pub own_pressure_cap: Option<f64>,
    /// How high the side walls' particles reach (default: as high as the fluid can reach).
    #[serde(default)]
    pub wall_height: WallHeight,
    /// Reorder particles by cell every so many steps, for memory locality (default 25; 0:
    /// never). With a neighbour skin they are reordered at each gather instead.
    pub reorder_every: u64,
    /// The pair lists' Verlet skin in spacings (default 0.6; 0: the grid walk every step):
    /// the neighbour candidates within the support plus the skin are gathered only when
    /// particles have moved far enough to need it (`skin`).
    #[serde(default = "default_neighbour_skin")]
    pub neighbour_skin: f64,
    /// Largest number of particles the build accepts (default 20 million).
    pub max_particles: u64,
    /// Where the passes read the fluid's neighbours (default the pair lists).
    #[serde(default)]
    pub pair_loops: PairLoops,
}

/// Default of [`Numerics::max_excluded`]: 5% of the fluid mass. Splashes over a wall's top
/// (the bundled dam break loses 1% over its 3 m walls by 1 s) are not a fault; a run that
/// has lost a twentieth of its fluid no longer simulates the scene it was given.
pub const DEFAULT_MAX_EXCLUDED: f64 = 0.05;

fn default_max_excluded() -> f64 {
    DEFAULT_MAX_EXCLUDED
}

/// Default of [`Numerics::shifting_coef`] (Skillen et al. 2013 recommend 1 to 6).
pub const DEFAULT_SHIFTING_COEF: f64 = 2.0;

fn default_shifting_coef() -> f64 {
    DEFAULT_SHIFTING_COEF
}

/// Default of [`Numerics::neighbour_skin`], in spacings (measured against other skins in the
/// `skin` module's doc).
pub const DEFAULT_NEIGHBOUR_SKIN: f64 = 0.6;

fn default_neighbour_skin() -> f64 {
    DEFAULT_NEIGHBOUR_SKIN
}

impl Default for Numerics {
    fn default() -> Self {
        Numerics {
            h_over_dp: 1.5,
            kernel: KernelKind::WendlandC2,
            wall_model: WallModel::Dummy,
            viscous_solver: ViscousSolver::Auto,
            max_speed: None,
            sound_speed_factor: 10.0,
            cfl: 0.25,
            force_coef: 0.25,
            viscous_coef: 0.125,
            delta: 0.1,
            artificial_viscosity: 0.01,
            wall_repulsion: None,
            density_band: [0.7, 1.3],
            max_excluded: DEFAULT_MAX_EXCLUDED,
            pressure_scheme: PressureScheme::Classic,
            shifting: Shifting::Auto,
            shifting_coef: DEFAULT_SHIFTING_COEF,
            shifting_density: ShiftDensity::Taylor,
            own_pressure_cap: None,
            wall_height: WallHeight::Reach,
            reorder_every: 25,
            neighbour_skin: DEFAULT_NEIGHBOUR_SKIN,
            max_particles: 20_000_000,
            pair_loops: PairLoops::List,
        }
    }
}

/// Output settings.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, Default)]
pub struct OutputSettings {
    /// Write a VTK snapshot every so many seconds of simulated time (None: first and last only).
    pub vtk_every: Option<f64>,
    /// Gauge sampling interval (s); None: 1/200 of the duration.
    pub gauge_every: Option<f64>,
    /// Checkpoint interval (s of simulated time); None: a checkpoint only when the run is
    /// stopped by a signal.
    #[serde(default)]
    pub checkpoint_every: Option<f64>,
    /// Time-series gauges, written to gauges.csv.
    pub gauges: Vec<Gauge>,
    /// Free-surface profiles, written to profiles.csv.
    pub profiles: Vec<Profile>,
    /// A laboratory record the gauges are compared with (`study`, `plot`).
    #[serde(default)]
    pub reference: Option<Reference>,
}

/// A laboratory record of some of the gauges: a table of numbers (one column of time, one
/// per gauge) that `study convergence` measures the runs against and `plot` draws beside
/// them. A record value v at record time t stands for the gauge value
/// `v * value_scale + value_shift` at simulated time `t * time_scale + time_shift`, so that
/// records in other units (mm, cm) or non-dimensional ones (Martin & Moyce's
/// T = t sqrt(2g/a), Z = z/a) compare with the run as they were published.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Reference {
    /// The file as the scenario names it.
    pub file: String,
    /// Where it was found when the scenario was compiled (None: not found; the study then
    /// measures against its finest run).
    pub path: Option<String>,
    /// The column of time (1-based).
    pub time_column: usize,
    /// Seconds per record time unit.
    pub time_scale: f64,
    /// Seconds added to the scaled record time.
    pub time_shift: f64,
    /// The compared window of simulated time (s): record rows outside it are left out.
    pub window: [Option<f64>; 2],
    /// The gauges it has, each with its record column.
    pub gauges: Vec<RecordColumn>,
    /// Gauge units (SI) per record unit.
    pub value_scale: f64,
    /// Added to the scaled record value (SI).
    pub value_shift: f64,
}

impl Reference {
    /// The record's columns to read (1-based): time first, then one per gauge it has.
    pub fn columns(&self) -> Vec<usize> {
        std::iter::once(self.time_column)
            .chain(self.gauges.iter().map(|g| g.record))
            .collect()
    }
}

/// A gauge of a [`Reference`] and where its values are.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct RecordColumn {
    /// Index into [`OutputSettings::gauges`].
    pub gauge: usize,
    /// Its column in gauges.csv (0 is time; [`crate::io::gauges_csv::column_of`]).
    pub csv: usize,
    /// Its column in the record (1-based).
    pub record: usize,
}

/// A time-series gauge.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Gauge {
    /// Free-surface elevation (m) above the point (x) in 2D or (x, y) in 3D.
    Surface(Vec<f64>),
    /// Pressure (Pa) at a point (Shepard-interpolated from the fluid).
    Pressure(Vec<f64>),
    /// A rigid body's centre of mass (m), its velocity (m/s), its displacement along its
    /// path (m) and the fluid's mean force and torque on it since the previous sample
    /// ([`crate::bodies::LoadRecord`]), by index into [`Scene::bodies`].
    Track(usize),
    /// The surge front along x (m): the largest x of any fluid particle plus half a spacing
    /// (its extent), so that a column of width a starts with its front at a (Martin & Moyce
    /// 1952 measure the dam-break surge this way).
    Front,
}

/// A free-surface profile along x at given times.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Profile {
    /// First x (m).
    pub from: f64,
    /// Last x (m).
    pub to: f64,
    /// Number of points (>= 2).
    pub points: usize,
    /// y of the line in 3D (m); ignored in 2D.
    pub y: f64,
    /// Times (s) at which the profile is taken (the first step at or after each).
    pub times: Vec<f64>,
    /// Whose surface: None for the free surface of all fluid, Some(material index) for the
    /// upper surface of that material alone (the soil surface under water).
    #[serde(default)]
    pub material: Option<usize>,
}

/// A rigid body made of particles (a slide that moves as one piece, a falling or floating
/// object). Its particles fill the shell of `shape` to the kernel's depth and act on the
/// fluid as moving dummy-wall particles; the fluid's forces on them move the body.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RigidBody {
    /// Name used in reports and gauge headers.
    pub name: String,
    /// Density of the body (kg/m3); its mass is this times the shape's volume (area in 2D).
    pub density: f64,
    /// The body's initial shape (the shapes of fluid regions, except `BelowLevel`).
    pub shape: RegionShape,
    /// How it moves.
    pub motion: BodyMotion,
}

/// How a rigid body moves.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum BodyMotion {
    /// One degree of freedom along a bed segment: displacement s along the unit `direction`
    /// (down the slope), m s'' = (F + m g) . t - mu N sign(s'), with the bed's normal reaction
    /// N = -(F + m g) . n (n: the bed normal, the unit vector perpendicular to t in the plane
    /// of t and the vertical, pointing up) taken when positive. No rotation. Under water F
    /// counts the still water's push on the base as if it were wetted (a lubricated contact:
    /// `bodies::StillWater`, `bodies::WettedBase`), so N is the weight less buoyancy across the
    /// bed (Watts 2005) with the flow's own part.
    Sliding {
        /// Unit direction of motion (any length is normalised).
        direction: Vec<f64>,
        /// Coulomb friction coefficient mu (0: frictionless).
        friction: f64,
        /// The body stops for good once s reaches this (m; the buffer at the foot of a flume).
        stop_after: Option<f64>,
    },
    /// Displacement s(t) along `direction` given by a law; the fluid does not move the body.
    Prescribed {
        /// Unit direction of motion (any length is normalised).
        direction: Vec<f64>,
        /// The law s(t).
        law: PrescribedLaw,
    },
    /// Free rigid motion: translation and rotation under the fluid's force and torque and
    /// gravity (Newton-Euler). Contact with walls is not modelled.
    Free,
}

/// A prescribed displacement law s(t) (m).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum PrescribedLaw {
    /// s(t) = s0 ln cosh(t / t0) with t0 = u_t / a0, s0 = u_t^2 / a0 (Watts 1998; Grilli & Watts 2005).
    LnCosh {
        /// Initial acceleration a0 (m/s2).
        a0: f64,
        /// Terminal velocity u_t (m/s).
        u_t: f64,
    },
    /// Linear interpolation in a table of times (s, increasing) and displacements (m);
    /// held at the last value after the table ends.
    Series {
        /// Times (s), strictly increasing, at least two.
        time: Vec<f64>,
        /// Displacements (m), one per time.
        displacement: Vec<f64>,
    },
}

/// A complete scene in SI units.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Scene {
    /// Scene name, used in reports and file names.
    pub name: String,
    /// 2 or 3.
    pub dimension: usize,
    /// Particle spacing dp (m).
    pub spacing: f64,
    /// Simulated duration (s).
    pub duration: f64,
    /// Body acceleration (m/s2), gravity plus any driving force; the last axis is vertical.
    pub gravity: Vec<f64>,
    /// Computational domain (m): a particle more than one spacing outside it stops the run.
    pub domain: Aabb,
    /// Periodic axes; a periodic axis repeats with the domain's length along it.
    pub periodic: Vec<bool>,
    /// A uniform background pressure gradient (Pa/m) acting on every particle as the force
    /// density -grad p, i.e. the acceleration -grad p / rho_a (empty: none). With a periodic
    /// axis it stands for the pressure gradient that the periodic box cannot carry, e.g. the
    /// hydrostatic gradient rho_w g sin(theta) along an incline in a frame tilted with it,
    /// so water is at rest and a denser soil feels (rho_s - rho_w) g sin(theta).
    #[serde(default)]
    pub pressure_gradient: Vec<f64>,
    /// Fluid materials.
    pub fluids: Vec<FluidMaterial>,
    /// Initial fluid regions.
    pub regions: Vec<FluidRegion>,
    /// Sides of the domain closed by solid walls; the core gives them the thickness the
    /// kernel needs (see [`Scene::solid_walls`]).
    #[serde(default)]
    pub domain_walls: Vec<DomainWall>,
    /// Other walls and the bathymetry.
    pub walls: Vec<Wall>,
    /// Rigid bodies (empty: the scene pays nothing for body coupling).
    #[serde(default)]
    pub bodies: Vec<RigidBody>,
    /// Numerical parameters.
    pub numerics: Numerics,
    /// Output settings.
    pub output: OutputSettings,
}

/// What is wrong with a scene. Messages say what to change.
#[derive(Debug, Error, PartialEq)]
pub enum SceneError {
    /// A friction angle outside (0, 90) degrees.
    #[error("friction angle of {what} must lie strictly between 0 and 90 degrees, got {value}")]
    FrictionAngle {
        /// Which material.
        what: String,
        /// The angle given (degrees).
        value: f64,
    },
    /// A mu(I) limit angle not between the static friction angle and 90 degrees.
    #[error(
        "the mu(I) limit friction angle of {what} must lie above its friction angle ({friction} degrees) and below 90 degrees, got {value}"
    )]
    LimitFrictionAngle {
        /// Which material.
        what: String,
        /// Its static friction angle (degrees).
        friction: f64,
        /// The limit angle given (degrees).
        value: f64,
    },
    /// Dimension other than 2 or 3.
    #[error("dimension must be 2 or 3, got {0}")]
    Dimension(usize),
    /// A vector has the wrong number of components.
    #[error("{what} has {got} components; a {dim}D scene needs {dim}")]
    Components {
        /// Which vector.
        what: String,
        /// Its length.
        got: usize,
        /// The scene's dimension.
        dim: usize,
    },
    /// A value that must be positive and finite is not.
    #[error("{what} must be positive and finite, got {value}")]
    NotPositive {
        /// Which value.
        what: String,
        /// The value.
        value: f64,
    },
    /// A value that must be finite is not.
    #[error("{what} must be finite, got {value}")]
    NotFinite {
        /// Which value.
        what: String,
        /// The value.
        value: f64,
    },
    /// A box with min >= max along an axis.
    #[error("{what}: min must be below max on every axis")]
    EmptyBox {
        /// Which box.
        what: String,
    },
    /// A region names a material that does not exist.
    #[error("region {region} uses material {material}, but only {count} fluids are defined")]
    NoSuchMaterial {
        /// Region index.
        region: usize,
        /// Material index.
        material: usize,
        /// Number of fluids.
        count: usize,
    },
    /// A profile names a material that does not exist.
    #[error("profile {profile} follows material {material}, but only {count} fluids are defined")]
    NoSuchProfileMaterial {
        /// Profile index.
        profile: usize,
        /// Material index.
        material: usize,
        /// Number of fluids.
        count: usize,
    },
    /// A polyline wall in 3D or with fewer than two points.
    #[error("polyline wall {0}: needs at least two points and a 2D scene")]
    Polyline(usize),
    /// The estimated particle count exceeds the limit.
    #[error(
        "about {estimate} particles estimated, above the limit of {limit}: use a coarser spacing or a smaller domain"
    )]
    TooManyParticles {
        /// Estimated particle count.
        estimate: u64,
        /// The limit.
        limit: u64,
    },
    /// The domain needs more neighbour-grid cells than allowed.
    #[error(
        "the domain needs about {cells} neighbour-grid cells (one per kernel support), above {limit}: shrink the domain to where the flow goes or use a coarser spacing"
    )]
    TooManyCells {
        /// Estimated cells.
        cells: u64,
        /// The limit.
        limit: u64,
    },
    /// A periodic axis too short for the kernel.
    #[error(
        "periodic axis {axis} is {len} m long; it must hold at least 3 kernel supports ({need} m)"
    )]
    PeriodTooShort {
        /// Axis.
        axis: usize,
        /// Domain length.
        len: f64,
        /// Needed length.
        need: f64,
    },
    /// `own_pressure_cap` out of range, or with a scheme or a body it does not work with.
    #[error("own_pressure_cap {0}")]
    OwnPressureCap(String),
    /// No fluid at all.
    #[error("the scene has no fluid region")]
    NoFluid,
    /// A region's shape is for another dimension.
    #[error("region {region} is a {shape}D shape in a {dim}D scene")]
    ShapeDimension {
        /// Region index.
        region: usize,
        /// The shape's dimension.
        shape: usize,
        /// The scene's dimension.
        dim: usize,
    },
    /// A mound's cut-off outside (0, 1).
    #[error("region {region}: a mound's cut-off must lie strictly between 0 and 1, got {value}")]
    Cutoff {
        /// Region index.
        region: usize,
        /// The cut-off given.
        value: f64,
    },
    /// A polygon with fewer than three vertices.
    #[error("region {0}: a polygon needs at least three vertices")]
    Polygon(usize),
    /// A malformed height field.
    #[error("height-field wall {0} {1}")]
    HeightField(usize, String),
    /// A rigid body is malformed.
    #[error("rigid body {index} ({name}): {message}")]
    Body {
        /// Body index.
        index: usize,
        /// Its name.
        name: String,
        /// What is wrong.
        message: String,
    },
    /// A track gauge names a body that does not exist.
    #[error("track gauge follows body {body}, but only {count} bodies are defined")]
    NoSuchBody {
        /// Body index.
        body: usize,
        /// Number of bodies.
        count: usize,
    },
    /// A wave speed cannot be derived.
    #[error("cannot derive the sound speed: gravity has no vertical part; set numerics.max_speed")]
    NoSpeedScale,
}

fn positive(what: &str, value: f64) -> Result<(), SceneError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(SceneError::NotPositive {
            what: what.into(),
            value,
        })
    }
}

fn finite_vec(what: &str, v: &[f64], dim: usize) -> Result<(), SceneError> {
    if v.len() != dim {
        return Err(SceneError::Components {
            what: what.into(),
            got: v.len(),
            dim,
        });
    }
    for &x in v {
        if !x.is_finite() {
            return Err(SceneError::NotFinite {
                what: what.into(),
                value: x,
            });
        }
    }
    Ok(())
}

fn check_box(what: &str, b: &Aabb, dim: usize) -> Result<(), SceneError> {
    finite_vec(&format!("{what} min"), &b.min, dim)?;
    finite_vec(&format!("{what} max"), &b.max, dim)?;
    if (0..dim).any(|d| b.min[d] >= b.max[d]) {
        return Err(SceneError::EmptyBox { what: what.into() });
    }
    Ok(())
}

impl Scene {
    /// The scene's spacing, smoothing length and kernel, and what follows from them.
    pub fn resolution(&self) -> Resolution {
        Resolution {
            dim: self.dimension,
            dp: self.spacing,
            h_over_dp: self.numerics.h_over_dp,
            kernel: self.numerics.kernel,
        }
    }

    /// Every solid wall: each domain wall as a box outside its face, `wall_layers` spacings
    /// thick and reaching as far past the domain on the other axes (so corners are filled),
    /// then `walls`.
    pub fn solid_walls(&self) -> Vec<Wall> {
        self.solid_walls_with(self.resolution().wall_depth())
    }

    /// As [`Scene::solid_walls`], with each domain wall `thick` thick and reaching `thick`
    /// past the domain on the other axes.
    pub(crate) fn solid_walls_with(&self, thick: f64) -> Vec<Wall> {
        let mut out: Vec<Wall> = self
            .domain_walls
            .iter()
            .filter(|w| w.axis < self.domain.min.len())
            .map(|w| {
                let mut lo: Vec<f64> = self.domain.min.iter().map(|v| v - thick).collect();
                let mut hi: Vec<f64> = self.domain.max.iter().map(|v| v + thick).collect();
                if w.upper {
                    lo[w.axis] = self.domain.max[w.axis];
                } else {
                    hi[w.axis] = self.domain.min[w.axis];
                }
                Wall::Box(Aabb::new(&lo, &hi))
            })
            .collect();
        out.extend(self.walls.iter().cloned());
        out
    }

    /// Checks the scene for values the core cannot use, and estimates its size before any
    /// allocation. Everything `build` relies on is checked here.
    pub fn validate(&self) -> Result<(), SceneError> {
        let dim = self.dimension;
        if dim != 2 && dim != 3 {
            return Err(SceneError::Dimension(dim));
        }
        positive("spacing", self.spacing)?;
        positive("duration", self.duration)?;
        finite_vec("gravity", &self.gravity, dim)?;
        if !self.pressure_gradient.is_empty() {
            finite_vec("pressure_gradient", &self.pressure_gradient, dim)?;
        }
        check_box("domain", &self.domain, dim)?;
        if self.periodic.len() != dim {
            return Err(SceneError::Components {
                what: "periodic".into(),
                got: self.periodic.len(),
                dim,
            });
        }
        let n = &self.numerics;
        positive("h_over_dp", n.h_over_dp)?;
        positive("sound_speed_factor", n.sound_speed_factor)?;
        positive("cfl", n.cfl)?;
        positive("force_coef", n.force_coef)?;
        positive("viscous_coef", n.viscous_coef)?;
        if let Some(v) = n.max_speed {
            positive("max_speed", v)?;
        }
        if let Some(v) = n.wall_repulsion {
            positive("wall_repulsion", v)?;
        }
        for (what, v) in [
            ("delta", n.delta),
            ("artificial_viscosity", n.artificial_viscosity),
            ("shifting_coef", n.shifting_coef),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(SceneError::NotFinite {
                    what: what.into(),
                    value: v,
                });
            }
        }
        let [lo, hi] = n.density_band;
        if !(lo > 0.0 && lo < 1.0 && hi > 1.0 && hi.is_finite()) {
            return Err(SceneError::NotFinite {
                what: "density_band (needs 0 < low < 1 < high)".into(),
                value: n.density_band[0],
            });
        }
        if !(0.0..=1.0).contains(&n.max_excluded) {
            return Err(SceneError::NotFinite {
                what: "max_excluded (a fraction from 0 to 1 of the fluid mass)".into(),
                value: n.max_excluded,
            });
        }
        if let Some(k) = n.own_pressure_cap {
            let why = if !(k.is_finite() && k > 0.0 && k <= 100.0) {
                Some(format!(
                    "must be above 0 and at most 100 (in rho g h), got {k}"
                ))
            } else if n.pressure_scheme == PressureScheme::Riemann {
                Some("works with the classic pressure scheme only".to_string())
            } else if !self.bodies.is_empty() {
                // The body-force pass takes the reaction of the symmetric wall term.
                Some("does not work with rigid bodies yet".to_string())
            } else if self.gravity.last().is_none_or(|g| *g == 0.0) {
                Some("needs gravity: the cap is K rho |g| h".to_string())
            } else {
                None
            };
            if let Some(why) = why {
                return Err(SceneError::OwnPressureCap(why));
            }
        }
        // A skin of several spacings multiplies the candidates (and their memory) for no gain.
        if !(0.0..=4.0).contains(&n.neighbour_skin) {
            return Err(SceneError::NotFinite {
                what: "neighbour_skin (0 to 4 spacings)".into(),
                value: n.neighbour_skin,
            });
        }
        if let Some(e) = self.output.vtk_every {
            positive("output interval", e)?;
        }
        let support = self.resolution().support();
        for d in 0..dim {
            if self.periodic[d] && self.domain.len(d) < 3.0 * support {
                return Err(SceneError::PeriodTooShort {
                    axis: d,
                    len: self.domain.len(d),
                    need: 3.0 * support,
                });
            }
        }
        if self.fluids.is_empty() || self.regions.is_empty() {
            return Err(SceneError::NoFluid);
        }
        for (i, f) in self.fluids.iter().enumerate() {
            positive(&format!("density of fluid {i} ({})", f.name), f.density)?;
            if !(f.viscosity.is_finite() && f.viscosity >= 0.0) {
                return Err(SceneError::NotFinite {
                    what: format!("viscosity of fluid {i} ({})", f.name),
                    value: f.viscosity,
                });
            }
            if let Some(b) = &f.bingham {
                positive(
                    &format!("plastic viscosity of fluid {i} ({})", f.name),
                    f.viscosity,
                )?;
                let what = |q: &str| format!("{q} of fluid {i} ({})", f.name);
                if let Some(fr) = &b.friction {
                    // A granular material may be cohesionless: its yield comes from friction.
                    if !(b.yield_stress.is_finite() && b.yield_stress >= 0.0) {
                        return Err(SceneError::NotFinite {
                            what: what("cohesion"),
                            value: b.yield_stress,
                        });
                    }
                    if !(fr.angle_deg > 0.0 && fr.angle_deg < 90.0) {
                        return Err(SceneError::FrictionAngle {
                            what: format!("fluid {i} ({})", f.name),
                            value: fr.angle_deg,
                        });
                    }
                    if let Some(m) = &fr.mu_i {
                        positive(&what("grain diameter"), m.grain_diameter)?;
                        positive(&what("grain density"), m.grain_density)?;
                        positive(&what("reference inertial number I_0"), m.i0)?;
                        if !(m.limit_angle_deg > fr.angle_deg && m.limit_angle_deg < 90.0) {
                            return Err(SceneError::LimitFrictionAngle {
                                what: format!("fluid {i} ({})", f.name),
                                friction: fr.angle_deg,
                                value: m.limit_angle_deg,
                            });
                        }
                    }
                    if let Some(w) = &fr.pore_water {
                        positive(&what("pore-water density"), w.density)?;
                        if !w.level.is_finite() {
                            return Err(SceneError::NotFinite {
                                what: what("pore-water level"),
                                value: w.level,
                            });
                        }
                    }
                } else {
                    positive(&what("yield stress"), b.yield_stress)?;
                }
                positive(
                    &format!("regularisation m of fluid {i} ({})", f.name),
                    b.regularisation,
                )?;
                positive(
                    &format!("max viscosity of fluid {i} ({})", f.name),
                    b.max_viscosity,
                )?;
                if b.max_viscosity < f.viscosity {
                    return Err(SceneError::NotPositive {
                        what: format!(
                            "max viscosity minus plastic viscosity of fluid {i} ({})",
                            f.name
                        ),
                        value: b.max_viscosity - f.viscosity,
                    });
                }
            }
        }
        for (i, r) in self.regions.iter().enumerate() {
            if r.material >= self.fluids.len() {
                return Err(SceneError::NoSuchMaterial {
                    region: i,
                    material: r.material,
                    count: self.fluids.len(),
                });
            }
            if let Some(d) = r.shape.dimension()
                && d != dim
            {
                return Err(SceneError::ShapeDimension {
                    region: i,
                    shape: d,
                    dim,
                });
            }
            check_shape(i, &r.shape, dim)?;
        }
        if let Some(w) = self.domain_walls.iter().find(|w| w.axis >= dim) {
            return Err(SceneError::Components {
                what: format!("a domain wall on axis {}", w.axis),
                got: w.axis + 1,
                dim,
            });
        }
        for (i, w) in self.solid_walls().iter().enumerate() {
            match w {
                Wall::Box(b) => check_box(&format!("wall {i}"), b, dim)?,
                Wall::Polyline(p) => {
                    if dim != 2 || p.len() < 2 {
                        return Err(SceneError::Polyline(i));
                    }
                    for q in p {
                        finite_vec(&format!("wall {i} point"), q, 2)?;
                    }
                }
                Wall::HeightField(h) => {
                    if dim != 3 {
                        return Err(SceneError::HeightField(i, "needs a 3D scene".into()));
                    }
                    if h.nodes[0] < 2 || h.nodes[1] < 2 || h.z.len() != h.nodes[0] * h.nodes[1] {
                        return Err(SceneError::HeightField(
                            i,
                            "needs at least 2 x 2 nodes and one height per node".into(),
                        ));
                    }
                    finite_vec(&format!("wall {i} origin"), &h.origin, 2)?;
                    positive(&format!("wall {i} cell x"), h.cell[0])?;
                    positive(&format!("wall {i} cell y"), h.cell[1])?;
                    if h.z.iter().any(|z| !z.is_finite()) {
                        return Err(SceneError::HeightField(
                            i,
                            "has a height that is not a finite number".into(),
                        ));
                    }
                }
            }
        }
        for (i, b) in self.bodies.iter().enumerate() {
            b.validate(i, dim)?;
        }
        let o = &self.output;
        if let Some(e) = o.gauge_every {
            positive("gauge interval", e)?;
        }
        if let Some(e) = o.checkpoint_every {
            positive("checkpoint interval", e)?;
        }
        for g in &o.gauges {
            match g {
                Gauge::Surface(p) => finite_vec("surface gauge position", p, dim - 1)?,
                Gauge::Pressure(p) => finite_vec("pressure gauge position", p, dim)?,
                Gauge::Front => {}
                Gauge::Track(b) => {
                    if *b >= self.bodies.len() {
                        return Err(SceneError::NoSuchBody {
                            body: *b,
                            count: self.bodies.len(),
                        });
                    }
                }
            }
        }
        if let Some(r) = &o.reference {
            finite_vec(
                "reference scales and shifts",
                &[r.time_scale, r.time_shift, r.value_scale, r.value_shift],
                4,
            )?;
            if r.time_scale <= 0.0 || r.value_scale == 0.0 {
                return Err(SceneError::NotPositive {
                    what: "the reference's time scale (and its value scale must not be 0)".into(),
                    value: r.time_scale,
                });
            }
            for c in &r.gauges {
                let gauge = o.gauges.get(c.gauge);
                if c.record == 0
                    || r.time_column == 0
                    || !matches!(gauge, Some(k) if !matches!(k, Gauge::Track(_)))
                    || c.csv != crate::io::gauges_csv::column_of(&o.gauges, c.gauge, dim)
                {
                    return Err(SceneError::NotPositive {
                        what: format!(
                            "reference column {} for gauge {}: columns count from 1 and go with a surface, pressure or front gauge at its gauges.csv column",
                            c.record, c.gauge
                        ),
                        value: c.record as f64,
                    });
                }
            }
        }
        for (i, p) in o.profiles.iter().enumerate() {
            if let Some(m) = p.material
                && m >= self.fluids.len()
            {
                return Err(SceneError::NoSuchProfileMaterial {
                    profile: i,
                    material: m,
                    count: self.fluids.len(),
                });
            }
            finite_vec("profile range", &[p.from, p.to, p.y], 3)?;
            if p.points < 2 || p.points > 100_000 || p.from >= p.to {
                return Err(SceneError::NotPositive {
                    what: "profile: points (2 to 100000) and from < to".into(),
                    value: p.points as f64,
                });
            }
            for t in &p.times {
                finite_vec("profile time", &[*t], 1)?;
            }
        }
        if n.max_speed.is_none() && self.gravity[dim - 1] == 0.0 {
            return Err(SceneError::NoSpeedScale);
        }
        // The neighbour grid has one cell per kernel support over the whole domain: a huge
        // domain around a small fluid region would allocate it even with few particles.
        let cells: f64 = (0..dim)
            .map(|d| self.domain.len(d) / support + 2.0)
            .product();
        let cell_limit = (4 * n.max_particles).max(10_000_000) as f64;
        if cells > cell_limit {
            return Err(SceneError::TooManyCells {
                cells: cells.min(u64::MAX as f64) as u64,
                limit: cell_limit as u64,
            });
        }
        let estimate = self.estimate_particles();
        if estimate > n.max_particles {
            return Err(SceneError::TooManyParticles {
                estimate,
                limit: n.max_particles,
            });
        }
        Ok(())
    }

    /// Upper estimate of the particle count from the regions' and walls' measures, computed
    /// without allocating (used to refuse absurd sizes before any allocation).
    pub fn estimate_particles(&self) -> u64 {
        let dim = self.dimension.clamp(2, 3);
        let cell = self.spacing.powi(dim as i32);
        let resolution = self.resolution();
        let depth = resolution.wall_depth();
        let mut total = 0.0f64;
        for r in &self.regions {
            let v = clip(&r.shape.bounds(&self.domain), &self.domain).volume();
            total += v / cell;
        }
        for w in &self.solid_walls() {
            total += match w {
                Wall::Box(b) => b.volume().min(b.surface() * depth) / cell,
                Wall::Polyline(p) => {
                    let len: f64 = p
                        .windows(2)
                        .map(|s| ((s[1][0] - s[0][0]).powi(2) + (s[1][1] - s[0][1]).powi(2)).sqrt())
                        .sum();
                    (len / self.spacing + p.len() as f64) * resolution.wall_layers() as f64
                }
                Wall::HeightField(_) => {
                    // The bed's plan area (clipped to the domain) times the wall depth; slopes
                    // are allowed for by a factor of 2.
                    let plan =
                        self.domain.len(0).max(0.0) * self.domain.len(1.min(dim - 1)).max(0.0);
                    2.0 * plan * depth / cell
                }
            };
        }
        for b in &self.bodies {
            total += crate::shapes::lattice_estimate(&b.shape, dim, self.spacing);
        }
        if total.is_finite() {
            total.ceil().min(u64::MAX as f64) as u64
        } else {
            u64::MAX
        }
    }
}

fn check_shape(i: usize, shape: &RegionShape, dim: usize) -> Result<(), SceneError> {
    match shape {
        RegionShape::HalfEllipsoid {
            centre,
            semi_axes,
            pitch,
        } => {
            finite_vec(&format!("region {i} centre"), centre, 3)?;
            finite_vec(&format!("region {i} pitch"), &[*pitch], 1)?;
            for a in semi_axes {
                positive(&format!("semi-axis of region {i}"), *a)?;
            }
        }
        RegionShape::SechMound {
            centre,
            size,
            cutoff,
            pitch,
        } => {
            finite_vec(&format!("region {i} centre"), centre, 3)?;
            finite_vec(&format!("region {i} pitch"), &[*pitch], 1)?;
            for a in size {
                positive(&format!("size of region {i}"), *a)?;
            }
            if !(*cutoff > 0.0 && *cutoff < 1.0) {
                return Err(SceneError::Cutoff {
                    region: i,
                    value: *cutoff,
                });
            }
        }
        RegionShape::Box(b) => check_box(&format!("region {i}"), b, dim)?,
        RegionShape::BelowLevel(l) => finite_vec(&format!("level of region {i}"), &[*l], 1)?,
        RegionShape::Polygon(p) => {
            if p.len() < 3 {
                return Err(SceneError::Polygon(i));
            }
            for q in p {
                finite_vec(&format!("region {i} vertex"), q, 2)?;
            }
        }
        RegionShape::Circle { centre, radius } => {
            finite_vec(&format!("region {i} centre"), centre, 2)?;
            positive(&format!("radius of region {i}"), *radius)?;
        }
        RegionShape::Ellipsoid { centre, semi_axes } => {
            finite_vec(&format!("region {i} centre"), centre, 3)?;
            for a in semi_axes {
                positive(&format!("semi-axis of region {i}"), *a)?;
            }
        }
        RegionShape::ExtrudedPolygon { polygon, y } => {
            if polygon.len() < 3 {
                return Err(SceneError::Polygon(i));
            }
            for q in polygon {
                finite_vec(&format!("region {i} vertex"), q, 2)?;
            }
            finite_vec(&format!("region {i} y range"), y, 2)?;
            if y[0] >= y[1] {
                return Err(SceneError::EmptyBox {
                    what: format!("region {i} y range"),
                });
            }
        }
    }
    Ok(())
}

impl RigidBody {
    fn validate(&self, index: usize, dim: usize) -> Result<(), SceneError> {
        let err = |message: String| SceneError::Body {
            index,
            name: self.name.clone(),
            message,
        };
        if !(self.density.is_finite() && self.density > 0.0) {
            return Err(err(format!(
                "density must be positive and finite, got {}",
                self.density
            )));
        }
        match &self.shape {
            RegionShape::BelowLevel(_) => {
                return Err(err("a body needs a closed shape, not a level".into()));
            }
            s => {
                if let Some(d) = s.dimension()
                    && d != dim
                {
                    return Err(err(format!("a {d}D shape in a {dim}D scene")));
                }
                if let Err(e) = check_shape(index, s, dim) {
                    return Err(err(e.to_string()));
                }
            }
        }
        let direction = |d: &[f64]| -> Result<(), SceneError> {
            finite_vec(&format!("direction of body {index}"), d, dim)?;
            if d.iter().map(|x| x * x).sum::<f64>() == 0.0 {
                return Err(err("the direction of motion is the zero vector".into()));
            }
            Ok(())
        };
        match &self.motion {
            BodyMotion::Sliding {
                direction: d,
                friction,
                stop_after,
            } => {
                direction(d)?;
                if !(friction.is_finite() && *friction >= 0.0) {
                    return Err(err(format!(
                        "friction must be zero or positive, got {friction}"
                    )));
                }
                if let Some(s) = stop_after
                    && !(s.is_finite() && *s > 0.0)
                {
                    return Err(err(format!(
                        "the stop must be a positive distance, got {s}"
                    )));
                }
            }
            BodyMotion::Prescribed { direction: d, law } => {
                direction(d)?;
                match law {
                    PrescribedLaw::LnCosh { a0, u_t } => {
                        positive(&format!("a0 of body {index}"), *a0)?;
                        positive(&format!("terminal velocity of body {index}"), *u_t)?;
                    }
                    PrescribedLaw::Series { time, displacement } => {
                        if time.len() < 2 || time.len() != displacement.len() {
                            return Err(err(
                                "a motion table needs at least two rows, one displacement per time"
                                    .into(),
                            ));
                        }
                        if time.iter().chain(displacement).any(|x| !x.is_finite()) {
                            return Err(err(
                                "the motion table has a value that is not a finite number".into(),
                            ));
                        }
                        if time.windows(2).any(|w| w[1] <= w[0]) {
                            return Err(err("the motion table's times must increase".into()));
                        }
                    }
                }
            }
            BodyMotion::Free => {}
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn height_field_is_bilinear_and_its_distance_exact_for_a_plane() {
        // z = 0.5 x over a 3 x 2 grid with 1 m cells
        let h = HeightField {
            origin: [0.0, 0.0],
            cell: [1.0, 1.0],
            nodes: [3, 2],
            z: vec![0.0, 0.5, 1.0, 0.0, 0.5, 1.0],
        };
        assert!((h.height(1.5, 0.3) - 0.75).abs() < 1e-12);
        assert!((h.height(5.0, 0.3) - 1.0).abs() < 1e-12); // extended edge
        let d = h.distance(1.0, 0.5, 1.5); // 1 m above the plane, slope 0.5
        assert!((d - 1.0 / (1.25f64).sqrt()).abs() < 1e-9);
    }
}
