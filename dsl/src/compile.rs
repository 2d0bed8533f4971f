//! From the parse tree to a checked `Scene`: statement semantics, defaults, geometry checks.

use crate::Rule;
use crate::error::{Result, ScenarioError};
use crate::eval::{Env, eval};
use crate::files::{read_esri_ascii, read_transect, read_xyz};
use crate::units::{self, Dim, NONE, Quantity, describe};
use pest::iterators::Pair;
use slidewave_core::kernel::KernelKind;
use slidewave_core::scene::{
    Aabb, Bingham, BodyMotion, DomainWall, FluidMaterial, FluidRegion, Gauge, Numerics,
    OutputSettings, PrescribedLaw, PressureScheme, Profile, RegionShape, RigidBody, Scene,
    SceneError, Shifting, ViscousSolver, Wall, WallModel,
};
use std::collections::HashMap;
use std::ops::Range;
use std::path::{Path, PathBuf};

/// Default water when a scenario uses `water level` without declaring a material.
pub const DEFAULT_WATER: (f64, f64) = (1000.0, 1.0e-3);
/// Default gravity (m/s2).
pub const DEFAULT_GRAVITY: f64 = 9.81;
/// Fewest particles a slide must have across its thinnest extent.
pub const MIN_PARTICLES_ACROSS: f64 = 4.0;

/// Options of a compilation.
#[derive(Clone, Debug)]
pub struct CompileOptions {
    /// Directory that file names in the scenario are relative to.
    pub base_dir: PathBuf,
    /// Spacing that replaces the scenario's (m).
    pub spacing: Option<f64>,
    /// Largest particle count accepted.
    pub max_particles: u64,
}

impl Default for CompileOptions {
    fn default() -> Self {
        CompileOptions {
            base_dir: PathBuf::from("."),
            spacing: None,
            max_particles: 20_000_000,
        }
    }
}

/// A compiled scenario.
#[derive(Clone, Debug)]
pub struct Scenario {
    /// The scene for the core.
    pub scene: Scene,
    /// Precision the scenario asks for ("f32" or "f64"), if it says.
    pub precision: Option<String>,
    /// Defaults that were applied, for `check` to show.
    pub defaults: Vec<String>,
}

struct Ctx<'s> {
    src: &'s str,
    env: Env,
    seen: HashMap<&'static str, Range<usize>>,
    opts: &'s CompileOptions,
}

/// Iterator over the children of a pair, keyword tokens skipped.
type KidsIter<'i> =
    std::iter::Filter<pest::iterators::Pairs<'i, Rule>, fn(&Pair<'i, Rule>) -> bool>;

/// Children of a pair without the keyword tokens (rules `k_*`).
trait Kids<'i> {
    fn kids(self) -> KidsIter<'i>;
}

impl<'i> Kids<'i> for Pair<'i, Rule> {
    fn kids(self) -> KidsIter<'i> {
        fn not_keyword(p: &Pair<'_, Rule>) -> bool {
            !format!("{:?}", p.as_rule()).starts_with("k_")
        }
        self.into_inner()
            .filter(not_keyword as fn(&Pair<'i, Rule>) -> bool)
    }
}

fn span(p: &Pair<Rule>) -> Range<usize> {
    p.as_span().start()..p.as_span().end()
}

impl<'s> Ctx<'s> {
    fn err<T>(
        &self,
        sp: Range<usize>,
        msg: impl Into<String>,
        help: impl Into<String>,
    ) -> Result<T> {
        Err(ScenarioError::at(self.src, sp, msg, Some(help.into())))
    }

    fn once(&mut self, key: &'static str, p: &Pair<Rule>) -> Result<()> {
        if let Some(prev) = self.seen.get(key) {
            let (l, c) = crate::error::line_col(self.src, prev.start);
            return self.err(
                span(p),
                format!("`{key}` is given twice"),
                format!("the first is at line {l}, column {c}; keep one"),
            );
        }
        self.seen.insert(key, span(p));
        Ok(())
    }

    fn value(&self, p: Pair<Rule>) -> Result<Quantity> {
        eval(self.src, &self.env, p)
    }

    fn expect(&self, p: Pair<Rule>, dim: Dim, what: &str, example: &str) -> Result<f64> {
        let sp = span(&p);
        let q = self.value(p)?;
        if q.dim != dim {
            return self.err(
                sp,
                format!("{what} needs {}, got {}", describe(dim), describe(q.dim)),
                format!("for example `{example}`"),
            );
        }
        Ok(q.value)
    }

    fn positive(&self, p: Pair<Rule>, dim: Dim, what: &str, example: &str) -> Result<f64> {
        let sp = span(&p);
        let v = self.expect(p, dim, what, example)?;
        if v <= 0.0 {
            return self.err(
                sp,
                format!("{what} must be positive, got {v}"),
                format!("for example `{example}`"),
            );
        }
        Ok(v)
    }

    /// A point: lengths, or plain numbers read as metres.
    fn point(&self, p: Pair<Rule>, n: usize) -> Result<Vec<f64>> {
        let sp = span(&p);
        let mut out = Vec::new();
        for e in p.kids() {
            let esp = span(&e);
            let q = self.value(e)?;
            if q.dim != units::LENGTH && q.dim != NONE {
                return self.err(
                    esp,
                    format!("a coordinate needs a length, got {}", describe(q.dim)),
                    "write metres, e.g. (1.5, 0.2) or (1.5 m, 20 cm)",
                );
            }
            out.push(q.value);
        }
        if out.len() != n {
            return self.err(
                sp,
                format!(
                    "this point has {} coordinates; a {n}D scene needs {n}",
                    out.len()
                ),
                if n == 2 {
                    "write (x, z)"
                } else {
                    "write (x, y, z)"
                },
            );
        }
        Ok(out)
    }

    fn points2(&self, it: impl Iterator<Item = Pair<'s, Rule>>) -> Result<Vec<[f64; 2]>> {
        it.map(|p| self.point(p, 2).map(|v| [v[0], v[1]])).collect()
    }
}

/// A `water level` statement: level, the material named with `of`, and its span.
type WaterLevel = (f64, Option<(String, Range<usize>)>, Range<usize>);

struct Material {
    fluid: FluidMaterial,
    span: Range<usize>,
}

/// Compiles a parsed `file` into a scenario.
pub fn compile(src: &str, file: Pair<Rule>, opts: &CompileOptions) -> Result<Scenario> {
    let mut cx = Ctx {
        src,
        env: Env::new(),
        seen: HashMap::new(),
        opts,
    };
    let mut defaults = Vec::new();
    let mut name = None;
    let mut dimension: Option<(usize, Range<usize>)> = None;
    let mut precision = None;
    let mut spacing: Option<(f64, Range<usize>)> = None;
    let mut duration = None;
    let mut gravity = None;
    let mut numerics = Numerics::default();
    let mut output = OutputSettings::default();
    let mut domain: Option<(Aabb, Vec<String>, Range<usize>)> = None;
    let mut beds: Vec<(Wall, Range<usize>)> = Vec::new();
    let mut materials: Vec<Material> = Vec::new();
    let mut slides: Vec<(String, RegionShape, Range<usize>)> = Vec::new();
    // How each slide moves, when it says (index into `slides`).
    let mut motions: HashMap<usize, Pair<Rule>> = HashMap::new();
    // Rigid materials: name, density, statement span.
    let mut rigids: Vec<(String, f64, Range<usize>)> = Vec::new();
    let mut track_stmts: Vec<(String, Range<usize>)> = Vec::new();
    // (level, material named with `of`, statement span)
    let mut water: Option<WaterLevel> = None;
    // Gauges are resolved after the dimension is known.
    let mut gauge_stmts = Vec::new();
    let mut profile_stmts = Vec::new();

    let dim_of = |d: &Option<(usize, Range<usize>)>, cx: &Ctx, p: &Pair<Rule>| -> Result<usize> {
        match d {
            Some((d, _)) => Ok(*d),
            None => cx.err(
                span(p),
                "this statement needs the dimension first",
                "put `dimension 2` or `dimension 3` near the top",
            ),
        }
    };

    for st in file.kids() {
        let sp = span(&st);
        let rule = st.as_rule();
        let st_for_err = st.clone();
        let mut it = st.kids();
        let mut next = || it.next();
        match rule {
            Rule::EOI => {}
            Rule::scenario_st => {
                cx.once("scenario", &st_for_err)?;
                let s = next()
                    .and_then(|s| s.kids().next())
                    .map(|t| t.as_str().to_string())
                    .unwrap_or_default();
                if s.trim().is_empty() {
                    return cx.err(
                        sp,
                        "the scenario name is empty",
                        "write `scenario \"my-site\"`",
                    );
                }
                name = Some(s);
            }
            Rule::dimension_st => {
                cx.once("dimension", &st_for_err)?;
                let p = next()
                    .ok_or_else(|| ScenarioError::at(src, sp.clone(), "missing value", None))?;
                let psp = span(&p);
                let v = cx.expect(p, NONE, "dimension", "dimension 2")?;
                if v != 2.0 && v != 3.0 {
                    return cx.err(
                        psp,
                        format!("dimension must be 2 or 3, got {v}"),
                        "write `dimension 2` or `dimension 3`",
                    );
                }
                dimension = Some((v as usize, sp));
            }
            Rule::precision_st => {
                cx.once("precision", &st_for_err)?;
                let p = next()
                    .map(|p| (p.as_str().to_string(), span(&p)))
                    .unwrap_or_default();
                if p.0 != "f32" && p.0 != "f64" {
                    return cx.err(
                        p.1,
                        format!("unknown precision `{}`", p.0),
                        "write `precision f32` or `precision f64`",
                    );
                }
                precision = Some(p.0);
            }
            Rule::spacing_st => {
                cx.once("spacing", &st_for_err)?;
                let p = next()
                    .ok_or_else(|| ScenarioError::at(src, sp.clone(), "missing value", None))?;
                spacing = Some((
                    cx.positive(p, units::LENGTH, "spacing", "spacing 0.01 m")?,
                    sp,
                ));
            }
            Rule::duration_st => {
                cx.once("duration", &st_for_err)?;
                let p = next()
                    .ok_or_else(|| ScenarioError::at(src, sp.clone(), "missing value", None))?;
                duration = Some(cx.positive(p, units::TIME, "duration", "duration 1.5 s")?);
            }
            Rule::gravity_st => {
                cx.once("gravity", &st_for_err)?;
                let p = next()
                    .ok_or_else(|| ScenarioError::at(src, sp.clone(), "missing value", None))?;
                let psp = span(&p);
                let g = cx.expect(p, units::ACCELERATION, "gravity", "gravity 9.81 m/s2")?;
                if g < 0.0 {
                    return cx.err(
                        psp,
                        "gravity is the magnitude (it acts downwards)",
                        "write a non-negative value, e.g. `gravity 9.81 m/s2`",
                    );
                }
                gravity = Some(g);
            }
            Rule::kernel_st => {
                cx.once("kernel", &st_for_err)?;
                let p = next()
                    .map(|p| (p.as_str().to_string(), span(&p)))
                    .unwrap_or_default();
                numerics.kernel = match p.0.as_str() {
                    "wendland" | "wendland_c2" => KernelKind::WendlandC2,
                    "cubic" | "cubic_spline" => KernelKind::CubicSpline,
                    _ => {
                        return cx.err(
                            p.1,
                            format!("unknown kernel `{}`", p.0),
                            "kernels: wendland, cubic",
                        );
                    }
                };
            }
            Rule::smoothing_st => {
                cx.once("smoothing", &st_for_err)?;
                let p = next()
                    .ok_or_else(|| ScenarioError::at(src, sp.clone(), "missing value", None))?;
                let psp = span(&p);
                let v = cx.positive(p, NONE, "smoothing (h / spacing)", "smoothing 1.5")?;
                if !(1.0..=3.0).contains(&v) {
                    return cx.err(
                        psp,
                        format!("smoothing h/dp = {v} is outside 1 to 3"),
                        "1.5 is the default; 1.2 to 2 are usual",
                    );
                }
                numerics.h_over_dp = v;
            }
            Rule::output_st => {
                let kind = next()
                    .map(|k| k.as_str().trim().to_string())
                    .unwrap_or_default();
                let p = next()
                    .ok_or_else(|| ScenarioError::at(src, sp.clone(), "missing value", None))?;
                let v = cx.positive(
                    p,
                    units::TIME,
                    "the output interval",
                    "output vtk every 0.05 s",
                )?;
                if kind == "vtk" {
                    cx.once("output vtk", &st_for_err)?;
                    output.vtk_every = Some(v);
                } else {
                    cx.once("output gauges", &st_for_err)?;
                    output.gauge_every = Some(v);
                }
            }
            Rule::let_st => {
                let id = next()
                    .ok_or_else(|| ScenarioError::at(src, sp.clone(), "missing name", None))?;
                let p = next()
                    .ok_or_else(|| ScenarioError::at(src, sp.clone(), "missing value", None))?;
                if cx.env.contains_key(id.as_str()) {
                    return cx.err(
                        span(&id),
                        format!("`{}` is already defined", id.as_str()),
                        "use another name; names cannot be redefined",
                    );
                }
                let q = cx.value(p)?;
                cx.env.insert(id.as_str().to_string(), q);
            }
            Rule::domain_st => {
                cx.once("domain", &st_for_err)?;
                let d = dim_of(&dimension, &cx, &st_for_err)?;
                let a = cx.point(
                    next().ok_or_else(|| {
                        ScenarioError::at(src, sp.clone(), "missing corner", None)
                    })?,
                    d,
                )?;
                let b = cx.point(
                    next().ok_or_else(|| {
                        ScenarioError::at(src, sp.clone(), "missing corner", None)
                    })?,
                    d,
                )?;
                if (0..d).any(|k| a[k] >= b[k]) {
                    return cx.err(
                        sp,
                        "the domain's first corner must be below the second on every axis",
                        "write the lower-left corner first: domain (0, 0) (4, 1.5)",
                    );
                }
                let mut sides = Vec::new();
                if let Some(w) = next() {
                    for s in w.kids() {
                        let side = s.as_str().trim().to_string();
                        if d == 2 && (side == "front" || side == "back") {
                            return cx.err(
                                span(&s),
                                "front and back walls exist only in 3D",
                                "2D sides: left, right, bottom, top",
                            );
                        }
                        sides.push(side);
                    }
                }
                domain = Some((Aabb::new(&a, &b), sides, sp));
            }
            Rule::bathymetry_st => {
                let d = dim_of(&dimension, &cx, &st_for_err)?;
                let what = next().ok_or_else(|| {
                    ScenarioError::at(src, sp.clone(), "missing bathymetry", None)
                })?;
                let wall = match what.as_rule() {
                    Rule::polyline => {
                        if d != 2 {
                            return cx.err(
                                span(&what),
                                "a polyline bathymetry is 2D",
                                "in 3D read a grid: bathymetry from \"site.asc\"",
                            );
                        }
                        let pts = cx.points2(what.kids())?;
                        if pts.len() < 2 {
                            return cx.err(
                                sp,
                                "a polyline needs at least two points",
                                "bathymetry polyline (0, 1) (4, 0)",
                            );
                        }
                        Wall::Polyline(pts)
                    }
                    _ => {
                        let s = what.kids().next().ok_or_else(|| {
                            ScenarioError::at(src, sp.clone(), "missing file name", None)
                        })?;
                        let ssp = span(&s);
                        let fname = s
                            .kids()
                            .next()
                            .map(|t| t.as_str().to_string())
                            .unwrap_or_default();
                        read_bathymetry(&cx, &fname, d, ssp)?
                    }
                };
                beds.push((wall, sp));
            }
            Rule::water_st => {
                cx.once("water", &st_for_err)?;
                let p = next()
                    .ok_or_else(|| ScenarioError::at(src, sp.clone(), "missing level", None))?;
                let level = cx.expect(p, units::LENGTH, "the water level", "water level 1.0 m")?;
                let mat = next()
                    .and_then(|m| m.kids().next())
                    .map(|m| (m.as_str().to_string(), span(&m)));
                water = Some((level, mat, sp));
            }
            Rule::material_st => {
                let id = next()
                    .ok_or_else(|| ScenarioError::at(src, sp.clone(), "missing name", None))?;
                if materials.iter().any(|m| m.fluid.name == id.as_str())
                    || rigids.iter().any(|r| r.0 == id.as_str())
                {
                    return cx.err(
                        span(&id),
                        format!("material `{}` is defined twice", id.as_str()),
                        "give each material its own name",
                    );
                }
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
                        let val = pi.next().ok_or_else(|| {
                            ScenarioError::at(src, span(&prop), "missing value", None)
                        })?;
                        if key != "density" {
                            return cx.err(
                                span(&prop),
                                format!("unknown property `{key}` of a rigid material"),
                                "a rigid material has a density only: material block { rigid density 2000 kg/m3 }",
                            );
                        }
                        density = Some(cx.positive(
                            val,
                            units::DENSITY,
                            "density",
                            "density 2000 kg/m3",
                        )?);
                    }
                    let Some(density) = density else {
                        return cx.err(
                            sp,
                            "a material needs a density",
                            "material block { rigid density 2000 kg/m3 }",
                        );
                    };
                    rigids.push((id.as_str().to_string(), density, sp));
                    continue;
                }
                let bingham = kind.0 == "bingham";
                let (mut density, mut viscosity, mut yield_stress, mut m, mut eta_max) =
                    (None, None, None, None, None);
                for prop in it.by_ref() {
                    let mut pi = prop.clone().kids();
                    let key = pi
                        .next()
                        .map(|k| k.as_str().to_string())
                        .unwrap_or_default();
                    let val = pi.next().ok_or_else(|| {
                        ScenarioError::at(src, span(&prop), "missing value", None)
                    })?;
                    match (key.as_str(), bingham) {
                        ("density", _) => density = Some(cx.positive(val, units::DENSITY, "density", "density 1000 kg/m3")?),
                        ("viscosity", _) => {
                            let vsp = span(&val);
                            let v = cx.expect(val, units::VISCOSITY, "viscosity", "viscosity 1.0e-3 Pa.s")?;
                            if v < 0.0 || (bingham && v == 0.0) {
                                return cx.err(vsp, "viscosity must be positive (zero is allowed only for a newtonian fluid)", "viscosity 0.15 Pa.s");
                            }
                            viscosity = Some(v);
                        }
                        ("yield_stress", true) => yield_stress = Some(cx.positive(val, units::PRESSURE, "yield_stress", "yield_stress 750 Pa")?),
                        ("regularisation", true) => m = Some(cx.positive(val, units::TIME, "regularisation (Papanastasiou m)", "regularisation 100 s")?),
                        ("max_viscosity", true) => eta_max = Some(cx.positive(val, units::VISCOSITY, "max_viscosity", "max_viscosity 1000 Pa.s")?),
                        (other, false) => return cx.err(span(&prop), format!("unknown property `{other}` of a newtonian material"), "properties: density, viscosity"),
                        (other, true) => return cx.err(span(&prop), format!("unknown property `{other}` of a bingham material"), "properties: density, viscosity, yield_stress, regularisation, max_viscosity"),
                    }
                }
                let density =
                    match density {
                        Some(d) => d,
                        None => return cx.err(
                            sp,
                            "a material needs a density",
                            "material water { newtonian density 1000 kg/m3 viscosity 1e-3 Pa.s }",
                        ),
                    };
                let bingham = if bingham {
                    let (Some(ty), Some(_)) = (yield_stress, viscosity) else {
                        return cx.err(sp, "a bingham material needs a viscosity and a yield_stress", "material sand { bingham density 1950 kg/m3 viscosity 0.15 Pa.s yield_stress 750 Pa }");
                    };
                    if m.is_none() {
                        defaults.push(format!(
                            "{}: regularisation {} s",
                            id.as_str(),
                            Bingham::DEFAULT_REGULARISATION
                        ));
                    }
                    if eta_max.is_none() {
                        defaults.push(format!(
                            "{}: max_viscosity {} Pa.s",
                            id.as_str(),
                            Bingham::DEFAULT_MAX_VISCOSITY
                        ));
                    }
                    let b = Bingham {
                        yield_stress: ty,
                        regularisation: m.unwrap_or(Bingham::DEFAULT_REGULARISATION),
                        max_viscosity: eta_max.unwrap_or(Bingham::DEFAULT_MAX_VISCOSITY),
                    };
                    if b.max_viscosity < viscosity.unwrap_or(0.0) {
                        return cx.err(
                            sp,
                            "max_viscosity is below the plastic viscosity",
                            "max_viscosity must be at least the viscosity",
                        );
                    }
                    Some(b)
                } else {
                    None
                };
                materials.push(Material {
                    fluid: FluidMaterial {
                        name: id.as_str().to_string(),
                        density,
                        viscosity: viscosity.unwrap_or(0.0),
                        bingham,
                    },
                    span: sp,
                });
            }
            Rule::region_st => {
                let d = dim_of(&dimension, &cx, &st_for_err)?;
                let mat = next()
                    .ok_or_else(|| ScenarioError::at(src, sp.clone(), "missing material", None))?;
                let shape = next()
                    .and_then(|s| s.kids().next())
                    .ok_or_else(|| ScenarioError::at(src, sp.clone(), "missing shape", None))?;
                let shape = region_shape(&cx, shape, d)?;
                if let Some(m) = next() {
                    motions.insert(slides.len(), m);
                }
                slides.push((mat.as_str().to_string(), shape, sp));
            }
            Rule::gauge_st => gauge_stmts.push(st_for_err),
            Rule::track_st => {
                let id = next()
                    .ok_or_else(|| ScenarioError::at(src, sp.clone(), "missing body", None))?;
                track_stmts.push((id.as_str().to_string(), span(&id)));
            }
            Rule::profile_st => profile_stmts.push(st_for_err),
            Rule::set_st => {
                let key = next()
                    .map(|k| (k.as_str().to_string(), span(&k)))
                    .unwrap_or_default();
                let val = next()
                    .ok_or_else(|| ScenarioError::at(src, sp.clone(), "missing value", None))?;
                set(&mut cx, &mut numerics, key, val)?;
            }
            _ => {
                return cx.err(
                    sp,
                    "unexpected statement",
                    "see the scenario reference in README.md",
                );
            }
        }
    }

    // Required statements.
    let whole = 0..src.len().min(1);
    let dim = match dimension {
        Some((d, _)) => d,
        None => {
            return cx.err(
                whole,
                "the scenario does not say its dimension",
                "add `dimension 2` or `dimension 3`",
            );
        }
    };
    let (mut dp, dp_span) = match spacing {
        Some(s) => s,
        None => {
            return cx.err(
                whole,
                "the scenario has no particle spacing",
                "add e.g. `spacing 0.01 m`",
            );
        }
    };
    if let Some(s) = opts.spacing {
        if !(s.is_finite() && s > 0.0) {
            return cx.err(
                dp_span,
                format!("the spacing given on the command line, {s}, is not a positive length"),
                "give --spacing in m, e.g. --spacing 0.02",
            );
        }
        dp = s;
    }
    let duration = match duration {
        Some(d) => d,
        None => {
            return cx.err(
                whole,
                "the scenario has no duration",
                "add e.g. `duration 1.5 s`",
            );
        }
    };
    let (domain, sides, domain_span) = match domain {
        Some(d) => d,
        None => {
            return cx.err(
                whole,
                "the scenario has no domain",
                "add e.g. `domain (0, 0) (4, 1.5) walls left right bottom`",
            );
        }
    };
    let g = gravity.unwrap_or_else(|| {
        defaults.push(format!("gravity {DEFAULT_GRAVITY} m/s2"));
        DEFAULT_GRAVITY
    });
    let mut gvec = vec![0.0; dim];
    gvec[dim - 1] = -g;

    // Materials: the fluids in order; water defaults to plain water.
    let mut fluids: Vec<FluidMaterial> = materials.iter().map(|m| m.fluid.clone()).collect();
    let find = |fluids: &[FluidMaterial], name: &str| fluids.iter().position(|f| f.name == name);
    let mut regions = Vec::new();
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
    }
    if let Some((level, mat, sp)) = &water {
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
        if (filled - level).abs() > 1e-9 * dp.max(level.abs()) {
            defaults.push(format!(
                "note: water level {level} m fills to {filled:.6} m on the particle lattice (spacing {dp} m: levels fill in whole spacings); the initial pressure starts from {filled:.6} m"
            ));
        }
        regions.push(FluidRegion {
            material: m,
            shape: RegionShape::BelowLevel(*level),
        });
    }
    for r in &rigids {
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
    for m in &materials {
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

    // Walls: the domain sides that are closed (the core gives them their thickness), then
    // the bathymetry.
    let domain_walls: Vec<DomainWall> = sides
        .iter()
        .map(|side| {
            let (axis, upper) = match side.as_str() {
                "left" => (0, false),
                "right" => (0, true),
                "front" => (1, false),
                "back" => (1, true),
                "bottom" => (dim - 1, false),
                _ => (dim - 1, true),
            };
            DomainWall { axis, upper }
        })
        .collect();
    let mut walls = Vec::new();
    walls.extend(beds.iter().map(|(w, _)| w.clone()));

    // Regions inside the domain, slides resolved and not overlapping.
    for (k, (mat, shape, sp)) in slides.iter().enumerate() {
        let b = shape.bounds(&domain);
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
        if thinnest / dp < MIN_PARTICLES_ACROSS {
            return cx.err(sp.clone(), format!("the spacing is too coarse for this region: {:.1} particles across its thinnest extent ({thinnest} m)", thinnest / dp), format!("use spacing {:.4} m or finer (at least {MIN_PARTICLES_ACROSS} particles across)", thinnest / MIN_PARTICLES_ACROSS));
        }
        for (other, oshape, osp) in slides.iter().take(k) {
            if overlap(shape, oshape, &domain, dp, dim) {
                let (l, c) = crate::error::line_col(src, osp.start);
                return cx.err(
                    sp.clone(),
                    format!("this region overlaps the region of `{other}` at line {l}, column {c}"),
                    "regions must not overlap; move or shrink one",
                );
            }
        }
    }

    // Rigid slides become bodies, in the order they are written.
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
        let motion = body_motion(&cx, block.clone(), shape, &beds, dim)?;
        bodies.push(RigidBody {
            name: mat.clone(),
            density: *density,
            shape: shape.clone(),
            motion,
        });
    }
    for (name, sp) in &track_stmts {
        match bodies.iter().position(|b| &b.name == name) {
            Some(b) => output.gauges.push(Gauge::Track(b)),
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

    // Gauges and profiles.
    for st in gauge_stmts {
        let sp = span(&st);
        let mut it = st.kids();
        let kind = it
            .next()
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
        output.gauges.push(if kind == "surface" {
            Gauge::Surface(pos)
        } else {
            Gauge::Pressure(pos)
        });
    }
    for st in profile_stmts {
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
                match find(&fluids, name) {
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
        output.profiles.push(Profile {
            from,
            to,
            points,
            y,
            times,
            material,
        });
    }

    numerics.max_particles = opts.max_particles;
    let scene = Scene {
        name: name.unwrap_or_else(|| "scenario".into()),
        dimension: dim,
        spacing: dp,
        duration,
        gravity: gvec,
        domain: domain.clone(),
        periodic: vec![false; dim],
        pressure_gradient: Vec::new(),
        fluids,
        regions,
        domain_walls,
        walls,
        bodies,
        numerics,
        output,
    };
    match scene.validate() {
        Ok(()) => {}
        Err(SceneError::TooManyParticles { estimate, limit }) => {
            return cx.err(dp_span, format!("about {estimate} particles at this spacing, above the limit of {limit}"), format!("use a coarser spacing (each doubling divides the count by {}) or raise --max-particles", 1 << dim));
        }
        Err(e) => {
            return cx.err(
                domain_span,
                format!("the scene is not valid: {e}"),
                "check the values above",
            );
        }
    }
    Ok(Scenario {
        scene,
        precision,
        defaults,
    })
}

fn region_shape(cx: &Ctx, p: Pair<Rule>, dim: usize) -> Result<RegionShape> {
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

/// The motion of a rigid slide from its `{ ... }` block.
fn body_motion(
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
                let text = std::fs::read_to_string(&path).map_err(|e| {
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

fn overlap(a: &RegionShape, b: &RegionShape, domain: &Aabb, dp: f64, dim: usize) -> bool {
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

fn read_bathymetry(cx: &Ctx, fname: &str, dim: usize, sp: Range<usize>) -> Result<Wall> {
    let path: PathBuf = if Path::new(fname).is_absolute() {
        PathBuf::from(fname)
    } else {
        cx.opts.base_dir.join(fname)
    };
    let meta = std::fs::metadata(&path).map_err(|e| {
        ScenarioError::at(
            cx.src,
            sp.clone(),
            format!("cannot read `{}`: {e}", path.display()),
            Some("file names are relative to the scenario file's folder".into()),
        )
    })?;
    if meta.len() > 2_000_000_000 {
        return cx.err(
            sp,
            format!("`{}` is larger than 2 GB", path.display()),
            "crop the bathymetry to the domain first",
        );
    }
    let text = std::fs::read_to_string(&path).map_err(|e| {
        ScenarioError::at(
            cx.src,
            sp.clone(),
            format!("cannot read `{}` as text: {e}", path.display()),
            Some("bathymetry files are plain text (CSV or ESRI ASCII grid)".into()),
        )
    })?;
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .unwrap_or("")
        .to_ascii_lowercase();
    let bad = |m: String| {
        ScenarioError::at(
            cx.src,
            sp.clone(),
            format!("in `{}`: {m}", path.display()),
            Some(if dim == 2 {
                "a 2D transect is rows of x, z in metres".into()
            } else {
                "3D bathymetry is an ESRI ASCII grid (.asc) or rows of x, y, z on a regular grid (.csv)".into()
            }),
        )
    };
    match (dim, ext.as_str()) {
        (2, "asc") => cx.err(
            sp,
            "an ESRI grid is 3D bathymetry",
            "a 2D scenario reads a transect CSV of x, z",
        ),
        (2, _) => Ok(Wall::Polyline(read_transect(&text).map_err(bad)?)),
        (_, "asc") => Ok(Wall::HeightField(read_esri_ascii(&text).map_err(bad)?)),
        _ => Ok(Wall::HeightField(read_xyz(&text).map_err(bad)?)),
    }
}

fn set(cx: &mut Ctx, n: &mut Numerics, key: (String, Range<usize>), val: Pair<Rule>) -> Result<()> {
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
            _ => cx.err(
                vsp,
                format!("`{}` takes a number", key.0),
                "only wall_model (repulsive, dummy), viscosity (auto, explicit, implicit), shifting (auto, on, off) and scheme (classic, riemann) take a word",
            ),
        };
    }
    if ["wall_model", "viscosity", "shifting", "scheme"].contains(&key.0.as_str()) {
        return cx.err(
            vsp,
            format!("{} takes a word, not a number", key.0),
            match key.0.as_str() {
                "wall_model" => "set wall_model dummy",
                "viscosity" => "set viscosity implicit",
                "scheme" => "set scheme riemann",
                _ => "set shifting on (the coefficient is `set shifting_coef 2`)",
            },
        );
    }
    match key.0.as_str() {
        "cfl" => n.cfl = cx.positive(val, NONE, "cfl", "set cfl 0.25")?,
        "force_coef" => {
            n.force_coef = cx.positive(val, NONE, "force_coef", "set force_coef 0.25")?
        }
        "viscous_coef" => {
            n.viscous_coef = cx.positive(val, NONE, "viscous_coef", "set viscous_coef 0.125")?
        }
        "sound_speed_factor" => {
            n.sound_speed_factor =
                cx.positive(val, NONE, "sound_speed_factor", "set sound_speed_factor 10")?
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
            return cx.err(key.1, format!("unknown setting `{other}`"), "settings: cfl, force_coef, viscous_coef, sound_speed_factor, delta, artificial_viscosity, max_speed, max_excluded, shifting, shifting_coef, scheme, wall_repulsion, wall_model, viscosity");
        }
    }
    Ok(())
}
