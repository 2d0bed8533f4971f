//! Snapshots of a simulation as VTK point data (.vtu), and their ParaView collections (.pvd):
//! `<stem>_NNNNN.vtu` for the fluid, `<stem>_walls.vtu` once, `<stem>_bodies_NNNNN.vtu` for
//! rigid bodies.

use super::pvd::PvdCollection;
use super::vtk::{FieldValues, PointField, write_vtu};
use crate::real::{Real, Vector};
use crate::sim::Simulation;
use std::io;
use std::path::{Path, PathBuf};

/// Values of `T` as a VTK array of the same precision.
fn values<T: Real>(it: impl Iterator<Item = T>) -> FieldValues {
    if T::NAME == "f32" {
        FieldValues::F32(it.map(|x| x.to_f32()).collect())
    } else {
        FieldValues::F64(it.map(|x| x.to_f64()).collect())
    }
}

/// 3-component flattening of D-vectors (z = 0 in 2D).
fn vec3<T: Real, const D: usize>(v: &[Vector<T, D>]) -> FieldValues {
    values(
        v.iter()
            .flat_map(|p| (0..3).map(move |d| if d < D { p[d] } else { T::zero() })),
    )
}

/// Writes the fluid particles: velocity (m/s), pressure (Pa), density (kg/m3), material id,
/// particle id, dynamic viscosity (Pa s) and acceleration (m/s2).
pub fn write_fluid_snapshot<T: Real, const D: usize>(
    sim: &Simulation<T, D>,
    path: &Path,
) -> io::Result<()> {
    let f = &sim.fluid;
    let fields = vec![
        PointField {
            name: "velocity".into(),
            components: 3,
            values: vec3(&f.vel),
        },
        PointField {
            name: "pressure".into(),
            components: 1,
            values: values(f.pres.iter().copied()),
        },
        PointField {
            name: "density".into(),
            components: 1,
            values: values(f.rho.iter().copied()),
        },
        PointField {
            name: "material".into(),
            components: 1,
            values: FieldValues::I32(f.material.iter().map(|&m| m as i32).collect()),
        },
        PointField {
            name: "id".into(),
            components: 1,
            values: FieldValues::I32(f.id.iter().map(|&i| i as i32).collect()),
        },
        PointField {
            name: "viscosity".into(),
            components: 1,
            values: values(f.visc.iter().copied()),
        },
        PointField {
            name: "acceleration".into(),
            components: 3,
            values: vec3(&f.acc),
        },
    ];
    write_vtu(path, vec3(&f.pos), fields)
}

/// Writes the static wall particles (those before the first body's): pressure (Pa,
/// extrapolated for dummy walls; negative above the water, where it exerts none) and wall
/// velocity.
pub fn write_wall_snapshot<T: Real, const D: usize>(
    sim: &Simulation<T, D>,
    path: &Path,
) -> io::Result<()> {
    let end = sim.bodies.first().map_or(sim.walls.len(), |b| b.first);
    write_walls(sim, 0..end, path, None)
}

/// Writes the rigid bodies' particles: velocity (m/s), pressure (Pa) and body index.
pub fn write_body_snapshot<T: Real, const D: usize>(
    sim: &Simulation<T, D>,
    path: &Path,
) -> io::Result<()> {
    let start = sim.bodies.first().map_or(sim.walls.len(), |b| b.first);
    let body: Vec<i32> = sim
        .bodies
        .iter()
        .enumerate()
        .flat_map(|(i, b)| std::iter::repeat_n(i as i32, b.len()))
        .collect();
    write_walls(sim, start..sim.walls.len(), path, Some(body))
}

fn write_walls<T: Real, const D: usize>(
    sim: &Simulation<T, D>,
    range: std::ops::Range<usize>,
    path: &Path,
    body: Option<Vec<i32>>,
) -> io::Result<()> {
    let w = &sim.walls;
    let mut fields = vec![
        PointField {
            name: "velocity".into(),
            components: 3,
            values: vec3(&w.vel[range.clone()]),
        },
        PointField {
            name: "pressure".into(),
            components: 1,
            values: values(w.pres[range.clone()].iter().copied()),
        },
    ];
    if let Some(b) = body {
        fields.push(PointField {
            name: "body".into(),
            components: 1,
            values: FieldValues::I32(b),
        });
    }
    write_vtu(path, vec3(&w.pos[range]), fields)
}

/// The fluid (and body) snapshots of a run and their .pvd collections.
pub struct Snapshots {
    dir: PathBuf,
    stem: String,
    pvd: PvdCollection,
    /// The bodies' particles at the same times (scenes with rigid bodies only).
    bodies: Option<PvdCollection>,
    /// Snapshots written.
    pub count: usize,
}

impl Snapshots {
    /// The folder the snapshots go to.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// Collections `stem.pvd` (and `stem_bodies.pvd`) in `dir`, empty.
    pub fn new(dir: &Path, stem: &str, with_bodies: bool) -> Self {
        Snapshots {
            dir: dir.to_path_buf(),
            stem: stem.to_string(),
            pvd: PvdCollection::new(&dir.join(format!("{stem}.pvd"))),
            bodies: with_bodies
                .then(|| PvdCollection::new(&dir.join(format!("{stem}_bodies.pvd")))),
            count: 0,
        }
    }

    /// The collections of a resumed run that had written snapshots at `times`; refused when
    /// a listed snapshot is missing.
    pub fn resume(
        dir: &Path,
        stem: &str,
        with_bodies: bool,
        times: &[f64],
    ) -> std::io::Result<Self> {
        let entries = |part: &str| -> std::io::Result<Vec<(f64, String)>> {
            times
                .iter()
                .enumerate()
                .map(|(i, &t)| {
                    let file = format!("{stem}{part}_{i:05}.vtu");
                    if dir.join(&file).is_file() {
                        Ok((t, file))
                    } else {
                        Err(std::io::Error::new(
                            std::io::ErrorKind::NotFound,
                            format!("snapshot {file} of the checkpoint's run is missing"),
                        ))
                    }
                })
                .collect()
        };
        let pvd = PvdCollection::resume(&dir.join(format!("{stem}.pvd")), entries("")?)?;
        let bodies = if with_bodies {
            Some(PvdCollection::resume(
                &dir.join(format!("{stem}_bodies.pvd")),
                entries("_bodies")?,
            )?)
        } else {
            None
        };
        Ok(Snapshots {
            dir: dir.to_path_buf(),
            stem: stem.to_string(),
            pvd,
            bodies,
            count: times.len(),
        })
    }

    /// Times of the snapshots written (s).
    pub fn times(&self) -> Vec<f64> {
        self.pvd.entries().iter().map(|(t, _)| *t).collect()
    }

    /// Time of the last snapshot written (s).
    pub fn last_time(&self) -> Option<f64> {
        self.pvd.entries().last().map(|(t, _)| *t)
    }

    /// Writes the next snapshot and adds it to the collections.
    pub fn write<T: Real, const D: usize>(
        &mut self,
        sim: &Simulation<T, D>,
    ) -> std::io::Result<()> {
        let file = format!("{}_{:05}.vtu", self.stem, self.count);
        write_fluid_snapshot(sim, &self.dir.join(&file))?;
        self.pvd.push(sim.time, &file)?;
        if let Some(pvd) = self.bodies.as_mut() {
            let file = format!("{}_bodies_{:05}.vtu", self.stem, self.count);
            write_body_snapshot(sim, &self.dir.join(&file))?;
            pvd.push(sim.time, &file)?;
        }
        self.count += 1;
        Ok(())
    }
}
