//! Enet & Grilli (2007), NTHMP benchmark BM2: the 3D rigid slide of
//! `scenarios/enet-grilli-2007-d120.sw` / `-d189.sw` against the laboratory records in
//! tests/data (NHWAVE's copies): at each gauge the first wave (crest, trough, arrival) and the
//! whole first 2 s (Pearson correlation, RMS error over the measured range), and for the free
//! run the slide's displacement along the slope against the measured one.
//!
//! Gauges: the lab's four, as the scenarios place them (see their header): gauge 1 above the
//! slide's middle (x0, 0.045), gauge 2 (1.569, 0.350), gauge 3 (2.029, 0.045), gauge 4
//! (2.029, 0.499) m, compared with record columns 2, 3, 4 and 5. The column order was read
//! off the records: column 2 moves first (0.19 s in d120, the trough over the slide), and the
//! d120 law run's gauges correlate best with the columns so named. The records are smoothed
//! with a centred 5-point (10 ms) moving average.
//!
//! The default suite runs the start of the d120 case (0.25 s, the scenario's spacing 0.03 m)
//! with the measured law in f64 and f32: the run stays healthy, the slide follows the law, the
//! water over it falls and the other gauges are still. The whole 2 s comparisons are ignored
//! tests: they do not yet meet the agreement asked for (Pearson >= 0.8 and NRMSE <= 0.25 at
//! every gauge with a record); the measured gaps are in their reasons and in the issue note.
//! Each comparison also prints how far the simulated series leads the record and the Pearson
//! and NRMSE with that lead taken out (`compare_wave`): the coarse runs lead by 0.07 to 0.20 s,
//! as NHWAVE's runs do (its BM2 `compare.m` delays them by 0.04 to 0.10 s to compare).
//! `cargo test --release -p slidewave-tests --test enet_grilli -- --ignored --nocapture` runs
//! them (about 20 min each on two cores).

use slidewave_core::gauges::surface_elevation;
use slidewave_core::{Real, Scene, build};
use slidewave_dsl::{CompileOptions, compile};
use slidewave_tests::{
    WaveComparison, advance, compare_wave, enet_grilli_columns, enet_grilli_record, interpolate,
    moving_average, scenarios_dir,
};

const LAW_LINE: &str =
    "moves along (cos(theta), 0, -sin(theta)) by law a0 1.12 m/s2 terminal 1.70 m/s";
/// The scenarios' gauges (x, y) in m for submergence `case` mm: gauge 1 above the slide's
/// middle x0 = 0.1 + (d + T / cos 15) / tan 15, the others the lab's.
fn gauges(case: u32) -> [[f64; 2]; 4] {
    let (theta, t) = (15f64.to_radians(), 0.082);
    let x0 = 0.1 + (f64::from(case) * 1e-3 + t / theta.cos()) / theta.tan();
    [[x0, 0.045], [1.569, 0.35], [2.029, 0.045], [2.029, 0.499]]
}

fn scene(case: u32, free: bool, spacing: Option<f64>) -> Scene {
    let name = format!("enet-grilli-2007-d{case}.sw");
    let mut src = std::fs::read_to_string(scenarios_dir().join(&name)).expect("bundled");
    assert!(src.contains(LAW_LINE), "the scenario's motion line");
    if free {
        src = src.replace(LAW_LINE, "slides along bathymetry");
    }
    let opts = CompileOptions {
        base_dir: scenarios_dir(),
        spacing,
        ..CompileOptions::default()
    };
    match compile(&src, &opts) {
        Ok(s) => s.scene,
        Err(e) => panic!("{}", e.render(&name, &src, false)),
    }
}

struct Outcome {
    /// Simulated slide displacement samples (time, m).
    displacement: (Vec<f64>, Vec<f64>),
    /// Per gauge, None where the record has no column for it.
    gauges: Vec<Option<WaveComparison>>,
    /// Largest gap of the slide displacement to the measured mean (m) up to 2 s, and the
    /// simulated and measured displacement at 1 s and 2 s.
    displacement_gap: f64,
    at_1s: [f64; 2],
    at_2s: [f64; 2],
}

impl Outcome {
    fn displacement_at(&self, t: f64) -> f64 {
        interpolate(&self.displacement.0, &self.displacement.1, t)
    }
}

fn run_case<T: Real>(case: u32, free: bool, spacing: Option<f64>, until: f64) -> Outcome {
    let scene = scene(case, free, spacing);
    let mut sim = build::<T, 3>(&scene).expect("builds");
    let clock = std::time::Instant::now();
    let (mut t, dt) = (0.0, 0.01);
    let mut times = vec![0.0];
    let spots = gauges(case);
    let mut eta: Vec<Vec<f64>> = spots
        .iter()
        .map(|g| vec![surface_elevation(&sim, g)])
        .collect();
    let mut disp = vec![0.0];
    while t < until - 1e-9 {
        t += dt;
        advance(&mut sim, t, 2);
        times.push(sim.time);
        for (k, g) in spots.iter().enumerate() {
            eta[k].push(surface_elevation(&sim, g));
        }
        disp.push(sim.bodies[0].displacement);
    }
    let lab = enet_grilli_record(&format!("enet_grilli_2007_d{case}mm__nhwave.dat"));
    let cols = enet_grilli_columns(case);
    let gauges: Vec<Option<WaveComparison>> = cols
        .iter()
        .enumerate()
        .map(|(k, col)| {
            col.map(|c| {
                let measured = moving_average(&lab.gauges[c - 2], 5);
                compare_wave(&times, &eta[k], &lab.time, &measured, until)
            })
        })
        .collect();
    let displacement_gap = lab
        .time
        .iter()
        .zip(&lab.displacement)
        .filter(|(tm, _)| **tm <= until + 1e-9)
        .map(|(&tm, &s)| (interpolate(&times, &disp, tm) - s).abs())
        .fold(0.0, f64::max);
    let at = |x: f64| {
        [
            interpolate(&times, &disp, x),
            interpolate(&lab.time, &lab.displacement, x),
        ]
    };
    let o = Outcome {
        displacement: (times.clone(), disp.clone()),
        gauges,
        displacement_gap,
        at_1s: at(1.0),
        at_2s: at(2.0),
    };
    println!(
        "d{case} {} {} spacing {} m to {until} s: {} particles, {} steps, {:.0} s; slide displacement at 1 s {:.3} m (lab {:.3}), \
         at 2 s {:.3} m (lab {:.3}), largest gap {:.3} m",
        if free { "free" } else { "law" },
        T::NAME,
        scene.spacing,
        sim.particle_count(),
        sim.steps,
        clock.elapsed().as_secs_f64(),
        o.at_1s[0],
        o.at_1s[1],
        o.at_2s[0],
        o.at_2s[1],
        o.displacement_gap
    );
    for (k, g) in o.gauges.iter().enumerate() {
        let (x, y) = (spots[k][0], spots[k][1]);
        let peak = |v: &[f64]| {
            v.iter()
                .copied()
                .fold([f64::NEG_INFINITY, f64::INFINITY], |a, e| {
                    [a[0].max(e), a[1].min(e)]
                })
        };
        match (g, cols[k]) {
            (Some(g), Some(c)) => println!(
                "  gauge {} ({x:.3}, {y}) vs column {c}: crest {:+.2} mm (lab {:+.2}), trough {:+.2} mm (lab {:+.2}), \
                 arrival {:.3} s (lab {:.3}), Pearson {:.3}, NRMSE {:.3}; leads by {:+.3} s, delayed by that: \
                 Pearson {:.3}, NRMSE {:.3}",
                k + 1,
                1e3 * g.crest[0],
                1e3 * g.crest[1],
                1e3 * g.trough[0],
                1e3 * g.trough[1],
                g.arrival[0],
                g.arrival[1],
                g.pearson,
                g.nrmse,
                g.lead,
                g.pearson_at_lead,
                g.nrmse_at_lead
            ),
            _ => {
                let [hi, lo] = peak(&eta[k]);
                println!(
                    "  gauge {} ({x:.3}, {y}): no record; crest {:+.2} mm, trough {:+.2} mm",
                    k + 1,
                    1e3 * hi,
                    1e3 * lo
                )
            }
        }
    }
    o
}

/// The start of the d120 run: healthy, the slide on its law, a trough forming above it and
/// still water at the gauges the first wave has not reached.
fn start<T: Real>(spacing: Option<f64>) {
    let until = 0.25;
    let o = run_case::<T>(120, false, spacing, until);
    let law = slidewave_core::motion::SlideLaw {
        a0: 1.12,
        u_t: 1.70,
    };
    let s = o.displacement_at(until);
    assert!(
        (s - law.displacement(until)).abs() < 1e-6,
        "{s} vs {}",
        law.displacement(until)
    );
    // The lab's slide is within 6 mm of the law over this time (tests/slide_law.rs).
    assert!(o.displacement_gap < 6e-3, "{}", o.displacement_gap);
    let g: Vec<&WaveComparison> = o.gauges.iter().flatten().collect();
    assert_eq!(g.len(), 3, "d120 compares gauges 1, 2 and 4");
    for g in &g {
        assert!(g.crest[0].is_finite() && g.trough[0].is_finite(), "{g:?}");
    }
    // Gauge 1, over the slide: the lab's trough has reached -1.34 mm by 0.25 s. The same
    // scene at 0.02 m (`slidewave run`, 263,406 particles, 1068 s) reached -2.20 mm, 1.6
    // times the lab's, and -2.86 mm at 0.30 s (lab -2.24); this coarse one -2.64 mm, 2.0
    // times (f64 and f32 alike), and -4.28 mm at 0.30 s: the excess shrinks with the
    // spacing. The band asks for a trough at least the lab's and at most 2.5 times it.
    let g1 = g[0];
    assert!(
        g1.trough[0] < g1.trough[1] && g1.trough[0] > 2.5 * g1.trough[1],
        "gauge 1 trough {:.2} mm (lab {:.2})",
        1e3 * g1.trough[0],
        1e3 * g1.trough[1]
    );
    // Gauges 2 and 4: the first wave arrives after 0.5 s (lab); until then they read still
    // water to 0.5 mm (lab 0.13 mm, coarse run 0.18, fine 0.13).
    for g in &g[1..] {
        assert!(g.crest[0] < 5e-4 && g.trough[0] > -5e-4, "{g:?}");
    }
}

#[test]
fn d120_law_start_f64() {
    start::<f64>(None);
}

#[test]
fn d120_law_start_f32() {
    start::<f32>(None);
}

#[test]
#[ignore = "fine start (0.02 m, 263,406 particles, about 15 min on two cores), the reference for the coarse bounds"]
fn d120_law_start_fine_f64() {
    start::<f64>(Some(0.02));
}

/// The agreement asked of a validated case at every gauge.
fn agrees(o: &Outcome) {
    for (k, g) in o.gauges.iter().enumerate() {
        let Some(g) = g else { continue };
        assert!(
            g.pearson >= 0.8 && g.nrmse <= 0.25,
            "gauge {}: Pearson {:.3}, NRMSE {:.3}",
            k + 1,
            g.pearson,
            g.nrmse
        );
    }
}

#[test]
#[ignore = "does not match yet (d120, law, 0.03 m: gauge 1 Pearson 0.60 NRMSE 0.60, gauge 4 NRMSE 0.30; gauge 2 passes; every gauge leads its record by 0.08 to 0.20 s; issue 5 note)"]
fn d120_law_coarse_f64() {
    agrees(&run_case::<f64>(120, false, None, 2.0));
}

#[test]
#[ignore = "does not match yet (f32 twin of d120_law_coarse_f64: gauge 1 Pearson 0.71 NRMSE 0.51, gauge 4 NRMSE 0.29; gauge 2 passes; issue 5 note)"]
fn d120_law_coarse_f32() {
    agrees(&run_case::<f32>(120, false, None, 2.0));
}

#[test]
#[ignore = "does not match yet (d120 free, 0.03 m: slide at 1.34 m by 2 s, lab 1.88; gauge 1 Pearson 0.80 NRMSE 0.43, gauge 2 Pearson 0.79)"]
fn d120_free_coarse_f64() {
    let o = run_case::<f64>(120, true, None, 2.0);
    // Within the law's own gap to the records (tests/slide_law.rs: 7%).
    assert!(
        (o.at_2s[0] / o.at_2s[1] - 1.0).abs() < 0.07,
        "{:?}",
        o.at_2s
    );
    agrees(&o);
}

#[test]
#[ignore = "does not match yet (d189, law, 0.03 m: Pearson 0.80, 0.80, 0.66, 0.65; NRMSE 0.44, 0.28, 0.21, 0.25)"]
fn d189_law_coarse_f64() {
    agrees(&run_case::<f64>(189, false, None, 2.0));
}

#[test]
#[ignore = "fails: at 0.02 m a fluid particle caught between the slide and the bed blows the run up at 0.34 s (issue 5 note)"]
fn d120_law_fine_f64() {
    agrees(&run_case::<f64>(120, false, Some(0.02), 2.0));
}
