//! `slidewave example NAME`: the bundled cases, built in code, run with output.

use crate::Precision;
use crate::progress::Reporter;
use crate::solve::{report_outcome, solve};
use clap::ValueEnum;
use slidewave_cases as cases;
use slidewave_core::runner::RunOptions;
use std::path::Path;
use std::process::ExitCode;

/// The bundled cases.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Example {
    /// Standard benchmark dam break: 1 m x 2 m column in a 4 m x 3 m tank, 0.02 m, 1.0 s.
    #[value(name = "dam-break-2d")]
    DamBreak2d,
    /// 3D dam break: 0.4 x 0.4 x 0.8 m column in a 1.6 x 0.4 x 1.0 m tank, 0.04 m, 0.6 s.
    #[value(name = "dam-break-3d")]
    DamBreak3d,
    /// Still water 0.5 m deep in a 1 m tank, 0.02 m, 2 s: must stay at rest.
    #[value(name = "hydrostatic-2d")]
    Hydrostatic2d,
    /// Start-up plane Poiseuille flow of Morris et al. (1997), 40 particles across, 1 s.
    Poiseuille,
}

/// Runs a bundled case. Exit code 0 on success, 1 if the run failed, 2 on bad input.
pub fn run(
    which: Example,
    out: &Path,
    precision: Precision,
    threads: usize,
    spacing: Option<f64>,
    until: Option<f64>,
    quiet: bool,
) -> ExitCode {
    let mut scene = match which {
        Example::DamBreak2d => {
            cases::dam_break_2d(spacing.unwrap_or(0.02), 1.0, 2.0, 4.0, 3.0, 1.0)
        }
        Example::DamBreak3d => cases::dam_break_3d(spacing.unwrap_or(0.04), 0.6),
        Example::Hydrostatic2d => {
            cases::hydrostatic_tank(2, spacing.unwrap_or(0.02), 1.0, 0.5, 2.0)
        }
        Example::Poiseuille => {
            let across = spacing.map_or(40, |dp| (1e-3 / dp).round().max(4.0) as usize);
            cases::Poiseuille::MORRIS.scene(across, 16, 1.0)
        }
    };
    if let Some(t) = until {
        scene.duration = t;
    }
    scene.output.vtk_every = Some(scene.duration / 50.0);
    let opts = RunOptions {
        stop: crate::stop::on_signals(),
        ..RunOptions::for_scene(&scene, Some(out.to_path_buf()), threads)
    };
    let mut on_build = |s: &str| {
        if !quiet {
            eprintln!("{s}");
        }
    };
    let mut reporter = Reporter::new(quiet, 2.0);
    let result = solve(&scene, (precision, None), &opts, &mut on_build, &mut |p| {
        reporter.update(p)
    });
    reporter.finish();
    report_outcome(result, out)
}
