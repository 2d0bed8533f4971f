//! The pair lists refreshed from Verlet candidates (`slidewave_core::skin`) against a walk of
//! the cell grids at the same positions, step by step: the same pairs with the same values to
//! the bit, in 2D and 3D, f32 and f64, with and without a periodic seam.

use slidewave_core::pairs::PairList;
use slidewave_core::scene::{
    Aabb, DomainWall, FluidMaterial, FluidRegion, Numerics, OutputSettings, RegionShape, Scene,
};
use slidewave_core::{Real, Simulation, build};

/// A dam break in the corner of a tank 0.6 m long, in `dim` dimensions, with walls on
/// every side but the top; with `periodic` the long axis has no walls and wraps.
pub(crate) fn tank(dim: usize, periodic: bool) -> Scene {
    let mut hi = vec![0.3; dim];
    hi[0] = 0.6;
    hi[dim - 1] = 0.4;
    let mut col = hi.clone();
    // The periodic tank's water is a layer along its whole length, across the seam.
    col[0] = if periodic { 0.6 } else { 0.2 };
    col[dim - 1] = 0.25;
    let mut gravity = vec![0.0; dim];
    gravity[dim - 1] = -9.81;
    let domain_walls = (0..dim)
        .flat_map(|axis| {
            [false, true]
                .into_iter()
                .filter(move |&upper| !((axis == dim - 1 && upper) || (periodic && axis == 0)))
                .map(move |upper| DomainWall { axis, upper })
        })
        .collect();
    let mut wrap = vec![false; dim];
    wrap[0] = periodic;
    Scene {
        name: "skin".into(),
        dimension: dim,
        spacing: if dim == 2 { 0.01 } else { 0.02 },
        duration: 1.0,
        gravity,
        domain: Aabb::new(&vec![0.0; dim], &hi),
        periodic: wrap,
        pressure_gradient: Vec::new(),
        fluids: vec![FluidMaterial::water()],
        regions: vec![FluidRegion {
            material: 0,
            shape: RegionShape::Box(Aabb::new(&vec![0.0; dim], &col)),
        }],
        domain_walls,
        walls: Vec::new(),
        bodies: Vec::new(),
        numerics: Numerics::default(),
        output: OutputSettings::default(),
    }
}

/// Every particle's pairs as a sorted list of (neighbour, x_ab and F_ab to the bit), x_ab
/// taken with each pair's periodic image as the list keeps it: the fluid `xs` with `others`.
fn pair_sets<T: Real, const D: usize>(
    list: &PairList<T, D>,
    xs: &[slidewave_core::real::Vector<T, D>],
    others: &[slidewave_core::real::Vector<T, D>],
) -> Vec<Vec<(u32, Vec<u64>)>> {
    (0..list.len())
        .map(|a| {
            let mut v: Vec<(u32, Vec<u64>)> = list
                .of(a, xs[a], others)
                .map(|p| {
                    let bits =
                        p.r.iter()
                            .chain([&p.dist(), &p.f])
                            .map(|c| c.to_f64().to_bits())
                            .collect();
                    (p.other, bits)
                })
                .collect();
            v.sort();
            v
        })
        .collect()
}

/// After every step the lists refreshed from the candidates hold exactly the pairs that
/// the grid walk finds at the same positions, with the same values to the bit, while
/// the candidates are gathered at no more than one step in four. With `periodic` the
/// water flows across the seam, so that candidates' image shifts are tried.
fn refreshed_lists_are_the_walks<T: Real, const D: usize>(periodic: bool, steps: u64) {
    let scene = tank(D, periodic);
    let mut sim: Simulation<T, D> = build(&scene).expect("builds");
    if periodic {
        for v in &mut sim.fluid.vel {
            v[0] = T::of(2.0);
        }
    }
    let start = sim.candidate_gathers().expect("a skin by default");
    let mut x0 = vec![0.0; sim.fluid.len()];
    for (id, x) in sim.fluid.id.iter().zip(&sim.fluid.pos) {
        x0[*id as usize] = x[0].to_f64();
    }
    for _ in 0..steps {
        sim.step(f64::INFINITY).expect("healthy");
        let (inner, contact) = sim.walked_pair_lists();
        let (refreshed, refreshed_contact) = sim.pair_lists();
        assert_eq!(
            pair_sets(refreshed, &sim.fluid.pos, &sim.fluid.pos),
            pair_sets(&inner, &sim.fluid.pos, &sim.fluid.pos),
            "fluid pairs, step {}",
            sim.steps
        );
        assert_eq!(
            pair_sets(refreshed_contact, &sim.fluid.pos, &sim.walls.pos),
            pair_sets(&contact, &sim.fluid.pos, &sim.walls.pos),
            "wall pairs, step {}",
            sim.steps
        );
    }
    let gathers = sim.candidate_gathers().expect("a skin") - start;
    // A particle half the period behind where it started has wrapped.
    let wrapped = sim
        .fluid
        .id
        .iter()
        .zip(&sim.fluid.pos)
        .filter(|(id, x)| x[0].to_f64() < x0[**id as usize] - 0.3)
        .count();
    eprintln!(
        "{D}D {} periodic {periodic}: {gathers} gathers in {steps} steps, {wrapped} particles across the seam",
        T::NAME
    );
    assert!(
        gathers >= 1 && gathers * 4 <= steps,
        "{gathers} gathers in {steps} steps"
    );
    assert_eq!(wrapped > 0, periodic, "{wrapped} particles wrapped");
}

#[test]
fn refreshed_lists_are_the_walks_lists() {
    refreshed_lists_are_the_walks::<f64, 2>(false, 300);
    refreshed_lists_are_the_walks::<f32, 2>(false, 300);
    refreshed_lists_are_the_walks::<f64, 2>(true, 300);
    refreshed_lists_are_the_walks::<f32, 2>(true, 300);
    refreshed_lists_are_the_walks::<f64, 3>(false, 120);
    refreshed_lists_are_the_walks::<f32, 3>(true, 60);
}
