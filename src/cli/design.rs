//! `stablegrasp design`: the feasible design region for a range of objects and a recommended
//! design (Section IV.A).

use std::fmt::Write as _;
use std::path::PathBuf;

use clap::{Args, ValueEnum};
use stablegrasp::analyses::limits::default_scan;
use stablegrasp::analyses::synthesis::{Space, Synthesis, try_synthesis};
use stablegrasp::numerics::range::{GridRange, parse_list};
use stablegrasp::output::figures::{axis_label, synthesis_chart};
use stablegrasp::output::plot::{line_chart_svg, write_file};

use super::{DesignArgs, progress_bar};

/// Which pair of parameters to design.
#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum SpaceArg {
    /// Rph and θ2ML (curved phalanx with a mechanical limit).
    Limit,
    /// K and θ20 (curved phalanx with a torsion spring, no limit).
    Spring,
}

/// The region of (Rph, θ2ML) or (K, θ20) in which every listed object has a stable precision
/// grasp, and the design with the largest margin to every limit.
#[derive(Args, Debug)]
pub struct DesignCmdArgs {
    #[command(flatten)]
    design: DesignArgs,
    /// Object radii [mm]: a range 20:55 (8 points; 20:55:N for N) or a list 20,40,55.
    #[arg(long, default_value = "20:55")]
    objects: String,
    /// The design space.
    #[arg(long, value_enum, default_value = "limit")]
    space: SpaceArg,
    /// Abscissa values FROM:TO:N (Rph in mm, or K in N·mm/rad); default 80:250:35 or 20:200:37.
    #[arg(long, value_name = "FROM:TO:N")]
    x: Option<String>,
    /// Print one JSON object.
    #[arg(long)]
    json: bool,
    /// Draw the region to this SVG file.
    #[arg(long, value_name = "FILE.svg")]
    plot: Option<PathBuf>,
}

/// Run the command.
pub fn run(args: &DesignCmdArgs) -> anyhow::Result<()> {
    let design = args.design.load()?;
    let space = match args.space {
        SpaceArg::Limit => Space::Limit,
        SpaceArg::Spring => Space::Spring,
    };
    let (px, py) = space.params();
    let x = match (&args.x, space) {
        (Some(x), _) => GridRange::parse("--x", x, 35)?,
        (None, Space::Limit) => GridRange {
            from: 80.0,
            to: 250.0,
            points: 35,
        },
        (None, Space::Spring) => GridRange {
            from: 20.0,
            to: 200.0,
            points: 37,
        },
        (None, Space::Pair { x, .. }) => default_scan(x, &design),
    };
    let objects = parse_list("--objects", &args.objects, 8)?;
    let bar = progress_bar((x.points * objects.len()) as u64, "design region");
    let s = try_synthesis(
        &design,
        space,
        &x,
        &default_scan(py, &design),
        &objects,
        &|| bar.inc(1),
    )?;
    bar.finish_and_clear();
    if let Some(path) = &args.plot {
        let title = format!("Designs holding every object {}", describe(&objects));
        write_file(
            path,
            &line_chart_svg(&synthesis_chart(
                &title,
                &axis_label(px),
                &axis_label(py),
                &s,
            ))?,
        )?;
    }
    if args.json {
        let v = serde_json::json!({
            "space": format!("{:?}", args.space).to_lowercase(),
            "x": px.symbol(),
            "y": py.symbol(),
            "objects": objects,
            "region": s.bands,
            "recommended": s.recommended,
            "warnings": s.warnings,
        });
        println!("{}", serde_json::to_string_pretty(&v)?);
    } else {
        print!("{}", table(px.symbol(), py.symbol(), &objects, &s));
    }
    Ok(())
}

fn describe(objects: &[f64]) -> String {
    let (lo, hi) = objects
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    format!("of radius {lo}-{hi} mm")
}

fn table(px: &str, py: &str, objects: &[f64], s: &Synthesis) -> String {
    let mut out = String::new();
    let _ = writeln!(out, "objects: {objects:?} mm");
    let _ = writeln!(out, "{px:>10}  {py} interval holding every object");
    for b in &s.bands {
        let iv: Vec<String> = b
            .intervals
            .iter()
            .map(|i| {
                format!(
                    "[{:.4} ({}), {:.4} ({})]",
                    i.lower,
                    i.lower_reason.name(),
                    i.upper,
                    i.upper_reason.name()
                )
            })
            .collect();
        let _ = writeln!(
            out,
            "{:>10.3}  {}",
            b.x,
            if iv.is_empty() {
                "none".to_string()
            } else {
                iv.join(" ")
            }
        );
    }
    match s.recommended {
        Some(r) => {
            let margin = match r.margin {
                Some(m) => format!("margin {m:.4} to the nearest limit"),
                None => "no limit within the scanned range".to_string(),
            };
            let _ = writeln!(
                out,
                "recommended: {px} = {:.3}, {py} = {:.4} ({margin})",
                r.x, r.y
            );
            for w in &s.warnings {
                let _ = writeln!(out, "warning: {w}");
            }
        }
        None => {
            let _ = writeln!(
                out,
                "no design in this region holds every object {} in a stable precision grasp",
                describe(objects)
            );
        }
    }
    out
}
