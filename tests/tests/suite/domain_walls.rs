//! The domain walls the builder lays out: side walls up to where the fluid can reach (or the
//! domain top, or a given height), and every layer's normal pointing into the tank.

use slidewave_core::real::Vector;
use slidewave_core::scene::{
    Aabb, DomainWall, FluidMaterial, FluidRegion, Numerics, OutputSettings, RegionShape, Scene,
    WallHeight,
};
use slidewave_core::{BuildError, build};

/// A column `column` high in the corner of an open tank `top` high, walls on every side
/// but the top, in `dim` dimensions.
fn open_tank(dim: usize, top: f64, column: f64, wall_height: WallHeight) -> Scene {
    let mut hi = vec![0.6; dim];
    hi[dim - 1] = top;
    let mut col = vec![0.2; dim];
    col[dim - 1] = column;
    let mut gravity = vec![0.0; dim];
    gravity[dim - 1] = -9.81;
    let domain_walls = (0..dim)
        .flat_map(|axis| {
            [false, true]
                .into_iter()
                .filter(move |&upper| !(axis == dim - 1 && upper))
                .map(move |upper| DomainWall { axis, upper })
        })
        .collect();
    Scene {
        name: "tank".into(),
        dimension: dim,
        spacing: 0.05,
        duration: 0.1,
        gravity,
        domain: Aabb::new(&vec![0.0; dim], &hi),
        periodic: vec![false; dim],
        pressure_gradient: Vec::new(),
        fluids: vec![FluidMaterial::water()],
        regions: vec![FluidRegion {
            material: 0,
            shape: RegionShape::Box(Aabb::new(&vec![0.0; dim], &col)),
        }],
        domain_walls,
        walls: Vec::new(),
        bodies: Vec::new(),
        numerics: Numerics {
            wall_height,
            ..Numerics::default()
        },
        output: OutputSettings::default(),
    }
}

/// The height of the highest side-wall particle of the built `scene`, and the count of wall
/// particles.
fn highest_side_wall<const D: usize>(scene: &Scene) -> (f64, usize) {
    let sim = build::<f64, D>(scene).expect("builds");
    let (lo, hi) = (&scene.domain.min, &scene.domain.max);
    let side = |p: &Vector<f64, D>| (0..D - 1).any(|d| p[d] < lo[d] || p[d] > hi[d]);
    let top = sim
        .walls
        .pos
        .iter()
        .filter(|p| side(p))
        .map(|p| p[D - 1])
        .fold(f64::NEG_INFINITY, f64::max);
    (top, sim.walls.len())
}

/// The side walls stop at twice the column's height plus the wall depth, or at the
/// domain top when asked, or at a given height; a height below the water is refused.
fn side_walls_stop_where_the_fluid_can_reach<const D: usize>() {
    let (top, column) = (3.0, 0.5);
    let depth = open_tank(D, top, column, WallHeight::Reach)
        .resolution()
        .wall_depth();
    let (reach, n_reach) = highest_side_wall::<D>(&open_tank(D, top, column, WallHeight::Reach));
    let (full, n_full) = highest_side_wall::<D>(&open_tank(D, top, column, WallHeight::Top));
    let (set, _) = highest_side_wall::<D>(&open_tank(D, top, column, WallHeight::At(1.5)));
    // Lattice points sit at half spacings: the highest is within a spacing of the bound.
    let dp = 0.05;
    assert!(
        reach <= 2.0 * column + depth && reach > 2.0 * column + depth - dp,
        "{reach}"
    );
    assert!(full <= top + depth && full > top + depth - dp, "{full}");
    assert!(set <= 1.5 && set > 1.5 - dp, "{set}");
    assert!(n_reach < n_full, "{n_reach} >= {n_full}");
    // The estimate never goes past the domain's walls.
    let (low, _) = highest_side_wall::<D>(&open_tank(D, 0.8, column, WallHeight::Reach));
    assert!(low <= 0.8 + depth && low > 0.8 + depth - dp, "{low}");
    let below = open_tank(D, top, column, WallHeight::At(0.3));
    assert!(matches!(
        build::<f64, D>(&below),
        Err(BuildError::WallsBelowFluid { .. })
    ));
}

#[test]
fn side_walls_stop_where_the_fluid_can_reach_2d_and_3d() {
    side_walls_stop_where_the_fluid_can_reach::<2>();
    side_walls_stop_where_the_fluid_can_reach::<3>();
}

/// Every layer of a domain wall, the outer ones too, takes the normal of the face the
/// water sees; a corner particle takes one of the two.
#[test]
fn domain_wall_particles_point_into_the_tank() {
    // Still water 0.5 m deep in a tank 1 m wide, walls on three sides of the domain.
    let scene = Scene {
        name: "tank".into(),
        dimension: 2,
        spacing: 0.05,
        duration: 0.1,
        gravity: vec![0.0, -9.81],
        domain: Aabb::new(&[0.0, 0.0], &[1.0, 1.0]),
        periodic: vec![false, false],
        pressure_gradient: Vec::new(),
        fluids: vec![FluidMaterial::water()],
        regions: vec![FluidRegion {
            material: 0,
            shape: RegionShape::BelowLevel(0.5),
        }],
        domain_walls: vec![
            DomainWall {
                axis: 0,
                upper: false,
            },
            DomainWall {
                axis: 0,
                upper: true,
            },
            DomainWall {
                axis: 1,
                upper: false,
            },
        ],
        walls: Vec::new(),
        bodies: Vec::new(),
        numerics: Numerics::default(),
        output: OutputSettings::default(),
    };
    let sim = build::<f64, 2>(&scene).expect("builds");
    let (w, h) = (scene.domain.max[0], scene.domain.max[1]);
    let mut seen = [0usize; 3];
    for (p, n) in sim.walls.pos.iter().zip(&sim.walls.normal) {
        let want = match (p[0] < 0.0, p[0] > w, p[1] < 0.0) {
            (true, false, false) => [1.0, 0.0],
            (false, true, false) => [-1.0, 0.0],
            (false, false, true) => [0.0, 1.0],
            // Corners: either face's normal.
            _ => {
                assert!(
                    (n.norm() - 1.0).abs() < 1e-9 && n[1] >= 0.0,
                    "corner {p:?}: {n:?}"
                );
                continue;
            }
        };
        assert!(p[1] <= h + 1.0, "{p:?}");
        assert!(
            (n[0] - want[0]).abs() < 1e-9 && (n[1] - want[1]).abs() < 1e-9,
            "{p:?}: {n:?}"
        );
        seen[if want[1] > 0.0 {
            2
        } else if want[0] > 0.0 {
            0
        } else {
            1
        }] += 1;
    }
    assert!(seen.iter().all(|&c| c > 0), "{seen:?}");
}
