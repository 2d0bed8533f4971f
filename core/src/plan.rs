//! The model plan: which terms a scene needs, decided once at build time. Passes that a scene
//! does not need are not run at all.

use crate::scene::{BodyMotion, PressureScheme, Scene, Shifting, ViscousSolver, WallModel};
use serde::Serialize;
use std::fmt;

/// Which physics terms run.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ModelPlan {
    /// Laminar (Morris et al. 1997) viscosity: some material has eta > 0.
    pub laminar_viscosity: bool,
    /// Monaghan artificial viscosity: alpha > 0 and the classic pressure scheme.
    pub artificial_viscosity: bool,
    /// delta-SPH density diffusion: delta > 0 and the classic pressure scheme.
    pub density_diffusion: bool,
    /// The Riemann pressure term and its density diffusion (Zhang, Hu & Adams 2017).
    pub riemann: bool,
    /// The scene has wall particles: walls, or rigid bodies (a body's particles are wall
    /// particles, and need the wall passes even in a scene without walls).
    pub walls: bool,
    /// Wall model used when there are walls.
    pub wall_model: WallModel,
    /// Number of fluid materials (phases). The interface treatment is the volume form of the
    /// continuity and pressure sums (a neighbour of the other phase enters with its own
    /// position, velocity, volume and pressure), so it needs no pass of its own.
    pub phases: usize,
    /// Strain-rate pass and Bingham effective viscosity: some material is Bingham.
    pub bingham: bool,
    /// Laminar viscosity by the implicit (backward Euler) step instead of in the momentum sum.
    /// `for_scene` sets it for `ViscousSolver::Implicit`; the builder decides `Auto`.
    pub implicit_viscosity: bool,
    /// Harmonic mean of the two viscosities in the laminar term for pairs of two materials.
    pub harmonic_viscosity: bool,
    /// Particle shifting (Lind et al. 2012) along the concentration gradient. `for_scene` sets
    /// it for `Shifting::On`; the builder decides `Auto` from the initial free surface.
    pub shifting: bool,
    /// Periodic axes.
    pub periodic: Vec<bool>,
    /// Rigid bodies and their motions ("name: sliding"), empty when the scene has none: only
    /// then do body particles move and the body-force pass run.
    pub bodies: Vec<String>,
}

impl ModelPlan {
    /// Derives the plan from a scene.
    pub fn for_scene(scene: &Scene) -> Self {
        let riemann = scene.numerics.pressure_scheme == PressureScheme::Riemann;
        ModelPlan {
            laminar_viscosity: scene.fluids.iter().any(|f| f.viscosity > 0.0),
            artificial_viscosity: !riemann && scene.numerics.artificial_viscosity > 0.0,
            density_diffusion: !riemann && scene.numerics.delta > 0.0,
            riemann,
            walls: !scene.walls.is_empty()
                || !scene.domain_walls.is_empty()
                || !scene.bodies.is_empty(),
            wall_model: scene.numerics.wall_model,
            phases: scene.fluids.len(),
            bingham: scene.fluids.iter().any(|f| f.bingham.is_some()),
            implicit_viscosity: scene.fluids.iter().any(|f| f.viscosity > 0.0)
                && scene.numerics.viscous_solver == ViscousSolver::Implicit,
            harmonic_viscosity: scene.fluids.len() > 1,
            shifting: scene.numerics.shifting == Shifting::On,
            periodic: scene.periodic.clone(),
            bodies: scene
                .bodies
                .iter()
                .map(|b| {
                    let m = match &b.motion {
                        BodyMotion::Sliding { .. } => "sliding along the bed",
                        BodyMotion::Prescribed { .. } => "prescribed motion",
                        BodyMotion::Free => "free rigid motion",
                    };
                    format!("{}: {m}", b.name)
                })
                .collect(),
        }
    }

    /// True when the dummy-wall extrapolation pass runs.
    pub fn dummy_walls(&self) -> bool {
        self.walls && self.wall_model == WallModel::Dummy
    }
}

impl fmt::Display for ModelPlan {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let on = |b: bool| if b { "on" } else { "off" };
        writeln!(f, "model plan:")?;
        writeln!(f, "  continuity + Tait EOS (gamma = 7)      on")?;
        writeln!(
            f,
            "  delta-SPH density diffusion             {}",
            on(self.density_diffusion)
        )?;
        writeln!(
            f,
            "  pressure gradient + body force          on{}",
            if self.riemann {
                ", Riemann interface pressure and its density diffusion (Zhang, Hu & Adams 2017)"
            } else {
                ""
            }
        )?;
        writeln!(
            f,
            "  laminar viscosity (Morris 1997)         {}{}{}",
            on(self.laminar_viscosity),
            match (self.laminar_viscosity, self.implicit_viscosity) {
                (false, _) => "",
                (true, true) => ", implicit (backward Euler, CG)",
                (true, false) => ", explicit",
            },
            if self.harmonic_viscosity {
                ", harmonic mean across phases"
            } else {
                ""
            }
        )?;
        writeln!(
            f,
            "  strain rate + Bingham (Papanastasiou)   {}",
            on(self.bingham)
        )?;
        writeln!(
            f,
            "  artificial viscosity (Monaghan)         {}",
            on(self.artificial_viscosity)
        )?;
        writeln!(
            f,
            "  particle shifting (Lind 2012)           {}",
            if self.shifting {
                "on, along the surface at a free surface"
            } else {
                "off"
            }
        )?;
        let walls = match (self.walls, self.wall_model) {
            (false, _) => "none".to_string(),
            (true, WallModel::Repulsive) => "repulsive particles (Monaghan 1994)".to_string(),
            (true, WallModel::Dummy) => {
                "dummy particles (Adami 2012) + repulsive backstop".to_string()
            }
        };
        writeln!(f, "  walls                                   {walls}")?;
        writeln!(
            f,
            "  phases                                  {}",
            self.phases
        )?;
        writeln!(
            f,
            "  rigid bodies (body coupling)            {}",
            if self.bodies.is_empty() {
                "none".to_string()
            } else {
                self.bodies.join("; ")
            }
        )?;
        let per: Vec<String> = self
            .periodic
            .iter()
            .enumerate()
            .filter(|(_, p)| **p)
            .map(|(d, _)| ["x", "y", "z"][d].to_string())
            .collect();
        write!(
            f,
            "  periodic axes                           {}",
            if per.is_empty() {
                "none".to_string()
            } else {
                per.join(", ")
            }
        )
    }
}
