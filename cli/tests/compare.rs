//! `slidewave compare`: a folder against itself differs by nothing; f32 against f64 of the
//! dam break differs by far less than halving the spacing does; thresholds decide the exit
//! code; folders that are not outputs of the same scenario are bad input.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_slidewave"))
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("slidewave-compare-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).expect("tmp dir");
    d
}

fn dam_break(out: &Path, spacing: &str, precision: &str, extra: &[&str]) {
    let scenario = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../scenarios")
        .join("dam-break-2d.sw");
    let o = bin()
        .arg("run")
        .arg(scenario)
        .arg("--out")
        .arg(out)
        .args([
            "--until",
            "0.4",
            "--spacing",
            spacing,
            "--precision",
            precision,
        ])
        .arg("--quiet")
        .args(extra)
        .output()
        .expect("runs");
    assert_eq!(o.status.code(), Some(0), "{o:?}");
}

/// The pixel size of a PNG, which must decode.
fn png_size(path: &Path) -> (u32, u32) {
    let file = std::fs::File::open(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut reader = png::Decoder::new(std::io::BufReader::new(file))
        .read_info()
        .expect("a PNG");
    let mut buf = vec![0; reader.output_buffer_size()];
    let frame = reader.next_frame(&mut buf).expect("decodes");
    (frame.width, frame.height)
}

fn compare(a: &Path, b: &Path, extra: &[&str]) -> (Output, serde_json::Value) {
    let out = bin()
        .arg("compare")
        .arg(a)
        .arg(b)
        .args(extra)
        .output()
        .expect("runs");
    let json = std::fs::read_to_string(b.join("compare.json"))
        .ok()
        .and_then(|t| serde_json::from_str(&t).ok())
        .unwrap_or(serde_json::Value::Null);
    (out, json)
}

fn nrmse(report: &serde_json::Value, part: &str, name: &str) -> f64 {
    report[part]
        .as_array()
        .expect("rows")
        .iter()
        .find(|r| r["name"] == name)
        .unwrap_or_else(|| panic!("no {part} row {name}"))["nrmse"]
        .as_f64()
        .expect("number")
}

#[test]
fn compare_reports_differences_with_a_verdict() {
    let d = tmp("dam");
    let (f64_run, f32_run, fine) = (d.join("f64"), d.join("f32"), d.join("fine"));
    dam_break(&f64_run, "0.04", "f64", &["--plot"]);
    dam_break(&f32_run, "0.04", "f32", &[]);
    dam_break(&fine, "0.02", "f64", &[]);

    // run --plot: four gauge panels of 260 pixels, one profile panel of 320, and the first,
    // middle and last snapshots at the width of 1000 pixels.
    let plots = f64_run.join("plots");
    assert_eq!(png_size(&plots.join("gauges.png")), (1000, 4 * 260));
    assert_eq!(png_size(&plots.join("profiles.png")), (1000, 320));
    let snapshots: Vec<_> = std::fs::read_dir(&plots)
        .expect("plots")
        .filter_map(Result::ok)
        .filter(|e| e.file_name().to_string_lossy().starts_with("snapshot_"))
        .collect();
    assert_eq!(snapshots.len(), 3);
    for s in &snapshots {
        assert_eq!(png_size(&s.path()).0, 1000);
    }

    // Itself: nothing differs.
    let (out, same) = compare(&f64_run, &f64_run, &[]);
    assert_eq!(out.status.code(), Some(0), "{out:?}");
    for part in ["gauges", "profiles"] {
        for r in same[part].as_array().expect("rows") {
            assert_eq!(r["max"].as_f64(), Some(0.0), "{r}");
        }
    }
    for f in ["velocity", "pressure", "surface"] {
        assert_eq!(same["fields"][f]["max"].as_f64(), Some(0.0), "{f}");
    }
    assert_eq!(same["fields"]["matched_by"], "id");

    // f32 against f64 at one spacing, and the spacing halved in f64. Whether f32 is enough is
    // whether its difference is small next to the discretisation's: the bound is a quarter of
    // the difference between dp 0.04 and 0.02 m, for the gauge the surge passes and for the
    // velocity field.
    let (out, precision) = compare(&f64_run, &f32_run, &[]);
    assert_eq!(out.status.code(), Some(0), "{out:?}");
    // compare.png: each of the four gauges, A and B over B - A, 240 pixels a panel.
    assert_eq!(png_size(&f32_run.join("compare.png")), (1000, 8 * 240));
    // --out: a folder of its own, made when missing.
    let elsewhere = d.join("comparisons/f32-f64");
    let (out, _) = compare(
        &f64_run,
        &f32_run,
        &["--out", elsewhere.to_str().expect("path")],
    );
    assert_eq!(out.status.code(), Some(0), "{out:?}");
    assert!(elsewhere.join("compare.json").is_file() && elsewhere.join("compare.png").is_file());
    let (out, spacing) = compare(&fine, &f64_run, &[]);
    let text = String::from_utf8_lossy(&out.stdout).to_string();
    assert!(out.status.code() == Some(0), "{text}");
    assert_eq!(spacing["fields"]["matched_by"], "grid", "other particles");
    let gauge = "surface at (2) m [m]";
    let (p, s) = (
        nrmse(&precision, "gauges", gauge),
        nrmse(&spacing, "gauges", gauge),
    );
    println!("{gauge}: NRMSE f32-f64 {p:.2e}, dp 0.04-0.02 {s:.2e}");
    assert!(p < 0.25 * s, "f32 against f64 {p}, spacing {s}");
    let (pv, sv) = (
        precision["fields"]["velocity"]["nrmse"]
            .as_f64()
            .expect("v"),
        spacing["fields"]["velocity"]["nrmse"].as_f64().expect("v"),
    );
    println!("velocity: NRMSE f32-f64 {pv:.2e}, dp 0.04-0.02 {sv:.2e}");
    assert!(pv < 0.25 * sv, "f32 against f64 {pv}, spacing {sv}");

    // A threshold the spacing's difference passes: exit 1, and the verdict names the gauge.
    let (out, strict) = compare(&fine, &f64_run, &["--max-nrmse", "0.001"]);
    assert_eq!(out.status.code(), Some(1));
    assert_eq!(strict["within"], false);
    assert!(
        strict["verdict"].as_str().expect("text").contains(gauge),
        "{}",
        strict["verdict"]
    );

    // Bad input: not an output folder; another scenario.
    let (out, _) = compare(&d, &f64_run, &[]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("not a slidewave output folder"));
    let other = d.join("other");
    std::fs::create_dir_all(&other).expect("mkdir");
    let report = std::fs::read_to_string(f64_run.join("run.json")).expect("run.json");
    std::fs::write(
        other.join("run.json"),
        report.replace("\"dam-break-2d\"", "\"another-scene\""),
    )
    .expect("write");
    let (out, _) = compare(&f64_run, &other, &[]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("different scenarios"));
    let _ = std::fs::remove_dir_all(&d);
}

/// Runs a study that must exit 0; its standard output.
fn study_ok(mut cmd: Command) -> String {
    let out = cmd.output().expect("runs");
    let text = String::from_utf8_lossy(&out.stdout).to_string();
    assert_eq!(
        out.status.code(),
        Some(0),
        "{text}{}",
        String::from_utf8_lossy(&out.stderr)
    );
    text
}

/// `study convergence` of a tiny dam break: study.csv has its columns, one row per run, and
/// the f64 error falls as the spacing is halved; study.png decodes at its size. Against the
/// finest run: without the data folder the scenario's Martin & Moyce record is not found.
#[test]
fn the_convergence_study_of_a_tiny_case() {
    let d = tmp("study");
    let scenario = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../scenarios")
        .join("dam-break-2d.sw");
    let mut cmd = bin();
    cmd.env_remove("SLIDEWAVE_DATA")
        .args(["study", "convergence"])
        .arg(&scenario)
        .args(["--spacings", "0.1,0.05,0.025", "--until", "0.3", "--out"])
        .arg(&d);
    let text = study_ok(cmd);
    assert!(
        text.contains("reference: the finest run of the grid"),
        "{text}"
    );
    assert!(
        text.contains("observed order of convergence, f64"),
        "{text}"
    );
    let csv = std::fs::read_to_string(d.join("study.csv")).expect("study.csv");
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().expect("header").split(',').collect();
    for want in [
        "spacing [m]",
        "precision",
        "wall [s]",
        "particle-steps",
        "particle-steps/s",
        "peak memory [MB]",
        "error (gauge mean)",
        "pearson",
        "crest error",
        "trough error",
        "arrival error [s]",
        "status",
    ] {
        assert!(header.contains(&want), "{want} missing from {header:?}");
    }
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 6, "three spacings in two precisions");
    let col = |name: &str| header.iter().position(|h| *h == name).expect("column");
    let (e, p, s) = (
        col("error (gauge mean)"),
        col("precision"),
        col("spacing [m]"),
    );
    let f64_errors: Vec<(f64, f64)> = rows
        .iter()
        .filter(|r| r[p] == "f64" && !r[e].is_empty())
        .map(|r| (r[s].parse().expect("dp"), r[e].parse().expect("error")))
        .collect();
    println!("f64 errors against the dp 0.025 m run: {f64_errors:?}");
    assert_eq!(f64_errors.len(), 2, "the finest f64 run is the reference");
    assert!(f64_errors[0].0 > f64_errors[1].0);
    assert!(
        f64_errors[0].1 > f64_errors[1].1,
        "the error falls with the spacing"
    );
    let file = std::fs::File::open(d.join("study.png")).expect("study.png");
    let reader = png::Decoder::new(std::io::BufReader::new(file))
        .read_info()
        .expect("a PNG");
    assert_eq!((reader.info().width, reader.info().height), (900, 600));
    let _ = std::fs::remove_dir_all(&d);
}

/// A study needs gauges to measure: a scenario without any is refused before anything runs.
#[test]
fn a_study_of_a_scenario_without_gauges_is_refused() {
    let d = tmp("no-gauges");
    let f = d.join("plain.sw");
    std::fs::write(
        &f,
        "dimension 2\nspacing 0.05 m\nduration 0.1 s\ndomain (0, 0) (1, 1) walls left right bottom\nwater level 0.5 m\n",
    )
    .expect("write");
    let out = bin()
        .args(["study", "convergence"])
        .arg(&f)
        .arg("--out")
        .arg(d.join("study"))
        .output()
        .expect("runs");
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("has none"));
    assert!(!d.join("study").exists(), "nothing was run");
    let _ = std::fs::remove_dir_all(&d);
}

/// `study convergence` against a laboratory record: here a record made from a run of the
/// scenario itself, written as an experiment would be (time in ms with another origin, the
/// gauges in mm, in another column order, one gauge missing). The run it was made from must
/// then measure zero error (up to gauges.csv's six digits), the other spacing not; `plot`
/// draws the record beside the gauges it has.
#[test]
fn a_study_against_a_record_measures_each_run_against_it() {
    let d = tmp("record");
    let scenario = d.join("tank.sw");
    let source = std::fs::read_to_string(
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../scenarios/dam-break-2d.sw"),
    )
    .expect("scenario");
    // The bundled dam break with its gauges and its reference replaced.
    let body: String = source
        .lines()
        .filter(|l| {
            !l.starts_with("gauge")
                && !l.starts_with("reference")
                && !l.starts_with("    time")
                && !l.starts_with("    columns")
        })
        .map(|l| format!("{l}\n"))
        .collect();
    let gauges = "gauge surface at x = 0.5 m\ngauge pressure at (0.5 m, 0.1 m)\ngauge front\n";
    let reference = "reference gauges from \"record.txt\" time column 1 scaled by 1 ms shifted by 0.1 s columns 3, skip, 2 scaled by 1 mm\n";
    std::fs::write(&scenario, format!("{body}{gauges}{reference}")).expect("write");
    let source_run = d.join("source");
    let o = bin()
        .arg("run")
        .arg(&scenario)
        .arg("--out")
        .arg(&source_run)
        .args(["--until", "0.3", "--spacing", "0.05", "--quiet"])
        .output()
        .expect("runs");
    assert_eq!(o.status.code(), Some(0), "{o:?}");
    let table = std::fs::read_to_string(source_run.join("gauges.csv")).expect("gauges.csv");
    let mut record = String::from("# t [ms], front [mm], surface [mm]\n");
    for line in table.lines().skip(1) {
        let f: Vec<f64> = line
            .split(',')
            .map(|v| v.parse().unwrap_or(f64::NAN))
            .collect();
        if f.iter().all(|v| v.is_finite()) {
            let ms = (f[0] - 0.1) * 1e3;
            record += &format!("{ms:.9} {:.9} {:.9}\n", f[3] * 1e3, f[1] * 1e3);
        }
    }
    std::fs::write(d.join("record.txt"), record).expect("record");
    let mut cmd = bin();
    cmd.args(["study", "convergence"])
        .arg(&scenario)
        .args([
            "--spacings",
            "0.1,0.05",
            "--precisions",
            "f64",
            "--until",
            "0.3",
        ])
        .arg("--out")
        .arg(d.join("study"));
    let text = study_ok(cmd);
    assert!(text.contains("reference: the laboratory record"), "{text}");
    let csv = std::fs::read_to_string(d.join("study/study.csv")).expect("study.csv");
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().expect("header").split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).expect("column");
    let (e, s) = (col("error (gauge mean)"), col("spacing [m]"));
    let errors: Vec<(f64, f64)> = lines
        .map(|l| l.split(',').collect::<Vec<_>>())
        .map(|r| {
            (
                r[s].parse().expect("dp"),
                r[e].parse().expect("every run is measured"),
            )
        })
        .collect();
    println!("errors against the record: {errors:?}");
    assert_eq!(errors.len(), 2);
    assert!(errors[1].0 == 0.05 && errors[1].1 < 1e-5, "{errors:?}");
    assert!(errors[0].1 > 1e-3, "the other spacing differs: {errors:?}");

    let o = bin()
        .arg("plot")
        .arg(d.join("study/runs/dp0.1_f64"))
        .output()
        .expect("plot");
    assert_eq!(o.status.code(), Some(0), "{o:?}");
    assert!(
        !String::from_utf8_lossy(&o.stderr).contains("without it"),
        "the record is drawn: {o:?}"
    );
    assert_eq!(
        png_size(&d.join("study/runs/dp0.1_f64/plots/gauges.png")),
        (1000, 3 * 260)
    );
    let _ = std::fs::remove_dir_all(&d);
}
