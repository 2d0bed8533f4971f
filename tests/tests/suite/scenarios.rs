//! The scenario language end to end: every bundled scenario checks and builds, the
//! dam-break scenario reproduces the core's dam break, still water over a slope stays at rest,
//! the free-surface gauge finds still water's level, and gauges/profiles reach their CSVs.

use slidewave_cases::dam_break_2d;
use slidewave_core::gauges::surface_elevation;
use slidewave_core::runner::{RunOptions, run};
use slidewave_core::{Scene, build};
use slidewave_tests::{advance, csv_with_header, front, load_scenario, scenarios_dir};

fn load(name: &str, spacing: Option<f64>) -> Scene {
    load_scenario(name, spacing)
}

#[test]
fn every_bundled_scenario_checks_and_builds() {
    let mut n = 0;
    for entry in std::fs::read_dir(scenarios_dir()).expect("scenarios/") {
        let path = entry.expect("entry").path();
        if path.extension().and_then(|e| e.to_str()) != Some("sw") {
            continue;
        }
        let name = path
            .file_name()
            .and_then(|s| s.to_str())
            .unwrap_or_default()
            .to_string();
        let scene = load(&name, None);
        let particles = match scene.dimension {
            2 => build::<f64, 2>(&scene).map(|s| s.particle_count()),
            _ => build::<f64, 3>(&scene).map(|s| s.particle_count()),
        }
        .unwrap_or_else(|e| panic!("{name}: {e}"));
        assert!(particles > 0);
        n += 1;
    }
    assert!(n >= 4, "the four validation scenarios are bundled");
}

#[test]
fn dam_break_scenario_gives_the_core_dam_break_front() {
    let dp = 0.05; // 40 particles across the column height, as in the core's test
    let from_file = load("dam-break-2d.sw", Some(dp));
    let in_code = dam_break_2d(dp, 1.0, 2.0, 4.0, 3.0, 1.0);
    let mut a = build::<f64, 2>(&from_file).expect("builds");
    let mut b = build::<f64, 2>(&in_code).expect("builds");
    assert_eq!(a.fluid.len(), b.fluid.len());
    advance(&mut a, 0.3, 2);
    advance(&mut b, 0.3, 2);
    let (fa, fb) = (front(&a), front(&b));
    eprintln!("front at 0.3 s: scenario {fa:.5} m, core case {fb:.5} m");
    // The two differ only in wall particles far above the flow (the scenario's walls reach
    // past the domain top) and so in summation order: a tenth of a spacing is ample.
    assert!((fa - fb).abs() < 0.1 * dp, "{fa} vs {fb}");
}

#[test]
fn still_water_over_a_slope_stays_at_rest_and_its_surface_is_found() {
    let scene = load("still-water-slope.sw", None);
    let mut sim = build::<f64, 2>(&scene).expect("builds");
    let dp = scene.spacing;
    let depth: f64 = 0.5;
    // Free-surface gauge on still water: the fluid fraction crosses 1/2 at the level.
    let eta0 = surface_elevation(&sim, &[0.5]);
    advance(&mut sim, 3.0, 2);
    let eta = surface_elevation(&sim, &[0.5]);
    let speed = sim.max_speed() / (9.81 * depth).sqrt();
    eprintln!(
        "still water on a slope: max speed / sqrt(g H) = {speed:.5} after 3 s; surface at x = 0.5: {eta0:.5} m at t = 0, {eta:.5} m at 3 s (level {depth})"
    );
    assert!(speed < 0.01, "largest speed {speed:.5} sqrt(gH)");
    // A quarter spacing: the crossing of a kernel-smoothed fraction sits within the top
    // particle layer's half thickness of the level.
    assert!((eta0 - depth).abs() < 0.25 * dp, "surface {eta0} at t = 0");
    assert!((eta - depth).abs() < 0.25 * dp, "surface {eta} after 3 s");
}

#[test]
fn gauges_and_profiles_reach_their_csv_files_with_units() {
    let mut scene = load("dam-break-2d.sw", Some(0.05));
    scene.duration = 0.2;
    let dir = std::env::temp_dir().join(format!("slidewave-gauges-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let mut sim = build::<f64, 2>(&scene).expect("builds");
    let opts = RunOptions::for_scene(&scene, Some(dir.clone()), 2);
    run(&mut sim, &opts, &mut |_| {}).expect("runs");
    let (mut gauges, header) = csv_with_header(&dir.join("gauges.csv"));
    assert_eq!(
        header[..4],
        [
            "time [s]",
            "surface at (0.5) m [m]",
            "surface at (2) m [m]",
            "pressure at (3.99;0.2) m [Pa]"
        ],
        "{header:?}"
    );
    let rows: Vec<csv::StringRecord> = gauges.records().map(|r| r.expect("row")).collect();
    assert!(rows.len() >= 40, "0.2 s at 0.005 s: {} rows", rows.len());
    let first: f64 = rows[0][1].parse().expect("surface in the column at t = 0");
    assert!((first - 2.0).abs() < 0.25 * 0.05, "column top {first}");
    assert!(
        rows[0][2].is_empty(),
        "dry at x = 2 m at t = 0 is an empty field"
    );
    let (mut profiles, header) = csv_with_header(&dir.join("profiles.csv"));
    assert_eq!(
        header,
        [
            "profile",
            "requested time [s]",
            "time [s]",
            "x [m]",
            "y [m]",
            "surface [m]",
            "surface of"
        ]
    );
    assert_eq!(
        profiles.records().count(),
        81,
        "one profile time (0.2 s) within the run, 81 points"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// The Rzadkiewicz sand slide, coarse and short (the full run is the ignored test of the same case): it
/// builds with implicit viscosity, runs, writes the soil-surface and free-surface profiles,
/// and the state its last snapshot was written from holds both phases.
#[test]
fn rzadkiewicz_scenario_runs_with_a_soil_surface_profile() {
    let mut scene = load("rzadkiewicz-1997-sand.sw", Some(0.04));
    scene.duration = 0.1;
    for p in scene.output.profiles.iter_mut() {
        p.times = vec![0.0, 0.1];
    }
    let sand = scene
        .fluids
        .iter()
        .position(|f| f.name == "sand")
        .expect("sand");
    assert_eq!(
        scene
            .output
            .profiles
            .iter()
            .map(|p| p.material)
            .collect::<Vec<_>>(),
        vec![None, Some(sand)]
    );
    let dir = std::env::temp_dir().join(format!("slidewave-rzad-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let mut sim = build::<f64, 2>(&scene).expect("builds");
    assert!(sim.plan.implicit_viscosity && sim.plan.bingham && sim.plan.phases == 2);
    let opts = RunOptions::for_scene(&scene, Some(dir.clone()), 2);
    let rep = run(&mut sim, &opts, &mut |_| {}).expect("runs");
    assert_eq!(rep.viscosity.solver, "implicit");
    assert_eq!(rep.dt.governing, "cfl");
    let (mut profiles, _) = csv_with_header(&dir.join("profiles.csv"));
    let rows: Vec<csv::StringRecord> = profiles.records().map(|r| r.expect("row")).collect();
    // The sand's top edge starts at z = 1.6 m from x = 0 to 0.65 m; beyond it no sand.
    let mut checked = 0;
    for f in &rows {
        if &f[6] != "sand" || &f[1] != "0" {
            continue;
        }
        let x: f64 = f[3].parse().expect("x");
        if x > 0.1 && x < 0.55 {
            let z: f64 = f[5].parse().expect("sand surface");
            assert!((z - 1.6).abs() < 0.5 * 0.04, "sand surface at x = {x}: {z}");
            checked += 1;
        } else if x > 0.65 + 3.0 * 0.04 {
            assert!(f[5].is_empty(), "no sand at x = {x}: {}", &f[5]);
        }
    }
    assert!(checked > 10, "{checked} sand surface points checked");
    assert!(rows.iter().any(|f| &f[6] == "fluid"));
    // A fluid snapshot was written, from a state that still holds both phases (the file's
    // fields themselves are read back by tests/vtk_readback.rs).
    let snap = std::fs::read_dir(&dir)
        .expect("out")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| {
            p.extension().is_some_and(|e| e == "vtu") && !p.to_string_lossy().contains("walls")
        })
        .max()
        .expect("a snapshot");
    let mats: std::collections::BTreeSet<u16> = sim.fluid.material.iter().copied().collect();
    assert_eq!(mats.len(), 2, "{}", snap.display());
    let _ = std::fs::remove_dir_all(&dir);
}

/// The domain walls are as thick as the kernel needs: ceil(2 h / dp) layers, so `smoothing
/// 2.5` gets 5 layers under the floor and the kernel of a particle on the floor is complete.
/// (The language once built 4 spacings whatever the smoothing.)
#[test]
fn domain_walls_are_as_thick_as_the_kernel_needs() {
    for (smoothing, layers) in [(1.5, 3usize), (2.0, 4), (2.5, 5), (3.0, 6)] {
        let src = format!(
            "dimension 2\nspacing 0.05 m\nduration 0.1 s\nsmoothing {smoothing}\ndomain (0, 0) (1, 1) walls left right bottom\nwater level 0.5 m\n"
        );
        let scene = slidewave_dsl::compile(&src, &slidewave_dsl::CompileOptions::default())
            .expect("compiles")
            .scene;
        let sim = build::<f64, 2>(&scene).expect("builds");
        let mut below: Vec<i64> = sim
            .walls
            .pos
            .iter()
            .filter(|p| p[1] < 0.0 && p[0] > 0.2 && p[0] < 0.8)
            .map(|p| (p[1] / 0.05).floor() as i64)
            .collect();
        below.sort_unstable();
        below.dedup();
        assert_eq!(below.len(), layers, "smoothing {smoothing}: {below:?}");
    }
}

/// A water level between lattice layers fills to the layer's top, and the initial pressure
/// starts from there: 0.35 m at 0.03 m fills to 0.36 m, and the top particles (at 0.345 m)
/// start half a spacing deep.
#[test]
fn a_level_between_layers_starts_its_pressure_from_the_filled_level() {
    let src = "dimension 2\nspacing 0.03 m\nduration 0.1 s\ndomain (0, 0) (1.2, 1) walls left right bottom\nwater level 0.35 m\n";
    let out =
        slidewave_dsl::compile(src, &slidewave_dsl::CompileOptions::default()).expect("compiles");
    assert!(
        out.defaults
            .iter()
            .any(|d| d.contains("fills to 0.360000 m")),
        "{:?}",
        out.defaults
    );
    let sim = build::<f64, 2>(&out.scene).expect("builds");
    let top = sim
        .fluid
        .pos
        .iter()
        .map(|p| p[1])
        .fold(f64::NEG_INFINITY, f64::max);
    assert!((top - 0.345).abs() < 1e-12, "top particle at {top}");
    // The top particles' pressure: rho g (0.36 - 0.345) = 147 Pa, not the 49 Pa of 0.35 m.
    let p_top: Vec<f64> = sim
        .fluid
        .pos
        .iter()
        .zip(&sim.fluid.pres)
        .filter(|(x, _)| (x[1] - top).abs() < 1e-9)
        .map(|(_, p)| *p)
        .collect();
    let mean = p_top.iter().sum::<f64>() / p_top.len() as f64;
    assert!(
        (mean - 1000.0 * 9.81 * 0.015).abs() < 5.0,
        "top pressure {mean}"
    );
}
