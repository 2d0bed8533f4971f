//! The one scalar bound of the core.
//!
//! Every numeric routine is generic over `T: Real`, which is implemented for `f32` and `f64`
//! only. The bound is `nalgebra::RealField` (arithmetic, `sqrt`, `powi`, comparisons; implies
//! `Send + Sync`) plus exact conversions to and from `f64`, the unit of the `Scene`.

use nalgebra::RealField;

/// Keeps `Real` to the two types the solver is compiled for (`crate::instances`).
mod sealed {
    pub trait Sealed {}
    impl Sealed for f32 {}
    impl Sealed for f64 {}
}

/// Scalar type of a simulation: `f32` or `f64` (sealed: no other type can implement it).
pub trait Real:
    sealed::Sealed + RealField + Copy + Default + std::fmt::Debug + std::fmt::Display + 'static
{
    /// Short name used in reports (`"f32"` or `"f64"`).
    const NAME: &'static str;

    /// Unit roundoff u = eps / 2: storing a value in this precision changes it by at most
    /// u |x| (round to nearest; Higham 2002, section 2.1).
    const UNIT_ROUNDOFF: f64;

    /// Converts an `f64` (scene value, literal) to this precision (round to nearest).
    fn of(x: f64) -> Self;

    /// Widens to `f64` for reports and output.
    fn to_f64(self) -> f64;

    /// Narrows to `f32` for compact output.
    fn to_f32(self) -> f32 {
        self.to_f64() as f32
    }

    /// True when neither NaN nor infinite.
    fn finite(self) -> bool {
        self.to_f64().is_finite()
    }
}

impl Real for f32 {
    const NAME: &'static str = "f32";
    const UNIT_ROUNDOFF: f64 = f32::EPSILON as f64 / 2.0;
    #[inline(always)]
    fn of(x: f64) -> Self {
        x as f32
    }
    #[inline(always)]
    fn to_f64(self) -> f64 {
        self as f64
    }
    #[inline(always)]
    fn finite(self) -> bool {
        self.is_finite()
    }
}

impl Real for f64 {
    const NAME: &'static str = "f64";
    const UNIT_ROUNDOFF: f64 = f64::EPSILON / 2.0;
    #[inline(always)]
    fn of(x: f64) -> Self {
        x
    }
    #[inline(always)]
    fn to_f64(self) -> f64 {
        self
    }
    #[inline(always)]
    fn finite(self) -> bool {
        self.is_finite()
    }
}

/// A D-dimensional vector of the simulation's scalar.
pub type Vector<T, const D: usize> = nalgebra::SVector<T, D>;

/// Converts an `f64` slice of length `D` (a scene point) to a `Vector<T, D>`.
///
/// Missing components are zero and extra ones are ignored; the scene validator has already
/// checked the length, so this never fails.
pub fn vector_from<T: Real, const D: usize>(p: &[f64]) -> Vector<T, D> {
    Vector::<T, D>::from_fn(|i, _| T::of(p.get(i).copied().unwrap_or(0.0)))
}
