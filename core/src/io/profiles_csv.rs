//! profiles.csv in long form: one row per point of a profile (profile index, requested and
//! actual time, x, y in 3D, surface elevation, whose surface), one block per profile time,
//! flushed as written.

use super::gauges_csv::csv_value;
use crate::gauges::material_surface;
use crate::real::Real;
use crate::scene::Profile;
use crate::sim::Simulation;
use std::io::Write;
use std::path::Path;

/// The open profiles.csv of a run.
pub struct ProfileWriter {
    file: std::io::BufWriter<std::fs::File>,
    /// (profile index, time) not yet written, earliest first.
    pending: Vec<(usize, f64)>,
    /// Profile times in all.
    total: usize,
    profiles: Vec<Profile>,
    /// Material names, for the `surface of` column.
    names: Vec<String>,
}

impl ProfileWriter {
    /// Creates the file with its header; `names` are the material names.
    pub fn create(path: &Path, profiles: &[Profile], names: &[String]) -> std::io::Result<Self> {
        let mut file = std::io::BufWriter::new(std::fs::File::create(path)?);
        writeln!(
            file,
            "profile,requested time [s],time [s],x [m],y [m],surface [m],surface of"
        )?;
        Ok(Self::with_file(file, profiles, names))
    }

    /// The profiles.csv of an earlier run, cut back to `len` bytes, with its first
    /// `written` profile times done, to go on appending (resume).
    pub fn reopen(
        path: &Path,
        profiles: &[Profile],
        names: &[String],
        (len, written): (u64, usize),
    ) -> std::io::Result<Self> {
        let mut w = Self::with_file(super::reopen_at(path, len)?, profiles, names);
        w.pending.drain(..written.min(w.pending.len()));
        Ok(w)
    }

    fn with_file(
        file: std::io::BufWriter<std::fs::File>,
        profiles: &[Profile],
        names: &[String],
    ) -> Self {
        let mut pending: Vec<(usize, f64)> = profiles
            .iter()
            .enumerate()
            .flat_map(|(i, p)| p.times.iter().map(move |&t| (i, t)))
            .collect();
        pending.sort_by(|a, b| a.1.total_cmp(&b.1));
        ProfileWriter {
            file,
            total: pending.len(),
            pending,
            profiles: profiles.to_vec(),
            names: names.to_vec(),
        }
    }

    /// Bytes written so far and profile times done.
    pub fn position(&mut self) -> std::io::Result<(u64, usize)> {
        Ok((
            super::written(&mut self.file)?,
            self.total - self.pending.len(),
        ))
    }

    /// Writes every profile whose time has come, and flushes.
    pub fn due<T: Real, const D: usize>(&mut self, sim: &Simulation<T, D>) -> std::io::Result<()> {
        while let Some(&(i, t)) = self.pending.first() {
            if sim.time + 1e-12 < t {
                break;
            }
            self.pending.remove(0);
            let p = &self.profiles[i];
            for k in 0..p.points {
                let x = p.from + (p.to - p.from) * k as f64 / (p.points - 1) as f64;
                let at = if D == 3 { vec![x, p.y] } else { vec![x] };
                let z = material_surface(sim, &at, p.material);
                writeln!(
                    self.file,
                    "{i},{t},{:.9e},{x:.6e},{},{},{}",
                    sim.time,
                    if D == 3 {
                        format!("{:.6e}", p.y)
                    } else {
                        String::new()
                    },
                    csv_value(z),
                    p.material
                        .and_then(|m| self.names.get(m))
                        .map_or("fluid", |n| n.as_str())
                )?;
            }
            self.file.flush()?;
        }
        Ok(())
    }
}
