//! Checkpoint and restart through the command line: a run killed with SIGKILL at a random
//! moment and resumed ends bitwise identical to the same run uninterrupted (f32 and f64, 2D
//! and 3D, each with water, a Bingham soil and a rigid body); checkpoints that are damaged,
//! of another version or of a changed scenario are refused, and a damaged newest one falls
//! back to the one before it.

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_slidewave"))
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("slidewave-resume-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).expect("tmp dir");
    d
}

/// 2D: a block sliding down a slope into water (it stops at the slope's foot, so the sliding
/// motion's stop flag crosses a checkpoint) and a Bingham sand heap on the flat bed.
const SCENE_2D: &str = r#"scenario "restart-2d"
dimension 2
spacing 0.04 m
duration 0.5 s
domain (0, 0) (2.4 m, 1.0 m) walls right bottom
bathymetry polyline (-0.1, 1.0) (0.9, 0) (2.5, 0)
water level 0.7 m
material water { newtonian density 1000 kg/m3 viscosity 1.0e-3 Pa.s }
material sand  { bingham density 1900 kg/m3 viscosity 0.1 Pa.s yield_stress 100 Pa
                 regularisation 100 s max_viscosity 1e3 Pa.s }
material block { rigid density 2000 kg/m3 }
set viscosity implicit
region sand box (1.6 m, 0) (2.0 m, 0.2 m)
slide block triangle (0.3, 0.7) (0.6, 0.7) (0.6, 0.4) {
    slides along bathymetry
    stops at x = 0.8 m
}
track block
gauge surface at x = 1.2 m
gauge pressure at (2.38 m, 0.1 m)
profile surface from x = 0.1 m to 2.3 m points 12 at t = 0.1 s, 0.3 s
profile surface of sand from x = 1.4 m to 2.3 m points 10 at t = 0.2 s
output vtk every 0.05 s
output gauges every 0.01 s
"#;

/// 3D: a free rigid box sinking in a tank beside a Bingham sand layer.
const SCENE_3D: &str = r#"scenario "restart-3d"
dimension 3
spacing 0.04 m
duration 0.2 s
domain (0, 0, 0) (1.0, 0.4, 0.6) walls left right front back bottom
water level 0.4 m
material water { newtonian density 1000 kg/m3 viscosity 1.0e-3 Pa.s }
material sand  { bingham density 1900 kg/m3 viscosity 0.1 Pa.s yield_stress 100 Pa
                 regularisation 100 s max_viscosity 1e3 Pa.s }
material block { rigid density 1500 kg/m3 }
set viscosity implicit
region sand box (0.6, 0, 0) (1.0, 0.4, 0.2)
slide block box (0.1, 0.1, 0.25) (0.3, 0.3, 0.45) { free }
track block
gauge surface at (0.5 m, 0.2 m)
gauge pressure at (0.98, 0.2, 0.05)
profile surface from x = 0.05 m to 0.95 m points 10 at t = 0.1 s
output vtk every 0.05 s
output gauges every 0.01 s
"#;

fn run_args(scene: &Path, out: &Path, precision: &str, every: &str) -> Command {
    let mut c = bin();
    c.arg("run")
        .arg(scene)
        .arg("--out")
        .arg(out)
        .args([
            "--precision",
            precision,
            "--checkpoint-every",
            every,
            "--quiet",
        ])
        .stdout(Stdio::null())
        .stderr(Stdio::piped());
    c
}

fn lines(path: &Path) -> usize {
    std::fs::read_to_string(path).map_or(0, |s| s.lines().count())
}

/// A seed that differs from run to run (printed, so that a failure can be replayed by hand).
fn seed() -> u64 {
    let nanos = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.subsec_nanos() as u64);
    nanos ^ (u64::from(std::process::id()) << 20)
}

/// The files of a finished run that must match bit for bit: everything but run.json (wall
/// times) and the checkpoints (they record wall times too).
fn compared(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .expect("dir")
        .filter_map(Result::ok)
        .map(|e| e.file_name().to_string_lossy().to_string())
        .filter(|n| n != "run.json" && !n.ends_with(".swc"))
        .collect();
    names.sort();
    names
}

fn json(dir: &Path) -> serde_json::Value {
    let text = std::fs::read_to_string(dir.join("run.json")).expect("run.json");
    serde_json::from_str(&text).expect("run.json parses")
}

fn killed_and_resumed(name: &str, text: &str, precision: &str, every: &str) {
    let d = tmp(&format!("{name}-{precision}"));
    let scene = d.join("scene.sw");
    std::fs::write(&scene, text).expect("write");
    let whole = d.join("whole");
    let out = run_args(&scene, &whole, precision, every)
        .output()
        .expect("runs");
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let rows = lines(&whole.join("gauges.csv"));
    assert!(rows > 15, "{rows} gauge rows");

    // Kill at a random gauge row in the middle half of the run, once a checkpoint exists.
    let seed = seed();
    let target = rows / 4 + (seed as usize) % (rows / 2);
    let cut = d.join("cut");
    let mut child = run_args(&scene, &cut, precision, every)
        .spawn()
        .expect("starts");
    let started = Instant::now();
    loop {
        if let Some(status) = child.try_wait().expect("polls") {
            panic!(
                "the run ended ({status}) before the kill at gauge row {target} (seed {seed}); make the case longer"
            );
        }
        if cut.join("checkpoint.swc").exists() && lines(&cut.join("gauges.csv")) >= target {
            break;
        }
        assert!(started.elapsed() < Duration::from_secs(300), "no progress");
        std::thread::sleep(Duration::from_millis(1));
    }
    child.kill().expect("SIGKILL");
    let _ = child.wait();
    let at_kill = lines(&cut.join("gauges.csv"));
    assert!(
        !cut.join("run.json").exists(),
        "a killed run writes no report"
    );

    let out = bin().arg("resume").arg(&cut).output().expect("resumes");
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{err}");
    let from = err
        .lines()
        .find(|l| l.starts_with("resuming"))
        .unwrap_or_else(|| panic!("no resume line in {err}"));
    eprintln!("{name} {precision}: killed at gauge row {at_kill} of {rows} (seed {seed}); {from}");

    let names = compared(&whole);
    assert_eq!(names, compared(&cut), "the same files");
    assert!(names.iter().filter(|n| n.ends_with(".vtu")).count() > 4);
    for n in &names {
        let a = std::fs::read(whole.join(n)).expect("read");
        let b = std::fs::read(cut.join(n)).expect("read");
        assert!(
            a == b,
            "{n} differs after the resume ({name} {precision}, seed {seed})"
        );
    }
    let (a, b) = (json(&whole), json(&cut));
    assert_eq!(a["precision"], precision, "run.json names the precision");
    for key in [
        "steps",
        "simulated_time",
        "fluid_particles",
        "status",
        "snapshots",
        "precision",
    ] {
        assert_eq!(a[key], b[key], "run.json {key}");
    }
    let c = &a["checkpoints"];
    eprintln!(
        "{name} {precision}: {} steps, {} fluid particles; {} checkpoints of {} bytes, {:.4} s writing them; every file byte-identical",
        a["steps"],
        a["fluid_particles"],
        c["written"],
        c["last_bytes"],
        c["seconds"].as_f64().unwrap_or(0.0)
    );
    assert!(b["checkpoints"]["resumed_from"].as_f64().is_some());
    assert!(a["checkpoints"]["written"].as_u64().expect("count") >= 3);
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn a_killed_run_resumes_bitwise_identical_2d() {
    killed_and_resumed("2d", SCENE_2D, "f64", "0.04");
    killed_and_resumed("2d", SCENE_2D, "f32", "0.04");
    // Mixed precision: the f64 positions are part of the state.
    killed_and_resumed("2d", SCENE_2D, "mixed", "0.04");
}

#[test]
fn a_killed_run_resumes_bitwise_identical_3d() {
    killed_and_resumed("3d", SCENE_3D, "f64", "0.03");
    killed_and_resumed("3d", SCENE_3D, "f32", "0.03");
}

fn resume(dir: &Path) -> Output {
    bin()
        .arg("resume")
        .arg(dir)
        .arg("--quiet")
        .output()
        .expect("runs")
}

fn refused(dir: &Path, want: &str) {
    let out = resume(dir);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains(want), "wanted {want:?} in:\n{err}");
}

/// Rewrites the checkpoint's payload with `edit` and a checksum that fits it again.
fn reseal(path: &Path, edit: impl FnOnce(&mut Vec<u8>)) {
    let data = std::fs::read(path).expect("read");
    let mut payload = data[20..data.len() - 4].to_vec();
    edit(&mut payload);
    let mut out = data[..12].to_vec();
    out.extend_from_slice(&(payload.len() as u64).to_le_bytes());
    out.extend_from_slice(&payload);
    out.extend_from_slice(&crc32fast::hash(&payload).to_le_bytes());
    std::fs::write(path, out).expect("write");
}

#[test]
fn checkpoints_that_do_not_fit_are_refused_with_the_reason() {
    let d = tmp("refused");
    let scene = d.join("scene.sw");
    std::fs::write(&scene, SCENE_2D).expect("write");
    let out_dir = d.join("out");
    let out = run_args(&scene, &out_dir, "f64", "0.02")
        .args(["--until", "0.05"])
        .output()
        .expect("runs");
    assert_eq!(out.status.code(), Some(0));
    refused(&out_dir, "completed");
    // From here on the folder is that of a run that stopped (its report removed).
    std::fs::remove_file(out_dir.join("run.json")).expect("rm");
    let newest = out_dir.join("checkpoint.swc");
    let previous = out_dir.join("checkpoint.prev.swc");
    let good = std::fs::read(&newest).expect("read");
    let good_previous = std::fs::read(&previous).expect("read");

    // A damaged newest checkpoint: the one before it is used, with a warning.
    let mut bad = good.clone();
    let mid = bad.len() / 2;
    bad[mid] ^= 0x10;
    std::fs::write(&newest, &bad).expect("write");
    let out = resume(&out_dir);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{err}");
    assert!(
        err.contains("damaged") && err.contains("one before it"),
        "{err}"
    );
    std::fs::remove_file(out_dir.join("run.json")).expect("rm");

    // Only damaged ones: refused.
    std::fs::write(&newest, &bad).expect("write");
    std::fs::write(&previous, &bad).expect("write");
    refused(&out_dir, "damaged");
    std::fs::remove_file(&previous).expect("rm");
    std::fs::write(&newest, &good[..good.len() - 100]).expect("write");
    refused(&out_dir, "truncated");
    std::fs::write(&newest, b"not a checkpoint at all").expect("write");
    refused(&out_dir, "not a slidewave checkpoint");
    std::fs::remove_file(&newest).expect("rm");
    refused(&out_dir, "holds no checkpoint");

    // Another version: the same content, sealed again, with the version's text changed.
    std::fs::write(&newest, &good).expect("write");
    let version = env!("CARGO_PKG_VERSION").as_bytes().to_vec();
    reseal(&newest, |p| {
        let at = 8;
        assert_eq!(&p[at..at + version.len()], &version[..]);
        p[at] = b'9';
    });
    refused(&out_dir, "continues only with the version that wrote it");

    // The scenario changed since the run: refused.
    std::fs::write(&newest, &good).expect("write");
    std::fs::write(&previous, &good_previous).expect("write");
    std::fs::write(
        &scene,
        SCENE_2D.replace("yield_stress 100 Pa", "yield_stress 120 Pa"),
    )
    .expect("write");
    refused(&out_dir, "another scene");
    // And back as it was, it resumes.
    std::fs::write(&scene, SCENE_2D).expect("write");
    let out = resume(&out_dir);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let _ = std::fs::remove_dir_all(&d);
}
