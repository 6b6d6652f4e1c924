//! Designs side by side (issue 12, item 6): for each design and each object, the stable grasps
//! with their quality ([`crate::analyses::quality`]: basin, holding force, barrier, stiffness),
//! or why there is none (the [`Verdict`] of `equilibria`), and the margin of every design
//! parameter to the design limits ([`crate::analyses::limits`]): how far the parameter may move,
//! down and up, before the grasp is lost, and why it is lost there.
//!
//! Nothing here is a second model: the equilibria are [`find_equilibria`]'s, the quality is
//! [`quality`]'s, the limits are [`intervals`] over [`default_scan`], as `equilibria --json` and
//! `limits` compute them for each design alone.
//!
//! A design in the general form (GENERAL.md, issue 9) is compared through the general model:
//! its equilibria are [`find_general_equilibria`]'s, every stable valid grasp (precision or
//! power) with the quality of [`crate::general::quality::quality`], its verdict the class of
//! [`GeneralOutcome`] (as `map` and `sweep` judge it), and its pull-out curve
//! [`general_pullout`]'s. It has no margins: the general form has no Table I ranges to scan, and
//! `limits --param PATH --range FROM:TO:N` gives a general design's intervals.

use rayon::prelude::*;

use crate::analyses::limits::{EndReason, Interval, default_scan, intervals};
use crate::analyses::pullout::{Pullout, PulloutOptions, try_pullout};
use crate::analyses::quality::{Quality, quality};
use crate::error::{Error, Result};
use crate::finger::design::{Design, Param, RawDesign, Value};
use crate::finger::equilibrium::{Equilibrium, Verdict, find_equilibria};
use crate::general::design::{GeneralDesign, RawGeneral};
use crate::general::equilibria::{GeneralEquilibrium, Grasp, find_general_equilibria};
use crate::general::model::Candidate;
use crate::general::pullout::{GeneralPullout, general_pullout};
use crate::general::scan::{GeneralClass, GeneralOutcome};

/// Most designs one comparison takes (one colour each in the figure's palette).
pub const MAX_DESIGNS: usize = 8;

/// Precision (in each parameter's unit) of the ends of the feasible intervals behind the
/// margins: `limits`' default `--tolerance`.
pub const MARGIN_TOLERANCE: f64 = 1e-6;

/// One end of the feasible interval of a parameter around the design's value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MarginEnd {
    /// How far the parameter can move from the design's value to this end (the parameter's
    /// unit), >= 0.
    pub distance: f64,
    /// The end's value (the parameter's unit).
    pub at: f64,
    /// Why the grasp ends there; `range_end` where only the scanned range (Table I's,
    /// [`default_scan`]) ends, which is no limit: the distance is then a lower bound.
    pub reason: EndReason,
}

/// How far one design parameter is from the design limits, on each side.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Margin {
    /// The parameter.
    pub param: Param,
    /// The design's value (the parameter's unit).
    pub value: f64,
    /// Toward lower values.
    pub below: MarginEnd,
    /// Toward higher values.
    pub above: MarginEnd,
}

/// The margins of a design (at its object) to the limits of every parameter that has one: for
/// each stored parameter but Robj with a finite value, the feasible interval of [`intervals`]
/// over [`default_scan`] that contains the design's value, and the distance to each of its ends.
/// A parameter is left out when no interval of the scan contains its value (the value lies
/// outside Table I's range, or the design has no grasp) or when neither end is a limit (both are
/// the scan's ends: the parameter does not bound the grasp within the range).
pub fn margins(f: &Design) -> Vec<Margin> {
    Param::ALL
        .iter()
        .filter(|p| **p != Param::Robj)
        .filter_map(|&param| {
            let Value::Number(value) = f.value(param) else {
                return None;
            };
            if !value.is_finite() {
                return None;
            }
            let iv = intervals(f, param, &default_scan(param, f), MARGIN_TOLERANCE);
            let i = containing(&iv, value)?;
            if i.lower_reason == EndReason::RangeEnd && i.upper_reason == EndReason::RangeEnd {
                return None;
            }
            Some(Margin {
                param,
                value,
                below: MarginEnd {
                    distance: (value - i.lower).max(0.0),
                    at: i.lower,
                    reason: i.lower_reason,
                },
                above: MarginEnd {
                    distance: (i.upper - value).max(0.0),
                    at: i.upper,
                    reason: i.upper_reason,
                },
            })
        })
        .collect()
}

/// The interval that holds `value`, allowing for the ends' tolerance.
fn containing(iv: &[Interval], value: f64) -> Option<&Interval> {
    let tol = 2.0 * MARGIN_TOLERANCE;
    iv.iter()
        .find(|i| i.lower - tol <= value && value <= i.upper + tol)
}

/// One stable valid grasp and its quality.
#[derive(Debug, Clone, PartialEq)]
pub struct GraspQuality {
    /// The equilibrium.
    pub equilibrium: Equilibrium,
    /// Its basin, holding force, barrier and stiffness.
    pub quality: Quality,
}

/// One stable valid grasp of a general design and its quality.
#[derive(Debug, Clone, PartialEq)]
pub struct GeneralGraspQuality {
    /// The equilibrium.
    pub equilibrium: GeneralEquilibrium,
    /// Its basin, holding force, barrier and stiffness ([`crate::general::quality::quality`]).
    pub quality: Quality,
}

/// The name of a general grasp's state in the paper form's words: `free` or `limit` for a
/// precision grasp on the distal profile (`limit` when a joint rests on a bound), `corner` on
/// the distal end corner, `power` for any other contacts.
pub fn general_state(e: &GeneralEquilibrium) -> &'static str {
    match (e.grasp, e.contacts.as_slice()) {
        (Grasp::Precision, [c]) if matches!(c.candidate, Candidate::Corner(_)) => "corner",
        (Grasp::Precision, _) if e.limits.is_empty() => "free",
        (Grasp::Precision, _) => "limit",
        (Grasp::Power, _) => "power",
    }
}

/// A design file of a comparison as read, before its object is set: the paper's parameter form
/// or the general form (GENERAL.md).
#[derive(Debug, Clone, PartialEq)]
pub enum Input {
    /// The paper's parameter form.
    Paper(RawDesign),
    /// The general form.
    General(Box<RawGeneral>),
}

/// A checked design of a comparison: the paper's finger or a general finger.
#[derive(Debug, Clone, PartialEq)]
pub enum Compared {
    /// The paper's finger.
    Paper(Design),
    /// A general finger.
    General(GeneralDesign),
}

impl Compared {
    /// The object radius (mm).
    pub fn robj(&self) -> f64 {
        match self {
            Compared::Paper(d) => d.robj(),
            Compared::General(g) => g.robj,
        }
    }

    /// The paper's design, if the design is in that form.
    pub fn paper(&self) -> Option<&Design> {
        match self {
            Compared::Paper(d) => Some(d),
            Compared::General(_) => None,
        }
    }
}

/// A design's pull-out curve in a comparison's figure.
#[derive(Debug, Clone, PartialEq)]
pub enum Curve {
    /// The paper finger's ([`try_pullout`]).
    Paper(Pullout),
    /// A general finger's ([`general_pullout`]).
    General(GeneralPullout),
}

/// One stable grasp of a case, whichever the design's form.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum GraspRef<'a> {
    /// A paper-form grasp.
    Paper(&'a GraspQuality),
    /// A general grasp.
    General(&'a GeneralGraspQuality),
}

impl GraspRef<'_> {
    /// The object's position Y (mm).
    pub fn y(&self) -> f64 {
        match self {
            GraspRef::Paper(g) => g.equilibrium.y,
            GraspRef::General(g) => g.equilibrium.y,
        }
    }

    /// The grasp's quality.
    pub fn quality(&self) -> &Quality {
        match self {
            GraspRef::Paper(g) => &g.quality,
            GraspRef::General(g) => &g.quality,
        }
    }

    /// The state's name (`free`, `limit`; for a general grasp also `corner`, `power`:
    /// [`general_state`]).
    pub fn state(&self) -> &'static str {
        match self {
            GraspRef::Paper(g) => g.equilibrium.state.name(),
            GraspRef::General(g) => general_state(&g.equilibrium),
        }
    }

    /// `precision` or `power` (the paper finger's grasps are precision grasps).
    pub fn kind(&self) -> &'static str {
        match self {
            GraspRef::General(g) if g.equilibrium.grasp == Grasp::Power => "power",
            _ => "precision",
        }
    }

    /// The contacts as `PHALANX:AT` words (phalanx numbers from 1, 0 the palm; AT `profile`,
    /// `corner` or `palm`), joined by spaces: `2:profile` for the paper finger's grasps.
    pub fn contacts(&self) -> String {
        match self {
            GraspRef::Paper(_) => "2:profile".to_string(),
            GraspRef::General(g) => g
                .equilibrium
                .contacts
                .iter()
                .map(|c| format!("{}:{}", c.candidate.phalanx_number(), c.candidate.at()))
                .collect::<Vec<_>>()
                .join(" "),
        }
    }
}

/// What one design does with one object.
#[derive(Debug, Clone, PartialEq)]
pub enum Case {
    /// The design with this object is refused (e.g. Robj >= Rph): the message.
    Invalid(String),
    /// The design is valid.
    Valid {
        /// The design at this object.
        design: Box<Design>,
        /// Whether it has a stable precision grasp: where (the first by Y), or why not.
        verdict: Verdict,
        /// Every stable valid grasp, by increasing Y, with its quality.
        grasps: Vec<GraspQuality>,
        /// The margins to the design limits ([`margins`]); empty without a grasp.
        margins: Vec<Margin>,
    },
    /// A valid general design.
    General {
        /// The design at this object.
        design: Box<GeneralDesign>,
        /// Its class ([`GeneralOutcome`]: a precision grasp, only a power grasp, or why none).
        class: GeneralClass,
        /// Where the class's grasp is (mm): the lowest precision grasp, else the lowest power
        /// grasp; `None` without one.
        grasp_y: Option<f64>,
        /// Every stable valid grasp (precision and power), by increasing Y, with its quality.
        grasps: Vec<GeneralGraspQuality>,
    },
}

impl Case {
    /// The first stable grasp of a paper-form design (the verdict's), if any.
    pub fn grasp(&self) -> Option<&GraspQuality> {
        match self {
            Case::Valid { grasps, .. } => grasps.first(),
            Case::Invalid(_) | Case::General { .. } => None,
        }
    }

    /// Every stable grasp, by increasing Y.
    pub fn grasps(&self) -> Vec<GraspRef<'_>> {
        match self {
            Case::Valid { grasps, .. } => grasps.iter().map(GraspRef::Paper).collect(),
            Case::General { grasps, .. } => grasps.iter().map(GraspRef::General).collect(),
            Case::Invalid(_) => Vec::new(),
        }
    }

    /// The verdict's grasp: the paper form's first stable grasp, or the general class's grasp
    /// (the lowest precision grasp, else the lowest power grasp).
    pub fn verdict_grasp(&self) -> Option<GraspRef<'_>> {
        match self {
            Case::Valid { grasps, .. } => grasps.first().map(GraspRef::Paper),
            Case::General {
                grasps, grasp_y, ..
            } => {
                let y = (*grasp_y)?;
                grasps
                    .iter()
                    .find(|g| (g.equilibrium.y - y).abs() < 1e-12)
                    .map(GraspRef::General)
            }
            Case::Invalid(_) => None,
        }
    }

    /// The margins to the design limits (none for a general design or an invalid one).
    pub fn margins(&self) -> &[Margin] {
        match self {
            Case::Valid { margins, .. } => margins,
            Case::Invalid(_) | Case::General { .. } => &[],
        }
    }
}

/// The comparison of one design with one object ([`Case::Valid`]): its equilibria's verdict,
/// its stable grasps with their quality and its margins.
pub fn evaluate(f: &Design) -> Case {
    let eqs = find_equilibria(f);
    let verdict = Verdict::of(f, &eqs);
    let grasps: Vec<GraspQuality> = eqs
        .into_iter()
        .filter(Equilibrium::is_stable_grasp)
        .map(|e| GraspQuality {
            quality: quality(f, &e),
            equilibrium: e,
        })
        .collect();
    let margins = if grasps.is_empty() {
        Vec::new()
    } else {
        margins(f)
    };
    Case::Valid {
        design: Box::new(f.clone()),
        verdict,
        grasps,
        margins,
    }
}

/// The comparison of one general design with one object ([`Case::General`]): its class, and
/// its stable valid grasps with their quality, as `equilibria --json` gives them for the design
/// alone.
pub fn evaluate_general(f: &GeneralDesign) -> Case {
    let outcome = GeneralOutcome::from_equilibria(find_general_equilibria(f));
    let grasp_y = outcome.grasp_y();
    let grasps = outcome
        .equilibria
        .into_iter()
        .filter(crate::general::quality::is_stable_grasp)
        .map(|e| GeneralGraspQuality {
            quality: crate::general::quality::quality(f, &e),
            equilibrium: e,
        })
        .collect();
    Case::General {
        design: Box::new(f.clone()),
        class: outcome.class,
        grasp_y,
        grasps,
    }
}

/// The design `input` holding the object of radius `robj` (mm), set by `origin`:
/// `Ok(Err(message))` where only the radius makes the design invalid (a case of the comparison,
/// as `equilibria --objects` keeps it), `Err` for any other fault of the design (the command
/// refuses it). A general design is checked at its own object first: a fault there is the
/// design's, a fault only at `robj` is the radius's.
pub fn with_object(
    input: &Input,
    robj: f64,
    origin: crate::error::Origin,
) -> Result<std::result::Result<Compared, String>> {
    match input {
        Input::Paper(raw) => {
            let mut raw = raw.clone();
            raw.set(Param::Robj, Value::Number(robj), origin);
            match Design::try_from(&raw) {
                Ok(d) => Ok(Ok(Compared::Paper(d))),
                Err(Error::InvalidDesign {
                    param: Param::Robj,
                    value,
                    reason,
                    ..
                }) => Ok(Err(format!("Robj = {value} {reason}"))),
                Err(e) => Err(e),
            }
        }
        Input::General(raw) => {
            GeneralDesign::try_from(raw.as_ref())?;
            let mut at = RawGeneral::clone(raw);
            at.apply_setting("Robj", &format!("{robj:e}"), origin)?;
            match GeneralDesign::try_from(&at) {
                Ok(g) => Ok(Ok(Compared::General(g))),
                Err(e) => Ok(Err(format!("Robj = {robj}: {e}"))),
            }
        }
    }
}

/// Every design with every object: `cases[object][design]` from `designs[object][design]` (the
/// design at that object, or why it is invalid there), computed in parallel (the results do not
/// depend on the number of threads). `progress` is called once per finished case.
pub fn compare(
    designs: &[Vec<std::result::Result<Compared, String>>],
    progress: &(dyn Fn() + Sync),
) -> Vec<Vec<Case>> {
    designs
        .iter()
        .map(|row| {
            row.par_iter()
                .map(|d| {
                    let case = match d {
                        Ok(Compared::Paper(f)) => evaluate(f),
                        Ok(Compared::General(g)) => evaluate_general(g),
                        Err(msg) => Case::Invalid(msg.clone()),
                    };
                    progress();
                    case
                })
                .collect()
        })
        .collect()
}

/// The pull-out range a comparison's figure shows for an object of radius `robj` (mm): from
/// Robj + 20 mm (40 mm for the paper's 20 mm object, as Figs. 7-9 start; below it the object
/// wedges against the proximal phalanx and the force's spike would flatten every curve) to past
/// the reach of the longest finger (L1 + L2 + d + Robj for the paper's finger, the chain's
/// reach from J1 ([`GeneralDesign::reach`]) + Robj for a general one), in 0.5 mm steps.
pub fn pullout_range(designs: &[&Compared], robj: f64) -> PulloutOptions {
    let reach = designs
        .iter()
        .map(|c| match c {
            Compared::Paper(f) => f.l1() + f.l2() + f.d() + robj,
            Compared::General(g) => g.reach() + robj,
        })
        .fold(robj + 20.0, f64::max);
    PulloutOptions {
        from: robj + 20.0,
        to: reach + 10.0,
        step: 0.5,
        reverse: false,
    }
}

/// The pull-out curve of each design over the common range of [`pullout_range`], in parallel.
pub fn pullouts(designs: &[&Compared], robj: f64) -> Result<Vec<Curve>> {
    let opts = pullout_range(designs, robj);
    designs
        .par_iter()
        .map(|c| match c {
            Compared::Paper(f) => try_pullout(f, &opts).map(Curve::Paper),
            Compared::General(g) => general_pullout(g, &opts).map(Curve::General),
        })
        .collect()
}

/// Check the list of design files: between two and [`MAX_DESIGNS`], none twice (the same file
/// under two names counts: they are compared by their canonical paths).
pub fn check_files(paths: &[std::path::PathBuf]) -> Result<()> {
    let bad = |value: String, reason: String| Error::InvalidOption {
        option: "DESIGN".into(),
        value,
        reason,
    };
    let list = || {
        paths
            .iter()
            .map(|p| p.display().to_string())
            .collect::<Vec<_>>()
            .join(" ")
    };
    if paths.len() < 2 {
        return Err(bad(
            list(),
            "compare needs at least two design files".into(),
        ));
    }
    if paths.len() > MAX_DESIGNS {
        return Err(bad(
            list(),
            format!(
                "compare takes at most {MAX_DESIGNS} design files, got {}",
                paths.len()
            ),
        ));
    }
    let mut seen: Vec<(std::path::PathBuf, &std::path::Path)> = Vec::new();
    for p in paths {
        let canonical = std::fs::canonicalize(p).map_err(|source| Error::ReadFile {
            path: p.clone(),
            source,
        })?;
        if let Some((_, first)) = seen.iter().find(|(c, _)| *c == canonical) {
            return Err(bad(
                p.display().to_string(),
                format!(
                    "is the same file as {}: give each design once",
                    first.display()
                ),
            ));
        }
        seen.push((canonical, p));
    }
    Ok(())
}

/// The designs' names in a comparison: each file's stem, with as many of its parent folders as
/// it takes to tell apart files of the same stem (a/x.toml and b/x.toml are `a/x` and `b/x`).
pub fn names(paths: &[std::path::PathBuf]) -> Vec<String> {
    let parts: Vec<Vec<String>> = paths
        .iter()
        .map(|p| {
            let stem = p
                .file_stem()
                .map_or_else(|| p.display().to_string(), |s| s.to_string_lossy().into());
            let mut v = vec![stem];
            let mut dir = std::fs::canonicalize(p)
                .unwrap_or_else(|_| p.clone())
                .parent()
                .map(std::path::Path::to_path_buf);
            while let Some(d) = dir {
                if let Some(n) = d.file_name() {
                    v.push(n.to_string_lossy().into());
                }
                dir = d.parent().map(std::path::Path::to_path_buf);
            }
            v
        })
        .collect();
    let name = |k: usize, depth: usize| {
        let v = &parts[k];
        let n = depth.min(v.len());
        v[..n].iter().rev().cloned().collect::<Vec<_>>().join("/")
    };
    (0..paths.len())
        .map(|k| {
            let mut depth = 1;
            while depth < parts[k].len()
                && (0..paths.len()).any(|j| j != k && name(j, depth) == name(k, depth))
            {
                depth += 1;
            }
            name(k, depth)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::PathBuf;

    #[test]
    fn names_are_stems_told_apart_by_their_folders() {
        let dir = std::env::temp_dir().join(format!("stablegrasp-names-{}", std::process::id()));
        for sub in ["a", "b"] {
            std::fs::create_dir_all(dir.join(sub)).unwrap();
            std::fs::write(dir.join(sub).join("x.toml"), "").unwrap();
        }
        std::fs::write(dir.join("a").join("y.toml"), "").unwrap();
        let paths: Vec<PathBuf> = ["a/x.toml", "b/x.toml", "a/y.toml"]
            .iter()
            .map(|p| dir.join(p))
            .collect();
        assert_eq!(names(&paths), ["a/x", "b/x", "y"]);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    /// The margin of θ2ML on the paper's finger: Fig. 11's interval at Rph 140 mm (its ends
    /// as `limits` finds them), measured from π/4.
    #[test]
    fn theta2ml_margin_is_the_distance_to_the_fig11_interval() {
        let f = Design::default();
        let m = margins(&f);
        let t = m.iter().find(|m| m.param == Param::Theta2Ml).unwrap();
        let iv = intervals(
            &f,
            Param::Theta2Ml,
            &default_scan(Param::Theta2Ml, &f),
            MARGIN_TOLERANCE,
        );
        let pi4 = std::f64::consts::FRAC_PI_4;
        assert!((t.below.distance - (pi4 - iv[0].lower)).abs() < 1e-12);
        assert!((t.above.distance - (iv[0].upper - pi4)).abs() < 1e-12);
        assert_eq!(t.below.reason, EndReason::LeavesLimit);
        assert_eq!(t.above.reason, EndReason::BeyondTip);
        // L1's interval runs over the whole scan: no limit, no margin.
        assert!(m.iter().all(|m| m.param != Param::L1));
        assert!(m.iter().all(|m| m.param != Param::Robj));
    }
}
