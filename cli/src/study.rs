//! `slidewave study viscosity`: the same scenario with explicit and with implicit viscosity at
//! the same eta_max; run time, steps, and the slide front and largest wave at chosen times.
//!
//! The wave is measured against the initial state: the free surface along x (one point per
//! spacing, away from the domain's ends; in 3D along the domain's middle in y) at each time
//! minus the same line at t = 0; the crest is its largest value, the trough its smallest. The slide front is the largest x of a Bingham
//! material's particles plus dp/2.

use crate::progress::Reporter;
use crate::solve::{TypedJob, with_types};
use crate::{Precision, SolverKind};
use slidewave_core::gauges::surface_elevation;
use slidewave_core::runner::{RunOptions, run};
use slidewave_core::scene::{Scene, ViscousSolver};
use slidewave_core::{Real, Simulation, build};
use std::process::ExitCode;

/// One solver's figures at one time.
struct Row {
    time: f64,
    steps: u64,
    wall_s: f64,
    front: Option<f64>,
    crest: f64,
    trough: f64,
}

/// Summary of one solver's run.
struct Series {
    solver: &'static str,
    governing: String,
    cg_per_solve: Option<f64>,
    rows: Vec<Row>,
}

/// The free surface at the horizontal points `at` (x, and y in 3D).
fn surface_line<T: Real, const D: usize>(sim: &Simulation<T, D>, at: &[Vec<f64>]) -> Vec<f64> {
    at.iter().map(|p| surface_elevation(sim, p)).collect()
}

/// One solver's run as a [`TypedJob`].
struct SeriesJob<'a> {
    scene: &'a Scene,
    solver: ViscousSolver,
    times: &'a [f64],
    threads: usize,
}

impl TypedJob for SeriesJob<'_> {
    type Output = Result<Series, String>;
    fn run<T: Real, const D: usize>(self) -> Self::Output {
        series::<T, D>(self.scene, self.solver, self.times, self.threads)
    }
}

fn series<T: Real, const D: usize>(
    scene: &Scene,
    solver: ViscousSolver,
    times: &[f64],
    threads: usize,
) -> Result<Series, String> {
    let mut scene = scene.clone();
    scene.numerics.viscous_solver = solver;
    let mut sim = build::<T, D>(&scene).map_err(|e| e.to_string())?;
    let dp = scene.spacing;
    let (x0, x1) = (
        scene.domain.min[0] + 2.0 * dp,
        scene.domain.max[0] - 2.0 * dp,
    );
    let n = ((x1 - x0) / dp).floor().max(1.0) as usize;
    let y_mid = 0.5 * (scene.domain.min[1] + scene.domain.max[1]);
    let xs: Vec<Vec<f64>> = (0..=n)
        .map(|i| {
            let x = x0 + (x1 - x0) * i as f64 / n as f64;
            if D == 3 { vec![x, y_mid] } else { vec![x] }
        })
        .collect();
    let still = surface_line(&sim, &xs);
    let name = if solver == ViscousSolver::Explicit {
        "explicit"
    } else {
        "implicit"
    };
    eprintln!(
        "{name}: {} fluid + {} wall particles",
        sim.fluid.len(),
        sim.walls.len()
    );
    let mut rows = Vec::new();
    let mut wall = 0.0;
    let mut governing = String::new();
    let mut cg = None;
    for &t in times {
        let opts = RunOptions::quiet(t, threads);
        let mut reporter = Reporter::new(false, 10.0);
        let rep = run(&mut sim, &opts, &mut |p| reporter.update(p));
        reporter.finish();
        let rep = rep.map_err(|e| format!("{name} run stopped: {e}"))?;
        wall += rep.wall_seconds;
        let line = surface_line(&sim, &xs);
        let diffs = line
            .iter()
            .zip(&still)
            .map(|(a, b)| a - b)
            .filter(|d| d.is_finite());
        let (crest, trough) = diffs.fold((f64::NEG_INFINITY, f64::INFINITY), |(c, tr), d| {
            (c.max(d), tr.min(d))
        });
        governing = rep.dt.governing.clone();
        cg = rep
            .viscosity
            .implicit
            .as_ref()
            .map(|s| s.iterations as f64 / s.solves.max(1) as f64);
        rows.push(Row {
            time: t,
            steps: rep.steps,
            wall_s: wall,
            front: sim.slide_front(),
            crest,
            trough,
        });
    }
    Ok(Series {
        solver: name,
        governing,
        cg_per_solve: cg,
        rows,
    })
}

fn fmt_opt(v: Option<f64>) -> String {
    v.map_or("-".into(), |x| format!("{x:.4}"))
}

/// Runs the study and prints a table; exit code 2 on bad input, 1 when a run stops.
pub fn viscosity(
    scene: &Scene,
    precision: Precision,
    times: &[f64],
    threads: usize,
    solvers: &[SolverKind],
) -> ExitCode {
    if times.is_empty() || times.windows(2).any(|w| w[1] <= w[0]) || times[0] <= 0.0 {
        eprintln!("error: --at needs increasing positive times, e.g. --at 0.4,0.8");
        return ExitCode::from(2);
    }
    let go = |solver| {
        let job = SeriesJob {
            scene,
            solver,
            times,
            threads,
        };
        with_types(precision, scene.dimension, job)
            .unwrap_or_else(|| Err(format!("a {}D scene", scene.dimension)))
    };
    let mut all = Vec::new();
    for solver in [ViscousSolver::Implicit, ViscousSolver::Explicit] {
        let wanted = match solver {
            ViscousSolver::Explicit => SolverKind::Explicit,
            _ => SolverKind::Implicit,
        };
        if !solvers.contains(&wanted) {
            continue;
        }
        match go(solver) {
            Ok(s) => all.push(s),
            Err(e) => {
                eprintln!("error: {e}");
                return ExitCode::from(1);
            }
        }
    }
    println!(
        "{}: dp = {} m, {precision:?}, {threads} threads",
        scene.name, scene.spacing
    );
    println!(
        "| solver | dt limit | CG iterations per solve | t (s) | steps | wall s | slide front (m) | crest (m) | trough (m) |"
    );
    println!("|---|---|---|---|---|---|---|---|---|");
    for s in &all {
        for r in &s.rows {
            println!(
                "| {} | {} | {} | {} | {} | {:.2} | {} | {:.4} | {:.4} |",
                s.solver,
                s.governing,
                s.cg_per_solve.map_or("-".into(), |c| format!("{c:.1}")),
                r.time,
                r.steps,
                r.wall_s,
                fmt_opt(r.front),
                r.crest,
                r.trough
            );
        }
    }
    let [imp, exp] = match all.as_slice() {
        [a, b] => [a, b],
        _ => return ExitCode::SUCCESS,
    };
    for (ri, re) in imp.rows.iter().zip(&exp.rows) {
        let rel = |a: f64, b: f64| 100.0 * (a - b) / b.abs().max(1e-12);
        println!(
            "t = {} s: run time explicit / implicit = {:.1}; steps {:.1}x; front {}; crest {:+.2}%; trough {:+.2}%",
            ri.time,
            re.wall_s / ri.wall_s,
            re.steps as f64 / ri.steps as f64,
            match (ri.front, re.front) {
                (Some(a), Some(b)) => format!("{:+.2}%", rel(a, b)),
                _ => "-".into(),
            },
            rel(ri.crest, re.crest),
            rel(ri.trough, re.trough)
        );
    }
    ExitCode::SUCCESS
}
