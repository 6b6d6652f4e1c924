//! `stablegrasp simulate-experiment`: what the paper's protocol would record for a design, or
//! the whole experiment plan of Table II, as CSV that `analyze` reads.

use std::path::PathBuf;

use clap::Args;
use stablegrasp::experiment::plan::{MANIFEST, PAPER, paper_plan, write_plan};
use stablegrasp::experiment::simulate::default_start;
use stablegrasp::experiment::{Protocol, simulate};
use stablegrasp::numerics::range::{DEFAULT_MAX_CELLS, check_size};
use stablegrasp::output::write::{OutputSet, to_stdout, write_atomic};

use super::{DesignArgs, note, spinner};

/// Simulate a pull-out experiment on the model: start position, stage speed, sampling rate,
/// sensor noise and cross-talk, repetitions.
#[derive(Args, Debug)]
pub struct SimulateArgs {
    #[command(flatten)]
    design: DesignArgs,
    /// Start position Yobj [mm] [default: 44, or Robj + 5 for Robj >= 44 (60 for Robj = 55)].
    #[arg(
        long,
        value_name = "MM",
        allow_negative_numbers = true,
        conflicts_with = "plan"
    )]
    start: Option<f64>,
    /// Where the stage stops [mm].
    #[arg(
        long,
        value_name = "MM",
        default_value_t = 200.0,
        allow_negative_numbers = true
    )]
    end: f64,
    /// Stage speed [mm/s].
    #[arg(
        long,
        value_name = "MM/S",
        default_value_t = 15.7,
        allow_negative_numbers = true
    )]
    speed: f64,
    /// Sampling rate [Hz].
    #[arg(
        long,
        value_name = "HZ",
        default_value_t = 20.0,
        allow_negative_numbers = true
    )]
    rate: f64,
    /// Standard deviation of Gaussian sensor noise [N].
    #[arg(
        long,
        value_name = "N",
        default_value_t = 0.0,
        allow_negative_numbers = true
    )]
    noise: f64,
    /// Seed of the noise generator: the same seed gives the same data.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Sensor cross-talk k: the reading is Fobj,y + k Fobj,x (Eq. 17).
    #[arg(
        long,
        value_name = "K",
        default_value_t = 0.0,
        allow_negative_numbers = true
    )]
    crosstalk: f64,
    /// Number of repetitions (runs).
    #[arg(long, value_name = "N", default_value_t = 3)]
    repetitions: usize,
    /// Write the CSV to this file instead of standard output.
    #[arg(
        short = 'o',
        long = "output",
        value_name = "FILE.csv",
        conflicts_with = "plan"
    )]
    output: Option<PathBuf>,
    /// Simulate a whole plan: `paper` = the 60 + 30 experiments of Section II.D (Table II),
    /// one file each plus manifest.csv in --output-dir (all or none of them).
    #[arg(long, value_name = "PLAN", requires = "output_dir")]
    plan: Option<String>,
    /// Folder for the plan's files.
    #[arg(
        long = "output-dir",
        alias = "out-dir",
        value_name = "DIR",
        requires = "plan"
    )]
    output_dir: Option<PathBuf>,
    /// Largest number of samples (all runs of one experiment) [default: 10^6].
    #[arg(long, value_name = "N")]
    max_cells: Option<u64>,
}

/// Run the command.
pub fn run(args: &SimulateArgs) -> anyhow::Result<()> {
    let protocol = Protocol {
        start: args.start,
        end: args.end,
        speed: args.speed,
        rate: args.rate,
        noise: args.noise,
        seed: args.seed,
        crosstalk: args.crosstalk,
        repetitions: args.repetitions,
    };
    protocol.validate()?;
    if let Some(plan) = &args.plan {
        if plan != PAPER {
            return Err(stablegrasp::Error::InvalidOption {
                option: "--plan".to_string(),
                value: plan.clone(),
                reason: format!("unknown plan (known: {PAPER})"),
            }
            .into());
        }
        let dir = args.output_dir.clone().unwrap_or_default();
        let experiments = paper_plan(&args.design.raw()?)?;
        for e in &experiments {
            check_samples(
                args,
                &protocol,
                protocol.start.unwrap_or_else(|| default_start(&e.design)),
            )?;
        }
        let set = OutputSet::new();
        let bar = spinner("simulating the plan");
        let entries = write_plan(&set, &dir, &experiments, &protocol)?;
        set.commit()?;
        bar.finish_and_clear();
        to_stdout(|w| {
            writeln!(
                w,
                "wrote {} experiments ({} runs each) and {}",
                entries.len(),
                protocol.repetitions,
                dir.join(MANIFEST).display()
            )
        })?;
        return Ok(());
    }
    let design = args.design.load()?;
    let start = args.start.unwrap_or_else(|| default_start(&design));
    check_samples(args, &protocol, start)?;
    let sim = simulate(&design, &protocol)?;
    let n = sim.model.samples.len();
    match &args.output {
        Some(path) => write_atomic(path, |w| sim.write_csv(w))?,
        None => to_stdout(|w| sim.write_csv(w))?,
    }
    note(&format!(
        "simulated {} run(s) of {n} samples from Y = {:.3} mm (stage from {start} mm at {} mm/s, {} Hz)",
        protocol.repetitions,
        sim.model.samples.first().map_or(start, |s| s.y),
        protocol.speed,
        protocol.rate
    ));
    match sim.window {
        Some(w) => note(&format!(
            "the model's contact is on the distal phalanx for Y in {}..{} mm: analyse with --window {}:{}",
            w.from, w.to, w.from, w.to
        )),
        None => note("the model's contact never lies on the distal phalanx"),
    }
    Ok(())
}

/// Refuse a run whose samples (stage travel / speed × rate, times the repetitions) exceed the
/// cap, before simulating.
fn check_samples(args: &SimulateArgs, p: &Protocol, start: f64) -> stablegrasp::Result<()> {
    let per_run = ((p.end - start).abs() / p.speed * p.rate).floor() + 1.0;
    let per_run = if per_run.is_finite() {
        per_run.min(u64::MAX as f64) as u64
    } else {
        u64::MAX
    };
    check_size(
        "the simulated experiment (repetitions × samples per run)",
        "samples",
        &[p.repetitions as u64, per_run],
        args.max_cells.unwrap_or(DEFAULT_MAX_CELLS),
    )
}
