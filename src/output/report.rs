//! Output of the analyses: JSON objects whose shapes scripts rely on, and small human tables.

use std::fmt::Write as _;

use serde::Serialize;

use crate::finger::design::{Design, DesignJson};
use crate::finger::equilibrium::{Equilibrium, Reason, State, Verdict, Violation};

/// One equilibrium as the `equilibria` command prints it in JSON.
#[derive(Debug, Clone, Serialize)]
pub struct EquilibriumJson {
    /// Yobj (mm).
    pub y: f64,
    /// θ1 (rad).
    pub theta1: f64,
    /// θ2 (rad).
    pub theta2: f64,
    /// Ψ (rad), `null` for a straight phalanx.
    pub psi: Option<f64>,
    /// Contact position along the distal phalanx from its joint (mm).
    pub contact: f64,
    /// Contact force F2 (N).
    pub contact_force: f64,
    /// `free` or `limit`.
    pub state: State,
    /// Whether the Hessian is positive definite.
    pub stable: bool,
    /// The Hessian's eigenvalues, ascending.
    pub eigenvalues: Vec<f64>,
    /// Whether `violations` is empty.
    pub valid: bool,
    /// Why it is not a valid precision grasp.
    pub violations: Vec<Violation>,
    /// How good the grasp is (issue 12): present in the `equilibria` command's JSON, with values
    /// for each stable valid grasp and `null` for the other equilibria.
    #[serde(flatten, skip_serializing_if = "Option::is_none")]
    pub quality: Option<QualityJson>,
}

/// An out/in pair: toward the basin's upper end (the object pulled out) and its lower end.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct OutIn {
    /// Pulled out.
    pub out: f64,
    /// Pushed in.
    #[serde(rename = "in")]
    pub inward: f64,
}

/// The quality fields of one equilibrium ([`crate::analyses::quality`]); `None` (JSON `null`)
/// unless it is a stable valid grasp.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct QualityJson {
    /// The basin of attraction [lo, hi] (mm).
    pub basin: Option<[f64; 2]>,
    /// The holding force out and in (N).
    pub holding_force: Option<OutIn>,
    /// The energy barrier out and in (N·mm).
    pub barrier: Option<OutIn>,
    /// The stiffness dF/dY at the grasp (N/mm).
    pub stiffness: Option<f64>,
}

impl QualityJson {
    /// The fields of equilibrium `e` of design `f`: computed for a stable valid grasp.
    pub fn of(f: &Design, e: &Equilibrium) -> QualityJson {
        if !e.is_stable_grasp() {
            return QualityJson {
                basin: None,
                holding_force: None,
                barrier: None,
                stiffness: None,
            };
        }
        let q = crate::analyses::quality::quality(f, e);
        QualityJson {
            basin: Some([q.basin.lo.y, q.basin.hi.y]),
            holding_force: Some(OutIn {
                out: q.holding_force.out.force,
                inward: q.holding_force.inward.force,
            }),
            barrier: Some(OutIn {
                out: q.barrier.out.energy,
                inward: q.barrier.inward.energy,
            }),
            stiffness: Some(q.stiffness),
        }
    }
}

impl From<&Equilibrium> for EquilibriumJson {
    fn from(e: &Equilibrium) -> Self {
        EquilibriumJson {
            y: e.y,
            theta1: e.theta1,
            theta2: e.theta2,
            psi: e.contact.psi,
            contact: e.contact.along,
            contact_force: e.contact_force,
            state: e.state,
            stable: e.stable(),
            eigenvalues: e.hessian.eigenvalues.clone(),
            valid: e.valid(),
            violations: e.violations.clone(),
            quality: None,
        }
    }
}

/// The `equilibria` command's JSON object.
#[derive(Debug, Clone, Serialize)]
pub struct EquilibriaJson {
    /// Every design parameter by its symbol.
    pub design: DesignJson,
    /// Every equilibrium, by increasing y.
    pub equilibria: Vec<EquilibriumJson>,
    /// Whether there is a stable precision grasp: where, or why not.
    pub verdict: Verdict,
}

impl EquilibriaJson {
    /// Build the report of a design's equilibria.
    pub fn new(design: &Design, equilibria: &[Equilibrium]) -> Self {
        EquilibriaJson {
            design: design.into(),
            equilibria: equilibria
                .iter()
                .map(|e| EquilibriumJson {
                    quality: Some(QualityJson::of(design, e)),
                    ..EquilibriumJson::from(e)
                })
                .collect(),
            verdict: Verdict::of(design, equilibria),
        }
    }
}

fn yes_no(b: bool) -> &'static str {
    if b { "yes" } else { "no" }
}

/// A human-readable table of a design's equilibria.
pub fn equilibria_table(design: &Design, equilibria: &[Equilibrium]) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "design: {}", design.summary());
    if equilibria.is_empty() {
        let _ = writeln!(
            s,
            "no equilibrium: the distal phalanx cannot hold this object on the line of symmetry"
        );
        return s;
    }
    let _ = writeln!(
        s,
        "{:>2}  {:<5}  {:>8}  {:>8}  {:>8}  {:>7}  {:>12}  {:>7}  {:<21}  {:<6}  valid",
        "#",
        "state",
        "Y [mm]",
        "θ1 [rad]",
        "θ2 [rad]",
        "Ψ [rad]",
        "contact [mm]",
        "F2 [N]",
        "eigenvalues",
        "stable",
    );
    for (i, e) in equilibria.iter().enumerate() {
        let psi = e.contact.psi.map_or("-".to_string(), |p| format!("{p:.4}"));
        let eig = e
            .hessian
            .eigenvalues
            .iter()
            .map(|v| format!("{v:.3e}"))
            .collect::<Vec<_>>()
            .join(", ");
        let valid = if e.valid() {
            "yes".to_string()
        } else {
            let v: Vec<_> = e.violations.iter().map(|v| v.name()).collect();
            format!("no ({})", v.join(", "))
        };
        let _ = writeln!(
            s,
            "{:>2}  {:<5}  {:>8.2}  {:>8.4}  {:>8.4}  {:>7}  {:>12.2}  {:>7.3}  {:<21}  {:<6}  {}",
            i + 1,
            e.state.name(),
            e.y,
            e.theta1,
            e.theta2,
            psi,
            e.contact.along,
            e.contact_force,
            eig,
            yes_no(e.stable()),
            valid
        );
    }
    let grasps: Vec<String> = equilibria
        .iter()
        .filter(|e| e.is_stable_grasp())
        .map(|e| format!("Y = {:.1} mm", e.y))
        .collect();
    if grasps.is_empty() {
        let reason = Verdict::of(design, equilibria)
            .reason
            .unwrap_or(Reason::Unstable);
        let _ = writeln!(
            s,
            "no stable precision grasp ({}: {})",
            reason.name(),
            reason.explain()
        );
    } else {
        let _ = writeln!(s, "stable precision grasp at {}", grasps.join(" and "));
    }
    s
}
