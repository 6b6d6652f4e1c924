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
    /// For a design in the general form: which stable grasps count, precision (only the distal
    /// phalanx touches), power or any.
    #[arg(long, value_name = "KIND")]
    grasp: Option<String>,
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
    if let Some(file) = super::general_file(&args.design) {
        return run_general(args, file);
    }
    if args.grasp.is_some() {
        return Err(stablegrasp::Error::InvalidOption {
            option: "--grasp".into(),
            value: args.grasp.clone().unwrap_or_default(),
            reason: "is for a design in the general form; the paper's finger is judged by its precision grasp".into(),
        }
        .into());
    }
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

/// A general design: `--param` and `--over` are paths of its file.
fn run_general(args: &LimitsArgs, file: &std::path::Path) -> anyhow::Result<()> {
    use stablegrasp::general::report::GeneralLimitsReport;
    use stablegrasp::general::scan::{
        GeneralLimitsOptions, GeneralParam, GraspKind, general_interval_metrics, general_limits,
        parse_general_range,
    };
    let metric = args
        .metric
        .as_deref()
        .map(|m| Metric::parse("--metric", m))
        .transpose()?;
    let raw = super::general_raw(file, &args.design)?;
    stablegrasp::general::GeneralDesign::try_from(&raw)?;
    let param = GeneralParam::parse(&raw, "--param", &args.param, &args.param)?;
    let (over, over_range) = parse_general_range(&raw, "--over", &args.over, 20)?;
    super::general_not_fixed(&args.design, &param, "--param")?;
    super::general_not_fixed(&args.design, &over, "--over")?;
    if param == over {
        return Err(stablegrasp::Error::InvalidOption {
            option: "--over".into(),
            value: args.over.clone(),
            reason: format!("scans `{}`, the --param", over.path()),
        }
        .into());
    }
    let Some(range) = &args.range else {
        return Err(stablegrasp::Error::InvalidOption {
            option: "--range".into(),
            value: String::new(),
            reason: format!(
                "is needed for a general design: the scan of {} as FROM:TO:N",
                param.path()
            ),
        }
        .into());
    };
    let scan = parse_named("--range", range, &[param.path()], 32)?;
    let kind = match &args.grasp {
        Some(k) => GraspKind::parse("--grasp", k)?,
        None => GraspKind::Precision,
    };
    let objects = super::general_objects(&args.objects, &args.design, &raw, &args.size)?;
    let opts = GeneralLimitsOptions {
        param: (param, scan, stablegrasp::Origin::flag("--range", range)),
        over: (
            over,
            over_range,
            stablegrasp::Origin::flag("--over", &args.over),
        ),
        objects,
        kind,
        tolerance: args.tolerance,
    };
    args.size.check(
        "the limits scan (objects × --over × --range)",
        "designs",
        &[
            opts.objects.len() as u64,
            opts.over.1.points as u64,
            opts.param.1.points as u64,
        ],
    )?;
    let bar = progress_bar((opts.objects.len() * opts.over.1.points) as u64, "limits");
    let rows = general_limits(&raw, &opts, &|| bar.inc(1))?;
    bar.finish_and_clear();
    let values: Vec<Vec<Option<f64>>> = match metric {
        Some(m) => {
            let bar = progress_bar(rows.len() as u64, m.name());
            let v = general_interval_metrics(&raw, &opts, &rows, m, &|| bar.inc(1))?;
            bar.finish_and_clear();
            v
        }
        None => Vec::new(),
    };
    let report = GeneralLimitsReport {
        options: &opts,
        rows: &rows,
        metric: metric.map(|m| (m.name(), values.as_slice())),
    };
    args.output.emit(OutputSet::new(), &report, || {
        use stablegrasp::output::figures::{
            general_limits_chart, general_limits_metric_chart, tile_svg,
        };
        let limits = line_chart_svg(&general_limits_chart(&opts, &rows))?;
        match metric {
            // The limits beside the metric at the intervals' midpoints, on the same abscissa.
            Some(m) => tile_svg(&[vec![
                limits,
                line_chart_svg(&general_limits_metric_chart(&opts, &rows, &values, m))?,
            ]]),
            None => Ok(limits),
        }
    })
}
