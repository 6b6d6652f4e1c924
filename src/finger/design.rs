//! Design parameters of one finger and its object: the raw values as they are read (TOML file,
//! `--set` arguments, the embedded default), and the checked [`Design`] built from them with
//! `Design::try_from(&raw)`, so that no invalid design can exist past this module.
//!
//! Units throughout: mm, N, rad, N·mm/rad (Table I of the paper).

use std::collections::BTreeMap;
use std::f64::consts::PI;
use std::fmt;
use std::path::Path;

use num_dual::DualNum;
use serde::Serialize;

use crate::error::{Error, Origin, Result};

/// A design parameter, named by the paper's symbol.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Param {
    /// L0: half the palm width, the distance from the proximal joint to the line of symmetry (mm).
    L0,
    /// L1: length of the proximal phalanx (mm).
    L1,
    /// L2: length of the distal phalanx (mm).
    L2,
    /// r1: radius of the free proximal pulley (mm).
    R1,
    /// r2: radius of the distal pulley, fixed to the distal phalanx (mm).
    R2,
    /// d: thickness offset of the distal phalanx's contact surface (mm).
    D,
    /// Rph: radius of the concave distal phalanx (mm); infinite for a straight phalanx.
    Rph,
    /// θ2ML: mechanical limit on the distal joint angle, θ2 <= θ2ML (rad); may be absent.
    Theta2Ml,
    /// K: stiffness of the torsion spring at the distal joint (N·mm/rad); 0 means no spring.
    K,
    /// θ20: rest angle of the torsion spring (rad).
    Theta20,
    /// Fa: constant tension of the actuation cable (N).
    Fa,
    /// Robj: radius of the cylindrical object (mm).
    Robj,
    /// r2/r1: the pulley ratio (dimensionless), the paper's design variable of Table III. Not
    /// stored: setting it keeps r2 and sets r1 = r2 / ratio.
    Ratio,
}

impl Param {
    /// Every parameter, in the order of the JSON output.
    pub const ALL: [Param; 12] = [
        Param::L0,
        Param::L1,
        Param::L2,
        Param::R1,
        Param::R2,
        Param::D,
        Param::Rph,
        Param::Theta2Ml,
        Param::K,
        Param::Theta20,
        Param::Fa,
        Param::Robj,
    ];

    /// Parameters derived from the stored ones: accepted by `--set`, design files and scans, but
    /// not printed in a design's JSON (which lists [`Param::ALL`]).
    pub const DERIVED: [Param; 1] = [Param::Ratio];

    /// The paper's symbol, as accepted by `--set` and printed in JSON.
    pub fn symbol(self) -> &'static str {
        match self {
            Param::L0 => "L0",
            Param::L1 => "L1",
            Param::L2 => "L2",
            Param::R1 => "r1",
            Param::R2 => "r2",
            Param::D => "d",
            Param::Rph => "Rph",
            Param::Theta2Ml => "theta2_ml",
            Param::K => "K",
            Param::Theta20 => "theta2_0",
            Param::Fa => "Fa",
            Param::Robj => "Robj",
            Param::Ratio => "ratio",
        }
    }

    /// The descriptive name, as accepted in design files.
    pub fn name(self) -> &'static str {
        match self {
            Param::L0 => "palm_half_width",
            Param::L1 => "proximal_length",
            Param::L2 => "distal_length",
            Param::R1 => "proximal_pulley_radius",
            Param::R2 => "distal_pulley_radius",
            Param::D => "distal_thickness",
            Param::Rph => "distal_curvature_radius",
            Param::Theta2Ml => "mechanical_limit",
            Param::K => "spring_stiffness",
            Param::Theta20 => "spring_rest_angle",
            Param::Fa => "cable_tension",
            Param::Robj => "object_radius",
            Param::Ratio => "pulley_ratio",
        }
    }

    /// The unit of the parameter's value.
    pub fn unit(self) -> &'static str {
        match self {
            Param::Theta2Ml | Param::Theta20 => "rad",
            Param::K => "N·mm/rad",
            Param::Fa => "N",
            Param::Ratio => "-",
            _ => "mm",
        }
    }

    /// The parameter named by `key`: its symbol or its descriptive name (exact spelling).
    pub fn from_key(key: &str) -> Option<Param> {
        Param::ALL
            .into_iter()
            .chain(Param::DERIVED)
            .find(|p| p.symbol() == key || p.name() == key)
    }

    /// The list of accepted keys, for error messages.
    pub fn known_keys() -> String {
        Param::ALL
            .iter()
            .chain(&Param::DERIVED)
            .map(|p| format!("{} ({})", p.symbol(), p.name()))
            .collect::<Vec<_>>()
            .join(", ")
    }
}

impl fmt::Display for Param {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.symbol())
    }
}

impl std::str::FromStr for Param {
    type Err = Error;
    fn from_str(s: &str) -> Result<Param> {
        Param::from_key(s).ok_or_else(|| Error::UnknownKey {
            key: s.to_string(),
            origin: Origin::Program,
            known: Param::known_keys(),
        })
    }
}

/// A raw value: a number (possibly infinite or NaN, checked later) or `none` (no mechanical limit).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Value {
    /// A number in the parameter's unit.
    Number(f64),
    /// Absent: only meaningful for θ2ML (no mechanical limit).
    None,
}

impl fmt::Display for Value {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Value::Number(x) if x.is_infinite() && *x > 0.0 => f.write_str("inf"),
            Value::Number(x) if x.is_infinite() => f.write_str("-inf"),
            Value::Number(x) => write!(f, "{x}"),
            Value::None => f.write_str("none"),
        }
    }
}

impl Value {
    /// Read a value as typed on the command line or as a TOML string: a number, `inf`, or `none`.
    pub fn parse(text: &str) -> std::result::Result<Value, String> {
        let t = text.trim();
        match t.to_ascii_lowercase().as_str() {
            "none" => return Ok(Value::None),
            "inf" | "+inf" | "infinity" | "+infinity" => return Ok(Value::Number(f64::INFINITY)),
            "-inf" | "-infinity" => return Ok(Value::Number(f64::NEG_INFINITY)),
            _ => {}
        }
        t.parse::<f64>()
            .map(Value::Number)
            .map_err(|_| "expected a number, `inf` or `none`".to_string())
    }
}

/// A raw value together with where it came from.
#[derive(Debug, Clone, PartialEq)]
pub struct RawValue {
    /// The value.
    pub value: Value,
    /// Where it came from.
    pub origin: Origin,
}

/// Design values as read, before any check. Layers are applied in order: the default, then a
/// design file, then `--set` arguments; a later layer overrides an earlier one.
#[derive(Debug, Clone, PartialEq)]
pub struct RawDesign {
    values: BTreeMap<Param, RawValue>,
}

impl Default for RawDesign {
    /// The embedded default: the finger of the paper's Fig. 5 (Table I constants, r1 = 15.5 mm,
    /// d = 8.5 mm, Rph = 140 mm, θ2ML = π/4, no spring) holding an object of radius 20 mm.
    fn default() -> Self {
        let defaults = [
            (Param::L0, 40.0),
            (Param::L1, 80.0),
            (Param::L2, 85.0),
            (Param::R1, 15.5),
            (Param::R2, 4.7),
            (Param::D, 8.5),
            (Param::Rph, 140.0),
            (Param::Theta2Ml, PI / 4.0),
            (Param::K, 0.0),
            (Param::Theta20, 0.0),
            (Param::Fa, 12.8),
            (Param::Robj, 20.0),
        ];
        let values = defaults
            .into_iter()
            .map(|(p, v)| {
                let raw = RawValue {
                    value: Value::Number(v),
                    origin: Origin::Default,
                };
                (p, raw)
            })
            .collect();
        RawDesign { values }
    }
}

impl RawDesign {
    /// Set one parameter.
    pub fn set(&mut self, param: Param, value: Value, origin: Origin) {
        self.values.insert(param, RawValue { value, origin });
    }

    /// The raw value of one stored parameter (for the derived r2/r1, see [`RawDesign::ratio`]).
    pub fn get(&self, param: Param) -> &RawValue {
        // Every stored parameter is present: the default fills all of them and nothing removes
        // one.
        &self.values[&param]
    }

    /// Where the user set a parameter (a design file, `--set`, a flag), `None` where it keeps
    /// the default: what a command that scans or varies the parameter would override.
    pub fn explicit(&self, param: Param) -> Option<&Origin> {
        let user = |o: &Origin| *o != Origin::Default && *o != Origin::Program;
        let origin = match param {
            // ratio sets r1, so each fixes the other.
            Param::Ratio => self
                .ratio()
                .map(|r| &r.origin)
                .or(Some(&self.get(Param::R1).origin))?,
            Param::R1 => self
                .ratio()
                .map(|r| &r.origin)
                .filter(|o| user(o))
                .unwrap_or(&self.get(Param::R1).origin),
            p => &self.get(p).origin,
        };
        user(origin).then_some(origin)
    }

    /// Refuse to scan a parameter that the design fixes: `flag` (e.g. `--over`) would override
    /// the value the user set, so the two contradict each other.
    pub fn not_fixed(&self, param: Param, flag: &str) -> Result<()> {
        match self.explicit(param) {
            Some(origin) => Err(Error::InvalidOption {
                option: flag.to_string(),
                value: param.symbol().to_string(),
                reason: format!("scans {param}, which {origin} fixes: drop one of them"),
            }),
            None => Ok(()),
        }
    }

    /// The pulley ratio r2/r1 if one was set (it then fixes r1 = r2 / ratio).
    pub fn ratio(&self) -> Option<&RawValue> {
        self.values.get(&Param::Ratio)
    }

    /// Apply one `--set KEY=VALUE` argument.
    pub fn apply_set(&mut self, arg: &str) -> Result<()> {
        let (key, text) = arg.split_once('=').ok_or_else(|| Error::MalformedSet {
            arg: arg.to_string(),
        })?;
        let origin = Origin::Set {
            arg: arg.to_string(),
        };
        self.apply_setting(key, text, origin)
    }

    /// Apply one setting `key` = `text` (a symbol or name, and a value as typed) that came
    /// from `origin`; errors name the key, the value and the origin.
    pub fn apply_setting(&mut self, key: &str, text: &str, origin: Origin) -> Result<()> {
        let key = key.trim();
        let param = Param::from_key(key).ok_or_else(|| Error::UnknownKey {
            key: key.to_string(),
            origin: origin.clone(),
            known: Param::known_keys(),
        })?;
        let value = Value::parse(text).map_err(|reason| Error::BadValue {
            key: key.to_string(),
            value: text.to_string(),
            origin: origin.clone(),
            reason,
        })?;
        self.set(param, value, origin);
        Ok(())
    }

    /// Apply the keys of a TOML design file (its text; `path` is for messages).
    pub fn apply_toml(&mut self, path: &Path, text: &str) -> Result<()> {
        type Table = BTreeMap<toml::Spanned<String>, toml::Spanned<toml::Value>>;
        let line_of = |offset: usize| text[..offset.min(text.len())].matches('\n').count() + 1;
        let table: Table = toml::from_str(text).map_err(|e| {
            let offset = e.span().map_or(0, |s| s.start);
            let line = line_of(offset);
            let line_start = text[..offset.min(text.len())]
                .rfind('\n')
                .map_or(0, |i| i + 1);
            Error::Toml {
                path: path.to_path_buf(),
                line,
                column: offset.saturating_sub(line_start) + 1,
                message: e.message().to_string(),
            }
        })?;
        // Keys in file order, so that a duplicate is reported at its second occurrence.
        let mut keys: Vec<_> = table.into_iter().collect();
        keys.sort_by_key(|(key, _)| key.span().start);
        let mut seen: BTreeMap<Param, (String, Origin)> = BTreeMap::new();
        for (key, value) in keys {
            let origin = Origin::File {
                path: path.to_path_buf(),
                line: line_of(key.span().start),
            };
            let key = key.into_inner();
            let param = Param::from_key(&key).ok_or_else(|| Error::UnknownKey {
                key: key.clone(),
                origin: origin.clone(),
                known: Param::known_keys(),
            })?;
            if let Some((first_key, first)) = seen.get(&param) {
                return Err(Error::DuplicateKey {
                    param,
                    first_key: first_key.clone(),
                    first: Box::new(first.clone()),
                    second_key: key,
                    second: Box::new(origin),
                });
            }
            seen.insert(param, (key.clone(), origin.clone()));
            let bad = |value: String, reason: String| Error::BadValue {
                key: key.clone(),
                value,
                origin: origin.clone(),
                reason,
            };
            let value = match value.into_inner() {
                toml::Value::Float(x) => Value::Number(x),
                toml::Value::Integer(i) => Value::Number(i as f64),
                toml::Value::String(s) => {
                    Value::parse(&s).map_err(|r| bad(format!("\"{s}\""), r))?
                }
                other => {
                    let reason = "expected a number, `inf` or \"none\"".to_string();
                    return Err(bad(other.to_string(), reason));
                }
            };
            self.set(param, value, origin);
        }
        Ok(())
    }

    /// Read a design file and apply it.
    pub fn apply_file(&mut self, path: &Path) -> Result<()> {
        let text = std::fs::read_to_string(path).map_err(|source| Error::ReadFile {
            path: path.to_path_buf(),
            source,
        })?;
        self.apply_toml(path, &text)
    }

    /// The default design, then an optional design file, then `--set` arguments, in that order.
    pub fn from_sources<S: AsRef<str>>(file: Option<&Path>, sets: &[S]) -> Result<RawDesign> {
        let mut raw = RawDesign::default();
        if let Some(path) = file {
            raw.apply_file(path)?;
        }
        for arg in sets {
            raw.apply_set(arg.as_ref())?;
        }
        Ok(raw)
    }
}

/// The smallest accepted gap Rph - Robj, relative to Rph. Below it the object fits the arc: the
/// contact is a surface, not the model's point, and the free-state Hessian, whose stiff
/// direction grows as 1 / (Rph - Robj), can no longer be told neutral from unstable (on the
/// finger of issue 14, Rph 37 mm, the verdict held down to gaps of 1e-7 mm, 4e-4 of this bound,
/// and was lost at 1e-8 mm; tests/edge_cases.rs checks it converges down to the bound).
pub const CONFORMAL_GAP: f64 = 1e-6;

/// The shape of the distal phalanx's contact surface.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Phalanx {
    /// A concave circular arc of the given radius Rph (mm), Eq. 6.
    Curved {
        /// Rph (mm).
        radius: f64,
    },
    /// A straight phalanx (Rph = ∞), Eq. 2.
    Straight,
}

/// A checked finger design with its object. Every length and radius is positive and finite
/// (Rph may be infinite), Robj < Rph, Fa > 0, K >= 0, and every angle is finite. Build one with
/// `Design::try_from(&raw)`.
#[derive(Clone, PartialEq)]
pub struct Design {
    l0: f64,
    l1: f64,
    l2: f64,
    r1: f64,
    r2: f64,
    d: f64,
    phalanx: Phalanx,
    limit: Option<f64>,
    k: f64,
    theta2_0: f64,
    fa: f64,
    robj: f64,
    raw: RawDesign,
}

impl fmt::Debug for Design {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "Design {{ {} }}", self.summary())
    }
}

impl Default for Design {
    /// The paper's Fig. 5 finger (see [`RawDesign::default`]).
    fn default() -> Self {
        Design::try_from(&RawDesign::default()).expect("the embedded default design is valid")
    }
}

impl TryFrom<&RawDesign> for Design {
    type Error = Error;

    fn try_from(raw: &RawDesign) -> Result<Design> {
        let invalid = |p: Param, reason: &str| {
            let v = raw.get(p);
            Error::InvalidDesign {
                param: p,
                value: v.value.to_string(),
                origin: v.origin.clone(),
                reason: reason.to_string(),
            }
        };
        // A number, finite unless `allow_inf`; `none` is rejected.
        let number = |p: Param, allow_inf: bool| -> Result<f64> {
            match raw.get(p).value {
                Value::None => Err(invalid(
                    p,
                    "must be a number (`none` is only for theta2_ml)",
                )),
                Value::Number(x) if x.is_nan() => Err(invalid(p, "must be a number, not NaN")),
                Value::Number(x) if x.is_infinite() && !(allow_inf && x > 0.0) => {
                    Err(invalid(p, "must be finite"))
                }
                Value::Number(x) => Ok(x),
            }
        };
        let positive = |p: Param, allow_inf: bool| -> Result<f64> {
            let x = number(p, allow_inf)?;
            if x > 0.0 {
                Ok(x)
            } else {
                Err(invalid(p, "must be positive"))
            }
        };
        let l0 = positive(Param::L0, false)?;
        let l1 = positive(Param::L1, false)?;
        let l2 = positive(Param::L2, false)?;
        let r2 = positive(Param::R2, false)?;
        let r1 = match raw.ratio() {
            None => positive(Param::R1, false)?,
            Some(ratio) => {
                let r1_origin = &raw.get(Param::R1).origin;
                if *r1_origin != Origin::Default {
                    let reason = format!(
                        "and r1 (from {r1_origin}) both set r1 (ratio keeps r2 and sets r1 = r2 / ratio): give one of them"
                    );
                    return Err(invalid(Param::Ratio, &reason));
                }
                match ratio.value {
                    Value::Number(x) if x > 0.0 && x.is_finite() => r2 / x,
                    _ => return Err(invalid(Param::Ratio, "must be a positive finite number")),
                }
            }
        };
        let d = number(Param::D, false)?;
        if d < 0.0 {
            return Err(invalid(Param::D, "must not be negative"));
        }
        let rph = positive(Param::Rph, true)?;
        let fa = positive(Param::Fa, false)?;
        let robj = positive(Param::Robj, false)?;
        let phalanx = if rph.is_infinite() {
            Phalanx::Straight
        } else {
            if robj >= rph {
                let rph_origin = &raw.get(Param::Rph).origin;
                let reason = format!(
                    "must be smaller than Rph = {rph} (from {rph_origin}): the object rests inside the concave phalanx"
                );
                return Err(invalid(Param::Robj, &reason));
            }
            if rph - robj < CONFORMAL_GAP * rph {
                let rph_origin = &raw.get(Param::Rph).origin;
                let reason = format!(
                    "is within {CONFORMAL_GAP:e} Rph of Rph = {rph} (from {rph_origin}): the object \
                     fits the arc, touching it along a surface rather than at a point, where the \
                     contact model degenerates (its stiffness grows without bound and the \
                     stability verdict loses its precision); use Robj <= {}",
                    rph * (1.0 - CONFORMAL_GAP)
                );
                return Err(invalid(Param::Robj, &reason));
            }
            Phalanx::Curved { radius: rph }
        };
        let limit = match raw.get(Param::Theta2Ml).value {
            Value::None => None,
            Value::Number(x) if x.is_infinite() && x > 0.0 => None,
            Value::Number(_) => {
                let x = number(Param::Theta2Ml, false)?;
                if x.abs() >= PI {
                    return Err(invalid(
                        Param::Theta2Ml,
                        "must lie in (-π, π) rad, or be `none`",
                    ));
                }
                Some(x)
            }
        };
        let k = number(Param::K, false)?;
        if k < 0.0 {
            return Err(invalid(
                Param::K,
                "must not be negative (0 means no spring)",
            ));
        }
        let theta2_0 = number(Param::Theta20, false)?;
        Ok(Design {
            l0,
            l1,
            l2,
            r1,
            r2,
            d,
            phalanx,
            limit,
            k,
            theta2_0,
            fa,
            robj,
            raw: raw.clone(),
        })
    }
}

impl TryFrom<RawDesign> for Design {
    type Error = Error;
    fn try_from(raw: RawDesign) -> Result<Design> {
        Design::try_from(&raw)
    }
}

impl Design {
    /// Build a design from the usual sources: default, optional file, `--set` arguments.
    pub fn from_sources<S: AsRef<str>>(file: Option<&Path>, sets: &[S]) -> Result<Design> {
        Design::try_from(&RawDesign::from_sources(file, sets)?)
    }

    /// L0: half the palm width (mm).
    pub fn l0(&self) -> f64 {
        self.l0
    }
    /// L1: proximal phalanx length (mm).
    pub fn l1(&self) -> f64 {
        self.l1
    }
    /// L2: distal phalanx length (mm).
    pub fn l2(&self) -> f64 {
        self.l2
    }
    /// r1: proximal pulley radius (mm).
    pub fn r1(&self) -> f64 {
        self.r1
    }
    /// r2: distal pulley radius (mm).
    pub fn r2(&self) -> f64 {
        self.r2
    }
    /// d: thickness offset of the distal contact surface (mm).
    pub fn d(&self) -> f64 {
        self.d
    }
    /// The distal phalanx's shape.
    pub fn phalanx(&self) -> Phalanx {
        self.phalanx
    }
    /// θ2ML (rad), if there is a mechanical limit.
    pub fn limit(&self) -> Option<f64> {
        self.limit
    }
    /// K: torsion spring stiffness (N·mm/rad).
    pub fn k(&self) -> f64 {
        self.k
    }
    /// θ20: torsion spring rest angle (rad).
    pub fn theta2_0(&self) -> f64 {
        self.theta2_0
    }
    /// Fa: cable tension (N).
    pub fn fa(&self) -> f64 {
        self.fa
    }
    /// Robj: object radius (mm).
    pub fn robj(&self) -> f64 {
        self.robj
    }

    /// The raw values this design was built from (with their origins).
    pub fn raw(&self) -> &RawDesign {
        &self.raw
    }

    /// The value of one parameter (Rph is `inf` for a straight phalanx, θ2ML `None` without limit).
    pub fn value(&self, param: Param) -> Value {
        match param {
            Param::L0 => Value::Number(self.l0),
            Param::L1 => Value::Number(self.l1),
            Param::L2 => Value::Number(self.l2),
            Param::R1 => Value::Number(self.r1),
            Param::R2 => Value::Number(self.r2),
            Param::D => Value::Number(self.d),
            Param::Rph => Value::Number(match self.phalanx {
                Phalanx::Curved { radius } => radius,
                Phalanx::Straight => f64::INFINITY,
            }),
            Param::Theta2Ml => self.limit.map_or(Value::None, Value::Number),
            Param::K => Value::Number(self.k),
            Param::Theta20 => Value::Number(self.theta2_0),
            Param::Fa => Value::Number(self.fa),
            Param::Robj => Value::Number(self.robj),
            Param::Ratio => Value::Number(self.r2 / self.r1),
        }
    }

    /// A copy with one parameter changed, checked like any other design.
    pub fn with(&self, param: Param, value: Value) -> Result<Design> {
        let mut raw = self.raw.clone();
        raw.set(param, value, Origin::Program);
        Design::try_from(&raw)
    }

    /// Torque of the cable and spring on the distal phalanx at angle θ2, r2 Fa + K (θ2 - θ20)
    /// (N·mm, positive extends the phalanx against the object): the numerator of Eq. 16.
    pub fn distal_torque(&self, theta2: f64) -> f64 {
        self.r2 * self.fa + self.k * (theta2 - self.theta2_0)
    }

    /// Every parameter by its symbol, for JSON: numbers, `"inf"` for a straight phalanx's Rph,
    /// `null` for an absent θ2ML.
    pub fn to_json(&self) -> serde_json::Map<String, serde_json::Value> {
        Param::ALL
            .into_iter()
            .map(|p| {
                let v = match self.value(p) {
                    Value::Number(x) if x.is_infinite() => serde_json::Value::from("inf"),
                    Value::Number(x) => serde_json::Value::from(x),
                    Value::None => serde_json::Value::Null,
                };
                (p.symbol().to_string(), v)
            })
            .collect()
    }

    /// One line `L0=40 L1=80 ...` naming every parameter, for human output.
    pub fn summary(&self) -> String {
        Param::ALL
            .into_iter()
            .map(|p| format!("{}={}", p.symbol(), self.value(p)))
            .collect::<Vec<_>>()
            .join(" ")
    }
}

/// A serializable mirror of [`Design::to_json`] for embedding in typed output structs.
#[derive(Debug, Clone, Serialize)]
#[serde(transparent)]
pub struct DesignJson(pub serde_json::Map<String, serde_json::Value>);

impl From<&Design> for DesignJson {
    fn from(d: &Design) -> Self {
        DesignJson(d.to_json())
    }
}

/// A number the model's functions compute with when the design's numbers are of type `N`: a
/// num-dual number over f64 that combines with `N` (`f64` for a [`Design`], the same dual type
/// for a [`Perturbed`] design) by the four operations and converts from it.
pub trait Over<N>:
    DualNum<Primitive = f64>
    + std::ops::Add<N, Output = Self>
    + std::ops::Sub<N, Output = Self>
    + std::ops::Mul<N, Output = Self>
    + std::ops::Div<N, Output = Self>
    + From<N>
{
}

impl<N, D> Over<N> for D where
    D: DualNum<Primitive = f64>
        + std::ops::Add<N, Output = D>
        + std::ops::Sub<N, Output = D>
        + std::ops::Mul<N, Output = D>
        + std::ops::Div<N, Output = D>
        + From<N>
{
}

/// The numbers of a finger design as the model's functions (geometry, energy) read them, in the
/// number type [`View::N`]: plain `f64` for a [`Design`], a dual number for a [`Perturbed`]
/// design whose parameter carries a derivative, so that the physics is written once and
/// differentiates with respect to the design's parameters as it does with respect to the
/// coordinates. Units as in [`Param`].
pub trait View {
    /// The number type of the design's parameters.
    type N: DualNum<Primitive = f64> + Copy;
    /// L0 (mm).
    fn l0(&self) -> Self::N;
    /// L1 (mm).
    fn l1(&self) -> Self::N;
    /// L2 (mm).
    fn l2(&self) -> Self::N;
    /// r1 (mm).
    fn r1(&self) -> Self::N;
    /// r2 (mm).
    fn r2(&self) -> Self::N;
    /// d (mm).
    fn d(&self) -> Self::N;
    /// Rph (mm), `None` for a straight phalanx.
    fn radius(&self) -> Option<Self::N>;
    /// K (N·mm/rad).
    fn k(&self) -> Self::N;
    /// θ20 (rad).
    fn theta2_0(&self) -> Self::N;
    /// Fa (N).
    fn fa(&self) -> Self::N;
    /// Robj (mm).
    fn robj(&self) -> Self::N;
}

impl View for Design {
    type N = f64;
    fn l0(&self) -> f64 {
        self.l0
    }
    fn l1(&self) -> f64 {
        self.l1
    }
    fn l2(&self) -> f64 {
        self.l2
    }
    fn r1(&self) -> f64 {
        self.r1
    }
    fn r2(&self) -> f64 {
        self.r2
    }
    fn d(&self) -> f64 {
        self.d
    }
    fn radius(&self) -> Option<f64> {
        match self.phalanx {
            Phalanx::Curved { radius } => Some(radius),
            Phalanx::Straight => None,
        }
    }
    fn k(&self) -> f64 {
        self.k
    }
    fn theta2_0(&self) -> f64 {
        self.theta2_0
    }
    fn fa(&self) -> f64 {
        self.fa
    }
    fn robj(&self) -> f64 {
        self.robj
    }
}

/// A design with one parameter replaced by a number `D` (typically a dual number whose
/// derivative part seeds that parameter), every other parameter its plain value: what the
/// model reads through [`View`] to differentiate with respect to the parameter. θ2ML and L2 are
/// kept as `D` too, for the conditions that read them (the limit, Eq. 12).
#[derive(Debug, Clone, Copy)]
pub struct Perturbed<D> {
    l0: D,
    l1: D,
    l2: D,
    r1: D,
    r2: D,
    d: D,
    radius: Option<D>,
    limit: Option<D>,
    k: D,
    theta2_0: D,
    fa: D,
    robj: D,
}

impl<D: DualNum<Primitive = f64> + Copy> Perturbed<D> {
    /// θ2ML (rad), if there is a limit.
    pub fn limit(&self) -> Option<D> {
        self.limit
    }
}

impl<D: DualNum<Primitive = f64> + Copy> View for Perturbed<D> {
    type N = D;
    fn l0(&self) -> D {
        self.l0
    }
    fn l1(&self) -> D {
        self.l1
    }
    fn l2(&self) -> D {
        self.l2
    }
    fn r1(&self) -> D {
        self.r1
    }
    fn r2(&self) -> D {
        self.r2
    }
    fn d(&self) -> D {
        self.d
    }
    fn radius(&self) -> Option<D> {
        self.radius
    }
    fn k(&self) -> D {
        self.k
    }
    fn theta2_0(&self) -> D {
        self.theta2_0
    }
    fn fa(&self) -> D {
        self.fa
    }
    fn robj(&self) -> D {
        self.robj
    }
}

impl Design {
    /// This design in the number type `D` with `param` set to `value` (its derivative part
    /// seeds the parameter); `ratio` keeps r2 and sets r1 = r2 / ratio, as `--set` does. `None`
    /// where the parameter does not apply: Rph of a straight phalanx, θ2ML without a limit.
    pub fn perturbed<D: DualNum<Primitive = f64> + Copy>(
        &self,
        param: Param,
        value: D,
    ) -> Option<Perturbed<D>> {
        let c = |x: f64| D::from(x);
        let mut p = Perturbed {
            l0: c(self.l0),
            l1: c(self.l1),
            l2: c(self.l2),
            r1: c(self.r1),
            r2: c(self.r2),
            d: c(self.d),
            radius: View::radius(self).map(c),
            limit: self.limit.map(c),
            k: c(self.k),
            theta2_0: c(self.theta2_0),
            fa: c(self.fa),
            robj: c(self.robj),
        };
        match param {
            Param::L0 => p.l0 = value,
            Param::L1 => p.l1 = value,
            Param::L2 => p.l2 = value,
            Param::R1 => p.r1 = value,
            Param::R2 => p.r2 = value,
            Param::D => p.d = value,
            Param::Rph => *p.radius.as_mut()? = value,
            Param::Theta2Ml => *p.limit.as_mut()? = value,
            Param::K => p.k = value,
            Param::Theta20 => p.theta2_0 = value,
            Param::Fa => p.fa = value,
            Param::Robj => p.robj = value,
            Param::Ratio => p.r1 = p.r2 / value,
        }
        Some(p)
    }
}
