//! PNG charts through plotters' bitmap backend, with the DejaVu Sans font compiled in (the
//! `dejavu` crate), so that a fresh machine needs no system fonts or libraries. A picture is
//! a grid of panels; a panel holds lines and labelled points on linear axes, or particles
//! coloured one by one.

use plotters::chart::SeriesAnno;
use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use plotters::style::register_font;
use std::path::Path;

/// How a series is drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mark {
    /// A line through the points.
    Line,
    /// A dashed line (a reference record).
    Dashed,
    /// A dot at each point, with its label beside it.
    Points,
}

/// One series of a panel.
#[derive(Clone, Debug)]
pub struct Series {
    /// Legend entry.
    pub name: String,
    /// (x, y); non-finite points break a line and are skipped.
    pub points: Vec<(f64, f64)>,
    /// How it is drawn.
    pub mark: Mark,
    /// Labels of the points (for [`Mark::Points`]).
    pub labels: Vec<String>,
}

impl Series {
    /// A line.
    pub fn line(name: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        Series {
            name: name.into(),
            points,
            mark: Mark::Line,
            labels: Vec::new(),
        }
    }
}

/// One panel: title, axis names and its series.
#[derive(Clone, Debug, Default)]
pub struct Panel {
    /// Title over the panel.
    pub title: String,
    /// x axis name with its unit.
    pub x: String,
    /// y axis name with its unit.
    pub y: String,
    /// The series.
    pub series: Vec<Series>,
}

/// Particles of a snapshot: positions and a colour each.
#[derive(Clone, Debug, Default)]
pub struct Cloud {
    /// Title over the panel.
    pub title: String,
    /// Positions (x, vertical) (m).
    pub points: Vec<(f64, f64)>,
    /// Colour per point (RGB).
    pub colours: Vec<(u8, u8, u8)>,
    /// The box to show (x0, x1, z0, z1) (m).
    pub bounds: (f64, f64, f64, f64),
    /// Legend: a name per colour.
    pub legend: Vec<(String, (u8, u8, u8))>,
}

const FONT: &str = "sans-serif";

fn font() -> Result<(), String> {
    register_font(FONT, FontStyle::Normal, dejavu::sans::regular())
        .map_err(|_| "the compiled-in font could not be loaded".to_string())
}

fn err(e: impl std::fmt::Display) -> String {
    format!("drawing failed: {e}")
}

/// The range of the finite values, widened a little (and to a unit when they are all equal).
fn range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| {
            (l.min(v), h.max(v))
        });
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    let pad = if hi > lo {
        0.05 * (hi - lo)
    } else {
        0.5 * lo.abs().max(1.0)
    };
    (lo - pad, hi + pad)
}

/// A colour of the series palette.
fn colour(k: usize) -> RGBColor {
    const P: [RGBColor; 6] = [
        RGBColor(31, 119, 180),
        RGBColor(214, 39, 40),
        RGBColor(44, 160, 44),
        RGBColor(255, 127, 14),
        RGBColor(148, 103, 189),
        RGBColor(140, 86, 75),
    ];
    P[k % P.len()]
}

/// The finite runs of a series (a line breaks at a missing value).
fn runs(points: &[(f64, f64)]) -> Vec<Vec<(f64, f64)>> {
    let mut out = vec![Vec::new()];
    for &(x, y) in points {
        if x.is_finite() && y.is_finite() {
            out.last_mut().expect("one run").push((x, y));
        } else if !out.last().expect("one run").is_empty() {
            out.push(Vec::new());
        }
    }
    out.retain(|r| !r.is_empty());
    out
}

fn draw_panel(area: &DrawingArea<BitMapBackend<'_>, Shift>, p: &Panel) -> Result<(), String> {
    let (x0, x1) = range(p.series.iter().flat_map(|s| s.points.iter().map(|q| q.0)));
    let (y0, y1) = range(p.series.iter().flat_map(|s| s.points.iter().map(|q| q.1)));
    let mut chart = ChartBuilder::on(area)
        .caption(&p.title, (FONT, 16))
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(75)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc(p.x.as_str())
        .y_desc(p.y.as_str())
        .label_style((FONT, 12))
        .draw()
        .map_err(err)?;
    for (k, s) in p.series.iter().enumerate() {
        let c = colour(k);
        let name = s.name.clone();
        // The legend's line has the series' width: 1 for a dashed record, 2 otherwise.
        let width = if s.mark == Mark::Dashed { 1 } else { 2 };
        // The legend entry goes with the first part drawn of a series, and only one.
        let legend = move |a: &mut SeriesAnno<'_, BitMapBackend<'_>>| {
            a.label(name.clone()).legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(width))
            });
        };
        match s.mark {
            Mark::Line | Mark::Dashed => {
                let style = c.stroke_width(if s.mark == Mark::Line { 2 } else { 1 });
                for (i, run) in runs(&s.points).into_iter().enumerate() {
                    let a = if s.mark == Mark::Line {
                        chart.draw_series(LineSeries::new(run, style))
                    } else {
                        chart.draw_series(DashedLineSeries::new(run, 6, 4, style))
                    }
                    .map_err(err)?;
                    if i == 0 {
                        legend(a);
                    }
                }
            }
            Mark::Points => {
                let pts: Vec<(f64, f64)> = s
                    .points
                    .iter()
                    .copied()
                    .filter(|q| q.0.is_finite() && q.1.is_finite())
                    .collect();
                for run in runs(&pts) {
                    chart
                        .draw_series(LineSeries::new(run, c.stroke_width(1)))
                        .map_err(err)?;
                }
                for (q, label) in s.points.iter().zip(&s.labels) {
                    if q.0.is_finite() && q.1.is_finite() {
                        chart
                            .draw_series(std::iter::once(Text::new(
                                format!(" {label}"),
                                *q,
                                (FONT, 12),
                            )))
                            .map_err(err)?;
                    }
                }
                let a = chart
                    .draw_series(pts.iter().map(|&q| Circle::new(q, 4, c.filled())))
                    .map_err(err)?;
                legend(a);
            }
        }
    }
    let drawn = p
        .series
        .iter()
        .filter(|s| s.points.iter().any(|q| q.0.is_finite() && q.1.is_finite()))
        .count();
    if drawn > 0 && (p.series.len() > 1 || p.series.iter().any(|s| !s.name.is_empty())) {
        legend_box(&mut chart)?;
    }
    Ok(())
}

/// The legend of a chart's labelled series, in a framed box.
fn legend_box<'a, 'b>(
    chart: &mut ChartContext<'a, BitMapBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>,
) -> Result<(), String>
where
    'b: 'a,
{
    chart
        .configure_series_labels()
        .label_font((FONT, 12))
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()
        .map_err(err)
}

/// Draws `panels` in a grid of `columns` into a PNG of `width` pixels, each panel `height`
/// pixels high.
pub fn panels(
    path: &Path,
    panels: &[Panel],
    columns: usize,
    (width, height): (u32, u32),
) -> Result<(), String> {
    font()?;
    let columns = columns.max(1);
    let rows = panels.len().div_ceil(columns).max(1);
    let root = BitMapBackend::new(path, (width, height * rows as u32)).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let areas = root.split_evenly((rows, columns));
    for (area, p) in areas.iter().zip(panels) {
        draw_panel(area, p)?;
    }
    root.present().map_err(err)
}

/// Draws a particle snapshot into a PNG of `width` pixels, the height following the box's
/// aspect ratio.
pub fn cloud(path: &Path, c: &Cloud, width: u32) -> Result<(), String> {
    font()?;
    let (x0, x1, z0, z1) = c.bounds;
    let plot_w = f64::from(width.saturating_sub(110)).max(100.0);
    let height = ((z1 - z0) / (x1 - x0).max(1e-9) * plot_w) as u32 + 110;
    let height = height.clamp(200, 4000);
    let root = BitMapBackend::new(path, (width, height)).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let mut chart = ChartBuilder::on(&root)
        .caption(&c.title, (FONT, 16))
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(x0..x1, z0..z1)
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc("x [m]")
        .y_desc("z [m]")
        .label_style((FONT, 12))
        .disable_mesh()
        .draw()
        .map_err(err)?;
    chart
        .draw_series(
            c.points
                .iter()
                .zip(&c.colours)
                .map(|(&q, &(r, g, b))| Circle::new(q, 1, RGBColor(r, g, b).filled())),
        )
        .map_err(err)?;
    for (name, (r, g, b)) in &c.legend {
        let rgb = RGBColor(*r, *g, *b);
        chart
            .draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())
            .map_err(err)?
            .label(name.clone())
            .legend(move |(x, y)| Circle::new((x + 10, y), 5, rgb.filled()));
    }
    if !c.legend.is_empty() {
        legend_box(&mut chart)?;
    }
    root.present().map_err(err)
}

/// Viridis colour of `h` in [0, 1].
pub fn viridis(h: f64) -> (u8, u8, u8) {
    use plotters::style::colors::colormaps::{ColorMap, ViridisRGB};
    let c: RGBColor = ViridisRGB.get_color(h.clamp(0.0, 1.0) as f32);
    (c.0, c.1, c.2)
}

/// A colour per material index.
pub fn material_colour(m: usize) -> (u8, u8, u8) {
    let c = colour(m);
    (c.0, c.1, c.2)
}
