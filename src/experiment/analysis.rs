//! The analysis of one pull-out experiment (Section II.D): every run corrected for cross-talk
//! (Eq. 17), smoothed, searched for zero crossings; the crossings matched across repetitions
//! into equilibria with a mean and a standard deviation; and, with `compare`, the model's
//! equilibria and force curve for the same design beside them (Table III, Figs. 7-9).

use std::fmt::Write as _;
use std::path::PathBuf;

use rayon::prelude::*;
use serde::Serialize;

use super::correct_crosstalk;
use super::crossings::{running_median, zero_crossings};
use super::data::{Dataset, Run, Skipped};
use crate::analyses::pullout::{Pullout, PulloutOptions, try_pullout};
use crate::error::{Error, Result};
use crate::finger::design::Design;
use crate::finger::equilibrium::{Equilibrium, find_equilibria};

/// Default smoothing: a running median of 5 samples (at 20 Hz and 15.7 mm/s, 3.9 mm).
pub const DEFAULT_SMOOTH: usize = 5;
/// Default hysteresis band (N): a crossing is confirmed once the smoothed force leaves ±0.05 N
/// on the other side. Well above the noise of the paper's recordings (their equilibria scatter
/// by less than 0.58 mm on slopes of about 0.012 N/mm, i.e. about 0.007 N), below the smallest
/// real excursions of the paper's force curves (0.057 N). The paper's sensor precision, 0.2 N,
/// hides those: see the README.
pub const DEFAULT_PRECISION: f64 = 0.03;
/// Default distance (mm) within which crossings of different runs, or a measured and a model
/// equilibrium, are taken to be the same equilibrium.
pub const DEFAULT_MATCH_TOLERANCE: f64 = 5.0;

/// A range of object positions (mm), both ends included.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Window {
    /// Lowest position (mm).
    pub from: f64,
    /// Highest position (mm).
    pub to: f64,
}

impl Window {
    /// Read `FROM:TO` (mm), e.g. `100:180`; `option` names the option in errors.
    pub fn parse(option: &str, text: &str) -> Result<Window> {
        let bad = |reason: &str| Error::InvalidOption {
            option: option.to_string(),
            value: text.to_string(),
            reason: reason.to_string(),
        };
        let (a, b) = text
            .split_once(':')
            .ok_or_else(|| bad("expected FROM:TO in mm, e.g. 100:180"))?;
        let num = |s: &str| {
            s.trim()
                .parse::<f64>()
                .map_err(|_| bad(&format!("`{}` is not a number", s.trim())))
        };
        let w = Window {
            from: num(a)?,
            to: num(b)?,
        };
        w.check(option)?;
        Ok(w)
    }

    fn check(&self, option: &str) -> Result<()> {
        if !(self.from.is_finite() && self.to.is_finite() && self.from < self.to) {
            return Err(Error::InvalidOption {
                option: option.to_string(),
                value: format!("{}:{}", self.from, self.to),
                reason: "needs finite ends with FROM < TO".to_string(),
            });
        }
        Ok(())
    }

    /// Whether position `y` (mm) lies inside.
    pub fn contains(&self, y: f64) -> bool {
        y >= self.from && y <= self.to
    }
}

/// How to analyse the runs of one experiment.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AnalyzeOptions {
    /// Cross-talk k of the sensor (N read per N of Fobj,x, Eq. 17); 0: none.
    pub crosstalk: f64,
    /// The force column holds -Fobj,y (as the paper's Figs. 7-9 plot it): flip its sign first.
    pub negate: bool,
    /// Running-median window (samples, odd); 0 or 1: no smoothing.
    pub smooth: usize,
    /// Hysteresis band ±precision (N) for confirming a crossing.
    pub precision: f64,
    /// Only crossings inside this range of positions (where only the distal phalanx touches
    /// the object); the RMS difference is taken over it too.
    pub window: Option<Window>,
    /// Crossings of different runs closer than this (mm) are one equilibrium; so are a measured
    /// and a model equilibrium.
    pub match_tolerance: f64,
    /// Compare with the model: its equilibria and its pull-out force curve.
    pub compare: bool,
}

impl Default for AnalyzeOptions {
    fn default() -> Self {
        AnalyzeOptions {
            crosstalk: 0.0,
            negate: false,
            smooth: DEFAULT_SMOOTH,
            precision: DEFAULT_PRECISION,
            window: None,
            match_tolerance: DEFAULT_MATCH_TOLERANCE,
            compare: false,
        }
    }
}

impl AnalyzeOptions {
    /// Check every option's domain.
    pub fn validate(&self) -> Result<()> {
        let bad = |option: &str, value: String, reason: &str| Error::InvalidOption {
            option: option.to_string(),
            value,
            reason: reason.to_string(),
        };
        if !self.crosstalk.is_finite() {
            return Err(bad(
                "--crosstalk",
                self.crosstalk.to_string(),
                "must be a finite number",
            ));
        }
        if self.smooth > 1 && self.smooth.is_multiple_of(2) {
            return Err(bad(
                "--smooth",
                self.smooth.to_string(),
                "must be odd (a centred window of samples), or 0 for no smoothing",
            ));
        }
        if !(self.precision >= 0.0 && self.precision.is_finite()) {
            return Err(bad(
                "--precision",
                self.precision.to_string(),
                "must be a finite number >= 0 (N)",
            ));
        }
        if !(self.match_tolerance > 0.0 && self.match_tolerance.is_finite()) {
            return Err(bad(
                "--match-tol",
                self.match_tolerance.to_string(),
                "must be a positive finite distance (mm)",
            ));
        }
        if let Some(w) = self.window {
            w.check("--window")?;
        }
        Ok(())
    }
}

/// The way the stage moved during a run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Direction {
    /// Increasing Y: the object pulled out of the finger.
    Out,
    /// Decreasing Y: the object pushed in.
    In,
}

/// A crossing found in one run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RunCrossing {
    /// Where the corrected force vanishes (mm).
    pub y: f64,
    /// Whether the force rises through zero with Y: stable.
    pub stable: bool,
    /// Index of the equilibrium (in [`Analysis::equilibria`]) it belongs to.
    pub equilibrium: usize,
}

/// One run after the analysis, its samples ordered by increasing Y.
#[derive(Debug, Clone, PartialEq)]
pub struct RunAnalysis {
    /// `FILE` or `FILE#ID`.
    pub label: String,
    /// The file.
    pub file: PathBuf,
    /// The run id, if the file has a run column.
    pub id: Option<String>,
    /// Which way the stage moved.
    pub direction: Direction,
    /// Object positions (mm), strictly increasing.
    pub y: Vec<f64>,
    /// The corrected pull force Fobj,y (N) at each position (Eq. 17, before smoothing).
    pub force: Vec<f64>,
    /// The smoothed force (N) the crossings are found on.
    pub smoothed: Vec<f64>,
    /// How many samples were merged into a neighbour at the same position.
    pub merged: usize,
    /// Stage speed (mm/s) from the time column: |Y_last - Y_first| / (t_last - t_first).
    pub speed: Option<f64>,
    /// The crossings inside the window, by increasing Y.
    pub crossings: Vec<RunCrossing>,
    /// RMS of the measured minus the model's force over the window (N), with `compare`.
    pub rms: Option<f64>,
}

/// One equilibrium of the experiment: crossings of the same stability in different runs that
/// lie within the match tolerance of each other.
#[derive(Debug, Clone, PartialEq)]
pub struct MeasuredEquilibrium {
    /// Mean position over the runs that show it (mm).
    pub y_mean: f64,
    /// Sample standard deviation of the position (mm), `None` when only one run shows it.
    pub y_std: Option<f64>,
    /// Stable (the force rises through zero).
    pub stable: bool,
    /// (run index, position in mm) of each run that shows it.
    pub positions: Vec<(usize, f64)>,
    /// The model's matching valid equilibrium (mm), with `compare`.
    pub model_y: Option<f64>,
}

impl MeasuredEquilibrium {
    /// In how many runs it was found.
    pub fn runs(&self) -> usize {
        self.positions.len()
    }

    /// Measured minus model position (mm), with a matching model equilibrium.
    pub fn difference(&self) -> Option<f64> {
        self.model_y.map(|m| self.y_mean - m)
    }
}

/// The model's side of a comparison.
#[derive(Debug, Clone, PartialEq)]
pub struct Model {
    /// The model's valid equilibria (precision grasps on the phalanx), by increasing Y.
    pub equilibria: Vec<Equilibrium>,
    /// Indices into `equilibria` of those no measured equilibrium matches, inside the window
    /// (or the measured range).
    pub unmatched: Vec<usize>,
    /// The model's pull-out path over the measured range, per direction of travel.
    pub curves: Vec<(Direction, Pullout)>,
}

/// The analysis of one experiment.
#[derive(Debug, Clone, PartialEq)]
pub struct Analysis {
    /// The options used.
    pub options: AnalyzeOptions,
    /// The runs, in the order read.
    pub runs: Vec<RunAnalysis>,
    /// The equilibria, by increasing mean position.
    pub equilibria: Vec<MeasuredEquilibrium>,
    /// Lines skipped when reading.
    pub skipped: Skipped,
    /// The model's equilibria and curves, with `compare`.
    pub model: Option<Model>,
}

fn prepare(design: &Design, run: &Run, opts: &AnalyzeOptions) -> Result<RunAnalysis> {
    let n = run.y.len();
    let mut force = Vec::with_capacity(n);
    for i in 0..n {
        let reading = if opts.negate {
            -run.force[i]
        } else {
            run.force[i]
        };
        let f = correct_crosstalk(design, opts.crosstalk, run.y[i], reading).ok_or_else(|| {
            Error::InvalidOption {
                option: "--crosstalk".to_string(),
                value: opts.crosstalk.to_string(),
                reason: format!(
                    "Eq. 17 cannot be solved at Y = {} mm ({}:{}): Y - k L0 (or Y) vanishes",
                    run.y[i],
                    run.file.display(),
                    run.lines[i]
                ),
            }
        })?;
        force.push(f);
    }
    let direction = if n >= 2 && run.y[n - 1] < run.y[0] {
        Direction::In
    } else {
        Direction::Out
    };
    let mut y = run.y.clone();
    if direction == Direction::In {
        y.reverse();
        force.reverse();
    }
    // Merge exactly equal neighbouring positions (a stage at rest) into their mean force: the
    // exact comparison is deliberate (interpolation needs strictly increasing positions).
    let mut my: Vec<f64> = Vec::with_capacity(n);
    let mut mf: Vec<f64> = Vec::with_capacity(n);
    let mut count = 0usize;
    let mut merged = 0usize;
    for (yi, fi) in y.into_iter().zip(force) {
        if my.last() == Some(&yi) {
            let last = mf.len() - 1;
            mf[last] = (mf[last] * count as f64 + fi) / (count + 1) as f64;
            count += 1;
            merged += 1;
        } else {
            my.push(yi);
            mf.push(fi);
            count = 1;
        }
    }
    let speed = run.time.as_ref().and_then(|t| {
        let (t0, t1) = (*t.first()?, *t.last()?);
        let dt = (t1 - t0).abs();
        (dt > 0.0).then(|| (run.y[n - 1] - run.y[0]).abs() / dt)
    });
    let smoothed = running_median(&mf, opts.smooth);
    let crossings = zero_crossings(&my, &smoothed, opts.precision)
        .into_iter()
        .filter(|c| opts.window.is_none_or(|w| w.contains(c.y)))
        .map(|c| RunCrossing {
            y: c.y,
            stable: c.stable,
            equilibrium: usize::MAX,
        })
        .collect();
    Ok(RunAnalysis {
        label: run.label.clone(),
        file: run.file.clone(),
        id: run.id.clone(),
        direction,
        y: my,
        force: mf,
        smoothed,
        merged,
        speed,
        crossings,
        rms: None,
    })
}

/// Group the runs' crossings into equilibria: by increasing Y, each crossing joins the latest
/// equilibrium of the same stability whose mean lies within `tol` and that has no crossing of
/// the same run yet; otherwise it starts a new one.
fn match_runs(runs: &mut [RunAnalysis], tol: f64) -> Vec<MeasuredEquilibrium> {
    let mut all: Vec<(usize, usize, f64, bool)> = runs
        .iter()
        .enumerate()
        .flat_map(|(r, run)| {
            run.crossings
                .iter()
                .enumerate()
                .map(move |(c, x)| (r, c, x.y, x.stable))
        })
        .collect();
    all.sort_by(|a, b| a.2.total_cmp(&b.2));
    // (stability, members as (run, crossing index, position)).
    type Group = (bool, Vec<(usize, usize, f64)>);
    let mut groups: Vec<Group> = Vec::new();
    for (r, c, y, stable) in all {
        let mean = |g: &[(usize, usize, f64)]| g.iter().map(|m| m.2).sum::<f64>() / g.len() as f64;
        let join = groups.iter_mut().rev().find(|(s, g)| {
            *s == stable && (mean(g) - y).abs() <= tol && g.iter().all(|m| m.0 != r)
        });
        match join {
            Some((_, g)) => g.push((r, c, y)),
            None => groups.push((stable, vec![(r, c, y)])),
        }
    }
    let mut eqs: Vec<(MeasuredEquilibrium, Vec<(usize, usize)>)> = groups
        .into_iter()
        .map(|(stable, g)| {
            let n = g.len() as f64;
            let y_mean = g.iter().map(|m| m.2).sum::<f64>() / n;
            let y_std = (g.len() > 1).then(|| {
                (g.iter().map(|m| (m.2 - y_mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt()
            });
            let mut positions: Vec<(usize, f64)> = g.iter().map(|m| (m.0, m.2)).collect();
            positions.sort_by_key(|p| p.0);
            let members = g.iter().map(|m| (m.0, m.1)).collect();
            let e = MeasuredEquilibrium {
                y_mean,
                y_std,
                stable,
                positions,
                model_y: None,
            };
            (e, members)
        })
        .collect();
    eqs.sort_by(|a, b| a.0.y_mean.total_cmp(&b.0.y_mean));
    for (i, (_, members)) in eqs.iter().enumerate() {
        for &(r, c) in members {
            runs[r].crossings[c].equilibrium = i;
        }
    }
    eqs.into_iter().map(|(e, _)| e).collect()
}

/// Linear interpolation of the force along a model path at `y`; `None` outside it.
fn model_force(path: &[(f64, f64)], y: f64) -> Option<f64> {
    let (first, last) = (path.first()?, path.last()?);
    if !(y >= first.0 && y <= last.0) {
        return None;
    }
    let i = path.partition_point(|p| p.0 < y);
    if i == 0 {
        return Some(first.1);
    }
    let (a, b) = (path[i - 1], path[i]);
    if b.0 > a.0 {
        Some(a.1 + (b.1 - a.1) * (y - a.0) / (b.0 - a.0))
    } else {
        Some(b.1)
    }
}

/// Samples of the model's pull-out path over a measured range.
const MODEL_SAMPLES: f64 = 2000.0;

fn compare(
    design: &Design,
    runs: &mut [RunAnalysis],
    eqs: &mut [MeasuredEquilibrium],
    opts: &AnalyzeOptions,
) -> Result<Model> {
    let lo = runs
        .iter()
        .filter_map(|r| r.y.first())
        .fold(f64::INFINITY, |a, &b| a.min(b));
    let hi = runs
        .iter()
        .filter_map(|r| r.y.last())
        .fold(f64::NEG_INFINITY, |a, &b| a.max(b));
    let mut curves = Vec::new();
    if lo < hi {
        for dir in [Direction::Out, Direction::In] {
            if runs.iter().any(|r| r.direction == dir) {
                let p = try_pullout(
                    design,
                    &PulloutOptions {
                        from: lo,
                        to: hi,
                        step: ((hi - lo) / MODEL_SAMPLES).max(1e-6),
                        reverse: dir == Direction::In,
                    },
                )?;
                curves.push((dir, p));
            }
        }
    }
    for run in runs.iter_mut() {
        let Some((_, p)) = curves.iter().find(|(d, _)| *d == run.direction) else {
            continue;
        };
        let mut path: Vec<(f64, f64)> = p.samples.iter().map(|s| (s.y, s.force)).collect();
        path.sort_by(|a, b| a.0.total_cmp(&b.0));
        let (mut sum, mut n) = (0.0, 0usize);
        for (&y, &f) in run.y.iter().zip(&run.force) {
            if opts.window.is_some_and(|w| !w.contains(y)) {
                continue;
            }
            if let Some(m) = model_force(&path, y) {
                sum += (f - m).powi(2);
                n += 1;
            }
        }
        run.rms = (n > 0).then(|| (sum / n as f64).sqrt());
    }
    let model_eqs: Vec<Equilibrium> = find_equilibria(design)
        .into_iter()
        .filter(|e| e.valid())
        .collect();
    let mut pairs: Vec<(f64, usize, usize)> = Vec::new();
    for (i, m) in eqs.iter().enumerate() {
        for (j, e) in model_eqs.iter().enumerate() {
            let d = (m.y_mean - e.y).abs();
            if m.stable == e.stable() && d <= opts.match_tolerance {
                pairs.push((d, i, j));
            }
        }
    }
    pairs.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut taken = vec![false; model_eqs.len()];
    for (_, i, j) in pairs {
        if eqs[i].model_y.is_none() && !taken[j] {
            eqs[i].model_y = Some(model_eqs[j].y);
            taken[j] = true;
        }
    }
    let range = opts.window.unwrap_or(Window { from: lo, to: hi });
    let unmatched = (0..model_eqs.len())
        .filter(|&j| !taken[j] && range.contains(model_eqs[j].y))
        .collect();
    Ok(Model {
        equilibria: model_eqs,
        unmatched,
        curves,
    })
}

/// Analyse the runs of one experiment on `design` (whose Fa, r1 and L0 enter Eq. 17, and which
/// `compare` runs the model on).
pub fn analyze(design: &Design, data: &Dataset, opts: &AnalyzeOptions) -> Result<Analysis> {
    opts.validate()?;
    let mut runs: Vec<RunAnalysis> = data
        .runs
        .par_iter()
        .map(|r| prepare(design, r, opts))
        .collect::<Result<_>>()?;
    let mut equilibria = match_runs(&mut runs, opts.match_tolerance);
    let model = if opts.compare {
        Some(compare(design, &mut runs, &mut equilibria, opts)?)
    } else {
        None
    };
    Ok(Analysis {
        options: *opts,
        runs,
        equilibria,
        skipped: data.skipped,
        model,
    })
}

/// One equilibrium in the `analyze --json` output.
#[derive(Debug, Clone, Serialize)]
pub struct EquilibriumJson {
    /// Mean position (mm).
    pub y_mean: f64,
    /// Standard deviation (mm), `null` when one run shows it.
    pub y_std: Option<f64>,
    /// Stable (the force rises through zero).
    pub stable: bool,
    /// In how many runs it was found.
    pub runs: usize,
    /// The model's matching equilibrium (mm), `null` without one; only with `--compare`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub model_y: Option<Option<f64>>,
}

/// One crossing of a run in the JSON output.
#[derive(Debug, Clone, Serialize)]
pub struct CrossingJson {
    /// Position (mm).
    pub y: f64,
    /// Stable.
    pub stable: bool,
    /// Index into `equilibria`.
    pub equilibrium: usize,
}

/// One run in the JSON output.
#[derive(Debug, Clone, Serialize)]
pub struct RunJson {
    /// `FILE` or `FILE#ID`.
    pub label: String,
    /// The file.
    pub file: String,
    /// The run id, `null` without a run column.
    pub run: Option<String>,
    /// Samples analysed (after merging equal positions).
    pub samples: usize,
    /// Samples merged into a neighbour at the same position.
    pub merged: usize,
    /// `out` (increasing Y) or `in`.
    pub direction: Direction,
    /// Lowest position (mm).
    pub y_from: f64,
    /// Highest position (mm).
    pub y_to: f64,
    /// Stage speed (mm/s) from the time column, `null` without one.
    pub speed: Option<f64>,
    /// Crossings inside the window.
    pub crossings: Vec<CrossingJson>,
    /// RMS difference from the model's force over the window (N); only with `--compare`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rms: Option<Option<f64>>,
}

/// The `analyze --json` object: `{"equilibria", "runs", "skipped_lines"}`.
#[derive(Debug, Clone, Serialize)]
pub struct AnalysisJson {
    /// The equilibria, by increasing mean position.
    pub equilibria: Vec<EquilibriumJson>,
    /// The runs.
    pub runs: Vec<RunJson>,
    /// Lines of the input files not used as samples (blank, comment, missing values).
    pub skipped_lines: usize,
}

impl Analysis {
    /// The JSON shape of `analyze --json`.
    pub fn to_json(&self) -> AnalysisJson {
        let compare = self.model.is_some();
        AnalysisJson {
            equilibria: self
                .equilibria
                .iter()
                .map(|e| EquilibriumJson {
                    y_mean: e.y_mean,
                    y_std: e.y_std,
                    stable: e.stable,
                    runs: e.runs(),
                    model_y: compare.then_some(e.model_y),
                })
                .collect(),
            runs: self
                .runs
                .iter()
                .map(|r| RunJson {
                    label: r.label.clone(),
                    file: r.file.display().to_string(),
                    run: r.id.clone(),
                    samples: r.y.len(),
                    merged: r.merged,
                    direction: r.direction,
                    y_from: r.y.first().copied().unwrap_or(f64::NAN),
                    y_to: r.y.last().copied().unwrap_or(f64::NAN),
                    speed: r.speed,
                    crossings: r
                        .crossings
                        .iter()
                        .map(|c| CrossingJson {
                            y: c.y,
                            stable: c.stable,
                            equilibrium: c.equilibrium,
                        })
                        .collect(),
                    rms: compare.then_some(r.rms),
                })
                .collect(),
            skipped_lines: self.skipped.total(),
        }
    }

    /// The human-readable report.
    pub fn table(&self, design: &Design) -> String {
        let mut s = String::new();
        let o = &self.options;
        let _ = writeln!(s, "design: {}", design.summary());
        let samples: usize = self.runs.iter().map(|r| r.y.len()).sum();
        let sk = &self.skipped;
        let _ = writeln!(
            s,
            "{} run(s), {samples} samples; {} line(s) skipped ({} blank, {} comment, {} with a missing value)",
            self.runs.len(),
            sk.total(),
            sk.blank,
            sk.comment,
            sk.missing
        );
        let smooth = if o.smooth > 1 {
            format!("running median of {} samples", o.smooth)
        } else {
            "none".to_string()
        };
        let window = o.window.map_or("all positions".to_string(), |w| {
            format!("{}:{} mm", w.from, w.to)
        });
        let _ = writeln!(
            s,
            "cross-talk k = {}{}, smoothing: {smooth}, precision ±{} N, window: {window}",
            o.crosstalk,
            if o.negate { " (force negated)" } else { "" },
            o.precision
        );
        if self.equilibria.is_empty() {
            let _ = writeln!(s, "no zero crossing of the force");
        } else {
            let compare = self.model.is_some();
            let _ = write!(
                s,
                "{:>2}  {:>11}  {:>8}  {:<9}  {:>4}",
                "#", "Y mean [mm]", "std [mm]", "stability", "runs"
            );
            if compare {
                let _ = write!(
                    s,
                    "  {:>10}  {:>9}  Table III form",
                    "model [mm]", "diff [mm]"
                );
            }
            let _ = writeln!(s);
            for (i, e) in self.equilibria.iter().enumerate() {
                let std = e.y_std.map_or("-".to_string(), |v| format!("{v:.2}"));
                let _ = write!(
                    s,
                    "{:>2}  {:>11.2}  {:>8}  {:<9}  {:>4}",
                    i + 1,
                    e.y_mean,
                    std,
                    if e.stable { "stable" } else { "unstable" },
                    format!("{}/{}", e.runs(), self.runs.len())
                );
                if compare {
                    let (m, d, form) = match e.model_y {
                        Some(m) => (
                            format!("{m:.2}"),
                            format!("{:+.2}", e.y_mean - m),
                            format!("{:.0} ({m:.1})", e.y_mean),
                        ),
                        None => (
                            "-".to_string(),
                            "-".to_string(),
                            format!("{:.0} (-)", e.y_mean),
                        ),
                    };
                    let _ = write!(s, "  {m:>10}  {d:>9}  {form}");
                }
                let _ = writeln!(s);
            }
        }
        if let Some(m) = &self.model {
            for &j in &m.unmatched {
                let e = &m.equilibria[j];
                let _ = writeln!(
                    s,
                    "model equilibrium not found in the data: Y = {:.2} mm ({}, {})",
                    e.y,
                    if e.stable() { "stable" } else { "unstable" },
                    e.state.name()
                );
            }
            for r in &self.runs {
                if let Some(rms) = r.rms {
                    let _ = writeln!(
                        s,
                        "RMS difference measured - model over the window, {}: {rms:.3} N",
                        r.label
                    );
                }
            }
        }
        s
    }
}
