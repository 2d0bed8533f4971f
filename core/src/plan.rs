//! The model plan: which terms a scene needs, decided once at build time, `auto` choices
//! included. Passes that a scene does not need are not run at all, and each pass takes its
//! variant from the plan's own methods (`continuity_diffusion`, `momentum_laminar`, ...), so
//! no other module re-derives a choice from the flags.

use crate::physics::{continuity, momentum};
use crate::scene::{
    BodyMotion, PairLoops, PressureScheme, Scene, ShiftDensity, Shifting, ViscousSolver, WallModel,
};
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
    /// `set own_pressure_cap K`: K, the cap on a particle's own pressure in the pressure
    /// term's zeroth-order part in units of rho |g| h (`momentum::own_pressure`).
    pub own_pressure_cap: Option<f64>,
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
    /// Laminar viscosity by the implicit (backward Euler) step instead of in the momentum sum:
    /// `ViscousSolver::Implicit`, or `Auto` for a Bingham scene whose explicit viscous dt limit
    /// is below the acoustic one (`for_scene`).
    pub implicit_viscosity: bool,
    /// Harmonic mean of the two viscosities in the laminar term for pairs of two materials.
    pub harmonic_viscosity: bool,
    /// Particle shifting (Lind et al. 2012) along the concentration gradient. `for_scene` sets
    /// it for `Shifting::On`; `Auto` is decided from the initial free surface once the
    /// particles are placed (`with_free_surface`).
    pub shifting: bool,
    /// With shifting, the density follows the room the shift gives (`ShiftDensity::Volume`)
    /// instead of the Taylor correction of the density field.
    pub shift_volume: bool,
    /// Periodic axes.
    pub periodic: Vec<bool>,
    /// Rigid bodies and their motions ("name: sliding"), empty when the scene has none: only
    /// then do body particles move and the body-force pass run.
    pub bodies: Vec<String>,
    /// Whether each body of `bodies` is moved by the fluid's force (sliding or free), not by a
    /// prescribed law.
    pub body_driven: Vec<bool>,
    /// Each body's thickness in spacings (`Body::thickness` / dp), in the order of `bodies`:
    /// set by the builder once the bodies are placed (empty before).
    pub body_spacings: Vec<f64>,
    /// Whether each body takes the still water's part of its drive exactly
    /// (`bodies::StillWater`: a sliding body under the still water), in the order of `bodies`:
    /// set by the builder (empty before).
    pub body_still_water: Vec<bool>,
    /// `set pair_loops cells`: the momentum pass walks the rows of cells where it can
    /// (`walk`).
    pub walk_cells: bool,
}

/// A body moved by the fluid and thinner than this many spacings gets a note in the plan: it
/// takes too much drag. Measured on the Enet & Grilli cross-section towed at 0.85 m/s through
/// 0.4 m of water (the suite's `towed_drag`), with the body's backstop at 0.75 dp (the build
/// before the shell's own range): 53.4, 41.8 and 37.0 N/m at 0.02, 0.01 and 0.005 m, where
/// [`crate::bodies::Body::thickness`] reads it as 4.0, 8.0 and 16.0 spacings thick; that is
/// 1.57, 1.23 and 1.09 times the 34 N/m that a Richardson extrapolation of the three gives
/// for a fine spacing. With the shell's backstop at 0.5 dp the 0.02 m figure is 48.4 N/m
/// (the finer ones are not remeasured), and the free Enet & Grilli slide at 0.03 m (read as
/// 3.5 spacings thick) is on the laboratory's displacement at 2 s but 9.5% ahead at 1 s.
pub const THIN_BODY_SPACINGS: f64 = 8.0;

/// The time-step limits an `auto` viscous solver is decided from (s).
#[derive(Clone, Copy, Debug)]
pub struct StepLimits {
    /// The explicit viscous limit C_v h^2 / nu_max (infinite without viscosity).
    pub viscous: f64,
    /// The acoustic limit C_cfl h / c0.
    pub acoustic: f64,
}

impl ModelPlan {
    /// Derives the plan from a scene. Under `set viscosity auto` a Bingham scene gets the
    /// implicit viscous step when its explicit viscous limit is below the acoustic one: then
    /// the soil's viscosity cap, not the sound speed, would set dt. Newtonian scenes stay
    /// explicit under `auto`: with dt nu / h^2 >> 1 the lagged no-slip wall velocity biases the
    /// implicit solution next to walls (Morris channel: 6.5% at dt nu / h^2 = 26, 0.46% at 5).
    pub fn for_scene(scene: &Scene, limits: StepLimits) -> Self {
        let riemann = scene.numerics.pressure_scheme == PressureScheme::Riemann;
        let viscous = scene.fluids.iter().any(|f| f.viscosity > 0.0);
        let bingham = scene.fluids.iter().any(|f| f.bingham.is_some());
        let implicit_viscosity = match scene.numerics.viscous_solver {
            ViscousSolver::Implicit => viscous,
            ViscousSolver::Explicit => false,
            ViscousSolver::Auto => bingham && limits.viscous < limits.acoustic,
        };
        ModelPlan {
            laminar_viscosity: viscous,
            artificial_viscosity: !riemann && scene.numerics.artificial_viscosity > 0.0,
            density_diffusion: !riemann && scene.numerics.delta > 0.0,
            riemann,
            own_pressure_cap: scene.numerics.own_pressure_cap,
            walls: !scene.walls.is_empty()
                || !scene.domain_walls.is_empty()
                || !scene.bodies.is_empty(),
            wall_model: scene.numerics.wall_model,
            phases: scene.fluids.len(),
            bingham,
            implicit_viscosity,
            harmonic_viscosity: scene.fluids.len() > 1,
            shifting: scene.numerics.shifting == Shifting::On,
            shift_volume: scene.numerics.shifting_density == ShiftDensity::Volume,
            periodic: scene.periodic.clone(),
            bodies: scene
                .bodies
                .iter()
                .map(|b| {
                    let m = match &b.motion {
                        // Friction acts on the weight less buoyancy (`bodies::StillWater`).
                        BodyMotion::Sliding { friction, .. } if *friction > 0.0 => format!(
                            "sliding along the bed, Coulomb friction {friction} \
                             (the water reaching under the base)"
                        ),
                        BodyMotion::Sliding { .. } => "sliding along the bed".to_string(),
                        BodyMotion::Prescribed { .. } => "prescribed motion".to_string(),
                        BodyMotion::Free => "free rigid motion".to_string(),
                    };
                    format!("{}: {m}", b.name)
                })
                .collect(),
            body_driven: scene
                .bodies
                .iter()
                .map(|b| !matches!(b.motion, BodyMotion::Prescribed { .. }))
                .collect(),
            body_spacings: Vec::new(),
            body_still_water: Vec::new(),
            walk_cells: scene.numerics.pair_loops == PairLoops::Cells,
        }
    }

    /// The continuity pass's `SHIFT` parameter: [`continuity::NO_SHIFT`],
    /// [`continuity::SHIFT_TAYLOR`] or [`continuity::SHIFT_VOLUME`].
    pub fn shift_mode(&self) -> u8 {
        match (self.shifting, self.shift_volume) {
            (false, _) => continuity::NO_SHIFT,
            (true, false) => continuity::SHIFT_TAYLOR,
            (true, true) => continuity::SHIFT_VOLUME,
        }
    }

    /// Decides `set shifting auto` from the smallest kernel fill of the placed particles
    /// (`physics::shifting::least_fill`): shifting runs when the fluid has a free surface.
    pub fn with_free_surface(mut self, scene: &Scene, least_fill: impl FnOnce() -> f64) -> Self {
        if scene.numerics.shifting == Shifting::Auto {
            self.shifting = least_fill() < crate::physics::shifting::ON_SURFACE;
        }
        self
    }

    /// True when the dummy-wall extrapolation pass runs.
    pub fn dummy_walls(&self) -> bool {
        self.walls && self.wall_model == WallModel::Dummy
    }

    /// The laminar term is summed explicitly in the momentum pass (not by the implicit step).
    pub fn explicit_laminar(&self) -> bool {
        self.laminar_viscosity && !self.implicit_viscosity
    }

    /// The explicit viscous dt limit applies.
    pub fn viscous_dt_limit(&self) -> bool {
        self.explicit_laminar()
    }

    /// The continuity pass's density diffusion (`continuity::NO_DIFFUSION`, `DELTA_SPH`,
    /// `RIEMANN`).
    pub fn continuity_diffusion(&self) -> u8 {
        if self.riemann {
            continuity::RIEMANN
        } else if self.density_diffusion {
            continuity::DELTA_SPH
        } else {
            continuity::NO_DIFFUSION
        }
    }

    /// The momentum pass's pressure scheme (`momentum::PLAIN`, `ARTIFICIAL`, `RIEMANN`).
    pub fn momentum_scheme(&self) -> u8 {
        if self.riemann {
            momentum::RIEMANN
        } else if self.artificial_viscosity {
            momentum::ARTIFICIAL
        } else {
            momentum::PLAIN
        }
    }

    /// The laminar mode of the viscous sums: 0 none, 1 mu_a + mu_b, 2 the harmonic mean
    /// across materials. The momentum pass takes it only when the term is explicit
    /// (`momentum_laminar`); the implicit step takes it whenever it runs.
    pub fn laminar_mode(&self) -> u8 {
        if !self.laminar_viscosity && !self.implicit_viscosity {
            0
        } else if self.harmonic_viscosity {
            2
        } else {
            1
        }
    }

    /// The momentum pass's laminar mode: `laminar_mode`, or 0 when the implicit step owns
    /// the term.
    pub fn momentum_laminar(&self) -> u8 {
        if self.explicit_laminar() {
            self.laminar_mode()
        } else {
            0
        }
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
            match (self.riemann, self.own_pressure_cap) {
                (true, _) => ", Riemann interface pressure and its density diffusion \
                              (Zhang, Hu & Adams 2017)"
                    .to_string(),
                (false, Some(k)) => format!(
                    ", own pressure capped at {k} rho g h in full kernels (zeroth-order part)"
                ),
                (false, None) => String::new(),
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
            if self.shifting && self.shift_volume {
                "on, along the surface at a free surface; density by the volume it gives"
            } else if self.shifting {
                "on, along the surface at a free surface; density by its Taylor correction"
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
                self.bodies
                    .iter()
                    .enumerate()
                    .map(|(k, b)| {
                        let still = if self.body_still_water.get(k) == Some(&true) {
                            ", still water's drive exact"
                        } else {
                            ""
                        };
                        match self.body_spacings.get(k) {
                            Some(n) => format!("{b}, {n:.1} spacings thick{still}"),
                            None => format!("{b}{still}"),
                        }
                    })
                    .collect::<Vec<_>>()
                    .join("; ")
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
        )?;
        if self.walk_cells {
            write!(
                f,
                "\n  pair loops                              {}",
                if crate::walk::vector_units() {
                    "cells: the momentum pass walks the rows of cells (AVX-512)"
                } else {
                    "the lists (cells asked for, but this CPU has no AVX-512)"
                }
            )?;
        }
        let thin: Vec<String> = self
            .bodies
            .iter()
            .zip(&self.body_spacings)
            .zip(&self.body_driven)
            .filter(|((_, n), driven)| **driven && **n < THIN_BODY_SPACINGS)
            .map(|((b, n), _)| format!("{} is {n:.1}", b.split(':').next().unwrap_or(b)))
            .collect();
        if !thin.is_empty() {
            write!(
                f,
                "\nnote: {} spacings thick (under {THIN_BODY_SPACINGS}): a body moved by the fluid this thin takes more drag than at a fine spacing (one towed 4, 8 and 16 spacings thick took 1.57, 1.23 and 1.09 times the drag extrapolated to a fine spacing); refine the spacing, or prescribe its motion by a law",
                thin.join(", ")
            )?;
        }
        Ok(())
    }
}
