//! The `slidewave` command line. Dispatches once, at the top, to one of the four
//! monomorphised solvers (f32 | f64) x (2D | 3D); everything below is generic.

mod bench;
mod compare;
mod convergence;
mod examples;
mod output_dir;
mod plot;
mod progress;
mod record;
mod resume;
mod scenario_cmd;
mod solve;
mod stop;
mod study;

use clap::{Args, Parser, Subcommand, ValueEnum};
use std::num::NonZeroUsize;
use std::path::PathBuf;
use std::process::ExitCode;

/// Floating-point precision of the solver.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Precision {
    /// Single precision: less memory; run the scenario in both precisions and compare their
    /// gauges to see what it costs in accuracy.
    F32,
    /// Double precision (default).
    F64,
    /// Mixed: f32 sums over pairs with the positions kept in f64 (each step's displacement,
    /// computed in f32, added to an f64 position), so that small steps are not lost to the
    /// rounding of large coordinates.
    Mixed,
}

impl Precision {
    /// The name on the command line and in the study's rows.
    pub fn name(self) -> &'static str {
        match self {
            Precision::F32 => "f32",
            Precision::F64 => "f64",
            Precision::Mixed => "mixed",
        }
    }

    /// The precision of `name` ("f32", "f64" or "mixed").
    pub fn from_name(name: &str) -> Option<Precision> {
        [Precision::F32, Precision::F64, Precision::Mixed]
            .into_iter()
            .find(|p| p.name() == name)
    }
}

#[derive(Parser, Debug)]
#[command(
    name = "slidewave",
    version,
    about = "Weakly-compressible SPH for submarine landslides and the waves they raise",
    after_help = "Examples:\n  slidewave check scenarios/dam-break-2d.sw\n  slidewave run scenarios/dam-break-2d.sw --out out/dam-break\n  slidewave run scenarios/dam-break-2d.sw --out out/dam-break --overwrite --checkpoint-every 0.1\n  slidewave resume out/dam-break\n  slidewave compare out/dam-break out/dam-break-f32\n  slidewave run scenarios/site-transect-2d.sw --precision f32 --spacing 0.02\n  slidewave example hydrostatic-2d --until 1.0\n  slidewave bench --spacings 0.02,0.01 --threads 1,2\n  slidewave study viscosity scenarios/rzadkiewicz-1997-sand.sw --spacing 0.04 --max-viscosity 1e5\n  slidewave study convergence scenarios/dam-break-2d.sw --spacings 0.08,0.04,0.02 --until 0.5\n\nExit codes: 0 ok, 1 the run failed, 2 bad input, 130/143 stopped by SIGINT/SIGTERM (last snapshot, a checkpoint and run.json written; `slidewave resume` continues)."
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

/// `--precision`, shared by the commands that build a solver.
#[derive(Args, Clone, Copy, Debug)]
struct PrecisionArg {
    /// Solver precision (default: the scenario's, else f64).
    #[arg(long, value_enum)]
    precision: Option<Precision>,
}

/// `--threads`, shared by the commands that run one simulation at a time.
#[derive(Args, Clone, Copy, Debug)]
struct ThreadsArg {
    /// Worker threads (default: all cores; results are identical for any count).
    #[arg(long)]
    threads: Option<NonZeroUsize>,
}

impl ThreadsArg {
    /// The thread count, refused above `MAX_THREADS_PER_CORE` times the machine's cores.
    fn get(self) -> Result<usize, ExitCode> {
        match self.threads {
            None => Ok(default_threads()),
            Some(n) => checked_threads(n.get()),
        }
    }
}

/// Most worker threads per core of the machine: more only add switching.
const MAX_THREADS_PER_CORE: usize = 4;

/// `n` threads, or exit code 2 with the limit when it is above `MAX_THREADS_PER_CORE`
/// times the cores.
fn checked_threads(n: usize) -> Result<usize, ExitCode> {
    let limit = MAX_THREADS_PER_CORE * default_threads();
    if n > limit {
        eprintln!(
            "error: --threads {n} is more than {MAX_THREADS_PER_CORE} per core of this machine ({} cores); give at most {limit}",
            default_threads()
        );
        return Err(ExitCode::from(2));
    }
    Ok(n)
}

/// `--spacing`, shared by every command that reads a scenario or builds a case.
#[derive(Args, Clone, Copy, Debug)]
struct SpacingArg {
    /// Particle spacing in m (replaces the scenario's or the case's).
    #[arg(long, allow_negative_numbers = true)]
    spacing: Option<f64>,
}

/// `--until`, shared by the commands that run a whole scene.
#[derive(Args, Clone, Copy, Debug)]
struct UntilArg {
    /// End time in s (replaces the duration).
    #[arg(long, allow_negative_numbers = true)]
    until: Option<f64>,
}

impl UntilArg {
    /// The end time, refused unless a positive number of seconds.
    fn get(self) -> Result<Option<f64>, ExitCode> {
        match self.until {
            Some(t) if !(t.is_finite() && t > 0.0) => {
                eprintln!("error: --until must be a positive number of seconds");
                Err(ExitCode::from(2))
            }
            t => Ok(t),
        }
    }
}

/// `--out` and `--quiet`, shared by the commands that write a run's output.
#[derive(Args, Clone, Debug)]
struct OutputArgs {
    /// Output directory (created if missing).
    #[arg(long, default_value = "out")]
    out: PathBuf,
    /// No progress display.
    #[arg(long)]
    quiet: bool,
    /// Use an output folder that holds files: the files an earlier run wrote there (run.json,
    /// CSVs, .vtu, .pvd, the scenario copy) are removed first; other files stay.
    #[arg(long)]
    overwrite: bool,
    /// Draw the run's pictures into OUT/plots at the end (as `slidewave plot OUT`).
    #[arg(long)]
    plot: bool,
}

/// The flags of a command that runs one scene with output: `run` and `example`.
#[derive(Args, Clone, Debug)]
struct RunArgs {
    #[command(flatten)]
    output: OutputArgs,
    #[command(flatten)]
    precision: PrecisionArg,
    #[command(flatten)]
    threads: ThreadsArg,
    #[command(flatten)]
    spacing: SpacingArg,
    #[command(flatten)]
    until: UntilArg,
}

/// The grid of runs of a command that compares several: `--spacings`, `--precisions`,
/// `--threads` as comma-separated lists.
#[derive(Args, Clone, Debug)]
struct GridArgs {
    /// Particle spacings in m.
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "0.02,0.01",
        allow_negative_numbers = true
    )]
    spacings: Vec<f64>,
    /// Precisions.
    #[arg(long, value_enum, value_delimiter = ',', default_value = "f32,f64")]
    precisions: Vec<Precision>,
    /// Thread counts.
    #[arg(long, value_delimiter = ',', default_value = "1,2")]
    threads: Vec<NonZeroUsize>,
}

impl GridArgs {
    /// The grid, refused unless every spacing is a positive number of metres.
    fn get(&self) -> Result<bench::Grid, ExitCode> {
        if self
            .spacings
            .iter()
            .any(|dp| !(dp.is_finite() && *dp > 0.0))
        {
            eprintln!("error: --spacings must be positive numbers of metres");
            return Err(ExitCode::from(2));
        }
        let threads = self
            .threads
            .iter()
            .map(|t| checked_threads(t.get()))
            .collect::<Result<Vec<_>, _>>()?;
        Ok(bench::Grid {
            dimension: 2,
            spacings: self.spacings.clone(),
            precisions: self.precisions.clone(),
            threads,
        })
    }
}

/// `--max-particles`, shared by `run` and `check`.
#[derive(Args, Clone, Copy, Debug)]
struct LimitArg {
    /// Refuse scenes estimated above this many particles.
    #[arg(long, default_value_t = 20_000_000)]
    max_particles: u64,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Run a scenario file: writes run.json, the .pvd and .vtu snapshots, gauges.csv,
    /// profiles.csv and a copy of the scenario to --out.
    Run {
        /// Scenario file (.sw).
        file: PathBuf,
        #[command(flatten)]
        run: RunArgs,
        #[command(flatten)]
        limit: LimitArg,
        /// Write a checkpoint every so many seconds of simulated time (replaces the
        /// scenario's `output checkpoint every`); `slidewave resume` continues from it. A
        /// run stopped by SIGINT or SIGTERM writes one in any case.
        #[arg(long, allow_negative_numbers = true)]
        checkpoint_every: Option<f64>,
    },
    /// Continue a run from the newest good checkpoint in its output folder, appending to its
    /// .pvd, gauges.csv, profiles.csv and excluded.csv; it ends as the uninterrupted run would
    /// have, bit for bit. The scenario must be unchanged.
    Resume {
        /// The run's output folder.
        dir: PathBuf,
        #[command(flatten)]
        threads: ThreadsArg,
        /// No progress display.
        #[arg(long)]
        quiet: bool,
    },
    /// Parse and check a scenario and print its summary (particles per material, model plan,
    /// estimated dt and memory). Nothing is run.
    Check {
        /// Scenario file (.sw).
        file: PathBuf,
        #[command(flatten)]
        precision: PrecisionArg,
        #[command(flatten)]
        spacing: SpacingArg,
        #[command(flatten)]
        limit: LimitArg,
    },
    /// Run one of the bundled cases and write VTK, .pvd and run.json to --out.
    Example {
        /// Which case.
        name: examples::Example,
        #[command(flatten)]
        run: RunArgs,
    },
    /// Benchmark: the standard 2D dam break (1 m x 2 m column, 4 m x 3 m tank) at several spacings,
    /// precisions and thread counts; prints particle-steps per second, simulated seconds per
    /// wall second and the front at 0.2 s, and with --baseline or --baseline-binary the
    /// ratios against an earlier bench or build.
    Bench {
        #[command(flatten)]
        grid: GridArgs,
        /// 2: the standard 2D dam break; 3: the 3D dam break (0.4 x 0.4 x 0.8 m column in a
        /// 1.6 x 0.4 x 1.0 m tank; about 100,000 particles at --spacings 0.015).
        #[arg(long, default_value_t = 2, value_parser = clap::value_parser!(u8).range(2..=3))]
        dimension: u8,
        #[command(flatten)]
        until: UntilArg,
        /// Also write the table as CSV to this file.
        #[arg(long)]
        csv: Option<PathBuf>,
        /// Also write the table as JSON to this file (what --baseline reads).
        #[arg(long)]
        json: Option<PathBuf>,
        /// Run every row this many times, round by round, and report the median.
        #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u32).range(1..=100))]
        rounds: u32,
        /// Print the ratios against a stored bench (its --json or --csv).
        #[arg(long, conflicts_with = "baseline_binary")]
        baseline: Option<PathBuf>,
        /// Print the ratios against another build of slidewave, whose bench runs each row
        /// right before this build does, so that both see the same machine.
        #[arg(long)]
        baseline_binary: Option<PathBuf>,
        /// No progress display (the table is printed all the same).
        #[arg(long)]
        quiet: bool,
    },
    /// Compare two output folders of the same scenario (f32 against f64, two spacings, two
    /// versions): per gauge and profile the largest and RMS difference, the NRMSE (RMS over
    /// A's range, or over the resolution when that is larger), Pearson's r and the lag of best
    /// correlation; velocity, pressure and free surface on the last common snapshot (matched
    /// by particle id, else on a grid of cells two spacings wide); a verdict. Writes
    /// compare.json and compare.png. Exit 0 within the thresholds, 1 not, 2 bad input.
    Compare {
        /// The reference run's output folder.
        a: PathBuf,
        /// The other run's output folder.
        b: PathBuf,
        /// Folder for compare.json (default: B).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Largest NRMSE of a gauge or profile.
        #[arg(long, default_value_t = 0.05)]
        max_nrmse: f64,
        /// Smallest Pearson's r of a gauge that varies.
        #[arg(long, default_value_t = 0.9)]
        min_pearson: f64,
        /// Largest NRMSE of velocity, pressure and free surface on the last common snapshot.
        #[arg(long, default_value_t = 0.1)]
        max_field_nrmse: f64,
    },
    /// PNG pictures of a run into DIR/plots: gauges.png (gauges against time), tracks.png
    /// (rigid bodies' displacement, velocity, path and the fluid's force), profiles.png
    /// (surface profiles at their times) and snapshot_<t>s.png (particles coloured by
    /// material or speed).
    Plot {
        /// The run's output folder.
        dir: PathBuf,
        /// Snapshot times in s (the nearest snapshot each; default: first, middle, last).
        #[arg(long, value_delimiter = ',')]
        at: Vec<f64>,
        /// What the snapshots are coloured by.
        #[arg(long, value_enum, default_value = "material")]
        colour: plot::Colour,
        /// Width of each picture in pixels.
        #[arg(long, default_value_t = 1000, value_parser = clap::value_parser!(u32).range(300..=8000))]
        width: u32,
    },
    /// Studies: `viscosity` (explicit against implicit viscosity) and `convergence` (speed
    /// against error over spacings and precisions).
    Study {
        #[command(subcommand)]
        what: StudyKind,
    },
}

/// The studies `slidewave study` runs.
#[derive(Subcommand, Debug)]
enum StudyKind {
    /// Runs a scenario with explicit and with implicit viscosity at the same eta_max and
    /// prints run time, steps, slide front and largest wave at --at times.
    Viscosity {
        /// Scenario file (.sw).
        file: PathBuf,
        /// Times (s) at which to measure, increasing; the last is the end.
        #[arg(long, value_delimiter = ',', default_value = "0.4,0.8")]
        at: Vec<f64>,
        /// Set every Bingham material's max_viscosity (Pa s) for both runs.
        #[arg(long)]
        max_viscosity: Option<f64>,
        #[command(flatten)]
        spacing: SpacingArg,
        #[command(flatten)]
        precision: PrecisionArg,
        #[command(flatten)]
        threads: ThreadsArg,
        /// Which solvers to run (the ratios need both).
        #[arg(
            long,
            value_enum,
            value_delimiter = ',',
            default_value = "implicit,explicit"
        )]
        solvers: Vec<SolverKind>,
    },
    /// Runs the scenario at each spacing and precision (each run its own `slidewave run`
    /// into OUT/runs) and writes study.csv, study.json and study.png: per run the wall time,
    /// particle-steps, particle-steps/s, peak memory and the error at the gauges against the
    /// finest f64 run (mean NRMSE, Pearson, crest, trough and arrival error), the observed
    /// order of convergence, and the chart of error against wall time.
    Convergence {
        /// Scenario file (.sw); it needs gauges.
        file: PathBuf,
        /// Spacings in m (default: four, two and one times the file's).
        #[arg(long, value_delimiter = ',', allow_negative_numbers = true)]
        spacings: Vec<f64>,
        /// Precisions.
        #[arg(long, value_enum, value_delimiter = ',', default_value = "f32,f64")]
        precisions: Vec<Precision>,
        #[command(flatten)]
        threads: ThreadsArg,
        #[command(flatten)]
        until: UntilArg,
        /// Output folder.
        #[arg(long, default_value = "study")]
        out: PathBuf,
    },
}

/// Time integration of the viscous term, for `study viscosity`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum SolverKind {
    /// Backward Euler with a CG solve.
    Implicit,
    /// In the momentum sum, under the viscous dt limit.
    Explicit,
}

/// `--plot`: the pictures of a run that completed (`code` 0), else `code` unchanged.
fn plot_after(output: &OutputArgs, code: ExitCode) -> ExitCode {
    if !output.plot || code != ExitCode::SUCCESS {
        return code;
    }
    plot::command(&output.out, &plot::Options::default())
}

fn default_threads() -> usize {
    std::thread::available_parallelism()
        .map(|n| n.get())
        .unwrap_or(1)
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match cli.command {
        Command::Run {
            file,
            run,
            limit,
            checkpoint_every,
        } => {
            let (until, threads) = match (run.until.get(), run.threads.get()) {
                (Ok(t), Ok(n)) => (t, n),
                (Err(code), _) | (_, Err(code)) => return code,
            };
            if let Some(t) = checkpoint_every
                && !(t.is_finite() && t > 0.0)
            {
                eprintln!("error: --checkpoint-every must be a positive number of seconds");
                return ExitCode::from(2);
            }
            let inputs = scenario_cmd::Inputs {
                file,
                spacing: run.spacing.spacing,
                max_particles: limit.max_particles,
            };
            let code = scenario_cmd::run(
                &inputs,
                (&run.output.out, run.output.overwrite),
                run.precision.precision,
                threads,
                (until, checkpoint_every),
                run.output.quiet,
            );
            plot_after(&run.output, code)
        }
        Command::Resume {
            dir,
            threads,
            quiet,
        } => {
            let threads = match threads.threads.map(|n| checked_threads(n.get())) {
                Some(Err(code)) => return code,
                Some(Ok(n)) => Some(n),
                None => None,
            };
            resume::resume(&dir, threads, quiet)
        }
        Command::Check {
            file,
            precision,
            spacing,
            limit,
        } => {
            let inputs = scenario_cmd::Inputs {
                file,
                spacing: spacing.spacing,
                max_particles: limit.max_particles,
            };
            scenario_cmd::check(&inputs, precision.precision)
        }
        Command::Example { name, run } => {
            let (until, threads) = match (run.until.get(), run.threads.get()) {
                (Ok(t), Ok(n)) => (t, n),
                (Err(code), _) | (_, Err(code)) => return code,
            };
            if let Err(code) = output_dir::prepare(&run.output.out, run.output.overwrite) {
                return code;
            }
            let code = examples::run(
                name,
                &run.output.out,
                run.precision.precision.unwrap_or(Precision::F64),
                threads,
                run.spacing.spacing,
                until,
                run.output.quiet,
            );
            plot_after(&run.output, code)
        }
        Command::Bench {
            grid,
            dimension,
            until,
            csv,
            json,
            rounds,
            baseline,
            baseline_binary,
            quiet,
        } => {
            let (mut grid, until) = match (grid.get(), until.get()) {
                (Ok(g), Ok(t)) => (g, t),
                (Err(code), _) | (_, Err(code)) => return code,
            };
            grid.dimension = dimension as usize;
            let settings = bench::Settings {
                until,
                rounds: rounds as usize,
                csv: csv.as_deref(),
                json: json.as_deref(),
                baseline: baseline.as_deref(),
                baseline_binary: baseline_binary.as_deref(),
                quiet,
            };
            bench::run(&grid, &settings)
        }
        Command::Plot {
            dir,
            at,
            colour,
            width,
        } => plot::command(&dir, &plot::Options { at, colour, width }),
        Command::Compare {
            a,
            b,
            out,
            max_nrmse,
            min_pearson,
            max_field_nrmse,
        } => {
            if ![max_nrmse, min_pearson, max_field_nrmse]
                .iter()
                .all(|x| x.is_finite() && *x >= 0.0)
            {
                eprintln!("error: the thresholds must be numbers of at least 0");
                return ExitCode::from(2);
            }
            let th = compare::Thresholds {
                series_nrmse: max_nrmse,
                pearson: min_pearson,
                field_nrmse: max_field_nrmse,
            };
            compare::compare(&a, &b, out.as_deref(), th)
        }
        Command::Study {
            what:
                StudyKind::Convergence {
                    file,
                    spacings,
                    precisions,
                    threads,
                    until,
                    out,
                },
        } => {
            if spacings.iter().any(|dp| !(dp.is_finite() && *dp > 0.0)) {
                eprintln!("error: --spacings must be positive numbers of metres");
                return ExitCode::from(2);
            }
            let (until, threads) = match (until.get(), threads.get()) {
                (Ok(t), Ok(n)) => (t, n),
                (Err(code), _) | (_, Err(code)) => return code,
            };
            let inputs = scenario_cmd::Inputs {
                file: file.clone(),
                spacing: None,
                max_particles: slidewave_core::scene::Numerics::default().max_particles,
            };
            let (scenario, _) = match scenario_cmd::load(&inputs) {
                Ok(s) => s,
                Err(code) => return code,
            };
            if scenario.scene.output.gauges.is_empty() {
                eprintln!(
                    "error: the study measures each run at the scenario's gauges, and {} has none\n  hint: add one, e.g. `gauge surface at x = 2 m`",
                    file.display()
                );
                return ExitCode::from(2);
            }
            let settings = convergence::Settings {
                file: &file,
                spacings,
                precisions: precisions.iter().map(|p| p.name().to_string()).collect(),
                threads,
                until,
                out: &out,
            };
            convergence::study(&settings, &scenario.scene)
        }
        Command::Study {
            what:
                StudyKind::Viscosity {
                    file,
                    at,
                    max_viscosity,
                    spacing,
                    precision,
                    threads,
                    solvers,
                },
        } => {
            let inputs = scenario_cmd::Inputs {
                file,
                spacing: spacing.spacing,
                max_particles: slidewave_core::scene::Numerics::default().max_particles,
            };
            let (scenario, _) = match scenario_cmd::load(&inputs) {
                Ok(s) => s,
                Err(code) => return code,
            };
            let precision = scenario_cmd::precision_of(precision.precision, &scenario);
            let mut scene = scenario.scene;
            if let Some(eta) = max_viscosity {
                if !(eta.is_finite() && eta > 0.0) {
                    eprintln!("error: --max-viscosity must be a positive number of Pa s");
                    return ExitCode::from(2);
                }
                for f in scene.fluids.iter_mut() {
                    if let Some(b) = f.bingham.as_mut() {
                        b.max_viscosity = eta.max(f.viscosity);
                    }
                }
            }
            match threads.get() {
                Ok(n) => study::viscosity(&scene, precision, &at, n, &solvers),
                Err(code) => code,
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::Cli;
    use clap::CommandFactory;

    /// clap's own consistency checks over every command and flag.
    #[test]
    fn the_command_line_is_consistent() {
        Cli::command().debug_assert();
    }
}
