//! `stablegrasp map`: a design map over two parameters.

use clap::Args;
use stablegrasp::analyses::map::{MapOptions, Metric, try_map_metric};
use stablegrasp::numerics::range::parse_sweep;
use stablegrasp::output::figures::{map_chart, metric_map_chart};
use stablegrasp::output::plot::class_map_svg;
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
    /// (N/mm); each cell then has a `metric`. For a general design, the grasp of the cell's
    /// class (precision, else power).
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
    if let Some(file) = super::general_file(&args.design) {
        return run_general(args, file);
    }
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
            return class_map_svg(&metric_map_chart(&opts, &cells, m));
        }
        class_map_svg(&map_chart(&opts, &cells))
    })
}

/// A general design: the axes are paths of its file (`--x phalanx.3.radius=80:200:25`).
fn run_general(args: &MapArgs, file: &std::path::Path) -> anyhow::Result<()> {
    use stablegrasp::general::report::GeneralMapReport;
    use stablegrasp::general::scan::{GeneralMapOptions, general_map_metric, parse_general_range};
    let metric = args
        .metric
        .as_deref()
        .map(|m| Metric::parse("--metric", m))
        .transpose()?;
    let raw = super::general_raw(file, &args.design)?;
    stablegrasp::general::GeneralDesign::try_from(&raw)?;
    let opts = GeneralMapOptions {
        x: parse_general_range(&raw, "--x", &args.x, 20)?,
        y: parse_general_range(&raw, "--y", &args.y, 20)?,
        origins: [
            stablegrasp::Origin::flag("--x", &args.x),
            stablegrasp::Origin::flag("--y", &args.y),
        ],
    };
    super::general_not_fixed(&args.design, &opts.x.0, "--x")?;
    super::general_not_fixed(&args.design, &opts.y.0, "--y")?;
    if opts.x.0 == opts.y.0 {
        return Err(stablegrasp::Error::InvalidOption {
            option: "--y".into(),
            value: args.y.clone(),
            reason: format!("scans `{}` as --x does", opts.x.0.path()),
        }
        .into());
    }
    args.size.check(
        "the map (--x × --y)",
        "cells",
        &[opts.x.1.points as u64, opts.y.1.points as u64],
    )?;
    let bar = progress_bar((opts.x.1.points * opts.y.1.points) as u64, "map");
    let cells = general_map_metric(&raw, &opts, metric, &|| bar.inc(1));
    bar.finish_and_clear();
    let report = GeneralMapReport {
        options: &opts,
        cells: &cells,
        metric,
    };
    args.output.emit(OutputSet::new(), &report, || {
        use stablegrasp::output::figures::{general_map_chart, general_metric_map_chart};
        match metric {
            Some(m) => class_map_svg(&general_metric_map_chart(&opts, &cells, m)),
            None => class_map_svg(&general_map_chart(&opts, &cells)),
        }
    })
}
