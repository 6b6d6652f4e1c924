//! `stablegrasp draw`: a to-scale drawing of finger and object (the paper's Fig. 2).

use std::path::PathBuf;

use anyhow::{Context as _, bail};
use clap::Args;
use stablegrasp::analyses::pullout::{PathState, relaxed_at};
use stablegrasp::output::draw::{Pose, equilibrium_pose, finger_svg};
use stablegrasp::output::write::write_atomic;
use stablegrasp::{Error, find_equilibria};

use super::DesignArgs;

/// Draw the finger and the object: relaxed at an object position, or at an equilibrium (by
/// default the first stable precision grasp, else the first equilibrium).
#[derive(Args, Debug)]
pub struct DrawArgs {
    #[command(flatten)]
    design: DesignArgs,
    /// Draw the finger relaxed (closing from open) with the object at this Y [mm].
    #[arg(
        long,
        value_name = "Y",
        conflicts_with = "equilibrium",
        allow_negative_numbers = true
    )]
    at: Option<f64>,
    /// Draw the N-th equilibrium of `stablegrasp equilibria` (1 = lowest Y).
    #[arg(long, value_name = "N")]
    equilibrium: Option<usize>,
    /// The SVG file to write.
    #[arg(short = 'o', long = "output", alias = "out", value_name = "FILE.svg")]
    output: PathBuf,
}

/// Run the command.
pub fn run(args: &DrawArgs) -> anyhow::Result<()> {
    let design = args.design.load()?;
    let pose = if let Some(y) = args.at {
        if !y.is_finite() {
            return Err(invalid("--at", y.to_string(), "must be a finite position in mm").into());
        }
        let Some(s) = relaxed_at(&design, y).filter(|s| s.state != PathState::NoContact) else {
            return Err(invalid(
                "--at",
                y.to_string(),
                "the finger cannot touch the object there",
            )
            .into());
        };
        let (Some(theta1), Some(theta2)) = (s.theta1, s.theta2) else {
            bail!("no contact at Y = {y}")
        };
        Pose {
            theta1,
            theta2,
            y,
            contact_force: None,
            caption: format!(
                "relaxed at Y = {y:.1} mm ({}), pull-out force {:.3} N",
                s.state.name(),
                s.force
            ),
        }
    } else {
        equilibrium_pose(&find_equilibria(&design), args.equilibrium)?
    };
    let svg = finger_svg(&design, &pose)
        .with_context(|| format!("--output {}", args.output.display()))?;
    write_atomic(&args.output, |w| w.write_all(svg.as_bytes()))?;
    Ok(())
}

fn invalid(option: &str, value: String, reason: &str) -> Error {
    Error::InvalidOption {
        option: option.to_string(),
        value,
        reason: reason.to_string(),
    }
}
