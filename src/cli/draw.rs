//! `stablegrasp draw`: a to-scale drawing of finger and object (the paper's Fig. 2), for the
//! paper's finger or any general finger (a `[[phalanx]]` design file, drawn at one of its
//! general equilibria).

use std::path::PathBuf;

use anyhow::{Context as _, bail};
use clap::Args;
use stablegrasp::analyses::pullout::{PathState, relaxed_at};
use stablegrasp::general::design::GeneralDesign;
use stablegrasp::general::equilibria::{GeneralEquilibrium, Grasp, find_general_equilibria};
use stablegrasp::output::draw::{
    Pose, equilibrium_pose, finger_svg, general_caption, general_equilibrium_svg,
};
use stablegrasp::output::write::write_atomic;
use stablegrasp::{Error, find_equilibria};

use super::DesignArgs;

/// Draw the finger and the object: relaxed at an object position, or at an equilibrium (by
/// default the first stable precision grasp, else the first equilibrium).
#[derive(Args, Debug)]
pub struct DrawArgs {
    #[command(flatten)]
    design: DesignArgs,
    /// Draw the finger relaxed (closing from open) with the object at this Y [mm] (the paper's
    /// parameter form only).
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
    if let Some(path) = &args.design.design
        && super::equilibria::is_general(path)
    {
        let design = GeneralDesign::from_sources(path, &args.design.sets)?;
        return run_general(args, &design);
    }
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

/// A general finger (GENERAL.md) at one of its equilibria.
fn run_general(args: &DrawArgs, design: &GeneralDesign) -> anyhow::Result<()> {
    if let Some(y) = args.at {
        return Err(invalid(
            "--at",
            y.to_string(),
            "draws the paper's finger relaxed; for a general design choose --equilibrium N",
        )
        .into());
    }
    let eqs = find_general_equilibria(design);
    let index = general_equilibrium_index(&eqs, args.equilibrium)?;
    let svg = general_equilibrium_svg(design, &eqs[index], &general_caption(index, &eqs[index]))
        .with_context(|| format!("--output {}", args.output.display()))?;
    write_atomic(&args.output, |w| w.write_all(svg.as_bytes()))?;
    Ok(())
}

/// The index of the `n`-th general equilibrium (1 = lowest Y; default the first valid stable
/// precision grasp, else the first valid stable grasp, else the first equilibrium).
pub fn general_equilibrium_index(
    eqs: &[GeneralEquilibrium],
    n: Option<usize>,
) -> stablegrasp::Result<usize> {
    if eqs.is_empty() {
        return Err(invalid(
            "--equilibrium",
            "-".into(),
            "the design has no equilibrium",
        ));
    }
    match n {
        Some(n) if n >= 1 && n <= eqs.len() => Ok(n - 1),
        Some(n) => Err(invalid(
            "--equilibrium",
            n.to_string(),
            &format!(
                "must be between 1 and {} (the design's equilibria)",
                eqs.len()
            ),
        )),
        None => {
            let good = |e: &&GeneralEquilibrium| e.valid() && e.stable();
            Ok(eqs
                .iter()
                .position(|e| good(&e) && e.grasp == Grasp::Precision)
                .or_else(|| eqs.iter().position(|e| good(&e)))
                .unwrap_or(0))
        }
    }
}

fn invalid(option: &str, value: String, reason: &str) -> Error {
    Error::InvalidOption {
        option: option.to_string(),
        value,
        reason: reason.to_string(),
    }
}
