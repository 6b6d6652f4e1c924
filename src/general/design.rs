//! The general finger's design file (GENERAL.md, "Design file"): the raw values as read from TOML
//! or `--set`-style overrides, each with its origin, and the checked [`GeneralDesign`] built from
//! them with `GeneralDesign::try_from(&raw)`.
//!
//! Units: mm, N, rad, N·mm/rad, N·mm.

use std::f64::consts::PI;
use std::path::Path;

use serde::Deserialize;
use toml::Spanned;

use crate::error::{Error, Origin, Result};
use crate::finger::design::{Design, Phalanx as PaperPhalanx, Value};

/// A number as read, with where it came from.
#[derive(Debug, Clone, PartialEq)]
pub struct RawNum {
    /// The value (possibly NaN or infinite; checked later). `None` means "absent" (a bound or
    /// a radius removed by a `--set ...=none`).
    pub value: Option<f64>,
    /// Where it came from.
    pub origin: Origin,
}

/// A torque table as read: (θ in rad, T in N·mm) points.
#[derive(Debug, Clone, PartialEq)]
pub struct RawTable {
    /// The points, in file order.
    pub points: Vec<(f64, f64)>,
    /// Where the table was written.
    pub origin: Origin,
}

/// One `[[phalanx]]` table as read.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct RawPhalanx {
    /// `length` (mm).
    pub length: Option<RawNum>,
    /// `pulley` (mm), tendon only.
    pub pulley: Option<RawNum>,
    /// `thickness` (mm).
    pub thickness: Option<RawNum>,
    /// `radius` (mm), concave arc; absent = straight.
    pub radius: Option<RawNum>,
    /// `min` (rad).
    pub min: Option<RawNum>,
    /// `max` (rad).
    pub max: Option<RawNum>,
    /// `stiffness` (N·mm/rad).
    pub stiffness: Option<RawNum>,
    /// `rest` (rad).
    pub rest: Option<RawNum>,
    /// `torque` table.
    pub torque: Option<RawTable>,
    /// Where the table starts.
    pub origin: Option<Origin>,
}

/// The `[fourbar]` table as read.
#[derive(Debug, Clone, PartialEq)]
pub struct RawFourBar {
    /// Input link length a (mm).
    pub a: Option<RawNum>,
    /// Coupler length b (mm).
    pub b: Option<RawNum>,
    /// Distance c of the coupler pin from the distal joint (mm).
    pub c: Option<RawNum>,
    /// Angle ψ of the coupler pin from the distal phalanx's axis (rad).
    pub psi: Option<RawNum>,
    /// Actuator torque Ta on the input link (N·mm).
    pub torque: Option<RawNum>,
    /// Assembly branch, +1 or -1.
    pub branch: Option<RawNum>,
    /// Where the table starts.
    pub origin: Origin,
}

/// A general design as read, before any check: what the TOML file and the overrides say.
#[derive(Debug, Clone, PartialEq)]
pub struct RawGeneral {
    /// `L0` (mm).
    pub l0: Option<RawNum>,
    /// `Robj` (mm).
    pub robj: Option<RawNum>,
    /// `[tendon] force` (N), if there is a `[tendon]` table.
    pub tendon: Option<(Option<RawNum>, Origin)>,
    /// The `[fourbar]` table, if any.
    pub fourbar: Option<RawFourBar>,
    /// The `[[phalanx]]` tables, proximal first.
    pub phalanges: Vec<RawPhalanx>,
}

// ---- TOML reading ----------------------------------------------------------------------------

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct FileDesign {
    #[serde(rename = "L0")]
    l0: Option<Spanned<f64>>,
    #[serde(rename = "Robj")]
    robj: Option<Spanned<f64>>,
    tendon: Option<Spanned<FileTendon>>,
    fourbar: Option<Spanned<FileFourBar>>,
    #[serde(default)]
    phalanx: Vec<Spanned<FilePhalanx>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct FileTendon {
    force: Option<Spanned<f64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct FileFourBar {
    a: Option<Spanned<f64>>,
    b: Option<Spanned<f64>>,
    c: Option<Spanned<f64>>,
    psi: Option<Spanned<f64>>,
    torque: Option<Spanned<f64>>,
    branch: Option<Spanned<f64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct FilePhalanx {
    length: Option<Spanned<f64>>,
    pulley: Option<Spanned<f64>>,
    thickness: Option<Spanned<f64>>,
    radius: Option<Spanned<f64>>,
    min: Option<Spanned<f64>>,
    max: Option<Spanned<f64>>,
    stiffness: Option<Spanned<f64>>,
    rest: Option<Spanned<f64>>,
    torque: Option<Spanned<Vec<[f64; 2]>>>,
}

/// 1-based line of a byte offset in `text`.
fn line_of(text: &str, offset: usize) -> usize {
    text[..offset.min(text.len())].matches('\n').count() + 1
}

impl RawGeneral {
    /// Read a general design from TOML text (`path` is for messages). Unknown keys, missing
    /// tables and values of the wrong type are errors that name the file and line.
    pub fn from_toml(path: &Path, text: &str) -> Result<RawGeneral> {
        let file: FileDesign = toml::from_str(text).map_err(|e| {
            let offset = e.span().map_or(0, |s| s.start);
            let line_start = text[..offset.min(text.len())]
                .rfind('\n')
                .map_or(0, |i| i + 1);
            Error::Toml {
                path: path.to_path_buf(),
                line: line_of(text, offset),
                column: offset.saturating_sub(line_start) + 1,
                message: e.message().to_string(),
            }
        })?;
        let origin = |start: usize| Origin::File {
            path: path.to_path_buf(),
            line: line_of(text, start),
        };
        let num = |s: Option<Spanned<f64>>| {
            s.map(|s| RawNum {
                origin: origin(s.span().start),
                value: Some(s.into_inner()),
            })
        };
        let tendon = file.tendon.map(|t| {
            let o = origin(t.span().start);
            (num(t.into_inner().force), o)
        });
        let fourbar = file.fourbar.map(|f| {
            let o = origin(f.span().start);
            let f = f.into_inner();
            RawFourBar {
                a: num(f.a),
                b: num(f.b),
                c: num(f.c),
                psi: num(f.psi),
                torque: num(f.torque),
                branch: num(f.branch),
                origin: o,
            }
        });
        let phalanges = file
            .phalanx
            .into_iter()
            .map(|p| {
                let o = origin(p.span().start);
                let p = p.into_inner();
                RawPhalanx {
                    length: num(p.length),
                    pulley: num(p.pulley),
                    thickness: num(p.thickness),
                    radius: num(p.radius),
                    min: num(p.min),
                    max: num(p.max),
                    stiffness: num(p.stiffness),
                    rest: num(p.rest),
                    torque: p.torque.map(|t| RawTable {
                        origin: origin(t.span().start),
                        points: t.into_inner().into_iter().map(|[a, b]| (a, b)).collect(),
                    }),
                    origin: Some(o),
                }
            })
            .collect();
        Ok(RawGeneral {
            l0: num(file.l0),
            robj: num(file.robj),
            tendon,
            fourbar,
            phalanges,
        })
    }

    /// Read a design file.
    pub fn from_file(path: &Path) -> Result<RawGeneral> {
        let text = std::fs::read_to_string(path).map_err(|source| Error::ReadFile {
            path: path.to_path_buf(),
            source,
        })?;
        RawGeneral::from_toml(path, &text)
    }

    /// Override one value by its path in the design file, as `--set` does: `L0`, `Robj`,
    /// `tendon.force`, `fourbar.a` (`b`, `c`, `psi`, `torque`, `branch`), `phalanx.N.KEY` with N
    /// from 1 and KEY one of `length`, `pulley`, `thickness`, `radius`, `min`, `max`,
    /// `stiffness`, `rest`. `text` is a number, `inf` or `none` (removes an optional value).
    /// Errors name the path, the value and `origin`.
    pub fn apply_setting(&mut self, path: &str, text: &str, origin: Origin) -> Result<()> {
        let key = path.trim();
        let unknown = |known: &str| Error::UnknownKey {
            key: key.to_string(),
            origin: origin.clone(),
            known: known.to_string(),
        };
        let value = match Value::parse(text) {
            Ok(Value::Number(x)) => Some(x),
            Ok(Value::None) => None,
            Err(reason) => {
                return Err(Error::BadValue {
                    key: key.to_string(),
                    value: text.to_string(),
                    origin,
                    reason,
                });
            }
        };
        let parts: Vec<&str> = key.split('.').collect();
        let num = Some(RawNum {
            value,
            origin: origin.clone(),
        });
        const TOP: &str = "L0, Robj, tendon.force, fourbar.{a,b,c,psi,torque,branch}, \
                           phalanx.N.{length,pulley,thickness,radius,min,max,stiffness,rest}";
        let slot: &mut Option<RawNum> = match parts.as_slice() {
            ["L0"] => &mut self.l0,
            ["Robj"] => &mut self.robj,
            ["tendon", "force"] => match &mut self.tendon {
                Some((force, _)) => force,
                None => return Err(unknown("the design has no [tendon] table")),
            },
            ["fourbar", k] => {
                let Some(f) = &mut self.fourbar else {
                    return Err(unknown("the design has no [fourbar] table"));
                };
                match *k {
                    "a" => &mut f.a,
                    "b" => &mut f.b,
                    "c" => &mut f.c,
                    "psi" => &mut f.psi,
                    "torque" => &mut f.torque,
                    "branch" => &mut f.branch,
                    _ => return Err(unknown("fourbar.{a,b,c,psi,torque,branch}")),
                }
            }
            ["phalanx", n, k] => {
                let m = self.phalanges.len();
                let index = n.parse::<usize>().ok().filter(|&i| i >= 1 && i <= m);
                let Some(i) = index else {
                    return Err(unknown(&format!("phalanx numbers 1..={m}")));
                };
                let p = &mut self.phalanges[i - 1];
                match *k {
                    "length" => &mut p.length,
                    "pulley" => &mut p.pulley,
                    "thickness" => &mut p.thickness,
                    "radius" => &mut p.radius,
                    "min" => &mut p.min,
                    "max" => &mut p.max,
                    "stiffness" => &mut p.stiffness,
                    "rest" => &mut p.rest,
                    _ => {
                        return Err(unknown(
                            "phalanx.N.{length,pulley,thickness,radius,min,max,stiffness,rest}",
                        ));
                    }
                }
            }
            _ => return Err(unknown(TOP)),
        };
        *slot = num;
        Ok(())
    }

    /// Apply one `--set PATH=VALUE` argument (see [`RawGeneral::apply_setting`]).
    pub fn apply_set(&mut self, arg: &str) -> Result<()> {
        let (key, text) = arg.split_once('=').ok_or_else(|| Error::MalformedSet {
            arg: arg.to_string(),
        })?;
        let origin = Origin::Set {
            arg: arg.to_string(),
        };
        self.apply_setting(key, text, origin)
    }
}

// ---- the checked design ------------------------------------------------------------------------

/// The contact surface of a phalanx (GENERAL.md, "Profile of phalanx i").
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Profile {
    /// The straight line Ji + di ni + s ui, s in [0, Li].
    Straight,
    /// A concave circular arc of radius R (mm) with centre Ji + (R + di) ni (Eq. 6).
    Arc {
        /// R (mm).
        radius: f64,
    },
}

/// One phalanx and the joint at its proximal end.
#[derive(Debug, Clone, PartialEq)]
pub struct Phalanx {
    /// Li (mm).
    pub length: f64,
    /// di: thickness of the contact surface above the phalanx axis (mm), >= 0.
    pub thickness: f64,
    /// The contact profile.
    pub profile: Profile,
    /// θi,min (rad), if bounded below.
    pub min: Option<f64>,
    /// θi,max (rad), if bounded above (the paper's θ2ML for the distal joint).
    pub max: Option<f64>,
    /// Ki: torsion spring stiffness at the joint (N·mm/rad), >= 0.
    pub stiffness: f64,
    /// θi0: the spring's rest angle, and the lower end of a torque table's integral (rad).
    pub rest: f64,
}

impl Phalanx {
    /// The profile's angle Ψ at its far end (rad): where R sin Ψ = L, π/2 when R < L.
    pub fn end_angle(&self) -> Option<f64> {
        match self.profile {
            Profile::Straight => None,
            Profile::Arc { radius } if self.length < radius => Some((self.length / radius).asin()),
            Profile::Arc { .. } => Some(std::f64::consts::FRAC_PI_2),
        }
    }

    /// The end corner (the profile's far end) in the phalanx's frame (mm): (a, b) such that the
    /// corner is Ji + a ui + b ni.
    pub fn corner(&self) -> (f64, f64) {
        match (self.profile, self.end_angle()) {
            (Profile::Arc { radius }, Some(psi)) => (
                radius * psi.sin(),
                self.thickness + radius * (1.0 - psi.cos()),
            ),
            _ => (self.length, self.thickness),
        }
    }
}

/// A piecewise-linear joint torque T(θ) (Eq. 18): linear between the points, constant beyond
/// the ends. θ in rad, T in N·mm. T = ∂V/∂θ: a positive T drives the joint closed (V falls as θ
/// falls), as the tendon's constant Fa ri does.
#[derive(Debug, Clone, PartialEq)]
pub struct TorqueTable {
    /// The points, strictly increasing in θ.
    pub points: Vec<(f64, f64)>,
}

/// The four-bar linkage of a linkage-driven two-phalanx finger (GENERAL.md, "four-bar").
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FourBar {
    /// Input link length a (mm), pivoting at J1.
    pub a: f64,
    /// Coupler length b (mm).
    pub b: f64,
    /// Distance c (mm) of the coupler pin P from J2.
    pub c: f64,
    /// Angle ψ (rad) of the pin from the distal phalanx's axis.
    pub psi: f64,
    /// Ta: constant actuator torque on the input link (N·mm).
    pub torque: f64,
    /// +1: (P - J1) × (A - J1) > 0; -1: the other assembly.
    pub branch: f64,
}

/// How the finger is driven (GENERAL.md, "Energy").
#[derive(Debug, Clone, PartialEq)]
pub enum Actuation {
    /// A tendon of tension `force` (N) over a pulley of radius `pulleys[i]` (mm) at each joint:
    /// Va = Fa Σ ri θi (Eq. 7).
    Tendon {
        /// Fa (N).
        force: f64,
        /// ri (mm), one per joint.
        pulleys: Vec<f64>,
    },
    /// A four-bar linkage (M = 2): Va = Ta θa.
    FourBar(FourBar),
    /// Torque tables at every joint: Va = Σ ∫ Ti dθ (Eq. 18).
    Tables(Vec<TorqueTable>),
}

/// The most phalanges a design may have: the equilibrium search enumerates every active set
/// (2·3^M contact sets times the bound combinations).
pub const MAX_PHALANGES: usize = 6;

/// A checked general finger with its object.
#[derive(Debug, Clone, PartialEq)]
pub struct GeneralDesign {
    /// L0: half the palm width (mm); J1 = (-L0, 0).
    pub l0: f64,
    /// Robj: the object's radius (mm).
    pub robj: f64,
    /// The phalanges, proximal first (M >= 2).
    pub phalanges: Vec<Phalanx>,
    /// The actuation.
    pub actuation: Actuation,
}

fn invalid(key: &str, value: impl std::fmt::Display, origin: &Origin, reason: &str) -> Error {
    Error::InvalidGeneral {
        key: key.into(),
        value: value.to_string().into(),
        origin: origin.clone(),
        reason: reason.to_string(),
    }
}

/// Reads the numbers of a raw design with the checks every one of them needs.
struct Checker<'a> {
    fallback: &'a Origin,
}

impl Checker<'_> {
    fn required(&self, key: &str, n: &Option<RawNum>) -> Result<(f64, Origin)> {
        match n {
            Some(RawNum {
                value: Some(x),
                origin,
            }) => {
                if x.is_nan() {
                    Err(invalid(key, x, origin, "must be a number, not NaN"))
                } else {
                    Ok((*x, origin.clone()))
                }
            }
            Some(RawNum {
                value: None,
                origin,
            }) => Err(invalid(key, "none", origin, "is required")),
            None => Err(invalid(key, "(missing)", self.fallback, "is required")),
        }
    }

    fn optional(&self, key: &str, n: &Option<RawNum>) -> Result<Option<(f64, Origin)>> {
        match n {
            Some(RawNum { value: None, .. }) | None => Ok(None),
            some => self.required(key, some).map(Some),
        }
    }

    fn finite(&self, key: &str, n: &Option<RawNum>) -> Result<(f64, Origin)> {
        let (x, o) = self.required(key, n)?;
        if x.is_finite() {
            Ok((x, o))
        } else {
            Err(invalid(key, x, &o, "must be finite"))
        }
    }

    fn positive(&self, key: &str, n: &Option<RawNum>) -> Result<f64> {
        let (x, o) = self.finite(key, n)?;
        if x > 0.0 {
            Ok(x)
        } else {
            Err(invalid(key, x, &o, "must be positive"))
        }
    }

    fn non_negative_or(&self, key: &str, n: &Option<RawNum>, default: f64) -> Result<f64> {
        match self.optional(key, n)? {
            None => Ok(default),
            Some((x, _)) if x.is_finite() && x >= 0.0 => Ok(x),
            Some((x, o)) => Err(invalid(key, x, &o, "must be finite and not negative")),
        }
    }

    fn angle(&self, key: &str, n: &Option<RawNum>) -> Result<Option<(f64, Origin)>> {
        match self.optional(key, n)? {
            Some((x, o)) if !(x.abs() <= PI) => {
                Err(invalid(key, x, &o, "must lie in [-π, π] rad, or be none"))
            }
            other => Ok(other),
        }
    }
}

impl TryFrom<&RawGeneral> for GeneralDesign {
    type Error = Error;

    fn try_from(raw: &RawGeneral) -> Result<GeneralDesign> {
        let top = Origin::Program;
        let check = Checker { fallback: &top };
        let l0 = check.positive("L0", &raw.l0)?;
        let robj = check.positive("Robj", &raw.robj)?;
        let m = raw.phalanges.len();
        if m < 2 {
            let origin = raw
                .phalanges
                .first()
                .and_then(|p| p.origin.clone())
                .unwrap_or(Origin::Program);
            return Err(invalid(
                "phalanx",
                format!("{m} table(s)"),
                &origin,
                "a finger needs at least two [[phalanx]] tables (M >= 2)",
            ));
        }
        if m > MAX_PHALANGES {
            let origin = raw.phalanges[MAX_PHALANGES]
                .origin
                .clone()
                .unwrap_or(Origin::Program);
            return Err(invalid(
                "phalanx",
                format!("{m} tables"),
                &origin,
                &format!(
                    "the equilibrium search enumerates 2·3^M contact sets: at most {MAX_PHALANGES} phalanges"
                ),
            ));
        }
        let mut phalanges = Vec::with_capacity(m);
        for (i, p) in raw.phalanges.iter().enumerate() {
            let here = p.origin.clone().unwrap_or(Origin::Program);
            let check = Checker { fallback: &here };
            let k = |name: &str| format!("phalanx.{}.{name}", i + 1);
            let length = check.positive(&k("length"), &p.length)?;
            let thickness = check.non_negative_or(&k("thickness"), &p.thickness, 0.0)?;
            let profile = match check.optional(&k("radius"), &p.radius)? {
                None => Profile::Straight,
                Some((r, _)) if r == f64::INFINITY => Profile::Straight,
                Some((r, o)) if !(r > 0.0) || !r.is_finite() => {
                    return Err(invalid(&k("radius"), r, &o, "must be positive (or inf)"));
                }
                Some((r, o)) if !(robj < r) => {
                    return Err(invalid(
                        &k("radius"),
                        r,
                        &o,
                        &format!(
                            "must exceed Robj = {robj}: the object rests inside the concave arc"
                        ),
                    ));
                }
                Some((radius, _)) => Profile::Arc { radius },
            };
            let min = check.angle(&k("min"), &p.min)?;
            let max = check.angle(&k("max"), &p.max)?;
            if let (Some((lo, _)), Some((hi, o))) = (&min, &max)
                && lo > hi
            {
                return Err(invalid(
                    &k("max"),
                    hi,
                    o,
                    &format!("is below min = {lo}: bounds need min <= max"),
                ));
            }
            let stiffness = check.non_negative_or(&k("stiffness"), &p.stiffness, 0.0)?;
            let rest = match check.optional(&k("rest"), &p.rest)? {
                None => 0.0,
                Some((x, o)) if !x.is_finite() => {
                    return Err(invalid(&k("rest"), x, &o, "must be finite"));
                }
                Some((x, _)) => x,
            };
            phalanges.push(Phalanx {
                length,
                thickness,
                profile,
                min: min.map(|v| v.0),
                max: max.map(|v| v.0),
                stiffness,
                rest,
            });
        }
        let actuation = actuation(raw, &phalanges)?;
        let design = GeneralDesign {
            l0,
            robj,
            phalanges,
            actuation,
        };
        design.check_reach(raw)?;
        if let Actuation::FourBar(f) = &design.actuation {
            let origin = raw
                .fourbar
                .as_ref()
                .map_or(Origin::Program, |f| f.origin.clone());
            design.check_assembly(f, &origin)?;
        }
        Ok(design)
    }
}

impl TryFrom<RawGeneral> for GeneralDesign {
    type Error = Error;
    fn try_from(raw: RawGeneral) -> Result<GeneralDesign> {
        GeneralDesign::try_from(&raw)
    }
}

/// The actuation of a raw design: exactly one of `[tendon]`, `[fourbar]` or a `torque` table
/// on every phalanx.
fn actuation(raw: &RawGeneral, phalanges: &[Phalanx]) -> Result<Actuation> {
    let tables = raw.phalanges.iter().filter(|p| p.torque.is_some()).count();
    let kinds = [raw.tendon.is_some(), raw.fourbar.is_some(), tables > 0];
    let first_origin = raw.phalanges[0].origin.clone().unwrap_or(Origin::Program);
    if kinds.iter().filter(|&&k| k).count() != 1 {
        return Err(invalid(
            "actuation",
            format!(
                "tendon: {}, fourbar: {}, torque tables: {tables}",
                kinds[0], kinds[1]
            ),
            &first_origin,
            "exactly one of [tendon], [fourbar] or a `torque` table on every [[phalanx]] is needed",
        ));
    }
    for (i, p) in raw.phalanges.iter().enumerate() {
        if let Some(n) = &p.pulley
            && raw.tendon.is_none()
        {
            return Err(invalid(
                &format!("phalanx.{}.pulley", i + 1),
                n.value.unwrap_or(f64::NAN),
                &n.origin,
                "is only for a [tendon] finger",
            ));
        }
    }
    if let Some((force, origin)) = &raw.tendon {
        let check = Checker { fallback: origin };
        let force = check.positive("tendon.force", force)?;
        let mut pulleys = Vec::new();
        for (i, p) in raw.phalanges.iter().enumerate() {
            let here = p.origin.clone().unwrap_or(Origin::Program);
            let check = Checker { fallback: &here };
            let key = format!("phalanx.{}.pulley", i + 1);
            let (r, o) = check.finite(&key, &p.pulley)?;
            if r < 0.0 {
                return Err(invalid(&key, r, &o, "must not be negative (0 is allowed)"));
            }
            pulleys.push(r);
        }
        return Ok(Actuation::Tendon { force, pulleys });
    }
    if let Some(f) = &raw.fourbar {
        let check = Checker {
            fallback: &f.origin,
        };
        if phalanges.len() != 2 {
            return Err(invalid(
                "fourbar",
                format!("{} phalanges", phalanges.len()),
                &f.origin,
                "a four-bar finger has exactly two phalanges (M = 2)",
            ));
        }
        let branch = check.finite("fourbar.branch", &f.branch)?;
        if !((branch.0 - 1.0).abs() < 1e-12 || (branch.0 + 1.0).abs() < 1e-12) {
            return Err(invalid(
                "fourbar.branch",
                branch.0,
                &branch.1,
                "must be +1 or -1",
            ));
        }
        return Ok(Actuation::FourBar(FourBar {
            a: check.positive("fourbar.a", &f.a)?,
            b: check.positive("fourbar.b", &f.b)?,
            c: check.positive("fourbar.c", &f.c)?,
            psi: check.finite("fourbar.psi", &f.psi)?.0,
            torque: check.finite("fourbar.torque", &f.torque)?.0,
            branch: branch.0.signum(),
        }));
    }
    let mut tables = Vec::new();
    for (i, p) in raw.phalanges.iter().enumerate() {
        let key = format!("phalanx.{}.torque", i + 1);
        let here = p.origin.clone().unwrap_or(Origin::Program);
        let Some(t) = &p.torque else {
            return Err(invalid(
                &key,
                "(missing)",
                &here,
                "a torque-table finger needs a table on every [[phalanx]]",
            ));
        };
        if t.points.is_empty() {
            return Err(invalid(&key, "[]", &t.origin, "needs at least one point"));
        }
        for (k, &(th, tq)) in t.points.iter().enumerate() {
            if !th.is_finite() || !tq.is_finite() {
                return Err(invalid(
                    &key,
                    format!("[{th}, {tq}]"),
                    &t.origin,
                    &format!("point {} must be finite", k + 1),
                ));
            }
            if k > 0 && !(th > t.points[k - 1].0) {
                return Err(invalid(
                    &key,
                    format!("[{th}, {tq}]"),
                    &t.origin,
                    &format!(
                        "is not sorted: point {} has θ = {th} after θ = {} (θ must increase)",
                        k + 1,
                        t.points[k - 1].0
                    ),
                ));
            }
        }
        tables.push(TorqueTable {
            points: t.points.clone(),
        });
    }
    Ok(Actuation::Tables(tables))
}

impl GeneralDesign {
    /// Read, override and check a design: the file, then `--set PATH=VALUE` arguments.
    pub fn from_sources<S: AsRef<str>>(file: &Path, sets: &[S]) -> Result<GeneralDesign> {
        let mut raw = RawGeneral::from_file(file)?;
        for s in sets {
            raw.apply_set(s.as_ref())?;
        }
        GeneralDesign::try_from(&raw)
    }

    /// M, the number of phalanges.
    pub fn m(&self) -> usize {
        self.phalanges.len()
    }

    /// The paper's finger (MODEL.md) in the general form (GENERAL.md, "Design file"): a tendon
    /// finger of two phalanges, the proximal one straight and thin, the distal one with the
    /// paper's profile, limit θ2ML and spring.
    pub fn from_paper(d: &Design) -> GeneralDesign {
        let profile = match d.phalanx() {
            PaperPhalanx::Straight => Profile::Straight,
            PaperPhalanx::Curved { radius } => Profile::Arc { radius },
        };
        GeneralDesign {
            l0: d.l0(),
            robj: d.robj(),
            phalanges: vec![
                Phalanx {
                    length: d.l1(),
                    thickness: 0.0,
                    profile: Profile::Straight,
                    min: None,
                    max: None,
                    stiffness: 0.0,
                    rest: 0.0,
                },
                Phalanx {
                    length: d.l2(),
                    thickness: d.d(),
                    profile,
                    min: None,
                    max: d.limit(),
                    stiffness: d.k(),
                    rest: d.theta2_0(),
                },
            ],
            actuation: Actuation::Tendon {
                force: d.fa(),
                pulleys: vec![d.r1(), d.r2()],
            },
        }
    }

    /// The farthest any profile point can be from J1 (mm): an upper bound on the chain's reach.
    pub fn reach(&self) -> f64 {
        self.phalanges
            .iter()
            .enumerate()
            .map(|(i, p)| {
                let below: f64 = self.phalanges[..i].iter().map(|q| q.length).sum();
                let (a, b) = p.corner();
                below + a.hypot(b).max(p.thickness.hypot(p.length)).max(a + b)
            })
            .fold(0.0, f64::max)
    }

    fn check_reach(&self, raw: &RawGeneral) -> Result<()> {
        // The object's nearest point is at x = -Robj; every profile point lies within `reach`
        // of J1 = (-L0, 0).
        let reach = self.reach();
        if !(self.l0 - self.robj < reach) {
            let origin = raw
                .l0
                .as_ref()
                .map(|n| n.origin.clone())
                .unwrap_or(Origin::Program);
            return Err(invalid(
                "L0",
                self.l0,
                &origin,
                &format!(
                    "puts the object out of the chain's reach: L0 - Robj = {} mm but no profile point is farther than {reach:.6} mm from the proximal joint",
                    self.l0 - self.robj
                ),
            ));
        }
        Ok(())
    }

    /// The distal joint's range for the linkage check: its bounds, or the full turn.
    fn distal_range(&self) -> (f64, f64) {
        let p = &self.phalanges[1];
        (p.min.unwrap_or(-PI), p.max.unwrap_or(PI))
    }

    /// The linkage assembles at every θ2 of the distal joint's range: |P - J1| (which depends
    /// on θ2 alone) stays within [|a - b|, a + b].
    fn check_assembly(&self, f: &FourBar, origin: &Origin) -> Result<()> {
        let (lo, hi) = self.distal_range();
        let l1 = self.phalanges[0].length;
        let n = 4000;
        let mut bad: Option<(f64, f64)> = None;
        let mut worst = 0.0;
        for k in 0..=n {
            let t2 = lo + (hi - lo) * k as f64 / n as f64;
            let s = crate::general::model::coupler_span(l1, f, t2);
            let excess = ((f.a - f.b).abs() - s).max(s - (f.a + f.b));
            if excess > 0.0 {
                bad = Some(match bad {
                    None => (t2, t2),
                    Some((a, _)) => (a, t2),
                });
                if excess > worst {
                    worst = excess;
                }
            }
        }
        if let Some((a, b)) = bad {
            return Err(invalid(
                "fourbar",
                format!("a={} b={} c={} psi={}", f.a, f.b, f.c, f.psi),
                origin,
                &format!(
                    "does not assemble for θ2 in [{a:.4}, {b:.4}] rad (of the range [{lo:.4}, {hi:.4}]): |P - J1| leaves [|a - b|, a + b] by up to {worst:.4} mm; bound the distal joint with phalanx.2.min/max or change the links"
                ),
            ));
        }
        Ok(())
    }

    /// The design as JSON, mirroring the TOML file's keys.
    pub fn to_json(&self) -> serde_json::Value {
        use serde_json::json;
        let actuation = match &self.actuation {
            Actuation::Tendon { force, .. } => ("tendon", json!({ "force": force })),
            Actuation::FourBar(f) => (
                "fourbar",
                json!({"a": f.a, "b": f.b, "c": f.c, "psi": f.psi, "torque": f.torque, "branch": f.branch}),
            ),
            Actuation::Tables(_) => ("torque", serde_json::Value::Null),
        };
        let phalanges: Vec<serde_json::Value> = self
            .phalanges
            .iter()
            .enumerate()
            .map(|(i, p)| {
                let mut o = serde_json::Map::new();
                o.insert("length".into(), json!(p.length));
                if let Actuation::Tendon { pulleys, .. } = &self.actuation {
                    o.insert("pulley".into(), json!(pulleys[i]));
                }
                o.insert("thickness".into(), json!(p.thickness));
                if let Profile::Arc { radius } = p.profile {
                    o.insert("radius".into(), json!(radius));
                }
                if let Some(x) = p.min {
                    o.insert("min".into(), json!(x));
                }
                if let Some(x) = p.max {
                    o.insert("max".into(), json!(x));
                }
                o.insert("stiffness".into(), json!(p.stiffness));
                o.insert("rest".into(), json!(p.rest));
                if let Actuation::Tables(t) = &self.actuation {
                    let pts: Vec<[f64; 2]> = t[i].points.iter().map(|&(a, b)| [a, b]).collect();
                    o.insert("torque".into(), json!(pts));
                }
                serde_json::Value::Object(o)
            })
            .collect();
        let mut o = serde_json::Map::new();
        o.insert("L0".into(), json!(self.l0));
        o.insert("Robj".into(), json!(self.robj));
        if !actuation.1.is_null() {
            o.insert(actuation.0.into(), actuation.1);
        }
        o.insert("phalanx".into(), json!(phalanges));
        serde_json::Value::Object(o)
    }
}
