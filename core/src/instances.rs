//! The solver compiled once: non-generic entry points for each supported precision and
//! dimension (f32 and f64, 2D and 3D), which the generic API forwards to.
//!
//! An optimised build does not share a generic function's machine code between crates
//! (rustc's `share-generics` is off above opt-level 1), so every crate that called
//! `build::<f64, 2>` or `Simulation::<f64, 2>::step` compiled the whole solver again: in a
//! release build from scratch the command line took 181 s and the test suite 166 s of
//! compiler time, the language's fuzz test 40 s (2 cores). The functions here are not
//! generic, so they are compiled in this crate alone and the others link to them. The generic [`crate::build`], [`Simulation::prime`],
//! [`Simulation::step`] and [`crate::runner::run`] only pick one of them by the types' ids:
//! the same code runs, so the results are the same to the bit.
//!
//! The core's own unit tests are compiled without these instances (`cfg(test)`): there the
//! generic functions call the solver directly, so that test build compiles only what its tests
//! use. Tests that build or step a simulation belong in the suite (`tests/tests/suite/`),
//! which links to the instances; otherwise the core's test build compiles the solver again.

use crate::build::BuildError;
use crate::health::HealthError;
use crate::io::run_json::RunReport;
use crate::real::Real;
use crate::runner::{Progress, RunError, RunOptions};
use crate::scene::Scene;
use crate::sim::Simulation;
#[cfg(not(test))]
use std::any::{Any, TypeId};

/// The progress callback of a run.
type ProgressFn<'a> = &'a mut (dyn FnMut(&Progress) + Send);

/// Defines, for one entry point, its four non-generic instances and the generic function
/// that picks among them. `#[inline(never)]` keeps their bodies (and the generic solver they
/// call) out of the calling crates.
macro_rules! forward {
    (
        $(#[$doc:meta])*
        fn $name:ident(sim $(, $arg:ident: $ty:ty)*) $(-> $ret:ty)? => $func:path;
        [$f32_2:ident, $f64_2:ident, $f32_3:ident, $f64_3:ident]
    ) => {
        #[cfg(not(test))]
        #[inline(never)]
        fn $f32_2(sim: &mut Simulation<f32, 2> $(, $arg: $ty)*) $(-> $ret)? {
            $func(sim $(, $arg)*)
        }
        #[cfg(not(test))]
        #[inline(never)]
        fn $f64_2(sim: &mut Simulation<f64, 2> $(, $arg: $ty)*) $(-> $ret)? {
            $func(sim $(, $arg)*)
        }
        #[cfg(not(test))]
        #[inline(never)]
        fn $f32_3(sim: &mut Simulation<f32, 3> $(, $arg: $ty)*) $(-> $ret)? {
            $func(sim $(, $arg)*)
        }
        #[cfg(not(test))]
        #[inline(never)]
        fn $f64_3(sim: &mut Simulation<f64, 3> $(, $arg: $ty)*) $(-> $ret)? {
            $func(sim $(, $arg)*)
        }

        $(#[$doc])*
        #[cfg(not(test))]
        pub(crate) fn $name<T: Real, const D: usize>(
            sim: &mut Simulation<T, D> $(, $arg: $ty)*
        ) $(-> $ret)? {
            let any: &mut dyn Any = sim;
            if let Some(s) = any.downcast_mut::<Simulation<f32, 2>>() {
                return $f32_2(s $(, $arg)*);
            }
            if let Some(s) = any.downcast_mut::<Simulation<f64, 2>>() {
                return $f64_2(s $(, $arg)*);
            }
            if let Some(s) = any.downcast_mut::<Simulation<f32, 3>>() {
                return $f32_3(s $(, $arg)*);
            }
            if let Some(s) = any.downcast_mut::<Simulation<f64, 3>>() {
                return $f64_3(s $(, $arg)*);
            }
            unsupported::<T, D>()
        }

        $(#[$doc])*
        #[cfg(test)]
        pub(crate) fn $name<T: Real, const D: usize>(
            sim: &mut Simulation<T, D> $(, $arg: $ty)*
        ) $(-> $ret)? {
            $func(sim $(, $arg)*)
        }
    };
}

forward! {
    /// [`Simulation::step`].
    fn step(sim, t_end: f64) -> Result<f64, Box<HealthError>> => Simulation::step_here;
    [step_f32_2, step_f64_2, step_f32_3, step_f64_3]
}

forward! {
    /// [`Simulation::prime`].
    fn prime(sim) => Simulation::prime_here;
    [prime_f32_2, prime_f64_2, prime_f32_3, prime_f64_3]
}

forward! {
    /// [`crate::runner::run`].
    fn run(sim, opts: &RunOptions, progress: ProgressFn<'_>) -> Result<RunReport, RunError> => crate::runner::run_here;
    [run_f32_2, run_f64_2, run_f32_3, run_f64_3]
}

#[cfg(not(test))]
#[inline(never)]
fn build_f32_2(scene: &Scene) -> Result<Simulation<f32, 2>, BuildError> {
    crate::build::build_here(scene)
}
#[cfg(not(test))]
#[inline(never)]
fn build_f64_2(scene: &Scene) -> Result<Simulation<f64, 2>, BuildError> {
    crate::build::build_here(scene)
}
#[cfg(not(test))]
#[inline(never)]
fn build_f32_3(scene: &Scene) -> Result<Simulation<f32, 3>, BuildError> {
    crate::build::build_here(scene)
}
#[cfg(not(test))]
#[inline(never)]
fn build_f64_3(scene: &Scene) -> Result<Simulation<f64, 3>, BuildError> {
    crate::build::build_here(scene)
}

/// [`crate::build`]. A dimension other than 2 or 3 is refused as the scene's would be.
#[cfg(not(test))]
pub(crate) fn build<T: Real, const D: usize>(
    scene: &Scene,
) -> Result<Simulation<T, D>, BuildError> {
    type Out<T, const D: usize> = Result<Simulation<T, D>, BuildError>;
    let built = if is::<T, D, f32, 2>() {
        cast::<_, Out<T, D>>(build_f32_2(scene))
    } else if is::<T, D, f64, 2>() {
        cast(build_f64_2(scene))
    } else if is::<T, D, f32, 3>() {
        cast(build_f32_3(scene))
    } else if is::<T, D, f64, 3>() {
        cast(build_f64_3(scene))
    } else {
        None
    };
    built.unwrap_or(Err(BuildError::Dimension {
        scene: scene.dimension,
        solver: D,
    }))
}

/// [`crate::build`].
#[cfg(test)]
pub(crate) fn build<T: Real, const D: usize>(
    scene: &Scene,
) -> Result<Simulation<T, D>, BuildError> {
    crate::build::build_here(scene)
}

/// Whether `Simulation<T, D>` is `Simulation<U, E>`.
#[cfg(not(test))]
fn is<T: Real, const D: usize, U: Real, const E: usize>() -> bool {
    TypeId::of::<Simulation<T, D>>() == TypeId::of::<Simulation<U, E>>()
}

/// `x` as a `Y`, when `X` is `Y` (None otherwise).
#[cfg(not(test))]
fn cast<X: 'static, Y: 'static>(x: X) -> Option<Y> {
    let mut slot = Some(x);
    (&mut slot as &mut dyn Any)
        .downcast_mut::<Option<Y>>()
        .and_then(Option::take)
}

/// A simulation of a type that [`build`] never makes: `Real` is f32 or f64 and `build`
/// refuses other dimensions, so no caller reaches this.
#[cfg(not(test))]
fn unsupported<T: Real, const D: usize>() -> ! {
    unreachable!(
        "the solver is instantiated for f32 and f64 in 2D and 3D, not {} in {D}D",
        T::NAME
    )
}
