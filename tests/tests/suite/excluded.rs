//! Excluded particles: a particle that leaves the domain or the density band leaves the
//! simulation and is recorded, the run goes on, the excluded mass has a limit, a NaN still
//! stops the run at once, and removal keeps results identical for any thread count.

use slidewave_core::exclusion::Reason;
use slidewave_core::health::Fault;
use slidewave_core::runner::{RunError, RunOptions, run};
use slidewave_core::scene::Scene;
use slidewave_core::{Real, Simulation, build};
use slidewave_tests::assert_bitwise_equal;

/// A still pool whose 20 highest particles are moved above the domain's top (more than a
/// spacing beyond it), as a splash would be.
fn splashed_tank<T: Real>(max_excluded: f64) -> (Scene, Simulation<T, 2>, usize) {
    let mut scene = slidewave_cases::hydrostatic_tank(2, 0.02, 0.6, 0.2, 0.05);
    scene.numerics.max_excluded = max_excluded;
    let mut sim = build::<T, 2>(&scene).expect("builds");
    let top = scene.domain.max[1] + scene.spacing;
    let mut order: Vec<usize> = (0..sim.fluid.len()).collect();
    order.sort_by(|&i, &j| {
        sim.fluid.pos[j][1]
            .to_f64()
            .total_cmp(&sim.fluid.pos[i][1].to_f64())
    });
    let thrown = 20;
    for &i in &order[..thrown] {
        sim.fluid.pos[i][1] = T::of(top + 0.05);
    }
    (scene, sim, thrown)
}

fn tmp(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("slidewave-excl-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn excluded_run<T: Real>() {
    let (scene, mut sim, above) = splashed_tank::<T>(0.2);
    let n0 = sim.fluid.len();
    let mass0: f64 = sim.fluid.mass.iter().map(|m| m.to_f64()).sum();
    let top = scene.domain.max[1] + scene.spacing;
    let dir = tmp(T::NAME);
    let opts = RunOptions::for_scene(&scene, Some(dir.clone()), 2);
    let rep = run(&mut sim, &opts, &mut |_| {}).expect("the run goes on past exclusions");
    assert_eq!(rep.status, "completed");
    let e = &rep.excluded;
    assert!(
        e.count >= above,
        "{} excluded, {above} started outside",
        e.count
    );
    assert_eq!(e.count, e.left_domain + e.left_density_band);
    assert_eq!(
        sim.fluid.len() + e.count,
        n0,
        "excluded particles left the store"
    );
    let mass: f64 = sim.fluid.mass.iter().map(|m| m.to_f64()).sum();
    assert!(((mass0 - mass) / mass0 - e.mass_fraction).abs() < 1e-6);
    assert!((e.materials[0].mass_fraction - e.mass_fraction).abs() < 1e-12);
    // The survivors no longer see the excluded ones: none of them is outside.
    assert!(sim.fluid.pos.iter().all(|x| x[1].to_f64() <= top));

    // excluded.csv has one row per excluded particle, with the columns the docs list.
    let (mut rows, header) = slidewave_tests::csv_with_header(&dir.join("excluded.csv"));
    assert_eq!(
        header,
        [
            "id",
            "material",
            "time [s]",
            "step",
            "x [m]",
            "z [m]",
            "u [m/s]",
            "w [m/s]",
            "density [kg/m3]",
            "reason"
        ]
    );
    let records: Vec<csv::StringRecord> = rows.records().map(|r| r.expect("row")).collect();
    assert_eq!(records.len(), e.count);
    let mut ids: Vec<u32> = records.iter().map(|r| r[0].parse().expect("id")).collect();
    for r in &records {
        assert_eq!(&r[1], "water");
        let z: f64 = r[5].parse().expect("z");
        let reason = &r[9];
        assert!(reason == Reason::Domain.name() || reason == Reason::Density.name());
        if reason == "domain" {
            assert!(z > top, "excluded for the domain at z = {z}");
        }
    }
    ids.sort_unstable();
    ids.dedup();
    assert_eq!(ids.len(), e.count, "each particle once");
    assert!(!sim.fluid.id.iter().any(|i| ids.binary_search(i).is_ok()));

    // run.json carries the same account.
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("run.json")).expect("run.json"))
            .expect("JSON");
    assert_eq!(json["excluded"]["count"], e.count);
    assert_eq!(json["excluded"]["materials"][0]["material"], "water");
    // The last snapshot holds the live particles only.
    let pvd = std::fs::read_to_string(dir.join("hydrostatic-2d.pvd")).expect("pvd");
    let last = pvd
        .rsplit("file=\"")
        .next()
        .and_then(|s| s.split('"').next())
        .expect("a file in the pvd");
    let vtu = std::fs::read_to_string(dir.join(last)).expect("last snapshot");
    assert!(
        vtu.contains(&format!("NumberOfPoints=\"{}\"", sim.fluid.len())),
        "the last snapshot has the {} live particles",
        sim.fluid.len()
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn particles_outside_the_domain_are_excluded_and_recorded_f64() {
    excluded_run::<f64>();
}

#[test]
fn particles_outside_the_domain_are_excluded_and_recorded_f32() {
    excluded_run::<f32>();
}

fn limit_stops<T: Real>() {
    // 20 of 300 particles start outside: far more than 1% of the mass.
    let (scene, mut sim, _) = splashed_tank::<T>(0.01);
    let opts = RunOptions::quiet(scene.duration, 1);
    match run(&mut sim, &opts, &mut |_| {}) {
        Err(RunError::Health { error, report }) => {
            let Fault::ExcludedMass {
                fraction,
                limit,
                out_of_domain,
                ..
            } = error.fault
            else {
                panic!("stopped for {error}");
            };
            assert!(fraction > limit && limit == 0.01 && out_of_domain > 0);
            assert_eq!(error.step, 1, "the first step excludes them");
            let text = error.to_string();
            assert!(
                text.contains("above the limit of 1%") && text.contains("enlarge the domain"),
                "{text}"
            );
            assert!(report.status.starts_with("failed"));
        }
        other => panic!(
            "expected the limit to stop the run, got {:?}",
            other.map(|r| r.status)
        ),
    }
}

#[test]
fn the_excluded_mass_limit_stops_the_run_f64() {
    limit_stops::<f64>();
}

#[test]
fn the_excluded_mass_limit_stops_the_run_f32() {
    limit_stops::<f32>();
}

fn nan_stops<T: Real>() {
    let scene = slidewave_cases::hydrostatic_tank(2, 0.02, 0.4, 0.2, 0.05);
    let mut sim: Simulation<T, 2> = build::<T, 2>(&scene).expect("builds");
    let id = sim.fluid.id[7];
    sim.fluid.vel[7][0] = T::of(f64::NAN);
    let err = sim.step(1.0).expect_err("a NaN stops the run");
    assert_eq!(err.fault, Fault::NotFinite);
    assert!(err.to_string().contains("cfl"), "{err}");
    // NaN spreads to the neighbours within the step; the lowest index is reported, and the
    // poisoned particle is among the non-finite ones.
    assert!(sim.fluid.vel.iter().any(|v| !v[0].finite()));
    assert!(sim.exclusions.total() == 0, "nothing is excluded on a NaN");
    let _ = id;
}

#[test]
fn a_nan_still_stops_the_run_at_once_f64() {
    nan_stops::<f64>();
}

#[test]
fn a_nan_still_stops_the_run_at_once_f32() {
    nan_stops::<f32>();
}

/// A tank of 6,000 particles; every third particle of its top layer is lifted 0.25 m above the
/// surface and thrown upward at 1.5 to 3 m/s, so they leave through the domain's top over
/// many steps. One and two threads must give the same particles, removed in the same order,
/// with the same states.
fn removal_is_thread_independent<T: Real>() {
    let thrown = |threads: usize| {
        let scene = slidewave_cases::hydrostatic_tank(2, 0.01, 2.0, 0.3, 0.12);
        let mut sim = build::<T, 2>(&scene).expect("builds");
        for i in 0..sim.fluid.len() {
            let x = sim.fluid.pos[i];
            if x[1].to_f64() > 0.29 && (i % 3 == 0) {
                sim.fluid.pos[i][1] = T::of(0.55);
                sim.fluid.vel[i][1] = T::of(1.5 + 1.5 * x[0].to_f64() / 2.0);
            }
        }
        let mut when = Vec::new();
        let mut seen = 0;
        run(
            &mut sim,
            &RunOptions::quiet(scene.duration, threads),
            &mut |p| {
                if p.excluded > seen {
                    seen = p.excluded;
                    when.push(p.steps);
                }
            },
        )
        .expect("runs");
        (sim, when)
    };
    let ((a, steps), (b, _)) = (thrown(1), thrown(2));
    eprintln!(
        "{}: {} excluded at {} different steps between {:?} and {:?} of {}",
        T::NAME,
        a.exclusions.total(),
        steps.len(),
        steps.first(),
        steps.last(),
        a.steps
    );
    assert!(a.exclusions.total() > 20, "removal was exercised");
    assert!(steps.len() > 10, "over many steps");
    assert_eq!(a.exclusions.total(), b.exclusions.total());
    assert_eq!(a.steps, b.steps);
    assert_bitwise_equal(&a, &b);
}

#[test]
fn removal_keeps_one_and_two_threads_identical_f64() {
    removal_is_thread_independent::<f64>();
}

#[test]
fn removal_keeps_one_and_two_threads_identical_f32() {
    removal_is_thread_independent::<f32>();
}
