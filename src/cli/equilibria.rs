//! `stablegrasp equilibria`: every equilibrium of one design.

use clap::Args;
use stablegrasp::output::draw::finger_svg;
use stablegrasp::output::reports::{EquilibriaReport, ObjectsReport};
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
}

/// Run the command.
pub fn run(args: &EquilibriaArgs) -> anyhow::Result<()> {
    if args.objects.is_some() {
        return run_objects(args);
    }
    let design = args.design.load()?;
    let equilibria = find_equilibria(&design);
    let report = EquilibriaReport {
        design: &design,
        equilibria: &equilibria,
    };
    args.output.emit(OutputSet::new(), &report, || {
        let pose = super::draw::equilibrium_pose(&equilibria, None)?;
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
            let origin = Origin::Flag {
                flag: "--objects".into(),
                arg: args.objects.clone().unwrap_or_default(),
            };
            raw.set(Param::Robj, Value::Number(r), origin);
            let case = Design::try_from(&raw)
                .map(|d| {
                    let eqs = find_equilibria(&d);
                    (d, eqs)
                })
                .map_err(|e| e.to_string());
            (r, case)
        })
        .collect();
    let report = ObjectsReport { cases: &cases };
    args.output.emit(OutputSet::new(), &report, || {
        Err(stablegrasp::Error::InvalidOption {
            option: "--plot".into(),
            value: "with --objects".into(),
            reason: "draws one design: give one object (or use `draw`)".into(),
        })
    })
}
