//! `stablegrasp close`: close the finger on an object held at Y0, release it, and follow it
//! until it settles in a grasp, is ejected into the palm or escapes (issue 12, item 1).

use clap::Args;
use stablegrasp::analyses::quality::{Start, close};
use stablegrasp::output::reports::CloseReport;
use stablegrasp::output::write::OutputSet;

use super::{DesignArgs, OutputArgs};

/// Close the finger on the object held at Y0, then release it.
#[derive(Args, Debug)]
pub struct CloseArgs {
    #[command(flatten)]
    design: DesignArgs,
    /// Where the object is held while the finger closes [mm].
    #[arg(long, value_name = "Y0", allow_negative_numbers = true)]
    y0: f64,
    /// The finger's configuration before it closes, θ1,θ2 [rad] (default: θ1 = π/2, θ2 at its
    /// limit θ2ML, or at the spring's rest angle without a limit).
    #[arg(long, value_name = "θ1,θ2", allow_hyphen_values = true)]
    start: Option<String>,
    #[command(flatten)]
    output: OutputArgs,
}

fn parse_start(text: &str) -> stablegrasp::Result<Start> {
    let bad = |reason: &str| stablegrasp::Error::InvalidOption {
        option: "--start".into(),
        value: text.into(),
        reason: reason.into(),
    };
    let parts: Vec<&str> = text.split(',').map(str::trim).collect();
    let [a, b] = parts.as_slice() else {
        return Err(bad("must be two angles θ1,θ2 in rad"));
    };
    let num = |s: &str| {
        s.parse::<f64>()
            .map_err(|_| bad(&format!("`{s}` is not a number")))
    };
    Ok(Start {
        theta1: num(a)?,
        theta2: num(b)?,
    })
}

/// Run the command.
pub fn run(args: &CloseArgs) -> anyhow::Result<()> {
    let design = args.design.load()?;
    let start = args.start.as_deref().map(parse_start).transpose()?;
    // Name the start as it was typed.
    let closing = close(&design, args.y0, start).map_err(|e| match (e, &args.start) {
        (stablegrasp::Error::InvalidOption { option, reason, .. }, Some(text))
            if option == "--start" =>
        {
            stablegrasp::Error::InvalidOption {
                option,
                value: text.clone(),
                reason,
            }
        }
        (e, _) => e,
    })?;
    args.output
        .emit(OutputSet::new(), &CloseReport(&closing), || {
            Err(stablegrasp::Error::InvalidOption {
                option: "--plot".into(),
                value: "close".into(),
                reason: "has no figure: plot the path with `pullout --plot`".into(),
            })
        })
}
