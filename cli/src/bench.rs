//! `slidewave bench`: particle-steps per second on the standard 2D dam break (a 1 m x 2 m
//! column in a 4 m x 3 m tank), counting fluid and wall particles, with the front position at
//! the end time.

use crate::Precision;
use crate::progress::Reporter;
use crate::solve::{SolveError, solve};
use slidewave_cases::benchmark_dam_break;
use slidewave_core::runner::RunOptions;
use std::path::Path;
use std::process::ExitCode;

/// The runs of a bench: every spacing x precision x thread count.
pub struct Grid {
    /// Particle spacings (m).
    pub spacings: Vec<f64>,
    /// Precisions.
    pub precisions: Vec<Precision>,
    /// Thread counts.
    pub threads: Vec<usize>,
}

/// Runs the grid to `until` (default: the benchmark's 0.2 s) and prints a table; progress
/// goes to stderr unless `quiet`.
pub fn run(grid: &Grid, until: Option<f64>, csv: Option<&Path>, quiet: bool) -> ExitCode {
    let until = until.unwrap_or(benchmark_dam_break(0.02).duration);
    let header = "spacing_m,precision,threads,fluid_particles,wall_particles,steps,wall_s,particle_steps_per_s,front_m";
    let mut rows = vec![header.to_string()];
    println!(
        "| dp (m) | precision | threads | particles (fluid + wall) | steps | wall s | particle-steps/s | front at {until} s (m) |"
    );
    println!("|---|---|---|---|---|---|---|---|");
    for &dp in &grid.spacings {
        let mut scene = benchmark_dam_break(dp);
        scene.duration = until;
        for &p in &grid.precisions {
            for &t in &grid.threads {
                let opts = RunOptions::quiet(until, t);
                let mut reporter = Reporter::new(quiet, 10.0);
                let result = solve(&scene, p, &opts, &mut |_| {}, &mut |p| reporter.update(p));
                reporter.finish();
                match result {
                    Ok(o) => {
                        let r = &o.report;
                        println!(
                            "| {dp} | {} | {} | {} + {} | {} | {:.2} | {:.3e} | {:.3} |",
                            r.precision,
                            r.threads,
                            r.fluid_particles,
                            r.wall_particles,
                            r.steps,
                            r.wall_seconds,
                            r.particle_steps_per_second,
                            o.front
                        );
                        rows.push(format!(
                            "{dp},{},{},{},{},{},{:.4},{:.6e},{:.5}",
                            r.precision,
                            r.threads,
                            r.fluid_particles,
                            r.wall_particles,
                            r.steps,
                            r.wall_seconds,
                            r.particle_steps_per_second,
                            o.front
                        ));
                    }
                    Err(SolveError::Build(e)) => {
                        eprintln!("error: {e}");
                        return ExitCode::from(2);
                    }
                    Err(SolveError::Run(e)) => {
                        eprintln!("error: benchmark run failed: {e}");
                        return ExitCode::from(1);
                    }
                }
            }
        }
    }
    if let Some(path) = csv {
        let mut text = rows.join("\n");
        text.push('\n');
        if let Err(e) = slidewave_core::io::atomic::write_string_atomic(path, &text) {
            eprintln!("error: cannot write {}: {e}", path.display());
            return ExitCode::from(1);
        }
    }
    ExitCode::SUCCESS
}
