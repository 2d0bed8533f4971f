//! slidewave-core: multiphase weakly-compressible SPH for submarine landslides and the waves
//! they raise, generic over the scalar (`f32`, `f64`) and the dimension (2, 3).
//!
//! Data flow: a [`scene::Scene`] (plain data, SI units, f64) is turned by
//! [`build::build`] into a [`sim::Simulation`], which [`runner::run`] advances while writing
//! VTK snapshots and `run.json`.

pub mod bodies;
pub mod build;
pub mod checkpoint;
pub mod eos;
pub mod exclusion;
pub mod gauges;
pub mod geometry;
pub mod grid;
pub mod health;
mod instances;
pub mod io;
pub mod kernel;
pub mod motion;
pub mod pairs;
pub mod particles;
pub mod phase_times;
pub mod physics;
pub mod plan;
pub mod real;
pub mod resolution;
pub mod runner;
pub mod scene;
pub mod shapes;
pub mod sim;
pub mod skin;
pub mod timestep;
pub mod walk;

pub use build::{BuildError, build};
pub use real::Real;
pub use scene::Scene;
pub use sim::Simulation;
