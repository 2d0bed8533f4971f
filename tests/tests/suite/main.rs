//! slidewave's end-to-end and validation tests, one module per case. They are one test binary
//! so that the test runner keeps both cores busy to the end. Tests that need a simulation live
//! here rather than in the core's unit tests: the core's test build compiles the generic solver
//! again for every type its tests use, where this binary links to the core's compiled
//! instances (`core/src/instances.rs`).
//!
//! Run one module with `cargo test --release -p slidewave-tests --test suite MODULE::`, the long
//! runs with `-- --ignored`.

mod arrest;
mod bingham;
mod body_thickness;
mod body_viscous;
mod buchner;
mod bundled;
mod checkpoint;
mod closed_tank;
mod dam_break;
mod domain_walls;
mod enet_grilli;
mod excluded;
mod granular;
mod hard_cases;
mod heinrich;
mod hydrostatic;
mod lock_exchange;
mod mixed;
mod multiphase;
mod nthmp;
mod nthmp_bm4;
mod nthmp_bm5;
mod output_faults;
mod poiseuille;
mod rigid_body;
mod rzadkiewicz;
mod scenarios;
mod slide_added_mass;
mod slide_law;
mod sliding_friction;
mod threads;
mod towed_drag;
mod verlet_lists;
mod vtk_readback;
mod walk_by_cell;
