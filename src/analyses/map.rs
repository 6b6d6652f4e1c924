//! Design maps over two parameters: every cell classified (stable precision grasp, unstable
//! only, no valid equilibrium, no equilibrium, invalid design) with the stable grasp's position,
//! stiffness and its margin to each validity condition.

use rayon::prelude::*;
use serde::Serialize;

use crate::analyses::quality::{self, Barrier, Basin, Direction, Holding};
use crate::error::{Error, Result};
use crate::finger::design::{Design, Param, Phalanx, Value};
use crate::finger::equilibrium::{
    Equilibrium, State, free_equilibria, limit_equilibria, with_limit,
};
use crate::numerics::range::GridRange;

/// What a design offers the object.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum CellClass {
    /// A valid stable precision grasp exists.
    Stable,
    /// Valid equilibria exist, none stable.
    UnstableOnly,
    /// Equilibria exist, none a valid precision grasp (beyond the tip, off the limit, ...).
    NoValid,
    /// No equilibrium at all.
    NoEquilibrium,
    /// The parameter values make an invalid design (e.g. Robj >= Rph).
    Invalid,
}

impl CellClass {
    /// Every class, in legend order.
    pub const ALL: [CellClass; 5] = [
        CellClass::Stable,
        CellClass::UnstableOnly,
        CellClass::NoValid,
        CellClass::NoEquilibrium,
        CellClass::Invalid,
    ];

    /// The CSV and JSON name.
    pub fn name(self) -> &'static str {
        match self {
            CellClass::Stable => "stable",
            CellClass::UnstableOnly => "unstable_only",
            CellClass::NoValid => "no_valid",
            CellClass::NoEquilibrium => "no_equilibrium",
            CellClass::Invalid => "invalid",
        }
    }
}

/// One cell of a map.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Cell {
    /// Value of the x parameter.
    pub x: f64,
    /// Value of the y parameter.
    pub y: f64,
    /// The class.
    pub class: CellClass,
    /// The stable grasp's object position (mm).
    pub grasp_y: Option<f64>,
    /// Its stiffness along Y with the finger relaxed (N/mm).
    pub stiffness: Option<f64>,
    /// Distance of its contact from the tip along the phalanx (mm): L2 - contact (Eq. 12).
    pub tip_margin: Option<f64>,
    /// Eq. 13 margin against the limit (N·mm); `None` in the free state.
    pub limit_margin: Option<f64>,
    /// Contact force F2 (N): its margin to tensile contact.
    pub contact_force: Option<f64>,
    /// θ2ML - θ2 (rad) for a free-state grasp with a limit; `None` otherwise.
    pub limit_clearance: Option<f64>,
    /// The grasp's [`Metric`] when the map is coloured by one (absent from the JSON otherwise).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub metric: Option<f64>,
}

/// How good a stable grasp is, to colour a map by (issue 12, [`crate::analyses::quality`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Metric {
    /// The smaller of the holding forces out and in (N): the disturbance the grasp withstands in
    /// its weaker direction.
    HoldingForce,
    /// The width of the basin of attraction, hi - lo (mm).
    Basin,
    /// The smaller of the energy barriers out and in (N·mm).
    Barrier,
    /// The stiffness dF/dY at the grasp (N/mm).
    Stiffness,
}

impl Metric {
    /// Every metric.
    pub const ALL: [Metric; 4] = [
        Metric::HoldingForce,
        Metric::Basin,
        Metric::Barrier,
        Metric::Stiffness,
    ];

    /// The command-line and JSON name.
    pub fn name(self) -> &'static str {
        match self {
            Metric::HoldingForce => "holding_force",
            Metric::Basin => "basin",
            Metric::Barrier => "barrier",
            Metric::Stiffness => "stiffness",
        }
    }

    /// The unit.
    pub fn unit(self) -> &'static str {
        match self {
            Metric::HoldingForce => "N",
            Metric::Basin => "mm",
            Metric::Barrier => "N·mm",
            Metric::Stiffness => "N/mm",
        }
    }

    /// Parse a name given to `option`.
    pub fn parse(option: &str, text: &str) -> Result<Metric> {
        Metric::ALL
            .into_iter()
            .find(|m| m.name() == text)
            .ok_or_else(|| Error::InvalidOption {
                option: option.into(),
                value: text.into(),
                reason: "unknown metric (known: holding_force, basin, barrier, stiffness)".into(),
            })
    }

    /// The metric of a stable grasp of design `f` (the paper's finger).
    pub fn of(self, f: &Design, grasp: &Equilibrium) -> f64 {
        self.grade(&PaperGrasp { design: f, grasp })
    }

    /// The metric of a stable grasp of any finger model: the one rule that reads a grasp's
    /// quality (issue 12, item 4) for the paper finger's maps and limits and the general
    /// finger's alike. Only the measures the metric needs are computed: the stiffness without a
    /// walk, the holding force and the barrier from the walks out and in, the basin from those
    /// walks and its closings.
    pub fn grade<G: GraspMeasures>(self, g: &G) -> f64 {
        let walks = || (g.walk(Direction::Out), g.walk(Direction::In));
        match self {
            Metric::Stiffness => g.stiffness(),
            Metric::Basin => {
                let (out, inward) = walks();
                let b = g.basin(&out, &inward);
                b.hi.y - b.lo.y
            }
            Metric::HoldingForce => {
                let (out, inward) = walks();
                g.holding(&out, &inward).weakest().0
            }
            Metric::Barrier => {
                let (out, inward) = walks();
                let b = g.barrier(&out, &inward);
                b.out.energy.min(b.inward.energy)
            }
        }
    }
}

/// A stable grasp of some finger model with the measures of its quality (issue 12, item 3):
/// what [`Metric::grade`] reads. The measures follow the grasp's branch of the relaxed path in
/// each direction ([`GraspMeasures::walk`]); the holding force, the barrier and the basin are
/// computed from the two walks, so that a metric needing several of them walks once.
pub trait GraspMeasures {
    /// The grasp's branch of the relaxed path in one direction.
    type Walk;
    /// Follow the branch from the grasp in `direction`.
    fn walk(&self, direction: Direction) -> Self::Walk;
    /// The largest force resisted out and in (N), from the walks.
    fn holding(&self, out: &Self::Walk, inward: &Self::Walk) -> Holding;
    /// The rise of V out and in (N·mm), from the walks.
    fn barrier(&self, out: &Self::Walk, inward: &Self::Walk) -> Barrier;
    /// The basin of attraction (mm), from the walks.
    fn basin(&self, out: &Self::Walk, inward: &Self::Walk) -> Basin;
    /// dF/dY at the grasp (N/mm).
    fn stiffness(&self) -> f64;
}

/// A stable grasp of the paper's finger ([`crate::analyses::quality`]).
#[derive(Debug, Clone, Copy)]
pub struct PaperGrasp<'a> {
    /// The design.
    pub design: &'a Design,
    /// Its stable grasp.
    pub grasp: &'a Equilibrium,
}

impl GraspMeasures for PaperGrasp<'_> {
    type Walk = quality::Walk;
    fn walk(&self, direction: Direction) -> quality::Walk {
        quality::walk(self.design, self.grasp, direction)
    }
    fn holding(&self, out: &quality::Walk, inward: &quality::Walk) -> Holding {
        quality::holding_of(self.design, out, inward)
    }
    fn barrier(&self, out: &quality::Walk, inward: &quality::Walk) -> Barrier {
        quality::barrier_of(out, inward)
    }
    fn basin(&self, out: &quality::Walk, inward: &quality::Walk) -> Basin {
        quality::basin_of(self.design, self.grasp, out, inward)
    }
    fn stiffness(&self) -> f64 {
        quality::stiffness(self.design, self.grasp)
    }
}

/// The class of a design from its equilibria, with its stable grasp if it has one.
pub fn classify(eqs: &[Equilibrium]) -> (CellClass, Option<&Equilibrium>) {
    if let Some(g) = eqs.iter().find(|e| e.is_stable_grasp()) {
        return (CellClass::Stable, Some(g));
    }
    if eqs.iter().any(Equilibrium::valid) {
        (CellClass::UnstableOnly, None)
    } else if eqs.is_empty() {
        (CellClass::NoEquilibrium, None)
    } else {
        (CellClass::NoValid, None)
    }
}

fn cell(f: &Design, x: f64, y: f64, eqs: &[Equilibrium], metric: Option<Metric>) -> Cell {
    let (class, g) = classify(eqs);
    // The tip lies min(L2, Rph) along a curved phalanx (an arc shorter than L2 ends at the
    // quarter circle), L2 along a straight one.
    let tip_along = match f.phalanx() {
        Phalanx::Curved { radius } => f.l2().min(radius),
        Phalanx::Straight => f.l2(),
    };
    let tip = |e: &Equilibrium| tip_along - e.contact.along;
    Cell {
        x,
        y,
        class,
        grasp_y: g.map(|e| e.y),
        stiffness: g.map(|e| e.hessian.stiffness),
        tip_margin: g.map(tip),
        limit_margin: g.and_then(|e| e.limit_margin),
        contact_force: g.map(|e| e.contact_force),
        limit_clearance: g.and_then(|e| match (e.state, f.limit()) {
            (State::Free, Some(ml)) => Some(ml - e.theta2),
            _ => None,
        }),
        metric: metric.zip(g).map(|(m, e)| m.of(f, e)),
    }
}

/// A map's axes.
#[derive(Debug, Clone, PartialEq)]
pub struct MapOptions {
    /// The x parameter and its values.
    pub x: (Param, GridRange),
    /// The y parameter and its values.
    pub y: (Param, GridRange),
}

/// Every cell of the map, row by row (y outer, x inner), computed in parallel. When one axis is
/// θ2ML the free equilibria are found once per value of the other.
pub fn try_map(
    base: &Design,
    opts: &MapOptions,
    progress: &(dyn Fn() + Sync),
) -> Result<Vec<Cell>> {
    try_map_metric(base, opts, None, progress)
}

/// [`try_map`] with each stable grasp's `metric` (the map coloured by it).
pub fn try_map_metric(
    base: &Design,
    opts: &MapOptions,
    metric: Option<Metric>,
    progress: &(dyn Fn() + Sync),
) -> Result<Vec<Cell>> {
    let ((px, rx), (py, ry)) = (&opts.x, &opts.y);
    if px == py {
        return Err(Error::InvalidOption {
            option: "--x/--y".into(),
            value: px.to_string(),
            reason: "the two axes need different parameters".into(),
        });
    }
    let (xs, ys) = (rx.values(), ry.values());
    // Outer loop over the parameter that is not θ2ML, so that its free equilibria are shared.
    let limit_inner = *px == Param::Theta2Ml || *py == Param::Theta2Ml;
    let (outer_p, outer_v, inner_p, inner_v, x_outer) = if *px == Param::Theta2Ml {
        (*py, &ys, *px, &xs, false)
    } else {
        (*px, &xs, *py, &ys, true)
    };
    let blocks: Vec<Vec<(usize, usize, Cell)>> = outer_v
        .par_iter()
        .enumerate()
        .map(|(a, &ov)| {
            let outer = base.with(outer_p, Value::Number(ov));
            let shared = match (&outer, limit_inner) {
                (Ok(d), true) => Some(free_equilibria(d)),
                _ => None,
            };
            let out = inner_v
                .iter()
                .enumerate()
                .map(|(b, &iv)| {
                    let (i, j, x, y) = if x_outer {
                        (a, b, ov, iv)
                    } else {
                        (b, a, iv, ov)
                    };
                    let design = outer
                        .as_ref()
                        .ok()
                        .and_then(|d| d.with(inner_p, Value::Number(iv)).ok());
                    let c = match design {
                        None => Cell {
                            x,
                            y,
                            class: CellClass::Invalid,
                            grasp_y: None,
                            stiffness: None,
                            tip_margin: None,
                            limit_margin: None,
                            contact_force: None,
                            limit_clearance: None,
                            metric: None,
                        },
                        Some(d) => {
                            let mut eqs = match &shared {
                                Some(free) => with_limit(free, d.limit()),
                                None => free_equilibria(&d),
                            };
                            eqs.extend(limit_equilibria(&d));
                            cell(&d, x, y, &eqs, metric)
                        }
                    };
                    (i, j, c)
                })
                .collect();
            progress();
            out
        })
        .collect();
    let mut cells = vec![None; xs.len() * ys.len()];
    for (i, j, c) in blocks.into_iter().flatten() {
        cells[j * xs.len() + i] = Some(c);
    }
    Ok(cells.into_iter().flatten().collect())
}
