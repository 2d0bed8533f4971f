//! A small run's `.vtu` and `.pvd` files read back by Python meshio in a subprocess (a
//! malformed file can crash a reader): point counts and field values must match.
//!
//! Needs `python3 -m pip install meshio numpy`. When meshio is missing the test says so and
//! passes, unless SLIDEWAVE_REQUIRE_MESHIO=1 (CI sets it), when it fails.

use slidewave_cases::dam_break_2d;
use slidewave_core::runner::{RunOptions, run};
use slidewave_core::{Real, build};
use std::path::Path;
use std::process::Command;

const READER: &str = r#"
import json, sys, xml.etree.ElementTree as ET, os
import meshio
out = sys.argv[1]
pvd = [f for f in os.listdir(out) if f.endswith('.pvd')][0]
root = ET.parse(os.path.join(out, pvd)).getroot()
sets = [(float(d.get('timestep')), d.get('file')) for d in root.iter('DataSet')]
t, last = sets[-1]
m = meshio.read(os.path.join(out, last))
cells = sum(len(c.data) for c in m.cells if c.type == 'vertex')
w = meshio.read(os.path.join(out, [f for f in os.listdir(out) if f.endswith('_walls.vtu')][0]))
print(json.dumps({
    'snapshots': len(sets), 'last_time': t, 'points': int(m.points.shape[0]), 'vertex_cells': int(cells),
    'z_max_abs': float(abs(m.points[:, 2]).max()),
    'first_point': [float(x) for x in m.points[0]],
    'pressure0': float(m.point_data['pressure'][0]), 'density0': float(m.point_data['density'][0]),
    'velocity0': [float(x) for x in m.point_data['velocity'][0]], 'id0': int(m.point_data['id'][0]),
    'material_max': int(m.point_data['material'].max()), 'wall_points': int(w.points.shape[0]),
}))
"#;

fn meshio_available() -> bool {
    Command::new("python3")
        .args(["-c", "import meshio, numpy"])
        .output()
        .map(|o| o.status.success())
        .unwrap_or(false)
}

/// The reader's JSON field `key` as a number.
fn number(json: &serde_json::Value, key: &str) -> f64 {
    json[key]
        .as_f64()
        .unwrap_or_else(|| panic!("{key} is not a number in {json}"))
}

/// The reader's JSON field `key` as a list of numbers.
fn list(json: &serde_json::Value, key: &str) -> Vec<f64> {
    json[key]
        .as_array()
        .unwrap_or_else(|| panic!("{key} is not a list in {json}"))
        .iter()
        .map(|x| x.as_f64().expect("number"))
        .collect()
}

fn readback<T: Real>(dir: &Path) {
    let scene = dam_break_2d(0.05, 0.5, 1.0, 2.0, 1.5, 0.05);
    let mut sim = build::<T, 2>(&scene).expect("builds");
    let opts = RunOptions {
        vtk_every: Some(0.02),
        ..RunOptions::for_scene(&scene, Some(dir.to_path_buf()), 1)
    };
    let rep = run(&mut sim, &opts, &mut |_| {}).expect("runs");
    assert!(dir.join("run.json").exists());
    let text = std::fs::read_to_string(dir.join("run.json")).expect("run.json");
    let json: serde_json::Value = serde_json::from_str(&text).expect("run.json is JSON");
    for key in [
        "particle_steps_per_second",
        "wall_seconds",
        "steps",
        "precision",
        "threads",
    ] {
        assert!(json.get(key).is_some(), "run.json lacks {key}");
    }
    assert_eq!(json["steps"].as_u64(), Some(rep.steps));
    assert_eq!(json["precision"].as_str(), Some(T::NAME));
    assert!(
        json["dt"]["governing"].is_string(),
        "run.json lacks dt.governing"
    );
    // The steps' phases account for the steps' wall time, which lies within the run's.
    let phases = &json["step_phases"];
    let steps_s = phases["steps_s"]
        .as_f64()
        .expect("run.json lacks step_phases.steps_s");
    let sum: f64 = [
        "integrate_s",
        "neighbours_s",
        "bodies_s",
        "continuity_s",
        "walls_s",
        "forces_s",
        "viscosity_s",
        "health_s",
    ]
    .iter()
    .map(|k| phases[k].as_f64().expect("a phase's seconds"))
    .sum();
    assert!(
        (sum - steps_s).abs() <= 1e-9 * steps_s,
        "{sum} vs {steps_s}"
    );
    let wall = json["wall_seconds"].as_f64().expect("wall seconds");
    assert!(
        steps_s > 0.0 && steps_s <= wall,
        "steps {steps_s} s of {wall} s"
    );
    assert!(phases["forces_s"].as_f64() > Some(0.0));
    let out = Command::new("python3")
        .arg("-c")
        .arg(READER)
        .arg(dir)
        .output()
        .expect("python3 runs");
    assert!(
        out.status.success(),
        "reader failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8_lossy(&out.stdout).to_string();
    eprintln!("meshio ({}): {text}", T::NAME);
    let got: serde_json::Value = serde_json::from_str(&text).expect("the reader prints JSON");
    assert_eq!(number(&got, "snapshots") as usize, rep.snapshots);
    assert_eq!(rep.snapshots, 4, "t = 0, 0.02, 0.04 and the final 0.05");
    assert!((number(&got, "last_time") - sim.time).abs() < 1e-9);
    assert_eq!(number(&got, "points") as usize, sim.fluid.len());
    assert_eq!(number(&got, "vertex_cells") as usize, sim.fluid.len());
    assert_eq!(number(&got, "wall_points") as usize, sim.walls.len());
    assert_eq!(number(&got, "z_max_abs"), 0.0);
    // Values round-trip exactly in the file's precision (json prints them with 17 digits).
    let tol = if T::NAME == "f32" { 1e-6 } else { 1e-12 };
    let close = |a: f64, b: f64| (a - b).abs() <= tol * (1.0 + b.abs());
    let p0 = list(&got, "first_point");
    assert!(
        close(p0[0], sim.fluid.pos[0][0].to_f64()) && close(p0[1], sim.fluid.pos[0][1].to_f64())
    );
    assert!(close(number(&got, "pressure0"), sim.fluid.pres[0].to_f64()));
    assert!(close(number(&got, "density0"), sim.fluid.rho[0].to_f64()));
    let v0 = list(&got, "velocity0");
    assert!(
        close(v0[0], sim.fluid.vel[0][0].to_f64())
            && close(v0[1], sim.fluid.vel[0][1].to_f64())
            && v0[2] == 0.0
    );
    assert_eq!(number(&got, "id0") as u32, sim.fluid.id[0]);
    assert_eq!(number(&got, "material_max"), 0.0);
}

#[test]
fn vtu_and_pvd_read_back_with_meshio() {
    if !meshio_available() {
        assert!(
            std::env::var("SLIDEWAVE_REQUIRE_MESHIO").is_err(),
            "meshio is required here: python3 -m pip install meshio numpy"
        );
        eprintln!("SKIPPED: python3 with meshio not found (python3 -m pip install meshio numpy)");
        return;
    }
    let base = std::env::temp_dir().join(format!("slidewave-vtk-{}", std::process::id()));
    for (i, prec) in ["f64", "f32"].iter().enumerate() {
        let dir = base.join(prec);
        let _ = std::fs::remove_dir_all(&dir);
        if i == 0 {
            readback::<f64>(&dir);
        } else {
            readback::<f32>(&dir);
        }
    }
    let _ = std::fs::remove_dir_all(&base);
}
