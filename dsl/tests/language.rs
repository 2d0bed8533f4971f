//! Grammar and checks: each construct compiles to the right scene values, and each error kind
//! is reported at its line and column. Mutated scenarios: `tests/fuzz.rs`.

use slidewave_core::scene::{Gauge, RegionShape, Wall};
use slidewave_dsl::{CompileOptions, ScenarioError, compile};

const BASE: &str = "scenario \"t\"\ndimension 2\nspacing 0.02 m\nduration 1 s\ndomain (0, 0) (4, 3) walls left right bottom\n";

fn ok(src: &str) -> slidewave_dsl::Scenario {
    compile(src, &CompileOptions::default())
        .unwrap_or_else(|e| panic!("{}", e.render("t.sw", src, false)))
}

fn fails(src: &str) -> ScenarioError {
    match compile(src, &CompileOptions::default()) {
        Ok(_) => panic!("should fail:\n{src}"),
        Err(e) => e,
    }
}

/// Asserts an error at (line, column) whose message contains `needle`.
fn error_at(src: &str, line: usize, column: usize, needle: &str) {
    let e = fails(src);
    assert_eq!((e.line, e.column), (line, column), "{e}");
    assert!(
        e.message.contains(needle),
        "`{}` lacks `{needle}`",
        e.message
    );
    assert!(e.help.is_some(), "every error has a hint: {e}");
}

#[test]
fn rigid_slides_compile_to_bodies() {
    use slidewave_core::scene::{BodyMotion, PrescribedLaw};
    let w = "water level 1 m\nbathymetry polyline (0, 2) (2, 0) (4, 0)\n";
    let s = ok(&format!(
        "{BASE}{w}material b {{ rigid density 2000 kg/m3 }}\n\
         slide b triangle (0.6, 1.4) (1.0, 1.4) (1.0, 1.0) {{ slides along bathymetry friction 0.1 stops at x = 2 m }}\n\
         track b\n"
    ));
    let b = &s.scene.bodies[0];
    assert_eq!((b.name.as_str(), b.density), ("b", 2000.0));
    match &b.motion {
        BodyMotion::Sliding {
            direction,
            friction,
            stop_after,
        } => {
            let h = 0.5f64.sqrt();
            assert!((direction[0] - h).abs() < 1e-12 && (direction[1] + h).abs() < 1e-12);
            assert_eq!(*friction, 0.1);
            // The toe (1.0, 1.0) reaches x = 2 after 1 m along x, sqrt(2) m along the slope.
            assert!((stop_after.unwrap_or(0.0) - 2f64.sqrt()).abs() < 1e-12);
        }
        other => panic!("{other:?}"),
    }
    assert_eq!(s.scene.output.gauges, vec![Gauge::Track(0)]);
    assert!(s.scene.regions.iter().all(|r| r.material == 0));
    let s = ok(&format!(
        "{BASE}{w}material b {{ rigid density 2000 kg/m3 }}\n\
         slide b box (0.5, 1.6) (0.9, 1.8) {{ moves along (1, -1) by law a0 1.12 m/s2 terminal 1.7 m/s }}\n"
    ));
    assert!(matches!(
        s.scene.bodies[0].motion,
        BodyMotion::Prescribed {
            law: PrescribedLaw::LnCosh { a0, u_t },
            ..
        } if a0 == 1.12 && u_t == 1.7
    ));
}

#[test]
fn units_lets_and_functions() {
    let s = ok(&format!(
        "{BASE}let d = 150 cm\nlet a = 30 deg\nwater level d * sin(a) + sqrt(4 m * 1 m) - max(1 mm, 2 mm) / 2\ngravity 9810 mm / 1 s / 1 s\n"
    ));
    let level = match &s.scene.regions[0].shape {
        RegionShape::BelowLevel(l) => *l,
        other => panic!("{other:?}"),
    };
    assert!((level - (0.75 + 2.0 - 0.001)).abs() < 1e-12, "{level}");
    assert!((s.scene.gravity[1] + 9.81).abs() < 1e-12);
    assert_eq!(s.scene.fluids[0].name, "water", "default water");
    assert!(s.defaults.iter().any(|d| d.contains("water")));
}

#[test]
fn shapes_materials_gauges_profiles() {
    let s = ok(&format!(
        "{BASE}material mud {{ newtonian density 1.6e3 kg/m3 viscosity 2 Pa.s }}\nregion mud triangle (0.1, 0.1) (1, 0.1) (0.1, 1)\nregion mud circle (2, 1) radius 20 cm\nslide mud polygon (3, 0.1) (3.5, 0.1) (3.5, 0.6) (3, 0.6)\nwater level 2 m\ngauge surface at x = 1.5 m\ngauge pressure at (2 m, 0.5 m)\ngauge front\nprofile surface from x = 0.5 m to 3.5 m points 40 at t = 0.5 s, 1 s\noutput vtk every 0.1 s\noutput checkpoint every 30 s\nset cfl 0.2\nset wall_model repulsive\nkernel cubic\nsmoothing 1.3\nprecision f32\n"
    ));
    let sc = &s.scene;
    assert_eq!(sc.fluids.len(), 2);
    assert_eq!(sc.fluids[0].density, 1600.0);
    assert_eq!(sc.regions.len(), 4);
    assert!(
        matches!(sc.regions[1].shape, RegionShape::Circle { radius, .. } if (radius - 0.2).abs() < 1e-12)
    );
    assert!(
        matches!(sc.regions[3].shape, RegionShape::BelowLevel(_)),
        "water comes last so slides take precedence"
    );
    assert_eq!(
        sc.output.gauges,
        vec![
            Gauge::Surface(vec![1.5]),
            Gauge::Pressure(vec![2.0, 0.5]),
            Gauge::Front
        ]
    );
    assert_eq!(sc.output.profiles[0].times, vec![0.5, 1.0]);
    assert_eq!(sc.output.vtk_every, Some(0.1));
    assert_eq!(sc.output.checkpoint_every, Some(30.0));
    assert_eq!(sc.numerics.cfl, 0.2);
    assert_eq!(s.precision.as_deref(), Some("f32"));
    let mixed = ok(&format!("{BASE}water level 1 m\nprecision mixed\n"));
    assert_eq!(mixed.precision.as_deref(), Some("mixed"));
    // The three closed sides; their thickness is the core's (`Scene::solid_walls`).
    assert_eq!(sc.domain_walls.len(), 3);
    assert!(sc.walls.is_empty());
}

#[test]
fn three_d_shapes_and_bathymetry_file() {
    let dir = std::env::temp_dir().join(format!("sw-dsl-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("tmp");
    std::fs::write(dir.join("bed.asc"), "ncols 3\nnrows 3\nxllcorner -0.5\nyllcorner -0.5\ncellsize 1\n0.3 0.2 0.1\n0.3 0.2 0.1\n0.3 0.2 0.1\n").expect("write");
    let src = "dimension 3\nspacing 0.05 m\nduration 1 s\ndomain (0, 0, 0) (2, 2, 1) walls left right front back\nbathymetry from \"bed.asc\"\nmaterial water { newtonian density 1000 kg/m3 }\nregion water ellipsoid (1, 1, 0.6) semi_axes (0.3, 0.3, 0.2)\nregion water extrude polygon (0.1, 0.5) (0.5, 0.5) (0.1, 0.9) from y = 0.2 m to 0.8 m\nregion water sech_mound (1, 1, 0.3) size (0.4 m, 0.6 m, 0.08 m) cutoff 0.717 pitch 15 deg\ngauge surface at (1, 1)\n";
    let opts = CompileOptions {
        base_dir: dir.clone(),
        ..CompileOptions::default()
    };
    let s = compile(src, &opts).unwrap_or_else(|e| panic!("{}", e.render("t.sw", src, false)));
    assert!(matches!(s.scene.walls.last(), Some(Wall::HeightField(h)) if h.nodes == [3, 3]));
    assert!(matches!(
        s.scene.regions.last().map(|r| &r.shape),
        Some(RegionShape::SechMound { size, cutoff, .. })
            if *size == [0.4, 0.6, 0.08] && *cutoff == 0.717
    ));
    let bad = src.replace("cutoff 0.717", "cutoff 1.2");
    let e = compile(&bad, &opts).expect_err("cutoff above 1");
    assert_eq!((e.line, e.column), (9, 72));
    assert!(
        e.message.contains("strictly between 0 and 1"),
        "{}",
        e.message
    );
    let bad = src.replace("0.6 m, 0.08 m", "0.6 m, -0.08 m");
    let e = compile(&bad, &opts).expect_err("negative thickness");
    assert!(e.message.contains("must be positive"), "{}", e.message);
    let missing = compile(&src.replace("bed.asc", "nope.asc"), &opts).expect_err("missing file");
    assert_eq!((missing.line, missing.column), (5, 17));
    assert!(missing.message.contains("cannot read"));
    // A pressure gauge under the 3D bed (0.2 m high at x = 1) is refused, one on it passes.
    let buried = format!("{src}gauge pressure at (1, 1, 0.05)\n");
    let e = compile(&buried, &opts).expect_err("gauge under the bed");
    assert_eq!((e.line, e.column), (11, 1));
    assert!(e.message.contains("inside a solid"), "{}", e.message);
    assert!(compile(&format!("{src}gauge pressure at (1, 1, 0.2)\n"), &opts).is_ok());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn errors_name_line_and_column() {
    // wrong units
    error_at("dimension 2\nspacing 3 s\n", 2, 9, "needs a length");
    error_at(
        &format!("{BASE}water level 2 kg/m3\n"),
        6,
        13,
        "needs a length",
    );
    error_at(&format!("{BASE}let a = 1 m + 2 s\n"), 6, 13, "cannot add");
    error_at(&format!("{BASE}let a = sin(2 m)\n"), 6, 13, "plain number");
    // undefined names and materials
    error_at(
        &format!("{BASE}water level depth\n"),
        6,
        13,
        "undefined name `depth`",
    );
    error_at(
        &format!("{BASE}region sand box (0, 0) (1, 1)\n"),
        6,
        1,
        "undefined material `sand`",
    );
    // syntax
    error_at(
        &format!("{BASE}spacing 3 furlongs\n"),
        6,
        11,
        "syntax error",
    );
    error_at(&format!("{BASE}wibble 3\n"), 6, 1, "syntax error");
    error_at("dimension 2\nspacing (0.01 m\n", 3, 1, "syntax error");
    // duplicates, missing statements, bad values
    error_at(&format!("{BASE}spacing 0.01 m\n"), 6, 1, "given twice");
    error_at("spacing 0.01 m\n", 1, 1, "dimension");
    error_at("", 1, 1, "dimension");
    error_at("dimension 4\n", 1, 11, "2 or 3");
    error_at(
        &format!("{BASE}water level 1 m\nlet z = 1 m / 0\n"),
        7,
        9,
        "finite",
    );
    // geometry
    error_at(
        &format!(
            "{BASE}material m {{ newtonian density 1000 kg/m3 }}\nregion m box (3, 0) (5, 1)\n"
        ),
        7,
        1,
        "outside the domain",
    );
    error_at(
        &format!(
            "{BASE}material m {{ newtonian density 1000 kg/m3 }}\nregion m box (0, 0) (1, 1)\nregion m circle (1, 1) radius 0.3 m\n"
        ),
        8,
        1,
        "overlaps",
    );
    error_at(
        &format!(
            "{BASE}material m {{ newtonian density 1000 kg/m3 }}\nregion m box (0, 0) (1, 0.05)\n"
        ),
        7,
        1,
        "too coarse",
    );
    // Exactly four spacings across, in floats a hair less (0.3 - 0.1 = 0.19999999999999998),
    // is enough.
    let spacing =
        "dimension 2\nspacing 0.05 m\nduration 1 s\ndomain (0, 0) (4, 2) walls left right bottom\n";
    ok(&format!(
        "{spacing}material m {{ newtonian density 1000 kg/m3 }}\nregion m box (0, 0.1) (1, 0.3)\n"
    ));
    error_at(
        &format!(
            "{BASE}material m {{ newtonian density 1000 kg/m3 }}\nregion m ellipsoid (1, 1, 1) semi_axes (1, 1, 1)\n"
        ),
        7,
        10,
        "3D shape",
    );
    // rigid slides: a motion is required, only rigid slides take one, one motion each
    let w = "water level 1 m\nbathymetry polyline (0, 2) (2, 0) (4, 0)\n";
    error_at(
        &format!(
            "{BASE}{w}material b {{ rigid density 2000 kg/m3 }}\nslide b box (0.5, 1.2) (0.9, 1.4)\n"
        ),
        9,
        1,
        "does not say how it moves",
    );
    error_at(
        &format!(
            "{BASE}{w}material s {{ newtonian density 1500 kg/m3 }}\nslide s box (0.5, 1.2) (0.9, 1.4) {{ free }}\n"
        ),
        9,
        35,
        "only a rigid slide",
    );
    error_at(
        &format!(
            "{BASE}{w}material b {{ rigid density 2000 kg/m3 }}\nslide b box (0.5, 1.2) (0.9, 1.4) {{ free stops after 1 m }}\n"
        ),
        9,
        42,
        "a stop is for a sliding slide",
    );
    error_at(
        &format!(
            "{BASE}{w}material b {{ rigid density 2000 kg/m3 }}\nslide b box (0.5, 1.2) (0.9, 1.4) {{ free slides along bathymetry }}\n"
        ),
        9,
        42,
        "one motion",
    );
    error_at(
        &format!("{BASE}{w}material b {{ rigid density 2000 kg/m3 viscosity 1 Pa.s }}\n"),
        8,
        39,
        "unknown property",
    );
    error_at(
        &format!("{BASE}{w}track nothing\n"),
        8,
        7,
        "not a rigid slide",
    );
    error_at(
        &format!(
            "{BASE}material b {{ rigid density 2000 kg/m3 }}\nwater level 1 m\nslide b box (0.5, 0.2) (0.9, 0.4) {{ slides along bathymetry }}\n"
        ),
        8,
        50,
        "no bathymetry",
    );
    error_at(
        &format!("{BASE}material s {{ bingham density 1950 kg/m3 viscosity 0.15 Pa.s }}\n"),
        6,
        1,
        "yield_stress",
    );
    error_at(
        &format!("{BASE}material s {{ bingham density 1950 kg/m3 yield_stress 750 Pa.s }}\n"),
        6,
        54,
        "needs a pressure",
    );
    // size refused before allocation, with the estimate: particles at the spacing line...
    let e = fails(
        "dimension 3\nspacing 1 cm\nduration 1 s\ndomain (0,0,0) (10,10,2) walls bottom\nwater level 1.5 m\n",
    );
    assert_eq!((e.line, e.column), (2, 1), "{e}");
    assert!(
        e.message.contains("particles") && e.message.contains("above the limit"),
        "{}",
        e.message
    );
    // ...and the neighbour grid of a vast domain around a tiny region at the domain line
    let e = fails(
        "dimension 2\nspacing 1 mm\nduration 1 s\ndomain (0,0) (1e5, 1e5) walls bottom\nmaterial w { newtonian density 1000 kg/m3 }\nregion w box (0,0) (0.1, 0.1)\n",
    );
    assert_eq!((e.line, e.column), (4, 1), "{e}");
    assert!(e.message.contains("grid cells"), "{}", e.message);
    // A spacing mistyped as 002 m leaves no layer of water: at the water statement (the
    // builder used to fail with "no fluid particle could be placed" and no location).
    let e = fails(
        "dimension 2\nspacing 002 m\nduration 1 s\ndomain (0,0) (2, 1) walls bottom\nwater level 0.5 m\n",
    );
    assert_eq!((e.line, e.column), (5, 1), "{e}");
    assert!(e.message.contains("no particle layer"), "{e}");
    // Time-step coefficients above the explicit scheme's stability are refused.
    for (setting, column) in [
        ("cfl 100", 9),
        ("viscous_coef 2", 18),
        ("sound_speed_factor 0.5", 24),
    ] {
        let e = fails(&format!(
            "dimension 2\nspacing 5 cm\nduration 1 s\ndomain (0,0) (2, 1) walls bottom\nwater level 0.5 m\nset {setting}\n"
        ));
        assert_eq!((e.line, e.column), (6, column), "{setting}: {e}");
    }
    // A scene with nothing under the water: at the domain line.
    let e = fails(
        "dimension 3\nspacing 5 cm\nduration 1 s\ndomain (0,0,0) (1, 1, 1)\nwater level 0.5 m\n",
    );
    assert_eq!((e.line, e.column), (4, 1), "{e}");
    assert!(e.message.contains("no floor"), "{e}");
    // No gravity and no speed scale: at the gravity line (it used to point at the domain).
    let e = fails(
        "dimension 2\nspacing 5 cm\nduration 1 s\ndomain (0,0) (2, 1) walls bottom\nwater level 0.5 m\ngravity 0 m/s2\n",
    );
    assert_eq!((e.line, e.column), (6, 1), "{e}");
    assert!(
        e.help.as_deref().is_some_and(|h| h.contains("max_speed")),
        "{e}"
    );
}

#[test]
fn bingham_materials() {
    let s = ok(&format!(
        "{BASE}material sand {{ bingham density 1950 kg/m3 viscosity 0.15 Pa.s yield_stress 750 Pa regularisation 50 s max_viscosity 1e4 Pa.s }}\nregion sand box (0.5, 0) (1.5, 0.5)\nmaterial mud {{ bingham density 1600 kg/m3 viscosity 1 Pa.s yield_stress 10 Pa }}\nregion mud box (2, 0) (3, 0.5)\nwater level 1 m\n"
    ));
    let b = s.scene.fluids[0].bingham.expect("bingham");
    assert_eq!(
        (b.yield_stress, b.regularisation, b.max_viscosity),
        (750.0, 50.0, 1e4)
    );
    let d = s.scene.fluids[1].bingham.expect("bingham");
    assert_eq!(
        (d.regularisation, d.max_viscosity),
        (100.0, 1000.0),
        "documented defaults"
    );
    assert!(
        s.defaults
            .iter()
            .any(|x| x.contains("mud: regularisation 100 s"))
    );
}

#[test]
fn granular_materials() {
    // Under water: the pore water is the scene's water, from the level the lattice fills.
    let s = ok(&format!(
        "{BASE}material beads {{ granular density 1951 kg/m3 friction_angle 30 deg cohesion 20 Pa viscosity 0.5 Pa.s }}\nregion beads box (0.5, 0) (1.5, 0.5)\nwater level 1 m\n"
    ));
    let b = s.scene.fluids[0].bingham.expect("a plastic law");
    let f = b.friction.expect("friction");
    assert!((f.angle_deg - 30.0).abs() < 1e-12, "{}", f.angle_deg);
    assert_eq!(b.yield_stress, 20.0);
    assert_eq!(s.scene.fluids[0].viscosity, 0.5);
    let w = f.pore_water.expect("pore water");
    assert_eq!((w.level, w.density), (1.0, 1000.0));
    assert_eq!(b.max_viscosity, 1e5, "the granular default cap");
    // Dry, with the documented defaults, and said so.
    let s = ok(&format!(
        "{BASE}material beads {{ granular density 1550 kg/m3 friction_angle 0.4 }}\nregion beads box (0, 0) (0.5, 0.5)\n"
    ));
    let b = s.scene.fluids[0].bingham.expect("a plastic law");
    let f = b.friction.expect("friction");
    assert!((f.angle_deg - 0.4f64.to_degrees()).abs() < 1e-9);
    assert!(f.pore_water.is_none());
    assert_eq!((b.yield_stress, s.scene.fluids[0].viscosity), (0.0, 0.1));
    for needle in [
        "beads: cohesion 0 Pa",
        "beads: viscosity 0.1 Pa.s",
        "granular material beads is dry",
    ] {
        assert!(
            s.defaults.iter().any(|x| x.contains(needle)),
            "{needle}: {:?}",
            s.defaults
        );
    }
    // An angle without its unit is radians: 30 is refused with the hint to write deg.
    let e = fails(&format!(
        "{BASE}material g {{ granular density 1550 kg/m3 friction_angle 30 }}\nregion g box (0, 0) (0.5, 0.5)\n"
    ));
    assert_eq!((e.line, e.column), (6, 57), "{e}");
    assert!(e.message.contains("between 0 and 90 deg"), "{e}");
    assert!(e.help.as_deref().is_some_and(|h| h.contains("deg")), "{e}");
    error_at(
        &format!("{BASE}material g {{ granular density 1550 kg/m3 }}\n"),
        6,
        1,
        "friction_angle",
    );
    error_at(
        &format!(
            "{BASE}material g {{ granular density 1550 kg/m3 friction_angle 30 deg yield_stress 5 Pa }}\n"
        ),
        6,
        64,
        "unknown property `yield_stress` of a granular material",
    );
    error_at(
        &format!(
            "{BASE}material g {{ granular density 1550 kg/m3 friction_angle 30 deg cohesion -1 Pa }}\n"
        ),
        6,
        73,
        "cohesion must be zero or positive",
    );
    error_at(
        &format!("{BASE}material w {{ newtonian density 1000 kg/m3 friction_angle 30 deg }}\n"),
        6,
        43,
        "unknown property `friction_angle` of a newtonian material",
    );
}

#[test]
fn granular_rate_dependence() {
    let region = "region g box (0, 0) (0.5, 0.5)\n";
    let s = ok(&format!(
        "{BASE}material g {{ granular density 1500 kg/m3 friction_angle 20.9 deg grain_diameter 1.5 mm grain_density 2500 kg/m3 limit_friction_angle 32.76 deg reference_inertial_number 0.3 }}\n{region}"
    ));
    let f = s.scene.fluids[0].bingham.expect("plastic").friction;
    let m = f.and_then(|f| f.mu_i).expect("mu(I)");
    assert!((m.grain_diameter - 1.5e-3).abs() < 1e-15, "{m:?}");
    assert_eq!((m.grain_density, m.i0), (2500.0, 0.3));
    assert!((m.limit_angle_deg - 32.76).abs() < 1e-9, "{m:?}");
    // The grain diameter alone switches it on; the rest are the documented defaults.
    let s = ok(&format!(
        "{BASE}material g {{ granular density 1500 kg/m3 friction_angle 20.9 deg grain_diameter 2 mm }}\n{region}"
    ));
    let m = s.scene.fluids[0]
        .bingham
        .and_then(|b| b.friction)
        .and_then(|f| f.mu_i)
        .expect("mu(I)");
    assert_eq!((m.grain_density, m.i0), (1500.0, 0.279));
    let mu_2 = 20.9f64.to_radians().tan() + 0.26;
    assert!((m.limit_angle_deg.to_radians().tan() - mu_2).abs() < 1e-12);
    for needle in [
        "g: grain_density 1500 kg/m3",
        "g: limit_friction_angle 32.69 deg",
        "g: reference_inertial_number 0.279",
    ] {
        assert!(
            s.defaults.iter().any(|x| x.contains(needle)),
            "{needle}: {:?}",
            s.defaults
        );
    }
    // Without a grain diameter there is no rate dependence.
    let s = ok(&format!(
        "{BASE}material g {{ granular density 1500 kg/m3 friction_angle 20.9 deg }}\n{region}"
    ));
    assert!(
        s.scene.fluids[0]
            .bingham
            .and_then(|b| b.friction)
            .and_then(|f| f.mu_i)
            .is_none()
    );
    // A limit at or below the static angle, one without a grain diameter, and the other
    // properties of the law without one, are refused where they stand.
    error_at(
        &format!(
            "{BASE}material g {{ granular density 1500 kg/m3 friction_angle 30 deg grain_diameter 1 mm limit_friction_angle 25 deg }}\n"
        ),
        6,
        105,
        "limit_friction_angle must lie between the friction_angle (30 deg) and 90 deg",
    );
    error_at(
        &format!(
            "{BASE}material g {{ granular density 1500 kg/m3 friction_angle 30 deg limit_friction_angle 35 deg }}\n"
        ),
        6,
        85,
        "needs a grain_diameter",
    );
    error_at(
        &format!(
            "{BASE}material g {{ granular density 1500 kg/m3 friction_angle 30 deg reference_inertial_number 0.3 }}\n"
        ),
        6,
        1,
        "needs a grain_diameter",
    );
    error_at(
        &format!(
            "{BASE}material g {{ granular density 1500 kg/m3 friction_angle 30 deg grain_diameter 1 kg/m3 }}\n"
        ),
        6,
        79,
        "grain_diameter",
    );
    error_at(
        &format!(
            "{BASE}material s {{ bingham density 1950 kg/m3 viscosity 0.15 Pa.s yield_stress 750 Pa grain_diameter 1 mm }}\n"
        ),
        6,
        81,
        "unknown property `grain_diameter` of a bingham material",
    );
}

#[test]
fn soil_surface_profiles_and_viscosity_solver() {
    use slidewave_core::scene::ViscousSolver;
    let src = format!(
        "{BASE}material sand {{ bingham density 1950 kg/m3 viscosity 0.15 Pa.s yield_stress 750 Pa }}\nregion sand box (0.5, 0) (1.5, 0.5)\nwater level 1 m\nprofile surface from x = 0.1 m to 3 m points 10 at t = 0.5 s\nprofile surface of sand from x = 0.1 m to 3 m points 20 at t = 0.5 s\nset viscosity implicit\n"
    );
    let s = ok(&src);
    let p = &s.scene.output.profiles;
    assert_eq!((p[0].material, p[1].material), (None, Some(0)));
    assert_eq!(p[1].points, 20);
    assert_eq!(s.scene.numerics.viscous_solver, ViscousSolver::Implicit);
    let explicit = ok(&src.replace("set viscosity implicit", "set viscosity explicit"));
    assert_eq!(
        explicit.scene.numerics.viscous_solver,
        ViscousSolver::Explicit
    );
    assert_eq!(
        ok(&format!("{BASE}water level 1 m\n"))
            .scene
            .numerics
            .viscous_solver,
        ViscousSolver::Auto,
        "documented default"
    );
    // Line 10 is the soil profile, line 11 the setting.
    error_at(
        &src.replace("surface of sand", "surface of clay"),
        10,
        20,
        "undefined material `clay`",
    );
    error_at(
        &src.replace("set viscosity implicit", "set viscosity 3"),
        11,
        15,
        "takes a word",
    );
    error_at(
        &src.replace("set viscosity implicit", "set cfl implicit"),
        11,
        9,
        "takes a number",
    );
}

#[test]
fn reports_render_with_file_line_caret_and_hint() {
    let src = "dimension 2\nspacing 3 s\n";
    let e = fails(src);
    let text = e.render("site.sw", src, false);
    assert!(text.contains("site.sw:2:9"), "{text}");
    assert!(text.contains("spacing 3 s"), "{text}");
    assert!(text.contains("for example"), "{text}");
}

#[test]
fn excluded_mass_shifting_and_scheme_settings() {
    use slidewave_core::scene::{PressureScheme, Shifting};
    let w = "water level 1 m\n";
    let s = ok(&format!(
        "{BASE}{w}set max_excluded 1 %\nset shifting off\nset shifting_coef 3\nset scheme riemann\n"
    ));
    let n = &s.scene.numerics;
    assert!((n.max_excluded - 0.01).abs() < 1e-15);
    assert_eq!(n.shifting, Shifting::Off);
    assert_eq!(n.shifting_coef, 3.0);
    assert_eq!(n.pressure_scheme, PressureScheme::Riemann);
    let s = ok(&format!(
        "{BASE}{w}set max_excluded 0.02\nset shifting on\nset scheme classic\n"
    ));
    assert!((s.scene.numerics.max_excluded - 0.02).abs() < 1e-15);
    assert_eq!(s.scene.numerics.shifting, Shifting::On);
    assert_eq!(s.scene.numerics.pressure_scheme, PressureScheme::Classic);
    // Defaults: 5%, auto, classic.
    let d = ok(&format!("{BASE}{w}")).scene.numerics;
    assert_eq!(
        (d.max_excluded, d.shifting, d.pressure_scheme),
        (0.05, Shifting::Auto, PressureScheme::Classic)
    );
    error_at(
        &format!("{BASE}{w}set max_excluded 150 %\n"),
        7,
        18,
        "from 0 % to 100 %",
    );
    error_at(
        &format!("{BASE}{w}set shifting maybe\n"),
        7,
        14,
        "takes a word",
    );
    error_at(
        &format!("{BASE}{w}set shifting riemann\n"),
        7,
        14,
        "on, off or auto",
    );
    error_at(&format!("{BASE}{w}set scheme 2\n"), 7, 12, "takes a word");
    error_at(&format!("{BASE}{w}set shifting_coef 0\n"), 7, 19, "above 0");
}

#[test]
fn pair_loops_setting() {
    use slidewave_core::scene::PairLoops;
    let w = "water level 1 m\n";
    let loops = |extra: &str| ok(&format!("{BASE}{w}{extra}")).scene.numerics.pair_loops;
    assert_eq!(loops(""), PairLoops::List);
    assert_eq!(loops("set pair_loops cells\n"), PairLoops::Cells);
    assert_eq!(loops("set pair_loops list\n"), PairLoops::List);
    error_at(
        &format!("{BASE}{w}set pair_loops volume\n"),
        7,
        16,
        "list or cells",
    );
    error_at(
        &format!("{BASE}{w}set pair_loops grid\n"),
        7,
        16,
        "takes a word",
    );
}

#[test]
fn shifting_density_setting() {
    use slidewave_core::scene::ShiftDensity;
    let w = "water level 1 m\n";
    let density = |extra: &str| {
        ok(&format!("{BASE}{w}{extra}"))
            .scene
            .numerics
            .shifting_density
    };
    assert_eq!(density(""), ShiftDensity::Taylor);
    assert_eq!(
        density("set shifting_density volume\n"),
        ShiftDensity::Volume
    );
    assert_eq!(
        density("set shifting_density taylor\n"),
        ShiftDensity::Taylor
    );
    error_at(
        &format!("{BASE}{w}set shifting_density on\n"),
        7,
        22,
        "taylor or volume",
    );
    error_at(
        &format!("{BASE}{w}set shifting_density mass\n"),
        7,
        22,
        "takes a word",
    );
}

#[test]
fn own_pressure_cap_setting() {
    let w = "water level 1 m\n";
    let cap = |extra: &str| {
        ok(&format!("{BASE}{w}{extra}"))
            .scene
            .numerics
            .own_pressure_cap
    };
    assert_eq!(cap(""), None);
    assert_eq!(cap("set own_pressure_cap 3\n"), Some(3.0));
    error_at(
        &format!("{BASE}{w}set own_pressure_cap 0\n"),
        7,
        22,
        "above 0",
    );
    error_at(
        &format!("{BASE}{w}set own_pressure_cap 500\n"),
        7,
        22,
        "at most 100",
    );
    error_at(
        &format!("{BASE}{w}set own_pressure_cap on\n"),
        7,
        22,
        "takes a number",
    );
    // The scene's own check points at the setting.
    error_at(
        &format!("{BASE}{w}set scheme riemann\nset own_pressure_cap 3\n"),
        8,
        1,
        "classic pressure scheme",
    );
}

#[test]
fn wall_height_settings() {
    use slidewave_core::scene::WallHeight;
    let w = "water level 1 m\n";
    let height = |extra: &str| ok(&format!("{BASE}{w}{extra}")).scene.numerics.wall_height;
    assert_eq!(height(""), WallHeight::Reach);
    assert_eq!(height("set wall_height top\n"), WallHeight::Top);
    assert_eq!(height("set wall_height reach\n"), WallHeight::Reach);
    assert_eq!(height("set wall_height 120 cm\n"), WallHeight::At(1.2));
    error_at(
        &format!("{BASE}{w}set wall_height riemann\n"),
        7,
        17,
        "reach, top or a height",
    );
    error_at(
        &format!("{BASE}{w}set wall_height 2\n"),
        7,
        17,
        "needs a length",
    );
}

/// A pressure gauge buried in the bed is refused at its statement; one on the bed's
/// surface (a bottom sensor) or in the water passes.
#[test]
fn a_pressure_gauge_inside_the_bed_is_refused() {
    let w = "water level 1 m\nbathymetry polyline (0, 2) (2, 0) (4, 0)\n";
    error_at(
        &format!("{BASE}{w}gauge pressure at (0.5, 0.5)\n"),
        8,
        1,
        "0.7071 m inside a solid",
    );
    let s = ok(&format!(
        "{BASE}{w}gauge pressure at (3, 0)\ngauge pressure at (1, 1.005)\ngauge pressure at (3, 0.5)\n"
    ));
    assert_eq!(s.scene.output.gauges.len(), 3);
}

#[test]
fn the_shape_hint_lists_every_shape() {
    let e = fails(&format!(
        "{BASE}water level 1 m\nregion water hexagon (0, 0)\n"
    ));
    let hint = format!("{} {}", e.message, e.help.unwrap_or_default());
    for shape in ["half_ellipsoid", "sech_mound", "extrude", "circle"] {
        assert!(hint.contains(shape), "{hint}");
    }
}

/// A material that no region or slide uses is noted, with the line that defines it.
#[test]
fn an_unused_material_is_noted_with_its_line() {
    let s = ok(
        "dimension 2\nspacing 0.05 m\nduration 0.1 s\ndomain (0, 0) (1, 1) walls left right bottom\nmaterial water { newtonian density 1000 kg/m3 viscosity 1.0e-3 Pa.s }\nmaterial oil { newtonian density 900 kg/m3 viscosity 0.1 Pa.s }\nregion water box (0, 0) (1, 0.5)\n",
    );
    assert!(
        s.defaults
            .iter()
            .any(|d| d == "note: material oil (line 6) is defined but not used"),
        "{:?}",
        s.defaults
    );
}

/// A spacing override that is not a positive length is refused at the `spacing` statement.
#[test]
fn a_bad_spacing_override_is_refused_at_the_spacing_line() {
    let src = format!("{BASE}water level 1 m\n");
    for bad in [-0.02, 0.0, f64::NAN] {
        let opts = CompileOptions {
            spacing: Some(bad),
            ..CompileOptions::default()
        };
        match compile(&src, &opts) {
            Ok(_) => panic!("--spacing {bad} compiled"),
            Err(e) => {
                assert_eq!(e.line, 3, "{e}");
                assert!(e.message.contains("not a positive length"), "{e}");
                assert!(e.help.is_some());
            }
        }
    }
}

/// Inputs that used to crash the process: 15,000 signs or 20,000 powers overflowed the stack,
/// and an error past column 65,535 panicked inside the renderer. Now each is a located error
/// that renders.
#[test]
fn deep_and_long_inputs_give_located_errors() {
    let base = "dimension 2\nspacing 5 cm\nduration 1 s\ndomain (0,0) (2, 1) walls bottom\nwater level 0.5 m\n";
    for (expr, needle) in [
        (format!("{}1", "-".repeat(15_000)), "signs"),
        (
            format!("{}1{}", "abs(".repeat(5_000), ")".repeat(5_000)),
            "parentheses",
        ),
        (vec!["1"; 20_000].join("^"), "powers"),
    ] {
        let src = format!("{base}let a = {expr}\n");
        let e = fails(&src);
        assert_eq!(e.line, 6, "{e}");
        assert!(
            e.message.contains("nested too deeply") && e.message.contains(needle),
            "{e}"
        );
        assert!(e.render("t.sw", &src, false).contains("nested too deeply"));
    }
    // A unit error at the end of a polyline 150,000 characters long.
    let points: Vec<String> = (0..12_000).map(|i| format!("({i}, 0.1)")).collect();
    let src = format!(
        "{base}bathymetry polyline {} (1, 0.1 kg)\n",
        points.join(" ")
    );
    let e = fails(&src);
    assert!(e.column > 65_535, "{e}");
    let shown = e.render("t.sw", &src, false);
    assert!(
        shown.contains("excerpt of line 6") && shown.contains("0.1 kg"),
        "{shown}"
    );
}

/// Byte-order marks and files that are not files: a BOM before a scenario is skipped, a BOM
/// before a header-less transect no longer hides its first row, and a device (`/dev/zero`
/// grew memory without bound) is refused at the statement before anything is read.
#[test]
fn byte_order_marks_and_devices() {
    let base = "dimension 2\nspacing 5 cm\nduration 1 s\ndomain (0,0) (2, 1) walls bottom\nwater level 0.5 m\n";
    let s = ok(&format!("\u{feff}{base}"));
    assert_eq!(s.scene.dimension, 2);
    let dir = std::env::temp_dir().join(format!("sw-dsl-bom-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("tmp");
    std::fs::write(dir.join("bed.csv"), "\u{feff}0, 0.3\n1, 0.2\n2, 0.1\n").expect("write");
    let opts = CompileOptions {
        base_dir: dir.clone(),
        ..CompileOptions::default()
    };
    let src = format!("{base}bathymetry from \"bed.csv\"\n");
    let s = compile(&src, &opts).unwrap_or_else(|e| panic!("{e}"));
    assert!(
        matches!(s.scene.walls.last(), Some(Wall::Polyline(p)) if p.len() == 3 && p[0] == [0.0, 0.3]),
        "{:?}",
        s.scene.walls.last()
    );
    // A grid that covers only part of the domain is refused at its statement.
    std::fs::write(
        dir.join("small.asc"),
        "ncols 2\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 0.5\n0.1 0.1\n0.1 0.1\n",
    )
    .expect("write");
    let src3 = "dimension 3\nspacing 5 cm\nduration 1 s\ndomain (0,0,0) (2, 2, 1)\nbathymetry from \"small.asc\"\nwater level 0.5 m\n";
    let e = compile(src3, &opts).expect_err("a grid short of the domain");
    assert_eq!((e.line, e.column), (5, 1), "{e}");
    assert!(e.message.contains("the grid covers"), "{e}");
    if std::path::Path::new("/dev/zero").exists() {
        let e = fails(&format!("{base}bathymetry from \"/dev/zero\"\n"));
        assert_eq!((e.line, e.column), (6, 17), "{e}");
        assert!(e.message.contains("not a regular file"), "{e}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// `reference gauges from ...`: the record's columns go with the gauge statements in order
/// (tracks first in the scene), scales and shifts take their units, a record that is not
/// found is noted (not an error), and a record that is found is read at compile time so that
/// a wrong column is an error at the statement.
#[test]
fn a_reference_record_maps_columns_to_gauges() {
    let dir = std::env::temp_dir().join(format!("sw-reference-{}", std::process::id()));
    std::fs::create_dir_all(dir.join("data")).expect("temp folder");
    std::fs::write(
        dir.join("data/rec.txt"),
        "# t [ms], front [cm], surface [cm]\nt front surface\n0 50 1\n100 60 2\n",
    )
    .expect("write");
    let base = format!(
        "{BASE}water level 1 m\nmaterial b {{ rigid density 2000 kg/m3 }}\nslide b box (2, 0.1) (2.2, 0.3) {{ free }}\ntrack b\ngauge surface at x = 1 m\ngauge pressure at (1 m, 0.1 m)\ngauge front\n"
    );
    let opts = CompileOptions {
        base_dir: dir.clone(),
        data_dir: Some(dir.join("data")),
        ..CompileOptions::default()
    };
    let line = "reference gauges from \"rec.txt\" time column 1 scaled by 1 ms shifted by 0.1 s until 0.15 s columns 3, skip, 2 scaled by 1 cm\n";
    let s = compile(&format!("{base}{line}"), &opts)
        .unwrap_or_else(|e| panic!("{}", e.render("t.sw", &base, false)));
    let r = s.scene.output.reference.expect("a reference");
    assert_eq!(r.path, Some(dir.join("data/rec.txt").display().to_string()));
    assert_eq!((r.time_column, r.time_scale, r.time_shift), (1, 1e-3, 0.1));
    assert_eq!(r.window, [None, Some(0.15)]);
    assert_eq!((r.value_scale, r.value_shift), (0.01, 0.0));
    // The track (2D: eight columns after time: centre, velocity, displacement, force and
    // torque) comes first, so the surface gauge is gauge 1, column 9, and the front gauge 3,
    // column 11.
    let mapped: Vec<(usize, usize, usize)> = r
        .gauges
        .iter()
        .map(|c| (c.gauge, c.csv, c.record))
        .collect();
    assert_eq!(mapped, vec![(1, 9, 3), (3, 11, 2)]);
    assert!(s.notes[0].contains("2 rows, for 2 gauges"), "{:?}", s.notes);

    // Not found: compiled all the same, with a note of where it was looked for.
    let s = ok(&format!(
        "{base}reference gauges from \"absent.csv\" time column 1 columns 2, skip, skip\n"
    ));
    assert_eq!(s.scene.output.reference.and_then(|r| r.path), None);
    assert!(s.notes[0].contains("not found"), "{:?}", s.notes);

    let refused = |line: &str, needle: &str| {
        let src = format!("{base}{line}");
        match compile(&src, &opts) {
            Ok(_) => panic!("compiled: {line}"),
            Err(e) => {
                assert_eq!(e.line, 13, "{e}");
                assert!(
                    e.message.contains(needle),
                    "`{}` lacks `{needle}`",
                    e.message
                );
                assert!(e.help.is_some(), "{e}");
            }
        }
    };
    refused(
        "reference gauges from \"rec.txt\" time column 1 columns 2, 3\n",
        "2 columns for 3 gauge statements",
    );
    refused(
        "reference gauges from \"rec.txt\" time column 0 columns 2, skip, skip\n",
        "whole number from 1",
    );
    refused(
        "reference gauges from \"rec.txt\" time column 1 columns 2, skip, skip scaled by 1 s\n",
        "needs a length",
    );
    refused(
        "reference gauges from \"rec.txt\" time column 1 scaled by 1 m columns 2, skip, skip\n",
        "needs a time",
    );
    refused(
        "reference gauges from \"rec.txt\" time column 1 columns 2, 3, skip scaled by 1 cm\n",
        "one scale for pressure and length",
    );
    refused(
        "reference gauges from \"rec.txt\" time column 1 columns 7, skip, skip\n",
        "no column 7",
    );
    refused(
        "reference gauges from \"rec.txt\" time column 1 columns skip, skip, skip\n",
        "every gauge is skipped",
    );
    refused(
        "reference gauges from \"rec.txt\" time column 1 from 1 s until 0.5 s columns 2, skip, skip\n",
        "is empty",
    );
    std::fs::remove_dir_all(&dir).ok();
}

/// The published records the scenarios name read through the statement: Martin & Moyce's
/// front (a header and a text column), the Enet & Grilli gauges (fixed-width numbers) and the
/// NTHMP benchmark 4 gauges (a `#` line, centimetres). Skipped without the data folder.
#[test]
fn the_published_records_read() {
    let Some(data) = std::env::var_os("SLIDEWAVE_DATA")
        .map(std::path::PathBuf::from)
        .or_else(|| {
            let d = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../shared/data");
            d.is_dir().then_some(d)
        })
    else {
        println!(
            "skipped: no data folder (SLIDEWAVE_DATA); the records are listed in tests/data/SOURCES.md"
        );
        return;
    };
    let opts = CompileOptions {
        data_dir: Some(data),
        ..CompileOptions::default()
    };
    let base = format!("{BASE}water level 1 m\ngauge front\ngauge surface at x = 1 m\n");
    for (line, rows) in [
        (
            "reference gauges from \"martin_moyce_1952_surge_front__pysph.csv\" time column 3 columns 4, skip scaled by 1 m",
            25,
        ),
        (
            "reference gauges from \"enet_grilli_2007_d120mm__nhwave.dat\" time column 1 columns 2, 3 scaled by 1 mm",
            3906,
        ),
        (
            "reference gauges from \"nthmp_bm4_irphe_test17_gauges__reef3d.txt\" time column 1 shifted by -48 s columns 2, 3 scaled by 1 cm",
            2001,
        ),
    ] {
        let src = format!("{base}{line}\n");
        let s =
            compile(&src, &opts).unwrap_or_else(|e| panic!("{}", e.render("t.sw", &src, false)));
        match s.notes.first() {
            Some(n) if n.contains(&format!("({rows} rows")) => {}
            other => panic!("{line}: {other:?}"),
        }
    }
}
