//! Figures as SVG, drawn with plotters: line charts (pull-out force curves, Figs. 7-9, and
//! design limits, Figs. 10-12), contour plots of the energy (Figs. 5, 6) with isolines from the
//! `contour` crate, and 3-D surfaces (Fig. 4). Every figure has a title, axes with units, tick
//! labels and a legend.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::error::{Error, Result};

pub(crate) mod layer;
use layer::{Dash, Entry, Frame, Layer, Swatch};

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
    /// A dashed line with a ring at every sample: stays visible where it coincides with a solid
    /// series (Fig. 10's r2/r1 = 0.47 beside 0.30).
    DashedRings,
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

/// Font sizes of a title's first line and of its further lines (px).
const TITLE_FONT: f64 = 22.0;
const SUBTITLE_FONT: f64 = 15.0;

/// What the frame of a 2-D chart shows.
struct Axes<'a> {
    title: &'a str,
    x_label: &'a str,
    y_label: &'a str,
    x: (f64, f64),
    y: (f64, f64),
    grid: bool,
}

/// Height (px) of the band at the top that holds the title's lines.
fn title_height(title: &str) -> u32 {
    let lines = title.lines().count().max(1) as u32;
    44 + 20 * (lines - 1)
}

/// Draw the frame with plotters on a canvas of `size` px whose top `chart_height` px hold the
/// chart (the rest is left for a legend below it); return the SVG and the plotting area.
fn render_frame(size: (u32, u32), chart_height: u32, axes: &Axes) -> Result<(String, Frame)> {
    let mut frame = None;
    let svg = render_svg(size, |root| {
        root.fill(&WHITE)?;
        let (chart, _) = root.split_vertically(chart_height);
        let (_, area) = chart.split_vertically(title_height(axes.title));
        let (x0, x1) = axes.x;
        let (y0, y1) = axes.y;
        let mut ctx = ChartBuilder::on(&area)
            .margin(16)
            .margin_top(4)
            .x_label_area_size(50)
            .y_label_area_size(70)
            .build_cartesian_2d(x0..x1, y0..y1)?;
        let mut mesh = ctx.configure_mesh();
        if axes.grid {
            mesh.light_line_style(RGBColor(238, 238, 238))
                .bold_line_style(RGBColor(215, 215, 215));
        } else {
            mesh.disable_mesh();
        }
        let (fx, fy) = (tick_format(axes.x), tick_format(axes.y));
        mesh.x_desc(axes.x_label)
            .y_desc(axes.y_label)
            .x_label_formatter(&fx)
            .y_label_formatter(&fy)
            .axis_desc_style(("sans-serif", 18))
            .label_style(("sans-serif", 15))
            .draw()?;
        let (left, bottom) = ctx.backend_coord(&(x0, y0));
        let (right, top) = ctx.backend_coord(&(x1, y1));
        frame = Some(Frame {
            left: f64::from(left),
            right: f64::from(right),
            top: f64::from(top),
            bottom: f64::from(bottom),
            x: axes.x,
            y: axes.y,
        });
        Ok(())
    })?;
    let frame = frame.ok_or_else(|| plot_error("the chart's frame was not drawn"))?;
    Ok((svg, frame))
}

/// Tick labels for an axis spanning `range`: as many decimals as a tenth of the span needs,
/// and no "-0".
fn tick_format(range: (f64, f64)) -> impl Fn(&f64) -> String {
    let tenth = (range.1 - range.0).abs() / 10.0;
    let decimals = if tenth > 0.0 && tenth.is_finite() {
        (-tenth.log10()).ceil().max(0.0) as usize
    } else {
        1
    };
    move |v: &f64| {
        let text = format!("{v:.decimals$}");
        if text
            .trim_start_matches('-')
            .chars()
            .all(|c| c == '0' || c == '.')
        {
            text.trim_start_matches('-').to_string()
        } else {
            text
        }
    }
}

/// A chart: plotters' frame, then the title, the data layer clipped to the plotting area and
/// the legend in the emptiest corner (or below the chart when every corner covers data).
fn compose(axes: &Axes, entries: &[Entry], data: impl Fn(&Frame) -> Layer) -> Result<String> {
    let (svg, frame) = render_frame(SIZE, SIZE.1, axes)?;
    let mut layer = data(&frame);
    layer.occupied.retain(|p| frame.contains(*p));
    let size = layer::legend_size(entries);
    let (svg, width, legend_at) = if entries.is_empty() {
        (svg, SIZE.0, None)
    } else if let Some(at) = layer::emptiest_corner(&frame, size, &layer.occupied) {
        (svg, SIZE.0, Some(at))
    } else {
        let extra = size.1.ceil() as u32 + 12;
        let (svg, _) = render_frame((SIZE.0, SIZE.1 + extra), SIZE.1, axes)?;
        let x = (frame.left + 0.5 * (frame.right - frame.left - size.0)).max(8.0);
        (svg, SIZE.0, Some((x, f64::from(SIZE.1) + 2.0)))
    };
    let mut top = Layer::default();
    for (k, line) in axes.title.lines().enumerate() {
        let (font, y) = if k == 0 {
            (TITLE_FONT, 20.0)
        } else {
            (SUBTITLE_FONT, 24.0 + 20.0 * k as f64)
        };
        top.text((0.5 * f64::from(width), y), line, font, BLACK, "middle");
    }
    Ok(finish_svg(svg, &frame, &top, &layer, entries, legend_at))
}

/// Complete plotters' SVG of a frame: `top` (titles) over it, then `data` clipped to the
/// plotting area (in a group of class `data`), then the legend at `legend_at`.
pub(crate) fn finish_svg(
    svg: String,
    frame: &Frame,
    top: &Layer,
    data: &Layer,
    entries: &[Entry],
    legend_at: Option<(f64, f64)>,
) -> String {
    let mut out = match svg.rfind("</svg>") {
        Some(end) => svg[..end].to_string(),
        None => svg,
    };
    out.push_str(&top.svg);
    let _ = std::fmt::Write::write_fmt(
        &mut out,
        format_args!(
            "<defs><clipPath id=\"plot-area\"><rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\"/></clipPath></defs>\n<g class=\"data\" clip-path=\"url(#plot-area)\">\n{}</g>\n",
            frame.left,
            frame.top,
            frame.right - frame.left,
            frame.bottom - frame.top,
            data.svg
        ),
    );
    if let Some(at) = legend_at {
        let mut legend = Layer::default();
        layer::draw_legend(&mut legend, entries, at);
        out.push_str(&legend.svg);
    }
    out.push_str("</svg>\n");
    out
}

/// Render a line chart to an SVG document.
pub fn line_chart_svg(chart: &LineChart) -> Result<String> {
    let (x, y) = line_ranges(chart);
    let axes = Axes {
        title: &chart.title,
        x_label: &chart.x_label,
        y_label: &chart.y_label,
        x,
        y,
        grid: true,
    };
    let mut entries: Vec<Entry> = chart
        .series
        .iter()
        .filter(|s| !s.pieces.is_empty())
        .map(series_entry)
        .collect();
    if let Some(note) = &chart.marker_note {
        entries.push(Entry {
            label: note.clone(),
            swatch: Swatch::Markers(BLACK),
        });
    }
    compose(&axes, &entries, |frame| {
        let mut layer = Layer::default();
        if chart.zero_line {
            let line = [frame.px((x.0, 0.0)), frame.px((x.1, 0.0))];
            layer.polyline_px(&line, BLACK, 1.0, Dash::Solid, false);
        }
        for s in &chart.series {
            draw_series(&mut layer, frame, s);
        }
        draw_markers(&mut layer, frame, &chart.markers, 5.0);
        layer
    })
}

/// The ranges a line chart shows: the abscissae of every piece, the ordinates of the solid
/// pieces and markers only (dashed pieces are outside the model and must not set the scale;
/// they are clipped), with y = 0 when the zero line is drawn.
fn line_ranges(chart: &LineChart) -> ((f64, f64), (f64, f64)) {
    let solid = || chart.series.iter().flat_map(|s| s.pieces.iter()).flatten();
    let any_solid = solid().next().is_some();
    let x = padded_range(
        all_points(chart)
            .map(|p| p.0)
            .chain(chart.markers.iter().map(|m| m.x)),
    );
    let ys: Vec<f64> = if any_solid {
        solid().map(|p| p.1).collect()
    } else {
        all_points(chart).map(|p| p.1).collect()
    };
    let ys = ys.into_iter().chain(chart.markers.iter().map(|m| m.y));
    let y = if chart.zero_line {
        padded_range(ys.chain([0.0]))
    } else {
        padded_range(ys)
    };
    (x, y)
}

fn series_entry(s: &Series) -> Entry {
    Entry {
        label: s.label.clone(),
        swatch: Swatch::Line {
            color: PALETTE[s.color % PALETTE.len()],
            width: 2.0,
            dash: if s.stroke == Stroke::Solid {
                Dash::Solid
            } else {
                Dash::Dashed
            },
            ring: s.stroke == Stroke::DashedRings,
        },
    }
}

/// Draw one series: its pieces 2 px wide, solid or dashed (a piece of one point as a dot, so a
/// series defined at isolated points stays visible; with rings at every sample for
/// [`Stroke::DashedRings`]), then its extra dashed pieces thin.
fn draw_series(layer: &mut Layer, frame: &Frame, s: &Series) {
    let color = PALETTE[s.color % PALETTE.len()];
    let dash = if s.stroke == Stroke::Solid {
        Dash::Solid
    } else {
        Dash::Dashed
    };
    for piece in &s.pieces {
        let px: Vec<(f64, f64)> = piece.iter().map(|p| frame.px(*p)).collect();
        if px.len() == 1 {
            layer.circle_px(px[0], 3.0, color, true);
        }
        layer.polyline_px(&px, color, 2.0, dash, true);
        if s.stroke == Stroke::DashedRings {
            for p in &px {
                layer.circle_px(*p, 3.5, color, false);
            }
        }
    }
    for piece in &s.dashed_pieces {
        let px: Vec<(f64, f64)> = piece.iter().map(|p| frame.px(*p)).collect();
        layer.polyline_px(&px, color, 1.2, Dash::Fine, true);
    }
}

/// Draw markers of radius `radius` px: filled = stable, open = unstable.
fn draw_markers(layer: &mut Layer, frame: &Frame, markers: &[Marker], radius: f64) {
    for m in markers {
        let color = PALETTE[m.color % PALETTE.len()];
        layer.circle_px(frame.px((m.x, m.y)), radius, color, m.filled);
    }
}

fn all_points(chart: &LineChart) -> impl Iterator<Item = &(f64, f64)> {
    chart
        .series
        .iter()
        .flat_map(|s| s.pieces.iter().chain(&s.dashed_pieces))
        .flatten()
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
    let (nx, ny) = (chart.xs.len(), chart.ys.len());
    if nx < 2 || ny < 2 || chart.values.len() != nx * ny {
        return Err(Error::Plot {
            message: "a contour plot needs a grid of at least 2 × 2 values".to_string(),
        });
    }
    if let Some((field, _)) = &chart.shade
        && field.len() != nx * ny
    {
        return Err(Error::Plot {
            message: "the shaded field needs one value per grid point".to_string(),
        });
    }
    let map = GridMap::new(&chart.xs, &chart.ys);
    let isolines = map
        .builder()
        .lines(&chart.values, &chart.levels)
        .map_err(plot_error)?;
    let axes = Axes {
        title: &chart.title,
        x_label: &chart.x_label,
        y_label: &chart.y_label,
        x: (chart.xs[0], chart.xs[nx - 1]),
        y: (chart.ys[0], chart.ys[ny - 1]),
        grid: false,
    };
    let grey = RGBColor(200, 200, 200);
    let line_color = RGBColor(60, 60, 140);
    let mut entries = Vec::new();
    let shaded = chart
        .shade
        .as_ref()
        .filter(|(field, _)| field.iter().any(|v| *v >= 0.0));
    if let Some((_, label)) = shaded {
        entries.push(Entry {
            label: label.clone(),
            swatch: Swatch::Patch(grey),
        });
    }
    if !isolines.is_empty() {
        entries.push(Entry {
            label: "V [N·mm] isolines".to_string(),
            swatch: Swatch::Line {
                color: line_color,
                width: 1.0,
                dash: Dash::Solid,
                ring: false,
            },
        });
    }
    entries.extend(
        chart
            .overlays
            .iter()
            .filter(|s| !s.pieces.is_empty())
            .map(series_entry),
    );
    if let Some(note) = &chart.marker_note {
        entries.push(Entry {
            label: note.clone(),
            swatch: Swatch::Markers(BLACK),
        });
    }
    compose(&axes, &entries, |frame| {
        let mut layer = Layer::default();
        if let Some((field, _)) = shaded {
            layer.boxes(&shaded_cells(frame, &chart.xs, &chart.ys, field), grey, 0.6);
        }
        let mut labels = Vec::new();
        for line in &isolines {
            let mut longest: Vec<(f64, f64)> = Vec::new();
            for ls in line.geometry() {
                for piece in drawable_pieces(&map, &chart.values, &ls.0) {
                    let px: Vec<(f64, f64)> = piece.iter().map(|p| frame.px(*p)).collect();
                    layer.polyline_px(&px, line_color, 1.0, Dash::Solid, true);
                    if px.len() > longest.len() {
                        longest = px;
                    }
                }
            }
            if let Some(at) = label_position(frame, &longest) {
                labels.push((at, level_label(line.threshold(), &chart.levels)));
            }
        }
        for (at, text) in labels {
            layer.text(at, &text, 12.0, line_color, "middle");
        }
        for s in &chart.overlays {
            draw_series(&mut layer, frame, s);
        }
        draw_markers(&mut layer, frame, &chart.markers, 6.0);
        layer
    })
}

/// Where to write an isoline's level: the point of its longest piece nearest the piece's
/// middle that is at least 18 px inside the plotting area (none when the piece keeps to the
/// border).
fn label_position(frame: &Frame, piece: &[(f64, f64)]) -> Option<(f64, f64)> {
    let clear = |p: &(f64, f64)| {
        p.0 > frame.left + 18.0
            && p.0 < frame.right - 18.0
            && p.1 > frame.top + 12.0
            && p.1 < frame.bottom - 12.0
    };
    let mid = piece.len() / 2;
    piece
        .iter()
        .enumerate()
        .filter(|(_, p)| clear(p))
        .min_by_key(|(k, _)| k.abs_diff(mid))
        .map(|(_, p)| *p)
}

/// The grid cells whose field value is >= 0 as boxes in px: each grid point shades the cell
/// around it (half a spacing to each side), runs of neighbouring points in a row merged. Works
/// on any grid, however coarse, and wherever the region touches the border.
fn shaded_cells(frame: &Frame, xs: &[f64], ys: &[f64], field: &[f64]) -> Vec<layer::PxBox> {
    let nx = xs.len();
    let edge = |v: &[f64], i: usize, side: f64| -> f64 {
        let n = v.len();
        let step = (v[n - 1] - v[0]) / (n - 1) as f64;
        (v[i] + side * 0.5 * step).clamp(v[0], v[n - 1])
    };
    let mut boxes = Vec::new();
    for (j, _) in ys.iter().enumerate() {
        let mut i = 0;
        while i < nx {
            if !(field[j * nx + i] >= 0.0) {
                i += 1;
                continue;
            }
            let start = i;
            while i + 1 < nx && field[j * nx + i + 1] >= 0.0 {
                i += 1;
            }
            boxes.push((
                frame.px((edge(xs, start, -1.0), edge(ys, j, 1.0))),
                frame.px((edge(xs, i, 1.0), edge(ys, j, -1.0))),
            ));
            i += 1;
        }
    }
    boxes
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

/// The colour of height fraction `t` (0 = lowest, blue; 1 = highest, red).
fn height_colour(t: f64) -> HSLColor {
    HSLColor(0.66 - 0.66 * t.clamp(0.0, 1.0), 0.7, 0.55)
}

/// The surface's vertical range: from the lowest value to the 95th percentile of the finite
/// values, so the steep rise at the edge of contact (a few cells) does not squash the rest
/// or stand out as spikes; heights above it are drawn flat at its top.
fn surface_range(values: &[f64]) -> (f64, f64) {
    let mut v: Vec<f64> = values.iter().copied().filter(|x| x.is_finite()).collect();
    if v.is_empty() {
        return (0.0, 1.0);
    }
    v.sort_by(f64::total_cmp);
    let cap = v[((v.len() - 1) as f64 * 0.95).round() as usize];
    padded_range([v[0], cap].into_iter())
}

fn draw_surface<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    chart: &SurfaceChart,
) -> std::result::Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    root.fill(&WHITE)?;
    let (nx, ny) = (chart.xs.len(), chart.ys.len());
    let (z0, z1) = surface_range(&chart.values);
    let (x0, x1) = (chart.xs[0], chart.xs[nx - 1]);
    let (y0, y1) = (chart.ys[0], chart.ys[ny - 1]);
    let (top, body) = root.split_vertically(title_height(&chart.title));
    for (k, line) in chart.title.lines().enumerate() {
        let (font, y) = if k == 0 {
            (22, 8)
        } else {
            (15, 14 + 20 * k as i32)
        };
        let style = ("sans-serif", font).into_font().color(&BLACK).pos(
            plotters::style::text_anchor::Pos::new(
                plotters::style::text_anchor::HPos::Center,
                plotters::style::text_anchor::VPos::Top,
            ),
        );
        top.draw(&Text::new(line.to_string(), (SIZE.0 as i32 / 2, y), style))?;
    }
    let (plot, bar) = body.split_horizontally(SIZE.0 - 120);
    let mut ctx = ChartBuilder::on(&plot)
        .margin(20)
        .build_cartesian_3d(x0..x1, z0..z1, y0..y1)?;
    ctx.with_projection(|mut p| {
        p.yaw = 0.6;
        p.pitch = 0.35;
        p.scale = 0.8;
        p.into_matrix()
    });
    // The x and θ1 axes meet at the near corner: the x axis leaves its last label out there so
    // the two do not collide.
    let fmt_x = |v: &f64| {
        if *v > x1 - 1e-6 * (x1 - x0) {
            String::new()
        } else {
            format!("{v:.1}")
        }
    };
    let fmt = |v: &f64| format!("{v:.1}");
    let fmt2 = |v: &f64| format!("{v:.2}");
    ctx.configure_axes()
        .light_grid_style(RGBColor(225, 225, 225))
        .label_style(("sans-serif", 13))
        .max_light_lines(2)
        .x_labels(6)
        .y_labels(5)
        .z_labels(5)
        .x_formatter(&fmt_x)
        .y_formatter(&fmt)
        .z_formatter(&fmt2)
        .draw()?;
    let value = |i: usize, j: usize| chart.values[j * nx + i];
    // Quads of the grid, coloured by height, drawn from the far corner (first x, first y) to the
    // near one so that nearer quads cover farther ones; quads touching an undefined value are
    // left out, heights above the vertical range are drawn flat at its top.
    let mut order: Vec<(usize, usize)> = (0..ny - 1)
        .flat_map(|j| (0..nx - 1).map(move |i| (i, j)))
        .collect();
    order.sort_by(|a, b| {
        let depth = |(i, j): (usize, usize)| i as f64 / nx as f64 + j as f64 / ny as f64;
        depth(*a).total_cmp(&depth(*b))
    });
    let mut quads = Vec::new();
    for (i, j) in order {
        let c = [(i, j), (i + 1, j), (i + 1, j + 1), (i, j + 1)];
        if c.iter().all(|&(a, b)| value(a, b).is_finite()) {
            let height = |(a, b): (usize, usize)| value(a, b).min(z1);
            let mean = c.iter().map(|&q| height(q)).sum::<f64>() / 4.0;
            let color = height_colour((mean - z0) / (z1 - z0));
            let pts: Vec<(f64, f64, f64)> = c
                .iter()
                .map(|&(a, b)| (chart.xs[a], height((a, b)), chart.ys[b]))
                .collect();
            quads.push(Polygon::new(pts, color.mix(0.9).filled()));
        }
    }
    ctx.draw_series(quads)?;
    if let Some((path, label)) = &chart.path {
        ctx.draw_series(LineSeries::new(
            path.iter()
                .filter(|p| p.2 <= z1)
                .map(|&(x, y, z)| (x, z, y)),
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
    // Axis names, written beyond the tick labels at the axes' ends.
    let font = ("sans-serif", 16).into_font();
    let (xm, ym) = (0.5 * (x0 + x1), 0.5 * (y0 + y1));
    ctx.draw_series([
        Text::new(
            chart.x_label.clone(),
            (xm, z0, y1 + 0.42 * (y1 - y0)),
            font.clone(),
        ),
        Text::new(
            chart.y_label.clone(),
            (x1 + 0.22 * (x1 - x0), z0, ym),
            font.clone(),
        ),
        Text::new(chart.z_label.clone(), (x0, z1 + 0.08 * (z1 - z0), y0), font),
    ])?;
    ctx.configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font(("sans-serif", 14))
        .position(SeriesLabelPosition::UpperRight)
        .draw()?;
    colour_bar(&bar, (z0, z1), &chart.z_label)
}

/// A vertical colour bar of the heights `z` with five labelled ticks and the quantity's name.
fn colour_bar<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    (z0, z1): (f64, f64),
    label: &str,
) -> std::result::Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let (w, h) = area.dim_in_pixel();
    let (top, bottom) = (60, h as i32 - 80);
    let (left, right) = (14, 36);
    let steps = 100;
    for k in 0..steps {
        let t = k as f64 / steps as f64;
        let y_hi = bottom - ((k + 1) * (bottom - top)) / steps;
        let y_lo = bottom - (k * (bottom - top)) / steps;
        area.draw(&Rectangle::new(
            [(left, y_hi), (right, y_lo)],
            height_colour(t + 0.5 / steps as f64).filled(),
        ))?;
    }
    area.draw(&Rectangle::new(
        [(left, top), (right, bottom)],
        BLACK.stroke_width(1),
    ))?;
    for z in nice_levels(z0, z1, 5) {
        let y = bottom - (((z - z0) / (z1 - z0)) * f64::from(bottom - top)).round() as i32;
        area.draw(&PathElement::new([(right, y), (right + 5, y)], BLACK))?;
        area.draw(&Text::new(
            format!("{z}"),
            (right + 8, y - 7),
            ("sans-serif", 13).into_font(),
        ))?;
    }
    area.draw(&Text::new(
        label.to_string(),
        (left - 4, top - 28),
        ("sans-serif", 14).into_font(),
    ))?;
    let _ = w;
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
    let half = |v: &[f64]| {
        if v.len() > 1 {
            0.5 * (v[v.len() - 1] - v[0]) / (v.len() - 1) as f64
        } else {
            0.5
        }
    };
    let (hx, hy) = (half(&map.xs), half(&map.ys));
    let axes = Axes {
        title: &map.title,
        x_label: &map.x_label,
        y_label: &map.y_label,
        x: (map.xs[0] - hx, map.xs[nx - 1] + hx),
        y: (map.ys[0] - hy, map.ys[ny - 1] + hy),
        grid: false,
    };
    let entries: Vec<Entry> = map
        .legend
        .iter()
        .enumerate()
        .filter(|(k, _)| map.classes.contains(k))
        .map(|(_, (label, color))| Entry {
            label: label.clone(),
            swatch: Swatch::Patch(*color),
        })
        .collect();
    compose(&axes, &entries, |frame| {
        let mut layer = Layer::default();
        let (bx, by) = (nx.min(200), ny.min(200));
        let (x0, y0) = (axes.x.0, axes.y.0);
        let (wx, wy) = ((axes.x.1 - x0) / bx as f64, (axes.y.1 - y0) / by as f64);
        for (k, (_, color)) in map.legend.iter().enumerate() {
            let mut d = String::new();
            for b in 0..by {
                let j = (((b as f64 + 0.5) * ny as f64 / by as f64) as usize).min(ny - 1);
                for a in 0..bx {
                    let i = (((a as f64 + 0.5) * nx as f64 / bx as f64) as usize).min(nx - 1);
                    if map.classes[j * nx + i] == k {
                        let (xa, ya) = (x0 + a as f64 * wx, y0 + b as f64 * wy);
                        let (p, q) = (frame.px((xa, ya)), frame.px((xa + wx, ya + wy)));
                        let _ = std::fmt::Write::write_fmt(
                            &mut d,
                            format_args!(
                                "M{:.2} {:.2}H{:.2}V{:.2}H{:.2}Z",
                                p.0, p.1, q.0, q.1, p.0
                            ),
                        );
                        layer
                            .occupied
                            .push(frame.px((xa + 0.5 * wx, ya + 0.5 * wy)));
                    }
                }
            }
            if !d.is_empty() {
                layer.region(&d, *color, 1.0);
            }
        }
        layer
    })
}

/// One closed curve of a polar chart: a radius (e.g. a force, N) per direction.
#[derive(Debug, Clone, PartialEq)]
pub struct PolarCurve {
    /// Legend text.
    pub label: String,
    /// (direction α in rad from +x counter-clockwise, radius) by increasing α; drawn closed.
    pub points: Vec<(f64, f64)>,
    /// Index into [`PALETTE`].
    pub color: usize,
}

/// A polar chart: curves r(α) around the origin, with reference circles and spokes, at equal
/// scales on both axes, and one direction marked (e.g. the weakest).
#[derive(Debug, Clone, PartialEq)]
pub struct PolarChart {
    /// Title above the chart.
    pub title: String,
    /// The unit of the radius, for the axes and the circles' labels (e.g. "N").
    pub unit: String,
    /// What the radius is, for the axes (e.g. "holding force P").
    pub quantity: String,
    /// The curves.
    pub curves: Vec<PolarCurve>,
    /// A marked direction: (α in rad, radius, legend text), drawn as a dashed ray to a dot.
    pub mark: Option<(f64, f64, String)>,
    /// Text of the legend entry for the dot at the origin (the object), if drawn.
    pub origin_label: Option<String>,
}

/// Render a polar chart to an SVG document: the x axis is r cos α, the y axis r sin α, at the
/// same scale, with circles at round radii (labelled) and spokes every 30°.
pub fn polar_chart_svg(chart: &PolarChart) -> Result<String> {
    let rmax = chart
        .curves
        .iter()
        .flat_map(|c| c.points.iter().map(|p| p.1))
        .chain(chart.mark.iter().map(|m| m.1))
        .filter(|r| r.is_finite())
        .fold(0.0_f64, f64::max);
    let r = if rmax > 0.0 { 1.12 * rmax } else { 1.0 };
    let x_label = format!("{} cos α [{}]", chart.quantity, chart.unit);
    let y_label = format!("{} sin α [{}]", chart.quantity, chart.unit);
    // Equal scales: measure the plotting area, then widen the x range to its aspect ratio.
    let probe = Axes {
        title: &chart.title,
        x_label: &x_label,
        y_label: &y_label,
        x: (-r, r),
        y: (-r, r),
        grid: false,
    };
    let (_, frame) = render_frame(SIZE, SIZE.1, &probe)?;
    let aspect = (frame.right - frame.left) / (frame.bottom - frame.top);
    let axes = Axes {
        x: (-r * aspect, r * aspect),
        ..probe
    };
    let grey = RGBColor(200, 200, 200);
    let mut entries: Vec<Entry> = chart
        .curves
        .iter()
        .map(|c| Entry {
            label: c.label.clone(),
            swatch: Swatch::Line {
                color: PALETTE[c.color % PALETTE.len()],
                width: 2.0,
                dash: Dash::Solid,
                ring: false,
            },
        })
        .collect();
    if let Some((_, _, label)) = &chart.mark {
        entries.push(Entry {
            label: label.clone(),
            swatch: Swatch::Dot(PALETTE[1]),
        });
    }
    if let Some(label) = &chart.origin_label {
        entries.push(Entry {
            label: label.clone(),
            swatch: Swatch::Dot(RGBColor(90, 90, 90)),
        });
    }
    let unit = chart.unit.clone();
    compose(&axes, &entries, |frame| {
        let mut layer = Layer::default();
        let circle = |radius: f64| -> Vec<(f64, f64)> {
            (0..=180)
                .map(|k| {
                    let a = std::f64::consts::TAU * k as f64 / 180.0;
                    frame.px((radius * a.cos(), radius * a.sin()))
                })
                .collect()
        };
        let rings = nice_levels(0.0, rmax.max(f64::MIN_POSITIVE), 4);
        let fmt = tick_format((0.0, rmax.max(f64::MIN_POSITIVE)));
        for ring in rings.iter().filter(|v| **v > 0.0) {
            layer.polyline_px(&circle(*ring), grey, 1.0, Dash::Dashed, false);
            let a = 60f64.to_radians();
            let at = frame.px((ring * a.cos(), ring * a.sin()));
            layer.text(
                at,
                &format!("{} {unit}", fmt(ring)),
                13.0,
                RGBColor(110, 110, 110),
                "start",
            );
            // Keep the legend off the labels.
            for dx in [0.0, 20.0, 40.0] {
                layer
                    .occupied
                    .extend([(at.0 + dx, at.1 - 9.0), (at.0 + dx, at.1 + 9.0)]);
            }
        }
        for k in 0..12 {
            let a = std::f64::consts::TAU * k as f64 / 12.0;
            let line = [frame.px((0.0, 0.0)), frame.px((r * a.cos(), r * a.sin()))];
            layer.polyline_px(&line, RGBColor(228, 228, 228), 1.0, Dash::Solid, false);
        }
        for c in &chart.curves {
            let mut px: Vec<(f64, f64)> = c
                .points
                .iter()
                .filter(|p| p.1.is_finite())
                .map(|&(a, v)| frame.px((v * a.cos(), v * a.sin())))
                .collect();
            if let Some(first) = px.first().copied() {
                px.push(first);
            }
            let color = PALETTE[c.color % PALETTE.len()];
            layer.polyline_px(&px, color, 2.0, Dash::Solid, true);
            for p in &px {
                layer.circle_px(*p, 2.0, color, true);
            }
        }
        if let Some((a, v, _)) = &chart.mark {
            let tip = frame.px((v * a.cos(), v * a.sin()));
            layer.polyline_px(
                &[frame.px((0.0, 0.0)), tip],
                PALETTE[1],
                1.5,
                Dash::Dashed,
                true,
            );
            layer.circle_px(tip, 5.0, PALETTE[1], true);
        }
        if chart.origin_label.is_some() {
            layer.circle_px(frame.px((0.0, 0.0)), 4.0, RGBColor(90, 90, 90), true);
        }
        layer
    })
}
