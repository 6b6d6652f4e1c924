//! `stablegrasp landscape`: the potential energy over (Y, θ1), Figs. 4-6.

use std::path::PathBuf;

use clap::Args;
use stablegrasp::analyses::landscape::try_landscape;
use stablegrasp::numerics::range::{DEFAULT_MAX_LANDSCAPE_POINTS, check_size};
use stablegrasp::output::figures::{
    figure_title, landscape_contour, landscape_grid, landscape_surface,
};
use stablegrasp::output::plot::{contour_chart_svg, surface_chart_svg};
use stablegrasp::output::reports::LandscapeReport;
use stablegrasp::output::write::OutputSet;

use super::{DesignArgs, OutputArgs, SizeArgs, stage_svg};

/// V over a grid of object positions and proximal angles, with the limit's excluded region,
/// the minimum-energy path and the equilibria.
#[derive(Args, Debug)]
pub struct LandscapeArgs {
    #[command(flatten)]
    design: DesignArgs,
    /// Object positions [mm]: FROM:TO:N (or y=FROM:TO:N); default: spanning the design's
    /// equilibria with a margin, 201 points.
    #[arg(long = "y", value_name = "FROM:TO:N", allow_hyphen_values = true)]
    y: Option<String>,
    /// Proximal angles [rad]: FROM:TO:N (or theta1=FROM:TO:N); default: fitted like --y.
    #[arg(long = "theta1", value_name = "FROM:TO:N", allow_hyphen_values = true)]
    theta1: Option<String>,
    /// Draw the 3-D surface to this SVG file (`--plot` draws the contour plot).
    #[arg(long, value_name = "FILE.svg")]
    surface: Option<PathBuf>,
    /// `--csv`: the grid (y, theta1, energy, beyond_limit); `--json`: the grid as arrays and the
    /// equilibria; `--plot`: the contour plot with labelled isolines.
    #[command(flatten)]
    output: OutputArgs,
    #[command(flatten)]
    size: SizeArgs,
}

/// Run the command.
pub fn run(args: &LandscapeArgs) -> anyhow::Result<()> {
    let design = args.design.load()?;
    // Axes fitted to the design's equilibria where the user gives none.
    let opts = landscape_grid(&design, args.y.as_deref(), args.theta1.as_deref())?;
    // The library's ceiling first (its message gives it), then the cap that --max-cells raises.
    opts.validate()?;
    check_size(
        "the energy grid (Y × θ1)",
        "grid points",
        &[opts.y_points as u64, opts.theta1_points as u64],
        args.size.cap(DEFAULT_MAX_LANDSCAPE_POINTS),
    )?;
    let bar = super::progress_bar(opts.theta1_points as u64, "energy grid rows");
    let l = try_landscape(&design, &opts, &|n| bar.inc(n as u64))?;
    bar.finish_and_clear();
    let title = &figure_title("Potential energy V(Yobj, θ1)", &[&design], &[]);
    let set = OutputSet::new();
    if let Some(path) = &args.surface {
        stage_svg(&set, path, "--surface", || {
            surface_chart_svg(&landscape_surface(title, &l, &design))
        })?;
    }
    let report = LandscapeReport { landscape: &l };
    args.output.emit(set, &report, || {
        contour_chart_svg(&landscape_contour(title, &l))
    })
}
