//! `stablegrasp reproduce`: the whole paper, computed.

use std::path::PathBuf;

use clap::Args;
use stablegrasp::reproduce::{Resolution, try_reproduce};

/// Compute every table and figure of the paper that the model yields into a folder (SVG, CSV)
/// with report.md beside the paper's numbers.
#[derive(Args, Debug)]
pub struct ReproduceArgs {
    /// The output folder.
    #[arg(long, default_value = "reproduction")]
    out: PathBuf,
    /// Coarse grids and sweeps: seconds instead of the full resolution.
    #[arg(long)]
    quick: bool,
}

/// Run the command.
pub fn run(args: &ReproduceArgs) -> anyhow::Result<()> {
    let resolution = if args.quick {
        Resolution::Quick
    } else {
        Resolution::Full
    };
    let bar = super::progress_bar(6, "reproducing");
    let r = try_reproduce(&args.out, resolution, &|step| {
        bar.set_message(step.to_string());
        bar.inc(1);
    })?;
    bar.finish_and_clear();
    let agree = r.checks.iter().filter(|c| c.agrees).count();
    println!(
        "{agree} of {} comparisons with the paper agree:",
        r.checks.len()
    );
    for c in &r.checks {
        let mark = if c.agrees { "ok " } else { "NO " };
        println!(
            "  {mark} {}: paper {}, computed {}",
            c.what, c.paper, c.computed
        );
    }
    println!("wrote {} files to {}:", r.files.len(), args.out.display());
    for f in &r.files {
        println!("  {}", args.out.join(f).display());
    }
    Ok(())
}
