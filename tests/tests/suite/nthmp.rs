//! What the NTHMP landslide benchmarks' tests share: a run read back as gauge elevations,
//! the record on the run's clock, and the comparison over each gauge's first wave.

use slidewave_core::runner::{RunOptions, run};
use slidewave_core::scene::Scene;
use slidewave_core::{Real, build};
use slidewave_tests::{compare_wave, reference_data};

/// Gauge series from a run: times (s) and the elevation above still water (m) at WG1-WG4.
pub struct Series {
    /// Times (s).
    pub t: Vec<f64>,
    /// Elevation above still water per gauge (m).
    pub eta: Vec<Vec<f64>>,
    /// The beads' front along x at the end (m).
    pub runout: f64,
    /// Particles excluded during the run.
    pub excluded: usize,
}

/// The record on the simulation's clock: times (s) and the elevation at WG1-WG4 (m).
pub type Record = (Vec<f64>, [Vec<f64>; 4]);

/// Runs `scene` as `slidewave run` does, to `until` s, and reads its gauges as elevations
/// above the still-water `level` (m).
pub fn simulate<T: Real>(scene: &Scene, until: f64, label: &str, level: f64) -> Series {
    let dir = std::env::temp_dir().join(format!(
        "slidewave-nthmp-{}-{}-{label}-{}-{}",
        scene.name,
        std::process::id(),
        T::NAME,
        scene.spacing
    ));
    let _ = std::fs::remove_dir_all(&dir);
    let mut scene = scene.clone();
    scene.duration = until;
    let mut sim = build::<T, 2>(&scene).expect("builds");
    let mut opts = RunOptions::for_scene(&scene, Some(dir.clone()), 2);
    opts.vtk_every = None;
    if let Err(e) = run(&mut sim, &opts, &mut |_| {}) {
        panic!("the run stopped: {e}");
    }
    let (mut rows, _) = slidewave_tests::csv_with_header(&dir.join("gauges.csv"));
    let mut s = Series {
        t: Vec::new(),
        eta: vec![Vec::new(); scene.output.gauges.len()],
        runout: sim.slide_front().expect("beads"),
        excluded: sim.exclusions.count.iter().sum(),
    };
    for row in rows.records() {
        let row = row.expect("a row");
        s.t.push(row[0].parse().expect("time"));
        for (g, eta) in s.eta.iter_mut().enumerate() {
            eta.push(row[g + 1].parse::<f64>().unwrap_or(level) - level);
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
    s
}

/// The record `file` on the simulation's clock (the scenario's shift and scales): times (s)
/// and the elevation at WG1-WG4 (m); None (skipped) without the data folder.
pub fn record(scene: &Scene, file: &str) -> Option<Record> {
    let path = reference_data(file)?;
    let r = scene
        .output
        .reference
        .as_ref()
        .expect("the scenario names its record");
    let text = std::fs::read_to_string(path).expect("readable record");
    let (mut t, mut eta) = (Vec::new(), <[Vec<f64>; 4]>::default());
    for line in text.lines().filter(|l| !l.trim_start().starts_with('#')) {
        let v: Vec<f64> = line
            .split_whitespace()
            .map(|x| x.parse().expect("a number"))
            .collect();
        t.push(v[0] * r.time_scale + r.time_shift);
        for g in 0..4 {
            // The scenario's value shift turns elevation into surface height; undo it here.
            eta[g].push(v[g + 1] * r.value_scale);
        }
    }
    Some((t, eta))
}

/// First-wave window of a recorded gauge (s, on the simulation's clock): from 0.3 s before
/// its first departure from still water by 5% of its range to its first up-crossing of still
/// water after the first trough; and the time of that trough.
pub fn first_wave(t: &[f64], eta: &[f64]) -> (f64, f64, f64) {
    let max = eta.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let min = eta.iter().copied().fold(f64::INFINITY, f64::min);
    let start = eta
        .iter()
        .position(|e| e.abs() > 0.05 * (max - min))
        .unwrap_or(0);
    // The first trough: the first local minimum below 20% of the deepest value.
    let trough = (start + 1..eta.len() - 1)
        .find(|&k| eta[k] < 0.2 * min && eta[k] <= eta[k - 1] && eta[k] <= eta[k + 1])
        .unwrap_or(eta.len() - 1);
    let end = (trough..eta.len())
        .find(|&k| eta[k] >= 0.0)
        .unwrap_or(eta.len() - 1);
    (t[start] - 0.3, t[end], t[trough])
}

/// Compares every gauge whose first trough lies within the run, over its first wave, cut at
/// the run's end where the wave's last rise back to still water comes later (benchmark 5's
/// WG4: trough at 1.90 s, back at still water at 2.11 s, a run of 2 s, after which the end
/// wall's reflection reaches it); prints a line per gauge.
pub fn compare(
    label: &str,
    s: &Series,
    rec: &Record,
) -> Vec<(usize, slidewave_tests::WaveComparison)> {
    let (tm, em) = rec;
    let end = s.t.last().copied().unwrap_or(0.0);
    (0..s.eta.len())
        .map(|g| (g, first_wave(tm, &em[g])))
        .filter(|(_, (_, _, trough))| *trough <= end)
        .map(|(g, (a, b, _))| (g, (a, b.min(end))))
        .map(|(g, (a, b))| {
            let idx: Vec<usize> = (0..tm.len()).filter(|&k| tm[k] >= a && tm[k] <= b).collect();
            let t: Vec<f64> = idx.iter().map(|&k| tm[k]).collect();
            let e: Vec<f64> = idx.iter().map(|&k| em[g][k]).collect();
            let c = compare_wave(&s.t, &s.eta[g], &t, &e, b);
            eprintln!(
                "{label} WG{}: first wave {a:.2}-{b:.2} s: crest {:.2} cm (record {:.2}), trough {:.2} cm (record {:.2}), Pearson {:.3}, NRMSE {:.3}, lead {:+.3} s",
                g + 1,
                100.0 * c.crest[0],
                100.0 * c.crest[1],
                100.0 * c.trough[0],
                100.0 * c.trough[1],
                c.pearson,
                c.nrmse,
                c.lead
            );
            (g, c)
        })
        .collect()
}

/// A gauge's first extremes over a run: (time, value) of its highest and of its lowest
/// elevation (s, m), printed as a line for `gauge`.
pub fn crest_and_trough(t: &[f64], eta: &[f64], gauge: &str) -> ((f64, f64), (f64, f64)) {
    let pick = |better: fn(f64, f64) -> bool| {
        eta.iter().copied().enumerate().fold(
            (0, eta[0]),
            |m, (k, e)| if better(e, m.1) { (k, e) } else { m },
        )
    };
    let ((kc, crest), (kt, trough)) = (pick(|a, b| a > b), pick(|a, b| a < b));
    eprintln!(
        "  {gauge}: crest {:.2} cm at {:.2} s, trough {:.2} cm at {:.2} s",
        100.0 * crest,
        t[kc],
        100.0 * trough,
        t[kt]
    );
    ((t[kc], crest), (t[kt], trough))
}
