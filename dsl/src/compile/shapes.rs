//! The shape of a `region` or `slide` statement (box, polygon, circle, ellipsoid, half
//! ellipsoid, sech mound, extruded polygon) and whether two regions overlap.

use super::{Ctx, Kids, span};
use crate::Rule;
use crate::error::{Result, ScenarioError};
use crate::units::{self, NONE};
use pest::iterators::Pair;
use slidewave_core::scene::{Aabb, RegionShape};

pub(super) fn region_shape(cx: &Ctx, p: Pair<Rule>, dim: usize) -> Result<RegionShape> {
    let sp = span(&p);
    let rule = p.as_rule();
    let want = |d: usize, name: &str| -> Result<()> {
        if d == dim {
            Ok(())
        } else {
            cx.err(
                sp.clone(),
                format!("a {name} is a {d}D shape; this scenario is {dim}D"),
                if dim == 2 {
                    "2D shapes: box, triangle, polygon, circle"
                } else {
                    "3D shapes: box, ellipsoid, half_ellipsoid, sech_mound, extrude polygon"
                },
            )
        }
    };
    let mut it = p.kids();
    Ok(match rule {
        Rule::box_shape => {
            let a = cx.point(
                it.next()
                    .ok_or_else(|| ScenarioError::at(cx.src, sp.clone(), "missing corner", None))?,
                dim,
            )?;
            let b = cx.point(
                it.next()
                    .ok_or_else(|| ScenarioError::at(cx.src, sp.clone(), "missing corner", None))?,
                dim,
            )?;
            if (0..dim).any(|k| a[k] >= b[k]) {
                return cx.err(
                    sp,
                    "a box's first corner must be below the second on every axis",
                    "box (0, 0) (1, 2)",
                );
            }
            RegionShape::Box(Aabb::new(&a, &b))
        }
        Rule::triangle_shape | Rule::polygon_shape => {
            want(
                2,
                if rule == Rule::triangle_shape {
                    "triangle"
                } else {
                    "polygon"
                },
            )?;
            let pts = cx.points2(it)?;
            if pts.len() < 3 {
                return cx.err(
                    sp,
                    "a polygon needs at least three points",
                    "polygon (0, 0) (1, 0) (0, 1)",
                );
            }
            RegionShape::Polygon(pts)
        }
        Rule::circle_shape => {
            want(2, "circle")?;
            let c = cx.point(
                it.next()
                    .ok_or_else(|| ScenarioError::at(cx.src, sp.clone(), "missing centre", None))?,
                2,
            )?;
            let r = cx.positive(
                it.next()
                    .ok_or_else(|| ScenarioError::at(cx.src, sp.clone(), "missing radius", None))?,
                units::LENGTH,
                "the radius",
                "radius 0.2 m",
            )?;
            RegionShape::Circle {
                centre: [c[0], c[1]],
                radius: r,
            }
        }
        Rule::sech_mound_shape => {
            want(3, "sech mound")?;
            let mut next = |what: &str| {
                it.next()
                    .ok_or_else(|| ScenarioError::at(cx.src, sp.clone(), what, None))
            };
            let c = cx.point(next("missing base centre")?, 3)?;
            let size_pair = next("missing size")?;
            let ssp = span(&size_pair);
            let size = cx.point(size_pair, 3)?;
            if size.iter().any(|v| *v <= 0.0) {
                return cx.err(
                    ssp,
                    "the length, width and thickness must be positive",
                    "size (0.395 m, 0.68 m, 0.082 m)",
                );
            }
            let cut_pair = next("missing cutoff")?;
            let csp = span(&cut_pair);
            let cutoff = cx.expect(cut_pair, NONE, "the cutoff", "cutoff 0.717")?;
            if !(cutoff > 0.0 && cutoff < 1.0) {
                return cx.err(
                    csp,
                    "the cutoff must lie strictly between 0 and 1",
                    "cutoff 0.717",
                );
            }
            let pitch = cx.expect(next("missing pitch")?, NONE, "the pitch", "pitch 15 deg")?;
            RegionShape::SechMound {
                centre: [c[0], c[1], c[2]],
                size: [size[0], size[1], size[2]],
                cutoff,
                pitch,
            }
        }
        Rule::ellipsoid_shape | Rule::half_ellipsoid_shape => {
            let half = rule == Rule::half_ellipsoid_shape;
            want(3, if half { "half ellipsoid" } else { "ellipsoid" })?;
            let c = cx.point(
                it.next()
                    .ok_or_else(|| ScenarioError::at(cx.src, sp.clone(), "missing centre", None))?,
                3,
            )?;
            let a_pair = it
                .next()
                .ok_or_else(|| ScenarioError::at(cx.src, sp.clone(), "missing semi-axes", None))?;
            let asp = span(&a_pair);
            let a = cx.point(a_pair, 3)?;
            if a.iter().any(|v| *v <= 0.0) {
                return cx.err(
                    asp,
                    "semi-axes must be positive",
                    "semi_axes (0.2, 0.3, 0.05)",
                );
            }
            let (centre, semi_axes) = ([c[0], c[1], c[2]], [a[0], a[1], a[2]]);
            if half {
                let pitch = cx.expect(
                    it.next().ok_or_else(|| {
                        ScenarioError::at(cx.src, sp.clone(), "missing pitch", None)
                    })?,
                    NONE,
                    "the pitch",
                    "pitch 15 deg",
                )?;
                RegionShape::HalfEllipsoid {
                    centre,
                    semi_axes,
                    pitch,
                }
            } else {
                RegionShape::Ellipsoid { centre, semi_axes }
            }
        }
        _ => {
            want(3, "extruded polygon")?;
            let all: Vec<Pair<Rule>> = it.collect();
            if all.len() < 5 {
                return cx.err(
                    sp,
                    "an extruded polygon needs at least three points and a y range",
                    "extrude polygon (0, 0) (1, 0) (0, 1) from y = 0 m to 0.5 m",
                );
            }
            let n = all.len();
            let poly = cx.points2(all[..n - 2].iter().cloned())?;
            let y0 = cx.expect(
                all[n - 2].clone(),
                units::LENGTH,
                "the start of the y range",
                "from y = 0 m",
            )?;
            let y1 = cx.expect(
                all[n - 1].clone(),
                units::LENGTH,
                "the end of the y range",
                "to 0.5 m",
            )?;
            if y0 >= y1 {
                return cx.err(sp, "the y range must increase", "from y = 0 m to 0.5 m");
            }
            RegionShape::ExtrudedPolygon {
                polygon: poly,
                y: [y0, y1],
            }
        }
    })
}

pub(super) fn overlap(
    a: &RegionShape,
    b: &RegionShape,
    domain: &Aabb,
    dp: f64,
    dim: usize,
) -> bool {
    let (ba, bb) = (a.bounds(domain), b.bounds(domain));
    let lo: Vec<f64> = (0..dim).map(|d| ba.min[d].max(bb.min[d])).collect();
    let hi: Vec<f64> = (0..dim).map(|d| ba.max[d].min(bb.max[d])).collect();
    if (0..dim).any(|d| lo[d] >= hi[d]) {
        return false;
    }
    // Sample the common box at half a spacing (at most 64 per axis): regions that share less
    // than that do not share a particle.
    let n: Vec<usize> = (0..dim)
        .map(|d| (((hi[d] - lo[d]) / (0.5 * dp)).ceil() as usize).clamp(1, 64))
        .collect();
    let total: usize = n.iter().product();
    (0..total).any(|k| {
        let mut rem = k;
        let p: Vec<f64> = (0..dim)
            .map(|d| {
                let i = rem % n[d];
                rem /= n[d];
                lo[d] + (i as f64 + 0.5) * (hi[d] - lo[d]) / n[d] as f64
            })
            .collect();
        a.contains(&p) && b.contains(&p)
    })
}
