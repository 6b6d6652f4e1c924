//! `stablegrasp equilibria`: every equilibrium of one design.

use clap::Args;
use stablegrasp::analyses::sensitivity::sensitivity;
use stablegrasp::general::design::GeneralDesign;
use stablegrasp::general::equilibria::beyond_closed_form;
use stablegrasp::general::report::general_report_with_quality;
use stablegrasp::general::sensitivity::sensitivity as general_sensitivity;
use stablegrasp::output::draw::finger_svg;
use stablegrasp::output::general_sensitivity::GeneralEquilibriaSensitivityReport;
use stablegrasp::output::reports::{
    EquilibriaReport, EquilibriaSensitivityReport, GeneralEquilibriaReport, ObjectsReport,
};
use stablegrasp::output::write::OutputSet;
use stablegrasp::{Design, Origin, Param, Value, find_equilibria};

use super::{DesignArgs, ObjectsArgs, OutputArgs, SizeArgs};

/// Every equilibrium of finger and object, with its stability and validity.
#[derive(Args, Debug)]
pub struct EquilibriaArgs {
    #[command(flatten)]
    design: DesignArgs,
    /// `--plot` draws the finger at the first stable precision grasp (else the first
    /// equilibrium), as `draw` does.
    #[command(flatten)]
    output: OutputArgs,
    /// Several objects at once, radii [mm]: a list 20,40,55 or a range 15:35[:N]; each gets its
    /// equilibria and verdict (the JSON is then `{"objects": [...]}`).
    #[arg(long, value_name = "LIST|FROM:TO[:N]", allow_hyphen_values = true)]
    objects: Option<String>,
    #[command(flatten)]
    size: SizeArgs,
    /// Add each stable grasp's exact sensitivities: dY/dp and d(holding force)/dp for every
    /// design parameter, or every numeric path of a general design (JSON field `sensitivity`;
    /// it walks each grasp's branch both ways).
    #[arg(long)]
    sensitivity: bool,
}

/// Run the command.
pub fn run(args: &EquilibriaArgs) -> anyhow::Result<()> {
    if args.sensitivity && args.objects.is_some() {
        return Err(stablegrasp::Error::InvalidOption {
            option: "--sensitivity".into(),
            value: "with --objects".into(),
            reason: "is for one design (set the object with --set Robj=...)".into(),
        }
        .into());
    }
    if let Some(path) = &args.design.design
        && is_general(path)
    {
        return run_general(args, path);
    }
    if args.objects.is_some() {
        return run_objects(args);
    }
    let design = args.design.load()?;
    let equilibria = find_equilibria(&design);
    let beyond = beyond_closed_form(&design);
    let report = EquilibriaReport {
        design: &design,
        equilibria: &equilibria,
        beyond: &beyond,
    };
    let sensitivities: Vec<_> = if args.sensitivity {
        equilibria
            .iter()
            .filter(|e| e.is_stable_grasp())
            .map(|e| (e.clone(), sensitivity(&design, e, true)))
            .collect()
    } else {
        Vec::new()
    };
    let with = EquilibriaSensitivityReport {
        equilibria: report,
        sensitivities: &sensitivities,
    };
    let report: &dyn stablegrasp::output::write::Report =
        if args.sensitivity { &with } else { &report };
    args.output.emit(OutputSet::new(), report, || {
        let pose = stablegrasp::output::draw::equilibrium_pose(&equilibria, None)?;
        finger_svg(&design, &pose)
    })
}

/// `--objects`: one case per object radius, an invalid design kept with its message.
fn run_objects(args: &EquilibriaArgs) -> anyhow::Result<()> {
    let raw = args.design.raw()?;
    let objects = ObjectsArgs {
        objects: args.objects.clone(),
    }
    .values(&raw, &args.size)?;
    let cases: Vec<_> = objects
        .iter()
        .map(|&r| {
            let mut raw = raw.clone();
            let origin = Origin::flag("--objects", args.objects.as_deref().unwrap_or_default());
            raw.set(Param::Robj, Value::Number(r), origin);
            let case = match Design::try_from(&raw) {
                Ok(d) => {
                    let eqs = find_equilibria(&d);
                    let beyond = beyond_closed_form(&d);
                    Ok((d, eqs, beyond))
                }
                // Only what this object's radius makes invalid is a case; any other error is
                // the design's own, and the command refuses it.
                Err(stablegrasp::Error::InvalidDesign {
                    param: Param::Robj,
                    value,
                    reason,
                    ..
                }) => Err(format!("Robj = {value} {reason}")),
                Err(e) => return Err(e),
            };
            Ok((r, case))
        })
        .collect::<stablegrasp::Result<_>>()?;
    let report = ObjectsReport { cases: &cases };
    args.output.emit(OutputSet::new(), &report, || {
        Err(stablegrasp::Error::InvalidOption {
            option: "--plot".into(),
            value: "with --objects".into(),
            reason: "draws one design: leave out --objects (set the object with --set Robj=...)"
                .into(),
        })
    })
}

/// Whether a design file is in the general form of docs/general-model.md (it lists its
/// phalanges as `[[phalanx]]` tables) rather than the paper's flat parameters.
pub(super) fn is_general(path: &std::path::Path) -> bool {
    std::fs::read_to_string(path).is_ok_and(|text| {
        text.lines()
            .any(|l| l.trim_start().starts_with("[[phalanx]]"))
    })
}

/// A general finger: every symmetric equilibrium in the JSON shape of issue 9, each stable
/// grasp with its quality (issue 12: `basin`, `holding_force`, `barrier`, `stiffness`).
fn run_general(args: &EquilibriaArgs, path: &std::path::Path) -> anyhow::Result<()> {
    if args.objects.is_some() {
        return Err(stablegrasp::Error::InvalidOption {
            option: "--objects".into(),
            value: args.objects.clone().unwrap_or_default(),
            reason: "is not yet supported for a general design: use --set Robj=...".into(),
        }
        .into());
    }
    let design = GeneralDesign::from_sources(path, &args.design.sets)?;
    let report = general_report_with_quality(&design);
    let sensitivities: Vec<_> = if args.sensitivity {
        stablegrasp::general::find_general_equilibria(&design)
            .into_iter()
            .filter(stablegrasp::general::quality::is_stable_grasp)
            .map(|e| {
                let s = general_sensitivity(&design, &e, true);
                (e, s)
            })
            .collect()
    } else {
        Vec::new()
    };
    let plain = GeneralEquilibriaReport { report: &report };
    let with = GeneralEquilibriaSensitivityReport {
        report: &report,
        sensitivities: &sensitivities,
    };
    let shown: &dyn stablegrasp::output::write::Report =
        if args.sensitivity { &with } else { &plain };
    args.output.emit(OutputSet::new(), shown, || {
        let eqs = stablegrasp::general::find_general_equilibria(&design);
        let index = super::draw::general_equilibrium_index(&eqs, None)?;
        let caption = stablegrasp::output::draw::general_caption(index, &eqs[index]);
        stablegrasp::output::draw::general_equilibrium_svg(&design, &eqs[index], &caption)
    })
}
