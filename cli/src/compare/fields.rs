//! Two runs' particle fields on their last common snapshot: matched particle by particle (by
//! id) where both runs have the same particles, else averaged onto a common grid of cells two
//! of the coarser spacings wide; the free surface as the top of each column of cells.

use super::series::{Difference, difference};
use slidewave_core::io::vtk::{PointSet, read_vtu};
use std::collections::HashMap;
use std::path::Path;

/// The snapshots a `.pvd` lists: (time, file).
pub fn pvd_entries(path: &Path) -> Result<Vec<(f64, String)>, String> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    let attr = |line: &str, key: &str| -> Option<String> {
        let rest = line.split(&format!("{key}=\"")).nth(1)?;
        Some(rest.split('"').next()?.to_string())
    };
    Ok(text
        .lines()
        .filter(|l| l.contains("<DataSet"))
        .filter_map(|l| {
            let t = attr(l, "timestep")?.parse().ok()?;
            Some((t, attr(l, "file")?))
        })
        .collect())
}

/// The last snapshot of A whose time B also has (within a third of A's snapshot interval):
/// (time of A, file of A, time of B, file of B).
pub fn last_common(a: &[(f64, String)], b: &[(f64, String)]) -> Option<(f64, String, f64, String)> {
    for (k, (ta, fa)) in a.iter().enumerate().rev() {
        let interval = if k > 0 {
            ta - a[k - 1].0
        } else {
            a.get(1).map_or(f64::INFINITY, |n| n.0 - ta)
        };
        let tol = (interval / 3.0).max(1e-9);
        if let Some((tb, fb)) = b
            .iter()
            .min_by(|x, y| (x.0 - ta).abs().total_cmp(&(y.0 - ta).abs()))
            && (tb - ta).abs() <= tol
        {
            return Some((*ta, fa.clone(), *tb, fb.clone()));
        }
    }
    None
}

/// The field differences on one snapshot.
#[derive(Clone, Debug, serde::Serialize)]
pub struct FieldDifferences {
    /// Snapshot time in A and in B (s).
    pub time: [f64; 2],
    /// "id" (particle by particle) or "grid" (cell averages).
    pub matched_by: String,
    /// Particles (or cells) compared.
    pub compared: usize,
    /// |v_A - v_B| (m/s), normalised by A's largest speed.
    pub velocity: Difference,
    /// p_A - p_B (Pa), normalised by A's pressure range.
    pub pressure: Difference,
    /// Free-surface height per column (m), normalised by A's range of it.
    pub surface: Difference,
}

/// Velocity (3 components), pressure and id of a snapshot.
struct Particles {
    pos: Vec<[f64; 3]>,
    vel: Vec<[f64; 3]>,
    pres: Vec<f64>,
    id: Vec<i64>,
}

fn particles(set: PointSet, file: &Path) -> Result<Particles, String> {
    let need = |name: &str, comps: usize| -> Result<Vec<f64>, String> {
        match set.field(name) {
            Some((c, v)) if c == comps && v.len() == comps * set.points.len() => Ok(v.to_vec()),
            _ => Err(format!(
                "{} has no {name} array of {comps} component(s) per particle",
                file.display()
            )),
        }
    };
    let v = need("velocity", 3)?;
    let pres = need("pressure", 1)?;
    let id = need("id", 1)?;
    Ok(Particles {
        vel: v.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect(),
        pres,
        id: id.iter().map(|&x| x as i64).collect(),
        pos: set.points,
    })
}

/// The free-surface height of each column of width `cell` (keyed by column index; the last
/// axis of `dim` is up): the highest particle in it plus half a spacing.
fn surface(p: &Particles, dim: usize, cell: f64, dp: f64) -> HashMap<(i64, i64), f64> {
    let mut top = HashMap::new();
    for x in &p.pos {
        let key = (
            (x[0] / cell).floor() as i64,
            if dim == 3 {
                (x[1] / cell).floor() as i64
            } else {
                0
            },
        );
        let z = x[dim - 1] + 0.5 * dp;
        top.entry(key)
            .and_modify(|t: &mut f64| *t = t.max(z))
            .or_insert(z);
    }
    top
}

/// Cell averages of velocity and pressure.
fn cell_means(p: &Particles, dim: usize, cell: f64) -> HashMap<[i64; 3], ([f64; 3], f64)> {
    let mut sums: HashMap<[i64; 3], ([f64; 3], f64, f64)> = HashMap::new();
    for ((x, v), pr) in p.pos.iter().zip(&p.vel).zip(&p.pres) {
        let key = [0, 1, 2].map(|d| {
            if d < dim {
                (x[d] / cell).floor() as i64
            } else {
                0
            }
        });
        let e = sums.entry(key).or_insert(([0.0; 3], 0.0, 0.0));
        for (s, c) in e.0.iter_mut().zip(v) {
            *s += c;
        }
        e.1 += pr;
        e.2 += 1.0;
    }
    sums.into_iter()
        .map(|(k, (v, p, n))| (k, (v.map(|c| c / n), p / n)))
        .collect()
}

fn norm(v: &[f64; 3]) -> f64 {
    (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
}

/// Compares the snapshots `fa` (A) and `fb` (B): `dim` the dimension, `dp` the coarser
/// spacing of the two runs (m), `floors` the resolution floors of speed and pressure.
pub fn compare_fields(
    (fa, fb): (&Path, &Path),
    time: [f64; 2],
    (dim, dp): (usize, f64),
    [speed_floor, pressure_floor]: [f64; 2],
) -> Result<FieldDifferences, String> {
    let a = particles(read_vtu(fa).map_err(|e| e.to_string())?, fa)?;
    let b = particles(read_vtu(fb).map_err(|e| e.to_string())?, fb)?;
    let cell = 2.0 * dp;
    let mut ida = a.id.clone();
    let mut idb = b.id.clone();
    ida.sort_unstable();
    idb.sort_unstable();
    let (matched_by, va, vb, pa, pb) = if ida == idb {
        let index: HashMap<i64, usize> = b.id.iter().enumerate().map(|(i, &k)| (k, i)).collect();
        let mut dv = Vec::with_capacity(a.id.len());
        let mut pb = Vec::with_capacity(a.id.len());
        for (i, k) in a.id.iter().enumerate() {
            let j = index[k];
            let d = [0, 1, 2].map(|c| a.vel[i][c] - b.vel[j][c]);
            dv.push(norm(&d));
            pb.push(b.pres[j]);
        }
        // The velocity difference is |v_A - v_B|: compared against zero, scaled by A's speeds.
        let speeds: Vec<f64> = a.vel.iter().map(norm).collect();
        ("id", speeds, dv, a.pres.clone(), pb)
    } else {
        let (ma, mb) = (cell_means(&a, dim, cell), cell_means(&b, dim, cell));
        let mut keys: Vec<&[i64; 3]> = ma.keys().filter(|k| mb.contains_key(*k)).collect();
        keys.sort();
        let (mut speeds, mut dv, mut pa, mut pb) = (vec![], vec![], vec![], vec![]);
        for k in keys {
            let (x, y) = (&ma[k], &mb[k]);
            speeds.push(norm(&x.0));
            dv.push(norm(&[0, 1, 2].map(|c| x.0[c] - y.0[c])));
            pa.push(x.1);
            pb.push(y.1);
        }
        ("grid", speeds, dv, pa, pb)
    };
    let compared = va.len();
    // Velocity: the differences |v_A - v_B| against zero, scaled by A's largest speed.
    let vmax = va.iter().copied().fold(0.0, f64::max).max(speed_floor);
    let zeros = vec![0.0; vb.len()];
    let mut velocity = difference(&zeros, &vb, vmax);
    velocity.pearson = None;
    let pressure = difference(&pa, &pb, pressure_floor);
    let (sa, sb) = (surface(&a, dim, cell, dp), surface(&b, dim, cell, dp));
    let mut cols: Vec<&(i64, i64)> = sa.keys().filter(|k| sb.contains_key(*k)).collect();
    cols.sort();
    let za: Vec<f64> = cols.iter().map(|k| sa[*k]).collect();
    let zb: Vec<f64> = cols.iter().map(|k| sb[*k]).collect();
    let surface = difference(&za, &zb, dp);
    Ok(FieldDifferences {
        time,
        matched_by: matched_by.into(),
        compared,
        velocity,
        pressure,
        surface,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_last_common_snapshot_matches_times_within_a_third_of_the_interval() {
        let a: Vec<(f64, String)> = (0..5).map(|k| (k as f64 * 0.1, format!("a{k}"))).collect();
        let b: Vec<(f64, String)> = (0..4)
            .map(|k| (k as f64 * 0.1 + 0.002, format!("b{k}")))
            .collect();
        let (ta, fa, tb, fb) = last_common(&a, &b).expect("common");
        assert_eq!((fa.as_str(), fb.as_str()), ("a3", "b3"));
        assert!((ta - 0.3).abs() < 1e-12 && (tb - 0.302).abs() < 1e-12);
        let far: Vec<(f64, String)> = vec![(0.05, "x".into())];
        assert!(last_common(&a, &far).is_none());
    }
}
