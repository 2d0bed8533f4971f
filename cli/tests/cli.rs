//! The command line: exit codes (0 ok, 1 run failure, 2 bad input), `check` runs nothing,
//! `run` writes its outputs and a copy of the scenario, non-UTF-8 input is a located error.

use std::path::PathBuf;
use std::process::Command;

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_slidewave"))
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("slidewave-cli-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).expect("tmp dir");
    d
}

fn scenario(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("..")
        .join("scenarios")
        .join(name)
}

#[test]
fn check_prints_the_summary_and_runs_nothing() {
    let out = bin()
        .arg("check")
        .arg(scenario("dam-break-2d.sw"))
        .output()
        .expect("runs");
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8_lossy(&out.stdout);
    for want in [
        "water",
        "walls",
        "model plan",
        "first dt",
        "memory",
        "nothing was run",
    ] {
        assert!(text.contains(want), "check output lacks {want}:\n{text}");
    }
}

#[test]
fn bad_input_exits_2_with_a_located_message() {
    let d = tmp("bad");
    let f = d.join("bad.sw");
    std::fs::write(&f, "dimension 2\nspacing 3 s\n").expect("write");
    let out = bin()
        .arg("check")
        .arg(&f)
        .env("NO_COLOR", "1")
        .output()
        .expect("runs");
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("bad.sw:2:9") && err.contains("needs a length"),
        "{err}"
    );

    std::fs::write(&f, b"dimension 2\nspacing \xff\xfe 0.01 m\n").expect("write");
    let out = bin()
        .arg("run")
        .arg(&f)
        .arg("--out")
        .arg(d.join("o"))
        .output()
        .expect("runs");
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("UTF-8") && err.contains("bad.sw:2:9"), "{err}");

    let out = bin()
        .arg("check")
        .arg(d.join("missing.sw"))
        .output()
        .expect("runs");
    assert_eq!(out.status.code(), Some(2));
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn run_writes_outputs_and_a_copy_of_the_scenario() {
    let d = tmp("run");
    let out = bin()
        .args([
            "run",
            "--spacing",
            "0.05",
            "--until",
            "0.05",
            "--quiet",
            "--threads",
            "1",
            "--out",
        ])
        .arg(&d)
        .arg(scenario("dam-break-2d.sw"))
        .output()
        .expect("runs");
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    for f in [
        "run.json",
        "dam-break-2d.pvd",
        "dam-break-2d_00000.vtu",
        "dam-break-2d_walls.vtu",
        "gauges.csv",
        "profiles.csv",
        "dam-break-2d.sw",
    ] {
        assert!(d.join(f).exists(), "{f} missing");
    }
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn a_failing_run_exits_1_and_keeps_its_last_output() {
    let d = tmp("fail");
    let f = d.join("blowup.sw");
    // A sound speed far too low for the fall: densities leave the allowed band.
    std::fs::write(
        &f,
        "dimension 2\nspacing 0.05 m\nduration 1 s\ndomain (0, 0) (2, 2) walls left right bottom\nmaterial water { newtonian density 1000 kg/m3 }\nregion water box (0, 0) (0.5, 1.5)\nset max_speed 0.05 m/s\noutput vtk every 0.01 s\n",
    )
    .expect("write");
    let out = bin()
        .args(["run", "--quiet", "--out"])
        .arg(d.join("o"))
        .arg(&f)
        .output()
        .expect("runs");
    assert_eq!(
        out.status.code(),
        Some(1),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("particle") && err.contains("step"), "{err}");
    let json = std::fs::read_to_string(d.join("o").join("run.json")).expect("run.json kept");
    assert!(json.contains("failed"), "{json}");
    assert!(
        d.join("o").join("scenario.pvd").exists(),
        "last good output kept"
    );
    // The failed state is the series' last frame, at the time the run stopped.
    let pvd = std::fs::read_to_string(d.join("o").join("scenario.pvd")).expect("pvd");
    let last: f64 = pvd
        .rsplit("timestep=\"")
        .next()
        .and_then(|t| t.split('"').next())
        .and_then(|t| t.parse().ok())
        .expect("a timestep in the pvd");
    let stopped: f64 = json
        .split("\"simulated_time\":")
        .nth(1)
        .and_then(|t| t.split([',', '\n']).next())
        .and_then(|t| t.trim().parse().ok())
        .expect("simulated_time in run.json");
    assert!(
        (last - stopped).abs() < 1e-9,
        "last frame at {last} s, stopped at {stopped} s"
    );
    let _ = std::fs::remove_dir_all(&d);
}

/// The README's first command exactly as written, from a folder that holds the bundled
/// scenario: it must run the whole second of the dam break to its end (exit 0), with the
/// splash over the tank's 3 m walls excluded rather than stopping the run.
#[test]
fn the_readme_first_command_runs_to_its_end() {
    let d = tmp("readme");
    std::fs::create_dir_all(d.join("scenarios")).expect("dir");
    std::fs::copy(
        scenario("dam-break-2d.sw"),
        d.join("scenarios").join("dam-break-2d.sw"),
    )
    .expect("copy the scenario");
    let out = bin()
        .current_dir(&d)
        .args(["run", "scenarios/dam-break-2d.sw", "--out", "out/dam-break"])
        .output()
        .expect("runs");
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{err}");
    let json = std::fs::read_to_string(d.join("out/dam-break/run.json")).expect("run.json");
    assert!(json.contains("\"status\": \"completed\""), "{json}");
    assert!(json.contains("\"simulated_time\": 1.0"), "{json}");
    let stdout = String::from_utf8_lossy(&out.stdout);
    eprintln!("{stdout}");
    assert!(d.join("out/dam-break/excluded.csv").exists());
    let _ = std::fs::remove_dir_all(&d);
}

/// `check` prints the sound-speed factor the scene sets, the exclusion rule, the plan's
/// shifting and a granular law's friction angle as written; `--help` names only commands that exist.
#[test]
fn check_says_what_the_scene_sets() {
    let d = tmp("check");
    let f = d.join("fast.sw");
    std::fs::write(
        &f,
        "dimension 2\nspacing 0.05 m\nduration 1 s\ndomain (0, 0) (2, 2) walls left right bottom\nwater level 0.5 m\nset sound_speed_factor 20\nset max_excluded 2 %\n",
    )
    .expect("write");
    let out = bin().arg("check").arg(&f).output().expect("runs");
    assert_eq!(out.status.code(), Some(0));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("(20 x "), "{text}");
    assert!(text.contains("stops past 2% of the fluid mass"), "{text}");
    assert!(
        text.contains("particle shifting (Lind 2012)           on"),
        "{text}"
    );
    assert!(text.contains("density by its Taylor correction"), "{text}");
    let v = d.join("volume.sw");
    std::fs::write(
        &v,
        "dimension 2\nspacing 0.05 m\nduration 1 s\ndomain (0, 0) (2, 2) walls left right bottom\nwater level 0.5 m\nset shifting_density volume\n",
    )
    .expect("write");
    let out = bin().arg("check").arg(&v).output().expect("runs");
    assert_eq!(out.status.code(), Some(0));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("density by the volume it gives"), "{text}");
    // A granular material's friction angle reads as written, not as the degrees that came
    // back from radians (29.999999999999996).
    let g = d.join("granular.sw");
    std::fs::write(
        &g,
        "dimension 2\nspacing 0.05 m\nduration 1 s\ndomain (0, 0) (2, 2) walls left right bottom\nwater level 0.5 m\nmaterial sand { granular density 1950 kg/m3 friction_angle 30 deg }\nregion sand box (0.2, 0) (0.6, 0.3)\n",
    )
    .expect("write");
    let out = bin().arg("check").arg(&g).output().expect("runs");
    assert_eq!(out.status.code(), Some(0), "{out:?}");
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("tan(30 deg) p'"), "{text}");
    let help = bin().arg("--help").output().expect("runs");
    let help = String::from_utf8_lossy(&help.stdout);
    // Every command --help lists is one that runs (`help` itself aside).
    let listed: Vec<&str> = help
        .lines()
        .skip_while(|l| !l.starts_with("Commands:"))
        .skip(1)
        .take_while(|l| l.starts_with("  "))
        .filter_map(|l| l.split_whitespace().next())
        .filter(|c| *c != "help")
        .collect();
    assert_eq!(
        listed,
        [
            "run", "resume", "check", "example", "bench", "compare", "plot", "study"
        ],
        "{help}"
    );
    for cmd in &listed {
        let sub = bin().args([cmd, "--help"]).output().expect("runs");
        assert_eq!(sub.status.code(), Some(0), "{cmd} --help");
    }
    let _ = std::fs::remove_dir_all(&d);
}

/// The flags every running command shares are checked once, for every command: no thread
/// count of zero, no end time that is not a positive number of seconds.
#[test]
fn shared_flags_refuse_bad_values_in_every_command() {
    let sw = scenario("dam-break-2d.sw");
    let out_dir = tmp("shared-flags");
    let cases: Vec<Vec<std::ffi::OsString>> = vec![
        vec![
            "run".into(),
            sw.clone().into(),
            "--threads".into(),
            "0".into(),
        ],
        vec![
            "example".into(),
            "hydrostatic-2d".into(),
            "--threads".into(),
            "0".into(),
        ],
        vec![
            "run".into(),
            sw.clone().into(),
            "--until".into(),
            "-1".into(),
        ],
        vec![
            "example".into(),
            "hydrostatic-2d".into(),
            "--until".into(),
            "0".into(),
        ],
        vec![
            "study".into(),
            "viscosity".into(),
            sw.clone().into(),
            "--threads".into(),
            "0".into(),
        ],
        // More threads than a few per core are refused, not spawned.
        vec![
            "run".into(),
            sw.clone().into(),
            "--threads".into(),
            "100000".into(),
        ],
        vec!["bench".into(), "--threads".into(), "1,100000".into()],
        vec![
            "study".into(),
            "viscosity".into(),
            sw.into(),
            "--threads".into(),
            "100000".into(),
        ],
    ];
    for args in cases {
        let mut cmd = bin();
        cmd.args(&args);
        if args[0] == "run" || args[0] == "example" {
            cmd.arg("--out").arg(&out_dir);
        }
        let out = cmd.output().expect("runs");
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(
            err.contains("--threads") || err.contains("--until"),
            "{args:?}: {err}"
        );
    }
}

/// An output folder that holds files is refused (exit 2, with the hint) unless
/// `--overwrite`, which removes the earlier run's files first: a shorter run no longer
/// leaves the longer run's snapshots beside its own, and other files stay.
#[test]
fn an_output_folder_with_files_is_refused_unless_overwrite() {
    let d = tmp("overwrite");
    let sw = scenario("dam-break-2d.sw");
    let run = |extra: &[&str]| {
        bin()
            .args([
                "run".as_ref(),
                sw.as_os_str(),
                "--out".as_ref(),
                d.as_os_str(),
            ])
            .args(["--spacing", "0.08", "--quiet"])
            .args(extra)
            .output()
            .expect("runs")
    };
    let first = run(&["--until", "0.2"]);
    assert_eq!(first.status.code(), Some(0));
    let vtus = |d: &PathBuf| {
        std::fs::read_dir(d)
            .expect("dir")
            .filter(|e| {
                e.as_ref()
                    .is_ok_and(|e| e.file_name().to_string_lossy().ends_with(".vtu"))
            })
            .count()
    };
    let long = vtus(&d);
    std::fs::write(d.join("notes.txt"), "mine").expect("write");
    let again = run(&["--until", "0.05"]);
    let err = String::from_utf8_lossy(&again.stderr);
    assert_eq!(again.status.code(), Some(2), "{err}");
    assert!(err.contains("--overwrite"), "{err}");
    let over = run(&["--until", "0.05", "--overwrite"]);
    assert_eq!(over.status.code(), Some(0));
    let short = vtus(&d);
    assert!(
        short < long,
        "{short} snapshots after overwrite, {long} before"
    );
    assert!(d.join("notes.txt").exists());
    let _ = std::fs::remove_dir_all(&d);
}

/// Sends `name` (TERM, INT) to `child` once `first` exists and `ms` milliseconds have
/// passed, and returns its output.
fn signal_when_running(
    child: std::process::Child,
    (first, ms): (&std::path::Path, u64),
    name: &str,
) -> std::process::Output {
    let started = std::time::Instant::now();
    while !first.exists() && started.elapsed().as_secs() < 60 {
        std::thread::sleep(std::time::Duration::from_millis(50));
    }
    std::thread::sleep(std::time::Duration::from_millis(ms));
    // The shell's own `kill` (a fresh machine may have no kill binary).
    let sent = Command::new("sh")
        .args(["-c", &format!("kill -{name} {}", child.id())])
        .status()
        .expect("sh runs");
    assert!(sent.success());
    child.wait_with_output().expect("ends")
}

/// SIGTERM and SIGINT end a run at the next step boundary: exit 143 and 130, the last
/// snapshot in the .pvd, a checkpoint, run.json with status "interrupted"; `resume`
/// continues it (and stops the same way on a signal).
#[test]
fn signals_end_a_run_cleanly_with_its_report() {
    for (signal, name, code) in [(15, "TERM", 143), (2, "INT", 130)] {
        let d = tmp(&format!("signal-{signal}"));
        let child = bin()
            .args(["run".as_ref(), scenario("dam-break-2d.sw").as_os_str()])
            .args(["--out".as_ref(), d.as_os_str()])
            .args(["--spacing", "0.01", "--quiet"])
            .stdout(std::process::Stdio::null())
            .stderr(std::process::Stdio::piped())
            .spawn()
            .expect("starts");
        // Once the first snapshot is there the run is stepping (1,000 s of it remain).
        let out = signal_when_running(child, (&d.join("dam-break-2d_00000.vtu"), 500), name);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(code), "{err}");
        assert!(err.contains("slidewave resume"), "{err}");
        assert!(d.join("checkpoint.swc").exists());
        let json = std::fs::read_to_string(d.join("run.json")).expect("run.json");
        assert!(
            json.contains(&format!("\"status\": \"interrupted by signal {signal}")),
            "{json}"
        );
        if signal == 15 {
            let child = bin()
                .args(["resume".as_ref(), d.as_os_str(), "--quiet".as_ref()])
                .stdout(std::process::Stdio::null())
                .stderr(std::process::Stdio::piped())
                .spawn()
                .expect("starts");
            // The handlers are in place once the checkpoint is read; a second and a half is
            // ample for that.
            let out = signal_when_running(child, (&d.join("run.json"), 1500), name);
            let err = String::from_utf8_lossy(&out.stderr);
            assert_eq!(out.status.code(), Some(code), "{err}");
            let report: serde_json::Value = serde_json::from_str(
                &std::fs::read_to_string(d.join("run.json")).expect("run.json"),
            )
            .expect("parses");
            assert!(
                report["checkpoints"]["resumed_from"]
                    .as_f64()
                    .expect("resumed")
                    > 0.0,
                "{report}"
            );
            assert!(report["checkpoints"]["written"].as_u64().expect("count") >= 2);
        }
        let pvd = std::fs::read_to_string(d.join("dam-break-2d.pvd")).expect("pvd");
        let last = pvd
            .lines()
            .rev()
            .filter_map(|l| l.split("file=\"").nth(1))
            .find_map(|f| f.split('"').next())
            .expect("a snapshot");
        assert!(d.join(last).exists(), "{last}");
        let _ = std::fs::remove_dir_all(&d);
    }
}

/// `bench --json` writes what `--baseline` reads; `--baseline-binary` runs another build
/// interleaved (here the same one) and prints the ratios; a missing baseline is bad input.
#[test]
fn bench_compares_with_a_stored_bench_and_with_another_build() {
    let d = tmp("bench");
    let json = d.join("bench.json");
    let tiny = ["--spacings", "0.1", "--precisions", "f64", "--threads", "1"];
    let out = bin()
        .arg("bench")
        .args(tiny)
        .args(["--until", "0.02", "--rounds", "2", "--quiet", "--json"])
        .arg(&json)
        .output()
        .expect("runs");
    assert_eq!(out.status.code(), Some(0), "{out:?}");
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).expect("json")).expect("parses");
    let row = &report["rows"][0];
    assert_eq!(row["precision"], "f64");
    assert_eq!(report["rounds"], 2);
    assert!(row["simulated_s_per_wall_s"].as_f64().expect("number") > 0.0);
    // Both rounds' figures beside the median, and the machine they ran on.
    let each = row["rounds_particle_steps_per_s"]
        .as_array()
        .expect("rounds");
    assert_eq!(each.len(), 2, "{row}");
    assert!(
        each.iter().all(|v| v.as_f64().is_some_and(|v| v > 0.0)),
        "{row}"
    );
    assert!(
        report["machine"]
            .as_str()
            .is_some_and(|m| m.contains("logical CPUs")),
        "{report}"
    );
    for baseline in [
        vec!["--baseline".to_string(), json.display().to_string()],
        vec![
            "--baseline-binary".to_string(),
            env!("CARGO_BIN_EXE_slidewave").to_string(),
        ],
    ] {
        let out = bin()
            .arg("bench")
            .args(tiny)
            .args(["--until", "0.02", "--quiet"])
            .args(&baseline)
            .output()
            .expect("runs");
        let text = String::from_utf8_lossy(&out.stdout);
        assert_eq!(out.status.code(), Some(0), "{text}");
        // The same code and case: the same steps and front, whatever the machine did.
        let line = text
            .lines()
            .find(|l| l.starts_with("| 2D | 0.1 | f64 | 1 |") && l.contains("+0.000"))
            .unwrap_or_else(|| panic!("no ratio row in:\n{text}"));
        let steps = row["steps"].as_u64().expect("steps");
        assert!(line.contains(&format!("| {steps} ({steps}) |")), "{line}");
        // Round-by-round ratios exist only where the baseline ran beside this build.
        let interleaved = baseline[0] == "--baseline-binary";
        assert_eq!(line.contains("not interleaved"), !interleaved, "{line}");
        assert!(text.starts_with("machine: "), "{text}");
    }
    let out = bin()
        .arg("bench")
        .args(tiny)
        .args(["--until", "0.02", "--quiet", "--baseline"])
        .arg(d.join("missing.json"))
        .output()
        .expect("runs");
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("cannot read the baseline"));
}

/// `gauge front`: a column of gauges.csv that starts at the column's width (its front is the
/// largest x plus half a spacing) and moves out as the column collapses.
#[test]
fn the_front_gauge_follows_the_surge() {
    let d = tmp("front");
    let f = d.join("front.sw");
    std::fs::write(
        &f,
        "dimension 2\nspacing 0.05 m\nduration 0.3 s\ndomain (0, 0) (2, 1.2) walls left right bottom\nmaterial water { newtonian density 1000 kg/m3 viscosity 1e-3 Pa.s }\nregion water box (0, 0) (0.5 m, 1 m)\ngauge front\noutput gauges every 0.05 s\n",
    )
    .expect("write");
    let out = bin()
        .args(["run".as_ref(), f.as_os_str(), "--out".as_ref()])
        .arg(d.join("o"))
        .arg("--quiet")
        .output()
        .expect("runs");
    assert_eq!(out.status.code(), Some(0), "{out:?}");
    let csv = std::fs::read_to_string(d.join("o/gauges.csv")).expect("gauges.csv");
    let mut lines = csv.lines();
    assert_eq!(lines.next(), Some("time [s],front x [m]"));
    let front: Vec<f64> = lines
        .map(|l| l.split(',').nth(1).expect("field").parse().expect("number"))
        .collect();
    assert!((front[0] - 0.5).abs() < 1e-12, "{front:?}");
    assert!(front.windows(2).all(|w| w[1] >= w[0]), "{front:?}");
    assert!(front[front.len() - 1] > 1.0, "{front:?}");
    let _ = std::fs::remove_dir_all(&d);
}
