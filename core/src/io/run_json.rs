//! run.json: the report of a run (what ran, how far, how fast, the dt statistics, the model
//! plan, the viscous solver's statistics, the excluded particles and the status), written
//! atomically at the end of a run and when it stops on a fault.

use crate::exclusion::ExclusionReport;
use crate::phase_times::PhaseReport;
use crate::physics::implicit_viscosity::SolveStats;
use crate::plan::ModelPlan;
use crate::real::Real;
use crate::sim::Simulation;
use crate::timestep::DtStats;
use serde::Serialize;

/// Counts of dt limits and extremes, as written to run.json.
#[derive(Clone, Debug, Serialize)]
pub struct DtReport {
    /// Per-limit counts and extremes.
    #[serde(flatten)]
    pub stats: DtStats,
    /// Mean dt (s).
    pub mean: f64,
    /// The limit that governed most steps.
    pub governing: String,
}

/// How the viscous term was integrated, as written to run.json.
#[derive(Clone, Debug, Serialize)]
pub struct ViscosityReport {
    /// "explicit", "implicit" or "none" (no laminar viscosity).
    pub solver: String,
    /// Some material has a viscosity, so the explicit limit exists (whether or not it applied).
    pub explicit_limit: bool,
    /// Statistics of the implicit solves (CG iterations, residuals, failures).
    pub implicit: Option<SolveStats>,
}

/// The content of run.json.
#[derive(Clone, Debug, Serialize)]
pub struct RunReport {
    /// Scene name.
    pub scene: String,
    /// slidewave-core version.
    pub version: String,
    /// "f32", "f64" or "mixed" (f32 with the positions kept in f64).
    pub precision: String,
    /// 2 or 3.
    pub dimension: usize,
    /// Worker threads.
    pub threads: usize,
    /// Fluid particles at the end (the initial count less the excluded ones).
    pub fluid_particles: usize,
    /// Wall particles.
    pub wall_particles: usize,
    /// All particles (fluid + wall), the count used for particle-steps.
    pub particles: usize,
    /// Steps taken.
    pub steps: u64,
    /// Simulated time reached (s).
    pub simulated_time: f64,
    /// Wall-clock time of the step loop (s), output included.
    pub wall_seconds: f64,
    /// particles x steps / wall_seconds.
    pub particle_steps_per_second: f64,
    /// Particle spacing (m).
    pub spacing: f64,
    /// Smoothing length (m).
    pub smoothing_length: f64,
    /// Numerical sound speed (m/s).
    pub sound_speed: f64,
    /// dt statistics.
    pub dt: DtReport,
    /// Model plan.
    pub plan: ModelPlan,
    /// Viscous time integration and its solver statistics.
    pub viscosity: ViscosityReport,
    /// Snapshots written.
    pub snapshots: usize,
    /// Particles excluded (left the domain or the density band), per material with their mass.
    pub excluded: ExclusionReport,
    /// Checkpoints written, their cost, and where the run was resumed.
    pub checkpoints: CheckpointReport,
    /// Wall seconds per phase of the steps this process took (`phase_times`; a resumed run
    /// counts from its restart).
    pub step_phases: PhaseReport,
    /// The scene's laboratory record, when it names one.
    pub reference: Option<crate::scene::Reference>,
    /// "completed" or the failure message.
    pub status: String,
}

/// The checkpoints of a run, as written to run.json.
#[derive(Clone, Debug, Default, Serialize)]
pub struct CheckpointReport {
    /// Checkpoints written (counting those of the runs this one continues).
    pub written: u64,
    /// Size of the last one (bytes).
    pub last_bytes: u64,
    /// Wall-clock seconds spent writing them in this run.
    pub seconds: f64,
    /// Simulated time (s) this run was resumed from, when it continues a checkpoint.
    pub resumed_from: Option<f64>,
}

/// The report of `sim` as it stands: `threads` workers, `wall` seconds of the step loop,
/// `snapshots` written, and the run's `status`.
pub fn report<T: Real, const D: usize>(
    sim: &Simulation<T, D>,
    threads: usize,
    wall: f64,
    snapshots: usize,
    status: String,
) -> RunReport {
    let particles = sim.particle_count();
    let n = sim.steps.max(1) as f64;
    RunReport {
        scene: sim.name.clone(),
        version: env!("CARGO_PKG_VERSION").to_string(),
        precision: if sim.positions_in_f64() {
            // f32 pair sums with the positions kept in f64 (`Simulation::keep_positions_in_f64`).
            "mixed".to_string()
        } else {
            T::NAME.to_string()
        },
        dimension: D,
        threads,
        fluid_particles: sim.fluid.len(),
        wall_particles: sim.walls.len(),
        particles,
        steps: sim.steps,
        simulated_time: sim.time,
        wall_seconds: wall,
        particle_steps_per_second: if wall > 0.0 {
            particles as f64 * sim.steps as f64 / wall
        } else {
            0.0
        },
        spacing: sim.params.resolution.dp,
        smoothing_length: sim.params.resolution.h(),
        sound_speed: sim.params.eos.c0.to_f64(),
        dt: DtReport {
            stats: sim.dt_stats.clone(),
            mean: sim.dt_stats.sum / n,
            governing: format!("{:?}", sim.dt_stats.governing()).to_lowercase(),
        },
        plan: sim.plan.clone(),
        viscosity: ViscosityReport {
            solver: if sim.plan.implicit_viscosity {
                "implicit"
            } else if sim.plan.laminar_viscosity {
                "explicit"
            } else {
                "none"
            }
            .to_string(),
            explicit_limit: sim.params.nu_max > 0.0,
            implicit: sim
                .plan
                .implicit_viscosity
                .then(|| sim.viscous_stats.clone()),
        },
        snapshots,
        excluded: sim.exclusions.report(&sim.params.material_names),
        checkpoints: CheckpointReport::default(),
        step_phases: sim.phase_times.report(),
        reference: None,
        status,
    }
}

/// Pretty JSON of a report.
pub fn to_json(rep: &RunReport) -> String {
    serde_json::to_string_pretty(rep).unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"))
}
