//! `stablegrasp sweep`: every equilibrium along one parameter for several objects and designs
//! (Fig. 10).

use clap::Args;
use stablegrasp::analyses::sweep::{SweepRow, sweep};
use stablegrasp::numerics::range::{parse_list, parse_sweep};
use stablegrasp::output::figures::{axis_label, sweep_chart};
use stablegrasp::output::plot::{line_chart_svg, write_file};
use stablegrasp::output::report::EquilibriumJson;

use super::{DesignArgs, OutputArgs, VariantArgs};

/// Sweep one parameter (e.g. Rph) for each object and design series, reporting every
/// equilibrium and the stable grasp's position.
#[derive(Args, Debug)]
pub struct SweepArgs {
    #[command(flatten)]
    design: DesignArgs,
    #[command(flatten)]
    variants: VariantArgs,
    /// The swept parameter: NAME=FROM:TO:N, e.g. Rph=80:250:50.
    #[arg(long, value_name = "NAME=FROM:TO:N")]
    over: String,
    /// Object radii [mm]: a list 20,40,55 or a range 20:55:8.
    #[arg(long, default_value = "20,40,55")]
    objects: String,
    #[command(flatten)]
    output: OutputArgs,
}

/// The JSON object of a sweep.
pub fn to_json(over: stablegrasp::Param, rows: &[SweepRow]) -> serde_json::Value {
    let rows: Vec<serde_json::Value> = rows
        .iter()
        .map(|r| {
            let eqs: Option<Vec<EquilibriumJson>> = r
                .equilibria
                .as_ref()
                .map(|e| e.iter().map(EquilibriumJson::from).collect());
            let mut m = serde_json::Map::new();
            m.insert("series".into(), r.series.clone().into());
            m.insert("Robj".into(), r.robj.into());
            m.insert(over.symbol().into(), r.over.into());
            m.insert("valid_design".into(), r.equilibria.is_some().into());
            m.insert("grasp_y".into(), r.grasp_y().into());
            m.insert(
                "equilibria".into(),
                serde_json::to_value(eqs.unwrap_or_default()).unwrap_or_default(),
            );
            serde_json::Value::Object(m)
        })
        .collect();
    serde_json::json!({ "over": over.symbol(), "rows": rows })
}

/// Run the command.
pub fn run(args: &SweepArgs) -> anyhow::Result<()> {
    let variants = args.variants.expand(&args.design)?;
    let (over, range) = parse_sweep("--over", &args.over, 50)?;
    let objects = parse_list("--objects", &args.objects, 8)?;
    let rows = sweep(&variants, over, &range, &objects);
    if let Some(path) = &args.output.plot {
        let title = format!("Stable equilibrium position against {}", over.symbol());
        write_file(
            path,
            &line_chart_svg(&sweep_chart(&title, &axis_label(over), &rows))?,
        )?;
    }
    if args.output.json {
        println!("{}", serde_json::to_string_pretty(&to_json(over, &rows))?);
    } else {
        let mut w = csv::WriterBuilder::new()
            .delimiter(if args.output.csv { b',' } else { b'\t' })
            .from_writer(std::io::stdout());
        w.write_record([
            "series",
            "Robj",
            over.symbol(),
            "grasp_y",
            "equilibria",
            "valid_design",
        ])?;
        for r in &rows {
            w.write_record([
                r.series.clone(),
                r.robj.to_string(),
                r.over.to_string(),
                r.grasp_y().map_or("-".to_string(), |y| format!("{y:.2}")),
                r.equilibria.as_ref().map_or(0, Vec::len).to_string(),
                r.equilibria.is_some().to_string(),
            ])?;
        }
        w.flush()?;
    }
    Ok(())
}
