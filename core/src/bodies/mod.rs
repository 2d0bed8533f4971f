//! Rigid bodies made of particles, and their motion.
//!
//! A body's particles are lattice points of its shape within the kernel's reach of the
//! outside (a shell; the inside carries no particles; `shell`). They act on the fluid as
//! moving dummy-wall particles (Adami, Hu & Adams 2012, with the wall acceleration in the
//! pressure extrapolation), and the fluid's force on each particle is the reaction of the
//! fluid-wall pair terms (`physics::body_force`). Mass, centre of mass and inertia come from
//! the shape's exact moments (`shapes::shape_moments`; not from the particles, which only
//! fill a shell).
//!
//! The coupling with the fluid is two verbs: `Body::particle` places the body's particles
//! from its state, and `Body::accelerate` (with `Body::take_impulse` for a force that acted
//! over a whole step) takes the fluid's force and torque. How the body then moves is its
//! `motions::Motion`: sliding, prescribed or free.
//!
//! Body state is kept in f64 whatever the fluid's precision, in three components (a 2D scene
//! (x, z) is embedded as (x, z, 0), so a 2D rotation is a rotation about the third axis), and
//! is advanced by the same kick-drift-kick as the fluid:
//!   V^{n+1/2} = V^n + dt/2 A^n,  X^{n+1} = X^n + dt V^{n+1/2},  V^{n+1} = V^{n+1/2} + dt/2 A^{n+1}
//! with A from Newton's law for translation and Euler's equations
//! I alpha = tau - omega x (I omega) for rotation (world frame, I = R I_body R^T).

pub mod motions;
mod shell;

use crate::scene::RigidBody;
use crate::shapes::Aabb;
use motions::{Inertia, Load, Motion};
use nalgebra::{Matrix3, Vector3};

/// The kinematic state of a body (f64, three components).
#[derive(Clone, Debug)]
pub struct BodyState {
    /// Initial centre of mass (m).
    pub start: Vector3<f64>,
    /// Centre of mass (m).
    pub centre: Vector3<f64>,
    /// Velocity of the centre of mass (m/s).
    pub velocity: Vector3<f64>,
    /// Orientation: body frame to world frame.
    pub rotation: Matrix3<f64>,
    /// Angular velocity (rad/s, world frame).
    pub omega: Vector3<f64>,
    /// Acceleration of the centre of mass (m/s2).
    pub acceleration: Vector3<f64>,
    /// Angular acceleration (rad/s2).
    pub alpha: Vector3<f64>,
    /// Displacement along the path (m): along the direction for sliding and prescribed
    /// motion, the distance travelled by the centre of mass for free motion.
    pub displacement: f64,
    /// Speed along the direction (m/s; sliding and prescribed motion).
    pub speed: f64,
}

/// A rigid body: its constants, its state and its motion.
#[derive(Debug)]
pub struct Body {
    /// Name from the scene.
    pub name: String,
    /// Mass (kg; kg/m in 2D).
    pub mass: f64,
    /// Volume (m3; area in 2D).
    pub volume: f64,
    /// Inertia tensor about the centre of mass in the body frame (kg m2).
    pub inertia: Matrix3<f64>,
    /// The kinematic state.
    pub state: BodyState,
    /// Force of the fluid (and walls) on the body at the last force evaluation, with the
    /// implicit viscous reaction of the step when there is one (N; N/m in 2D).
    pub force: Vector3<f64>,
    /// Torque of the fluid about the centre of mass (N m).
    pub torque: Vector3<f64>,
    /// `force` and `torque` integrated over the steps since the last gauge sample, for the
    /// mean load that gauges.csv reports.
    pub loads: LoadRecord,
    /// Index of the body's first particle in the wall store.
    pub first: usize,
    /// A 2D body (rotation about the third axis only).
    pub planar: bool,
    /// Particle offsets from the centre of mass in the body frame (m): the shell's, then the
    /// keel's.
    pub local: Vec<Vector3<f64>>,
    /// Number of keel particles, the last of `local` (`shell::keel_points`): repulsion only.
    pub keel: usize,
    /// Unit direction of a sliding or prescribed motion (zero for free motion).
    pub direction: Vector3<f64>,
    /// Unit bed normal of that motion, pointing up (zero for free motion).
    pub normal: Vector3<f64>,
    /// The still water a sliding body lies in (`Body::lie_in_still_water`); None otherwise.
    pub still: Option<StillWater>,
    /// A sliding body's wetted base, for the bed's reaction on a body [`StillWater`] does not
    /// cover (`Body::lie_in_still_water`); None otherwise.
    pub base: Option<WettedBase>,
    /// How it moves.
    motion: Box<dyn Motion>,
}

/// The fluid's load on a body integrated over time: the impulse sum_n F^n dt_n and the
/// angular impulse sum_n tau^n dt_n over the steps since the record was last restarted,
/// with F^n and tau^n the force and torque at the end of step n ([`Body::force`], with the
/// implicit viscous reaction of the step when there is one) and dt_n its length.
///
/// Why a mean and not the force of one step: the SPH force on a body rings from step to
/// step (the acoustic waves of the weakly compressible fluid and the particles' passage over
/// the body's lattice), so a force read every gauge interval would alias that ringing. The
/// mean over the interval keeps what moves the body: for a free body
/// m (V(t1) - V(t0)) = mean F (t1 - t0) + m g (t1 - t0), to the half step by which the
/// kick-drift-kick's velocity lags the end-of-step force.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct LoadRecord {
    /// sum F dt (N s; N s/m in 2D).
    pub impulse: Vector3<f64>,
    /// sum tau dt (N m s).
    pub angular_impulse: Vector3<f64>,
    /// sum dt (s).
    pub time: f64,
}

impl LoadRecord {
    /// Adds one step of length `dt` (s) with the force and torque at its end.
    pub fn add(&mut self, force: &Vector3<f64>, torque: &Vector3<f64>, dt: f64) {
        self.impulse += force * dt;
        self.angular_impulse += torque * dt;
        self.time += dt;
    }

    /// The mean force and torque over the record, or `now` (the current force and torque)
    /// when it holds no time yet (the sample at the start of a run).
    pub fn mean(&self, now: (Vector3<f64>, Vector3<f64>)) -> (Vector3<f64>, Vector3<f64>) {
        if self.time > 0.0 {
            (self.impulse / self.time, self.angular_impulse / self.time)
        } else {
            now
        }
    }
}

/// The still water around a sliding body, for the hydrostatic part of its drive and of the
/// bed's reaction.
///
/// Why: the fluid's pressure on a body's particles is a kernel sum, and where the body lies on
/// the bed its thin rims meet the bed's particles in the same kernels. There the sum puts part
/// of the still water's push on the bed instead of the body: the Enet & Grilli slide at rest
/// took 0.0%, -3.8%, -24.8%, -16.5% and -6.8% of its buoyancy's share along the slope at
/// spacings of 0.03, 0.025, 0.0225, 0.02 and 0.015 m, so its drive (the weight less buoyancy
/// along the slope) was up to 18% too large, by how the lattice fell on its rims. Along the
/// bed the still water's force on a body whose base lies on the bed is exact and simple,
/// rho_w g V_below (z . t) with V_below the volume under the still-water level (the base's
/// normal has no part along t, so it adds nothing wetted or not): the body takes that in
/// place of the kernel sum's still-water part, and the kernel sum of what the pressure
/// departs from still water (`Body::accelerate_in_water`). For bodies that are not sliding
/// the kernel sum stays whole.
///
/// Across the bed the exact force is the same rho_w g V_below (z . n) with the base wetted: the
/// contact is lubricated, the water's pressure reaching under the body as it does under a
/// slide on a seabed (pore water; the effective normal stress of soil mechanics) and under
/// the laboratory's (which ran on wheels 4 mm above its slope; Enet & Grilli 2007). The
/// kernel sum has no water under the base, so it lacked the still water's push on the base
/// (rho_w g depth x base area), and the bed's reaction, which sets Coulomb friction, took it
/// as weight: with friction 0.042 the free Enet & Grilli d120 slide started at 0.53 m/s2, not
/// the 1.12 m/s2 that friction leaves of its ideal start of 1.33 with the buoyancy-reduced
/// weight (Watts 2005's normal force). With the base wetted it starts at 1.115 m/s2 at 0.03 m.
/// A 2D block on a 30 degree slope still takes 8% more friction than that (the test
/// `sliding_friction` says what was measured).
#[derive(Clone, Debug)]
pub struct StillWater {
    /// The still-water level (m, on the last axis).
    pub level: f64,
    /// rho_w |g| (Pa/m), gravity along -`vertical`.
    pub rho_g: f64,
    /// The vertical axis (the last).
    pub vertical: usize,
    /// Points that sample the body's volume, offsets from its centre (m), each standing for
    /// `cell` of it (m3; m2 in 2D).
    samples: Vec<Vector3<f64>>,
    cell: f64,
}

impl StillWater {
    /// The body's volume under the level with its centre at `centre` (translation only: a
    /// sliding body does not turn).
    pub fn volume_below(&self, centre: &Vector3<f64>) -> f64 {
        let v = self.vertical;
        self.cell
            * self
                .samples
                .iter()
                .filter(|p| centre[v] + p[v] < self.level)
                .count() as f64
    }
}

/// The face a sliding body lies on the bed with, wetted by the still water: its push across the
/// bed, p = rho_w g (level - z) on the part under the level. It is for the bed's reaction on a
/// body whose top is within the kernel's reach of the still-water level, which keeps its
/// kernel sum rather than take a [`StillWater`]: that sum has no water under the base either.
///
/// The face is sampled from the body's volume samples (spacing h = dp/2), a point per cell of
/// h x h on the bed where the body comes within a spacing of its lowest point (`wetted_base`).
#[derive(Clone, Debug)]
pub struct WettedBase {
    /// The still-water level (m, on the last axis).
    pub level: f64,
    /// rho_w |g| (Pa/m).
    pub rho_g: f64,
    /// The vertical axis (the last).
    pub vertical: usize,
    /// Unit bed normal, pointing up (the direction of the push).
    pub normal: Vector3<f64>,
    /// Points of the base, offsets from the body's centre (m), each standing for `area` of
    /// it (m2; m in 2D).
    points: Vec<Vector3<f64>>,
    area: f64,
}

impl WettedBase {
    /// The base's area (m2; m in 2D).
    pub fn area(&self) -> f64 {
        self.area * self.points.len() as f64
    }

    /// The still water's push on the base with the body's centre at `centre` (N; N/m in 2D).
    pub fn push(&self, centre: &Vector3<f64>) -> Vector3<f64> {
        let v = self.vertical;
        let p: f64 = self
            .points
            .iter()
            .map(|q| (self.level - centre[v] - q[v]).max(0.0))
            .sum();
        self.normal * (self.rho_g * self.area * p)
    }
}

impl Clone for Body {
    fn clone(&self) -> Self {
        Body {
            name: self.name.clone(),
            mass: self.mass,
            volume: self.volume,
            inertia: self.inertia,
            state: self.state.clone(),
            force: self.force,
            torque: self.torque,
            loads: self.loads.clone(),
            first: self.first,
            planar: self.planar,
            local: self.local.clone(),
            keel: self.keel,
            direction: self.direction,
            normal: self.normal,
            still: self.still.clone(),
            base: self.base.clone(),
            motion: self.motion.boxed(),
        }
    }
}

impl Body {
    /// Builds a body from its scene description: mass properties from the shape's exact
    /// moments, particles on the fluid's lattice (dp) within `depth` of the outside, and for
    /// sliding and prescribed motion a keel under them (`shell::keel_points`). Returns the
    /// body and its particles' initial positions (three components). `first` is the
    /// index its particles start at in the wall store; `up` is the vertical unit vector;
    /// `in_wall` tells a point inside a static wall, where alone the keel is kept (no fluid
    /// is placed there, so a keel point never sits on a fluid particle).
    ///
    /// A body that reaches outside `domain` (a slide cut by a symmetry wall) keeps only the
    /// particles inside it, and its mass properties are those of the part inside, summed on
    /// a lattice of dp/4 (the exact moments would count the part beyond the wall, which the
    /// fluid never touches).
    pub fn new(
        spec: &RigidBody,
        domain: &Aabb,
        dp: f64,
        depth: f64,
        first: usize,
        up: Vector3<f64>,
        in_wall: &dyn Fn(&[f64]) -> bool,
    ) -> (Body, Vec<Vector3<f64>>) {
        let sh = shell::place(spec, domain, dp, depth, up, in_wall);
        let centre = sh.centre;
        let body = Body {
            name: spec.name.clone(),
            mass: spec.density * sh.volume,
            volume: sh.volume,
            inertia: sh.inertia_per_density * spec.density,
            state: BodyState {
                start: centre,
                centre,
                velocity: Vector3::zeros(),
                rotation: Matrix3::identity(),
                omega: Vector3::zeros(),
                acceleration: Vector3::zeros(),
                alpha: Vector3::zeros(),
                displacement: 0.0,
                speed: 0.0,
            },
            force: Vector3::zeros(),
            torque: Vector3::zeros(),
            loads: LoadRecord::default(),
            first,
            planar: domain.min.len() == 2,
            local: sh.particles.iter().map(|x| x - centre).collect(),
            keel: sh.keel,
            still: None,
            base: None,
            direction: sh.direction,
            normal: sh.normal,
            motion: motions::for_scene(&spec.motion, sh.direction, sh.normal),
        };
        (body, sh.particles)
    }

    /// Lets a sliding body take the still water's part of its drive and of the bed's reaction
    /// exactly ([`StillWater`]): the water's surface at rest is at `level` (m), and rho_w |g| is
    /// `rho_g` (Pa/m), with gravity along the last axis. The body's volume is sampled on a
    /// lattice of dp/2 inside `domain` (the part the fluid touches), each sample standing for
    /// an equal share of its volume.
    ///
    /// Only a body that starts under the level by at least `support` (m, the kernel's) takes
    /// it: the exact force assumes water all round the body but its base, and a body at the
    /// surface runs partly dry: its top leaves the water behind as it moves off, and there the
    /// exact force still puts the still water's weight. Heinrich's block, whose top starts at
    /// the still-water line, reached the foot of its slope at 0.84 s with it, against 0.97 s
    /// without (the experiment's: about 1.0 s), moving horizontally at 0.87 m/s against
    /// 0.66 m/s (about 0.6). Such a body keeps the kernel sum and takes the still water's push
    /// on its base alone ([`WettedBase`]), for the bed's reaction. Other motions are left as
    /// they are.
    pub fn lie_in_still_water(
        &mut self,
        spec: &RigidBody,
        domain: &Aabb,
        (dp, support): (f64, f64),
        level: f64,
        rho_g: f64,
    ) {
        if !matches!(spec.motion, crate::scene::BodyMotion::Sliding { .. }) {
            return;
        }
        let dim = domain.min.len();
        let centre = self.state.start;
        let mut samples = Vec::new();
        crate::shapes::lattice_points(&spec.shape, dim, 0.5 * dp, |p| {
            if (0..dim).all(|d| p[d] >= domain.min[d] && p[d] <= domain.max[d]) {
                samples.push(Vector3::new(p[0], p[1], p[2]) - centre);
            }
        });
        if samples.is_empty() {
            return;
        }
        // The body's top to within a quarter spacing (the samples' half spacing).
        let top = samples
            .iter()
            .map(|p| centre[dim - 1] + p[dim - 1])
            .fold(f64::NEG_INFINITY, f64::max)
            + 0.25 * dp;
        if top > level - support {
            self.base = Some(wetted_base(
                &samples,
                (self.direction, self.normal),
                0.5 * dp,
                dim,
                (level, rho_g),
            ));
            return;
        }
        let cell = self.volume / samples.len() as f64;
        self.still = Some(StillWater {
            level,
            rho_g,
            vertical: dim - 1,
            samples,
            cell,
        });
    }

    /// Number of particles.
    pub fn len(&self) -> usize {
        self.local.len()
    }

    /// True when the body has no particles (a shape smaller than the lattice).
    pub fn is_empty(&self) -> bool {
        self.local.is_empty()
    }

    /// The body's thickness as its particles give it (m): the extent of its shell particles
    /// along its thinnest principal axis, plus the spacing `dp` that each particle stands for.
    /// The axis is the eigenvector with the least eigenvalue of the central second-moment
    /// tensor S = tr(I)/2 1 - I (the inertia I = tr(S) 1 - S), within the plane for a 2D body.
    /// The keel is left out. On the lattice this is the thickness to within a spacing: a box
    /// 5 spacings thick reads 5 dp exactly, a slab at an angle to the lattice 1 dp more or less.
    pub fn thickness(&self, dp: f64) -> f64 {
        let s = Matrix3::identity() * (0.5 * self.inertia.trace()) - self.inertia;
        let axis = if self.planar {
            let plane = nalgebra::Matrix2::new(s[(0, 0)], s[(0, 1)], s[(1, 0)], s[(1, 1)]);
            let e = plane.symmetric_eigen();
            let k = e.eigenvalues.imin();
            Vector3::new(e.eigenvectors[(0, k)], e.eigenvectors[(1, k)], 0.0)
        } else {
            let e = s.symmetric_eigen();
            e.eigenvectors.column(e.eigenvalues.imin()).into_owned()
        };
        let shell = &self.local[..self.len() - self.keel];
        let (lo, hi) = shell
            .iter()
            .map(|x| x.dot(&axis))
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), d| {
                (lo.min(d), hi.max(d))
            });
        if shell.is_empty() { 0.0 } else { hi - lo + dp }
    }

    /// A sliding body that reached its stop.
    pub fn stopped(&self) -> bool {
        self.motion.stopped()
    }

    /// What the body's motion carries between steps beyond [`BodyState`] (for a checkpoint).
    pub fn motion_memory(&self) -> Vec<f64> {
        self.motion.memory()
    }

    /// Restores what [`Body::motion_memory`] gave; false when `m` does not fit this motion.
    pub fn recall_motion(&mut self, m: &[f64]) -> bool {
        self.motion.recall(m)
    }

    /// Position, velocity and acceleration of particle `k` (world frame): the first verb of
    /// the coupling, placing the body's particles from its state.
    pub fn particle(&self, k: usize) -> (Vector3<f64>, Vector3<f64>, Vector3<f64>) {
        let s = &self.state;
        let r = s.rotation * self.local[k];
        let v = s.velocity + s.omega.cross(&r);
        let a = s.acceleration + s.alpha.cross(&r) + s.omega.cross(&s.omega.cross(&r));
        (s.centre + r, v, a)
    }

    /// [`Body::accelerate`] with the fluid's `force` split as [`StillWater`] says: along a
    /// sliding body's direction t and its bed normal n the kernel sum of the still-water
    /// pressure alone, `still_force`, is replaced by the exact rho_w g V_below z (with the base
    /// wetted). A sliding body near the surface adds the still water's push on its base
    /// ([`WettedBase`]) to `force`; any other body takes `force` as it is.
    pub fn accelerate_in_water(
        &mut self,
        force: Vector3<f64>,
        still_force: Vector3<f64>,
        torque: Vector3<f64>,
        gravity: Vector3<f64>,
        time: f64,
    ) {
        let force = match (&self.still, &self.base) {
            (Some(w), _) => {
                let up = Vector3::from_fn(|d, _| if d == w.vertical { 1.0 } else { 0.0 });
                let exact = up * (w.rho_g * w.volume_below(&self.state.centre));
                let (t, n) = (self.direction, self.normal);
                let gap = exact - still_force;
                force + t * t.dot(&gap) + n * n.dot(&gap)
            }
            (None, Some(b)) => force + b.push(&self.state.centre),
            _ => force,
        };
        self.accelerate(force, torque, gravity, time);
    }

    /// Takes the force and torque of the fluid at the current state and sets the body's
    /// accelerations under `gravity` (m/s2): the second verb of the coupling. For a sliding
    /// body the bed takes the normal part; friction opposes the motion (or holds the body
    /// while the drive is below it).
    pub fn accelerate(
        &mut self,
        force: Vector3<f64>,
        torque: Vector3<f64>,
        gravity: Vector3<f64>,
        time: f64,
    ) {
        self.force = force;
        self.torque = torque;
        let load = Load {
            force,
            torque,
            gravity,
        };
        let m = Inertia {
            mass: self.mass,
            tensor: &self.inertia,
            planar: self.planar,
        };
        self.motion.accelerate(&mut self.state, m, &load, time);
    }

    /// Takes a force and torque that acted over the whole step `dt` (the implicit viscous
    /// step's reaction) as an impulse on the velocities, and adds them to the reported force
    /// and torque. A sliding body takes the part along its direction; it does not start from
    /// rest unless its drive with this force passes friction, and a drag does not reverse it.
    /// A prescribed body's motion does not change.
    pub fn take_impulse(&mut self, force: Vector3<f64>, torque: Vector3<f64>, dt: f64) {
        self.force += force;
        self.torque += torque;
        let m = Inertia {
            mass: self.mass,
            tensor: &self.inertia,
            planar: self.planar,
        };
        self.motion
            .take_impulse(&mut self.state, m, (force, torque), dt);
    }

    /// Records the step of length `dt` (s) just ended in [`Body::loads`], with the force and
    /// torque the step left.
    pub fn record_load(&mut self, dt: f64) {
        self.loads.add(&self.force, &self.torque, dt);
    }

    /// The mean force and torque since the record was last restarted ([`LoadRecord::mean`]).
    pub fn mean_load(&self) -> (Vector3<f64>, Vector3<f64>) {
        self.loads.mean((self.force, self.torque))
    }

    /// Half kick: velocities advanced by `half` s with the current accelerations; a
    /// prescribed body takes its law's velocity at `time`.
    pub fn kick(&mut self, half: f64, time: f64) {
        self.motion.kick(&mut self.state, half, time);
    }

    /// Drift over `dt` to the time `t_new`: positions (and orientation) from the half-step
    /// velocities; a prescribed body moves to its law's position, with the mean velocity of
    /// the step; a sliding body stops at its stop.
    pub fn drift(&mut self, dt: f64, t_new: f64) {
        self.motion.drift(&mut self.state, dt, t_new);
    }
}

/// The [`WettedBase`] of a body sampled by `samples` (offsets from its centre, spacing `h`)
/// on a bed of unit direction `along` and unit normal `normal`.
///
/// The base is found column by column: the samples are binned by their place on the bed
/// (cells of h x h across it), and a cell whose lowest sample lies within 2h (a spacing) of
/// the body's lowest, along the normal, holds a piece h^(dim-1) of the base, at that sample.
/// Within h would miss cells: on a bed at an angle to the lattice a cell's lowest sample sits
/// anywhere from 0 to more than h above the base (a quarter of the 30 degree block's base was
/// lost). A slab of the samples would miscount a base that runs along a lattice diagonal: on
/// a 45 degree bed a slab of thickness h holds two planes of samples, not one.
fn wetted_base(
    samples: &[Vector3<f64>],
    (along, normal): (Vector3<f64>, Vector3<f64>),
    h: f64,
    dim: usize,
    (level, rho_g): (f64, f64),
) -> WettedBase {
    let across = normal.cross(&along);
    let mut columns: std::collections::HashMap<(i64, i64), Vector3<f64>> =
        std::collections::HashMap::new();
    for p in samples {
        let key = (
            (p.dot(&along) / h).floor() as i64,
            if dim == 3 {
                (p.dot(&across) / h).floor() as i64
            } else {
                0
            },
        );
        let low = columns.entry(key).or_insert(*p);
        if p.dot(&normal) < low.dot(&normal) {
            *low = *p;
        }
    }
    let lowest = columns
        .values()
        .map(|p| p.dot(&normal))
        .fold(f64::INFINITY, f64::min);
    let mut points: Vec<(i64, i64, Vector3<f64>)> = columns
        .into_iter()
        .filter(|(_, p)| p.dot(&normal) < lowest + 2.0 * h)
        .map(|((i, j), p)| (i, j, p))
        .collect();
    // A fixed order, so the push sums the same way in every run.
    points.sort_by_key(|&(i, j, _)| (i, j));
    WettedBase {
        level,
        rho_g,
        vertical: dim - 1,
        normal,
        points: points.into_iter().map(|(_, _, p)| p).collect(),
        area: h.powi(dim as i32 - 1),
    }
}

#[cfg(test)]
mod tests {
    use super::motions::law_state;
    use super::*;
    use crate::scene::{BodyMotion, PrescribedLaw};
    use crate::shapes::RegionShape;

    fn big(dim: usize) -> Aabb {
        Aabb::new(&vec![-10.0; dim], &vec![10.0; dim])
    }

    #[test]
    fn the_load_record_is_the_dt_weighted_mean() {
        let mut r = LoadRecord::default();
        let now = (Vector3::new(9.0, 9.0, 9.0), Vector3::new(1.0, 1.0, 1.0));
        // Empty: the current load (the sample at a run's start).
        assert_eq!(r.mean(now), now);
        r.add(
            &Vector3::new(1.0, 0.0, -2.0),
            &Vector3::new(0.0, 0.0, 3.0),
            0.25,
        );
        r.add(
            &Vector3::new(5.0, 4.0, 2.0),
            &Vector3::new(0.0, 0.0, -1.0),
            0.75,
        );
        let (f, t) = r.mean(now);
        assert!((f - Vector3::new(4.0, 3.0, 1.0)).norm() < 1e-12, "{f}");
        assert!((t - Vector3::new(0.0, 0.0, 0.0)).norm() < 1e-12, "{t}");
        assert!((r.time - 1.0).abs() < 1e-15);
    }

    #[test]
    fn a_body_cut_by_the_domain_keeps_the_inside_half() {
        let ball = RegionShape::Ellipsoid {
            centre: [0.5, 0.0, 0.5],
            semi_axes: [0.1; 3],
        };
        let domain = Aabb::new(&[0.0; 3], &[1.0; 3]);
        let (b, parts) = Body::new(
            &spec(ball.clone(), BodyMotion::Free),
            &domain,
            0.02,
            0.06,
            0,
            Vector3::z(),
            &|_| true,
        );
        let half = 2.0 / 3.0 * std::f64::consts::PI * 1e-3;
        assert!((b.volume - half).abs() < 0.02 * half, "{}", b.volume);
        // Centroid of a half ball 3r/8 from the cut.
        assert!(
            (b.state.start.y - 0.0375).abs() < 2e-3,
            "{}",
            b.state.start.y
        );
        assert!(parts.iter().all(|p| p.y >= 0.0));
    }

    fn spec(shape: RegionShape, motion: BodyMotion) -> RigidBody {
        RigidBody {
            name: "b".into(),
            density: 2000.0,
            shape,
            motion,
        }
    }

    #[test]
    fn mass_properties_of_a_triangle_and_a_sphere() {
        // Right triangle with legs 0.5: area 0.125, centroid at the mean of the vertices,
        // polar moment about the centroid (a^2 + b^2 + c^2) A / 36 = 0.0026042 per density.
        let tri = RegionShape::Polygon(vec![[0.0, 1.0], [0.5, 1.0], [0.5, 0.5]]);
        let (b, parts) = Body::new(
            &spec(tri, BodyMotion::Free),
            &big(2),
            0.01,
            0.03,
            0,
            Vector3::new(0.0, 1.0, 0.0),
            &|_| true,
        );
        assert!((b.volume - 0.125).abs() < 1e-12, "{}", b.volume);
        assert!((b.state.start - Vector3::new(1.0 / 3.0, 5.0 / 6.0, 0.0)).norm() < 1e-12);
        let polar = (0.25 + 0.25 + 0.5) * 0.125 / 36.0 * 2000.0;
        assert!(
            (b.inertia[(2, 2)] - polar).abs() < 1e-9 * polar,
            "{}",
            b.inertia[(2, 2)]
        );
        // A shell: fewer particles than lattice points, none farther than 3 dp inside.
        assert!(parts.len() < 1250 && parts.len() > 300, "{}", parts.len());
        // Sphere of radius 0.1: volume 4/3 pi r^3, I = 2/5 m r^2 on every axis.
        let ball = RegionShape::Ellipsoid {
            centre: [0.5, 0.5, 0.5],
            semi_axes: [0.1; 3],
        };
        let (s, _) = Body::new(
            &spec(ball, BodyMotion::Free),
            &big(3),
            0.01,
            0.03,
            0,
            Vector3::new(0.0, 0.0, 1.0),
            &|_| true,
        );
        let v = 4.0 / 3.0 * std::f64::consts::PI * 1e-3;
        assert!((s.volume - v).abs() < 1e-12, "{}", s.volume);
        let i = 0.4 * s.mass * 0.01;
        for d in 0..3 {
            assert!((s.inertia[(d, d)] - i).abs() < 1e-9 * i);
        }
        assert!(s.inertia[(0, 1)].abs() < 1e-12 * i);
    }

    /// The Heinrich-like triangle sliding down a 45 degree bed with friction `mu`.
    fn slide(mu: f64, stop_after: Option<f64>) -> Body {
        let motion = BodyMotion::Sliding {
            direction: vec![1.0, -1.0],
            friction: mu,
            stop_after,
        };
        let tri = RegionShape::Polygon(vec![[0.0, 1.0], [0.5, 1.0], [0.5, 0.5]]);
        Body::new(
            &spec(tri, motion),
            &big(2),
            0.02,
            0.06,
            0,
            Vector3::y(),
            &|_| true,
        )
        .0
    }

    #[test]
    fn sliding_body_accelerates_down_its_direction_and_stops() {
        let g = Vector3::new(0.0, -9.81, 0.0);
        let mut b = slide(0.0, Some(0.1));
        b.accelerate(Vector3::zeros(), Vector3::zeros(), g, 0.0);
        let a = 9.81 / 2f64.sqrt();
        assert!((b.state.acceleration.norm() - a).abs() < 1e-9);
        // Friction 0.5 with no fluid force: a = g (sin - mu cos).
        let mut rough = slide(0.5, Some(0.1));
        rough.accelerate(Vector3::zeros(), Vector3::zeros(), g, 0.0);
        assert!((rough.state.acceleration.norm() - 0.5 * a).abs() < 1e-9);
        // Friction above the slope's tangent holds it.
        let mut held = slide(1.5, Some(0.1));
        held.accelerate(Vector3::zeros(), Vector3::zeros(), g, 0.0);
        held.kick(0.01, 0.0);
        assert_eq!(held.state.speed, 0.0);
        let dt = 1e-3;
        let mut t = 0.0;
        b.accelerate(Vector3::zeros(), Vector3::zeros(), g, t);
        while t < 1.0 {
            b.kick(0.5 * dt, t);
            b.drift(dt, t + dt);
            t += dt;
            b.accelerate(Vector3::zeros(), Vector3::zeros(), g, t);
            b.kick(0.5 * dt, t);
        }
        assert!(b.stopped() && (b.state.displacement - 0.1).abs() < 1e-12 && b.state.speed == 0.0);
    }

    #[test]
    fn a_sliding_body_takes_an_impulse_within_its_friction_law() {
        let mut b = slide(1.5, None);
        let g = Vector3::new(0.0, -9.81, 0.0);
        let t = Vector3::new(1.0, -1.0, 0.0) / 2f64.sqrt();
        // Held by friction: drive g sin 45, friction 1.5 g cos 45 (per unit mass).
        b.accelerate(Vector3::zeros(), Vector3::zeros(), g, 0.0);
        let margin = 0.5 * 9.81 / 2f64.sqrt();
        // A push below the friction margin does not start it.
        b.take_impulse(t * (0.5 * margin * b.mass), Vector3::zeros(), 0.01);
        assert_eq!(b.state.speed, 0.0);
        // A push past it does, by force dt / mass.
        b.take_impulse(t * (2.0 * margin * b.mass), Vector3::zeros(), 0.01);
        assert!(
            (b.state.speed - 2.0 * margin * 0.01).abs() < 1e-12,
            "{}",
            b.state.speed
        );
        // A drag larger than the body's momentum brings it to rest, not backwards; the
        // reported force sums the three.
        b.take_impulse(t * (-10.0 * margin * b.mass), Vector3::zeros(), 0.01);
        assert_eq!(b.state.speed, 0.0);
        assert!((b.force - t * (-7.5 * margin * b.mass)).norm() < 1e-9 * b.mass);
    }

    #[test]
    fn a_slide_has_a_keel_one_layer_under_its_base_and_only_inside_the_bed() {
        // The Heinrich block on its 45 degree slope: the bed is the line x + y = 1 below it.
        let dir = vec![1.0, -1.0];
        let motion = BodyMotion::Sliding {
            direction: dir,
            friction: 0.0,
            stop_after: None,
        };
        let tri = RegionShape::Polygon(vec![[0.0, 1.0], [0.5, 1.0], [0.5, 0.5]]);
        let dp = 0.02;
        let in_bed = |p: &[f64]| p[0] + p[1] < 1.0;
        let (b, parts) = Body::new(
            &spec(tri.clone(), motion.clone()),
            &big(2),
            dp,
            0.06,
            0,
            Vector3::y(),
            &in_bed,
        );
        // The hypotenuse runs along a lattice diagonal, 25 points x + y = 0.98 lie 0.014 m
        // under it (the next diagonal, 0.028 m, is beyond one spacing).
        assert!(b.keel > 20 && b.keel <= 25, "{}", b.keel);
        let normal = Vector3::new(1.0, 1.0, 0.0) / 2f64.sqrt();
        let keel = &parts[parts.len() - b.keel..];
        for p in keel {
            assert!(!tri.contains(&[p.x, p.y]) && in_bed(&[p.x, p.y]));
            // Within one spacing under the base, and not beside it.
            let below = (1.0 - p.x - p.y) / 2f64.sqrt();
            assert!(below > 0.0 && below <= dp + 1e-12, "{below}");
            let q = p + normal * below;
            assert!((0.0..=0.5).contains(&q.x), "{q}");
        }
        // Above a bed, or in free motion, there is none.
        let (b, _) = Body::new(
            &spec(tri.clone(), motion),
            &big(2),
            dp,
            0.06,
            0,
            Vector3::y(),
            &|_| false,
        );
        assert_eq!(b.keel, 0);
        let (b, _) = Body::new(
            &spec(tri, BodyMotion::Free),
            &big(2),
            dp,
            0.06,
            0,
            Vector3::y(),
            &in_bed,
        );
        assert_eq!(b.keel, 0);
    }

    #[test]
    fn a_submerged_slide_takes_the_still_waters_drive_exactly() {
        // The Heinrich block's triangle (area 0.125 m2) on its 45 degree slope, 0.2 m under
        // the still water (level 1.2 m), density 2000 kg/m3.
        let mut b = triangle_in_water(0.0, 1.2);
        let w = b
            .still
            .as_ref()
            .expect("submerged by more than the support");
        assert!((w.volume_below(&b.state.centre) - b.volume).abs() < 1e-12);
        // Lifted by 0.45 m the triangle spans y = 0.95-1.45 m, its wide edge on top: under the
        // level lies the corner at its apex, half its height, so a quarter of its area.
        let c = b.state.centre;
        let lifted = Vector3::new(c.x, c.y + 0.45, 0.0);
        let below = w.volume_below(&lifted);
        assert!(
            (below / b.volume - 0.25).abs() < 0.02,
            "{}",
            below / b.volume
        );
        // Whatever the kernel sum gave for still water alone, the drive along the slope is the
        // exact one: (m g + rho_w g V z) . t / m, t = (1, -1) / sqrt 2.
        let g = Vector3::new(0.0, -9.81, 0.0);
        let still_sum = Vector3::new(-400.0, 900.0, 0.0);
        b.accelerate_in_water(still_sum, still_sum, Vector3::zeros(), g, 0.0);
        let t = Vector3::new(1.0, -1.0, 0.0) / 2f64.sqrt();
        let exact = (g * b.mass + Vector3::y() * WATER_RHO_G * b.volume).dot(&t) / b.mass;
        assert!((b.state.acceleration.dot(&t) - exact).abs() < 1e-9);
        // A body whose top is within the support of the level keeps the kernel sum.
        assert!(triangle_in_water(0.0, 1.05).still.is_none());
    }

    /// rho_w |g| of the unit tests' water (Pa/m).
    const WATER_RHO_G: f64 = 1000.0 * 9.81;

    /// The Heinrich block's triangle sliding down its 45 degree bed with friction `mu`, laid in
    /// still water of level `level` (m), at a spacing of 0.02 m (kernel support 0.06 m).
    fn triangle_in_water(mu: f64, level: f64) -> Body {
        let motion = BodyMotion::Sliding {
            direction: vec![1.0, -1.0],
            friction: mu,
            stop_after: None,
        };
        let tri = RegionShape::Polygon(vec![[0.0, 1.0], [0.5, 1.0], [0.5, 0.5]]);
        let sp = spec(tri, motion);
        let (mut b, _) = Body::new(&sp, &big(2), 0.02, 0.06, 0, Vector3::y(), &|_| false);
        b.lie_in_still_water(&sp, &big(2), (0.02, 0.06), level, WATER_RHO_G);
        b
    }

    #[test]
    fn a_submerged_slides_friction_takes_its_buoyancy_reduced_weight() {
        // The Heinrich block 0.2 m under the still water, friction 0.5 on its 45 degree bed:
        // whatever the kernel sum gave for still water alone (it has no water under the base),
        // the bed's reaction is the weight less buoyancy across the bed, so the drive and the
        // friction both scale with (m - rho_w V) and a = (1 - rho_w / rho) g (sin - mu cos).
        let mut b = triangle_in_water(0.5, 1.2);
        assert!(b.still.is_some() && b.base.is_none());
        let g = Vector3::new(0.0, -9.81, 0.0);
        let still_sum = Vector3::new(-400.0, 900.0, 0.0);
        b.accelerate_in_water(still_sum, still_sum, Vector3::zeros(), g, 0.0);
        let s45 = 0.5f64.sqrt();
        let expected = 0.5 * 9.81 * (s45 - 0.5 * s45);
        let t = Vector3::new(1.0, -1.0, 0.0) * s45;
        let a = b.state.acceleration.dot(&t);
        assert!((a - expected).abs() < 1e-9, "{a} against {expected}");
    }

    #[test]
    fn a_slide_at_the_surface_takes_the_still_waters_push_on_its_base() {
        // The Heinrich block with its top 0.05 m under the level (within the support): its
        // base is the hypotenuse, 0.7071 m from (0, 1) to (0.5, 0.5), 0.05 to 0.55 m deep, so
        // the push across the bed is rho_w g 0.3 m x 0.7071 m = 2081 N/m.
        let dp = 0.02;
        let b = triangle_in_water(0.0, 1.05);
        let base = b
            .base
            .as_ref()
            .expect("a body near the surface has a wetted base");
        assert!(b.still.is_none());
        let length = 0.5 * 2f64.sqrt();
        // The face to within a sample (dp/2) at either end.
        assert!(
            (base.area() - length).abs() < 0.5 * dp,
            "{} against {length}",
            base.area()
        );
        let push = base.push(&b.state.centre);
        let n = Vector3::new(1.0, 1.0, 0.0) * 0.5f64.sqrt();
        let expected = WATER_RHO_G * 0.3 * length;
        assert!((push - n * expected).norm() < 0.02 * expected, "{push}");
        // Lifted out of the water, it has no push.
        let dry = b.state.centre + Vector3::new(0.0, 1.0, 0.0);
        assert_eq!(base.push(&dry), Vector3::zeros());
    }

    #[test]
    fn prescribed_series_interpolates_and_free_body_falls_and_spins() {
        let law = PrescribedLaw::Series {
            time: vec![0.0, 1.0, 2.0],
            displacement: vec![0.0, 0.5, 0.5],
        };
        assert_eq!(law_state(&law, 0.5), (0.25, 0.5, 0.0));
        assert_eq!(law_state(&law, 3.0), (0.5, 0.0, 0.0));
        let disc = RegionShape::Circle {
            centre: [0.0, 0.0],
            radius: 0.1,
        };
        let (mut b, _) = Body::new(
            &spec(disc, BodyMotion::Free),
            &big(2),
            0.01,
            0.03,
            0,
            Vector3::y(),
            &|_| true,
        );
        let g = Vector3::new(0.0, -9.81, 0.0);
        let torque = Vector3::new(0.0, 0.0, 1.0);
        let dt = 1e-3;
        b.accelerate(Vector3::zeros(), torque, g, 0.0);
        for k in 0..100 {
            b.kick(0.5 * dt, k as f64 * dt);
            b.drift(dt, (k + 1) as f64 * dt);
            b.accelerate(Vector3::zeros(), torque, g, (k + 1) as f64 * dt);
            b.kick(0.5 * dt, (k + 1) as f64 * dt);
        }
        // Free fall: 0.5 g t^2 at t = 0.1 s (exact for constant acceleration).
        assert!((b.state.start.y - b.state.centre.y - 0.5 * 9.81 * 0.01).abs() < 1e-9);
        // Constant torque: omega = tau t / I.
        let izz = b.inertia[(2, 2)];
        assert!((b.state.omega.z - 0.1 / izz).abs() < 1e-9 * (0.1 / izz));
        let (p, v, _) = b.particle(0);
        let r = p - b.state.centre;
        assert!((v - b.state.velocity - b.state.omega.cross(&r)).norm() < 1e-12);
    }
}
