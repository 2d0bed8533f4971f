//! Output writers, one file per format. Every file is written atomically.

pub mod atomic;
pub mod excluded_csv;
pub mod gauges_csv;
pub mod profiles_csv;
pub mod pvd;
pub mod run_json;
pub mod snapshots;
pub mod vtk;

use std::fs::File;
use std::io::{self, BufWriter, Seek, SeekFrom};
use std::path::Path;

/// Opens an output file a run wrote before, cut back to `len` bytes (where a checkpoint
/// found it), for appending. Refused when it is missing or shorter than that.
pub(crate) fn reopen_at(path: &Path, len: u64) -> io::Result<BufWriter<File>> {
    let mut file = std::fs::OpenOptions::new().write(true).open(path)?;
    let now = file.metadata()?.len();
    if now < len {
        return Err(io::Error::new(
            io::ErrorKind::InvalidData,
            format!(
                "{} has {now} bytes, fewer than the {len} it had at the checkpoint (was it changed?)",
                path.display()
            ),
        ));
    }
    file.set_len(len)?;
    file.seek(SeekFrom::End(0))?;
    Ok(BufWriter::new(file))
}

/// The length of an output file written so far (bytes), after its buffer is flushed.
pub(crate) fn written(file: &mut BufWriter<File>) -> io::Result<u64> {
    file.stream_position()
}
