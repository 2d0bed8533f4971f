//! Checkpoints: the complete state of a run at a step boundary, so that `slidewave resume`
//! continues it and ends bitwise identical to the same run uninterrupted.
//!
//! A checkpoint holds the simulation's state (`state`: time, step, the next dt, the dt and
//! solver statistics, the exclusions, the bodies' states, motions' memory and load records
//! since the last gauge sample, every fluid array, the wall arrays that change) and the
//! runner's position ([`RunPosition`]: the next snapshot, gauge and checkpoint times, the
//! snapshots listed so far, the lengths the CSV files had, the profiles written). What the builder makes again from the scene is not
//! stored; a fingerprint of the scene ([`fingerprint`]) makes sure the scene is the same.
//!
//! File layout (all little-endian): the magic `SWCKPT\r\n` (the CR LF shows a file mangled
//! by a text-mode copy), the format version (u32, [`FORMAT`]), the payload length (u64), the
//! payload, and the CRC-32 (IEEE) of the payload (u32). The payload starts with a header
//! ([`Header`]): the slidewave version, the scene's fingerprint and name, the precision, the
//! dimension, time and step, and a text the caller keeps there (the command line's settings,
//! [`Header::job`]). A run keeps the newest two checkpoints, [`FILE`] and [`PREVIOUS`]; each
//! is written to a temporary file, synced and renamed, so neither is ever half written.

mod codec;
mod state;

pub use codec::{Decoder, Encoder};

use crate::io::atomic::write_atomic;
use crate::real::Real;
use crate::scene::Scene;
use crate::sim::Simulation;
use std::path::{Path, PathBuf};
use thiserror::Error;

/// Version of the file layout; a checkpoint of another format is refused (3: the bodies'
/// load records were added).
pub const FORMAT: u32 = 3;

/// File name of the newest checkpoint in an output folder.
pub const FILE: &str = "checkpoint.swc";

/// File name of the one before it, kept so that a damaged newest one still leaves a good one.
pub const PREVIOUS: &str = "checkpoint.prev.swc";

const MAGIC: &[u8; 8] = b"SWCKPT\r\n";

/// Why a checkpoint could not be read or used.
#[derive(Debug, Error)]
pub enum CheckpointError {
    /// The file could not be read.
    #[error("cannot read {file}: {source}")]
    Io {
        /// The checkpoint file.
        file: String,
        /// The system's error.
        source: std::io::Error,
    },
    /// The file does not start as a checkpoint does.
    #[error("not a slidewave checkpoint (its first bytes are not the checkpoint's mark)")]
    NotACheckpoint,
    /// Another layout.
    #[error("checkpoint format {found}; this slidewave reads format {FORMAT}")]
    Format {
        /// The file's format.
        found: u32,
    },
    /// Written by another version of slidewave, whose steps may differ.
    #[error(
        "written by slidewave {found}, this is {}; a checkpoint continues only with the version that wrote it",
        env!("CARGO_PKG_VERSION")
    )]
    Version {
        /// The writer's version.
        found: String,
    },
    /// The checksum does not match: the file was damaged.
    #[error("the file is damaged (its checksum does not match its content)")]
    Checksum,
    /// The file ends early.
    #[error("the file is truncated (it ends before its content does)")]
    Truncated,
    /// The content does not have the layout of this format.
    #[error("malformed content: {0}")]
    Malformed(&'static str),
    /// The checkpoint belongs to another scene or another solver.
    #[error("{0}")]
    Mismatch(String),
}

/// What a checkpoint says about itself, readable without knowing its precision.
#[derive(Clone, Debug, PartialEq)]
pub struct Header {
    /// slidewave version that wrote it.
    pub version: String,
    /// [`fingerprint`] of the scene.
    pub fingerprint: u64,
    /// Scene name.
    pub scene: String,
    /// "f32" or "f64".
    pub precision: String,
    /// 2 or 3.
    pub dimension: usize,
    /// Simulated time (s).
    pub time: f64,
    /// Steps taken.
    pub steps: u64,
    /// The caller's record of how the run was started (the command line keeps its settings
    /// there as JSON), opaque to the core.
    pub job: String,
}

/// Where the runner stood when the checkpoint was written.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RunPosition {
    /// End time of the run (s).
    pub until: f64,
    /// Gauge sampling interval (s).
    pub gauge_every: f64,
    /// Next gauge sample (s).
    pub next_gauge: f64,
    /// Next snapshot (s).
    pub next_snapshot: f64,
    /// Next checkpoint (s).
    pub next_checkpoint: f64,
    /// Times of the snapshots written (s), in order.
    pub snapshot_times: Vec<f64>,
    /// Length of gauges.csv (bytes), when the run writes it.
    pub gauges_bytes: Option<u64>,
    /// Length of profiles.csv (bytes), when the run writes it.
    pub profiles_bytes: Option<u64>,
    /// Profile times written so far.
    pub profiles_written: usize,
    /// Length of excluded.csv (bytes), when the run writes it.
    pub excluded_bytes: Option<u64>,
    /// Wall-clock seconds of the run so far.
    pub wall_seconds: f64,
    /// Checkpoints written so far (this one included).
    pub checkpoints: u64,
}

fn encode_position(p: &RunPosition, e: &mut Encoder) {
    for x in [
        p.until,
        p.gauge_every,
        p.next_gauge,
        p.next_snapshot,
        p.next_checkpoint,
    ] {
        e.f64(x);
    }
    e.f64s(&p.snapshot_times);
    for b in [p.gauges_bytes, p.profiles_bytes, p.excluded_bytes] {
        e.bool(b.is_some());
        e.u64(b.unwrap_or(0));
    }
    e.count(p.profiles_written);
    e.f64(p.wall_seconds);
    e.u64(p.checkpoints);
}

fn decode_position(d: &mut Decoder<'_>) -> Result<RunPosition, CheckpointError> {
    let mut p = RunPosition {
        until: d.f64()?,
        gauge_every: d.f64()?,
        next_gauge: d.f64()?,
        next_snapshot: d.f64()?,
        next_checkpoint: d.f64()?,
        snapshot_times: d.f64s()?,
        ..RunPosition::default()
    };
    let mut bytes = [None; 3];
    for b in &mut bytes {
        let present = d.bool()?;
        let n = d.u64()?;
        *b = present.then_some(n);
    }
    [p.gauges_bytes, p.profiles_bytes, p.excluded_bytes] = bytes;
    p.profiles_written = d.u64()? as usize;
    p.wall_seconds = d.f64()?;
    p.checkpoints = d.u64()?;
    Ok(p)
}

/// A fingerprint of a scene: the 64-bit FNV-1a hash of its JSON form, which lists every
/// setting, material, shape, gauge and the bathymetry's numbers. Two scenes with the same
/// fingerprint build the same simulation. The laboratory record a scene names is left out:
/// it changes no step, and where it was found depends on the machine (`SLIDEWAVE_DATA`).
pub fn fingerprint(scene: &Scene) -> u64 {
    let text = if scene.output.reference.is_some() {
        let mut plain = scene.clone();
        plain.output.reference = None;
        serde_json::to_string(&plain)
    } else {
        serde_json::to_string(scene)
    }
    .unwrap_or_default();
    fnv1a(text.as_bytes())
}

/// 64-bit FNV-1a (Fowler, Noll, Vo).
fn fnv1a(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

/// Writes a checkpoint of `sim` and the runner's `position` to `dir` ([`FILE`]), after
/// renaming the one there to [`PREVIOUS`]. Returns the file's size in bytes.
///
/// The checkpoint does not hold the pair lists' Verlet candidates (`skin`): a restored
/// simulation gathers them at its first step, so `sim` is made to gather at its next step
/// too, and the run and its restart go on bitwise identical.
pub fn write<T: Real, const D: usize>(
    dir: &Path,
    sim: &Simulation<T, D>,
    fingerprint: u64,
    job: &str,
    position: &RunPosition,
) -> std::io::Result<u64> {
    let mut e = Encoder::default();
    e.str(env!("CARGO_PKG_VERSION"));
    e.u64(fingerprint);
    e.str(&sim.name);
    e.str(T::NAME);
    e.count(D);
    e.f64(sim.time);
    e.u64(sim.steps);
    e.str(job);
    encode_position(position, &mut e);
    state::encode(sim, &mut e);
    sim.forget_candidates();
    let payload = e.buf;
    let path = dir.join(FILE);
    if path.exists() {
        std::fs::rename(&path, dir.join(PREVIOUS)).map_err(|err| {
            std::io::Error::new(
                err.kind(),
                format!("renaming {} to {PREVIOUS}: {err}", path.display()),
            )
        })?;
    }
    write_atomic(&path, |w| {
        w.write_all(MAGIC)?;
        w.write_all(&FORMAT.to_le_bytes())?;
        w.write_all(&(payload.len() as u64).to_le_bytes())?;
        w.write_all(&payload)?;
        w.write_all(&crc32fast::hash(&payload).to_le_bytes())
    })?;
    Ok((MAGIC.len() + 4 + 8 + payload.len() + 4) as u64)
}

/// A checkpoint read and checked (mark, format, checksum, version), not yet applied.
#[derive(Debug)]
pub struct Loaded {
    /// The file it came from.
    pub path: PathBuf,
    /// What it says about itself.
    pub header: Header,
    payload: Vec<u8>,
    /// Where the runner's position starts in the payload.
    body: usize,
}

/// Reads the checkpoint at `path` and checks its mark, format, checksum and version.
pub fn read(path: &Path) -> Result<Loaded, CheckpointError> {
    let data = std::fs::read(path).map_err(|source| CheckpointError::Io {
        file: path.display().to_string(),
        source,
    })?;
    if data.len() < MAGIC.len() || &data[..MAGIC.len()] != MAGIC {
        return Err(CheckpointError::NotACheckpoint);
    }
    let mut d = Decoder::new(&data[MAGIC.len()..]);
    let found = d.u32()?;
    if found != FORMAT {
        return Err(CheckpointError::Format { found });
    }
    let len = d.u64()?;
    let start = MAGIC.len() + 12;
    let end = (len as usize)
        .checked_add(start)
        .filter(|&e| e.checked_add(4) == Some(data.len()))
        .ok_or(CheckpointError::Truncated)?;
    let payload = &data[start..end];
    let mut crc = [0u8; 4];
    crc.copy_from_slice(&data[end..]);
    if crc32fast::hash(payload) != u32::from_le_bytes(crc) {
        return Err(CheckpointError::Checksum);
    }
    let mut d = Decoder::new(payload);
    let version = d.str()?;
    if version != env!("CARGO_PKG_VERSION") {
        return Err(CheckpointError::Version { found: version });
    }
    let header = Header {
        version,
        fingerprint: d.u64()?,
        scene: d.str()?,
        precision: d.str()?,
        dimension: d.u64()? as usize,
        time: d.f64()?,
        steps: d.u64()?,
        job: d.str()?,
    };
    let body = payload.len() - d.remaining();
    Ok(Loaded {
        path: path.to_path_buf(),
        header,
        payload: payload.to_vec(),
        body,
    })
}

impl Loaded {
    /// Puts the checkpoint's state into `sim`, a simulation just built from the scene of
    /// fingerprint `fingerprint` in this precision and dimension, and returns the runner's
    /// position. Refused when the scene, the precision or the dimension differ.
    pub fn restore<T: Real, const D: usize>(
        &self,
        sim: &mut Simulation<T, D>,
        fingerprint: u64,
    ) -> Result<RunPosition, CheckpointError> {
        let h = &self.header;
        if h.precision != T::NAME || h.dimension != D {
            return Err(CheckpointError::Mismatch(format!(
                "the checkpoint is of a {}D {} run, not {D}D {}",
                h.dimension,
                h.precision,
                T::NAME
            )));
        }
        if h.fingerprint != fingerprint {
            return Err(CheckpointError::Mismatch(format!(
                "the checkpoint was written for another scene than this one (scene '{}' then, '{}' now, and their settings, shapes or data differ): resume needs the scenario exactly as it was",
                h.scene, sim.name
            )));
        }
        let mut d = Decoder::new(&self.payload[self.body..]);
        let position = decode_position(&mut d)?;
        state::decode(sim, &mut d)?;
        if !d.done() {
            return Err(CheckpointError::Malformed(
                "bytes after the end of the state",
            ));
        }
        Ok(position)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fnv1a_matches_its_published_test_vectors() {
        assert_eq!(fnv1a(b""), 0xcbf2_9ce4_8422_2325);
        assert_eq!(fnv1a(b"a"), 0xaf63_dc4c_8601_ec8c);
        assert_eq!(fnv1a(b"foobar"), 0x8594_4171_f739_67e8);
    }
}
