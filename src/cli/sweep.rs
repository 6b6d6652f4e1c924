//! `stablegrasp sweep`: every equilibrium along one parameter for several objects and designs
//! (Fig. 10).

use clap::Args;
use stablegrasp::analyses::sweep::sweep;
use stablegrasp::numerics::range::parse_sweep;
use stablegrasp::output::figures::{axis_label, figure_title, sweep_chart};
use stablegrasp::output::plot::line_chart_svg;
use stablegrasp::output::reports::SweepReport;
use stablegrasp::output::write::OutputSet;

use super::{DesignArgs, ObjectsArgs, OutputArgs, SizeArgs, VariantArgs, not_fixed};
use stablegrasp::Param;

/// Sweep one parameter (e.g. Rph) for each object and design series, reporting every
/// equilibrium and the stable grasp's position.
#[derive(Args, Debug)]
pub struct SweepArgs {
    #[command(flatten)]
    design: DesignArgs,
    #[command(flatten)]
    variants: VariantArgs,
    /// The swept parameter: NAME=FROM:TO:N, e.g. Rph=80:250:50.
    #[arg(long, value_name = "NAME=FROM:TO:N", allow_hyphen_values = true)]
    over: String,
    #[command(flatten)]
    objects: ObjectsArgs,
    /// The table is tab-separated; `--csv` comma-separated; `--json` adds every equilibrium.
    #[command(flatten)]
    output: OutputArgs,
    #[command(flatten)]
    size: SizeArgs,
}

/// Run the command.
pub fn run(args: &SweepArgs) -> anyhow::Result<()> {
    if let Some(file) = super::general_file(&args.design) {
        return run_general(args, file);
    }
    let variants = args.variants.expand(&args.design)?;
    let (over, range) = parse_sweep("--over", &args.over, 50)?;
    let raw = args.design.raw()?;
    not_fixed(&raw, over, "--over")?;
    if over == Param::Robj {
        return Err(stablegrasp::Error::InvalidOption {
            option: "--over".into(),
            value: args.over.clone(),
            reason: "the objects are given by --objects (a range such as --objects 15:35:11)"
                .into(),
        }
        .into());
    }
    let objects = args.objects.values(&raw, &args.size)?;
    args.size.check(
        "the sweep (series × objects × --over)",
        "designs",
        &[
            variants.len() as u64,
            objects.len() as u64,
            range.points as u64,
        ],
    )?;
    let bar = super::spinner("sweep");
    let rows = sweep(&variants, over, &range, &objects);
    bar.finish_and_clear();
    let report = SweepReport { over, rows: &rows };
    args.output.emit(OutputSet::new(), &report, || {
        let what = format!("Stable equilibrium position against {}", over.symbol());
        let designs: Vec<&stablegrasp::Design> = variants.iter().map(|v| &v.design).collect();
        let title = figure_title(&what, &designs, &[over, Param::Robj]);
        line_chart_svg(&sweep_chart(&title, &axis_label(over), &rows))
    })
}

/// A general design: `--over PATH=FROM:TO:N` with PATH a value of its file, and each
/// `--series`/`--vary` design a labelled line.
fn run_general(args: &SweepArgs, file: &std::path::Path) -> anyhow::Result<()> {
    use stablegrasp::general::report::GeneralSweepReport;
    use stablegrasp::general::scan::{general_sweep, general_variants, parse_general_range};
    let raw = super::general_raw(file, &args.design)?;
    stablegrasp::general::GeneralDesign::try_from(&raw)?;
    let over = parse_general_range(&raw, "--over", &args.over, 50)?;
    super::general_not_fixed(&args.design, &over.0, "--over")?;
    if over.0.path() == "Robj" {
        return Err(stablegrasp::Error::InvalidOption {
            option: "--over".into(),
            value: args.over.clone(),
            reason: "the objects are given by --objects (a range such as --objects 15:35:11)"
                .into(),
        }
        .into());
    }
    // The paths a series may not set: the swept one, those a --set fixes, and the objects.
    let mut reserved = vec![
        (
            over.0.path().to_string(),
            format!("--over {} sweeps", args.over),
        ),
        (
            "Robj".to_string(),
            "--objects gives (a list such as --objects 20,40)".to_string(),
        ),
    ];
    for set in &args.design.sets {
        if let Some((key, _)) = set.split_once('=') {
            reserved.push((key.trim().to_string(), format!("`--set {set}` fixes")));
        }
    }
    let variants = general_variants(
        &raw,
        &args.variants.series,
        args.variants.vary.as_deref(),
        &reserved,
    )?;
    let objects = super::general_objects(&args.objects, &args.design, &raw, &args.size)?;
    args.size.check(
        "the sweep (series × objects × --over)",
        "designs",
        &[
            variants.len() as u64,
            objects.len() as u64,
            over.1.points as u64,
        ],
    )?;
    let origin = stablegrasp::Origin::Flag {
        flag: "--over".into(),
        arg: args.over.clone(),
    };
    let total = variants.len() * objects.len() * over.1.points;
    let bar = super::progress_bar(total as u64, "sweep");
    let rows = general_sweep(&raw, &variants, &over, &origin, &objects, &|| bar.inc(1))?;
    bar.finish_and_clear();
    let report = GeneralSweepReport {
        over: &over.0,
        rows: &rows,
    };
    args.output.emit(OutputSet::new(), &report, || {
        line_chart_svg(&stablegrasp::output::figures::general_sweep_chart(
            &over.0, &rows,
        ))
    })
}
