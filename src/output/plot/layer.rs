//! The data layer of a chart, written as SVG with sub-pixel coordinates: plotters draws the
//! frame (axes, ticks, grid) at whole pixels; the curves, markers, shaded regions, titles and
//! the legend are written here with two decimals, so curves are smooth. The legend goes into
//! the corner of the plotting area that covers the fewest data points, or below the chart
//! when every corner would cover some.

use std::fmt::Write as _;

use plotters::style::RGBColor;

/// The plotting area in SVG pixels and the data ranges it shows.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Frame {
    /// Left edge (x of the lowest abscissa), px.
    pub left: f64,
    /// Right edge, px.
    pub right: f64,
    /// Top edge (y of the highest ordinate), px.
    pub top: f64,
    /// Bottom edge, px.
    pub bottom: f64,
    /// The abscissae shown, data units.
    pub x: (f64, f64),
    /// The ordinates shown, data units.
    pub y: (f64, f64),
}

impl Frame {
    /// The SVG position of a data point.
    pub(crate) fn px(&self, (x, y): (f64, f64)) -> (f64, f64) {
        (
            self.left + (x - self.x.0) / (self.x.1 - self.x.0) * (self.right - self.left),
            self.bottom - (y - self.y.0) / (self.y.1 - self.y.0) * (self.bottom - self.top),
        )
    }

    /// Whether an SVG position lies inside the plotting area.
    pub(crate) fn contains(&self, (x, y): (f64, f64)) -> bool {
        x >= self.left && x <= self.right && y >= self.top && y <= self.bottom
    }
}

/// A box in px: its top-left and bottom-right corners.
pub(crate) type PxBox = ((f64, f64), (f64, f64));

/// `rgb(r,g,b)` of a colour.
pub(crate) fn rgb(c: RGBColor) -> String {
    format!("rgb({},{},{})", c.0, c.1, c.2)
}

fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// SVG elements with sub-pixel coordinates, and the pixel positions of the data they draw
/// (what a legend must not cover).
#[derive(Debug, Default)]
pub(crate) struct Layer {
    /// The SVG text.
    pub svg: String,
    /// Every drawn data point and points every few pixels along drawn lines, in px.
    pub occupied: Vec<(f64, f64)>,
}

/// How a line is dashed: solid, dashed, or finely dashed (thin parts outside the model).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Dash {
    Solid,
    Dashed,
    Fine,
}

impl Dash {
    fn attribute(self) -> &'static str {
        match self {
            Dash::Solid => "",
            Dash::Dashed => r#" stroke-dasharray="8 5""#,
            Dash::Fine => r#" stroke-dasharray="4 4""#,
        }
    }
}

/// Points every `spacing` px along a polyline (its vertices included).
fn along(points: &[(f64, f64)], spacing: f64) -> Vec<(f64, f64)> {
    let mut out = Vec::with_capacity(points.len());
    for w in points.windows(2) {
        let (a, b) = (w[0], w[1]);
        let n = ((b.0 - a.0).hypot(b.1 - a.1) / spacing).ceil().max(1.0) as usize;
        out.extend((0..n).map(|k| {
            let t = k as f64 / n as f64;
            (a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1))
        }));
    }
    out.extend(points.last().copied());
    out
}

fn points_attr(points: &[(f64, f64)]) -> String {
    let mut s = String::with_capacity(points.len() * 14);
    for (k, p) in points.iter().enumerate() {
        if k > 0 {
            s.push(' ');
        }
        let _ = write!(s, "{:.2},{:.2}", p.0, p.1);
    }
    s
}

impl Layer {
    /// A polyline through data points already in px; recorded as occupied when `data`.
    pub(crate) fn polyline_px(
        &mut self,
        points: &[(f64, f64)],
        color: RGBColor,
        width: f64,
        dash: Dash,
        data: bool,
    ) {
        if points.len() < 2 {
            return;
        }
        let _ = writeln!(
            self.svg,
            r#"<polyline fill="none" stroke="{}" stroke-width="{width}"{} stroke-linejoin="round" points="{}"/>"#,
            rgb(color),
            dash.attribute(),
            points_attr(points)
        );
        if data {
            self.occupied.extend(along(points, 4.0));
        }
    }

    /// A filled circle (or a ring) centred on a px position, recorded as occupied.
    pub(crate) fn circle_px(&mut self, c: (f64, f64), r: f64, color: RGBColor, filled: bool) {
        let paint = if filled {
            format!(r#"fill="{}""#, rgb(color))
        } else {
            format!(r#"fill="white" stroke="{}" stroke-width="2""#, rgb(color))
        };
        let _ = writeln!(
            self.svg,
            r#"<circle cx="{:.2}" cy="{:.2}" r="{r}" {paint}/>"#,
            c.0, c.1
        );
        for (dx, dy) in [(0.0, 0.0), (r, 0.0), (-r, 0.0), (0.0, r), (0.0, -r)] {
            self.occupied.push((c.0 + dx, c.1 + dy));
        }
    }

    /// A filled path (`d` in px), not recorded as occupied (a background region).
    pub(crate) fn region(&mut self, d: &str, color: RGBColor, opacity: f64) {
        let _ = writeln!(
            self.svg,
            r#"<path class="region" fill="{}" fill-opacity="{opacity}" stroke="none" d="{d}"/>"#,
            rgb(color)
        );
    }

    /// Filled boxes ((left, top), (right, bottom) in px) as polygons, not recorded as occupied
    /// (a background region).
    pub(crate) fn boxes(&mut self, boxes: &[PxBox], color: RGBColor, opacity: f64) {
        for &(a, b) in boxes {
            let _ = writeln!(
                self.svg,
                r#"<polygon class="region" fill="{}" fill-opacity="{opacity}" stroke="none" points="{}"/>"#,
                rgb(color),
                points_attr(&[a, (b.0, a.1), b, (a.0, b.1)])
            );
        }
    }

    /// A closed shape through px points, filled (with `opacity`) and outlined; occupied.
    pub(crate) fn shape_px(
        &mut self,
        points: &[(f64, f64)],
        fill: RGBColor,
        opacity: f64,
        stroke: Option<(RGBColor, f64)>,
    ) {
        let outline = stroke.map_or(String::from(r#"stroke="none""#), |(c, w)| {
            format!(
                r#"stroke="{}" stroke-width="{w}" stroke-linejoin="round""#,
                rgb(c)
            )
        });
        let _ = writeln!(
            self.svg,
            r#"<polygon fill="{}" fill-opacity="{opacity}" {outline} points="{}"/>"#,
            rgb(fill),
            points_attr(points)
        );
        self.occupied.extend(along(points, 4.0));
    }

    /// Text at a px position (`anchor`: start, middle or end), with a white halo so it stays
    /// readable over lines.
    pub(crate) fn text(
        &mut self,
        at: (f64, f64),
        text: &str,
        size: f64,
        color: RGBColor,
        anchor: &str,
    ) {
        let _ = writeln!(
            self.svg,
            r#"<text x="{:.2}" y="{:.2}" font-family="sans-serif" font-size="{size}" fill="{}" text-anchor="{anchor}" dominant-baseline="middle" stroke="white" stroke-width="3" stroke-linejoin="round" paint-order="stroke">{}</text>"#,
            at.0,
            at.1,
            rgb(color),
            escape(text)
        );
    }
}

/// The sample drawn beside a legend entry.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Swatch {
    /// A line of this colour, width and dash; with a ring on it when `ring`.
    Line {
        color: RGBColor,
        width: f64,
        dash: Dash,
        ring: bool,
    },
    /// A filled box.
    Patch(RGBColor),
    /// A marker: filled, and open beside it.
    Markers(RGBColor),
    /// One ring (an outline circle).
    Ring(RGBColor),
    /// One filled dot.
    Dot(RGBColor),
}

/// One legend line.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Entry {
    pub label: String,
    pub swatch: Swatch,
}

const FONT: f64 = 14.0;
const ROW: f64 = 20.0;
const INSET: f64 = 8.0;

/// The width of a text in em, estimated from sans-serif glyph widths (DejaVu Sans, rounded
/// up): narrow letters and punctuation 0.35, wide letters 0.9, capitals and digits 0.7, other
/// letters 0.6.
pub(crate) fn text_width_em(text: &str) -> f64 {
    text.chars()
        .map(|c| match c {
            'i' | 'l' | 'j' | 't' | 'f' | 'r' | '.' | ',' | ':' | ';' | '\'' | '|' | '!' | ' '
            | '(' | ')' | '[' | ']' | '-' | '/' => 0.35,
            'm' | 'w' | 'M' | 'W' | '●' | '○' => 0.9,
            c if c.is_ascii_uppercase() || c.is_ascii_digit() => 0.7,
            _ => 0.6,
        })
        .sum()
}

/// The legend's size in px (5 % wider than the estimated text, for fonts wider than
/// DejaVu Sans).
pub(crate) fn legend_size(entries: &[Entry]) -> (f64, f64) {
    let text = entries
        .iter()
        .map(|e| text_width_em(&e.label))
        .fold(0.0, f64::max);
    (
        10.0 + 30.0 + 8.0 + 1.05 * FONT * text + 10.0,
        ROW * entries.len() as f64 + 10.0,
    )
}

/// The top-left corner of the legend: in the plotting area's corner that covers the fewest
/// occupied points, `None` when each would cover at least one.
pub(crate) fn emptiest_corner(
    frame: &Frame,
    size: (f64, f64),
    occupied: &[(f64, f64)],
) -> Option<(f64, f64)> {
    let (w, h) = size;
    if w + 2.0 * INSET > frame.right - frame.left || h + 2.0 * INSET > frame.bottom - frame.top {
        return None;
    }
    let (l, r) = (frame.left + INSET, frame.right - INSET - w);
    let (t, b) = (frame.top + INSET, frame.bottom - INSET - h);
    // Upper right first: the usual place, chosen on a tie.
    let corners = [(r, t), (l, t), (r, b), (l, b)];
    let margin = 3.0;
    let covered = |&(x, y): &(f64, f64)| {
        occupied
            .iter()
            .filter(|p| {
                p.0 >= x - margin
                    && p.0 <= x + w + margin
                    && p.1 >= y - margin
                    && p.1 <= y + h + margin
            })
            .count()
    };
    let best = corners.iter().min_by_key(|c| covered(c))?;
    (covered(best) == 0).then_some(*best)
}

/// Draw the legend with its top-left corner at `at` (px).
pub(crate) fn draw_legend(layer: &mut Layer, entries: &[Entry], at: (f64, f64)) {
    let (w, h) = legend_size(entries);
    let _ = writeln!(
        layer.svg,
        r#"<g class="legend"><rect class="legend-box" x="{:.2}" y="{:.2}" width="{w:.2}" height="{h:.2}" fill="white" fill-opacity="0.9" stroke="black" stroke-width="1"/>"#,
        at.0, at.1
    );
    for (k, e) in entries.iter().enumerate() {
        let y = at.1 + 5.0 + ROW * (k as f64 + 0.5);
        let x = at.0 + 10.0;
        match e.swatch {
            Swatch::Line {
                color,
                width,
                dash,
                ring,
            } => {
                let _ = writeln!(
                    layer.svg,
                    r#"<line x1="{x:.2}" y1="{y:.2}" x2="{:.2}" y2="{y:.2}" stroke="{}" stroke-width="{width}"{}/>"#,
                    x + 30.0,
                    rgb(color),
                    dash.attribute()
                );
                if ring {
                    let _ = writeln!(
                        layer.svg,
                        r#"<circle cx="{:.2}" cy="{y:.2}" r="3.5" fill="white" stroke="{}" stroke-width="1.5"/>"#,
                        x + 15.0,
                        rgb(color)
                    );
                }
            }
            Swatch::Patch(color) => {
                let _ = writeln!(
                    layer.svg,
                    r#"<rect x="{x:.2}" y="{:.2}" width="30" height="10" fill="{}"/>"#,
                    y - 5.0,
                    rgb(color)
                );
            }
            Swatch::Markers(color) => {
                let _ = writeln!(
                    layer.svg,
                    r#"<circle cx="{:.2}" cy="{y:.2}" r="4.5" fill="{c}"/><circle cx="{:.2}" cy="{y:.2}" r="4.5" fill="white" stroke="{c}" stroke-width="2"/>"#,
                    x + 7.0,
                    x + 23.0,
                    c = rgb(color)
                );
            }
            Swatch::Ring(color) | Swatch::Dot(color) => {
                let paint = match e.swatch {
                    Swatch::Dot(_) => format!(r#"fill="{}""#, rgb(color)),
                    _ => format!(r#"fill="none" stroke="{}" stroke-width="2""#, rgb(color)),
                };
                let _ = writeln!(
                    layer.svg,
                    r#"<circle cx="{:.2}" cy="{y:.2}" r="5" {paint}/>"#,
                    x + 15.0
                );
            }
        }
        let _ = writeln!(
            layer.svg,
            r#"<text x="{:.2}" y="{y:.2}" font-family="sans-serif" font-size="{FONT}" dominant-baseline="middle">{}</text>"#,
            x + 38.0,
            escape(&e.label)
        );
    }
    layer.svg.push_str("</g>\n");
}

#[cfg(test)]
mod tests {
    use super::*;

    fn frame() -> Frame {
        Frame {
            left: 100.0,
            right: 900.0,
            top: 50.0,
            bottom: 550.0,
            x: (0.0, 1.0),
            y: (0.0, 1.0),
        }
    }

    fn near(a: Option<(f64, f64)>, b: (f64, f64)) -> bool {
        a.is_some_and(|a| (a.0 - b.0).abs() < 1e-9 && (a.1 - b.1).abs() < 1e-9)
    }

    #[test]
    fn the_legend_takes_the_first_empty_corner_in_order() {
        let f = frame();
        let size = (200.0, 100.0);
        // Nothing drawn: upper right.
        assert!(near(
            emptiest_corner(&f, size, &[]),
            (900.0 - INSET - 200.0, 50.0 + INSET)
        ));
        // A point in the upper right: upper left.
        let ur = [(850.0, 80.0)];
        assert!(near(
            emptiest_corner(&f, size, &ur),
            (100.0 + INSET, 50.0 + INSET)
        ));
        // Points in every corner: none, the legend goes below.
        let all = [(850.0, 80.0), (150.0, 80.0), (850.0, 520.0), (150.0, 520.0)];
        assert!(emptiest_corner(&f, size, &all).is_none());
        // Too big for the plotting area: below.
        assert!(emptiest_corner(&f, (900.0, 50.0), &[]).is_none());
    }

    #[test]
    fn points_along_a_line_are_at_most_the_spacing_apart() {
        let p = along(&[(0.0, 0.0), (10.0, 0.0), (10.0, 7.0)], 4.0);
        assert!(near(p.first().copied(), (0.0, 0.0)));
        assert!(near(p.last().copied(), (10.0, 7.0)));
        for w in p.windows(2) {
            assert!((w[1].0 - w[0].0).hypot(w[1].1 - w[0].1) <= 4.0 + 1e-12);
        }
    }
}
