//! `stablegrasp equilibria`: every equilibrium of one design.

use clap::Args;
use stablegrasp::find_equilibria;
use stablegrasp::output::draw::finger_svg;
use stablegrasp::output::reports::EquilibriaReport;
use stablegrasp::output::write::OutputSet;

use super::{DesignArgs, OutputArgs};

/// Every equilibrium of finger and object, with its stability and validity.
#[derive(Args, Debug)]
pub struct EquilibriaArgs {
    #[command(flatten)]
    design: DesignArgs,
    /// `--plot` draws the finger at the first stable precision grasp (else the first
    /// equilibrium), as `draw` does.
    #[command(flatten)]
    output: OutputArgs,
}

/// Run the command.
pub fn run(args: &EquilibriaArgs) -> anyhow::Result<()> {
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
