//! `stablegrasp gripper ...`: the two-finger gripper (equilibria, the Section II.A sweep, the
//! pull-out curve, the quality of its grasps).

use std::path::{Path, PathBuf};

use anyhow::Context;
use clap::{Args, Subcommand};
use stablegrasp::Error;
use stablegrasp::error::Origin;
use stablegrasp::finger::design::{Design, Param, RawDesign};
use stablegrasp::general::GeneralDesign;
use stablegrasp::gripper::equilibrium::GripperEquilibrium;
use stablegrasp::gripper::general::{
    GeneralGripper, GeneralGripperEquilibrium, find_general_gripper_equilibria,
};
use stablegrasp::gripper::map::{MapSpec, class_map_svg};
use stablegrasp::gripper::model::GripperModel;
use stablegrasp::gripper::pullout::{PulloutSpec, pullout};
use stablegrasp::gripper::quality::{
    DEFAULT_DIRECTIONS, PolarHolding, check_directions, grasp_qualities, relaxed_grasp_qualities,
};
use stablegrasp::gripper::report::{
    GeneralGripperPulloutReport, GeneralGripperQualityReport, GeneralGripperReport,
    GripperQualityReport,
};
use stablegrasp::gripper::sweep::{Range, SweepParam, SweepSpec, run_sweep};
use stablegrasp::gripper::{Gripper, Side, find_gripper_equilibria};
use stablegrasp::numerics::range::{DEFAULT_MAX_GRIPPER_DESIGNS, check_size};
use stablegrasp::output::draw::{ContactMark, GeneralFingerPose, general_scene_svg};
use stablegrasp::output::draw::{FingerPose, scene_svg};
use stablegrasp::output::figures::polar_chart;
use stablegrasp::output::plot::line_chart_svg;
use stablegrasp::output::reports::{
    GripperEquilibriaReport, GripperPulloutReport, GripperSweepReport, gripper_pullout_chart,
};
use stablegrasp::output::write::{Format, OutputSet, Report, write_atomic};

use super::{DesignArgs, OutputArgs, SizeArgs, finish, spinner, stage_svg};

/// The two-finger gripper: a left finger and its mirror image, the object free in x and y.
#[derive(Args, Debug)]
pub struct GripperArgs {
    #[command(subcommand)]
    command: GripperCommand,
}

#[derive(Subcommand, Debug)]
enum GripperCommand {
    /// Every equilibrium of the gripper (symmetric and asymmetric), with the full Hessian.
    Equilibria(EquilibriaArgs),
    /// Classify the Section II.A reference gripper over a grid of designs.
    Sweep(SweepArgs),
    /// The pull-out curve along y with the object free to slide in x.
    Pullout(PulloutArgs),
    /// A to-scale drawing of both fingers and the object at an equilibrium.
    Draw(DrawArgs),
    /// Each stable grasp's 2×2 stiffness and its holding force in every direction of the plane.
    Quality(QualityArgs),
}

#[derive(Args, Debug)]
struct QualityArgs {
    #[command(flatten)]
    design: GripperDesignArgs,
    /// Number of directions α = 360° k / N of the disturbance (1 to 3600).
    #[arg(long, value_name = "N", default_value_t = DEFAULT_DIRECTIONS)]
    directions: usize,
    /// `--plot`: the polar holding force P(α) of every stable grasp.
    #[command(flatten)]
    output: OutputArgs,
}

#[derive(Args, Debug)]
struct DrawArgs {
    #[command(flatten)]
    design: GripperDesignArgs,
    /// Draw the N-th equilibrium of `gripper equilibria` (default: the first stable grasp, else
    /// the first equilibrium).
    #[arg(long, value_name = "N")]
    equilibrium: Option<usize>,
    /// The SVG file to write.
    #[arg(short = 'o', long = "output", alias = "out", value_name = "FILE.svg")]
    output: PathBuf,
}

/// Both fingers' designs: `--design` and `--set` apply to both, `--left-set` and `--right-set`
/// to one finger.
#[derive(Args, Debug, Clone)]
struct GripperDesignArgs {
    #[command(flatten)]
    design: DesignArgs,
    /// Override one parameter of the left finger only, e.g. --left-set Rph=90 (repeatable).
    #[arg(long = "left-set", value_name = "KEY=VALUE")]
    left_sets: Vec<String>,
    /// Override one parameter of the right finger only (repeatable).
    #[arg(long = "right-set", value_name = "KEY=VALUE")]
    right_sets: Vec<String>,
    /// The left finger's design file (paper parameters or the general form of GENERAL.md);
    /// default `--design`.
    #[arg(long, value_name = "FILE")]
    left: Option<PathBuf>,
    /// The right finger's design file (in its own, mirrored, frame); default `--design`.
    #[arg(long, value_name = "FILE")]
    right: Option<PathBuf>,
}

impl GripperDesignArgs {
    /// Whether the fingers go through the general model: a general design file, or a design
    /// per finger (`--left`, `--right`; a paper one converted by `GeneralDesign::from_paper`).
    fn is_general(&self) -> bool {
        let general = |p: &Option<PathBuf>| p.as_deref().is_some_and(super::equilibria::is_general);
        self.left.is_some() || self.right.is_some() || general(&self.design.design)
    }

    /// The gripper of two general fingers, when [`Self::is_general`].
    fn general(&self) -> stablegrasp::Result<Option<GeneralGripper>> {
        if !self.is_general() {
            return Ok(None);
        }
        let (l, _) = self.side(self.left.as_deref(), "--left-set", &self.left_sets)?;
        let (r, origin) = self.side(self.right.as_deref(), "--right-set", &self.right_sets)?;
        GeneralGripper::try_new(l, r, origin).map(Some)
    }

    /// One finger: its file (else `--design`, else the paper's default finger), `--set`, then its
    /// own `--left-set` / `--right-set`; with where its Robj came from.
    fn side(
        &self,
        file: Option<&Path>,
        flag: &str,
        sets: &[String],
    ) -> stablegrasp::Result<(GeneralDesign, Origin)> {
        let file = file.or(self.design.design.as_deref());
        fn split_at_eq<'s>(arg: &'s str, flag: &str) -> stablegrasp::Result<(&'s str, &'s str)> {
            arg.split_once('=').ok_or_else(|| Error::InvalidOption {
                option: flag.to_string(),
                value: arg.to_string(),
                reason: format!("expected KEY=VALUE, e.g. {flag} phalanx.2.max=0.6"),
            })
        }
        let split = |arg| split_at_eq(arg, flag);
        let origin = |arg: &str| Origin::Flag {
            flag: flag.to_string(),
            arg: arg.to_string(),
        };
        match file.filter(|p| super::equilibria::is_general(p)) {
            Some(path) => {
                let mut raw = super::general_raw(path, &self.design)?;
                for arg in sets {
                    let (k, v) = split(arg)?;
                    raw.apply_setting(k, v, origin(arg))?;
                }
                let o = raw
                    .robj
                    .as_ref()
                    .map_or(Origin::Program, |r| r.origin.clone());
                Ok((GeneralDesign::try_from(&raw)?, o))
            }
            None => {
                let mut raw = RawDesign::from_sources(file, &self.design.sets)?;
                for arg in sets {
                    let (k, v) = split(arg)?;
                    raw.apply_setting(k, v, origin(arg))?;
                }
                let o = raw.get(Param::Robj).origin.clone();
                Ok((GeneralDesign::from_paper(&Design::try_from(&raw)?), o))
            }
        }
    }

    fn load(&self) -> stablegrasp::Result<Gripper> {
        if self.is_general() {
            let value = [&self.left, &self.right, &self.design.design]
                .into_iter()
                .flatten()
                .next()
                .map_or("-".to_string(), |p| p.display().to_string());
            return Err(Error::InvalidOption {
                option: "--design".to_string(),
                value,
                reason: "is a general finger design (or --left/--right was given): this command reads the paper form only".to_string(),
            });
        }
        Gripper::from_sources(
            self.design.design.as_deref(),
            &self.design.sets,
            &self.left_sets,
            &self.right_sets,
        )
    }
}

#[derive(Args, Debug)]
struct EquilibriaArgs {
    #[command(flatten)]
    design: GripperDesignArgs,
    /// `--plot` draws both fingers at the first stable grasp (else the first equilibrium), as
    /// `gripper draw` does.
    #[command(flatten)]
    output: OutputArgs,
}

#[derive(Args, Debug)]
struct SweepArgs {
    /// A swept parameter, NAME=a:b:N with NAME one of L0, L1 (mm), ratio (r2/r1); N >= 2 values
    /// from a to b. Repeatable; a parameter not given keeps the paper's range (L0=10:80:8,
    /// L1=40:120:9, ratio=0.2:0.8:7).
    #[arg(long = "over", value_name = "NAME=a:b:N", allow_hyphen_values = true)]
    over: Vec<String>,
    /// Print one JSON object (counts and every design, on one line) instead of the table.
    #[arg(long)]
    json: bool,
    /// Print every design as CSV instead of the table. (Deprecated: `--csv FILE` writes the CSV
    /// to FILE beside the table; use `--csv -o FILE`.)
    #[arg(long, value_name = "FILE", num_args = 0..=1, conflicts_with = "json")]
    csv: Option<Option<PathBuf>>,
    /// Draw an SVG map of the classes to this file.
    #[arg(long, alias = "map", value_name = "FILE.svg")]
    plot: Option<PathBuf>,
    /// Write the table, JSON or CSV to this file instead of standard output.
    #[arg(short = 'o', long = "output", value_name = "FILE")]
    output: Option<PathBuf>,
    /// The map's two axes, e.g. L0,L1 or L1,ratio.
    #[arg(long, value_name = "X,Y", default_value = "L0,L1")]
    map_axes: String,
    /// The value of the third parameter in the map (the nearest swept value; default: the middle).
    #[arg(long, value_name = "VALUE", allow_negative_numbers = true)]
    map_at: Option<f64>,
    /// Number of threads (default: all cores).
    #[arg(long, value_name = "N")]
    threads: Option<usize>,
    /// Largest number of designs (default 10^6; at most 4·10^6).
    #[arg(long, value_name = "N")]
    max_cells: Option<u64>,
    /// Not accepted: the sweep is the paper's Section II.A sweep of its reference finger's
    /// parameters (given to say so clearly).
    #[arg(long, value_name = "FILE", hide = true)]
    design: Option<PathBuf>,
    /// Not accepted (see `--design`).
    #[arg(long, value_name = "FILE", hide = true)]
    left: Option<PathBuf>,
    /// Not accepted (see `--design`).
    #[arg(long, value_name = "FILE", hide = true)]
    right: Option<PathBuf>,
}

#[derive(Args, Debug)]
struct PulloutArgs {
    #[command(flatten)]
    design: GripperDesignArgs,
    /// First object position Y (mm); default 44, or Robj + 5 for a large object.
    #[arg(long, value_name = "MM", allow_negative_numbers = true)]
    from: Option<f64>,
    /// Last object position Y (mm); default the reach L1 + L2 + Robj.
    #[arg(long, value_name = "MM", allow_negative_numbers = true)]
    to: Option<f64>,
    /// Distance between samples (mm) [default: 1].
    #[arg(
        long,
        value_name = "MM",
        allow_negative_numbers = true,
        conflicts_with = "samples"
    )]
    step: Option<f64>,
    /// Deprecated: the number of samples; use --step.
    #[arg(long, value_name = "N", hide = true)]
    samples: Option<usize>,
    /// `--plot`: the pull-out force against Y.
    #[command(flatten)]
    output: OutputArgs,
    #[command(flatten)]
    size: SizeArgs,
}

/// Run the command.
pub fn run(args: &GripperArgs) -> anyhow::Result<()> {
    match &args.command {
        GripperCommand::Equilibria(a) => equilibria(a),
        GripperCommand::Sweep(a) => sweep(a),
        GripperCommand::Pullout(a) => pull(a),
        GripperCommand::Draw(a) => draw(a),
        GripperCommand::Quality(a) => quality(a),
    }
}

fn quality(args: &QualityArgs) -> anyhow::Result<()> {
    check_directions(args.directions)?;
    if let Some(g) = args.design.general()? {
        let bar = spinner("gripper quality");
        let grasps = relaxed_grasp_qualities(&g, args.directions)?;
        bar.finish_and_clear();
        let report = GeneralGripperQualityReport {
            gripper: &g,
            directions: args.directions,
            grasps: &grasps,
        };
        return args.output.emit(OutputSet::new(), &report, || {
            let curves: Vec<(String, &PolarHolding)> = grasps
                .iter()
                .map(|q| {
                    (
                        grasp_label(q.grasp.index, q.grasp.held.x, q.grasp.held.y),
                        &q.holding,
                    )
                })
                .collect();
            polar_plot(&curves)
        });
    }
    let g = args.design.load()?;
    let bar = spinner("gripper quality");
    let grasps = grasp_qualities(&g, args.directions)?;
    bar.finish_and_clear();
    let report = GripperQualityReport {
        gripper: &g,
        directions: args.directions,
        grasps: &grasps,
    };
    args.output.emit(OutputSet::new(), &report, || {
        let curves: Vec<(String, &PolarHolding)> = grasps
            .iter()
            .map(|q| {
                (
                    grasp_label(q.index, q.equilibrium.x, q.equilibrium.y),
                    &q.holding,
                )
            })
            .collect();
        polar_plot(&curves)
    })
}

/// The legend of one grasp's polar curve.
fn grasp_label(index: usize, x: f64, y: f64) -> String {
    format!("P(α), grasp {} at X = {x:.1}, Y = {y:.1} mm", index + 1)
}

/// The polar holding-force chart of the grasps, or an error naming `--plot` without one.
fn polar_plot(curves: &[(String, &PolarHolding)]) -> stablegrasp::Result<String> {
    if curves.is_empty() {
        return Err(Error::InvalidOption {
            option: "--plot".to_string(),
            value: "-".to_string(),
            reason: "the gripper has no stable precision grasp (nor another stable grasp with the object free) to draw".to_string(),
        });
    }
    polar_chart(
        "Gripper holding force by direction (object free in x and y)",
        curves,
    )
}

fn draw(args: &DrawArgs) -> anyhow::Result<()> {
    if let Some(g) = args.design.general()? {
        let eqs = find_general_gripper_equilibria(&g);
        let svg = general_scene(&g, &eqs, args.equilibrium)
            .with_context(|| format!("--output {}", args.output.display()))?;
        write_atomic(&args.output, |w| w.write_all(svg.as_bytes()))?;
        return Ok(());
    }
    let g = args.design.load()?;
    let svg = scene(&g, &find_gripper_equilibria(&g), args.equilibrium)
        .with_context(|| format!("--output {}", args.output.display()))?;
    write_atomic(&args.output, |w| w.write_all(svg.as_bytes()))?;
    Ok(())
}

/// The 0-based index of the equilibrium `--equilibrium n` names among `len` (1-based), or by
/// default the one `default` finds, else the first; an error if there is none or `n` is out of
/// range.
fn pick(
    len: usize,
    n: Option<usize>,
    default: impl FnOnce() -> Option<usize>,
) -> stablegrasp::Result<usize> {
    let invalid = |value: String, reason: String| Error::InvalidOption {
        option: "--equilibrium".to_string(),
        value,
        reason,
    };
    if len == 0 {
        return Err(invalid(
            "-".into(),
            "the gripper has no equilibrium to draw".into(),
        ));
    }
    match n {
        Some(n) if n >= 1 && n <= len => Ok(n - 1),
        Some(n) => {
            let reason = format!("must be between 1 and {len} (the gripper's equilibria)");
            Err(invalid(n.to_string(), reason))
        }
        None => Ok(default().unwrap_or(0)),
    }
}

/// Both fingers and the object at the `n`-th equilibrium (1-based; default the first stable
/// grasp, else the first), as SVG.
fn scene(g: &Gripper, eqs: &[GripperEquilibrium], n: Option<usize>) -> stablegrasp::Result<String> {
    let index = pick(eqs.len(), n, || {
        eqs.iter().position(|e| e.is_stable_grasp())
    })?;
    let e = &eqs[index];
    let finger = |at: &stablegrasp::gripper::equilibrium::FingerAt, design, mirrored| FingerPose {
        design,
        theta1: at.theta1,
        theta2: at.theta2,
        contact_force: Some(at.contact_force),
        mirrored,
    };
    let fingers = [
        finger(&e.left, g.left(), false),
        finger(&e.right, g.right(), true),
    ];
    let kind = if e.stable() { "stable" } else { "unstable" };
    let valid = if e.valid() { "valid" } else { "invalid" };
    let caption = format!(
        "gripper equilibrium {} ({kind}, {valid}) at X = {:.1}, Y = {:.1} mm",
        index + 1,
        e.x,
        e.y
    );
    scene_svg(&caption, &fingers, (e.x, e.y), g.robj())
}

/// Both general fingers and the object at the `n`-th equilibrium (1-based; default the first
/// valid stable one, else the first), as SVG.
fn general_scene(
    g: &GeneralGripper,
    eqs: &[GeneralGripperEquilibrium],
    n: Option<usize>,
) -> stablegrasp::Result<String> {
    let index = pick(eqs.len(), n, || {
        eqs.iter().position(|e| e.valid() && e.stable())
    })?;
    let e = &eqs[index];
    let fingers: Vec<GeneralFingerPose> = e
        .fingers
        .iter()
        .map(|f| {
            let mut contacts: Vec<ContactMark> = f
                .contacts
                .iter()
                .map(|c| ContactMark {
                    candidate: c.candidate,
                    force: Some(c.force),
                })
                .collect();
            if f.side == Side::Left
                && let Some(p) = e.palm
            {
                contacts.push(ContactMark {
                    candidate: stablegrasp::general::model::Candidate::Palm,
                    force: Some(p),
                });
            }
            GeneralFingerPose {
                design: g.finger(f.side),
                angles: f.angles.clone(),
                contacts,
                mirrored: f.side == Side::Right,
            }
        })
        .collect();
    let kind = if e.stable() { "stable" } else { "unstable" };
    let valid = if e.valid() { "valid" } else { "invalid" };
    let caption = format!(
        "gripper equilibrium {} ({kind}, {valid}) at X = {:.1}, Y = {:.1} mm",
        index + 1,
        e.x,
        e.y
    );
    general_scene_svg(&caption, &fingers, (e.x, e.y), g.robj())
}

fn equilibria(args: &EquilibriaArgs) -> anyhow::Result<()> {
    if let Some(g) = args.design.general()? {
        let bar = spinner("gripper equilibria");
        let eqs = find_general_gripper_equilibria(&g);
        bar.finish_and_clear();
        let report = GeneralGripperReport {
            gripper: &g,
            equilibria: &eqs,
        };
        return args
            .output
            .emit(OutputSet::new(), &report, || general_scene(&g, &eqs, None));
    }
    let g = args.design.load()?;
    let eqs = find_gripper_equilibria(&g);
    let report = GripperEquilibriaReport {
        gripper: &g,
        equilibria: &eqs,
    };
    args.output
        .emit(OutputSet::new(), &report, || scene(&g, &eqs, None))
}

fn map_spec(args: &SweepArgs) -> stablegrasp::Result<MapSpec> {
    let bad = |reason: &str| Error::InvalidOption {
        option: "--map-axes".to_string(),
        value: args.map_axes.clone(),
        reason: reason.to_string(),
    };
    let (a, b) = args
        .map_axes
        .split_once(',')
        .ok_or_else(|| bad("expected two parameters X,Y, e.g. L0,L1"))?;
    let param = |s: &str| {
        SweepParam::from_name(s.trim()).ok_or_else(|| {
            bad(&format!(
                "unknown parameter `{}` (known: L0, L1, ratio)",
                s.trim()
            ))
        })
    };
    MapSpec::try_new(param(a)?, param(b)?, args.map_at)
}

fn sweep(args: &SweepArgs) -> anyhow::Result<()> {
    for (option, file) in [
        ("--design", &args.design),
        ("--left", &args.left),
        ("--right", &args.right),
    ] {
        if let Some(file) = file {
            return Err(Error::InvalidOption {
                option: option.to_string(),
                value: file.display().to_string(),
                reason: "`gripper sweep` is the paper's Section II.A sweep of its reference finger's parameters (L0, L1, r2/r1, with --over) and takes no design file, paper or general; for general fingers use `gripper equilibria`, `gripper pullout` or `gripper quality` with --left/--right or --design".to_string(),
            }
            .into());
        }
    }
    let ranges = args
        .over
        .iter()
        .map(|s| Range::parse(s))
        .collect::<stablegrasp::Result<Vec<_>>>()?;
    // The size first (a parameter not given keeps the paper's range), then the library's checks.
    let paper = SweepSpec::paper(8, 9, 7);
    let n = |p: SweepParam| {
        ranges
            .iter()
            .find(|r| r.param == p)
            .map_or(paper.range(p).n, |r| r.n) as u64
    };
    check_size(
        "the gripper sweep (L0 × L1 × ratio)",
        "designs",
        &[n(SweepParam::L0), n(SweepParam::L1), n(SweepParam::Ratio)],
        args.max_cells.unwrap_or(DEFAULT_MAX_GRIPPER_DESIGNS),
    )?;
    let spec = SweepSpec::try_from_ranges(&ranges)?;
    let map = args.plot.as_ref().map(|_| map_spec(args)).transpose()?;
    if args.threads == Some(0) {
        return Err(Error::InvalidOption {
            option: "--threads".to_string(),
            value: "0".to_string(),
            reason: "must be at least 1".to_string(),
        }
        .into());
    }
    let bar = spinner("gripper sweep");
    let result = match args.threads {
        None => run_sweep(&spec),
        Some(n) => rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .context("cannot start the thread pool")?
            .install(|| run_sweep(&spec)),
    };
    bar.finish_and_clear();
    let report = GripperSweepReport { result: &result };
    let set = OutputSet::new();
    // The deprecated `--csv FILE`: the CSV to FILE, the table (or JSON) to the output.
    let csv_file = args.csv.as_ref().and_then(Option::as_ref);
    if let Some(path) = csv_file {
        set.write(path, "--csv", |w| report.write_csv(w))?;
    }
    if let (Some(path), Some(spec)) = (&args.plot, &map) {
        stage_svg(&set, path, "--plot", || class_map_svg(&result, spec))?;
    }
    let format = if args.json {
        Format::Json
    } else if args.csv.is_some() && csv_file.is_none() {
        Format::Csv
    } else {
        Format::Table
    };
    let mut notes = Vec::new();
    if format == Format::Table {
        if let Some(path) = csv_file {
            notes.push(format!("designs written to {}", path.display()));
        }
        if let Some(path) = &args.plot {
            notes.push(format!("class map written to {}", path.display()));
        }
    }
    let with_notes = WithNotes {
        report: &report,
        notes,
    };
    finish(set, &with_notes, format, args.output.as_deref())
}

/// A report followed, in its table only, by lines saying where files went.
struct WithNotes<'a> {
    report: &'a dyn Report,
    notes: Vec<String>,
}

impl Report for WithNotes<'_> {
    fn write_table(&self, w: &mut dyn std::io::Write) -> std::io::Result<()> {
        self.report.write_table(w)?;
        for n in &self.notes {
            writeln!(w, "{n}")?;
        }
        Ok(())
    }

    fn write_json(&self, w: &mut dyn std::io::Write) -> std::io::Result<()> {
        self.report.write_json(w)
    }

    fn write_csv(&self, w: &mut dyn std::io::Write) -> std::io::Result<()> {
        self.report.write_csv(w)
    }
}

fn pull(args: &PulloutArgs) -> anyhow::Result<()> {
    if let Some(g) = args.design.general()? {
        let spec = pullout_spec(args, &g)?;
        let bar = spinner("gripper pullout");
        let p = pullout(&g, &spec);
        bar.finish_and_clear();
        let report = GeneralGripperPulloutReport {
            gripper: &g,
            pullout: &p,
        };
        return args.output.emit(OutputSet::new(), &report, || {
            line_chart_svg(&gripper_pullout_chart(
                "Gripper pull-out force, general fingers (object free in x)",
                &p,
            ))
        });
    }
    let g = args.design.load()?;
    let spec = pullout_spec(args, &g)?;
    let p = pullout(&g, &spec);
    let report = GripperPulloutReport {
        gripper: &g,
        pullout: &p,
    };
    args.output.emit(OutputSet::new(), &report, || {
        line_chart_svg(&gripper_pullout_chart(
            "Gripper pull-out force (object free in x)",
            &p,
        ))
    })
}

/// The pull-out's samples from `--from`, `--to`, `--step` (or the deprecated `--samples`) and
/// the gripper's default range.
fn pullout_spec<G: GripperModel>(args: &PulloutArgs, g: &G) -> anyhow::Result<PulloutSpec> {
    let d = g.default_pullout();
    let from = args.from.unwrap_or(d.from);
    let mut to = args.to.unwrap_or(d.to.max(from + 1.0));
    let samples = match (args.samples, args.step) {
        (Some(n), _) => n,
        (None, step) => {
            let step = step.unwrap_or(1.0);
            if !(step > 0.0 && step.is_finite()) {
                return Err(Error::InvalidOption {
                    option: "--step".to_string(),
                    value: step.to_string(),
                    reason: "must be a positive finite distance (mm)".to_string(),
                }
                .into());
            }
            // Validates --from and --to before they are used in a count.
            PulloutSpec::try_new(from, to, 2)?;
            // A whole number of steps (within rounding: 0.3 / 0.1 is 2.9999999999999996).
            let n = ((to - from) / step + 1e-9).floor() + 1.0;
            args.size.check(
                "the gripper pull-out",
                "samples",
                &[n.min(u64::MAX as f64) as u64],
            )?;
            let n = n as usize;
            to = from + (n.max(2) - 1) as f64 * step;
            n.max(2)
        }
    };
    args.size
        .check("the gripper pull-out", "samples", &[samples as u64])?;
    Ok(PulloutSpec::try_new(from, to, samples)?)
}
