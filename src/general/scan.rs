//! Scans over general designs (issue 9, item 5): the design map, the sweep and the limits that
//! `map`, `sweep` and `limits` compute for the paper's parameters, for a design in the general
//! form, each scanned value addressed by its path in the design file (`phalanx.3.max`,
//! `tendon.force`, `fourbar.a`, `Robj`; see [`RawGeneral::apply_setting`]).
//!
//! Every design of a scan is the base design with the scanned values set through the same path
//! as `--set`, then checked ([`GeneralDesign::try_from`]); its equilibria come from
//! [`find_general_equilibria`] (every active set, complete), and one rule judges them:
//! [`GeneralOutcome`]. A design that the checks refuse is a cell of its own (`invalid`), not an
//! error: a scan crosses such regions.

use rayon::prelude::*;
use serde::Serialize;

use crate::analyses::map::{GraspMeasures, Metric};
use crate::analyses::quality::{Barrier, Basin, Direction, Holding};
use crate::analyses::synthesis::{
    HoldingRecommendation, Weakest, best_holding, grid_points, holding_edge_warnings, weakest_of,
};
use crate::error::{Error, Origin, Result};
use crate::general::design::{GeneralDesign, RawGeneral};
use crate::general::equilibria::{GeneralEquilibrium, Grasp, find_general_equilibria};
use crate::general::pullout::open_configuration;
use crate::general::quality;
use crate::numerics::range::GridRange;

/// A value of a general design addressed by its path in the design file, checked to exist in
/// the design it scans.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
#[serde(transparent)]
pub struct GeneralParam {
    path: String,
}

impl GeneralParam {
    /// The path `name` of `raw`, or an error naming `option` and `text` (the argument as typed)
    /// when the design has no such value.
    pub fn parse(raw: &RawGeneral, option: &str, name: &str, text: &str) -> Result<GeneralParam> {
        let path = name.trim().to_string();
        let mut probe = raw.clone();
        probe
            .apply_setting(&path, "1", Origin::Program)
            .map_err(|e| match e {
                Error::UnknownKey { known, .. } => Error::InvalidOption {
                    option: option.to_string(),
                    value: text.to_string(),
                    reason: format!("unknown path `{path}` in this design (known: {known})"),
                },
                e => e,
            })?;
        Ok(GeneralParam { path })
    }

    /// The path, as in the design file (`phalanx.3.max`).
    pub fn path(&self) -> &str {
        &self.path
    }

    /// The value's unit: mm for lengths, rad for angles, N·mm/rad for springs, N for the tendon
    /// force, N·mm for the linkage's input torque, none for the linkage's branch.
    pub fn unit(&self) -> &'static str {
        let key = self.path.rsplit('.').next().unwrap_or("");
        match key {
            "min" | "max" | "rest" | "psi" => "rad",
            "stiffness" => "N·mm/rad",
            "force" => "N",
            "torque" => "N·mm",
            "branch" => "",
            _ => "mm",
        }
    }

    /// An axis label: the path and its unit, `phalanx.3.max [rad]`.
    pub fn label(&self) -> String {
        match self.unit() {
            "" => self.path.clone(),
            u => format!("{} [{u}]", self.path),
        }
    }
}

/// Read `PATH=FROM:TO:N` for a general design: the path (checked against `raw`) and its range.
pub fn parse_general_range(
    raw: &RawGeneral,
    option: &str,
    text: &str,
    default_points: usize,
) -> Result<(GeneralParam, GridRange)> {
    let (name, range) = text.split_once('=').ok_or_else(|| Error::InvalidOption {
        option: option.to_string(),
        value: text.to_string(),
        reason: "expected PATH=FROM:TO:N, e.g. phalanx.3.radius=80:200:25".to_string(),
    })?;
    let param = GeneralParam::parse(raw, option, name, text)?;
    Ok((param, GridRange::parse(option, range, default_points)?))
}

/// The base design `raw` with `values` set (each with the flag and argument that asked for
/// it), checked.
pub fn design_with(
    raw: &RawGeneral,
    values: &[(&GeneralParam, f64, &Origin)],
) -> Result<GeneralDesign> {
    let mut raw = raw.clone();
    for (p, v, origin) in values {
        raw.apply_setting(&p.path, &format!("{v:e}"), (*origin).clone())?;
    }
    GeneralDesign::try_from(&raw)
}

/// What a general design offers the object, judged from all its equilibria.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum GeneralClass {
    /// A valid stable precision grasp (only the distal phalanx touches).
    Precision,
    /// No valid stable precision grasp, but a valid stable power grasp.
    Power,
    /// Valid equilibria exist, none stable.
    UnstableOnly,
    /// Equilibria exist, none valid.
    NoValid,
    /// No equilibrium at all.
    NoEquilibrium,
    /// The values make an invalid design (the checks of the design file refuse it).
    Invalid,
}

impl GeneralClass {
    /// Every class, in legend order.
    pub const ALL: [GeneralClass; 6] = [
        GeneralClass::Precision,
        GeneralClass::Power,
        GeneralClass::UnstableOnly,
        GeneralClass::NoValid,
        GeneralClass::NoEquilibrium,
        GeneralClass::Invalid,
    ];

    /// The JSON and CSV name.
    pub fn name(self) -> &'static str {
        match self {
            GeneralClass::Precision => "precision",
            GeneralClass::Power => "power",
            GeneralClass::UnstableOnly => "unstable_only",
            GeneralClass::NoValid => "no_valid",
            GeneralClass::NoEquilibrium => "no_equilibrium",
            GeneralClass::Invalid => "invalid",
        }
    }
}

/// Which stable grasps a scan looks for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum GraspKind {
    /// Precision grasps only (the paper's question).
    Precision,
    /// Power grasps only.
    Power,
    /// Either.
    Any,
}

impl GraspKind {
    /// Read `precision`, `power` or `any`.
    pub fn parse(option: &str, text: &str) -> Result<GraspKind> {
        match text.trim() {
            "precision" => Ok(GraspKind::Precision),
            "power" => Ok(GraspKind::Power),
            "any" => Ok(GraspKind::Any),
            _ => Err(Error::InvalidOption {
                option: option.to_string(),
                value: text.to_string(),
                reason: "must be precision, power or any".to_string(),
            }),
        }
    }

    /// Whether `e` is a valid stable grasp of this kind.
    pub fn admits(self, e: &GeneralEquilibrium) -> bool {
        let kind = match self {
            GraspKind::Precision => e.grasp == Grasp::Precision,
            GraspKind::Power => e.grasp == Grasp::Power,
            GraspKind::Any => true,
        };
        kind && e.valid() && e.stable()
    }
}

/// One design's verdict: its class and the grasp that earns it.
#[derive(Debug, Clone, PartialEq)]
pub struct GeneralOutcome {
    /// The class.
    pub class: GeneralClass,
    /// The valid stable grasp of the class (the lowest precision grasp, else the lowest power
    /// grasp); `None` unless the class is `precision` or `power`.
    pub grasp: Option<GeneralEquilibrium>,
    /// Every equilibrium, by increasing Y (empty for an invalid design).
    pub equilibria: Vec<GeneralEquilibrium>,
}

impl GeneralOutcome {
    /// Judge a design; `None` is an invalid one.
    pub fn of(design: Option<&GeneralDesign>) -> GeneralOutcome {
        match design {
            None => GeneralOutcome {
                class: GeneralClass::Invalid,
                grasp: None,
                equilibria: Vec::new(),
            },
            Some(f) => GeneralOutcome::from_equilibria(find_general_equilibria(f)),
        }
    }

    /// Judge a design's equilibria.
    pub fn from_equilibria(equilibria: Vec<GeneralEquilibrium>) -> GeneralOutcome {
        let first = |kind: GraspKind| equilibria.iter().find(|e| kind.admits(e)).cloned();
        let (class, grasp) = if let Some(g) = first(GraspKind::Precision) {
            (GeneralClass::Precision, Some(g))
        } else if let Some(g) = first(GraspKind::Power) {
            (GeneralClass::Power, Some(g))
        } else if equilibria.iter().any(GeneralEquilibrium::valid) {
            (GeneralClass::UnstableOnly, None)
        } else if !equilibria.is_empty() {
            (GeneralClass::NoValid, None)
        } else {
            (GeneralClass::NoEquilibrium, None)
        };
        GeneralOutcome {
            class,
            grasp,
            equilibria,
        }
    }

    /// The grasp's object position (mm).
    pub fn grasp_y(&self) -> Option<f64> {
        self.grasp.as_ref().map(|g| g.y)
    }
}

/// The smallest contact force of an equilibrium (N): its margin to tensile contact.
fn smallest_force(e: &GeneralEquilibrium) -> Option<f64> {
    e.contacts.iter().map(|c| c.force).reduce(f64::min)
}

/// The smallest eigenvalue of an equilibrium's reduced Hessian: its margin to instability.
fn smallest_eigenvalue(e: &GeneralEquilibrium) -> Option<f64> {
    e.hessian.eigenvalues.iter().copied().reduce(f64::min)
}

/// A stable grasp of a general finger with the measures of [`crate::general::quality`]: what
/// [`Metric::grade`] reads for the general finger's maps, limits and designs (the basin's
/// closings start from the open hand, [`open_configuration`], as
/// [`crate::general::quality::quality`]'s do).
#[derive(Debug, Clone, Copy)]
pub struct GeneralGrasp<'a> {
    /// The design.
    pub design: &'a GeneralDesign,
    /// Its stable grasp.
    pub grasp: &'a GeneralEquilibrium,
}

impl GraspMeasures for GeneralGrasp<'_> {
    type Walk = quality::GeneralWalk;
    fn walk(&self, direction: Direction) -> quality::GeneralWalk {
        quality::walk(self.design, self.grasp, direction)
    }
    fn holding(&self, out: &quality::GeneralWalk, inward: &quality::GeneralWalk) -> Holding {
        quality::holding_of(self.design, out, inward)
    }
    fn barrier(&self, out: &quality::GeneralWalk, inward: &quality::GeneralWalk) -> Barrier {
        quality::barrier_of(self.design, out, inward)
    }
    fn basin(&self, out: &quality::GeneralWalk, inward: &quality::GeneralWalk) -> Basin {
        let start = open_configuration(self.design);
        quality::basin_of(self.design, self.grasp, &start, out, inward)
    }
    fn stiffness(&self) -> f64 {
        quality::stiffness(self.design, self.grasp)
    }
}

// ---- the design map --------------------------------------------------------------------------

/// One cell of a general design map.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GeneralCell {
    /// Value of the x path.
    pub x: f64,
    /// Value of the y path.
    pub y: f64,
    /// The class.
    pub class: GeneralClass,
    /// The grasp's object position (mm).
    pub grasp_y: Option<f64>,
    /// The grasp's joint angles θ1..θM (rad).
    pub angles: Option<Vec<f64>>,
    /// Its smallest contact force (N).
    pub contact_force: Option<f64>,
    /// The smallest eigenvalue of its reduced Hessian (its margin to instability).
    pub eigenvalue: Option<f64>,
    /// With `map --metric`: the grasp's [`Metric`] ([`Metric::grade`], as the paper form's map
    /// reads it), `null` for a cell without a grasp; absent from the JSON without `--metric`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub metric: Option<Option<f64>>,
}

/// A map's axes: each a path and its grid.
#[derive(Debug, Clone)]
pub struct GeneralMapOptions {
    /// The x axis.
    pub x: (GeneralParam, GridRange),
    /// The y axis.
    pub y: (GeneralParam, GridRange),
    /// The flags that gave them, for error messages (`--x`, `--y` and their arguments).
    pub origins: [Origin; 2],
}

/// Classify every cell of the grid, x fastest (cell `j * nx + i`), in parallel; `tick` is
/// called once per cell.
pub fn general_map(
    raw: &RawGeneral,
    opts: &GeneralMapOptions,
    tick: &(dyn Fn() + Sync),
) -> Vec<GeneralCell> {
    general_map_metric(raw, opts, None, tick)
}

/// [`general_map`] with each cell's grasp graded by `metric` (the map coloured by it, issue 12
/// item 4): the grasp of the cell's class (its lowest valid stable precision grasp, else its
/// lowest power grasp) measured by [`Metric::grade`] through [`GeneralGrasp`], in parallel over
/// the cells with the cell's equilibria.
pub fn general_map_metric(
    raw: &RawGeneral,
    opts: &GeneralMapOptions,
    metric: Option<Metric>,
    tick: &(dyn Fn() + Sync),
) -> Vec<GeneralCell> {
    let xs = opts.x.1.values();
    let ys = opts.y.1.values();
    let points: Vec<(f64, f64)> = ys
        .iter()
        .flat_map(|&y| xs.iter().map(move |&x| (x, y)))
        .collect();
    points
        .par_iter()
        .map(|&(x, y)| {
            let design = design_with(
                raw,
                &[
                    (&opts.x.0, x, &opts.origins[0]),
                    (&opts.y.0, y, &opts.origins[1]),
                ],
            )
            .ok();
            let o = GeneralOutcome::of(design.as_ref());
            let graded = metric.map(|m| {
                design.as_ref().zip(o.grasp.as_ref()).map(|(f, g)| {
                    m.grade(&GeneralGrasp {
                        design: f,
                        grasp: g,
                    })
                })
            });
            tick();
            GeneralCell {
                x,
                y,
                class: o.class,
                grasp_y: o.grasp_y(),
                angles: o.grasp.as_ref().map(|g| g.angles.clone()),
                contact_force: o.grasp.as_ref().and_then(smallest_force),
                eigenvalue: o.grasp.as_ref().and_then(smallest_eigenvalue),
                metric: graded,
            }
        })
        .collect()
}

// ---- the sweep -------------------------------------------------------------------------------

/// One labelled design of a general sweep: the base design with these values set, as `--series`
/// and `--vary` give them (the general form's counterpart of
/// [`crate::finger::variants::Variant`]).
#[derive(Debug, Clone, PartialEq)]
pub struct GeneralVariant {
    /// Legend text: the settings that distinguish it, `PATH=V, ...` as typed (empty for the
    /// base design alone).
    pub label: String,
    /// The values, each with the flag and argument that set it.
    pub values: Vec<(GeneralParam, f64, Origin)>,
}

impl GeneralVariant {
    /// The base design alone.
    pub fn base() -> GeneralVariant {
        GeneralVariant {
            label: String::new(),
            values: Vec::new(),
        }
    }
}

/// One `PATH=V` setting of `--series` or `--vary` (`text` the whole argument, for messages):
/// the path checked against `raw` and refused where `reserved` names it (the swept `--over`
/// value, a `--set`, the objects: each path with the reason), the value a number.
fn variant_setting(
    raw: &RawGeneral,
    option: &str,
    text: &str,
    path: &str,
    value: &str,
    reserved: &[(String, String)],
) -> Result<(GeneralParam, f64)> {
    let bad = |reason: String| Error::InvalidOption {
        option: option.to_string(),
        value: text.to_string(),
        reason,
    };
    let param = GeneralParam::parse(raw, option, path, text)?;
    if let Some((_, why)) = reserved.iter().find(|(p, _)| p == param.path()) {
        return Err(bad(format!(
            "sets `{}`, which {why}: drop one of them",
            param.path()
        )));
    }
    let v = value.trim();
    let x = v
        .parse::<f64>()
        .ok()
        .filter(|x| !x.is_nan())
        .ok_or_else(|| {
            bad(format!(
                "the value `{v}` of `{}` is not a number",
                param.path()
            ))
        })?;
    Ok((param, x))
}

/// The labelled designs of a general sweep: one per `--series` spec (comma-separated
/// `PATH=V` settings applied to the base), each crossed with every value of
/// `--vary PATH=V1,V2,...`; without either, the base design alone. The same crossing and
/// labels as the paper form's [`crate::finger::variants::expand`]; each value applied through
/// [`design_with`], as `--set` and `--over` apply theirs. Refused (naming the argument): a path
/// the design does not have, one in `reserved` (path and the reason it is taken), a value that
/// is not a number, a path set twice in one design, a variant that makes no valid design.
pub fn general_variants(
    raw: &RawGeneral,
    series: &[String],
    vary: Option<&str>,
    reserved: &[(String, String)],
) -> Result<Vec<GeneralVariant>> {
    let mut specs: Vec<GeneralVariant> = Vec::new();
    for text in series {
        let origin = Origin::Flag {
            flag: "--series".into(),
            arg: text.clone(),
        };
        let mut v = GeneralVariant::base();
        let mut labels = Vec::new();
        for part in text.split(',').map(str::trim).filter(|p| !p.is_empty()) {
            let (path, value) = part.split_once('=').ok_or_else(|| Error::InvalidOption {
                option: "--series".to_string(),
                value: text.clone(),
                reason: format!(
                    "`{part}` is not PATH=VALUE: expected PATH=V,PATH=V,..., e.g. --series \"phalanx.3.radius=60,tendon.force=10\""
                ),
            })?;
            let (param, x) = variant_setting(raw, "--series", text, path, value, reserved)?;
            if v.values.iter().any(|(p, _, _)| p == &param) {
                return Err(Error::InvalidOption {
                    option: "--series".to_string(),
                    value: text.clone(),
                    reason: format!("sets `{}` twice", param.path()),
                });
            }
            labels.push(format!("{}={}", param.path(), value.trim()));
            v.values.push((param, x, origin.clone()));
        }
        if v.values.is_empty() {
            return Err(Error::InvalidOption {
                option: "--series".to_string(),
                value: text.clone(),
                reason: "lists no setting".to_string(),
            });
        }
        v.label = labels.join(", ");
        specs.push(v);
    }
    if specs.is_empty() {
        specs.push(GeneralVariant::base());
    }
    let varied: Vec<Option<(GeneralParam, f64, String)>> = match vary {
        None => vec![None],
        Some(text) => {
            let (path, values) = text.split_once('=').ok_or_else(|| Error::InvalidOption {
                option: "--vary".to_string(),
                value: text.to_string(),
                reason: "expected PATH=V1,V2,..., e.g. --vary phalanx.3.radius=60,80,120"
                    .to_string(),
            })?;
            let mut out = Vec::new();
            for value in values.split(',').map(str::trim).filter(|v| !v.is_empty()) {
                let (param, x) = variant_setting(raw, "--vary", text, path, value, reserved)?;
                out.push(Some((param, x, value.to_string())));
            }
            if out.is_empty() {
                return Err(Error::InvalidOption {
                    option: "--vary".to_string(),
                    value: text.to_string(),
                    reason: "lists no value".to_string(),
                });
            }
            out
        }
    };
    let vary_origin = Origin::Flag {
        flag: "--vary".into(),
        arg: vary.unwrap_or_default().to_string(),
    };
    let mut out = Vec::new();
    for spec in &specs {
        for extra in &varied {
            let mut v = spec.clone();
            if let Some((param, x, typed)) = extra {
                if v.values.iter().any(|(p, _, _)| p == param) {
                    return Err(Error::InvalidOption {
                        option: "--vary".to_string(),
                        value: vary.unwrap_or_default().to_string(),
                        reason: format!(
                            "varies `{}`, which `--series {}` sets: drop one of them",
                            param.path(),
                            v.label
                        ),
                    });
                }
                let item = format!("{}={typed}", param.path());
                v.label = if v.label.is_empty() {
                    item
                } else {
                    format!("{}, {item}", v.label)
                };
                v.values.push((param.clone(), *x, vary_origin.clone()));
            }
            let values: Vec<(&GeneralParam, f64, &Origin)> =
                v.values.iter().map(|(p, x, o)| (p, *x, o)).collect();
            design_with(raw, &values)?;
            out.push(v);
        }
    }
    Ok(out)
}

/// One design of a general sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct GeneralSweepRow {
    /// The variant's label ([`GeneralVariant::label`]; empty for the base design alone).
    pub series: String,
    /// The object radius (mm).
    pub robj: f64,
    /// The swept value.
    pub value: f64,
    /// The design's outcome (every equilibrium, the class, the grasp).
    pub outcome: GeneralOutcome,
}

/// Every equilibrium of each variant's design as `over` runs through its grid, for each object
/// radius, in parallel (rows by variant, then object, then value); `tick` is called once per
/// design.
pub fn general_sweep(
    raw: &RawGeneral,
    variants: &[GeneralVariant],
    over: &(GeneralParam, GridRange),
    origin: &Origin,
    objects: &[(f64, Origin)],
    tick: &(dyn Fn() + Sync),
) -> Result<Vec<GeneralSweepRow>> {
    let robj = GeneralParam::parse(raw, "--objects", "Robj", "Robj")?;
    let values = over.1.values();
    let jobs: Vec<(&GeneralVariant, usize, f64)> = variants
        .iter()
        .flat_map(|v| {
            let values = &values;
            (0..objects.len()).flat_map(move |k| values.iter().map(move |&x| (v, k, x)))
        })
        .collect();
    Ok(jobs
        .par_iter()
        .map(|&(variant, k, value)| {
            let (r, ref r_origin) = objects[k];
            let mut set: Vec<(&GeneralParam, f64, &Origin)> = vec![(&robj, r, r_origin)];
            set.extend(variant.values.iter().map(|(p, x, o)| (p, *x, o)));
            set.push((&over.0, value, origin));
            let design = design_with(raw, &set).ok();
            let outcome = GeneralOutcome::of(design.as_ref());
            tick();
            GeneralSweepRow {
                series: variant.label.clone(),
                robj: r,
                value,
                outcome,
            }
        })
        .collect())
}

// ---- the limits ------------------------------------------------------------------------------

/// One feasible interval of the limits' parameter and why it ends on each side.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GeneralInterval {
    /// The lowest feasible value found (to the tolerance).
    pub lower: f64,
    /// Why the grasp is gone below `lower`: `range_end` (the scan ends there), `invalid_design`,
    /// `no_equilibrium`, `neutral_stability` (the grasp meets an unstable partner and
    /// vanishes, or turns unstable), or the violation that the grasp's continuation has
    /// (`tensile_contact`, `beyond_tip`, `leaves_limit`, `penetrates_profile_2`, ...).
    pub lower_reason: String,
    /// The highest feasible value found.
    pub upper: f64,
    /// Why it is gone above `upper`.
    pub upper_reason: String,
}

/// The feasible intervals at one abscissa value for one object.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GeneralLimitsRow {
    /// The object radius (mm).
    pub robj: f64,
    /// The abscissa's value.
    pub over: f64,
    /// The intervals, ascending.
    pub intervals: Vec<GeneralInterval>,
    /// Without an interval: the classes the scan met (`no_valid`, `unstable_only`, ...).
    pub reasons: Vec<String>,
}

/// What the limits scan.
#[derive(Debug, Clone)]
pub struct GeneralLimitsOptions {
    /// The parameter whose feasible intervals are sought, its scan, and the flag that gave it.
    pub param: (GeneralParam, GridRange, Origin),
    /// The abscissa, its grid and its flag.
    pub over: (GeneralParam, GridRange, Origin),
    /// The object radii (mm) and where each came from.
    pub objects: Vec<(f64, Origin)>,
    /// The grasps that count.
    pub kind: GraspKind,
    /// Precision of each end, in the parameter's unit.
    pub tolerance: f64,
}

/// The equilibria of one row's designs as the parameter changes.
struct Row<'a> {
    raw: RawGeneral,
    opts: &'a GeneralLimitsOptions,
}

impl Row<'_> {
    fn outcome(&self, value: f64) -> GeneralOutcome {
        let p = &self.opts.param;
        GeneralOutcome::of(design_with(&self.raw, &[(&p.0, value, &p.2)]).ok().as_ref())
    }

    fn grasp(&self, o: &GeneralOutcome) -> Option<GeneralEquilibrium> {
        o.equilibria
            .iter()
            .find(|e| self.opts.kind.admits(e))
            .cloned()
    }

    /// Bisect [inside, outside] (inside feasible) to the tolerance; the last feasible value and
    /// why the grasp is gone beyond it.
    /// `at` gives the scan's outcomes of the two starting values, already computed.
    fn end(&self, mut inside: f64, mut outside: f64, at: [&GeneralOutcome; 2]) -> (f64, String) {
        let tol = self.opts.tolerance;
        let mut last_in = at[0].clone();
        let mut last_out = at[1].clone();
        for _ in 0..200 {
            if (outside - inside).abs() <= tol {
                break;
            }
            let mid = 0.5 * (inside + outside);
            let o = self.outcome(mid);
            if self.grasp(&o).is_some() {
                inside = mid;
                last_in = o;
            } else {
                outside = mid;
                last_out = o;
            }
        }
        (inside, self.reason(&last_in, &last_out))
    }

    /// Why the grasp of `inside` is not in `outside`: what became of its continuation (the
    /// equilibrium of the same contacts and bounds nearest to it).
    fn reason(&self, inside: &GeneralOutcome, outside: &GeneralOutcome) -> String {
        if outside.class == GeneralClass::Invalid {
            return "invalid_design".to_string();
        }
        let Some(g) = self.grasp(inside) else {
            return "no_equilibrium".to_string();
        };
        let same_set = |e: &&GeneralEquilibrium| {
            e.contacts
                .iter()
                .map(|c| c.candidate)
                .eq(g.contacts.iter().map(|c| c.candidate))
                && e.limits
                    .iter()
                    .map(|l| (l.joint, l.bound))
                    .eq(g.limits.iter().map(|l| (l.joint, l.bound)))
        };
        let twin = outside
            .equilibria
            .iter()
            .filter(same_set)
            .min_by(|a, b| (a.y - g.y).abs().total_cmp(&(b.y - g.y).abs()));
        match twin {
            Some(t) if t.stable() => t
                .violations
                .first()
                .cloned()
                .unwrap_or_else(|| "no_equilibrium".to_string()),
            Some(_) => "neutral_stability".to_string(),
            None => {
                let partner = inside
                    .equilibria
                    .iter()
                    .filter(same_set)
                    .any(|e| !e.stable());
                if partner {
                    "neutral_stability"
                } else {
                    "no_equilibrium"
                }
                .to_string()
            }
        }
    }

    /// The feasible intervals along the parameter's scan, and without one the classes met.
    fn intervals(&self) -> (Vec<GeneralInterval>, Vec<String>) {
        let xs = self.opts.param.1.values();
        let outcomes: Vec<GeneralOutcome> = xs.iter().map(|&x| self.outcome(x)).collect();
        let ok: Vec<bool> = outcomes.iter().map(|o| self.grasp(o).is_some()).collect();
        let mut reasons: Vec<String> = Vec::new();
        if !ok.contains(&true) {
            for o in &outcomes {
                let name = o.class.name().to_string();
                if !reasons.contains(&name) {
                    reasons.push(name);
                }
            }
        }
        let mut out = Vec::new();
        let mut k = 0;
        while k < xs.len() {
            if !ok[k] {
                k += 1;
                continue;
            }
            let start = k;
            while k + 1 < xs.len() && ok[k + 1] {
                k += 1;
            }
            let (lo, lo_reason) = if start == 0 {
                (xs[0], "range_end".to_string())
            } else {
                self.end(
                    xs[start],
                    xs[start - 1],
                    [&outcomes[start], &outcomes[start - 1]],
                )
            };
            let (hi, hi_reason) = if k + 1 == xs.len() {
                (xs[k], "range_end".to_string())
            } else {
                self.end(xs[k], xs[k + 1], [&outcomes[k], &outcomes[k + 1]])
            };
            out.push(GeneralInterval {
                lower: lo,
                lower_reason: lo_reason,
                upper: hi,
                upper_reason: hi_reason,
            });
            k += 1;
        }
        (out, reasons)
    }
}

/// For each object and each value of the abscissa, the intervals of the parameter in which a
/// valid stable grasp of the asked kind exists, each end bisected to the tolerance, in
/// parallel over the rows; `tick` is called once per row.
pub fn general_limits(
    raw: &RawGeneral,
    opts: &GeneralLimitsOptions,
    tick: &(dyn Fn() + Sync),
) -> Result<Vec<GeneralLimitsRow>> {
    if !(opts.tolerance > 0.0) {
        return Err(Error::InvalidOption {
            option: "--tolerance".into(),
            value: opts.tolerance.to_string(),
            reason: "must be positive".into(),
        });
    }
    let robj = GeneralParam::parse(raw, "--objects", "Robj", "Robj")?;
    let overs = opts.over.1.values();
    let jobs: Vec<(usize, f64)> = (0..opts.objects.len())
        .flat_map(|k| overs.iter().map(move |&v| (k, v)))
        .collect();
    jobs.par_iter()
        .map(|&(k, over)| {
            let (r, ref r_origin) = opts.objects[k];
            let row = Row {
                raw: row_base(raw, opts, &robj, (r, r_origin), over)?,
                opts,
            };
            let (intervals, reasons) = row.intervals();
            tick();
            Ok(GeneralLimitsRow {
                robj: r,
                over,
                intervals,
                reasons,
            })
        })
        .collect()
}

/// The base design of one row of the limits: `raw` with the object's radius (and where it came
/// from) and the abscissa's value set; the row's designs set the parameter on it.
fn row_base(
    raw: &RawGeneral,
    opts: &GeneralLimitsOptions,
    robj: &GeneralParam,
    (r, r_origin): (f64, &Origin),
    over: f64,
) -> Result<RawGeneral> {
    let mut base = raw.clone();
    base.apply_setting(robj.path(), &format!("{r:e}"), r_origin.clone())?;
    base.apply_setting(
        opts.over.0.path(),
        &format!("{over:e}"),
        opts.over.2.clone(),
    )?;
    Ok(base)
}

/// The [`Metric`] of the grasp at the midpoint of each interval of each row (`None` where the
/// midpoint's design has no valid stable grasp of the kind asked): how good the grasps inside
/// the feasible intervals are, as the paper form's
/// [`crate::analyses::limits::interval_metrics`] grades them. One list per row, in the rows'
/// order; the rows in parallel, `tick` called once per row.
pub fn general_interval_metrics(
    raw: &RawGeneral,
    opts: &GeneralLimitsOptions,
    rows: &[GeneralLimitsRow],
    metric: Metric,
    tick: &(dyn Fn() + Sync),
) -> Result<Vec<Vec<Option<f64>>>> {
    let robj = GeneralParam::parse(raw, "--objects", "Robj", "Robj")?;
    rows.par_iter()
        .map(|r| {
            let program = Origin::Program;
            let origin = opts
                .objects
                .iter()
                .find(|o| o.0.to_bits() == r.robj.to_bits())
                .map_or(&program, |o| &o.1);
            let row = Row {
                raw: row_base(raw, opts, &robj, (r.robj, origin), r.over)?,
                opts,
            };
            let values = r
                .intervals
                .iter()
                .map(|i| {
                    let mid = 0.5 * (i.lower + i.upper);
                    let p = &opts.param;
                    let f = design_with(&row.raw, &[(&p.0, mid, &p.2)]).ok()?;
                    let o = GeneralOutcome::from_equilibria(find_general_equilibria(&f));
                    let g = row.grasp(&o)?;
                    Some(metric.grade(&GeneralGrasp {
                        design: &f,
                        grasp: &g,
                    }))
                })
                .collect();
            tick();
            Ok(values)
        })
        .collect()
}

impl crate::analyses::synthesis::Span for GeneralInterval {
    fn lower(&self) -> f64 {
        self.lower
    }
    fn upper(&self) -> f64 {
        self.upper
    }
    fn lower_binds(&self) -> bool {
        self.lower_reason != "range_end"
    }
    fn upper_binds(&self) -> bool {
        self.upper_reason != "range_end"
    }
    fn lower_from(&mut self, other: &Self) {
        self.lower = other.lower;
        self.lower_reason.clone_from(&other.lower_reason);
    }
    fn upper_from(&mut self, other: &Self) {
        self.upper = other.upper;
        self.upper_reason.clone_from(&other.upper_reason);
    }
}

// ---- the design region -----------------------------------------------------------------------

/// The intervals of the ordinate that hold every object, at one abscissa value.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GeneralBand {
    /// The abscissa's value.
    pub x: f64,
    /// The ordinate's intervals in which every object has a valid stable grasp of the kind asked.
    pub intervals: Vec<GeneralInterval>,
    /// Why there is none: per object without an interval, `Robj 40: unstable_only` with the
    /// classes its scan met, or `no_common_interval`.
    pub reasons: Vec<String>,
}

/// The recommended design: the middle of the common interval with the largest margin.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GeneralRecommendation {
    /// The abscissa.
    pub x: f64,
    /// The ordinate, midway between the interval's ends.
    pub y: f64,
    /// Distance from `y` to the nearest end that is a real limit; `None` where both ends are
    /// only the scan's.
    pub margin: Option<f64>,
    /// The interval it sits in.
    pub interval: GeneralInterval,
}

/// The design region of a general finger and its recommendation (Section IV.A for any finger).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GeneralSynthesis {
    /// One band per abscissa value.
    pub bands: Vec<GeneralBand>,
    /// `None` when no design of the scanned region holds every object.
    pub recommended: Option<GeneralRecommendation>,
    /// Where the recommendation sits on the edge of the scan.
    pub warnings: Vec<String>,
}

/// The region of (x, y) in which every object has a valid stable grasp of the asked kind: per
/// abscissa value, the intersection of the objects' feasible intervals of the ordinate (the
/// limits of `opts`, with the ordinate as its parameter and the abscissa as its `over`), and the
/// middle of the common interval with the largest margin to every limit.
pub fn general_synthesis(
    raw: &RawGeneral,
    opts: &GeneralLimitsOptions,
    tick: &(dyn Fn() + Sync),
) -> Result<GeneralSynthesis> {
    use crate::analyses::synthesis::{best, common, edge_warnings, margin};
    let rows = general_limits(raw, opts, tick)?;
    let bands: Vec<GeneralBand> = opts
        .over
        .1
        .values()
        .into_iter()
        .map(|x| {
            let rows: Vec<(f64, &[GeneralInterval], String)> = rows
                .iter()
                .filter(|r| r.over.to_bits() == x.to_bits())
                .map(|r| (r.robj, r.intervals.as_slice(), r.reasons.join(", ")))
                .collect();
            let (intervals, reasons) = common(&rows);
            GeneralBand {
                x,
                intervals,
                reasons,
            }
        })
        .collect();
    let best = best(bands.iter().map(|b| (b.x, b.intervals.as_slice())));
    let recommended = best.map(|(x, i)| GeneralRecommendation {
        x,
        y: 0.5 * (i.lower + i.upper),
        margin: margin(i),
        interval: i.clone(),
    });
    let names = (opts.over.0.path(), opts.param.0.path());
    let warnings = best.map_or_else(Vec::new, |(x, i)| {
        edge_warnings(x, i, names, &opts.over.1, "widen --y")
    });
    Ok(GeneralSynthesis {
        bands,
        recommended,
        warnings,
    })
}

/// The grid points of a general design region: each abscissa of a band × each value of the
/// ordinate's scan (`opts.param`) inside one of its common intervals, with that interval (the
/// candidates of [`general_holding_design`]).
pub fn general_feasible_points(
    opts: &GeneralLimitsOptions,
    s: &GeneralSynthesis,
) -> Vec<(f64, f64, GeneralInterval)> {
    grid_points(
        s.bands.iter().map(|b| (b.x, b.intervals.as_slice())),
        &opts.param.1,
    )
}

/// The smallest holding force over the objects of the general design `raw` with the abscissa
/// at `x` and the ordinate at `y` ([`Weakest`], each grasp's holding force read by
/// [`crate::analyses::quality::Holding::weakest`]): the grasp of each object is the lowest valid
/// stable grasp of the kind `opts.kind` asks; `None` when some object has none (or the values
/// make an invalid design).
pub fn general_weakest_grasp(
    raw: &RawGeneral,
    opts: &GeneralLimitsOptions,
    (x, y): (f64, f64),
) -> Result<Option<Weakest>> {
    let robj = GeneralParam::parse(raw, "--objects", "Robj", "Robj")?;
    weakest_of(opts.objects.iter().map(|o| o.0), |r| {
        let origin = opts
            .objects
            .iter()
            .find(|o| o.0.to_bits() == r.to_bits())
            .map_or(Origin::Program, |o| o.1.clone());
        let set = [
            (&robj, r, &origin),
            (&opts.over.0, x, &opts.over.2),
            (&opts.param.0, y, &opts.param.2),
        ];
        let Ok(f) = design_with(raw, &set) else {
            return Ok(None);
        };
        Ok(find_general_equilibria(&f)
            .iter()
            .find(|e| opts.kind.admits(e))
            .map(|g| quality::holding_force(&f, g)))
    })
}

/// `design --objective holding_force` for a general design: among the grid points of the region
/// of `s` ([`general_feasible_points`]) where every object has a valid stable grasp of the kind
/// asked, the one whose smallest holding force over the objects is largest (the first of equal
/// ones, by abscissa then ordinate), as the paper form's
/// [`crate::analyses::synthesis::holding_force_design`] picks it; `None` when no grid point
/// holds every object. The points in parallel, `tick` called once per point.
pub fn general_holding_design(
    raw: &RawGeneral,
    opts: &GeneralLimitsOptions,
    s: &GeneralSynthesis,
    tick: &(dyn Fn() + Sync),
) -> Result<Option<HoldingRecommendation<GeneralInterval>>> {
    let candidates = general_feasible_points(opts, s);
    let scored: Vec<Option<HoldingRecommendation<GeneralInterval>>> = candidates
        .into_par_iter()
        .map(|(x, y, interval)| {
            let found = general_weakest_grasp(raw, opts, (x, y))?.map(|w| HoldingRecommendation {
                x,
                y,
                holding_force: w,
                interval,
            });
            tick();
            Ok(found)
        })
        .collect::<Result<_>>()?;
    Ok(best_holding(scored.into_iter().flatten()))
}

/// Sentences about a general holding-force recommendation on the edge of the scanned abscissa
/// or of the ordinate's scan (widen `--x` or `--y`).
pub fn general_holding_warnings(
    opts: &GeneralLimitsOptions,
    r: &HoldingRecommendation<GeneralInterval>,
) -> Vec<String> {
    holding_edge_warnings(
        (r.x, r.y),
        (opts.over.0.path(), opts.param.0.path()),
        &opts.over.1,
        &opts.param.1,
        "--y",
    )
}
