//! The `stablegrasp` command line: parses arguments, calls the library, maps errors to exit
//! codes (2 for bad input, 1 for anything else). All logic lives in the library.

mod cli;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// Stable precision grasps by underactuated fingers: equilibria, stability and design limits
/// of a cable-driven two-phalanx finger pinching a cylinder (Kragten et al., IEEE T-RO).
#[derive(Parser)]
#[command(name = "stablegrasp", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Every equilibrium of finger and object, with its stability and validity.
    Equilibria(cli::equilibria::EquilibriaArgs),
    /// The two-finger gripper: equilibria with the object free in x and y, the Section II.A
    /// sweep, the pull-out curve.
    Gripper(cli::gripper::GripperArgs),
}

fn run(cli: Cli) -> anyhow::Result<()> {
    match cli.command {
        Command::Equilibria(args) => cli::equilibria::run(&args),
        Command::Gripper(args) => cli::gripper::run(&args),
    }
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            let _ = e.print();
            return if e.use_stderr() {
                ExitCode::from(2)
            } else {
                ExitCode::SUCCESS
            };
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
