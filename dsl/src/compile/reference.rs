//! The `reference gauges from "FILE" ...` statement: a laboratory record of the gauges.
//!
//! The file is looked for beside the scenario, then in the data folder the caller names
//! (`CompileOptions::data_dir`, from `SLIDEWAVE_DATA` on the command line). A record that is
//! found is read and checked here, so that a wrong column is an error at the statement; one
//! that is not found is no error (published records are not shipped with the scenarios), and
//! `check` says where it looked.

use super::{Ctx, Kids, span};
use crate::Rule;
use crate::error::Result;
use crate::files::{read_data_file, read_record};
use crate::units::{self, Dim, NONE, describe};
use pest::iterators::Pair;
use slidewave_core::io::gauges_csv::column_of;
use slidewave_core::scene::{Gauge, RecordColumn, Reference};
use std::path::{Path, PathBuf};

/// The scale and shift of one axis of the record.
struct Axis {
    scale: f64,
    shift: f64,
}

/// `scaled by` and `shifted by` of an axis whose SI unit is `dim`: a scale is a plain number
/// or a quantity of that unit (`1 mm` per record unit); a shift has the unit (or is a plain
/// number read in SI).
fn axis<'i>(
    cx: &Ctx,
    items: &mut std::iter::Peekable<impl Iterator<Item = Pair<'i, Rule>>>,
    dim: Dim,
    what: &str,
) -> Result<Axis> {
    let mut out = Axis {
        scale: 1.0,
        shift: 0.0,
    };
    while let Some(p) = items.next_if(|p| matches!(p.as_rule(), Rule::scaled_by | Rule::shifted_by))
    {
        let scaled = p.as_rule() == Rule::scaled_by;
        let sp = span(&p);
        let Some(e) = p.kids().next() else {
            return cx.err(sp, "missing value", "for example `scaled by 1 mm`");
        };
        let esp = span(&e);
        let q = cx.value(e)?;
        if q.dim != dim && q.dim != NONE {
            return cx.err(
                esp,
                format!(
                    "the {what} is {}, so this needs {} or a plain number, got {}",
                    describe(dim),
                    describe(dim),
                    describe(q.dim)
                ),
                "for example `scaled by 1 mm` for a record in millimetres",
            );
        }
        if scaled {
            if q.value == 0.0 || (dim == units::TIME && q.value < 0.0) {
                return cx.err(
                    esp,
                    format!("a {what} scale of {} loses the record", q.value),
                    "a scale is the size of one record unit in SI, e.g. `scaled by 1 cm`",
                );
            }
            out.scale = q.value;
        } else {
            out.shift = q.value;
        }
    }
    Ok(out)
}

/// Where the record is: an absolute path as it is, else beside the scenario, else in the data
/// folder. The places looked in, when it is in none.
fn locate(cx: &Ctx, file: &str) -> std::result::Result<PathBuf, Vec<PathBuf>> {
    let named = Path::new(file);
    let places: Vec<PathBuf> = if named.is_absolute() {
        vec![named.to_path_buf()]
    } else {
        std::iter::once(cx.opts.base_dir.join(named))
            .chain(cx.opts.data_dir.iter().map(|d| d.join(named)))
            .collect()
    };
    places
        .iter()
        .find(|p| p.is_file())
        // Absolute, so that `plot` finds it from any folder.
        .map(|p| p.canonicalize().unwrap_or_else(|_| p.clone()))
        .ok_or(places)
}

/// A positive whole number: a column of the record.
fn column(cx: &Ctx, e: Pair<Rule>) -> Result<usize> {
    let sp = span(&e);
    let q = cx.value(e)?;
    if q.dim != NONE || q.value < 1.0 || q.value.fract() != 0.0 || q.value > 1e6 {
        return cx.err(
            sp,
            format!("a column is a whole number from 1, got {}", q.value),
            "columns count from 1 at the left of the record",
        );
    }
    Ok(q.value as usize)
}

/// Reads the statement `p` against the scene's `gauges` (tracks first, `first` of them, then
/// one per gauge statement). Also returns the line `check` prints about the record.
pub(super) fn reference(
    cx: &Ctx,
    p: Pair<Rule>,
    gauges: &[Gauge],
    first: usize,
    dim: usize,
) -> Result<(Reference, String)> {
    let sp = span(&p);
    let mut it = p.kids();
    let (Some(file), Some(time), Some(values)) = (it.next(), it.next(), it.next()) else {
        return cx.err(
            sp,
            "incomplete reference statement",
            "write `reference gauges from \"FILE\" time column 1 columns 2, 3`",
        );
    };
    let file_span = span(&file);
    let name = file.kids().next().map_or("", |t| t.as_str()).to_string();

    let mut t = time.kids().peekable();
    let Some(tc) = t.next() else {
        return cx.err(sp, "missing time column", "write `time column 1`");
    };
    let time_column = column(cx, tc)?;
    let time_axis = axis(cx, &mut t, units::TIME, "time")?;
    let mut window = [None, None];
    for w in t {
        let k = usize::from(w.as_rule() == Rule::window_until);
        let Some(e) = w.kids().next() else { continue };
        window[k] = Some(cx.expect(e, units::TIME, "the window", "until 2 s")?);
    }
    if let [Some(a), Some(b)] = window
        && a >= b
    {
        return cx.err(
            sp,
            format!("the window from {a} s until {b} s is empty"),
            "the start must come before the end",
        );
    }

    let values_span = span(&values);
    let mut v = values.kids().peekable();
    let mut pairs = Vec::new();
    let mut k = 0;
    while let Some(c) = v.next_if(|p| p.as_rule() == Rule::record_column) {
        if let Some(e) = c.kids().next() {
            pairs.push(RecordColumn {
                gauge: first + k,
                csv: column_of(gauges, first + k, dim),
                record: column(cx, e)?,
            });
        }
        k += 1;
    }
    let statements = gauges.len() - first;
    if k != statements {
        return cx.err(
            values_span,
            format!("{k} columns for {statements} gauge statements"),
            "give one column per gauge statement, in their order, `skip` where the record has none",
        );
    }
    if pairs.is_empty() {
        return cx.err(
            values_span,
            "every gauge is skipped",
            "name the record column of at least one gauge",
        );
    }
    // The value's unit: that of the gauges it goes with, which must agree.
    let dim_of = |g: &Gauge| match g {
        Gauge::Pressure(_) => units::PRESSURE,
        _ => units::LENGTH,
    };
    let dims: Vec<Dim> = pairs.iter().map(|c| dim_of(&gauges[c.gauge])).collect();
    let value_dim = dims[0];
    let value_axis = axis(cx, &mut v, value_dim, "gauge value")?;
    if dims.iter().any(|d| *d != value_dim) && (value_axis.scale != 1.0 || value_axis.shift != 0.0)
    {
        return cx.err(
            values_span,
            "one scale for pressure and length gauges",
            "write a reference statement for records of one kind (or a record in SI without a scale)",
        );
    }

    let mut reference = Reference {
        file: name.clone(),
        path: None,
        time_column,
        time_scale: time_axis.scale,
        time_shift: time_axis.shift,
        window,
        gauges: pairs,
        value_scale: value_axis.scale,
        value_shift: value_axis.shift,
    };
    let note = match locate(cx, &name) {
        Ok(path) => {
            let rows = read_data_file(&path)
                .and_then(|text| read_record(&text, &reference.columns()))
                .or_else(|e| {
                    cx.err(
                        file_span.clone(),
                        format!("in `{}`: {e}", path.display()),
                        "a record is rows of numbers; columns count from 1",
                    )
                })?;
            reference.path = Some(path.display().to_string());
            let n = reference.gauges.len();
            format!(
                "reference: {} ({} rows, for {n} gauge{})",
                path.display(),
                rows.len(),
                if n == 1 { "" } else { "s" }
            )
        }
        Err(places) => format!(
            "reference: `{name}` not found (looked in {}); set SLIDEWAVE_DATA to the folder that holds it, or `study` measures against its finest run",
            places
                .iter()
                .map(|p| p.display().to_string())
                .collect::<Vec<_>>()
                .join(", ")
        ),
    };
    Ok((reference, note))
}
