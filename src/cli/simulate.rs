//! `stablegrasp simulate-experiment`: what the paper's protocol would record for a design, or
//! the whole experiment plan of Table II, as CSV that `analyze` reads.

use std::path::PathBuf;

use clap::Args;
use stablegrasp::experiment::plan::{MANIFEST, PAPER, paper_plan, write_plan};
use stablegrasp::experiment::simulate::default_start;
use stablegrasp::experiment::{Protocol, simulate};

use super::DesignArgs;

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
    #[arg(short, long, value_name = "FILE.csv", conflicts_with = "plan")]
    output: Option<PathBuf>,
    /// Simulate a whole plan: `paper` = the 60 + 30 experiments of Section II.D (Table II),
    /// one file each plus manifest.csv in --out-dir.
    #[arg(long, value_name = "PLAN", requires = "out_dir")]
    plan: Option<String>,
    /// Folder for the plan's files.
    #[arg(long, value_name = "DIR", requires = "plan")]
    out_dir: Option<PathBuf>,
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
        let dir = args.out_dir.clone().unwrap_or_default();
        let experiments = paper_plan(&args.design.raw()?)?;
        let entries = write_plan(&dir, &experiments, &protocol)?;
        println!(
            "wrote {} experiments ({} runs each) and {}",
            entries.len(),
            protocol.repetitions,
            dir.join(MANIFEST).display()
        );
        return Ok(());
    }
    let design = args.design.load()?;
    let sim = simulate(&design, &protocol)?;
    let n = sim.model.samples.len();
    match &args.output {
        Some(path) => {
            let file =
                std::fs::File::create(path).map_err(|source| stablegrasp::Error::WriteFile {
                    path: path.clone(),
                    source,
                })?;
            sim.write_csv(file)
                .map_err(|source| stablegrasp::Error::WriteFile {
                    path: path.clone(),
                    source,
                })?;
        }
        None => sim.write_csv(std::io::stdout().lock())?,
    }
    let start = args.start.unwrap_or_else(|| default_start(&design));
    eprintln!(
        "simulated {} run(s) of {n} samples from Y = {:.3} mm (stage from {start} mm at {} mm/s, {} Hz)",
        protocol.repetitions,
        sim.model.samples.first().map_or(start, |s| s.y),
        protocol.speed,
        protocol.rate
    );
    match sim.window {
        Some(w) => eprintln!(
            "the model's contact is on the distal phalanx for Y in {}..{} mm: analyse with --window {}:{}",
            w.from, w.to, w.from, w.to
        ),
        None => eprintln!("the model's contact never lies on the distal phalanx"),
    }
    Ok(())
}
