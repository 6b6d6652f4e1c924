//! `stablegrasp equilibria`: every equilibrium of one design.

use clap::Args;
use stablegrasp::find_equilibria;
use stablegrasp::output::report::{EquilibriaJson, equilibria_table};

use super::DesignArgs;

/// Every equilibrium of finger and object, with its stability and validity.
#[derive(Args, Debug)]
pub struct EquilibriaArgs {
    #[command(flatten)]
    design: DesignArgs,
    /// Print one JSON object instead of a table.
    #[arg(long)]
    json: bool,
}

/// Run the command.
pub fn run(args: &EquilibriaArgs) -> anyhow::Result<()> {
    let design = args.design.load()?;
    let equilibria = find_equilibria(&design);
    if args.json {
        let report = EquilibriaJson::new(&design, &equilibria);
        println!("{}", serde_json::to_string_pretty(&report)?);
    } else {
        print!("{}", equilibria_table(&design, &equilibria));
    }
    Ok(())
}
