//! Time series of two runs side by side: the CSV tables a run writes, read back, and the
//! measures of how far two series are apart (largest and RMS difference, Pearson's r, the lag
//! of best correlation).

use std::path::Path;

/// A CSV table of numbers with its header; an empty field (a dry gauge) is NaN.
#[derive(Clone, Debug, Default)]
pub struct Table {
    /// Column names.
    pub header: Vec<String>,
    /// Rows, one value per column.
    pub rows: Vec<Vec<f64>>,
}

impl Table {
    /// Reads `path`; the columns named in `text` are kept as NaN in `rows` (a text column
    /// such as profiles.csv's `surface of`).
    pub fn read(path: &Path) -> Result<Table, String> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| format!("cannot read {}: {e}", path.display()))?;
        let mut lines = text.lines();
        let header: Vec<String> = lines
            .next()
            .ok_or_else(|| format!("{} is empty", path.display()))?
            .split(',')
            .map(str::to_string)
            .collect();
        let mut rows = Vec::new();
        for (k, line) in lines.enumerate() {
            let row: Vec<f64> = line
                .split(',')
                .map(|f| f.trim().parse::<f64>().unwrap_or(f64::NAN))
                .collect();
            if row.len() != header.len() {
                return Err(format!(
                    "{} line {}: {} fields, the header has {}",
                    path.display(),
                    k + 2,
                    row.len(),
                    header.len()
                ));
            }
            rows.push(row);
        }
        Ok(Table { header, rows })
    }

    /// Column `c`.
    pub fn column(&self, c: usize) -> Vec<f64> {
        self.rows.iter().map(|r| r[c]).collect()
    }
}

/// For a column of a body's force or torque (gauges.csv's units N, N/m, N m, N m/m), the
/// power of the spacing in the weight of one particle of water times its lever: 3, 2, 4 and
/// 3; None for any other column.
pub fn load_power(header: &str) -> Option<i32> {
    let unit = header.rsplit_once('[')?.1.trim_end_matches(']');
    match unit {
        "N" => Some(3),
        "N/m" => Some(2),
        "N m" => Some(4),
        "N m/m" => Some(3),
        _ => None,
    }
}

/// Linear interpolation of the series (`ts` increasing) at `t`; NaN outside it or next to a
/// missing value.
pub fn interpolate(ts: &[f64], ys: &[f64], t: f64) -> f64 {
    if ts.is_empty() || t < ts[0] || t > ts[ts.len() - 1] {
        return f64::NAN;
    }
    let k = ts.partition_point(|&x| x < t);
    // On a sample: its value exactly (a series against itself must differ by nothing).
    if k == 0 || ts[k] == t {
        return ys[k];
    }
    let (t0, t1) = (ts[k - 1], ts[k]);
    let w = (t - t0) / (t1 - t0);
    ys[k - 1] + w * (ys[k] - ys[k - 1])
}

/// Pearson's correlation of the pairs where both are finite; NaN when either side is constant
/// or fewer than three pairs are left.
pub fn pearson(a: &[f64], b: &[f64]) -> f64 {
    let pairs: Vec<(f64, f64)> = a
        .iter()
        .zip(b)
        .filter(|(x, y)| x.is_finite() && y.is_finite())
        .map(|(x, y)| (*x, *y))
        .collect();
    let n = pairs.len() as f64;
    if pairs.len() < 3 {
        return f64::NAN;
    }
    let (ma, mb) = pairs
        .iter()
        .fold((0.0, 0.0), |(sa, sb), (x, y)| (sa + x / n, sb + y / n));
    let (mut sab, mut saa, mut sbb) = (0.0, 0.0, 0.0);
    for (x, y) in &pairs {
        sab += (x - ma) * (y - mb);
        saa += (x - ma) * (x - ma);
        sbb += (y - mb) * (y - mb);
    }
    if saa == 0.0 || sbb == 0.0 {
        f64::NAN
    } else {
        sab / (saa * sbb).sqrt()
    }
}

/// How far series B is from series A.
#[derive(Clone, Debug, Default, serde::Serialize)]
pub struct Difference {
    /// Largest |a - b|.
    pub max: f64,
    /// RMS of a - b.
    pub rms: f64,
    /// `rms` over the scale: A's range, or the resolution floor when that is larger.
    pub nrmse: f64,
    /// Pearson's r of a and b (None when a side is constant).
    pub pearson: Option<f64>,
    /// The shift of B (s) that correlates best with A, positive when B is late (time series
    /// only).
    pub lag: Option<f64>,
    /// Points compared (both finite).
    pub points: usize,
}

/// The differences of paired values, normalised by the range of `a` or `floor`, whichever
/// is larger.
pub fn difference(a: &[f64], b: &[f64], floor: f64) -> Difference {
    let both: Vec<(f64, f64)> = a
        .iter()
        .zip(b)
        .filter(|(x, y)| x.is_finite() && y.is_finite())
        .map(|(x, y)| (*x, *y))
        .collect();
    if both.is_empty() {
        return Difference::default();
    }
    let max = both.iter().map(|(x, y)| (x - y).abs()).fold(0.0, f64::max);
    let rms = (both.iter().map(|(x, y)| (x - y) * (x - y)).sum::<f64>() / both.len() as f64).sqrt();
    let (lo, hi) = both
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), (x, _)| {
            (l.min(*x), h.max(*x))
        });
    let scale = (hi - lo).max(floor);
    let r = pearson(a, b);
    Difference {
        max,
        rms,
        nrmse: if scale > 0.0 { rms / scale } else { 0.0 },
        pearson: r.is_finite().then_some(r),
        lag: None,
        points: both.len(),
    }
}

/// Series B against series A on A's times within the window both cover, with the lag of best
/// correlation searched over shifts of up to a tenth of the window in steps of A's median
/// sampling interval.
pub fn compare_series(
    (ta, ya): (&[f64], &[f64]),
    (tb, yb): (&[f64], &[f64]),
    floor: f64,
) -> Difference {
    let (Some(&a0), Some(&a1), Some(&b0), Some(&b1)) =
        (ta.first(), ta.last(), tb.first(), tb.last())
    else {
        return Difference::default();
    };
    let (lo, hi) = (a0.max(b0), a1.min(b1));
    let (ts, a): (Vec<f64>, Vec<f64>) = ta
        .iter()
        .zip(ya)
        .filter(|(t, _)| **t >= lo && **t <= hi)
        .map(|(t, y)| (*t, *y))
        .unzip();
    let b: Vec<f64> = ts.iter().map(|&t| interpolate(tb, yb, t)).collect();
    let mut d = difference(&a, &b, floor);
    let mut steps: Vec<f64> = ts.windows(2).map(|w| w[1] - w[0]).collect();
    steps.sort_by(f64::total_cmp);
    if let Some(&step) = steps.get(steps.len() / 2)
        && step > 0.0
        && d.pearson.is_some()
    {
        let shifts = ((0.1 * (hi - lo) / step) as i64).min(200);
        let mut best = (f64::NEG_INFINITY, 0.0);
        for k in -shifts..=shifts {
            let s = k as f64 * step;
            let shifted: Vec<f64> = ts.iter().map(|&t| interpolate(tb, yb, t + s)).collect();
            let r = pearson(&a, &shifted);
            if r > best.0 {
                best = (r, s);
            }
        }
        d.lag = best.0.is_finite().then_some(best.1);
    }
    d
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn load_columns_are_told_by_their_unit() {
        assert_eq!(load_power("block force x [N]"), Some(3));
        assert_eq!(load_power("block force z [N/m]"), Some(2));
        assert_eq!(load_power("block torque y [N m]"), Some(4));
        assert_eq!(load_power("block torque [N m/m]"), Some(3));
        assert_eq!(load_power("block velocity u [m/s]"), None);
        assert_eq!(load_power("pressure at (3.99;0.2) m [Pa]"), None);
        assert_eq!(load_power("time [s]"), None);
    }

    #[test]
    fn identical_series_differ_by_nothing_and_a_delay_is_found() {
        let ts: Vec<f64> = (0..400).map(|i| i as f64 * 0.01).collect();
        let ya: Vec<f64> = ts.iter().map(|t| (3.0 * t).sin()).collect();
        let same = compare_series((&ts, &ya), (&ts, &ya), 0.0);
        assert_eq!((same.max, same.rms), (0.0, 0.0));
        assert_eq!(same.lag, Some(0.0));
        assert!((same.pearson.unwrap() - 1.0).abs() < 1e-12);
        // B is A 0.05 s late and sampled at other times.
        let tb: Vec<f64> = (0..380).map(|i| 0.003 + i as f64 * 0.0105).collect();
        let yb: Vec<f64> = tb.iter().map(|t| (3.0 * (t - 0.05)).sin()).collect();
        let late = compare_series((&ts, &ya), (&tb, &yb), 0.0);
        assert!((late.lag.unwrap() - 0.05).abs() < 1e-9, "{late:?}");
        // sin(3t) - sin(3(t - 0.05)) has amplitude 2 sin(0.075), over a range of 2.
        assert!((late.max - 2.0 * 0.075f64.sin()).abs() < 2e-3, "{late:?}");
        assert!(
            (late.nrmse - 0.075f64.sin() / 2f64.sqrt()).abs() < 2e-3,
            "{late:?}"
        );
    }

    #[test]
    fn missing_values_are_left_out_and_a_flat_series_uses_the_floor() {
        let a = [1.0, f64::NAN, 1.0, 1.0];
        let b = [1.1, 5.0, 0.9, 1.0];
        let d = difference(&a, &b, 0.5);
        assert_eq!(d.points, 3);
        assert!((d.max - 0.1).abs() < 1e-12);
        assert!((d.nrmse - (0.02f64 / 3.0).sqrt() / 0.5).abs() < 1e-12);
        assert_eq!(d.pearson, None, "a constant side has no correlation");
        assert!(interpolate(&[0.0, 1.0], &[0.0, 2.0], 1.5).is_nan());
        assert_eq!(interpolate(&[0.0, 1.0], &[0.0, 2.0], 0.25), 0.5);
    }
}
