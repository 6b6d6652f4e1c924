//! `stablegrasp close`: close the finger on an object held at Y0, release it, and follow it
//! until it settles in a grasp, is ejected into the palm or escapes (issue 12, item 1).

use clap::Args;
use stablegrasp::analyses::quality::{Start, close};
use stablegrasp::general::design::GeneralDesign;
use stablegrasp::general::quality as general;
use stablegrasp::general::report::GeneralCloseReport;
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
    /// limit θ2ML, or at the spring's rest angle without a limit; where that hand overlaps the
    /// object, θ1 turned outward 0.01 rad past where it clears); for a general design one
    /// angle per joint, θ1,...,θM (default: every joint at its upper bound, else at its rest
    /// angle, an unbounded proximal joint just below π).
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

/// Angles θ1,...,θM [rad] of a general design's `--start`.
fn parse_angles(text: &str) -> stablegrasp::Result<Vec<f64>> {
    text.split(',')
        .map(str::trim)
        .map(|s| {
            s.parse::<f64>()
                .map_err(|_| stablegrasp::Error::InvalidOption {
                    option: "--start".into(),
                    value: text.into(),
                    reason: format!("`{s}` is not a number: give one angle per joint in rad"),
                })
        })
        .collect()
}

/// A general design: the general finger closes and releases (src/general/quality.rs).
fn run_general(args: &CloseArgs, path: &std::path::Path) -> anyhow::Result<()> {
    let design = GeneralDesign::from_sources(path, &args.design.sets)?;
    let start = args.start.as_deref().map(parse_angles).transpose()?;
    let closing = general::close(&design, args.y0, start.as_deref())?;
    args.output.emit(
        OutputSet::new(),
        &GeneralCloseReport {
            design: &design,
            closing: &closing,
        },
        || {
            Err(stablegrasp::Error::InvalidOption {
                option: "--plot".into(),
                value: "close".into(),
                reason: "has no figure: plot the path with `pullout --plot`".into(),
            })
        },
    )
}

/// Run the command.
pub fn run(args: &CloseArgs) -> anyhow::Result<()> {
    if let Some(path) = &args.design.design
        && super::equilibria::is_general(path)
    {
        return run_general(args, path);
    }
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
