//! Where a step's wall time goes: the seconds spent in each phase of `Simulation::step`,
//! summed over the steps this process has taken (a resumed run counts from its restart).
//!
//! A sampling profiler (perf) names the functions, but the passes are closures that rayon
//! runs, and their names do not say which pass they are; this profile says which phase of
//! the scheme the time is in, on any machine, at the cost of two clock reads per phase and
//! step (tens of nanoseconds against steps of milliseconds). `run.json` and `bench` report
//! it. With several threads each phase's time is wall time, so a phase that does not scale
//! shows as a larger share on two threads than on one.

use serde::{Deserialize, Serialize};
use std::time::Instant;

/// A phase of a step, in the order the step runs them.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Phase {
    /// The kicks and the drift (with shifting, the shift), and the periodic wraps.
    Integrate,
    /// The skin's check, the reorder, the grid sort and the pair lists (the grid walk or the
    /// refresh from the Verlet candidates).
    Neighbours,
    /// Moving the rigid bodies, placing their particles, and the fluid's force on them.
    Bodies,
    /// drho/dt (density diffusion and the shifting sums included), the density update and
    /// the equation of state.
    Continuity,
    /// The wall states: the dummy particles' pressures, densities and viscous velocities
    /// (Adami et al. 2012), each from a walk of the fluid grid.
    Walls,
    /// The strain rate and Bingham viscosities, and the momentum pass.
    Forces,
    /// The implicit viscous solve and its reaction on the bodies.
    Viscosity,
    /// The health check, the exclusions and the next step's dt.
    Health,
}

/// Every phase, in the step's order.
pub const PHASES: [Phase; 8] = [
    Phase::Integrate,
    Phase::Neighbours,
    Phase::Bodies,
    Phase::Continuity,
    Phase::Walls,
    Phase::Forces,
    Phase::Viscosity,
    Phase::Health,
];

impl Phase {
    /// The phase's name in reports.
    pub fn name(self) -> &'static str {
        match self {
            Phase::Integrate => "integrate",
            Phase::Neighbours => "neighbours",
            Phase::Bodies => "bodies",
            Phase::Continuity => "continuity",
            Phase::Walls => "walls",
            Phase::Forces => "forces",
            Phase::Viscosity => "viscosity",
            Phase::Health => "health",
        }
    }
}

/// Seconds of wall time per phase, summed over the steps.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PhaseTimes {
    seconds: [f64; PHASES.len()],
}

impl PhaseTimes {
    /// Adds the time since `since` to `phase` and returns the clock's reading, the start of
    /// the next phase.
    #[inline]
    pub fn lap(&mut self, phase: Phase, since: Instant) -> Instant {
        let now = Instant::now();
        self.seconds[phase as usize] += now.duration_since(since).as_secs_f64();
        now
    }

    /// Seconds spent in `phase` (s).
    pub fn seconds(&self, phase: Phase) -> f64 {
        self.seconds[phase as usize]
    }

    /// Seconds spent in all phases, the steps' wall time (s).
    pub fn total(&self) -> f64 {
        self.seconds.iter().sum()
    }

    /// The report of run.json.
    pub fn report(&self) -> PhaseReport {
        PhaseReport {
            integrate_s: self.seconds(Phase::Integrate),
            neighbours_s: self.seconds(Phase::Neighbours),
            bodies_s: self.seconds(Phase::Bodies),
            continuity_s: self.seconds(Phase::Continuity),
            walls_s: self.seconds(Phase::Walls),
            forces_s: self.seconds(Phase::Forces),
            viscosity_s: self.seconds(Phase::Viscosity),
            health_s: self.seconds(Phase::Health),
            steps_s: self.total(),
        }
    }
}

/// Wall seconds per phase of the steps ([`Phase`]), as run.json writes them.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct PhaseReport {
    /// [`Phase::Integrate`] (s).
    pub integrate_s: f64,
    /// [`Phase::Neighbours`] (s).
    pub neighbours_s: f64,
    /// [`Phase::Bodies`] (s).
    pub bodies_s: f64,
    /// [`Phase::Continuity`] (s).
    pub continuity_s: f64,
    /// [`Phase::Walls`] (s).
    pub walls_s: f64,
    /// [`Phase::Forces`] (s).
    pub forces_s: f64,
    /// [`Phase::Viscosity`] (s).
    pub viscosity_s: f64,
    /// [`Phase::Health`] (s).
    pub health_s: f64,
    /// All of them: the steps' wall time, output and progress left out (s).
    pub steps_s: f64,
}

impl PhaseReport {
    /// (name, seconds) of every phase, in the step's order.
    pub fn phases(&self) -> [(&'static str, f64); PHASES.len()] {
        [
            (Phase::Integrate.name(), self.integrate_s),
            (Phase::Neighbours.name(), self.neighbours_s),
            (Phase::Bodies.name(), self.bodies_s),
            (Phase::Continuity.name(), self.continuity_s),
            (Phase::Walls.name(), self.walls_s),
            (Phase::Forces.name(), self.forces_s),
            (Phase::Viscosity.name(), self.viscosity_s),
            (Phase::Health.name(), self.health_s),
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::time::Duration;

    #[test]
    fn laps_add_up_to_the_time_between_the_first_and_the_last_reading() {
        let mut t = PhaseTimes::default();
        let start = Instant::now();
        let mut at = start;
        for phase in PHASES {
            std::thread::sleep(Duration::from_millis(2));
            at = t.lap(phase, at);
        }
        let elapsed = at.duration_since(start).as_secs_f64();
        // Each lap starts where the last ended, so nothing between them is lost or counted
        // twice: the sum is the span to rounding.
        assert!(
            (t.total() - elapsed).abs() < 1e-9,
            "{} vs {elapsed}",
            t.total()
        );
        for phase in PHASES {
            assert!(
                t.seconds(phase) >= 0.002,
                "{}: {}",
                phase.name(),
                t.seconds(phase)
            );
        }
        let r = t.report();
        let sum: f64 = r.phases().iter().map(|(_, s)| s).sum();
        assert!((sum - r.steps_s).abs() < 1e-12);
        assert_eq!(r.phases()[1], ("neighbours", t.seconds(Phase::Neighbours)));
    }
}
