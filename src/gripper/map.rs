//! An SVG map of the Section II.A sweep's classes over two of its parameters, at one value of
//! the third: each design is a cell coloured by its class (infeasible, by reason, or the number
//! of negative Hessian eigenvalues), with real axes, units, tick labels, a legend and a title.

use std::path::Path;

use plotters::prelude::*;

use super::sweep::{Class, Infeasible, SweepParam, SweepResult};
use crate::error::{Error, Result};

/// Which slice of a sweep to draw.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MapSpec {
    /// The parameter along the horizontal axis.
    pub x: SweepParam,
    /// The parameter along the vertical axis.
    pub y: SweepParam,
    /// The value of the third parameter (the sweep's value nearest to it is drawn); `None`: the
    /// middle of its range.
    pub at: Option<f64>,
}

impl MapSpec {
    /// The map over `x` and `y`; fails when they are the same parameter.
    pub fn try_new(x: SweepParam, y: SweepParam, at: Option<f64>) -> Result<MapSpec> {
        if x == y {
            return Err(Error::InvalidOption {
                option: "--map-axes".to_string(),
                value: format!("{x},{y}"),
                reason: "the two axes must be different parameters".to_string(),
            });
        }
        if let Some(v) = at
            && !v.is_finite()
        {
            return Err(Error::InvalidOption {
                option: "--map-at".to_string(),
                value: v.to_string(),
                reason: "must be a finite number".to_string(),
            });
        }
        Ok(MapSpec { x, y, at })
    }

    /// The parameter held fixed.
    pub fn third(&self) -> SweepParam {
        SweepParam::ALL
            .into_iter()
            .find(|p| *p != self.x && *p != self.y)
            .unwrap_or(SweepParam::Ratio)
    }
}

const SIZE: (u32, u32) = (960, 640);

fn class_colour(c: Class) -> RGBColor {
    match c {
        Class::Infeasible(Infeasible::Unreachable) => RGBColor(150, 150, 150),
        Class::Infeasible(Infeasible::NoBalance) => RGBColor(185, 185, 185),
        Class::Infeasible(Infeasible::BeyondTip) => RGBColor(215, 215, 215),
        Class::Infeasible(Infeasible::ObjectInPalm) => RGBColor(240, 240, 240),
        Class::Negative(0) => RGBColor(26, 152, 80),
        Class::Negative(1) => RGBColor(253, 174, 97),
        Class::Negative(2) => RGBColor(215, 48, 39),
        Class::Negative(3) => RGBColor(123, 50, 148),
        Class::Negative(_) => RGBColor(64, 0, 75),
    }
}

fn class_label(c: Class) -> String {
    match c {
        Class::Infeasible(Infeasible::Unreachable) => "infeasible: |cos θ1| >= 1".to_string(),
        Class::Infeasible(Infeasible::NoBalance) => {
            "infeasible: no balance, r2/r1 >= 1".to_string()
        }
        Class::Infeasible(Infeasible::BeyondTip) => "infeasible: contact beyond tip".to_string(),
        Class::Infeasible(Infeasible::ObjectInPalm) => "infeasible: object in the palm".to_string(),
        Class::Negative(0) => "0 negative eigenvalues (stable)".to_string(),
        Class::Negative(1) => "1 negative eigenvalue".to_string(),
        Class::Negative(n) => format!("{n} negative eigenvalues"),
    }
}

fn all_classes() -> Vec<Class> {
    let mut v: Vec<Class> = Infeasible::ALL.into_iter().map(Class::Infeasible).collect();
    v.extend((0..=4).map(Class::Negative));
    v
}

/// The map as an SVG document.
pub fn class_map_svg(result: &SweepResult, spec: &MapSpec) -> Result<String> {
    let mut svg = String::new();
    draw(result, spec, &mut svg).map_err(|e| Error::WriteFile {
        path: "<svg>".into(),
        source: std::io::Error::other(e),
    })?;
    Ok(svg)
}

/// Write the map to an SVG file.
pub fn write_class_map(result: &SweepResult, spec: &MapSpec, path: &Path) -> Result<()> {
    let svg = class_map_svg(result, spec)?;
    std::fs::write(path, svg).map_err(|source| Error::WriteFile {
        path: path.to_path_buf(),
        source,
    })
}

fn draw(result: &SweepResult, spec: &MapSpec, out: &mut String) -> std::result::Result<(), String> {
    let s = &result.spec;
    let (rx, ry, rz) = (s.range(spec.x), s.range(spec.y), s.range(spec.third()));
    let zs = rz.values();
    let k = match spec.at {
        Some(v) => (0..zs.len())
            .min_by(|&a, &b| (zs[a] - v).abs().total_cmp(&(zs[b] - v).abs()))
            .unwrap_or(0),
        None => zs.len() / 2,
    };
    let z = zs[k];
    // Index of design (i along x, j along y) in the sweep's order (L0, L1, ratio).
    let index = |i: usize, j: usize| {
        let mut idx = [0usize; 3];
        for (p, v) in [(spec.x, i), (spec.y, j), (spec.third(), k)] {
            let slot = SweepParam::ALL.iter().position(|q| *q == p).unwrap_or(0);
            idx[slot] = v;
        }
        (idx[0] * s.l1.n + idx[1]) * s.ratio.n + idx[2]
    };
    let half = |r: &super::sweep::Range| 0.5 * (r.hi - r.lo) / (r.n - 1) as f64;
    let (hx, hy) = (half(rx), half(ry));
    let e = |err: &dyn std::fmt::Display| err.to_string();
    {
        let root = SVGBackend::with_string(out, SIZE).into_drawing_area();
        root.fill(&WHITE).map_err(|x| e(&x))?;
        let (plot, legend) = root.split_horizontally(SIZE.0 - 270);
        let third = match spec.third() {
            SweepParam::Ratio => format!("r2/r1 = {}", fmt_value(z)),
            p => format!("{p} = {} mm", fmt_value(z)),
        };
        let title =
            format!("Section II.A gripper: negative eigenvalues of the 4×4 Hessian at {third}");
        let mut chart = ChartBuilder::on(&plot)
            .caption(title, ("sans-serif", 17))
            .margin(12)
            .x_label_area_size(48)
            .y_label_area_size(64)
            .build_cartesian_2d((rx.lo - hx)..(rx.hi + hx), (ry.lo - hy)..(ry.hi + hy))
            .map_err(|x| e(&x))?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc(spec.x.label())
            .y_desc(spec.y.label())
            .x_labels(10)
            .y_labels(10)
            .x_label_formatter(&|v| fmt_value(*v))
            .y_label_formatter(&|v| fmt_value(*v))
            .label_style(("sans-serif", 13))
            .axis_desc_style(("sans-serif", 14))
            .draw()
            .map_err(|x| e(&x))?;
        let mut present = Vec::new();
        let mut cells = Vec::with_capacity(rx.n * ry.n);
        for i in 0..rx.n {
            for j in 0..ry.n {
                let d = &result.designs[index(i, j)];
                if !present.contains(&d.class) {
                    present.push(d.class);
                }
                let (x, y) = (rx.value(i), ry.value(j));
                cells.push(Rectangle::new(
                    [(x - hx, y - hy), (x + hx, y + hy)],
                    class_colour(d.class).filled(),
                ));
            }
        }
        chart.draw_series(cells).map_err(|x| e(&x))?;
        // The legend: every class present in the slice, with its count in the slice.
        let mut y = 60;
        legend
            .draw(&Text::new(
                "class (designs in this slice)",
                (10, 30),
                ("sans-serif", 14).into_font(),
            ))
            .map_err(|x| e(&x))?;
        for c in all_classes().into_iter().filter(|c| present.contains(c)) {
            let n = (0..rx.n)
                .flat_map(|i| (0..ry.n).map(move |j| (i, j)))
                .filter(|&(i, j)| result.designs[index(i, j)].class == c)
                .count();
            legend
                .draw(&Rectangle::new(
                    [(10, y - 8), (28, y + 8)],
                    ShapeStyle::from(&class_colour(c)).filled(),
                ))
                .map_err(|x| e(&x))?;
            legend
                .draw(&Rectangle::new(
                    [(10, y - 8), (28, y + 8)],
                    BLACK.stroke_width(1),
                ))
                .map_err(|x| e(&x))?;
            legend
                .draw(&Text::new(
                    format!("{} ({n})", class_label(c)),
                    (34, y - 6),
                    ("sans-serif", 11).into_font(),
                ))
                .map_err(|x| e(&x))?;
            y += 26;
        }
        let note = [
            "Straight phalanges, d = 0,".to_string(),
            "Fa r1 = 1000 N·mm, Robj = 20 mm,".to_string(),
            "L2 = 160 - L1; symmetric".to_string(),
            "equilibrium of Eqs. 3-5.".to_string(),
        ];
        for (i, line) in note.iter().enumerate() {
            legend
                .draw(&Text::new(
                    line.clone(),
                    (10, y + 20 + 16 * i as i32),
                    ("sans-serif", 11).into_font(),
                ))
                .map_err(|x| e(&x))?;
        }
        root.present().map_err(|x| e(&x))?;
    }
    Ok(())
}

fn fmt_value(v: f64) -> String {
    let s = format!("{v:.4}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    s.to_string()
}
