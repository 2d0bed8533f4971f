//! Physics passes. Each pass is a gather loop: every particle sums over its own neighbours and
//! writes only its own output, so results do not depend on the thread count.
//!
//! Vocabulary (after SPHinXsys): "inner" pairs are fluid-fluid, "contact" pairs are fluid-wall.

pub mod body_force;
pub mod continuity;
pub mod dummy_walls;
pub mod implicit_viscosity;
pub mod momentum;
pub mod pair;
pub mod shifting;
pub mod strain_rate;

use crate::grid::CellGrid;
use crate::pairs::PairList;
use crate::real::{Real, Vector};

/// Calls a pass with each of its runtime switches turned into a const generic argument: the
/// one place where the model plan's choices become compiled variants of a pass.
///
/// `const_dispatch!(momentum::run::<T, K, D>[mode => [0, 1, 2], dummy => [true, false]](args))`
/// compiles `momentum::run::<T, K, D, M, W>` for every listed pair of constants and calls the
/// one whose constants equal the switches' values (the last constant of a list takes any value
/// the others do not match). A new switch of a pass is one more entry in its list.
macro_rules! const_dispatch {
    ($($f:ident)::+ ::<$($t:tt),*> [$($switches:tt)*] $args:tt) => {
        $crate::physics::const_dispatch!(@next [$($f)::+] [$($t),*] [] [$($switches)*] $args)
    };
    (@next [$($f:ident)::+] [$($t:tt),*] [$($c:expr),*] [] $args:tt) => {
        $($f)::+ ::<$($t,)* $({ $c },)*> $args
    };
    (@next $f:tt $t:tt $c:tt [$v:expr => [$($k:expr),+] $(, $($rest:tt)*)?] $args:tt) => {{
        let switch = $v;
        $crate::physics::const_dispatch!(@pick switch $f $t $c [$($k),+] [$($($rest)*)?] $args)
    }};
    (@pick $v:ident $f:tt $t:tt [$($c:expr),*] [$only:expr] $rest:tt $args:tt) => {{
        let _ = $v;
        $crate::physics::const_dispatch!(@next $f $t [$($c,)* $only] $rest $args)
    }};
    (@pick $v:ident $f:tt $t:tt [$($c:expr),*] [$first:expr, $($more:expr),+] $rest:tt $args:tt) => {
        if $v == $first {
            $crate::physics::const_dispatch!(@next $f $t [$($c,)* $first] $rest $args)
        } else {
            $crate::physics::const_dispatch!(@pick $v $f $t [$($c),*] [$($more),+] $rest $args)
        }
    };
}
pub(crate) use const_dispatch;

/// The fluid-fluid ("inner") relation a pass walks: the fluid's fields, the neighbour grid
/// they were last sorted into, and the pairs found at these positions (`pairs`). The passes
/// that run at the step's positions read `pairs`; those that walk from another set (walls,
/// bodies, gauges) or before the list is built walk `grid`.
#[derive(Clone, Copy)]
pub struct Inner<'a, T: Real, const D: usize> {
    /// The fluid particles.
    pub fluid: FluidView<'a, T, D>,
    /// Their neighbour grid.
    pub grid: &'a CellGrid<T, D>,
    /// Every fluid particle's fluid neighbours, itself left out.
    pub pairs: &'a PairList<T, D>,
}

/// The fluid-wall ("contact") relation a pass walks: the wall particles' fields (static walls
/// and bodies), their neighbour grid, and every fluid particle's wall neighbours.
#[derive(Clone, Copy)]
pub struct Contact<'a, T: Real, const D: usize> {
    /// The wall particles.
    pub walls: WallView<'a, T, D>,
    /// Their neighbour grid.
    pub grid: &'a CellGrid<T, D>,
    /// Every fluid particle's wall neighbours.
    pub pairs: &'a PairList<T, D>,
}

/// Read-only view of the fluid fields a pass needs.
#[derive(Clone, Copy)]
pub struct FluidView<'a, T: Real, const D: usize> {
    /// Positions.
    pub pos: &'a [Vector<T, D>],
    /// Velocities.
    pub vel: &'a [Vector<T, D>],
    /// Densities.
    pub rho: &'a [T],
    /// Pressures.
    pub pres: &'a [T],
    /// Masses.
    pub mass: &'a [T],
    /// Volumes m / rho.
    pub vol: &'a [T],
    /// Dynamic viscosities.
    pub visc: &'a [T],
    /// Material indices.
    pub material: &'a [u16],
    /// On the free surface at the last continuity pass (particle shifting; all false when
    /// shifting is off).
    pub surface: &'a [bool],
    /// The shift of the last drift over its dt (particle shifting; zeros otherwise).
    pub moved: &'a [Vector<T, D>],
}

/// Read-only view of the wall fields a pass needs.
#[derive(Clone, Copy)]
pub struct WallView<'a, T: Real, const D: usize> {
    /// Positions.
    pub pos: &'a [Vector<T, D>],
    /// Wall velocities.
    pub vel: &'a [Vector<T, D>],
    /// Masses.
    pub mass: &'a [T],
    /// Volumes m / rho.
    pub vol: &'a [T],
    /// Extrapolated pressures (dummy model).
    pub pres: &'a [T],
    /// Densities.
    pub rho: &'a [T],
    /// Velocities for the viscous term.
    pub vel_visc: &'a [Vector<T, D>],
    /// Unit wall normals into the fluid (zero for body particles).
    pub normal: &'a [Vector<T, D>],
}

/// Minimum number of particles per rayon task: large enough to amortise scheduling, small
/// enough that the last tasks of a pass leave no thread idle for long (64 rather than 256:
/// the 2D bench at 0.02 m on two threads ran 3.25-3.39 s against 3.64-3.70 s, one thread
/// 1-3% slower).
pub const MIN_CHUNK: usize = 64;

#[cfg(test)]
mod tests {
    fn variant<T, const MODE: u8, const ON: bool>(tag: T) -> (T, u8, bool) {
        (tag, MODE, ON)
    }

    #[test]
    fn const_dispatch_calls_the_variant_of_the_switches() {
        for mode in [0u8, 1, 2] {
            for on in [false, true] {
                let got =
                    const_dispatch!(variant::<u32>[mode => [0, 1, 2], on => [false, true]](7));
                assert_eq!(got, (7, mode, on));
            }
        }
        // A value outside the list takes the last constant.
        let got = const_dispatch!(variant::<u32>[9u8 => [0, 1], true => [true]](1));
        assert_eq!(got, (1, 1, true));
    }
}
