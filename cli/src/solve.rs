//! The one place where precision and dimension become types.

use crate::Precision;
use slidewave_core::checkpoint::{CheckpointError, Loaded, fingerprint};
use slidewave_core::io::run_json::RunReport;
use slidewave_core::runner::{Progress, RunError, RunOptions, run};
use slidewave_core::{BuildError, Real, Scene, build};

/// What a finished (or failed) run hands back besides its report.
pub struct Outcome {
    /// The run report (also in run.json when there is an output directory).
    pub report: RunReport,
    /// Front position: largest x of any fluid particle plus dp/2 (m).
    pub front: f64,
}

/// Why a solve did not complete.
pub enum SolveError {
    /// The scene could not be built (bad input).
    Build(BuildError),
    /// The checkpoint to resume from does not fit the scene (bad input).
    Checkpoint(CheckpointError),
    /// The run stopped (health check or I/O).
    Run(RunError),
}

fn solve_typed<T: Real, const D: usize>(
    scene: &Scene,
    (opts, mixed): (&RunOptions, bool),
    from: Option<&Loaded>,
    on_build: &mut dyn FnMut(&str),
    progress: &mut (dyn FnMut(&Progress) + Send),
) -> Result<Outcome, SolveError> {
    let mut sim = build::<T, D>(scene).map_err(SolveError::Build)?;
    if mixed {
        sim.keep_positions_in_f64();
    }
    let mut resumed;
    let opts = match from {
        Some(loaded) => {
            let position = loaded
                .restore(&mut sim, fingerprint(scene))
                .map_err(SolveError::Checkpoint)?;
            resumed = opts.clone();
            resumed.resume = Some(position);
            &resumed
        }
        None => opts,
    };
    on_build(&format!(
        "{}: {} fluid + {} wall particles, {}D {}, dp = {} m, h = {:.4} m, c0 = {:.2} m/s\n{}",
        scene.name,
        sim.fluid.len(),
        sim.walls.len(),
        D,
        if mixed { "mixed" } else { T::NAME },
        sim.params.resolution.dp,
        sim.params.resolution.h(),
        sim.params.eos.c0.to_f64(),
        sim.plan
    ));
    let report = run(&mut sim, opts, progress).map_err(SolveError::Run)?;
    Ok(Outcome {
        report,
        front: sim.front(),
    })
}

/// A computation written once for every solver type: `run` is monomorphised for f32 and f64,
/// 2D and 3D, and [`with_types`] picks one.
pub trait TypedJob {
    /// What the computation returns.
    type Output;
    /// The computation with float type `T` in `D` dimensions.
    fn run<T: Real, const D: usize>(self) -> Self::Output;
}

/// Runs `job` with the types of `precision` and `dimension`; None for a dimension other
/// than 2 or 3 (the scene's validation refuses those first).
pub fn with_types<J: TypedJob>(
    precision: Precision,
    dimension: usize,
    job: J,
) -> Option<J::Output> {
    // Mixed precision is f32 with the positions kept in f64, which only `solve` sets up: every
    // other job runs it as f32.
    Some(match (precision, dimension) {
        (Precision::F32 | Precision::Mixed, 2) => job.run::<f32, 2>(),
        (Precision::F64, 2) => job.run::<f64, 2>(),
        (Precision::F32 | Precision::Mixed, 3) => job.run::<f32, 3>(),
        (Precision::F64, 3) => job.run::<f64, 3>(),
        _ => return None,
    })
}

/// A build and run of one scene, as a [`TypedJob`].
struct Solve<'a, 'b> {
    scene: &'a Scene,
    opts: &'a RunOptions,
    /// Mixed precision: the positions kept in f64.
    mixed: bool,
    from: Option<&'a Loaded>,
    on_build: &'b mut dyn FnMut(&str),
    progress: &'b mut (dyn FnMut(&Progress) + Send),
}

impl TypedJob for Solve<'_, '_> {
    type Output = Result<Outcome, SolveError>;
    fn run<T: Real, const D: usize>(self) -> Self::Output {
        solve_typed::<T, D>(
            self.scene,
            (self.opts, self.mixed),
            self.from,
            self.on_build,
            self.progress,
        )
    }
}

/// Builds and runs `scene` with the solver of the given precision and the scene's dimension;
/// `from`: a checkpoint of this scene to continue from (its state replaces the built one).
pub fn solve(
    scene: &Scene,
    (precision, from): (Precision, Option<&Loaded>),
    opts: &RunOptions,
    on_build: &mut dyn FnMut(&str),
    progress: &mut (dyn FnMut(&Progress) + Send),
) -> Result<Outcome, SolveError> {
    let job = Solve {
        scene,
        opts,
        mixed: precision == Precision::Mixed,
        from,
        on_build,
        progress,
    };
    with_types(precision, scene.dimension, job).unwrap_or(Err(SolveError::Build(
        BuildError::Scene(slidewave_core::scene::SceneError::Dimension(
            scene.dimension,
        )),
    )))
}

/// Prints the outcome of a run and maps it to the exit code: 0 completed, 1 the run stopped
/// (health check or output error), 2 the scene could not be built.
pub fn report_outcome(
    result: Result<Outcome, SolveError>,
    out: &std::path::Path,
) -> std::process::ExitCode {
    use slidewave_core::runner::RunError;
    use std::process::ExitCode;
    match result {
        Ok(o) => {
            let r = &o.report;
            println!(
                "done: {} steps to t = {:.4} s in {:.2} s ({:.3e} particle-steps/s, {} threads); dt mostly by the {} limit",
                r.steps,
                r.simulated_time,
                r.wall_seconds,
                r.particle_steps_per_second,
                r.threads,
                r.dt.governing
            );
            let e = &r.excluded;
            if e.count > 0 {
                let per_material = if e.materials.len() > 1 {
                    let each: Vec<String> = e
                        .materials
                        .iter()
                        .map(|m| {
                            format!(
                                "{} {} ({:.3}%)",
                                m.material,
                                m.count,
                                100.0 * m.mass_fraction
                            )
                        })
                        .collect();
                    format!(" [{}]", each.join(", "))
                } else {
                    String::new()
                };
                println!(
                    "excluded: {} particles ({} left the domain, {} the density band), {:.3}% of the fluid mass{per_material} (limit {}%); excluded.csv lists them",
                    e.count,
                    e.left_domain,
                    e.left_density_band,
                    100.0 * e.mass_fraction,
                    100.0 * e.limit
                );
            }
            println!("output: {}", out.display());
            ExitCode::SUCCESS
        }
        Err(SolveError::Build(e)) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
        Err(SolveError::Checkpoint(e)) => {
            eprintln!("error: cannot resume: {e}");
            ExitCode::from(2)
        }
        Err(SolveError::Run(RunError::Health { error, .. })) => {
            eprintln!("error: the run stopped: {error}");
            eprintln!(
                "the output written up to the failure (snapshots, the last one the failed state; gauges.csv; excluded.csv; run.json) is in {}",
                out.display()
            );
            ExitCode::from(1)
        }
        Err(SolveError::Run(RunError::Interrupted {
            signal,
            time,
            report,
        })) => {
            let checkpoint = if report.checkpoints.written > 0 {
                ", a checkpoint"
            } else {
                ""
            };
            eprintln!(
                "stopped: signal {signal} at t = {time:.4} s; the last snapshot{checkpoint} and run.json (status \"interrupted\") are in {}",
                out.display()
            );
            if report.checkpoints.written > 0 {
                eprintln!("continue with: slidewave resume {}", out.display());
            }
            // The shell's convention: 128 + the signal's number (130 SIGINT, 143 SIGTERM).
            ExitCode::from(u8::try_from(128 + signal).unwrap_or(1))
        }
        Err(SolveError::Run(e)) => {
            eprintln!("error: {e}");
            ExitCode::from(1)
        }
    }
}
