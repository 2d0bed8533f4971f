//! Impact pressure: the dam break of Buchner (2002), `scenarios/buchner-2002-dam-break.sw`
//! (Riemann pressure scheme, with the wall Riemann problem along the wall normals), against
//! the pressure records of the downstream wall's sensors P1 and P2. The simulated signal is
//! the raw pressure gauge, unfiltered, sampled every 0.5 ms: the Shepard interpolation of the
//! fluid's pressure at the sensor's centre on the wall.
//!
//! Where P1 is differs between the two digitisations of its record: PySPH's file goes with a
//! sensor at 0.2 H = 0.12 m (after Adami, Hu & Adams 2012), TrixiParticles' with one whose top
//! edge is 0.16 m above the floor (from Buchner's drawing). Both records are of the same
//! sensor (their first peaks are 0.691 and 0.687, their plateaus both 0.540); each gauge
//! is compared with its own record. P2 is TrixiParticles' sensor at 0.584 m.
//!
//! Figures (T* = t sqrt(g / H), P* = p / (rho g H)):
//! - P1: the first peak, the largest P* over 2.3 <= T* <= 3.2 (records: 0.691 and 0.687),
//!   and the mean P* over the phase after impact, 3.2 <= T* <= 5.2, before the overturning
//!   wave falls back (records, time-weighted over their points: 0.540 and 0.540);
//! - P2: the peak over 4.0 <= T* <= 6.2 and the mean over 4.8 <= T* <= 5.8, while the
//!   run-up covers it (record: 0.24 and about 0.19);
//! - the noise: the RMS of the signal about its running mean over +-30 ms (121 samples),
//!   over 3 <= T* <= 5.5, and the largest change between two samples there.
//!
//! Measured with the wall Riemann problem (P1 first peak as a ratio to its record, mean after
//! impact against the record; noise in rho g H):
//!
//! | spacing | precision | 0.12 m peak | 0.12 m mean | 0.16 m peak | 0.16 m mean | noise 0.12 / 0.16 m | P2 peak | P2 mean |
//! |---|---|---|---|---|---|---|---|---|
//! | 0.02 m | f64 | 0.91 (1.32x) | 0.511 (-5.2%) | 0.47 (0.68x) | 0.337 (-37.7%) | 0.063 / 0.042 | 0.39 (1.64x) | 0.235 (+24%) |
//! | 0.02 m | f32 | 0.91 (1.32x) | 0.511 (-5.3%) | 0.43 (0.62x) | 0.341 (-36.9%) | 0.066 / 0.044 | 0.44 (1.85x) | 0.241 (+27%) |
//! | 0.01 m | f64 | 0.52 (0.75x) | 0.541 (+0.1%) | 0.23 (0.33x) | 0.357 (-33.9%) | 0.048 / 0.033 | 0.35 (1.48x) | 0.228 (+20%) |
//! | 0.01 m | f32 | 0.70 (1.02x) | 0.542 (+0.4%) | 0.30 (0.44x) | 0.358 (-33.8%) | 0.051 / 0.034 | 0.36 (1.55x) | 0.226 (+19%) |
//! | 0.005 m | f64 | 0.54 (0.78x) | 0.554 (+2.7%) | 0.23 (0.33x) | 0.366 (-32.2%) | 0.050 / 0.035 | 0.33 (1.41x) | 0.225 (+19%) |
//! | 0.005 m | f32 | 0.55 (0.79x) | 0.557 (+3.1%) | 0.24 (0.35x) | 0.369 (-31.8%) | 0.043 / 0.030 | 0.50 (2.11x) | 0.227 (+19%) |
//! | 0.02 m | f64, volume form | 0.67 (0.96x) | 0.488 (-9.6%) | 0.31 (0.45x) | 0.329 (-39.1%) | 0.093 / 0.060 | 0.31 (1.32x) | 0.208 (+9.6%) |
//! | 0.02 m | f32, volume form | 0.77 (1.12x) | 0.491 (-9.0%) | 0.34 (0.50x) | 0.326 (-39.7%) | 0.074 / 0.048 | 0.35 (1.49x) | 0.209 (+9.8%) |
//! | 0.01 m | f64, volume form | 0.56 (0.81x) | 0.530 (-1.8%) | 0.25 (0.36x) | 0.351 (-35.0%) | 0.053 / 0.038 | 0.35 (1.47x) | 0.217 (+14%) |
//! | 0.01 m | f32, volume form | 0.60 (0.87x) | 0.529 (-2.0%) | 0.26 (0.37x) | 0.350 (-35.2%) | 0.042 / 0.028 | 0.35 (1.49x) | 0.218 (+15%) |
//!
//! The rows marked "volume form" ran with `set shifting_density volume` added to the scenario
//! (the shift's density follows the room it gives, `physics::shifting`; the scenario keeps
//! the default Taylor form). With it P1 at 0.12 m meets both targets at 0.01 m in both
//! precisions (the f64 first peak 0.81x, where the default gives 0.75x), P2's mean comes
//! down from +20% to +14% at 0.01 m and from +24% to +10% at 0.02 m, and at 0.16 m nothing
//! changes. Its cost is noise: at 0.02 m the largest jump between two samples at 0.12 m is
//! 0.18 rho g H in f64 (0.07 with the default), near the default suite's 0.2 bound, and the
//! gauges then miss 12.8% of the right wall's impulse (8.6% with the default;
//! `buchner_gauges_balance_the_fluid_momentum_*`).
//!
//! At 0.005 m (H/120, 32,208 particles, run to the scenario's T* = 7.3) f64 and f32, whose
//! sums round differently, agree on the first peak at 0.12 m to 0.007 rho g H, where at
//! 0.01 m they differed by 0.19. Both are inside the 25% bound, and the mean there stays within
//! 3.1% of the record. The other figures hardly move from 0.01 m: the mean at 0.16 m a third
//! low, the P2 mean 19% high. P2's largest value in f32 comes at T* = 6.1, near the window's
//! end (f64: 0.33 at T* = 5.9).
//!
//! The 0.01 m rows are those with the pair lists' Verlet candidates, whose sums add the same
//! terms in another order. Before them the f32 row read 0.51 (0.74x) at 0.12 m and 0.22
//! (0.32x) at 0.16 m, the f64 row the same figures as now: the first peaks move by a
//! third with the rounding of the sums, where the means move by 1.3% at most. So the first
//! peak is not a figure that 0.01 m settles; 0.005 m does (above). None of these tests runs
//! by default.
//!
//! (With the shifting of the previous release, which shifted the third layer under the
//! surface along its whole gradient, 0.01 m gave 0.82x / 0.79x at 0.12 m and P2 1.87x / 7.9x;
//! the first peak at 0.12 m sits on the 25% bound and moves with any change of the scheme.)
//!
//! Before the wall Riemann problem (the wall pressure term plain, the repulsive backstop
//! stopping the surge), the first peak was a spike of the wall's ringing, 0.59 to 1.49 at
//! 0.12 m between f32 and f64 at 0.01 m, and the noise 0.067 / 0.047. Now the signal at
//! 0.01 m rises without ringing; f32 and f64 agreed to 0.02 rho g H before the sums' order
//! changed, and now differ by 0.19 at the first peak at 0.12 m and by 0.001 in its mean.
//! At 0.12 m the mean holds at 0.01 m and the first peak is on the bound in f64 (0.75x; f32
//! 1.02x); in f64 the pressure there rises more slowly than in the experiment
//! (0.17 at T* = 2.7 and 0.46 at 2.9, where the record has 0.66 and 0.67), so the window's
//! largest value (0.56 with the earlier shifting) comes late (T* = 3.03) and is not the
//! experiment's impact peak. At
//! 0.16 m the pressure stays a third low: there the simulated surge
//! arrives as a thin sheet that runs up the wall, where the experiment piles up water. At P2
//! the run-up arrives on time (0.16 at T* = 5.0, record 0.13) but stays 17-20% high, and in f32
//! at 0.01 m with the earlier shifting the overturning wave's return hit the gauge at
//! T* = 6.2 with a spike of 1.86.
//!
//! The third missing at 0.16 m is not the gauge: the wall force that the gauges read
//! balances the fluid's momentum (`buchner_gauges_balance_the_fluid_momentum_*`). Nor is it
//! one of this solver's settings: at 0.02 m the mean there stays at 0.32-0.37 with shifting
//! off (0.327), a sound speed twice as high (0.351), the water's viscosity raised 30-fold
//! (0.341) or 300-fold (0.345), the classic scheme (0.371) or h = 2 dp (0.324).
//!
//! Nor is it this solver's alone. TrixiParticles' reference runs of this case (its
//! `validation/dam_break_2d/validation_reference_dam_break_*.json` at commit c11a3be9:
//! weakly compressible SPH at H/40 and H/320 and EDAC at H/80, P1 averaged over 0.151-0.160 m
//! on the wall, P2 over 0.575-0.584 m) read, over the windows above:
//!
//! | run | P1 first peak | P1 mean | P2 peak | P2 mean |
//! |---|---|---|---|---|
//! | TrixiParticles WCSPH H/40 | 0.39 | 0.378 | 0.39 | 0.216 |
//! | TrixiParticles WCSPH H/320 | 0.23 | 0.378 | 0.32 | 0.213 |
//! | TrixiParticles EDAC H/80 | 0.22 | 0.380 | 0.31 | 0.226 |
//! | slidewave 0.01 m (H/60) f64 | 0.23 | 0.357 | 0.36 | 0.228 |
//!
//! So two codes agree at 0.16 m, and the other one's figure does not move from H/40 to H/320:
//! both stay a third below the P1 record there and 12-20% above the P2 record, while at
//! 0.12 m (Adami et al.'s position) this solver meets the P1 record's plateau. The record
//! fits a sensor lower than 0.16 m, or it holds what a 2D single-phase model leaves out (the
//! air, the third dimension); the data do not say which. The `sim_pressure_sensor_P1.csv`
//! kept beside TrixiParticles' P1 record (curves h40, h80, h320 reading 0.49-0.64 after
//! impact) does not say what set-up made it. Its curves reach 0.6 by T* = 2.76, where their
//! reference runs at 0.151-0.160 m are still under 0.13, so it was not made at that height.
//! `buchner_p1_at_0_16_m_and_p2_match_another_code_*` hold this solver to those runs' means.

use slidewave_core::runner::{RunOptions, run};
use slidewave_core::{Real, build};
use slidewave_tests::{buchner_record, load_scenario};

const H: f64 = 0.6;
const G: f64 = 9.81;

/// One sensor as a record places it.
struct Probe {
    name: &'static str,
    /// Height of the gauge on the wall (m).
    z: f64,
    file: &'static str,
    /// T* window of the first peak.
    peak: (f64, f64),
    /// T* window of the mean after impact.
    mean: (f64, f64),
}

const P1_LOW: Probe = Probe {
    name: "P1",
    z: 0.12,
    file: "buchner_2002_dambreak2d_P1__pysph.csv",
    peak: (2.3, 3.2),
    mean: (3.2, 5.2),
};
const P1_HIGH: Probe = Probe {
    name: "P1",
    z: 0.16,
    file: "buchner_2002_dambreak2d_P1__trixiparticles.csv",
    peak: (2.3, 3.2),
    mean: (3.2, 5.2),
};
const P2: Probe = Probe {
    name: "P2",
    z: 0.584,
    file: "buchner_2002_dambreak2d_P2__trixiparticles.csv",
    peak: (4.0, 6.2),
    mean: (4.8, 5.8),
};
const PROBES: [Probe; 3] = [P1_LOW, P1_HIGH, P2];

/// T* and P* at every probe of `PROBES`.
struct Signal {
    t: Vec<f64>,
    p: [Vec<f64>; 3],
}

/// Runs the scenario at `spacing` (None: its own) as `slidewave run` does, and reads every
/// probe from the gauges.csv it writes (every 0.5 ms, at the first step at or after
/// each sample time). `test` names the output folder, so that two tests running at once in
/// one precision and spacing do not write into the same gauges.csv.
fn simulate<T: Real>(spacing: Option<f64>, test: &str) -> Signal {
    let scene = load_scenario("buchner-2002-dam-break.sw", spacing);
    let wall = scene.domain.max[0];
    let dir = std::env::temp_dir().join(format!(
        "slidewave-buchner-{}-{test}-{}-{}",
        std::process::id(),
        T::NAME,
        scene.spacing
    ));
    let _ = std::fs::remove_dir_all(&dir);
    let mut sim = build::<T, 2>(&scene).expect("builds");
    let mut opts = RunOptions::for_scene(&scene, Some(dir.clone()), 2);
    opts.vtk_every = None;
    if let Err(e) = run(&mut sim, &opts, &mut |_| {}) {
        panic!("the run stopped: {e}");
    }
    let (mut rows, header) = slidewave_tests::csv_with_header(&dir.join("gauges.csv"));
    let column = |z: f64| {
        let name = format!("pressure at ({wall};{z}) m [Pa]");
        header
            .iter()
            .position(|h| *h == name)
            .unwrap_or_else(|| panic!("no column {name} in {header:?}"))
    };
    let cols = PROBES.map(|probe| column(probe.z));
    let scale = (G / H).sqrt();
    let rho_g_h = 1000.0 * G * H;
    let mut s = Signal {
        t: Vec::new(),
        p: [Vec::new(), Vec::new(), Vec::new()],
    };
    for row in rows.records() {
        let row = row.expect("a row");
        s.t.push(row[0].parse::<f64>().expect("time") * scale);
        for (k, c) in cols.iter().enumerate() {
            // A dry gauge writes an empty field: atmospheric, 0.
            let p: f64 = row[*c].parse().unwrap_or(0.0);
            s.p[k].push(p / rho_g_h);
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
    s
}

/// Time-weighted mean of (t, y) points (sorted by t) over [a, b].
fn record_mean(points: &[(f64, f64)], a: f64, b: f64) -> f64 {
    let pts: Vec<&(f64, f64)> = points.iter().filter(|(t, _)| *t >= a && *t <= b).collect();
    let (mut area, mut span) = (0.0, 0.0);
    for w in pts.windows(2) {
        let dt = w[1].0 - w[0].0;
        area += 0.5 * (w[0].1 + w[1].1) * dt;
        span += dt;
    }
    area / span
}

/// One position's figures: simulated, record.
#[derive(Debug)]
struct Figures {
    peak: [f64; 2],
    mean: [f64; 2],
    noise: f64,
    /// Largest change between two samples over 3 <= T* <= 5.5.
    jump: f64,
}

fn figures(t: &[f64], p: &[f64], probe: &Probe, record: &[(f64, f64)]) -> Figures {
    let window = |(a, b): (f64, f64)| {
        t.iter()
            .zip(p)
            .filter(move |(t, _)| **t >= a && **t <= b)
            .map(|(_, p)| *p)
    };
    let peak = window(probe.peak).fold(f64::NEG_INFINITY, f64::max);
    let lab_peak = record
        .iter()
        .filter(|(t, _)| *t >= probe.peak.0 && *t <= probe.peak.1)
        .map(|(_, p)| *p)
        .fold(f64::NEG_INFINITY, f64::max);
    let after: Vec<f64> = window(probe.mean).collect();
    let mean = after.iter().sum::<f64>() / after.len() as f64;
    let idx: Vec<usize> = (0..t.len())
        .filter(|&i| t[i] >= 3.0 && t[i] <= 5.5)
        .collect();
    let noise = (idx
        .iter()
        .map(|&i| {
            let (a, b) = (i.saturating_sub(60), (i + 61).min(p.len()));
            let m = p[a..b].iter().sum::<f64>() / (b - a) as f64;
            (p[i] - m).powi(2)
        })
        .sum::<f64>()
        / idx.len() as f64)
        .sqrt();
    let jump = idx
        .windows(2)
        .map(|w| (p[w[1]] - p[w[0]]).abs())
        .fold(0.0, f64::max);
    Figures {
        peak: [peak, lab_peak],
        mean: [mean, record_mean(record, probe.mean.0, probe.mean.1)],
        noise,
        jump,
    }
}

impl Figures {
    /// Whether the targets hold: first peak within 25%, mean within 10%.
    fn meets_targets(&self) -> bool {
        (self.peak[0] - self.peak[1]).abs() <= 0.25 * self.peak[1]
            && (self.mean[0] - self.mean[1]).abs() <= 0.10 * self.mean[1]
    }
}

/// Every probe's figures, printed; None (skipped) without the records.
fn compare(label: &str, s: &Signal) -> Option<[Figures; 3]> {
    let mut out = Vec::new();
    for (probe, p) in PROBES.iter().zip(&s.p) {
        let record = buchner_record(probe.file)?;
        let f = figures(&s.t, p, probe, &record);
        eprintln!(
            "{label}, {} at {} m: first peak {:.3} (record {:.3}, ratio {:.2}), mean after impact {:.3} (record {:.3}, {:+.1}%), noise {:.3}, largest jump {:.3}",
            probe.name,
            probe.z,
            f.peak[0],
            f.peak[1],
            f.peak[0] / f.peak[1],
            f.mean[0],
            f.mean[1],
            100.0 * (f.mean[0] - f.mean[1]) / f.mean[1],
            f.noise,
            f.jump
        );
        out.push(f);
    }
    <[Figures; 3]>::try_from(out).ok()
}

/// Mean P* of TrixiParticles' reference runs (module doc) at P1, 0.151-0.160 m, over
/// 3.2 <= T* <= 5.2 and at P2, 0.575-0.584 m, over 4.8 <= T* <= 5.8: the middle of their
/// three runs' spread (0.378-0.380 and 0.213-0.226).
const OTHER_CODE_MEANS: [f64; 2] = [0.379, 0.219];

/// Asserts that `f`'s simulated mean at the sensor `name` is within `bound` (a fraction) of
/// the other code's `other`.
fn assert_near_other_code(name: &str, f: &Figures, other: f64, bound: f64) {
    let off = (f.mean[0] - other) / other;
    assert!(
        off.abs() <= bound,
        "{name}: mean {:.3} is {:+.1}% from the other code's {other:.3}",
        f.mean[0],
        100.0 * off
    );
}

/// What the default suite asserts at 0.02 m: P1's plateau at 0.12 m within 10% of its
/// record; at 0.16 m the mean within 15% of TrixiParticles' runs (measured -11% in f64,
/// -10% in f32; 0.01 m narrows it to -6%, which the long test holds to 10%); and after the
/// impact at both P1 positions no jump between two samples 0.5 ms apart above 0.2 rho g H
/// and a noise under 0.1 rho g H (measured: jumps up to 0.07, noise up to 0.065; before the
/// wall Riemann problem the noise was 0.11 to 0.12 here).
fn coarse<T: Real>() {
    let Some([low, high, _]) = compare(
        &format!("buchner {} 0.02 m", T::NAME),
        &simulate::<T>(None, "plateau"),
    ) else {
        return;
    };
    assert!(
        (low.mean[0] - low.mean[1]).abs() <= 0.10 * low.mean[1],
        "plateau at 0.12 m: {low:?}"
    );
    assert_near_other_code("P1 at 0.16 m", &high, OTHER_CODE_MEANS[0], 0.15);
    for f in [&low, &high] {
        assert!(f.jump < 0.2 && f.noise < 0.1, "noise: {f:?}");
    }
}

#[test]
fn buchner_plateau_and_noise_at_0_02_m_f64() {
    coarse::<f64>();
}

#[test]
fn buchner_plateau_and_noise_at_0_02_m_f32() {
    coarse::<f32>();
}

/// The targets at `spacing` (first peak within 25%, mean after impact within 10%) at
/// the probes `which` of `PROBES`.
fn targets<T: Real>(spacing: f64, which: &[usize]) {
    let Some(all) = compare(
        &format!("buchner {} {spacing} m", T::NAME),
        &simulate::<T>(
            Some(spacing),
            &which
                .iter()
                .map(|k| format!("probe{k}"))
                .collect::<Vec<_>>()
                .join("-"),
        ),
    ) else {
        return;
    };
    for &k in which {
        let (f, probe) = (&all[k], &PROBES[k]);
        assert!(f.meets_targets(), "{} at {} m: {f:?}", probe.name, probe.z);
    }
}

#[test]
#[ignore = "does not match yet (0.01 m, f64): first peak 0.516 against 0.691 (0.75x), just outside the 25% bound; mean +0.1%"]
fn buchner_p1_at_0_2_h_meets_the_targets_f64() {
    targets::<f64>(0.01, &[0]);
}

#[test]
#[ignore = "long (0.01 m, about a minute on two cores) and not settled: first peak 0.704 against 0.691 (1.02x), mean +0.4%, but 0.514 (0.74x) before the sums' order changed (the module doc)"]
fn buchner_p1_at_0_2_h_meets_the_targets_f32() {
    targets::<f32>(0.01, &[0]);
}

// At 0.005 m (H/120) f64 and f32 agree on the first peak at 0.12 m: 0.539 and 0.546 (0.78x
// and 0.79x), the means +2.7% and +3.1% (the module doc).
#[test]
#[ignore = "long: 0.005 m to T* = 7.3, 18 minutes for both precisions at once on two cores; measured first peak 0.539 (0.78x), mean +2.7%"]
fn buchner_p1_at_0_2_h_meets_the_targets_at_0_005_m_f64() {
    targets::<f64>(0.005, &[0]);
}

#[test]
#[ignore = "long: 0.005 m to T* = 7.3, 18 minutes for both precisions at once on two cores; measured first peak 0.546 (0.79x), mean +3.1%"]
fn buchner_p1_at_0_2_h_meets_the_targets_at_0_005_m_f32() {
    targets::<f32>(0.005, &[0]);
}

#[test]
#[ignore = "does not match yet (0.01 m, f64): P1 at 0.16 m first peak 0.33x, mean after impact -34%; P2 first peak 1.51x, mean +20%; another code reads the same (see the module doc)"]
fn buchner_p1_at_0_16_m_and_p2_match_the_records_f64() {
    targets::<f64>(0.01, &[1, 2]);
}

/// At 0.01 m the means at 0.16 m and at P2 within 10% of TrixiParticles' reference runs
/// (module doc): 10% because their three runs, from H/40 to H/320 and with two schemes, spread
/// by 1% at P1 and 6% at P2. Measured: 0.357 at 0.16 m (-5.8%) and 0.228 at P2 (+4.1%) in
/// f64, 0.358 (-5.5%) and 0.226 (+3.2%) in f32 (0.223, +1.8%, before the Verlet candidates).
fn against_other_code<T: Real>() {
    let Some([_, high, p2]) = compare(
        &format!("buchner {} 0.01 m", T::NAME),
        &simulate::<T>(Some(0.01), "other-code"),
    ) else {
        return;
    };
    assert_near_other_code("P1 at 0.16 m", &high, OTHER_CODE_MEANS[0], 0.10);
    assert_near_other_code("P2", &p2, OTHER_CODE_MEANS[1], 0.10);
}

#[test]
#[ignore = "long: 0.01 m to T* = 7.3 (about a minute on two cores); measured -5.8% at 0.16 m, +4.1% at P2"]
fn buchner_p1_at_0_16_m_and_p2_match_another_code_f64() {
    against_other_code::<f64>();
}

#[test]
#[ignore = "long: 0.01 m to T* = 7.3 (about a minute on two cores); measured -5.5% at 0.16 m, +3.2% at P2"]
fn buchner_p1_at_0_16_m_and_p2_match_another_code_f32() {
    against_other_code::<f32>();
}

/// The wall force that the pressure gauges read balances the fluid's momentum. Between two
/// times the change of the fluid's x-momentum, P_x = sum m v_x, is the impulse of the left
/// wall's pressure less the right wall's, each the gauge pressure integrated up the wall.
/// The floor's no-slip shear on water of 1 mPa s is negligible. What the gauges cannot see
/// is the part of the wall force that is not pressure: the Riemann wall term's dissipation
/// (its P* above the mean of p_a and p_w for fluid moving into the wall) and the repulsive
/// backstop.
///
/// Measured over 0.75-1.3 s (T* 3.0-5.3, from just after the first peak to the plateau's
/// end) at 0.02 m: P_x falls by 272.4 N s/m (f64; f32 271.1). The gauges give 229.8 (left
/// 268.5, right 498.3; f32 229.7), and the wall particles' extrapolated pressures, summed
/// over each wall's first layer, 234.2. So the gauges miss 8.6% of the right wall's impulse
/// (f32 8.3%). With `set scheme classic` (plain wall pressure) they miss 1.0%: the missing
/// share is the Riemann wall term's dissipation, a push that no pressure reading shows. The
/// bound is 12% of the right wall's impulse. It would catch a gauge that misread the wall
/// force by a third, which is how far P1 at 0.16 m is below its record (see the module doc).
fn wall_force_balance<T: Real>() {
    let scene = load_scenario("buchner-2002-dam-break.sw", None);
    let (tank, top, dp) = (scene.domain.max[0], scene.domain.max[1], scene.spacing);
    let mut sim = build::<T, 2>(&scene).expect("builds");
    // The gauge pressure integrated up the wall at x, dry points (NaN) and suction as 0.
    let force = |sim: &slidewave_core::Simulation<T, 2>, x: f64| {
        let dy = 0.5 * dp;
        (0..(top / dy) as usize)
            .map(|k| {
                let p = slidewave_core::gauges::pressure_at(sim, &[x, (k as f64 + 0.5) * dy]);
                if p.is_finite() { p.max(0.0) * dy } else { 0.0 }
            })
            .sum::<f64>()
    };
    let momentum = |sim: &slidewave_core::Simulation<T, 2>| {
        let f = &sim.fluid;
        (0..f.len())
            .map(|i| f.mass[i].to_f64() * f.vel[i][0].to_f64())
            .sum::<f64>()
    };
    let (t0, t1, dt) = (0.75, 1.3, 0.005);
    slidewave_tests::advance(&mut sim, t0, 2);
    let start = momentum(&sim);
    let (mut left, mut right) = (0.0, 0.0);
    let mut last = (force(&sim, 0.0), force(&sim, tank));
    for k in 1..=((t1 - t0) / dt).round() as usize {
        slidewave_tests::advance(&mut sim, t0 + k as f64 * dt, 2);
        let now = (force(&sim, 0.0), force(&sim, tank));
        left += 0.5 * (last.0 + now.0) * dt;
        right += 0.5 * (last.1 + now.1) * dt;
        last = now;
    }
    let change = momentum(&sim) - start;
    let miss = (change - (left - right)).abs() / right;
    eprintln!(
        "buchner {}: P_x change {change:.1} N s/m, gauge impulse left - right {:.1} (left {left:.1}, right {right:.1}): {:.1}% of the right wall's impulse unaccounted",
        T::NAME,
        left - right,
        100.0 * miss
    );
    assert!(miss <= 0.12, "{:.1}% of the wall impulse", 100.0 * miss);
}

#[test]
fn buchner_gauges_balance_the_fluid_momentum_f64() {
    wall_force_balance::<f64>();
}

#[test]
fn buchner_gauges_balance_the_fluid_momentum_f32() {
    wall_force_balance::<f32>();
}
