//! `stablegrasp tolerance`: does the grasp survive a tolerance box p ± δ around the design
//! (corners and sampled interior), and what is the worst-case position and holding force, beside
//! the linear prediction from the exact sensitivities (issue 12, item 5).

use clap::Args;
use stablegrasp::analyses::tolerance::{
    GeneralTolerance, Tolerance, check, general_check, general_tolerance_box, point_count,
    tolerance_box,
};
use stablegrasp::general::{GeneralDesign, RawGeneral};
use stablegrasp::numerics::range::check_size;
use stablegrasp::output::general_sensitivity::GeneralToleranceReport;
use stablegrasp::output::reports::ToleranceReport;
use stablegrasp::output::write::OutputSet;
use stablegrasp::{Design, Origin, Param, Value};

use super::{DesignArgs, ObjectsArgs, OutputArgs, SizeArgs};

/// Points (corners + interior samples) a box may have unless `--max-cells` says otherwise: each
/// point solves the design and walks its grasp's branch both ways (about 4 ms).
pub const DEFAULT_MAX_POINTS: u64 = 10_000;

/// A tolerance box around the design: corners and sampled interior, worst cases, verdict.
#[derive(Args, Debug)]
pub struct ToleranceArgs {
    #[command(flatten)]
    design: DesignArgs,
    /// One toleranced parameter, NAME=DELTA (or NAME=±DELTA): the box spans NAME ± DELTA (in
    /// the parameter's unit; NAME any key --set accepts, for a general design any numeric path
    /// of its file such as phalanx.2.length). Repeatable.
    #[arg(
        long = "tol",
        value_name = "NAME=DELTA",
        required = true,
        allow_hyphen_values = true
    )]
    tols: Vec<String>,
    /// Interior points of the box, from a Halton sequence (deterministic), besides its corners.
    #[arg(long, value_name = "N", default_value_t = 64)]
    samples: usize,
    #[command(flatten)]
    objects: ObjectsArgs,
    #[command(flatten)]
    size: SizeArgs,
    #[command(flatten)]
    output: OutputArgs,
}

/// Run the command.
pub fn run(args: &ToleranceArgs) -> anyhow::Result<()> {
    if let Some(file) = super::general_file(&args.design) {
        return run_general(args, file);
    }
    let raw = args.design.raw()?;
    let tols = args
        .tols
        .iter()
        .map(|t| Tolerance::parse(t))
        .collect::<stablegrasp::Result<Vec<_>>>()?;
    let n = tols.len();
    if n > stablegrasp::analyses::tolerance::MAX_PARAMS {
        return Err(stablegrasp::Error::InvalidOption {
            option: "--tol".into(),
            value: args.tols.join(" "),
            reason: "names more parameters than the design has".into(),
        }
        .into());
    }
    check_size(
        "tolerance box",
        "points",
        &[point_count(n, args.samples)],
        args.size.cap(DEFAULT_MAX_POINTS),
    )?;
    // The design's own object unless --objects asks for several.
    let designs: Vec<Design> = if args.objects.objects.is_some() {
        args.objects
            .values(&raw, &args.size)?
            .into_iter()
            .map(|r| {
                let mut raw = raw.clone();
                let origin = Origin::flag(
                    "--objects",
                    args.objects.objects.as_deref().unwrap_or_default(),
                );
                raw.set(Param::Robj, Value::Number(r), origin);
                Design::try_from(&raw)
            })
            .collect::<stablegrasp::Result<_>>()?
    } else {
        vec![Design::try_from(&raw)?]
    };
    for d in &designs {
        check(d, &tols)?;
    }
    let results: Vec<_> = designs
        .iter()
        .map(|d| tolerance_box(d, &tols, args.samples))
        .collect();
    let report = ToleranceReport {
        tolerances: &tols,
        samples: args.samples,
        results: &results,
    };
    args.output.emit(OutputSet::new(), &report, || {
        Err(stablegrasp::Error::InvalidOption {
            option: "--plot".into(),
            value: "tolerance".into(),
            reason: "has no figure: use --json or --csv and plot the points".into(),
        })
    })
}

/// A design in the general form: `--tol PATH=DELTA` for any numeric path of the design file
/// (`phalanx.2.length=0.2`, `tendon.force=±0.5`), the same box, worst cases and linear
/// prediction.
fn run_general(args: &ToleranceArgs, file: &std::path::Path) -> anyhow::Result<()> {
    let raw = super::general_raw(file, &args.design)?;
    let base = GeneralDesign::try_from(&raw)?;
    let tols = args
        .tols
        .iter()
        .map(|t| GeneralTolerance::parse(&base, t))
        .collect::<stablegrasp::Result<Vec<_>>>()?;
    let n = tols.len();
    if n > stablegrasp::analyses::tolerance::MAX_PARAMS {
        return Err(stablegrasp::Error::InvalidOption {
            option: "--tol".into(),
            value: args.tols.join(" "),
            reason: format!(
                "names {n} values: a box takes at most {}",
                stablegrasp::analyses::tolerance::MAX_PARAMS
            ),
        }
        .into());
    }
    check_size(
        "tolerance box",
        "points",
        &[point_count(n, args.samples)],
        args.size.cap(DEFAULT_MAX_POINTS),
    )?;
    let objects = super::general_objects(&args.objects, &args.design, &raw, &args.size)?;
    let cases: Vec<(RawGeneral, GeneralDesign)> = objects
        .into_iter()
        .map(|(r, origin)| {
            let mut raw = raw.clone();
            raw.apply_setting("Robj", &format!("{r:e}"), origin)?;
            let d = GeneralDesign::try_from(&raw)?;
            Ok((raw, d))
        })
        .collect::<stablegrasp::Result<_>>()?;
    for (raw, d) in &cases {
        general_check(raw, d, &tols)?;
    }
    let results: Vec<_> = cases
        .iter()
        .map(|(raw, d)| general_tolerance_box(raw, d, &tols, args.samples))
        .collect();
    let report = GeneralToleranceReport {
        tolerances: &tols,
        samples: args.samples,
        results: &results,
    };
    args.output.emit(OutputSet::new(), &report, || {
        Err(stablegrasp::Error::InvalidOption {
            option: "--plot".into(),
            value: "tolerance".into(),
            reason: "has no figure: use --json or --csv and plot the points".into(),
        })
    })
}
