//! The `stablegrasp` command line: parses arguments, calls the library, maps errors to exit
//! codes in one place ([`exit_code`]): 0 on success and when a reader closes the pipe early
//! (`stablegrasp ... | head`), 2 for bad input and failed writes (every library error), 1 for
//! anything else. All logic lives in the library.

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
    /// Reproduce the paper: every table and figure the model yields, with a report.
    Reproduce(cli::reproduce::ReproduceArgs),
    /// Every equilibrium of finger and object, with its stability and validity.
    Equilibria(cli::equilibria::EquilibriaArgs),
    /// Pull-out force curve: move the object along Y, the finger relaxing (Figs. 7-9).
    Pullout(cli::pullout::PulloutArgs),
    /// Close the finger on an object held at Y0, release it: grasp, ejected or escaped.
    Close(cli::close::CloseArgs),
    /// Several designs side by side, per object: grasp, holding force, basin, stiffness,
    /// barrier and the margin to every design limit.
    Compare(cli::compare::CompareArgs),
    /// Energy landscape V(Y, θ1): contour plot, 3-D surface, grid as CSV (Figs. 4-6).
    Landscape(cli::landscape::LandscapeArgs),
    /// A to-scale drawing of the finger and the object (the paper's Fig. 2).
    Draw(cli::draw::DrawArgs),
    /// Workshop files: every phalanx's outline, the joints and the linkage, 1:1 in mm, as DXF
    /// or SVG.
    Export(cli::export::ExportArgs),
    /// Bounds of one parameter for a stable grasp against another (Figs. 11, 12).
    Limits(cli::limits::LimitsArgs),
    /// A design map over two parameters, each cell classified with its margins.
    Map(cli::map::MapArgs),
    /// Every equilibrium along one parameter for several objects (Fig. 10).
    Sweep(cli::sweep::SweepArgs),
    /// The design region holding a range of objects, and a recommended design (Section IV.A).
    Design(cli::design::DesignCmdArgs),
    /// Measured pull-out data: cross-talk correction (Eq. 17), equilibria, statistics over
    /// repetitions, comparison with the model (Table III, Figs. 7-9).
    Analyze(cli::analyze::AnalyzeArgs),
    /// What the paper's protocol would record for a design (or the whole plan of Table II),
    /// as CSV for `analyze`.
    SimulateExperiment(cli::simulate::SimulateArgs),
    /// The two-finger gripper: equilibria with the object free in x and y, the Section II.A
    /// sweep, the pull-out curve.
    Gripper(cli::gripper::GripperArgs),
    /// The browser explorer: a local web page with sliders for the design, showing the
    /// equilibria, the drawing, the force curve, the landscape and the design map.
    Serve(cli::serve::ServeArgs),
    /// A tolerance box p ± δ around the design: is the grasp stable everywhere, worst-case
    /// position and holding force, and their linear prediction from the exact sensitivities.
    Tolerance(cli::tolerance::ToleranceArgs),
}

fn run(cli: Cli) -> anyhow::Result<()> {
    match cli.command {
        Command::Reproduce(args) => cli::reproduce::run(&args),
        Command::Equilibria(args) => cli::equilibria::run(&args),
        Command::Pullout(args) => cli::pullout::run(&args),
        Command::Close(args) => cli::close::run(&args),
        Command::Compare(args) => cli::compare::run(&args),
        Command::Tolerance(args) => cli::tolerance::run(&args),
        Command::Landscape(args) => cli::landscape::run(&args),
        Command::Draw(args) => cli::draw::run(&args),
        Command::Export(args) => cli::export::run(&args),
        Command::Limits(args) => cli::limits::run(&args),
        Command::Map(args) => cli::map::run(&args),
        Command::Sweep(args) => cli::sweep::run(&args),
        Command::Design(args) => cli::design::run(&args),
        Command::Analyze(args) => cli::analyze::run(&args),
        Command::SimulateExperiment(args) => cli::simulate::run(&args),
        Command::Gripper(args) => cli::gripper::run(&args),
        Command::Serve(args) => cli::serve::run(&args),
    }
}

fn main() -> ExitCode {
    // Interrupted (Ctrl-C, SIGTERM): remove the files still being written, then exit 130 as
    // shells expect. Without a handler (it cannot be installed) an interruption leaves at most
    // hidden temporary files, never a partial result.
    let _ = ctrlc::set_handler(|| stablegrasp::output::write::remove_unfinished_and_exit(130));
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
        Err(e) => exit_code(&e),
    }
}

/// The one mapping from errors to exit codes, printing the message (never panicking, even when
/// standard error is closed).
fn exit_code(e: &anyhow::Error) -> ExitCode {
    use std::io::Write;
    let library = e.downcast_ref::<stablegrasp::Error>();
    if library.is_some_and(stablegrasp::Error::is_broken_pipe) {
        return ExitCode::SUCCESS;
    }
    // The chain of causes, each once: a message that already quotes its cause (`cannot write
    // x: No space left on device`) is not followed by it again.
    let mut message = String::new();
    for cause in e.chain() {
        let text = cause.to_string();
        if message.is_empty() {
            message = text;
        } else if !message.contains(&text) {
            message = format!("{message}: {text}");
        }
    }
    let _ = writeln!(std::io::stderr(), "error: {message}");
    if library.is_some() {
        ExitCode::from(2)
    } else {
        ExitCode::FAILURE
    }
}
