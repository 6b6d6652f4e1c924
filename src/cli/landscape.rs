//! `stablegrasp landscape`: the potential energy over (Y, θ1), Figs. 4-6.

use std::path::PathBuf;

use clap::Args;
use stablegrasp::analyses::landscape::{Landscape, LandscapeOptions, try_landscape};
use stablegrasp::numerics::range::GridRange;
use stablegrasp::output::figures::{landscape_contour, landscape_surface};
use stablegrasp::output::plot::{contour_chart_svg, surface_chart_svg, write_file};

use super::DesignArgs;

/// V over a grid of object positions and proximal angles, with the limit's excluded region,
/// the minimum-energy path and the equilibria.
#[derive(Args, Debug)]
pub struct LandscapeArgs {
    #[command(flatten)]
    design: DesignArgs,
    /// Object positions FROM:TO:N [mm].
    #[arg(long = "y", value_name = "FROM:TO:N", default_value = "105:150:201")]
    y: String,
    /// Proximal angles FROM:TO:N [rad].
    #[arg(
        long = "theta1",
        value_name = "FROM:TO:N",
        default_value = "1.2:1.6:201"
    )]
    theta1: String,
    /// Draw the contour plot (labelled isolines) to this SVG file.
    #[arg(long, value_name = "FILE.svg")]
    plot: Option<PathBuf>,
    /// Draw the 3-D surface to this SVG file.
    #[arg(long, value_name = "FILE.svg")]
    surface: Option<PathBuf>,
    /// Print the grid as CSV (y, theta1, energy, beyond_limit).
    #[arg(long)]
    csv: bool,
}

/// Run the command.
pub fn run(args: &LandscapeArgs) -> anyhow::Result<()> {
    let design = args.design.load()?;
    let y = GridRange::parse("--y", &args.y, 201)?;
    let t = GridRange::parse("--theta1", &args.theta1, 201)?;
    let opts = LandscapeOptions {
        y_from: y.from,
        y_to: y.to,
        y_points: y.points,
        theta1_from: t.from,
        theta1_to: t.to,
        theta1_points: t.points,
    };
    opts.validate()?;
    let bar = super::progress_bar(t.points as u64, "energy grid rows");
    let l = try_landscape(&design, &opts, &|n| bar.inc(n as u64))?;
    bar.finish_and_clear();
    if let Some(path) = &args.plot {
        let svg = contour_chart_svg(&landscape_contour("Potential energy V(Yobj, θ1)", &l))?;
        write_file(path, &svg)?;
    }
    if let Some(path) = &args.surface {
        let svg = surface_chart_svg(&landscape_surface(
            "Potential energy V(Yobj, θ1)",
            &l,
            &design,
        ))?;
        write_file(path, &svg)?;
    }
    if args.csv {
        write_csv(&l)?;
    } else {
        print_summary(&l);
    }
    Ok(())
}

fn write_csv(l: &Landscape) -> anyhow::Result<()> {
    let mut w = csv::Writer::from_writer(std::io::stdout());
    w.write_record(["y", "theta1", "energy", "beyond_limit"])?;
    let (ys, ts) = (l.options.ys(), l.options.theta1s());
    let cell = |v: f64| {
        if v.is_finite() {
            format!("{v}")
        } else {
            String::new()
        }
    };
    for (j, t) in ts.iter().enumerate() {
        for (i, y) in ys.iter().enumerate() {
            let k = l.index(i, j);
            w.write_record([
                format!("{y}"),
                format!("{t}"),
                cell(l.energy[k]),
                cell(l.beyond_limit[k]),
            ])?;
        }
    }
    w.flush()?;
    Ok(())
}

fn print_summary(l: &Landscape) {
    let o = &l.options;
    let finite: Vec<f64> = l.energy.iter().copied().filter(|v| v.is_finite()).collect();
    let (lo, hi) = finite
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    println!(
        "grid: Y {}..{} mm × θ1 {}..{} rad, {} × {} points",
        o.y_from, o.y_to, o.theta1_from, o.theta1_to, o.y_points, o.theta1_points
    );
    println!(
        "V: {lo:.2} .. {hi:.2} N·mm over {} points in contact (of {})",
        finite.len(),
        l.energy.len()
    );
    let excluded = l.beyond_limit.iter().filter(|v| **v > 0.0).count();
    if !l.bound.is_empty() {
        println!("the mechanical limit excludes {excluded} grid points (θ2 > θ2ML)");
    }
    for e in &l.equilibria {
        let kind = if e.stable() { "stable" } else { "unstable" };
        println!(
            "equilibrium ({}, {kind}) at Y = {:.2} mm, θ1 = {:.4} rad",
            e.state.name(),
            e.y,
            e.theta1
        );
    }
}
