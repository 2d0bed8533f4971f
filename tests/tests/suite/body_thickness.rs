//! A body's thickness in spacings, as the plan prints it, and the plan's note on a body moved
//! by the fluid that is too thin for its drag (`plan::THIN_BODY_SPACINGS`).

use slidewave_cases::hydrostatic_tank;
use slidewave_core::scene::{BodyMotion, PrescribedLaw, RegionShape, RigidBody, Scene};
use slidewave_core::shapes::Aabb;
use slidewave_core::{Real, build};

const DP: f64 = 0.02;

/// A 2D tank of still water (1 m wide, 0.8 m deep) with one body, `name`, of `shape`.
fn tank_2d(name: &str, shape: RegionShape, motion: BodyMotion) -> Scene {
    let mut s = hydrostatic_tank(2, DP, 1.0, 0.8, 0.05);
    s.bodies.push(RigidBody {
        name: name.into(),
        density: 2000.0,
        shape,
        motion,
    });
    s
}

/// A rectangle `thick` m thick and 0.4 m long, centred at (0.5, 0.4) m, its length turned
/// `angle` radians from the x axis.
fn plate(thick: f64, angle: f64) -> RegionShape {
    let (c, s) = (angle.cos(), angle.sin());
    let corners = [(-0.2, -0.5), (0.2, -0.5), (0.2, 0.5), (-0.2, 0.5)];
    RegionShape::Polygon(
        corners
            .iter()
            .map(|&(u, v)| {
                let v = v * thick;
                [0.5 + u * c - v * s, 0.4 + u * s + v * c]
            })
            .collect(),
    )
}

fn held() -> BodyMotion {
    BodyMotion::Prescribed {
        direction: vec![1.0, 0.0],
        law: PrescribedLaw::Series {
            time: vec![0.0, 1.0],
            displacement: vec![0.0, 0.0],
        },
    }
}

/// (thickness in spacings, the plan as printed) of the scene's only body.
fn read<T: Real, const D: usize>(scene: &Scene) -> (f64, String) {
    let sim = build::<T, D>(scene).expect("builds");
    (sim.plan.body_spacings[0], sim.plan.to_string())
}

fn thickness_and_note<T: Real>() {
    // A box 5 spacings thick on the lattice: exactly 5 (each particle stands for a spacing).
    let thin_box = RegionShape::Box(Aabb::new(&[0.3, 0.34], &[0.7, 0.44]));
    let (n, plan) = read::<T, 2>(&tank_2d("slab", thin_box.clone(), BodyMotion::Free));
    assert!((n - 5.0).abs() < 1e-9, "{n}");
    assert!(
        plan.contains("slab: free rigid motion, 5.0 spacings thick"),
        "{plan}"
    );
    assert!(
        plan.contains("note: slab is 5.0 spacings thick (under 8)"),
        "{plan}"
    );
    // The same body held by a law: its thickness, but no note (the fluid does not move it).
    let (_, plan) = read::<T, 2>(&tank_2d("slab", thin_box, held()));
    assert!(
        plan.contains("5.0 spacings thick") && !plan.contains("note:"),
        "{plan}"
    );
    // Thick enough: 10 spacings, no note.
    let thick = RegionShape::Box(Aabb::new(&[0.3, 0.3], &[0.7, 0.5]));
    let (n, plan) = read::<T, 2>(&tank_2d("slab", thick, BodyMotion::Free));
    assert!(
        (n - 10.0).abs() < 1e-9 && !plan.contains("note:"),
        "{n} {plan}"
    );
    // At an angle to the lattice the particles give the thickness to within a spacing.
    for deg in [20.0f64, 30.0, 45.0] {
        let (n, _) = read::<T, 2>(&tank_2d("plate", plate(0.1, deg.to_radians()), held()));
        assert!((n - 5.0).abs() <= 1.0, "{deg} deg: {n}");
    }
}

#[test]
fn a_thin_body_reads_its_thickness_and_gets_the_note_f64() {
    thickness_and_note::<f64>();
}

#[test]
fn a_thin_body_reads_its_thickness_and_gets_the_note_f32() {
    thickness_and_note::<f32>();
}

/// The Enet & Grilli mound (T = 0.082 m, on a 15 degree slope) at 0.03 m: the thinnest axis is
/// the slope's normal, and the particles give T / dp = 2.7 to within a spacing.
fn mound_3d<T: Real>() {
    let mut s = hydrostatic_tank(3, 0.03, 0.9, 0.4, 0.05);
    s.bodies.push(RigidBody {
        name: "slide".into(),
        density: 2400.0,
        shape: RegionShape::SechMound {
            centre: [0.45, 0.45, 0.1],
            size: [0.395, 0.68, 0.082],
            cutoff: 0.717,
            pitch: 15f64.to_radians(),
        },
        motion: BodyMotion::Free,
    });
    let (n, plan) = read::<T, 3>(&s);
    assert!((n - 0.082 / 0.03).abs() <= 1.0, "{n}");
    assert!(plan.contains("note: slide is"), "{plan}");
}

#[test]
fn the_enet_grilli_mound_reads_its_thickness_f64() {
    mound_3d::<f64>();
}

#[test]
fn the_enet_grilli_mound_reads_its_thickness_f32() {
    mound_3d::<f32>();
}
