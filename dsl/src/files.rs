//! Bathymetry files: a 2D transect CSV (x, z), an ESRI ASCII grid (`.asc`) or an x,y,z CSV on a
//! regular grid (3D). Errors name the file's line. Sizes are checked before allocating.

use slidewave_core::scene::HeightField;

/// Largest data file read (bytes): a 50-million-value grid with its text.
pub const MAX_FILE_BYTES: u64 = 1 << 30;

/// Reads a data file as text: only a regular file (a device such as `/dev/zero` or a named
/// pipe is refused before reading), at most `MAX_FILE_BYTES` counted while reading (not
/// from the file's reported size alone), UTF-8, with a leading byte-order mark dropped.
pub fn read_data_file(path: &std::path::Path) -> Result<String, String> {
    use std::io::Read;
    let meta = std::fs::metadata(path).map_err(|e| e.to_string())?;
    if !meta.is_file() {
        return Err("not a regular file (a device, a pipe or a folder)".into());
    }
    let file = std::fs::File::open(path).map_err(|e| e.to_string())?;
    let mut bytes = Vec::new();
    file.take(MAX_FILE_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| e.to_string())?;
    if bytes.len() as u64 > MAX_FILE_BYTES {
        return Err(format!("larger than {} MiB", MAX_FILE_BYTES >> 20));
    }
    let mut text = String::from_utf8(bytes).map_err(|e| {
        format!(
            "not UTF-8 text (byte {} is not)",
            e.utf8_error().valid_up_to()
        )
    })?;
    if text.starts_with('\u{feff}') {
        text.drain(..'\u{feff}'.len_utf8());
    }
    Ok(text)
}

/// Largest number of values a bathymetry file may hold.
pub const MAX_VALUES: usize = 50_000_000;

fn numbers(line: &str) -> Vec<&str> {
    line.split([',', ';', ' ', '\t'])
        .filter(|s| !s.is_empty())
        .collect()
}

fn is_comment_or_blank(line: &str) -> bool {
    let t = line.trim();
    t.is_empty() || t.starts_with('#') || t.starts_with("//")
}

/// Reads "x,z" rows (a header row of words is skipped). Needs at least two points with x
/// strictly increasing.
pub fn read_transect(text: &str) -> Result<Vec<[f64; 2]>, String> {
    let mut out: Vec<[f64; 2]> = Vec::new();
    for (n, line) in text.lines().enumerate() {
        if is_comment_or_blank(line) {
            continue;
        }
        let f = numbers(line);
        let parsed: Option<Vec<f64>> = f.iter().map(|s| s.parse::<f64>().ok()).collect();
        match parsed {
            Some(v) if v.len() >= 2 => {
                if !(v[0].is_finite() && v[1].is_finite()) {
                    return Err(format!("line {}: values must be finite numbers", n + 1));
                }
                if let Some(last) = out.last()
                    && v[0] <= last[0]
                {
                    return Err(format!(
                        "line {}: x must increase from row to row (got {} after {})",
                        n + 1,
                        v[0],
                        last[0]
                    ));
                }
                if out.len() >= MAX_VALUES {
                    return Err(format!("more than {MAX_VALUES} rows"));
                }
                out.push([v[0], v[1]]);
            }
            _ if out.is_empty() && parsed.is_none() => continue, // header
            _ => return Err(format!("line {}: expected two numbers x, z", n + 1)),
        }
    }
    if out.len() < 2 {
        return Err("a transect needs at least two rows x, z".into());
    }
    Ok(out)
}

/// Reads an ESRI ASCII grid: header keys ncols, nrows, xllcorner|xllcenter, yllcorner|yllcenter,
/// cellsize, optional NODATA_value, then nrows rows of ncols heights, northernmost first.
pub fn read_esri_ascii(text: &str) -> Result<HeightField, String> {
    let mut lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty());
    let (mut ncols, mut nrows, mut x0, mut y0, mut cell, mut nodata) =
        (None, None, None, None, None, None);
    let mut centre = false;
    let mut first_data: Option<(usize, &str)> = None;
    for (n, line) in lines.by_ref() {
        let f = numbers(line);
        if f.len() != 2 || f[0].parse::<f64>().is_ok() {
            first_data = Some((n, line));
            break;
        }
        let v: f64 = f[1]
            .parse()
            .map_err(|_| format!("line {}: `{}` is not a number", n + 1, f[1]))?;
        match f[0].to_ascii_lowercase().as_str() {
            "ncols" => ncols = Some(v),
            "nrows" => nrows = Some(v),
            "xllcorner" => x0 = Some(v),
            "yllcorner" => y0 = Some(v),
            "xllcenter" => {
                x0 = Some(v);
                centre = true;
            }
            "yllcenter" => {
                y0 = Some(v);
                centre = true;
            }
            "cellsize" => cell = Some(v),
            "nodata_value" => nodata = Some(v),
            k => return Err(format!("line {}: unknown header key `{k}`", n + 1)),
        }
    }
    let need = |v: Option<f64>, k: &str| v.ok_or_else(|| format!("header key `{k}` missing"));
    let (nc, nr, cs) = (
        need(ncols, "ncols")?,
        need(nrows, "nrows")?,
        need(cell, "cellsize")?,
    );
    let (x0, y0) = (need(x0, "xllcorner")?, need(y0, "yllcorner")?);
    if !(nc >= 2.0 && nr >= 2.0 && nc.fract() == 0.0 && nr.fract() == 0.0)
        || nc * nr > MAX_VALUES as f64
    {
        return Err(format!(
            "ncols and nrows must be whole numbers >= 2 with at most {MAX_VALUES} cells"
        ));
    }
    if !(cs.is_finite() && cs > 0.0 && x0.is_finite() && y0.is_finite()) {
        return Err("cellsize must be positive and the corner finite".into());
    }
    let (nc, nr) = (nc as usize, nr as usize);
    let mut rows: Vec<Vec<f64>> = Vec::with_capacity(nr);
    for (n, line) in first_data.into_iter().chain(lines) {
        let v: Result<Vec<f64>, _> = numbers(line).iter().map(|s| s.parse::<f64>()).collect();
        let v = v.map_err(|_| format!("line {}: expected {nc} numbers", n + 1))?;
        if v.len() != nc {
            return Err(format!(
                "line {}: expected {nc} heights, found {}",
                n + 1,
                v.len()
            ));
        }
        if v.iter().any(|z| !z.is_finite() || Some(*z) == nodata) {
            return Err(format!(
                "line {}: a height is missing (NODATA) or not finite; fill the gaps first",
                n + 1
            ));
        }
        rows.push(v);
        if rows.len() > nr {
            return Err(format!("line {}: more than nrows = {nr} rows", n + 1));
        }
    }
    if rows.len() != nr {
        return Err(format!(
            "expected {nr} rows of heights, found {}",
            rows.len()
        ));
    }
    // Node (i, j) at cell centres; the first row is the northernmost (largest y).
    let off = if centre { 0.0 } else { 0.5 * cs };
    let mut z = Vec::with_capacity(nc * nr);
    for j in 0..nr {
        z.extend_from_slice(&rows[nr - 1 - j]);
    }
    Ok(HeightField {
        origin: [x0 + off, y0 + off],
        cell: [cs, cs],
        nodes: [nc, nr],
        z,
    })
}

/// Reads a laboratory record: rows of numbers split by commas, semicolons, spaces or tabs,
/// and of each row the fields `columns` (1-based) in that order. Lines before the first row
/// whose asked fields are numbers are a header and skipped; `#` and `//` lines are comments.
/// Other columns may hold text (a series name). Every later row must have the asked fields
/// as finite numbers.
pub fn read_record(text: &str, columns: &[usize]) -> Result<Vec<Vec<f64>>, String> {
    let mut rows: Vec<Vec<f64>> = Vec::new();
    for (n, line) in text.lines().enumerate() {
        if is_comment_or_blank(line) {
            continue;
        }
        let f = numbers(line);
        let parsed: Option<Vec<f64>> = columns
            .iter()
            .map(|&c| f.get(c.wrapping_sub(1))?.parse::<f64>().ok())
            .collect();
        match parsed {
            Some(v) if v.iter().all(|x| x.is_finite()) => {
                if rows.len() * columns.len() >= MAX_VALUES {
                    return Err(format!("more than {MAX_VALUES} values"));
                }
                rows.push(v);
            }
            None if rows.is_empty() => continue,
            _ => {
                let missing = columns.iter().find(|&&c| c == 0 || c > f.len());
                return Err(match missing {
                    Some(c) => format!("line {}: has {} fields, so no column {c}", n + 1, f.len()),
                    None => format!(
                        "line {}: columns {columns:?} must hold finite numbers",
                        n + 1
                    ),
                });
            }
        }
    }
    if rows.is_empty() {
        let widest = text
            .lines()
            .filter(|l| !is_comment_or_blank(l))
            .map(|l| numbers(l).len())
            .max()
            .unwrap_or(0);
        let asked = columns.iter().copied().max().unwrap_or(0);
        return Err(if asked > widest {
            format!("no column {asked}: the widest line has {widest} fields")
        } else {
            format!("no row has numbers in columns {columns:?}")
        });
    }
    Ok(rows)
}

/// Reads x,y,z rows that cover a regular grid (any order).
pub fn read_xyz(text: &str) -> Result<HeightField, String> {
    let mut pts = Vec::new();
    for (n, line) in text.lines().enumerate() {
        if is_comment_or_blank(line) {
            continue;
        }
        let parsed: Option<Vec<f64>> = numbers(line)
            .iter()
            .map(|s| s.parse::<f64>().ok())
            .collect();
        match parsed {
            Some(v) if v.len() >= 3 && v[..3].iter().all(|x| x.is_finite()) => {
                if pts.len() >= MAX_VALUES {
                    return Err(format!("more than {MAX_VALUES} rows"));
                }
                pts.push([v[0], v[1], v[2]]);
            }
            None if pts.is_empty() => continue,
            _ => {
                return Err(format!(
                    "line {}: expected three finite numbers x, y, z",
                    n + 1
                ));
            }
        }
    }
    let axis = |k: usize| {
        let mut v: Vec<f64> = pts.iter().map(|p| p[k]).collect();
        v.sort_by(f64::total_cmp);
        v.dedup_by(|a, b| (*a - *b).abs() <= 1e-9 * (1.0 + b.abs()));
        v
    };
    let (xs, ys) = (axis(0), axis(1));
    if xs.len() < 2 || ys.len() < 2 || xs.len() * ys.len() != pts.len() {
        return Err(format!(
            "the points do not form a full regular grid ({} distinct x, {} distinct y, {} points)",
            xs.len(),
            ys.len(),
            pts.len()
        ));
    }
    let (dx, dy) = (
        (xs[xs.len() - 1] - xs[0]) / (xs.len() - 1) as f64,
        (ys[ys.len() - 1] - ys[0]) / (ys.len() - 1) as f64,
    );
    let mut z = vec![f64::NAN; xs.len() * ys.len()];
    for p in &pts {
        let i = ((p[0] - xs[0]) / dx).round() as usize;
        let j = ((p[1] - ys[0]) / dy).round() as usize;
        if i >= xs.len()
            || j >= ys.len()
            || (xs[0] + i as f64 * dx - p[0]).abs() > 1e-6 * dx.max(1.0)
        {
            return Err("the x,y points are not evenly spaced".into());
        }
        z[i + j * xs.len()] = p[2];
    }
    if z.iter().any(|v| v.is_nan()) {
        return Err("a grid node appears twice while another is missing".into());
    }
    Ok(HeightField {
        origin: [xs[0], ys[0]],
        cell: [dx, dy],
        nodes: [xs.len(), ys.len()],
        z,
    })
}

#[cfg(test)]
mod tests {
    #[test]
    fn a_record_skips_its_header_and_text_columns_and_names_a_short_line() {
        let text = "case,a,T,Z\nmm1,1.1,0.8,1.2\n# a comment\nmm2, 2.2 ,0.9,1.3\n";
        let rows = super::read_record(text, &[3, 4]).expect("reads");
        assert_eq!(rows, vec![vec![0.8, 1.2], vec![0.9, 1.3]]);
        let e = super::read_record("0 1 2\n1 2\n", &[1, 3]).unwrap_err();
        assert!(e.contains("line 2") && e.contains("no column 3"), "{e}");
        let e = super::read_record("0 1\n1 x\n", &[1, 2]).unwrap_err();
        assert!(e.contains("line 2") && e.contains("finite"), "{e}");
        assert!(super::read_record("a b\n", &[1]).is_err(), "no data rows");
    }

    use super::*;

    #[test]
    fn transect_with_header() {
        let t = read_transect("x,z\n0,1\n1, 0.5\n# note\n3,0\n").expect("reads");
        assert_eq!(t, vec![[0.0, 1.0], [1.0, 0.5], [3.0, 0.0]]);
        assert!(read_transect("0,1\n0,2\n").unwrap_err().contains("line 2"));
        assert!(read_transect("0,1\n1\n").unwrap_err().contains("line 2"));
    }

    #[test]
    fn esri_grid_rows_run_north_to_south() {
        let g = read_esri_ascii(
            "ncols 3\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 1\n1 2 3\n4 5 6\n",
        )
        .expect("reads");
        assert_eq!(g.nodes, [3, 2]);
        assert_eq!(g.origin, [0.5, 0.5]);
        assert_eq!(g.z, vec![4.0, 5.0, 6.0, 1.0, 2.0, 3.0]);
        assert!(
            read_esri_ascii("ncols 3\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 1\n1 2\n")
                .is_err()
        );
        assert!(
            read_esri_ascii("ncols 1e12\nnrows 1e12\nxllcorner 0\nyllcorner 0\ncellsize 1\n")
                .is_err()
        );
    }

    #[test]
    fn xyz_grid() {
        let g = read_xyz("x,y,z\n0,0,1\n1,0,2\n0,1,3\n1,1,4\n").expect("reads");
        assert_eq!(g.z, vec![1.0, 2.0, 3.0, 4.0]);
        assert!(read_xyz("0,0,1\n1,0,2\n0,1,3\n").is_err());
    }
}
