//! ParaView `.pvd` collection: the list of snapshot files with their times, so ParaView and
//! pyvista open a whole run at once. Rewritten (atomically) after every snapshot, so it always
//! lists exactly the files that are complete on disk.

use super::atomic::write_string_atomic;
use std::io;
use std::path::{Path, PathBuf};

/// A growing `.pvd` collection.
#[derive(Clone, Debug)]
pub struct PvdCollection {
    path: PathBuf,
    entries: Vec<(f64, String)>,
}

impl PvdCollection {
    /// Collection written to `path`; file names are stored relative to its directory.
    pub fn new(path: &Path) -> Self {
        PvdCollection {
            path: path.to_path_buf(),
            entries: Vec::new(),
        }
    }

    /// A collection that already lists `entries` (a resumed run), rewritten at once so that
    /// it lists no snapshot written after the checkpoint.
    pub fn resume(path: &Path, entries: Vec<(f64, String)>) -> io::Result<Self> {
        let c = PvdCollection {
            path: path.to_path_buf(),
            entries,
        };
        write_string_atomic(&c.path, &c.render())?;
        Ok(c)
    }

    /// Adds a snapshot (time in s, file name relative to the collection) and rewrites the file.
    pub fn push(&mut self, time: f64, file: &str) -> io::Result<()> {
        self.entries.push((time, file.to_string()));
        write_string_atomic(&self.path, &self.render())
    }

    /// Snapshots listed so far.
    pub fn entries(&self) -> &[(f64, String)] {
        &self.entries
    }

    fn render(&self) -> String {
        let mut s = String::from(
            "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n  <Collection>\n",
        );
        for (t, f) in &self.entries {
            s.push_str(&format!(
                "    <DataSet timestep=\"{t:.9e}\" group=\"\" part=\"0\" file=\"{}\"/>\n",
                escape(f)
            ));
        }
        s.push_str("  </Collection>\n</VTKFile>\n");
        s
    }
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('"', "&quot;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}
