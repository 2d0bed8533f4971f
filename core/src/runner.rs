//! Runs a simulation to its end time on a thread pool of its own and schedules its outputs:
//! VTK snapshots and their `.pvd` collections, gauges.csv, profiles.csv, excluded.csv and
//! `run.json` (each written by its own module under `io`), and progress through a callback.

use crate::bodies::LoadRecord;
use crate::checkpoint::{self, RunPosition};
use crate::health::HealthError;
use crate::io::atomic::write_string_atomic;
use crate::io::excluded_csv::ExcludedWriter;
use crate::io::gauges_csv::GaugeWriter;
use crate::io::profiles_csv::ProfileWriter;
use crate::io::run_json::{CheckpointReport, RunReport, report, to_json};
use crate::io::snapshots::{Snapshots, write_wall_snapshot};
use crate::real::Real;
use crate::scene::{Gauge, Profile, Reference, Scene};
use crate::sim::Simulation;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;
use thiserror::Error;

/// How to run.
#[derive(Clone, Debug)]
pub struct RunOptions {
    /// End time (s).
    pub until: f64,
    /// Output directory; None writes nothing.
    pub out_dir: Option<PathBuf>,
    /// Worker threads (results do not depend on it).
    pub threads: usize,
    /// Snapshot interval (s); None writes the first and the last state only.
    pub vtk_every: Option<f64>,
    /// Gauges sampled into gauges.csv.
    pub gauges: Vec<Gauge>,
    /// Gauge sampling interval (s); None: 1/200 of the run.
    pub gauge_every: Option<f64>,
    /// Profiles written to profiles.csv.
    pub profiles: Vec<Profile>,
    /// A stop request: once it holds a non-zero number (the command line stores the signal
    /// that asked, SIGINT or SIGTERM), the run ends at the next step boundary with its last
    /// snapshot and `run.json` written ([`RunError::Interrupted`]).
    pub stop: Option<Arc<AtomicUsize>>,
    /// Checkpoints (only with an output folder); None writes none, not even on a stop.
    pub checkpoint: Option<Checkpointing>,
    /// The runner's position in the checkpoint the simulation was restored from: the run
    /// goes on from there, appending to the output folder's files.
    pub resume: Option<RunPosition>,
    /// The scene's laboratory record, copied into run.json for `plot`.
    pub reference: Option<Reference>,
}

/// When and with what a run writes checkpoints (`checkpoint`).
#[derive(Clone, Debug)]
pub struct Checkpointing {
    /// Interval of simulated time (s); None: only when a stop is requested.
    pub every: Option<f64>,
    /// [`checkpoint::fingerprint`] of the scene the simulation was built from.
    pub fingerprint: u64,
    /// The caller's record of how the run was started ([`checkpoint::Header::job`]).
    pub job: String,
}

impl RunOptions {
    /// Options from a scene's output settings, to its duration.
    pub fn for_scene(scene: &Scene, out_dir: Option<PathBuf>, threads: usize) -> Self {
        RunOptions {
            until: scene.duration,
            out_dir,
            threads,
            vtk_every: scene.output.vtk_every,
            gauges: scene.output.gauges.clone(),
            gauge_every: scene.output.gauge_every,
            profiles: scene.output.profiles.clone(),
            stop: None,
            checkpoint: None,
            resume: None,
            reference: scene.output.reference.clone(),
        }
    }

    /// Options that write nothing.
    pub fn quiet(until: f64, threads: usize) -> Self {
        RunOptions {
            until,
            out_dir: None,
            threads,
            vtk_every: None,
            gauges: Vec::new(),
            gauge_every: None,
            profiles: Vec::new(),
            stop: None,
            checkpoint: None,
            resume: None,
            reference: None,
        }
    }
}

/// Progress after a step.
#[derive(Clone, Debug)]
pub struct Progress {
    /// Simulated time (s).
    pub time: f64,
    /// End time (s).
    pub until: f64,
    /// Steps so far.
    pub steps: u64,
    /// Wall-clock seconds so far.
    pub elapsed: f64,
    /// Particle-steps per second so far.
    pub particle_steps_per_second: f64,
    /// Fluid particles excluded so far.
    pub excluded: usize,
    /// Their mass over the initial fluid mass.
    pub excluded_fraction: f64,
}

/// Why a run stopped early.
#[derive(Debug, Error)]
pub enum RunError {
    /// Writing output failed: the file (or the operation, with the file in `source`), when
    /// in simulated time, and the system's error.
    #[error("output error at t = {time} s ({file}): {source}")]
    Io {
        /// The output file (or folder) the write was for.
        file: String,
        /// Simulated time of the failure (s).
        time: f64,
        /// The system's error.
        source: std::io::Error,
    },
    /// The thread pool could not be created.
    #[error("could not start {threads} worker threads: {message}")]
    Threads {
        /// Requested threads.
        threads: usize,
        /// The pool's error.
        message: String,
    },
    /// A stop was requested (`RunOptions::stop`); the run ended at a step boundary with its
    /// last snapshot and the report written.
    #[error("interrupted by signal {signal} at t = {time} s")]
    Interrupted {
        /// The number the stop request held (the signal).
        signal: usize,
        /// Simulated time reached (s).
        time: f64,
        /// The report up to the stop.
        report: Box<RunReport>,
    },
    /// A health check failed; the report (also on disk) says how far the run got.
    #[error("{error}")]
    Health {
        /// What failed.
        error: Box<HealthError>,
        /// The report up to the failure.
        report: Box<RunReport>,
    },
}

/// File-name-safe form of a scene name.
pub fn file_stem(name: &str) -> String {
    let s: String = name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect();
    if s.is_empty() { "run".into() } else { s }
}

/// Runs `sim` to `opts.until`. `progress` is called after every step (keep it cheap).
pub fn run<T: Real, const D: usize>(
    sim: &mut Simulation<T, D>,
    opts: &RunOptions,
    progress: &mut (dyn FnMut(&Progress) + Send),
) -> Result<RunReport, RunError> {
    crate::instances::run(sim, opts, progress)
}

/// [`run`], in this type (see [`crate::instances`]).
pub(crate) fn run_here<T: Real, const D: usize>(
    sim: &mut Simulation<T, D>,
    opts: &RunOptions,
    progress: &mut (dyn FnMut(&Progress) + Send),
) -> Result<RunReport, RunError> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(opts.threads.max(1))
        .build()
        .map_err(|e| RunError::Threads {
            threads: opts.threads,
            message: e.to_string(),
        })?;
    let result = pool.install(|| run_in_pool(sim, opts, progress));
    if let (Err(e @ RunError::Io { .. }), Some(dir)) = (&result, &opts.out_dir) {
        // Best effort: the disk that refused the output may refuse this too.
        let rep = report(
            sim,
            rayon::current_num_threads(),
            0.0,
            0,
            format!("failed: {e}"),
        );
        let _ = write_string_atomic(&dir.join("run.json"), &to_json(&rep));
    }
    result
}

/// Maps an I/O error of the output `file` at simulated time `time` to [`RunError::Io`].
fn output_error(file: &std::path::Path, time: f64) -> impl FnOnce(std::io::Error) -> RunError {
    let file = file.display().to_string();
    move |source| RunError::Io { file, time, source }
}

/// The output files of a run, open for appending.
struct Writers {
    snaps: Option<Snapshots>,
    gauges: Option<(GaugeWriter, PathBuf)>,
    profiles: Option<(ProfileWriter, PathBuf)>,
    excluded: Option<(ExcludedWriter, PathBuf)>,
}

impl Writers {
    /// A fresh run's files in `dir`: the walls, the first snapshot, the CSV headers and the
    /// first gauge and profile rows.
    fn create<T: Real, const D: usize>(
        sim: &Simulation<T, D>,
        opts: &RunOptions,
        dir: &Path,
    ) -> Result<Self, RunError> {
        let stem = file_stem(&sim.name);
        std::fs::create_dir_all(dir).map_err(output_error(dir, sim.time))?;
        let walls = dir.join(format!("{stem}_walls.vtu"));
        write_wall_snapshot(sim, &walls).map_err(output_error(&walls, sim.time))?;
        let mut snaps = Snapshots::new(dir, &stem, !sim.bodies.is_empty());
        snaps.write(sim).map_err(output_error(dir, sim.time))?;
        let mut w = Writers {
            snaps: Some(snaps),
            gauges: None,
            profiles: None,
            excluded: None,
        };
        if !opts.gauges.is_empty() {
            let names: Vec<String> = sim.bodies.iter().map(|b| b.name.clone()).collect();
            let path = dir.join("gauges.csv");
            let mut g = GaugeWriter::create(&path, &opts.gauges, &names, D)
                .map_err(output_error(&path, sim.time))?;
            g.sample(sim).map_err(output_error(&path, sim.time))?;
            w.gauges = Some((g, path));
        }
        if !opts.profiles.is_empty() {
            let path = dir.join("profiles.csv");
            let mut p = ProfileWriter::create(&path, &opts.profiles, &sim.params.material_names)
                .map_err(output_error(&path, sim.time))?;
            p.due(sim).map_err(output_error(&path, sim.time))?;
            w.profiles = Some((p, path));
        }
        let path = dir.join("excluded.csv");
        w.excluded = Some((
            ExcludedWriter::create(&path, &sim.params.material_names, D)
                .map_err(output_error(&path, sim.time))?,
            path,
        ));
        Ok(w)
    }

    /// The files of the run a checkpoint at `pos` belongs to, cut back to where they were
    /// when it was written.
    fn reopen<T: Real, const D: usize>(
        sim: &Simulation<T, D>,
        opts: &RunOptions,
        dir: &Path,
        pos: &RunPosition,
    ) -> Result<Self, RunError> {
        let stem = file_stem(&sim.name);
        let snaps = Snapshots::resume(dir, &stem, !sim.bodies.is_empty(), &pos.snapshot_times)
            .map_err(output_error(dir, sim.time))?;
        let mut w = Writers {
            snaps: Some(snaps),
            gauges: None,
            profiles: None,
            excluded: None,
        };
        let missing = |file: &str| RunError::Io {
            file: dir.join(file).display().to_string(),
            time: sim.time,
            source: std::io::Error::new(
                std::io::ErrorKind::InvalidData,
                "the checkpoint's run did not write this file, this one does: another scene?",
            ),
        };
        if !opts.gauges.is_empty() {
            let path = dir.join("gauges.csv");
            let len = pos.gauges_bytes.ok_or_else(|| missing("gauges.csv"))?;
            let g = GaugeWriter::reopen(&path, &opts.gauges, len)
                .map_err(output_error(&path, sim.time))?;
            w.gauges = Some((g, path));
        }
        if !opts.profiles.is_empty() {
            let path = dir.join("profiles.csv");
            let len = pos.profiles_bytes.ok_or_else(|| missing("profiles.csv"))?;
            let p = ProfileWriter::reopen(
                &path,
                &opts.profiles,
                &sim.params.material_names,
                (len, pos.profiles_written),
            )
            .map_err(output_error(&path, sim.time))?;
            w.profiles = Some((p, path));
        }
        let path = dir.join("excluded.csv");
        let len = pos.excluded_bytes.ok_or_else(|| missing("excluded.csv"))?;
        w.excluded = Some((
            ExcludedWriter::reopen(&path, &sim.params.material_names, len)
                .map_err(output_error(&path, sim.time))?,
            path,
        ));
        Ok(w)
    }
}

/// The schedule of a run's outputs: next snapshot, gauge sample and checkpoint (s).
struct Schedule {
    every: f64,
    next_out: f64,
    gauge_every: f64,
    next_gauge: f64,
    checkpoint_every: f64,
    next_checkpoint: f64,
}

/// Checkpoints written by this run (and the runs it continues).
#[derive(Default)]
struct Checkpoints {
    written: u64,
    last_bytes: u64,
    seconds: f64,
    resumed_from: Option<f64>,
}

fn run_in_pool<T: Real, const D: usize>(
    sim: &mut Simulation<T, D>,
    opts: &RunOptions,
    progress: &mut (dyn FnMut(&Progress) + Send),
) -> Result<RunReport, RunError> {
    let threads = rayon::current_num_threads();
    let start = Instant::now();
    let every = opts.vtk_every.unwrap_or(f64::INFINITY);
    let checkpoint_every = opts
        .checkpoint
        .as_ref()
        .and_then(|c| c.every)
        .unwrap_or(f64::INFINITY);
    let mut ckpts = Checkpoints::default();
    let mut earlier_wall = 0.0;
    let (mut w, mut plan) = match (&opts.out_dir, &opts.resume) {
        (Some(dir), Some(pos)) => {
            ckpts.written = pos.checkpoints;
            ckpts.resumed_from = Some(sim.time);
            earlier_wall = pos.wall_seconds;
            let plan = Schedule {
                every,
                next_out: pos.next_snapshot,
                gauge_every: pos.gauge_every,
                next_gauge: pos.next_gauge,
                checkpoint_every,
                next_checkpoint: pos.next_checkpoint,
            };
            (Writers::reopen(sim, opts, dir, pos)?, plan)
        }
        (dir, _) => {
            let w = match dir {
                Some(dir) => Writers::create(sim, opts, dir)?,
                None => Writers {
                    snaps: None,
                    gauges: None,
                    profiles: None,
                    excluded: None,
                },
            };
            let gauge_every = opts
                .gauge_every
                .unwrap_or((opts.until - sim.time).max(0.0) / 200.0);
            let plan = Schedule {
                every,
                next_out: sim.time + every,
                gauge_every,
                next_gauge: sim.time + gauge_every,
                checkpoint_every,
                next_checkpoint: sim.time + checkpoint_every,
            };
            (w, plan)
        }
    };
    let wall = |start: &Instant| earlier_wall + start.elapsed().as_secs_f64();
    let particles = sim.particle_count() as f64;
    let steps0 = sim.steps;
    while sim.time < opts.until {
        let stepped = sim.step(opts.until);
        let newly = sim.exclusions.take_new();
        if let Some((x, path)) = w.excluded.as_mut() {
            x.write(&newly).map_err(output_error(path, sim.time))?;
        }
        if let Err(error) = stepped {
            // The state the check failed on becomes the series' last frame: it shows where the
            // run went wrong. A write error here must not hide the health error.
            let last = w.snaps.as_mut().map(|s| s.write(sim));
            let count = w.snaps.as_ref().map_or(0, |s| s.count);
            let mut status = format!("failed: {error}");
            if let Some(Err(e)) = last {
                status.push_str(&format!("; the failed state could not be written: {e}"));
            }
            let mut rep = report(sim, threads, wall(&start), count, status);
            ckpts.fill(&mut rep);
            rep.reference = opts.reference.clone();
            if let Some(dir) = &opts.out_dir {
                let path = dir.join("run.json");
                write_string_atomic(&path, &to_json(&rep))
                    .map_err(output_error(&path, sim.time))?;
            }
            return Err(RunError::Health {
                error,
                report: Box::new(rep),
            });
        }
        if let Some(s) = w.snaps.as_mut()
            && sim.time + 1e-12 >= plan.next_out
        {
            s.write(sim).map_err(output_error(s.dir(), sim.time))?;
            while plan.next_out <= sim.time + 1e-12 {
                plan.next_out += plan.every;
            }
        }
        if let Some((g, path)) = w.gauges.as_mut()
            && sim.time + 1e-12 >= plan.next_gauge
        {
            g.sample(sim).map_err(output_error(path, sim.time))?;
            // Each row's force is the mean since the row before.
            for b in &mut sim.bodies {
                b.loads = LoadRecord::default();
            }
            plan.next_gauge = if plan.gauge_every > 0.0 {
                ((sim.time + 1e-12) / plan.gauge_every)
                    .floor()
                    .mul_add(plan.gauge_every, plan.gauge_every)
            } else {
                sim.time
            };
        }
        if let Some((p, path)) = w.profiles.as_mut() {
            p.due(sim).map_err(output_error(path, sim.time))?;
        }
        let signal = opts.stop.as_ref().map_or(0, |f| f.load(Ordering::Relaxed));
        if (signal != 0 || sim.time + 1e-12 >= plan.next_checkpoint) && sim.time < opts.until {
            while plan.next_checkpoint <= sim.time + 1e-12 {
                plan.next_checkpoint += plan.checkpoint_every;
            }
            checkpoint(sim, opts, &mut w, &plan, &mut ckpts, wall(&start))?;
        }
        if signal != 0 {
            // The step is whole: its outputs are written.
            let status = format!("interrupted by signal {signal} at t = {} s", sim.time);
            let rep = close(sim, &mut w, opts, (threads, wall(&start)), status, &ckpts)?;
            return Err(RunError::Interrupted {
                signal,
                time: sim.time,
                report: Box::new(rep),
            });
        }
        let elapsed = start.elapsed().as_secs_f64();
        progress(&Progress {
            time: sim.time,
            until: opts.until,
            steps: sim.steps,
            elapsed,
            particle_steps_per_second: if elapsed > 0.0 {
                particles * (sim.steps - steps0) as f64 / elapsed
            } else {
                0.0
            },
            excluded: sim.exclusions.total(),
            excluded_fraction: sim.exclusions.fraction(),
        });
    }
    close(
        sim,
        &mut w,
        opts,
        (threads, wall(&start)),
        "completed".into(),
        &ckpts,
    )
}

impl Checkpoints {
    /// The report's account of the checkpoints.
    fn fill(&self, rep: &mut RunReport) {
        rep.checkpoints = CheckpointReport {
            written: self.written,
            last_bytes: self.last_bytes,
            seconds: self.seconds,
            resumed_from: self.resumed_from,
        };
    }
}

/// Writes a checkpoint of the state after a step whose outputs are all written (nothing
/// without an output folder or checkpoint settings).
fn checkpoint<T: Real, const D: usize>(
    sim: &Simulation<T, D>,
    opts: &RunOptions,
    w: &mut Writers,
    plan: &Schedule,
    ckpts: &mut Checkpoints,
    wall_seconds: f64,
) -> Result<(), RunError> {
    let (Some(dir), Some(c)) = (&opts.out_dir, &opts.checkpoint) else {
        return Ok(());
    };
    let t0 = Instant::now();
    let bytes = |x: Option<std::io::Result<u64>>, file: &str| {
        x.transpose()
            .map_err(output_error(&dir.join(file), sim.time))
    };
    let profiles = w
        .profiles
        .as_mut()
        .map(|(p, _)| p.position())
        .transpose()
        .map_err(output_error(&dir.join("profiles.csv"), sim.time))?;
    let position = RunPosition {
        until: opts.until,
        gauge_every: plan.gauge_every,
        next_gauge: plan.next_gauge,
        next_snapshot: plan.next_out,
        next_checkpoint: plan.next_checkpoint,
        snapshot_times: w.snaps.as_ref().map(|s| s.times()).unwrap_or_default(),
        gauges_bytes: bytes(w.gauges.as_mut().map(|(g, _)| g.bytes()), "gauges.csv")?,
        profiles_bytes: profiles.map(|p| p.0),
        profiles_written: profiles.map_or(0, |p| p.1),
        excluded_bytes: bytes(w.excluded.as_mut().map(|(x, _)| x.bytes()), "excluded.csv")?,
        wall_seconds,
        checkpoints: ckpts.written + 1,
    };
    let size = checkpoint::write(dir, sim, c.fingerprint, &c.job, &position)
        .map_err(output_error(&dir.join(checkpoint::FILE), sim.time))?;
    ckpts.written += 1;
    ckpts.last_bytes = size;
    ckpts.seconds += t0.elapsed().as_secs_f64();
    Ok(())
}

/// Ends a run that stopped at a step boundary (completed or interrupted): the last state's
/// snapshot when it has none yet, and the report with `status`, also as run.json.
fn close<T: Real, const D: usize>(
    sim: &Simulation<T, D>,
    w: &mut Writers,
    opts: &RunOptions,
    (threads, wall): (usize, f64),
    status: String,
    ckpts: &Checkpoints,
) -> Result<RunReport, RunError> {
    let mut count = 0;
    if let Some(s) = w.snaps.as_mut() {
        if s.last_time().is_none_or(|t| t < sim.time) {
            s.write(sim).map_err(output_error(s.dir(), sim.time))?;
        }
        count = s.count;
    }
    let mut rep = report(sim, threads, wall, count, status);
    ckpts.fill(&mut rep);
    rep.reference = opts.reference.clone();
    if let Some(dir) = &opts.out_dir {
        let path = dir.join("run.json");
        write_string_atomic(&path, &to_json(&rep)).map_err(output_error(&path, sim.time))?;
    }
    Ok(rep)
}
