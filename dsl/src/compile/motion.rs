//! How a rigid slide moves: the `{ ... }` block of a `slide` statement (along the bathymetry,
//! by a law, by a table, or free), its direction of motion and the friction.

use super::{Ctx, Kids, span};
use crate::Rule;
use crate::error::{Result, ScenarioError};
use crate::files::{read_data_file, read_transect};
use crate::units::{self, NONE};
use pest::iterators::Pair;
use slidewave_core::scene::{Aabb, BodyMotion, PrescribedLaw, RegionShape, Wall};
use std::ops::Range;
use std::path::{Path, PathBuf};

/// The motion of a rigid slide from its `{ ... }` block.
pub(super) fn body_motion(
    cx: &Ctx,
    block: Pair<Rule>,
    shape: &RegionShape,
    beds: &[(Wall, Range<usize>)],
    dim: usize,
) -> Result<BodyMotion> {
    let bsp = span(&block);
    let mut kind: Option<(BodyMotion, Range<usize>)> = None;
    let mut stop: Option<(Pair<Rule>, Range<usize>)> = None;
    let mut friction = None;
    let mut set_kind = |m: BodyMotion, sp: Range<usize>, cx: &Ctx| -> Result<()> {
        if let Some((_, prev)) = &kind {
            let (l, c) = crate::error::line_col(cx.src, prev.start);
            return cx.err(
                sp,
                "a slide has one motion",
                format!("the first is at line {l}, column {c}; keep one"),
            );
        }
        kind = Some((m, sp));
        Ok(())
    };
    for item in block.kids() {
        let sp = span(&item);
        let rule = item.as_rule();
        let mut it = item.kids();
        match rule {
            Rule::slides_item => {
                let d = it.next().ok_or_else(|| {
                    ScenarioError::at(cx.src, sp.clone(), "missing direction", None)
                })?;
                let direction = motion_direction(cx, d, shape, beds, dim)?;
                set_kind(
                    BodyMotion::Sliding {
                        direction,
                        friction: 0.0,
                        stop_after: None,
                    },
                    sp,
                    cx,
                )?;
            }
            Rule::law_item => {
                let all: Vec<Pair<Rule>> = it.collect();
                if all.len() != 3 {
                    return cx.err(
                        sp,
                        "incomplete motion law",
                        "moves along (1, -1) by law a0 1.12 m/s2 terminal 1.70 m/s",
                    );
                }
                let direction = motion_direction(cx, all[0].clone(), shape, beds, dim)?;
                let a0 = cx.positive(
                    all[1].clone(),
                    units::ACCELERATION,
                    "a0 (the initial acceleration)",
                    "a0 1.12 m/s2",
                )?;
                let u_t = cx.positive(
                    all[2].clone(),
                    units::SPEED,
                    "the terminal velocity",
                    "terminal 1.70 m/s",
                )?;
                set_kind(
                    BodyMotion::Prescribed {
                        direction,
                        law: PrescribedLaw::LnCosh { a0, u_t },
                    },
                    sp,
                    cx,
                )?;
            }
            Rule::table_item => {
                let all: Vec<Pair<Rule>> = it.collect();
                if all.len() != 2 {
                    return cx.err(
                        sp,
                        "incomplete motion table",
                        "moves along (1, -1) by table \"motion.csv\"",
                    );
                }
                let direction = motion_direction(cx, all[0].clone(), shape, beds, dim)?;
                let fsp = span(&all[1]);
                let fname = all[1]
                    .clone()
                    .kids()
                    .next()
                    .map(|t| t.as_str().to_string())
                    .unwrap_or_default();
                let path = if Path::new(&fname).is_absolute() {
                    PathBuf::from(&fname)
                } else {
                    cx.opts.base_dir.join(&fname)
                };
                let text = read_data_file(&path).map_err(|e| {
                    ScenarioError::at(
                        cx.src,
                        fsp.clone(),
                        format!("cannot read `{}`: {e}", path.display()),
                        Some("file names are relative to the scenario file's folder".into()),
                    )
                })?;
                let rows = read_transect(&text).map_err(|e| {
                    ScenarioError::at(
                        cx.src,
                        fsp.clone(),
                        format!("`{}`: {}", path.display(), e.replace(" x, z", " t [s], s [m]").replace("x must", "time must")),
                        Some("a motion table has rows `time [s], displacement [m]` with increasing times".into()),
                    )
                })?;
                set_kind(
                    BodyMotion::Prescribed {
                        direction,
                        law: PrescribedLaw::Series {
                            time: rows.iter().map(|r| r[0]).collect(),
                            displacement: rows.iter().map(|r| r[1]).collect(),
                        },
                    },
                    sp,
                    cx,
                )?;
            }
            Rule::free_item => set_kind(BodyMotion::Free, sp, cx)?,
            Rule::stop_item => {
                let p = it
                    .next()
                    .ok_or_else(|| ScenarioError::at(cx.src, sp.clone(), "missing stop", None))?;
                stop = Some((p, sp));
            }
            _ => {
                let p = it.next().ok_or_else(|| {
                    ScenarioError::at(cx.src, sp.clone(), "missing friction", None)
                })?;
                let fsp = span(&p);
                let mu = cx.expect(p, NONE, "the friction coefficient", "friction 0.1")?;
                if !(mu.is_finite() && mu >= 0.0) {
                    return cx.err(fsp, "friction must be zero or positive", "friction 0.1");
                }
                friction = Some((mu, sp));
            }
        }
    }
    let Some((mut motion, _)) = kind else {
        return cx.err(
            bsp,
            "this slide's block does not say how it moves",
            "{ slides along bathymetry }, { moves along (1, -1) by law a0 1.12 m/s2 terminal 1.70 m/s } or { free }",
        );
    };
    match &mut motion {
        BodyMotion::Sliding {
            direction,
            friction: mu,
            stop_after,
        } => {
            if let Some((f, _)) = friction {
                *mu = f;
            }
            if let Some((p, sp)) = stop {
                let t = direction.clone();
                let s = match p.as_rule() {
                    Rule::x_eq => {
                        let e = p.kids().next().ok_or_else(|| {
                            ScenarioError::at(cx.src, sp.clone(), "missing x", None)
                        })?;
                        let x =
                            cx.expect(e, units::LENGTH, "the stop position", "stops at x = 1.0 m")?;
                        let lead = leading_point(shape, &t, dim);
                        if t[0].abs() < 1e-9 {
                            return cx.err(
                                sp,
                                "the slide moves straight up or down, so it never reaches an x",
                                "write the stop as a distance: stops after 0.7 m",
                            );
                        }
                        (x - lead[0]) / t[0]
                    }
                    _ => cx.expect(p, units::LENGTH, "the stop distance", "stops after 0.7 m")?,
                };
                if !(s > 0.0 && s.is_finite()) {
                    return cx.err(
                        sp,
                        format!("the slide would stop before it starts (after {s:.4} m)"),
                        "the stop must lie ahead of the slide's leading point along its direction",
                    );
                }
                *stop_after = Some(s);
            }
        }
        _ => {
            if let Some((_, sp)) = stop {
                return cx.err(
                    sp,
                    "a stop is for a sliding slide",
                    "stops and friction go with `slides along ...`",
                );
            }
            if let Some((_, sp)) = friction {
                return cx.err(
                    sp,
                    "friction is for a sliding slide",
                    "stops and friction go with `slides along ...`",
                );
            }
        }
    }
    Ok(motion)
}

/// Unit direction (dim components) from `bathymetry` (down the bed under the slide's centre)
/// or a written vector.
fn motion_direction(
    cx: &Ctx,
    p: Pair<Rule>,
    shape: &RegionShape,
    beds: &[(Wall, Range<usize>)],
    dim: usize,
) -> Result<Vec<f64>> {
    let sp = span(&p);
    let inner = p
        .kids()
        .next()
        .ok_or_else(|| ScenarioError::at(cx.src, sp.clone(), "missing direction", None))?;
    let v: Vec<f64> = if inner.as_rule() == Rule::point {
        cx.point(inner, dim)?
    } else {
        let (_, c, _) = slidewave_core::shapes::shape_moments(shape);
        let mut best: Option<(f64, Vec<f64>)> = None;
        for (w, _) in beds {
            match w {
                Wall::Polyline(pts) => {
                    for seg in pts.windows(2) {
                        let (a, b) = (seg[0], seg[1]);
                        let d = [b[0] - a[0], b[1] - a[1]];
                        let len2 = d[0] * d[0] + d[1] * d[1];
                        if len2 == 0.0 {
                            continue;
                        }
                        let t =
                            (((c[0] - a[0]) * d[0] + (c[1] - a[1]) * d[1]) / len2).clamp(0.0, 1.0);
                        let q = [a[0] + t * d[0] - c[0], a[1] + t * d[1] - c[1]];
                        let dist = (q[0] * q[0] + q[1] * q[1]).sqrt();
                        if best.as_ref().is_none_or(|b| dist < b.0) {
                            best = Some((dist, vec![d[0], d[1]]));
                        }
                    }
                }
                Wall::HeightField(h) => {
                    let e = 0.25 * h.cell[0].min(h.cell[1]);
                    let hx = (h.height(c[0] + e, c[1]) - h.height(c[0] - e, c[1])) / (2.0 * e);
                    let hy = (h.height(c[0], c[1] + e) - h.height(c[0], c[1] - e)) / (2.0 * e);
                    best = Some((0.0, vec![-hx, -hy, -(hx * hx + hy * hy)]));
                }
                Wall::Box(_) => {}
            }
        }
        let Some((_, mut d)) = best else {
            return cx.err(
                sp,
                "there is no bathymetry to slide along",
                "add a `bathymetry ...` statement, or give the direction: slides along (1, -1)",
            );
        };
        // Downhill.
        if d[dim - 1] > 0.0 {
            d.iter_mut().for_each(|x| *x = -*x);
        }
        d
    };
    let n = v.iter().map(|x| x * x).sum::<f64>().sqrt();
    if !(n > 0.0 && n.is_finite()) {
        return cx.err(
            sp,
            "the direction of motion is zero (or the bed under the slide is flat)",
            "give the direction of motion: slides along (1, -1)",
        );
    }
    Ok(v.iter().map(|x| x / n).collect())
}

/// The point of a shape farthest along `t` (its leading point): a vertex for polygons, a
/// corner of the bounding box otherwise.
fn leading_point(shape: &RegionShape, t: &[f64], dim: usize) -> Vec<f64> {
    let candidates: Vec<Vec<f64>> = match shape {
        RegionShape::Polygon(p) => p.iter().map(|q| q.to_vec()).collect(),
        _ => {
            let b = shape.bounds(&Aabb::new(&vec![-1e30; dim], &vec![1e30; dim]));
            (0..1usize << dim)
                .map(|m| {
                    (0..dim)
                        .map(|d| if m >> d & 1 == 1 { b.max[d] } else { b.min[d] })
                        .collect()
                })
                .collect()
        }
    };
    candidates
        .into_iter()
        .max_by(|a, b| {
            let pa: f64 = a.iter().zip(t).map(|(x, y)| x * y).sum();
            let pb: f64 = b.iter().zip(t).map(|(x, y)| x * y).sum();
            pa.total_cmp(&pb)
        })
        .unwrap_or_else(|| vec![0.0; dim])
}
