//! `stablegrasp limits`: bounds of one design parameter for a stable precision grasp as a
//! function of another, for several objects (Figs. 11, 12).

use clap::Args;
use stablegrasp::analyses::limits::{LimitsOptions, default_scan, interval_metrics, try_limits};
use stablegrasp::analyses::map::Metric;
use stablegrasp::numerics::range::{parse_named, parse_sweep};
use stablegrasp::output::figures::{axis_label, figure_title, limits_chart};
use stablegrasp::output::plot::line_chart_svg;
use stablegrasp::output::reports::LimitsReport;
use stablegrasp::output::write::OutputSet;
use stablegrasp::{Design, Param, RawDesign};

use super::{DesignArgs, ObjectsArgs, OutputArgs, SizeArgs, not_fixed, progress_bar};

/// For each value of --over and each object, the intervals of --param with a valid stable
/// equilibrium, each end refined to --tolerance, with the reason it ends.
#[derive(Args, Debug)]
pub struct LimitsArgs {
    #[command(flatten)]
    design: DesignArgs,
    /// The parameter whose bounds are sought (a design symbol, e.g. theta2_ml).
    #[arg(long)]
    param: String,
    /// The parameter swept along the abscissa: NAME=FROM:TO:N, e.g. Rph=80:250:100.
    #[arg(long, value_name = "NAME=FROM:TO:N", allow_hyphen_values = true)]
    over: String,
    #[command(flatten)]
    objects: ObjectsArgs,
    /// Range of --param scanned to bracket the ends, FROM:TO:N or NAME=FROM:TO:N with NAME the
    /// --param (default: Table I's range, 64 points).
    #[arg(long, value_name = "FROM:TO:N", allow_hyphen_values = true)]
    range: Option<String>,
    /// Grade each interval by how good its grasp is at the interval's midpoint: holding_force,
    /// basin, barrier or stiffness (as `map --metric`).
    #[arg(long, value_name = "NAME")]
    metric: Option<String>,
    /// Precision of each end, in --param's unit.
    #[arg(long, default_value_t = 1e-6, allow_negative_numbers = true)]
    tolerance: f64,
    #[command(flatten)]
    output: OutputArgs,
    #[command(flatten)]
    size: SizeArgs,
}

/// Parse the options into the library's.
pub fn options(args: &LimitsArgs, raw: &RawDesign) -> stablegrasp::Result<LimitsOptions> {
    let design = &Design::try_from(raw)?;
    let param: Param = args
        .param
        .parse()
        .map_err(|_| stablegrasp::Error::InvalidOption {
            option: "--param".into(),
            value: args.param.clone(),
            reason: format!("unknown parameter (known: {})", Param::known_keys()),
        })?;
    let (over, over_range) = parse_sweep("--over", &args.over, 50)?;
    not_fixed(raw, param, "--param")?;
    not_fixed(raw, over, "--over")?;
    let scan = match &args.range {
        Some(r) => parse_named("--range", r, &[param.symbol()], 64)?,
        None => default_scan(param, design),
    };
    Ok(LimitsOptions {
        param,
        scan,
        over,
        over_range,
        objects: args.objects.values(raw, &args.size)?,
        tolerance: args.tolerance,
    })
}

/// Run the command.
pub fn run(args: &LimitsArgs) -> anyhow::Result<()> {
    let raw = args.design.raw()?;
    let design = Design::try_from(&raw)?;
    let opts = options(args, &raw)?;
    args.size.check(
        "the limits scan (objects × --over × --range)",
        "designs",
        &[
            opts.objects.len() as u64,
            opts.over_range.points as u64,
            opts.scan.points as u64,
        ],
    )?;
    let bar = progress_bar(
        (opts.objects.len() * opts.over_range.points) as u64,
        "limits",
    );
    let rows = try_limits(&design, &opts, &|| bar.inc(1))?;
    bar.finish_and_clear();
    let metric = args
        .metric
        .as_deref()
        .map(|m| Metric::parse("--metric", m))
        .transpose()?;
    let values: Vec<Vec<Option<f64>>> = match metric {
        Some(m) => rows
            .iter()
            .map(|r| interval_metrics(&design, &opts, r, m))
            .collect(),
        None => Vec::new(),
    };
    let report = LimitsReport {
        options: &opts,
        rows: &rows,
        metric: metric.map(|m| (m.name(), values.as_slice())),
    };
    args.output.emit(OutputSet::new(), &report, || {
        let what = format!(
            "Bounds of {} for a stable precision grasp",
            opts.param.symbol()
        );
        let title = figure_title(&what, &[&design], &[opts.param, opts.over, Param::Robj]);
        let chart = limits_chart(
            &title,
            &axis_label(opts.param),
            &axis_label(opts.over),
            &rows,
        );
        line_chart_svg(&chart)
    })
}
