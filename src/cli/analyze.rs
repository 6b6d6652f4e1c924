//! `stablegrasp analyze`: measured pull-out data → equilibria, their statistics over the
//! repetitions, and the comparison with the model (Section II.D, Table III, Figs. 7-9).

use std::io::Write;
use std::path::{Path, PathBuf};

use clap::Args;
use stablegrasp::experiment::analysis::{
    DEFAULT_MATCH_TOLERANCE, DEFAULT_PRECISION, DEFAULT_SMOOTH, Window,
};
use stablegrasp::experiment::data::{FORCE_COLUMN, POSITION_COLUMN};
use stablegrasp::experiment::figure::analysis_chart;
use stablegrasp::experiment::plan::{
    analyze_manifest, manifest_json, read_manifest, tables, tables_text,
};
use stablegrasp::experiment::{AnalyzeOptions, Columns, analyze, read_files};
use stablegrasp::output::plot::line_chart_svg;
use stablegrasp::output::reports::AnalysisReport;
use stablegrasp::output::write::{Format, OutputSet, json_pretty, to_stdout};

use super::{DesignArgs, finish, stage_svg};

/// Analyse measured pull-out data: cross-talk correction (Eq. 17), zero crossings, statistics
/// over repetitions, comparison with the model.
#[derive(Args, Debug)]
pub struct AnalyzeArgs {
    /// Measured data (CSV with a header); all runs of all files are repetitions of one
    /// experiment.
    #[arg(
        value_name = "FILE",
        required_unless_present = "manifest",
        conflicts_with = "manifest"
    )]
    files: Vec<PathBuf>,
    /// A manifest of experiments (CSV: file, series, design parameters, window): analyse each
    /// with its own design and print Table III, measured (calculated).
    #[arg(long, value_name = "FILE")]
    manifest: Option<PathBuf>,
    #[command(flatten)]
    design: DesignArgs,
    /// Column of the object position Yobj [mm].
    #[arg(long, value_name = "NAME", default_value = POSITION_COLUMN)]
    position_col: String,
    /// Column of the force reading Fobj,y [N] (positive = the finger pulls the object toward
    /// the palm).
    #[arg(long, value_name = "NAME", default_value = FORCE_COLUMN)]
    force_col: String,
    /// Column of the run (repetition) id [default: `run` if present, else one run per file].
    #[arg(long, value_name = "NAME")]
    run_col: Option<String>,
    /// Column of the time [s], used for the stage speed [default: `t` if present].
    #[arg(long, value_name = "NAME")]
    time_col: Option<String>,
    /// The force column holds -Fobj,y (as the paper's Figs. 7-9 plot it): flip it first.
    #[arg(long)]
    negate: bool,
    /// Sensor cross-talk k: N read per N of Fobj,x (Eq. 17), corrected exactly.
    #[arg(
        long,
        value_name = "K",
        default_value_t = 0.0,
        allow_negative_numbers = true
    )]
    crosstalk: f64,
    /// Running-median window in samples (odd); 0: no smoothing.
    #[arg(long, value_name = "N", default_value_t = DEFAULT_SMOOTH)]
    smooth: usize,
    /// Hysteresis band ±P [N]: a crossing counts once the force leaves it on the other side.
    #[arg(long, value_name = "P", default_value_t = DEFAULT_PRECISION, allow_negative_numbers = true)]
    precision: f64,
    /// Only crossings in this range of Yobj [mm], where only the distal phalanx touches.
    #[arg(long, value_name = "FROM:TO", allow_hyphen_values = true)]
    window: Option<String>,
    /// Crossings of different runs (and measured vs model equilibria) closer than this [mm]
    /// are the same equilibrium.
    #[arg(long = "match-tol", value_name = "MM", default_value_t = DEFAULT_MATCH_TOLERANCE, allow_negative_numbers = true)]
    match_tol: f64,
    /// Beside each equilibrium the model's, the difference, and the RMS force difference.
    #[arg(long)]
    compare: bool,
    /// Print one JSON object.
    #[arg(long, conflicts_with = "csv")]
    json: bool,
    /// Print the equilibria as CSV (y_mean, y_std, stable, runs, model_y).
    #[arg(long, conflicts_with = "manifest")]
    csv: bool,
    /// Draw the measured curves with the model's dashed to this SVG file.
    #[arg(long, value_name = "FILE.svg", conflicts_with = "manifest")]
    plot: Option<PathBuf>,
    /// Write the table or JSON to this file instead of standard output.
    #[arg(short = 'o', long = "output", value_name = "FILE")]
    output: Option<PathBuf>,
}

/// Where the text goes: `--output` (staged with the figure) or standard output.
fn emit(
    set: OutputSet,
    output: Option<&Path>,
    text: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
) -> anyhow::Result<()> {
    match output {
        Some(path) => {
            set.write(path, "--output", text)?;
            set.commit()?;
        }
        None => {
            set.commit()?;
            to_stdout(text)?;
        }
    }
    Ok(())
}

/// Run the command.
pub fn run(args: &AnalyzeArgs) -> anyhow::Result<()> {
    let columns = Columns {
        position: args.position_col.clone(),
        force: args.force_col.clone(),
        run: args.run_col.clone(),
        time: args.time_col.clone(),
    };
    let window = args
        .window
        .as_deref()
        .map(|w| Window::parse("--window", w))
        .transpose()?;
    let opts = AnalyzeOptions {
        crosstalk: args.crosstalk,
        negate: args.negate,
        smooth: args.smooth,
        precision: args.precision,
        window,
        match_tolerance: args.match_tol,
        compare: args.compare || args.plot.is_some(),
    };
    opts.validate()?;
    if let Some(manifest) = &args.manifest {
        let entries = read_manifest(manifest, &args.design.raw()?)?;
        let results = analyze_manifest(&entries, &columns, &opts)?;
        return emit(OutputSet::new(), args.output.as_deref(), |w| {
            if args.json {
                json_pretty(w, &manifest_json(&results))
            } else {
                w.write_all(tables_text(&tables(&results)).as_bytes())?;
                let skipped: usize = results.iter().map(|r| r.analysis.skipped.total()).sum();
                writeln!(
                    w,
                    "{} experiments, {} line(s) skipped",
                    results.len(),
                    skipped
                )
            }
        });
    }
    let design = args.design.load()?;
    let data = read_files(&args.files, &columns)?;
    let mut analysis = analyze(&design, &data, &opts)?;
    let set = OutputSet::new();
    if let Some(path) = &args.plot {
        let title = "Measured pull-out force (model dashed)";
        stage_svg(&set, path, "--plot", || {
            line_chart_svg(&analysis_chart(title, &analysis))
        })?;
    }
    if !args.compare {
        analysis.model = None;
        for r in &mut analysis.runs {
            r.rms = None;
        }
        for e in &mut analysis.equilibria {
            e.model_y = None;
        }
    }
    let format = if args.json {
        Format::Json
    } else if args.csv {
        Format::Csv
    } else {
        Format::Table
    };
    let report = AnalysisReport {
        design: &design,
        analysis: &analysis,
    };
    finish(set, &report, format, args.output.as_deref())
}
