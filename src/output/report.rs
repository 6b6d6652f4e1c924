//! Output of the analyses: JSON objects whose shapes scripts rely on, and small human tables.

use std::fmt::Write as _;

use serde::Serialize;

use crate::finger::design::{Design, DesignJson, Phalanx};
use crate::finger::equilibrium::{Equilibrium, Reason, Verdict};
use crate::general::equilibria::GeneralEquilibrium;
use crate::general::model::Candidate;
use crate::general::report::{ContactJson, EquilibriumJson as GeneralJson};

/// One equilibrium as the `equilibria` command prints it in JSON. The paper's keys come first
/// (`y` .. `violations`); the general model's keys (`angles`, `contacts`, `grasp`; issue 9,
/// item 5) follow, so that every equilibrium reads the same in both vocabularies.
#[derive(Debug, Clone, Serialize)]
pub struct EquilibriumJson {
    /// Yobj (mm).
    pub y: f64,
    /// θ1 (rad).
    pub theta1: f64,
    /// θ2 (rad).
    pub theta2: f64,
    /// Ψ (rad) of the distal contact on the arc; `null` for a straight phalanx or where the
    /// distal phalanx's profile does not touch.
    pub psi: Option<f64>,
    /// Contact position along the distal phalanx from its joint (mm); `null` where the distal
    /// phalanx does not touch.
    pub contact: Option<f64>,
    /// Contact force on the distal phalanx F2 (N); `null` where it does not touch.
    pub contact_force: Option<f64>,
    /// `free` or `limit` (the distal profile the only contact, Eqs. 10-13); `corner` (the
    /// distal end corner the only contact) or `power` (any other contact set) from the general
    /// model.
    pub state: &'static str,
    /// Whether the Hessian is positive definite.
    pub stable: bool,
    /// The Hessian's eigenvalues, ascending.
    pub eigenvalues: Vec<f64>,
    /// Whether `violations` is empty.
    pub valid: bool,
    /// Why it is not a valid grasp.
    pub violations: Vec<String>,
    /// θ1, θ2 (rad).
    pub angles: Vec<f64>,
    /// The touching contacts: phalanx (1 proximal, 2 distal, 0 the palm), `profile` |
    /// `corner` | `palm`, position (mm along the phalanx from its joint), force (N).
    pub contacts: Vec<ContactJson>,
    /// `precision` (the distal phalanx the only contact) or `power`.
    pub grasp: &'static str,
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
    /// All `null`: an equilibrium that is not a stable valid grasp.
    pub fn none() -> QualityJson {
        QualityJson {
            basin: None,
            holding_force: None,
            barrier: None,
            stiffness: None,
        }
    }

    /// The fields of equilibrium `e` of design `f`: computed for a stable valid grasp.
    pub fn of(f: &Design, e: &Equilibrium) -> QualityJson {
        if !e.is_stable_grasp() {
            return QualityJson::none();
        }
        QualityJson::from_quality(&crate::analyses::quality::quality(f, e))
    }

    /// The fields of a computed quality (of a paper-form or a general grasp).
    pub fn from_quality(q: &crate::analyses::quality::Quality) -> QualityJson {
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
            contact: Some(e.contact.along),
            contact_force: Some(e.contact_force),
            state: e.state.name(),
            stable: e.stable(),
            eigenvalues: e.hessian.eigenvalues.clone(),
            valid: e.valid(),
            violations: e.violations.iter().map(|v| v.name().to_string()).collect(),
            angles: vec![e.theta1, e.theta2],
            contacts: vec![ContactJson {
                phalanx: 2,
                at: "profile",
                position: e.contact.along,
                force: e.contact_force,
            }],
            grasp: "precision",
            quality: None,
        }
    }
}

/// An equilibrium of the paper's finger beyond its closed form (from the general model,
/// [`crate::general::equilibria::beyond_closed_form`]), in the paper's vocabulary.
pub fn beyond_closed_form_json(design: &Design, e: &GeneralEquilibrium) -> EquilibriumJson {
    let general = GeneralJson::from(e);
    let distal = e
        .contacts
        .iter()
        .find(|c| matches!(c.candidate, Candidate::Profile(1) | Candidate::Corner(1)));
    let psi = distal.and_then(|c| match design.phalanx() {
        Phalanx::Curved { radius } => Some((c.position / radius).clamp(-1.0, 1.0).asin()),
        Phalanx::Straight => None,
    });
    let corner = matches!(e.contacts.as_slice(), [c] if c.candidate == Candidate::Corner(1));
    EquilibriumJson {
        y: e.y,
        theta1: e.angles[0],
        theta2: e.angles[1],
        psi,
        contact: distal.map(|c| c.position),
        contact_force: distal.map(|c| c.force),
        state: if corner { "corner" } else { "power" },
        stable: general.stable,
        eigenvalues: general.eigenvalues,
        valid: general.valid,
        violations: general.violations,
        angles: general.angles,
        contacts: general.contacts,
        grasp: general.grasp,
        quality: None,
    }
}

/// The `equilibria` command's JSON object.
#[derive(Debug, Clone, Serialize)]
pub struct EquilibriaJson {
    /// Every design parameter by its symbol.
    pub design: DesignJson,
    /// Every equilibrium, by increasing y: the closed form's and the general model's others.
    pub equilibria: Vec<EquilibriumJson>,
    /// Whether there is a stable precision grasp: where, or why not.
    pub verdict: Verdict,
}

impl EquilibriaJson {
    /// Build the report of a design's equilibria: those of the closed form and those beyond it
    /// (`beyond`, from [`crate::general::equilibria::beyond_closed_form`]), merged by Y.
    pub fn new(design: &Design, equilibria: &[Equilibrium], beyond: &[GeneralEquilibrium]) -> Self {
        EquilibriaJson {
            design: design.into(),
            equilibria: merged_json_with_quality(design, equilibria, beyond),
            verdict: Verdict::of(design, equilibria),
        }
    }
}

/// Both lists as JSON, by increasing Y.
pub fn merged_json(
    design: &Design,
    equilibria: &[Equilibrium],
    beyond: &[GeneralEquilibrium],
) -> Vec<EquilibriumJson> {
    let mut all: Vec<EquilibriumJson> = equilibria.iter().map(EquilibriumJson::from).collect();
    all.extend(beyond.iter().map(|e| beyond_closed_form_json(design, e)));
    all.sort_by(|a, b| a.y.total_cmp(&b.y));
    all
}

/// [`merged_json`] with the quality fields of issue 12 (`basin`, `holding_force`, `barrier`,
/// `stiffness`): computed for each stable valid grasp of the closed form, `null` elsewhere.
pub fn merged_json_with_quality(
    design: &Design,
    equilibria: &[Equilibrium],
    beyond: &[GeneralEquilibrium],
) -> Vec<EquilibriumJson> {
    let mut all: Vec<EquilibriumJson> = equilibria
        .iter()
        .map(|e| EquilibriumJson {
            quality: Some(QualityJson::of(design, e)),
            ..EquilibriumJson::from(e)
        })
        .collect();
    all.extend(beyond.iter().map(|e| EquilibriumJson {
        quality: Some(QualityJson::none()),
        ..beyond_closed_form_json(design, e)
    }));
    all.sort_by(|a, b| a.y.total_cmp(&b.y));
    all
}

fn yes_no(b: bool) -> &'static str {
    if b { "yes" } else { "no" }
}

/// A human-readable table of a design's equilibria: the closed form's (the distal profile the only
/// contact), then those beyond it (`beyond`, from the general model).
pub fn equilibria_table(
    design: &Design,
    equilibria: &[Equilibrium],
    beyond: &[GeneralEquilibrium],
) -> String {
    let mut s = precision_table(design, equilibria);
    // The table keeps to the valid ones (the JSON and CSV list them all): most other active sets
    // give configurations that penetrate the finger or pull on a contact.
    let valid: Vec<&GeneralEquilibrium> = beyond.iter().filter(|e| e.valid()).collect();
    let left_out = beyond.len() - valid.len();
    if !valid.is_empty() {
        let _ = writeln!(
            s,
            "\nother contacts (end corner, proximal phalanx, palm; general model):"
        );
        let rows: Vec<(EquilibriumJson, String)> = valid
            .iter()
            .map(|e| {
                let j = beyond_closed_form_json(design, e);
                let contacts = j
                    .contacts
                    .iter()
                    .map(|c| format!("{} {} {:.2}: {:.3}", c.phalanx, c.at, c.position, c.force))
                    .collect::<Vec<_>>()
                    .join("; ");
                (j, contacts)
            })
            .collect();
        let header = "contacts (phalanx at position [mm]: force [N])";
        let width = rows
            .iter()
            .map(|r| r.1.chars().count())
            .chain([header.chars().count()])
            .max()
            .unwrap_or(0);
        let _ = writeln!(
            s,
            "{:>2}  {:<6}  {:>8}  {:>8}  {:>8}  {:<width$}  {:<21}  {:<6}  valid",
            "#", "state", "Y [mm]", "θ1 [rad]", "θ2 [rad]", header, "eigenvalues", "stable",
        );
        for (i, (j, contacts)) in rows.iter().enumerate() {
            let eig = j
                .eigenvalues
                .iter()
                .map(|v| format!("{v:.3e}"))
                .collect::<Vec<_>>()
                .join(", ");
            let eig = if eig.is_empty() { "-".to_string() } else { eig };
            let _ = writeln!(
                s,
                "{:>2}  {:<6}  {:>8.2}  {:>8.4}  {:>8.4}  {:<width$}  {:<21}  {:<6}  yes",
                i + 1,
                j.state,
                j.y,
                j.theta1,
                j.theta2,
                contacts,
                eig,
                yes_no(j.stable),
            );
        }
    }
    if left_out > 0 {
        let _ = writeln!(
            s,
            "({left_out} invalid equilibria with other contacts left out; --json or --csv lists them)"
        );
    }
    s
}

/// The closed form's equilibria and the verdict.
fn precision_table(design: &Design, equilibria: &[Equilibrium]) -> String {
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
