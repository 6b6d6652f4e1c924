//! The subcommands of the binary, one file each: arguments, then a call into the library, then
//! output. Errors go back to `main`, which maps them to exit codes.

pub mod equilibria;
pub mod gripper;

use std::path::PathBuf;

use clap::Args;
use stablegrasp::Design;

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
        Design::from_sources(self.design.as_deref(), &self.sets)
    }
}
