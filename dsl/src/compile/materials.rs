//! Materials: the `material` statements (newtonian, bingham, granular, rigid) read with their
//! properties and defaults, then the fluids of the scene resolved with the regions that use
//! them (`water level` defaults to plain water), and notes on materials left unused.

use super::{Ctx, DEFAULT_WATER, Frame, Kids, Statements, span};
use crate::Rule;
use crate::error::{Result, ScenarioError};
use crate::units;
use pest::iterators::Pair;
use slidewave_core::scene::{
    Bingham, FluidMaterial, FluidRegion, Friction, MuI, PoreWater, RegionShape,
};
use std::ops::Range;

/// A fluid material with the span of its statement and of its name.
pub(super) struct Material {
    pub fluid: FluidMaterial,
    pub span: Range<usize>,
    pub name_span: Range<usize>,
}

/// A rigid material: name, density, statement span, name span.
pub(super) type Rigid = (String, f64, Range<usize>, Range<usize>);

/// The scene's fluids, its fluid regions and each region's statement span.
pub(super) type Fluids = (Vec<FluidMaterial>, Vec<FluidRegion>, Vec<Range<usize>>);

/// What a `material` statement defines.
pub(super) enum Read {
    Fluid(Material),
    Rigid(Rigid),
}

/// Reads one `material` statement; the defaults it relies on go to `defaults`.
pub(super) fn read(cx: &Ctx, st: Pair<Rule>, defaults: &mut Vec<String>) -> Result<Read> {
    let src = cx.src;
    let sp = span(&st);
    let mut it = st.kids();
    let mut next = || it.next();
    let id = next().ok_or_else(|| ScenarioError::at(src, sp.clone(), "missing name", None))?;
    let kind = next()
        .map(|k| (k.as_str().trim().to_string(), span(&k)))
        .unwrap_or_default();
    if kind.0 == "rigid" {
        let mut density = None;
        for prop in it.by_ref() {
            let mut pi = prop.clone().kids();
            let key = pi
                .next()
                .map(|k| k.as_str().to_string())
                .unwrap_or_default();
            let val = pi
                .next()
                .ok_or_else(|| ScenarioError::at(src, span(&prop), "missing value", None))?;
            if key != "density" {
                return cx.err(
                    span(&prop),
                    format!("unknown property `{key}` of a rigid material"),
                    "a rigid material has a density only: material block { rigid density 2000 kg/m3 }",
                );
            }
            density = Some(cx.positive(val, units::DENSITY, "density", "density 2000 kg/m3")?);
        }
        let Some(density) = density else {
            return cx.err(
                sp,
                "a material needs a density",
                "material block { rigid density 2000 kg/m3 }",
            );
        };
        return Ok(Read::Rigid((
            id.as_str().to_string(),
            density,
            sp,
            span(&id),
        )));
    }
    let bingham = kind.0 == "bingham";
    let granular = kind.0 == "granular";
    let plastic = bingham || granular;
    let (mut density, mut viscosity, mut yield_stress, mut m, mut eta_max) =
        (None, None, None, None, None);
    let (mut friction, mut cohesion) = (None, None);
    // The mu(I) rate dependence: its grain diameter switches it on.
    let (mut grain, mut mu_i_props) = (None, MuIProps::default());
    for prop in it.by_ref() {
        let mut pi = prop.clone().kids();
        let key = pi
            .next()
            .map(|k| k.as_str().to_string())
            .unwrap_or_default();
        let val = pi
            .next()
            .ok_or_else(|| ScenarioError::at(src, span(&prop), "missing value", None))?;
        match (key.as_str(), bingham, granular) {
            ("density", _, _) => {
                density = Some(cx.positive(val, units::DENSITY, "density", "density 1000 kg/m3")?)
            }
            ("viscosity", _, _) => {
                let vsp = span(&val);
                let v = cx.expect(val, units::VISCOSITY, "viscosity", "viscosity 1.0e-3 Pa.s")?;
                if v < 0.0 || (plastic && v == 0.0) {
                    return cx.err(
                        vsp,
                        "viscosity must be positive (zero is allowed only for a newtonian fluid)",
                        "viscosity 0.15 Pa.s",
                    );
                }
                viscosity = Some(v);
            }
            ("yield_stress", true, _) => {
                yield_stress = Some(cx.positive(
                    val,
                    units::PRESSURE,
                    "yield_stress",
                    "yield_stress 750 Pa",
                )?)
            }
            ("friction_angle", _, true) => {
                let vsp = span(&val);
                let phi = cx.expect(val, units::NONE, "friction_angle", "friction_angle 30 deg")?;
                if !(phi > 0.0 && phi < std::f64::consts::FRAC_PI_2) {
                    return cx.err(
                        vsp,
                        format!(
                            "friction_angle must lie strictly between 0 and 90 deg, got {:.4} deg",
                            phi.to_degrees()
                        ),
                        "write the angle with its unit: friction_angle 30 deg (a bare number is radians)",
                    );
                }
                friction = Some(phi.to_degrees());
            }
            ("grain_diameter", _, true) => {
                grain = Some(cx.positive(
                    val,
                    units::LENGTH,
                    "grain_diameter",
                    "grain_diameter 1.5 mm",
                )?)
            }
            ("grain_density", _, true) => {
                mu_i_props.grain_density = Some(cx.positive(
                    val,
                    units::DENSITY,
                    "grain_density",
                    "grain_density 2500 kg/m3",
                )?)
            }
            ("limit_friction_angle", _, true) => {
                let vsp = span(&val);
                let a = cx.expect(
                    val,
                    units::NONE,
                    "limit_friction_angle",
                    "limit_friction_angle 32.76 deg",
                )?;
                mu_i_props.limit = Some((a, vsp));
            }
            ("reference_inertial_number", _, true) => {
                mu_i_props.i0 = Some(cx.positive(
                    val,
                    units::NONE,
                    "reference_inertial_number",
                    "reference_inertial_number 0.279",
                )?)
            }
            ("cohesion", _, true) => {
                let vsp = span(&val);
                let c = cx.expect(val, units::PRESSURE, "cohesion", "cohesion 100 Pa")?;
                if c < 0.0 {
                    return cx.err(
                        vsp,
                        format!("cohesion must be zero or positive, got {c}"),
                        "cohesion 0 Pa for clean sand or beads",
                    );
                }
                cohesion = Some(c);
            }
            ("regularisation", _, _) if plastic => {
                m = Some(cx.positive(
                    val,
                    units::TIME,
                    "regularisation (Papanastasiou m)",
                    "regularisation 100 s",
                )?)
            }
            ("max_viscosity", _, _) if plastic => {
                eta_max = Some(cx.positive(
                    val,
                    units::VISCOSITY,
                    "max_viscosity",
                    "max_viscosity 1000 Pa.s",
                )?)
            }
            (other, false, false) => {
                return cx.err(
                    span(&prop),
                    format!("unknown property `{other}` of a newtonian material"),
                    "properties: density, viscosity",
                );
            }
            (other, true, _) => {
                return cx.err(
                    span(&prop),
                    format!("unknown property `{other}` of a bingham material"),
                    "properties: density, viscosity, yield_stress, regularisation, max_viscosity",
                );
            }
            (other, _, true) => {
                return cx.err(
                    span(&prop),
                    format!("unknown property `{other}` of a granular material"),
                    "properties: density, friction_angle, cohesion, viscosity, regularisation, max_viscosity, grain_diameter, grain_density, limit_friction_angle, reference_inertial_number",
                );
            }
        }
    }
    let density = match density {
        Some(d) => d,
        None => {
            return cx.err(
                sp,
                "a material needs a density",
                "material water { newtonian density 1000 kg/m3 viscosity 1e-3 Pa.s }",
            );
        }
    };
    let name = id.as_str();
    let plastic_law =
        |ty: f64, friction: Option<Friction>, max_default: f64, defaults: &mut Vec<String>| {
            if m.is_none() {
                defaults.push(format!(
                    "{name}: regularisation {} s",
                    Bingham::DEFAULT_REGULARISATION
                ));
            }
            if eta_max.is_none() {
                defaults.push(format!("{name}: max_viscosity {max_default} Pa.s"));
            }
            Bingham {
                yield_stress: ty,
                regularisation: m.unwrap_or(Bingham::DEFAULT_REGULARISATION),
                max_viscosity: eta_max.unwrap_or(max_default),
                friction,
            }
        };
    let bingham = if bingham {
        let (Some(ty), Some(_)) = (yield_stress, viscosity) else {
            return cx.err(sp, "a bingham material needs a viscosity and a yield_stress", "material sand { bingham density 1950 kg/m3 viscosity 0.15 Pa.s yield_stress 750 Pa }");
        };
        Some(plastic_law(
            ty,
            None,
            Bingham::DEFAULT_MAX_VISCOSITY,
            defaults,
        ))
    } else if granular {
        let Some(angle_deg) = friction else {
            return cx.err(
                sp,
                "a granular material needs a friction_angle",
                "material beads { granular density 1951 kg/m3 friction_angle 30 deg }",
            );
        };
        if cohesion.is_none() {
            defaults.push(format!("{name}: cohesion 0 Pa"));
        }
        if viscosity.is_none() {
            defaults.push(format!(
                "{name}: viscosity {} Pa.s (the rate part of the stress, small beside the friction)",
                Friction::DEFAULT_VISCOSITY
            ));
            viscosity = Some(Friction::DEFAULT_VISCOSITY);
        }
        let mu_i = match grain {
            Some(d) => Some(mu_of_i(
                cx,
                (name, angle_deg, density, d),
                mu_i_props,
                defaults,
            )?),
            None => {
                if let Some((_, vsp)) = mu_i_props.limit {
                    return cx.err(
                        vsp,
                        "limit_friction_angle belongs to the mu(I) rheology, which needs a grain_diameter",
                        "add grain_diameter 1.5 mm, or leave limit_friction_angle out",
                    );
                }
                if mu_i_props.grain_density.is_some() || mu_i_props.i0.is_some() {
                    return cx.err(
                        sp.clone(),
                        "grain_density and reference_inertial_number belong to the mu(I) rheology, which needs a grain_diameter",
                        "add grain_diameter 1.5 mm, or leave them out",
                    );
                }
                None
            }
        };
        // The pore water is the scene's water below its level; `resolve` fills it in.
        let friction = Friction {
            angle_deg,
            pore_water: None,
            mu_i,
        };
        Some(plastic_law(
            cohesion.unwrap_or(0.0),
            Some(friction),
            Friction::DEFAULT_MAX_VISCOSITY,
            defaults,
        ))
    } else {
        None
    };
    if let Some(b) = &bingham
        && b.max_viscosity < viscosity.unwrap_or(0.0)
    {
        return cx.err(
            sp,
            "max_viscosity is below the plastic viscosity",
            "max_viscosity must be at least the viscosity",
        );
    }
    Ok(Read::Fluid(Material {
        fluid: FluidMaterial {
            name: id.as_str().to_string(),
            density,
            viscosity: viscosity.unwrap_or(0.0),
            bingham,
        },
        span: sp,
        name_span: span(&id),
    }))
}

/// The fluids and the fluid regions: the fluid materials in order, each non-rigid slide as a
/// region of its material, then the water below its level (plain water unless the scenario
/// defines `water` or names another material). Returns the fluids, the regions and each
/// region's statement span.
pub(super) fn resolve(
    cx: &Ctx,
    st: &Statements,
    frame: &Frame,
    defaults: &mut Vec<String>,
) -> Result<Fluids> {
    let Statements {
        materials,
        rigids,
        slides,
        motions,
        water,
        ..
    } = st;
    let (domain, dim, dp) = (&frame.domain, frame.dim, frame.dp);
    let whole = frame.whole.clone();
    let mut fluids: Vec<FluidMaterial> = materials.iter().map(|m| m.fluid.clone()).collect();
    let find = |fluids: &[FluidMaterial], name: &str| fluids.iter().position(|f| f.name == name);
    let mut regions = Vec::new();
    let mut region_spans = Vec::new();
    for (k, (mat, shape, sp)) in slides.iter().enumerate() {
        if rigids.iter().any(|r| &r.0 == mat) {
            continue;
        }
        if let Some(m) = motions.get(&k) {
            return cx.err(
                span(m),
                format!("`{mat}` is a fluid; only a rigid slide takes a motion"),
                "declare the material rigid: material block { rigid density 2000 kg/m3 }, or drop the { ... }",
            );
        }
        let m = match find(&fluids, mat) {
            Some(m) => m,
            None => {
                let known: Vec<&str> = fluids
                    .iter()
                    .map(|f| f.name.as_str())
                    .chain(rigids.iter().map(|r| r.0.as_str()))
                    .collect();
                return cx.err(
                    sp.clone(),
                    format!("undefined material `{mat}`"),
                    if known.is_empty() {
                        "define it with `material NAME { newtonian density ... }` first".to_string()
                    } else {
                        format!("materials: {}", known.join(", "))
                    },
                );
            }
        };
        regions.push(FluidRegion {
            material: m,
            shape: shape.clone(),
        });
        region_spans.push(sp.clone());
    }
    if let Some((level, mat, sp)) = water {
        let m = match mat {
            Some((name, msp)) => match find(&fluids, name) {
                Some(m) => m,
                None => {
                    return cx.err(
                        msp.clone(),
                        format!("undefined material `{name}`"),
                        "define it with `material NAME { newtonian density ... }`",
                    );
                }
            },
            None => match find(&fluids, "water") {
                Some(m) => m,
                None => {
                    defaults.push(format!(
                        "material water {{ newtonian density {} kg/m3 viscosity {} Pa.s }}",
                        DEFAULT_WATER.0, DEFAULT_WATER.1
                    ));
                    fluids.push(FluidMaterial {
                        name: "water".into(),
                        density: DEFAULT_WATER.0,
                        viscosity: DEFAULT_WATER.1,
                        bingham: None,
                    });
                    fluids.len() - 1
                }
            },
        };
        if *level <= domain.min[dim - 1] {
            return cx.err(
                sp.clone(),
                "the water level is at or below the bottom of the domain",
                "raise the level or lower the domain",
            );
        }
        let filled = slidewave_core::geometry::filled_level(*level, dp);
        let floor = domain.min[dim - 1];
        if filled <= floor + 1e-9 * dp {
            // Else the builder finds no particle to place and cannot say where.
            return cx.err(
                sp.clone(),
                format!(
                    "no particle layer fits below the water level {level} m at spacing {dp} m (the lattice's layers stand at odd multiples of {} m)",
                    0.5 * dp
                ),
                format!(
                    "check the spacing: {:.4} m or finer gives four layers of water",
                    (level - floor) / 4.0
                ),
            );
        }
        if (filled - level).abs() > 1e-9 * dp.max(level.abs()) {
            defaults.push(format!(
                "note: water level {level} m fills to {filled:.6} m on the particle lattice (spacing {dp} m: levels fill in whole spacings); the initial pressure starts from {filled:.6} m"
            ));
        }
        regions.push(FluidRegion {
            material: m,
            shape: RegionShape::BelowLevel(*level),
        });
        region_spans.push(sp.clone());
        // The grains' pores hold this water: hydrostatic from the level the lattice filled,
        // where the initial pressure starts, so that a mass at rest carries its buoyant weight.
        let pore = PoreWater {
            level: filled,
            density: fluids[m].density,
        };
        for f in fluids.iter_mut() {
            if let Some(fr) = f.bingham.as_mut().and_then(|b| b.friction.as_mut()) {
                fr.pore_water = Some(pore);
            }
        }
    }
    for f in &fluids {
        if f.bingham
            .is_some_and(|b| b.friction.is_some_and(|fr| fr.pore_water.is_none()))
        {
            defaults.push(format!(
                "note: granular material {} is dry: the scenario has no `water level`, so its grains carry the whole pressure (no pore water)",
                f.name
            ));
        }
    }
    for r in rigids {
        if !slides.iter().any(|s| s.0 == r.0) {
            let (line, _) = crate::error::line_col(cx.src, r.2.start);
            defaults.push(format!(
                "note: material {} (line {line}) is defined but not used",
                r.0
            ));
        }
    }
    if regions.is_empty() {
        return cx.err(
            whole,
            "the scenario has no fluid",
            "add `water level ...` or a `region MATERIAL SHAPE`",
        );
    }
    for m in materials {
        if !regions
            .iter()
            .any(|r| fluids[r.material].name == m.fluid.name)
        {
            let (line, _) = crate::error::line_col(cx.src, m.span.start);
            defaults.push(format!(
                "note: material {} (line {line}) is defined but not used",
                m.fluid.name
            ));
        }
    }

    Ok((fluids, regions, region_spans))
}

/// The properties of a granular material's mu(I) law other than its grain diameter, as
/// written (the limit angle with the span of its value).
#[derive(Default)]
struct MuIProps {
    grain_density: Option<f64>,
    limit: Option<(f64, Range<usize>)>,
    i0: Option<f64>,
}

/// The mu(I) rate dependence of a granular material (`scene::MuI`) from its properties, with
/// the defaults of Jop, Forterre & Pouliquen (2006) recorded in `defaults`: the grains'
/// density that of the material, mu_2 = tan(phi) + 0.26, I_0 = 0.279. The limit angle must
/// lie above phi and below 90 degrees.
fn mu_of_i(
    cx: &Ctx,
    (name, angle_deg, density, grain_diameter): (&str, f64, f64, f64),
    MuIProps {
        grain_density,
        limit,
        i0,
    }: MuIProps,
    defaults: &mut Vec<String>,
) -> Result<MuI> {
    let grain_density = grain_density.unwrap_or_else(|| {
        defaults.push(format!(
            "{name}: grain_density {density} kg/m3 (the material's; give the solid's, e.g. 2500 kg/m3 for glass)"
        ));
        density
    });
    let limit_angle_deg = match limit {
        Some((a, vsp)) => {
            let deg = a.to_degrees();
            if !(deg > angle_deg && deg < 90.0) {
                return cx.err(
                    vsp,
                    format!(
                        "limit_friction_angle must lie between the friction_angle ({} deg) and 90 deg, got {deg:.4} deg",
                        // The angle as written, not its round trip through radians.
                        (angle_deg * 1e9).round() / 1e9
                    ),
                    "write the angle with its unit: limit_friction_angle 32.76 deg (a bare number is radians)",
                );
            }
            deg
        }
        None => {
            let deg = (angle_deg.to_radians().tan() + MuI::DEFAULT_MU_RISE)
                .atan()
                .to_degrees();
            defaults.push(format!(
                "{name}: limit_friction_angle {deg:.2} deg (tan of it {} above tan(friction_angle))",
                MuI::DEFAULT_MU_RISE
            ));
            deg
        }
    };
    let i0 = i0.unwrap_or_else(|| {
        defaults.push(format!(
            "{name}: reference_inertial_number {}",
            MuI::DEFAULT_I0
        ));
        MuI::DEFAULT_I0
    });
    Ok(MuI {
        grain_diameter,
        grain_density,
        limit_angle_deg,
        i0,
    })
}
