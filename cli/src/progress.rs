//! The one progress reporter of the commands that run a simulation (`run`, `example`,
//! `bench`, `study`): on a terminal an indicatif bar redrawn at most ten times a second;
//! otherwise (a log file, a pipe) a plain line on stderr every `every` seconds of wall time
//! and at the end; nothing when quiet. `bench` prints its table on stdout, apart from it.

use indicatif::{ProgressBar, ProgressStyle};
use slidewave_core::runner::Progress;
use std::io::IsTerminal;

/// Where the progress goes.
enum Sink {
    Quiet,
    Bar { bar: ProgressBar, last_draw: f64 },
    Lines { every: f64, next: f64 },
}

/// Progress of one run; feed it every [`Progress`] the runner reports.
pub struct Reporter {
    sink: Sink,
}

impl Reporter {
    /// A bar on a terminal, else lines every `every` seconds; nothing when `quiet`.
    pub fn new(quiet: bool, every: f64) -> Self {
        let sink = if quiet {
            Sink::Quiet
        } else if std::io::stderr().is_terminal() {
            let bar = ProgressBar::new(1000);
            bar.set_style(
                ProgressStyle::with_template("{bar:30} {msg} [{elapsed_precise}, ETA {eta}]")
                    .unwrap_or_else(|_| ProgressStyle::default_bar()),
            );
            Sink::Bar {
                bar,
                last_draw: f64::NEG_INFINITY,
            }
        } else {
            Sink::Lines { every, next: every }
        };
        Reporter { sink }
    }

    /// Reports one step's progress.
    pub fn update(&mut self, p: &Progress) {
        let done = p.time >= p.until;
        match &mut self.sink {
            Sink::Quiet => {}
            Sink::Bar { bar, last_draw } => {
                if p.elapsed - *last_draw > 0.1 || done {
                    *last_draw = p.elapsed;
                    bar.set_position((1000.0 * p.time / p.until).round() as u64);
                    bar.set_message(format!(
                        "t = {:.4} / {:.4} s  step {}  {:.2e} particle-steps/s{}",
                        p.time,
                        p.until,
                        p.steps,
                        p.particle_steps_per_second,
                        excluded_note(p)
                    ));
                }
            }
            Sink::Lines { every, next } => {
                if p.elapsed >= *next || done {
                    *next = p.elapsed + *every;
                    eprintln!("{}", line(p));
                }
            }
        }
    }

    /// Clears the bar (the summary that follows replaces it).
    pub fn finish(&self) {
        if let Sink::Bar { bar, .. } = &self.sink {
            bar.finish_and_clear();
        }
    }
}

/// "  excluded N (x% of the mass)" once a particle has been excluded, else nothing.
fn excluded_note(p: &Progress) -> String {
    if p.excluded == 0 {
        String::new()
    } else {
        format!(
            "  excluded {} ({:.3}% of the mass)",
            p.excluded,
            100.0 * p.excluded_fraction
        )
    }
}

/// One plain progress line, with the ETA from the fraction of simulated time done.
fn line(p: &Progress) -> String {
    let frac = (p.time / p.until).clamp(0.0, 1.0);
    let eta = if frac > 0.0 {
        p.elapsed * (1.0 - frac) / frac
    } else {
        0.0
    };
    format!(
        "  t = {:.4} / {:.4} s  step {}  {:.3e} particle-steps/s{}  elapsed {:.1} s  ETA {:.1} s",
        p.time,
        p.until,
        p.steps,
        p.particle_steps_per_second,
        excluded_note(p),
        p.elapsed,
        eta
    )
}
