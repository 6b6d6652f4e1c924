//! Tolerance boxes (issue 12, item 5): does a design's grasp stay stable and valid when its
//! parameters are made to p ± δ, and how far do its position and holding force move?
//!
//! The box is evaluated at every corner (2ⁿ points for n toleranced parameters) and at N interior
//! points of the Halton sequence (bases the first n primes: deterministic and low-discrepancy).
//! At each point the design is re-solved ([`find_equilibria`]); the grasp followed is the stable
//! valid grasp nearest the nominal one in Y, and its holding force is walked
//! ([`holding_force`]). Beside the sampled worst case stands the linear prediction from the exact
//! sensitivities ([`crate::analyses::sensitivity`]): Y ± Σ |dY/dp| δp and
//! F - Σ |dF/dp| δp, the smaller over the two directions; none where a direction's holding
//! force is not differentiable (pushed in, a grasp against the limit is: its force peaks where
//! the finger leaves the limit, [`crate::analyses::sensitivity::peak_sensitivity`]).

use serde::Serialize;

use crate::analyses::quality::holding_force;
use crate::analyses::sensitivity::{ForceSensitivity, Sensitivity, not_applicable, sensitivity};
use crate::error::{Error, Origin, Result};
use crate::finger::design::{Design, Param, Value};
use crate::finger::equilibrium::{Equilibrium, Verdict, find_equilibria};
use crate::general::design::{GeneralDesign, RawGeneral};
use crate::general::equilibria::{GeneralEquilibrium, Grasp, find_general_equilibria};
use crate::general::quality::holding_force as general_holding_force;
use crate::general::scan::{GeneralClass, GeneralOutcome, GraspKind};
use crate::general::sensitivity::{
    DesignPath, GeneralSensitivity, PeakSensitivity, sensitivity as general_sensitivity,
};

/// One toleranced parameter: p ± δ.
#[derive(Debug, Clone, PartialEq)]
pub struct Tolerance {
    /// The parameter.
    pub param: Param,
    /// δ, in the parameter's unit, > 0.
    pub delta: f64,
    /// The argument as typed (`NAME=DELTA`), for messages.
    pub arg: String,
}

fn bad(arg: &str, reason: impl Into<String>) -> Error {
    Error::InvalidOption {
        option: "--tol".into(),
        value: arg.into(),
        reason: reason.into(),
    }
}

/// Split `NAME=DELTA` (DELTA may be written `±DELTA` or `+-DELTA`) into the name and δ, a
/// positive finite number; `form` is the expected shape, for the message.
fn split_delta<'a>(arg: &'a str, form: &str) -> Result<(&'a str, f64)> {
    let (name, text) = arg
        .split_once('=')
        .ok_or_else(|| bad(arg, format!("must be {form}")))?;
    let text = text.trim();
    let text = text
        .strip_prefix('±')
        .or_else(|| text.strip_prefix("+-"))
        .unwrap_or(text)
        .trim();
    let delta: f64 = text
        .parse()
        .map_err(|_| bad(arg, format!("DELTA `{text}` is not a number")))?;
    if !(delta.is_finite() && delta > 0.0) {
        return Err(bad(
            arg,
            format!("DELTA must be a positive finite number, not {delta}"),
        ));
    }
    Ok((name, delta))
}

impl Tolerance {
    /// Read `NAME=DELTA`: NAME any key `--set` accepts, DELTA a positive finite number.
    pub fn parse(arg: &str) -> Result<Tolerance> {
        let (name, delta) = split_delta(arg, "NAME=DELTA, e.g. L1=0.2")?;
        let param = Param::from_key(name.trim()).ok_or_else(|| {
            bad(
                arg,
                format!(
                    "`{}` is not a parameter; known: {}",
                    name.trim(),
                    Param::known_keys()
                ),
            )
        })?;
        Ok(Tolerance {
            param,
            delta,
            arg: arg.to_string(),
        })
    }
}

/// Check a list of tolerances against a design: no parameter twice (r1 and ratio both move r1),
/// each applicable (not Rph of a straight phalanx, not θ2ML without a limit), and every corner
/// of the box a valid design (e.g. Rph - δ > Robj, K - δ >= 0).
pub fn check(f: &Design, tols: &[Tolerance]) -> Result<()> {
    for (i, t) in tols.iter().enumerate() {
        let same = |a: Param, b: Param| {
            a == b
                || matches!(
                    (a, b),
                    (Param::R1, Param::Ratio) | (Param::Ratio, Param::R1)
                )
        };
        if let Some(first) = tols[..i].iter().find(|u| same(u.param, t.param)) {
            return Err(bad(
                &t.arg,
                format!(
                    "tolerances {} a second time (first: --tol {}; r1 and ratio both move r1)",
                    t.param, first.arg
                ),
            ));
        }
        if let Some(why) = not_applicable(f, t.param) {
            return Err(bad(&t.arg, format!("cannot vary {}: {why}", t.param)));
        }
        if t.param == Param::Ratio && f.raw().explicit(Param::R1).is_some() {
            return Err(bad(
                &t.arg,
                "varies the ratio, which moves r1, but the design sets r1: tolerance r1 instead",
            ));
        }
    }
    let n = tols.len();
    for corner in 0..(1u64 << n) {
        let signs: Vec<f64> = (0..n)
            .map(|i| if corner >> i & 1 == 1 { 1.0 } else { -1.0 })
            .collect();
        if let Err(e) = point_design(f, tols, &signs) {
            let (arg, reason) = match &e {
                Error::InvalidDesign {
                    param,
                    value,
                    reason,
                    ..
                } => {
                    let t = tols.iter().find(|t| t.param == *param).or(tols.first());
                    let arg = t.map_or(String::new(), |t| t.arg.clone());
                    (
                        arg,
                        format!("the box takes {param} to {value}, which {reason}"),
                    )
                }
                other => (tols[0].arg.clone(), other.to_string()),
            };
            return Err(bad(&arg, format!("leaves the design's domain: {reason}")));
        }
    }
    Ok(())
}

/// The design at a point of the box: each parameter at p + u δ, u in [-1, 1].
pub fn point_design(f: &Design, tols: &[Tolerance], u: &[f64]) -> Result<Design> {
    let mut raw = f.raw().clone();
    for (t, u) in tols.iter().zip(u) {
        let p0 = match f.value(t.param) {
            Value::Number(x) => x,
            Value::None => f64::NAN,
        };
        let origin = Origin::Flag {
            flag: "--tol".into(),
            arg: t.arg.clone(),
        };
        raw.set(t.param, Value::Number(p0 + u * t.delta), origin);
    }
    Design::try_from(&raw)
}

const PRIMES: [u64; 13] = [2, 3, 5, 7, 11, 13, 17, 19, 23, 29, 31, 37, 41];

/// The radical inverse of `i` in base `b`: the Halton sequence's coordinate, in (0, 1).
fn radical_inverse(mut i: u64, b: u64) -> f64 {
    let (mut x, mut scale) = (0.0, 1.0 / b as f64);
    while i > 0 {
        x += (i % b) as f64 * scale;
        i /= b;
        scale /= b as f64;
    }
    x
}

/// Where a point of the box lies: u in [-1, 1]ⁿ, p = p0 + u δ.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Kind {
    /// A corner, every u = ±1.
    Corner,
    /// An interior point of the Halton sequence.
    Sample,
}

/// The box's points: the 2ⁿ corners, then `samples` Halton points (indices 1..=samples).
pub fn points(n: usize, samples: usize) -> Vec<(Kind, Vec<f64>)> {
    let corners = (0..(1u64 << n)).map(|c| {
        let u = (0..n)
            .map(|i| if c >> i & 1 == 1 { 1.0 } else { -1.0 })
            .collect();
        (Kind::Corner, u)
    });
    let inner = (1..=samples as u64).map(|i| {
        let u = (0..n)
            .map(|k| 2.0 * radical_inverse(i, PRIMES[k]) - 1.0)
            .collect();
        (Kind::Sample, u)
    });
    corners.chain(inner).collect()
}

/// The number of points of a box of `n` parameters with `samples` interior points.
pub fn point_count(n: usize, samples: usize) -> u64 {
    (1u64 << n.min(62)) + samples as u64
}

/// The most parameters a box may have: every parameter once (r1 and ratio are one).
pub const MAX_PARAMS: usize = 12;

/// The grasp at one point of the box.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Point {
    /// Corner or interior sample.
    pub kind: Kind,
    /// The parameters' values there, in the order of the tolerances.
    pub values: Vec<f64>,
    /// Whether the design there has a stable valid grasp.
    pub stable_grasp: bool,
    /// Why not (a [`crate::finger::equilibrium::Reason`]'s name), `None` when it has one.
    pub reason: Option<&'static str>,
    /// The position of the grasp followed (mm): the stable valid grasp nearest the nominal one.
    pub y: Option<f64>,
    /// Its holding force pulled out (N).
    pub holding_out: Option<f64>,
    /// Its holding force pushed in (N).
    pub holding_in: Option<f64>,
}

/// A worst case: its value and the point of the box where it occurs.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Worst {
    /// The value (mm or N).
    pub value: f64,
    /// The index of the point in [`ToleranceResult::points`].
    pub point: usize,
}

/// The linear prediction of the worst case from the exact sensitivities.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Linear {
    /// Y - Σ |dY/dp| δp (mm).
    pub y_min: f64,
    /// Y + Σ |dY/dp| δp (mm).
    pub y_max: f64,
    /// min over the directions of F - Σ |dF/dp| δp (N); `None` where a direction's holding force
    /// is not differentiable.
    pub holding_force_min: Option<f64>,
}

/// The nominal grasp the box is judged around.
#[derive(Debug, Clone, PartialEq)]
pub struct Nominal {
    /// The grasp.
    pub grasp: Equilibrium,
    /// Its holding force out and in (N).
    pub holding: (f64, f64),
    /// Its exact sensitivities.
    pub sensitivity: Sensitivity,
}

/// Everything `tolerance` reports for one design (one object).
#[derive(Debug, Clone, PartialEq)]
pub struct ToleranceResult {
    /// The nominal design.
    pub design: Design,
    /// The nominal grasp, `None` when the nominal design has none (the box is then unsafe).
    pub nominal: Option<Nominal>,
    /// The nominal design's verdict.
    pub verdict: Verdict,
    /// Every point of the box, corners first.
    pub points: Vec<Point>,
    /// Whether every point keeps a stable valid grasp.
    pub safe: bool,
    /// The lowest position of the grasp followed over the box.
    pub y_min: Option<Worst>,
    /// The highest.
    pub y_max: Option<Worst>,
    /// The smallest holding force (either direction), and which direction (`out`, `in`).
    pub holding_force_min: Option<(Worst, &'static str)>,
    /// The linear prediction (`None` without a nominal grasp).
    pub linear: Option<Linear>,
}

fn nominal(f: &Design) -> Option<Nominal> {
    let grasp = find_equilibria(f)
        .into_iter()
        .find(Equilibrium::is_stable_grasp)?;
    let h = holding_force(f, &grasp);
    let sensitivity = sensitivity(f, &grasp, true);
    Some(Nominal {
        holding: (h.out.force, h.inward.force),
        grasp,
        sensitivity,
    })
}

fn linear(n: &Nominal, tols: &[Tolerance]) -> Linear {
    let deltas: Vec<f64> = tols.iter().map(|t| t.delta).collect();
    let per = |d: &dyn Fn(Param) -> Option<f64>| -> Vec<Option<f64>> {
        tols.iter().map(|t| d(t.param)).collect()
    };
    let forces = n.sensitivity.holding_force.as_ref().map(|h| {
        let of = |s: &ForceSensitivity| per(&|p| s.get(p));
        (of(&h.out), of(&h.inward))
    });
    linear_from(
        n.grasp.y,
        n.holding,
        &deltas,
        &per(&|p| n.sensitivity.dy(p)),
        forces,
    )
}

/// The linear prediction of a box's worst cases from the nominal grasp's position `y` and
/// holding force (out, in), the tolerances δ and, per tolerance, dY/dp and (out, in) dF/dp:
/// Y ± Σ |dY/dp| δ and min over the directions of F - Σ |dF/dp| δ (`None` where a derivative is
/// missing: a holding force that is not differentiable).
#[allow(clippy::type_complexity)]
fn linear_from(
    y: f64,
    holding: (f64, f64),
    deltas: &[f64],
    dy: &[Option<f64>],
    forces: Option<(Vec<Option<f64>>, Vec<Option<f64>>)>,
) -> Linear {
    let spread = |d: &[Option<f64>]| -> Option<f64> {
        d.iter()
            .zip(deltas)
            .map(|(d, delta)| d.map(|d| d.abs() * delta))
            .sum()
    };
    let dy = spread(dy).unwrap_or(f64::NAN);
    let holding_force_min = forces.and_then(|(out, inward)| {
        let out = holding.0 - spread(&out)?;
        let inward = holding.1 - spread(&inward)?;
        Some(out.min(inward))
    });
    Linear {
        y_min: y - dy,
        y_max: y + dy,
        holding_force_min,
    }
}

fn evaluate(f: &Design, tols: &[Tolerance], kind: Kind, u: &[f64], y0: Option<f64>) -> Point {
    let values: Vec<f64> = tols
        .iter()
        .zip(u)
        .map(|(t, u)| match f.value(t.param) {
            Value::Number(x) => x + u * t.delta,
            Value::None => f64::NAN,
        })
        .collect();
    let mut point = Point {
        kind,
        values,
        stable_grasp: false,
        reason: Some("invalid_design"),
        y: None,
        holding_out: None,
        holding_in: None,
    };
    let Ok(g) = point_design(f, tols, u) else {
        return point;
    };
    let eqs = find_equilibria(&g);
    let verdict = Verdict::of(&g, &eqs);
    point.stable_grasp = verdict.stable_grasp;
    point.reason = verdict.reason.map(|r| r.name());
    let near = y0.unwrap_or(f64::NAN);
    let grasp = eqs
        .into_iter()
        .filter(Equilibrium::is_stable_grasp)
        .min_by(|a, b| (a.y - near).abs().total_cmp(&(b.y - near).abs()));
    if let Some(e) = grasp {
        let h = holding_force(&g, &e);
        point.y = Some(e.y);
        point.holding_out = Some(h.out.force);
        point.holding_in = Some(h.inward.force);
    }
    point
}

/// Evaluate the tolerance box `tols` (checked with [`check`]) around design `f` at its corners
/// and `samples` interior points.
pub fn tolerance_box(f: &Design, tols: &[Tolerance], samples: usize) -> ToleranceResult {
    let nominal = nominal(f);
    let verdict = Verdict::of(f, &find_equilibria(f));
    let y0 = nominal.as_ref().map(|n| n.grasp.y);
    let pts: Vec<(Kind, Vec<f64>)> = points(tols.len(), samples);
    let points: Vec<Point> = {
        use rayon::prelude::*;
        pts.par_iter()
            .map(|(kind, u)| evaluate(f, tols, *kind, u, y0))
            .collect()
    };
    let safe = nominal.is_some() && points.iter().all(|p| p.stable_grasp);
    let (y_min, y_max, holding_force_min) = worst_cases(&points);
    let linear = nominal.as_ref().map(|n| linear(n, tols));
    ToleranceResult {
        design: f.clone(),
        nominal,
        verdict,
        points,
        safe,
        y_min,
        y_max,
        holding_force_min,
        linear,
    }
}

/// The worst cases over a box's points: the lowest and highest position of the grasp followed
/// and the smallest holding force with its direction.
#[allow(clippy::type_complexity)]
fn worst_cases(points: &[Point]) -> (Option<Worst>, Option<Worst>, Option<(Worst, &'static str)>) {
    let extreme = |key: &dyn Fn(&Point) -> Option<f64>, max: bool| {
        points
            .iter()
            .enumerate()
            .filter_map(|(i, p)| key(p).map(|v| (i, v)))
            .reduce(|a, b| {
                if (b.1 > a.1) == max && b.1 != a.1 {
                    b
                } else {
                    a
                }
            })
            .map(|(point, value)| Worst { value, point })
    };
    let y_min = extreme(&|p| p.y, false);
    let y_max = extreme(&|p| p.y, true);
    let out_min = extreme(&|p| p.holding_out, false);
    let in_min = extreme(&|p| p.holding_in, false);
    let holding_force_min = match (out_min, in_min) {
        (Some(o), Some(i)) if i.value < o.value => Some((i, "in")),
        (Some(o), _) => Some((o, "out")),
        (None, Some(i)) => Some((i, "in")),
        (None, None) => None,
    };
    (y_min, y_max, holding_force_min)
}

// ---- general designs ---------------------------------------------------------------------------

/// One toleranced value of a general design: the value at `path` ± δ.
#[derive(Debug, Clone, PartialEq)]
pub struct GeneralTolerance {
    /// The value's path in the design file (`phalanx.2.length`).
    pub path: DesignPath,
    /// δ, in the value's unit, > 0.
    pub delta: f64,
    /// The argument as typed (`PATH=DELTA`), for messages.
    pub arg: String,
}

impl GeneralTolerance {
    /// Read `PATH=DELTA` (or `PATH=±DELTA`) for design `f`: PATH a numeric path of `f` with a
    /// value to vary ([`DesignPath::parse`]), DELTA a positive finite number.
    pub fn parse(f: &GeneralDesign, arg: &str) -> Result<GeneralTolerance> {
        let (name, delta) = split_delta(arg, "PATH=DELTA, e.g. phalanx.2.length=0.2")?;
        let path = DesignPath::parse(f, "--tol", name, arg)?;
        Ok(GeneralTolerance {
            path,
            delta,
            arg: arg.to_string(),
        })
    }
}

/// The general design `raw` (checked as `f`) at a point of the box: each value at p + u δ, set
/// through its path as `--set` does and checked.
pub fn general_point_design(
    raw: &RawGeneral,
    f: &GeneralDesign,
    tols: &[GeneralTolerance],
    u: &[f64],
) -> Result<GeneralDesign> {
    let mut raw = raw.clone();
    for (t, u) in tols.iter().zip(u) {
        let p0 = t.path.value(f).unwrap_or(f64::NAN);
        let origin = Origin::Flag {
            flag: "--tol".into(),
            arg: t.arg.clone(),
        };
        raw.apply_setting(
            &t.path.to_string(),
            &format!("{:e}", p0 + u * t.delta),
            origin,
        )?;
    }
    GeneralDesign::try_from(&raw)
}

/// Check a general box: no path twice, and every corner a valid design (the error names the
/// tolerance and the check that refuses the corner).
pub fn general_check(raw: &RawGeneral, f: &GeneralDesign, tols: &[GeneralTolerance]) -> Result<()> {
    for (i, t) in tols.iter().enumerate() {
        if let Some(first) = tols[..i].iter().find(|u| u.path == t.path) {
            return Err(bad(
                &t.arg,
                format!(
                    "tolerances {} a second time (first: --tol {})",
                    t.path, first.arg
                ),
            ));
        }
    }
    for (_, u) in points(tols.len(), 0) {
        if let Err(e) = general_point_design(raw, f, tols, &u) {
            let arg = match &e {
                Error::InvalidGeneral { key, .. } => tols
                    .iter()
                    .find(|t| t.path.to_string() == key.as_ref())
                    .map(|t| t.arg.clone()),
                _ => None,
            }
            .unwrap_or_else(|| tols[0].arg.clone());
            return Err(bad(&arg, format!("leaves the design's domain: {e}")));
        }
    }
    Ok(())
}

/// The nominal grasp of a general box.
#[derive(Debug, Clone, PartialEq)]
pub struct GeneralNominal {
    /// The grasp: the design's lowest stable valid precision grasp, else its lowest power grasp
    /// ([`GeneralOutcome`]); the box's points must keep a grasp of the same kind.
    pub grasp: GeneralEquilibrium,
    /// Its holding force out and in (N).
    pub holding: (f64, f64),
    /// Its sensitivities.
    pub sensitivity: GeneralSensitivity,
}

/// Everything `tolerance` reports for one general design.
#[derive(Debug, Clone, PartialEq)]
pub struct GeneralToleranceResult {
    /// The nominal design.
    pub design: GeneralDesign,
    /// The nominal grasp, `None` when the design has none (the box is then unsafe).
    pub nominal: Option<GeneralNominal>,
    /// The nominal design's class.
    pub class: GeneralClass,
    /// Every point of the box, corners first; `reason` is the point's class
    /// ([`GeneralClass::name`]) where it has no stable valid grasp of the nominal's kind.
    pub points: Vec<Point>,
    /// Whether every point keeps a stable valid grasp of the nominal's kind.
    pub safe: bool,
    /// The lowest position of the grasp followed over the box.
    pub y_min: Option<Worst>,
    /// The highest.
    pub y_max: Option<Worst>,
    /// The smallest holding force (either direction), and which direction.
    pub holding_force_min: Option<(Worst, &'static str)>,
    /// The linear prediction (`None` without a nominal grasp).
    pub linear: Option<Linear>,
}

fn kind_of(e: &GeneralEquilibrium) -> GraspKind {
    match e.grasp {
        Grasp::Precision => GraspKind::Precision,
        Grasp::Power => GraspKind::Power,
    }
}

fn general_evaluate(
    raw: &RawGeneral,
    f: &GeneralDesign,
    tols: &[GeneralTolerance],
    (kind, u): (Kind, &[f64]),
    nominal: Option<&GeneralEquilibrium>,
) -> Point {
    let values: Vec<f64> = tols
        .iter()
        .zip(u)
        .map(|(t, u)| t.path.value(f).unwrap_or(f64::NAN) + u * t.delta)
        .collect();
    let mut point = Point {
        kind,
        values,
        stable_grasp: false,
        reason: Some(GeneralClass::Invalid.name()),
        y: None,
        holding_out: None,
        holding_in: None,
    };
    let Ok(g) = general_point_design(raw, f, tols, u) else {
        return point;
    };
    let eqs = find_general_equilibria(&g);
    let want = nominal.map_or(GraspKind::Any, kind_of);
    let near = nominal.map_or(f64::NAN, |n| n.y);
    let grasp = eqs
        .iter()
        .filter(|e| want.admits(e))
        .min_by(|a, b| (a.y - near).abs().total_cmp(&(b.y - near).abs()))
        .cloned();
    point.reason = Some(GeneralOutcome::from_equilibria(eqs).class.name());
    if let Some(e) = grasp {
        let h = general_holding_force(&g, &e);
        point.stable_grasp = true;
        point.reason = None;
        point.y = Some(e.y);
        point.holding_out = Some(h.out.force);
        point.holding_in = Some(h.inward.force);
    }
    point
}

/// Evaluate the tolerance box `tols` (checked with [`general_check`]) around the general design
/// `raw` (checked as `f`) at its corners and `samples` interior points: the same points, worst
/// cases and linear prediction as [`tolerance_box`], the grasp followed at each point the stable
/// valid grasp of the nominal's kind nearest the nominal one.
pub fn general_tolerance_box(
    raw: &RawGeneral,
    f: &GeneralDesign,
    tols: &[GeneralTolerance],
    samples: usize,
) -> GeneralToleranceResult {
    use rayon::prelude::*;
    let outcome = GeneralOutcome::from_equilibria(find_general_equilibria(f));
    let nominal = outcome.grasp.clone().map(|grasp| {
        let h = general_holding_force(f, &grasp);
        let sensitivity = general_sensitivity(f, &grasp, true);
        GeneralNominal {
            holding: (h.out.force, h.inward.force),
            grasp,
            sensitivity,
        }
    });
    let pts = points(tols.len(), samples);
    let points: Vec<Point> = pts
        .par_iter()
        .map(|(kind, u)| {
            general_evaluate(raw, f, tols, (*kind, u), nominal.as_ref().map(|n| &n.grasp))
        })
        .collect();
    let safe = nominal.is_some() && points.iter().all(|p| p.stable_grasp);
    let (y_min, y_max, holding_force_min) = worst_cases(&points);
    let linear = nominal.as_ref().map(|n| {
        let deltas: Vec<f64> = tols.iter().map(|t| t.delta).collect();
        let names: Vec<String> = tols.iter().map(|t| t.path.to_string()).collect();
        let dy: Vec<Option<f64>> = names.iter().map(|p| n.sensitivity.dy(p)).collect();
        let forces = n.sensitivity.holding_force.as_ref().map(|h| {
            let of = |s: &PeakSensitivity| names.iter().map(|p| s.get(p)).collect();
            (of(&h.out), of(&h.inward))
        });
        linear_from(n.grasp.y, n.holding, &deltas, &dy, forces)
    });
    GeneralToleranceResult {
        design: f.clone(),
        nominal,
        class: outcome.class,
        points,
        safe,
        y_min,
        y_max,
        holding_force_min,
        linear,
    }
}
