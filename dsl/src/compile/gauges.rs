//! Gauges and profiles: the `gauge` statements (surface and pressure, inside the domain;
//! `gauge front`, the surge front along x)
//! and the `profile` statements (a surface line over x at chosen times), read once the
//! dimension and the domain are known.

use super::{Ctx, Frame, Kids, Statements, span};
use crate::Rule;
use crate::error::{Result, ScenarioError};
use crate::units::{self, NONE};
use slidewave_core::geometry::wall_distance;
use slidewave_core::real::Vector;
use slidewave_core::scene::{FluidMaterial, Gauge, Profile, Wall};
use std::ops::Range;

/// The surface and pressure gauges, in the order written, with each one's statement span.
pub(super) fn gauges(
    cx: &Ctx,
    st: &Statements,
    frame: &Frame,
) -> Result<(Vec<Gauge>, Vec<Range<usize>>)> {
    let (domain, dim, src) = (&frame.domain, frame.dim, cx.src);
    let mut out = Vec::new();
    let mut spans = Vec::new();
    for st in st.gauge_stmts.iter().cloned() {
        let sp = span(&st);
        let mut it = st.kids();
        let first = it.next();
        if first
            .as_ref()
            .is_some_and(|k| k.as_rule() == Rule::front_gauge)
        {
            spans.push(sp.clone());
            out.push(Gauge::Front);
            continue;
        }
        let kind = first
            .map(|k| k.as_str().trim().to_string())
            .unwrap_or_default();
        let at = it
            .next()
            .ok_or_else(|| ScenarioError::at(src, sp.clone(), "missing position", None))?;
        let pos = match at.as_rule() {
            Rule::x_eq => {
                if dim != 2 || kind != "surface" {
                    return cx.err(
                        span(&at),
                        "`at x = ...` is for surface gauges in 2D",
                        if dim == 3 {
                            "in 3D write `gauge surface at (x, y)`"
                        } else {
                            "a pressure gauge needs a point: `gauge pressure at (x, z)`"
                        },
                    );
                }
                let e = at
                    .kids()
                    .next()
                    .ok_or_else(|| ScenarioError::at(src, sp.clone(), "missing x", None))?;
                vec![cx.expect(
                    e,
                    units::LENGTH,
                    "the gauge position",
                    "gauge surface at x = 1.5 m",
                )?]
            }
            _ => {
                let n = if kind == "surface" { dim - 1 } else { dim };
                cx.point(at, n)?
            }
        };
        let inside = pos
            .iter()
            .enumerate()
            .all(|(d, v)| *v >= domain.min[d] && *v <= domain.max[d]);
        if !inside {
            return cx.err(
                sp,
                "this gauge is outside the domain",
                format!("the domain is {:?} to {:?} m", domain.min, domain.max),
            );
        }
        spans.push(sp.clone());
        out.push(if kind == "surface" {
            Gauge::Surface(pos)
        } else {
            Gauge::Pressure(pos)
        });
    }
    Ok((out, spans))
}

/// Refuses a pressure gauge more than half a spacing inside a solid (the bed or a wall of
/// the scene): no fluid particle comes within its reach, and it would write empty values
/// for the whole run. A gauge on the solid's surface, as a bottom pressure sensor is, passes.
pub(super) fn outside_solids(
    cx: &Ctx,
    gauges: &[Gauge],
    spans: &[Range<usize>],
    walls: &[Wall],
    dp: f64,
) -> Result<()> {
    let depth_in = |p: &[f64]| -> f64 {
        let d = |w: &Wall| match p.len() {
            2 => wall_distance(w, &Vector::<f64, 2>::from_column_slice(p)),
            _ => wall_distance(w, &Vector::<f64, 3>::from_column_slice(p)),
        };
        -walls.iter().map(d).fold(f64::INFINITY, f64::min)
    };
    for (g, sp) in gauges.iter().zip(spans) {
        let Gauge::Pressure(p) = g else { continue };
        let depth = depth_in(p);
        if depth > 0.5 * dp {
            return cx.err(
                sp.clone(),
                format!(
                    "this pressure gauge is {depth:.4} m inside a solid (the bed or a wall): no fluid reaches it"
                ),
                "move it into the water, or onto the solid's surface (within half a spacing)",
            );
        }
    }
    Ok(())
}

/// The profiles, in the order written, with each one's statement span.
pub(super) fn profiles(
    cx: &Ctx,
    st: &Statements,
    frame: &Frame,
    fluids: &[FluidMaterial],
) -> Result<(Vec<Profile>, Vec<Range<usize>>)> {
    let (domain, duration, src) = (&frame.domain, frame.duration, cx.src);
    let find = |fluids: &[FluidMaterial], name: &str| fluids.iter().position(|f| f.name == name);
    let mut out = Vec::new();
    let mut spans = Vec::new();
    for st in st.profile_stmts.iter().cloned() {
        let sp = span(&st);
        let mut from = None;
        let mut to = None;
        let mut y = 0.0;
        let mut points = None;
        let mut times = Vec::new();
        let mut material = None;
        let mut kids = Vec::new();
        for p in st.kids() {
            if p.as_rule() == Rule::water_material {
                let Some(id) = p.kids().next() else { continue };
                let name = id.as_str();
                match find(fluids, name) {
                    Some(m) => material = Some(m),
                    None => {
                        let known: Vec<&str> = fluids.iter().map(|f| f.name.as_str()).collect();
                        return cx.err(
                            span(&id),
                            format!("undefined material `{name}`"),
                            format!("materials: {}", known.join(", ")),
                        );
                    }
                }
            } else {
                kids.push(p);
            }
        }
        for (k, p) in kids.into_iter().enumerate() {
            match (k, p.as_rule()) {
                (_, Rule::y_eq) => {
                    let e = p
                        .kids()
                        .next()
                        .ok_or_else(|| ScenarioError::at(src, sp.clone(), "missing y", None))?;
                    y = cx.expect(e, units::LENGTH, "the profile's y", "y = 0.2 m")?;
                }
                (0, _) => {
                    from =
                        Some(cx.expect(p, units::LENGTH, "the profile start", "from x = 0.5 m")?)
                }
                (1, _) => to = Some(cx.expect(p, units::LENGTH, "the profile end", "to 4.0 m")?),
                (_, _) if points.is_none() => {
                    let psp = span(&p);
                    let n = cx.expect(p, NONE, "the number of points", "points 40")?;
                    if !(2.0..=100_000.0).contains(&n) || n.fract() != 0.0 {
                        return cx.err(
                            psp,
                            format!("points must be a whole number from 2 to 100000, got {n}"),
                            "points 40",
                        );
                    }
                    points = Some(n as usize);
                }
                _ => {
                    let psp = span(&p);
                    let t = cx.expect(p, units::TIME, "a profile time", "at t = 0.5 s, 1.0 s")?;
                    if t < 0.0 || t > duration {
                        return cx.err(
                            psp,
                            format!("profile time {t} s is outside the run (0 to {duration} s)"),
                            "pick times within the duration",
                        );
                    }
                    times.push(t);
                }
            }
        }
        let (from, to, points) = match (from, to, points) {
            (Some(a), Some(b), Some(n)) => (a, b, n),
            _ => {
                return cx.err(
                    sp,
                    "incomplete profile",
                    "profile surface from x = 0.5 m to 4.0 m points 40 at t = 0.5 s",
                );
            }
        };
        if from >= to || from < domain.min[0] || to > domain.max[0] {
            return cx.err(
                sp,
                "the profile's x range must be increasing and inside the domain",
                format!(
                    "the domain spans x = {} to {} m",
                    domain.min[0], domain.max[0]
                ),
            );
        }
        spans.push(sp.clone());
        out.push(Profile {
            from,
            to,
            points,
            y,
            times,
            material,
        });
    }
    Ok((out, spans))
}
