//! The quasi-static pull-out experiment (Section II.D) for general fingers (issue 9, item 4): the
//! object is moved along the line of symmetry and at each position the finger relaxes to the
//! local minimum of V it reaches from where it was, with the contact switching between profiles,
//! end corners and joint bounds on the way.
//!
//! At a fixed Y the finger's coordinates are θ1..θM and the constraints are the gaps of every
//! profile and end corner (GENERAL.md: no penetration) and the joint bounds. The relaxation is an
//! active-set descent: on the manifold of the active constraints, a Newton step where the
//! reduced Hessian of the Lagrangian is positive definite and a steepest-descent step otherwise,
//! each within a trust radius; a step that would make another candidate overlap the object stops
//! where it touches and adds it; at a stationary point a constraint whose multiplier pulls is
//! released, and a saddle is left along its negative curvature. It stops at a point that
//! satisfies the KKT conditions with a positive semidefinite reduced Hessian.
//!
//! By the envelope theorem the force on the object is dV*/dY = -Σ λc ∂gc/∂Y over the active
//! contacts (N; positive when the finger pulls the object back toward the palm, as Fobj,y of
//! Figs. 7-9).

use nalgebra::{DMatrix, DVector};
use serde::Serialize;

use crate::analyses::pullout::{Crossing, PulloutOptions};
use crate::error::{Error, Result};
use crate::general::design::GeneralDesign;
use crate::general::equilibria::{BoundKind, tangent_basis, torques};
use crate::general::model::{
    Candidate, P2, chain, corner_point, energy, gap_at, gap_jet, joint_domain, profile_distance_at,
    profile_position, profile_position_at,
};

/// A constraint that can hold during the relaxation.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Active {
    /// A profile or an end corner touches the object.
    Contact(Candidate),
    /// A joint (0-based) rests on a bound.
    Bound(usize, BoundKind),
}

/// Why a relaxation stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Stop {
    /// At a KKT point with a positive semidefinite reduced Hessian: a local minimum.
    Converged,
    /// The iteration limit was reached first; the configuration is the last iterate.
    MaxIterations,
    /// The energy or a constraint could not be evaluated (NaN, a linkage that does not
    /// assemble).
    Undefined,
}

/// The finger relaxed at one object position.
#[derive(Debug, Clone, PartialEq)]
pub struct Relaxed {
    /// θ1..θM (rad).
    pub angles: Vec<f64>,
    /// The active constraints with their multipliers: contact forces (N) and bound reactions
    /// (N·mm), positive when pressing.
    pub active: Vec<(Active, f64)>,
    /// V (N·mm).
    pub energy: f64,
    /// dV*/dY (N).
    pub force: f64,
    /// Why the relaxation stopped.
    pub stop: Stop,
}

impl Relaxed {
    /// The candidates touching the object.
    pub fn touching(&self) -> Vec<Candidate> {
        self.active
            .iter()
            .filter_map(|(a, _)| match a {
                Active::Contact(c) => Some(*c),
                Active::Bound(..) => None,
            })
            .collect()
    }
}

const MAX_STEP: f64 = 0.05;
/// The largest object travel (mm) between two relaxations of a run.
const MAX_TRAVEL: f64 = 0.5;
const TOL: f64 = 1e-10;

/// How far an inactive candidate is from touching the object (mm; negative when it overlaps),
/// as a constraint the relaxation can hold: a corner's distance minus Robj; a profile's own gap
/// where the object faces its inside (the foot within the profile, the centre not past the
/// surface), else +∞. An overlap the model has no contact for (the back of a phalanx, the knuckle
/// at a profile's joint end) is no constraint; [`overlaps`] reports it.
fn clearance(f: &GeneralDesign, c: Candidate, theta: &[f64], o: P2<f64>) -> f64 {
    let (joints, phis) = chain(f, theta);
    clearance_on(f, c, &joints, &phis, o)
}

/// [`clearance`] on the chain's joints and directions, computed once for all candidates.
fn clearance_on(
    f: &GeneralDesign,
    c: Candidate,
    joints: &[P2<f64>],
    phis: &[f64],
    o: P2<f64>,
) -> f64 {
    let [x, y] = o;
    match c {
        Candidate::Palm => y - f.robj,
        Candidate::Profile(i) => {
            let p = &f.phalanges[i];
            let (s, psi) = profile_position_at(f, i, joints[i], phis[i], o);
            let within = match (psi, p.end_angle()) {
                (Some(psi), Some(end)) => (0.0..=end).contains(&psi),
                _ => (0.0..=p.length).contains(&s),
            };
            let gap = gap_at(f, c, joints, phis, &x, &y);
            if within && gap > -f.robj {
                gap
            } else {
                f64::INFINITY
            }
        }
        Candidate::Corner(i) => {
            let e = corner_point(&f.phalanges[i], &joints[i], &phis[i]);
            (e[0] - x).hypot(e[1] - y) - f.robj
        }
    }
}

/// The parts of the finger the object overlaps without touching them as a contact of the model
/// (`penetrates_profile_N`, `penetrates_corner_N`): the finite profile's distance (or the
/// corner's) below Robj.
pub fn overlaps(f: &GeneralDesign, r: &Relaxed, y: f64) -> Vec<String> {
    overlaps_at(f, r, [0.0, y])
}

/// [`overlaps`] with the object at O = (x, y) in the finger's own frame.
pub fn overlaps_at(f: &GeneralDesign, r: &Relaxed, o: P2<f64>) -> Vec<String> {
    let [x, y] = o;
    let (joints, phis) = chain(f, &r.angles);
    let tol = 1e-7 * (1.0 + f.robj);
    let touching = |c: Candidate| r.active.iter().any(|(a, _)| *a == Active::Contact(c));
    let mut out = Vec::new();
    for i in 0..f.m() {
        let touches = touching(Candidate::Profile(i)) || touching(Candidate::Corner(i));
        if !touches && profile_distance_at(f, i, joints[i], phis[i], o) < f.robj - tol {
            out.push(format!("penetrates_profile_{}", i + 1));
        }
        let e = corner_point(&f.phalanges[i], &joints[i], &phis[i]);
        if !touches && (e[0] - x).hypot(e[1] - y) < f.robj - tol {
            out.push(format!("penetrates_corner_{}", i + 1));
        }
    }
    out
}

/// The value (>= 0 when satisfied), gradient and Hessian in θ, and ∂/∂Y of a constraint, the
/// object at O = (x, y).
fn linearize(
    f: &GeneralDesign,
    a: Active,
    theta: &[f64],
    o: P2<f64>,
) -> Option<(f64, DVector<f64>, DMatrix<f64>, f64)> {
    let m = theta.len();
    match a {
        Active::Contact(c) => {
            let (value, g, h) = gap_jet(f, c, theta, o[0], o[1])?;
            let grad = g.rows(0, m).into_owned();
            let hess = h.view((0, 0), (m, m)).into_owned();
            Some((value, grad, hess, g[m + 1]))
        }
        Active::Bound(j, kind) => {
            let p = &f.phalanges[j];
            let (lo, hi) = joint_domain(f, j);
            let mut grad = DVector::zeros(m);
            let value = match kind {
                BoundKind::Max => {
                    grad[j] = -1.0;
                    p.max.unwrap_or(hi) - theta[j]
                }
                BoundKind::Min => {
                    grad[j] = 1.0;
                    theta[j] - p.min.unwrap_or(lo)
                }
            };
            Some((value, grad, DMatrix::zeros(m, m), 0.0))
        }
    }
}

/// The inactive constraints' values at θ: overlaps of profiles and corners (mm) and distances to
/// the bounds of the joint domain (rad).
fn inactive_values(
    f: &GeneralDesign,
    active: &[Active],
    theta: &[f64],
    o: P2<f64>,
) -> Vec<(Active, f64)> {
    let m = f.m();
    let (joints, phis) = chain(f, theta);
    let mut out = Vec::new();
    for i in 0..m {
        // A phalanx touches with its profile or its corner, not both: [`slide`] switches
        // between them.
        let touching = [Candidate::Profile(i), Candidate::Corner(i)]
            .iter()
            .any(|c| active.contains(&Active::Contact(*c)));
        if !touching {
            for c in [Candidate::Profile(i), Candidate::Corner(i)] {
                out.push((Active::Contact(c), clearance_on(f, c, &joints, &phis, o)));
            }
        }
        for kind in [BoundKind::Max, BoundKind::Min] {
            let a = Active::Bound(i, kind);
            if !active.contains(&a) {
                out.push((a, inactive_value(f, a, theta, o)));
            }
        }
    }
    out
}

/// One inactive constraint's value, as [`inactive_values`] gives it.
fn inactive_value(f: &GeneralDesign, a: Active, theta: &[f64], o: P2<f64>) -> f64 {
    match a {
        Active::Contact(c) => clearance(f, c, theta, o),
        Active::Bound(i, kind) => {
            let (lo, hi) = joint_domain(f, i);
            match kind {
                BoundKind::Max => hi - theta[i],
                BoundKind::Min => theta[i] - lo,
            }
        }
    }
}

/// Profile contacts whose foot has left the profile: past the far end the end corner takes
/// over; behind the joint the contact is released. A corner contact whose object has rolled
/// back onto the profile (it overlaps the profile's inside) becomes a profile contact.
fn slide(f: &GeneralDesign, active: &mut Vec<Active>, theta: &[f64], o: P2<f64>) {
    let (joints, phis) = chain(f, theta);
    for a in active.iter_mut() {
        if let Active::Contact(Candidate::Corner(i)) = *a {
            let p = &f.phalanges[i];
            let (s, psi) = profile_position_at(f, i, joints[i], phis[i], o);
            let inside = match (psi, p.end_angle()) {
                (Some(psi), Some(end)) => psi > 0.0 && psi < end,
                _ => s > 0.0 && s < p.length,
            };
            let overlap = clearance_on(f, Candidate::Profile(i), &joints, &phis, o);
            if inside && overlap < -1e-9 * (1.0 + f.robj) {
                *a = Active::Contact(Candidate::Profile(i));
            }
        }
    }
    let mut seen = Vec::with_capacity(active.len());
    active.retain(|a| {
        let fresh = !seen.contains(a);
        seen.push(*a);
        fresh
    });
    let mut k = 0;
    while k < active.len() {
        if let Active::Contact(Candidate::Profile(i)) = active[k] {
            let p = &f.phalanges[i];
            let (s, psi) = profile_position_at(f, i, joints[i], phis[i], o);
            let past = match (psi, p.end_angle()) {
                (Some(psi), Some(end)) => psi > end,
                _ => s > p.length,
            };
            let behind = match psi {
                Some(psi) => psi < 0.0,
                None => s < 0.0,
            };
            if past {
                let corner = Active::Contact(Candidate::Corner(i));
                if active.contains(&corner) {
                    active.remove(k);
                } else {
                    active[k] = corner;
                }
                continue;
            }
            if behind {
                active.remove(k);
                continue;
            }
        }
        k += 1;
    }
}

/// Relax the finger at object position `y` from `start` with the constraints `active` holding.
pub fn relax(
    f: &GeneralDesign,
    y: f64,
    start: &[f64],
    active: &[Active],
    max_iterations: usize,
) -> Relaxed {
    relax_at(f, [0.0, y], start, active, max_iterations)
}

/// [`relax`] with the object held at O = (x, y) in the finger's own frame (mm): the finger of a
/// gripper, whose object is off the line of symmetry. `force` stays dV*/dY.
pub fn relax_at(
    f: &GeneralDesign,
    o: P2<f64>,
    start: &[f64],
    active: &[Active],
    max_iterations: usize,
) -> Relaxed {
    let m = f.m();
    let mut theta = start.to_vec();
    let mut active: Vec<Active> = active.to_vec();
    let mut radius = MAX_STEP;
    let mut ignored: Vec<Active> = Vec::new();
    let scale = 1.0 + f.robj;
    let undefined = |theta: &[f64]| Relaxed {
        angles: theta.to_vec(),
        active: Vec::new(),
        energy: f64::NAN,
        force: f64::NAN,
        stop: Stop::Undefined,
    };
    for _ in 0..max_iterations {
        slide(f, &mut active, &theta, o);
        // Any candidate or bound already violated joins the active set (the object was moved
        // into the finger): the restoration step below resolves it.
        for (a, v) in inactive_values(f, &active, &theta, o) {
            if v < -1e-9 * scale && !ignored.contains(&a) {
                active.push(a);
            }
        }
        let Some((tau, curv)) = torques(f, &theta) else {
            return undefined(&theta);
        };
        let mut rows = Vec::with_capacity(active.len());
        for &a in &active {
            match linearize(f, a, &theta, o) {
                Some(l) => rows.push(l),
                None => return undefined(&theta),
            }
        }
        // A contact is active only while it touches: one that has come apart (the step's drift,
        // or a finger that can no longer reach the object) is released, and the descent finds
        // it again if the finger closes onto it.
        if let Some(apart) = active
            .iter()
            .zip(&rows)
            .position(|(a, r)| matches!(a, Active::Contact(_)) && r.0 > 1e-7 * scale)
        {
            active.remove(apart);
            continue;
        }
        let k = rows.len();
        let jac = DMatrix::from_fn(k, m, |r, c| rows[r].1[c]);
        let values = DVector::from_fn(k, |r, _| rows[r].0);
        // Multipliers of the current point (least squares of ∇V = Jᵀλ).
        let multipliers: Vec<f64> = if k == 0 {
            vec![]
        } else {
            match jac.transpose().svd(true, true).solve(&tau, 1e-14) {
                Ok(l) => l.iter().copied().collect(),
                Err(_) => vec![0.0; k],
            }
        };
        let mut h = DMatrix::from_diagonal(&curv);
        for (r, row) in rows.iter().enumerate() {
            h -= &row.2 * multipliers[r];
        }
        // Restoration (min-norm) and the step on the tangent space.
        let restore = if k == 0 {
            DVector::zeros(m)
        } else {
            jac.clone()
                .svd(true, true)
                .solve(&(-&values), 1e-14)
                .unwrap_or_else(|_| DVector::zeros(m))
        };
        let z = tangent_basis(&jac);
        let r = z.ncols();
        let mut q = DVector::zeros(r);
        let mut min_curvature = f64::INFINITY;
        if r > 0 {
            let gr = z.transpose() * (&tau + &h * &restore);
            let hr = z.transpose() * &h * &z;
            let hr = (&hr + hr.transpose()) * 0.5;
            let eig = hr.clone().symmetric_eigen();
            let (imin, lmin) = eig
                .eigenvalues
                .iter()
                .copied()
                .enumerate()
                .fold((0, f64::INFINITY), |a, b| if b.1 < a.1 { b } else { a });
            min_curvature = lmin;
            let lmax = eig.eigenvalues.iter().fold(0.0f64, |a, b| a.max(b.abs()));
            let positive = lmin > 1e-9 * (1.0 + lmax);
            q = if positive {
                match hr.cholesky() {
                    Some(ch) => -ch.solve(&gr),
                    None => -gr.clone(),
                }
            } else {
                -gr.clone()
            };
            if q.norm() < TOL && !positive && lmin < -1e-9 * (1.0 + lmax) {
                // A saddle of the reduced energy: leave it along the negative curvature.
                q = eig.eigenvectors.column(imin).into_owned() * radius;
            }
        }
        let mut p = &restore + &z * &q;
        let norm = p.norm();
        if norm > radius {
            p *= radius / norm;
        }
        if p.norm() < TOL && values.iter().all(|v| v.abs() < 1e-9 * scale) {
            // Stationary on the active set: release a pulling constraint, else stop.
            let worst = multipliers.iter().copied().enumerate().fold(
                (usize::MAX, -1e-9 * scale),
                |a, b| if b.1 < a.1 { b } else { a },
            );
            if worst.0 != usize::MAX {
                active.remove(worst.0);
                continue;
            }
            if min_curvature < -1e-9 {
                continue;
            }
            return finish(f, theta, &active, &multipliers, &rows, Stop::Converged);
        }
        // Stop the step where another candidate or bound is reached.
        let next: Vec<f64> = theta.iter().zip(p.iter()).map(|(t, d)| t + d).collect();
        let (Some(v0), Some(v1)) = (energy(f, &theta), energy(f, &next)) else {
            return undefined(&theta);
        };
        let restoring = restore.norm() > 1e-12;
        if !restoring && v1 > v0 + 1e-12 * (1.0 + v0.abs()) && radius > 1e-12 {
            radius *= 0.5;
            continue;
        }
        let after = inactive_values(f, &active, &next, o);
        let mut alpha = 1.0;
        let mut hit: Option<Active> = None;
        for (a, v) in after {
            if v >= 0.0 || ignored.contains(&a) {
                continue;
            }
            let value = |t: f64| {
                let th: Vec<f64> = theta.iter().zip(p.iter()).map(|(x, d)| x + t * d).collect();
                inactive_value(f, a, &th, o)
            };
            if value(0.0) < 0.0 {
                continue;
            }
            let (mut lo, mut hi) = (0.0, 1.0);
            for _ in 0..60 {
                let mid = 0.5 * (lo + hi);
                if value(mid) >= 0.0 {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            if lo < alpha {
                alpha = lo;
                hit = Some(a);
            }
        }
        for (t, d) in theta.iter_mut().zip(p.iter()) {
            *t += alpha * d;
        }
        if let Some(a) = hit {
            // Reached where the constraint's value jumps (the object enters a profile's inside
            // past its joint end, overlapping the knuckle the model has no contact for) rather
            // than where it vanishes: no contact to hold; [`overlaps`] reports the overlap.
            match linearize(f, a, &theta, o) {
                Some((value, ..)) if value.abs() <= 1e-6 * scale => active.push(a),
                _ => ignored.push(a),
            }
        }
        radius = (radius * 2.0).min(MAX_STEP);
    }
    let rows: Vec<_> = active
        .iter()
        .filter_map(|&a| linearize(f, a, &theta, o))
        .collect();
    let Some((tau, _)) = torques(f, &theta) else {
        return undefined(&theta);
    };
    if rows.len() != active.len() {
        return undefined(&theta);
    }
    let jac = DMatrix::from_fn(rows.len(), m, |r, c| rows[r].1[c]);
    // No SVD of an empty matrix (nalgebra panics): without constraints there is no multiplier.
    let multipliers: Vec<f64> = if rows.is_empty() {
        Vec::new()
    } else {
        match jac.transpose().svd(true, true).solve(&tau, 1e-14) {
            Ok(l) => l.iter().copied().collect(),
            Err(_) => vec![0.0; rows.len()],
        }
    };
    finish(f, theta, &active, &multipliers, &rows, Stop::MaxIterations)
}

type Row = (f64, DVector<f64>, DMatrix<f64>, f64);

fn finish(
    f: &GeneralDesign,
    theta: Vec<f64>,
    active: &[Active],
    multipliers: &[f64],
    rows: &[Row],
    stop: Stop,
) -> Relaxed {
    let force = -active
        .iter()
        .zip(multipliers)
        .zip(rows)
        .filter(|((a, _), _)| matches!(a, Active::Contact(_)))
        .map(|((_, l), r)| l * r.3)
        .sum::<f64>();
    Relaxed {
        energy: energy(f, &theta).unwrap_or(f64::NAN),
        angles: theta,
        active: active
            .iter()
            .copied()
            .zip(multipliers.iter().copied())
            .collect(),
        force,
        stop,
    }
}

/// Iterations of one relaxation along a path (as the pull-out run's sub-steps).
pub(crate) const STEP_ITERATIONS: usize = 2_000;

/// The constraints of a relaxed finger, to relax the next position from.
pub(crate) fn keys(r: &Relaxed) -> Vec<Active> {
    r.active.iter().map(|a| a.0).collect()
}

/// The sample of the finger relaxed at `y`: its state and what the model does not describe,
/// as [`crate::general::pullout::general_pullout`] records them.
pub(crate) fn sample(f: &GeneralDesign, y: f64, r: Relaxed) -> GeneralSample {
    let mut violations = Vec::new();
    if r.stop != Stop::Converged {
        violations.push("not_converged".to_string());
    }
    violations.extend(overlaps(f, &r, y));
    GeneralSample {
        y,
        state: state_of(f, &r),
        relaxed: r,
        violations,
    }
}

/// Move the finger from sample `s` to object position `y` (a step of at most
/// [`crate::analyses::quality::WALK_STEP`]): one relaxation from where it was.
pub(crate) fn step_to(f: &GeneralDesign, s: &GeneralSample, y: f64) -> GeneralSample {
    let mut r = relax(f, y, &s.relaxed.angles, &keys(&s.relaxed), STEP_ITERATIONS);
    // The relaxation switches a profile contact whose foot has passed the profile's end to the
    // end corner at its next iteration; one that converged just past the end is relaxed again
    // (on the extended arc or line the force is not the model's).
    // A corner contact whose profile foot lies within the profile, by less than the
    // relaxation's overlap tolerance (just before the kink where the contact passes the tip),
    // is the profile's contact: relaxed again on the profile.
    for _ in 0..3 {
        let inside = corners_inside(f, &r, y);
        if !past_end(f, &r, y) && inside.is_empty() {
            break;
        }
        let active: Vec<Active> = keys(&r)
            .into_iter()
            .map(|a| match a {
                Active::Contact(Candidate::Corner(i)) if inside.contains(&i) => {
                    Active::Contact(Candidate::Profile(i))
                }
                a => a,
            })
            .collect();
        r = relax(f, y, &r.angles, &active, STEP_ITERATIONS);
    }
    sample(f, y, r)
}

/// The phalanges whose end corner touches while the profile's foot lies strictly within the
/// profile.
fn corners_inside(f: &GeneralDesign, r: &Relaxed, y: f64) -> Vec<usize> {
    let (joints, phis) = chain(f, &r.angles);
    r.touching()
        .iter()
        .filter_map(|c| match *c {
            Candidate::Corner(i) => {
                let p = &f.phalanges[i];
                let (s, psi) = profile_position(f, i, joints[i], phis[i], y);
                let inside = match (psi, p.end_angle()) {
                    (Some(psi), Some(end)) => psi > 0.0 && psi < end,
                    _ => s > 0.0 && s < p.length,
                };
                inside.then_some(i)
            }
            _ => None,
        })
        .collect()
}

/// Whether a profile contact's foot lies beyond the profile's far end.
fn past_end(f: &GeneralDesign, r: &Relaxed, y: f64) -> bool {
    let (joints, phis) = chain(f, &r.angles);
    r.touching().iter().any(|c| match *c {
        Candidate::Profile(i) => {
            let p = &f.phalanges[i];
            let (s, psi) = profile_position(f, i, joints[i], phis[i], y);
            match (psi, p.end_angle()) {
                (Some(psi), Some(end)) => psi > end,
                _ => s > p.length,
            }
        }
        _ => false,
    })
}

/// Finest length of a sub-step of [`follow`] (mm): the end of a branch is located to it.
pub const BRANCH_TOL: f64 = 1e-4;

/// Largest change of any joint angle over one accepted sub-step longer than [`BRANCH_TOL`]
/// (rad): a larger change is looked at more closely (the sub-step halved). It only decides where
/// [`follow`] subdivides, never whether the branch ends.
const LOOK: f64 = 0.01;

/// Two relaxations that end within this of each other (rad, every joint) found the same local
/// minimum: the relaxation stops within about 1e-10 rad of it, distinct minima lie far apart.
const SAME: f64 = 1e-5;

/// How [`follow`] ends.
#[derive(Debug, Clone, PartialEq)]
pub enum Follow {
    /// The branch reaches the target position: the finger there, on the branch.
    Continued(GeneralSample),
    /// The branch ends before the target: `end` is its last sample (to [`BRANCH_TOL`]), `after`
    /// the finger relaxed from it [`BRANCH_TOL`] or less further on, in another state (the finger
    /// snapped, lost the object, or could not be relaxed).
    Ended {
        /// The last sample on the branch.
        end: GeneralSample,
        /// Where the finger went just past it.
        after: GeneralSample,
    },
}

/// Whether relaxing from `s` to `t`'s position and back is one branch of local minima: `t`
/// converged and touches, and the finger relaxed from `t` back at `s`'s position returns to `s`
/// (the same local minimum). Along a branch, smooth or with a kink where a constraint becomes
/// active or is released (the distal phalanx leaving its limit), the minimum is unique near the
/// path and the return retraces it. Past the end of a branch (a fold, where the minimum merges
/// with a saddle and disappears, or a release the relaxation cannot follow) the finger jumps to
/// another minimum, which still exists a little back (the two states coexist there): the return
/// stays in it.
fn retraces(f: &GeneralDesign, s: &GeneralSample, t: &GeneralSample) -> bool {
    if t.relaxed.stop != Stop::Converged || t.state == SampleState::NoContact {
        return false;
    }
    let back = step_to(f, t, s.y);
    back.relaxed.stop == Stop::Converged
        && back
            .relaxed
            .angles
            .iter()
            .zip(&s.relaxed.angles)
            .all(|(a, b)| (a - b).abs() <= SAME)
}

/// Follow the branch of the relaxed path from sample `s` (a local minimum) to object position
/// `y`: the one rule by which a walk tells a snap from a smooth or kinked path. Sub-steps start
/// at the whole distance; a sub-step is accepted when it retraces (its end converged, touching,
/// and the finger relaxed from it back at the sub-step's start returns to the same local minimum,
/// every joint within 1e-5 rad) and, longer than [`BRANCH_TOL`], changes no angle by more than
/// 0.01 rad; it is halved otherwise, and after an accepted one the next is twice as long. Along a
/// branch, smooth or with a kink where a constraint becomes active or is released (the distal
/// phalanx leaving its limit), the minimum is unique near the path and the return retraces it.
/// Past the end of a branch (a fold, where the minimum merges with a saddle and disappears, or a
/// release the relaxation cannot follow) the finger jumps to another minimum, which still exists
/// a little back (the two states coexist there), and the return stays in it. The branch ends
/// where a sub-step of [`BRANCH_TOL`] does not retrace: a snap confirmed at that resolution, not
/// read off the size of a jump between samples (the 0.01 rad only decides where to look closer).
pub fn follow(f: &GeneralDesign, s: &GeneralSample, y: f64) -> Follow {
    let mut s = s.clone();
    let mut h = y - s.y;
    // A branch whose end is approached by ever shorter sub-steps (a fold) is cut off after this
    // many; each is one relaxation there and one back.
    for _ in 0..2_000 {
        let remaining = y - s.y;
        if remaining.abs() < 1e-12 {
            return Follow::Continued(s);
        }
        let last = h.abs() >= remaining.abs();
        if last {
            h = remaining;
        }
        let target = if last { y } else { s.y + h };
        let t = step_to(f, &s, target);
        let fine = h.abs() <= BRANCH_TOL;
        let moved = t
            .relaxed
            .angles
            .iter()
            .zip(&s.relaxed.angles)
            .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
        if (fine || moved <= LOOK) && retraces(f, &s, &t) {
            s = t;
            h *= 2.0;
            continue;
        }
        if fine {
            return Follow::Ended { end: s, after: t };
        }
        h *= 0.5;
    }
    let after = step_to(f, &s, y);
    Follow::Ended { end: s, after }
}

/// The open hand: every joint at its upper bound, else at its rest angle within its bounds;
/// the proximal joint, unbounded, nearly flat outward (θ1 just below π).
pub fn open_configuration(f: &GeneralDesign) -> Vec<f64> {
    (0..f.m())
        .map(|i| {
            let p = &f.phalanges[i];
            let (lo, hi) = joint_domain(f, i);
            match (i, p.max) {
                (_, Some(max)) => max.min(hi),
                (0, None) => hi - 1e-3,
                _ => p.rest.clamp(lo, hi),
            }
        })
        .collect()
}

/// Where the finger is at one sample.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SampleState {
    /// The distal phalanx's profile is the only contact.
    Profile,
    /// The distal phalanx's end corner is the only contact: past the tip.
    Corner,
    /// Any other contact set: the proximal or middle phalanges, several contacts.
    Power,
    /// No contact: no force.
    NoContact,
}

/// One sample of a general pull-out run.
#[derive(Debug, Clone, PartialEq)]
pub struct GeneralSample {
    /// Object position Y (mm).
    pub y: f64,
    /// The finger relaxed there.
    pub relaxed: Relaxed,
    /// Which contacts hold it.
    pub state: SampleState,
    /// Why the model does not describe this sample (empty when it does): `not_converged`
    /// (the relaxation stopped before a local minimum), `penetrates_profile_N`,
    /// `penetrates_corner_N` (the object overlaps a part it has no contact with, e.g. the
    /// knuckle at a profile's joint end, which is not a contact candidate of GENERAL.md).
    pub violations: Vec<String>,
}

impl GeneralSample {
    /// The touching contacts: candidate, position along the phalanx from its joint (mm; R sin Ψ
    /// on an arc), force (N).
    pub fn contacts(&self, f: &GeneralDesign) -> Vec<(Candidate, f64, f64)> {
        let (joints, phis) = chain(f, &self.relaxed.angles);
        self.relaxed
            .active
            .iter()
            .filter_map(|&(a, force)| match a {
                Active::Contact(c @ Candidate::Profile(i)) => Some((
                    c,
                    profile_position(f, i, joints[i], phis[i], self.y).0,
                    force,
                )),
                Active::Contact(c @ Candidate::Corner(i)) => {
                    Some((c, f.phalanges[i].corner().0, force))
                }
                Active::Contact(Candidate::Palm) => Some((Candidate::Palm, f.l0, force)),
                Active::Bound(..) => None,
            })
            .collect()
    }

    /// The joints (0-based) on a bound.
    pub fn limits(&self) -> Vec<(usize, BoundKind)> {
        self.relaxed
            .active
            .iter()
            .filter_map(|&(a, _)| match a {
                Active::Bound(j, b) => Some((j, b)),
                Active::Contact(_) => None,
            })
            .collect()
    }
}

/// A snap: the set of touching contacts changes or the angles jump.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GeneralSnap {
    /// Object position of the sample after the jump (mm).
    pub y: f64,
    /// θ before (rad).
    pub angles_before: Vec<f64>,
    /// θ after (rad).
    pub angles_after: Vec<f64>,
}

/// A whole general pull-out run, in the order it was run.
#[derive(Debug, Clone, PartialEq)]
pub struct GeneralPullout {
    /// The samples, in the order of travel.
    pub samples: Vec<GeneralSample>,
    /// Zero crossings of the force with a contact, in the order of travel.
    pub crossings: Vec<Crossing>,
    /// Jumps of the finger.
    pub snaps: Vec<GeneralSnap>,
}

pub(crate) fn state_of(f: &GeneralDesign, r: &Relaxed) -> SampleState {
    debug_assert_eq!(f.m(), r.angles.len());
    relaxed_state(r)
}

/// The state of a relaxed finger: its distal phalanx (the last of its angles) touching by the
/// profile or the end corner alone, another contact set, or no contact.
pub fn relaxed_state(r: &Relaxed) -> SampleState {
    let distal = r.angles.len().saturating_sub(1);
    match r.touching().as_slice() {
        [] => SampleState::NoContact,
        [Candidate::Profile(i)] if *i == distal => SampleState::Profile,
        [Candidate::Corner(i)] if *i == distal => SampleState::Corner,
        _ => SampleState::Power,
    }
}

/// The pull-out run of a general finger: the first sample relaxes from the open hand
/// ([`open_configuration`]: the finger closes onto the object), every next one from the sample
/// before.
pub fn general_pullout(f: &GeneralDesign, opts: &PulloutOptions) -> Result<GeneralPullout> {
    opts.validate()?;
    let ys = opts.positions();
    let open = open_configuration(f);
    if let Some(&y) = ys.first() {
        let overlapping: Vec<String> = inactive_values(f, &[], &open, [0.0, y])
            .into_iter()
            .filter_map(|(a, v)| match a {
                Active::Contact(c) if v < 0.0 => Some(format!("{} {}", c.at(), c.phalanx_number())),
                _ => None,
            })
            .collect();
        if !overlapping.is_empty() {
            return Err(Error::InvalidOption {
                option: if opts.reverse { "--to" } else { "--from" }.into(),
                value: y.to_string(),
                reason: format!(
                    "the object there overlaps the open finger ({}): start the run where the open hand clears it",
                    overlapping.join(", ")
                ),
            });
        }
    }
    let mut samples: Vec<GeneralSample> = Vec::with_capacity(ys.len());
    let mut theta = open;
    let mut active: Vec<Active> = Vec::new();
    let mut last: Option<f64> = None;
    for &y in &ys {
        // The path between samples in sub-steps of at most MAX_TRAVEL: the finger follows the
        // object whatever the sampling step.
        let r = match last {
            None => relax(f, y, &theta, &active, 20_000),
            Some(prev) => {
                let n = ((y - prev).abs() / MAX_TRAVEL).ceil().max(1.0) as usize;
                let mut r = None;
                for j in 1..=n {
                    let yj = prev + (y - prev) * j as f64 / n as f64;
                    let step = relax(f, yj, &theta, &active, 2_000);
                    theta.clone_from(&step.angles);
                    active = step.active.iter().map(|a| a.0).collect();
                    r = Some(step);
                }
                r.expect("at least one sub-step")
            }
        };
        last = Some(y);
        theta.clone_from(&r.angles);
        active = r.active.iter().map(|a| a.0).collect();
        let mut violations = Vec::new();
        if r.stop != Stop::Converged {
            violations.push("not_converged".to_string());
        }
        violations.extend(overlaps(f, &r, y));
        samples.push(GeneralSample {
            y,
            state: state_of(f, &r),
            relaxed: r,
            violations,
        });
    }
    let snaps = find_snaps(&samples);
    let crossings = find_crossings(&samples, &snaps);
    Ok(GeneralPullout {
        samples,
        crossings,
        snaps,
    })
}

/// A jump of any angle by more than 0.01 rad plus three times what the path's slope predicts
/// over the step.
fn find_snaps(samples: &[GeneralSample]) -> Vec<GeneralSnap> {
    let mut out = Vec::new();
    for i in 1..samples.len() {
        let (a, b) = (&samples[i - 1].relaxed.angles, &samples[i].relaxed.angles);
        let slope = |j: usize| -> f64 {
            let rate = |s: &[GeneralSample], u: usize, v: usize| {
                (s[v].relaxed.angles[j] - s[u].relaxed.angles[j]).abs()
            };
            let before = if i >= 2 {
                rate(samples, i - 2, i - 1)
            } else {
                f64::INFINITY
            };
            let after = if i + 1 < samples.len() {
                rate(samples, i, i + 1)
            } else {
                f64::INFINITY
            };
            before.min(after)
        };
        let jumped = (0..a.len()).any(|j| {
            let expected = slope(j);
            let smooth = if expected.is_finite() {
                3.0 * expected
            } else {
                0.0
            };
            (b[j] - a[j]).abs() > 0.01 + smooth
        });
        if jumped {
            out.push(GeneralSnap {
                y: samples[i].y,
                angles_before: a.clone(),
                angles_after: b.clone(),
            });
        }
    }
    out
}

/// Zero crossings of the force between neighbouring samples that both touch, not across a snap.
fn find_crossings(samples: &[GeneralSample], snaps: &[GeneralSnap]) -> Vec<Crossing> {
    let mut out = Vec::new();
    for w in samples.windows(2) {
        let (a, b) = (&w[0], &w[1]);
        let described =
            |s: &GeneralSample| s.state != SampleState::NoContact && s.violations.is_empty();
        if !(described(a) && described(b)) {
            continue;
        }
        if snaps.iter().any(|s| (s.y - b.y).abs() < 1e-12) {
            continue;
        }
        let (fa, fb) = (a.relaxed.force, b.relaxed.force);
        if fa * fb < 0.0 {
            let y = a.y + (b.y - a.y) * fa / (fa - fb);
            let rising = (fb - fa) / (b.y - a.y) > 0.0;
            out.push(Crossing { y, stable: rising });
        }
    }
    out
}
