//! `stablegrasp reproduce`: the whole paper, computed.

use std::path::PathBuf;

use clap::Args;
use stablegrasp::Error;
use stablegrasp::output::write::{OutputSet, to_stdout};
use stablegrasp::reproduce::{Resolution, try_reproduce};

/// Compute every table and figure of the paper that the model yields into a folder (SVG, CSV)
/// with report.md beside the paper's numbers.
#[derive(Args, Debug)]
pub struct ReproduceArgs {
    /// The output folder.
    #[arg(
        long = "output-dir",
        alias = "out",
        value_name = "DIR",
        default_value = "reproduction"
    )]
    output_dir: PathBuf,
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
    // All or nothing: the library writes into a staging folder inside the target; its files are
    // then staged beside their targets and renamed together. Any failure leaves neither the
    // staging folder nor a partial set of files (nor the target folder, if it was new).
    let set = OutputSet::new();
    set.create_dir(&args.output_dir)?;
    let staging = set.staging_dir(&args.output_dir)?;
    let bar = super::progress_bar(6, "reproducing");
    let r = try_reproduce(staging.path(), resolution, &|step| {
        bar.set_message(step.to_string());
        bar.inc(1);
    })?;
    bar.finish_and_clear();
    for f in &r.files {
        let target = args.output_dir.join(f);
        if let Some(dir) = target.parent() {
            set.create_dir(dir)?;
        }
        let staged = staging.path().join(f);
        let contents = std::fs::read(&staged).map_err(|source| Error::WriteFile {
            path: target.clone(),
            source,
        })?;
        set.write(&target, &f.display().to_string(), |w| {
            w.write_all(&contents)
        })?;
    }
    set.commit()?;
    drop(staging);
    let agree = r.checks.iter().filter(|c| c.agrees).count();
    to_stdout(|w| {
        writeln!(
            w,
            "{agree} of {} comparisons with the paper agree:",
            r.checks.len()
        )?;
        for c in &r.checks {
            let mark = if c.agrees { "ok " } else { "NO " };
            writeln!(
                w,
                "  {mark} {}: paper {}, computed {}",
                c.what, c.paper, c.computed
            )?;
        }
        writeln!(
            w,
            "wrote {} files to {}:",
            r.files.len(),
            args.output_dir.display()
        )?;
        for f in &r.files {
            writeln!(w, "  {}", args.output_dir.join(f).display())?;
        }
        Ok(())
    })?;
    Ok(())
}
