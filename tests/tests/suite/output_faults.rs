//! Faults of the output: an I/O error names the file and the simulated time, leaves no
//! temporary file behind, and the run still writes `run.json` (status "failed") when it can.
//! The faults are made by putting a folder where the run writes a file.

use slidewave_cases::hydrostatic_tank;
use slidewave_core::build;
use slidewave_core::runner::{RunError, RunOptions, run};
use slidewave_core::scene::Gauge;

fn tmp(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("slidewave-fault-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).expect("tmp dir");
    d
}

/// Runs a still tank (0.05 m, to 0.1 s, snapshots every 0.02 s, one gauge) into `dir`.
fn run_into(dir: &std::path::Path) -> Result<(), RunError> {
    let mut scene = hydrostatic_tank(2, 0.05, 1.0, 0.5, 0.1);
    scene.name = "tank".into();
    scene.output.vtk_every = Some(0.02);
    scene.output.gauges.push(Gauge::Pressure(vec![0.5, 0.1]));
    let mut sim = build::<f64, 2>(&scene).expect("builds");
    let opts = RunOptions::for_scene(&scene, Some(dir.to_path_buf()), 1);
    run(&mut sim, &opts, &mut |_| {}).map(|_| ())
}

fn no_temporary_files(dir: &std::path::Path) {
    for e in std::fs::read_dir(dir).expect("dir").flatten() {
        let name = e.file_name().to_string_lossy().to_string();
        assert!(!name.ends_with(".tmp"), "left behind: {name}");
    }
}

#[test]
fn a_gauge_file_that_cannot_be_created_is_named_with_the_time() {
    let dir = tmp("gauges");
    std::fs::create_dir_all(dir.join("gauges.csv")).expect("a folder in the way");
    let Err(e @ RunError::Io { .. }) = run_into(&dir) else {
        panic!("the run must stop on the output error");
    };
    let text = e.to_string();
    assert!(
        text.contains("gauges.csv") && text.contains("t = 0 s"),
        "{text}"
    );
    let json = std::fs::read_to_string(dir.join("run.json")).expect("run.json");
    assert!(
        json.contains("\"status\": \"failed: output error"),
        "{json}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_snapshot_that_cannot_be_written_leaves_no_temporary_file() {
    let dir = tmp("snapshot");
    // The second snapshot's name is taken by a folder with a file in it: the rename fails.
    let blocked = dir.join("tank_00002.vtu");
    std::fs::create_dir_all(&blocked).expect("a folder in the way");
    std::fs::write(blocked.join("keep"), "x").expect("write");
    let Err(e @ RunError::Io { time, .. }) = run_into(&dir) else {
        panic!("the run must stop on the output error");
    };
    let text = e.to_string();
    assert!(
        text.contains("tank_00002.vtu") && time > 0.03 && time < 0.05,
        "{text}"
    );
    no_temporary_files(&dir);
    assert!(dir.join("run.json").exists());
    let _ = std::fs::remove_dir_all(&dir);
}
