//! The files a `bathymetry from "..."` statement reads: a 2D transect CSV, an ESRI ASCII
//! grid or an x, y, z grid (`crate::files`), as a wall of the scene.

use super::Ctx;
use crate::error::{Result, ScenarioError};
use crate::files::{read_data_file, read_esri_ascii, read_transect, read_xyz};
use slidewave_core::scene::Wall;
use std::ops::Range;
use std::path::{Path, PathBuf};

pub(super) fn read_bathymetry(cx: &Ctx, fname: &str, dim: usize, sp: Range<usize>) -> Result<Wall> {
    let path: PathBuf = if Path::new(fname).is_absolute() {
        PathBuf::from(fname)
    } else {
        cx.opts.base_dir.join(fname)
    };
    let text = read_data_file(&path).map_err(|e| {
        ScenarioError::at(
            cx.src,
            sp.clone(),
            format!("cannot read `{}`: {e}", path.display()),
            Some("bathymetry files are plain text (CSV or ESRI ASCII grid), relative to the scenario file's folder".into()),
        )
    })?;
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .unwrap_or("")
        .to_ascii_lowercase();
    let bad = |m: String| {
        ScenarioError::at(
            cx.src,
            sp.clone(),
            format!("in `{}`: {m}", path.display()),
            Some(if dim == 2 {
                "a 2D transect is rows of x, z in metres".into()
            } else {
                "3D bathymetry is an ESRI ASCII grid (.asc) or rows of x, y, z on a regular grid (.csv)".into()
            }),
        )
    };
    match (dim, ext.as_str()) {
        (2, "asc") => cx.err(
            sp,
            "an ESRI grid is 3D bathymetry",
            "a 2D scenario reads a transect CSV of x, z",
        ),
        (2, _) => Ok(Wall::Polyline(read_transect(&text).map_err(bad)?)),
        (_, "asc") => Ok(Wall::HeightField(read_esri_ascii(&text).map_err(bad)?)),
        _ => Ok(Wall::HeightField(read_xyz(&text).map_err(bad)?)),
    }
}
