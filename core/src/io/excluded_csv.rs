//! excluded.csv: one row per excluded particle, written and flushed as it happens, so the file
//! is complete up to the last step even when the run is killed.
//!
//! Columns: `id`, `material` (name), `time [s]`, `step`, the position (`x [m]`, `z [m]` in 2D;
//! `x`, `y`, `z` in 3D), the velocity (`u [m/s]`, `w [m/s]`; `u`, `v`, `w`), `density [kg/m3]`,
//! `reason` (`domain`: it left the domain by more than a spacing; `density`: rho / rho0 left
//! the allowed band).

use crate::exclusion::Excluded;
use std::fs::File;
use std::io::{self, BufWriter, Write};
use std::path::Path;

/// The open excluded.csv of a run.
pub struct ExcludedWriter {
    file: BufWriter<File>,
    names: Vec<String>,
}

impl ExcludedWriter {
    /// Creates the file with its header; `names` are the material names, `dim` the dimension.
    pub fn create(path: &Path, names: &[String], dim: usize) -> io::Result<Self> {
        let mut file = BufWriter::new(File::create(path)?);
        let (axes, speeds): (&[&str], &[&str]) = if dim == 3 {
            (&["x", "y", "z"], &["u", "v", "w"])
        } else {
            (&["x", "z"], &["u", "w"])
        };
        let mut header = vec![
            "id".to_string(),
            "material".into(),
            "time [s]".into(),
            "step".into(),
        ];
        header.extend(axes.iter().map(|a| format!("{a} [m]")));
        header.extend(speeds.iter().map(|v| format!("{v} [m/s]")));
        header.push("density [kg/m3]".into());
        header.push("reason".into());
        writeln!(file, "{}", header.join(","))?;
        file.flush()?;
        Ok(ExcludedWriter {
            file,
            names: names.to_vec(),
        })
    }

    /// The excluded.csv of an earlier run, cut back to `len` bytes, to go on appending.
    pub fn reopen(path: &Path, names: &[String], len: u64) -> io::Result<Self> {
        Ok(ExcludedWriter {
            file: super::reopen_at(path, len)?,
            names: names.to_vec(),
        })
    }

    /// Bytes written so far.
    pub fn bytes(&mut self) -> io::Result<u64> {
        super::written(&mut self.file)
    }

    /// Appends the rows and flushes.
    pub fn write(&mut self, rows: &[Excluded]) -> io::Result<()> {
        if rows.is_empty() {
            return Ok(());
        }
        for e in rows {
            let name = self.names.get(e.material).map_or("?", |n| n.as_str());
            let mut row = vec![
                e.id.to_string(),
                name.to_string(),
                format!("{:.9e}", e.time),
                e.step.to_string(),
            ];
            row.extend(e.position.iter().map(|x| format!("{x:.6e}")));
            row.extend(e.velocity.iter().map(|v| format!("{v:.6e}")));
            row.push(format!("{:.6e}", e.density));
            row.push(e.reason.name().to_string());
            writeln!(self.file, "{}", row.join(","))?;
        }
        self.file.flush()
    }
}
