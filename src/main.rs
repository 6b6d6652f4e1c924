//! The `stablegrasp` command line: parses arguments, calls the library, maps errors to exit
//! codes (2 for bad input). All logic lives in the library.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Args, Parser, Subcommand};
use stablegrasp::report::{EquilibriaJson, equilibria_table};
use stablegrasp::{Design, find_equilibria};

/// Stable precision grasps by underactuated fingers.
#[derive(Parser)]
#[command(name = "stablegrasp", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Every equilibrium of finger and object, with its stability and validity.
    Equilibria {
        #[command(flatten)]
        design: DesignArgs,
        /// Print one JSON object instead of a table.
        #[arg(long)]
        json: bool,
    },
}

/// Where the design comes from: the embedded default (the paper's Fig. 5 finger), then a
/// design file, then `--set` overrides.
#[derive(Args)]
struct DesignArgs {
    /// TOML design file (keys: symbols such as Rph or names such as distal_curvature_radius).
    #[arg(long, value_name = "FILE")]
    design: Option<PathBuf>,
    /// Override one parameter, e.g. --set Rph=inf --set theta2_ml=none (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    sets: Vec<String>,
}

impl DesignArgs {
    fn load(&self) -> stablegrasp::Result<Design> {
        Design::from_sources(self.design.as_deref(), &self.sets)
    }
}

fn run(cli: Cli) -> anyhow::Result<()> {
    match cli.command {
        Command::Equilibria { design, json } => {
            let design = design.load()?;
            let equilibria = find_equilibria(&design);
            if json {
                let report = EquilibriaJson::new(&design, &equilibria);
                println!("{}", serde_json::to_string_pretty(&report)?);
            } else {
                print!("{}", equilibria_table(&design, &equilibria));
            }
        }
    }
    Ok(())
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            let _ = e.print();
            return if e.use_stderr() { ExitCode::from(2) } else { ExitCode::SUCCESS };
        }
    };
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            if e.downcast_ref::<stablegrasp::Error>().is_some() {
                ExitCode::from(2)
            } else {
                ExitCode::FAILURE
            }
        }
    }
}
