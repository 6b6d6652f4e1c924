//! `stablegrasp pullout`: the pull-out force curve of Section II.D (Figs. 7-9).

use clap::Args;
use stablegrasp::analyses::pullout::{Pullout, PulloutOptions, try_pullout};
use stablegrasp::general::design::GeneralDesign;
use stablegrasp::general::pullout::{GeneralPullout, general_pullout};
use stablegrasp::general::report::{
    GeneralPulloutReport, GeneralPulloutSeries, GeneralPulloutSeriesReport,
};
use stablegrasp::general::scan::{design_with, general_variants};
use stablegrasp::output::figures::{
    figure_title, general_pullout_chart, general_pullout_runs_chart, pullout_chart,
};
use stablegrasp::output::plot::line_chart_svg;
use stablegrasp::output::reports::{PulloutReport, PulloutSeries};
use stablegrasp::output::write::OutputSet;

use super::{DesignArgs, OutputArgs, SizeArgs, VariantArgs};

/// Move the object along Y and let the finger relax at each position; report the force, the
/// equilibria met and the snaps.
#[derive(Args, Debug)]
pub struct PulloutArgs {
    #[command(flatten)]
    design: DesignArgs,
    #[command(flatten)]
    variants: VariantArgs,
    /// Lowest object position [mm].
    #[arg(long, default_value_t = 40.0, allow_negative_numbers = true)]
    from: f64,
    /// Highest object position [mm].
    #[arg(long, default_value_t = 200.0, allow_negative_numbers = true)]
    to: f64,
    /// Distance between samples [mm].
    #[arg(
        long,
        value_name = "MM",
        default_value_t = 0.5,
        allow_negative_numbers = true
    )]
    step: f64,
    /// Push the object in (from --to down to --from) instead of pulling it out.
    #[arg(long)]
    reverse: bool,
    #[command(flatten)]
    output: OutputArgs,
    #[command(flatten)]
    size: SizeArgs,
}

/// Run the command.
pub fn run(args: &PulloutArgs) -> anyhow::Result<()> {
    let opts = PulloutOptions {
        from: args.from,
        to: args.to,
        step: args.step,
        reverse: args.reverse,
    };
    if let Some(path) = &args.design.design
        && super::equilibria::is_general(path)
    {
        return run_general(args, path, &opts);
    }
    let variants = args.variants.expand(&args.design)?;
    let samples = (opts.to - opts.from) / opts.step;
    if samples.is_finite() && samples > 0.0 {
        // The cap first, so that its message says how to raise it; then the library's checks.
        args.size.check(
            "the pull-out runs (series × samples)",
            "samples",
            &[variants.len() as u64, samples.floor() as u64 + 1],
        )?;
    }
    opts.validate()?;
    let bar = super::progress_bar(variants.len() as u64, "pull-out runs");
    let runs: Vec<Pullout> = variants
        .iter()
        .map(|v| {
            let run = try_pullout(&v.design, &opts);
            bar.inc(1);
            run
        })
        .collect::<stablegrasp::Result<_>>()?;
    bar.finish_and_clear();
    let report = PulloutReport {
        series: variants
            .iter()
            .zip(&runs)
            .map(|(v, run)| PulloutSeries {
                label: v.label.clone(),
                design: &v.design,
                run,
            })
            .collect(),
    };
    args.output.emit(OutputSet::new(), &report, || {
        let labelled: Vec<(String, &Pullout)> = variants
            .iter()
            .map(|v| v.label.clone())
            .zip(&runs)
            .collect();
        let what = if args.reverse {
            "Push-in force (reverse run)"
        } else {
            "Pull-out force"
        };
        let designs: Vec<&stablegrasp::Design> = variants.iter().map(|v| &v.design).collect();
        let title = figure_title(what, &designs, &[]);
        line_chart_svg(&pullout_chart(&title, &labelled))
    })
}

/// A general finger (docs/general-model.md): one run with the contact switching between
/// profiles, end corners and bounds; with `--vary`/`--series` one labelled run per variant
/// ([`general_variants`], as `sweep` makes them), each the run of the design with those values
/// set.
fn run_general(
    args: &PulloutArgs,
    path: &std::path::Path,
    opts: &PulloutOptions,
) -> anyhow::Result<()> {
    let samples = (opts.to - opts.from) / opts.step;
    let what = if opts.reverse {
        "Push-in force (reverse run)"
    } else {
        "Pull-out force"
    };
    let title = format!("{what}: {}", path.display());
    if args.variants.series.is_empty() && args.variants.vary.is_none() {
        let design = GeneralDesign::from_sources(path, &args.design.sets)?;
        if samples.is_finite() && samples > 0.0 {
            args.size
                .check("the pull-out run", "samples", &[samples.floor() as u64 + 1])?;
        }
        let run = general_pullout(&design, opts)?;
        let report = GeneralPulloutReport {
            design: &design,
            run: &run,
        };
        return args.output.emit(OutputSet::new(), &report, || {
            line_chart_svg(&general_pullout_chart(&title, &run))
        });
    }
    let raw = super::general_raw(path, &args.design)?;
    GeneralDesign::try_from(&raw)?;
    // A variant may not set what a --set fixes.
    let reserved: Vec<(String, String)> = args
        .design
        .sets
        .iter()
        .filter_map(|set| {
            set.split_once('=')
                .map(|(key, _)| (key.trim().to_string(), format!("`--set {set}` fixes")))
        })
        .collect();
    let variants = general_variants(
        &raw,
        &args.variants.series,
        args.variants.vary.as_deref(),
        &reserved,
    )?;
    if samples.is_finite() && samples > 0.0 {
        args.size.check(
            "the pull-out runs (series × samples)",
            "samples",
            &[variants.len() as u64, samples.floor() as u64 + 1],
        )?;
    }
    opts.validate()?;
    let designs: Vec<GeneralDesign> = variants
        .iter()
        .map(|v| {
            let values: Vec<_> = v.values.iter().map(|(p, x, o)| (p, *x, o)).collect();
            design_with(&raw, &values)
        })
        .collect::<stablegrasp::Result<_>>()?;
    let bar = super::progress_bar(variants.len() as u64, "pull-out runs");
    let runs: Vec<GeneralPullout> = designs
        .iter()
        .map(|d| {
            let run = general_pullout(d, opts);
            bar.inc(1);
            run
        })
        .collect::<stablegrasp::Result<_>>()?;
    bar.finish_and_clear();
    let report = GeneralPulloutSeriesReport {
        series: variants
            .iter()
            .zip(&designs)
            .zip(&runs)
            .map(|((v, design), run)| GeneralPulloutSeries {
                label: &v.label,
                design,
                run,
            })
            .collect(),
    };
    args.output.emit(OutputSet::new(), &report, || {
        let labelled: Vec<(String, &GeneralPullout)> = variants
            .iter()
            .map(|v| v.label.clone())
            .zip(&runs)
            .collect();
        line_chart_svg(&general_pullout_runs_chart(&title, &labelled))
    })
}
