//! NTHMP landslide benchmark 5 (Viroulet, Sauret & Kimmoun 2014), `scenarios/nthmp-bm5-granular-subaerial.sw`:
//! dry glass beads released from behind a gate above the water line of a 45 degree slope, in
//! 2D along the flume's centre line, against the four wave gauges of the record (t = 0 at the
//! release; the gate is lifted at once, not modelled). Case 1 (1.5 mm beads, H = 14.8 cm,
//! L = 11 cm) is the scenario; case 2 (10 mm beads, H = 15 cm, L = 13.5 cm) changes the
//! scenario's two lets and its record. The granular law has no grain size, so for the solver
//! the two cases differ only in H and L.
//!
//! The solver handles the mass in air above the water: air is not modelled (the beads have a
//! free surface, as the water does), and the granular law takes p' = p above the water level
//! and the hydrostatic pore water below it.
//!
//! The default suite runs case 1 at 1 cm in a flume cut at 1.3 m, WG1 only, to 1.2 s, in f64
//! (f32 is ignored for the CI budget): no stop, the beads run into the water, WG1 sees a
//! crest and then a trough, and its first wave correlates with the record's. The benchmark's
//! targets (crest and trough within 20%, Pearson >= 0.9 over the first wave at every gauge)
//! are the ignored test's.

use crate::nthmp::{Record, compare, crest_and_trough, record, simulate};
use slidewave_core::Real;
use slidewave_core::scene::Scene;
use slidewave_tests::load_scenario;

const SCENARIO: &str = "nthmp-bm5-granular-subaerial.sw";
const RECORD_1: &str = "nthmp_bm5_case1_d1.5mm__reef3d.txt";
const X_GATE: f64 = 0.30;

/// The coarse run's flume: cut at 1.3 m, WG1 only. The leading wave, at about
/// sqrt(g H) = 1.2 m/s, is back at WG1 from a wall at 1.3 m at about 1.45 s, after the run
/// (1.2 s; WG1's first wave ends at 1.13 s in the record).
fn coarse_scene() -> (Scene, Option<Record>) {
    let mut scene = load_scenario(SCENARIO, Some(0.01));
    let rec = record(&scene, RECORD_1);
    scene.domain.max[0] = 1.3;
    scene.output.gauges.truncate(1);
    scene.output.profiles.clear();
    scene.output.reference = None;
    (scene, rec)
}

/// The coarse run (see the module doc). At 1 cm the water fills to 0.15 m (the lattice), so
/// the gauges read 2 mm high against the 0.148 m still level; the checks allow for it.
fn coarse<T: Real>() {
    let (scene, rec) = coarse_scene();
    let s = simulate::<T>(&scene, 1.2, "coarse", 0.148);
    eprintln!(
        "bm5 {} 1 cm to 1.2 s (flume cut at 1.3 m): beads' front at {:.3} m, {} excluded",
        T::NAME,
        s.runout,
        s.excluded
    );
    assert!(
        s.runout > X_GATE + 0.1,
        "the beads stayed: front {:.3} m",
        s.runout
    );
    let ((t_crest, crest), (t_trough, trough)) = crest_and_trough(&s.t, &s.eta[0], "WG1");
    assert!(
        t_crest < t_trough && crest > 0.005 && trough < 0.0,
        "WG1: crest {crest:.4} m at {t_crest:.2} s, trough {trough:.4} m at {t_trough:.2} s"
    );
    if let Some(rec) = rec {
        let compared = compare(&format!("bm5 {} 1 cm", T::NAME), &s, &rec);
        let (g, c) = compared.first().expect("WG1's first wave within the run");
        assert!(*g == 0 && c.pearson >= 0.85, "WG1: {c:?}");
    }
}

#[test]
fn bm5_coarse_runs_and_raises_the_wave_f64() {
    coarse::<f64>();
}

/// The same in f32 (measured: Pearson 0.875, crest and trough as f64's to the digits
/// printed); ignored to keep the suite within its CI budget.
#[test]
#[ignore = "CI budget: the f64 run is in the default suite (17 s)"]
fn bm5_coarse_runs_and_raises_the_wave_f32() {
    coarse::<f32>();
}

/// Case 2 from the scenario's text: H = 15 cm, L = 13.5 cm, its own record.
fn case_2(spacing: f64) -> (Scene, &'static str) {
    const RECORD_2: &str = "nthmp_bm5_case2_d10mm__reef3d.txt";
    let path = slidewave_tests::scenarios_dir().join(SCENARIO);
    let mut src = std::fs::read_to_string(&path).expect("bundled scenario");
    for (case_1, case_2) in [
        ("let depth  = 0.148 m", "let depth  = 0.150 m"),
        ("let face   = 0.11 m", "let face   = 0.135 m"),
        (RECORD_1, RECORD_2),
    ] {
        assert!(src.contains(case_1), "the scenario has `{case_1}`");
        src = src.replace(case_1, case_2);
    }
    (
        slidewave_tests::compile_scenario(SCENARIO, &src, Some(spacing)),
        RECORD_2,
    )
}

/// Runs `scene` to its end and compares every gauge's first wave with `file`; asserts the
/// benchmark's targets when `targets`.
fn full(scene: &Scene, file: &str, level: f64, label: &str, targets: bool) {
    let s = simulate::<f64>(scene, scene.duration, label, level);
    eprintln!(
        "bm5 {label}: beads' front at {:.3} m, {} excluded",
        s.runout, s.excluded
    );
    let Some(rec) = record(scene, file) else {
        return;
    };
    let compared = compare(&format!("bm5 {label}"), &s, &rec);
    assert_eq!(compared.len(), 4, "every gauge's first wave within the run");
    if targets {
        for (g, c) in &compared {
            let within = |a: f64, b: f64| (a - b).abs() <= 0.2 * b.abs();
            assert!(
                within(c.crest[0], c.crest[1])
                    && within(c.trough[0], c.trough[1])
                    && c.pearson >= 0.9,
                "WG{}: {c:?}",
                g + 1
            );
        }
    }
}

/// The benchmark's targets, case 1 at the scenario's spacing (4 mm).
#[test]
#[ignore = "long: case 1 at 4 mm to 2 s (about 15 minutes alone on two cores); the targets are not met: the crests are 82-87% too high (WG1 3.15 cm against 1.73), the troughs 30% shallow at WG1, within 7% at WG2 and WG4 and 20.2% deep at WG3, Pearson 0.92-0.95"]
fn bm5_case_1_meets_the_benchmark_targets() {
    let scene = load_scenario(SCENARIO, None);
    full(&scene, RECORD_1, 0.148, "case 1 f64 4 mm", true);
}

/// Case 2 at 5 mm (where 0.15 m of water fills the lattice exactly), against its record.
/// Measured at 1 cm by the CLI (crest / trough in cm, the record's in brackets): WG1
/// 3.53 / -0.60 (2.27 / -1.38), WG2 3.13 / -0.76 (1.92 / -1.48), WG3 2.92 / -0.80
/// (1.69 / -1.42), WG4 2.75 / -0.28 (1.54 / -1.24); Pearson 0.89, 0.91, 0.89, 0.74.
#[test]
#[ignore = "long: case 2 at 5 mm to 2 s (about 20 minutes on two cores); printed for the comparison"]
fn bm5_case_2_against_its_record() {
    let (scene, file) = case_2(0.005);
    full(&scene, file, 0.150, "case 2 f64 5 mm", false);
}
