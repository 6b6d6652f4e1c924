//! The gripper of two general fingers (issue 9, item 3; GENERAL.md): a left and a right finger,
//! each of its own design (any M, any actuation), holding one disc free in X and Y (Section IV.B
//! generalised).
//!
//! Frame (GENERAL.md): the left finger is the general finger of GENERAL.md, proximal joint at
//! (-L0, 0); the right finger is the mirror image of its own design in x = 0. Each finger is
//! evaluated in its own frame, where it is a left finger: the object at O = (X, Y) is at (X, Y)
//! for the left finger and at (-X, Y) for the right one ([`crate::general::model::gap_at`]).
//!
//! Coordinates z = (θL1..θLM, θR1..θRM', X, Y); V(z) = V_left(θL) + V_right(θR) (Eq. 18 for each
//! finger; V does not depend on O). The constraints are every contact of each finger with the
//! object (profiles, end corners), the palm (Y = Robj) and the joint bounds. An equilibrium is a
//! KKT point of V on these constraints: ∇V = Σ λa ∇ga over the active set, contact forces λ > 0
//! (the object's balance, Σ contact forces on the object = 0, is the X and Y rows of that
//! equation), limit reactions of the right sign, no penetration of any other part of either
//! finger or the palm. Stability: the Hessian of the Lagrangian reduced to the tangent space of
//! the active constraints (eigenvalues); the object's 2-D stability is stated separately by the
//! 2×2 Schur complement of the KKT matrix onto (X, Y), the object's stiffness matrix with both
//! fingers relaxed ([`GeneralGripperEquilibrium::object_stiffness`]).
//!
//! # The search
//! Formulation: a 2-D search over the object's position O = (X, Y) with both fingers relaxed
//! there ([`crate::general::pullout::relax_at`]): at every point of a grid over X between the
//! proximal joints and Y from the palm (Robj) to above the fingers' reach, each finger is relaxed
//! with the object held, from its open configuration and from the configurations its neighbour
//! on the same grid row reached (continuation along X), then from those its neighbours in the
//! same column reached (continuation along Y, down to the palm and back up: the configurations a
//! finger reaches while the object is pushed toward the palm), which gives each finger's
//! branches of local minima there with their active sets and contact forces. Each pair of a left
//! and a right branch gives the total force the fingers put on the object, F(O). At a grid point
//! where |F| of a pair of branches is no larger than at the grid neighbours that carry branches
//! of the same active sets (a local minimum of |F| along the branch), or where the active set
//! changes at a neighbour, the point seeds Newton's method on the whole KKT system (both
//! fingers' joints, X, Y and the multipliers, the active set fixed). The palm's active sets are
//! searched the same way on the palm's row (Y = Robj), where the palm balances any Fy: a local
//! minimum of |Fx| along X seeds the active set with the palm added. Each finger's symmetric equilibria
//! ([`crate::general::find_general_equilibria`], object at (0, Y)) seed it as well, the left's
//! paired with the right's. Every converged point is then checked on the full KKT system
//! ([`GeneralGripperEquilibrium`]).
//!
//! What this finds: every equilibrium at which each finger, with the object held, is at a local
//! minimum of its energy (every stable equilibrium is one: a positive definite reduced Hessian
//! stays positive definite on the subspace dO = 0), whatever the object's stiffness (both
//! stable and unstable grasps), and the symmetric ones of identical fingers. An equilibrium at
//! which one finger with the object held is at a saddle is found only from the symmetric seeds
//! or when Newton reaches it from a neighbouring seed: that is the limit of this search. The
//! tests check it against the symmetric solver, the paper-form gripper's independent
//! curve-pairing search and a dense brute-force scan.
//!
//! Units: mm, N, rad; energy N·mm.

use nalgebra::{DMatrix, DVector};
use rayon::prelude::*;

use crate::error::{Error, Origin, Result};
use crate::finger::stability::{Hessian, Stability};
use crate::general::design::{GeneralDesign, RawGeneral};
use crate::general::equilibria::{
    BoundKind, Contact, Grasp, Limit, analyse, contact_positions, find_general_equilibria,
    placement_violations, tangent_basis, torques,
};
use crate::general::model::{Candidate, chain, gap_jet};
use crate::general::pullout::{Active, Relaxed, Stop, open_configuration, relax_at};
use crate::gripper::{Gripper, Side};

/// A gripper of two general fingers holding one disc of radius Robj (mm), common to both.
#[derive(Debug, Clone, PartialEq)]
pub struct GeneralGripper {
    left: GeneralDesign,
    right: GeneralDesign,
}

impl GeneralGripper {
    /// A gripper of two checked general designs; fails when they disagree on Robj (both fingers
    /// hold the same object). The error names the right finger's value (from `right_origin`).
    pub fn try_new(
        left: GeneralDesign,
        right: GeneralDesign,
        right_origin: Origin,
    ) -> Result<GeneralGripper> {
        let (a, b) = (left.robj, right.robj);
        if (a - b).abs() > 1e-12 * a.max(b) {
            return Err(Error::InvalidGeneral {
                key: "Robj".into(),
                value: b.to_string().into(),
                origin: right_origin,
                reason: format!(
                    "of the right finger must equal the left finger's Robj = {a}: both fingers hold the same object"
                ),
            });
        }
        Ok(GeneralGripper { left, right })
    }

    /// A gripper from two raw general designs (checked here), the Robj mismatch named at the
    /// right design's Robj.
    pub fn from_raws(left: &RawGeneral, right: &RawGeneral) -> Result<GeneralGripper> {
        let origin = right
            .robj
            .as_ref()
            .map_or(Origin::Program, |r| r.origin.clone());
        GeneralGripper::try_new(
            GeneralDesign::try_from(left)?,
            GeneralDesign::try_from(right)?,
            origin,
        )
    }

    /// The paper-form gripper's two fingers in the general form ([`GeneralDesign::from_paper`]).
    pub fn from_paper(g: &Gripper) -> GeneralGripper {
        GeneralGripper {
            left: GeneralDesign::from_paper(g.left()),
            right: GeneralDesign::from_paper(g.right()),
        }
    }

    /// One finger's design (the right one in its own, mirrored, frame).
    pub fn finger(&self, side: Side) -> &GeneralDesign {
        match side {
            Side::Left => &self.left,
            Side::Right => &self.right,
        }
    }

    /// The object's radius Robj (mm).
    pub fn robj(&self) -> f64 {
        self.left.robj
    }

    /// The number of coordinates: both fingers' joints, X, Y.
    fn dim(&self) -> usize {
        self.left.m() + self.right.m() + 2
    }

    /// The offset of a finger's joints in z.
    fn offset(&self, side: Side) -> usize {
        match side {
            Side::Left => 0,
            Side::Right => self.left.m(),
        }
    }

    /// A length scale (mm): the distance between the proximal joints plus both fingers' reach.
    fn scale(&self) -> f64 {
        self.left.l0 + self.right.l0 + self.left.reach() + self.right.reach()
    }
}

/// A constraint of the gripper that can be active.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum GripperConstraint {
    /// A profile or end corner of one finger touches the object.
    Contact(Side, Candidate),
    /// The object rests on the palm, Y = Robj.
    Palm,
    /// A joint (0-based) of one finger rests on a bound.
    Bound(Side, usize, BoundKind),
}

/// One finger at a gripper equilibrium, in its own frame.
#[derive(Debug, Clone, PartialEq)]
pub struct GeneralFingerAt {
    /// Which finger.
    pub side: Side,
    /// θ1..θM (rad), in the finger's own frame (the right finger's mirrored).
    pub angles: Vec<f64>,
    /// Its active contacts: where along the phalanx (mm from its joint) and the force (N).
    pub contacts: Vec<Contact>,
    /// Its joints on a bound, with the reaction (N·mm, positive when pressing).
    pub limits: Vec<Limit>,
    /// Precision (the distal phalanx the only contact) or power; `None` without a contact.
    pub grasp: Option<Grasp>,
}

/// One equilibrium of the general gripper.
#[derive(Debug, Clone, PartialEq)]
pub struct GeneralGripperEquilibrium {
    /// The object's centre X (mm); 0 on the line of symmetry.
    pub x: f64,
    /// The object's centre Y (mm).
    pub y: f64,
    /// The left finger, then the right one.
    pub fingers: [GeneralFingerAt; 2],
    /// The palm's force on the object (N) when it touches.
    pub palm: Option<f64>,
    /// The Hessian of the Lagrangian in z reduced to the tangent space of the active constraints
    /// (orthonormal basis) and what it says: stable iff positive definite.
    pub hessian: Hessian,
    /// The object's 2×2 stiffness matrix in (X, Y) with both fingers relaxed (N/mm): the Schur
    /// complement of the KKT matrix onto (X, Y), d²V*/dO² with V*(O) the energy with the object
    /// held. `None` where the object's position is fixed by the constraints (the palm), where the
    /// fingers' constraints do not determine them with the object held.
    pub object_stiffness: Option<[[f64; 2]; 2]>,
    /// Why this is not a valid grasp (empty when it is one): the single-finger vocabulary
    /// (`beyond_tip`, `tensile_contact`, `leaves_limit`, `exceeds_limit`, `penetrates_palm`,
    /// `penetrates_profile_N`, `penetrates_corner_N`, `finger_below_palm`), each prefixed by
    /// the finger (`left:`, `right:`) where it is one finger's; `tensile_palm`.
    pub violations: Vec<String>,
}

impl GeneralGripperEquilibrium {
    /// No violation.
    pub fn valid(&self) -> bool {
        self.violations.is_empty()
    }

    /// Positive definite reduced Hessian.
    pub fn stable(&self) -> bool {
        self.hessian.stability == Stability::Stable
    }

    /// One finger.
    pub fn finger(&self, side: Side) -> &GeneralFingerAt {
        match side {
            Side::Left => &self.fingers[0],
            Side::Right => &self.fingers[1],
        }
    }

    /// The eigenvalues of [`Self::object_stiffness`] (N/mm), ascending.
    pub fn object_eigenvalues(&self) -> Option<[f64; 2]> {
        let s = self.object_stiffness?;
        let m = nalgebra::Matrix2::new(s[0][0], s[0][1], s[1][0], s[1][1]);
        let e = m.symmetric_eigenvalues();
        let (a, b) = (e[0].min(e[1]), e[0].max(e[1]));
        Some([a, b])
    }
}

/// The value and the gradient and Hessian in z of one constraint (>= 0 when satisfied).
pub(crate) fn constraint_jet(
    g: &GeneralGripper,
    c: GripperConstraint,
    z: &[f64],
) -> Option<(f64, DVector<f64>, DMatrix<f64>)> {
    let n = g.dim();
    let (ix, iy) = (n - 2, n - 1);
    match c {
        GripperConstraint::Palm => {
            let mut grad = DVector::zeros(n);
            grad[iy] = 1.0;
            Some((z[iy] - g.robj(), grad, DMatrix::zeros(n, n)))
        }
        GripperConstraint::Bound(side, j, kind) => {
            let f = g.finger(side);
            let k = g.offset(side) + j;
            let p = &f.phalanges[j];
            let mut grad = DVector::zeros(n);
            let value = match kind {
                BoundKind::Max => {
                    grad[k] = -1.0;
                    p.max? - z[k]
                }
                BoundKind::Min => {
                    grad[k] = 1.0;
                    z[k] - p.min?
                }
            };
            Some((value, grad, DMatrix::zeros(n, n)))
        }
        GripperConstraint::Contact(side, cand) => {
            let f = g.finger(side);
            let m = f.m();
            let o = g.offset(side);
            let sx = side.sign();
            let theta = &z[o..o + m];
            let (value, gl, hl) = gap_jet(f, cand, theta, sx * z[ix], z[iy])?;
            // Local coordinates (θ, x_local, y) map onto z with x_local = sign · X.
            let map = |k: usize| -> (usize, f64) {
                if k < m {
                    (o + k, 1.0)
                } else if k == m {
                    (ix, sx)
                } else {
                    (iy, 1.0)
                }
            };
            let mut grad = DVector::zeros(n);
            let mut hess = DMatrix::zeros(n, n);
            for a in 0..m + 2 {
                let (ia, sa) = map(a);
                grad[ia] += sa * gl[a];
                for b in 0..m + 2 {
                    let (ib, sb) = map(b);
                    hess[(ia, ib)] += sa * sb * hl[(a, b)];
                }
            }
            Some((value, grad, hess))
        }
    }
}

/// ∇V and the (diagonal) Hessian of V in z: each finger's torques; zero in X and Y.
fn energy_jet(g: &GeneralGripper, z: &[f64]) -> Option<(DVector<f64>, DMatrix<f64>)> {
    let n = g.dim();
    let mut grad = DVector::zeros(n);
    let mut hess = DMatrix::zeros(n, n);
    for side in Side::BOTH {
        let f = g.finger(side);
        let o = g.offset(side);
        let (t, c) = torques(f, &z[o..o + f.m()])?;
        for k in 0..f.m() {
            grad[o + k] = t[k];
            hess[(o + k, o + k)] = c[k];
        }
    }
    Some((grad, hess))
}

/// Newton's method on the KKT system of the active set `active` (z and the multipliers), from
/// `z0` and `l0`: ∇V - Σ λa ∇ga = 0, ga = 0. `None` when it does not converge.
fn newton(
    g: &GeneralGripper,
    active: &[GripperConstraint],
    z0: &[f64],
    l0: &[f64],
) -> Option<Vec<f64>> {
    let n = g.dim();
    let k = active.len();
    let mut z = DVector::from_column_slice(z0);
    let mut lambda = DVector::from_column_slice(l0);
    let scale = g.scale();
    for _ in 0..80 {
        let (gv, hv) = energy_jet(g, z.as_slice())?;
        let mut r = DVector::zeros(n + k);
        let mut jm = DMatrix::zeros(n + k, n + k);
        let mut hl = hv;
        let mut grad_l = gv.clone();
        for (a, &c) in active.iter().enumerate() {
            let (v, gr, h) = constraint_jet(g, c, z.as_slice())?;
            grad_l -= &gr * lambda[a];
            hl -= &h * lambda[a];
            r[n + a] = v;
            for b in 0..n {
                jm[(b, n + a)] = -gr[b];
                jm[(n + a, b)] = gr[b];
            }
        }
        r.rows_mut(0, n).copy_from(&grad_l);
        jm.view_mut((0, 0), (n, n)).copy_from(&hl);
        let force = 1.0 + gv.norm();
        if r.rows(0, n).norm() < 1e-10 * force && r.rows(n, k).norm() < 1e-11 * scale {
            return Some(z.iter().copied().collect());
        }
        let mut step = jm.lu().solve(&(-&r))?;
        // Keep each step within a trust region: 0.2 rad per joint, 2% of the scale in X, Y.
        let mut shrink: f64 = 1.0;
        for b in 0..n {
            let limit = if b < n - 2 { 0.2 } else { 0.02 * scale };
            if step[b].abs() > limit {
                shrink = shrink.min(limit / step[b].abs());
            }
        }
        step *= shrink;
        z += step.rows(0, n);
        lambda += step.rows(n, k);
        if !z.iter().all(|v| v.is_finite()) {
            return None;
        }
        // Far out of the domain: give up.
        if !(z[n - 1] > 0.0 && z[n - 1] < 2.0 * scale && z[n - 2].abs() < scale) {
            return None;
        }
    }
    None
}

/// Check a KKT point of the active set on the full system and build the equilibrium; `None`
/// where it is no equilibrium in the physical domain (θ1 outside (0, π), a contact behind its
/// joint, the KKT residual not small).
fn classify(
    g: &GeneralGripper,
    active: &[GripperConstraint],
    z: &[f64],
) -> Option<GeneralGripperEquilibrium> {
    let n = g.dim();
    let (x, y) = (z[n - 2], z[n - 1]);
    let palm = active.contains(&GripperConstraint::Palm);
    let mut violations: Vec<String> = Vec::new();
    let mut per_finger_positions = Vec::new();
    for side in Side::BOTH {
        let f = g.finger(side);
        let o = g.offset(side);
        let theta = &z[o..o + f.m()];
        if !(theta[0] > 0.0 && theta[0] < std::f64::consts::PI)
            || theta
                .iter()
                .any(|t| !(t.abs() < std::f64::consts::PI + 1e-12))
        {
            return None;
        }
        // A joint past one of its bounds is outside the physical domain (the symmetric solver
        // searches within the bounds only): no equilibrium.
        let past = f.phalanges.iter().zip(theta).any(|(p, &t)| {
            p.max.is_some_and(|b| t > b + 1e-9) || p.min.is_some_and(|b| t < b - 1e-9)
        });
        if past {
            return None;
        }
        let contacts: Vec<Candidate> = active
            .iter()
            .filter_map(|c| match c {
                GripperConstraint::Contact(s, cand) if *s == side => Some(*cand),
                _ => None,
            })
            .collect();
        let (joints, phis) = chain(f, theta);
        let mut v = Vec::new();
        let pos = contact_positions(f, &contacts, &joints, &phis, [side.sign() * x, y], &mut v)?;
        let limited: Vec<usize> = active
            .iter()
            .filter_map(|c| match c {
                GripperConstraint::Bound(s, j, _) if *s == side => Some(*j),
                _ => None,
            })
            .collect();
        let mut with_palm = contacts.clone();
        if palm {
            with_palm.push(Candidate::Palm);
        }
        placement_violations(f, &with_palm, &limited, theta, [side.sign() * x, y], &mut v);
        for s in v {
            let s = if s == "penetrates_palm" {
                s
            } else {
                format!("{side}:{s}")
            };
            if !violations.contains(&s) {
                violations.push(s);
            }
        }
        per_finger_positions.push((contacts, pos));
    }
    // Multipliers from ∇V = Jᵀλ (least squares) and the residual.
    let (gv, hv) = energy_jet(g, z)?;
    let mut rows = Vec::with_capacity(active.len());
    let mut hl = hv;
    let mut jets = Vec::with_capacity(active.len());
    for &c in active {
        let jet = constraint_jet(g, c, z)?;
        rows.push(jet.1.clone());
        jets.push(jet);
    }
    let r = rows.len();
    let jac = DMatrix::from_fn(r, n, |a, b| rows[a][b]);
    let lambda = if r == 0 {
        DVector::zeros(0)
    } else {
        jac.transpose().svd(true, true).solve(&gv, 1e-14).ok()?
    };
    let residual = (&gv - jac.transpose() * &lambda).norm();
    if !(residual <= 1e-6 * (1.0 + gv.norm())) {
        return None;
    }
    for (a, jet) in jets.iter().enumerate() {
        hl -= &jet.2 * lambda[a];
    }
    let scale = 1e-9 * (1.0 + gv.norm());
    let mut palm_force = None;
    let mut fingers = Vec::new();
    for (s, side) in Side::BOTH.into_iter().enumerate() {
        let f = g.finger(side);
        let o = g.offset(side);
        let (cands, positions) = &per_finger_positions[s];
        let mut contacts = Vec::new();
        let mut limits = Vec::new();
        for (a, &c) in active.iter().enumerate() {
            match c {
                GripperConstraint::Contact(sd, cand) if sd == side => {
                    let k = cands.iter().position(|x| *x == cand)?;
                    contacts.push(Contact {
                        candidate: cand,
                        position: positions[k],
                        force: lambda[a],
                    });
                }
                GripperConstraint::Bound(sd, joint, bound) if sd == side => limits.push(Limit {
                    joint,
                    bound,
                    multiplier: lambda[a],
                }),
                GripperConstraint::Palm if s == 0 => palm_force = Some(lambda[a]),
                _ => {}
            }
        }
        let mut own = Vec::new();
        if contacts.iter().any(|c| !(c.force > 0.0)) {
            own.push("tensile_contact");
        }
        if limits.iter().any(|l| l.multiplier < -scale) {
            own.push("leaves_limit");
        }
        for v in own {
            let v = format!("{side}:{v}");
            if !violations.contains(&v) {
                violations.push(v);
            }
        }
        let distal = f.m() - 1;
        let grasp = match contacts.as_slice() {
            [] => None,
            [c] if matches!(c.candidate, Candidate::Profile(i) | Candidate::Corner(i) if i == distal) => {
                Some(Grasp::Precision)
            }
            _ => Some(Grasp::Power),
        };
        fingers.push(GeneralFingerAt {
            side,
            angles: z[o..o + f.m()].to_vec(),
            contacts,
            limits,
            grasp,
        });
    }
    if palm_force.is_some_and(|p| !(p > 0.0)) {
        violations.push("tensile_palm".to_string());
    }
    let basis = tangent_basis(&jac);
    let reduced = basis.transpose() * &hl * &basis;
    let hessian = analyse(&((&reduced + reduced.transpose()) * 0.5));
    let object_stiffness = schur_onto_object(&hl, &jac);
    let [left, right]: [GeneralFingerAt; 2] = fingers.try_into().ok()?;
    Some(GeneralGripperEquilibrium {
        x,
        y,
        fingers: [left, right],
        palm: palm_force,
        hessian,
        object_stiffness,
        violations,
    })
}

/// The 2×2 Schur complement of the KKT matrix [[H, -Jᵀ], [J, 0]] onto the last two coordinates
/// (X, Y): S = H_OO + H_Oθ Xθ - J_Oᵀ Xλ with [[H_θθ, -J_θᵀ], [J_θ, 0]] [Xθ; Xλ] = -[H_θO; J_O],
/// the object's stiffness with the fingers relaxed on their active constraints. `None` when the
/// system with the object held is singular.
pub(crate) fn schur_onto_object(h: &DMatrix<f64>, jac: &DMatrix<f64>) -> Option<[[f64; 2]; 2]> {
    let n = h.nrows();
    let q = n - 2;
    let k = jac.nrows();
    let mut a = DMatrix::zeros(q + k, q + k);
    a.view_mut((0, 0), (q, q))
        .copy_from(&h.view((0, 0), (q, q)));
    for r in 0..k {
        for c in 0..q {
            a[(c, q + r)] = -jac[(r, c)];
            a[(q + r, c)] = jac[(r, c)];
        }
    }
    let mut b = DMatrix::zeros(q + k, 2);
    for c in 0..2 {
        for r in 0..q {
            b[(r, c)] = -h[(r, q + c)];
        }
        for r in 0..k {
            b[(q + r, c)] = -jac[(r, q + c)];
        }
    }
    let svd = a.clone().svd(true, true);
    let smax = svd.singular_values.max();
    let smin = svd.singular_values.min();
    if !(smin > 1e-10 * smax.max(1e-300)) {
        return None;
    }
    let xs = svd.solve(&b, 0.0).ok()?;
    let mut s = [[0.0; 2]; 2];
    for i in 0..2 {
        for j in 0..2 {
            let mut v = h[(q + i, q + j)];
            for r in 0..q {
                v += h[(q + i, r)] * xs[(r, j)];
            }
            for r in 0..k {
                v -= jac[(r, q + i)] * xs[(q + r, j)];
            }
            s[i][j] = v;
        }
    }
    let off = 0.5 * (s[0][1] + s[1][0]);
    s[0][1] = off;
    s[1][0] = off;
    Some(s)
}

/// The grid over the object's position: X between the proximal joints, Y from the palm to above
/// both fingers' reach.
#[derive(Debug, Clone, Copy)]
pub struct SearchGrid {
    /// Grid points along X.
    pub nx: usize,
    /// Grid points along Y.
    pub ny: usize,
}

impl Default for SearchGrid {
    fn default() -> Self {
        SearchGrid { nx: 31, ny: 31 }
    }
}

/// One finger's relaxed branch at one grid point.
#[derive(Debug, Clone)]
struct Branch {
    angles: Vec<f64>,
    active: Vec<(Active, f64)>,
    /// The label of its active set (sorted).
    label: Vec<GripperConstraint>,
}

fn branch_of(side: Side, r: &Relaxed) -> Branch {
    let mut label: Vec<GripperConstraint> = r
        .active
        .iter()
        .map(|(a, _)| match *a {
            Active::Contact(c) => GripperConstraint::Contact(side, c),
            Active::Bound(j, b) => GripperConstraint::Bound(side, j, b),
        })
        .collect();
    label.sort();
    Branch {
        angles: r.angles.clone(),
        active: r.active.clone(),
        label,
    }
}

/// Relax one finger with the object at the global (x, y) from `start` with `act` active, and
/// add the branch it reaches to `cell` unless it is there already (the same active set and
/// angles to 1e-6 rad).
fn add_branch(
    g: &GeneralGripper,
    side: Side,
    cell: &mut Vec<Branch>,
    start: &[f64],
    act: &[Active],
    x: f64,
    y: f64,
) {
    let r = relax_at(g.finger(side), [side.sign() * x, y], start, act, 3000);
    if r.stop != Stop::Converged {
        return;
    }
    let b = branch_of(side, &r);
    let dup = cell.iter().any(|o| {
        o.label == b.label
            && o.angles
                .iter()
                .zip(&b.angles)
                .all(|(p, q)| (p - q).abs() < 1e-6)
    });
    if !dup {
        cell.push(b);
    }
}

/// The starts a cell's branches give its neighbour: their angles and active sets.
fn starts_of(cell: &[Branch]) -> Vec<(Vec<f64>, Vec<Active>)> {
    cell.iter()
        .map(|b| (b.angles.clone(), b.active.iter().map(|a| a.0).collect()))
        .collect()
}

/// The force (N) one relaxed finger puts on the object, in the global frame.
fn object_force(g: &GeneralGripper, side: Side, b: &Branch, x: f64, y: f64) -> Option<[f64; 2]> {
    let f = g.finger(side);
    let mut out = [0.0, 0.0];
    for (a, l) in &b.active {
        if let Active::Contact(c) = a {
            let (_, gr, _) = gap_jet(f, *c, &b.angles, side.sign() * x, y)?;
            let m = f.m();
            out[0] += l * gr[m] * side.sign();
            out[1] += l * gr[m + 1];
        }
    }
    Some(out)
}

/// Every equilibrium of the general gripper on the default grid, by increasing Y then X.
pub fn find_general_gripper_equilibria(g: &GeneralGripper) -> Vec<GeneralGripperEquilibrium> {
    find_general_gripper_equilibria_on(g, SearchGrid::default())
}

/// Every equilibrium of the general gripper (see the module documentation), the object's grid
/// given.
pub fn find_general_gripper_equilibria_on(
    g: &GeneralGripper,
    grid: SearchGrid,
) -> Vec<GeneralGripperEquilibrium> {
    let (nx, ny) = (grid.nx.max(3), grid.ny.max(3));
    let robj = g.robj();
    let (xlo, xhi) = (-g.left.l0, g.right.l0);
    let ytop = g.left.reach().max(g.right.reach()) + 2.0 * robj;
    let xs: Vec<f64> = (0..nx)
        .map(|i| xlo + (xhi - xlo) * i as f64 / (nx - 1) as f64)
        .collect();
    // The first row a hair above the palm so the object is free there.
    let ys: Vec<f64> = (0..ny)
        .map(|j| robj * (1.0 + 1e-9) + (ytop - robj) * j as f64 / (ny - 1) as f64)
        .collect();
    // Each finger's branches on every grid point, rows in parallel: relaxed from the open
    // configuration, then continued along X in both directions (each point restarted from the
    // branches its neighbour reached), so that the search is the same for a mirrored gripper.
    let rows: Vec<Vec<[Vec<Branch>; 2]>> = ys
        .par_iter()
        .map(|&y| {
            let mut row: Vec<[Vec<Branch>; 2]> = vec![[Vec::new(), Vec::new()]; nx];
            for (s, side) in Side::BOTH.into_iter().enumerate() {
                let open = open_configuration(g.finger(side));
                for (i, &x) in xs.iter().enumerate() {
                    add_branch(g, side, &mut row[i][s], &open, &[], x, y);
                }
                let order: Vec<(usize, usize)> = (1..nx)
                    .map(|i| (i - 1, i))
                    .chain((1..nx).rev().map(|i| (i, i - 1)))
                    .collect();
                for (from, to) in order {
                    for (start, act) in starts_of(&row[from][s]) {
                        add_branch(g, side, &mut row[to][s], &start, &act, xs[to], y);
                    }
                }
            }
            row
        })
        .collect();
    // Then along Y, down and up every column: the configurations a finger reaches while the
    // object is pushed toward the palm (or pulled out) are branches too, the palm's row
    // included, searched as those found along X.
    let columns: Vec<Vec<[Vec<Branch>; 2]>> = (0..nx)
        .into_par_iter()
        .map(|i| {
            let mut col: Vec<[Vec<Branch>; 2]> = (0..ny).map(|j| rows[j][i].clone()).collect();
            for (s, side) in Side::BOTH.into_iter().enumerate() {
                let order: Vec<(usize, usize)> = (1..ny)
                    .rev()
                    .map(|j| (j, j - 1))
                    .chain((1..ny).map(|j| (j - 1, j)))
                    .collect();
                for (from, to) in order {
                    for (start, act) in starts_of(&col[from][s]) {
                        add_branch(g, side, &mut col[to][s], &start, &act, xs[i], ys[to]);
                    }
                }
            }
            col
        })
        .collect();
    let rows: Vec<Vec<[Vec<Branch>; 2]>> = (0..ny)
        .map(|j| (0..nx).map(|i| columns[i][j].clone()).collect())
        .collect();
    // Seeds: (z, active set, multipliers).
    type Seed = (Vec<f64>, Vec<GripperConstraint>, Vec<f64>);
    let mut seeds: Vec<Seed> = Vec::new();
    let pair_label = |a: &Branch, b: &Branch| {
        let mut l = a.label.clone();
        l.extend(b.label.iter().copied());
        l
    };
    // The total force both fingers' branches put on the object at grid point (j, i) (N).
    let residual = |j: usize, i: usize, a: &Branch, b: &Branch| -> Option<[f64; 2]> {
        let fl = object_force(g, Side::Left, a, xs[i], ys[j])?;
        let fr = object_force(g, Side::Right, b, xs[i], ys[j])?;
        Some([fl[0] + fr[0], fl[1] + fr[1]])
    };
    // The object's unbalance there: |F| free in X and Y, |Fx| on the palm.
    let unbalance = |f: [f64; 2], palm: bool| if palm { f[0].abs() } else { f[0].hypot(f[1]) };
    let best_at = |j: usize, i: usize, label: &[GripperConstraint], palm: bool| -> Option<f64> {
        let mut best: Option<f64> = None;
        for a in &rows[j][i][0] {
            for b in &rows[j][i][1] {
                if pair_label(a, b) == label
                    && let Some(r) = residual(j, i, a, b).map(|f| unbalance(f, palm))
                {
                    best = Some(best.map_or(r, |x: f64| x.min(r)));
                }
            }
        }
        best
    };
    // A pair of branches at (x, y) as a Newton seed: z, the active set and its multipliers.
    let seed_of = |a: &Branch, b: &Branch, x: f64, y: f64| -> Seed {
        let mut z = a.angles.clone();
        z.extend(&b.angles);
        z.push(x);
        z.push(y);
        let mut pairs: Vec<(GripperConstraint, f64)> = a
            .active
            .iter()
            .map(|(c, l)| (to_constraint(Side::Left, *c), *l))
            .chain(
                b.active
                    .iter()
                    .map(|(c, l)| (to_constraint(Side::Right, *c), *l)),
            )
            .collect();
        pairs.sort_by_key(|p| p.0);
        (
            z,
            pairs.iter().map(|p| p.0).collect(),
            pairs.iter().map(|p| p.1).collect(),
        )
    };
    let neighbours_2d = [(-1i64, 0i64), (1, 0), (0, -1), (0, 1)];
    for j in 0..ny {
        for i in 0..nx {
            for a in &rows[j][i][0] {
                for b in &rows[j][i][1] {
                    let label = pair_label(a, b);
                    let touches = |b: &Branch| {
                        b.label
                            .iter()
                            .any(|c| matches!(c, GripperConstraint::Contact(..)))
                    };
                    // Both fingers must touch, except on the palm's row (the palm may balance one).
                    if !(touches(a) && touches(b) || j == 0 && (touches(a) || touches(b))) {
                        continue;
                    }
                    let (z, act, mult) = seed_of(a, b, xs[i], ys[j]);
                    // Free in X and Y: a local minimum of |F| over the grid neighbours with the
                    // same active sets.
                    let free_seed =
                        residual(j, i, a, b)
                            .map(|f| f[0].hypot(f[1]))
                            .is_some_and(|r| {
                                neighbours_2d.iter().all(|(dj, di)| {
                                    let (jj, ii) = (j as i64 + dj, i as i64 + di);
                                    jj < 0
                                        || ii < 0
                                        || jj >= ny as i64
                                        || ii >= nx as i64
                                        || best_at(jj as usize, ii as usize, &label, false)
                                            .is_none_or(|rn| rn >= r)
                                })
                            });
                    if free_seed {
                        seeds.push((z.clone(), act.clone(), mult.clone()));
                    }
                    // On the palm (Y = Robj, the palm's force balances any Fy): the same rule on
                    // the palm's row, a local minimum of |Fx| along X among the neighbours with
                    // the same active sets, which seeds the active set with the palm added.
                    // (The palm is also seeded where the free rule holds on its row, as before.)
                    let palm_seed = j == 0
                        && residual(j, i, a, b).map(|f| f[0].abs()).is_some_and(|r| {
                            [-1i64, 1].iter().all(|di| {
                                let ii = i as i64 + di;
                                ii < 0
                                    || ii >= nx as i64
                                    || best_at(0, ii as usize, &label, true)
                                        .is_none_or(|rn| rn >= r)
                            })
                        });
                    if palm_seed || (j == 0 && free_seed) {
                        let mut act = act;
                        act.push(GripperConstraint::Palm);
                        let mut mult = mult;
                        let down = residual(j, i, a, b).map_or(0.0, |f| (-f[1]).max(0.0));
                        mult.push(down);
                        let mut z = z;
                        let n = z.len();
                        z[n - 1] = robj;
                        seeds.push((z, act, mult));
                    }
                }
            }
        }
    }
    // The symmetric equilibria of each finger, paired: each with its mirror image when both
    // fingers are alike (the gripper's equilibria on the line of symmetry), else the valid ones
    // of the left finger with the valid ones of the right.
    let sym = [
        find_general_equilibria(&g.left),
        find_general_equilibria(&g.right),
    ];
    let alike = g.left == g.right;
    let mut sym_pairs = Vec::new();
    for (ia, a) in sym[0].iter().enumerate() {
        for (ib, b) in sym[1].iter().enumerate() {
            if (alike && ia == ib) || (!alike && a.valid() && b.valid()) {
                sym_pairs.push((a, b));
            }
        }
    }
    for (a, b) in sym_pairs {
        {
            let mut z = a.angles.clone();
            z.extend(&b.angles);
            z.push(0.0);
            z.push(0.5 * (a.y + b.y));
            let mut pairs: Vec<(GripperConstraint, f64)> = Vec::new();
            for (side, e) in [(Side::Left, a), (Side::Right, b)] {
                for c in &e.contacts {
                    let k = if c.candidate == Candidate::Palm {
                        GripperConstraint::Palm
                    } else {
                        GripperConstraint::Contact(side, c.candidate)
                    };
                    if !pairs.iter().any(|p| p.0 == k) {
                        pairs.push((k, c.force));
                    }
                }
                for l in &e.limits {
                    pairs.push((
                        GripperConstraint::Bound(side, l.joint, l.bound),
                        l.multiplier,
                    ));
                }
            }
            pairs.sort_by_key(|p| p.0);
            seeds.push((
                z,
                pairs.iter().map(|p| p.0).collect(),
                pairs.iter().map(|p| p.1).collect(),
            ));
        }
    }
    let found: Vec<GeneralGripperEquilibrium> = seeds
        .par_iter()
        .filter_map(|(z, act, mult)| {
            let z = newton(g, act, z, mult)?;
            classify(g, act, &z)
        })
        .collect();
    let scale = g.scale();
    let mut out: Vec<GeneralGripperEquilibrium> = Vec::new();
    for e in found {
        let dup = out.iter().any(|o| same(o, &e, scale));
        if !dup {
            out.push(e);
        }
    }
    out.sort_by(|a, b| a.y.total_cmp(&b.y).then(a.x.total_cmp(&b.x)));
    out
}

fn to_constraint(side: Side, a: Active) -> GripperConstraint {
    match a {
        Active::Contact(c) => GripperConstraint::Contact(side, c),
        Active::Bound(j, b) => GripperConstraint::Bound(side, j, b),
    }
}

/// The same equilibrium: the same point within 1e-8 of the scale and the same angles.
fn same(a: &GeneralGripperEquilibrium, b: &GeneralGripperEquilibrium, scale: f64) -> bool {
    (a.x - b.x).abs() < 1e-8 * scale
        && (a.y - b.y).abs() < 1e-8 * scale
        && a.fingers.iter().zip(&b.fingers).all(|(p, q)| {
            p.angles
                .iter()
                .zip(&q.angles)
                .all(|(s, t)| (s - t).abs() < 1e-8)
        })
}
