//! `slidewave run FILE` and `slidewave check FILE`.

use crate::Precision;
use crate::progress::Reporter;
use crate::solve::{TypedJob, report_outcome, solve, with_types};
use slidewave_core::runner::RunOptions;
use slidewave_core::scene::WallHeight;
use slidewave_core::{Real, Scene, build};
use slidewave_dsl::{CompileOptions, Scenario, compile};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// Options shared by run and check.
pub struct Inputs {
    /// Scenario file.
    pub file: PathBuf,
    /// Spacing override (m).
    pub spacing: Option<f64>,
    /// Particle limit.
    pub max_particles: u64,
}

/// Reads and compiles a scenario; on error prints the located report and returns exit code 2.
pub fn load(inputs: &Inputs) -> Result<(Scenario, String), ExitCode> {
    let name = inputs.file.display().to_string();
    let bytes = match std::fs::read(&inputs.file) {
        Ok(b) => b,
        Err(e) => {
            eprintln!("error: cannot read {name}: {e}");
            return Err(ExitCode::from(2));
        }
    };
    let src = match String::from_utf8(bytes) {
        Ok(s) => s,
        Err(e) => {
            let valid = e.utf8_error().valid_up_to();
            let text = String::from_utf8_lossy(e.as_bytes()).to_string();
            let err = slidewave_dsl::ScenarioError::at(
                &text,
                valid..valid + 1,
                "the file is not valid UTF-8 text",
                Some("save the scenario as UTF-8".into()),
            );
            eprintln!(
                "{}",
                err.render(&name, &text, std::io::stderr().is_terminal())
            );
            return Err(ExitCode::from(2));
        }
    };
    let opts = CompileOptions {
        base_dir: inputs
            .file
            .parent()
            .map(Path::to_path_buf)
            .unwrap_or_else(|| PathBuf::from(".")),
        spacing: inputs.spacing,
        max_particles: inputs.max_particles,
        // Published records are not shipped: a `reference` file not beside the scenario is
        // looked for in the folder the user keeps them in.
        data_dir: std::env::var_os("SLIDEWAVE_DATA")
            .filter(|v| !v.is_empty())
            .map(PathBuf::from),
    };
    match compile(&src, &opts) {
        Ok(s) => Ok((s, src)),
        Err(e) => {
            eprintln!(
                "{}",
                e.render(
                    &name,
                    &src,
                    std::io::stderr().is_terminal() && std::env::var_os("NO_COLOR").is_none()
                )
            );
            Err(ExitCode::from(2))
        }
    }
}

/// The precision flag if given, else the scenario's `precision`, else f64.
pub fn precision_of(flag: Option<Precision>, scenario: &Scenario) -> Precision {
    flag.unwrap_or_else(|| {
        scenario
            .precision
            .as_deref()
            .and_then(Precision::from_name)
            .unwrap_or(Precision::F64)
    })
}

/// `slidewave run`; `checkpoint_every`: `--checkpoint-every` (s of simulated time).
pub fn run(
    inputs: &Inputs,
    (out, overwrite): (&Path, bool),
    precision: Option<Precision>,
    threads: usize,
    (until, checkpoint_every): (Option<f64>, Option<f64>),
    quiet: bool,
) -> ExitCode {
    let (scenario, src) = match load(inputs) {
        Ok(s) => s,
        Err(code) => return code,
    };
    let mut scene = scenario.scene.clone();
    if let Some(t) = until {
        scene.duration = t;
    }
    // Only a scenario that compiled may clear an earlier run's output.
    if let Err(code) = crate::output_dir::prepare(out, overwrite) {
        return code;
    }
    let copy = out.join(
        inputs
            .file
            .file_name()
            .map(PathBuf::from)
            .unwrap_or_else(|| PathBuf::from("scenario.sw")),
    );
    if let Err(e) = slidewave_core::io::atomic::write_string_atomic(&copy, &src) {
        eprintln!("error: cannot write {}: {e}", copy.display());
        return ExitCode::from(1);
    }
    let precision = precision_of(precision, &scenario);
    // `resume` finds the scenario again by this path, from any working folder.
    let absolute = std::fs::canonicalize(&inputs.file).unwrap_or_else(|_| inputs.file.clone());
    let job = crate::resume::Job {
        scenario: absolute,
        spacing: inputs.spacing,
        max_particles: inputs.max_particles,
        precision: precision.name().into(),
        until,
        threads,
        checkpoint_every,
    };
    let opts = RunOptions {
        stop: crate::stop::on_signals(),
        checkpoint: Some(job.checkpointing(&scene)),
        ..RunOptions::for_scene(&scene, Some(out.to_path_buf()), threads)
    };
    let mut on_build = |s: &str| {
        if !quiet {
            eprintln!("{s}");
        }
    };
    let mut reporter = Reporter::new(quiet, 10.0);
    let result = solve(&scene, (precision, None), &opts, &mut on_build, &mut |p| {
        reporter.update(p)
    });
    reporter.finish();
    report_outcome(result, out)
}

/// `check`'s summary of one scene, as a [`TypedJob`].
struct Summary<'a>(&'a Scene);

impl TypedJob for Summary<'_> {
    type Output = Result<String, String>;
    fn run<T: Real, const D: usize>(self) -> Self::Output {
        summary::<T, D>(self.0)
    }
}

fn summary<T: Real, const D: usize>(scene: &Scene) -> Result<String, String> {
    let sim = build::<T, D>(scene).map_err(|e| e.to_string())?;
    let mut counts = vec![0usize; scene.fluids.len()];
    for &m in &sim.fluid.material {
        counts[m as usize] += 1;
    }
    let size = std::mem::size_of::<T>();
    // Per fluid particle (`particles::FluidParticles`): five vectors (position, velocity,
    // acceleration, shift, shift velocity), eight reals (density, pressure, mass, volume,
    // viscosity, shear rate, density rate, the shift's density change) and eight bytes
    // (material, id, two surface flags).
    let bytes = sim.fluid.len() * ((5 * D + 8) * size + 8)
        + sim.walls.len() * ((3 * D + 4) * size)
        + 16 * sim.fluid.len()
        + sim.pair_list_bytes();
    let (dt, limit) = sim.next_dt;
    let mut s = format!(
        "scenario {}: {}D, {} solver, spacing {} m, h = {:.4} m ({} x spacing), duration {} s\n",
        scene.name,
        D,
        T::NAME,
        scene.spacing,
        sim.params.resolution.h(),
        scene.numerics.h_over_dp,
        scene.duration
    );
    s += &format!(
        "domain {:?} to {:?} m\nparticles:\n",
        scene.domain.min, scene.domain.max
    );
    for (f, n) in scene.fluids.iter().zip(&counts) {
        let law = match &f.bingham {
            Some(
                b @ slidewave_core::scene::Bingham {
                    friction: Some(fr), ..
                },
            ) => {
                let pores = match fr.pore_water {
                    Some(w) => format!(
                        "pore water {} kg/m3 hydrostatic below {} m",
                        w.density, w.level
                    ),
                    None => "dry".into(),
                };
                let phi = without_float_noise(fr.angle_deg);
                let mu = match &fr.mu_i {
                    Some(m) => format!(
                        "mu(I) p' (mu from tan({phi} deg) to tan({:.2} deg), I_0 {}, grains {} mm of {} kg/m3)",
                        m.limit_angle_deg,
                        m.i0,
                        without_float_noise(m.grain_diameter * 1e3),
                        m.grain_density
                    ),
                    None => format!("tan({phi} deg) p'"),
                };
                format!(
                    "granular, {} kg/m3, tau_y = {} Pa + {mu}, {pores}, eta {} Pa.s, m {} s, eta_max {} Pa.s",
                    f.density, b.yield_stress, f.viscosity, b.regularisation, b.max_viscosity
                )
            }
            Some(b) => format!(
                "bingham, {} kg/m3, eta {} Pa.s, tau_y {} Pa, m {} s, eta_max {} Pa.s",
                f.density, f.viscosity, b.yield_stress, b.regularisation, b.max_viscosity
            ),
            None => format!("newtonian, {} kg/m3, {} Pa.s", f.density, f.viscosity),
        };
        s += &format!("  {:<12} {:>10}  ({law})\n", f.name, n);
    }
    let body_particles: usize = sim.bodies.iter().map(|b| b.len()).sum();
    for b in &sim.bodies {
        s += &format!(
            "  {:<12} {:>10}  (rigid body{}: mass {:.4} kg{}, volume {:.4e} m{}, centre {:?} m)\n",
            b.name,
            b.len(),
            if b.keel > 0 {
                format!(", {} of them its keel", b.keel)
            } else {
                String::new()
            },
            b.mass,
            if D == 2 { "/m" } else { "" },
            b.volume,
            if D == 2 { "2" } else { "3" },
            (0..D)
                .map(|d| (b.state.centre[d] * 1e4).round() / 1e4)
                .collect::<Vec<_>>()
        );
    }
    s += &format!(
        "  {:<12} {:>10}\n  {:<12} {:>10}\n",
        "walls",
        sim.walls.len() - body_particles,
        "total",
        sim.particle_count()
    );
    let dim = scene.dimension;
    if scene.domain_walls.iter().any(|w| w.axis < dim - 1) {
        let top = scene.domain.max[dim - 1];
        s += &format!(
            "side walls: up to {:.4} m{} (domain top {} m; `set wall_height top` or a height changes it)\n",
            sim.params.side_wall_top,
            if sim.params.side_wall_top < top + scene.resolution().wall_depth() {
                match scene.numerics.wall_height {
                    WallHeight::At(_) => ", as set",
                    _ => {
                        ", as high as the fluid can reach: its top plus its height above its lowest point, plus the wall depth"
                    }
                }
            } else {
                ", the domain top and the wall depth past it"
            },
            top
        );
    }
    s += &format!(
        "sound speed c0 = {:.3} m/s ({} x {:.3} m/s), first dt {:.3e} s ({:?} limit), about {:.0} steps\n",
        sim.params.eos.c0.to_f64(),
        scene.numerics.sound_speed_factor,
        sim.params.max_speed,
        dt,
        limit,
        (scene.duration / dt).ceil()
    );
    let [lo, hi] = scene.numerics.density_band;
    s += &format!(
        "excluded particles: a fluid particle more than a spacing outside the domain or with rho/rho0 outside [{lo}, {hi}] is excluded and listed in excluded.csv; the run stops past {}% of the fluid mass (set max_excluded)\n",
        100.0 * scene.numerics.max_excluded
    );
    s += &format!("memory: about {:.1} MB\n", bytes as f64 / 1e6);
    s += &format!(
        "gauges: {}, profiles: {}\n",
        scene.output.gauges.len(),
        scene.output.profiles.len()
    );
    s += &format!("{}", sim.plan);
    Ok(s)
}

/// A value the language converted through another unit (an angle in degrees, turned into
/// radians and back), printed to 10 significant digits so that `30 deg` reads as 30, not as
/// 29.999999999999996.
fn without_float_noise(v: f64) -> f64 {
    format!("{v:.9e}").parse().unwrap_or(v)
}

/// `slidewave check`.
pub fn check(inputs: &Inputs, precision: Option<Precision>) -> ExitCode {
    let (scenario, _) = match load(inputs) {
        Ok(s) => s,
        Err(code) => return code,
    };
    let p = precision_of(precision, &scenario);
    let s = &scenario.scene;
    let text = with_types(p, s.dimension, Summary(s)).unwrap_or_else(|| {
        Err(format!(
            "a scene has 2 or 3 dimensions, not {}",
            s.dimension
        ))
    });
    match text {
        Ok(t) => {
            println!("{t}");
            for d in &scenario.defaults {
                println!("default: {d}");
            }
            for n in &scenario.notes {
                println!("{n}");
            }
            println!("ok: nothing was run");
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}
