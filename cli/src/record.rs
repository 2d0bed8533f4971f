//! A scene's laboratory record (`reference gauges from ...`) read back for `study` and
//! `plot`: each of its gauges as (time, value) in the run's units, sorted by time and cut to
//! the record's window.

use slidewave_core::scene::Reference;
use slidewave_dsl::files::{read_data_file, read_record};

/// One gauge of the record.
#[derive(Clone, Debug)]
pub struct RecordSeries {
    /// The gauge (index into the scene's gauges).
    pub gauge: usize,
    /// The gauge's column in gauges.csv (0 is time).
    pub csv: usize,
    /// Simulated time (s), increasing.
    pub times: Vec<f64>,
    /// Gauge values (SI).
    pub values: Vec<f64>,
}

/// The record, gauge by gauge.
#[derive(Clone, Debug)]
pub struct Record {
    /// The file read.
    pub path: String,
    /// One series per gauge the record has.
    pub series: Vec<RecordSeries>,
}

impl Record {
    /// Reads the record `r` names; an error when it was not found at compile time or cannot
    /// be read now.
    pub fn read(r: &Reference) -> Result<Record, String> {
        let Some(path) = &r.path else {
            return Err(format!(
                "the record `{}` was not found (set SLIDEWAVE_DATA to the folder that holds it)",
                r.file
            ));
        };
        let rows = read_data_file(std::path::Path::new(path))
            .and_then(|text| read_record(&text, &r.columns()))
            .map_err(|e| format!("cannot read the record {path}: {e}"))?;
        let mut rows: Vec<(f64, &[f64])> = rows
            .iter()
            .map(|row| (row[0] * r.time_scale + r.time_shift, &row[1..]))
            .filter(|(t, _)| r.window[0].is_none_or(|a| *t >= a))
            .filter(|(t, _)| r.window[1].is_none_or(|b| *t <= b))
            .collect();
        // A record may hold several runs of the experiment one after the other (Martin &
        // Moyce's two column widths): one series sorted by time compares with the run.
        rows.sort_by(|a, b| a.0.total_cmp(&b.0));
        if rows.is_empty() {
            return Err(format!(
                "the record {path} has no row inside the window {:?} s",
                r.window
            ));
        }
        let series = r
            .gauges
            .iter()
            .enumerate()
            .map(|(k, g)| RecordSeries {
                gauge: g.gauge,
                csv: g.csv,
                times: rows.iter().map(|(t, _)| *t).collect(),
                values: rows
                    .iter()
                    .map(|(_, v)| v[k] * r.value_scale + r.value_shift)
                    .collect(),
            })
            .collect();
        Ok(Record {
            path: path.clone(),
            series,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use slidewave_core::scene::RecordColumn;

    #[test]
    fn a_record_is_scaled_shifted_windowed_and_sorted() {
        let dir = std::env::temp_dir().join(format!("sw-record-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("temp folder");
        let file = dir.join("r.txt");
        // Two runs of an experiment, time in ms and values in mm.
        std::fs::write(&file, "t v\n0 1\n200 2\n400 3\n100 5\n300 6\n").expect("write");
        let r = Reference {
            file: "r.txt".into(),
            path: Some(file.display().to_string()),
            time_column: 1,
            time_scale: 1e-3,
            time_shift: 0.05,
            window: [Some(0.1), Some(0.4)],
            gauges: vec![RecordColumn {
                gauge: 0,
                csv: 1,
                record: 2,
            }],
            value_scale: 1e-3,
            value_shift: 0.0,
        };
        let rec = Record::read(&r).expect("reads");
        let s = &rec.series[0];
        let t: Vec<f64> = s.times.iter().map(|t| (t * 1e6).round() / 1e6).collect();
        assert_eq!(t, vec![0.15, 0.25, 0.35]);
        let v: Vec<f64> = s.values.iter().map(|v| (v * 1e9).round() / 1e6).collect();
        assert_eq!(v, vec![5.0, 2.0, 6.0], "mm");
        std::fs::remove_dir_all(&dir).ok();
    }
}
