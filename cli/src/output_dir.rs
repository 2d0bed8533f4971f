//! The output folder of `run` and `example`: created when missing; a folder that already
//! holds files is refused unless `--overwrite`, which first removes the files an earlier run
//! wrote there (so that no stale snapshot of a longer run stays beside the new ones) and
//! leaves every other file alone.

use std::path::Path;
use std::process::ExitCode;

/// True for a file name a run writes: its report, gauges, profiles, exclusions, snapshots,
/// checkpoints, the copy of the scenario, and a temporary file of an interrupted write.
fn written_by_a_run(name: &str) -> bool {
    matches!(
        name,
        "run.json" | "gauges.csv" | "profiles.csv" | "excluded.csv"
    ) || [".vtu", ".pvd", ".sw", ".swc"]
        .iter()
        .any(|e| name.ends_with(e))
        || (name.starts_with('.') && name.ends_with(".tmp"))
}

/// Makes `out` ready for a run; exit code 2 (with the hint) for a folder that holds files
/// when `overwrite` is off, 1 when it cannot be created or cleared.
pub fn prepare(out: &Path, overwrite: bool) -> Result<(), ExitCode> {
    if !out.exists() {
        return std::fs::create_dir_all(out).map_err(|e| {
            eprintln!("error: cannot create {}: {e}", out.display());
            ExitCode::from(1)
        });
    }
    if !out.is_dir() {
        eprintln!("error: --out {} is a file, not a folder", out.display());
        return Err(ExitCode::from(2));
    }
    let entries: Vec<_> = match std::fs::read_dir(out) {
        Ok(d) => d.filter_map(Result::ok).collect(),
        Err(e) => {
            eprintln!("error: cannot read {}: {e}", out.display());
            return Err(ExitCode::from(1));
        }
    };
    if entries.is_empty() {
        return Ok(());
    }
    if !overwrite {
        eprintln!(
            "error: the output folder {} already holds {} entries (an earlier run?)\n  hint: give --overwrite to remove the earlier run's files first, or another --out",
            out.display(),
            entries.len()
        );
        return Err(ExitCode::from(2));
    }
    for entry in entries {
        let name = entry.file_name().to_string_lossy().to_string();
        let is_file = entry.file_type().is_ok_and(|t| t.is_file());
        if is_file
            && written_by_a_run(&name)
            && let Err(e) = std::fs::remove_file(entry.path())
        {
            eprintln!("error: cannot remove {}: {e}", entry.path().display());
            return Err(ExitCode::from(1));
        }
    }
    Ok(())
}

/// What `compare` and `plot` read from an output folder's run.json.
#[derive(Clone, Debug)]
pub struct RunSummary {
    /// The folder.
    pub dir: std::path::PathBuf,
    /// Scene name.
    pub scene: String,
    /// Particle spacing (m).
    pub spacing: f64,
    /// 2 or 3.
    pub dimension: usize,
    /// "f32" or "f64".
    pub precision: String,
    /// Material names in index order (run.json's exclusion account lists them all).
    pub materials: Vec<String>,
    /// The scene's laboratory record, when it names one.
    pub reference: Option<slidewave_core::scene::Reference>,
}

impl RunSummary {
    /// Reads `dir/run.json`; an error that says the folder is not an output folder when it
    /// has none, or which field is missing.
    pub fn read(dir: &Path) -> Result<RunSummary, String> {
        let path = dir.join("run.json");
        let text = std::fs::read_to_string(&path).map_err(|e| {
            format!(
                "{} is not a slidewave output folder (cannot read its run.json: {e})",
                dir.display()
            )
        })?;
        let v: serde_json::Value =
            serde_json::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))?;
        let field = |k: &str| {
            v.get(k)
                .cloned()
                .ok_or_else(|| format!("{} has no `{k}`", path.display()))
        };
        Ok(RunSummary {
            dir: dir.to_path_buf(),
            scene: field("scene")?.as_str().unwrap_or("run").to_string(),
            spacing: field("spacing")?.as_f64().unwrap_or(0.0),
            dimension: field("dimension")?.as_u64().unwrap_or(2) as usize,
            precision: field("precision")?.as_str().unwrap_or_default().to_string(),
            materials: v["excluded"]["materials"]
                .as_array()
                .map(|m| {
                    m.iter()
                        .map(|x| x["material"].as_str().unwrap_or("?").to_string())
                        .collect()
                })
                .unwrap_or_default(),
            reference: v
                .get("reference")
                .and_then(|r| serde_json::from_value(r.clone()).ok()),
        })
    }
}
