//! Beyond the paper (issues 9 and 12): what the general model and the quality measures add to
//! the paper's analysis, computed into the same folder.
//!
//! - The paper's Fig. 5 finger with its other contacts: the proximal phalanx and the palm (the
//!   power grasp at small Y, Fig. 7's left part) and the end corner (the escape over the tip),
//!   its equilibria and the pull-out curve with the contact switching along the way.
//! - A three-phalanx tendon finger and a four-bar finger (`examples/three-phalanx.toml`,
//!   `examples/fourbar.toml`, embedded): their equilibria, pull-out curves including the power
//!   part, and a design map over two of their dimensions.
//! - How good Table III's grasps are: the basin of attraction, holding force, energy barrier
//!   and stiffness of each stable grasp, and the Fig. 5 grasp's basin beside an independent
//!   physics simulation's.

use std::fmt::Write as _;
use std::path::Path;

use super::{Check, Grids, Out, check, design, finding, num, set};
use crate::analyses::pullout::PulloutOptions;
use crate::analyses::quality::grasp_qualities;
use crate::error::{Error, Result};
use crate::finger::design::Design;
use crate::general::design::{GeneralDesign, RawGeneral};
use crate::general::equilibria::{GeneralEquilibrium, beyond_closed_form};
use crate::general::pullout::general_pullout;
use crate::general::report::{GeneralMapReport, GeneralPulloutReport, general_report};
use crate::general::scan::{GeneralMapOptions, general_map, parse_general_range};
use crate::output::figures::{general_map_chart, general_pullout_chart};
use crate::output::plot::{class_map_svg, line_chart_svg};
use crate::output::reports::GeneralEquilibriaReport;
use crate::output::write::Report;
use crate::paper::{TABLE_III, THETA2_ML_EXPERIMENTS};

/// The example fingers, embedded so that `reproduce` needs no file.
const THREE_PHALANX: (&str, &str) = (
    "examples/three-phalanx.toml",
    include_str!("../../examples/three-phalanx.toml"),
);
const FOUR_BAR: (&str, &str) = (
    "examples/fourbar.toml",
    include_str!("../../examples/fourbar.toml"),
);

/// Where the independent physics simulation puts the Fig. 5 finger's end-corner equilibrium
/// (mm), the escape over the tip (issue 9).
const PHYSICS_CORNER: f64 = 168.7;
/// Where it puts the basin of the Fig. 5 grasp (mm): releases from about 113 to 168 mm settle in
/// the grasp at 140.2 (issue 12; the lower end depends on how the finger closed, two finger
/// states coexisting between about 111.4 and 113.1 mm).
const PHYSICS_BASIN: (f64, f64) = (113.0, 168.0);
/// Where it puts the grasp itself (mm).
const PHYSICS_GRASP: f64 = 140.2;

fn write_report(out: &mut Out, name: &str, r: &dyn Report, csv: bool) -> Result<()> {
    let mut bytes = Vec::new();
    let done = if csv {
        r.write_csv(&mut bytes)
    } else {
        r.write_json(&mut bytes)
    };
    done.map_err(|source| Error::WriteFile {
        path: out.path(name),
        source,
    })?;
    out.write(name, &String::from_utf8_lossy(&bytes))
}

fn contacts(e: &GeneralEquilibrium) -> String {
    e.contacts
        .iter()
        .map(|c| format!("{} {}", c.candidate.at(), c.candidate.phalanx_number()))
        .collect::<Vec<_>>()
        .join(" + ")
}

/// A markdown table of a general design's equilibria.
fn equilibria_md(md: &mut String, eqs: &[GeneralEquilibrium]) {
    let _ = writeln!(
        md,
        "| Y (mm) | contacts | bounds | grasp | stable | valid | violations |\n|---|---|---|---|---|---|---|"
    );
    for e in eqs {
        let bounds: Vec<String> = e
            .limits
            .iter()
            .map(|l| format!("θ{} {}", l.joint + 1, l.bound.name()))
            .collect();
        let grasp = match e.grasp {
            crate::general::equilibria::Grasp::Precision => "precision",
            crate::general::equilibria::Grasp::Power => "power",
        };
        let _ = writeln!(
            md,
            "| {:.2} | {} | {} | {grasp} | {} | {} | {} |",
            e.y,
            contacts(e),
            bounds.join(", "),
            if e.stable() { "yes" } else { "no" },
            if e.valid() { "yes" } else { "no" },
            e.violations.join(", ")
        );
    }
}

/// The pull-out run of a general finger from just above the palm, its JSON file, CSV and
/// figure; returns the run's summary line.
fn pullout(
    out: &mut Out,
    stem: &str,
    title: &str,
    f: &GeneralDesign,
    grids: Grids,
) -> Result<String> {
    let opts = PulloutOptions {
        from: f.robj + 0.5,
        to: f.reach() + f.robj + 10.0,
        step: grids.step,
        reverse: false,
    };
    let run = general_pullout(f, &opts)?;
    let report = GeneralPulloutReport {
        design: f,
        run: &run,
    };
    write_report(out, &format!("{stem}_pullout.csv"), &report, true)?;
    out.write(
        &format!("{stem}_pullout.svg"),
        &line_chart_svg(&general_pullout_chart(title, &run))?,
    )?;
    let crossings: Vec<String> = run
        .crossings
        .iter()
        .map(|c| {
            format!(
                "{:.2} mm ({})",
                c.y,
                if c.stable { "stable" } else { "unstable" }
            )
        })
        .collect();
    let snaps: Vec<String> = run.snaps.iter().map(|s| format!("{:.2} mm", s.y)).collect();
    let mut flagged: Vec<&str> = Vec::new();
    let mut first = None;
    for s in &run.samples {
        for v in &s.violations {
            first.get_or_insert(s.y);
            if !flagged.contains(&v.as_str()) {
                flagged.push(v);
            }
        }
    }
    let caveat = match first {
        None => String::new(),
        Some(y) => format!(
            "; from {y:.2} mm on, samples are flagged {} (the object overlaps a part that GENERAL.md gives no contact, such as the knuckle at a profile's joint end: the model does not describe them)",
            flagged.join(", ")
        ),
    };
    Ok(format!(
        "force zero crossings at {}; finger snaps at {}{caveat}",
        if crossings.is_empty() {
            "none".into()
        } else {
            crossings.join(", ")
        },
        if snaps.is_empty() {
            "none".into()
        } else {
            snaps.join(", ")
        }
    ))
}

/// A design map over two paths of a general design.
fn map(out: &mut Out, stem: &str, raw: &RawGeneral, x: &str, y: &str) -> Result<String> {
    let opts = GeneralMapOptions {
        x: parse_general_range(raw, "--x", x, 10)?,
        y: parse_general_range(raw, "--y", y, 10)?,
        origins: [
            crate::error::Origin::flag("--x", x),
            crate::error::Origin::flag("--y", y),
        ],
    };
    let cells = general_map(raw, &opts, &|| {});
    let report = GeneralMapReport {
        options: &opts,
        cells: &cells,
        metric: None,
    };
    write_report(out, &format!("{stem}_map.csv"), &report, true)?;
    out.write(
        &format!("{stem}_map.svg"),
        &class_map_svg(&general_map_chart(&opts, &cells))?,
    )?;
    let count = |class| cells.iter().filter(|c| c.class == class).count();
    Ok(format!(
        "of {} designs, {} hold the object in a stable precision grasp and {} more only in a power grasp",
        cells.len(),
        count(crate::general::scan::GeneralClass::Precision),
        count(crate::general::scan::GeneralClass::Power)
    ))
}

/// One example finger: equilibria, pull-out run and map.
fn example(
    out: &mut Out,
    md: &mut String,
    (path, text): (&str, &str),
    stem: &str,
    axes: (&str, &str),
    grids: Grids,
) -> Result<()> {
    let raw = RawGeneral::from_toml(Path::new(path), text)?;
    let f = GeneralDesign::try_from(&raw)?;
    let report = general_report(&f);
    write_report(
        out,
        &format!("{stem}_equilibria.json"),
        &GeneralEquilibriaReport { report: &report },
        false,
    )?;
    let eqs = crate::general::find_general_equilibria(&f);
    let valid: Vec<GeneralEquilibrium> = eqs.iter().filter(|e| e.valid()).cloned().collect();
    let _ = writeln!(
        md,
        "\n### `{path}`\n\n{} equilibria, {} valid ({stem}_equilibria.json lists them all); the valid ones:\n",
        eqs.len(),
        valid.len()
    );
    equilibria_md(md, &valid);
    let title = format!("Pull-out force: {path}");
    let summary = pullout(out, stem, &title, &f, grids)?;
    let _ = writeln!(md, "\nPull-out ({stem}_pullout.svg, .csv): {summary}.");
    let held = map(out, stem, &raw, axes.0, axes.1)?;
    let _ = writeln!(
        md,
        "\nDesign map over {} × {} ({stem}_map.svg, .csv): {held}.",
        axes.0, axes.1
    );
    Ok(())
}

/// The Fig. 5 finger's equilibria beyond the closed form and its pull-out run through them.
fn fig5(out: &mut Out, md: &mut String, checks: &mut Vec<Check>, grids: Grids) -> Result<()> {
    let d = design::<&str>(&[])?;
    let beyond = beyond_closed_form(&d);
    let valid: Vec<GeneralEquilibrium> = beyond.iter().filter(|e| e.valid()).cloned().collect();
    let _ = writeln!(
        md,
        "\n### The paper's Fig. 5 finger with its other contacts\n\nThe closed form of the paper covers the distal profile. The general model adds the end corner, the proximal phalanx and the palm: {} more equilibria, {} of them valid:\n",
        beyond.len(),
        valid.len()
    );
    equilibria_md(md, &valid);
    let corner = valid
        .iter()
        .filter(|e| e.contacts.len() == 1 && e.contacts[0].candidate.at() == "corner")
        .min_by(|a, b| {
            (a.y - PHYSICS_CORNER)
                .abs()
                .total_cmp(&(b.y - PHYSICS_CORNER).abs())
        })
        .map(|e| e.y);
    checks.push(check(
        "Beyond the paper: the Fig. 5 finger's end-corner equilibrium, the escape over the tip (mm; an independent physics simulation, not the paper)",
        PHYSICS_CORNER,
        corner,
        0.1,
    ));
    let f = GeneralDesign::from_paper(&d);
    let summary = pullout(
        out,
        "fig5_contacts",
        "Pull-out force, every contact: the paper's Fig. 5 finger",
        &f,
        grids,
    )?;
    let _ = writeln!(
        md,
        "\nIts pull-out run with every contact (fig5_contacts_pullout.svg, .csv; the power part at small Y is Fig. 7's left part, the corner part its right part): {summary}."
    );
    Ok(())
}

/// Table III's grasps graded, and the Fig. 5 grasp's basin beside the physics simulation's.
fn quality(out: &mut Out, md: &mut String, checks: &mut Vec<Check>) -> Result<()> {
    let _ = writeln!(
        md,
        "\n### How good Table III's grasps are\n\nFor each stable grasp of Table III (θ2ML = 0.78 rad): the basin of attraction (the release heights Y0 that end in it when the finger closes and lets go), the holding force out and in (the largest pull and push it resists, N), the energy barrier out and in (N·mm) and the stiffness dF/dY (N/mm). table3_quality.csv has every number.\n\n| Rph | r2/r1 | Robj | Y (mm) | basin (mm) | holding out / in (N) | barrier out / in (N·mm) | stiffness (N/mm) |\n|---|---|---|---|---|---|---|---|"
    );
    let mut rows = Vec::new();
    for row in TABLE_III {
        for cell in row.cells {
            let f = design(&[
                set("Rph", row.rph),
                set("r1", row.r1),
                set("Robj", cell.robj),
                set("theta2_ml", THETA2_ML_EXPERIMENTS),
            ])?;
            let ratio = f.r2() / row.r1;
            for (e, q) in grasp_qualities(&f) {
                let _ = writeln!(
                    md,
                    "| {} | {ratio:.2} | {} | {:.1} | {:.1} to {:.1} | {:.3} / {:.3} | {:.1} / {:.1} | {:.4} |",
                    row.rph,
                    cell.robj,
                    e.y,
                    q.basin.lo.y,
                    q.basin.hi.y,
                    q.holding_force.out.force,
                    q.holding_force.inward.force,
                    q.barrier.out.energy,
                    q.barrier.inward.energy,
                    q.stiffness
                );
                rows.push(vec![
                    num(row.rph),
                    format!("{ratio:.2}"),
                    num(cell.robj),
                    num(e.y),
                    num(q.basin.lo.y),
                    q.basin.lo.mechanism.to_string(),
                    num(q.basin.hi.y),
                    q.basin.hi.mechanism.to_string(),
                    num(q.holding_force.out.force),
                    num(q.holding_force.inward.force),
                    num(q.barrier.out.energy),
                    num(q.barrier.inward.energy),
                    num(q.stiffness),
                ]);
            }
        }
    }
    out.csv(
        "table3_quality.csv",
        &[
            "Rph",
            "r2/r1",
            "Robj",
            "Y",
            "basin_lo",
            "basin_lo_mechanism",
            "basin_hi",
            "basin_hi_mechanism",
            "holding_out",
            "holding_in",
            "barrier_out",
            "barrier_in",
            "stiffness",
        ],
        &rows,
    )?;
    // The Fig. 5 finger (Rph 140, Robj 20, θ2ML = π/4) beside the physics simulation.
    let d: Design = design::<&str>(&[])?;
    let graded = grasp_qualities(&d);
    let first = graded.first();
    checks.push(check(
        "Beyond the paper: the Fig. 5 grasp where released objects settle (mm; physics simulation)",
        PHYSICS_GRASP,
        first.map(|(e, _)| e.y),
        0.1,
    ));
    let (lo, hi) = first.map_or((None, None), |(_, q)| {
        (Some(q.basin.lo.y), Some(q.basin.hi.y))
    });
    checks.push(check(
        "Beyond the paper: lower end of the Fig. 5 grasp's basin (mm; physics simulation: about 113, two finger states coexist between 111.4 and 113.1)",
        PHYSICS_BASIN.0,
        lo,
        1.5,
    ));
    checks.push(check(
        "Beyond the paper: upper end of the Fig. 5 grasp's basin, the escape over the tip (mm; physics simulation: about 168-168.7)",
        PHYSICS_BASIN.1,
        hi,
        1.0,
    ));
    if let Some((_, q)) = first {
        checks.push(finding(
            "Beyond the paper: the Fig. 5 grasp's holding force out / in (N), the largest pull and push it resists",
            "not in the paper",
            format!(
                "{:.3} / {:.3} (peaks at {:.1} / {:.1} mm)",
                q.holding_force.out.force,
                q.holding_force.inward.force,
                q.holding_force.out.y,
                q.holding_force.inward.y
            ),
            q.holding_force.out.force > 0.0 && q.holding_force.inward.force > 0.0,
        ));
    }
    Ok(())
}

/// The Section IV.B gripper's holding force direction by direction: one polar curve per curved
/// finger holding the 20 mm object, and along +y and -y the single finger's holding force twice
/// over (the paper models one finger; the gripper has two).
fn polar(out: &mut Out, md: &mut String, checks: &mut Vec<Check>) -> Result<()> {
    use crate::gripper::Gripper;
    use crate::gripper::quality::grasp_qualities as gripper_qualities;
    const DIRECTIONS: usize = 72;
    let mut curves = Vec::new();
    let mut rows = Vec::new();
    let mut worst_ratio: f64 = 0.0;
    let _ = writeln!(
        md,
        "\n### How hard the Section IV.B gripper can be disturbed, direction by direction\n\nBoth fingers curved, the 20 mm object free in x and y: the largest force P the grasp withstands in each direction of the plane (the load increased from 0 with the fingers relaxed, until the branch ends), and its 2×2 stiffness (gripper_polar.svg, gripper_polar.csv).\n\n| Rph | grasp Y (mm) | weakest direction | its force (N) | why it ends | pulled out (+y, N) | pushed in (-y, N) | stiffness eigenvalues (N/mm) |\n|---|---|---|---|---|---|---|---|"
    );
    for rph in crate::paper::SECTION_IV_B_RPH {
        let f = design(&[set("Rph", rph), set("Robj", 20.0)])?;
        let g = Gripper::symmetric(f.clone());
        let Some(q) = gripper_qualities(&g, DIRECTIONS)?.into_iter().next() else {
            let _ = writeln!(md, "| {rph} | none | | | | | | |");
            continue;
        };
        let at = |deg: f64| {
            q.holding
                .directions
                .iter()
                .min_by(|a, b| {
                    (a.angle.to_degrees() - deg)
                        .abs()
                        .total_cmp(&(b.angle.to_degrees() - deg).abs())
                })
                .map(|d| d.force)
        };
        let (up, down) = (at(90.0), at(270.0));
        // The single finger of the same design: its holding force out and in.
        let single = grasp_qualities(&f).into_iter().min_by(|a, b| {
            (a.0.y - q.equilibrium.y)
                .abs()
                .total_cmp(&(b.0.y - q.equilibrium.y).abs())
        });
        if let (Some((_, s)), Some(u), Some(d)) = (single, up, down) {
            for (two, one) in [
                (u, s.holding_force.out.force),
                (d, s.holding_force.inward.force),
            ] {
                worst_ratio = worst_ratio.max((two / (2.0 * one) - 1.0).abs());
            }
        }
        let weakest = q.holding.weakest();
        let _ = writeln!(
            md,
            "| {rph} | {:.2} | {} | {} | {} | {} | {} | {:.4}, {:.4} |",
            q.equilibrium.y,
            weakest.map_or("-".into(), |w| format!("{:.0}°", w.angle.to_degrees())),
            weakest.map_or("-".into(), |w| format!("{:.3}", w.force)),
            weakest.map_or("-", |w| w.reason.name()),
            up.map_or("-".into(), |v| format!("{v:.3}")),
            down.map_or("-".into(), |v| format!("{v:.3}")),
            q.stiffness.eigenvalues[0],
            q.stiffness.eigenvalues[1]
        );
        for d in &q.holding.directions {
            rows.push(vec![
                num(rph),
                num(q.equilibrium.y),
                num(d.angle.to_degrees()),
                num(d.force),
                d.reason.name().to_string(),
            ]);
        }
        curves.push((format!("Rph {rph} mm"), q.holding));
    }
    out.csv(
        "gripper_polar.csv",
        &["Rph", "grasp_y", "alpha_deg", "force", "reason"],
        &rows,
    )?;
    let labelled: Vec<(String, &crate::gripper::quality::PolarHolding)> =
        curves.iter().map(|(l, h)| (l.clone(), h)).collect();
    out.write(
        "gripper_polar.svg",
        &crate::output::figures::polar_chart(
            "Holding force direction by direction: Section IV.B gripper, Robj 20 mm",
            &labelled,
        )?,
    )?;
    checks.push(finding(
        "Beyond the paper: the gripper's holding force along ±y is twice the single finger's (force-controlled continuation of the gripper vs displacement-controlled walk of one finger)",
        "two fingers, each the paper's",
        format!("largest relative difference {worst_ratio:.1e}"),
        !curves.is_empty() && worst_ratio < 1e-3,
    ));
    Ok(())
}

/// The whole section: its files, checks and markdown.
pub(super) fn beyond(
    out: &mut Out,
    checks: &mut Vec<Check>,
    grids: Grids,
    full: bool,
) -> Result<String> {
    let mut md = String::from(
        "\n## Beyond the paper\n\nWhat the general model of GENERAL.md (any number of phalanges, tendon or linkage, contact with any phalanx, its end corner or the palm) and the quality measures add. The checks marked \"physics simulation\" compare with an independent physics engine's runs of the paper's finger, not with the paper.\n",
    );
    fig5(out, &mut md, checks, grids)?;
    // The three-phalanx finger's equilibria cost the most (see the README's benchmarks).
    let n = if full { 8 } else { 3 };
    example(
        out,
        &mut md,
        THREE_PHALANX,
        "three_phalanx",
        (
            &format!("phalanx.3.radius=80:200:{n}"),
            &format!("phalanx.3.max=0.2:1.2:{n}"),
        ),
        grids,
    )?;
    example(
        out,
        &mut md,
        FOUR_BAR,
        "fourbar",
        (
            &format!("fourbar.a=22:38:{}", 3 * n),
            &format!("phalanx.2.max=0.1:1.3:{}", 3 * n),
        ),
        grids,
    )?;
    quality(out, &mut md, checks)?;
    polar(out, &mut md, checks)?;
    Ok(md)
}
