//! `slidewave resume DIR`: continues a run from the newest good checkpoint in its output
//! folder. The checkpoint keeps how the run was started ([`Job`]); resume reads the scenario
//! again from where it was, and refuses when it no longer compiles to the same scene.

use crate::Precision;
use crate::progress::Reporter;
use crate::scenario_cmd::{Inputs, load};
use crate::solve::{report_outcome, solve};
use serde::{Deserialize, Serialize};
use slidewave_core::checkpoint::{self, Loaded, fingerprint};
use slidewave_core::runner::{Checkpointing, RunOptions};
use slidewave_core::scene::Scene;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// How `run` started a run, kept in its checkpoints (as JSON) so that `resume` starts the
/// same scene the same way.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Job {
    /// The scenario file, as an absolute path.
    pub scenario: PathBuf,
    /// `--spacing` (m).
    pub spacing: Option<f64>,
    /// `--max-particles`.
    pub max_particles: u64,
    /// "f32" or "f64".
    pub precision: String,
    /// `--until` (s).
    pub until: Option<f64>,
    /// Worker threads.
    pub threads: usize,
    /// `--checkpoint-every` (s of simulated time), else the scenario's.
    pub checkpoint_every: Option<f64>,
}

impl Job {
    /// The scene of this job: the scenario compiled with its spacing and end time.
    fn scene(&self) -> Result<Scene, ExitCode> {
        let inputs = Inputs {
            file: self.scenario.clone(),
            spacing: self.spacing,
            max_particles: self.max_particles,
        };
        let (scenario, _) = load(&inputs).inspect_err(|_| {
            eprintln!(
                "error: cannot resume: the scenario the run was started from, {}, does not compile (above)",
                self.scenario.display()
            );
        })?;
        Ok(self.apply(scenario.scene))
    }

    /// `scene` with this job's end time.
    pub fn apply(&self, mut scene: Scene) -> Scene {
        if let Some(t) = self.until {
            scene.duration = t;
        }
        scene
    }

    /// The checkpoint settings of a run of `scene` by this job: every `checkpoint_every`
    /// (else the scene's `output checkpoint every`), and on a stop in any case.
    pub fn checkpointing(&self, scene: &Scene) -> Checkpointing {
        Checkpointing {
            every: self.checkpoint_every.or(scene.output.checkpoint_every),
            fingerprint: fingerprint(scene),
            job: serde_json::to_string(self).unwrap_or_default(),
        }
    }
}

/// The newest checkpoint in `dir` that reads back whole: [`checkpoint::FILE`], else
/// [`checkpoint::PREVIOUS`] (with a warning that says why the newer one was passed over).
fn newest_good(dir: &Path) -> Result<Loaded, ExitCode> {
    let newest = dir.join(checkpoint::FILE);
    let previous = dir.join(checkpoint::PREVIOUS);
    let first = checkpoint::read(&newest);
    let e1 = match first {
        Ok(l) => return Ok(l),
        Err(e) => e,
    };
    match checkpoint::read(&previous) {
        Ok(l) => {
            if newest.exists() {
                eprintln!(
                    "warning: {} cannot be used ({e1}); resuming from the one before it, {}",
                    newest.display(),
                    previous.display()
                );
            }
            Ok(l)
        }
        Err(e2) => {
            if !newest.exists() && !previous.exists() {
                eprintln!(
                    "error: {} holds no checkpoint ({} or {})\n  hint: a run writes one with `run --checkpoint-every T`, `output checkpoint every T` in the scenario, or when it is stopped by SIGINT or SIGTERM",
                    dir.display(),
                    checkpoint::FILE,
                    checkpoint::PREVIOUS
                );
            } else {
                eprintln!("error: cannot resume from {}: {e1}", newest.display());
                if previous.exists() {
                    eprintln!("error: nor from {}: {e2}", previous.display());
                }
            }
            Err(ExitCode::from(2))
        }
    }
}

/// Refuses a folder whose run.json says the run completed.
fn not_completed(dir: &Path) -> Result<(), ExitCode> {
    let Ok(text) = std::fs::read_to_string(dir.join("run.json")) else {
        return Ok(());
    };
    let status = serde_json::from_str::<serde_json::Value>(&text)
        .ok()
        .and_then(|v| v.get("status").and_then(|s| s.as_str()).map(str::to_string));
    if status.as_deref() == Some("completed") {
        eprintln!(
            "error: the run in {} completed (run.json); there is nothing to resume",
            dir.display()
        );
        return Err(ExitCode::from(2));
    }
    Ok(())
}

/// `slidewave resume DIR`.
pub fn resume(dir: &Path, threads: Option<usize>, quiet: bool) -> ExitCode {
    if !dir.is_dir() {
        eprintln!("error: {} is not an output folder", dir.display());
        return ExitCode::from(2);
    }
    if let Err(code) = not_completed(dir) {
        return code;
    }
    let loaded = match newest_good(dir) {
        Ok(l) => l,
        Err(code) => return code,
    };
    let job: Job = match serde_json::from_str(&loaded.header.job) {
        Ok(j) => j,
        Err(e) => {
            eprintln!(
                "error: {} was not written by `slidewave run` (its record of the run does not read: {e})",
                loaded.path.display()
            );
            return ExitCode::from(2);
        }
    };
    let scene = match job.scene() {
        Ok(s) => s,
        Err(code) => return code,
    };
    // The run's own record, which tells mixed precision from f32 (the state's type is f32
    // in both).
    let precision =
        Precision::from_name(&job.precision).unwrap_or(if loaded.header.precision == "f32" {
            Precision::F32
        } else {
            Precision::F64
        });
    let threads = threads.unwrap_or(job.threads);
    if !quiet {
        eprintln!(
            "resuming {} from {} at t = {:.6} s (step {})",
            loaded.header.scene,
            loaded.path.display(),
            loaded.header.time,
            loaded.header.steps
        );
    }
    let opts = RunOptions {
        stop: crate::stop::on_signals(),
        checkpoint: Some(job.checkpointing(&scene)),
        ..RunOptions::for_scene(&scene, Some(dir.to_path_buf()), threads)
    };
    let mut on_build = |s: &str| {
        if !quiet {
            eprintln!("{s}");
        }
    };
    let mut reporter = Reporter::new(quiet, 10.0);
    let result = solve(
        &scene,
        (precision, Some(&loaded)),
        &opts,
        &mut on_build,
        &mut |p| reporter.update(p),
    );
    reporter.finish();
    report_outcome(result, dir)
}
