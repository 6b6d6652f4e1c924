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

/// Render a line chart to an SVG document.
pub fn line_chart_svg(chart: &LineChart) -> Result<String> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, SIZE).into_drawing_area();
        draw_line_chart(&root, chart).map_err(plot_error)?;
        root.present().map_err(plot_error)?;
    }
    Ok(svg)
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
        let color = PALETTE[s.color % PALETTE.len()];
        let style = color.stroke_width(2);
        let mut first = true;
        for piece in &s.pieces {
            let drawn = match s.stroke {
                Stroke::Solid => ctx.draw_series(LineSeries::new(piece.iter().copied(), style))?,
                Stroke::Dashed => {
                    ctx.draw_series(DashedLineSeries::new(piece.iter().copied(), 8, 5, style))?
                }
            };
            if first {
                drawn.label(&s.label).legend(move |(x, y)| {
                    PathElement::new([(x, y), (x + 24, y)], color.stroke_width(2))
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
    }
    for m in &chart.markers {
        let color = PALETTE[m.color % PALETTE.len()];
        let style = if m.filled {
            color.filled()
        } else {
            color.stroke_width(2)
        };
        ctx.draw_series([Circle::new((m.x, m.y), 5, style)])?;
    }
    if let Some(note) = &chart.marker_note {
        ctx.draw_series([Circle::new((x0, y0), 0, BLACK.filled())])?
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
