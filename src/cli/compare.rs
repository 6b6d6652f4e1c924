//! `stablegrasp compare`: several designs side by side, per object: the stable grasp's position,
//! holding force, basin, stiffness and barrier, and the margin of every parameter to the design
//! limits (issue 12, item 6).

use std::path::PathBuf;

use clap::Args;
use stablegrasp::analyses::compare::{Case, check_files, compare, names, pullouts, with_object};
use stablegrasp::numerics::range::{DEFAULT_MAX_CELLS, parse_objects};
use stablegrasp::output::figures::compare_figure;
use stablegrasp::output::reports::CompareReport;
use stablegrasp::output::write::OutputSet;
use stablegrasp::{Design, Origin, Param, RawDesign};

use super::{ObjectsArgs, OutputArgs, SizeArgs, note, progress_bar};

/// Compare 2 to 8 designs side by side, object by object.
#[derive(Args, Debug)]
pub struct CompareArgs {
    /// The design files (TOML, the paper's parameter form, as `--design` takes), 2 to 8; each
    /// is named by its file stem in the table, the JSON and the figure.
    #[arg(value_name = "DESIGN.toml")]
    files: Vec<PathBuf>,
    /// Override one parameter in every design, after its file, e.g. --set Fa=10 (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    sets: Vec<String>,
    /// Every design is evaluated at each object; default: the designs' own Robj (each distinct
    /// value once), and 20,40,55 for a design that sets none. --objects overrides the files' Robj.
    #[command(flatten)]
    objects: ObjectsArgs,
    /// `--csv`: one row per (design, object); `--plot`: per object, the pull-out curves of every
    /// design beside the drawings of their fingers at their grasps, one colour per design.
    #[command(flatten)]
    output: OutputArgs,
    #[command(flatten)]
    size: SizeArgs,
}

/// Read one design file (the paper's form; a general design is refused by name).
fn read(path: &std::path::Path, sets: &[String]) -> stablegrasp::Result<RawDesign> {
    if super::equilibria::is_general(path) {
        return Err(stablegrasp::Error::InvalidOption {
            option: "DESIGN".into(),
            value: path.display().to_string(),
            reason: "is a general design ([[phalanx]] tables): compare takes designs in the paper's parameter form".into(),
        });
    }
    let raw = RawDesign::from_sources(Some(path), sets)?;
    // Refuse an invalid design now, naming its file and line.
    Design::try_from(&raw)?;
    Ok(raw)
}

/// The objects: `--objects` for every design (overriding the files' Robj, with a note), or each
/// design's own (as the other commands take them), every distinct radius once.
fn objects(args: &CompareArgs, raws: &[RawDesign]) -> stablegrasp::Result<Vec<f64>> {
    if let Some(text) = &args.objects.objects {
        for raw in raws {
            match raw.explicit(Param::Robj) {
                Some(origin @ Origin::Set { .. }) => {
                    return Err(stablegrasp::Error::InvalidOption {
                        option: "--objects".into(),
                        value: text.clone(),
                        reason: format!(
                            "sets the object radii, which {origin} fixes: drop one of them"
                        ),
                    });
                }
                Some(origin) => note(&format!(
                    "objects: --objects {text} replaces Robj = {} from {origin}",
                    Design::try_from(raw)?.robj()
                )),
                None => {}
            }
        }
        return parse_objects("--objects", text, args.size.cap(DEFAULT_MAX_CELLS));
    }
    let mut all: Vec<f64> = Vec::new();
    for raw in raws {
        for r in args.objects.values(raw, &args.size)? {
            if !all.iter().any(|a| (a - r).abs() < 1e-9) {
                all.push(r);
            }
        }
    }
    Ok(all)
}

/// Run the command.
pub fn run(args: &CompareArgs) -> anyhow::Result<()> {
    check_files(&args.files)?;
    let raws: Vec<RawDesign> = args
        .files
        .iter()
        .map(|p| read(p, &args.sets))
        .collect::<stablegrasp::Result<_>>()?;
    let designs: Vec<Design> = raws
        .iter()
        .map(Design::try_from)
        .collect::<stablegrasp::Result<_>>()?;
    let names = names(&args.files);
    let objects = objects(args, &raws)?;
    args.size.check(
        "the comparison (objects × designs)",
        "cases",
        &[objects.len() as u64, raws.len() as u64],
    )?;
    let origin = Origin::flag(
        "--objects",
        args.objects.objects.as_deref().unwrap_or_default(),
    );
    let cells: Vec<Vec<Result<Design, String>>> = objects
        .iter()
        .map(|&r| {
            raws.iter()
                .map(|raw| with_object(raw, r, origin.clone()))
                .collect::<stablegrasp::Result<_>>()
        })
        .collect::<stablegrasp::Result<_>>()?;
    let bar = progress_bar((objects.len() * raws.len()) as u64, "compare");
    let cases = compare(&cells, &|| bar.inc(1));
    bar.finish_and_clear();
    let report = CompareReport {
        names: &names,
        files: &args.files,
        designs: &designs,
        objects: &objects,
        cases: &cases,
    };
    args.output.emit(OutputSet::new(), &report, || {
        let curves = objects
            .iter()
            .zip(&cases)
            .map(|(&robj, row)| {
                let valid: Vec<&Design> = row
                    .iter()
                    .filter_map(|c| match c {
                        Case::Valid { design, .. } => Some(design.as_ref()),
                        Case::Invalid(_) => None,
                    })
                    .collect();
                pullouts(&valid, robj)
            })
            .collect::<stablegrasp::Result<Vec<_>>>()?;
        compare_figure(&names, &designs, &objects, &cases, &curves)
    })
}
