//! gauges.csv: the time, then one column per surface or pressure gauge and thirteen (2D:
//! eight) per body track ([`track_columns`]: centre, velocity, displacement along its path,
//! the fluid's force and its torque about the centre of mass), one row per sample, flushed as
//! written so that a crash keeps every row sampled so far. Headers give each gauge's
//! position as the scenario wrote it and its unit; a dry gauge's field is empty.
//!
//! A track's force and torque are the means over the interval since the previous row,
//! weighted by each step's dt ([`crate::bodies::LoadRecord`]; the first row, at the start,
//! has the force of the initial state): the fluid's load alone, with the still water's
//! exact part where the body takes it (`bodies::StillWater`), without gravity, the bed's
//! reaction or friction. In 2D they are per metre of span (N/m), and the torque is the one
//! about the axis normal to the plane (positive from x towards z).

use crate::gauges::{pressure_at, surface_elevation};
use crate::real::Real;
use crate::scene::Gauge;
use crate::sim::Simulation;
use std::io::Write;
use std::path::Path;

/// A gauge position for a CSV header: each coordinate rounded to the nanometre, so that a
/// position the scenario computed (1.6 + 0.0075) prints as written (1.6075), not with the
/// float noise of the sum (1.6075000000000002).
fn fmt_point(p: &[f64]) -> String {
    p.iter()
        .map(|x| {
            let r = (x * 1e9).round() / 1e9;
            format!("{}", if r == 0.0 { 0.0 } else { r })
        })
        .collect::<Vec<_>>()
        .join(";")
}

/// Components of a torque in `dim` dimensions: the three of 3D, the one about the axis
/// normal to the plane in 2D.
fn torque_components(dim: usize) -> usize {
    if dim == 3 { 3 } else { 1 }
}

/// The columns of one track gauge: centre (dim), velocity (dim), displacement, force (dim)
/// and torque (3 in 3D, 1 in 2D): 13 in 3D, 8 in 2D.
pub fn track_columns(dim: usize) -> usize {
    3 * dim + 1 + torque_components(dim)
}

/// The gauges.csv column (0 is time) of the first value of gauge `k`: a track has
/// [`track_columns`] columns, every other gauge one.
pub fn column_of(gauges: &[Gauge], k: usize, dim: usize) -> usize {
    1 + gauges[..k.min(gauges.len())]
        .iter()
        .map(|g| match g {
            Gauge::Track(_) => track_columns(dim),
            _ => 1,
        })
        .sum::<usize>()
}

/// A CSV field: the value in scientific notation, empty when it is not finite (a dry gauge).
pub(crate) fn csv_value(v: f64) -> String {
    if v.is_finite() {
        format!("{v:.6e}")
    } else {
        String::new()
    }
}

/// The open gauges.csv of a run, written row by row and flushed, so a crash keeps every row sampled so far.
pub struct GaugeWriter {
    file: std::io::BufWriter<std::fs::File>,
    gauges: Vec<Gauge>,
}

impl GaugeWriter {
    /// `bodies`: the body names, for the headers of track gauges; `dim`: the dimension.
    pub fn create(
        path: &Path,
        gauges: &[Gauge],
        bodies: &[String],
        dim: usize,
    ) -> std::io::Result<Self> {
        let mut file = std::io::BufWriter::new(std::fs::File::create(path)?);
        let mut header = vec!["time [s]".to_string()];
        let axes: &[&str] = if dim == 3 {
            &["x", "y", "z"]
        } else {
            &["x", "z"]
        };
        let speeds: &[&str] = if dim == 3 {
            &["u", "v", "w"]
        } else {
            &["u", "w"]
        };
        for g in gauges {
            match g {
                Gauge::Surface(at) => header.push(format!("surface at ({}) m [m]", fmt_point(at))),
                Gauge::Pressure(at) => {
                    header.push(format!("pressure at ({}) m [Pa]", fmt_point(at)))
                }
                Gauge::Front => header.push("front x [m]".into()),
                Gauge::Track(b) => {
                    let name = bodies.get(*b).map_or("body", |n| n.as_str());
                    for a in axes {
                        header.push(format!("{name} centre {a} [m]"));
                    }
                    for v in speeds {
                        header.push(format!("{name} velocity {v} [m/s]"));
                    }
                    header.push(format!("{name} displacement [m]"));
                    let (force_unit, torque_unit) = if dim == 3 {
                        ("N", "N m")
                    } else {
                        ("N/m", "N m/m")
                    };
                    for a in axes {
                        header.push(format!("{name} force {a} [{force_unit}]"));
                    }
                    if dim == 3 {
                        for a in axes {
                            header.push(format!("{name} torque {a} [{torque_unit}]"));
                        }
                    } else {
                        header.push(format!("{name} torque [{torque_unit}]"));
                    }
                }
            }
        }
        debug_assert_eq!(header.len(), column_of(gauges, gauges.len(), dim));
        writeln!(file, "{}", header.join(","))?;
        Ok(GaugeWriter {
            file,
            gauges: gauges.to_vec(),
        })
    }

    /// The gauges.csv of an earlier run, cut back to `len` bytes, to go on appending (resume).
    pub fn reopen(path: &Path, gauges: &[Gauge], len: u64) -> std::io::Result<Self> {
        Ok(GaugeWriter {
            file: super::reopen_at(path, len)?,
            gauges: gauges.to_vec(),
        })
    }

    /// Bytes written so far.
    pub fn bytes(&mut self) -> std::io::Result<u64> {
        super::written(&mut self.file)
    }

    /// Appends the gauges' values at the simulation's time and flushes.
    pub fn sample<T: Real, const D: usize>(
        &mut self,
        sim: &Simulation<T, D>,
    ) -> std::io::Result<()> {
        let mut row = vec![format!("{:.9e}", sim.time)];
        for g in &self.gauges {
            match g {
                Gauge::Surface(at) => row.push(csv_value(surface_elevation(sim, at))),
                Gauge::Pressure(at) => row.push(csv_value(pressure_at(sim, at))),
                Gauge::Front => row.push(csv_value(sim.front())),
                Gauge::Track(b) => match sim.bodies.get(*b) {
                    Some(body) => {
                        for d in 0..D {
                            row.push(csv_value(body.state.centre[d]));
                        }
                        for d in 0..D {
                            row.push(csv_value(body.state.velocity[d]));
                        }
                        row.push(csv_value(body.state.displacement));
                        let (force, torque) = body.mean_load();
                        for d in 0..D {
                            row.push(csv_value(force[d]));
                        }
                        if D == 3 {
                            for d in 0..3 {
                                row.push(csv_value(torque[d]));
                            }
                        } else {
                            // The third axis of the (x, z, 0) embedding: positive from x
                            // towards z.
                            row.push(csv_value(torque[2]));
                        }
                    }
                    None => row.extend(std::iter::repeat_n(String::new(), track_columns(D))),
                },
            }
        }
        writeln!(self.file, "{}", row.join(","))?;
        self.file.flush()
    }
}

#[cfg(test)]
mod tests {
    use crate::scene::Gauge;

    #[test]
    fn a_track_takes_its_kinematics_force_and_torque_columns() {
        assert_eq!(super::track_columns(2), 8);
        assert_eq!(super::track_columns(3), 13);
        let gauges = [Gauge::Front, Gauge::Track(0), Gauge::Surface(vec![1.0])];
        assert_eq!(super::column_of(&gauges, 0, 2), 1);
        assert_eq!(super::column_of(&gauges, 1, 2), 2);
        assert_eq!(super::column_of(&gauges, 2, 2), 10);
        assert_eq!(super::column_of(&gauges, 2, 3), 15);
    }

    #[test]
    fn gauge_positions_print_without_float_noise() {
        assert_eq!(super::fmt_point(&[1.6 + 0.0075, 0.1 + 0.2]), "1.6075;0.3");
        assert_eq!(super::fmt_point(&[-0.0, 3.99, 1e-12]), "0;3.99;0");
    }
}
