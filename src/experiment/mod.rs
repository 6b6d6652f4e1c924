//! Measured pull-out data (Section II.D of the paper): read it, correct the sensor's
//! cross-talk (Eq. 17), find the equilibria where the force vanishes, average them over the
//! repetitions and compare them with the model; and, before any measurement, simulate what the
//! paper's protocol would record for a design, including the whole experiment plan of Table II.
//!
//! - [`data`]: the CSV format and its reader (every skipped line counted).
//! - [`crossings`]: smoothing (running median) and zero crossings with hysteresis.
//! - [`analysis`]: the whole analysis of one experiment, its statistics and the comparison
//!   with the model.
//! - [`mod@simulate`]: the protocol (start at Y = 44 mm, 15.7 mm/s, 20 Hz) on the model's
//!   pull-out path, with Gaussian noise and cross-talk.
//! - [`plan`]: Table II's 60 + 30 experiments, the manifest that lists them, and Table III
//!   rebuilt from their analysis.
//! - [`figure`]: measured curves with the model's curve dashed (Figs. 7-9).
//!
//! Sign convention: forces are Fobj,y in the model's convention, positive when the finger
//! pulls the object back toward the palm (Fobj,y = ∂V/∂Y). The paper's Figs. 7-9 plot -Fobj,y.

pub mod analysis;
pub mod crossings;
pub mod data;
pub mod figure;
pub mod plan;
pub mod simulate;

pub use analysis::{Analysis, AnalyzeOptions, MeasuredEquilibrium, RunAnalysis, analyze};
pub use data::{Columns, Dataset, Run, Skipped, read_files, read_runs};
pub use simulate::{Protocol, SimulatedExperiment, simulate};

use crate::finger::design::Design;

/// Fobj,x (N), the contact force across the line of symmetry, from the moment balance of finger
/// and object about the proximal joint (Eq. 17): Fobj,x = (Fa r1 - Fobj,y L0) / Yobj, with the
/// pull force `fy` = Fobj,y (N) at object position `y` = Yobj (mm). It holds whenever the finger
/// touches the object and is at rest; without contact both forces vanish.
pub fn lateral_force(design: &Design, y: f64, fy: f64) -> f64 {
    (design.fa() * design.r1() - fy * design.l0()) / y
}

/// What a sensor with cross-talk `k` (N read per N of Fobj,x) reads for the pull force `fy`
/// (N) at position `y` (mm): Fobj,y + k Fobj,x, with Fobj,x from Eq. 17.
pub fn crosstalk_reading(design: &Design, k: f64, y: f64, fy: f64) -> f64 {
    fy + k * lateral_force(design, y, fy)
}

/// The pull force Fobj,y (N) behind a `reading` (N) of a sensor with cross-talk `k` at position
/// `y` (mm): Eq. 17 substituted into reading = Fobj,y + k Fobj,x and solved exactly,
/// Fobj,y = (reading Y - k Fa r1) / (Y - k L0). `None` where Y - k L0 vanishes (or Y does, with
/// k ≠ 0): there the reading does not determine the force.
pub fn correct_crosstalk(design: &Design, k: f64, y: f64, reading: f64) -> Option<f64> {
    if k == 0.0 {
        // No cross-talk: the reading is the force (exact check deliberate).
        return Some(reading);
    }
    let den = y - k * design.l0();
    if !(den.abs() > 1e-9 * design.l0().max(y.abs())) || !(y.abs() > 0.0) {
        return None;
    }
    Some((reading * y - k * design.fa() * design.r1()) / den)
}
