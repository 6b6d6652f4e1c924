//! Design synthesis (Section IV.A): the region of (Rph, θ2ML) — or of (K, θ20) for a spring —
//! in which every object of a range has a stable precision grasp: above the lower limit of the
//! smallest object and below the upper limit of the largest, i.e. the intersection of every
//! object's feasible interval, and the design with the largest margin to every limit.

use serde::Serialize;

use crate::analyses::limits::{Interval, LimitsOptions, try_limits};
use crate::error::Result;
use crate::finger::design::{Design, Param, Value};
use crate::numerics::range::GridRange;

/// Which pair of parameters is designed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Space {
    /// Curvature Rph and mechanical limit θ2ML (Fig. 11).
    Limit,
    /// Spring stiffness K and rest angle θ20, without a mechanical limit (Fig. 12).
    Spring,
}

impl Space {
    /// The (abscissa, ordinate) parameters.
    pub fn params(self) -> (Param, Param) {
        match self {
            Space::Limit => (Param::Rph, Param::Theta2Ml),
            Space::Spring => (Param::K, Param::Theta20),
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
}

/// The recommended design: the middle of the widest common interval.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Recommendation {
    /// The abscissa.
    pub x: f64,
    /// The ordinate, midway between the binding limits.
    pub y: f64,
    /// Distance to the nearest limit along the ordinate (rad).
    pub margin: f64,
}

/// The feasible region and the recommendation.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Synthesis {
    /// One band per abscissa value.
    pub bands: Vec<Band>,
    /// `None` when no design of the scanned region holds every object.
    pub recommended: Option<Recommendation>,
}

/// Intersect two sorted lists of intervals; each end keeps the reason of the binding one.
fn intersect(a: &[Interval], b: &[Interval]) -> Vec<Interval> {
    let mut out = Vec::new();
    for p in a {
        for q in b {
            let (lower, lower_reason) = if p.lower >= q.lower {
                (p.lower, p.lower_reason)
            } else {
                (q.lower, q.lower_reason)
            };
            let (upper, upper_reason) = if p.upper <= q.upper {
                (p.upper, p.upper_reason)
            } else {
                (q.upper, q.upper_reason)
            };
            if lower <= upper {
                out.push(Interval {
                    lower,
                    lower_reason,
                    upper,
                    upper_reason,
                });
            }
        }
    }
    out.sort_by(|x, y| x.lower.total_cmp(&y.lower));
    out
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
    let base = match space {
        Space::Spring => base.with(Param::Theta2Ml, Value::None)?,
        Space::Limit => base.clone(),
    };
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
            let mut common: Option<Vec<Interval>> = None;
            for r in rows.iter().filter(|r| r.over.to_bits() == xv.to_bits()) {
                common = Some(match common {
                    None => r.intervals.clone(),
                    Some(c) => intersect(&c, &r.intervals),
                });
            }
            Band {
                x: xv,
                intervals: common.unwrap_or_default(),
            }
        })
        .collect();
    let recommended = bands
        .iter()
        .flat_map(|b| b.intervals.iter().map(move |i| (b.x, i)))
        .max_by(|a, b| (a.1.upper - a.1.lower).total_cmp(&(b.1.upper - b.1.lower)))
        .map(|(x, i)| Recommendation {
            x,
            y: 0.5 * (i.lower + i.upper),
            margin: 0.5 * (i.upper - i.lower),
        });
    Ok(Synthesis { bands, recommended })
}
