//! Particle placement: fluid on the lattice x_i = (i + 1/2) dp, wall particles in the shell of
//! solid boxes (same lattice) or in layers along polylines. All in f64, before any precision
//! is chosen.

use crate::real::Vector;
use crate::scene::{Aabb, RegionShape, Scene, Wall};
use crate::shapes::for_lattice_in;
use std::collections::HashSet;

/// A placed fluid particle: position, material, and what lies above it at rest (for the
/// hydrostatic initial density).
#[derive(Clone, Debug)]
pub struct FluidSeed<const D: usize> {
    /// Position (m).
    pub pos: Vector<f64, D>,
    /// Material index.
    pub material: usize,
    /// Top of this particle's own region (m, last axis).
    pub surface: f64,
    /// A water level above the region's top, with the material that fills up to it
    /// (a slide under water carries that water's weight).
    pub above: Option<(f64, usize)>,
}

/// Signed distance from `p` to a wall: negative inside the solid.
pub fn wall_distance<const D: usize>(wall: &Wall, p: &Vector<f64, D>) -> f64 {
    match wall {
        Wall::Box(b) => box_distance(b, p),
        Wall::Polyline(pts) => polyline_distance(pts, p[0], p[1]),
        Wall::HeightField(h) => {
            if D == 3 {
                h.distance(p[0], p[1], p[2])
            } else {
                f64::INFINITY
            }
        }
    }
}

fn box_distance<const D: usize>(b: &Aabb, p: &Vector<f64, D>) -> f64 {
    // Standard box signed distance: outside part by the Euclidean norm, inside by the largest
    // (least negative) face distance.
    let mut outside = 0.0;
    let mut inside = f64::NEG_INFINITY;
    for d in 0..D {
        let q = (p[d] - b.min[d]).min(b.max[d] - p[d]); // > 0 inside along d
        if q < 0.0 {
            outside += q * q;
        }
        inside = inside.max(-q);
    }
    if outside > 0.0 {
        outside.sqrt()
    } else {
        inside.min(0.0)
    }
}

fn polyline_distance(pts: &[[f64; 2]], x: f64, y: f64) -> f64 {
    let mut best = f64::INFINITY;
    let mut best_side = 0.0f64;
    for s in pts.windows(2) {
        let (ax, ay, bx, by) = (s[0][0], s[0][1], s[1][0], s[1][1]);
        let (dx, dy) = (bx - ax, by - ay);
        let len2 = dx * dx + dy * dy;
        if len2 == 0.0 {
            continue;
        }
        let t = (((x - ax) * dx + (y - ay) * dy) / len2).clamp(0.0, 1.0);
        let (cx, cy) = (ax + t * dx, ay + t * dy);
        let dist = ((x - cx).powi(2) + (y - cy).powi(2)).sqrt();
        // cross > 0: p on the left of the direction of travel (the fluid side).
        let side = (dx * (y - ay) - dy * (x - ax)) / len2.sqrt();
        let tie = (dist - best).abs() <= 1e-12 * (1.0 + best);
        if dist < best && !tie || tie && side.abs() > best_side.abs() {
            best = dist;
            best_side = side;
        }
    }
    if best_side < 0.0 { -best } else { best }
}

/// Lattice coordinate of index `i`.
fn lattice(i: i64, dp: f64) -> f64 {
    (i as f64 + 0.5) * dp
}

fn point_of<const D: usize>(idx: [i64; D], dp: f64) -> Vector<f64, D> {
    Vector::<f64, D>::from_fn(|d, _| lattice(idx[d], dp))
}

fn inside_domain<const D: usize>(domain: &Aabb, p: &Vector<f64, D>) -> bool {
    (0..D).all(|d| p[d] >= domain.min[d] && p[d] <= domain.max[d])
}

/// The level that still water filled up to `level` (m) reaches on the particle lattice of
/// spacing `dp`: the top of the highest lattice layer at or below it, whose particles stand
/// half a spacing lower. Levels fill in whole spacings (0.35 m at 0.03 m fills to 0.36 m).
pub fn filled_level(level: f64, dp: f64) -> f64 {
    ((level / dp - 0.5).floor() + 1.0) * dp
}

/// Places the fluid particles of every region. A lattice point belongs to the first region that
/// contains it, and is kept only outside every wall (signed distance >= 0; wall particles are
/// the lattice points strictly inside, so the two never share a point). Each particle's
/// `surface` is its region's filled top, the highest particle plus half a spacing, so the
/// initial pressure starts from the level the lattice actually filled.
pub fn place_fluid<const D: usize>(scene: &Scene) -> Vec<FluidSeed<D>> {
    let dp = scene.spacing;
    // The highest `BelowLevel` region: the water that submerged regions sit in.
    let water = scene
        .regions
        .iter()
        .filter_map(|r| match r.shape {
            RegionShape::BelowLevel(level) => Some((filled_level(level, dp), r.material)),
            _ => None,
        })
        .fold(None, |best: Option<(f64, usize)>, w| match best {
            Some(b) if b.0 >= w.0 => Some(b),
            _ => Some(w),
        });
    let walls = scene.solid_walls();
    let mut taken: HashSet<[i64; D]> = HashSet::new();
    let mut out = Vec::new();
    for region in &scene.regions {
        let b = region.shape.bounds(&scene.domain);
        let first = out.len();
        for_lattice_in::<D>(&b.min, &b.max, dp, |idx| {
            let p = point_of(idx, dp);
            if !inside_domain(&scene.domain, &p)
                || taken.contains(&idx)
                || !region.shape.contains(p.as_slice())
                || walls.iter().any(|w| wall_distance(w, &p) < 0.0)
                || scene.bodies.iter().any(|b| b.shape.contains(p.as_slice()))
            {
                return;
            }
            taken.insert(idx);
            out.push(FluidSeed {
                pos: p,
                material: region.material,
                surface: f64::NAN,
                above: None,
            });
        });
        let placed = &mut out[first..];
        let surface = placed
            .iter()
            .map(|s| s.pos[D - 1])
            .fold(f64::NEG_INFINITY, f64::max)
            + 0.5 * dp;
        let above = match (&region.shape, water) {
            (RegionShape::BelowLevel(_), _) => None,
            (_, Some((level, mat))) if level > surface => Some((level, mat)),
            _ => None,
        };
        for s in placed {
            s.surface = surface;
            s.above = above;
        }
    }
    out
}

/// Places wall particles: the lattice points inside each solid (box, polyline bed, height
/// field) within `layers` spacings of its surface, each lattice point once. The domain's
/// side walls (on the horizontal axes) stop at height `side_top` (m).
pub fn place_walls<const D: usize>(scene: &Scene, side_top: f64) -> Vec<Vector<f64, D>> {
    let dp = scene.spacing;
    let layers = scene.resolution().wall_layers();
    let depth = layers as f64 * dp;
    let mut taken: HashSet<[i64; D]> = HashSet::new();
    let mut out = Vec::new();
    // `solid_walls` lists the domain walls first, in this order.
    let side: Vec<bool> = scene
        .domain_walls
        .iter()
        .filter(|w| w.axis < D)
        .map(|w| w.axis != D - 1)
        .collect();
    for (k, wall) in scene.solid_walls().iter().enumerate() {
        match wall {
            Wall::Box(b) => {
                let top = if side.get(k).copied().unwrap_or(false) {
                    side_top
                } else {
                    f64::INFINITY
                };
                // Only the shell near the domain matters: clip the enumeration to the domain
                // grown by the wall depth.
                // A periodic axis is clipped to exactly one period.
                let grow = |d: usize| if scene.periodic[d] { 0.0 } else { depth };
                let min: Vec<f64> = (0..D)
                    .map(|d| b.min[d].max(scene.domain.min[d] - grow(d)))
                    .collect();
                let max: Vec<f64> = (0..D)
                    .map(|d| b.max[d].min(scene.domain.max[d] + grow(d)))
                    .collect();
                for_lattice_in::<D>(&min, &max, dp, |idx| {
                    if point_of(idx, dp)[D - 1] > top {
                        return;
                    }
                    let p = point_of(idx, dp);
                    let sd = box_distance(b, &p);
                    let in_period =
                        (0..D).all(|d| !scene.periodic[d] || p[d] < scene.domain.max[d]);
                    if sd < 0.0 && sd > -depth && in_period && !taken.contains(&idx) {
                        taken.insert(idx);
                        out.push(p);
                    }
                });
            }
            Wall::HeightField(h) => {
                if D != 3 {
                    continue;
                }
                // Lattice points under the bed, within the wall depth of it, inside the domain's
                // plan (grown by the depth on non-periodic axes).
                let grow = |d: usize| if scene.periodic[d] { 0.0 } else { depth };
                let zmin = h.z.iter().copied().fold(f64::INFINITY, f64::min) - 2.0 * depth;
                let zmax = h.z.iter().copied().fold(f64::NEG_INFINITY, f64::max);
                let min = [
                    scene.domain.min[0] - grow(0),
                    scene.domain.min[1] - grow(1),
                    zmin.max(scene.domain.min[2] - depth),
                ];
                let max = [
                    scene.domain.max[0] + grow(0),
                    scene.domain.max[1] + grow(1),
                    zmax.min(scene.domain.max[2]),
                ];
                for_lattice_in::<D>(&min, &max, dp, |idx| {
                    let p = point_of(idx, dp);
                    let sd = h.distance(p[0], p[1], p[2]);
                    let in_period =
                        (0..2).all(|d| !scene.periodic[d] || p[d] < scene.domain.max[d]);
                    if sd < 0.0 && sd > -depth && in_period && !taken.contains(&idx) {
                        taken.insert(idx);
                        out.push(p);
                    }
                });
            }
            Wall::Polyline(pts) => {
                // On the fluid's lattice, like the boxes: lattice points on the solid side
                // within the wall depth of the line. Fluid and wall then share one lattice,
                // so no fluid particle starts closer than dp to a wall particle (a layered
                // placement along a sloping line left gaps of up to 1.5 dp, and still water
                // over a slope did not stay still).
                let grow = |d: usize| if scene.periodic[d] { 0.0 } else { depth };
                let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
                for q in pts {
                    for d in 0..2 {
                        lo[d] = lo[d].min(q[d] - depth);
                        hi[d] = hi[d].max(q[d] + depth);
                    }
                }
                let min: Vec<f64> = (0..D)
                    .map(|d| {
                        if d < 2 {
                            lo[d].max(scene.domain.min[d] - grow(d))
                        } else {
                            0.0
                        }
                    })
                    .collect();
                let max: Vec<f64> = (0..D)
                    .map(|d| {
                        if d < 2 {
                            hi[d].min(scene.domain.max[d] + grow(d))
                        } else {
                            0.0
                        }
                    })
                    .collect();
                for_lattice_in::<D>(&min, &max, dp, |idx| {
                    let p = point_of(idx, dp);
                    let sd = polyline_distance(pts, p[0], p[1]);
                    let in_period =
                        (0..D).all(|d| !scene.periodic[d] || p[d] < scene.domain.max[d]);
                    if sd < 0.0 && sd > -depth && in_period && !taken.contains(&idx) {
                        taken.insert(idx);
                        out.push(p);
                    }
                });
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::*;

    fn tank_scene() -> Scene {
        let t = 0.1;
        Scene {
            name: "t".into(),
            dimension: 2,
            spacing: 0.1,
            duration: 1.0,
            gravity: vec![0.0, -9.81],
            domain: Aabb::new(&[-t, -t], &[2.0 + t, 2.0]),
            periodic: vec![false, false],
            pressure_gradient: Vec::new(),
            fluids: vec![FluidMaterial::water()],
            regions: vec![FluidRegion {
                material: 0,
                shape: RegionShape::BelowLevel(1.0),
            }],
            domain_walls: Vec::new(),
            walls: vec![
                Wall::Box(Aabb::new(&[-1.0, -1.0], &[0.0, 2.0])),
                Wall::Box(Aabb::new(&[-1.0, -1.0], &[3.0, 0.0])),
                Wall::Box(Aabb::new(&[2.0, -1.0], &[3.0, 2.0])),
            ],
            bodies: Vec::new(),
            numerics: Numerics::default(),
            output: OutputSettings::default(),
        }
    }

    #[test]
    fn fluid_fills_below_level_and_walls_make_a_shell() {
        let s = tank_scene();
        let f = place_fluid::<2>(&s);
        assert_eq!(f.len(), 20 * 10);
        let w = place_walls::<2>(&s, f64::INFINITY);
        // Three layers (ceil(2 x 1.5)). Left: 3 columns x 24 rows (y = -0.35 .. 1.95) plus 3
        // points under its top face (x = -0.35); bottom: 28 x 3 less the 9 points the left wall
        // took; right: 72 + 3 less 9 likewise.
        assert_eq!(w.len(), 75 + 75 + 66);
        let unique: HashSet<_> = w
            .iter()
            .map(|p| [(p[0] * 100.0).round() as i64, (p[1] * 100.0).round() as i64])
            .collect();
        assert_eq!(unique.len(), w.len());
        assert!(w.iter().all(|p| p[1] < 0.0 || p[0] < 0.0 || p[0] > 2.0));
    }

    #[test]
    fn polyline_bed_is_solid_below() {
        let bed = vec![[0.0, 0.5], [1.0, 0.0], [3.0, 0.0]];
        assert!(polyline_distance(&bed, 2.0, 0.2) > 0.0);
        assert!(polyline_distance(&bed, 2.0, -0.2) < 0.0);
        assert!(polyline_distance(&bed, 0.2, 0.2) < 0.0); // under the slope
        assert!((polyline_distance(&bed, 2.0, 0.3) - 0.3).abs() < 1e-12);
        let mut s = tank_scene();
        s.walls.push(Wall::Polyline(bed.clone()));
        let f = place_fluid::<2>(&s);
        assert!(
            f.iter()
                .all(|p| polyline_distance(&bed, p.pos[0], p.pos[1]) >= 0.0)
        );
        let w = place_walls::<2>(&s, f64::INFINITY);
        assert!(w.len() > 210);
    }
}
