//! Figures as SVG, drawn with plotters: line charts (pull-out force curves, Figs. 7-9, and
//! design limits, Figs. 10-12), contour plots of the energy (Figs. 5, 6) with isolines from the
//! `contour` crate, and 3-D surfaces (Fig. 4). Every figure has a title, axes with units, tick
//! labels and a legend.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::error::{Error, Result};

/// Figure size in pixels (about a column of a paper at 100 dpi, doubled).
pub const SIZE: (u32, u32) = (900, 600);

/// The line colours, in the order series are drawn.
pub const PALETTE: [RGBColor; 8] = [
    RGBColor(0, 90, 181),
    RGBColor(220, 50, 32),
    RGBColor(0, 150, 60),
    RGBColor(150, 60, 170),
    RGBColor(230, 140, 0),
    RGBColor(0, 160, 170),
    RGBColor(120, 80, 40),
    RGBColor(90, 90, 90),
];

/// How a line is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stroke {
    /// A solid line.
    Solid,
    /// A dashed line (the model's curve beside measurements, or a part outside the model).
    Dashed,
}

/// One labelled curve: one or more polyline pieces (breaks where the curve is undefined).
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Legend text.
    pub label: String,
    /// The pieces, each a list of (x, y) points.
    pub pieces: Vec<Vec<(f64, f64)>>,
    /// Pieces drawn with the series' colour but dashed and without a legend entry (e.g. the
    /// part of a pull-out curve beyond the phalanx's tip).
    pub dashed_pieces: Vec<Vec<(f64, f64)>>,
    /// Solid or dashed.
    pub stroke: Stroke,
    /// Index into [`PALETTE`].
    pub color: usize,
}

/// A point marked on a chart: filled for a stable equilibrium, open for an unstable one.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Marker {
    /// Abscissa.
    pub x: f64,
    /// Ordinate.
    pub y: f64,
    /// Filled (stable) or open (unstable).
    pub filled: bool,
    /// Index into [`PALETTE`].
    pub color: usize,
}

/// A line chart.
#[derive(Debug, Clone, PartialEq)]
pub struct LineChart {
    /// Title above the chart.
    pub title: String,
    /// x-axis label with unit.
    pub x_label: String,
    /// y-axis label with unit.
    pub y_label: String,
    /// The curves.
    pub series: Vec<Series>,
    /// Marked points.
    pub markers: Vec<Marker>,
    /// Draw the line y = 0.
    pub zero_line: bool,
    /// A note in the legend for the markers (e.g. "● stable, ○ unstable").
    pub marker_note: Option<String>,
}

/// Range of the finite values, padded by 5 % (and widened when empty or flat).
pub fn padded_range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
    if !(lo <= hi) {
        return (0.0, 1.0);
    }
    let pad = if hi - lo > 0.0 {
        0.05 * (hi - lo)
    } else {
        0.5 * lo.abs().max(1.0)
    };
    (lo - pad, hi + pad)
}

fn plot_error(e: impl std::fmt::Display) -> Error {
    Error::Plot {
        message: e.to_string(),
    }
}

/// Render a drawing of `size` pixels to an SVG document: `draw` paints the drawing area.
pub fn render_svg<F>(size: (u32, u32), draw: F) -> Result<String>
where
    F: for<'a, 'b> FnOnce(
        &DrawingArea<SVGBackend<'a>, Shift>,
    ) -> std::result::Result<
        (),
        DrawingAreaErrorKind<<SVGBackend<'a> as DrawingBackend>::ErrorType>,
    >,
{
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        draw(&root).map_err(plot_error)?;
        root.present().map_err(plot_error)?;
    }
    Ok(svg)
}

/// Render a line chart to an SVG document.
pub fn line_chart_svg(chart: &LineChart) -> Result<String> {
    render_svg(SIZE, |root| draw_line_chart(root, chart))
}

fn all_points(chart: &LineChart) -> impl Iterator<Item = &(f64, f64)> {
    chart
        .series
        .iter()
        .flat_map(|s| s.pieces.iter().chain(&s.dashed_pieces))
        .flatten()
}

fn draw_line_chart<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    chart: &LineChart,
) -> std::result::Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    root.fill(&WHITE)?;
    let (x0, x1) = padded_range(
        all_points(chart)
            .map(|p| p.0)
            .chain(chart.markers.iter().map(|m| m.x)),
    );
    let ys = all_points(chart)
        .map(|p| p.1)
        .chain(chart.markers.iter().map(|m| m.y));
    let (y0, y1) = if chart.zero_line {
        padded_range(ys.chain([0.0]))
    } else {
        padded_range(ys)
    };
    let mut ctx = ChartBuilder::on(root)
        .caption(&chart.title, ("sans-serif", 24))
        .margin(16)
        .x_label_area_size(50)
        .y_label_area_size(70)
        .build_cartesian_2d(x0..x1, y0..y1)?;
    ctx.configure_mesh()
        .x_desc(&chart.x_label)
        .y_desc(&chart.y_label)
        .axis_desc_style(("sans-serif", 18))
        .label_style(("sans-serif", 15))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()?;
    if chart.zero_line {
        ctx.draw_series(LineSeries::new(
            [(x0, 0.0), (x1, 0.0)],
            BLACK.stroke_width(1),
        ))?;
    }
    for s in &chart.series {
        draw_curve(&mut ctx, s)?;
    }
    finish(
        &mut ctx,
        &chart.markers,
        chart.marker_note.as_deref(),
        (x0, y0),
        5,
    )
}

type Chart2d<'a, DB> = ChartContext<
    'a,
    DB,
    Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
>;

/// Draw one series: its pieces solid or dashed (2 px) with one legend entry, then its extra
/// dashed pieces thin and without legend.
fn draw_curve<'a, DB: DrawingBackend + 'a>(
    ctx: &mut Chart2d<'a, DB>,
    s: &Series,
) -> std::result::Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let color = PALETTE[s.color % PALETTE.len()];
    let style = color.stroke_width(2);
    let mut first = true;
    for piece in &s.pieces {
        let points = piece.iter().copied();
        let drawn = match s.stroke {
            Stroke::Solid => ctx.draw_series(LineSeries::new(points, style))?,
            Stroke::Dashed => ctx.draw_series(DashedLineSeries::new(points, 8, 5, style))?,
        };
        if first {
            let gap = if s.stroke == Stroke::Dashed { 6 } else { 0 };
            drawn.label(&s.label).legend(move |(x, y)| {
                EmptyElement::at((x, y))
                    + PathElement::new([(0, 0), (9, 0)], style)
                    + PathElement::new([(9 + gap, 0), (24, 0)], style)
            });
            first = false;
        }
    }
    for piece in &s.dashed_pieces {
        ctx.draw_series(DashedLineSeries::new(
            piece.iter().copied(),
            4,
            4,
            color.stroke_width(1),
        ))?;
    }
    Ok(())
}

/// Draw the markers (filled = stable) of radius `radius` px, the marker note's legend entry
/// (anchored at the invisible point `corner`) and the legend box.
fn finish<'a, DB: DrawingBackend + 'a>(
    ctx: &mut Chart2d<'a, DB>,
    markers: &[Marker],
    note: Option<&str>,
    corner: (f64, f64),
    radius: i32,
) -> std::result::Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    for m in markers {
        let color = PALETTE[m.color % PALETTE.len()];
        let style = if m.filled {
            color.filled()
        } else {
            color.stroke_width(2)
        };
        ctx.draw_series([Circle::new((m.x, m.y), radius, style)])?;
    }
    if let Some(note) = note {
        ctx.draw_series([Circle::new(corner, 0, BLACK.filled())])?
            .label(note)
            .legend(|(x, y)| Circle::new((x + 12, y), 4, BLACK.filled()));
    }
    ctx.configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font(("sans-serif", 15))
        .position(SeriesLabelPosition::UpperRight)
        .draw()?;
    Ok(())
}

/// Write an SVG document to a file.
pub fn write_file(path: &Path, contents: &str) -> Result<()> {
    std::fs::write(path, contents).map_err(|source| Error::WriteFile {
        path: path.to_path_buf(),
        source,
    })
}

/// A contour plot of a field sampled on a regular grid.
#[derive(Debug, Clone, PartialEq)]
pub struct ContourChart {
    /// Title above the chart.
    pub title: String,
    /// x-axis label with unit.
    pub x_label: String,
    /// y-axis label with unit.
    pub y_label: String,
    /// Grid abscissae (ascending, evenly spaced).
    pub xs: Vec<f64>,
    /// Grid ordinates (ascending, evenly spaced).
    pub ys: Vec<f64>,
    /// Field values, x fastest: value (i, j) at `j * xs.len() + i`; NaN where undefined.
    pub values: Vec<f64>,
    /// The levels to draw and label.
    pub levels: Vec<f64>,
    /// A second field whose region >= 0 is shaded, with its legend text.
    pub shade: Option<(Vec<f64>, String)>,
    /// Curves drawn over the contours.
    pub overlays: Vec<Series>,
    /// Marked points.
    pub markers: Vec<Marker>,
    /// A note in the legend for the markers.
    pub marker_note: Option<String>,
}

/// About `count` round levels spanning [lo, hi] (steps of 1, 2 or 5 times a power of ten).
pub fn nice_levels(lo: f64, hi: f64, count: usize) -> Vec<f64> {
    if !(lo < hi) || count == 0 {
        return Vec::new();
    }
    let raw = (hi - lo) / count as f64;
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .into_iter()
        .map(|m| m * mag)
        .find(|s| *s >= raw)
        .unwrap_or(10.0 * mag);
    let first = (lo / step).ceil() as i64;
    let last = (hi / step).floor() as i64;
    (first..=last).map(|k| k as f64 * step).collect()
}

/// Map contour-crate coordinates (value i at pixel centre i + 0.5) to data coordinates.
struct GridMap {
    x0: f64,
    dx: f64,
    y0: f64,
    dy: f64,
    nx: usize,
    ny: usize,
}

impl GridMap {
    fn new(xs: &[f64], ys: &[f64]) -> GridMap {
        let step = |v: &[f64]| {
            if v.len() > 1 {
                (v[v.len() - 1] - v[0]) / (v.len() - 1) as f64
            } else {
                1.0
            }
        };
        GridMap {
            x0: xs[0],
            dx: step(xs),
            y0: ys[0],
            dy: step(ys),
            nx: xs.len(),
            ny: ys.len(),
        }
    }

    fn builder(&self) -> contour::ContourBuilder {
        contour::ContourBuilder::new(self.nx, self.ny, true)
            .x_origin(self.x0 - 0.5 * self.dx)
            .x_step(self.dx)
            .y_origin(self.y0 - 0.5 * self.dy)
            .y_step(self.dy)
    }

    /// Whether a data point lies inside the grid and away from undefined values.
    fn drawable(&self, values: &[f64], x: f64, y: f64) -> bool {
        let (fx, fy) = ((x - self.x0) / self.dx, (y - self.y0) / self.dy);
        let eps = 1e-9;
        if fx < -eps
            || fy < -eps
            || fx > (self.nx - 1) as f64 + eps
            || fy > (self.ny - 1) as f64 + eps
        {
            return false;
        }
        let (i0, j0) = (fx.floor().max(0.0) as usize, fy.floor().max(0.0) as usize);
        let (i1, j1) = ((i0 + 1).min(self.nx - 1), (j0 + 1).min(self.ny - 1));
        [(i0, j0), (i1, j0), (i0, j1), (i1, j1)]
            .iter()
            .all(|&(i, j)| values[j * self.nx + i].is_finite())
    }
}

/// Split an isoline ring into the pieces that lie inside the grid and away from NaN cells.
fn drawable_pieces(map: &GridMap, values: &[f64], ring: &[contour::Pt]) -> Vec<Vec<(f64, f64)>> {
    let mut out = Vec::new();
    let mut cur: Vec<(f64, f64)> = Vec::new();
    for p in ring {
        if map.drawable(values, p.x, p.y) {
            cur.push((p.x, p.y));
        } else if cur.len() > 1 {
            out.push(std::mem::take(&mut cur));
        } else {
            cur.clear();
        }
    }
    if cur.len() > 1 {
        out.push(cur);
    }
    out
}

fn level_label(level: f64, levels: &[f64]) -> String {
    let step = levels
        .windows(2)
        .map(|w| w[1] - w[0])
        .fold(f64::INFINITY, f64::min);
    let decimals = if step.is_finite() && step < 1.0 {
        (-step.log10()).ceil() as usize
    } else {
        0
    };
    format!("{level:.decimals$}")
}

/// Render a contour chart to an SVG document.
pub fn contour_chart_svg(chart: &ContourChart) -> Result<String> {
    if chart.xs.len() < 2
        || chart.ys.len() < 2
        || chart.values.len() != chart.xs.len() * chart.ys.len()
    {
        return Err(Error::Plot {
            message: "a contour plot needs a grid of at least 2 × 2 values".to_string(),
        });
    }
    let map = GridMap::new(&chart.xs, &chart.ys);
    let isolines = map
        .builder()
        .lines(&chart.values, &chart.levels)
        .map_err(plot_error)?;
    let shaded = match &chart.shade {
        Some((field, _)) => map.builder().contours(field, &[0.0]).map_err(plot_error)?,
        None => Vec::new(),
    };
    render_svg(SIZE, |root| {
        draw_contour_chart(root, chart, &map, &isolines, &shaded)
    })
}

fn draw_contour_chart<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    chart: &ContourChart,
    map: &GridMap,
    isolines: &[contour::Line],
    shaded: &[contour::Contour],
) -> std::result::Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    root.fill(&WHITE)?;
    let (x0, x1) = (chart.xs[0], chart.xs[chart.xs.len() - 1]);
    let (y0, y1) = (chart.ys[0], chart.ys[chart.ys.len() - 1]);
    let mut ctx = ChartBuilder::on(root)
        .caption(&chart.title, ("sans-serif", 24))
        .margin(16)
        .x_label_area_size(50)
        .y_label_area_size(70)
        .build_cartesian_2d(x0..x1, y0..y1)?;
    ctx.configure_mesh()
        .disable_mesh()
        .x_desc(&chart.x_label)
        .y_desc(&chart.y_label)
        .axis_desc_style(("sans-serif", 18))
        .label_style(("sans-serif", 15))
        .draw()?;
    if let Some((_, label)) = &chart.shade {
        let grey = RGBColor(200, 200, 200);
        let mut first = true;
        for c in shaded {
            for poly in c.geometry() {
                let pts: Vec<(f64, f64)> = poly
                    .exterior()
                    .points()
                    .map(|p| (p.x().clamp(x0, x1), p.y().clamp(y0, y1)))
                    .collect();
                let drawn = ctx.draw_series([Polygon::new(pts, grey.mix(0.6).filled())])?;
                if first {
                    drawn.label(label).legend(move |(x, y)| {
                        Rectangle::new([(x, y - 5), (x + 24, y + 5)], grey.filled())
                    });
                    first = false;
                }
            }
        }
    }
    let line_color = RGBColor(60, 60, 140);
    for (k, line) in isolines.iter().enumerate() {
        let mut longest: Vec<(f64, f64)> = Vec::new();
        for ls in line.geometry() {
            let ring: Vec<contour::Pt> = ls.0.clone();
            for piece in drawable_pieces(map, &chart.values, &ring) {
                ctx.draw_series(LineSeries::new(
                    piece.iter().copied(),
                    line_color.stroke_width(1),
                ))?;
                if piece.len() > longest.len() {
                    longest = piece;
                }
            }
        }
        if let Some(&(x, y)) = longest.get(longest.len() / 2) {
            let text = level_label(line.threshold(), &chart.levels);
            ctx.draw_series([Text::new(
                text,
                (x, y),
                ("sans-serif", 12).into_font().color(&line_color),
            )])?;
        }
        if k == 0 {
            ctx.draw_series([PathElement::new(Vec::<(f64, f64)>::new(), line_color)])?
                .label("V [N·mm] isolines")
                .legend(move |(x, y)| {
                    PathElement::new([(x, y), (x + 24, y)], line_color.stroke_width(1))
                });
        }
    }
    for s in &chart.overlays {
        draw_curve(&mut ctx, s)?;
    }
    finish(
        &mut ctx,
        &chart.markers,
        chart.marker_note.as_deref(),
        (x0, y0),
        6,
    )
}

/// A point (x, y, z) of a surface chart.
pub type Point3 = (f64, f64, f64);

/// A 3-D surface z(x, y) over a grid (Fig. 4), with an optional path on it.
#[derive(Debug, Clone, PartialEq)]
pub struct SurfaceChart {
    /// Title above the chart.
    pub title: String,
    /// Label of the x axis with unit.
    pub x_label: String,
    /// Label of the y axis with unit.
    pub y_label: String,
    /// Label of the vertical axis with unit.
    pub z_label: String,
    /// Grid abscissae.
    pub xs: Vec<f64>,
    /// Grid ordinates.
    pub ys: Vec<f64>,
    /// Values, x fastest (`j * xs.len() + i`); NaN where undefined.
    pub values: Vec<f64>,
    /// A path drawn on the surface, with its legend text.
    pub path: Option<(Vec<Point3>, String)>,
    /// Marked points (x, y, z, stable).
    pub points: Vec<(f64, f64, f64, bool)>,
}

/// Render a surface chart to an SVG document.
pub fn surface_chart_svg(chart: &SurfaceChart) -> Result<String> {
    let (nx, ny) = (chart.xs.len(), chart.ys.len());
    if nx < 2 || ny < 2 || chart.values.len() != nx * ny {
        return Err(Error::Plot {
            message: "a surface needs a grid of at least 2 × 2 values".to_string(),
        });
    }
    render_svg(SIZE, |root| draw_surface(root, chart))
}

fn draw_surface<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    chart: &SurfaceChart,
) -> std::result::Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    root.fill(&WHITE)?;
    let (nx, ny) = (chart.xs.len(), chart.ys.len());
    let (z0, z1) = padded_range(chart.values.iter().copied());
    let (x0, x1) = (chart.xs[0], chart.xs[nx - 1]);
    let (y0, y1) = (chart.ys[0], chart.ys[ny - 1]);
    let mut ctx = ChartBuilder::on(root)
        .caption(&chart.title, ("sans-serif", 24))
        .margin(20)
        .build_cartesian_3d(x0..x1, z0..z1, y0..y1)?;
    ctx.with_projection(|mut p| {
        p.yaw = 0.6;
        p.pitch = 0.35;
        p.scale = 0.85;
        p.into_matrix()
    });
    ctx.configure_axes()
        .light_grid_style(RGBColor(225, 225, 225))
        .label_style(("sans-serif", 13))
        .max_light_lines(3)
        .draw()?;
    let value = |i: usize, j: usize| chart.values[j * nx + i];
    // Quads of the grid, coloured by height, drawn from the far corner (first x, first y) to the
    // near one so that nearer quads cover farther ones; quads touching an undefined value are
    // left out.
    let mut order: Vec<(usize, usize)> = (0..ny - 1)
        .flat_map(|j| (0..nx - 1).map(move |i| (i, j)))
        .collect();
    order.sort_by(|a, b| {
        let depth = |(i, j): (usize, usize)| i as f64 / nx as f64 + j as f64 / ny as f64;
        depth(*a).total_cmp(&depth(*b))
    });
    let mut quads = Vec::new();
    for (i, j) in order {
        {
            let c = [(i, j), (i + 1, j), (i + 1, j + 1), (i, j + 1)];
            if c.iter().all(|&(a, b)| value(a, b).is_finite()) {
                let mean = c.iter().map(|&(a, b)| value(a, b)).sum::<f64>() / 4.0;
                let t = ((mean - z0) / (z1 - z0)).clamp(0.0, 1.0);
                let color = HSLColor(0.66 - 0.66 * t, 0.7, 0.55);
                let pts: Vec<(f64, f64, f64)> = c
                    .iter()
                    .map(|&(a, b)| (chart.xs[a], value(a, b), chart.ys[b]))
                    .collect();
                quads.push(Polygon::new(pts, color.mix(0.9).filled()));
            }
        }
    }
    ctx.draw_series(quads)?;
    if let Some((path, label)) = &chart.path {
        ctx.draw_series(LineSeries::new(
            path.iter().map(|&(x, y, z)| (x, z, y)),
            BLACK.stroke_width(2),
        ))?
        .label(label)
        .legend(|(x, y)| PathElement::new([(x, y), (x + 24, y)], BLACK.stroke_width(2)));
    }
    for &(x, y, z, stable) in &chart.points {
        let style = if stable {
            RED.filled()
        } else {
            RED.stroke_width(2)
        };
        ctx.draw_series([Circle::new((x, z, y), 6, style)])?;
    }
    // Axis names, written beside the axes' ends.
    let font = ("sans-serif", 16).into_font();
    let (xm, ym) = (0.5 * (x0 + x1), 0.5 * (y0 + y1));
    ctx.draw_series([
        Text::new(
            chart.x_label.clone(),
            (xm, z0, y1 + 0.12 * (y1 - y0)),
            font.clone(),
        ),
        Text::new(
            chart.y_label.clone(),
            (x1 + 0.08 * (x1 - x0), z0, ym),
            font.clone(),
        ),
        Text::new(chart.z_label.clone(), (x0, z1 + 0.05 * (z1 - z0), y0), font),
    ])?;
    ctx.configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font(("sans-serif", 14))
        .draw()?;
    Ok(())
}

/// A map of categories over a grid (design maps): each cell coloured by its class.
#[derive(Debug, Clone, PartialEq)]
pub struct ClassMap {
    /// Title above the chart.
    pub title: String,
    /// x-axis label with unit.
    pub x_label: String,
    /// y-axis label with unit.
    pub y_label: String,
    /// Grid abscissae (ascending).
    pub xs: Vec<f64>,
    /// Grid ordinates (ascending).
    pub ys: Vec<f64>,
    /// Class index of each cell, x fastest (`j * xs.len() + i`).
    pub classes: Vec<usize>,
    /// Legend text and colour of each class index.
    pub legend: Vec<(String, RGBColor)>,
}

/// Render a class map; a grid finer than 200 cells along an axis is drawn at 200 (each drawn
/// block shows the class at its centre).
pub fn class_map_svg(map: &ClassMap) -> Result<String> {
    let (nx, ny) = (map.xs.len(), map.ys.len());
    if nx == 0 || ny == 0 || map.classes.len() != nx * ny {
        return Err(Error::Plot {
            message: "a class map needs one class per grid cell".to_string(),
        });
    }
    render_svg(SIZE, |root| draw_class_map(root, map))
}

fn draw_class_map<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    map: &ClassMap,
) -> std::result::Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    root.fill(&WHITE)?;
    let (nx, ny) = (map.xs.len(), map.ys.len());
    let half = |v: &[f64]| {
        if v.len() > 1 {
            0.5 * (v[v.len() - 1] - v[0]) / (v.len() - 1) as f64
        } else {
            0.5
        }
    };
    let (hx, hy) = (half(&map.xs), half(&map.ys));
    let (x0, x1) = (map.xs[0] - hx, map.xs[nx - 1] + hx);
    let (y0, y1) = (map.ys[0] - hy, map.ys[ny - 1] + hy);
    let mut ctx = ChartBuilder::on(root)
        .caption(&map.title, ("sans-serif", 24))
        .margin(16)
        .x_label_area_size(50)
        .y_label_area_size(70)
        .build_cartesian_2d(x0..x1, y0..y1)?;
    ctx.configure_mesh()
        .disable_mesh()
        .x_desc(&map.x_label)
        .y_desc(&map.y_label)
        .axis_desc_style(("sans-serif", 18))
        .label_style(("sans-serif", 15))
        .draw()?;
    let (bx, by) = (nx.min(200), ny.min(200));
    let (wx, wy) = ((x1 - x0) / bx as f64, (y1 - y0) / by as f64);
    let mut rects = Vec::with_capacity(bx * by);
    for b in 0..by {
        for a in 0..bx {
            let i = ((a as f64 + 0.5) * nx as f64 / bx as f64) as usize;
            let j = ((b as f64 + 0.5) * ny as f64 / by as f64) as usize;
            let class = map.classes[j.min(ny - 1) * nx + i.min(nx - 1)];
            let color = map.legend.get(class).map_or(BLACK, |l| l.1);
            let (xa, ya) = (x0 + a as f64 * wx, y0 + b as f64 * wy);
            rects.push(Rectangle::new(
                [(xa, ya), (xa + wx, ya + wy)],
                color.filled(),
            ));
        }
    }
    ctx.draw_series(rects)?;
    for (k, (label, color)) in map.legend.iter().enumerate() {
        let color = *color;
        if map.classes.contains(&k) {
            ctx.draw_series([Rectangle::new([(x0, y0), (x0, y0)], color.filled())])?
                .label(label)
                .legend(move |(x, y)| {
                    Rectangle::new([(x, y - 6), (x + 16, y + 6)], color.filled())
                });
        }
    }
    ctx.configure_series_labels()
        .background_style(WHITE)
        .border_style(BLACK)
        .label_font(("sans-serif", 15))
        .position(SeriesLabelPosition::UpperRight)
        .draw()?;
    Ok(())
}
