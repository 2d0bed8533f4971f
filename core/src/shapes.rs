//! Shapes of regions, slides and bodies: the plain-data `Aabb` and `RegionShape`, what is
//! inside them, their bounding boxes, their lattice points and their exact moments (volume,
//! centre, second moments) for the mass properties of rigid bodies. The scene, the particle
//! placement, the bodies and the language all use this module; it uses none of them.

use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

/// Axis-aligned box `[min, max]` (m). In 2D the vectors have two components.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Aabb {
    /// Lower corner (m).
    pub min: Vec<f64>,
    /// Upper corner (m).
    pub max: Vec<f64>,
}

impl Aabb {
    /// Box from its two corners.
    pub fn new(min: &[f64], max: &[f64]) -> Self {
        Aabb {
            min: min.to_vec(),
            max: max.to_vec(),
        }
    }

    /// Extent along axis `d` (m).
    pub fn len(&self, d: usize) -> f64 {
        self.max[d] - self.min[d]
    }

    /// Volume (m^dim; area in 2D).
    pub fn volume(&self) -> f64 {
        (0..self.min.len()).map(|d| self.len(d).max(0.0)).product()
    }

    /// Surface measure (perimeter in 2D, area in 3D).
    pub fn surface(&self) -> f64 {
        let dim = self.min.len();
        (0..dim)
            .map(|d| {
                2.0 * (0..dim)
                    .filter(|&e| e != d)
                    .map(|e| self.len(e).max(0.0))
                    .product::<f64>()
            })
            .sum()
    }
}

/// Where a fluid material starts. Fluid is placed on the lattice x_i = (i + 1/2) dp.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum RegionShape {
    /// Everything inside the box (and the domain), outside every wall.
    Box(Aabb),
    /// Everything in the domain below this height of the last axis (m), outside every wall:
    /// water above the bed and below a level.
    BelowLevel(f64),
    /// 2D simple polygon, vertices (x, z) in m, either orientation.
    Polygon(Vec<[f64; 2]>),
    /// 2D disc: centre (x, z) and radius, m.
    Circle {
        /// Centre (m).
        centre: [f64; 2],
        /// Radius (m).
        radius: f64,
    },
    /// 3D ellipsoid: centre and semi-axes along x, y, z, m.
    Ellipsoid {
        /// Centre (m).
        centre: [f64; 3],
        /// Semi-axes (m).
        semi_axes: [f64; 3],
    },
    /// 3D half ellipsoid: the half with local z >= 0 of an ellipsoid with semi-axes (a, b, c)
    /// along its local x, y, z, centred at `centre` (the middle of its flat base, m), its local
    /// x axis pitched `pitch` radians below the horizontal x axis (about y), so that a base on
    /// a bed sloping down in +x at angle theta has pitch theta: a slide on a slope.
    HalfEllipsoid {
        /// Centre of the flat base (m).
        centre: [f64; 3],
        /// Semi-axes a, b, c (m): along the slope, across it, and the thickness.
        semi_axes: [f64; 3],
        /// Pitch (rad), positive turning the local x axis downward.
        pitch: f64,
    },
    /// 3D quasi-Gaussian mound of Enet & Grilli (2007), the slide of NTHMP benchmark BM2: in
    /// the local frame of [`RegionShape::HalfEllipsoid`] (x down the slope, z the bed's
    /// upward normal, base centre at `centre`), the points with
    /// 0 <= z <= T / (1 - eps) [sech(k_b x) sech(k_w y) - eps], k_b = 2 C / b, k_w = 2 C / w,
    /// C = acosh(1 / eps): length b and width w at the base, thickness T in the middle.
    SechMound {
        /// Middle of the base, on the bed (m).
        centre: [f64; 3],
        /// Base length b (along the slope), base width w and thickness T (m).
        size: [f64; 3],
        /// The cut-off eps in (0, 1) (0.717 for the BM2 slide).
        cutoff: f64,
        /// Pitch (rad), positive turning the local x axis downward.
        pitch: f64,
    },
    /// 3D prism: a polygon in the x-z plane extruded along y over `[y[0], y[1]]`, m.
    ExtrudedPolygon {
        /// Vertices (x, z) in m.
        polygon: Vec<[f64; 2]>,
        /// Extent along y (m).
        y: [f64; 2],
    },
}

impl RegionShape {
    /// Bounding box, clipped to `domain` (needed for `BelowLevel`).
    pub fn bounds(&self, domain: &Aabb) -> Aabb {
        let dim = domain.min.len();
        let poly_box = |p: &[[f64; 2]]| {
            let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
            for q in p {
                for d in 0..2 {
                    lo[d] = lo[d].min(q[d]);
                    hi[d] = hi[d].max(q[d]);
                }
            }
            (lo, hi)
        };
        match self {
            RegionShape::Box(b) => b.clone(),
            RegionShape::BelowLevel(level) => {
                let mut b = domain.clone();
                b.max[dim - 1] = b.max[dim - 1].min(*level);
                b
            }
            RegionShape::Polygon(p) => {
                let (lo, hi) = poly_box(p);
                Aabb::new(&lo, &hi)
            }
            RegionShape::Circle { centre, radius } => Aabb::new(
                &[centre[0] - radius, centre[1] - radius],
                &[centre[0] + radius, centre[1] + radius],
            ),
            RegionShape::Ellipsoid { centre, semi_axes } => Aabb::new(
                &[0, 1, 2].map(|d| centre[d] - semi_axes[d]),
                &[0, 1, 2].map(|d| centre[d] + semi_axes[d]),
            ),
            RegionShape::ExtrudedPolygon { polygon, y } => {
                let (lo, hi) = poly_box(polygon);
                Aabb::new(&[lo[0], y[0], lo[1]], &[hi[0], y[1], hi[1]])
            }
            RegionShape::HalfEllipsoid {
                centre, semi_axes, ..
            } => {
                // The whole ellipsoid's bounding sphere, a safe box in any orientation.
                let r = semi_axes.iter().copied().fold(0.0, f64::max);
                Aabb::new(&centre.map(|c| c - r), &centre.map(|c| c + r))
            }
            RegionShape::SechMound { centre, size, .. } => {
                let r = (0.5 * size[0]).max(0.5 * size[1]).max(size[2]);
                Aabb::new(&centre.map(|c| c - r), &centre.map(|c| c + r))
            }
        }
    }

    /// True when the point `p` (dim components) is inside the shape (boundary included).
    pub fn contains(&self, p: &[f64]) -> bool {
        let dim = p.len();
        match self {
            RegionShape::Box(b) => (0..dim).all(|d| p[d] >= b.min[d] && p[d] <= b.max[d]),
            RegionShape::BelowLevel(level) => p[dim - 1] <= *level,
            RegionShape::Polygon(poly) => point_in_polygon(poly, p[0], p[1]),
            RegionShape::Circle { centre, radius } => {
                (p[0] - centre[0]).powi(2) + (p[1] - centre[1]).powi(2) <= radius * radius
            }
            RegionShape::Ellipsoid { centre, semi_axes } => {
                (0..3)
                    .map(|d| ((p[d] - centre[d]) / semi_axes[d]).powi(2))
                    .sum::<f64>()
                    <= 1.0
            }
            RegionShape::ExtrudedPolygon { polygon, y } => {
                p[1] >= y[0] && p[1] <= y[1] && point_in_polygon(polygon, p[0], p[2])
            }
            RegionShape::HalfEllipsoid {
                centre,
                semi_axes,
                pitch,
            } => {
                let [x, y, z] = pitched_local(p, centre, *pitch);
                z >= 0.0
                    && (x / semi_axes[0]).powi(2)
                        + (y / semi_axes[1]).powi(2)
                        + (z / semi_axes[2]).powi(2)
                        <= 1.0
            }
            RegionShape::SechMound {
                centre,
                size,
                cutoff,
                pitch,
            } => {
                let [x, y, z] = pitched_local(p, centre, *pitch);
                z >= 0.0 && z <= sech_mound_height(*size, *cutoff, x, y)
            }
        }
    }

    /// Dimension the shape is written for (None: either).
    pub fn dimension(&self) -> Option<usize> {
        match self {
            RegionShape::Box(b) => Some(b.min.len()),
            RegionShape::BelowLevel(_) => None,
            RegionShape::Polygon(_) | RegionShape::Circle { .. } => Some(2),
            RegionShape::Ellipsoid { .. }
            | RegionShape::ExtrudedPolygon { .. }
            | RegionShape::HalfEllipsoid { .. }
            | RegionShape::SechMound { .. } => Some(3),
        }
    }
}

/// Local x and z axes (world x, z components; local y is world y) of a shape pitched
/// `pitch` radians (half ellipsoid, sech mound): x down the slope, z its upward normal.
pub fn pitched_axes(pitch: f64) -> [[f64; 3]; 2] {
    let (s, c) = pitch.sin_cos();
    [[c, 0.0, -s], [s, 0.0, c]]
}

/// Coordinates of the point `p` in the local frame of a shape pitched `pitch` radians with
/// its origin at `centre` (the frame of [`pitched_axes`]).
fn pitched_local(p: &[f64], centre: &[f64; 3], pitch: f64) -> [f64; 3] {
    let [ex, ez] = pitched_axes(pitch);
    let d = [p[0] - centre[0], p[1] - centre[1], p[2] - centre[2]];
    [
        d[0] * ex[0] + d[2] * ex[2],
        d[1],
        d[0] * ez[0] + d[2] * ez[2],
    ]
}

/// Height above the base of the mound of [`RegionShape::SechMound`] at local (x, y), m:
/// T / (1 - eps) [sech(k_b x) sech(k_w y) - eps], or 0 outside its footprint.
pub fn sech_mound_height(size: [f64; 3], cutoff: f64, x: f64, y: f64) -> f64 {
    let [b, w, t] = size;
    let c = (1.0 / cutoff).acosh();
    let (kb, kw) = (2.0 * c / b, 2.0 * c / w);
    let s = 1.0 / ((kb * x).cosh() * (kw * y).cosh());
    (t / (1.0 - cutoff) * (s - cutoff)).max(0.0)
}

/// Even-odd rule point-in-polygon test (edges count as inside).
pub fn point_in_polygon(poly: &[[f64; 2]], x: f64, y: f64) -> bool {
    let n = poly.len();
    if n < 3 {
        return false;
    }
    let mut inside = false;
    let mut j = n - 1;
    for i in 0..n {
        let (xi, yi) = (poly[i][0], poly[i][1]);
        let (xj, yj) = (poly[j][0], poly[j][1]);
        // On an edge: inside.
        let cross = (xj - xi) * (y - yi) - (yj - yi) * (x - xi);
        if cross.abs() <= 1e-12 * (1.0 + (xj - xi).abs() + (yj - yi).abs())
            && x >= xi.min(xj) - 1e-12
            && x <= xi.max(xj) + 1e-12
            && y >= yi.min(yj) - 1e-12
            && y <= yi.max(yj) + 1e-12
        {
            return true;
        }
        if (yi > y) != (yj > y) && x < (xj - xi) * (y - yi) / (yj - yi) + xi {
            inside = !inside;
        }
        j = i;
    }
    inside
}

pub(crate) fn clip(b: &Aabb, domain: &Aabb) -> Aabb {
    let dim = b.min.len().min(domain.min.len());
    Aabb {
        min: (0..dim).map(|d| b.min[d].max(domain.min[d])).collect(),
        max: (0..dim).map(|d| b.max[d].min(domain.max[d])).collect(),
    }
}

/// Calls `f` with every lattice index vector whose point lies in `[min, max]`.
pub(crate) fn for_lattice_in<const D: usize>(
    min: &[f64],
    max: &[f64],
    dp: f64,
    mut f: impl FnMut([i64; D]),
) {
    let lo: [i64; D] = std::array::from_fn(|d| (min[d] / dp - 0.5).ceil() as i64);
    let hi: [i64; D] = std::array::from_fn(|d| (max[d] / dp - 0.5).floor() as i64);
    if (0..D).any(|d| hi[d] < lo[d]) {
        return;
    }
    let mut idx = lo;
    loop {
        f(idx);
        let mut d = 0;
        loop {
            idx[d] += 1;
            if idx[d] <= hi[d] {
                break;
            }
            idx[d] = lo[d];
            d += 1;
            if d == D {
                return;
            }
        }
    }
}
/// Embeds a point of a `dim`-dimensional scene in three components.
pub fn embed(p: &[f64]) -> Vector3<f64> {
    Vector3::new(
        p.first().copied().unwrap_or(0.0),
        p.get(1).copied().unwrap_or(0.0),
        p.get(2).copied().unwrap_or(0.0),
    )
}

/// Calls `f` with the lattice points (i + 1/2) s of the box `b` (three components; the walk
/// is the fluid placement's).
pub(crate) fn lattice_walk(b: &Aabb, s: f64, mut f: impl FnMut([f64; 3])) {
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
pub(crate) fn shape_bounds(shape: &RegionShape, dim: usize) -> Aabb {
    shape.bounds(&Aabb::new(&vec![-1e30; dim], &vec![1e30; dim]))
}

/// Calls `f` with the lattice points (i + 1/2) s of `shape`'s bounding box that lie inside it
/// (three components).
pub(crate) fn lattice_points(
    shape: &RegionShape,
    dim: usize,
    s: f64,
    mut f: impl FnMut(&[f64; 3]),
) {
    lattice_walk(&shape_bounds(shape, dim), s, |p| {
        if shape.contains(&p[..dim]) {
            f(&p);
        }
    });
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
pub(crate) fn clipped_moments(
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shapes_contain_what_they_should() {
        let tri = RegionShape::Polygon(vec![[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]]);
        assert!(
            tri.contains(&[0.2, 0.2]) && !tri.contains(&[0.8, 0.8]) && tri.contains(&[0.5, 0.0])
        );
        let c = RegionShape::Circle {
            centre: [1.0, 1.0],
            radius: 0.5,
        };
        assert!(c.contains(&[1.2, 1.2]) && !c.contains(&[1.5, 1.5]));
        let e = RegionShape::Ellipsoid {
            centre: [0.0; 3],
            semi_axes: [2.0, 1.0, 0.5],
        };
        assert!(e.contains(&[1.9, 0.0, 0.0]) && !e.contains(&[0.0, 0.0, 0.6]));
        let x = RegionShape::ExtrudedPolygon {
            polygon: vec![[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]],
            y: [0.0, 2.0],
        };
        assert!(x.contains(&[0.2, 1.5, 0.2]) && !x.contains(&[0.2, 2.5, 0.2]));
        let b = x.bounds(&Aabb::new(&[-9.0; 3], &[9.0; 3]));
        assert_eq!(
            (b.min.clone(), b.max.clone()),
            (vec![0.0, 0.0, 0.0], vec![1.0, 2.0, 1.0])
        );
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
}
