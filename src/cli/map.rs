//! `stablegrasp map`: a design map over two parameters.

use clap::Args;
use plotters::style::RGBColor;
use stablegrasp::analyses::map::{Cell, CellClass, MapOptions, Metric, try_map_metric};
use stablegrasp::numerics::range::parse_sweep;
use stablegrasp::output::figures::{CLASS_COLORS, axis_label, map_chart};
use stablegrasp::output::plot::{ClassMap, class_map_svg};
use stablegrasp::output::reports::MapReport;
use stablegrasp::output::write::OutputSet;

use super::{DesignArgs, OutputArgs, SizeArgs, progress_bar};

/// Classify every design of a grid over two parameters (stable precision grasp, unstable only,
/// no valid equilibrium, no equilibrium, invalid), with the grasp's position, stiffness and
/// margins.
#[derive(Args, Debug)]
pub struct MapArgs {
    #[command(flatten)]
    design: DesignArgs,
    /// The x axis: NAME=FROM:TO:N, e.g. Rph=80:250:100.
    #[arg(long, value_name = "NAME=FROM:TO:N", allow_hyphen_values = true)]
    x: String,
    /// The y axis: NAME=FROM:TO:N, e.g. theta2_ml=-0.2:1.4:100.
    #[arg(long, value_name = "NAME=FROM:TO:N", allow_hyphen_values = true)]
    y: String,
    /// Colour the map by how good each stable grasp is: holding_force (the smaller of out and
    /// in, N), basin (its width, mm), barrier (the smaller of out and in, N·mm) or stiffness
    /// (N/mm); each cell then has a `metric`.
    #[arg(long, value_name = "NAME")]
    metric: Option<String>,
    /// `--csv`: every cell; `--json`: the counts and every cell; `--plot`: the map.
    #[command(flatten)]
    output: OutputArgs,
    #[command(flatten)]
    size: SizeArgs,
}

/// Run the command.
pub fn run(args: &MapArgs) -> anyhow::Result<()> {
    let raw = args.design.raw()?;
    let design = stablegrasp::Design::try_from(&raw)?;
    let opts = MapOptions {
        x: parse_sweep("--x", &args.x, 100)?,
        y: parse_sweep("--y", &args.y, 100)?,
    };
    super::not_fixed(&raw, opts.x.0, "--x")?;
    super::not_fixed(&raw, opts.y.0, "--y")?;
    args.size.check(
        "the map (--x × --y)",
        "cells",
        &[opts.x.1.points as u64, opts.y.1.points as u64],
    )?;
    let outer = if opts.x.0 == stablegrasp::Param::Theta2Ml {
        opts.y.1.points
    } else {
        opts.x.1.points
    };
    let metric = args
        .metric
        .as_deref()
        .map(|m| Metric::parse("--metric", m))
        .transpose()?;
    let bar = progress_bar(outer as u64, "map");
    let cells = try_map_metric(&design, &opts, metric, &|| bar.inc(1))?;
    bar.finish_and_clear();
    let report = MapReport {
        options: &opts,
        cells: &cells,
    };
    args.output.emit(OutputSet::new(), &report, || {
        if let Some(m) = metric {
            return class_map_svg(&metric_map(&opts, &cells, m));
        }
        class_map_svg(&map_chart(&opts, &cells))
    })
}

/// Bands of a metric map: stable cells in six equal bands between the metric's smallest and
/// largest value, light to dark.
const METRIC_COLORS: [RGBColor; 6] = [
    RGBColor(255, 237, 160),
    RGBColor(199, 233, 180),
    RGBColor(127, 205, 187),
    RGBColor(65, 182, 196),
    RGBColor(34, 94, 168),
    RGBColor(12, 44, 132),
];

/// The map coloured by `metric`: its value in bands over the stable cells, the other classes in
/// their usual colours.
fn metric_map(opts: &MapOptions, cells: &[Cell], metric: Metric) -> ClassMap {
    let values: Vec<f64> = cells
        .iter()
        .filter_map(|c| c.metric)
        .filter(|v| v.is_finite())
        .collect();
    let lo = values.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let bands = METRIC_COLORS.len();
    let width = if hi > lo {
        (hi - lo) / bands as f64
    } else {
        1.0
    };
    let band = |v: f64| (((v - lo) / width) as usize).min(bands - 1);
    let mut legend: Vec<(String, RGBColor)> = (0..bands)
        .map(|k| {
            let (a, b) = (lo + width * k as f64, lo + width * (k + 1) as f64);
            (
                format!(
                    "{} {a:.3}-{b:.3} {}",
                    metric.name().replace('_', " "),
                    metric.unit()
                ),
                METRIC_COLORS[k],
            )
        })
        .collect();
    legend.extend(
        CellClass::ALL
            .iter()
            .zip(CLASS_COLORS)
            .skip(1)
            .map(|(c, col)| (c.name().replace('_', " "), col)),
    );
    let other = |c: CellClass| bands + CellClass::ALL.iter().position(|k| *k == c).unwrap_or(1) - 1;
    ClassMap {
        title: format!(
            "Design map coloured by {} [{}]",
            metric.name().replace('_', " "),
            metric.unit()
        ),
        x_label: axis_label(opts.x.0),
        y_label: axis_label(opts.y.0),
        xs: opts.x.1.values(),
        ys: opts.y.1.values(),
        classes: cells
            .iter()
            .map(|c| match (c.class, c.metric) {
                (CellClass::Stable, Some(v)) if v.is_finite() => band(v),
                (CellClass::Stable, _) => other(CellClass::NoValid),
                (k, _) => other(k),
            })
            .collect(),
        legend,
    }
}
