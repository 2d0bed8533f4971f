//! Adaptive time step: dt = min of the CFL limit C_cfl h / (c0 + v_max), the force limit
//! C_f sqrt(h / a_max) and the viscous limit C_v h^2 / nu_max (Monaghan 1992; Morris 1997),
//! with statistics of which limit governed.

use serde::Serialize;

/// Which limit set a step's dt.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum DtLimit {
    /// Sound speed plus flow speed (CFL).
    Cfl,
    /// Largest acceleration.
    Force,
    /// Explicit viscous diffusion.
    Viscous,
    /// Shortened to land on the end time.
    End,
}

/// The three limits for the current state; `choose` picks the smallest.
#[derive(Clone, Copy, Debug)]
pub struct DtCandidates {
    /// CFL limit (s).
    pub cfl: f64,
    /// Force limit (s).
    pub force: f64,
    /// Viscous limit (s).
    pub viscous: f64,
}

impl DtCandidates {
    /// The smallest limit and which one it is (ties go to the earlier of CFL, force, viscous).
    pub fn choose(&self) -> (f64, DtLimit) {
        let mut best = (self.cfl, DtLimit::Cfl);
        if self.force < best.0 {
            best = (self.force, DtLimit::Force);
        }
        if self.viscous < best.0 {
            best = (self.viscous, DtLimit::Viscous);
        }
        best
    }
}

/// Counts and extremes of dt over a run.
#[derive(Clone, Debug, Default, Serialize)]
pub struct DtStats {
    /// Steps governed by the CFL limit.
    pub cfl: u64,
    /// Steps governed by the force limit.
    pub force: u64,
    /// Steps governed by the viscous limit.
    pub viscous: u64,
    /// Steps shortened to hit the end time.
    pub end: u64,
    /// Smallest dt taken (s).
    pub min: f64,
    /// Largest dt taken (s).
    pub max: f64,
    /// Sum of dt (s), for the mean.
    pub sum: f64,
}

impl DtStats {
    /// Records one step.
    pub fn record(&mut self, dt: f64, limit: DtLimit) {
        match limit {
            DtLimit::Cfl => self.cfl += 1,
            DtLimit::Force => self.force += 1,
            DtLimit::Viscous => self.viscous += 1,
            DtLimit::End => self.end += 1,
        }
        let n = self.cfl + self.force + self.viscous + self.end;
        if n == 1 {
            self.min = dt;
            self.max = dt;
        } else {
            self.min = self.min.min(dt);
            self.max = self.max.max(dt);
        }
        self.sum += dt;
    }

    /// The limit that governed most steps (ignoring the end-time shortening).
    pub fn governing(&self) -> DtLimit {
        let mut best = (self.cfl, DtLimit::Cfl);
        if self.force > best.0 {
            best = (self.force, DtLimit::Force);
        }
        if self.viscous > best.0 {
            best = (self.viscous, DtLimit::Viscous);
        }
        best.1
    }
}
