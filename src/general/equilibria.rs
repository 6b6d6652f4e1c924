//! Every equilibrium of two identical mirrored general fingers holding the object on the line of
//! symmetry, O = (0, Y) (GENERAL.md, "Equilibria and stability").
//!
//! The coordinates are z = (θ1, ..., θM, Y). An *active set* names the contacts that touch (each
//! profile, each end corner, the palm) and the joints that rest on a bound. The equilibria of an
//! active set are the critical points of V on the manifold where its constraints hold (the KKT
//! conditions); they are found by reducing that manifold to an explicit parametrization:
//!
//! - Each constraint is solved in closed form for one joint angle: the highest free joint at or
//!   below the contact's phalanx turns a rigid piece of the chain, so the condition reads
//!   A cos φ + B sin φ = k (two branches).
//! - A single contact: the object's balance along y makes the contact normal horizontal. For an
//!   arc this fixes the arc's centre at x = R - Robj and Y = its height (the paper's equilibrium
//!   curve, MODEL.md); for a corner, the corner at x = -Robj and Y = its height; for a straight
//!   profile, the phalanx vertical at x = -Robj - d, and Y follows from the torque balance. On that
//!   set the equilibria are the critical points of V over the remaining joint angles (the
//!   envelope theorem: ∂V/∂Y vanishes there).
//! - Several contacts: each eliminates a joint; the remaining joint angles and Y (unless the palm
//!   fixes Y = Robj) parametrize the manifold, and equilibria are critical points of V on it.
//!   A contact on the same rigid piece as the contact below it (every joint between on a bound)
//!   has no joint to eliminate: its gap is left as one equation on the others' manifold, and the
//!   equilibria are its roots there (one parameter) or the critical points of V along it (two;
//!   see `constrained_points`).
//!
//! The domain (docs/general-model.md, "Joint domain"): θ1 in (0, π), the relative angles in
//! (-π, π], Y in (Robj, Ytop). An eliminated joint's angle is wrapped into (-π, π], so the
//! reduced energy jumps where it crosses the seam ±π; the seam cuts the 1-D search's runs like a
//! boundary of the domain (`Search::full_runs`). A phalanx folded onto its neighbour is
//! reported and judged by the violations below only: the phalanges are their profiles, with no
//! body to test one against another.
//!
//! Free joints above every contact enter no constraint, and V is separable: each sits at a root of
//! its own torque, found alone (complete 1-D search) and then held. With one parameter left, the
//! critical points are every root of V' found by the complete 1-D search of
//! [`crate::numerics::roots`]. With two, the search is nested: on a grid of the first parameter,
//! every root of ∂V/∂v in the second (complete in 1-D); the curves these roots trace are followed,
//! a grid cell is halved wherever the root count or the sign of ∂V/∂v at the ends of v's range
//! changes, and a sign change of ∂V/∂u along a curve seeds a 2-D Newton step (where it fails, the
//! curve is bisected between the two lines and a damped Newton step starts there: see
//! `follow_curve`). With three or more
//! (M >= 4 with few bounds active), the same one level up: on a grid of the first parameter, every
//! critical point with it held (the search over the rest), the points of adjacent lines paired by
//! nearest neighbours, a sign change of ∂V/∂u along a pair seeding an n-D Newton step. These
//! searches are not proven complete; dense-scan tests check them on random three-phalanx
//! (2-D) and four-phalanx (3-D) fingers.
//!
//! The cost is in evaluating the reduced energy (and the margins) along the 1-D lines: each
//! evaluation runs the closed-form eliminations with dual numbers. The runs where the manifold is
//! defined along a line are shared by the branch combinations that agree on the branches they
//! depend on, and a margin stops the configuration as soon as it is known. The 1-D searches
//! sample with one dual order less than their refinement needs ([`all_roots_split`]): the
//! sign scans and the roots' Newton steps use g and g' only, g'' is computed only where a
//! critical point of g is refined; the samples and so the completeness argument are unchanged.
//! A margin that is one constant on its manifold (a contact at an end corner that is the next
//! joint itself, see `constant_margins`) is decided by its sign at one point.
//!
//! Every candidate is polished on the full KKT system in (θ, Y, λ) unless it already satisfies it
//! to rounding (`polish`), then checked on it: multipliers from ∇V = Jᵀλ, contact
//! forces > 0, limit multipliers of the right sign, no penetration of any other profile, corner or
//! the palm, and stability from the Hessian of the Lagrangian reduced to the tangent space of the
//! active constraints.

use std::cell::RefCell;
use std::collections::HashMap;
use std::f64::consts::{FRAC_PI_2, PI};
use std::rc::Rc;

use nalgebra::{DMatrix, DVector, SMatrix, SVector};
use num_dual::{
    Dual2_64, Dual2DVec64, Dual2SVec64, DualNum, first_derivative, hessian, second_derivative,
    third_derivative,
};

use crate::finger::geometry::wrap;
use crate::finger::stability::{Hessian, Stability};
use crate::general::design::{Actuation, GeneralDesign, Profile};
use crate::general::model::{
    Candidate, P2, assembly_margin, atan2, chain, corner_point, energy, gap, joint_domain,
    joint_energy, profile_distance_at, profile_position_at, rot, table_torque,
};
use crate::numerics::roots::{all_roots, all_roots_split};

/// Which bound of a joint is active.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum BoundKind {
    /// θi = θi,min.
    Min,
    /// θi = θi,max.
    Max,
}

impl BoundKind {
    /// The JSON name.
    pub fn name(self) -> &'static str {
        match self {
            BoundKind::Min => "min",
            BoundKind::Max => "max",
        }
    }
}

/// An active contact of an equilibrium.
#[derive(Debug, Clone, PartialEq)]
pub struct Contact {
    /// Which candidate touches the object.
    pub candidate: Candidate,
    /// Where, in mm along the phalanx from its joint (R sin Ψ on an arc); for the palm, the
    /// distance from the proximal joint along the palm (L0).
    pub position: f64,
    /// The contact force (N), positive when it pushes.
    pub force: f64,
}

/// A joint resting on a bound.
#[derive(Debug, Clone, PartialEq)]
pub struct Limit {
    /// The joint (0-based).
    pub joint: usize,
    /// Which bound.
    pub bound: BoundKind,
    /// The bound's reaction (N·mm), positive when the joint presses against it.
    pub multiplier: f64,
}

/// Precision (the distal phalanx the only contact) or power grasp.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Grasp {
    /// Only the distal phalanx (its profile or its corner) touches.
    Precision,
    /// Any other contact set.
    Power,
}

/// One equilibrium of the general finger.
#[derive(Debug, Clone, PartialEq)]
pub struct GeneralEquilibrium {
    /// The object's height Y (mm).
    pub y: f64,
    /// θ1..θM (rad).
    pub angles: Vec<f64>,
    /// The active contacts.
    pub contacts: Vec<Contact>,
    /// The active joint bounds.
    pub limits: Vec<Limit>,
    /// Precision or power.
    pub grasp: Grasp,
    /// The Hessian of the Lagrangian on the tangent space of the active constraints (in an
    /// orthonormal basis of it) and what it says.
    pub hessian: Hessian,
    /// Why this is not a valid grasp (empty when it is one): `beyond_tip`, `tensile_contact`,
    /// `leaves_limit`, `exceeds_limit`, `penetrates_palm`, `penetrates_profile_N`,
    /// `penetrates_corner_N`, `finger_below_palm` (a joint or an end corner below y = 0).
    pub violations: Vec<String>,
}

impl GeneralEquilibrium {
    /// No violation.
    pub fn valid(&self) -> bool {
        self.violations.is_empty()
    }
    /// Positive definite reduced Hessian.
    pub fn stable(&self) -> bool {
        self.hessian.stability == Stability::Stable
    }
}

/// An active set: touching candidates and joints on a bound.
#[derive(Debug, Clone, PartialEq)]
pub struct ActiveSet {
    /// Contacts, by phalanx (palm first).
    pub contacts: Vec<Candidate>,
    /// (joint, bound), by joint.
    pub limits: Vec<(usize, BoundKind)>,
}

/// How an active set's manifold is parametrized.
#[derive(Debug, Clone)]
enum Kind {
    /// One arc or corner contact on phalanx `i`, the horizontal normal solved for joint `j`.
    Fold { contact: Candidate, j: usize },
    /// One straight profile contact on phalanx `i`, solved for joints i - 1 and i.
    FoldStraight { i: usize },
    /// Several contacts, each solved for its joint; Y a parameter unless the palm touches.
    Multi {
        elims: Vec<(Candidate, usize)>,
        palm: bool,
    },
}

#[derive(Debug, Clone)]
struct Plan {
    kind: Kind,
    /// Joint values fixed by bounds.
    fixed: Vec<Option<f64>>,
    /// Joint parameters, then Y if `y_param`.
    joints: Vec<usize>,
    y_param: bool,
    /// Free joints above every contact: V is separable and no constraint involves them, so each
    /// sits at a root of its own torque, found alone.
    decoupled: Vec<usize>,
    /// Number of eliminations (2^n branch combinations).
    elims: usize,
    /// The joints solved for by the eliminations: each is a wrapped angle, (-π, π], so the
    /// reduced energy jumps where one crosses ±π (see [`Search::full_runs`]).
    eliminated: Vec<usize>,
    /// A contact no joint is solved for (it shares a rigid piece of the chain with the contact
    /// below it: every joint between them on a bound): its gap is an equation left on the
    /// manifold of the other constraints.
    extra: Option<Candidate>,
    /// Each elimination's rigid piece of the chain, in order (none for a straight fold).
    rigid: Vec<Rigid>,
    /// Whether elimination k's margin is one constant on the manifold of the conditions before
    /// it (see [`constant_margins`]).
    constant: Vec<bool>,
}

impl Plan {
    fn dim(&self) -> usize {
        self.joints.len() + usize::from(self.y_param)
    }
}

fn phalanx_of(c: Candidate) -> Option<usize> {
    match c {
        Candidate::Palm => None,
        Candidate::Profile(i) | Candidate::Corner(i) => Some(i),
    }
}

fn plan(f: &GeneralDesign, set: &ActiveSet) -> Option<Plan> {
    let m = f.m();
    let mut fixed = vec![None; m];
    for &(j, b) in &set.limits {
        let p = &f.phalanges[j];
        fixed[j] = match b {
            BoundKind::Min => p.min,
            BoundKind::Max => p.max,
        };
    }
    let free = |j: usize| fixed[j].is_none();
    let finger: Vec<Candidate> = set
        .contacts
        .iter()
        .copied()
        .filter(|c| *c != Candidate::Palm)
        .collect();
    let palm = finger.len() < set.contacts.len();
    if finger.is_empty() {
        return None;
    }
    let mut extra = None;
    let (kind, eliminated, y_param) = if !palm && finger.len() == 1 {
        let c = finger[0];
        let i = phalanx_of(c)?;
        match (c, f.phalanges[i].profile) {
            (Candidate::Profile(_), Profile::Straight) => {
                if i == 0 || !free(i) || !free(i - 1) {
                    return None;
                }
                (Kind::FoldStraight { i }, vec![i - 1, i], false)
            }
            _ => {
                let j = (0..=i).rev().find(|&j| free(j))?;
                (Kind::Fold { contact: c, j }, vec![j], false)
            }
        }
    } else {
        let mut elims = Vec::new();
        let mut low = 0;
        for &c in &finger {
            let i = phalanx_of(c)?;
            // Every joint from the contact below up to this phalanx on a bound: the two contacts
            // lie on one rigid piece, and no joint is left to solve this one for. Its gap is
            // then an extra equation on the manifold of the others (see `constrained_points`).
            match (low..=i).rev().find(|&j| free(j)) {
                Some(j) => elims.push((c, j)),
                None if extra.is_none() => extra = Some(c),
                None => return None,
            }
            low = i + 1;
        }
        let eliminated: Vec<usize> = elims.iter().map(|e| e.1).collect();
        (Kind::Multi { elims, palm }, eliminated, !palm)
    };
    let top = finger.iter().filter_map(|&c| phalanx_of(c)).max()?;
    let joints: Vec<usize> = (0..m)
        .filter(|&j| free(j) && !eliminated.contains(&j) && j <= top)
        .collect();
    let decoupled: Vec<usize> = (top + 1..m).filter(|&j| free(j)).collect();
    let elims = match &kind {
        Kind::Fold { .. } | Kind::FoldStraight { .. } => 1,
        Kind::Multi { elims, .. } => elims.len(),
    };
    let rigid = match &kind {
        Kind::Fold { contact, j } => vec![Rigid::new(f, &fixed, *j, *contact)],
        Kind::FoldStraight { .. } => vec![],
        Kind::Multi { elims, .. } => elims
            .iter()
            .map(|&(c, j)| Rigid::new(f, &fixed, j, c))
            .collect(),
    };
    let constant = constant_margins(f, &kind);
    Some(Plan {
        constant,
        kind,
        fixed,
        joints,
        y_param,
        decoupled,
        elims,
        eliminated,
        extra,
        rigid,
    })
}

/// Which eliminations of a multi-contact plan have a margin that is one constant wherever the
/// conditions before it hold, so that its sign at one point decides the whole run and the
/// search for its roots can be skipped (it would only refine rounding noise: in every cell of
/// the sampling grid the noise of the derivative changes sign, and each such critical point is
/// bisected down to 1e-14).
///
/// Elimination k solves |J_j + Rot(φ) p - O| = r (a corner, an arc's circle) or
/// (O - J_j)·Rot(φ) m = c (a straight profile) for φ; its margin is |p|² |J_j - O|² - k² with
/// k = (r² - |p|² - |J_j - O|²) / 2 (resp. |J_j - O|² - c²), a function of |J_j - O| alone
/// (the constants p, r, m, c are fixed by the plan). When the contact before it is the end
/// corner of phalanx j - 1 and that corner is the joint J_j itself (a straight profile of zero
/// thickness: the corner is (L, 0) in the phalanx's frame), that contact holds |J_j - O| = Robj
/// exactly, so the margin is the same number all over the manifold.
fn constant_margins(f: &GeneralDesign, kind: &Kind) -> Vec<bool> {
    let Kind::Multi { elims, .. } = kind else {
        return vec![false];
    };
    elims
        .iter()
        .enumerate()
        .map(|(k, &(_, j))| {
            k > 0
                && match elims[k - 1].0 {
                    Candidate::Corner(i) => {
                        let p = &f.phalanges[i];
                        i + 1 == j
                            && matches!(p.profile, Profile::Straight)
                            && p.thickness.abs() < f64::MIN_POSITIVE
                    }
                    _ => false,
                }
        })
        .collect()
}

/// The rigid piece of the chain an elimination turns: from the eliminated joint j to the
/// contact's phalanx i, the joints between fixed at their bounds (they are at or below the
/// highest contact, so fixing the decoupled joints above it leaves this unchanged). Computed once
/// per plan, off the hot path.
#[derive(Debug, Clone)]
struct Rigid {
    /// Ji in the frame of phalanx j (mm).
    v: [f64; 2],
    /// Phalanx i's inner normal in the frame of phalanx j.
    n: [f64; 2],
    /// The contact's point (arc centre or corner) in the frame of phalanx j (mm).
    point: [f64; 2],
}

impl Rigid {
    fn new(f: &GeneralDesign, fixed: &[Option<f64>], j: usize, c: Candidate) -> Rigid {
        let i = phalanx_of(c).unwrap_or(0);
        let (v, rho) = rigid(f, fixed, j, i);
        Rigid {
            v,
            n: rotate(rho, [0.0, -1.0]),
            point: rigid_point(f, fixed, j, c),
        }
    }
}

/// φ with A cos φ + B sin φ = k on branch `s` (±1): φ = atan2(B, A) + s acos(k / |(A, B)|).
/// The condition's margin A² + B² - k² (>= 0 where it has a solution) is pushed to `margins`
/// when they are asked for.
fn solve_rotation<D: DualNum<Primitive = f64>>(
    a: D,
    b: D,
    k: D,
    s: f64,
    margins: Option<&mut Vec<D>>,
) -> Option<D> {
    let r2 = a.clone() * a.clone() + b.clone() * b.clone();
    if let Some(m) = margins {
        m.push(r2.clone() - k.clone() * k.clone());
    }
    let ratio = k / r2.sqrt();
    if !(ratio.re().abs() <= 1.0) {
        return None;
    }
    Some(atan2(b, a) + ratio.acos() * s)
}

/// J_j and φ_{j-1} from the first j joint angles (`None` if one is not known yet): the
/// operations of [`chain`] in its order (the same values to the bit), without its vectors, on
/// the search's hot path.
fn partial<D: DualNum<Primitive = f64>>(
    f: &GeneralDesign,
    theta: &[Option<D>],
) -> Option<(P2<D>, D)> {
    let mut j = [D::from(-f.l0), D::from(0.0)];
    let mut phi = D::from(0.0);
    for (t, p) in theta.iter().zip(&f.phalanges) {
        phi += t.clone()?;
        let d = rot(&phi, [p.length, 0.0]);
        j = [j[0].clone() + d[0].clone(), j[1].clone() + d[1].clone()];
    }
    Some((j, phi))
}

/// [`partial`] taken up the chain in steps: `to(theta, j)` gives J_j and φ_{j-1} like
/// `partial(f, &theta[..j])`, by the same operations in the same order (the same values to the
/// bit), continuing from where the previous call stopped, so that the eliminations of several
/// contacts, which go up the chain, walk it once instead of once each.
struct ChainWalk<D> {
    next: usize,
    joint: P2<D>,
    phi: D,
}

impl<D: DualNum<Primitive = f64>> ChainWalk<D> {
    fn new(f: &GeneralDesign) -> Self {
        ChainWalk {
            next: 0,
            joint: [D::from(-f.l0), D::from(0.0)],
            phi: D::from(0.0),
        }
    }

    /// J_j and φ_{j-1}; `j` must not be below the previous call's (`None` then, and where an
    /// angle below j is not known yet).
    fn to(&mut self, f: &GeneralDesign, theta: &[Option<D>], j: usize) -> Option<(P2<D>, D)> {
        if j < self.next {
            return None;
        }
        while self.next < j {
            let k = self.next;
            self.phi += theta[k].clone()?;
            let d = rot(&self.phi, [f.phalanges[k].length, 0.0]);
            self.joint = [
                self.joint[0].clone() + d[0].clone(),
                self.joint[1].clone() + d[1].clone(),
            ];
            self.next += 1;
        }
        Some((self.joint.clone(), self.phi.clone()))
    }
}

/// Phalanx i's joint and direction in the frame of phalanx j (mm, rad), the joints between
/// fixed at their bounds.
fn rigid(f: &GeneralDesign, fixed: &[Option<f64>], j: usize, i: usize) -> ([f64; 2], f64) {
    let mut v = [0.0, 0.0];
    let mut rho = 0.0;
    for l in j..i {
        v[0] += f.phalanges[l].length * rho.cos();
        v[1] += f.phalanges[l].length * rho.sin();
        rho += fixed[l + 1].unwrap_or(0.0);
    }
    (v, rho)
}

fn rotate(rho: f64, p: [f64; 2]) -> [f64; 2] {
    let (s, c) = rho.sin_cos();
    [c * p[0] - s * p[1], s * p[0] + c * p[1]]
}

/// The feature's point (arc centre or corner) on phalanx i in the frame of phalanx j.
fn rigid_point(f: &GeneralDesign, fixed: &[Option<f64>], j: usize, c: Candidate) -> [f64; 2] {
    let i = phalanx_of(c).unwrap_or(0);
    let (v, rho) = rigid(f, fixed, j, i);
    let p = &f.phalanges[i];
    let local = match (c, p.profile) {
        (Candidate::Profile(_), Profile::Arc { radius }) => [0.0, -(radius + p.thickness)],
        _ => {
            let (a, b) = p.corner();
            [a, -b]
        }
    };
    let r = rotate(rho, local);
    [v[0] + r[0], v[1] + r[1]]
}

/// The joint angles (and Y, unless a straight profile's torque balance must give it) of the
/// manifold point with parameters `params`, on the branches given by the bits of `branches`.
fn configure<D: DualNum<Primitive = f64>>(
    f: &GeneralDesign,
    plan: &Plan,
    params: &[D],
    branches: u32,
) -> Option<(Vec<D>, Option<D>)> {
    configure_with_margins(f, plan, params, branches, None, usize::MAX)
}

/// [`configure`], pushing to `margins` (when given) the margin of each condition in turn (each elimination's
/// A² + B² - k², then the linkage's [`assembly_margin`]), up to the first that fails or up to
/// margin `upto` (then it returns `None`: the rest of the configuration is not needed). Each is a
/// smooth function of the parameters where the ones before it hold: the manifold exists where all
/// are >= 0 (see [`defined_runs`]). Margin k depends only on the branches of the eliminations
/// before it (bits 0..k of `branches`).
fn configure_with_margins<D: DualNum<Primitive = f64>>(
    f: &GeneralDesign,
    plan: &Plan,
    params: &[D],
    branches: u32,
    mut margins: Option<&mut Vec<D>>,
    upto: usize,
) -> Option<(Vec<D>, Option<D>)> {
    let m = f.m();
    let mut theta: Vec<Option<D>> = plan.fixed.iter().map(|x| x.map(D::from)).collect();
    for (k, &j) in plan.joints.iter().enumerate() {
        theta[j] = Some(params[k].clone());
    }
    // The eliminations go up the chain: the joints below each are known by then.
    let sign = |bit: usize| if branches >> bit & 1 == 0 { 1.0 } else { -1.0 };
    let y = match &plan.kind {
        Kind::Fold { contact, j } => {
            let (jj, phi_prev) = partial(f, &theta[..*j])?;
            let p = plan.rigid[0].point;
            let target = match (contact, f.phalanges[phalanx_of(*contact)?].profile) {
                (Candidate::Profile(_), Profile::Arc { radius }) => radius - f.robj,
                _ => -f.robj,
            };
            let k = -jj[0].clone() + target;
            let phi = solve_rotation(
                D::from(p[0]),
                D::from(-p[1]),
                k,
                sign(0),
                margins.as_deref_mut(),
            )?;
            let y = jj[1].clone() + rot(&phi, p)[1].clone();
            theta[*j] = Some(wrap(phi - phi_prev));
            Some(y)
        }
        Kind::FoldStraight { i } => {
            let j = i - 1;
            let (jj, phi_prev) = partial(f, &theta[..j])?;
            let k = -jj[0].clone() - f.robj - f.phalanges[*i].thickness;
            let l = f.phalanges[j].length;
            let phi = solve_rotation(D::from(l), D::from(0.0), k, sign(0), margins.as_deref_mut())?;
            theta[*i] = Some(wrap(-phi.clone() + FRAC_PI_2));
            theta[j] = Some(wrap(phi - phi_prev));
            None
        }
        Kind::Multi { elims, palm } => {
            let y = if *palm {
                D::from(f.robj)
            } else {
                params[plan.joints.len()].clone()
            };
            let mut walk = ChainWalk::new(f);
            for (bit, &(c, j)) in elims.iter().enumerate() {
                let (jj, phi_prev) = walk.to(f, &theta, j)?;
                let i = phalanx_of(c)?;
                let ph = &f.phalanges[i];
                let (a, b, k) = match (c, ph.profile) {
                    (Candidate::Profile(_), Profile::Straight) => {
                        // (O - Jj)·Rot(φ) m = d + Robj + v·m with m = n_i, v = J_i in frame j.
                        let (v, mm) = (plan.rigid[bit].v, plan.rigid[bit].n);
                        let ex = -jj[0].clone();
                        let ey = y.clone() - jj[1].clone();
                        let a = ex.clone() * mm[0] + ey.clone() * mm[1];
                        let b = ey * mm[0] - ex * mm[1];
                        let k = D::from(ph.thickness + f.robj + v[0] * mm[0] + v[1] * mm[1]);
                        (a, b, k)
                    }
                    _ => {
                        // |Jj + Rot(φ) p - O| = r: 2 q·Rot(φ) p = r² - |p|² - |q|², q = Jj - O.
                        let p = plan.rigid[bit].point;
                        let r2_minus_p2 = match (c, ph.profile) {
                            (Candidate::Profile(_), Profile::Arc { radius }) => {
                                let (v, n) = (plan.rigid[bit].v, plan.rigid[bit].n);
                                -(f.robj + ph.thickness) * (2.0 * radius + ph.thickness - f.robj)
                                    - (v[0] * v[0] + v[1] * v[1])
                                    - 2.0 * (radius + ph.thickness) * (v[0] * n[0] + v[1] * n[1])
                            }
                            _ => f.robj * f.robj - (p[0] * p[0] + p[1] * p[1]),
                        };
                        let qx = jj[0].clone();
                        let qy = jj[1].clone() - y.clone();
                        let q2 = qx.clone() * qx.clone() + qy.clone() * qy.clone();
                        let a = qx.clone() * p[0] + qy.clone() * p[1];
                        let b = qy * p[0] - qx * p[1];
                        let k = (-q2 + r2_minus_p2) * 0.5;
                        (a, b, k)
                    }
                };
                let phi = solve_rotation(a, b, k, sign(bit), margins.as_deref_mut())?;
                if margins.as_ref().is_some_and(|m| m.len() > upto) {
                    return None;
                }
                theta[j] = Some(wrap(phi - phi_prev));
            }
            Some(y)
        }
    };
    let theta: Vec<D> = theta.into_iter().collect::<Option<Vec<D>>>()?;
    debug_assert_eq!(theta.len(), m);
    if let Actuation::FourBar(fb) = &f.actuation {
        let margin = assembly_margin(f.phalanges[0].length, fb, &theta[1]);
        let fails = !(margin.re() >= 0.0);
        if let Some(m) = margins {
            m.push(margin);
        }
        if fails {
            return None;
        }
    }
    Some((theta, y))
}

/// How many margins [`configure_with_margins`] checks for `plan`.
fn margin_count(f: &GeneralDesign, plan: &Plan) -> usize {
    plan.elims + usize::from(matches!(f.actuation, Actuation::FourBar(_)))
}

/// Margin `k` of the manifold at the parameters `at(x)` (a line through parameter space), with
/// its first two derivatives in x; `None` where a margin before it already fails.
fn margin_along(
    f: &GeneralDesign,
    plan: &Plan,
    branches: u32,
    k: usize,
    at: impl Fn(Dual2_64) -> Vec<Dual2_64>,
    x: f64,
) -> Option<[f64; 3]> {
    let (m, d1, d2) = second_derivative(
        |x| {
            let mut margins = Vec::new();
            let _ = configure_with_margins(f, plan, &at(x), branches, Some(&mut margins), k);
            margins.get(k).cloned()
        },
        x,
    )?;
    Some([m, d1, d2])
}

/// [`margin_along`] with its first derivative only (one dual order less), for the samples of
/// the search for the margin's roots.
fn margin_along_first(
    f: &GeneralDesign,
    plan: &Plan,
    branches: u32,
    k: usize,
    at: impl Fn(num_dual::Dual64) -> Vec<num_dual::Dual64>,
    x: f64,
) -> Option<[f64; 2]> {
    let (m, d1) = first_derivative(
        |x| {
            let mut margins = Vec::new();
            let _ = configure_with_margins(f, plan, &at(x), branches, Some(&mut margins), k);
            margins.get(k).cloned()
        },
        x,
    )?;
    Some([m, d1])
}

/// Π over the eliminated joints of sin θj at the parameters `at(x)` (a line through parameter
/// space), with its first two derivatives in x. It is smooth where the manifold is defined (sin
/// does not see the wrap of θj into (-π, π]) and vanishes where an eliminated joint crosses 0 or
/// the seam ±π; [`at_seam`] tells the two apart.
fn seam_along(
    f: &GeneralDesign,
    plan: &Plan,
    branches: u32,
    at: impl Fn(Dual2_64) -> Vec<Dual2_64>,
    x: f64,
) -> Option<[f64; 3]> {
    let (v, d1, d2) = second_derivative(
        |x| {
            let (theta, _) = configure(f, plan, &at(x), branches)?;
            Some(
                plan.eliminated
                    .iter()
                    .fold(Dual2_64::from(1.0), |acc, &j| acc * theta[j].sin()),
            )
        },
        x,
    )?;
    Some([v, d1, d2])
}

/// Whether the manifold point at `params` has an eliminated joint on the seam θj = ±π: of the
/// factors of [`seam_along`], the one nearest zero belongs to a joint with cos θj < 0.
fn at_seam(f: &GeneralDesign, plan: &Plan, branches: u32, params: &[f64]) -> bool {
    let Some((theta, _)) = configure::<f64>(f, plan, params, branches) else {
        return false;
    };
    plan.eliminated
        .iter()
        .map(|&j| theta[j])
        .min_by(|a, b| a.sin().abs().total_cmp(&b.sin().abs()))
        .is_some_and(|t| t.cos() < 0.0)
}

/// V on the manifold at `params`.
fn reduced_energy<D: DualNum<Primitive = f64>>(
    f: &GeneralDesign,
    plan: &Plan,
    params: &[D],
    branches: u32,
) -> Option<D> {
    let (theta, _) = configure(f, plan, params, branches)?;
    energy(f, &theta)
}

fn param_domain(f: &GeneralDesign, plan: &Plan, k: usize) -> (f64, f64) {
    if k < plan.joints.len() {
        joint_domain(f, plan.joints[k])
    } else {
        (f.robj, y_top(f))
    }
}

/// The highest object position searched (mm): above it no profile point of the chain (each
/// profile within its length and its depth of J) can reach the object.
fn y_top(f: &GeneralDesign) -> f64 {
    let top: f64 = f
        .phalanges
        .iter()
        .map(|p| p.length + p.thickness + p.corner().1)
        .sum();
    top + 2.0 * f.robj
}

/// Sampling cells of each 1-D search; the dense-scan tests check this resolution.
const CELLS: usize = 48;
/// Sampling cells of the test for where an eliminated angle may cross the seam ±π
/// (`Search::full_runs`).
const SEAM_CELLS: usize = 12;
/// Grid lines of the outer parameter of a 2-D search.
const OUTER: usize = 64;

/// Grid lines of the outer parameter of a search over three or more parameters (each line holds
/// a complete search over the rest); the dense-scan test on four-phalanx fingers checks it.
const OUTER_ND: usize = 24;

/// The sub-intervals of [lo, hi] where every margin is >= 0, the margins taken in turn: the
/// roots of margin k (a smooth function where the margins before it hold) are found by the
/// complete 1-D search, so a hole in the manifold, however narrow, is never stepped over.
/// `margin(k, x)` gives margin k and its first two derivatives at x.
fn defined_runs(
    margin: &impl Fn(usize, f64) -> Option<[f64; 3]>,
    count: usize,
    lo: f64,
    hi: f64,
) -> Vec<(f64, f64)> {
    let mut runs = vec![(lo, hi)];
    for k in 0..count {
        runs = runs
            .into_iter()
            .flat_map(|(a, b)| positive_windows(&|x| margin(k, x), a, b))
            .collect();
    }
    runs
}

/// The pieces of [lo, hi] (on which the margins before this one hold) where `margin` is > 0:
/// cut at its roots, found by the complete 1-D search.
fn positive_windows(
    margin: &impl Fn(f64) -> Option<[f64; 3]>,
    lo: f64,
    hi: f64,
) -> Vec<(f64, f64)> {
    positive_windows_split(&|x| margin(x).map(|v| [v[0], v[1]]), margin, lo, hi)
}

/// [`positive_windows`] with the margin and its first derivative from `sample` and its second
/// derivative (with the first two again) from `curvature`, called only where a critical point of
/// the margin is refined ([`crate::numerics::roots::all_roots_split`]): the same search with one
/// dual order less at every sample.
fn positive_windows_split(
    sample: &impl Fn(f64) -> Option<[f64; 2]>,
    curvature: &impl Fn(f64) -> Option<[f64; 3]>,
    lo: f64,
    hi: f64,
) -> Vec<(f64, f64)> {
    // The margins before this one vanish at the ends of [lo, hi] (or it is the whole domain):
    // keep clear of them by a rounding-sized pad.
    let pad = 1e-12 * (hi - lo).max(1e-12);
    let (a, b) = (lo + pad, hi - pad);
    if !(b > a) {
        return Vec::new();
    }
    let eval = |x: f64| sample(x).unwrap_or([f64::NAN; 2]);
    let curv = |x: f64| curvature(x).unwrap_or([f64::NAN; 3]);
    let scale = [a, 0.5 * (a + b), b]
        .into_iter()
        .map(eval)
        .filter(|v| v[0].is_finite())
        .map(|v| v[0].abs() + v[1].abs() * (b - a))
        .fold(1e-300, f64::max);
    let mut cuts = vec![a];
    cuts.extend(
        all_roots_split(
            eval,
            curv,
            a,
            b,
            CELLS,
            1e-14 * (1.0 + a.abs()),
            1e-14 * scale,
        )
        .into_iter()
        .map(|r| r.x),
    );
    cuts.push(b);
    cuts.windows(2)
        .filter(|w| eval(0.5 * (w[0] + w[1]))[0] > 0.0)
        .map(|w| (w[0], w[1]))
        .collect()
}

/// Every root of g on [lo, hi] where the margins hold (see [`defined_runs`]); `eval` gives
/// [g, g', g''].
fn roots_1d(
    margin: impl Fn(usize, f64) -> Option<[f64; 3]>,
    count: usize,
    eval: impl Fn(f64) -> Option<[f64; 3]>,
    lo: f64,
    hi: f64,
) -> Vec<f64> {
    roots_in_runs(&defined_runs(&margin, count, lo, hi), eval)
}

/// The runs searched by [`roots_in_runs`]: each kept 1e-10 of its length clear of its ends,
/// where a margin vanishes (the eliminations' acos is singular there) or the seam is.
fn padded(runs: &[(f64, f64)]) -> impl Iterator<Item = (f64, f64)> + '_ {
    runs.iter().filter_map(|&(a, b)| {
        let pad = 1e-10 * (b - a).max(1e-12);
        let (a, b) = (a + pad, b - pad);
        (b > a).then_some((a, b))
    })
}

/// Every root of g in the runs (complete 1-D search in each); `eval` gives [g, g', g''].
fn roots_in_runs(runs: &[(f64, f64)], eval: impl Fn(f64) -> Option<[f64; 3]>) -> Vec<f64> {
    let sample = |x: f64| eval(x).map(|v| [v[0], v[1]]);
    roots_in_runs_split(runs, sample, &eval)
}

/// [`roots_in_runs`] with [g, g'] from `sample` and [g, g', g''] from `curvature`, the latter
/// only where a critical point of g is refined (see
/// [`crate::numerics::roots::all_roots_split`]): the same search with one dual order less at
/// every sample. The two must agree on g and g' (to rounding).
fn roots_in_runs_split(
    runs: &[(f64, f64)],
    sample: impl Fn(f64) -> Option<[f64; 2]>,
    curvature: impl Fn(f64) -> Option<[f64; 3]>,
) -> Vec<f64> {
    let mut out = Vec::new();
    for (a, b) in padded(runs) {
        let scale = [a, 0.5 * (a + b), b]
            .into_iter()
            .filter_map(&sample)
            .map(|v| v[0].abs() + v[1].abs() * (b - a))
            .fold(1e-300, f64::max);
        let g = |x: f64| sample(x).unwrap_or([f64::NAN; 2]);
        let c = |x: f64| curvature(x).unwrap_or([f64::NAN; 3]);
        out.extend(
            all_roots_split(g, c, a, b, CELLS, 1e-14 * (1.0 + a.abs()), 1e-12 * scale)
                .into_iter()
                .map(|r| r.x),
        );
    }
    out
}

/// The parameters `prefix` (held) followed by `tail`.
fn point<D: DualNum<Primitive = f64>>(prefix: &[f64], tail: &[D]) -> Vec<D> {
    prefix
        .iter()
        .map(|&x| D::from(x))
        .chain(tail.iter().cloned())
        .collect()
}

/// The defined runs of the lines searched for one plan, shared by its branch combinations.
/// A line holds the leading parameters fixed and varies the next one. Margin k depends only on
/// the branches of the eliminations before it, so the runs where margins 0..k hold are found once
/// per line and per combination of those branches (the combinations that differ in later bits
/// reuse them).
#[derive(Default)]
struct RunCache(RefCell<RunMap>);

type RunMap = HashMap<(Vec<u64>, usize, u32), Rc<Vec<(f64, f64)>>>;

/// One branch combination of one plan, searched with the runs shared through `cache`.
struct Search<'a> {
    f: &'a GeneralDesign,
    plan: &'a Plan,
    branches: u32,
    cache: &'a RunCache,
}

impl Search<'_> {
    fn energy<D: DualNum<Primitive = f64>>(&self, prefix: &[f64], tail: &[D]) -> Option<D> {
        if prefix.is_empty() {
            // The usual case (two parameters or fewer): no copy.
            return reduced_energy(self.f, self.plan, tail, self.branches);
        }
        reduced_energy(self.f, self.plan, &point(prefix, tail), self.branches)
    }

    /// The runs of parameter `prefix.len()` (the others held at `prefix`) where margins
    /// 0..level hold.
    fn runs(&self, prefix: &[f64], level: usize) -> Rc<Vec<(f64, f64)>> {
        if level == 0 {
            let (lo, hi) = param_domain(self.f, self.plan, prefix.len());
            return Rc::new(vec![(lo, hi)]);
        }
        let k = level - 1;
        let mask = (1u32 << k).wrapping_sub(1);
        let key = (
            prefix.iter().map(|x| x.to_bits()).collect::<Vec<u64>>(),
            level,
            self.branches & mask,
        );
        if let Some(r) = self.cache.0.borrow().get(&key) {
            return r.clone();
        }
        let parent = self.runs(prefix, k);
        let margin = |x: f64| {
            margin_along(
                self.f,
                self.plan,
                self.branches,
                k,
                |x| point(prefix, &[x]),
                x,
            )
        };
        let sample = |x: f64| {
            margin_along_first(
                self.f,
                self.plan,
                self.branches,
                k,
                |x| point(prefix, &[x]),
                x,
            )
        };
        let runs: Vec<(f64, f64)> = if self.plan.constant.get(k).copied().unwrap_or(false) {
            // One constant (see `constant_margins`): its sign at the middle of each run, with
            // the pad of `positive_windows`.
            parent
                .iter()
                .filter_map(|&(lo, hi)| {
                    let pad = 1e-12 * (hi - lo).max(1e-12);
                    let (a, b) = (lo + pad, hi - pad);
                    (b > a && sample(0.5 * (a + b)).is_some_and(|v| v[0] > 0.0)).then_some((a, b))
                })
                .collect()
        } else {
            parent
                .iter()
                .flat_map(|&(a, b)| positive_windows_split(&sample, &margin, a, b))
                .collect()
        };
        let runs = Rc::new(runs);
        self.cache.0.borrow_mut().insert(key, runs.clone());
        runs
    }

    /// The runs of parameter `prefix.len()` (the others held at `prefix`) where the manifold is
    /// defined (every margin holds), cut where an eliminated joint crosses the seam θj = ±π.
    ///
    /// The joint angles live in (-π, π] (GENERAL.md: relative angles; [`joint_domain`]), so an
    /// eliminated angle is wrapped, and where it crosses ±π the reduced energy jumps (the spring's
    /// ½ K (θ - θ0)² and the tendon's Fa r θ see θ jump by 2π) along with its derivatives. The
    /// seam is a boundary of the parameter domain like the margins' roots: the crossings (roots of
    /// the smooth Π sin θj with cos θj < 0, by the complete 1-D search in every cell of the
    /// sampling grid that an angle could cross the seam in) cut the runs, and each side
    /// is searched up to the seam (the 1e-10 relative pad of [`roots_in_runs`]), so that no root of
    /// V' is lost to a bracket across the jump and no jump is taken for a root.
    fn full_runs(&self, prefix: &[f64]) -> Rc<Vec<(f64, f64)>> {
        let level = margin_count(self.f, self.plan);
        let key = (
            prefix.iter().map(|x| x.to_bits()).collect::<Vec<u64>>(),
            level + 1,
            self.branches,
        );
        if let Some(r) = self.cache.0.borrow().get(&key) {
            return r.clone();
        }
        let parent = self.runs(prefix, level);
        let seam = |x: f64| {
            seam_along(self.f, self.plan, self.branches, |x| point(prefix, &[x]), x)
                .unwrap_or([f64::NAN; 3])
        };
        let angles = |x: f64| -> Option<Vec<f64>> {
            let (theta, _) =
                configure::<f64>(self.f, self.plan, &point(prefix, &[x]), self.branches)?;
            Some(self.plan.eliminated.iter().map(|&j| theta[j]).collect())
        };
        // A cell of the sampling grid whose ends keep every eliminated angle further from the
        // seam than twice (plus 0.02 rad) what it moves between them cannot reach the seam
        // unless the angle turns back within the cell after travelling that far; the other cells
        // get the complete 1-D search for the seam.
        let clear = |p: &Option<Vec<f64>>, q: &Option<Vec<f64>>| match (p, q) {
            (Some(p), Some(q)) => p.iter().zip(q).all(|(s, t)| {
                let moved = (t - s).abs();
                (PI - s.abs()).min(PI - t.abs()) > 2.0 * moved + 0.02
            }),
            _ => false,
        };
        let mut runs = Vec::with_capacity(parent.len());
        for &(lo, hi) in parent.iter() {
            let pad = 1e-12 * (hi - lo).max(1e-12);
            let (a, b) = (lo + pad, hi - pad);
            if !(b > a) {
                continue;
            }
            let xs: Vec<f64> = (0..=SEAM_CELLS)
                .map(|i| a + (b - a) * i as f64 / SEAM_CELLS as f64)
                .collect();
            let samples: Vec<Option<Vec<f64>>> = xs.iter().map(|&x| angles(x)).collect();
            let mut start = lo;
            for i in 0..SEAM_CELLS {
                if clear(&samples[i], &samples[i + 1]) {
                    continue;
                }
                let (p, q) = (xs[i], xs[i + 1]);
                let scale = [p, 0.5 * (p + q), q]
                    .into_iter()
                    .map(seam)
                    .filter(|v| v[0].is_finite())
                    .map(|v| v[0].abs() + v[1].abs() * (q - p))
                    .fold(1e-300, f64::max);
                for r in all_roots(seam, p, q, 2, 1e-14 * (1.0 + p.abs()), 1e-14 * scale) {
                    if r.x > start
                        && at_seam(self.f, self.plan, self.branches, &point(prefix, &[r.x]))
                    {
                        runs.push((start, r.x));
                        start = r.x;
                    }
                }
            }
            runs.push((start, hi));
        }
        let runs = Rc::new(runs);
        self.cache.0.borrow_mut().insert(key, runs.clone());
        runs
    }

    /// Every critical point of V on the manifold with the leading parameters held at `prefix`
    /// (full parameter vectors).
    fn critical_points(&self, prefix: &[f64]) -> Vec<Vec<f64>> {
        match self.plan.dim() - prefix.len() {
            0 => vec![prefix.to_vec()],
            1 => {
                let runs = self.full_runs(prefix);
                let sample = |x: f64| {
                    let (_, d1, d2) = second_derivative(|x| self.energy(prefix, &[x]), x)?;
                    Some([d1, d2])
                };
                let eval = |x: f64| {
                    let (_, d1, d2, d3) = third_derivative(|x| self.energy(prefix, &[x]), x)?;
                    Some([d1, d2, d3])
                };
                roots_in_runs_split(&runs, sample, eval)
                    .into_iter()
                    .map(|x| point(prefix, &[x]))
                    .collect()
            }
            2 => self.critical_points_2d(prefix),
            _ => self.critical_points_nd(prefix),
        }
    }

    /// The nested 2-D search (see the module documentation) over the last two parameters.
    fn critical_points_2d(&self, prefix: &[f64]) -> Vec<Vec<f64>> {
        let (f, plan) = (self.f, self.plan);
        let l = prefix.len();
        let (ulo, uhi) = param_domain(f, plan, l);
        let (vlo, vhi) = param_domain(f, plan, l + 1);
        let pad = 1e-9 * (uhi - ulo);
        let vpad = 1e-9 * (vhi - vlo);
        let edge_sign = |u: f64, v: f64| {
            first_derivative(|v| self.energy(prefix, &[num_dual::Dual64::from(u), v]), v)
                .map_or(0.0, |(_, d)| d.signum())
        };
        let inner = |u: f64| -> Line {
            let mut line = prefix.to_vec();
            line.push(u);
            let runs = self.full_runs(&line);
            // The sign of ∂V/∂v at both ends of v's range and at both sides of every cut (a
            // margin's root or the seam) inside it: a root curve that leaves or enters through
            // one of them changes it.
            let mut edges = vec![edge_sign(u, vlo + vpad)];
            for (a, b) in padded(&runs) {
                edges.push(edge_sign(u, a));
                edges.push(edge_sign(u, b));
            }
            edges.push(edge_sign(u, vhi - vpad));
            let sample = |v: f64| {
                let (_, d1, d2) =
                    second_derivative(|v| self.energy(prefix, &[Dual2_64::from(u), v]), v)?;
                Some([d1, d2])
            };
            let eval = |v: f64| {
                let (_, d1, d2, d3) = third_derivative(
                    |v| self.energy(prefix, &[num_dual::Dual3_64::from(u), v]),
                    v,
                )?;
                Some([d1, d2, d3])
            };
            let roots = roots_in_runs_split(&runs, sample, eval)
                .into_iter()
                .filter_map(|v| {
                    let (_, gu) = first_derivative(
                        |u| self.energy(prefix, &[u, num_dual::Dual64::from(v)]),
                        u,
                    )?;
                    Some((v, gu))
                })
                .collect();
            Line { roots, edges }
        };
        let seeds = grid_seeds(&inner, (ulo, uhi), pad);
        let mut out: Vec<Vec<f64>> = Vec::new();
        for s in seeds {
            let newton = |x: [f64; 2], damped: bool| {
                self.newton_2d(prefix, x, (ulo, uhi), (vlo, vhi), damped)
            };
            // The root of ∂V/∂v on the line u nearest `guess`, and ∂V/∂u there: Newton's method
            // in v (each step halved until it lands on the manifold with a smaller |∂V/∂v|),
            // else the line's complete search.
            let locate = |u: f64, guess: f64| -> Option<(f64, f64)> {
                let gv = |v: f64| {
                    second_derivative(|v| self.energy(prefix, &[Dual2_64::from(u), v]), v)
                        .map(|(_, d1, d2)| (d1, d2))
                };
                let local = || -> Option<f64> {
                    let mut v = guess;
                    let (mut g, mut h) = gv(v)?;
                    for _ in 0..40 {
                        let step = g / h;
                        if !step.is_finite() {
                            return None;
                        }
                        let mut t = 1.0;
                        loop {
                            let w = v - t * step;
                            if w > vlo
                                && w < vhi
                                && let Some((gw, hw)) = gv(w)
                                && gw.abs() < g.abs()
                            {
                                (v, g, h) = (w, gw, hw);
                                break;
                            }
                            t *= 0.5;
                            if t < 1e-9 {
                                return None;
                            }
                        }
                        if (t * step).abs() <= 1e-14 * (1.0 + v.abs()) {
                            return Some(v);
                        }
                    }
                    None
                };
                let v = match local() {
                    Some(v) => v,
                    None => {
                        inner(u)
                            .roots
                            .iter()
                            .min_by(|p, q| (p.0 - guess).abs().total_cmp(&(q.0 - guess).abs()))?
                            .0
                    }
                };
                let (_, gu) =
                    first_derivative(|u| self.energy(prefix, &[u, num_dual::Dual64::from(v)]), u)?;
                Some((v, gu))
            };
            let found = newton(s.at, false).or_else(|| {
                let (a, b) = s.bracket?;
                let x = follow_curve(locate, a, b)?;
                newton(x, true)
            });
            if let Some(x) = found
                && !out
                    .iter()
                    .any(|o| (o[l] - x[0]).abs() < 1e-9 && (o[l + 1] - x[1]).abs() < 1e-9)
            {
                out.push(point(prefix, &x));
            }
        }
        out
    }

    /// Newton's method for a critical point of V in the last two parameters from `start`; `None`
    /// if it leaves the domain or does not converge. `damped`: each step is halved until it
    /// lands where the manifold is defined, inside the domain, with a smaller |∇V| (the Newton
    /// direction descends |∇V|²), for starts near the edge of the manifold, where the
    /// eliminations' acos makes V's derivatives steep and a full step leaves the manifold.
    fn newton_2d(
        &self,
        prefix: &[f64],
        start: [f64; 2],
        ud: (f64, f64),
        vd: (f64, f64),
        damped: bool,
    ) -> Option<[f64; 2]> {
        let grad = |x: &SVector<f64, 2>| {
            hessian(
                |p: nalgebra::SVector<_, 2>| self.energy(prefix, &[p[0], p[1]]),
                x,
            )
        };
        let inside = |x: &SVector<f64, 2>| x[0] > ud.0 && x[0] < ud.1 && x[1] > vd.0 && x[1] < vd.1;
        let mut x = nalgebra::SVector::<f64, 2>::from(start);
        for _ in 0..40 {
            let (_, g, h) = grad(&x)?;
            let mut step = h.lu().solve(&g)?;
            if damped {
                let mut t = 1.0;
                while !(inside(&(x - step * t))
                    && grad(&(x - step * t)).is_some_and(|(_, gn, _)| gn.norm() < g.norm()))
                {
                    t *= 0.5;
                    if t < 1e-9 {
                        // No step improves |∇V|: x is converged to rounding, or stuck.
                        let scale = 1.0 + self.f.robj;
                        return (g.norm() < 1e-7 * scale).then_some([x[0], x[1]]);
                    }
                }
                step *= t;
            }
            x -= step;
            if !inside(&x) {
                return None;
            }
            if step.norm() < 1e-13 * (1.0 + x.norm()) {
                let (_, g, _) = hessian(
                    |p: nalgebra::SVector<_, 2>| self.energy(prefix, &[p[0], p[1]]),
                    &x,
                )?;
                let scale = 1.0 + self.f.robj;
                return (g.norm() < 1e-7 * scale).then_some([x[0], x[1]]);
            }
        }
        None
    }

    /// Three or more parameters left: the nested search one level up. On a grid of parameter
    /// `l = prefix.len()`, every critical point of V with that parameter held as well (the
    /// search over the rest, complete as far as it is); these trace curves in u = parameter l.
    /// Adjacent lines with as many points are paired by nearest neighbours (in coordinates scaled
    /// by their domains) and a sign change of ∂V/∂u along a pair seeds a Newton step; where the
    /// counts differ or a pair is far apart, the interval is halved (down to 1/16 of a cell,
    /// then every point seeds one).
    fn critical_points_nd(&self, prefix: &[f64]) -> Vec<Vec<f64>> {
        let (f, plan) = (self.f, self.plan);
        let l = prefix.len();
        let dim = plan.dim();
        let (ulo, uhi) = param_domain(f, plan, l);
        let pad = 1e-9 * (uhi - ulo);
        let widths: Vec<f64> = (0..dim)
            .map(|k| {
                let (a, b) = param_domain(f, plan, k);
                b - a
            })
            .collect();
        let inner = |u: f64| -> Vec<(Vec<f64>, f64)> {
            let mut line = prefix.to_vec();
            line.push(u);
            self.critical_points(&line)
                .into_iter()
                .filter_map(|x| {
                    let (_, gu) = first_derivative(
                        |u| {
                            let q: Vec<num_dual::Dual64> = x
                                .iter()
                                .enumerate()
                                .map(|(k, &c)| if k == l { u } else { c.into() })
                                .collect();
                            reduced_energy(f, plan, &q, self.branches)
                        },
                        x[l],
                    )?;
                    Some((x, gu))
                })
                .collect()
        };
        let us: Vec<f64> = (0..=OUTER_ND)
            .map(|k| ulo + pad + (uhi - ulo - 2.0 * pad) * k as f64 / OUTER_ND as f64)
            .collect();
        let lines: Vec<Vec<(Vec<f64>, f64)>> = us.iter().map(|&u| inner(u)).collect();
        let mut seeds = Vec::new();
        for k in 0..OUTER_ND {
            seed_between_nd(
                &inner,
                l,
                &widths,
                (us[k], &lines[k]),
                (us[k + 1], &lines[k + 1]),
                0,
                &mut seeds,
            );
        }
        let mut out: Vec<Vec<f64>> = Vec::new();
        for s in seeds {
            if let Some(x) = self.newton_nd(prefix, &s)
                && !out
                    .iter()
                    .any(|o| o.iter().zip(&x).all(|(p, q)| (p - q).abs() < 1e-9))
            {
                out.push(x);
            }
        }
        out
    }

    /// Newton's method for a critical point of V in the parameters after `prefix`, from `start`
    /// (a full parameter vector); `None` if it leaves the domain or does not converge.
    fn newton_nd(&self, prefix: &[f64], start: &[f64]) -> Option<Vec<f64>> {
        let l = prefix.len();
        let r = start.len() - l;
        let mut x = DVector::from_column_slice(&start[l..]);
        let energy = |q: DVector<Dual2DVec64>| self.energy(prefix, q.as_slice());
        for _ in 0..40 {
            let (_, g, h) = hessian(energy, &x)?;
            let step = h.lu().solve(&g)?;
            x -= &step;
            let inside = (0..r).all(|k| {
                let (a, b) = param_domain(self.f, self.plan, l + k);
                x[k] > a && x[k] < b
            });
            if !inside {
                return None;
            }
            if step.norm() < 1e-13 * (1.0 + x.norm()) {
                let (_, g, _) = hessian(energy, &x)?;
                let scale = 1.0 + self.f.robj;
                return (g.norm() < 1e-7 * scale).then(|| point(prefix, x.as_slice()));
            }
        }
        None
    }
}

/// Critical points of the reduced energy of `plan` on branch combination `branches`.
fn critical_points(
    f: &GeneralDesign,
    plan: &Plan,
    branches: u32,
    cache: &RunCache,
) -> Vec<Vec<f64>> {
    if plan.dim() == 0 {
        return if configure::<f64>(f, plan, &[], branches).is_some() {
            vec![vec![]]
        } else {
            vec![]
        };
    }
    Search {
        f,
        plan,
        branches,
        cache,
    }
    .critical_points(&[])
}

/// g, ∇g, ∇²g (row-major) and ∇V, ∇²V in two parameters.
type GapAndEnergy = (f64, [f64; 2], [f64; 4], [f64; 2], [f64; 4]);

/// The critical points of V on the manifold of `plan` restricted to the extra contact `c`'s
/// gap = 0 (see [`Plan::extra`]). With one parameter, the restriction leaves isolated points:
/// every root of the gap along it (complete 1-D search). With two, the nested search of
/// [`Search::critical_points_2d`] with the gap in the place of ∂V/∂v: on a grid of the first
/// parameter u, every root of the gap in v traces the curve gap = 0, along which V is stationary
/// where w = V_u g_v - V_v g_u changes sign (∇V parallel to ∇g, the Lagrange condition); such a
/// change between grid lines seeds Newton's method on (g, w) = 0. More parameters (four or more
/// phalanges with such a set) are not searched.
fn constrained_points(
    f: &GeneralDesign,
    plan: &Plan,
    c: Candidate,
    branches: u32,
    cache: &RunCache,
) -> Vec<Vec<f64>> {
    let s = Search {
        f,
        plan,
        branches,
        cache,
    };
    let gap_at = |params: &[Dual2_64]| -> Option<Dual2_64> {
        let (theta, y) = configure(f, plan, params, branches)?;
        let (jj, ph) = chain(f, &theta);
        Some(gap(f, c, &jj, &ph, &y?))
    };
    let gap_first = |params: &[num_dual::Dual64]| -> Option<num_dual::Dual64> {
        let (theta, y) = configure(f, plan, params, branches)?;
        let (jj, ph) = chain(f, &theta);
        Some(gap(f, c, &jj, &ph, &y?))
    };
    match plan.dim() {
        1 => {
            let runs = s.full_runs(&[]);
            let sample = |x: f64| {
                let (g, d1) = first_derivative(|x| gap_first(&[x]), x)?;
                Some([g, d1])
            };
            let eval = |x: f64| {
                let (g, d1, d2) = second_derivative(|x| gap_at(&[x]), x)?;
                Some([g, d1, d2])
            };
            roots_in_runs_split(&runs, sample, eval)
                .into_iter()
                .map(|x| vec![x])
                .collect()
        }
        2 => {
            // g, ∇g, ∇²g and ∇V, ∇²V in the two parameters.
            let both = |x: [f64; 2]| -> Option<GapAndEnergy> {
                let at = SVector::<f64, 2>::from(x);
                let (g, gg, gh) = hessian(
                    |p: SVector<Dual2SVec64<2>, 2>| {
                        let (theta, y) = configure(f, plan, &[p[0], p[1]], branches)?;
                        let (jj, ph) = chain(f, &theta);
                        Some(gap(f, c, &jj, &ph, &y?))
                    },
                    &at,
                )?;
                let (_, vg, vh) = hessian(
                    |p: SVector<Dual2SVec64<2>, 2>| s.energy(&[], &[p[0], p[1]]),
                    &at,
                )?;
                Some((
                    g,
                    [gg[0], gg[1]],
                    [gh[(0, 0)], gh[(0, 1)], gh[(1, 0)], gh[(1, 1)]],
                    [vg[0], vg[1]],
                    [vh[(0, 0)], vh[(0, 1)], vh[(1, 0)], vh[(1, 1)]],
                ))
            };
            let w_of = |gg: [f64; 2], vg: [f64; 2]| vg[0] * gg[1] - vg[1] * gg[0];
            let (ulo, uhi) = param_domain(f, plan, 0);
            let (vlo, vhi) = param_domain(f, plan, 1);
            let pad = 1e-9 * (uhi - ulo);
            let gap_sign = |u: f64, v: f64| {
                gap_at(&[Dual2_64::from(u), Dual2_64::from(v)]).map_or(0.0, |g| g.re.signum())
            };
            let inner = |u: f64| -> Line {
                let runs = s.full_runs(&[u]);
                let mut edges = Vec::new();
                for (a, b) in padded(&runs) {
                    edges.push(gap_sign(u, a));
                    edges.push(gap_sign(u, b));
                }
                let sample = |v: f64| {
                    let (g, d1) =
                        first_derivative(|v| gap_first(&[num_dual::Dual64::from(u), v]), v)?;
                    Some([g, d1])
                };
                let eval = |v: f64| {
                    let (g, d1, d2) = second_derivative(|v| gap_at(&[Dual2_64::from(u), v]), v)?;
                    Some([g, d1, d2])
                };
                let roots = roots_in_runs_split(&runs, sample, eval)
                    .into_iter()
                    .filter_map(|v| {
                        let (_, gg, _, vg, _) = both([u, v])?;
                        Some((v, w_of(gg, vg)))
                    })
                    .collect();
                Line { roots, edges }
            };
            let seeds = grid_seeds(&inner, (ulo, uhi), pad);
            let mut out: Vec<Vec<f64>> = Vec::new();
            'seed: for seed in seeds {
                let mut x = seed.at;
                for _ in 0..40 {
                    let Some((g, gg, gh, vg, vh)) = both(x) else {
                        continue 'seed;
                    };
                    let w = w_of(gg, vg);
                    let wu = vh[0] * gg[1] + vg[0] * gh[1] - vh[1] * gg[0] - vg[1] * gh[0];
                    let wv = vh[2] * gg[1] + vg[0] * gh[3] - vh[3] * gg[0] - vg[1] * gh[2];
                    let det = gg[0] * wv - gg[1] * wu;
                    if !(det.abs() > 0.0) {
                        continue 'seed;
                    }
                    let step = [(g * wv - gg[1] * w) / det, (gg[0] * w - wu * g) / det];
                    x = [x[0] - step[0], x[1] - step[1]];
                    if !(x[0] > ulo && x[0] < uhi && x[1] > vlo && x[1] < vhi) {
                        continue 'seed;
                    }
                    if step[0].abs() + step[1].abs() < 1e-13 * (1.0 + x[0].abs() + x[1].abs()) {
                        break;
                    }
                }
                let Some((g, gg, _, vg, _)) = both(x) else {
                    continue;
                };
                let scale = 1.0 + f.robj;
                let ok = g.abs() < 1e-9 * scale
                    && w_of(gg, vg).abs()
                        < 1e-7 * scale * (1.0 + gg[0].hypot(gg[1]) * vg[0].hypot(vg[1]));
                if ok
                    && !out
                        .iter()
                        .any(|o| (o[0] - x[0]).abs() < 1e-9 && (o[1] - x[1]).abs() < 1e-9)
                {
                    out.push(x.to_vec());
                }
            }
            out
        }
        _ => Vec::new(),
    }
}

/// The roots (v, ∂V/∂u) of ∂V/∂v on one grid line of the outer parameter u, and the sign of
/// ∂V/∂v at the two ends of v's range.
struct Line {
    roots: Vec<(f64, f64)>,
    edges: Vec<f64>,
}

/// A Newton seed of the nested 2-D search: the interpolated crossing `at`, and, when it comes
/// from a pair of roots on two lines between which ∂V/∂u changes sign along the root curve,
/// those two roots (u, v, ∂V/∂u) for [`follow_curve`].
struct Seed {
    at: [f64; 2],
    bracket: Option<([f64; 3], [f64; 3])>,
}

/// Where ∂V/∂u changes sign along the root curve of ∂V/∂v between the two roots `a` and `b`
/// (u, v, ∂V/∂u; ∂V/∂u of opposite signs) of two grid lines, for a Newton start when the
/// interpolated seed fails (the curve bends, or the point lies near the edge of the manifold where
/// a full Newton step leaves it): the curve is bisected in u down to rounding, `locate(u, guess)`
/// giving the curve's point (v, ∂V/∂u) on the line u nearest `guess`; the half where ∂V/∂u
/// changes sign is kept. `None` if the curve is lost.
fn follow_curve(
    locate: impl Fn(f64, f64) -> Option<(f64, f64)>,
    mut a: [f64; 3],
    mut b: [f64; 3],
) -> Option<[f64; 2]> {
    for _ in 0..48 {
        let mid = 0.5 * (a[0] + b[0]);
        if !(mid > a[0] && mid < b[0]) {
            break;
        }
        let (v, gu) = locate(mid, 0.5 * (a[1] + b[1]))?;
        if a[2] * gu <= 0.0 {
            b = [mid, v, gu];
        } else {
            a = [mid, v, gu];
        }
    }
    let best = if a[2].abs() <= b[2].abs() { a } else { b };
    Some([best[0], best[1]])
}

/// Newton seeds of the nested 2-D search: the lines of `inner` on a grid of OUTER cells of the
/// outer parameter over `[lo + pad, hi - pad]`, and [`seed_between`] on each cell.
fn grid_seeds(inner: &impl Fn(f64) -> Line, (lo, hi): (f64, f64), pad: f64) -> Vec<Seed> {
    let us: Vec<f64> = (0..=OUTER)
        .map(|k| lo + pad + (hi - lo - 2.0 * pad) * k as f64 / OUTER as f64)
        .collect();
    let lines: Vec<Line> = us.iter().map(|&u| inner(u)).collect();
    let mut seeds = Vec::new();
    for k in 0..OUTER {
        seed_between(
            inner,
            (us[k], &lines[k]),
            (us[k + 1], &lines[k + 1]),
            0,
            &mut seeds,
        );
    }
    seeds
}

/// Newton seeds between two grid lines of the outer parameter. Where both lines carry as many
/// roots of ∂V/∂v and ∂V/∂v keeps its sign at both ends of v's range (no root curve leaves or
/// enters through them), the roots are paired in order and a sign change of ∂V/∂u along a pair
/// seeds a Newton step at the interpolated crossing. Otherwise (a root curve folds, ends at the
/// edge of the manifold or crosses an end of v's range) the interval is halved until they agree,
/// down to 1/256 of a grid cell, and at that depth every root seeds one.
fn seed_between(
    inner: &impl Fn(f64) -> Line,
    a: (f64, &Line),
    b: (f64, &Line),
    depth: usize,
    seeds: &mut Vec<Seed>,
) {
    let (ra, rb) = (&a.1.roots, &b.1.roots);
    let same_edges = a.1.edges == b.1.edges;
    if ra.len() == rb.len() && same_edges {
        for (p, q) in ra.iter().zip(rb) {
            if p.1 * q.1 <= 0.0 {
                let t = p.1 / (p.1 - q.1);
                let t = if t.is_finite() { t } else { 0.5 };
                seeds.push(Seed {
                    at: [a.0 + t * (b.0 - a.0), p.0 + t * (q.0 - p.0)],
                    bracket: Some(([a.0, p.0, p.1], [b.0, q.0, q.1])),
                });
            }
        }
    } else if depth < 8 {
        let mid = 0.5 * (a.0 + b.0);
        let line = inner(mid);
        seed_between(inner, a, (mid, &line), depth + 1, seeds);
        seed_between(inner, (mid, &line), b, depth + 1, seeds);
    } else {
        let lone = |u: f64, v: f64| Seed {
            at: [u, v],
            bracket: None,
        };
        seeds.extend(ra.iter().map(|p| lone(a.0, p.0)));
        seeds.extend(rb.iter().map(|q| lone(b.0, q.0)));
    }
}

/// Points of one line of [`Search::critical_points_nd`]: full parameter vectors and ∂V/∂u.
type Points = Vec<(Vec<f64>, f64)>;

/// [`seed_between`] one level up: the points of two lines paired by nearest neighbours.
fn seed_between_nd(
    inner: &impl Fn(f64) -> Points,
    l: usize,
    widths: &[f64],
    a: (f64, &Points),
    b: (f64, &Points),
    depth: usize,
    seeds: &mut Vec<Vec<f64>>,
) {
    let (ra, rb) = (a.1, b.1);
    let dist = |p: &[f64], q: &[f64]| {
        (l + 1..p.len())
            .map(|k| ((p[k] - q[k]) / widths[k]).abs())
            .fold(0.0, f64::max)
    };
    // Greedy nearest-neighbour pairing, closest pairs first.
    let mut pairs = Vec::new();
    if ra.len() == rb.len() {
        let mut all: Vec<(f64, usize, usize)> = ra
            .iter()
            .enumerate()
            .flat_map(|(i, p)| {
                rb.iter()
                    .enumerate()
                    .map(move |(k, q)| (dist(&p.0, &q.0), i, k))
            })
            .collect();
        all.sort_by(|x, y| x.0.total_cmp(&y.0));
        let (mut used_a, mut used_b) = (vec![false; ra.len()], vec![false; rb.len()]);
        for (d, i, k) in all {
            if !used_a[i] && !used_b[k] {
                used_a[i] = true;
                used_b[k] = true;
                pairs.push((d, i, k));
            }
        }
    }
    let agree = ra.len() == rb.len() && pairs.iter().all(|p| p.0 < 0.25);
    if agree {
        for (_, i, k) in pairs {
            let (p, q) = (&ra[i], &rb[k]);
            if p.1 * q.1 <= 0.0 {
                let t = p.1 / (p.1 - q.1);
                let t = if t.is_finite() { t } else { 0.5 };
                seeds.push(p.0.iter().zip(&q.0).map(|(x, y)| x + t * (y - x)).collect());
            }
        }
    } else if depth < 4 {
        let mid = 0.5 * (a.0 + b.0);
        let line = inner(mid);
        seed_between_nd(inner, l, widths, a, (mid, &line), depth + 1, seeds);
        seed_between_nd(inner, l, widths, (mid, &line), b, depth + 1, seeds);
    } else {
        seeds.extend(ra.iter().map(|p| p.0.clone()));
        seeds.extend(rb.iter().map(|q| q.0.clone()));
    }
}

/// Every active set of the design: every non-empty set of contacts (at most one per phalanx, the
/// palm alone excluded) with every combination of joint bounds.
pub fn active_sets(f: &GeneralDesign) -> Vec<ActiveSet> {
    let m = f.m();
    let mut contact_sets = Vec::new();
    let total = 2 * 3usize.pow(m as u32);
    for code in 0..total {
        let mut c = code;
        let mut contacts = Vec::new();
        if c % 2 == 1 {
            contacts.push(Candidate::Palm);
        }
        c /= 2;
        for i in 0..m {
            match c % 3 {
                1 => contacts.push(Candidate::Profile(i)),
                2 => contacts.push(Candidate::Corner(i)),
                _ => {}
            }
            c /= 3;
        }
        if contacts.iter().any(|x| *x != Candidate::Palm) {
            contact_sets.push(contacts);
        }
    }
    let mut limit_sets: Vec<Vec<(usize, BoundKind)>> = vec![vec![]];
    for (j, p) in f.phalanges.iter().enumerate() {
        let mut next = Vec::new();
        for s in &limit_sets {
            next.push(s.clone());
            for (b, present) in [
                (BoundKind::Min, p.min.is_some()),
                (BoundKind::Max, p.max.is_some()),
            ] {
                if present {
                    let mut t = s.clone();
                    t.push((j, b));
                    next.push(t);
                }
            }
        }
        limit_sets = next;
    }
    let mut out = Vec::new();
    for c in &contact_sets {
        for l in &limit_sets {
            out.push(ActiveSet {
                contacts: c.clone(),
                limits: l.clone(),
            });
        }
    }
    out
}

/// Every equilibrium of the design (object on the line of symmetry), by increasing Y.
/// The active sets are searched in parallel (rayon); the result does not depend on the number
/// of threads.
pub fn find_general_equilibria(f: &GeneralDesign) -> Vec<GeneralEquilibrium> {
    use rayon::prelude::*;
    let per_set: Vec<Vec<GeneralEquilibrium>> = active_sets(f)
        .par_iter()
        .map(|set| equilibria_of(f, set))
        .collect();
    let mut out: Vec<GeneralEquilibrium> = per_set.into_iter().flatten().collect();
    out.sort_by(|a, b| a.y.total_cmp(&b.y));
    out
}

/// Whether the paper's closed form ([`crate::finger::equilibrium::find_equilibria`]) covers an
/// active set of the paper's finger: the distal profile the only contact, θ2 free or at θ2ML.
/// `tests/general_paper.rs` proves the two equal on those sets.
pub fn closed_form_covers(f: &GeneralDesign, set: &ActiveSet) -> bool {
    let distal = f.m() - 1;
    set.contacts == [Candidate::Profile(distal)]
        && set.limits.iter().all(|&l| l == (distal, BoundKind::Max))
}

/// The equilibria of the paper's finger `d` beyond its closed form (issue 9, item 5): every
/// active set [`closed_form_covers`] leaves out — the distal end corner, the proximal phalanx, the
/// palm, several contacts — by increasing Y.
pub fn beyond_closed_form(d: &crate::finger::design::Design) -> Vec<GeneralEquilibrium> {
    use rayon::prelude::*;
    let f = GeneralDesign::from_paper(d);
    let sets: Vec<ActiveSet> = active_sets(&f)
        .into_iter()
        .filter(|s| !closed_form_covers(&f, s))
        .collect();
    let mut out: Vec<GeneralEquilibrium> = sets
        .par_iter()
        .flat_map_iter(|set| equilibria_of(&f, set))
        .collect();
    out.sort_by(|a, b| a.y.total_cmp(&b.y));
    out
}

/// The equilibria of one active set.
pub fn equilibria_of(f: &GeneralDesign, set: &ActiveSet) -> Vec<GeneralEquilibrium> {
    let Some(plan) = plan(f, set) else {
        return Vec::new();
    };
    // Every combination of the decoupled joints' torque roots, each fixed in turn.
    let mut plans = vec![plan.clone()];
    for &j in &plan.decoupled {
        let (lo, hi) = joint_domain(f, j);
        let eval = |x: f64| {
            let (_, d1, d2, d3) = third_derivative(|t| joint_energy(f, j, &t), x)?;
            Some([d1, d2, d3])
        };
        // Only the four-bar's distal joint has a condition of its own: the linkage assembles.
        let (margin_fn, count) = match &f.actuation {
            Actuation::FourBar(fb) if j == 1 => (Some(fb), 1),
            _ => (None, 0),
        };
        let margin = |_, x: f64| {
            let fb = margin_fn?;
            let (m, d1, d2) =
                second_derivative(|t| Some(assembly_margin(f.phalanges[0].length, fb, &t)), x)?;
            Some([m, d1, d2])
        };
        let roots = roots_1d(margin, count, eval, lo, hi);
        plans = plans
            .into_iter()
            .flat_map(|p| {
                roots.iter().map(move |&r| {
                    let mut q = p.clone();
                    q.fixed[j] = Some(r);
                    q
                })
            })
            .collect();
    }
    let mut out: Vec<GeneralEquilibrium> = Vec::new();
    for plan in &plans {
        search(f, set, plan, &mut out);
    }
    out
}

fn search(f: &GeneralDesign, set: &ActiveSet, plan: &Plan, out: &mut Vec<GeneralEquilibrium>) {
    let plan = plan.clone();
    let cache = RunCache::default();
    for branches in 0..(1u32 << plan.elims) {
        let points = match plan.extra {
            Some(c) => constrained_points(f, &plan, c, branches, &cache),
            None => critical_points(f, &plan, branches, &cache),
        };
        for params in points {
            let Some((theta, y)) = configure::<f64>(f, &plan, &params, branches) else {
                continue;
            };
            let y = match y {
                Some(y) => y,
                None => match straight_height(f, &plan, &theta) {
                    Some(y) => y,
                    None => continue,
                },
            };
            let (theta, y) = polish(f, set, theta, y);
            if let Some(e) = classify(f, set, &theta, y)
                && !out.iter().any(|o| same(o, &e))
            {
                out.push(e);
            }
        }
    }
}

fn same(a: &GeneralEquilibrium, b: &GeneralEquilibrium) -> bool {
    (a.y - b.y).abs() < 1e-9
        && a.angles
            .iter()
            .zip(&b.angles)
            .all(|(p, q)| (p - q).abs() < 1e-9)
}

/// ∂V/∂θ (N·mm) and ∂²V/∂θ² at θ: V is separable, so its Hessian is diagonal.
pub(crate) fn torques(f: &GeneralDesign, theta: &[f64]) -> Option<(DVector<f64>, DVector<f64>)> {
    let m = theta.len();
    let mut g = DVector::zeros(m);
    let mut h = DVector::zeros(m);
    for j in 0..m {
        let (_, d1, d2) = second_derivative(|t| joint_energy(f, j, &t), theta[j])?;
        g[j] = d1;
        h[j] = d2;
    }
    Some((g, h))
}

/// Gradient and Hessian of candidate `c`'s gap in z = (θ, Y), with fixed-size dual numbers for
/// the usual sizes.
pub(crate) fn gap_derivatives(
    f: &GeneralDesign,
    c: Candidate,
    z: &[f64],
) -> Option<(DVector<f64>, DMatrix<f64>)> {
    fn fixed<const N: usize>(
        f: &GeneralDesign,
        c: Candidate,
        z: &[f64],
    ) -> Option<(DVector<f64>, DMatrix<f64>)> {
        let x = SVector::<f64, N>::from_column_slice(z);
        let (_, g, h) = hessian(
            |q: SVector<Dual2SVec64<N>, N>| {
                let s = q.as_slice();
                let (jj, ph) = chain(f, &s[..N - 1]);
                Some(gap(f, c, &jj, &ph, &s[N - 1]))
            },
            &x,
        )?;
        Some((
            DVector::from_column_slice(g.as_slice()),
            DMatrix::from_column_slice(N, N, h.as_slice()),
        ))
    }
    match z.len() {
        3 => fixed::<3>(f, c, z),
        4 => fixed::<4>(f, c, z),
        5 => fixed::<5>(f, c, z),
        6 => fixed::<6>(f, c, z),
        _ => {
            let m = z.len() - 1;
            hessian(
                |q: DVector<Dual2DVec64>| {
                    let s = q.as_slice();
                    let (jj, ph) = chain(f, &s[..m]);
                    Some(gap(f, c, &jj, &ph, &s[m]))
                },
                &DVector::from_column_slice(z),
            )
            .map(|(_, g, h)| (g, h))
        }
    }
}

/// The active constraints of `set` at z = (θ, Y): each one's value, gradient and Hessian in z,
/// the contacts' gaps first, then each bound as θj - min or max - θj (its gradient ±e_j).
type Constraints = Vec<(f64, DVector<f64>, DMatrix<f64>)>;

fn active_constraints(f: &GeneralDesign, set: &ActiveSet, z: &[f64]) -> Option<Constraints> {
    let m = f.m();
    let n = m + 1;
    let (joints, phis) = chain(f, &z[..m]);
    let mut out = Vec::with_capacity(set.contacts.len() + set.limits.len());
    for &c in &set.contacts {
        let (g, h) = gap_derivatives(f, c, z)?;
        out.push((gap(f, c, &joints, &phis, &z[m]), g, h));
    }
    for &(j, b) in &set.limits {
        let p = &f.phalanges[j];
        let mut e = DVector::zeros(n);
        let value = match b {
            BoundKind::Max => {
                e[j] = -1.0;
                p.max? - z[j]
            }
            BoundKind::Min => {
                e[j] = 1.0;
                z[j] - p.min?
            }
        };
        out.push((value, e, DMatrix::zeros(n, n)));
    }
    Some(out)
}

/// The final polish of a manifold critical point: Newton's method on the full, square KKT
/// system in (z, λ), z = (θ, Y): ∇V - Σ λk ∇ck = 0 and every active constraint ck = 0, with
/// exact derivatives. The search finds the point in its reduced parameters, where it can be
/// ill-conditioned: near the edge of an elimination's domain (its acos singular) a reduced
/// parameter barely moves while the eliminated angle and Y move a thousand times more, so a
/// root exact to the parameter's rounding is 1e-9 mm off in Y (the paper's finger with its
/// contact near the joint end of the arc). The full system has no elimination and is well
/// conditioned there. A point that already satisfies the full system to rounding (residuals
/// within 1e-12, relative) is kept as found. The polished point replaces the found one only when Newton converges,
/// stays within 1e-6 of it and inside the joint domain; otherwise (a degenerate system: the
/// constraints' gradients dependent) the found point is kept.
fn polish(f: &GeneralDesign, set: &ActiveSet, theta: Vec<f64>, y: f64) -> (Vec<f64>, f64) {
    let try_polish = || -> Option<(Vec<f64>, f64)> {
        let m = f.m();
        let n = m + 1;
        let mut z = DVector::from_iterator(n, theta.iter().copied().chain([y]));
        let mut lambda: Option<DVector<f64>> = None;
        let mut converged = false;
        for _ in 0..8 {
            let cons = active_constraints(f, set, z.as_slice())?;
            let r = cons.len();
            let (tau, curv) = torques(f, &z.as_slice()[..m])?;
            let grad_v = DVector::from_fn(n, |k, _| if k < m { tau[k] } else { 0.0 });
            let jac = DMatrix::from_fn(r, n, |a, b| cons[a].1[b]);
            let l = match &lambda {
                Some(l) => l.clone(),
                None => jac.transpose().svd(true, true).solve(&grad_v, 1e-14).ok()?,
            };
            let mut kkt = DMatrix::zeros(n + r, n + r);
            for k in 0..m {
                kkt[(k, k)] = curv[k];
            }
            for (a, c) in cons.iter().enumerate() {
                let mut block = kkt.view_mut((0, 0), (n, n));
                block -= &c.2 * l[a];
                for b in 0..n {
                    kkt[(b, n + a)] = -c.1[b];
                    kkt[(n + a, b)] = c.1[b];
                }
            }
            let stationarity = &grad_v - jac.transpose() * &l;
            if lambda.is_none() {
                // Already a KKT point to rounding: kept as found.
                let off = cons.iter().fold(0.0f64, |a, c| a.max(c.0.abs()));
                if stationarity.norm() <= 1e-12 * (1.0 + grad_v.norm())
                    && off <= 1e-12 * (1.0 + f.robj)
                {
                    return None;
                }
            }
            let rhs = DVector::from_iterator(
                n + r,
                stationarity.iter().copied().chain(cons.iter().map(|c| c.0)),
            );
            let step = kkt.lu().solve(&rhs)?;
            if !step.iter().all(|s| s.is_finite()) {
                return None;
            }
            z -= step.rows(0, n);
            lambda = Some(l - step.rows(n, r));
            if step.rows(0, n).norm() <= 1e-14 * (1.0 + z.norm()) {
                converged = true;
                break;
            }
        }
        if !converged {
            return None;
        }
        let moved = (0..n).fold(0.0f64, |a, k| {
            let start = if k < m { theta[k] } else { y };
            a.max((z[k] - start).abs())
        });
        let inside = z[0] > 0.0 && z[0] < PI && (1..m).all(|k| z[k].abs() < PI);
        (moved < 1e-6 && inside).then(|| (z.as_slice()[..m].to_vec(), z[m]))
    };
    try_polish().unwrap_or((theta, y))
}

/// A straight profile's contact height from the torque balance of its two eliminated joints:
/// τj = F (Y - Jj.y) for j = i - 1, i.
fn straight_height(f: &GeneralDesign, plan: &Plan, theta: &[f64]) -> Option<f64> {
    let Kind::FoldStraight { i } = plan.kind else {
        return None;
    };
    let (tau, _) = torques(f, theta)?;
    let (joints, _) = chain(f, theta);
    let force = (tau[i - 1] - tau[i]) / (joints[i][1] - joints[i - 1][1]);
    let y = joints[i][1] + tau[i] / force;
    y.is_finite().then_some(y)
}

/// Check a manifold critical point on the full KKT system; `None` where it is not an equilibrium
/// in the physical domain (a contact behind its joint, θ1 outside (0, π)).
fn classify(
    f: &GeneralDesign,
    set: &ActiveSet,
    theta: &[f64],
    y: f64,
) -> Option<GeneralEquilibrium> {
    let m = f.m();
    if !(theta[0] > 0.0 && theta[0] < PI) || theta.iter().any(|t| !(t.abs() < PI + 1e-12)) {
        return None;
    }
    let (joints, phis) = chain(f, theta);
    let mut violations = Vec::new();
    let positions = contact_positions(f, &set.contacts, &joints, &phis, [0.0, y], &mut violations)?;
    // KKT multipliers.
    let n = m + 1;
    let mut z = theta.to_vec();
    z.push(y);
    let (tau, curv) = torques(f, theta)?;
    let grad_v = DVector::from_fn(n, |k, _| if k < m { tau[k] } else { 0.0 });
    let hess_v = DMatrix::from_fn(n, n, |a, b| if a == b && a < m { curv[a] } else { 0.0 });
    let mut rows: Vec<DVector<f64>> = Vec::new();
    let mut curvatures: Vec<DMatrix<f64>> = Vec::new();
    for &c in &set.contacts {
        let (g, h) = gap_derivatives(f, c, &z)?;
        rows.push(g);
        curvatures.push(h);
    }
    for &(j, b) in &set.limits {
        let mut e = DVector::zeros(n);
        e[j] = if b == BoundKind::Max { -1.0 } else { 1.0 };
        rows.push(e);
        curvatures.push(DMatrix::zeros(n, n));
    }
    let r = rows.len();
    let jac = DMatrix::from_fn(r, n, |a, b| rows[a][b]);
    let lambda = jac.transpose().svd(true, true).solve(&grad_v, 1e-14).ok()?;
    let residual = (&grad_v - jac.transpose() * &lambda).norm();
    if !(residual <= 1e-6 * (1.0 + grad_v.norm())) {
        return None;
    }
    let scale = 1e-9 * (1.0 + grad_v.norm());
    let contacts: Vec<Contact> = set
        .contacts
        .iter()
        .enumerate()
        .map(|(k, &c)| Contact {
            candidate: c,
            position: positions[k],
            force: lambda[k],
        })
        .collect();
    if contacts.iter().any(|c| !(c.force > 0.0)) {
        violations.push("tensile_contact".to_string());
    }
    let limits: Vec<Limit> = set
        .limits
        .iter()
        .enumerate()
        .map(|(k, &(joint, bound))| Limit {
            joint,
            bound,
            multiplier: lambda[set.contacts.len() + k],
        })
        .collect();
    if limits.iter().any(|l| l.multiplier < -scale) {
        violations.push("leaves_limit".to_string());
    }
    let limited: Vec<usize> = set.limits.iter().map(|l| l.0).collect();
    placement_violations(f, &set.contacts, &limited, theta, [0.0, y], &mut violations);
    // Reduced Hessian of the Lagrangian.
    let mut hl = hess_v.clone();
    for (k, h) in curvatures.iter().enumerate() {
        hl -= h * lambda[k];
    }
    let hessian = reduced_stability(f, theta, &set.limits, &jac, &hl);
    let distal = m - 1;
    let grasp = match contacts.as_slice() {
        [c] if matches!(c.candidate, Candidate::Profile(i) | Candidate::Corner(i) if i == distal) => {
            Grasp::Precision
        }
        _ => Grasp::Power,
    };
    Some(GeneralEquilibrium {
        y,
        angles: theta.to_vec(),
        contacts,
        limits,
        grasp,
        hessian,
        violations,
    })
}

/// Where each contact of `contacts` lies, the object at O = (x, y) in the finger's own frame
/// (mm along the phalanx from its joint; the palm's L0), pushing `beyond_tip` to `violations`
/// when a profile contact lies past the profile's far end; `None` when one lies behind its joint
/// (no equilibrium in the physical domain).
pub(crate) fn contact_positions(
    f: &GeneralDesign,
    contacts: &[Candidate],
    joints: &[P2<f64>],
    phis: &[f64],
    o: P2<f64>,
    violations: &mut Vec<String>,
) -> Option<Vec<f64>> {
    let mut positions = Vec::new();
    for &c in contacts {
        let pos = match c {
            Candidate::Palm => f.l0,
            Candidate::Corner(i) => f.phalanges[i].corner().0,
            Candidate::Profile(i) => {
                let p = &f.phalanges[i];
                let (s, psi) = profile_position_at(f, i, joints[i], phis[i], o);
                let ahead = match psi {
                    Some(psi) => psi > 0.0 && psi < PI,
                    None => s > 0.0,
                };
                if !ahead {
                    return None;
                }
                let beyond = match (psi, p.end_angle()) {
                    (Some(psi), Some(end)) => psi > end,
                    _ => s > p.length,
                };
                if beyond && !violations.iter().any(|v| v == "beyond_tip") {
                    violations.push("beyond_tip".to_string());
                }
                s
            }
        };
        positions.push(pos);
    }
    Some(positions)
}

/// The violations of one finger's placement at θ with the object at O = (x, y) in its own frame,
/// `contacts` touching and the joints `limited` on a bound: `exceeds_limit` (another joint past a
/// bound), `finger_below_palm`, `penetrates_palm`, `penetrates_profile_N`, `penetrates_corner_N`.
pub(crate) fn placement_violations(
    f: &GeneralDesign,
    contacts: &[Candidate],
    limited: &[usize],
    theta: &[f64],
    o: P2<f64>,
    violations: &mut Vec<String>,
) {
    let m = f.m();
    let [x, y] = o;
    let (joints, phis) = chain(f, theta);
    for (j, p) in f.phalanges.iter().enumerate() {
        if limited.contains(&j) {
            continue;
        }
        let t = theta[j];
        if p.max.is_some_and(|b| t > b + 1e-12) || p.min.is_some_and(|b| t < b - 1e-12) {
            violations.push("exceeds_limit".to_string());
        }
    }
    // No penetration elsewhere.
    let tol = 1e-7 * (1.0 + f.robj);
    // The finger stays above the palm: no joint and no end corner below y = 0 (θ1 in (0, π)
    // keeps the proximal phalanx there; a curled distal chain can pass below).
    let below = joints.iter().skip(1).any(|j| j[1] < -tol)
        || (0..m).any(|i| corner_point(&f.phalanges[i], &joints[i], &phis[i])[1] < -tol);
    if below {
        violations.push("finger_below_palm".to_string());
    }
    if !contacts.contains(&Candidate::Palm) && y < f.robj - tol {
        violations.push("penetrates_palm".to_string());
    }
    for i in 0..m {
        if !contacts.contains(&Candidate::Profile(i))
            && profile_distance_at(f, i, joints[i], phis[i], o) < f.robj - tol
        {
            violations.push(format!("penetrates_profile_{}", i + 1));
        }
        if !contacts.contains(&Candidate::Corner(i)) {
            let e = corner_point(&f.phalanges[i], &joints[i], &phis[i]);
            if (e[0] - x).hypot(e[1] - y) < f.robj - tol {
                violations.push(format!("penetrates_corner_{}", i + 1));
            }
        }
    }
}

/// An orthonormal basis (columns) of the null space of `jac` (r × n).
pub(crate) fn tangent_basis(jac: &DMatrix<f64>) -> DMatrix<f64> {
    let n = jac.ncols();
    if jac.nrows() == 0 {
        return DMatrix::identity(n, n);
    }
    let jjt = jac * jac.transpose();
    let proj = match jjt.clone().try_inverse() {
        Some(inv) => DMatrix::identity(n, n) - jac.transpose() * inv * jac,
        None => match jac.clone().pseudo_inverse(1e-12) {
            Ok(pinv) => DMatrix::identity(n, n) - pinv * jac,
            Err(_) => DMatrix::identity(n, n),
        },
    };
    let eig = proj.symmetric_eigen();
    let cols: Vec<DVector<f64>> = (0..n)
        .filter(|&k| eig.eigenvalues[k] > 0.5)
        .map(|k| eig.eigenvectors.column(k).into_owned())
        .collect();
    if cols.is_empty() {
        DMatrix::zeros(n, 0)
    } else {
        DMatrix::from_columns(&cols)
    }
}

/// The reduced Hessian `h` analysed: eigenvalues and definiteness.
pub(crate) fn analyse(h: &DMatrix<f64>) -> Hessian {
    fn fixed<const N: usize>(h: &DMatrix<f64>) -> Hessian {
        Hessian::from_matrix(SMatrix::<f64, N, N>::from_fn(|a, b| h[(a, b)]))
    }
    match h.nrows() {
        0 => Hessian {
            matrix: DMatrix::zeros(0, 0),
            eigenvalues: vec![],
            stiffness: f64::INFINITY,
            stability: Stability::Stable,
        },
        1 => fixed::<1>(h),
        2 => fixed::<2>(h),
        3 => fixed::<3>(h),
        4 => fixed::<4>(h),
        5 => fixed::<5>(h),
        6 => fixed::<6>(h),
        _ => fixed::<7>(h),
    }
}

/// Stability from the Hessian of the Lagrangian `hl` reduced to the null space of `jac`. At a
/// joint angle on a point of a torque table, V is only C¹: the reduced Hessian is formed with the
/// slope on either side, and the equilibrium is stable (unstable) only if both say so, neutral
/// otherwise.
fn reduced_stability(
    f: &GeneralDesign,
    theta: &[f64],
    limits: &[(usize, BoundKind)],
    jac: &DMatrix<f64>,
    hl: &DMatrix<f64>,
) -> Hessian {
    let z = tangent_basis(jac);
    let reduce = |h: &DMatrix<f64>| {
        let r = z.transpose() * h * &z;
        (&r + r.transpose()) * 0.5
    };
    let base = analyse(&reduce(hl));
    let crate::general::design::Actuation::Tables(tables) = &f.actuation else {
        return base;
    };
    let mut alt = hl.clone();
    let mut kinked = false;
    for (j, t) in tables.iter().enumerate() {
        if limits.iter().any(|l| l.0 == j) {
            continue;
        }
        if let Some(&(point, _)) = t.points.iter().find(|p| (p.0 - theta[j]).abs() < 1e-9) {
            let (_, left, right) = table_torque(t, point);
            // The energy's second derivative used the segment the angle fell in: the one ending
            // at the point when θ <= point, the one starting there otherwise.
            let (used, other) = if theta[j] <= point {
                (left, right)
            } else {
                (right, left)
            };
            alt[(j, j)] += other - used;
            kinked = true;
        }
    }
    if !kinked {
        return base;
    }
    let other = analyse(&reduce(&alt));
    if base.stability == other.stability {
        base
    } else {
        Hessian {
            stability: Stability::Neutral,
            ..base
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::finger::design::Design;

    /// The paper's finger (straight proximal phalanx of zero thickness) with its proximal end
    /// corner and its distal arc touching: the corner is the distal joint J2, so the distal
    /// elimination's margin is flagged constant, and sampled along Y (both branches of the
    /// proximal elimination, wherever it holds) it equals the geometric constant
    /// Robj² |c|² - ((R - Robj)² - |c|² - Robj²)² / 4 with c = (0, -(R + d)) the arc's centre in
    /// the distal frame (|J2 - O| = Robj on the manifold), to 1e-9 relative.
    #[test]
    fn a_contact_at_the_corner_on_the_next_joint_makes_the_next_margin_constant() {
        let f = GeneralDesign::from_paper(&Design::default());
        let set = ActiveSet {
            contacts: vec![Candidate::Corner(0), Candidate::Profile(1)],
            limits: vec![],
        };
        let plan = plan(&f, &set).unwrap();
        assert_eq!(plan.constant, vec![false, true]);
        let d = &f.phalanges[1];
        let Profile::Arc { radius } = d.profile else {
            panic!("the paper's distal phalanx is an arc");
        };
        let c2 = (radius + d.thickness).powi(2);
        let r2 = (radius - f.robj).powi(2);
        let o2 = f.robj * f.robj;
        let expected = o2 * c2 - 0.25 * (r2 - c2 - o2).powi(2);
        let (lo, hi) = (f.robj, y_top(&f));
        let mut seen = 0;
        for branches in 0..2u32 {
            for k in 0..=400 {
                let y = lo + (hi - lo) * k as f64 / 400.0;
                if let Some(m) = margin_along(&f, &plan, branches, 1, |x| vec![x], y) {
                    assert!(
                        (m[0] - expected).abs() <= 1e-9 * expected.abs(),
                        "Y {y}: margin {} vs {expected}",
                        m[0]
                    );
                    seen += 1;
                }
            }
        }
        assert!(
            seen > 50,
            "only {seen} points on the proximal corner's manifold"
        );
        // With a proximal phalanx of some thickness the corner is off the joint: not flagged.
        let mut thick = f.clone();
        thick.phalanges[0].thickness = 2.0;
        assert_eq!(plan_of(&thick, &set).constant, vec![false, false]);
    }

    fn plan_of(f: &GeneralDesign, set: &ActiveSet) -> Plan {
        plan(f, set).unwrap()
    }
}
