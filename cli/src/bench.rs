//! `slidewave bench`: particle-steps per second on the standard 2D dam break (a 1 m x 2 m
//! column in a 4 m x 3 m tank), or with `--dimension 3` on the 3D dam break (a 0.4 m x 0.4 m
//! x 0.8 m column in a 1.6 m x 0.4 m tank), counting fluid and wall particles, with simulated
//! seconds per wall second and the front position at the end time.
//!
//! Timings on a shared machine drift by 10-30% over minutes, so a speed-up is only worth the
//! ratio of runs made side by side. `--rounds N` runs every row N times, round by round (row
//! 1, row 2, ..., then row 1 again), and reports the median beside the slowest and fastest
//! round, so that a reader sees how far the machine moved. `--baseline-binary BIN` runs
//! another build's `bench` (any version with `--csv`) for the same row right before each of
//! this build's runs, so both see the same machine, and prints the ratios of the medians and
//! the median and range of the round-by-round ratios (each round against the baseline run
//! just before it). The output and the JSON name the machine: the CPU with its family and
//! model numbers, and the logical CPUs.
//! `--baseline FILE` compares with a stored `--json` or `--csv` of an earlier bench instead
//! (not interleaved: the output says so).

use crate::Precision;
use crate::progress::Reporter;
use crate::solve::{SolveError, solve};
use serde::{Deserialize, Serialize};
use slidewave_cases::{benchmark_dam_break, benchmark_dam_break_3d};
use slidewave_core::phase_times::PhaseReport;
use slidewave_core::runner::RunOptions;
use slidewave_core::scene::Scene;
use std::path::Path;
use std::process::ExitCode;

/// The runs of a bench: every spacing x precision x thread count.
pub struct Grid {
    /// 2 (the standard 2D dam break) or 3 (the 3D dam break).
    pub dimension: usize,
    /// Particle spacings (m).
    pub spacings: Vec<f64>,
    /// Precisions.
    pub precisions: Vec<Precision>,
    /// Thread counts.
    pub threads: Vec<usize>,
}

/// What a bench runs and what it compares with.
pub struct Settings<'a> {
    /// End time (default: the benchmark's 0.2 s).
    pub until: Option<f64>,
    /// Runs per row, interleaved across rows; the median is reported.
    pub rounds: usize,
    /// Write the table as CSV here.
    pub csv: Option<&'a Path>,
    /// Write the table as JSON here.
    pub json: Option<&'a Path>,
    /// A stored bench (`--json` or `--csv`) to print ratios against.
    pub baseline: Option<&'a Path>,
    /// Another build of slidewave to run interleaved, as the baseline.
    pub baseline_binary: Option<&'a Path>,
    /// No progress display.
    pub quiet: bool,
}

/// One row of a bench: the median over its rounds.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct Row {
    /// 2 or 3 (benches before this field were 2D).
    #[serde(default = "two")]
    pub dimension: usize,
    /// Particle spacing (m).
    pub spacing_m: f64,
    /// `f32` or `f64`.
    pub precision: String,
    /// Worker threads.
    pub threads: usize,
    /// Fluid particles.
    pub fluid_particles: usize,
    /// Wall particles.
    pub wall_particles: usize,
    /// Steps to the end time.
    pub steps: u64,
    /// Wall-clock seconds (median over the rounds).
    pub wall_s: f64,
    /// (fluid + wall particles) x steps / wall_s.
    pub particle_steps_per_s: f64,
    /// Simulated seconds per wall-clock second.
    #[serde(default)]
    pub simulated_s_per_wall_s: f64,
    /// Front at the end time (m): the largest fluid x plus half a spacing.
    pub front_m: f64,
    /// Wall seconds per phase of the steps (this build's runs; not in the CSV, and absent
    /// from earlier versions' benches).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub step_phases: Option<PhaseReport>,
    /// particle-steps/s of every round, in the order they ran (this build's runs with more
    /// than one round; not in the CSV): the spread the median hides.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub rounds_particle_steps_per_s: Vec<f64>,
}

fn two() -> usize {
    2
}

impl Row {
    fn same_case(&self, other: &Row) -> bool {
        self.dimension == other.dimension
            && self.precision == other.precision
            && self.threads == other.threads
            && (self.spacing_m - other.spacing_m).abs() <= 1e-9 * self.spacing_m
    }
}

/// A bench as `--json` writes it.
#[derive(Debug, Serialize, Deserialize)]
pub struct Report {
    /// slidewave version that ran it.
    pub version: String,
    /// End time of every run (s).
    pub until_s: f64,
    /// Runs per row.
    pub rounds: usize,
    /// The machine it ran on ([`machine`]; absent from earlier versions' benches).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub machine: Option<String>,
    /// The rows.
    pub rows: Vec<Row>,
}

const CSV_HEADER: &str = "dimension,spacing_m,precision,threads,fluid_particles,wall_particles,steps,wall_s,particle_steps_per_s,front_m,simulated_s_per_wall_s";

/// Runs the grid and prints its table (and the ratios against a baseline); progress goes to
/// stderr unless `quiet`. Exit 2 on bad input (an unreadable baseline), 1 when a run fails.
pub fn run(grid: &Grid, s: &Settings<'_>) -> ExitCode {
    let until = s
        .until
        .unwrap_or(bench_scene(grid.dimension, 0.02).duration);
    if grid.precisions.contains(&Precision::Mixed) {
        eprintln!(
            "error: bench runs f32 and f64; mixed precision is measured, with its error, by `slidewave study convergence FILE --precisions f32,mixed,f64`"
        );
        return ExitCode::from(2);
    }
    let stored = match s.baseline.map(read_baseline).transpose() {
        Ok(b) => b,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
    };
    let cases: Vec<(f64, Precision, usize)> = grid
        .spacings
        .iter()
        .flat_map(|&dp| {
            grid.precisions
                .iter()
                .flat_map(move |&p| grid.threads.iter().map(move |&t| (dp, p, t)))
        })
        .collect();
    let mut ours: Vec<Vec<Row>> = vec![Vec::new(); cases.len()];
    let mut theirs: Vec<Vec<Row>> = vec![Vec::new(); cases.len()];
    for round in 0..s.rounds.max(1) {
        for (k, &(dp, p, t)) in cases.iter().enumerate() {
            if let Some(bin) = s.baseline_binary {
                match run_other(bin, grid.dimension, dp, p, t, until) {
                    Ok(row) => theirs[k].push(row),
                    Err(e) => {
                        eprintln!("error: the baseline binary: {e}");
                        return ExitCode::from(2);
                    }
                }
            }
            match run_one(grid.dimension, dp, p, t, until, s.quiet) {
                Ok(row) => ours[k].push(row),
                Err(code) => return code,
            }
            if !s.quiet && s.rounds > 1 {
                eprintln!("round {} of {}: row {} done", round + 1, s.rounds, k + 1);
            }
        }
    }
    let rows: Vec<Row> = ours.iter().map(|r| median(r)).collect();
    let machine = machine();
    println!("machine: {machine}\n");
    print_table(&rows, until);
    print_phases(&rows);
    let baseline: Option<(Vec<Row>, &str)> = if s.baseline_binary.is_some() {
        Some((
            theirs.iter().map(|r| median(r)).collect(),
            "the baseline binary, run interleaved with this build",
        ))
    } else {
        stored.map(|b| {
            (
                b,
                "a stored bench (not interleaved: machine drift is not cancelled)",
            )
        })
    };
    if let Some((base, what)) = &baseline {
        let paired: Vec<Option<(f64, f64, f64)>> = ours
            .iter()
            .zip(&theirs)
            .map(|(a, b)| paired_ratios(a, b))
            .collect();
        print_ratios(&rows, base, &paired, what);
    }
    if let Err(e) = write_outputs(&rows, until, &machine, s) {
        eprintln!("error: {e}");
        return ExitCode::from(1);
    }
    ExitCode::SUCCESS
}

/// One run of this build.
fn run_one(
    dimension: usize,
    dp: f64,
    p: Precision,
    threads: usize,
    until: f64,
    quiet: bool,
) -> Result<Row, ExitCode> {
    let mut scene = bench_scene(dimension, dp);
    scene.duration = until;
    let opts = RunOptions::quiet(until, threads);
    let mut reporter = Reporter::new(quiet, 10.0);
    let result = solve(&scene, (p, None), &opts, &mut |_| {}, &mut |p| {
        reporter.update(p)
    });
    reporter.finish();
    match result {
        Ok(o) => {
            let r = &o.report;
            Ok(Row {
                dimension,
                spacing_m: dp,
                precision: r.precision.clone(),
                threads: r.threads,
                fluid_particles: r.fluid_particles,
                wall_particles: r.wall_particles,
                steps: r.steps,
                wall_s: r.wall_seconds,
                particle_steps_per_s: r.particle_steps_per_second,
                simulated_s_per_wall_s: speed(until, r.wall_seconds),
                front_m: o.front,
                step_phases: Some(r.step_phases),
                rounds_particle_steps_per_s: Vec::new(),
            })
        }
        Err(SolveError::Build(e)) => {
            eprintln!("error: {e}");
            Err(ExitCode::from(2))
        }
        Err(SolveError::Checkpoint(e)) => {
            eprintln!("error: {e}");
            Err(ExitCode::from(2))
        }
        Err(SolveError::Run(e)) => {
            eprintln!("error: benchmark run failed: {e}");
            Err(ExitCode::from(1))
        }
    }
}

fn speed(until: f64, wall: f64) -> f64 {
    if wall > 0.0 { until / wall } else { 0.0 }
}

/// One run of another build's `bench` for one row, read back from its CSV.
/// The benchmark scene of a dimension.
fn bench_scene(dimension: usize, dp: f64) -> Scene {
    if dimension == 3 {
        benchmark_dam_break_3d(dp)
    } else {
        benchmark_dam_break(dp)
    }
}

fn run_other(
    bin: &Path,
    dimension: usize,
    dp: f64,
    p: Precision,
    threads: usize,
    until: f64,
) -> Result<Row, String> {
    let dir = std::env::temp_dir().join(format!("slidewave-bench-{}", std::process::id()));
    std::fs::create_dir_all(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let csv = dir.join("baseline.csv");
    let status = std::process::Command::new(bin)
        .args(["bench", "--quiet", "--spacings", &dp.to_string()])
        // Earlier versions, which knew only the 2D bench, have no --dimension.
        .args(if dimension == 3 {
            vec!["--dimension", "3"]
        } else {
            vec![]
        })
        .args([
            "--precisions",
            precision_name(p),
            "--threads",
            &threads.to_string(),
        ])
        .args(["--until", &until.to_string(), "--csv"])
        .arg(&csv)
        .stdout(std::process::Stdio::null())
        .status()
        .map_err(|e| format!("cannot start {}: {e}", bin.display()))?;
    if !status.success() {
        return Err(format!("{} bench ended with {status}", bin.display()));
    }
    let rows = read_csv(&csv)?;
    let _ = std::fs::remove_dir_all(&dir);
    rows.into_iter()
        .next()
        .ok_or_else(|| format!("{} bench wrote no row", bin.display()))
}

fn precision_name(p: Precision) -> &'static str {
    p.name()
}

/// The row of the median wall time, the slower of the middle two for an even count (the
/// rounds of one row take the same steps), with every round's particle-steps/s when there
/// is more than one.
fn median(runs: &[Row]) -> Row {
    let mut sorted = runs.to_vec();
    sorted.sort_by(|a, b| a.wall_s.total_cmp(&b.wall_s));
    let mut row = sorted[sorted.len() / 2].clone();
    if runs.len() > 1 {
        row.rounds_particle_steps_per_s = runs.iter().map(|r| r.particle_steps_per_s).collect();
    }
    row
}

/// The median, smallest and largest of the round-by-round ratios ours / theirs of
/// particle-steps/s, where round i of the baseline binary ran right before round i of this
/// build: each ratio sees the machine as it was for that pair, so the drift between rounds
/// cancels in it, which the ratio of the two medians does not promise. None without pairs.
fn paired_ratios(ours: &[Row], theirs: &[Row]) -> Option<(f64, f64, f64)> {
    let mut r: Vec<f64> = ours
        .iter()
        .zip(theirs)
        .filter(|(_, b)| b.particle_steps_per_s > 0.0)
        .map(|(a, b)| a.particle_steps_per_s / b.particle_steps_per_s)
        .collect();
    if r.is_empty() {
        return None;
    }
    r.sort_by(f64::total_cmp);
    // The lower of the middle two for an even count, as `median` takes the slower run.
    Some((r[(r.len() - 1) / 2], r[0], r[r.len() - 1]))
}

/// What the bench ran on: the CPU's model name with its family and model numbers (a
/// virtual machine may name only the vendor: "AMD EPYC" covers six generations), and the
/// logical CPUs this process may use. Read from `/proc/cpuinfo` where there is one.
pub fn machine() -> String {
    let cpus = std::thread::available_parallelism().map_or(0, |n| n.get());
    let cpu = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|t| cpu_of(&t))
        .unwrap_or_else(|| format!("{} CPU", std::env::consts::ARCH));
    format!("{cpu}, {cpus} logical CPUs")
}

/// The first processor's "model name", "cpu family" and "model" from `/proc/cpuinfo` text.
fn cpu_of(cpuinfo: &str) -> Option<String> {
    let field = |key: &str| {
        cpuinfo.lines().find_map(|l| {
            let (k, v) = l.split_once(':')?;
            (k.trim() == key).then(|| v.trim().to_string())
        })
    };
    let name = field("model name")?;
    Some(match (field("cpu family"), field("model")) {
        (Some(f), Some(m)) => format!("{name} (family {f}, model {m})"),
        _ => name,
    })
}

fn print_table(rows: &[Row], until: f64) {
    println!(
        "| case | dp (m) | precision | threads | particles (fluid + wall) | steps | wall s | particle-steps/s | simulated s / wall s | front at {until} s (m) | particle-steps/s over the rounds |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|---|");
    for r in rows {
        let range = r.rounds_particle_steps_per_s.iter().fold(None, |lohi, &v| {
            let (lo, hi) = lohi.unwrap_or((v, v));
            Some((f64::min(lo, v), f64::max(hi, v)))
        });
        let spread = match range {
            Some((lo, hi)) => format!("{lo:.3e} to {hi:.3e}"),
            None => "one round".to_string(),
        };
        println!(
            "| {}D | {} | {} | {} | {} + {} | {} | {:.2} | {:.3e} | {:.4} | {:.3} | {spread} |",
            r.dimension,
            r.spacing_m,
            r.precision,
            r.threads,
            r.fluid_particles,
            r.wall_particles,
            r.steps,
            r.wall_s,
            r.particle_steps_per_s,
            r.simulated_s_per_wall_s,
            r.front_m
        );
    }
}

/// Where each row's steps spend their wall time (`slidewave_core::phase_times`), as shares of
/// the steps' time, and the steps' share of the run's wall time (the rest is output and
/// progress).
fn print_phases(rows: &[Row]) {
    let Some(first) = rows.iter().find_map(|r| r.step_phases) else {
        return;
    };
    let names: Vec<&str> = first.phases().iter().map(|(n, _)| *n).collect();
    println!("\nwhere the steps' time goes (% of the steps' wall time, this build):");
    println!(
        "| case | dp (m) | precision | threads | {} | steps / wall |",
        names.join(" | ")
    );
    println!("|---|---|---|---|{}---|", "---|".repeat(names.len()));
    for r in rows {
        let Some(p) = r.step_phases else { continue };
        let total = p.steps_s.max(f64::MIN_POSITIVE);
        let shares: Vec<String> = p
            .phases()
            .iter()
            .map(|(_, s)| format!("{:.1}", 100.0 * s / total))
            .collect();
        println!(
            "| {}D | {} | {} | {} | {} | {:.3} |",
            r.dimension,
            r.spacing_m,
            r.precision,
            r.threads,
            shares.join(" | "),
            if r.wall_s > 0.0 {
                p.steps_s / r.wall_s
            } else {
                0.0
            }
        );
    }
}

/// Ratios of this build's rows to the baseline's matching rows (same dimension, spacing,
/// precision and threads): > 1 is faster. `paired[k]`, for row k, holds the median and range
/// of its round-by-round ratios ([`paired_ratios`]) when the baseline ran interleaved.
fn print_ratios(rows: &[Row], base: &[Row], paired: &[Option<(f64, f64, f64)>], what: &str) {
    println!("\nagainst {what}:");
    println!(
        "| case | dp (m) | precision | threads | particle-steps/s ratio | simulated s / wall s ratio | steps (baseline) | front change (spacings) | paired rounds: median (range) |"
    );
    println!("|---|---|---|---|---|---|---|---|---|");
    for (k, r) in rows.iter().enumerate() {
        let pairs = match paired.get(k).copied().flatten() {
            Some((m, lo, hi)) => format!("{m:.3} ({lo:.3} to {hi:.3})"),
            None => "not interleaved".to_string(),
        };
        match base.iter().find(|b| b.same_case(r)) {
            Some(b) => println!(
                "| {}D | {} | {} | {} | {:.3} | {:.3} | {} ({}) | {:+.3} | {pairs} |",
                r.dimension,
                r.spacing_m,
                r.precision,
                r.threads,
                r.particle_steps_per_s / b.particle_steps_per_s,
                // A stored CSV of an earlier version has no simulated-seconds column: then
                // the wall times, which assumes the same --until.
                if b.simulated_s_per_wall_s > 0.0 {
                    r.simulated_s_per_wall_s / b.simulated_s_per_wall_s
                } else {
                    b.wall_s / r.wall_s
                },
                r.steps,
                b.steps,
                (r.front_m - b.front_m) / r.spacing_m
            ),
            None => println!(
                "| {}D | {} | {} | {} | no baseline row | | | | |",
                r.dimension, r.spacing_m, r.precision, r.threads
            ),
        }
    }
}

fn write_outputs(rows: &[Row], until: f64, machine: &str, s: &Settings<'_>) -> Result<(), String> {
    if let Some(path) = s.csv {
        let mut text = String::from(CSV_HEADER);
        text.push('\n');
        for r in rows {
            text += &format!(
                "{},{},{},{},{},{},{},{:.4},{:.6e},{:.5},{:.6}\n",
                r.dimension,
                r.spacing_m,
                r.precision,
                r.threads,
                r.fluid_particles,
                r.wall_particles,
                r.steps,
                r.wall_s,
                r.particle_steps_per_s,
                r.front_m,
                r.simulated_s_per_wall_s
            );
        }
        write(path, &text)?;
    }
    if let Some(path) = s.json {
        let report = Report {
            version: env!("CARGO_PKG_VERSION").to_string(),
            until_s: until,
            rounds: s.rounds.max(1),
            machine: Some(machine.to_string()),
            rows: rows.to_vec(),
        };
        let text = serde_json::to_string_pretty(&report).map_err(|e| e.to_string())?;
        write(path, &(text + "\n"))?;
    }
    Ok(())
}

fn write(path: &Path, text: &str) -> Result<(), String> {
    slidewave_core::io::atomic::write_string_atomic(path, text)
        .map_err(|e| format!("cannot write {}: {e}", path.display()))
}

/// A stored bench: the JSON of `--json`, or the CSV of `--csv` (of this or an earlier
/// version, which lacks the simulated-seconds column).
fn read_baseline(path: &Path) -> Result<Vec<Row>, String> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| format!("cannot read the baseline {}: {e}", path.display()))?;
    if text.trim_start().starts_with('{') {
        let r: Report = serde_json::from_str(&text)
            .map_err(|e| format!("{} is not a bench JSON: {e}", path.display()))?;
        return Ok(r.rows);
    }
    read_csv_text(&text).map_err(|e| format!("{}: {e}", path.display()))
}

fn read_csv(path: &Path) -> Result<Vec<Row>, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    read_csv_text(&text)
}

fn read_csv_text(text: &str) -> Result<Vec<Row>, String> {
    let mut lines = text.lines();
    let header: Vec<&str> = lines
        .next()
        .ok_or("an empty file, not a bench CSV")?
        .split(',')
        .collect();
    let col = |name: &str| {
        header
            .iter()
            .position(|h| *h == name)
            .ok_or(format!("not a bench CSV: no column {name}"))
    };
    let names = [
        "spacing_m",
        "precision",
        "threads",
        "fluid_particles",
        "wall_particles",
        "steps",
        "wall_s",
        "particle_steps_per_s",
        "front_m",
    ];
    let idx = names.map(col);
    let idx: Vec<usize> = idx.into_iter().collect::<Result<_, _>>()?;
    let mut rows = Vec::new();
    for (n, line) in lines.enumerate().filter(|(_, l)| !l.trim().is_empty()) {
        let f: Vec<&str> = line.split(',').collect();
        let get = |k: usize| {
            f.get(idx[k])
                .copied()
                .ok_or(format!("line {}: too few fields", n + 2))
        };
        let num = |k: usize| {
            get(k)?
                .trim()
                .parse::<f64>()
                .map_err(|_| format!("line {}: {} is not a number", n + 2, names[k]))
        };
        let wall_s = num(6)?;
        // Benches before the dimension column were 2D.
        let dimension = match header.iter().position(|h| *h == "dimension") {
            Some(k) => f
                .get(k)
                .and_then(|v| v.trim().parse().ok())
                .ok_or(format!("line {}: dimension is not 2 or 3", n + 2))?,
            None => 2,
        };
        rows.push(Row {
            dimension,
            spacing_m: num(0)?,
            precision: get(1)?.trim().to_string(),
            threads: num(2)? as usize,
            fluid_particles: num(3)? as usize,
            wall_particles: num(4)? as usize,
            steps: num(5)? as u64,
            wall_s,
            particle_steps_per_s: num(7)?,
            simulated_s_per_wall_s: 0.0,
            front_m: num(8)?,
            step_phases: None,
            rounds_particle_steps_per_s: Vec::new(),
        });
    }
    Ok(rows)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(wall: f64) -> Row {
        Row {
            dimension: 2,
            spacing_m: 0.02,
            precision: "f64".into(),
            threads: 1,
            fluid_particles: 5000,
            wall_particles: 1518,
            steps: 1731,
            wall_s: wall,
            particle_steps_per_s: 6518.0 * 1731.0 / wall,
            simulated_s_per_wall_s: 0.2 / wall,
            front_m: 1.44157,
            step_phases: Some(PhaseReport {
                neighbours_s: 0.3 * wall,
                forces_s: 0.6 * wall,
                steps_s: 0.9 * wall,
                ..PhaseReport::default()
            }),
            rounds_particle_steps_per_s: Vec::new(),
        }
    }

    #[test]
    fn the_median_is_the_middle_run() {
        let runs = [row(7.0), row(5.0), row(6.0)];
        let m = median(&runs);
        assert_eq!(m.wall_s, 6.0);
        // Every round's figure, in the order the rounds ran.
        let each: Vec<f64> = runs.iter().map(|r| r.particle_steps_per_s).collect();
        assert_eq!(m.rounds_particle_steps_per_s, each);
        let one = median(&runs[..1]);
        assert_eq!(one.wall_s, 7.0);
        assert!(one.rounds_particle_steps_per_s.is_empty());
    }

    #[test]
    fn paired_ratios_take_each_round_against_its_own_baseline_run() {
        // The machine slows by half in round 2: both builds see it, the ratio does not.
        let ours = [row(4.0), row(8.0), row(4.4)];
        let theirs = [row(5.0), row(10.0), row(4.4)];
        let (m, lo, hi) = paired_ratios(&ours, &theirs).expect("pairs");
        assert!((m - 1.25).abs() < 1e-12, "{m}");
        assert!(
            (lo - 1.0).abs() < 1e-12 && (hi - 1.25).abs() < 1e-12,
            "{lo} {hi}"
        );
        // An even count takes the lower middle ratio.
        let (m, _, _) = paired_ratios(&ours[..2], &[row(5.0), row(9.0)]).expect("pairs");
        assert!((m - 9.0 / 8.0).abs() < 1e-12, "{m}");
        assert_eq!(paired_ratios(&ours, &[]), None);
    }

    #[test]
    fn the_machine_names_the_cpu_generation() {
        let text = "processor\t: 0\nvendor_id\t: AuthenticAMD\ncpu family\t: 26\nmodel\t\t: 2\nmodel name\t: AMD EPYC\n\nprocessor\t: 1\nmodel name\t: other\n";
        assert_eq!(
            cpu_of(text).as_deref(),
            Some("AMD EPYC (family 26, model 2)")
        );
        assert_eq!(
            cpu_of("model name : Some CPU\n").as_deref(),
            Some("Some CPU")
        );
        assert_eq!(cpu_of("processor : 0\n"), None);
        assert!(machine().contains("logical CPUs"));
    }

    #[test]
    fn a_stored_csv_of_an_earlier_version_reads_back() {
        // The header of the versions before the simulated-seconds column.
        let text = "spacing_m,precision,threads,fluid_particles,wall_particles,steps,wall_s,particle_steps_per_s,front_m\n0.02,f64,1,5000,1518,1731,7.4124,1.522135e6,1.44157\n";
        let rows = read_csv_text(text).expect("reads");
        assert_eq!(rows.len(), 1);
        assert!(rows[0].same_case(&row(1.0)));
        assert_eq!(rows[0].steps, 1731);
        assert_eq!(rows[0].front_m, 1.44157);
        assert!(read_csv_text("a,b\n1,2\n").is_err());
        assert!(read_csv_text("").is_err());
        let bad = text.replace("7.4124", "seven");
        assert!(read_csv_text(&bad).unwrap_err().contains("line 2"));
    }

    #[test]
    fn a_json_report_reads_back_as_its_rows() {
        let report = Report {
            version: "x".into(),
            until_s: 0.2,
            rounds: 3,
            machine: None,
            rows: vec![row(5.0)],
        };
        let dir = std::env::temp_dir().join(format!("slidewave-bench-test-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("b.json");
        std::fs::write(&path, serde_json::to_string(&report).unwrap()).unwrap();
        assert_eq!(read_baseline(&path).unwrap(), vec![row(5.0)]);
        // A bench of a version without the phases reads back without them.
        let earlier = Row {
            step_phases: None,
            ..row(5.0)
        };
        let text = serde_json::to_string(&Report {
            rows: vec![earlier.clone()],
            ..report
        })
        .unwrap();
        assert!(!text.contains("step_phases"));
        std::fs::write(&path, text).unwrap();
        assert_eq!(read_baseline(&path).unwrap(), vec![earlier]);
        std::fs::write(&path, "{ not json").unwrap();
        assert!(
            read_baseline(&path)
                .unwrap_err()
                .contains("not a bench JSON")
        );
        let _ = std::fs::remove_dir_all(&dir);
    }
}
