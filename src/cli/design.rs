//! `stablegrasp design`: the feasible design region for a range of objects and a recommended
//! design (Section IV.A).

use clap::{Args, ValueEnum};
use stablegrasp::analyses::limits::default_scan;
use stablegrasp::analyses::synthesis::{
    Space, feasible_points, holding_force_design, holding_warnings, try_synthesis,
};
use stablegrasp::numerics::range::{GridRange, parse_named, parse_sweep};
use stablegrasp::output::figures::{
    axis_label, figure_title, holding_synthesis_chart, synthesis_chart,
};
use stablegrasp::output::plot::line_chart_svg;
use stablegrasp::output::reports::{HoldingObjective, SynthesisReport, describe_objects};
use stablegrasp::output::write::OutputSet;
use stablegrasp::{Design, Param};

use super::{DesignArgs, ObjectsArgs, OutputArgs, SizeArgs, not_fixed, progress_bar};

/// Which pair of parameters to design.
#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum SpaceArg {
    /// Rph and θ2ML (curved phalanx with a mechanical limit).
    Limit,
    /// K and θ20 (curved phalanx with a torsion spring, no limit).
    Spring,
}

/// What to recommend within the feasible region.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ObjectiveArg {
    /// The middle of the common interval with the largest margin to every limit.
    Margin,
    /// The feasible grid point whose smallest holding force over the objects (min over the
    /// objects of min(out, in)) is largest.
    #[value(name = "holding_force")]
    HoldingForce,
}

/// The region of (Rph, θ2ML) or (K, θ20) in which every listed object has a stable precision
/// grasp, and the design with the largest margin to every limit.
#[derive(Args, Debug)]
pub struct DesignCmdArgs {
    #[command(flatten)]
    design: DesignArgs,
    #[command(flatten)]
    objects: ObjectsArgs,
    /// The design space.
    #[arg(long, value_enum, default_value = "limit")]
    space: SpaceArg,
    /// Abscissa values NAME=FROM:TO:N with NAME the space's abscissa (Rph in mm, or K in
    /// N·mm/rad); default Rph=80:250:35 or K=20:200:37. The bare FROM:TO:N is deprecated.
    /// Any other NAME scans that parameter instead (with --y, any pair).
    #[arg(long, value_name = "NAME=FROM:TO:N", allow_hyphen_values = true)]
    x: Option<String>,
    /// The ordinate and its scan NAME=FROM:TO:N (any parameter; default: the space's, θ2ML or
    /// θ20, over Table I's range).
    #[arg(
        long,
        value_name = "NAME=FROM:TO:N",
        allow_hyphen_values = true,
        conflicts_with = "range"
    )]
    y: Option<String>,
    /// The scan of the space's ordinate FROM:TO:N: widen it when the recommendation warns that
    /// it sits at the scan's end.
    #[arg(long, value_name = "FROM:TO:N", allow_hyphen_values = true)]
    range: Option<String>,
    /// What to recommend: `margin` (the middle of the interval with the largest margin to every
    /// limit) or `holding_force` (the grid point of the region whose smallest holding force over
    /// the objects is largest).
    #[arg(long, value_enum, default_value = "margin")]
    objective: ObjectiveArg,
    /// `--csv`: one row per interval of the region; `--plot`: the region.
    #[command(flatten)]
    output: OutputArgs,
    #[command(flatten)]
    size: SizeArgs,
}

/// Run the command.
pub fn run(args: &DesignCmdArgs) -> anyhow::Result<()> {
    if let Some(file) = super::general_file(&args.design) {
        return run_general(args, file);
    }
    let raw = args.design.raw()?;
    let design = Design::try_from(&raw)?;
    let preset = match args.space {
        SpaceArg::Limit => Space::Limit,
        SpaceArg::Spring => Space::Spring,
    };
    // --x NAME=... or --y NAME=... naming another parameter than the preset's make a pair.
    let named =
        |text: &Option<String>, flag: &str| -> stablegrasp::Result<Option<(Param, GridRange)>> {
            match text {
                Some(t) if t.contains('=') => parse_sweep(flag, t, 35).map(Some),
                _ => Ok(None),
            }
        };
    let (x_named, y_named) = (named(&args.x, "--x")?, named(&args.y, "--y")?);
    let (px0, py0) = preset.params();
    let space = match (x_named.map(|v| v.0), y_named.map(|v| v.0)) {
        (None, None) => preset,
        (x, y) if x.unwrap_or(px0) == px0 && y.unwrap_or(py0) == py0 => preset,
        (x, y) => Space::Pair {
            x: x.unwrap_or(px0),
            y: y.unwrap_or(py0),
        },
    };
    if matches!(space, Space::Pair { .. }) && matches!(preset, Space::Spring) {
        return Err(stablegrasp::Error::InvalidOption {
            option: "--space".into(),
            value: "spring".into(),
            reason: "scans K and θ20 without a limit; with --x/--y naming other parameters, leave it out (and give --set theta2_ml=none for no limit)".into(),
        }
        .into());
    }
    let (px, py) = space.params();
    not_fixed(&raw, px, "--x")?;
    not_fixed(&raw, py, "--y")?;
    if space == Space::Spring {
        not_fixed(&raw, Param::Theta2Ml, "--space spring")?;
    }
    let x = match (&args.x, space) {
        _ if let Some((_, range)) = x_named => range,
        (Some(x), _) => parse_named("--x", x, &[px.symbol()], 35)?,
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
    let objects = args.objects.values(&raw, &args.size)?;
    let scan = match (y_named, &args.range) {
        (Some((_, r)), _) => r,
        (None, Some(r)) => parse_named("--range", r, &[py.symbol()], 64)?,
        (None, None) => default_scan(py, &design),
    };
    args.size.check(
        "the design region (--x × objects × the scan of the ordinate)",
        "designs",
        &[x.points as u64, objects.len() as u64, scan.points as u64],
    )?;
    let bar = progress_bar((x.points * objects.len()) as u64, "design region");
    let s = try_synthesis(&design, space, &x, &scan, &objects, &|| bar.inc(1))?;
    bar.finish_and_clear();
    let holding = match args.objective {
        ObjectiveArg::Margin => None,
        ObjectiveArg::HoldingForce => {
            let points = feasible_points(&s, &scan).len();
            let bar = progress_bar(points as u64, "holding force");
            let r = holding_force_design(&design, space, &s, &scan, &objects, &|| bar.inc(1))?;
            bar.finish_and_clear();
            let warnings = r
                .as_ref()
                .map_or_else(Vec::new, |r| holding_warnings(space, r, &x, &scan));
            Some((r, warnings))
        }
    };
    let space_name = format!("{:?}", args.space).to_lowercase();
    let report = SynthesisReport {
        space: &space_name,
        x: px,
        y: py,
        objects: &objects,
        synthesis: &s,
        holding: holding.as_ref().map(|(r, w)| HoldingObjective {
            recommended: r.as_ref(),
            warnings: w,
        }),
    };
    args.output.emit(OutputSet::new(), &report, || {
        let what = format!(
            "Designs holding every object {}",
            describe_objects(&objects)
        );
        let title = figure_title(&what, &[&design], &[px, py, Param::Robj]);
        match &holding {
            Some((r, _)) => line_chart_svg(&holding_synthesis_chart(
                &title,
                &axis_label(px),
                &axis_label(py),
                &s,
                r.as_ref(),
            )),
            None => line_chart_svg(&synthesis_chart(
                &title,
                &axis_label(px),
                &axis_label(py),
                &s,
            )),
        }
    })
}

/// A general design: `--x PATH=FROM:TO:N` and `--y PATH=FROM:TO:N` name the pair of values of
/// its file to design.
fn run_general(args: &DesignCmdArgs, file: &std::path::Path) -> anyhow::Result<()> {
    use stablegrasp::general::report::GeneralSynthesisReport;
    use stablegrasp::general::scan::{
        GeneralLimitsOptions, GraspKind, general_feasible_points, general_holding_design,
        general_holding_warnings, general_synthesis, parse_general_range,
    };
    super::not_for_general(
        "--range",
        args.range.is_some(),
        ": give the ordinate as --y PATH=FROM:TO:N",
    )?;
    let raw = super::general_raw(file, &args.design)?;
    stablegrasp::general::GeneralDesign::try_from(&raw)?;
    let need = |flag: &str, v: &Option<String>| {
        v.clone().ok_or_else(|| stablegrasp::Error::InvalidOption {
            option: flag.into(),
            value: String::new(),
            reason: "is needed for a general design: PATH=FROM:TO:N, a value of its file".into(),
        })
    };
    let (xt, yt) = (need("--x", &args.x)?, need("--y", &args.y)?);
    let (px, xr) = parse_general_range(&raw, "--x", &xt, 20)?;
    let (py, yr) = parse_general_range(&raw, "--y", &yt, 32)?;
    super::general_not_fixed(&args.design, &px, "--x")?;
    super::general_not_fixed(&args.design, &py, "--y")?;
    if px == py {
        return Err(stablegrasp::Error::InvalidOption {
            option: "--y".into(),
            value: yt,
            reason: format!("scans `{}` as --x does", px.path()),
        }
        .into());
    }
    let objects = super::general_objects(&args.objects, &args.design, &raw, &args.size)?;
    let opts = GeneralLimitsOptions {
        param: (py, yr, stablegrasp::Origin::flag("--y", &yt)),
        over: (px, xr, stablegrasp::Origin::flag("--x", &xt)),
        objects,
        kind: GraspKind::Precision,
        tolerance: 1e-6,
    };
    args.size.check(
        "the design region (--x × objects × --y)",
        "designs",
        &[
            opts.over.1.points as u64,
            opts.objects.len() as u64,
            opts.param.1.points as u64,
        ],
    )?;
    let bar = progress_bar(
        (opts.over.1.points * opts.objects.len()) as u64,
        "design region",
    );
    let s = general_synthesis(&raw, &opts, &|| bar.inc(1))?;
    bar.finish_and_clear();
    let holding = match args.objective {
        ObjectiveArg::Margin => None,
        ObjectiveArg::HoldingForce => {
            let points = general_feasible_points(&opts, &s).len();
            let bar = progress_bar(points as u64, "holding force");
            let r = general_holding_design(&raw, &opts, &s, &|| bar.inc(1))?;
            bar.finish_and_clear();
            let warnings = r
                .as_ref()
                .map_or_else(Vec::new, |r| general_holding_warnings(&opts, r));
            Some((r, warnings))
        }
    };
    let report = GeneralSynthesisReport {
        options: &opts,
        synthesis: &s,
        holding: holding.as_ref().map(|(r, w)| (r.as_ref(), w.as_slice())),
    };
    args.output.emit(OutputSet::new(), &report, || {
        use stablegrasp::output::figures::{
            general_holding_synthesis_chart, general_synthesis_chart,
        };
        match &holding {
            Some((r, _)) => line_chart_svg(&general_holding_synthesis_chart(&opts, &s, r.as_ref())),
            None => line_chart_svg(&general_synthesis_chart(&opts, &s)),
        }
    })
}
