//! The `set KEY VALUE` statements: numerical settings of the scene, each checked against
//! its range.

use super::{Ctx, span};
use crate::Rule;
use crate::error::Result;
use crate::units::{self, NONE, describe};
use pest::iterators::Pair;
use slidewave_core::scene::{
    Numerics, PairLoops, PressureScheme, ShiftDensity, Shifting, ViscousSolver, WallHeight,
    WallModel,
};
use std::ops::Range;

pub(super) fn set(
    cx: &mut Ctx,
    n: &mut Numerics,
    key: (String, Range<usize>),
    val: Pair<Rule>,
) -> Result<()> {
    let vsp = span(&val);
    if val.as_rule() == Rule::word {
        let word = val.as_str();
        return match (key.0.as_str(), word) {
            ("wall_model", "repulsive") => {
                n.wall_model = WallModel::Repulsive;
                Ok(())
            }
            ("wall_model", "dummy") => {
                n.wall_model = WallModel::Dummy;
                Ok(())
            }
            ("wall_model", _) => cx.err(
                vsp,
                format!("unknown wall model `{word}`"),
                "set wall_model dummy (or repulsive)",
            ),
            ("viscosity", "auto") => {
                n.viscous_solver = ViscousSolver::Auto;
                Ok(())
            }
            ("viscosity", "explicit") => {
                n.viscous_solver = ViscousSolver::Explicit;
                Ok(())
            }
            ("viscosity", "implicit") => {
                n.viscous_solver = ViscousSolver::Implicit;
                Ok(())
            }
            ("viscosity", _) => cx.err(
                vsp,
                format!("unknown viscosity solver `{word}`"),
                "set viscosity implicit (or explicit, auto)",
            ),
            ("shifting", "auto") => {
                n.shifting = Shifting::Auto;
                Ok(())
            }
            ("shifting", "on") => {
                n.shifting = Shifting::On;
                Ok(())
            }
            ("shifting", "off") => {
                n.shifting = Shifting::Off;
                Ok(())
            }
            ("shifting_density", "taylor") => {
                n.shifting_density = ShiftDensity::Taylor;
                Ok(())
            }
            ("shifting_density", "volume") => {
                n.shifting_density = ShiftDensity::Volume;
                Ok(())
            }
            ("shifting_density", _) => cx.err(
                vsp,
                format!("`shifting_density` is taylor or volume, not `{word}`"),
                "set shifting_density volume (or taylor, the default)",
            ),
            ("pair_loops", "list") => {
                n.pair_loops = PairLoops::List;
                Ok(())
            }
            ("pair_loops", "cells") => {
                n.pair_loops = PairLoops::Cells;
                Ok(())
            }
            ("pair_loops", _) => cx.err(
                vsp,
                format!("`pair_loops` is list or cells, not `{word}`"),
                "set pair_loops cells (or list, the default)",
            ),
            ("scheme", "classic") => {
                n.pressure_scheme = PressureScheme::Classic;
                Ok(())
            }
            ("scheme", "riemann") => {
                n.pressure_scheme = PressureScheme::Riemann;
                Ok(())
            }
            ("scheme", _) => cx.err(
                vsp,
                format!("`scheme` is classic or riemann, not `{word}`"),
                "set scheme riemann (or classic)",
            ),
            ("shifting", _) => cx.err(
                vsp,
                format!("`shifting` is on, off or auto, not `{word}`"),
                "set shifting on (or off, auto)",
            ),
            ("wall_height", "reach") => {
                n.wall_height = WallHeight::Reach;
                Ok(())
            }
            ("wall_height", "top") => {
                n.wall_height = WallHeight::Top;
                Ok(())
            }
            ("wall_height", _) => cx.err(
                vsp,
                format!("`wall_height` is reach, top or a height, not `{word}`"),
                "set wall_height top (walls up to the domain top), or reach, or e.g. 1.2 m",
            ),
            _ => cx.err(
                vsp,
                format!("`{}` takes a number", key.0),
                "only wall_model (repulsive, dummy), viscosity (auto, explicit, implicit), shifting (auto, on, off), shifting_density (taylor, volume), pair_loops (list, cells), scheme (classic, riemann) and wall_height (reach, top, or a height) take a word",
            ),
        };
    }
    if [
        "wall_model",
        "viscosity",
        "shifting",
        "shifting_density",
        "pair_loops",
        "scheme",
    ]
    .contains(&key.0.as_str())
    {
        return cx.err(
            vsp,
            format!("{} takes a word, not a number", key.0),
            match key.0.as_str() {
                "wall_model" => "set wall_model dummy",
                "viscosity" => "set viscosity implicit",
                "scheme" => "set scheme riemann",
                "shifting_density" => "set shifting_density volume",
                "pair_loops" => "set pair_loops cells",
                _ => "set shifting on (the coefficient is `set shifting_coef 2`)",
            },
        );
    }
    match key.0.as_str() {
        "cfl" => n.cfl = bounded(cx, val, "cfl", (0.0, 1.0), "set cfl 0.25")?,
        "force_coef" => {
            n.force_coef = bounded(cx, val, "force_coef", (0.0, 1.0), "set force_coef 0.25")?
        }
        "viscous_coef" => {
            n.viscous_coef = bounded(
                cx,
                val,
                "viscous_coef",
                (0.0, 0.5),
                "set viscous_coef 0.125",
            )?
        }
        "sound_speed_factor" => {
            let v = cx.positive(
                val.clone(),
                NONE,
                "sound_speed_factor",
                "set sound_speed_factor 10",
            )?;
            if !(1.0..=1000.0).contains(&v) {
                return cx.err(
                    vsp,
                    format!("sound_speed_factor {v} is outside 1 to 1000 (10 keeps density within about 1%)"),
                    "set sound_speed_factor 10",
                );
            }
            n.sound_speed_factor = v;
        }
        "delta" => {
            let v = cx.expect(val, NONE, "delta", "set delta 0.1")?;
            if !(0.0..=1.0).contains(&v) {
                return cx.err(vsp, "delta must be between 0 and 1", "set delta 0.1");
            }
            n.delta = v;
        }
        "artificial_viscosity" => {
            let v = cx.expect(
                val,
                NONE,
                "artificial_viscosity",
                "set artificial_viscosity 0.01",
            )?;
            if !(0.0..=1.0).contains(&v) {
                return cx.err(
                    vsp,
                    "artificial_viscosity must be between 0 and 1",
                    "set artificial_viscosity 0.01",
                );
            }
            n.artificial_viscosity = v;
        }
        "shifting_coef" => {
            let v = cx.expect(val, NONE, "shifting_coef", "set shifting_coef 2")?;
            if !(v.is_finite() && v > 0.0 && v <= 10.0) {
                return cx.err(
                    vsp,
                    "shifting_coef must be above 0 and at most 10 (1 to 6 are usual)",
                    "set shifting_coef 2 (or `set shifting off`)",
                );
            }
            n.shifting_coef = v;
        }
        "own_pressure_cap" => {
            let v = cx.expect(val, NONE, "own_pressure_cap", "set own_pressure_cap 3")?;
            if !(v.is_finite() && v > 0.0 && v <= 100.0) {
                return cx.err(
                    vsp,
                    "own_pressure_cap must be above 0 and at most 100 (in rho g h; 3 keeps still water as still as without it)",
                    "set own_pressure_cap 3",
                );
            }
            n.own_pressure_cap = Some(v);
        }
        "max_excluded" => {
            let v = cx.expect(val, NONE, "max_excluded", "set max_excluded 1 %")?;
            if !(0.0..=1.0).contains(&v) {
                return cx.err(
                    vsp,
                    "max_excluded is a share of the fluid mass, from 0 % to 100 %",
                    "set max_excluded 1 %",
                );
            }
            n.max_excluded = v;
        }
        "wall_height" => {
            // Any finite height: one below the fluid's top is refused by the builder's
            // placement check, which knows where the fluid is.
            let v = cx.expect(val, units::LENGTH, "wall_height", "set wall_height 1.2 m")?;
            if !v.is_finite() {
                return cx.err(vsp, "wall_height must be finite", "set wall_height 1.2 m");
            }
            n.wall_height = WallHeight::At(v);
        }
        "max_speed" => {
            n.max_speed =
                Some(cx.positive(val, units::SPEED, "max_speed", "set max_speed 3 m/s")?)
        }
        "wall_repulsion" => {
            let sp = span(&val);
            let q = cx.value(val)?;
            if q.dim != units::SPECIFIC_ENERGY || q.value <= 0.0 {
                return cx.err(
                    sp,
                    format!(
                        "wall_repulsion needs a positive squared speed, got {}",
                        describe(q.dim)
                    ),
                    "set wall_repulsion 10 m/s * 1 m/s",
                );
            }
            n.wall_repulsion = Some(q.value);
        }
        other => {
            return cx.err(key.1, format!("unknown setting `{other}`"), "settings: cfl, force_coef, viscous_coef, sound_speed_factor, delta, artificial_viscosity, max_speed, max_excluded, shifting, shifting_coef, shifting_density, pair_loops, own_pressure_cap, scheme, wall_repulsion, wall_model, wall_height, viscosity");
        }
    }
    Ok(())
}

/// A positive number at most `hi` (`lo` is exclusive): the time-step coefficients, above
/// which the explicit scheme is not stable (the acoustic CFL number above 1, the explicit
/// viscous number above 0.5).
fn bounded(
    cx: &Ctx,
    val: Pair<Rule>,
    what: &str,
    (lo, hi): (f64, f64),
    example: &str,
) -> Result<f64> {
    let sp = span(&val);
    let v = cx.expect(val, NONE, what, example)?;
    if !(v > lo && v <= hi) {
        return cx.err(
            sp,
            format!("{what} must be above {lo} and at most {hi}, got {v}"),
            format!("for example `{example}`"),
        );
    }
    Ok(v)
}
