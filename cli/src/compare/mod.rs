//! `slidewave compare DIR_A DIR_B`: two output folders of the same scenario (another
//! precision, spacing, thread count or version) side by side. Gauge by gauge and profile by
//! profile the largest and RMS difference, their RMS over A's range (NRMSE), Pearson's r and
//! for gauges the lag of best correlation; on the last common snapshot the velocity, pressure
//! and free-surface differences; a verdict against thresholds; `compare.json` and
//! `compare.png` (each gauge of A and B overlaid, B - A below it), in `--out`, else DIR_B.
//!
//! A difference smaller than the resolution means nothing, so each scale has a floor: the
//! coarser spacing dp for lengths, sqrt(g dp) for speeds, rho g dp with rho = 1000 kg/m3 for
//! pressures. A gauge or field is within the thresholds when its NRMSE is at most the
//! threshold and, for gauges that vary, its Pearson's r at least the threshold.

pub(crate) mod fields;
pub(crate) mod series;

use crate::plot::chart::{Mark, Panel, Series};
use fields::{FieldDifferences, compare_fields, last_common, pvd_entries};
use serde::Serialize;
use series::{Difference, Table, compare_series, difference};
use std::path::Path;
use std::process::ExitCode;

const G: f64 = 9.81;

/// What `compare` accepts as the same.
#[derive(Clone, Copy, Debug)]
pub struct Thresholds {
    /// Largest NRMSE of a gauge or profile.
    pub series_nrmse: f64,
    /// Smallest Pearson's r of a gauge that varies.
    pub pearson: f64,
    /// Largest NRMSE of the velocity, pressure and surface on the last common snapshot.
    pub field_nrmse: f64,
}

/// One gauge column or one profile compared.
#[derive(Clone, Debug, Serialize)]
struct Row {
    name: String,
    #[serde(flatten)]
    difference: Difference,
    within: bool,
}

#[derive(Serialize)]
struct Report {
    a: String,
    b: String,
    scene: String,
    spacing: [f64; 2],
    precision: [String; 2],
    thresholds: ThresholdsJson,
    gauges: Vec<Row>,
    profiles: Vec<Row>,
    fields: Option<FieldDifferences>,
    fields_within: bool,
    verdict: String,
    within: bool,
}

#[derive(Serialize)]
struct ThresholdsJson {
    series_nrmse: f64,
    pearson: f64,
    field_nrmse: f64,
}

use crate::output_dir::RunSummary as Run;

/// The resolution floor of a column from the unit in its header.
fn floor_for(header: &str, dp: f64) -> f64 {
    if header.ends_with("[Pa]") {
        1000.0 * G * dp
    } else if header.ends_with("[m/s]") {
        (G * dp).sqrt()
    } else if let Some(power) = series::load_power(header) {
        // A body's force or torque: the weight of one particle of water, times dp for a
        // torque.
        1000.0 * G * dp.powi(power)
    } else {
        dp
    }
}

/// The gauges' rows and compare.png's panels: for each gauge A and B overlaid, and B - A
/// on A's times below it.
fn gauges(a: &Run, b: &Run, dp: f64, th: &Thresholds) -> Result<(Vec<Row>, Vec<Panel>), String> {
    let (pa, pb) = (a.dir.join("gauges.csv"), b.dir.join("gauges.csv"));
    match (pa.exists(), pb.exists()) {
        (false, false) => return Ok((Vec::new(), Vec::new())),
        (true, true) => {}
        _ => return Err("only one of the folders has gauges.csv".into()),
    }
    let (ta, tb) = (Table::read(&pa)?, Table::read(&pb)?);
    if ta.header != tb.header {
        return Err(format!(
            "the gauges differ: {} has columns {:?}, {} has {:?}",
            pa.display(),
            ta.header,
            pb.display(),
            tb.header
        ));
    }
    let (time_a, time_b) = (ta.column(0), tb.column(0));
    let mut rows = Vec::new();
    let mut panels = Vec::new();
    for c in 1..ta.header.len() {
        let name = ta.header[c].clone();
        let (ya, yb) = (ta.column(c), tb.column(c));
        let d = compare_series((&time_a, &ya), (&time_b, &yb), floor_for(&name, dp));
        let within = d.nrmse <= th.series_nrmse && d.pearson.is_none_or(|r| r >= th.pearson);
        let unit = name
            .rsplit_once('[')
            .map_or("", |(_, u)| u.trim_end_matches(']'));
        let mut b_line = Series::line(
            "B",
            time_b.iter().copied().zip(yb.iter().copied()).collect(),
        );
        b_line.mark = Mark::Dashed;
        panels.push(Panel {
            title: name.clone(),
            x: "time [s]".into(),
            y: unit.to_string(),
            series: vec![
                Series::line(
                    "A",
                    time_a.iter().copied().zip(ya.iter().copied()).collect(),
                ),
                b_line,
            ],
        });
        let diff = time_a
            .iter()
            .zip(&ya)
            .map(|(&t, &y)| (t, series::interpolate(&time_b, &yb, t) - y))
            .collect();
        panels.push(Panel {
            title: format!("B - A: {name}"),
            x: "time [s]".into(),
            y: unit.to_string(),
            series: vec![Series::line("", diff)],
        });
        rows.push(Row {
            name,
            difference: d,
            within,
        });
    }
    Ok((rows, panels))
}

/// profiles.csv: per (profile, requested time), the surfaces at the same points.
fn profiles(a: &Run, b: &Run, dp: f64, th: &Thresholds) -> Result<Vec<Row>, String> {
    let (pa, pb) = (a.dir.join("profiles.csv"), b.dir.join("profiles.csv"));
    match (pa.exists(), pb.exists()) {
        (false, false) => return Ok(Vec::new()),
        (true, true) => {}
        _ => return Err("only one of the folders has profiles.csv".into()),
    }
    let (ta, tb) = (Table::read(&pa)?, Table::read(&pb)?);
    if ta.rows.len() != tb.rows.len() {
        return Err(format!(
            "the profiles differ: {} has {} points, {} has {}",
            pa.display(),
            ta.rows.len(),
            pb.display(),
            tb.rows.len()
        ));
    }
    // Columns: profile, requested time, time, x, y, surface, surface of.
    let mut rows = Vec::new();
    let mut k = 0;
    while k < ta.rows.len() {
        let key = (ta.rows[k][0], ta.rows[k][1]);
        let end = (k..ta.rows.len())
            .find(|&j| (ta.rows[j][0], ta.rows[j][1]) != key)
            .unwrap_or(ta.rows.len());
        if (k..end)
            .any(|j| (tb.rows[j][0], tb.rows[j][1], tb.rows[j][3]) != (key.0, key.1, ta.rows[j][3]))
        {
            return Err("the profiles differ in their points or times".into());
        }
        let za: Vec<f64> = (k..end).map(|j| ta.rows[j][5]).collect();
        let zb: Vec<f64> = (k..end).map(|j| tb.rows[j][5]).collect();
        let d = difference(&za, &zb, dp);
        rows.push(Row {
            name: format!("profile {} at t = {} s", key.0, key.1),
            within: d.nrmse <= th.series_nrmse,
            difference: d,
        });
        k = end;
    }
    Ok(rows)
}

fn snapshot(a: &Run, b: &Run, dp: f64) -> Result<Option<FieldDifferences>, String> {
    let stem = |r: &Run| slidewave_core::runner::file_stem(&r.scene);
    let (pa, pb) = (
        a.dir.join(format!("{}.pvd", stem(a))),
        b.dir.join(format!("{}.pvd", stem(b))),
    );
    if !pa.exists() || !pb.exists() {
        return Ok(None);
    }
    let (ea, eb) = (pvd_entries(&pa)?, pvd_entries(&pb)?);
    let Some((ta, fa, tb, fb)) = last_common(&ea, &eb) else {
        return Ok(None);
    };
    compare_fields(
        (&a.dir.join(fa), &b.dir.join(fb)),
        [ta, tb],
        (a.dimension, dp),
        [(G * dp).sqrt(), 1000.0 * G * dp],
    )
    .map(Some)
}

fn fmt_opt(x: Option<f64>, digits: usize) -> String {
    x.map_or("-".into(), |v| format!("{v:.digits$}"))
}

fn print_rows(title: &str, rows: &[Row]) {
    if rows.is_empty() {
        return;
    }
    println!("\n{title}");
    println!("| series | max diff | RMS diff | NRMSE | Pearson | lag [s] | within |");
    println!("|---|---|---|---|---|---|---|");
    for r in rows {
        let d = &r.difference;
        println!(
            "| {} | {:.4e} | {:.4e} | {:.4} | {} | {} | {} |",
            r.name,
            d.max,
            d.rms,
            d.nrmse,
            fmt_opt(d.pearson, 4),
            fmt_opt(d.lag, 4),
            if r.within { "yes" } else { "NO" }
        );
    }
}

/// `slidewave compare A B`: exit 0 within the thresholds, 1 not, 2 bad input.
pub fn compare(a: &Path, b: &Path, out: Option<&Path>, th: Thresholds) -> ExitCode {
    match compare_runs(a, b, out, th) {
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => ExitCode::from(1),
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}

fn compare_runs(a: &Path, b: &Path, out: Option<&Path>, th: Thresholds) -> Result<bool, String> {
    let (ra, rb) = (Run::read(a)?, Run::read(b)?);
    if ra.scene != rb.scene || ra.dimension != rb.dimension {
        return Err(format!(
            "different scenarios: {} ran '{}' ({}D), {} ran '{}' ({}D)",
            a.display(),
            ra.scene,
            ra.dimension,
            b.display(),
            rb.scene,
            rb.dimension
        ));
    }
    let dp = ra.spacing.max(rb.spacing);
    let (gauge_rows, panels) = gauges(&ra, &rb, dp, &th)?;
    let profile_rows = profiles(&ra, &rb, dp, &th)?;
    let fields = snapshot(&ra, &rb, dp)?;
    println!(
        "compare {} ({}, dp {} m) with {} ({}, dp {} m): scene '{}'",
        a.display(),
        ra.precision,
        ra.spacing,
        b.display(),
        rb.precision,
        rb.spacing,
        ra.scene
    );
    print_rows(
        "gauges (B on A's times, over the window both cover)",
        &gauge_rows,
    );
    print_rows("profiles (surface at the same points)", &profile_rows);
    let fields_within = fields.as_ref().is_none_or(|f| {
        [&f.velocity, &f.pressure, &f.surface]
            .iter()
            .all(|d| d.nrmse <= th.field_nrmse)
    });
    if let Some(f) = &fields {
        println!(
            "\nlast common snapshot: t = {:.4} s in A, {:.4} s in B, {} {} compared (matched by {})",
            f.time[0],
            f.time[1],
            f.compared,
            if f.matched_by == "id" {
                "particles"
            } else {
                "cells"
            },
            f.matched_by
        );
        println!("| field | max diff | RMS diff | NRMSE |");
        println!("|---|---|---|---|");
        for (name, d) in [
            ("velocity [m/s]", &f.velocity),
            ("pressure [Pa]", &f.pressure),
            ("free surface [m]", &f.surface),
        ] {
            println!(
                "| {name} | {:.4e} | {:.4e} | {:.4} |",
                d.max, d.rms, d.nrmse
            );
        }
    }
    let failing: Vec<&str> = gauge_rows
        .iter()
        .chain(&profile_rows)
        .filter(|r| !r.within)
        .map(|r| r.name.as_str())
        .chain((!fields_within).then_some("the fields on the last common snapshot"))
        .collect();
    let within = failing.is_empty();
    let limits = format!(
        "gauge and profile NRMSE <= {}, gauge Pearson >= {}, field NRMSE <= {}",
        th.series_nrmse, th.pearson, th.field_nrmse
    );
    let verdict = if within {
        format!("within the thresholds ({limits})")
    } else {
        format!(
            "NOT within the thresholds ({limits}): {}",
            failing.join("; ")
        )
    };
    println!("\nverdict: {verdict}");
    let report = Report {
        a: a.display().to_string(),
        b: b.display().to_string(),
        scene: ra.scene.clone(),
        spacing: [ra.spacing, rb.spacing],
        precision: [ra.precision.clone(), rb.precision.clone()],
        thresholds: ThresholdsJson {
            series_nrmse: th.series_nrmse,
            pearson: th.pearson,
            field_nrmse: th.field_nrmse,
        },
        gauges: gauge_rows,
        profiles: profile_rows,
        fields,
        fields_within,
        verdict,
        within,
    };
    let dir = out.unwrap_or(b);
    std::fs::create_dir_all(dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    if !panels.is_empty() {
        let png = dir.join("compare.png");
        crate::plot::chart::panels(&png, &panels, 1, (1000, 240))?;
        println!("written: {}", png.display());
    }
    let path = dir.join("compare.json");
    let text = serde_json::to_string_pretty(&report).map_err(|e| e.to_string())?;
    slidewave_core::io::atomic::write_string_atomic(&path, &text)
        .map_err(|e| format!("cannot write {}: {e}", path.display()))?;
    println!("written: {}", path.display());
    Ok(within)
}
