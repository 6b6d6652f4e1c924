//! Output of the gripper analyses: JSON objects whose shapes scripts rely on, CSV, and small
//! human tables.

use std::fmt::Write as _;

use serde::{Serialize, Serializer};

use super::equilibrium::{FingerAt, GripperEquilibrium};
use super::general::GeneralGripper;
use super::model::GripperModel;
use super::pullout::{Loss, LossReason, Pullout, PulloutSample, Relaxed};
use super::quality::{
    DirectionHolding, GraspQuality, PolarHolding, RelaxedGraspQuality, Stiffness,
};
use super::sweep::{Infeasible, SweepResult};
use super::{Gripper, Side};
use crate::finger::design::DesignJson;
use crate::finger::equilibrium::{State, Violation};

/// Both fingers' design parameters, by symbol.
#[derive(Debug, Clone, Serialize)]
pub struct GripperDesignJson {
    /// The left finger.
    pub left: DesignJson,
    /// The right finger.
    pub right: DesignJson,
}

impl From<&Gripper> for GripperDesignJson {
    fn from(g: &Gripper) -> Self {
        GripperDesignJson {
            left: g.left().into(),
            right: g.right().into(),
        }
    }
}

/// One finger at a gripper equilibrium, as JSON.
#[derive(Debug, Clone, Serialize)]
pub struct FingerJson {
    /// `free` or `limit`.
    pub state: State,
    /// θ1 (rad), the finger's own frame.
    pub theta1: f64,
    /// θ2 (rad).
    pub theta2: f64,
    /// Ψ (rad), `null` for a straight phalanx.
    pub psi: Option<f64>,
    /// Contact position along the distal phalanx from its joint (mm).
    pub contact: f64,
    /// Contact force F2 (N).
    pub contact_force: f64,
    /// Eq. 13 margin against the limit (N·mm), `null` when free.
    pub limit_margin: Option<f64>,
    /// Whether `violations` is empty.
    pub valid: bool,
    /// Why this finger does not make a valid precision grasp.
    pub violations: Vec<Violation>,
}

impl From<&FingerAt> for FingerJson {
    fn from(f: &FingerAt) -> Self {
        FingerJson {
            state: f.state,
            theta1: f.theta1,
            theta2: f.theta2,
            psi: f.contact.psi,
            contact: f.contact.along,
            contact_force: f.contact_force,
            limit_margin: f.limit_margin,
            valid: f.violations.is_empty(),
            violations: f.violations.clone(),
        }
    }
}

/// One gripper equilibrium as JSON: the single-finger shape plus `x` and a block per finger.
#[derive(Debug, Clone, Serialize)]
pub struct GripperEquilibriumJson {
    /// Xobj (mm).
    pub x: f64,
    /// Yobj (mm).
    pub y: f64,
    /// Angle of the contact forces' common line of action (rad), 0 when horizontal.
    pub line_angle: f64,
    /// The common contact force F2 (N).
    pub contact_force: f64,
    /// The generalized coordinates, in the Hessian's order.
    pub coordinates: Vec<&'static str>,
    /// Whether the Hessian is positive definite.
    pub stable: bool,
    /// The Hessian's eigenvalues, ascending (2 to 4).
    pub eigenvalues: Vec<f64>,
    /// Whether `violations` is empty (both fingers valid).
    pub valid: bool,
    /// Both fingers' violations.
    pub violations: Vec<Violation>,
    /// The left finger.
    pub left: FingerJson,
    /// The right finger.
    pub right: FingerJson,
}

impl From<&GripperEquilibrium> for GripperEquilibriumJson {
    fn from(e: &GripperEquilibrium) -> Self {
        GripperEquilibriumJson {
            x: e.x,
            y: e.y,
            line_angle: e.line_angle,
            contact_force: e.contact_force(),
            coordinates: e.coordinates(),
            stable: e.stable(),
            eigenvalues: e.hessian.eigenvalues.clone(),
            valid: e.valid(),
            violations: e.violations(),
            left: (&e.left).into(),
            right: (&e.right).into(),
        }
    }
}

/// The `gripper equilibria` command's JSON object.
#[derive(Debug, Clone, Serialize)]
pub struct GripperEquilibriaJson {
    /// Both fingers' parameters.
    pub design: GripperDesignJson,
    /// Every equilibrium, by increasing y, then x.
    pub equilibria: Vec<GripperEquilibriumJson>,
}

impl GripperEquilibriaJson {
    /// Build the report.
    pub fn new(g: &Gripper, equilibria: &[GripperEquilibrium]) -> Self {
        GripperEquilibriaJson {
            design: g.into(),
            equilibria: equilibria.iter().map(Into::into).collect(),
        }
    }
}

fn yes_no(b: bool) -> &'static str {
    if b { "yes" } else { "no" }
}

/// `v` with `decimals` decimals, without a minus sign on a value that rounds to zero.
fn fixed(v: f64, decimals: usize) -> String {
    let s = format!("{v:.decimals$}");
    if s.starts_with('-') && s[1..].chars().all(|c| c == '0' || c == '.') {
        s[1..].to_string()
    } else {
        s
    }
}

fn design_lines(g: &Gripper) -> String {
    if g.is_symmetric() {
        format!("design (both fingers): {}\n", g.left().summary())
    } else {
        format!(
            "left finger:  {}\nright finger: {}\n",
            g.left().summary(),
            g.right().summary()
        )
    }
}

/// A human-readable table of a gripper's equilibria.
pub fn equilibria_table(g: &Gripper, equilibria: &[GripperEquilibrium]) -> String {
    let mut s = design_lines(g);
    if equilibria.is_empty() {
        let _ = writeln!(
            s,
            "no equilibrium: the distal phalanges cannot hold this object between them"
        );
        return s;
    }
    let _ = writeln!(
        s,
        "{:>2}  {:>8}  {:>8}  {:<22}  {:<22}  {:>6}  {:<40}  {:<6}  valid",
        "#",
        "X [mm]",
        "Y [mm]",
        "left: state θ1 θ2",
        "right: state θ1 θ2",
        "F2 [N]",
        "eigenvalues",
        "stable"
    );
    let finger =
        |f: &FingerAt| format!("{:<5} {:>7.4} {:>7.4}", f.state.name(), f.theta1, f.theta2);
    for (i, e) in equilibria.iter().enumerate() {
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
            let mut parts = Vec::new();
            for side in Side::BOTH {
                let f = e.finger(side);
                if !f.violations.is_empty() {
                    let v: Vec<_> = f.violations.iter().map(|v| v.name()).collect();
                    parts.push(format!("{side}: {}", v.join(", ")));
                }
            }
            format!("no ({})", parts.join("; "))
        };
        let _ = writeln!(
            s,
            "{:>2}  {:>8}  {:>8.2}  {:<22}  {:<22}  {:>6.3}  {:<40}  {:<6}  {}",
            i + 1,
            fixed(e.x, 2),
            e.y,
            finger(&e.left),
            finger(&e.right),
            e.contact_force(),
            eig,
            yes_no(e.stable()),
            valid
        );
    }
    let grasps: Vec<String> = equilibria
        .iter()
        .filter(|e| e.is_stable_grasp())
        .map(|e| format!("(X, Y) = ({}, {:.1}) mm", fixed(e.x, 1), e.y))
        .collect();
    if grasps.is_empty() {
        let _ = writeln!(s, "no stable precision grasp");
    } else {
        let _ = writeln!(s, "stable precision grasp at {}", grasps.join(" and "));
    }
    s
}

/// The sweep's counts, as JSON: `infeasible`, then `0`-`4`.
#[derive(Debug, Clone, Serialize)]
pub struct CountsJson {
    /// Designs without a precision-grasp equilibrium.
    pub infeasible: usize,
    /// Feasible designs with no negative eigenvalue (stable).
    #[serde(rename = "0")]
    pub n0: usize,
    /// ... with one.
    #[serde(rename = "1")]
    pub n1: usize,
    /// ... with two.
    #[serde(rename = "2")]
    pub n2: usize,
    /// ... with three.
    #[serde(rename = "3")]
    pub n3: usize,
    /// ... with four.
    #[serde(rename = "4")]
    pub n4: usize,
}

/// One design of the sweep, as JSON.
#[derive(Debug, Clone, Serialize)]
pub struct SweepDesignJson {
    /// L0 (mm).
    #[serde(rename = "L0")]
    pub l0: f64,
    /// L1 (mm).
    #[serde(rename = "L1")]
    pub l1: f64,
    /// r2/r1.
    pub ratio: f64,
    /// `infeasible`, or the number of negative eigenvalues `0`-`4` (why a design is infeasible
    /// is in the CSV and the table).
    pub class: String,
    /// The 4×4 Hessian's eigenvalues, ascending; empty for an infeasible design.
    pub eigenvalues: Vec<f64>,
}

/// The `gripper sweep` command's JSON object.
#[derive(Debug, Clone, Serialize)]
pub struct SweepJson {
    /// Counts per class.
    pub counts: CountsJson,
    /// Every design.
    pub designs: Vec<SweepDesignJson>,
}

impl From<&SweepResult> for SweepJson {
    fn from(r: &SweepResult) -> Self {
        let c = &r.counts;
        SweepJson {
            counts: CountsJson {
                infeasible: c.infeasible,
                n0: c.negative[0],
                n1: c.negative[1],
                n2: c.negative[2],
                n3: c.negative[3],
                n4: c.negative[4],
            },
            designs: r
                .designs
                .iter()
                .map(|d| SweepDesignJson {
                    l0: d.l0,
                    l1: d.l1,
                    ratio: d.ratio,
                    class: d.class.name(),
                    eigenvalues: d.eigenvalues.map_or(Vec::new(), |e| e.to_vec()),
                })
                .collect(),
        }
    }
}

/// The sweep's counts as a table, with the paper's claim checked.
pub fn sweep_table(r: &SweepResult) -> String {
    let c = &r.counts;
    let total = r.designs.len();
    let pct = |n: usize| 100.0 * n as f64 / total.max(1) as f64;
    let mut s = String::new();
    let sp = &r.spec;
    let _ = writeln!(
        s,
        "Section II.A reference gripper (straight phalanges, d = 0, Fa r1 = 1000 N·mm, Robj = 20 mm, L2 = 160 - L1)"
    );
    let _ = writeln!(
        s,
        "sweep: {} x {} x {} = {total} designs ({}, {}, {})",
        sp.l0.n, sp.l1.n, sp.ratio.n, sp.l0, sp.l1, sp.ratio
    );
    let _ = writeln!(s, "{:<60}  {:>9}  {:>7}", "class", "designs", "share");
    let _ = writeln!(
        s,
        "{:<60}  {:>9}  {:>6.2}%",
        "infeasible",
        c.infeasible,
        pct(c.infeasible)
    );
    for (why, n) in Infeasible::ALL.iter().zip(c.reasons) {
        if n > 0 {
            let _ = writeln!(
                s,
                "{:<60}  {:>9}  {:>6.2}%",
                format!("  {}: {}", why.name(), why.meaning()),
                n,
                pct(n)
            );
        }
    }
    for (k, &n) in c.negative.iter().enumerate() {
        let label = match k {
            0 => "0 negative eigenvalues (stable)".to_string(),
            1 => "1 negative eigenvalue".to_string(),
            _ => format!("{k} negative eigenvalues"),
        };
        let _ = writeln!(s, "{label:<60}  {n:>9}  {:>6.2}%", pct(n));
    }
    let neutral = r.designs.iter().filter(|d| d.zero_eigenvalues > 0).count();
    if neutral > 0 {
        let _ = writeln!(
            s,
            "({neutral} feasible designs also have a zero eigenvalue: neutral, e.g. in X when L0 = Robj)"
        );
    }
    if c.feasible() == 0 {
        let _ = writeln!(s, "no feasible design in this range");
    } else if c.paper_claim_holds() {
        let _ = writeln!(
            s,
            "paper's claim holds: every one of the {} feasible designs has one or two negative eigenvalues (no stable precision grasp)",
            c.feasible()
        );
    } else {
        let _ = writeln!(
            s,
            "paper's claim FAILS: feasible designs with 0, 3 or 4 negative eigenvalues: {}, {}, {}",
            c.negative[0], c.negative[3], c.negative[4]
        );
    }
    s
}

/// A finger in a pull-out sample, as JSON.
#[derive(Debug, Clone, Serialize)]
pub struct RelaxedJson {
    /// `free` or `limit`.
    pub state: State,
    /// θ1 (rad).
    pub theta1: f64,
    /// θ2 (rad).
    pub theta2: f64,
}

impl From<&Relaxed> for RelaxedJson {
    fn from(r: &Relaxed) -> Self {
        RelaxedJson {
            state: r.mode.state(),
            theta1: r.theta1,
            theta2: r.theta2,
        }
    }
}

/// A pull-out sample, as JSON: the fingers `J` as [`RelaxedJson`] (paper form) or
/// [`GeneralRelaxedJson`] (general fingers).
#[derive(Debug, Clone, Serialize)]
pub struct PulloutSampleJson<J = RelaxedJson> {
    /// Y (mm).
    pub y: f64,
    /// X (mm).
    pub x: f64,
    /// Fobj,y = ∂V/∂Y (N).
    pub force_y: f64,
    /// Relaxed stiffness in X at fixed Y (N/mm).
    pub stiffness_x: f64,
    /// Slope of the pull-out force (N/mm).
    pub stiffness_y: f64,
    /// The left finger.
    pub left: J,
    /// The right finger.
    pub right: J,
}

impl<R: FingerSample> From<&PulloutSample<R>> for PulloutSampleJson<R::Json> {
    fn from(s: &PulloutSample<R>) -> Self {
        PulloutSampleJson {
            y: s.y,
            x: s.x,
            force_y: s.force_y,
            stiffness_x: s.stiffness_x,
            stiffness_y: s.stiffness_y,
            left: s.left.json(),
            right: s.right.json(),
        }
    }
}

/// What the pull-out reports print of one relaxed finger of either kind of gripper.
pub trait FingerSample {
    /// Its JSON object.
    type Json: Serialize;
    /// `free` / `limit` (paper form); `profile`, `corner`, `power` (general fingers).
    fn state_name(&self) -> &'static str;
    /// θ1..θM (rad), the finger's own frame.
    fn angles(&self) -> Vec<f64>;
    /// The JSON object.
    fn json(&self) -> Self::Json;
}

impl FingerSample for Relaxed {
    type Json = RelaxedJson;
    fn state_name(&self) -> &'static str {
        self.mode.state().name()
    }
    fn angles(&self) -> Vec<f64> {
        vec![self.theta1, self.theta2]
    }
    fn json(&self) -> RelaxedJson {
        self.into()
    }
}

/// A general finger in a gripper pull-out sample, as JSON: `{"state", "angles", "contacts":
/// [{"phalanx", "at", "force"}], "limits": [{"joint", "bound"}]}` (phalanx and joint numbers
/// from 1).
#[derive(Debug, Clone, Serialize)]
pub struct GeneralRelaxedJson {
    /// `profile` (the distal profile alone), `corner` (its end corner alone) or `power`.
    pub state: &'static str,
    /// θ1..θM (rad).
    pub angles: Vec<f64>,
    /// Its contacts.
    pub contacts: Vec<GeneralContactForceJson>,
    /// Its joints on a bound.
    pub limits: Vec<crate::general::report::LimitJson>,
}

/// One contact of a relaxed general finger.
#[derive(Debug, Clone, Serialize)]
pub struct GeneralContactForceJson {
    /// The phalanx (from 1).
    pub phalanx: usize,
    /// `profile` or `corner`.
    pub at: &'static str,
    /// The contact force (N).
    pub force: f64,
}

impl FingerSample for crate::general::pullout::Relaxed {
    type Json = GeneralRelaxedJson;
    fn state_name(&self) -> &'static str {
        crate::gripper::model::general_state_name(self)
    }
    fn angles(&self) -> Vec<f64> {
        self.angles.clone()
    }
    fn json(&self) -> GeneralRelaxedJson {
        use crate::general::pullout::Active;
        GeneralRelaxedJson {
            state: self.state_name(),
            angles: self.angles.clone(),
            contacts: self
                .active
                .iter()
                .filter_map(|(a, l)| match a {
                    Active::Contact(c) => Some(GeneralContactForceJson {
                        phalanx: c.phalanx_number(),
                        at: c.at(),
                        force: *l,
                    }),
                    Active::Bound(..) => None,
                })
                .collect(),
            limits: self
                .active
                .iter()
                .filter_map(|(a, _)| match a {
                    Active::Bound(j, b) => Some(crate::general::report::LimitJson {
                        joint: j + 1,
                        bound: b.name(),
                    }),
                    Active::Contact(_) => None,
                })
                .collect(),
        }
    }
}

fn side_json<S: Serializer>(side: &Option<Side>, s: S) -> Result<S::Ok, S::Error> {
    match side {
        Some(side) => s.serialize_str(side.name()),
        None => s.serialize_str("either"),
    }
}

/// Where the object is lost, as JSON.
#[derive(Debug, Clone, Serialize)]
pub struct LossJson {
    /// The Y at which it is lost (mm).
    pub y: f64,
    /// X where it was last held (mm).
    pub x: f64,
    /// `left`, `right`, or `either` (from a symmetric ridge, or released along y).
    #[serde(serialize_with = "side_json")]
    pub side: Option<Side>,
    /// `sideways` or `released`.
    pub reason: LossReason,
}

impl From<&Loss> for LossJson {
    fn from(l: &Loss) -> Self {
        LossJson {
            y: l.y,
            x: l.x,
            side: l.side,
            reason: l.reason,
        }
    }
}

/// The `gripper pullout` command's JSON object (`D` both fingers' designs, `J` a finger).
#[derive(Debug, Clone, Serialize)]
pub struct PulloutJson<D = GripperDesignJson, J = RelaxedJson> {
    /// Both fingers' parameters.
    pub design: D,
    /// The samples at which the object is held.
    pub samples: Vec<PulloutSampleJson<J>>,
    /// Where it is lost, or `null`.
    pub lost: Option<LossJson>,
}

impl PulloutJson {
    /// Build the report.
    pub fn new(g: &Gripper, p: &Pullout) -> Self {
        PulloutJson::with_design(g.into(), p)
    }
}

impl<D, J> PulloutJson<D, J> {
    /// The report of a pull-out of either kind of gripper with the designs' JSON `design`.
    pub fn with_design<R: FingerSample<Json = J>>(design: D, p: &Pullout<R>) -> Self {
        PulloutJson {
            design,
            samples: p.samples.iter().map(Into::into).collect(),
            lost: p.lost.as_ref().map(Into::into),
        }
    }
}

/// The pull-out samples as CSV: `y,x,force_y,stiffness_x,stiffness_y,left_state,left_theta1,
/// .., left_thetaM,right_state,right_theta1, .., right_thetaM` (mm, N, N/mm, rad; M = 2 for
/// the paper form).
pub fn pullout_csv<R: FingerSample>(p: &Pullout<R>) -> String {
    let count =
        |f: fn(&PulloutSample<R>) -> &R| p.samples.first().map_or(2, |s| f(s).angles().len());
    let (ml, mr) = (count(|s| &s.left), count(|s| &s.right));
    let mut s = String::from("y,x,force_y,stiffness_x,stiffness_y");
    for (side, m) in [("left", ml), ("right", mr)] {
        let _ = write!(s, ",{side}_state");
        for i in 1..=m {
            let _ = write!(s, ",{side}_theta{i}");
        }
    }
    s.push('\n');
    for r in &p.samples {
        let _ = write!(
            s,
            "{},{},{},{},{}",
            r.y, r.x, r.force_y, r.stiffness_x, r.stiffness_y
        );
        for f in [&r.left, &r.right] {
            let _ = write!(s, ",{}", f.state_name());
            for t in f.angles() {
                let _ = write!(s, ",{t}");
            }
        }
        s.push('\n');
    }
    s
}

/// A loss as one sentence.
pub fn loss_sentence(l: &Loss) -> String {
    match (l.reason, l.side) {
        (LossReason::Sideways, Some(side)) => format!(
            "lost sideways to the {side} at Y = {:.2} mm (last held at X = {:.2} mm)",
            l.y, l.x
        ),
        (LossReason::Sideways, None) => format!(
            "lost sideways (either side, by symmetry) at Y = {:.2} mm (last held at X = {:.2} mm)",
            l.y, l.x
        ),
        (LossReason::Released, _) => format!(
            "released at Y = {:.2} mm: a finger can no longer hold it (last held at X = {:.2} mm)",
            l.y, l.x
        ),
    }
}

/// The pull-out curve as a table.
pub fn pullout_table(g: &Gripper, p: &Pullout) -> String {
    pullout_table_with(design_lines(g), p)
}

/// The pull-out curve of either kind of gripper as a table, after the design's lines `head`.
pub fn pullout_table_with<R: FingerSample>(head: String, p: &Pullout<R>) -> String {
    let mut s = head;
    if p.samples.is_empty() {
        let _ = writeln!(
            s,
            "the object is never held between Y = {} and {} mm",
            p.spec.from, p.spec.to
        );
    } else {
        let head = |side: &str, r: &R| {
            let names: Vec<String> = (1..=r.angles().len()).map(|i| format!("θ{i}")).collect();
            format!("{side}: state {}", names.join(" "))
        };
        let _ = writeln!(
            s,
            "{:>8}  {:>8}  {:>9}  {:>10}  {:>10}  {:<20}  {:<20}",
            "Y [mm]",
            "X [mm]",
            "Fy [N]",
            "kx [N/mm]",
            "ky [N/mm]",
            head("left", &p.samples[0].left),
            head("right", &p.samples[0].right)
        );
        let finger = |r: &R| {
            let mut t = format!("{:<5}", r.state_name());
            for a in r.angles() {
                let _ = write!(t, " {a:>6.3}");
            }
            t
        };
        for r in &p.samples {
            let _ = writeln!(
                s,
                "{:>8.2}  {:>8}  {:>9.4}  {:>10.4}  {:>10.4}  {:<20}  {:<20}",
                r.y,
                fixed(r.x, 3),
                r.force_y,
                r.stiffness_x,
                r.stiffness_y,
                finger(&r.left),
                finger(&r.right)
            );
        }
    }
    match &p.lost {
        Some(l) => {
            let _ = writeln!(s, "{}", loss_sentence(l));
        }
        None => {
            let _ = writeln!(s, "not lost within the range");
        }
    }
    s
}

// ---- `gripper quality` -------------------------------------------------------------------------

/// The holding force in one direction, as JSON.
#[derive(Debug, Clone, Serialize)]
pub struct DirectionJson {
    /// The direction α of the disturbance (degrees from +x, counter-clockwise).
    pub alpha_deg: f64,
    /// The largest disturbance P (N) the grasp withstands in that direction.
    pub force: f64,
    /// Why the branch ends: `fold`, `lost_contact`, `over_tip`, `state_switch`,
    /// `out_of_reach` or `force_cap`.
    pub reason: &'static str,
    /// The finger that ends it (`left`, `right`), or null.
    pub finger: Option<Side>,
    /// The object's position at the end (mm).
    pub x: f64,
    /// The object's position at the end (mm).
    pub y: f64,
    /// The object's displacement from the grasp at the end (mm).
    pub displacement: [f64; 2],
    /// Each finger's state at the end.
    pub states: StatesJson,
}

/// Both fingers' states.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct StatesJson {
    /// The left finger: `free` or `limit` (paper form); `profile`, `corner` or `power`
    /// (general fingers).
    pub left: &'static str,
    /// The right finger.
    pub right: &'static str,
}

impl From<&DirectionHolding> for DirectionJson {
    fn from(d: &DirectionHolding) -> Self {
        DirectionJson {
            alpha_deg: d.angle.to_degrees(),
            force: d.force,
            reason: d.reason.name(),
            finger: d.finger,
            x: d.x,
            y: d.y,
            displacement: d.displacement,
            states: StatesJson {
                left: d.states[0],
                right: d.states[1],
            },
        }
    }
}

/// One stable grasp's quality, as JSON.
#[derive(Debug, Clone, Serialize)]
pub struct GraspQualityJson {
    /// Its number among `gripper equilibria`'s equilibria (1-based).
    pub equilibrium: usize,
    /// The object's position (mm).
    pub x: f64,
    /// The object's position (mm).
    pub y: f64,
    /// Both fingers' states at the grasp.
    pub states: StatesJson,
    /// The 2×2 stiffness with the fingers relaxed (N/mm).
    pub stiffness: Stiffness,
    /// The holding force direction by direction.
    pub holding: Vec<DirectionJson>,
    /// The weakest direction.
    pub weakest: Option<DirectionJson>,
}

/// `gripper quality --json` (`D` both fingers' designs).
#[derive(Debug, Clone, Serialize)]
pub struct GripperQualityJson<D = GripperDesignJson> {
    /// Both fingers' designs.
    pub design: D,
    /// The number of directions.
    pub directions: usize,
    /// One entry per stable valid grasp.
    pub grasps: Vec<GraspQualityJson>,
}

/// One grasp's quality as the reports print it, for either kind of gripper.
#[derive(Debug, Clone, Copy)]
pub struct QualityRow<'a> {
    /// Its index among the gripper's equilibria (0-based).
    pub index: usize,
    /// The object's position X (mm).
    pub x: f64,
    /// The object's position Y (mm).
    pub y: f64,
    /// Both fingers' states at the grasp.
    pub states: [&'static str; 2],
    /// Its 2×2 stiffness.
    pub stiffness: &'a Stiffness,
    /// Its holding force direction by direction.
    pub holding: &'a PolarHolding,
}

impl<'a> From<&'a GraspQuality> for QualityRow<'a> {
    fn from(q: &'a GraspQuality) -> Self {
        QualityRow {
            index: q.index,
            x: q.equilibrium.x,
            y: q.equilibrium.y,
            states: [
                q.equilibrium.left.state.name(),
                q.equilibrium.right.state.name(),
            ],
            stiffness: &q.stiffness,
            holding: &q.holding,
        }
    }
}

impl<'a> QualityRow<'a> {
    /// The row of a grasp of either kind of gripper, through the relaxed force.
    pub fn of<G: GripperModel>(g: &G, q: &'a RelaxedGraspQuality<G::Finger>) -> Self {
        let h = &q.grasp.held;
        QualityRow {
            index: q.grasp.index,
            x: h.x,
            y: h.y,
            states: [
                g.state_name(Side::Left, &h.fingers[0]),
                g.state_name(Side::Right, &h.fingers[1]),
            ],
            stiffness: &q.stiffness,
            holding: &q.holding,
        }
    }
}

impl GripperQualityJson {
    /// The JSON of `grasps` of `g` at `directions` directions.
    pub fn new(g: &Gripper, directions: usize, grasps: &[GraspQuality]) -> Self {
        let rows: Vec<QualityRow> = grasps.iter().map(Into::into).collect();
        GripperQualityJson::with_design(g.into(), directions, &rows)
    }
}

impl<D> GripperQualityJson<D> {
    /// The JSON of the grasps `rows` with the designs' JSON `design`.
    pub fn with_design(design: D, directions: usize, rows: &[QualityRow]) -> Self {
        GripperQualityJson {
            design,
            directions,
            grasps: rows
                .iter()
                .map(|q| GraspQualityJson {
                    equilibrium: q.index + 1,
                    x: q.x,
                    y: q.y,
                    states: StatesJson {
                        left: q.states[0],
                        right: q.states[1],
                    },
                    stiffness: *q.stiffness,
                    holding: q.holding.directions.iter().map(Into::into).collect(),
                    weakest: q.holding.weakest().map(Into::into),
                })
                .collect(),
        }
    }
}

/// `v`, or 0 where it would print as -0 with `decimals` decimals.
fn unsigned_zero(v: f64, decimals: i32) -> f64 {
    if v.abs() < 0.5 * 10f64.powi(-decimals) {
        0.0
    } else {
        v
    }
}

/// `gripper quality`: every stable grasp's stiffness and polar holding force.
#[derive(Debug, Clone, Copy)]
pub struct GripperQualityReport<'a> {
    /// The gripper.
    pub gripper: &'a Gripper,
    /// The number of directions.
    pub directions: usize,
    /// The grasps.
    pub grasps: &'a [GraspQuality],
}

impl crate::output::write::Report for GripperQualityReport<'_> {
    fn write_table(&self, w: &mut dyn std::io::Write) -> std::io::Result<()> {
        let rows: Vec<QualityRow> = self.grasps.iter().map(Into::into).collect();
        quality_table(&rows, w)
    }

    fn write_json(&self, w: &mut dyn std::io::Write) -> std::io::Result<()> {
        crate::output::write::json_pretty(
            w,
            &GripperQualityJson::new(self.gripper, self.directions, self.grasps),
        )
    }

    fn write_csv(&self, w: &mut dyn std::io::Write) -> std::io::Result<()> {
        let rows: Vec<QualityRow> = self.grasps.iter().map(Into::into).collect();
        quality_csv(&rows, w)
    }
}

/// `gripper quality` for two general fingers: the same shapes as [`GripperQualityReport`], the
/// designs as `{"left": {design}, "right": {design}}` in the general form and the states
/// `profile`, `corner` or `power`.
pub struct GeneralGripperQualityReport<'a> {
    /// The gripper.
    pub gripper: &'a GeneralGripper,
    /// The number of directions.
    pub directions: usize,
    /// The grasps.
    pub grasps: &'a [RelaxedGraspQuality<crate::general::pullout::Relaxed>],
}

impl GeneralGripperQualityReport<'_> {
    fn rows(&self) -> Vec<QualityRow<'_>> {
        self.grasps
            .iter()
            .map(|q| QualityRow::of(self.gripper, q))
            .collect()
    }
}

impl crate::output::write::Report for GeneralGripperQualityReport<'_> {
    fn write_table(&self, w: &mut dyn std::io::Write) -> std::io::Result<()> {
        quality_table(&self.rows(), w)
    }

    fn write_json(&self, w: &mut dyn std::io::Write) -> std::io::Result<()> {
        crate::output::write::json_pretty(
            w,
            &GripperQualityJson::with_design(
                general_designs_json(self.gripper),
                self.directions,
                &self.rows(),
            ),
        )
    }

    fn write_csv(&self, w: &mut dyn std::io::Write) -> std::io::Result<()> {
        quality_csv(&self.rows(), w)
    }
}

/// Both general fingers' designs: `{"left": {design}, "right": {design}}`.
pub fn general_designs_json(g: &GeneralGripper) -> serde_json::Value {
    serde_json::json!({
        "left": g.finger(Side::Left).to_json(),
        "right": g.finger(Side::Right).to_json(),
    })
}

/// The quality table of the grasps `rows`.
fn quality_table(rows: &[QualityRow], w: &mut dyn std::io::Write) -> std::io::Result<()> {
    let mut s = String::new();
    if rows.is_empty() {
        let _ = writeln!(s, "no stable precision grasp");
    }
    for q in rows {
        let k = q.stiffness;
        let _ = writeln!(
            s,
            "grasp (equilibrium {}) at X = {:.3}, Y = {:.3} mm, left {}, right {}",
            q.index + 1,
            unsigned_zero(q.x, 3),
            q.y,
            q.states[0],
            q.states[1]
        );
        let _ = writeln!(
            s,
            "  stiffness K [N/mm] = [[{:.6}, {:.6}], [{:.6}, {:.6}]]",
            k.matrix[0][0], k.matrix[0][1], k.matrix[1][0], k.matrix[1][1]
        );
        for i in 0..2 {
            let d = k.directions[i];
            let _ = writeln!(
                s,
                "  principal stiffness {:.6} N/mm along {:.1}°",
                k.eigenvalues[i],
                d[1].atan2(d[0]).to_degrees()
            );
        }
        let _ = writeln!(
            s,
            "  {:>8}  {:>10}  {:<13} {:<6} {:>9} {:>9}",
            "alpha[°]", "P [N]", "ends by", "finger", "X [mm]", "Y [mm]"
        );
        for d in &q.holding.directions {
            let _ = writeln!(
                s,
                "  {:>8.1}  {:>10.5}  {:<13} {:<6} {:>9.3} {:>9.3}",
                d.angle.to_degrees(),
                d.force,
                d.reason.name(),
                d.finger.map_or("-", Side::name),
                unsigned_zero(d.x, 3),
                unsigned_zero(d.y, 3)
            );
        }
        if let Some(d) = q.holding.weakest() {
            let _ = writeln!(
                s,
                "  weakest: P = {:.5} N at alpha = {:.1}° ({})",
                d.force,
                d.angle.to_degrees(),
                d.reason.name()
            );
        }
    }
    w.write_all(s.as_bytes())
}

/// The quality CSV of the grasps `rows`: one row per grasp and direction.
fn quality_csv(rows: &[QualityRow], w: &mut dyn std::io::Write) -> std::io::Result<()> {
    let mut c = crate::output::write::csv_writer(w);
    c.write_record([
        "equilibrium",
        "x",
        "y",
        "alpha_deg",
        "force",
        "reason",
        "finger",
        "end_x",
        "end_y",
    ])?;
    for q in rows {
        for d in &q.holding.directions {
            c.write_record([
                (q.index + 1).to_string(),
                q.x.to_string(),
                q.y.to_string(),
                d.angle.to_degrees().to_string(),
                d.force.to_string(),
                d.reason.name().to_string(),
                d.finger.map_or(String::new(), |s| s.name().to_string()),
                d.x.to_string(),
                d.y.to_string(),
            ])?;
        }
    }
    c.flush()
}

/// `gripper pullout` for two general fingers: the paper form's shapes, the designs as
/// `{"left": {design}, "right": {design}}` in the general form and each finger as
/// [`GeneralRelaxedJson`].
pub struct GeneralGripperPulloutReport<'a> {
    /// The gripper.
    pub gripper: &'a GeneralGripper,
    /// The curve.
    pub pullout: &'a Pullout<crate::general::pullout::Relaxed>,
}

impl crate::output::write::Report for GeneralGripperPulloutReport<'_> {
    fn write_table(&self, w: &mut dyn std::io::Write) -> std::io::Result<()> {
        let g = self.gripper;
        let mut head = String::new();
        for side in Side::BOTH {
            let f = g.finger(side);
            let _ = writeln!(
                head,
                "{side} finger: general, {} phalanges, L0 = {} mm, Robj = {} mm",
                f.m(),
                f.l0,
                f.robj
            );
        }
        w.write_all(pullout_table_with(head, self.pullout).as_bytes())
    }

    fn write_json(&self, w: &mut dyn std::io::Write) -> std::io::Result<()> {
        crate::output::write::json_pretty(
            w,
            &PulloutJson::with_design(general_designs_json(self.gripper), self.pullout),
        )
    }

    fn write_csv(&self, w: &mut dyn std::io::Write) -> std::io::Result<()> {
        w.write_all(pullout_csv(self.pullout).as_bytes())
    }
}

// ---- the gripper of two general fingers (issue 9, item 3) ----------------------------------

/// One finger at a general gripper equilibrium in JSON: `{"side", "angles", "contacts":
/// [{"phalanx", "at", "position", "force"}], "limits": [{"joint", "bound"}], "grasp"}` (the
/// single-finger general shape of issue 9, item 5; `grasp` is `none` without a contact).
#[derive(Debug, Clone, Serialize)]
pub struct GeneralFingerJson {
    /// `left` or `right`.
    pub side: &'static str,
    /// θ1..θM (rad), in the finger's own frame.
    pub angles: Vec<f64>,
    /// Its contacts (phalanx numbers from 1).
    pub contacts: Vec<crate::general::report::ContactJson>,
    /// Its joints on a bound (joint numbers from 1).
    pub limits: Vec<crate::general::report::LimitJson>,
    /// `precision`, `power` or `none`.
    pub grasp: &'static str,
}

/// One general gripper equilibrium in JSON: `{"x", "y", "fingers", "stable", "eigenvalues",
/// "valid", "violations"}` and the object's `palm` force (N or null), `object_stiffness`
/// (2×2, N/mm, or null) and `object_eigenvalues` (N/mm, ascending, or null).
#[derive(Debug, Clone, Serialize)]
pub struct GeneralGripperEquilibriumJson {
    /// X (mm).
    pub x: f64,
    /// Y (mm).
    pub y: f64,
    /// Left, then right.
    pub fingers: Vec<GeneralFingerJson>,
    /// Positive definite reduced Hessian.
    pub stable: bool,
    /// The reduced Hessian's eigenvalues, ascending.
    pub eigenvalues: Vec<f64>,
    /// No violation.
    pub valid: bool,
    /// Why not valid.
    pub violations: Vec<String>,
    /// The palm's force (N) when it touches.
    pub palm: Option<f64>,
    /// The object's stiffness in (X, Y) with the fingers relaxed (N/mm).
    pub object_stiffness: Option<[[f64; 2]; 2]>,
    /// Its eigenvalues (N/mm), ascending.
    pub object_eigenvalues: Option<[f64; 2]>,
}

impl From<&crate::gripper::general::GeneralGripperEquilibrium> for GeneralGripperEquilibriumJson {
    fn from(e: &crate::gripper::general::GeneralGripperEquilibrium) -> Self {
        use crate::general::equilibria::Grasp;
        use crate::general::report::{ContactJson, LimitJson};
        let fingers = e
            .fingers
            .iter()
            .map(|f| GeneralFingerJson {
                side: f.side.name(),
                angles: f.angles.clone(),
                contacts: f
                    .contacts
                    .iter()
                    .map(|c| ContactJson {
                        phalanx: c.candidate.phalanx_number(),
                        at: c.candidate.at(),
                        position: c.position,
                        force: c.force,
                    })
                    .collect(),
                limits: f
                    .limits
                    .iter()
                    .map(|l| LimitJson {
                        joint: l.joint + 1,
                        bound: l.bound.name(),
                    })
                    .collect(),
                grasp: match f.grasp {
                    Some(Grasp::Precision) => "precision",
                    Some(Grasp::Power) => "power",
                    None => "none",
                },
            })
            .collect();
        GeneralGripperEquilibriumJson {
            x: e.x,
            y: e.y,
            fingers,
            stable: e.stable(),
            eigenvalues: e.hessian.eigenvalues.clone(),
            valid: e.valid(),
            violations: e.violations.clone(),
            palm: e.palm,
            object_stiffness: e.object_stiffness,
            object_eigenvalues: e.object_eigenvalues(),
        }
    }
}

/// `gripper equilibria` for two general fingers: `{"left": {design}, "right": {design},
/// "equilibria": [...]}` (JSON), one row per equilibrium (table, CSV).
pub struct GeneralGripperReport<'a> {
    /// The gripper.
    pub gripper: &'a crate::gripper::general::GeneralGripper,
    /// Its equilibria, by increasing Y then X.
    pub equilibria: &'a [crate::gripper::general::GeneralGripperEquilibrium],
}

impl GeneralGripperReport<'_> {
    fn rows(&self) -> Vec<GeneralGripperEquilibriumJson> {
        self.equilibria
            .iter()
            .map(GeneralGripperEquilibriumJson::from)
            .collect()
    }
}

fn finger_contacts_text(f: &GeneralFingerJson) -> String {
    let c: Vec<String> = f
        .contacts
        .iter()
        .map(|c| format!("{} {}", c.at, c.phalanx))
        .collect();
    if c.is_empty() {
        "-".to_string()
    } else {
        c.join("+")
    }
}

impl crate::output::write::Report for GeneralGripperReport<'_> {
    fn write_table(&self, w: &mut dyn std::io::Write) -> std::io::Result<()> {
        writeln!(
            w,
            "Every equilibrium of the gripper of two general fingers (object free in X and Y)"
        )?;
        writeln!(
            w,
            "{:>3} {:>10} {:>10} {:>18} {:>18} {:>9} {:>8} {:>6}  violations",
            "#", "X (mm)", "Y (mm)", "left contacts", "right contacts", "F (N)", "stable", "valid"
        )?;
        for (k, e) in self.rows().iter().enumerate() {
            let force = e.fingers[0]
                .contacts
                .first()
                .or(e.fingers[1].contacts.first())
                .map_or(f64::NAN, |c| c.force);
            writeln!(
                w,
                "{:>3} {:>10.3} {:>10.3} {:>18} {:>18} {:>9.4} {:>8} {:>6}  {}",
                k + 1,
                e.x,
                e.y,
                finger_contacts_text(&e.fingers[0]),
                finger_contacts_text(&e.fingers[1]),
                force,
                e.stable,
                e.valid,
                e.violations.join(",")
            )?;
        }
        Ok(())
    }

    fn write_json(&self, w: &mut dyn std::io::Write) -> std::io::Result<()> {
        let value = serde_json::json!({
            "left": self.gripper.finger(Side::Left).to_json(),
            "right": self.gripper.finger(Side::Right).to_json(),
            "equilibria": self.rows(),
        });
        crate::output::write::json_compact(w, &value)
    }

    fn write_csv(&self, w: &mut dyn std::io::Write) -> std::io::Result<()> {
        let mut c = crate::output::write::csv_writer(w);
        c.write_record([
            "x",
            "y",
            "left_angles",
            "left_contacts",
            "right_angles",
            "right_contacts",
            "stable",
            "valid",
            "violations",
        ])?;
        let angles = |a: &[f64]| {
            a.iter()
                .map(|t| t.to_string())
                .collect::<Vec<_>>()
                .join(";")
        };
        for e in self.rows() {
            c.write_record([
                e.x.to_string(),
                e.y.to_string(),
                angles(&e.fingers[0].angles),
                finger_contacts_text(&e.fingers[0]),
                angles(&e.fingers[1].angles),
                finger_contacts_text(&e.fingers[1]),
                e.stable.to_string(),
                e.valid.to_string(),
                e.violations.join(";"),
            ])?;
        }
        c.flush()
    }
}
