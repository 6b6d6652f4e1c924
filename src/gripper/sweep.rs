//! The reference gripper of the paper's Section II.A, classified over a grid of designs.
//!
//! Two identical fingers with straight phalanges and no thickness offset (d = 0), no spring and
//! no mechanical limit, Fa r1 = 1000 N·mm, Robj = 20 mm and constant finger length
//! L2 = 160 - L1. The design parameters are L0, L1 and the pulley ratio r2/r1. Only Fa r1 and
//! r2/r1 enter the equilibrium and the signs of the Hessian's eigenvalues, so the sweep uses
//! r1 = 10 mm, Fa = 100 N and r2 = ratio · r1 (the eigenvalues' sizes scale with Fa r1).
//!
//! Each design's symmetric precision-grasp equilibrium follows from Eqs. 3-5: X = 0,
//! θ1 + θ2 = π/2, L0 - Robj = L1 cos θ1 (this frame), p2 = (r2/r1) L1 sin θ1 / (1 - r2/r1),
//! Y = L1 sin θ1 + p2. It is *feasible* when it exists with the contact on the phalanx,
//! 0 < p2 <= L2, and the object above the palm; the class of a feasible design is the number of
//! negative eigenvalues of the gripper's exact 4×4 Hessian in (θ1L, θ1R, X, Y) there
//! ([`super::energy`]). The paper reports one or two for every feasible design; the sweep
//! computes it.

use std::f64::consts::FRAC_PI_2;
use std::fmt;
use std::io::Write;

use rayon::prelude::*;
use serde::Serialize;

use super::energy::{inertia4, symmetric_free_hessian};
use crate::error::{Error, Origin, Result};
use crate::finger::design::{Design, Param, RawDesign, Value};

/// The cable tension of the sweep's reference gripper (N).
pub const FA: f64 = 100.0;
/// The proximal pulley radius of the sweep's reference gripper (mm): Fa r1 = 1000 N·mm.
pub const R1: f64 = 10.0;
/// The object radius of Section II.A (mm).
pub const ROBJ: f64 = 20.0;
/// The constant finger length L1 + L2 of Section II.A (mm).
pub const FINGER_LENGTH: f64 = 160.0;
/// The most designs one sweep may hold.
pub const MAX_DESIGNS: usize = 4_000_000;

/// A swept design parameter.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
pub enum SweepParam {
    /// L0, half the palm width (mm).
    L0,
    /// L1, the proximal phalanx's length (mm); L2 = 160 - L1.
    L1,
    /// r2/r1, the pulley ratio (dimensionless).
    Ratio,
}

impl SweepParam {
    /// All three, in the order of the output.
    pub const ALL: [SweepParam; 3] = [SweepParam::L0, SweepParam::L1, SweepParam::Ratio];

    /// The name on the command line and in the output.
    pub fn name(self) -> &'static str {
        match self {
            SweepParam::L0 => "L0",
            SweepParam::L1 => "L1",
            SweepParam::Ratio => "ratio",
        }
    }

    /// The name with its unit, for axis labels.
    pub fn label(self) -> &'static str {
        match self {
            SweepParam::L0 => "L0 (half palm width) [mm]",
            SweepParam::L1 => "L1 (proximal phalanx; L2 = 160 - L1) [mm]",
            SweepParam::Ratio => "r2/r1 (pulley ratio) [-]",
        }
    }

    /// The parameter named `name` (exact spelling: `L0`, `L1`, `ratio`).
    pub fn from_name(name: &str) -> Option<SweepParam> {
        SweepParam::ALL.into_iter().find(|p| p.name() == name)
    }

    /// The paper's range (Section II.A).
    pub fn paper_range(self) -> (f64, f64) {
        match self {
            SweepParam::L0 => (10.0, 80.0),
            SweepParam::L1 => (40.0, 120.0),
            SweepParam::Ratio => (0.2, 0.8),
        }
    }
}

impl fmt::Display for SweepParam {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// N evenly spaced values of one parameter from `lo` to `hi`, both included
/// (`--over NAME=lo:hi:N`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Range {
    /// The parameter.
    pub param: SweepParam,
    /// First value.
    pub lo: f64,
    /// Last value.
    pub hi: f64,
    /// Number of values, at least 2.
    pub n: usize,
}

impl Range {
    /// Read `NAME=a:b:N`: a < b finite numbers, N >= 2 an integer, NAME one of `L0`, `L1`,
    /// `ratio`; the values must make valid designs (L0 > 0, 0 < L1 < 160, ratio > 0).
    pub fn parse(text: &str) -> Result<Range> {
        let bad = |reason: String| Error::InvalidOption {
            option: "--over".to_string(),
            value: text.to_string(),
            reason,
        };
        let (name, spec) = text
            .split_once('=')
            .ok_or_else(|| bad("expected NAME=a:b:N, e.g. --over L0=10:80:8".to_string()))?;
        let param = SweepParam::from_name(name.trim()).ok_or_else(|| {
            bad(format!(
                "unknown parameter `{}` (known: L0, L1, ratio; the gripper sweep is the paper's Section II.A sweep of its reference finger's parameters and does not sweep general finger designs)",
                name.trim()
            ))
        })?;
        let parts: Vec<&str> = spec.split(':').collect();
        let [a, b, n] = parts[..] else {
            return Err(bad("expected a:b:N after the `=`, e.g. 10:80:8".to_string()));
        };
        let number = |s: &str, what: &str| -> Result<f64> {
            match s.trim().parse::<f64>() {
                Ok(x) if x.is_finite() => Ok(x),
                _ => Err(bad(format!("{what} `{s}` is not a finite number"))),
            }
        };
        let (lo, hi) = (number(a, "start")?, number(b, "end")?);
        let n: usize = n
            .trim()
            .parse()
            .map_err(|_| bad(format!("count `{n}` is not a whole number")))?;
        if n < 2 {
            return Err(bad(format!("count {n} must be at least 2")));
        }
        if !(lo < hi) {
            return Err(bad(format!("start {lo} must be smaller than end {hi}")));
        }
        let (min, max) = match param {
            SweepParam::L0 | SweepParam::Ratio => (0.0, f64::INFINITY),
            SweepParam::L1 => (0.0, FINGER_LENGTH),
        };
        if !(lo > min && hi < max) {
            let what = match param {
                SweepParam::L1 => "L1 must lie in (0, 160) mm so that L2 = 160 - L1 > 0",
                SweepParam::L0 => "L0 must be positive",
                SweepParam::Ratio => "the pulley ratio must be positive",
            };
            return Err(bad(what.to_string()));
        }
        Ok(Range { param, lo, hi, n })
    }

    /// The paper's range of a parameter with `n` values.
    pub fn paper(param: SweepParam, n: usize) -> Range {
        let (lo, hi) = param.paper_range();
        Range { param, lo, hi, n }
    }

    /// Value number `i` (0-based).
    pub fn value(&self, i: usize) -> f64 {
        if i + 1 >= self.n {
            self.hi
        } else {
            self.lo + (self.hi - self.lo) * i as f64 / (self.n - 1) as f64
        }
    }

    /// All values.
    pub fn values(&self) -> Vec<f64> {
        (0..self.n).map(|i| self.value(i)).collect()
    }
}

impl fmt::Display for Range {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}={}:{}:{}", self.param, self.lo, self.hi, self.n)
    }
}

/// The three ranges of a sweep.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SweepSpec {
    /// L0 (mm).
    pub l0: Range,
    /// L1 (mm).
    pub l1: Range,
    /// r2/r1.
    pub ratio: Range,
}

impl SweepSpec {
    /// The paper's ranges with the given numbers of values.
    pub fn paper(n_l0: usize, n_l1: usize, n_ratio: usize) -> SweepSpec {
        SweepSpec {
            l0: Range::paper(SweepParam::L0, n_l0),
            l1: Range::paper(SweepParam::L1, n_l1),
            ratio: Range::paper(SweepParam::Ratio, n_ratio),
        }
    }

    /// The ranges given (each parameter at most once); a parameter not given keeps the paper's
    /// range with 8 (L0), 9 (L1) or 7 (ratio) values. Fails on a repeated parameter or more than
    /// [`MAX_DESIGNS`] designs.
    pub fn try_from_ranges(ranges: &[Range]) -> Result<SweepSpec> {
        let mut spec = SweepSpec::paper(8, 9, 7);
        let mut seen = Vec::new();
        for r in ranges {
            if seen.contains(&r.param) {
                return Err(Error::InvalidOption {
                    option: "--over".to_string(),
                    value: r.to_string(),
                    reason: format!("{} is swept twice", r.param),
                });
            }
            seen.push(r.param);
            *spec.range_mut(r.param) = *r;
        }
        let total = spec
            .l0
            .n
            .saturating_mul(spec.l1.n)
            .saturating_mul(spec.ratio.n);
        if total > MAX_DESIGNS {
            return Err(Error::InvalidOption {
                option: "--over".to_string(),
                value: format!("{} x {} x {}", spec.l0.n, spec.l1.n, spec.ratio.n),
                reason: format!("{total} designs; at most {MAX_DESIGNS} per sweep"),
            });
        }
        Ok(spec)
    }

    /// The range of one parameter.
    pub fn range(&self, p: SweepParam) -> &Range {
        match p {
            SweepParam::L0 => &self.l0,
            SweepParam::L1 => &self.l1,
            SweepParam::Ratio => &self.ratio,
        }
    }

    fn range_mut(&mut self, p: SweepParam) -> &mut Range {
        match p {
            SweepParam::L0 => &mut self.l0,
            SweepParam::L1 => &mut self.l1,
            SweepParam::Ratio => &mut self.ratio,
        }
    }

    /// The number of designs.
    pub fn len(&self) -> usize {
        self.l0.n * self.l1.n * self.ratio.n
    }

    /// Whether the sweep holds no design (never, since every range has two values or more).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Design number `k`: (L0, L1, ratio), the ratio varying fastest, then L1, then L0.
    pub fn design(&self, k: usize) -> (f64, f64, f64) {
        let r = k % self.ratio.n;
        let j = (k / self.ratio.n) % self.l1.n;
        let i = k / (self.ratio.n * self.l1.n);
        (self.l0.value(i), self.l1.value(j), self.ratio.value(r))
    }
}

/// Why a design has no precision-grasp equilibrium (Eqs. 3-5).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Infeasible {
    /// |cos θ1| = |L0 - Robj| / L1 >= 1: vertical distal phalanges cannot touch the object.
    Unreachable,
    /// Eq. 5 has no positive contact position (r2/r1 >= 1): no balance with a compressive
    /// contact force.
    NoBalance,
    /// p2 > L2: the contact lies beyond the tip (Eq. 5's condition p2 <= L2).
    BeyondTip,
    /// Y <= Robj: the object would overlap the palm.
    ObjectInPalm,
}

impl Infeasible {
    /// Every reason, in the order of the output.
    pub const ALL: [Infeasible; 4] = [
        Infeasible::Unreachable,
        Infeasible::NoBalance,
        Infeasible::BeyondTip,
        Infeasible::ObjectInPalm,
    ];

    /// The name in the output.
    pub fn name(self) -> &'static str {
        match self {
            Infeasible::Unreachable => "unreachable",
            Infeasible::NoBalance => "no_balance",
            Infeasible::BeyondTip => "beyond_tip",
            Infeasible::ObjectInPalm => "object_in_palm",
        }
    }

    /// What it means, for tables.
    pub fn meaning(self) -> &'static str {
        match self {
            Infeasible::Unreachable => "|cos θ1| = |L0 - Robj|/L1 >= 1",
            Infeasible::NoBalance => "no p2 > 0 balances the finger (r2/r1 >= 1)",
            Infeasible::BeyondTip => "contact beyond the tip, p2 > L2",
            Infeasible::ObjectInPalm => "object overlaps the palm, Y <= Robj",
        }
    }
}

/// The class of one design.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Class {
    /// No precision-grasp equilibrium, for this reason.
    Infeasible(Infeasible),
    /// Feasible, with this many negative eigenvalues of the 4×4 Hessian (0 would be a stable
    /// precision grasp).
    Negative(u8),
}

impl Class {
    /// The output name: `infeasible`, or the number of negative eigenvalues `0`-`4`.
    pub fn name(self) -> String {
        match self {
            Class::Infeasible(_) => "infeasible".to_string(),
            Class::Negative(n) => n.to_string(),
        }
    }
}

/// The symmetric equilibrium of Eqs. 3-5 of one design.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SymmetricEquilibrium {
    /// θ1 (rad); θ2 = π/2 - θ1.
    pub theta1: f64,
    /// Contact position p2 along the distal phalanx (mm), Eq. 5.
    pub p2: f64,
    /// Object position Y (mm).
    pub y: f64,
}

/// One classified design.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SweepDesign {
    /// L0 (mm).
    pub l0: f64,
    /// L1 (mm).
    pub l1: f64,
    /// r2/r1.
    pub ratio: f64,
    /// The class.
    pub class: Class,
    /// The equilibrium of Eqs. 3-5, when it exists (whether or not feasible).
    pub equilibrium: Option<SymmetricEquilibrium>,
    /// The 4×4 Hessian's eigenvalues, ascending (units mixed: N·mm/rad², N/mm); only for a
    /// feasible design.
    pub eigenvalues: Option<[f64; 4]>,
    /// How many of the eigenvalues vanish (within the scale-aware tolerance of
    /// [`super::energy::inertia`]): a neutral direction, e.g. X when L0 = Robj.
    pub zero_eigenvalues: u8,
}

/// The reference gripper's finger (Section II.A) with the given L0 (mm), L1 (mm) and r2/r1.
pub fn reference_design(l0: f64, l1: f64, ratio: f64) -> Result<Design> {
    let mut raw = reference_raw();
    set_swept(&mut raw, l0, l1, ratio);
    Design::try_from(&raw)
}

fn reference_raw() -> RawDesign {
    let mut raw = RawDesign::default();
    for (p, v) in [
        (Param::Rph, Value::Number(f64::INFINITY)),
        (Param::D, Value::Number(0.0)),
        (Param::Theta2Ml, Value::None),
        (Param::K, Value::Number(0.0)),
        (Param::Fa, Value::Number(FA)),
        (Param::R1, Value::Number(R1)),
        (Param::Robj, Value::Number(ROBJ)),
    ] {
        raw.set(p, v, Origin::Program);
    }
    raw
}

fn set_swept(raw: &mut RawDesign, l0: f64, l1: f64, ratio: f64) {
    for (p, v) in [
        (Param::L0, l0),
        (Param::L1, l1),
        (Param::L2, FINGER_LENGTH - l1),
        (Param::R2, ratio * R1),
    ] {
        raw.set(p, Value::Number(v), Origin::Program);
    }
}

/// Eqs. 3-5 for the reference gripper: the symmetric equilibrium, or why there is none.
pub fn symmetric_equilibrium(
    l0: f64,
    l1: f64,
    ratio: f64,
) -> (Option<SymmetricEquilibrium>, Option<Infeasible>) {
    let cos_t1 = (l0 - ROBJ) / l1;
    if !(cos_t1.abs() < 1.0) {
        return (None, Some(Infeasible::Unreachable));
    }
    let theta1 = cos_t1.acos();
    let p2 = ratio * l1 * theta1.sin() / (1.0 - ratio);
    if !(p2 > 0.0 && p2.is_finite()) {
        return (None, Some(Infeasible::NoBalance));
    }
    let e = SymmetricEquilibrium {
        theta1,
        p2,
        y: l1 * theta1.sin() + p2,
    };
    if p2 > FINGER_LENGTH - l1 {
        return (Some(e), Some(Infeasible::BeyondTip));
    }
    if !(e.y > ROBJ) {
        return (Some(e), Some(Infeasible::ObjectInPalm));
    }
    (Some(e), None)
}

/// Classify one design of the reference gripper: infeasible with its reason, or the number of
/// negative eigenvalues of the exact 4×4 Hessian at its symmetric equilibrium. `raw` is a
/// scratch copy of the reference design (see [`run_sweep`]).
fn classify_with(raw: &mut RawDesign, l0: f64, l1: f64, ratio: f64) -> SweepDesign {
    let (equilibrium, infeasible) = symmetric_equilibrium(l0, l1, ratio);
    let mut out = SweepDesign {
        l0,
        l1,
        ratio,
        class: Class::Infeasible(Infeasible::Unreachable),
        equilibrium,
        eigenvalues: None,
        zero_eigenvalues: 0,
    };
    if let Some(why) = infeasible {
        out.class = Class::Infeasible(why);
        return out;
    }
    let Some(e) = equilibrium else {
        return out;
    };
    set_swept(raw, l0, l1, ratio);
    let Ok(finger) = Design::try_from(&*raw) else {
        return out; // unreachable for parsed ranges: they make valid designs
    };
    // The symmetric gripper: both fingers have this design, and at X = 0 the right finger sees
    // the object at the mirrored point (-X, Y) = (0, Y) too, so its block of the Hessian is the
    // left's with the sign of x flipped (the tests check this against evaluating both).
    let Some(h) = symmetric_free_hessian(&finger, e.theta1, e.y) else {
        return out;
    };
    let (neg, zero, _) = inertia4(&h, FINGER_LENGTH);
    let mut ev: [f64; 4] = h.symmetric_eigenvalues().into();
    ev.sort_by(f64::total_cmp);
    out.class = Class::Negative(neg as u8);
    out.zero_eigenvalues = zero as u8;
    out.eigenvalues = Some(ev);
    out
}

/// Classify one design of the reference gripper (see [`SweepDesign`]).
pub fn classify(l0: f64, l1: f64, ratio: f64) -> SweepDesign {
    classify_with(&mut reference_raw(), l0, l1, ratio)
}

/// Counts of designs per class.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Counts {
    /// Designs without a precision-grasp equilibrium.
    pub infeasible: usize,
    /// Infeasible designs by reason, in the order of [`Infeasible::ALL`].
    pub reasons: [usize; 4],
    /// Feasible designs by their number of negative eigenvalues, 0 to 4.
    pub negative: [usize; 5],
}

impl Counts {
    /// The number of feasible designs.
    pub fn feasible(&self) -> usize {
        self.negative.iter().sum()
    }

    /// Whether the paper's claim holds: at least one feasible design, and every feasible design
    /// has one or two negative eigenvalues.
    pub fn paper_claim_holds(&self) -> bool {
        self.feasible() > 0
            && self.negative[0] == 0
            && self.negative[3] == 0
            && self.negative[4] == 0
    }

    fn add(&mut self, class: Class) {
        match class {
            Class::Infeasible(why) => {
                self.infeasible += 1;
                let i = Infeasible::ALL.iter().position(|w| *w == why).unwrap_or(0);
                self.reasons[i] += 1;
            }
            Class::Negative(n) => self.negative[usize::from(n).min(4)] += 1,
        }
    }
}

/// A classified sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepResult {
    /// The ranges.
    pub spec: SweepSpec,
    /// Every design, in the order of [`SweepSpec::design`].
    pub designs: Vec<SweepDesign>,
    /// Counts per class.
    pub counts: Counts,
}

/// Classify every design of the sweep, in parallel on rayon's current thread pool. The result
/// does not depend on the number of threads: each design is computed on its own and the
/// designs are collected in order.
pub fn run_sweep(spec: &SweepSpec) -> SweepResult {
    let base = reference_raw();
    let designs: Vec<SweepDesign> = (0..spec.len())
        .into_par_iter()
        .map_init(
            || base.clone(),
            |raw, k| {
                let (l0, l1, ratio) = spec.design(k);
                classify_with(raw, l0, l1, ratio)
            },
        )
        .collect();
    let mut counts = Counts::default();
    for d in &designs {
        counts.add(d.class);
    }
    SweepResult {
        spec: *spec,
        designs,
        counts,
    }
}

/// Write every design as CSV: `L0,L1,L2,ratio,class,reason,theta1,p2,y,eig1,eig2,eig3,eig4`
/// (mm, rad; empty cells where a value does not exist).
pub fn write_csv(result: &SweepResult, mut w: impl Write) -> std::io::Result<()> {
    writeln!(
        w,
        "L0,L1,L2,ratio,class,reason,theta1,p2,y,eig1,eig2,eig3,eig4"
    )?;
    for d in &result.designs {
        let reason = match d.class {
            Class::Infeasible(why) => why.name(),
            Class::Negative(_) => "",
        };
        let (t1, p2, y) = match d.equilibrium {
            Some(e) => (e.theta1.to_string(), e.p2.to_string(), e.y.to_string()),
            None => Default::default(),
        };
        let eig = match d.eigenvalues {
            Some(ev) => ev.map(|v| v.to_string()).join(","),
            None => ",,,".to_string(),
        };
        writeln!(
            w,
            "{},{},{},{},{},{reason},{t1},{p2},{y},{eig}",
            d.l0,
            d.l1,
            FINGER_LENGTH - d.l1,
            d.ratio,
            d.class.name()
        )?;
    }
    Ok(())
}

/// θ2 at the symmetric equilibrium (rad): π/2 - θ1 (Eq. 3's geometry, θ1 + θ2 = π/2).
pub fn theta2_of(e: &SymmetricEquilibrium) -> f64 {
    FRAC_PI_2 - e.theta1
}
