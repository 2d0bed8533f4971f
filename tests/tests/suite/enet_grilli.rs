//! Enet & Grilli (2007), NTHMP benchmark BM2: the 3D rigid slide of
//! `scenarios/enet-grilli-2007-d120.sw` / `-d189.sw` against the laboratory records in
//! the reference-data folder (NHWAVE's copies; `SLIDEWAVE_DATA`, else shared/data beside the repository): at each gauge the first wave (crest, trough, arrival) and the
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
//! with the measured law in f64, in the tank cut at 2.3 m (`CUT`): the run stays healthy, the
//! slide follows the law, the water over it falls and the other gauges are still. Its f32
//! twin (the same band) is ignored to keep CI within its 30-minute budget; f32 on
//! the Enet & Grilli scene stays in the default suite through
//! `bundled::enet_grilli_d189_runs_to_its_end_coarse_f32`. The whole 2 s comparisons are
//! ignored tests (20 min to 2 h each on two cores). The d120 law runs at 0.03 m (f64 and f32)
//! must stay within bounds set from the fine 0.02 m run (`D120_COARSE`), and the fine run
//! within its own figures. The free run and d189 do not yet meet the agreement asked of a
//! validated case (Pearson >= 0.8 and NRMSE <= 0.25 at every gauge with a record); their
//! reasons give the gaps measured with the slide's keel.
//! Each comparison also prints the simulated series' lead on the record (negative: it lags)
//! and the Pearson and NRMSE with that lead taken out (`compare_wave`). With every wall's
//! backstop at 0.75 dp (the builds before the shell's own range) the d120 law runs lag by
//! 0.06 to 0.13 s, the d189 law run by 0.07 to 0.14 s and the d120 free run by 0.07 to
//! 0.11 s at 0.03 m. With the shell's at 0.5 dp, at 0.03 m, the d120 law run lags by 0.054
//! to 0.092 s (`D120_COARSE`'s doc; the same to the digit at the build of 8b5e662, 854 s
//! alone on two cores), the d189 law run by 0.056 to 0.114 s, and the d120 free run by
//! 0.008 to 0.066 s, and by 0.00 to 0.04 s at 0.02 m, where its slide runs ahead of the
//! laboratory's early on (`d120_free_fine_f64`). The d189 free run at 0.02 m, with the exact
//! still-water drive, lags by 0.04 to 0.05 s at gauges 1 and 2 and by 0.10 to 0.11 s at
//! gauges 3 and 4, as the law run does there (`d189_free_fine_f64`).
//!
//! What the excess and the lag do not come from (issue 18, item 2; measured with the build of
//! fd5e5ee, `slidewave run` on the d120 law scenario, f64, 0.03 m, compared by the
//! `enet_grilli_table` example; gauge 1 at 0.24 s in the tank cut at 2.3 m, lab -1.16 mm):
//! - the kernel's width: with `smoothing 2` (h = 2 dp; the default is 1.5 dp) gauge 1 reads
//!   -1.41 mm at 0.24 s against -2.06, but over the whole 2 s in the whole tank the lag
//!   stays: Pearson / NRMSE / lead at gauge 1 0.830 / 0.355 / -0.100 s (1.5 dp: 0.771 /
//!   0.426 / -0.120 s), gauge 2 0.780 / 0.199 / -0.092 s (0.825 / 0.175 / -0.078 s), gauge 4
//!   0.763 / 0.322 / -0.132 s (0.804 / 0.285 / -0.116 s);
//! - at the start, the sound speed (factor 20: -2.08 mm), the artificial viscosity (0.001:
//!   -2.11 mm; 0.05: -2.08 mm), shifting (off: -2.14 mm) and the density diffusion (off:
//!   -1.97 mm) move gauge 1 by 5% at most;
//! - the tank's width: the lab's tank is 3.6 m wide, the scenario's half of it 1.0 m. At the
//!   lab's half width, 1.8 m (in the tank cut at 2.3 m), the leading crest at gauge 2 at
//!   0.9 s is 4.04 mm against 4.42 mm (lab 1.85 mm);
//! - the pressure scheme: with `set scheme riemann` (the tank cut at 2.3 m, to 0.9 s) gauge
//!   1's deepest trough is -6.36 mm against the classic scheme's -8.59 mm (lab -5.12 mm),
//!   but gauge 2's leading crest at 0.9 s stays at 4.51 mm (classic 4.42 mm);
//! - the law's fit to the slide's motion: both records carry the slide's measured
//!   displacement, and d189's runs ahead of the law by 2-5% over 0.3-1.5 s. A law fitted to it
//!   over 0-1.7 s (a0 1.13 m/s2, u_t 2.04 m/s: within 2.5% of the record from 0.2 s, within
//!   0.1% over 0.8-1.4 s) leaves the d189 run's lags where the benchmark's law has them
//!   (0.03 m, the whole tank, 0-1.5 s, build of f9b80ed: 0.058, 0.094, 0.090 and 0.106 s at
//!   gauges 1-4, against 0.058, 0.092, 0.092 and 0.104 s), and its waves grow (gauge 2's
//!   trough -7.24 mm against -6.39, lab -4.70).
//!
//! What it does come from, in part: the walls' repulsive backstop, which throws back water
//! that comes within its range of a wall or body particle. With its range set to 0.25 dp
//! for every wall (0.75 dp until this build), the law run's start in the cut tank lags
//! 0.03-0.05 s less at gauges 1, 2 and 4 (`d120_law_start_against_backstop_range`), and the
//! free d120 slide at 0.03 m goes 18% too far instead of 23% too short, its gauges on time to
//! 0.034 s (`d120_free_coarse_short_backstop_f64`). Of the walls, the slide's shell makes
//! almost all of it; its keel's and the static walls' ranges hardly matter
//! (`d120_free_coarse_short_body_backstop_f64` and the two tests after it). So the shell's
//! backstop now reaches 0.5 dp (`Params::body_repulsion_range`, and `towed_drag` for why that
//! range), the others' 0.75 dp: the free d120 slide at 0.03 m is at 0.578 m at 1 s (+9.5%)
//! and 1.871 m at 2 s (-0.5%), at 1.478 m/s (the law's 1.47), and its gauges lag by 0.008
//! to 0.066 s (`d120_free_coarse_f64`'s reason). That lead at 1 s does not come from the
//! still water's exact drive (`bodies::StillWater`): in the tank cut at [`CUT`], to 1 s
//! (f64, a probe), the free slide is at 0.576 m at 1 s with it and 0.576 m with the kernel
//! sum whole in its place (lab 0.528 m).
//!
//! In both 2 s runs the leading crest, the water pushed ahead of the slide, is too high: at
//! gauge 2 3.98 mm (1.5 dp) and 4.45 mm (2 dp) at 0.9 s against the lab's 1.85 mm, at gauge 4
//! 4.51 and 4.89 mm against 1.70 mm. And gauge 1's trough ends late: it is back to still
//! water at 0.96 s (1.5 dp) and 0.83 s (2 dp), the lab's at 0.72 s.
//!
//! `cargo test --release -p slidewave-tests --test suite enet_grilli:: -- --ignored --nocapture` runs
//! them.

use slidewave_core::gauges::surface_elevation;
use slidewave_core::{Real, Scene, build};
use slidewave_dsl::{CompileOptions, compile};
use slidewave_tests::{
    WAVE_TABLE_HEADER, WaveComparison, advance, compare_gauges, enet_grilli_record, interpolate,
    scenarios_dir, set_backstop_ranges, unrecorded_row,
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

pub(super) fn scene(case: u32, free: bool, spacing: Option<f64>) -> Scene {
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

    /// The slide's speed at 2 s (m/s), over the last 0.02 s.
    fn speed_at_2s(&self) -> f64 {
        (self.displacement_at(2.0) - self.displacement_at(1.98)) / 0.02
    }
}

/// Runs the case and compares it with its record; None (the test is skipped) when the data
/// folder lacks the record.
fn run_case<T: Real>(case: u32, free: bool, spacing: Option<f64>, until: f64) -> Option<Outcome> {
    run_case_in::<T>(case, free, spacing, until, Tank::default())
}

/// The water particles more than half a spacing inside the slide's shape along every axis
/// (carried back to the slide's start): water that went through the shell's outer layer.
fn water_inside_slide<T: Real>(sim: &slidewave_core::Simulation<T, 3>, scene: &Scene) -> usize {
    let (b, shape) = (&sim.bodies[0].state, &scene.bodies[0].shape);
    let half = 0.5 * scene.spacing;
    sim.fluid
        .pos
        .iter()
        .filter(|x| {
            let x = nalgebra::Vector3::new(x[0].to_f64(), x[1].to_f64(), x[2].to_f64());
            let p = b.start + b.rotation.transpose() * (x - b.centre);
            let inside = |q: nalgebra::Vector3<f64>| shape.contains(&[q[0], q[1], q[2]]);
            inside(p)
                && (0..3).all(|d| {
                    let e = nalgebra::Vector3::from_fn(|i, _| if i == d { half } else { 0.0 });
                    inside(p + e) && inside(p - e)
                })
        })
        .count()
}

/// Changes to the scene's tank and walls for one run.
#[derive(Clone, Copy, Debug, Default)]
struct Tank {
    /// The far wall moved to this x (m).
    x_max: Option<f64>,
    /// Every wall's repulsive backstop, the slide's shell and keel included, reaching this many
    /// spacings (as built: 0.75, the shell's 0.5).
    backstop_range: Option<f64>,
    /// The slide's shell's backstop reaching this many spacings, set after `backstop_range`.
    body_backstop_range: Option<f64>,
    /// The slide's keel's backstop reaching this many spacings, set after `backstop_range`.
    keel_backstop_range: Option<f64>,
}

/// `run_case` with the changes of `tank`: its far wall moved, its backstop's range set.
fn run_case_in<T: Real>(
    case: u32,
    free: bool,
    spacing: Option<f64>,
    until: f64,
    tank: Tank,
) -> Option<Outcome> {
    let lab = enet_grilli_record(&format!("enet_grilli_2007_d{case}mm__nhwave.dat"))?;
    let mut scene = scene(case, free, spacing);
    if let Some(x) = tank.x_max {
        scene.domain.max[0] = x;
    }
    let mut sim = build::<T, 3>(&scene).expect("builds");
    set_backstop_ranges(
        &mut sim,
        scene.spacing,
        (
            tank.backstop_range,
            tank.body_backstop_range,
            tank.keel_backstop_range,
        ),
    );
    let clock = std::time::Instant::now();
    let (mut t, dt) = (0.0, 0.01);
    let mut times = vec![0.0];
    let spots = gauges(case);
    let mut eta: Vec<Vec<f64>> = spots
        .iter()
        .map(|g| vec![surface_elevation(&sim, g)])
        .collect();
    let mut disp = vec![0.0];
    let mut inside = 0;
    while t < until - 1e-9 {
        t += dt;
        advance(&mut sim, t, 2);
        inside = inside.max(water_inside_slide(&sim, &scene));
        times.push(sim.time);
        for (k, g) in spots.iter().enumerate() {
            eta[k].push(surface_elevation(&sim, g));
        }
        disp.push(sim.bodies[0].state.displacement);
    }
    let gauges = compare_gauges(case, &lab, &times, &eta, until);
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
         at 2 s {:.3} m (lab {:.3}), largest gap {:.3} m; {} excluded, at most {inside} water particles inside the slide",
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
        o.displacement_gap,
        sim.exclusions.total()
    );
    // One markdown row per gauge, as the enet_grilli_table example prints a CLI run's.
    let label = format!(
        "d{case} {} {} {} m",
        if free { "free" } else { "law" },
        T::NAME,
        scene.spacing
    );
    println!("{WAVE_TABLE_HEADER}");
    for (k, g) in o.gauges.iter().enumerate() {
        match g {
            Some(g) => println!("{}", g.table_row(&label, k + 1)),
            None => println!("{}", unrecorded_row(&label, k + 1, &times, &eta[k], until)),
        }
    }
    Some(o)
}

/// The far end of the start's tank (m; the scenario's is 3.3 m), which keeps every gauge and
/// 55,540 of the 92,962 particles at 0.03 m. Its wall's echo comes after the start's 0.25 s:
/// run side by side to 1.05 s (`slidewave run`, f64, 0.03 m), the cut and the whole tank
/// read the same to 0.03 mm at every gauge up to 0.25 s, and gauge 4, 0.27 m from the cut,
/// parts from the whole tank's by 0.1 mm and more from 0.55 s on.
pub(super) const CUT: f64 = 2.3;

/// The start of the d120 run: healthy, the slide on its law, a trough forming above it and
/// still water at the gauges the first wave has not reached.
fn start<T: Real>(spacing: Option<f64>) {
    let until = 0.25;
    let Some(o) = run_case_in::<T>(
        120,
        false,
        spacing,
        until,
        Tank {
            x_max: Some(CUT),
            ..Tank::default()
        },
    ) else {
        return;
    };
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
    // Gauge 1, over the slide: the lab's trough has reached -1.34 mm by 0.25 s. This coarse
    // run reaches -2.32 mm: f64 in the whole tank and in the cut one, and f32 in the cut
    // one (fd5e5ee and 30126d1, one solver), and -2.06 mm at 0.02 m in the cut tank
    // (`d120_law_start_fine_f64`). When the slide's keel came in it read -2.17 mm (-2.64
    // before the keel) and -3.95 mm at 0.30 s (lab -2.24), and the same scene at 0.02 m
    // (`slidewave run`) -2.12 mm and -3.09 mm: the excess shrinks with the spacing. The
    // band asks for a trough at least the lab's and at most 2.5 times it.
    let g1 = g[0];
    assert!(
        g1.trough[0] < g1.trough[1] && g1.trough[0] > 2.5 * g1.trough[1],
        "gauge 1 trough {:.2} mm (lab {:.2})",
        1e3 * g1.trough[0],
        1e3 * g1.trough[1]
    );
    // Gauges 2 and 4: the first wave arrives after 0.5 s (lab); until then they read still
    // water to 0.5 mm (lab 0.13 mm; with the keel the coarse run 0.11, the fine 0.15).
    for g in &g[1..] {
        assert!(g.crest[0] < 5e-4 && g.trough[0] > -5e-4, "{g:?}");
    }
}

#[test]
fn d120_law_start_f64() {
    start::<f64>(None);
}

#[test]
#[ignore = "the f32 twin of the start (276 s in the suite at cab4de0 in the whole tank; 35 s alone on two cores in the cut one), out of the default suite for CI's time budget; it passes with the same band"]
fn d120_law_start_f32() {
    start::<f32>(None);
}

#[test]
#[ignore = "fine start (0.02 m, in the cut tank as the default start: 148,592 particles, 197 s on two cores; 263,642 and about 15 min in the whole tank), the reference for the start test's band"]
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

/// Per gauge: the least Pearson correlation and the largest NRMSE a 2 s run may give
/// (`None`: no record at that gauge).
type Bounds = [Option<(f64, f64)>; 4];

/// Asserts `bounds` at every gauge with a record.
fn within(o: &Outcome, bounds: &Bounds) {
    for (k, (g, b)) in o.gauges.iter().zip(bounds).enumerate() {
        let (Some(g), Some((p, n))) = (g, b) else {
            continue;
        };
        assert!(
            g.pearson >= *p && g.nrmse <= *n,
            "gauge {}: Pearson {:.3} (at least {p}), NRMSE {:.3} (at most {n})",
            k + 1,
            g.pearson,
            g.nrmse
        );
    }
}

/// The d120 law run at 0.03 m, f64 and f32, over 0-2 s. From the fine run (0.02 m, the
/// `--ignored` test below), measured with the same code:
///
/// | gauge | Pearson 0.02 m | 0.03 m f64 / f32 | NRMSE 0.02 m | 0.03 m f64 / f32 |
/// |---|---|---|---|---|
/// | 1 | 0.891 | 0.741 / 0.739 | 0.298 | 0.482 / 0.484 |
/// | 2 | 0.888 | 0.819 / 0.820 | 0.143 | 0.193 / 0.193 |
/// | 4 | 0.860 | 0.818 / 0.816 | 0.233 | 0.291 / 0.293 |
///
/// At every gauge the coarse run is farther from the records than the fine one, so that gap
/// comes from the spacing and shrinks as it does. The bounds are the worse of the coarse f64
/// and f32 figures, loosened by 0.03: f32 and f64 differ by at most 0.002, and these tests
/// sample the gauges on their own 0.01 s clock, not at the CLI's output times the table
/// comes from (ending the window at 1.99 s instead of 2.00 s moved gauge 4's Pearson by 0.012).
/// So a change
/// that takes the coarse run farther from the records than its spacing accounts for fails.
/// Gauge 3 has no d120 record. With the shell's backstop at 0.5 dp (build of 307c389) the
/// coarse f64 run reads Pearson 0.812 / 0.907 / 0.868 and NRMSE 0.324 / 0.108 / 0.189, with
/// leads of -0.092 / -0.054 / -0.086 s (2,230 s on two cores beside another run): closer to
/// the records than the table's, and still late.
const D120_COARSE: Bounds = [
    Some((0.70, 0.52)),
    Some((0.78, 0.23)),
    None,
    Some((0.78, 0.33)),
];

/// The fine run's own figures (table above) loosened by 0.02: the reference that the coarse
/// bounds rest on (`d120_law_fine_f64`). Pearson >= 0.8 holds at every gauge. NRMSE <= 0.25
/// holds at gauges 2 and 4, not at gauge 1 (0.298). The fine f32 run (`d120_law_fine_f32`)
/// gives Pearson 0.893 / 0.889 / 0.858 and NRMSE 0.296 / 0.144 / 0.233, within 0.002 of f64.
const D120_FINE: Bounds = [
    Some((0.87, 0.32)),
    Some((0.86, 0.17)),
    None,
    Some((0.84, 0.26)),
];

#[test]
#[ignore = "2 s at 0.03 m: about 23 min on two cores; run with --ignored"]
fn d120_law_coarse_f64() {
    if let Some(o) = run_case::<f64>(120, false, None, 2.0) {
        within(&o, &D120_COARSE);
    }
}

#[test]
#[ignore = "2 s at 0.03 m in f32: about 20 min on two cores; run with --ignored"]
fn d120_law_coarse_f32() {
    if let Some(o) = run_case::<f32>(120, false, None, 2.0) {
        within(&o, &D120_COARSE);
    }
}

#[test]
#[ignore = "does not match yet (d120 free, 0.03 m, the shell's backstop at 0.5 dp: slide at 0.578 m at 1 s (lab 0.528, +9.5%) and 1.871 m at 2 s (lab 1.880, -0.5%), speed 1.478 m/s at 2 s (law 1.47); Pearson 0.865, 0.982, 0.958; NRMSE 0.324, 0.063, 0.145; gauges lag by 0.008 to 0.066 s; 33 min on two cores beside another run)"]
fn d120_free_coarse_f64() {
    let Some(o) = run_case::<f64>(120, true, None, 2.0) else {
        return;
    };
    println!("speed at 2 s {:.3} m/s", o.speed_at_2s());
    // Within the law's own gap to the records (tests/slide_law.rs: 7%).
    assert!(
        (o.at_2s[0] / o.at_2s[1] - 1.0).abs() < 0.07,
        "{:?}",
        o.at_2s
    );
    agrees(&o);
}

/// The free d120 run at 0.03 m with the walls' backstop reaching 0.25 dp in place of 0.75 dp:
/// in the towing tank that took a fifth off the drag (`towed_drag`). Against the same run with
/// every wall's at 0.75 dp (build of f9b80ed, before the shell's own range) and the
/// laboratory.
///
/// Measured (f64, the whole tank, 92,962 particles, 7,605 steps, 1,914 s on two cores beside
/// another run; build of 8315644 with the range set after the build):
///
/// | | backstop 0.25 dp | 0.75 dp | laboratory / law |
/// |---|---|---|---|
/// | displacement at 1 s | 0.613 m (+16%) | 0.508 m (-3.8%) | 0.528 m |
/// | displacement at 2 s | 2.213 m (+17.7%) | 1.454 m (-22.7%) | 1.880 m |
/// | speed at 2 s | 1.96 m/s | 1.03 m/s | 1.47 m/s (law) |
/// | gauge 1: Pearson / NRMSE | 0.929 / 0.243 | 0.789 / 0.413 | |
/// | gauge 2 | 0.971 / 0.084 | 0.827 / 0.144 | |
/// | gauge 4 | 0.981 / 0.141 | 0.807 / 0.218 | |
/// | the gauges' lead (negative: late) | -0.034, +0.028, +0.014 s | -0.07 to -0.11 s | |
///
/// With the shorter backstop the slide outruns the laboratory's (and the law's terminal
/// 1.70 m/s), and the waves come on time to 0.034 s, where every run before lagged by 0.05
/// to 0.14 s. The range is set for every wall here: the bed, the symmetry plane and the
/// slide's keel (repulsion only) reach 0.25 dp too, so this does not tell which of them makes
/// the difference.
///
/// The same run with the range at 0.5 dp (the test edited for one run, 1,076 s on two cores
/// alone): 0.578 m at 1 s (+9.5%) and 1.946 m at 2 s (+3.5%), 1.62 m/s at 2 s (+9.9% on the
/// law's 1.47); gauges 1, 2 and 4 at Pearson 0.893, 0.984, 0.966, NRMSE 0.302, 0.059, 0.139
/// and leads -0.044, -0.002, -0.030 s. Between the two ranges the slide crosses the
/// laboratory's motion.
#[test]
#[ignore = "for the note: the free d120 run at 0.03 m with a shorter backstop (16 min on two cores)"]
fn d120_free_coarse_short_backstop_f64() {
    let tank = Tank {
        backstop_range: Some(0.25),
        ..Tank::default()
    };
    let Some(o) = run_case_in::<f64>(120, true, None, 2.0, tank) else {
        return;
    };
    let speed = o.speed_at_2s();
    println!("speed at 2 s {speed:.3} m/s");
    // Farther than with the built backstop (1.454 m at 2 s, build of f9b80ed).
    assert!(o.at_2s[0] > 1.454, "{:?}", o.at_2s);
}

/// Which walls' backstop holds the free slide back: the free d120 run at 0.03 m with the
/// backstop shortened to 0.25 dp from the slide's own particles alone (shell and keel),
/// from its shell alone and from its keel alone, the static walls' (bed, symmetry plane) at
/// 0.75 dp; against every wall's at 0.75 dp (1.454 m at 2 s, build of f9b80ed, the reason
/// of `d120_free_coarse_f64` before the shell's own range) and at 0.25 dp
/// (`d120_free_coarse_short_backstop_f64`).
///
/// Measured (f64, 92,962 particles, about 7,600 steps, 1,370-1,900 s on two cores beside
/// another run; gauges 1, 2 and 4; lead negative: late):
///
/// | at 0.25 dp | at 1 s | at 2 s | speed at 2 s | Pearson | NRMSE | lead |
/// |---|---|---|---|---|---|---|
/// | every wall | 0.613 m | 2.213 m | 1.96 m/s | 0.929, 0.971, 0.981 | 0.243, 0.084, 0.141 | -0.034, +0.028, +0.014 s |
/// | the slide (shell and keel) | 0.613 m | 2.174 m | 1.88 m/s | 0.926, 0.969, 0.979 | 0.257, 0.086, 0.140 | -0.032, +0.030, +0.016 s |
/// | the shell | 0.599 m | 2.046 m | 1.73 m/s | 0.887, 0.983, 0.984 | 0.305, 0.068, 0.130 | -0.060, +0.014, -0.006 s |
/// | the keel | 0.498 m | 1.430 m | 1.00 m/s | 0.819, 0.795, 0.793 | 0.385, 0.152, 0.219 | -0.078, -0.082, -0.116 s |
/// | none (all 0.75 dp) | 0.508 m | 1.454 m | 1.03 m/s | 0.789, 0.827, 0.807 | 0.413, 0.144, 0.218 | -0.07 to -0.11 s |
///
/// (laboratory: 0.528 m and 1.880 m; the law's speed at 2 s 1.47 m/s). The shell's backstop
/// makes almost all of it; the keel's alone changes nothing, the static walls' a little.
#[test]
#[ignore = "for the note: the free d120 run at 0.03 m with the slide's backstop shorter (23 min on two cores)"]
fn d120_free_coarse_short_body_backstop_f64() {
    if let Some(at_2s) = free_with_slide_backstop(Some(0.25), Some(0.25)) {
        assert!(at_2s > 1.1 * 1.454, "{at_2s}");
    }
}

/// The same with the shell's backstop alone shortened to 0.25 dp.
#[test]
#[ignore = "for the note: the free d120 run at 0.03 m with the shell's backstop shorter (23 min on two cores)"]
fn d120_free_coarse_short_shell_backstop_f64() {
    if let Some(at_2s) = free_with_slide_backstop(Some(0.25), None) {
        assert!(at_2s > 1.1 * 1.454, "{at_2s}");
    }
}

/// The same with the keel's backstop alone shortened to 0.25 dp: as with every wall's at
/// 0.75 dp, within 5%.
#[test]
#[ignore = "for the note: the free d120 run at 0.03 m with the keel's backstop shorter (23 min on two cores)"]
fn d120_free_coarse_short_keel_backstop_f64() {
    if let Some(at_2s) = free_with_slide_backstop(None, Some(0.25)) {
        assert!((at_2s / 1.454 - 1.0).abs() < 0.05, "{at_2s}");
    }
}

/// The free d120 run at 0.03 m to 2 s with every wall's backstop at 0.75 dp but the shell's
/// and the keel's where given (spacings): the slide's displacement at 2 s (None without the
/// records).
fn free_with_slide_backstop(shell: Option<f64>, keel: Option<f64>) -> Option<f64> {
    let tank = Tank {
        backstop_range: Some(0.75),
        body_backstop_range: shell,
        keel_backstop_range: keel,
        ..Tank::default()
    };
    let o = run_case_in::<f64>(120, true, None, 2.0, tank)?;
    println!("speed at 2 s {:.3} m/s", o.speed_at_2s());
    Some(o.at_2s[0])
}

/// The d120 law run at 0.03 m in the tank cut at 2.3 m to 1.2 s, with every wall's backstop
/// at 0.75 dp (the build before the shell's own range) and at 0.25 dp: with the slide's
/// motion the same in both, does the
/// water's response lag less with the shorter one?
///
/// Measured (f64, 55,540 particles, 3,835 steps, about 8 minutes each beside other runs;
/// Pearson / NRMSE / lead over 0-1.2 s, crest and trough in mm, lab in brackets):
///
/// | gauge | backstop 0.75 dp | backstop 0.25 dp |
/// |---|---|---|
/// | 1 | 0.716 / 0.542 / -0.122 s; +2.78 / -8.65 (+0.59 / -5.12) | 0.824 / 0.364 / -0.078 s; +2.54 / -7.62 |
/// | 2 | 0.746 / 0.253 / -0.068 s | 0.907 / 0.146 / -0.038 s |
/// | 4 | 0.983 / 1.064 / -0.086 s | 0.988 / 0.748 / -0.034 s |
///
/// So the backstop's range makes a part of the lag and of the excess even where the slide
/// moves by the law: the water's response to the same motion comes 0.03-0.05 s sooner and
/// smaller with the shorter one. (Gauge 4's NRMSE over this window is large because its
/// record hardly moves before 1.2 s: -0.13 to +1.70 mm.)
#[test]
#[ignore = "for the note: the law run's start against the backstop's range (about 10 minutes on two cores)"]
fn d120_law_start_against_backstop_range() {
    let run = |r0: Option<f64>| {
        let tank = Tank {
            x_max: Some(CUT),
            backstop_range: r0,
            ..Tank::default()
        };
        run_case_in::<f64>(120, false, None, 1.2, tank)
    };
    let (Some(built), Some(short)) = (run(Some(0.75)), run(Some(0.25))) else {
        return;
    };
    let lead = |o: &Outcome| {
        o.gauges[0]
            .as_ref()
            .map(|c| c.lead)
            .expect("gauge 1's record")
    };
    // The slide's motion is the same in both: only the water's response differs.
    assert!(
        lead(&short).abs() < lead(&built).abs(),
        "gauge 1 lead {:.3} s (0.25 dp) against {:.3} s (built)",
        lead(&short),
        lead(&built)
    );
}

/// The free d120 run at 0.02 m against the targets for a free slide: its displacement at 1 s
/// and 2 s within 7% of the laboratory's (0.528 m and 1.880 m), its speed at 2 s within 10% of
/// the law's (1.47 m/s), and the gauges' agreement.
///
/// Measured (f64, the whole tank, 263,642 particles, 11,316 steps, 6,000 s on two cores with
/// other work beside it; `slidewave run` with `slides along bathymetry`, compared by the
/// `enet_grilli_table` example, build of 02d7138):
///
/// | | 0.02 m | 0.03 m (the coarse free test's reason, build of f9b80ed) | laboratory / law |
/// |---|---|---|---|
/// | displacement at 1 s | 0.553 m (+4.7%) | 0.508 m (-3.8%) | 0.528 m |
/// | displacement at 2 s | 1.565 m (-16.8%) | 1.454 m (-22.7%) | 1.880 m |
/// | speed at 2 s | 1.08 m/s (-27%) | 1.03 m/s (-30%) | 1.47 m/s (law) |
///
/// Its speed is 0.90, 1.03 and 1.08 m/s at 1.0, 1.4 and 2.0 s: it still gains, slowly, as
/// the 0.03 m run does (0.84, 0.92 and 1.03 m/s). Its start is faster than the law's, which
/// the laboratory's slide follows to 1% up to 1 s: 0.144 m/s at 0.1 s against the law's
/// 0.112, and 32% ahead of the law's displacement at 0.2 s, 5.6% at 1 s. Gauges 1, 2 and 4
/// (Pearson / NRMSE / lead): 0.961 / 0.284 / -0.010 s, 0.966 / 0.067 / -0.002 s, 0.940 /
/// 0.135 / -0.038 s; gauge 1's trough -8.64 mm (lab -5.12). The gauges agree better than
/// the law runs' (which lag by 0.06 to 0.13 s) with a slide that runs ahead of the
/// laboratory's early on, so this is not a sign that the free slide moves right. No
/// particle was excluded.
///
/// These figures predate the exact still-water drive of a sliding body
/// (`slidewave_core::bodies::StillWater`). At 0.02 m the kernel sum had given the slide at
/// rest 16.5% less than its buoyancy's share along the slope, so this run's drive was 12% too
/// large: that is its fast start (1.456 m/s2 over 0.01-0.1 s; with the fix 1.307, the ideal
/// flow's 1.330: `slide_added_mass`). With the fix the run falls further behind the
/// laboratory's: run again with it (build of 8315644) and stopped at 1.498 s for other work,
/// it had moved 0.026, 0.209, 0.513, 0.694 and 0.887 m at 0.2, 0.6, 1.0, 1.2 and 1.4 s
/// (record 0.024, 0.196, 0.528, 0.750 and 1.004 m: -2.9% at 1 s, -11.7% at 1.4 s), at
/// 0.864 m/s at 1 s and 0.991 m/s at 1.4 s.
#[test]
#[ignore = "does not match yet (d120 free, 0.02 m, before the exact still-water drive: displacement 0.553 m at 1 s (lab 0.528), 1.565 m at 2 s (lab 1.880, -16.8%), speed 1.08 m/s at 2 s (law 1.47); gauge 1 NRMSE 0.284; 100 min on two cores)"]
fn d120_free_fine_f64() {
    if let Some(o) = run_case::<f64>(120, true, Some(0.02), 2.0) {
        meets_the_free_targets(&o);
    }
}

/// Issue 18's targets for a free slide: its displacement at 1 s and 2 s within 7% of the
/// laboratory's, its speed at 2 s within 10% of the benchmark's law's (a0 1.12 m/s2,
/// u_t 1.70 m/s), and the gauges' agreement.
fn meets_the_free_targets(o: &Outcome) {
    let law = slidewave_core::motion::SlideLaw {
        a0: 1.12,
        u_t: 1.70,
    };
    let speed = o.speed_at_2s();
    println!("speed at 2 s {speed:.3} m/s (law {:.3})", law.velocity(2.0));
    for at in [o.at_1s, o.at_2s] {
        assert!((at[0] / at[1] - 1.0).abs() < 0.07, "{at:?}");
    }
    assert!(
        (speed / law.velocity(2.0) - 1.0).abs() < 0.1,
        "{speed} against {}",
        law.velocity(2.0)
    );
    agrees(o);
}

/// The free d189 run at 0.03 m against the targets for a free slide
/// (`meets_the_free_targets`), with the shell's backstop at 0.5 dp (the free d120 run at the
/// same spacing: `d120_free_coarse_f64`).
///
/// Measured (f64, the whole tank, 92,953 particles, 7,556 steps, 2,164 s on two cores beside
/// another run, build of 019c53c; no particle excluded, at most 3 water particles inside the
/// slide): 0.553 m at 1 s (record 0.539, +2.6%), 1.676 m at 2 s (record 1.854, -9.6%), at
/// 1.219 m/s at 2 s (law 1.473, -17%). Gauges 1-4, Pearson / NRMSE / lead: 0.938 / 0.349 /
/// -0.034 s, 0.962 / 0.107 / -0.034 s, 0.893 / 0.109 / -0.060 s, 0.883 / 0.128 / -0.074 s;
/// crest and trough at gauge 1 +2.34 / -5.63 mm (record +0.62 / -3.21). So the d120 slide's
/// 2 s figure (-0.5%) does not carry over: starting 69 mm deeper, the same slide falls behind
/// after 1 s, as it did at 0.02 m before the shell's own range (-18.6%,
/// `d189_free_fine_f64`).
#[test]
#[ignore = "does not match yet (d189 free, 0.03 m, the shell's backstop at 0.5 dp: 0.553 m at 1 s (lab 0.539, +2.6%), 1.676 m at 2 s (lab 1.854, -9.6%), 1.219 m/s at 2 s (law 1.473, -17%); Pearson 0.938, 0.962, 0.893, 0.883; NRMSE 0.349, 0.107, 0.109, 0.128; gauges lag by 0.034 to 0.074 s; 36 min on two cores beside another run)"]
fn d189_free_coarse_f64() {
    if let Some(o) = run_case::<f64>(189, true, None, 2.0) {
        meets_the_free_targets(&o);
    }
}

#[test]
#[ignore = "does not match yet (d189, law, 0.03 m, the shell's backstop at 0.5 dp: Pearson 0.935, 0.894, 0.783, 0.776; NRMSE 0.292, 0.155, 0.153, 0.173; every gauge lags by 0.056 to 0.114 s; 37 min on two cores beside another run)"]
fn d189_law_coarse_f64() {
    if let Some(o) = run_case::<f64>(189, false, None, 2.0) {
        agrees(&o);
    }
}

/// The d189 law run at 0.02 m against the agreement asked of a validated case. Measured once
/// (`slidewave run` on the d189 scenario with `--spacing 0.02`, f64, the whole tank, 263,640
/// particles, 11,373 steps, 5,656 s on two cores with other work beside it; compared by the
/// `enet_grilli_table` example, build of a29aada):
///
/// | gauge | crest / trough mm (lab) | Pearson | NRMSE | lead s | Pearson / NRMSE at the lead |
/// |---|---|---|---|---|---|
/// | 1 | +1.44 / -5.26 (+0.62 / -3.21) | 0.911 | 0.300 | -0.076 | 0.978 / 0.264 |
/// | 2 | +1.83 / -6.18 (+1.82 / -4.70) | 0.907 | 0.170 | -0.066 | 0.984 / 0.116 |
/// | 3 | +9.60 / -9.87 (+8.33 / -9.80) | 0.750 | 0.174 | -0.106 | 0.967 / 0.095 |
/// | 4 | +3.64 / -5.05 (+3.19 / -4.72) | 0.755 | 0.190 | -0.120 | 0.982 / 0.093 |
///
/// Every gauge is closer to the record than at 0.03 m (`d189_law_coarse_f64`), and with its
/// lag taken out each correlates at 0.97-0.98: the waves' shape is right and they come 0.07 to
/// 0.12 s late. On that lag gauges 3 and 4 fail Pearson >= 0.8, and gauge 1 fails
/// NRMSE <= 0.25 on its trough, 1.6 times the record's.
#[test]
#[ignore = "does not match yet (d189, law, 0.02 m: Pearson 0.911, 0.907, 0.750, 0.755; NRMSE 0.300, 0.170, 0.174, 0.190; every gauge lags by 0.07 to 0.12 s; 95 min on two cores)"]
fn d189_law_fine_f64() {
    if let Some(o) = run_case::<f64>(189, false, Some(0.02), 2.0) {
        agrees(&o);
    }
}

/// The free d189 run at 0.02 m against the targets for a free slide
/// (`meets_the_free_targets`). Measured once, with the exact still-water drive
/// (`slidewave run` on the d189 scenario with `slides along bathymetry` and `--spacing 0.02`,
/// f64, the whole tank, 263,640 particles, 11,312 steps, 4,515 s on two cores; compared by the
/// `enet_grilli_table` example, build of f9b80ed). No particle was excluded.
///
/// | t (s) | displacement (m) | record (m) | speed (m/s) | law (m/s) |
/// |---|---|---|---|---|
/// | 0.2 | 0.025 | 0.023 (+9.0%) | 0.244 | 0.223 |
/// | 0.6 | 0.205 | 0.202 (+1.5%) | 0.631 | 0.639 |
/// | 1.0 | 0.513 | 0.539 (-4.7%) | 0.886 | 0.982 |
/// | 1.4 | 0.891 | 1.011 (-11.9%) | 0.982 | 1.236 |
/// | 2.0 | 1.509 | 1.854 (-18.6%) | 1.077 | 1.473 |
///
/// Its start is the ideal flow's (1.304 m/s2 over 0.01-0.1 s), so it leads the record to
/// 0.7 s; then the drag holds it back, as in the d120 free run at 0.02 m
/// (`d120_free_fine_f64`: 1.565 m at 2 s, -16.8%, speed 1.08 m/s). Gauges against the law run
/// at the same spacing (`d189_law_fine_f64`):
///
/// | gauge | crest / trough mm (lab) | Pearson | NRMSE | lead s | law run: Pearson / NRMSE / lead s |
/// |---|---|---|---|---|---|
/// | 1 | +1.34 / -5.16 (+0.62 / -3.21) | 0.943 | 0.269 | -0.052 | 0.911 / 0.300 / -0.076 |
/// | 2 | +1.81 / -5.32 (+1.82 / -4.70) | 0.942 | 0.116 | -0.042 | 0.907 / 0.170 / -0.066 |
/// | 3 | +5.79 / -6.53 (+8.33 / -9.80) | 0.754 | 0.153 | -0.104 | 0.750 / 0.174 / -0.106 |
/// | 4 | +2.28 / -3.54 (+3.19 / -4.72) | 0.782 | 0.160 | -0.108 | 0.755 / 0.190 / -0.120 |
///
/// Gauges 1 and 2, whose first wave is made while the free slide leads the record, lag less
/// than the law run's; gauges 3 and 4, made later, lag as much, and their crests and troughs
/// are 30-40% smaller than the law run's (which are within 16% of the record's), because the
/// slide is slow by then. The targets fail on the displacement at 2 s, the speed at 2 s, gauge 1's
/// NRMSE and the Pearson of gauges 3 and 4.
#[test]
#[ignore = "does not match yet (d189 free, 0.02 m: displacement 0.513 m at 1 s (lab 0.539, -4.7%), 1.509 m at 2 s (lab 1.854, -18.6%), speed 1.08 m/s at 2 s (law 1.47); Pearson 0.943, 0.942, 0.754, 0.782; NRMSE 0.269, 0.116, 0.153, 0.160; gauges lag by 0.04 to 0.11 s; 75 min on two cores)"]
fn d189_free_fine_f64() {
    if let Some(o) = run_case::<f64>(189, true, Some(0.02), 2.0) {
        meets_the_free_targets(&o);
    }
}

#[test]
#[ignore = "2 s at 0.02 m (263,642 particles): about 2 h on two cores; the reference for D120_COARSE"]
fn d120_law_fine_f64() {
    if let Some(o) = run_case::<f64>(120, false, Some(0.02), 2.0) {
        within(&o, &D120_FINE);
    }
}

#[test]
#[ignore = "2 s at 0.02 m in f32 (263,642 particles): about 2 h 20 min on two cores"]
fn d120_law_fine_f32() {
    if let Some(o) = run_case::<f32>(120, false, Some(0.02), 2.0) {
        within(&o, &D120_FINE);
    }
}
