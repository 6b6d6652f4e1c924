//! The boundaries of the design parameters for a stable precision grasp (Section III.C,
//! Figs. 11 and 12): for each value of one parameter (`over`) and each object, the intervals of
//! another parameter (`param`) in which a valid stable equilibrium exists, each end found by
//! bracketing and bisection to a set tolerance, with the reason the grasp ends there.

use rayon::prelude::*;
use serde::Serialize;

use crate::error::{Error, Result};
use crate::finger::design::{Design, Param, Value};
use crate::finger::equilibrium::{
    Equilibrium, Violation, free_equilibria, has_limit_grasp, limit_equilibria,
    limit_equilibria_at, with_limit,
};
use crate::finger::equilibrium::{Reason, State, Verdict};
use crate::finger::geometry::tip_angle;
use crate::numerics::range::GridRange;

/// Why a feasible interval ends.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum EndReason {
    /// The grasp's contact passes the tip (Eq. 12).
    BeyondTip,
    /// Eq. 13 turns into an equality: the phalanx would flex off the limit.
    LeavesLimit,
    /// The contact force stops being compressive.
    TensileContact,
    /// The free-state grasp would need θ2 > θ2ML.
    ExceedsLimit,
    /// The stable equilibrium becomes neutral: it merges with an unstable one.
    NeutralStability,
    /// The stable equilibrium leaves the physical domain (object at the palm, loss of contact).
    NoEquilibrium,
    /// The parameter's values stop being a valid design (e.g. Robj >= Rph).
    InvalidDesign,
    /// The interval reaches the end of the scanned range.
    RangeEnd,
    /// The grasp's Hessian or contact force cannot be computed: the model degenerates.
    Undetermined,
}

impl EndReason {
    /// The JSON name.
    pub fn name(self) -> &'static str {
        match self {
            EndReason::BeyondTip => "beyond_tip",
            EndReason::LeavesLimit => "leaves_limit",
            EndReason::TensileContact => "tensile_contact",
            EndReason::ExceedsLimit => "exceeds_limit",
            EndReason::NeutralStability => "neutral_stability",
            EndReason::NoEquilibrium => "no_equilibrium",
            EndReason::InvalidDesign => "invalid_design",
            EndReason::RangeEnd => "range_end",
            EndReason::Undetermined => "undetermined",
        }
    }
}

/// One interval of the parameter with a stable precision grasp.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Interval {
    /// Lowest value with a grasp (the parameter's unit).
    pub lower: f64,
    /// Why it ends below.
    pub lower_reason: EndReason,
    /// Highest value with a grasp.
    pub upper: f64,
    /// Why it ends above.
    pub upper_reason: EndReason,
}

/// The feasible intervals for one object and one value of the swept parameter.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    /// Object radius (mm).
    pub robj: f64,
    /// Value of the swept (`over`) parameter.
    pub over: f64,
    /// The intervals of `param`, ascending; empty when no value gives a grasp.
    pub intervals: Vec<Interval>,
    /// Why no value of the scan gives a grasp: the distinct reasons met at the scanned values,
    /// most frequent first (`invalid_design` where the row's design itself is refused). Empty
    /// when there is an interval.
    pub reasons: Vec<Reason>,
}

/// The distinct reasons why the scanned values of `param` give no grasp, most frequent first.
fn no_grasp_reasons(base: &Design, param: Param, scan: &GridRange) -> Vec<Reason> {
    let ev = RowEval::new(base.clone(), param);
    let mut counts: Vec<(Reason, usize)> = Vec::new();
    for x in scan.values() {
        let reason = match ev.design_at(x) {
            Some((f, mut eqs)) => {
                eqs.sort_by(|a, b| a.y.total_cmp(&b.y));
                Verdict::of(&f, &eqs).reason.unwrap_or(Reason::Unstable)
            }
            None => Reason::InvalidDesign,
        };
        match counts.iter_mut().find(|(r, _)| *r == reason) {
            Some((_, n)) => *n += 1,
            None => counts.push((reason, 1)),
        }
    }
    counts.sort_by_key(|c| std::cmp::Reverse(c.1));
    counts.into_iter().map(|(r, _)| r).collect()
}

/// What to compute.
#[derive(Debug, Clone, PartialEq)]
pub struct LimitsOptions {
    /// The parameter whose bounds are sought.
    pub param: Param,
    /// The range scanned for it (its points bracket the ends, which are then refined).
    pub scan: GridRange,
    /// The parameter swept along the abscissa.
    pub over: Param,
    /// Its values.
    pub over_range: GridRange,
    /// The object radii (mm).
    pub objects: Vec<f64>,
    /// Precision of each end in the parameter's unit.
    pub tolerance: f64,
}

/// The range of Table I scanned for a parameter when none is given, with 64 points.
pub fn default_scan(param: Param, base: &Design) -> GridRange {
    let (from, to) = match param {
        Param::Theta2Ml | Param::Theta20 => (-1.0, 1.5),
        Param::K => (0.0, 200.0),
        Param::R1 => (6.0, 20.0),
        Param::Rph => (80.0, 250.0),
        _ => match base.value(param) {
            Value::Number(v) if v.is_finite() && v > 0.0 => (0.25 * v, 2.0 * v),
            _ => (0.0, 1.0),
        },
    };
    GridRange {
        from,
        to,
        points: 64,
    }
}

/// The first valid stable equilibrium, if any.
pub fn grasp(eqs: &[Equilibrium]) -> Option<&Equilibrium> {
    eqs.iter().find(|e| e.is_stable_grasp())
}

/// Evaluates the equilibria of one row's design as `param` changes. Against the mechanical
/// limit only the limit equilibria move with θ2ML, so the free ones are found once.
struct RowEval {
    base: Design,
    param: Param,
    free: Option<Vec<Equilibrium>>,
}

impl RowEval {
    fn new(base: Design, param: Param) -> RowEval {
        let free = (param == Param::Theta2Ml).then(|| free_equilibria(&base));
        RowEval { base, param, free }
    }

    /// The equilibria at one value, `None` for an invalid design.
    fn at(&self, value: f64) -> Option<Vec<Equilibrium>> {
        self.design_at(value).map(|(_, eqs)| eqs)
    }

    fn design_at(&self, value: f64) -> Option<(Design, Vec<Equilibrium>)> {
        let f = self.base.with(self.param, Value::Number(value)).ok()?;
        let mut eqs = match &self.free {
            Some(free) => with_limit(free, f.limit()),
            None => free_equilibria(&f),
        };
        eqs.extend(limit_equilibria(&f));
        Some((f, eqs))
    }

    /// [`grasp_margin`] at a value; -∞ for an invalid design.
    /// Along θ2ML no new design is built: the limit enters only the limit equilibria and the
    /// free ones' clearance.
    fn margin(&self, value: f64) -> f64 {
        match &self.free {
            Some(free) if value.abs() < std::f64::consts::PI => {
                let mut eqs = with_limit(free, Some(value));
                eqs.extend(limit_equilibria_at(&self.base, value));
                grasp_margin(&self.base, Some(value), &eqs)
            }
            _ => self.design_at(value).map_or(f64::NEG_INFINITY, |(f, eqs)| {
                grasp_margin(&f, f.limit(), &eqs)
            }),
        }
    }

    /// Whether the value gives a valid stable grasp. Along θ2ML this needs no new design: a
    /// free grasp stays one while θ2 <= θ2ML, and the limit equilibria come from the closed form.
    fn feasible(&self, value: f64) -> bool {
        match &self.free {
            Some(free) if value.abs() < std::f64::consts::PI => {
                let free_grasp = free.iter().any(|e| {
                    e.stable()
                        && e.theta2 <= value
                        && e.violations.iter().all(|v| *v == Violation::ExceedsLimit)
                });
                free_grasp || has_limit_grasp(&self.base, value)
            }
            _ => self.at(value).is_some_and(|e| grasp(&e).is_some()),
        }
    }

    /// Refine a bracket [inside, outside] of a feasibility change to `tol`; return the last
    /// feasible value and the reason the grasp ends beyond it. The grasp margin is continuous
    /// where the grasp fades (it reaches the tip, Eq. 13 becomes an equality, the stiffness
    /// vanishes), so the Illinois variant of regula falsi on it converges in a few steps; where
    /// it jumps (the equilibrium leaves the domain or the design becomes invalid) the step is a
    /// bisection. Either way the bracket always holds the change of feasibility.
    fn end(&self, inside: f64, outside: f64, tol: f64) -> (f64, EndReason) {
        let (mut a, mut b) = (inside, outside);
        let (mut ga, mut gb) = (self.margin(a), self.margin(b));
        let mut last = 0i8;
        let mut width = (b - a).abs();
        for k in 0..200 {
            if (b - a).abs() <= tol {
                break;
            }
            let mid = 0.5 * (a + b);
            let secant = if ga.is_finite() && gb.is_finite() && ga > gb {
                b - gb * (b - a) / (gb - ga)
            } else {
                mid
            };
            // Every third step must have halved the bracket; otherwise bisect.
            let stalled = k % 3 == 2 && (b - a).abs() > 0.5 * width;
            let x = if !stalled && (secant - a) * (secant - b) < 0.0 {
                secant
            } else {
                mid
            };
            if k % 3 == 2 {
                width = (b - a).abs();
            }
            let gx = self.margin(x);
            // On the boundary itself (a zero margin) the equilibrium's own checks decide.
            let feasible = if gx != 0.0 {
                gx > 0.0
            } else {
                self.feasible(x)
            };
            if feasible {
                a = x;
                ga = gx;
                if last == 1 {
                    gb *= 0.5;
                }
                last = 1;
            } else {
                b = x;
                gb = gx;
                if last == -1 {
                    ga *= 0.5;
                }
                last = -1;
            }
        }
        (a, self.reason(a, b))
    }

    /// Why the grasp at `inside` is gone at `outside` (a hair away).
    fn reason(&self, inside: f64, outside: f64) -> EndReason {
        let Some(in_eqs) = self.at(inside) else {
            return EndReason::InvalidDesign;
        };
        let Some(g) = grasp(&in_eqs) else {
            return EndReason::NoEquilibrium;
        };
        let Some(out_eqs) = self.at(outside) else {
            return EndReason::InvalidDesign;
        };
        let twin = out_eqs
            .iter()
            .filter(|e| e.state == g.state)
            .min_by(|a, b| (a.y - g.y).abs().total_cmp(&(b.y - g.y).abs()))
            .filter(|e| (e.y - g.y).abs() < 1.0);
        match twin {
            Some(t) if t.stable() => match t.violations.first() {
                Some(v) => violation_reason(*v),
                None => EndReason::NoEquilibrium,
            },
            Some(_) => EndReason::NeutralStability,
            None => {
                // Vanished: at a fold it met an unstable partner of the same state close by.
                let partner = in_eqs
                    .iter()
                    .any(|e| e.state == g.state && !e.stable() && (e.y - g.y).abs() < 1.0);
                if partner {
                    EndReason::NeutralStability
                } else {
                    EndReason::NoEquilibrium
                }
            }
        }
    }
}

/// How far a design is from losing its grasp: the largest, over its equilibria, of the
/// smallest normalized margin of each (to the tip, along the arc or the phalanx; to Eq. 13, per
/// Fa r1; to tensile contact, per Fa; to the limit, in rad; to instability, the Hessian's
/// scaled diagonal and the object's stiffness per Fa r1 / L1²). Positive exactly when a valid
/// stable equilibrium exists (up to the neutral tolerance); continuous while the equilibria
/// move continuously, including through a fold, where the stiffness goes to zero.
///
/// `limit` is the mechanical limit the equilibria were found for (the design's own, unless a
/// sweep varies it).
pub fn grasp_margin(f: &Design, limit: Option<f64>, eqs: &[Equilibrium]) -> f64 {
    let k_scale = f.fa() * f.r1() / (f.l1() * f.l1());
    eqs.iter()
        .map(|e| {
            let tip = match (e.contact.psi, tip_angle(f)) {
                (Some(psi), Some(t)) => t - psi,
                _ => (f.l2() - e.contact.along) / f.l2(),
            };
            let mut m = tip.min(e.contact_force / f.fa());
            if let Some(lm) = e.limit_margin {
                m = m.min(lm / (f.fa() * f.r1()));
            }
            if let (State::Free, Some(ml)) = (e.state, limit) {
                m = m.min(ml - e.theta2);
            }
            let h = &e.hessian.matrix;
            if e.state == State::Free {
                m = m.min(h[(0, 0)] / (f.fa() * f.r1()));
            }
            m = m.min(e.hessian.stiffness / k_scale);
            // An equilibrium without a verdict (an undetermined Hessian, a NaN anywhere) holds
            // nothing: `f64::min` would skip the NaN and count it as a margin.
            if !e.hessian.determined() || m.is_nan() {
                f64::NEG_INFINITY
            } else {
                m
            }
        })
        .fold(f64::NEG_INFINITY, f64::max)
}

fn violation_reason(v: Violation) -> EndReason {
    use Violation::*;
    match v {
        BeyondTip => EndReason::BeyondTip,
        LeavesLimit => EndReason::LeavesLimit,
        TensileContact => EndReason::TensileContact,
        ExceedsLimit => EndReason::ExceedsLimit,
        Undetermined => EndReason::Undetermined,
    }
}

/// The feasible intervals of `param` for one design.
pub fn intervals(base: &Design, param: Param, scan: &GridRange, tolerance: f64) -> Vec<Interval> {
    let ev = RowEval::new(base.clone(), param);
    let xs = scan.values();
    let ok: Vec<bool> = xs.iter().map(|&x| ev.feasible(x)).collect();
    let mut out = Vec::new();
    let mut open: Option<(f64, EndReason)> = None;
    for i in 0..xs.len() {
        if ok[i] && open.is_none() {
            open = Some(if i == 0 {
                (xs[0], EndReason::RangeEnd)
            } else {
                ev.end(xs[i], xs[i - 1], tolerance)
            });
        }
        if ok[i] && (i + 1 == xs.len() || !ok[i + 1]) {
            let (upper, upper_reason) = if i + 1 == xs.len() {
                (xs[i], EndReason::RangeEnd)
            } else {
                ev.end(xs[i], xs[i + 1], tolerance)
            };
            let (lower, lower_reason) = open.take().unwrap_or((xs[i], EndReason::RangeEnd));
            out.push(Interval {
                lower,
                lower_reason,
                upper,
                upper_reason,
            });
        }
    }
    out
}

/// Check the options: distinct parameters that the sweep can set, objects, tolerance.
pub fn validate(opts: &LimitsOptions) -> Result<()> {
    let bad = |option: &str, value: String, reason: &str| Error::InvalidOption {
        option: option.to_string(),
        value,
        reason: reason.to_string(),
    };
    if opts.param == opts.over {
        return Err(bad(
            "--param",
            opts.param.to_string(),
            "must differ from the --over parameter",
        ));
    }
    if opts.param == Param::Robj || opts.over == Param::Robj {
        return Err(bad(
            "--param/--over",
            "Robj".into(),
            "the object radius is given by --objects",
        ));
    }
    if opts.objects.is_empty() || opts.objects.iter().any(|r| !(r.is_finite() && *r > 0.0)) {
        return Err(bad(
            "--objects",
            format!("{:?}", opts.objects),
            "needs positive finite radii",
        ));
    }
    if !(opts.tolerance > 0.0 && opts.tolerance.is_finite()) {
        return Err(bad(
            "--tolerance",
            opts.tolerance.to_string(),
            "must be positive",
        ));
    }
    Ok(())
}

/// Every row: each object at each value of `over`, in parallel (results do not depend on the
/// number of threads). A value of `over` that makes the design invalid gives a row with no
/// interval. `progress` is called once per finished row.
pub fn try_limits(
    base: &Design,
    opts: &LimitsOptions,
    progress: &(dyn Fn() + Sync),
) -> Result<Vec<Row>> {
    validate(opts)?;
    let cells: Vec<(f64, f64)> = opts
        .objects
        .iter()
        .flat_map(|&r| opts.over_range.values().into_iter().map(move |v| (r, v)))
        .collect();
    Ok(cells
        .par_iter()
        .map(|&(robj, over)| {
            let design = base
                .with(Param::Robj, Value::Number(robj))
                .and_then(|d| d.with(opts.over, Value::Number(over)));
            let (intervals, reasons) = match design {
                Ok(d) => {
                    let iv = intervals(&d, opts.param, &opts.scan, opts.tolerance);
                    let reasons = if iv.is_empty() {
                        no_grasp_reasons(&d, opts.param, &opts.scan)
                    } else {
                        Vec::new()
                    };
                    (iv, reasons)
                }
                Err(_) => (Vec::new(), vec![Reason::InvalidDesign]),
            };
            progress();
            Row {
                robj,
                over,
                intervals,
                reasons,
            }
        })
        .collect())
}

/// The [`crate::analyses::map::Metric`] of the stable grasp at the midpoint of each interval of a
/// row (`None` where the midpoint design has none): how good the grasps inside the feasible
/// interval are.
pub fn interval_metrics(
    base: &Design,
    opts: &LimitsOptions,
    row: &Row,
    metric: crate::analyses::map::Metric,
) -> Vec<Option<f64>> {
    row.intervals
        .iter()
        .map(|i| {
            let mid = 0.5 * (i.lower + i.upper);
            let d = base
                .with(Param::Robj, Value::Number(row.robj))
                .and_then(|d| d.with(opts.over, Value::Number(row.over)))
                .and_then(|d| d.with(opts.param, Value::Number(mid)))
                .ok()?;
            let g = crate::finger::equilibrium::find_equilibria(&d)
                .into_iter()
                .find(Equilibrium::is_stable_grasp)?;
            Some(metric.of(&d, &g))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fig11_interval_at_rph_140() {
        let f = Design::default();
        let iv = intervals(
            &f,
            Param::Theta2Ml,
            &default_scan(Param::Theta2Ml, &f),
            1e-6,
        );
        assert_eq!(iv.len(), 1, "{iv:?}");
        assert_eq!(iv[0].lower_reason, EndReason::LeavesLimit);
        assert_eq!(iv[0].upper_reason, EndReason::BeyondTip);
        // The default θ2ML = π/4 lies inside.
        assert!(
            iv[0].lower < std::f64::consts::FRAC_PI_4 && std::f64::consts::FRAC_PI_4 < iv[0].upper
        );
    }
}
