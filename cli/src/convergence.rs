//! `slidewave study convergence FILE`: the scenario over a grid of spacings and precisions,
//! each run's cost against its error — the speed-against-error chart.
//!
//! Every run is a `slidewave run` of its own (a subprocess), so that a run that stops is a row
//! with its reason, and its peak memory is its own: the largest resident set (VmHWM in
//! /proc/PID/status) seen while it ran, read every 50 ms.
//!
//! The reference is the laboratory record the scenario names (`reference gauges from ...`)
//! when it can be read, and otherwise the finest f64 run of the grid; the study says which.
//! The error of a run is measured at each gauge the reference has, on the reference's times:
//! NRMSE (RMS over the reference's range, or the resolution's scale when that is larger),
//! Pearson's r, crest and trough error (the run's largest and smallest value less the
//! reference's, over its range) and arrival error (when the series first moves from its start
//! by a tenth of the reference's range, run less reference). For a surge front the error is
//! the RMS of the relative error (x_run - x_ref) / x_ref instead. A run's error is the mean
//! over its gauges. The observed order of convergence between two spacings dp1 > dp2 of one
//! precision is the p for which e1 / e2 = (dp1^p - dp0^p) / (dp2^p - dp0^p), dp0 the
//! reference run's spacing (that run is itself in error by about C dp0^p), or dp0 = 0 against
//! a record.

use crate::compare::series::{Table, compare_series, interpolate, load_power};
use crate::plot::chart::{self, Panel, Series};
use crate::record::Record;
use serde::Serialize;
use slidewave_core::scene::{Gauge, Scene};
use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode, Stdio};
use std::time::{Duration, Instant};

/// One run of the grid.
#[derive(Clone, Debug, Default, Serialize)]
struct Row {
    spacing: f64,
    precision: String,
    threads: usize,
    particles: u64,
    steps: u64,
    wall_s: f64,
    particle_steps: f64,
    particle_steps_per_s: f64,
    peak_mb: f64,
    /// Mean NRMSE over the gauges (None for the reference and for a run that stopped).
    error: Option<f64>,
    pearson: Option<f64>,
    crest: Option<f64>,
    trough: Option<f64>,
    arrival_s: Option<f64>,
    status: String,
    dir: String,
}

/// The grid and where it goes.
pub struct Settings<'a> {
    /// The scenario file.
    pub file: &'a Path,
    /// Spacings (m); empty: four, two and one times the file's.
    pub spacings: Vec<f64>,
    /// Precisions ("f32", "f64").
    pub precisions: Vec<String>,
    /// Worker threads per run.
    pub threads: usize,
    /// End time (s), else the scenario's duration.
    pub until: Option<f64>,
    /// Output folder (runs in `runs/`, study.csv, study.json, study.png).
    pub out: &'a Path,
}

/// The largest resident set of process `pid` so far (MB), from /proc (0 where there is none).
fn peak_mb(pid: u32) -> f64 {
    std::fs::read_to_string(format!("/proc/{pid}/status"))
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("VmHWM:"))
                .and_then(|l| l.split_whitespace().nth(1)?.parse::<f64>().ok())
        })
        .map_or(0.0, |kb| kb / 1024.0)
}

/// Runs one point of the grid into `dir`.
fn run_one(s: &Settings<'_>, dp: f64, precision: &str, dir: &Path) -> Row {
    let exe = std::env::current_exe().unwrap_or_else(|_| PathBuf::from("slidewave"));
    let mut cmd = Command::new(exe);
    cmd.arg("run")
        .arg(s.file)
        .arg("--out")
        .arg(dir)
        .args(["--overwrite", "--quiet", "--precision", precision])
        .args(["--spacing", &dp.to_string()])
        .args(["--threads", &s.threads.to_string()])
        .stdout(Stdio::null())
        .stderr(Stdio::piped());
    if let Some(t) = s.until {
        cmd.args(["--until", &t.to_string()]);
    }
    let mut row = Row {
        spacing: dp,
        precision: precision.into(),
        threads: s.threads,
        dir: dir.display().to_string(),
        ..Row::default()
    };
    let started = Instant::now();
    let mut child = match cmd.spawn() {
        Ok(c) => c,
        Err(e) => {
            row.status = format!("could not start: {e}");
            return row;
        }
    };
    let mut peak: f64 = 0.0;
    let status = loop {
        peak = peak.max(peak_mb(child.id()));
        match child.try_wait() {
            Ok(Some(st)) => break Ok(st),
            Ok(None) => std::thread::sleep(Duration::from_millis(50)),
            Err(e) => break Err(e),
        }
    };
    let wall = started.elapsed().as_secs_f64();
    let stderr = child
        .stderr
        .take()
        .map(|mut e| {
            let mut s = String::new();
            let _ = std::io::Read::read_to_string(&mut e, &mut s);
            s
        })
        .unwrap_or_default();
    row.peak_mb = peak;
    let report: Option<serde_json::Value> = std::fs::read_to_string(dir.join("run.json"))
        .ok()
        .and_then(|t| serde_json::from_str(&t).ok());
    if let Some(r) = &report {
        row.particles = r["particles"].as_u64().unwrap_or(0);
        row.steps = r["steps"].as_u64().unwrap_or(0);
        row.wall_s = r["wall_seconds"].as_f64().unwrap_or(wall);
        row.particle_steps = row.particles as f64 * row.steps as f64;
        row.particle_steps_per_s = r["particle_steps_per_second"].as_f64().unwrap_or(0.0);
    } else {
        row.wall_s = wall;
    }
    row.status = match status {
        Ok(st) if st.success() => "completed".into(),
        Ok(_) => report
            .as_ref()
            .and_then(|r| r["status"].as_str().map(str::to_string))
            .unwrap_or_else(|| {
                stderr
                    .lines()
                    .find(|l| l.contains("error"))
                    .unwrap_or("stopped")
                    .trim()
                    .to_string()
            }),
        Err(e) => format!("lost: {e}"),
    };
    row
}

/// The first time the series leaves its start by `threshold`.
fn arrival(ts: &[f64], ys: &[f64], threshold: f64) -> Option<f64> {
    let y0 = ys.iter().copied().find(|y| y.is_finite())?;
    ts.iter()
        .zip(ys)
        .find(|(_, y)| y.is_finite() && (*y - y0).abs() > threshold)
        .map(|(t, _)| *t)
}

/// One gauge of the reference: its series, its gauges.csv column in the runs, and whether it
/// is a surge front (measured by the RMS relative error, not the NRMSE).
struct Target {
    times: Vec<f64>,
    values: Vec<f64>,
    csv: usize,
    front: bool,
}

/// The targets of the finest run's gauges.csv: every gauge column but a body's force and
/// torque. Those ring from row to row with the fluid's sound waves, and in the mean of the
/// columns' errors that ringing would outweigh the gauges the study is for.
fn run_targets(reference: &Table) -> Vec<Target> {
    (1..reference.header.len())
        .filter(|&c| load_power(&reference.header[c]).is_none())
        .map(|c| Target {
            times: reference.column(0),
            values: reference.column(c),
            csv: c,
            front: reference.header[c].starts_with("front x"),
        })
        .collect()
}

/// The targets of a laboratory record of the scene's `gauges`.
fn record_targets(record: &Record, gauges: &[Gauge]) -> Vec<Target> {
    record
        .series
        .iter()
        .map(|s| Target {
            times: s.times.clone(),
            values: s.values.clone(),
            csv: s.csv,
            front: matches!(gauges.get(s.gauge), Some(Gauge::Front)),
        })
        .collect()
}

/// RMS of (run - reference) / reference on the reference's times the run covers.
fn rms_relative(target: &Target, tt: &[f64], yt: &[f64]) -> Option<f64> {
    let rel: Vec<f64> = target
        .times
        .iter()
        .zip(&target.values)
        .map(|(&t, &r)| (interpolate(tt, yt, t) - r) / r)
        .filter(|e| e.is_finite())
        .collect();
    (!rel.is_empty()).then(|| (rel.iter().map(|e| e * e).sum::<f64>() / rel.len() as f64).sqrt())
}

/// The error measures of the run in `dir` against `targets`; `header` is the reference run's
/// (None for a record, whose columns are checked against the scene instead).
fn measure(
    row: &mut Row,
    targets: &[Target],
    header: Option<&[String]>,
    dir: &Path,
    dp: f64,
) -> Result<(), String> {
    let t = Table::read(&dir.join("gauges.csv"))?;
    if header.is_some_and(|h| h != t.header.as_slice()) {
        return Err("its gauges differ from the reference's".into());
    }
    let tt = t.column(0);
    let (mut e, mut r, mut crest, mut trough, mut arr) = (vec![], vec![], vec![], vec![], vec![]);
    for target in targets {
        if target.csv >= t.header.len() {
            return Err(format!("its gauges.csv has no column {}", target.csv + 1));
        }
        let (tr, yr, yt) = (&target.times, &target.values, t.column(target.csv));
        let d = compare_series((tr, yr), (&tt, &yt), dp);
        let finite =
            |v: &[f64]| -> Vec<f64> { v.iter().copied().filter(|x| x.is_finite()).collect() };
        // The run's crest and trough over the window the reference covers.
        let (t0, t1) = (
            tr.iter().copied().fold(f64::INFINITY, f64::min),
            tr.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        );
        let in_window: Vec<f64> = tt
            .iter()
            .zip(&yt)
            .filter(|(t, _)| **t >= t0 && **t <= t1)
            .map(|(_, y)| *y)
            .collect();
        let (fr, ft) = (finite(yr), finite(&in_window));
        if fr.is_empty() || ft.is_empty() {
            continue;
        }
        if let Some(p) = d.pearson {
            r.push(p);
        }
        if target.front {
            e.extend(rms_relative(target, &tt, &yt));
            continue;
        }
        let (rmax, rmin) = (
            fr.iter().copied().fold(f64::MIN, f64::max),
            fr.iter().copied().fold(f64::MAX, f64::min),
        );
        let range = (rmax - rmin).max(dp);
        e.push(d.nrmse);
        crest.push((ft.iter().copied().fold(f64::MIN, f64::max) - rmax) / range);
        trough.push((ft.iter().copied().fold(f64::MAX, f64::min) - rmin) / range);
        if let (Some(a), Some(b)) = (arrival(&tt, &yt, 0.1 * range), arrival(tr, yr, 0.1 * range)) {
            arr.push(a - b);
        }
    }
    let mean = |v: &[f64]| (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64);
    // Crest, trough and arrival: the largest in size over the gauges, with its sign.
    let largest = |v: &[f64]| v.iter().copied().max_by(|a, b| a.abs().total_cmp(&b.abs()));
    row.error = mean(&e);
    row.pearson = mean(&r);
    row.crest = largest(&crest);
    row.trough = largest(&trough);
    row.arrival_s = largest(&arr);
    Ok(())
}

fn opt(x: Option<f64>) -> String {
    x.map_or(String::new(), |v| format!("{v:.6e}"))
}

fn write_csv(path: &Path, rows: &[Row]) -> Result<(), String> {
    let mut s = String::from(
        "spacing [m],precision,threads,particles,steps,wall [s],particle-steps,particle-steps/s,peak memory [MB],error (gauge mean),pearson,crest error,trough error,arrival error [s],status\n",
    );
    for r in rows {
        s += &format!(
            "{},{},{},{},{},{:.3},{:.6e},{:.6e},{:.1},{},{},{},{},{},\"{}\"\n",
            r.spacing,
            r.precision,
            r.threads,
            r.particles,
            r.steps,
            r.wall_s,
            r.particle_steps,
            r.particle_steps_per_s,
            r.peak_mb,
            opt(r.error),
            opt(r.pearson),
            opt(r.crest),
            opt(r.trough),
            opt(r.arrival_s),
            r.status.replace('"', "'")
        );
    }
    slidewave_core::io::atomic::write_string_atomic(path, &s)
        .map_err(|e| format!("cannot write {}: {e}", path.display()))
}

/// The order p for which runs at spacings `h1 > h2`, measured against a reference at `h0`,
/// have the error ratio `ratio` when each error is C (h^p - h0^p): the reference is not exact,
/// and log(e1 / e2) / log(h1 / h2) alone would overstate p. Bisection on p in [0.05, 12]; None
/// when the ratio is outside what that range gives.
fn observed_order(h1: f64, h2: f64, h0: f64, ratio: f64) -> Option<f64> {
    let f = |p: f64| (h1.powf(p) - h0.powf(p)) / (h2.powf(p) - h0.powf(p)) - ratio;
    let (mut lo, mut hi) = (0.05, 12.0);
    if f(lo) > 0.0 || f(hi) < 0.0 {
        return None;
    }
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if f(mid) < 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Some(0.5 * (lo + hi))
}

/// Observed orders between successive spacings of each precision (coarse first), over the
/// spacings coarser than the reference's `h0` (at `h0` itself a run's error is that of its
/// precision, not of its spacing).
fn orders(rows: &[Row], precisions: &[String], h0: f64) -> Vec<(String, f64, f64, Option<f64>)> {
    let mut out = Vec::new();
    for p in precisions {
        let mut pts: Vec<(f64, f64)> = rows
            .iter()
            .filter(|r| &r.precision == p && r.spacing > h0 * (1.0 + 1e-9))
            .filter_map(|r| r.error.filter(|e| *e > 0.0).map(|e| (r.spacing, e)))
            .collect();
        pts.sort_by(|a, b| b.0.total_cmp(&a.0));
        for w in pts.windows(2) {
            let order = observed_order(w[0].0, w[1].0, h0, w[0].1 / w[1].1);
            out.push((p.clone(), w[0].0, w[1].0, order));
        }
    }
    out
}

/// `slidewave study convergence`: exit 0 when the study ran (whatever its runs did), 2 on bad
/// input, 1 when no reference could be run or the results could not be written.
pub fn study(s: &Settings<'_>, scene: &Scene) -> ExitCode {
    let file_spacing = scene.spacing;
    let mut spacings = if s.spacings.is_empty() {
        vec![4.0 * file_spacing, 2.0 * file_spacing, file_spacing]
    } else {
        s.spacings.clone()
    };
    spacings.sort_by(|a, b| b.total_cmp(a));
    spacings.dedup();
    if let Err(e) = std::fs::create_dir_all(s.out.join("runs")) {
        eprintln!("error: cannot create {}: {e}", s.out.display());
        return ExitCode::from(1);
    }
    let mut rows = Vec::new();
    for &dp in &spacings {
        for p in &s.precisions {
            let dir = s.out.join("runs").join(format!("dp{dp}_{p}"));
            eprintln!("study: running dp {dp} m, {p} ...");
            let row = run_one(s, dp, p, &dir);
            eprintln!(
                "study: dp {dp} m, {p}: {} in {:.1} s ({:.3e} particle-steps/s, peak {:.0} MB)",
                row.status, row.wall_s, row.particle_steps_per_s, row.peak_mb
            );
            rows.push(row);
        }
    }
    // The reference: the scene's laboratory record when it can be read, else the finest
    // completed f64 run, else the finest completed one.
    let record = scene.output.reference.as_ref().map(Record::read);
    if let Some(Err(e)) = &record {
        eprintln!("study: {e}; measuring against the finest run of the grid instead");
    }
    let coarsest = spacings[0];
    let (ref_label, h0) = if let Some(Ok(record)) = &record {
        let name = Path::new(&record.path)
            .file_name()
            .map_or(record.path.clone(), |n| n.to_string_lossy().to_string());
        let label = format!("the laboratory record {name}");
        let targets = record_targets(record, &scene.output.gauges);
        for r in rows.iter_mut().filter(|r| r.status == "completed") {
            let dir = PathBuf::from(&r.dir);
            if let Err(e) = measure(r, &targets, None, &dir, coarsest) {
                r.status = format!("completed; not measured: {e}");
            }
        }
        // Against an experiment every run keeps the model's own error, so the orders are
        // taken as if the reference were exact (h0 = 0).
        (label, 0.0)
    } else {
        let finest = |prec: Option<&str>| {
            rows.iter()
                .enumerate()
                .filter(|(_, r)| r.status == "completed" && prec.is_none_or(|p| r.precision == p))
                .min_by(|a, b| a.1.spacing.total_cmp(&b.1.spacing))
                .map(|(i, _)| i)
        };
        let Some(k) = finest(Some("f64")).or_else(|| finest(None)) else {
            eprintln!("error: no run of the grid completed, so there is no reference");
            let _ = write_csv(&s.out.join("study.csv"), &rows);
            return ExitCode::from(1);
        };
        let reference_dir = PathBuf::from(&rows[k].dir);
        let reference = match Table::read(&reference_dir.join("gauges.csv")) {
            Ok(t) => t,
            Err(e) => {
                eprintln!(
                    "error: the reference run has no gauges to compare ({e}); give the scenario gauges"
                );
                return ExitCode::from(1);
            }
        };
        let label = format!(
            "the finest run of the grid (dp {} m, {})",
            rows[k].spacing, rows[k].precision
        );
        let targets = run_targets(&reference);
        for (i, r) in rows.iter_mut().enumerate() {
            if i == k || r.status != "completed" {
                continue;
            }
            let dir = PathBuf::from(&r.dir);
            if let Err(e) = measure(r, &targets, Some(&reference.header), &dir, coarsest) {
                r.status = format!("completed; not measured: {e}");
            }
        }
        (label, rows[k].spacing)
    };
    let orders = orders(&rows, &s.precisions, h0);

    println!("reference: {ref_label}");
    println!(
        "| spacing [m] | precision | particles | steps | wall [s] | particle-steps/s | peak MB | error | Pearson | crest | trough | arrival [s] | status |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|---|---|---|");
    for r in &rows {
        let f = |x: Option<f64>| x.map_or("-".to_string(), |v| format!("{v:.4}"));
        println!(
            "| {} | {} | {} | {} | {:.1} | {:.3e} | {:.0} | {} | {} | {} | {} | {} | {} |",
            r.spacing,
            r.precision,
            r.particles,
            r.steps,
            r.wall_s,
            r.particle_steps_per_s,
            r.peak_mb,
            f(r.error),
            f(r.pearson),
            f(r.crest),
            f(r.trough),
            f(r.arrival_s),
            r.status
        );
    }
    let model = if h0 > 0.0 {
        "errors as C (dp^p - dp_ref^p)"
    } else {
        "errors as C dp^p against the record"
    };
    for (p, a, b, o) in &orders {
        match o {
            Some(o) => {
                println!("observed order of convergence, {p}, dp {a} -> {b} m ({model}): {o:.2}")
            }
            None => println!(
                "observed order of convergence, {p}, dp {a} -> {b} m: none (the errors do not fall with the spacing)"
            ),
        }
    }
    if orders.is_empty() {
        println!("observed order of convergence: needs two measured spacings of one precision");
    }

    let csv = s.out.join("study.csv");
    if let Err(e) = write_csv(&csv, &rows) {
        eprintln!("error: {e}");
        return ExitCode::from(1);
    }
    #[derive(Serialize)]
    struct Json<'a> {
        scenario: String,
        reference: &'a str,
        error: &'a str,
        runs: &'a [Row],
        orders: Vec<serde_json::Value>,
    }
    let json = Json {
        scenario: s.file.display().to_string(),
        reference: &ref_label,
        error: "mean over the reference's gauges of the NRMSE (the RMS difference over the reference's range), for a surge front of the RMS relative error",
        runs: &rows,
        orders: orders
            .iter()
            .map(|(p, a, b, o)| serde_json::json!({"precision": p, "from": a, "to": b, "order": o}))
            .collect(),
    };
    let text = serde_json::to_string_pretty(&json).unwrap_or_default();
    let path = s.out.join("study.json");
    if let Err(e) = slidewave_core::io::atomic::write_string_atomic(&path, &text) {
        eprintln!("error: cannot write {}: {e}", path.display());
        return ExitCode::from(1);
    }
    // The chart: log10 error against log10 wall time, a line per precision.
    let series: Vec<Series> = s
        .precisions
        .iter()
        .filter_map(|p| {
            let (pts, labels): (Vec<(f64, f64)>, Vec<String>) = rows
                .iter()
                .filter(|r| &r.precision == p)
                .filter_map(|r| {
                    let e = r.error.filter(|e| *e > 0.0)?;
                    Some((
                        (r.wall_s.max(1e-3).log10(), e.log10()),
                        format!("dp {}", r.spacing),
                    ))
                })
                .unzip();
            (!pts.is_empty()).then(|| crate::plot::labelled(p, pts, labels))
        })
        .collect();
    let png = s.out.join("study.png");
    let panel = Panel {
        title: format!("error against wall time; reference: {ref_label}"),
        x: "log10 wall time [s]".into(),
        y: "log10 error (gauge mean of NRMSE; fronts: RMS relative)".into(),
        series,
    };
    if let Err(e) = chart::panels(&png, &[panel], 1, (900, 600)) {
        eprintln!("error: {e}");
        return ExitCode::from(1);
    }
    println!(
        "written: {}, {}, {}",
        csv.display(),
        path.display(),
        png.display()
    );
    ExitCode::SUCCESS
}

#[cfg(test)]
mod tests {
    use super::observed_order;

    #[test]
    fn the_order_accounts_for_the_reference_error() {
        // Errors C (h^2 - 1): at h = 4 and 2, 15 and 3.
        let p = observed_order(4.0, 2.0, 1.0, 15.0 / 3.0).expect("order");
        assert!((p - 2.0).abs() < 1e-9, "{p}");
        assert!(
            observed_order(4.0, 2.0, 1.0, 0.5).is_none(),
            "error grows as dp falls"
        );
    }
}
