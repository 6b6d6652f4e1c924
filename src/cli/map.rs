//! `stablegrasp map`: a design map over two parameters.

use std::collections::BTreeMap;
use std::path::PathBuf;

use clap::Args;
use plotters::style::RGBColor;
use stablegrasp::analyses::map::{CellClass, MapOptions, try_map};
use stablegrasp::numerics::range::parse_sweep;
use stablegrasp::output::figures::axis_label;
use stablegrasp::output::plot::{ClassMap, class_map_svg, write_file};

use super::{DesignArgs, progress_bar};

/// Classify every design of a grid over two parameters (stable precision grasp, unstable only,
/// no valid equilibrium, no equilibrium, invalid), with the grasp's position, stiffness and
/// margins.
#[derive(Args, Debug)]
pub struct MapArgs {
    #[command(flatten)]
    design: DesignArgs,
    /// The x axis: NAME=FROM:TO:N, e.g. Rph=80:250:100.
    #[arg(long, value_name = "NAME=FROM:TO:N")]
    x: String,
    /// The y axis: NAME=FROM:TO:N, e.g. theta2_ml=-0.2:1.4:100.
    #[arg(long, value_name = "NAME=FROM:TO:N")]
    y: String,
    /// Print every cell as CSV.
    #[arg(long)]
    csv: bool,
    /// Draw the map to this SVG file.
    #[arg(long, value_name = "FILE.svg")]
    plot: Option<PathBuf>,
}

/// The colours of the classes, in [`CellClass::ALL`] order.
pub const CLASS_COLORS: [RGBColor; 5] = [
    RGBColor(0, 150, 60),
    RGBColor(230, 140, 0),
    RGBColor(150, 60, 170),
    RGBColor(200, 200, 200),
    RGBColor(60, 60, 60),
];

fn opt(v: Option<f64>) -> String {
    v.map_or(String::new(), |v| v.to_string())
}

/// Run the command.
pub fn run(args: &MapArgs) -> anyhow::Result<()> {
    let design = args.design.load()?;
    let opts = MapOptions {
        x: parse_sweep("--x", &args.x, 100)?,
        y: parse_sweep("--y", &args.y, 100)?,
    };
    let outer = if opts.x.0 == stablegrasp::Param::Theta2Ml {
        opts.y.1.points
    } else {
        opts.x.1.points
    };
    let bar = progress_bar(outer as u64, "map");
    let cells = try_map(&design, &opts, &|| bar.inc(1))?;
    bar.finish_and_clear();
    if let Some(path) = &args.plot {
        let index = |c: CellClass| CellClass::ALL.iter().position(|k| *k == c).unwrap_or(0);
        let map = ClassMap {
            title: "Design map: precision grasp of the object".to_string(),
            x_label: axis_label(opts.x.0),
            y_label: axis_label(opts.y.0),
            xs: opts.x.1.values(),
            ys: opts.y.1.values(),
            classes: cells.iter().map(|c| index(c.class)).collect(),
            legend: CellClass::ALL
                .iter()
                .zip(CLASS_COLORS)
                .map(|(c, col)| (c.name().replace('_', " "), col))
                .collect(),
        };
        write_file(path, &class_map_svg(&map)?)?;
    }
    if args.csv {
        let mut w = csv::Writer::from_writer(std::io::stdout());
        w.write_record([
            opts.x.0.symbol(),
            opts.y.0.symbol(),
            "class",
            "grasp_y",
            "stiffness",
            "tip_margin",
            "limit_margin",
            "contact_force",
            "limit_clearance",
        ])?;
        for c in &cells {
            w.write_record([
                c.x.to_string(),
                c.y.to_string(),
                c.class.name().to_string(),
                opt(c.grasp_y),
                opt(c.stiffness),
                opt(c.tip_margin),
                opt(c.limit_margin),
                opt(c.contact_force),
                opt(c.limit_clearance),
            ])?;
        }
        w.flush()?;
    } else {
        let mut counts: BTreeMap<&str, usize> = BTreeMap::new();
        for c in &cells {
            *counts.entry(c.class.name()).or_default() += 1;
        }
        println!(
            "{} cells over {} × {}",
            cells.len(),
            opts.x.0.symbol(),
            opts.y.0.symbol()
        );
        for class in CellClass::ALL {
            println!(
                "{:>16}: {}",
                class.name(),
                counts.get(class.name()).copied().unwrap_or(0)
            );
        }
    }
    Ok(())
}
