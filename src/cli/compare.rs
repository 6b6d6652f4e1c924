//! `stablegrasp compare`: several designs side by side, per object: the stable grasp's position,
//! holding force, basin, stiffness and barrier, and the margin of every parameter to the design
//! limits (issue 12, item 6).

use std::path::PathBuf;

use clap::Args;
use stablegrasp::analyses::compare::{
    Compared, Input, check_files, compare, names, pullouts, with_object,
};
use stablegrasp::general::design::{GeneralDesign, RawGeneral};
use stablegrasp::numerics::range::{DEFAULT_MAX_CELLS, parse_objects};
use stablegrasp::output::figures::compare_figure;
use stablegrasp::output::reports::CompareReport;
use stablegrasp::output::write::OutputSet;
use stablegrasp::{Design, Origin, Param, RawDesign};

use super::{ObjectsArgs, OutputArgs, SizeArgs, note, progress_bar};

/// Compare 2 to 8 designs side by side, object by object.
#[derive(Args, Debug)]
pub struct CompareArgs {
    /// The design files (TOML), 2 to 8: the paper's parameter form (as `--design` takes it) or
    /// the general form of GENERAL.md ([[phalanx]] tables), mixed as you like; each is named by
    /// its file stem in the table, the JSON and the figure.
    #[arg(value_name = "DESIGN.toml")]
    files: Vec<PathBuf>,
    /// Override one value in every design, after its file, e.g. --set Fa=10 (repeatable); a
    /// general design takes its own paths (--set tendon.force=10), so a key must exist in every
    /// design's form (Robj does).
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

/// Read one design file, in the paper's form or the general one, with the `--set` overrides;
/// an invalid design is refused now, naming its file and line.
fn read(path: &std::path::Path, sets: &[String]) -> stablegrasp::Result<Input> {
    if super::equilibria::is_general(path) {
        let mut raw = RawGeneral::from_file(path)?;
        for s in sets {
            raw.apply_set(s)?;
        }
        GeneralDesign::try_from(&raw)?;
        return Ok(Input::General(Box::new(raw)));
    }
    let raw = RawDesign::from_sources(Some(path), sets)?;
    Design::try_from(&raw)?;
    Ok(Input::Paper(raw))
}

/// The design as read (at its own object).
fn checked(input: &Input) -> stablegrasp::Result<Compared> {
    Ok(match input {
        Input::Paper(raw) => Compared::Paper(Design::try_from(raw)?),
        Input::General(raw) => Compared::General(GeneralDesign::try_from(raw.as_ref())?),
    })
}

/// The objects: `--objects` for every design (overriding the files' Robj, with a note), or each
/// design's own (as the other commands take them), every distinct radius once.
fn objects(args: &CompareArgs, inputs: &[Input]) -> stablegrasp::Result<Vec<f64>> {
    let robj_set = args
        .sets
        .iter()
        .find(|s| s.split_once('=').is_some_and(|(k, _)| k.trim() == "Robj"));
    if let Some(text) = &args.objects.objects {
        for input in inputs {
            match input {
                Input::Paper(raw) => match raw.explicit(Param::Robj) {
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
                },
                Input::General(raw) => {
                    if let Some(set) = robj_set {
                        return Err(stablegrasp::Error::InvalidOption {
                            option: "--objects".into(),
                            value: text.clone(),
                            reason: format!(
                                "sets the object radii, which `--set {set}` fixes: drop one of them"
                            ),
                        });
                    }
                    if let Some(r) = &raw.robj {
                        note(&format!(
                            "objects: --objects {text} replaces Robj = {} from {}",
                            GeneralDesign::try_from(raw.as_ref())?.robj,
                            r.origin
                        ));
                    }
                }
            }
        }
        return parse_objects("--objects", text, args.size.cap(DEFAULT_MAX_CELLS));
    }
    let mut all: Vec<f64> = Vec::new();
    for input in inputs {
        let own = match input {
            Input::Paper(raw) => args.objects.values(raw, &args.size)?,
            Input::General(raw) => {
                let robj = GeneralDesign::try_from(raw.as_ref())?.robj;
                let origin = raw
                    .robj
                    .as_ref()
                    .map_or(Origin::Program, |r| r.origin.clone());
                note(&format!("objects: Robj = {robj} mm from {origin}"));
                vec![robj]
            }
        };
        for r in own {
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
    let inputs: Vec<Input> = args
        .files
        .iter()
        .map(|p| read(p, &args.sets))
        .collect::<stablegrasp::Result<_>>()?;
    let designs: Vec<Compared> = inputs
        .iter()
        .map(checked)
        .collect::<stablegrasp::Result<_>>()?;
    let names = names(&args.files);
    let objects = objects(args, &inputs)?;
    args.size.check(
        "the comparison (objects × designs)",
        "cases",
        &[objects.len() as u64, inputs.len() as u64],
    )?;
    let origin = Origin::flag(
        "--objects",
        args.objects.objects.as_deref().unwrap_or_default(),
    );
    let cells: Vec<Vec<Result<Compared, String>>> = objects
        .iter()
        .map(|&r| {
            inputs
                .iter()
                .map(|input| with_object(input, r, origin.clone()))
                .collect::<stablegrasp::Result<_>>()
        })
        .collect::<stablegrasp::Result<_>>()?;
    let bar = progress_bar((objects.len() * inputs.len()) as u64, "compare");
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
            .zip(&cells)
            .map(|(&robj, row)| {
                let valid: Vec<&Compared> = row.iter().filter_map(|c| c.as_ref().ok()).collect();
                pullouts(&valid, robj)
            })
            .collect::<stablegrasp::Result<Vec<_>>>()?;
        compare_figure(&names, &designs, &objects, &cases, &curves)
    })
}
