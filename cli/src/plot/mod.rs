//! `slidewave plot DIR` (and `run --plot`): PNG pictures of one run, into DIR/plots:
//! `gauges.png` (each surface, pressure and front gauge against time, with the scene's
//! laboratory record where it names one), `tracks.png` (each rigid body's displacement,
//! velocity, path and the fluid's force on it), `profiles.png` (each profile at its times)
//! and `snapshot_<t>s.png` (the particles at chosen times, coloured by material or speed).

pub mod chart;

use crate::compare::series::Table;
use crate::record::Record;
use chart::{Cloud, Mark, Panel, Series};
use slidewave_core::io::vtk::read_vtu;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// What a particle snapshot is coloured by.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Colour {
    /// One colour per material.
    Material,
    /// Velocity magnitude, viridis from 0 to the snapshot's largest speed.
    Speed,
}

/// Which pictures `plot` draws.
#[derive(Clone, Debug)]
pub struct Options {
    /// Snapshot times (s): the snapshot nearest each; empty: the first, middle and last.
    pub at: Vec<f64>,
    /// Colouring of the snapshots.
    pub colour: Colour,
    /// Width of every picture (pixels).
    pub width: u32,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            at: Vec::new(),
            colour: Colour::Material,
            width: 1000,
        }
    }
}

use crate::output_dir::RunSummary as RunInfo;

/// The unit in a header's brackets, for an axis name.
fn unit(header: &str) -> &str {
    header
        .rsplit_once('[')
        .map_or("", |(_, u)| u.trim_end_matches(']'))
}

fn is_gauge(header: &str) -> bool {
    header.starts_with("surface at")
        || header.starts_with("pressure at")
        || header.starts_with("front x")
}

/// The record's series drawn beside the gauge in gauges.csv column `c`: dots where the
/// record is sparse (a digitised figure), a dashed line where it is dense (a sampled signal).
fn record_series(record: Option<&Record>, c: usize) -> Option<Series> {
    let s = record?.series.iter().find(|s| s.csv == c)?;
    let points: Vec<(f64, f64)> = s.times.iter().copied().zip(s.values.clone()).collect();
    Some(Series {
        name: "record".into(),
        mark: if points.len() <= 200 {
            Mark::Points
        } else {
            Mark::Dashed
        },
        points,
        labels: Vec::new(),
    })
}

/// gauges.png and tracks.png from gauges.csv, with the scene's laboratory record beside the
/// gauges it has.
fn gauge_pictures(
    dir: &Path,
    out: &Path,
    run: &RunInfo,
    o: &Options,
) -> Result<Vec<PathBuf>, String> {
    let path = dir.join("gauges.csv");
    if !path.exists() {
        return Ok(Vec::new());
    }
    let t = Table::read(&path)?;
    let time = t.column(0);
    let series = |c: usize| -> Vec<(f64, f64)> { time.iter().copied().zip(t.column(c)).collect() };
    let mut written = Vec::new();
    let record = match run.reference.as_ref().map(Record::read) {
        Some(Ok(r)) => Some(r),
        Some(Err(e)) => {
            eprintln!("plot: {e}; the gauges are drawn without it");
            None
        }
        None => None,
    };
    let gauges: Vec<Panel> = (1..t.header.len())
        .filter(|&c| is_gauge(&t.header[c]))
        .map(|c| {
            let recorded = record_series(record.as_ref(), c);
            let name = if recorded.is_some() { "run" } else { "" };
            Panel {
                title: if t.column(c).iter().all(|v| !v.is_finite()) {
                    format!("{}: no values (dry the whole run)", t.header[c])
                } else {
                    t.header[c].clone()
                },
                x: "time [s]".into(),
                y: unit(&t.header[c]).to_string(),
                series: std::iter::once(Series::line(name, series(c)))
                    .chain(recorded)
                    .collect(),
            }
        })
        .collect();
    if !gauges.is_empty() {
        let p = out.join("gauges.png");
        chart::panels(&p, &gauges, 1, (o.width, 260))?;
        written.push(p);
    }
    // Track columns come in groups: centre (D), velocity (D), displacement, force (D), torque.
    let mut tracks = Vec::new();
    let mut c = 1;
    while c < t.header.len() {
        if is_gauge(&t.header[c]) {
            c += 1;
            continue;
        }
        let Some(name) = t.header[c].split(" centre ").next().map(str::to_string) else {
            c += 1;
            continue;
        };
        let d = (c..t.header.len())
            .take_while(|&k| t.header[k].starts_with(&format!("{name} centre ")))
            .count();
        if d == 0 || c + 2 * d >= t.header.len() {
            c += 1;
            continue;
        }
        let (cx, cz) = (c, c + d - 1);
        tracks.push(Panel {
            title: format!("{name}: displacement along its path"),
            x: "time [s]".into(),
            y: "m".into(),
            series: vec![Series::line("", series(c + 2 * d))],
        });
        tracks.push(Panel {
            title: format!("{name}: velocity"),
            x: "time [s]".into(),
            y: "m/s".into(),
            series: (c + d..c + 2 * d)
                .map(|k| Series::line(t.header[k].clone(), series(k)))
                .collect(),
        });
        tracks.push(Panel {
            title: format!("{name}: path of the centre of mass"),
            x: "x [m]".into(),
            y: "z [m]".into(),
            series: vec![Series::line(
                "",
                t.column(cx).into_iter().zip(t.column(cz)).collect(),
            )],
        });
        let force = c + 2 * d + 1;
        let forces = (force..(force + d).min(t.header.len()))
            .take_while(|&k| t.header[k].starts_with(&format!("{name} force ")))
            .count();
        if forces > 0 {
            tracks.push(Panel {
                title: format!("{name}: fluid force (mean over each row)"),
                x: "time [s]".into(),
                y: unit(&t.header[force]).to_string(),
                series: (force..force + forces)
                    .map(|k| Series::line(t.header[k].clone(), series(k)))
                    .collect(),
            });
        }
        let torques = (force + forces..t.header.len())
            .take_while(|&k| t.header[k].starts_with(&format!("{name} torque")))
            .count();
        c = force + forces + torques;
    }
    if !tracks.is_empty() {
        let p = out.join("tracks.png");
        chart::panels(&p, &tracks, 2, (o.width, 320))?;
        written.push(p);
    }
    Ok(written)
}

/// profiles.png from profiles.csv: one panel per profile, a line per time.
fn profile_picture(dir: &Path, out: &Path, o: &Options) -> Result<Vec<PathBuf>, String> {
    let path = dir.join("profiles.csv");
    if !path.exists() {
        return Ok(Vec::new());
    }
    let t = Table::read(&path)?;
    let mut panels: Vec<Panel> = Vec::new();
    for r in &t.rows {
        let (profile, time, x, z) = (r[0] as usize, r[1], r[3], r[5]);
        while panels.len() <= profile {
            panels.push(Panel {
                title: format!("profile {}", panels.len()),
                x: "x [m]".into(),
                y: "surface [m]".into(),
                series: Vec::new(),
            });
        }
        let p = &mut panels[profile];
        let name = format!("t = {time} s");
        match p.series.iter_mut().find(|s| s.name == name) {
            Some(s) => s.points.push((x, z)),
            None => p.series.push(Series::line(name, vec![(x, z)])),
        }
    }
    if panels.is_empty() {
        return Ok(Vec::new());
    }
    let p = out.join("profiles.png");
    chart::panels(&p, &panels, 1, (o.width, 320))?;
    Ok(vec![p])
}

/// The snapshot pictures.
fn snapshot_pictures(
    dir: &Path,
    out: &Path,
    run: &RunInfo,
    o: &Options,
) -> Result<Vec<PathBuf>, String> {
    let stem = slidewave_core::runner::file_stem(&run.scene);
    let pvd = dir.join(format!("{stem}.pvd"));
    if !pvd.exists() {
        return Ok(Vec::new());
    }
    let entries = crate::compare::fields::pvd_entries(&pvd)?;
    if entries.is_empty() {
        return Ok(Vec::new());
    }
    let picks: Vec<usize> = if o.at.is_empty() {
        let mut v = vec![0, entries.len() / 2, entries.len() - 1];
        v.dedup();
        v
    } else {
        o.at.iter()
            .map(|&t| {
                (0..entries.len())
                    .min_by(|&a, &b| {
                        (entries[a].0 - t)
                            .abs()
                            .total_cmp(&(entries[b].0 - t).abs())
                    })
                    .unwrap_or(0)
            })
            .collect()
    };
    let walls = read_vtu(&dir.join(format!("{stem}_walls.vtu"))).ok();
    let vertical = run.dimension - 1;
    let mut written = Vec::new();
    for k in picks {
        let (time, file) = &entries[k];
        let set = read_vtu(&dir.join(file)).map_err(|e| e.to_string())?;
        let mut points: Vec<(f64, f64)> = Vec::new();
        let mut colours = Vec::new();
        let speed = set.field("velocity").map(|(_, v)| {
            v.chunks_exact(3)
                .map(|c| (c[0] * c[0] + c[1] * c[1] + c[2] * c[2]).sqrt())
                .collect::<Vec<f64>>()
        });
        let material = set.field("material").map(|(_, v)| v.to_vec());
        let vmax = speed
            .as_ref()
            .map_or(0.0, |s| s.iter().copied().fold(0.0, f64::max));
        // The walls first, in grey, so the fluid is drawn over them.
        if let Some(w) = &walls {
            for p in &w.points {
                points.push((p[0], p[vertical]));
                colours.push((190, 190, 190));
            }
        }
        let mut used = Vec::new();
        for (i, p) in set.points.iter().enumerate() {
            points.push((p[0], p[vertical]));
            colours.push(match o.colour {
                Colour::Speed => chart::viridis(
                    speed
                        .as_ref()
                        .map_or(0.0, |s| if vmax > 0.0 { s[i] / vmax } else { 0.0 }),
                ),
                Colour::Material => {
                    let m = material.as_ref().map_or(0, |m| m[i] as usize);
                    if !used.contains(&m) {
                        used.push(m);
                    }
                    chart::material_colour(m)
                }
            });
        }
        used.sort_unstable();
        let legend = match o.colour {
            Colour::Material => used
                .iter()
                .map(|&m| {
                    let name = run.materials.get(m).cloned();
                    (
                        name.unwrap_or_else(|| format!("material {m}")),
                        chart::material_colour(m),
                    )
                })
                .collect(),
            Colour::Speed => Vec::new(),
        };
        let (x0, x1) = bounds(points.iter().map(|p| p.0), run.spacing);
        let (z0, z1) = bounds(points.iter().map(|p| p.1), run.spacing);
        let title = match o.colour {
            Colour::Speed => format!(
                "{} at t = {time:.4} s: speed from 0 (dark) to {vmax:.3} m/s (yellow)",
                run.scene
            ),
            Colour::Material => format!("{} at t = {time:.4} s", run.scene),
        };
        let cloud = Cloud {
            title,
            points,
            colours,
            bounds: (x0, x1, z0, z1),
            legend,
        };
        let p = out.join(format!("snapshot_{time:.4}s.png"));
        chart::cloud(&p, &cloud, o.width)?;
        written.push(p);
    }
    Ok(written)
}

fn bounds(values: impl Iterator<Item = f64>, pad: f64) -> (f64, f64) {
    let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| {
        (l.min(v), h.max(v))
    });
    if lo.is_finite() && hi > lo {
        (lo - pad, hi + pad)
    } else {
        (0.0, 1.0)
    }
}

/// Draws every picture of the run in `dir` into `dir/plots`; returns the files written.
pub fn plot(dir: &Path, o: &Options) -> Result<Vec<PathBuf>, String> {
    let run = RunInfo::read(dir)?;
    let out = dir.join("plots");
    std::fs::create_dir_all(&out).map_err(|e| format!("cannot create {}: {e}", out.display()))?;
    let mut written = gauge_pictures(dir, &out, &run, o)?;
    written.extend(profile_picture(dir, &out, o)?);
    written.extend(snapshot_pictures(dir, &out, &run, o)?);
    Ok(written)
}

/// `slidewave plot DIR`: exit 0, 1 when a picture could not be drawn, 2 when DIR is not an
/// output folder.
pub fn command(dir: &Path, o: &Options) -> ExitCode {
    if let Err(e) = RunInfo::read(dir) {
        eprintln!("error: {e}");
        return ExitCode::from(2);
    }
    match plot(dir, o) {
        Ok(files) => {
            for f in files {
                println!("written: {}", f.display());
            }
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(1)
        }
    }
}

/// Labelled points joined by a thin line (the study's chart: one series per precision).
pub fn labelled(name: &str, points: Vec<(f64, f64)>, labels: Vec<String>) -> Series {
    Series {
        name: name.into(),
        points,
        mark: Mark::Points,
        labels,
    }
}
