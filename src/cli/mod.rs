//! The subcommands of the binary, one file each: arguments, then a call into the library, then
//! output. Errors go back to `main`, which maps them to exit codes.

pub mod analyze;
pub mod design;
pub mod draw;
pub mod equilibria;
pub mod gripper;
pub mod landscape;
pub mod limits;
pub mod map;
pub mod pullout;
pub mod reproduce;
pub mod simulate;
pub mod sweep;

use std::path::PathBuf;

use clap::Args;
use stablegrasp::finger::variants::Variant;
use stablegrasp::{Design, RawDesign};

/// Where the design comes from: the embedded default (the paper's Fig. 5 finger), then a
/// design file, then `--set` overrides.
#[derive(Args, Debug, Clone)]
pub struct DesignArgs {
    /// TOML design file (keys: symbols such as Rph or names such as distal_curvature_radius).
    #[arg(long, value_name = "FILE")]
    pub design: Option<PathBuf>,
    /// Override one parameter, e.g. --set Rph=inf --set theta2_ml=none (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub sets: Vec<String>,
}

impl DesignArgs {
    /// The checked design.
    pub fn load(&self) -> stablegrasp::Result<Design> {
        Design::try_from(&self.raw()?)
    }

    /// The raw design, before checks (to derive variants from).
    pub fn raw(&self) -> stablegrasp::Result<RawDesign> {
        RawDesign::from_sources(self.design.as_deref(), &self.sets)
    }
}

/// How a command prints its result: a table by default, JSON or CSV, and optionally a figure.
#[derive(Args, Debug, Clone)]
pub struct OutputArgs {
    /// Print one JSON object instead of a table.
    #[arg(long, conflicts_with = "csv")]
    pub json: bool,
    /// Print CSV instead of a table.
    #[arg(long)]
    pub csv: bool,
    /// Also draw the result to this SVG file.
    #[arg(long, value_name = "FILE.svg")]
    pub plot: Option<PathBuf>,
}

/// Several designs on one figure: variants of the base design.
#[derive(Args, Debug, Clone)]
pub struct VariantArgs {
    /// One more design: comma-separated settings applied to the base, e.g. --series "Rph=90,r1=10"
    /// (repeatable; each becomes a labelled line).
    #[arg(long = "series", value_name = "KEY=VALUE,...")]
    pub series: Vec<String>,
    /// One line per value of one parameter, e.g. --vary Robj=20,40,55 or --vary Rph=80,140,inf.
    #[arg(long, value_name = "KEY=V1,V2,...")]
    pub vary: Option<String>,
}

impl VariantArgs {
    /// The labelled designs.
    pub fn expand(&self, design: &DesignArgs) -> stablegrasp::Result<Vec<Variant>> {
        stablegrasp::finger::variants::expand(&design.raw()?, &self.series, self.vary.as_deref())
    }
}

/// A progress bar on stderr when both stdout and stderr are terminals; hidden otherwise.
pub fn progress_bar(len: u64, what: &str) -> indicatif::ProgressBar {
    use std::io::IsTerminal;
    if std::io::stdout().is_terminal() && std::io::stderr().is_terminal() {
        let bar = indicatif::ProgressBar::new(len);
        if let Ok(style) =
            indicatif::ProgressStyle::with_template("{msg} [{bar:40}] {pos}/{len} ({eta})")
        {
            bar.set_style(style);
        }
        bar.set_message(what.to_string());
        bar
    } else {
        indicatif::ProgressBar::hidden()
    }
}
