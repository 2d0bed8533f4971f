//! Regions and slides: each inside the domain (a rigid slide by its centre: a symmetry wall
//! may cut it), resolved by enough particles across and not overlapping; and the rigid
//! slides as bodies with their motion, and the `track` statements that follow them.

use super::motion::body_motion;
use super::shapes::overlap;
use super::{Ctx, Frame, MIN_PARTICLES_ACROSS, Statements};
use crate::error::Result;
use slidewave_core::scene::{Gauge, RigidBody};
use std::ops::Range;

/// Checks every region and slide against the domain, the spacing and the others.
pub(super) fn check(cx: &Ctx, st: &Statements, frame: &Frame) -> Result<()> {
    let Statements { slides, rigids, .. } = st;
    let (domain, dim, dp, src) = (&frame.domain, frame.dim, frame.dp, cx.src);
    for (k, (mat, shape, sp)) in slides.iter().enumerate() {
        let b = shape.bounds(domain);
        let tol = 1e-9 * (1.0 + domain.len(0).abs());
        // A rigid slide may be cut by a domain face (a symmetry wall): the body keeps the
        // part inside. Its centre must be inside.
        let rigid = rigids.iter().any(|r| &r.0 == mat);
        let (_, c, _) = slidewave_core::shapes::shape_moments(shape);
        let outside = if rigid {
            (0..dim).any(|d| c[d] < domain.min[d] - tol || c[d] > domain.max[d] + tol)
        } else {
            (0..dim).any(|d| b.min[d] < domain.min[d] - tol || b.max[d] > domain.max[d] + tol)
        };
        if outside {
            return cx.err(
                sp.clone(),
                "this region reaches outside the domain",
                format!("the domain is {:?} to {:?} m", domain.min, domain.max),
            );
        }
        let thinnest = (0..dim).map(|d| b.len(d)).fold(f64::INFINITY, f64::min);
        // Relative slack: a box from 0.25 to 0.45 m is 0.19999999999999998 m thick in floats,
        // and must count as the 4 spacings of 0.05 m that it is.
        if thinnest / dp < MIN_PARTICLES_ACROSS * (1.0 - 1e-9) {
            let shown = (thinnest * 1e9).round() / 1e9;
            return cx.err(sp.clone(), format!("the spacing is too coarse for this region: {:.1} particles across its thinnest extent ({shown} m)", thinnest / dp), format!("use spacing {:.4} m or finer (at least {MIN_PARTICLES_ACROSS} particles across)", thinnest / MIN_PARTICLES_ACROSS));
        }
        for (other, oshape, osp) in slides.iter().take(k) {
            if overlap(shape, oshape, domain, dp, dim) {
                let (l, c) = crate::error::line_col(src, osp.start);
                return cx.err(
                    sp.clone(),
                    format!("this region overlaps the region of `{other}` at line {l}, column {c}"),
                    "regions must not overlap; move or shrink one",
                );
            }
        }
    }

    Ok(())
}

/// The rigid slides as bodies, in the order they are written, with each one's statement span.
pub(super) fn bodies(
    cx: &Ctx,
    st: &Statements,
    frame: &Frame,
) -> Result<(Vec<RigidBody>, Vec<Range<usize>>)> {
    let Statements {
        slides,
        rigids,
        motions,
        beds,
        ..
    } = st;
    let dim = frame.dim;
    let mut spans = Vec::new();
    let mut bodies = Vec::new();
    for (k, (mat, shape, sp)) in slides.iter().enumerate() {
        let Some((_, density, _)) = rigids.iter().find(|r| &r.0 == mat) else {
            continue;
        };
        let Some(block) = motions.get(&k) else {
            return cx.err(
                sp.clone(),
                format!("the rigid slide `{mat}` does not say how it moves"),
                "add a motion: { slides along bathymetry }, { moves along (1, -1) by law a0 1.12 m/s2 terminal 1.70 m/s }, { moves along (1, -1) by table \"motion.csv\" } or { free }",
            );
        };
        let motion = body_motion(cx, block.clone(), shape, beds, dim)?;
        spans.push(sp.clone());
        bodies.push(RigidBody {
            name: mat.clone(),
            density: *density,
            shape: shape.clone(),
            motion,
        });
    }
    Ok((bodies, spans))
}

/// The `track` statements as gauges of the bodies they name.
pub(super) fn tracks(cx: &Ctx, st: &Statements, bodies: &[RigidBody]) -> Result<Vec<Gauge>> {
    let mut out = Vec::new();
    for (name, sp) in &st.track_stmts {
        match bodies.iter().position(|b| &b.name == name) {
            Some(b) => out.push(Gauge::Track(b)),
            None => {
                let known: Vec<&str> = bodies.iter().map(|b| b.name.as_str()).collect();
                return cx.err(
                    sp.clone(),
                    format!("`{name}` is not a rigid slide"),
                    if known.is_empty() {
                        "track follows a rigid slide: material block { rigid ... } and slide block SHAPE { ... }".to_string()
                    } else {
                        format!("rigid slides: {}", known.join(", "))
                    },
                );
            }
        }
    }
    Ok(out)
}
