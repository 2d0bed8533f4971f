//! Rigid bodies made of particles, and their motion.
//!
//! A body's particles are lattice points of its shape within the kernel's reach of the
//! outside (a shell; the inside carries no particles). They act on the fluid as moving
//! dummy-wall particles (Adami, Hu & Adams 2012, with the wall acceleration in the pressure
//! extrapolation), and the fluid's force on each particle is the reaction of the fluid-wall
//! pair terms (`physics::body_force`). Mass, centre of mass and inertia come from the shape's
//! exact moments (not from the particles, which only fill a shell).
//!
//! Body state is kept in f64 whatever the fluid's precision, in three components (a 2D scene
//! (x, z) is embedded as (x, z, 0), so a 2D rotation is a rotation about the third axis), and
//! is advanced by the same kick-drift-kick as the fluid:
//!   V^{n+1/2} = V^n + dt/2 A^n,  X^{n+1} = X^n + dt V^{n+1/2},  V^{n+1} = V^{n+1/2} + dt/2 A^{n+1}
//! with A from Newton's law for translation and Euler's equations
//! I alpha = tau - omega x (I omega) for rotation (world frame, I = R I_body R^T).

use crate::geometry::for_lattice_in;
use crate::motion::SlideLaw;
use crate::scene::{Aabb, BodyMotion, PrescribedLaw, RegionShape, RigidBody};
use nalgebra::{Matrix3, Rotation3, Vector3};

/// A rigid body's constants and state (f64, three components).
#[derive(Clone, Debug)]
pub struct Body {
    /// Name from the scene.
    pub name: String,
    /// How it moves.
    pub motion: BodyMotion,
    /// Mass (kg; kg/m in 2D).
    pub mass: f64,
    /// Volume (m3; area in 2D).
    pub volume: f64,
    /// Inertia tensor about the centre of mass in the body frame (kg m2).
    pub inertia: Matrix3<f64>,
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
    /// A sliding body that reached its stop.
    pub stopped: bool,
    /// Force of the fluid (and walls) on the body at the last force evaluation (N; N/m in 2D).
    pub force: Vector3<f64>,
    /// Torque of the fluid about the centre of mass (N m).
    pub torque: Vector3<f64>,
    /// Index of the body's first particle in the wall store.
    pub first: usize,
    /// A 2D body (rotation about the third axis only).
    pub planar: bool,
    /// Particle offsets from the centre of mass in the body frame (m): the shell's, then the
    /// keel's.
    pub local: Vec<Vector3<f64>>,
    /// Number of keel particles, the last of `local` (`keel_points`): repulsion only.
    pub keel: usize,
    /// Unit direction of a sliding or prescribed motion.
    direction: Vector3<f64>,
    /// Unit bed normal of a sliding motion.
    normal: Vector3<f64>,
    /// Sliding: drive along the direction and friction deceleration (m/s2) of the last forces.
    drive: f64,
    friction: f64,
}

/// Embeds a point of a `dim`-dimensional scene in three components.
pub fn embed(p: &[f64]) -> Vector3<f64> {
    Vector3::new(
        p.first().copied().unwrap_or(0.0),
        p.get(1).copied().unwrap_or(0.0),
        p.get(2).copied().unwrap_or(0.0),
    )
}

fn unit(v: &[f64]) -> Vector3<f64> {
    let e = embed(v);
    let n = e.norm();
    if n > 0.0 { e / n } else { e }
}

/// Calls `f` with the lattice points (i + 1/2) s of the box `b` (three components; the walk
/// is the fluid placement's).
fn lattice_walk(b: &Aabb, s: f64, mut f: impl FnMut([f64; 3])) {
    let dim = b.min.len();
    let mut visit = |idx: &[i64]| {
        let mut p = [0.0; 3];
        for (d, i) in idx.iter().enumerate() {
            p[d] = (*i as f64 + 0.5) * s;
        }
        f(p);
    };
    if dim == 2 {
        for_lattice_in::<2>(&b.min, &b.max, s, |idx| visit(&idx));
    } else {
        for_lattice_in::<3>(&b.min, &b.max, s, |idx| visit(&idx));
    }
}

/// The bounding box of `shape` (the shape's own, not cut by a domain).
fn shape_bounds(shape: &RegionShape, dim: usize) -> Aabb {
    shape.bounds(&Aabb::new(&vec![-1e30; dim], &vec![1e30; dim]))
}

/// Calls `f` with the lattice points (i + 1/2) s of `shape`'s bounding box that lie inside it
/// (three components).
fn lattice_points(shape: &RegionShape, dim: usize, s: f64, mut f: impl FnMut(&[f64; 3])) {
    lattice_walk(&shape_bounds(shape, dim), s, |p| {
        if shape.contains(&p[..dim]) {
            f(&p);
        }
    });
}

/// The keel of a body that moves along a bed: the lattice points (spacing `dp`) outside
/// `shape` from which the shape lies within one spacing along the bed normal `normal`, i.e.
/// one layer of points under the body's base and rim (three components).
///
/// Why: the body's particles and the fluid's both sit on one axis-aligned lattice, so on a
/// sloping bed the body's lowest particles are 0 to 1 spacing above the bed plane, and so are
/// the fluid particles on the bed in its path. Where a body particle is the higher, it
/// presses the fluid particle into the bed or through a face of the body's own lattice
/// (0.71 dp from four particles, where the backstop of range 0.75 dp barely acts), and the
/// fine Enet & Grilli run blew up on such particles at 0.34 s. The keel's particles lie under
/// every fluid particle in the path and lift it instead. They act by the repulsive backstop
/// only (the builder gives them no mass or volume), so the bed is not counted twice in the
/// pressure, viscous and continuity sums.
fn keel_points(shape: &RegionShape, dim: usize, dp: f64, normal: &Vector3<f64>) -> Vec<[f64; 3]> {
    let mut b = shape_bounds(shape, dim);
    for d in 0..dim {
        b.min[d] -= dp;
        b.max[d] += dp;
    }
    let mut keel = Vec::new();
    lattice_walk(&b, dp, |p| {
        if shape.contains(&p[..dim]) {
            return;
        }
        // The shape within one spacing along the normal, tested at quarter spacings so a
        // rim thinner than a spacing is found too.
        let under = (1..=4).any(|k| {
            let s = 0.25 * k as f64 * dp;
            let q: Vec<f64> = (0..dim).map(|d| p[d] + s * normal[d]).collect();
            shape.contains(&q)
        });
        if under {
            keel.push(p);
        }
    });
    keel
}

/// Upper bound of the number of particle-lattice points of a shape (for size checks before
/// any allocation): its bounding box's volume over dp^dim.
pub fn lattice_estimate(shape: &RegionShape, dim: usize, dp: f64) -> f64 {
    let b = shape_bounds(shape, dim);
    // Two more layers per axis: the keel reaches one spacing beyond the shape.
    (0..dim).map(|d| (b.len(d) / dp).max(0.0) + 3.0).product()
}

/// Polygon moments about the origin: area A (signed by orientation made positive), first
/// moments (int x, int y) and second moments (int x^2, int y^2, int x y), by the shoelace
/// (Green's theorem) formulas over the edges.
fn polygon_moments(poly: &[[f64; 2]]) -> (f64, [f64; 2], [f64; 3]) {
    let (mut a, mut mx, mut my, mut xx, mut yy, mut xy) = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
    for k in 0..poly.len() {
        let [x0, y0] = poly[k];
        let [x1, y1] = poly[(k + 1) % poly.len()];
        let cr = x0 * y1 - x1 * y0;
        a += cr / 2.0;
        mx += cr * (x0 + x1) / 6.0;
        my += cr * (y0 + y1) / 6.0;
        xx += cr * (x0 * x0 + x0 * x1 + x1 * x1) / 12.0;
        yy += cr * (y0 * y0 + y0 * y1 + y1 * y1) / 12.0;
        xy += cr * (x0 * y1 + 2.0 * x0 * y0 + 2.0 * x1 * y1 + x1 * y0) / 24.0;
    }
    let s = if a < 0.0 { -1.0 } else { 1.0 };
    (a * s, [mx * s, my * s], [xx * s, yy * s, xy * s])
}

/// Volume, centroid and central second moments of the part of a shape for which `keep`
/// holds, summed on a lattice of spacing `s`.
fn clipped_moments(
    shape: &RegionShape,
    dim: usize,
    s: f64,
    keep: &dyn Fn(&[f64]) -> bool,
) -> (f64, Vector3<f64>, Matrix3<f64>) {
    let cell = s.powi(dim as i32);
    let (mut n, mut sum, mut second) = (0usize, Vector3::zeros(), Matrix3::zeros());
    lattice_points(shape, dim, s, |p| {
        if keep(&p[..dim]) {
            let x = Vector3::new(p[0], p[1], p[2]);
            n += 1;
            sum += x;
            second += x * x.transpose();
        }
    });
    if n == 0 {
        return (0.0, Vector3::zeros(), Matrix3::zeros());
    }
    let c = sum / n as f64;
    let sm = (second / n as f64 - c * c.transpose()) * (n as f64 * cell);
    (n as f64 * cell, c, sm)
}

/// Exact volume (area in 2D), centroid and central second-moment tensor
/// S = int (x - c)(x - c)^T dV of a shape (three components; a 2D shape lies in z = 0).
/// The inertia tensor per unit density is tr(S) 1 - S.
pub fn shape_moments(shape: &RegionShape) -> (f64, Vector3<f64>, Matrix3<f64>) {
    match shape {
        RegionShape::Box(b) => {
            let l: Vec<f64> = (0..b.min.len()).map(|d| b.len(d)).collect();
            let v: f64 = l.iter().product();
            let c = embed(
                &(0..l.len())
                    .map(|d| 0.5 * (b.min[d] + b.max[d]))
                    .collect::<Vec<_>>(),
            );
            let mut sm = Matrix3::zeros();
            for (d, len) in l.iter().enumerate() {
                sm[(d, d)] = v * len * len / 12.0;
            }
            (v, c, sm)
        }
        RegionShape::Polygon(p) => {
            let (a, m, q) = polygon_moments(p);
            let (cx, cy) = (m[0] / a, m[1] / a);
            let mut sm = Matrix3::zeros();
            sm[(0, 0)] = q[0] - a * cx * cx;
            sm[(1, 1)] = q[1] - a * cy * cy;
            sm[(0, 1)] = q[2] - a * cx * cy;
            sm[(1, 0)] = sm[(0, 1)];
            (a, Vector3::new(cx, cy, 0.0), sm)
        }
        RegionShape::Circle { centre, radius } => {
            let a = std::f64::consts::PI * radius * radius;
            let mut sm = Matrix3::zeros();
            sm[(0, 0)] = a * radius * radius / 4.0;
            sm[(1, 1)] = sm[(0, 0)];
            (a, Vector3::new(centre[0], centre[1], 0.0), sm)
        }
        RegionShape::Ellipsoid { centre, semi_axes } => {
            let v = 4.0 / 3.0 * std::f64::consts::PI * semi_axes.iter().product::<f64>();
            let sm =
                Matrix3::from_diagonal(&Vector3::from_fn(|d, _| v * semi_axes[d].powi(2) / 5.0));
            (v, embed(centre), sm)
        }
        RegionShape::HalfEllipsoid {
            centre,
            semi_axes,
            pitch,
        } => {
            let [a, b, c] = *semi_axes;
            let v = 2.0 / 3.0 * std::f64::consts::PI * a * b * c;
            // Local frame: centroid 3c/8 above the base; second moments of the half are half
            // the whole ellipsoid's, the z one then shifted to the centroid.
            let zc = 3.0 * c / 8.0;
            let local = Matrix3::from_diagonal(&Vector3::new(
                v * a * a / 5.0,
                v * b * b / 5.0,
                v * c * c / 5.0 - v * zc * zc,
            ));
            let q = pitched_rotation(*pitch);
            let centroid = embed(centre) + q.column(2) * zc;
            (v, centroid, q * local * q.transpose())
        }
        RegionShape::SechMound {
            centre,
            size,
            cutoff,
            pitch,
        } => {
            let (v, local_c, local) = sech_mound_moments(*size, *cutoff);
            let q = pitched_rotation(*pitch);
            (v, embed(centre) + q * local_c, q * local * q.transpose())
        }
        RegionShape::ExtrudedPolygon { polygon, y } => {
            let (a, m, q) = polygon_moments(polygon);
            let len = y[1] - y[0];
            let (cx, cz) = (m[0] / a, m[1] / a);
            let v = a * len;
            let mut sm = Matrix3::zeros();
            sm[(0, 0)] = (q[0] - a * cx * cx) * len;
            sm[(2, 2)] = (q[1] - a * cz * cz) * len;
            sm[(0, 2)] = (q[2] - a * cx * cz) * len;
            sm[(2, 0)] = sm[(0, 2)];
            sm[(1, 1)] = v * len * len / 12.0;
            (v, Vector3::new(cx, 0.5 * (y[0] + y[1]), cz), sm)
        }
        RegionShape::BelowLevel(_) => (0.0, Vector3::zeros(), Matrix3::zeros()),
    }
}

/// Rotation from the local frame of a pitched shape (`scene::pitched_axes`) to the world.
fn pitched_rotation(pitch: f64) -> Matrix3<f64> {
    let [ex, ez] = crate::scene::pitched_axes(pitch);
    Matrix3::from_columns(&[
        Vector3::new(ex[0], ex[1], ex[2]),
        Vector3::y(),
        Vector3::new(ez[0], ez[1], ez[2]),
    ])
}

/// Volume, centroid and central second moments of an unpitched [`RegionShape::SechMound`]
/// in its local frame (base centre at the origin). The height h(x, y) has no closed-form
/// moments, so the column integrals (int h, int x h, int h^2 / 2, int x^2 h, int h^3 / 3, ...)
/// are summed by the midpoint rule on a 600 x 600 grid over the footprint b x w: the kink
/// of h at the footprint's edge keeps the relative error near 1e-5.
fn sech_mound_moments(size: [f64; 3], cutoff: f64) -> (f64, Vector3<f64>, Matrix3<f64>) {
    const N: usize = 600;
    let (b, w) = (size[0], size[1]);
    let (hx, hy) = (b / N as f64, w / N as f64);
    let cell = hx * hy;
    let (mut v, mut first, mut second) = (0.0, Vector3::zeros(), Matrix3::zeros());
    for i in 0..N {
        let x = -0.5 * b + (i as f64 + 0.5) * hx;
        for j in 0..N {
            let y = -0.5 * w + (j as f64 + 0.5) * hy;
            let h = crate::scene::sech_mound_height(size, cutoff, x, y);
            if h <= 0.0 {
                continue;
            }
            // Column integrals over 0 <= z <= h of 1, z and z^2.
            let (z0, z1, z2) = (h, 0.5 * h * h, h * h * h / 3.0);
            v += z0 * cell;
            first += Vector3::new(x * z0, y * z0, z1) * cell;
            second += Matrix3::new(
                x * x * z0,
                x * y * z0,
                x * z1,
                x * y * z0,
                y * y * z0,
                y * z1,
                x * z1,
                y * z1,
                z2,
            ) * cell;
        }
    }
    let c = first / v;
    (v, c, second - c * c.transpose() * v)
}

impl Body {
    /// Builds a body from its scene description: mass properties from the shape's exact
    /// moments, particles on the fluid's lattice (dp) within `depth` of the outside, and for
    /// sliding and prescribed motion a keel under them (`keel_points`). Returns the body and
    /// its particles' initial positions (three components). `first` is the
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
        let dim = domain.min.len();
        let inside_domain =
            |p: &[f64]| (0..dim).all(|d| p[d] >= domain.min[d] && p[d] <= domain.max[d]);
        let bounds = shape_bounds(&spec.shape, dim);
        let clipped =
            (0..dim).any(|d| bounds.min[d] < domain.min[d] || bounds.max[d] > domain.max[d]) && {
                // Only a shape that really has lattice points outside is clipped.
                let mut out = false;
                lattice_points(&spec.shape, dim, 0.25 * dp, |p| {
                    out |= !inside_domain(&p[..dim])
                });
                out
            };
        let (volume, centre, second) = if clipped {
            clipped_moments(&spec.shape, dim, 0.25 * dp, &inside_domain)
        } else {
            shape_moments(&spec.shape)
        };
        let inertia_per_density = Matrix3::identity() * second.trace() - second;
        let mut inside = std::collections::HashSet::new();
        let mut points = Vec::new();
        lattice_points(&spec.shape, dim, dp, |p| {
            let key: Vec<i64> = (0..dim).map(|d| (p[d] / dp - 0.5).round() as i64).collect();
            inside.insert(key.clone());
            points.push((key, Vector3::new(p[0], p[1], p[2])));
        });
        // Keep the points that have a point outside the shape within `depth`.
        let reach = (depth / dp).ceil() as i64;
        let offsets: Vec<Vec<i64>> = {
            let mut v = Vec::new();
            let side = (2 * reach + 1) as usize;
            for k in 0..side.pow(dim as u32) {
                let mut o = Vec::with_capacity(dim);
                let mut r = k;
                for _ in 0..dim {
                    o.push((r % side) as i64 - reach);
                    r /= side;
                }
                let len2: i64 = o.iter().map(|x| x * x).sum();
                if len2 > 0 && (len2 as f64).sqrt() * dp <= depth + 1e-9 * dp {
                    v.push(o);
                }
            }
            v
        };
        let (direction, normal) = match &spec.motion {
            BodyMotion::Sliding { direction, .. } | BodyMotion::Prescribed { direction, .. } => {
                let t = unit(direction);
                let n = up - t * up.dot(&t);
                let n = if n.norm() > 1e-12 {
                    n.normalize()
                } else {
                    Vector3::zeros()
                };
                (t, n)
            }
            BodyMotion::Free => (Vector3::zeros(), Vector3::zeros()),
        };
        let mut particles = Vec::new();
        for (key, x) in &points {
            let near_outside = offsets.iter().any(|o| {
                let q: Vec<i64> = key.iter().zip(o).map(|(a, b)| a + b).collect();
                !inside.contains(&q)
            });
            if near_outside && inside_domain(&x.as_slice()[..dim]) {
                particles.push(*x);
            }
        }
        let shell = particles.len();
        if normal != Vector3::zeros() {
            particles.extend(
                keel_points(&spec.shape, dim, dp, &normal)
                    .into_iter()
                    .filter(|p| inside_domain(&p[..dim]) && in_wall(&p[..dim]))
                    .map(|p| Vector3::new(p[0], p[1], p[2])),
            );
        }
        let keel = particles.len() - shell;
        let body = Body {
            name: spec.name.clone(),
            motion: spec.motion.clone(),
            mass: spec.density * volume,
            volume,
            inertia: inertia_per_density * spec.density,
            start: centre,
            centre,
            velocity: Vector3::zeros(),
            rotation: Matrix3::identity(),
            omega: Vector3::zeros(),
            acceleration: Vector3::zeros(),
            alpha: Vector3::zeros(),
            displacement: 0.0,
            speed: 0.0,
            stopped: false,
            force: Vector3::zeros(),
            torque: Vector3::zeros(),
            first,
            planar: dim == 2,
            local: particles.iter().map(|x| x - centre).collect(),
            keel,
            direction,
            normal,
            drive: 0.0,
            friction: 0.0,
        };
        (body, particles)
    }

    /// Number of particles.
    pub fn len(&self) -> usize {
        self.local.len()
    }

    /// True when the body has no particles (a shape smaller than the lattice).
    pub fn is_empty(&self) -> bool {
        self.local.is_empty()
    }

    /// Position, velocity and acceleration of particle `k` (world frame).
    pub fn particle(&self, k: usize) -> (Vector3<f64>, Vector3<f64>, Vector3<f64>) {
        let r = self.rotation * self.local[k];
        let v = self.velocity + self.omega.cross(&r);
        let a = self.acceleration + self.alpha.cross(&r) + self.omega.cross(&self.omega.cross(&r));
        (self.centre + r, v, a)
    }

    /// Takes the force and torque of the fluid at the current state and sets the body's
    /// accelerations under `gravity` (m/s2). For a sliding body the bed takes the normal
    /// part; friction opposes the motion (or holds the body while the drive is below it).
    pub fn accelerate(
        &mut self,
        force: Vector3<f64>,
        torque: Vector3<f64>,
        gravity: Vector3<f64>,
        time: f64,
    ) {
        self.force = force;
        self.torque = torque;
        match &self.motion {
            BodyMotion::Sliding { friction, .. } => {
                let total = force + gravity * self.mass;
                let normal_reaction = (-total.dot(&self.normal)).max(0.0);
                self.drive = total.dot(&self.direction) / self.mass;
                self.friction = friction * normal_reaction / self.mass;
                let a = if self.stopped {
                    0.0
                } else if self.speed == 0.0 {
                    if self.drive.abs() <= self.friction {
                        0.0
                    } else {
                        self.drive - self.friction * self.drive.signum()
                    }
                } else {
                    self.drive - self.friction * self.speed.signum()
                };
                self.acceleration = self.direction * a;
            }
            BodyMotion::Prescribed { law, .. } => {
                self.acceleration = self.direction * law_state(law, time).2;
            }
            BodyMotion::Free => {
                self.acceleration = force / self.mass + gravity;
                let i_world = self.rotation * self.inertia * self.rotation.transpose();
                let rhs = torque - self.omega.cross(&(i_world * self.omega));
                self.alpha = if self.planar {
                    // A 2D body turns about the third axis only.
                    let izz = i_world[(2, 2)];
                    Vector3::new(0.0, 0.0, if izz > 0.0 { rhs.z / izz } else { 0.0 })
                } else {
                    i_world
                        .try_inverse()
                        .map_or(Vector3::zeros(), |inv| inv * rhs)
                };
            }
        }
    }

    /// Takes a force and torque that acted over the whole step `dt` (the implicit viscous
    /// step's reaction) as an impulse on the velocities, and adds them to the reported force
    /// and torque. A sliding body takes the part along its direction; it does not start from
    /// rest unless its drive with this force passes friction, and a drag does not reverse it.
    /// A prescribed body's motion does not change.
    pub fn take_impulse(&mut self, force: Vector3<f64>, torque: Vector3<f64>, dt: f64) {
        self.force += force;
        self.torque += torque;
        match &self.motion {
            BodyMotion::Sliding { .. } => {
                if self.stopped {
                    return;
                }
                let along = force.dot(&self.direction) / self.mass;
                let v = self.speed;
                let w = v + along * dt;
                self.speed = if v == 0.0 {
                    let drive = self.drive + along;
                    if drive.abs() <= self.friction { 0.0 } else { w }
                } else if w * v < 0.0 {
                    0.0
                } else {
                    w
                };
                self.velocity = self.direction * self.speed;
            }
            BodyMotion::Prescribed { .. } => {}
            BodyMotion::Free => {
                self.velocity += force * (dt / self.mass);
                let i_world = self.rotation * self.inertia * self.rotation.transpose();
                self.omega += if self.planar {
                    let izz = i_world[(2, 2)];
                    Vector3::new(0.0, 0.0, if izz > 0.0 { torque.z * dt / izz } else { 0.0 })
                } else {
                    i_world
                        .try_inverse()
                        .map_or(Vector3::zeros(), |inv| inv * torque * dt)
                };
            }
        }
    }

    /// Half kick: velocities advanced by `half` s with the current accelerations; a
    /// prescribed body takes its law's velocity at `time`.
    pub fn kick(&mut self, half: f64, time: f64) {
        match &self.motion {
            BodyMotion::Sliding { .. } => {
                if self.stopped {
                    self.speed = 0.0;
                } else {
                    let (v, d, f) = (self.speed, self.drive, self.friction);
                    let v1 = if v == 0.0 {
                        if d.abs() <= f {
                            0.0
                        } else {
                            (d - f * d.signum()) * half
                        }
                    } else {
                        let w = v + (d - f * v.signum()) * half;
                        // Friction alone brings a body to rest; it does not reverse it.
                        if w * v < 0.0 && d.abs() <= f { 0.0 } else { w }
                    };
                    self.speed = v1;
                }
                self.velocity = self.direction * self.speed;
            }
            BodyMotion::Prescribed { law, .. } => {
                self.speed = law_state(law, time).1;
                self.velocity = self.direction * self.speed;
            }
            BodyMotion::Free => {
                self.velocity += self.acceleration * half;
                self.omega += self.alpha * half;
            }
        }
    }

    /// Drift over `dt` to the time `t_new`: positions (and orientation) from the half-step
    /// velocities; a prescribed body moves to its law's position, with the mean velocity of
    /// the step; a sliding body stops at its stop.
    pub fn drift(&mut self, dt: f64, t_new: f64) {
        match &self.motion {
            BodyMotion::Sliding { stop_after, .. } => {
                let mut s = self.displacement + dt * self.speed;
                if let Some(stop) = stop_after
                    && s >= *stop
                {
                    s = *stop;
                    self.stopped = true;
                    self.speed = 0.0;
                    self.velocity = Vector3::zeros();
                    self.acceleration = Vector3::zeros();
                }
                self.displacement = s;
                self.centre = self.start + self.direction * s;
            }
            BodyMotion::Prescribed { law, .. } => {
                let s = law_state(law, t_new).0;
                self.speed = if dt > 0.0 {
                    (s - self.displacement) / dt
                } else {
                    self.speed
                };
                self.velocity = self.direction * self.speed;
                self.displacement = s;
                self.centre = self.start + self.direction * s;
            }
            BodyMotion::Free => {
                let step = self.velocity * dt;
                self.displacement += step.norm();
                self.centre += step;
                let turn = Rotation3::new(self.omega * dt);
                self.rotation = turn.matrix() * self.rotation;
                // Keep the rotation orthonormal over long runs.
                let r = Rotation3::from_matrix(&self.rotation);
                self.rotation = *r.matrix();
            }
        }
    }
}

/// (s, u, a) of a prescribed law at time t.
pub fn law_state(law: &PrescribedLaw, t: f64) -> (f64, f64, f64) {
    match law {
        PrescribedLaw::LnCosh { a0, u_t } => {
            let l = SlideLaw { a0: *a0, u_t: *u_t };
            (l.displacement(t), l.velocity(t), l.acceleration(t))
        }
        PrescribedLaw::Series { time, displacement } => {
            let n = time.len();
            if t <= time[0] {
                return (displacement[0], 0.0, 0.0);
            }
            if t >= time[n - 1] {
                return (displacement[n - 1], 0.0, 0.0);
            }
            let k = time.partition_point(|&x| x <= t).clamp(1, n - 1);
            let (t0, t1) = (time[k - 1], time[k]);
            let (s0, s1) = (displacement[k - 1], displacement[k]);
            let u = (s1 - s0) / (t1 - t0);
            (s0 + u * (t - t0), u, 0.0)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn big(dim: usize) -> Aabb {
        Aabb::new(&vec![-10.0; dim], &vec![10.0; dim])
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
        assert!((b.start.y - 0.0375).abs() < 2e-3, "{}", b.start.y);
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
        assert!((b.start - Vector3::new(1.0 / 3.0, 5.0 / 6.0, 0.0)).norm() < 1e-12);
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

    #[test]
    fn sech_mound_has_the_bm2_profile_and_volume() {
        // Enet & Grilli's slide: thickness T in the middle, zero at the footprint's ends.
        let size = [0.395, 0.68, 0.082];
        let h = |x, y| crate::scene::sech_mound_height(size, 0.717, x, y);
        assert!((h(0.0, 0.0) - 0.082).abs() < 1e-12);
        // C = acosh(1 / eps) is rounded to 0.8616 in the benchmark's formula, so the ends
        // are zero to about 1e-5 m only.
        assert!(h(0.1975, 0.0) < 1e-5 && h(0.0, 0.34) < 1e-5 && h(0.2, 0.0) == 0.0);
        // Volume 7.726e-3 m3 from an independent 2001 x 2001 midpoint sum (Python, numpy),
        // two thirds of the half ellipsoid with the same b, w and T.
        let (v, c, _) = sech_mound_moments(size, 0.717);
        assert!((v - 7.7258e-3).abs() < 2e-6, "{v}");
        assert!(c[0].abs() < 1e-12 && c[1].abs() < 1e-12);
        assert!((c[2] - 0.026212).abs() < 1e-5, "{}", c[2]);
    }

    #[test]
    fn exact_moments_agree_with_a_fine_lattice() {
        // Every shape's moments against a lattice sum at a spacing of 1/400 of its size.
        let shapes = [
            RegionShape::Polygon(vec![[0.1, 0.0], [0.9, 0.2], [0.4, 0.7]]),
            RegionShape::HalfEllipsoid {
                centre: [0.5, 0.4, 0.3],
                semi_axes: [0.2, 0.3, 0.08],
                pitch: 15f64.to_radians(),
            },
            RegionShape::ExtrudedPolygon {
                polygon: vec![[0.0, 0.0], [0.5, 0.0], [0.5, 0.5]],
                y: [0.0, 0.2],
            },
            RegionShape::SechMound {
                centre: [0.5, 0.4, 0.3],
                size: [0.395, 0.68, 0.082],
                cutoff: 0.717,
                pitch: 15f64.to_radians(),
            },
        ];
        for (k, shape) in shapes.iter().enumerate() {
            let dim = shape.dimension().unwrap_or(2);
            let (v, c, sm) = shape_moments(shape);
            let step: f64 = if dim == 2 { 0.0025 } else { 0.004 };
            let cell = step.powi(dim as i32);
            let (mut n, mut sum, mut second) = (0.0, Vector3::zeros(), Matrix3::zeros());
            lattice_points(shape, dim, step, |p| {
                let x = Vector3::new(p[0], p[1], p[2]);
                n += cell;
                sum += x * cell;
                second += x * x.transpose() * cell;
            });
            let lc = sum / n;
            let ls = second - lc * lc.transpose() * n;
            assert!((n - v).abs() < 0.02 * v, "shape {k}: {n} vs {v}");
            assert!(
                (lc - c).norm() < 0.01 * v.powf(1.0 / dim as f64),
                "shape {k}"
            );
            assert!(
                (ls - sm).norm() < 0.03 * sm.norm(),
                "shape {k}: {ls} vs {sm}"
            );
        }
    }

    #[test]
    fn sliding_body_accelerates_down_its_direction_and_stops() {
        let dir = vec![1.0, -1.0];
        let motion = BodyMotion::Sliding {
            direction: dir,
            friction: 0.0,
            stop_after: Some(0.1),
        };
        let tri = RegionShape::Polygon(vec![[0.0, 1.0], [0.5, 1.0], [0.5, 0.5]]);
        let (mut b, _) = Body::new(
            &spec(tri, motion),
            &big(2),
            0.02,
            0.06,
            0,
            Vector3::y(),
            &|_| true,
        );
        let g = Vector3::new(0.0, -9.81, 0.0);
        b.accelerate(Vector3::zeros(), Vector3::zeros(), g, 0.0);
        let a = 9.81 / 2f64.sqrt();
        assert!((b.acceleration.norm() - a).abs() < 1e-9);
        // Friction 0.5 with no fluid force: a = g (sin - mu cos).
        if let BodyMotion::Sliding { friction, .. } = &mut b.motion {
            *friction = 0.5;
        }
        b.accelerate(Vector3::zeros(), Vector3::zeros(), g, 0.0);
        assert!((b.acceleration.norm() - 0.5 * a).abs() < 1e-9);
        // Friction above the slope's tangent holds it.
        if let BodyMotion::Sliding { friction, .. } = &mut b.motion {
            *friction = 1.5;
        }
        b.accelerate(Vector3::zeros(), Vector3::zeros(), g, 0.0);
        b.kick(0.01, 0.0);
        assert_eq!(b.speed, 0.0);
        if let BodyMotion::Sliding { friction, .. } = &mut b.motion {
            *friction = 0.0;
        }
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
        assert!(b.stopped && (b.displacement - 0.1).abs() < 1e-12 && b.speed == 0.0);
    }

    #[test]
    fn a_sliding_body_takes_an_impulse_within_its_friction_law() {
        let motion = BodyMotion::Sliding {
            direction: vec![1.0, -1.0],
            friction: 1.5,
            stop_after: None,
        };
        let tri = RegionShape::Polygon(vec![[0.0, 1.0], [0.5, 1.0], [0.5, 0.5]]);
        let (mut b, _) = Body::new(
            &spec(tri, motion),
            &big(2),
            0.02,
            0.06,
            0,
            Vector3::y(),
            &|_| true,
        );
        let g = Vector3::new(0.0, -9.81, 0.0);
        let t = b.direction;
        // Held by friction: a push below the friction margin does not start it.
        b.accelerate(Vector3::zeros(), Vector3::zeros(), g, 0.0);
        let margin = b.friction - b.drive;
        b.take_impulse(t * (0.5 * margin * b.mass), Vector3::zeros(), 0.01);
        assert_eq!(b.speed, 0.0);
        // A push past it does, by force dt / mass.
        b.take_impulse(t * (2.0 * margin * b.mass), Vector3::zeros(), 0.01);
        assert!((b.speed - 2.0 * margin * 0.01).abs() < 1e-12, "{}", b.speed);
        // A drag larger than the body's momentum brings it to rest, not backwards; the
        // reported force sums the three.
        b.take_impulse(t * (-10.0 * margin * b.mass), Vector3::zeros(), 0.01);
        assert_eq!(b.speed, 0.0);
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
        assert!((b.start.y - b.centre.y - 0.5 * 9.81 * 0.01).abs() < 1e-9);
        // Constant torque: omega = tau t / I.
        let izz = b.inertia[(2, 2)];
        assert!((b.omega.z - 0.1 / izz).abs() < 1e-9 * (0.1 / izz));
        let (p, v, _) = b.particle(0);
        let r = p - b.centre;
        assert!((v - b.velocity - b.omega.cross(&r)).norm() < 1e-12);
    }
}
