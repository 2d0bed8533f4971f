//! A body's particles from its shape: a shell of lattice points within the kernel's reach of
//! the outside, and for a body that moves along a bed a keel under it; and the mass
//! properties of the part inside the domain.

use crate::scene::{BodyMotion, RigidBody};
use crate::shapes::{
    Aabb, RegionShape, clipped_moments, embed, lattice_points, lattice_walk, shape_bounds,
    shape_moments,
};
use nalgebra::{Matrix3, Vector3};

/// What `place` finds for a body: its mass properties per unit density, its particles and
/// the frame of a motion along a direction.
pub(super) struct Shell {
    /// Volume (m3; area in 2D) of the part inside the domain.
    pub volume: f64,
    /// Its centre (m).
    pub centre: Vector3<f64>,
    /// Its inertia tensor about the centre per unit density (m5).
    pub inertia_per_density: Matrix3<f64>,
    /// Particle positions (m): the shell's, then the keel's.
    pub particles: Vec<Vector3<f64>>,
    /// Number of keel particles, the last of `particles`.
    pub keel: usize,
    /// Unit direction of a sliding or prescribed motion (zero for free motion).
    pub direction: Vector3<f64>,
    /// Unit bed normal of that motion: the vertical less its part along the direction.
    pub normal: Vector3<f64>,
}

fn unit(v: &[f64]) -> Vector3<f64> {
    let e = embed(v);
    let n = e.norm();
    if n > 0.0 { e / n } else { e }
}

/// The keel of a body that moves along a bed: the lattice points (spacing `dp`) outside
/// `shape` from which the shape lies within one spacing along the bed normal `normal`, i.e.
/// one layer of points under the body's base and rim (three components).
///
/// Why: the body's particles and the fluid's both sit on one axis-aligned lattice, so on a
/// sloping bed the body's lowest particles are 0 to 1 spacing above the bed plane, and so are
/// the fluid particles on the bed in its path. Where a body particle is the higher, it
/// presses the fluid particle into the bed or through a face of the body's own lattice
/// (0.71 dp from four particles, where the backstop of range 0.75 dp barely acts and the
/// shell's own, 0.5 dp, does not), and the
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

/// Places the particles of `spec` (see `Body::new` for the arguments).
pub(super) fn place(
    spec: &RigidBody,
    domain: &Aabb,
    dp: f64,
    depth: f64,
    up: Vector3<f64>,
    in_wall: &dyn Fn(&[f64]) -> bool,
) -> Shell {
    let dim = domain.min.len();
    let inside_domain =
        |p: &[f64]| (0..dim).all(|d| p[d] >= domain.min[d] && p[d] <= domain.max[d]);
    let bounds = shape_bounds(&spec.shape, dim);
    let clipped = (0..dim).any(|d| bounds.min[d] < domain.min[d] || bounds.max[d] > domain.max[d])
        && {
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
    Shell {
        volume,
        centre,
        inertia_per_density,
        particles,
        keel,
        direction,
        normal,
    }
}
