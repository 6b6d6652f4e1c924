//! The subcommands of the binary, one file each: arguments, then a call into the library, then
//! output. Errors go back to `main`, which maps them to exit codes.

pub mod analyze;
pub mod close;
pub mod compare;
pub mod design;
pub mod draw;
pub mod equilibria;
pub mod export;
pub mod gripper;
pub mod landscape;
pub mod limits;
pub mod map;
pub mod pullout;
pub mod reproduce;
pub mod serve;
pub mod simulate;
pub mod sweep;
pub mod tolerance;

use std::io::Write as _;
use std::path::{Path, PathBuf};

use anyhow::Context as _;
use clap::Args;
use stablegrasp::finger::variants::Variant;
use stablegrasp::general::scan::GeneralParam;
use stablegrasp::general::{GeneralDesign, RawGeneral};
use stablegrasp::numerics::range::{DEFAULT_MAX_CELLS, DEFAULT_OBJECTS, check_size, parse_objects};
use stablegrasp::output::write::{Format, OutputSet, Report, to_stdout};
use stablegrasp::{Design, Param, RawDesign};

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

/// How a command writes its result: a table by default, JSON or CSV, to standard output or
/// to one file, and optionally a figure.
#[derive(Args, Debug, Clone)]
pub struct OutputArgs {
    /// Print one JSON value instead of a table.
    #[arg(long, conflicts_with = "csv")]
    pub json: bool,
    /// Print CSV (a header, then one row per record) instead of a table.
    #[arg(long)]
    pub csv: bool,
    /// Also draw the result to this SVG file.
    #[arg(long, value_name = "FILE.svg")]
    pub plot: Option<PathBuf>,
    /// Write the table, JSON or CSV to this file instead of standard output.
    #[arg(short = 'o', long = "output", value_name = "FILE")]
    pub output: Option<PathBuf>,
}

impl OutputArgs {
    /// The chosen format.
    pub fn format(&self) -> Format {
        if self.json {
            Format::Json
        } else if self.csv {
            Format::Csv
        } else {
            Format::Table
        }
    }

    /// Stage the figure (drawn by `svg`, whose failure names `--plot`), then write `report` to
    /// `--output` or standard output; the files of `set` appear only if everything succeeded.
    pub fn emit(
        &self,
        set: OutputSet,
        report: &dyn Report,
        svg: impl FnOnce() -> stablegrasp::Result<String>,
    ) -> anyhow::Result<()> {
        if let Some(path) = &self.plot {
            stage_svg(&set, path, "--plot", svg)?;
        }
        finish(set, report, self.format(), self.output.as_deref())
    }
}

/// Draw an SVG and stage it in `set` as `path`; a failure names the option and the file.
pub fn stage_svg(
    set: &OutputSet,
    path: &Path,
    option: &str,
    svg: impl FnOnce() -> stablegrasp::Result<String>,
) -> anyhow::Result<()> {
    let svg = svg().with_context(|| format!("{option} {}", path.display()))?;
    set.write_str(path, option, &svg)?;
    Ok(())
}

/// Write `report` to `output` (a file, staged with the others) or standard output, then commit
/// the files of `set` (before standard output, so that a reader closing the pipe early does
/// not lose them).
pub fn finish(
    set: OutputSet,
    report: &dyn Report,
    format: Format,
    output: Option<&Path>,
) -> anyhow::Result<()> {
    match output {
        Some(path) => {
            set.write(path, "--output", |w| report.write(format, w))?;
            set.commit()?;
        }
        None => {
            set.commit()?;
            to_stdout(|w| report.write(format, w))?;
        }
    }
    Ok(())
}

/// The cap on a command's grid (`--max-cells`), checked before anything is allocated.
#[derive(Args, Debug, Clone)]
pub struct SizeArgs {
    /// Largest grid or range to compute (cells, points, samples or designs); the default cap is
    /// in the README (10^6; 10^7 points for `landscape`).
    #[arg(long, value_name = "N")]
    pub max_cells: Option<u64>,
}

impl SizeArgs {
    /// The cap: `--max-cells` or `default`.
    pub fn cap(&self, default: u64) -> u64 {
        self.max_cells.unwrap_or(default)
    }

    /// Refuse a grid of `factors` larger than the cap (see [`check_size`]).
    pub fn check(&self, what: &str, unit: &str, factors: &[u64]) -> stablegrasp::Result<()> {
        check_size(what, unit, factors, self.cap(DEFAULT_MAX_CELLS))
    }
}

/// The objects of a command: the same option, syntax and default everywhere.
#[derive(Args, Debug, Clone)]
pub struct ObjectsArgs {
    /// Object radii [mm]: a list 20,40,55 or a range 15:35 (8 points; 15:35:N for N); default
    /// 20,40,55, or the design's Robj where it sets one.
    #[arg(long, value_name = "LIST|FROM:TO[:N]", allow_hyphen_values = true)]
    pub objects: Option<String>,
}

impl ObjectsArgs {
    /// The radii (mm), at most the cap of `size`. A design that sets Robj (in its file or by
    /// `--set`) is honoured when `--objects` is not given, and conflicts with it when it is:
    /// nothing the user set is silently overridden.
    pub fn values(&self, raw: &RawDesign, size: &SizeArgs) -> stablegrasp::Result<Vec<f64>> {
        let fixed = raw.explicit(Param::Robj);
        match (&self.objects, fixed) {
            (Some(text), Some(origin)) => Err(stablegrasp::Error::InvalidOption {
                option: "--objects".to_string(),
                value: text.clone(),
                reason: format!("sets the object radii, which {origin} fixes: drop one of them"),
            }),
            (Some(text), None) => parse_objects("--objects", text, size.cap(DEFAULT_MAX_CELLS)),
            (None, Some(origin)) => {
                let robj = Design::try_from(raw)?.robj();
                note(&format!("objects: Robj = {robj} mm from {origin}"));
                Ok(vec![robj])
            }
            (None, None) => parse_objects("--objects", DEFAULT_OBJECTS, DEFAULT_MAX_CELLS),
        }
    }
}

/// Refuse to scan a parameter that the design fixes: `flag` (e.g. `--over`) would override
/// the value the user set, so the two contradict each other.
pub fn not_fixed(raw: &RawDesign, param: Param, flag: &str) -> stablegrasp::Result<()> {
    raw.not_fixed(param, flag)
}

/// A line on standard error for people (a note beside the data); never fails.
pub fn note(text: &str) {
    let _ = writeln!(std::io::stderr(), "{text}");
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

/// A progress bar on standard error whenever it is a terminal (whatever standard output is);
/// hidden otherwise, so that logs and pipes stay clean.
pub fn progress_bar(len: u64, what: &str) -> indicatif::ProgressBar {
    use std::io::IsTerminal;
    if std::io::stderr().is_terminal() {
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

/// A spinner with the elapsed time on standard error whenever it is a terminal, for a run whose
/// steps cannot be counted; hidden otherwise.
pub fn spinner(what: &str) -> indicatif::ProgressBar {
    use std::io::IsTerminal;
    if std::io::stderr().is_terminal() {
        let bar = indicatif::ProgressBar::new_spinner();
        if let Ok(style) = indicatif::ProgressStyle::with_template("{spinner} {msg} ({elapsed})") {
            bar.set_style(style);
        }
        bar.set_message(what.to_string());
        bar.enable_steady_tick(std::time::Duration::from_millis(120));
        bar
    } else {
        indicatif::ProgressBar::hidden()
    }
}

/// The design file when it is in the general form of docs/general-model.md.
pub fn general_file(design: &DesignArgs) -> Option<&Path> {
    design
        .design
        .as_deref()
        .filter(|p| equilibria::is_general(p))
}

/// A general design as read with its `--set PATH=VALUE` overrides applied, before checks.
pub fn general_raw(file: &Path, design: &DesignArgs) -> stablegrasp::Result<RawGeneral> {
    let mut raw = RawGeneral::from_file(file)?;
    for s in &design.sets {
        raw.apply_set(s)?;
    }
    Ok(raw)
}

/// Refuse to scan a path of a general design that a `--set` fixes (the scan would override it).
pub fn general_not_fixed(
    design: &DesignArgs,
    param: &GeneralParam,
    flag: &str,
) -> stablegrasp::Result<()> {
    match design.sets.iter().find(|s| {
        s.split_once('=')
            .is_some_and(|(k, _)| k.trim() == param.path())
    }) {
        Some(set) => Err(stablegrasp::Error::InvalidOption {
            option: flag.to_string(),
            value: param.path().to_string(),
            reason: format!("scans a value that `--set {set}` fixes: drop one of them"),
        }),
        None => Ok(()),
    }
}

/// The objects of a command on a general design, each with where it came from: `--objects`
/// replaces the file's Robj (the general form always names one) but conflicts with a
/// `--set Robj=...`; without it, the design's own Robj (and a note says so).
pub fn general_objects(
    objects: &ObjectsArgs,
    design: &DesignArgs,
    raw: &RawGeneral,
    size: &SizeArgs,
) -> stablegrasp::Result<Vec<(f64, stablegrasp::Origin)>> {
    let robj = GeneralParam::parse(raw, "--objects", "Robj", "Robj")?;
    match &objects.objects {
        Some(text) => {
            general_not_fixed(design, &robj, "--objects")?;
            let origin = stablegrasp::Origin::flag("--objects", text);
            Ok(
                parse_objects("--objects", text, size.cap(DEFAULT_MAX_CELLS))?
                    .into_iter()
                    .map(|r| (r, origin.clone()))
                    .collect(),
            )
        }
        None => {
            let checked = GeneralDesign::try_from(raw)?;
            let origin = raw
                .robj
                .as_ref()
                .map_or(stablegrasp::Origin::Program, |r| r.origin.clone());
            note(&format!(
                "objects: Robj = {} mm from {origin}",
                checked.robj
            ));
            Ok(vec![(checked.robj, origin)])
        }
    }
}

/// Refuse an option a general design does not take yet, naming it.
pub fn not_for_general(option: &str, given: bool, hint: &str) -> stablegrasp::Result<()> {
    if given {
        return Err(stablegrasp::Error::InvalidOption {
            option: option.to_string(),
            value: "with a general design".to_string(),
            reason: format!("is not supported for a design in the general form{hint}"),
        });
    }
    Ok(())
}
