//! Runs a simulation to its end time on a thread pool of its own and schedules its outputs:
//! VTK snapshots and their `.pvd` collections, gauges.csv, profiles.csv, excluded.csv and
//! `run.json` (each written by its own module under `io`), and progress through a callback.

use crate::health::HealthError;
use crate::io::atomic::write_string_atomic;
use crate::io::excluded_csv::ExcludedWriter;
use crate::io::gauges_csv::GaugeWriter;
use crate::io::profiles_csv::ProfileWriter;
use crate::io::run_json::{RunReport, report, to_json};
use crate::io::snapshots::{Snapshots, write_wall_snapshot};
use crate::real::Real;
use crate::scene::{Gauge, Profile, Scene};
use crate::sim::Simulation;
use std::path::PathBuf;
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

fn run_in_pool<T: Real, const D: usize>(
    sim: &mut Simulation<T, D>,
    opts: &RunOptions,
    progress: &mut (dyn FnMut(&Progress) + Send),
) -> Result<RunReport, RunError> {
    let threads = rayon::current_num_threads();
    let start = Instant::now();
    let stem = file_stem(&sim.name);
    let mut snaps = match &opts.out_dir {
        Some(dir) => {
            std::fs::create_dir_all(dir).map_err(output_error(dir, sim.time))?;
            let walls = dir.join(format!("{stem}_walls.vtu"));
            write_wall_snapshot(sim, &walls).map_err(output_error(&walls, sim.time))?;
            let mut s = Snapshots::new(dir, &stem, !sim.bodies.is_empty());
            s.write(sim).map_err(output_error(dir, sim.time))?;
            Some(s)
        }
        None => None,
    };
    let mut gauges = match &opts.out_dir {
        Some(dir) if !opts.gauges.is_empty() => {
            let names: Vec<String> = sim.bodies.iter().map(|b| b.name.clone()).collect();
            let path = dir.join("gauges.csv");
            Some((
                GaugeWriter::create(&path, &opts.gauges, &names, D)
                    .map_err(output_error(&path, sim.time))?,
                path,
            ))
        }
        _ => None,
    };
    let mut profiles = match &opts.out_dir {
        Some(dir) if !opts.profiles.is_empty() => {
            let path = dir.join("profiles.csv");
            Some((
                ProfileWriter::create(&path, &opts.profiles, &sim.params.material_names)
                    .map_err(output_error(&path, sim.time))?,
                path,
            ))
        }
        _ => None,
    };
    let mut excluded = match &opts.out_dir {
        Some(dir) => {
            let path = dir.join("excluded.csv");
            Some((
                ExcludedWriter::create(&path, &sim.params.material_names, D)
                    .map_err(output_error(&path, sim.time))?,
                path,
            ))
        }
        None => None,
    };
    if let Some((g, path)) = gauges.as_mut() {
        g.sample(sim).map_err(output_error(path, sim.time))?;
    }
    if let Some((p, path)) = profiles.as_mut() {
        p.due(sim).map_err(output_error(path, sim.time))?;
    }
    let gauge_every = opts
        .gauge_every
        .unwrap_or((opts.until - sim.time).max(0.0) / 200.0);
    let mut next_gauge = sim.time + gauge_every;
    let every = opts.vtk_every.unwrap_or(f64::INFINITY);
    let mut next_out = sim.time + every;
    let particles = sim.particle_count() as f64;
    let steps0 = sim.steps;
    while sim.time < opts.until {
        let stepped = sim.step(opts.until);
        let newly = sim.exclusions.take_new();
        if let Some((w, path)) = excluded.as_mut() {
            w.write(&newly).map_err(output_error(path, sim.time))?;
        }
        if let Err(error) = stepped {
            // The state the check failed on becomes the series' last frame: it shows where the
            // run went wrong. A write error here must not hide the health error.
            let last = snaps.as_mut().map(|s| s.write(sim));
            let wall = start.elapsed().as_secs_f64();
            let count = snaps.as_ref().map_or(0, |s| s.count);
            let mut status = format!("failed: {error}");
            if let Some(Err(e)) = last {
                status.push_str(&format!("; the failed state could not be written: {e}"));
            }
            let rep = report(sim, threads, wall, count, status);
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
        if let Some(s) = snaps.as_mut()
            && sim.time + 1e-12 >= next_out
        {
            s.write(sim).map_err(output_error(s.dir(), sim.time))?;
            while next_out <= sim.time + 1e-12 {
                next_out += every;
            }
        }
        if let Some((g, path)) = gauges.as_mut()
            && sim.time + 1e-12 >= next_gauge
        {
            g.sample(sim).map_err(output_error(path, sim.time))?;
            next_gauge = if gauge_every > 0.0 {
                ((sim.time + 1e-12) / gauge_every)
                    .floor()
                    .mul_add(gauge_every, gauge_every)
            } else {
                sim.time
            };
        }
        if let Some((p, path)) = profiles.as_mut() {
            p.due(sim).map_err(output_error(path, sim.time))?;
        }
        let signal = opts.stop.as_ref().map_or(0, |f| f.load(Ordering::Relaxed));
        if signal != 0 {
            // The step is whole: its outputs are written.
            let status = format!("interrupted by signal {signal} at t = {} s", sim.time);
            let rep = close(sim, snaps.as_mut(), opts, (threads, start), status)?;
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
        snaps.as_mut(),
        opts,
        (threads, start),
        "completed".into(),
    )
}

/// Ends a run that stopped at a step boundary (completed or interrupted): the last state's
/// snapshot when it has none yet, and the report with `status`, also as run.json.
fn close<T: Real, const D: usize>(
    sim: &Simulation<T, D>,
    snaps: Option<&mut Snapshots>,
    opts: &RunOptions,
    (threads, start): (usize, Instant),
    status: String,
) -> Result<RunReport, RunError> {
    let mut count = 0;
    if let Some(s) = snaps {
        if s.last_time().is_none_or(|t| t < sim.time) {
            s.write(sim).map_err(output_error(s.dir(), sim.time))?;
        }
        count = s.count;
    }
    let rep = report(sim, threads, start.elapsed().as_secs_f64(), count, status);
    if let Some(dir) = &opts.out_dir {
        let path = dir.join("run.json");
        write_string_atomic(&path, &to_json(&rep)).map_err(output_error(&path, sim.time))?;
    }
    Ok(rep)
}
