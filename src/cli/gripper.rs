//! `stablegrasp gripper ...`: the two-finger gripper (equilibria, the Section II.A sweep, the
//! pull-out curve).

use std::io::Write;
use std::path::PathBuf;

use anyhow::Context;
use clap::{Args, Subcommand};
use stablegrasp::Error;
use stablegrasp::gripper::map::{MapSpec, write_class_map};
use stablegrasp::gripper::pullout::{PulloutSpec, pullout};
use stablegrasp::gripper::report::{
    GripperEquilibriaJson, PulloutJson, SweepJson, equilibria_table, pullout_csv, pullout_table,
    sweep_table,
};
use stablegrasp::gripper::sweep::{Range, SweepParam, SweepSpec, run_sweep, write_csv};
use stablegrasp::gripper::{Gripper, find_gripper_equilibria};
use stablegrasp::output::draw::{FingerPose, scene_svg};
use stablegrasp::output::plot::write_file;

use super::DesignArgs;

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
    #[arg(long, short, value_name = "FILE.svg")]
    out: PathBuf,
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
}

impl GripperDesignArgs {
    fn load(&self) -> stablegrasp::Result<Gripper> {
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
    /// Print one JSON object instead of a table.
    #[arg(long)]
    json: bool,
}

#[derive(Args, Debug)]
struct SweepArgs {
    /// A swept parameter, NAME=a:b:N with NAME one of L0, L1 (mm), ratio (r2/r1); N >= 2 values
    /// from a to b. Repeatable; a parameter not given keeps the paper's range (L0=10:80:8,
    /// L1=40:120:9, ratio=0.2:0.8:7).
    #[arg(long = "over", value_name = "NAME=a:b:N")]
    over: Vec<String>,
    /// Print one JSON object (counts and every design) instead of the table.
    #[arg(long)]
    json: bool,
    /// Write every design to this CSV file.
    #[arg(long, value_name = "FILE")]
    csv: Option<PathBuf>,
    /// Write an SVG map of the classes to this file.
    #[arg(long, value_name = "FILE")]
    map: Option<PathBuf>,
    /// The map's two axes, e.g. L0,L1 or L1,ratio.
    #[arg(long, value_name = "X,Y", default_value = "L0,L1")]
    map_axes: String,
    /// The value of the third parameter in the map (the nearest swept value; default: the middle).
    #[arg(long, value_name = "VALUE")]
    map_at: Option<f64>,
    /// Number of threads (default: all cores).
    #[arg(long, value_name = "N")]
    threads: Option<usize>,
}

#[derive(Args, Debug)]
struct PulloutArgs {
    #[command(flatten)]
    design: GripperDesignArgs,
    /// First object position Y (mm); default 44, or Robj + 5 for a large object.
    #[arg(long, value_name = "MM")]
    from: Option<f64>,
    /// Last object position Y (mm); default the reach L1 + L2 + Robj.
    #[arg(long, value_name = "MM")]
    to: Option<f64>,
    /// Number of samples (default: 1 mm steps).
    #[arg(long, value_name = "N")]
    samples: Option<usize>,
    /// Print one JSON object instead of a table.
    #[arg(long, conflicts_with = "csv")]
    json: bool,
    /// Print the samples as CSV instead of a table.
    #[arg(long)]
    csv: bool,
}

/// Run the command.
pub fn run(args: &GripperArgs) -> anyhow::Result<()> {
    match &args.command {
        GripperCommand::Equilibria(a) => equilibria(a),
        GripperCommand::Sweep(a) => sweep(a),
        GripperCommand::Pullout(a) => pull(a),
        GripperCommand::Draw(a) => draw(a),
    }
}

fn draw(args: &DrawArgs) -> anyhow::Result<()> {
    let g = args.design.load()?;
    let eqs = find_gripper_equilibria(&g);
    let invalid = |value: String, reason: String| Error::InvalidOption {
        option: "--equilibrium".to_string(),
        value,
        reason,
    };
    if eqs.is_empty() {
        return Err(invalid("-".into(), "the gripper has no equilibrium to draw".into()).into());
    }
    let index = match args.equilibrium {
        Some(n) if n >= 1 && n <= eqs.len() => n - 1,
        Some(n) => {
            let reason = format!(
                "must be between 1 and {} (the gripper's equilibria)",
                eqs.len()
            );
            return Err(invalid(n.to_string(), reason).into());
        }
        None => eqs.iter().position(|e| e.is_stable_grasp()).unwrap_or(0),
    };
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
    write_file(
        &args.out,
        &scene_svg(&caption, &fingers, (e.x, e.y), g.robj())?,
    )?;
    Ok(())
}

fn equilibria(args: &EquilibriaArgs) -> anyhow::Result<()> {
    let g = args.design.load()?;
    let eqs = find_gripper_equilibria(&g);
    if args.json {
        let report = GripperEquilibriaJson::new(&g, &eqs);
        println!("{}", serde_json::to_string_pretty(&report)?);
    } else {
        print!("{}", equilibria_table(&g, &eqs));
    }
    Ok(())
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
    let ranges = args
        .over
        .iter()
        .map(|s| Range::parse(s))
        .collect::<stablegrasp::Result<Vec<_>>>()?;
    let spec = SweepSpec::try_from_ranges(&ranges)?;
    let map = args.map.as_ref().map(|_| map_spec(args)).transpose()?;
    let result = match args.threads {
        None => run_sweep(&spec),
        Some(n) => {
            if n == 0 {
                return Err(Error::InvalidOption {
                    option: "--threads".to_string(),
                    value: n.to_string(),
                    reason: "must be at least 1".to_string(),
                }
                .into());
            }
            rayon::ThreadPoolBuilder::new()
                .num_threads(n)
                .build()
                .context("cannot start the thread pool")?
                .install(|| run_sweep(&spec))
        }
    };
    if let Some(path) = &args.csv {
        let file = std::fs::File::create(path).map_err(|source| Error::WriteFile {
            path: path.clone(),
            source,
        })?;
        let mut w = std::io::BufWriter::new(file);
        write_csv(&result, &mut w)
            .and_then(|()| w.flush())
            .map_err(|source| Error::WriteFile {
                path: path.clone(),
                source,
            })?;
    }
    if let (Some(path), Some(spec)) = (&args.map, &map) {
        write_class_map(&result, spec, path)?;
    }
    if args.json {
        let stdout = std::io::stdout();
        let mut out = std::io::BufWriter::new(stdout.lock());
        serde_json::to_writer(&mut out, &SweepJson::from(&result))?;
        writeln!(out)?;
        out.flush()?;
    } else {
        print!("{}", sweep_table(&result));
        if let Some(path) = &args.csv {
            println!("designs written to {}", path.display());
        }
        if let Some(path) = &args.map {
            println!("class map written to {}", path.display());
        }
    }
    Ok(())
}

fn pull(args: &PulloutArgs) -> anyhow::Result<()> {
    let g = args.design.load()?;
    let d = PulloutSpec::default_for(&g);
    let from = args.from.unwrap_or(d.from);
    let to = args.to.unwrap_or(d.to.max(from + 1.0));
    let samples = args
        .samples
        .unwrap_or_else(|| (((to - from).abs().round() as usize) + 1).clamp(2, 100_000));
    let spec = PulloutSpec::try_new(from, to, samples)?;
    let p = pullout(&g, &spec);
    if args.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&PulloutJson::new(&g, &p))?
        );
    } else if args.csv {
        print!("{}", pullout_csv(&p));
    } else {
        print!("{}", pullout_table(&g, &p));
    }
    Ok(())
}
