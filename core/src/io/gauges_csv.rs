//! gauges.csv: the time, then one column per surface or pressure gauge and seven (2D: five)
//! per body track (centre, velocity, displacement along its path), one row per sample,
//! flushed as written so that a crash keeps every row sampled so far. Headers give each
//! gauge's position as the scenario wrote it and its unit; a dry gauge's field is empty.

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

/// The gauges.csv column (0 is time) of the first value of gauge `k`: a track has 2D + 1
/// columns (centre, velocity, displacement), every other gauge one.
pub fn column_of(gauges: &[Gauge], k: usize, dim: usize) -> usize {
    1 + gauges[..k.min(gauges.len())]
        .iter()
        .map(|g| match g {
            Gauge::Track(_) => 2 * dim + 1,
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
                    }
                    None => row.extend(std::iter::repeat_n(String::new(), 2 * D + 1)),
                },
            }
        }
        writeln!(self.file, "{}", row.join(","))?;
        self.file.flush()
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn gauge_positions_print_without_float_noise() {
        assert_eq!(super::fmt_point(&[1.6 + 0.0075, 0.1 + 0.2]), "1.6075;0.3");
        assert_eq!(super::fmt_point(&[-0.0, 3.99, 1e-12]), "0;3.99;0");
    }
}
