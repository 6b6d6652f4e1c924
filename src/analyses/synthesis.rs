//! Design synthesis (Section IV.A): the region of (Rph, θ2ML) — or of (K, θ20) for a spring, or
//! of any pair of parameters — in which every object of a range has a stable precision grasp:
//! above the lower limit of the smallest object and below the upper limit of the largest, i.e.
//! the intersection of every object's feasible interval, and the design with the largest margin
//! to every limit.
//!
//! An interval's end that is only the end of the scanned range (`range_end`) is not a limit:
//! it does not count as margin, and a recommendation bounded by one, or at the edge of the
//! scanned abscissa, comes with a warning to widen the scan.

use rayon::prelude::*;
use serde::Serialize;

use crate::analyses::limits::{EndReason, Interval, LimitsOptions, grasp, try_limits};
use crate::analyses::quality::{Direction, Holding, holding_force};
use crate::error::Result;
use crate::finger::design::{Design, Param, Value};
use crate::finger::equilibrium::find_equilibria;
use crate::numerics::range::GridRange;

/// Which pair of parameters is designed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Space {
    /// Curvature Rph and mechanical limit θ2ML (Fig. 11).
    Limit,
    /// Spring stiffness K and rest angle θ20, without a mechanical limit (Fig. 12).
    Spring,
    /// Any pair: the abscissa `x` over a grid, the feasible intervals of the ordinate `y`.
    Pair {
        /// The abscissa.
        x: Param,
        /// The ordinate.
        y: Param,
    },
}

impl Space {
    /// The (abscissa, ordinate) parameters.
    pub fn params(self) -> (Param, Param) {
        match self {
            Space::Limit => (Param::Rph, Param::Theta2Ml),
            Space::Spring => (Param::K, Param::Theta20),
            Space::Pair { x, y } => (x, y),
        }
    }
}

/// The intervals of the ordinate that hold every object, at one abscissa value.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Band {
    /// The abscissa (Rph in mm, or K in N·mm/rad).
    pub x: f64,
    /// The ordinate intervals (rad) in which every object has a stable precision grasp.
    pub intervals: Vec<Interval>,
    /// Why there is none (empty when there is an interval): per object without any interval,
    /// `Robj 55: beyond_tip` with the reasons its scan met, or `no_common_interval` where every
    /// object has one but they do not overlap.
    pub reasons: Vec<String>,
}

/// The recommended design: the middle of the common interval with the largest margin.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Recommendation {
    /// The abscissa.
    pub x: f64,
    /// The ordinate, midway between the interval's ends.
    pub y: f64,
    /// Distance along the ordinate from `y` to the nearest end that is a real limit (the
    /// ordinate's unit); `None` where both ends are only the scan's ends (no limit was found).
    pub margin: Option<f64>,
    /// The common interval of the ordinate it sits in, with what bounds each end
    /// (`range_end` where only the scan does).
    pub interval: Interval,
}

impl Recommendation {
    /// Whether the recommendation's interval, or its abscissa, touches the edge of the scan:
    /// the real optimum may lie beyond it.
    pub fn at_scan_edge(&self, x: &GridRange) -> bool {
        self.interval.lower_reason == EndReason::RangeEnd
            || self.interval.upper_reason == EndReason::RangeEnd
            || self.x.to_bits() == x.from.to_bits()
            || self.x.to_bits() == x.to.to_bits()
    }
}

/// The feasible region and the recommendation.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Synthesis {
    /// One band per abscissa value.
    pub bands: Vec<Band>,
    /// `None` when no design of the scanned region holds every object.
    pub recommended: Option<Recommendation>,
    /// Sentences about the recommendation's trust: where it sits on the edge of the scan.
    pub warnings: Vec<String>,
}

/// An interval of a scanned parameter with what bounds each end: what [`intersect`] and
/// [`margin`] need, for the paper finger's [`Interval`] and the general finger's
/// [`crate::general::scan::GeneralInterval`] alike.
pub(crate) trait Span: Clone {
    /// The lower end.
    fn lower(&self) -> f64;
    /// The upper end.
    fn upper(&self) -> f64;
    /// Whether the lower end is a real limit (not only the end of the scanned range).
    fn lower_binds(&self) -> bool;
    /// Whether the upper end is a real limit.
    fn upper_binds(&self) -> bool;
    /// Take the lower end, and its reason, from `other`.
    fn lower_from(&mut self, other: &Self);
    /// Take the upper end, and its reason, from `other`.
    fn upper_from(&mut self, other: &Self);
}

impl Span for Interval {
    fn lower(&self) -> f64 {
        self.lower
    }
    fn upper(&self) -> f64 {
        self.upper
    }
    fn lower_binds(&self) -> bool {
        self.lower_reason != EndReason::RangeEnd
    }
    fn upper_binds(&self) -> bool {
        self.upper_reason != EndReason::RangeEnd
    }
    fn lower_from(&mut self, other: &Self) {
        (self.lower, self.lower_reason) = (other.lower, other.lower_reason);
    }
    fn upper_from(&mut self, other: &Self) {
        (self.upper, self.upper_reason) = (other.upper, other.upper_reason);
    }
}

/// The margin of an interval from its middle: the distance to the nearest end that is a real
/// limit; `None` where both ends are only the scan's (the whole scanned width holds).
pub(crate) fn margin<S: Span>(i: &S) -> Option<f64> {
    (i.lower_binds() || i.upper_binds()).then_some(0.5 * (i.upper() - i.lower()))
}

/// How to rank intervals for the recommendation: an interval bounded by no real limit ranks
/// above every other, then by margin.
pub(crate) fn rank<S: Span>(i: &S) -> f64 {
    margin(i).unwrap_or(f64::INFINITY)
}

/// Intersect two sorted lists of intervals; each end keeps the reason of the binding one.
pub(crate) fn intersect<S: Span>(a: &[S], b: &[S]) -> Vec<S> {
    let mut out = Vec::new();
    for p in a {
        for q in b {
            let mut r = p.clone();
            if q.lower() > p.lower() {
                r.lower_from(q);
            }
            if q.upper() < p.upper() {
                r.upper_from(q);
            }
            if r.lower() <= r.upper() {
                out.push(r);
            }
        }
    }
    out.sort_by(|x, y| x.lower().total_cmp(&y.lower()));
    out
}

/// The intervals of the ordinate common to every object at one abscissa value, from each
/// object's (radius, intervals, the reasons its scan met where it has none), and why there are
/// none: `Robj 40: unstable_only` per object without an interval, or `no_common_interval`.
pub(crate) fn common<S: Span>(per_object: &[(f64, &[S], String)]) -> (Vec<S>, Vec<String>) {
    let mut common: Option<Vec<S>> = None;
    let mut reasons = Vec::new();
    for (robj, intervals, why) in per_object {
        common = Some(match common {
            None => intervals.to_vec(),
            Some(c) => intersect(&c, intervals),
        });
        if intervals.is_empty() {
            reasons.push(format!("Robj {robj}: {why}"));
        }
    }
    let intervals = common.unwrap_or_default();
    if !intervals.is_empty() {
        reasons.clear();
    } else if reasons.is_empty() {
        reasons.push("no_common_interval".to_string());
    }
    (intervals, reasons)
}

/// The recommendation among the bands (abscissa, common intervals): the interval of the
/// largest [`rank`], with its abscissa.
pub(crate) fn best<'a, S: Span + 'a>(
    bands: impl Iterator<Item = (f64, &'a [S])>,
) -> Option<(f64, &'a S)> {
    bands
        .flat_map(|(x, intervals)| intervals.iter().map(move |i| (x, i)))
        .max_by(|a, b| rank(a.1).total_cmp(&rank(b.1)))
}

/// Sentences about a recommendation at (x, interval `i`) that sits on the edge of the scan: an
/// end of its interval that is only the scan's (`widen_y` says how to widen it), an abscissa at
/// an end of `xs`. `names` are the (abscissa, ordinate) names.
pub(crate) fn edge_warnings<S: Span>(
    x: f64,
    i: &S,
    names: (&str, &str),
    xs: &GridRange,
    widen_y: &str,
) -> Vec<String> {
    let (px, py) = names;
    let mut warnings = Vec::new();
    for (end, binds, at) in [
        ("lower", i.lower_binds(), i.lower()),
        ("upper", i.upper_binds(), i.upper()),
    ] {
        if !binds {
            warnings.push(format!(
                "the {end} end of the recommended {py} interval ({at}) is only the end of the scanned range, not a limit: {widen_y}"
            ));
        }
    }
    if x.to_bits() == xs.from.to_bits() || x.to_bits() == xs.to.to_bits() {
        warnings.push(format!(
            "the recommended {px} = {x} is at the edge of the scanned range {}..{}: the best design may lie beyond it; widen --x",
            xs.from, xs.to
        ));
    }
    warnings
}

/// The design the space varies: the spring's space has no mechanical limit.
fn space_base(base: &Design, space: Space) -> Result<Design> {
    match space {
        Space::Spring => base.with(Param::Theta2Ml, Value::None),
        Space::Limit | Space::Pair { .. } => Ok(base.clone()),
    }
}

/// Find the region for the objects over the abscissa range, scanning the ordinate over `scan`.
pub fn try_synthesis(
    base: &Design,
    space: Space,
    x: &GridRange,
    scan: &GridRange,
    objects: &[f64],
    progress: &(dyn Fn() + Sync),
) -> Result<Synthesis> {
    let (px, py) = space.params();
    let base = space_base(base, space)?;
    let opts = LimitsOptions {
        param: py,
        scan: *scan,
        over: px,
        over_range: *x,
        objects: objects.to_vec(),
        tolerance: 1e-6,
    };
    let rows = try_limits(&base, &opts, progress)?;
    let bands: Vec<Band> = x
        .values()
        .into_iter()
        .map(|xv| {
            let rows: Vec<(f64, &[Interval], String)> = rows
                .iter()
                .filter(|r| r.over.to_bits() == xv.to_bits())
                .map(|r| {
                    let names: Vec<&str> = r.reasons.iter().map(|x| x.name()).collect();
                    (r.robj, r.intervals.as_slice(), names.join(", "))
                })
                .collect();
            let (intervals, reasons) = common(&rows);
            Band {
                x: xv,
                intervals,
                reasons,
            }
        })
        .collect();
    let best = best(bands.iter().map(|b| (b.x, b.intervals.as_slice())));
    let recommended = best.map(|(x, i)| Recommendation {
        x,
        y: 0.5 * (i.lower + i.upper),
        margin: margin(i),
        interval: *i,
    });
    let warnings = best.map_or_else(Vec::new, |(xv, i)| {
        edge_warnings(
            xv,
            i,
            (px.symbol(), py.symbol()),
            x,
            "widen it with --range",
        )
    });
    Ok(Synthesis {
        bands,
        recommended,
        warnings,
    })
}

/// What `design` recommends within the feasible region.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Objective {
    /// The middle of the common interval with the largest margin to every limit (the paper's
    /// Section IV.A choice; the default).
    Margin,
    /// The design whose smallest holding force over the objects is largest (issue 12, item 4).
    HoldingForce,
}

/// The weakest grasp of one design over the objects: the smallest holding force
/// ([`holding_force`], min over the objects of min(out, in)), N, which object gives it and in
/// which direction.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Weakest {
    /// The force (N).
    pub force: f64,
    /// The object's radius (mm).
    pub robj: f64,
    /// `out` (pulled out) or `in` (pushed in).
    pub direction: Direction,
}

/// The weakest of the holding forces of one design's grasps over `objects` ([`Weakest`]), each
/// read by [`Holding::weakest`]: `holding(robj)` gives the holding force of the grasp the design
/// offers that object, `None` when it has none (and then the design holds not every object:
/// `None`). The first of equal forces, in the objects' order. Written once for the paper finger
/// and the general finger.
pub(crate) fn weakest_of(
    objects: impl IntoIterator<Item = f64>,
    mut holding: impl FnMut(f64) -> Result<Option<Holding>>,
) -> Result<Option<Weakest>> {
    let mut weakest: Option<Weakest> = None;
    for robj in objects {
        let Some(h) = holding(robj)? else {
            return Ok(None);
        };
        let (force, direction) = h.weakest();
        if weakest.is_none_or(|w| force < w.force) {
            weakest = Some(Weakest {
                force,
                robj,
                direction,
            });
        }
    }
    Ok(weakest)
}

/// The smallest holding force of `f` over `objects` ([`Weakest`]): `None` when some object has no
/// stable precision grasp (the first by Y, the grasp of the verdict, is the one held).
pub fn weakest_grasp(f: &Design, objects: &[f64]) -> Result<Option<Weakest>> {
    weakest_of(objects.iter().copied(), |robj| {
        let d = f.with(Param::Robj, Value::Number(robj))?;
        let eqs = find_equilibria(&d);
        Ok(grasp(&eqs).map(|g| holding_force(&d, g)))
    })
}

/// The recommendation of the holding-force objective: the feasible grid point whose smallest
/// holding force over the objects is largest. `I` is the interval type of the finger model (the
/// paper finger's [`Interval`], the general finger's
/// [`crate::general::scan::GeneralInterval`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct HoldingRecommendation<I = Interval> {
    /// The abscissa.
    pub x: f64,
    /// The ordinate: a point of the ordinate's scan inside the common interval.
    pub y: f64,
    /// The smallest holding force over the objects there (N), with the object that limits it.
    pub holding_force: Weakest,
    /// The common interval of the ordinate it lies in, with what bounds each end.
    pub interval: I,
}

/// The best of scored grid points: the largest smallest holding force, the first of equal ones
/// (in the candidates' order: by abscissa, then ordinate).
pub(crate) fn best_holding<I>(
    scored: impl IntoIterator<Item = HoldingRecommendation<I>>,
) -> Option<HoldingRecommendation<I>> {
    scored.into_iter().fold(None, |best, r| match best {
        Some(b) if b.holding_force.force >= r.holding_force.force => Some(b),
        _ => Some(r),
    })
}

/// Among the grid points of the region of `s` (each abscissa of a band × each point of the
/// ordinate's `scan` inside one of its intervals) where every object has a stable precision
/// grasp, the one whose smallest holding force over the objects is largest (the first of equal
/// ones, by abscissa then ordinate); `None` when no grid point holds every object. The points
/// are evaluated in parallel; `progress` is called once per point.
pub fn holding_force_design(
    base: &Design,
    space: Space,
    s: &Synthesis,
    scan: &GridRange,
    objects: &[f64],
    progress: &(dyn Fn() + Sync),
) -> Result<Option<HoldingRecommendation>> {
    let (px, py) = space.params();
    let base = space_base(base, space)?;
    let candidates = feasible_points(s, scan);
    let scored: Vec<Option<HoldingRecommendation>> = candidates
        .par_iter()
        .map(|&(x, y, interval)| {
            let d = base
                .with(px, Value::Number(x))
                .and_then(|d| d.with(py, Value::Number(y)));
            let found = match d {
                Ok(d) => weakest_grasp(&d, objects)?.map(|w| HoldingRecommendation {
                    x,
                    y,
                    holding_force: w,
                    interval,
                }),
                Err(_) => None,
            };
            progress();
            Ok(found)
        })
        .collect::<Result<_>>()?;
    Ok(best_holding(scored.into_iter().flatten()))
}

/// The grid points of bands (abscissa, common intervals): each abscissa × each value of the
/// ordinate's `scan` inside one of its intervals, with that interval.
pub(crate) fn grid_points<'a, S: Span + 'a>(
    bands: impl Iterator<Item = (f64, &'a [S])>,
    scan: &GridRange,
) -> Vec<(f64, f64, S)> {
    let ys = scan.values();
    bands
        .flat_map(|(x, intervals)| {
            ys.iter().filter_map(move |&y| {
                intervals
                    .iter()
                    .find(|i| i.lower() <= y && y <= i.upper())
                    .map(|i| (x, y, i.clone()))
            })
        })
        .collect()
}

/// The grid points of the region: (abscissa, ordinate, the common interval holding it).
pub fn feasible_points(s: &Synthesis, scan: &GridRange) -> Vec<(f64, f64, Interval)> {
    grid_points(s.bands.iter().map(|b| (b.x, b.intervals.as_slice())), scan)
}

/// Sentences about a holding-force recommendation at (`x`, `y`) on the edge of the scanned
/// abscissa `xs` or of the ordinate's scan `ys`: `names` the (abscissa, ordinate) names,
/// `widen_y` the flag that widens the ordinate's scan.
pub(crate) fn holding_edge_warnings(
    (x, y): (f64, f64),
    names: (&str, &str),
    xs: &GridRange,
    ys: &GridRange,
    widen_y: &str,
) -> Vec<String> {
    let (px, py) = names;
    let mut warnings = Vec::new();
    if x.to_bits() == xs.from.to_bits() || x.to_bits() == xs.to.to_bits() {
        warnings.push(format!(
            "the recommended {px} = {x} is at the edge of the scanned range {}..{}: the best design may lie beyond it; widen --x",
            xs.from, xs.to
        ));
    }
    if y.to_bits() == ys.from.to_bits() || y.to_bits() == ys.to.to_bits() {
        warnings.push(format!(
            "the recommended {py} = {y} is at the edge of the scanned range {}..{}: the best design may lie beyond it; widen {widen_y}",
            ys.from, ys.to
        ));
    }
    warnings
}

/// Sentences about a holding-force recommendation's trust: where it sits on the edge of the
/// scanned abscissa or of the ordinate's scan.
pub fn holding_warnings(
    space: Space,
    r: &HoldingRecommendation,
    x: &GridRange,
    scan: &GridRange,
) -> Vec<String> {
    let (px, py) = space.params();
    holding_edge_warnings((r.x, r.y), (px.symbol(), py.symbol()), x, scan, "--range")
}
