//! How good a general finger's grasp is (issue 12 for the general fingers of issue 9): closing on
//! an object held at Y0 and releasing it ([`close`]), the grasp's branch of the quasi-static path
//! in each direction ([`walk`]), the holding force, the energy barrier, the stiffness and the
//! basin of attraction, for any [`GeneralDesign`] (M phalanges, tendon, four-bar, torque tables).
//!
//! The measures, their stop reasons and tolerances are those of [`crate::analyses::quality`],
//! which is the fast path of this module for the paper's finger (tests/general_quality.rs shows
//! the two agree through [`GeneralDesign::from_paper`]). Everything follows the general
//! quasi-static path of [`crate::general::pullout`]: at each object position the finger relaxes
//! ([`relax`]) to the local minimum of V it reaches from where it was, the contact switching
//! between phalanges, end corners and the palm, and the force on the object is dV*/dY (the
//! envelope theorem). A released object moves against the force until the force vanishes with
//! positive slope (a stable grasp), the object reaches the palm (`ejected`) or the finger no
//! longer touches it (`escaped`).

use nalgebra::{DMatrix, DVector};

pub use crate::analyses::quality::{
    BASIN_TOL, Barrier, Basin, BasinEnd, Direction, Holding, LEAVE_STEP, Outcome, PATH_STEP, Peak,
    Quality, Rise, Stop, WALK_STEP,
};
use crate::error::{Error, Result};
use crate::general::design::{GeneralDesign, Profile};
use crate::general::equilibria::{
    BoundKind, GeneralEquilibrium, find_general_equilibria, gap_derivatives, tangent_basis, torques,
};
use crate::general::model::{
    Candidate, chain, corner_point, energy, joint_domain, profile_distance, rot,
};
use crate::general::pullout::{
    Active, Follow, GeneralSample, Relaxed, STEP_ITERATIONS, SampleState, Stop as RelaxStop,
    follow, open_configuration, relax, sample, step_to,
};
use crate::numerics::optimize::golden_max;

/// Iterations of the relaxation after the finger has closed onto the object.
const CLOSE_ITERATIONS: usize = 20_000;

fn sign(d: Direction) -> f64 {
    match d {
        Direction::Out => 1.0,
        Direction::In => -1.0,
    }
}

/// Farthest the released object is followed (mm): the chain's reach beyond the palm's centre
/// plus the object's radius.
fn y_max(f: &GeneralDesign) -> f64 {
    f.reach() + f.l0 + f.robj
}

fn bad(option: &str, value: impl std::fmt::Display, reason: &str) -> Error {
    Error::InvalidOption {
        option: option.into(),
        value: value.to_string(),
        reason: reason.into(),
    }
}

fn touches(s: &GeneralSample) -> bool {
    s.state != SampleState::NoContact
}

/// Whether the proximal phalanx has folded flat onto the palm: joint 1 rests on the edge of its
/// domain (θ1 = 0), not on a bound of the design.
fn collapsed(f: &GeneralDesign, s: &GeneralSample) -> bool {
    f.phalanges[0].min.is_none()
        && s.relaxed
            .active
            .iter()
            .any(|(a, _)| *a == Active::Bound(0, BoundKind::Min))
}

/// Whether a joint rests on the edge of its search domain rather than on a bound of the design
/// (θ1 = 0 or π, |θi| = π): the finger is held by a constraint the model does not describe.
fn on_domain_edge(f: &GeneralDesign, s: &GeneralSample) -> bool {
    s.relaxed.active.iter().any(|(a, _)| match *a {
        Active::Bound(j, BoundKind::Min) => f.phalanges[j].min.is_none(),
        Active::Bound(j, BoundKind::Max) => f.phalanges[j].max.is_none(),
        Active::Contact(_) => false,
    })
}

/// Whether the contacts pinch the object toward the line of symmetry: the x component of the
/// force the (left) finger exerts on the object, Σ λc ∂gc/∂Ox, is positive. The force of a
/// contact acts along its normal: toward the arc's centre, along the inner normal n of a straight
/// profile, from the corner to the object's centre. The general form of
/// [`crate::finger::geometry::pinches`]: a finger curled so far that it pushes the object away from
/// the other finger does not hold it.
fn pinches(f: &GeneralDesign, s: &GeneralSample) -> bool {
    let (joints, phis) = chain(f, &s.relaxed.angles);
    let o = [0.0, s.y];
    let mut fx = 0.0;
    for &(a, force) in &s.relaxed.active {
        let Active::Contact(c) = a else { continue };
        let nx = match c {
            Candidate::Palm => 0.0,
            Candidate::Profile(i) => match f.phalanges[i].profile {
                Profile::Straight => phis[i].sin(),
                Profile::Arc { radius } => {
                    let d = rot(&phis[i], [0.0, -(radius + f.phalanges[i].thickness)]);
                    let cx = joints[i][0] + d[0];
                    let cy = joints[i][1] + d[1];
                    (cx - o[0]) / (cx - o[0]).hypot(cy - o[1])
                }
            },
            Candidate::Corner(i) => {
                let e = corner_point(&f.phalanges[i], &joints[i], &phis[i]);
                (o[0] - e[0]) / (o[0] - e[0]).hypot(o[1] - e[1])
            }
        };
        fx += force * nx;
    }
    fx > 0.0
}

/// Whether the equilibrium model covers the sample: converged, no overlap, the contacts pinch,
/// and no joint stopped at the edge of its domain (the counterpart of the paper path's
/// `Sample::modelled`).
fn modelled(f: &GeneralDesign, s: &GeneralSample) -> bool {
    touches(s) && s.violations.is_empty() && pinches(f, s) && !on_domain_edge(f, s)
}

// ---- closing and release ---------------------------------------------------------------------

/// The result of [`close`]: the path of the released object and how it ends.
#[derive(Debug, Clone, PartialEq)]
pub struct GeneralClosing {
    /// Where the object was held while the finger closed (mm).
    pub y0: f64,
    /// The relaxed finger at each position of the released object, every [`PATH_STEP`] mm from
    /// Y0 on; empty when closing never touches the object.
    pub path: Vec<GeneralSample>,
    /// How it ends.
    pub outcome: Outcome,
}

/// The smallest distance from the object at (0, y) to any phalanx's finite profile minus Robj
/// (mm): negative when the object overlaps the finger.
fn clearance(f: &GeneralDesign, theta: &[f64], y: f64) -> f64 {
    let (joints, phis) = chain(f, theta);
    (0..f.m())
        .map(|i| profile_distance(f, i, joints[i], phis[i], y) - f.robj)
        .fold(f64::INFINITY, f64::min)
}

/// Check that the object at Y0 clears the palm and the finger at `start`, and that `start` has
/// one angle per joint within the joints' bounds and their domains (θ1 in (0, π), the others in
/// (-π, π]), where the linkage assembles.
pub fn check_close(f: &GeneralDesign, y0: f64, start: &[f64]) -> Result<()> {
    if !y0.is_finite() {
        return Err(bad("--y0", y0, "must be a finite number"));
    }
    if y0 <= f.robj {
        let reason = format!(
            "puts the object inside the palm (Y0 must exceed Robj = {})",
            f.robj
        );
        return Err(bad("--y0", y0, &reason));
    }
    let text = start
        .iter()
        .map(f64::to_string)
        .collect::<Vec<_>>()
        .join(",");
    if start.len() != f.m() {
        let reason = format!("must give one angle per joint: {} angles in rad", f.m());
        return Err(bad("--start", text, &reason));
    }
    for (i, &t) in start.iter().enumerate() {
        let (lo, hi) = if i == 0 {
            (0.0, std::f64::consts::PI)
        } else {
            (-std::f64::consts::PI, std::f64::consts::PI)
        };
        let inside = if i == 0 {
            t > lo && t < hi
        } else {
            t > lo && t <= hi
        };
        if !(t.is_finite() && inside) {
            let reason = if i == 0 {
                "θ1 must lie in (0, π) rad: the proximal phalanx above the palm".to_string()
            } else {
                format!("θ{} must lie in (-π, π] rad", i + 1)
            };
            return Err(bad("--start", text, &reason));
        }
        let p = &f.phalanges[i];
        if let Some(max) = p.max.filter(|m| t > m + 1e-12) {
            let reason = format!("θ{} exceeds its upper bound max = {max} rad", i + 1);
            return Err(bad("--start", text, &reason));
        }
        if let Some(min) = p.min.filter(|m| t < m - 1e-12) {
            let reason = format!("θ{} is below its lower bound min = {min} rad", i + 1);
            return Err(bad("--start", text, &reason));
        }
    }
    if energy(f, start).is_none_or(|v| !v.is_finite()) {
        return Err(bad(
            "--start",
            text,
            "the linkage does not assemble at this configuration",
        ));
    }
    let (joints, phis) = chain(f, start);
    for i in 0..f.m() {
        if profile_distance(f, i, joints[i], phis[i], y0) < f.robj - 1e-9 {
            let reason = format!(
                "puts the object inside the finger at the start configuration θ = ({text}) rad (it overlaps phalanx {})",
                i + 1
            );
            return Err(bad("--y0", y0, &reason));
        }
    }
    Ok(())
}

/// Close the finger from `start` with the object held at `y0`: the joints move down the gradient
/// of V (steps of 2e-3 rad, each joint held at its bounds) until a phalanx touches the object
/// (bisected on the clearance), then the finger relaxes on the contact to the local minimum of V
/// it reaches. `None` if it closes without touching.
fn closed_at(f: &GeneralDesign, y0: f64, start: &[f64]) -> Option<Relaxed> {
    let m = f.m();
    let h = 2e-3;
    let mut theta = start.to_vec();
    let mut gap = clearance(f, &theta, y0);
    let domains: Vec<(f64, f64)> = (0..m).map(|i| joint_domain(f, i)).collect();
    for _ in 0..20_000 {
        let (tau, _) = torques(f, &theta)?;
        let mut d: Vec<f64> = (0..m).map(|j| -tau[j]).collect();
        for j in 0..m {
            let (lo, hi) = domains[j];
            if (theta[j] >= hi - 1e-12 && d[j] > 0.0) || (theta[j] <= lo + 1e-12 && d[j] < 0.0) {
                d[j] = 0.0;
            }
        }
        let norm = d.iter().map(|x| x * x).sum::<f64>().sqrt();
        if !(norm > 0.0) {
            return None;
        }
        let mut next: Vec<f64> = (0..m).map(|j| theta[j] + h * d[j] / norm).collect();
        for (t, p) in next.iter_mut().zip(&f.phalanges) {
            if let Some(max) = p.max {
                *t = t.min(max);
            }
            if let Some(min) = p.min {
                *t = t.max(min);
            }
        }
        // Past the edge of the domain (the proximal phalanx flat on the palm, a joint folded
        // through ±π) the finger closes without touching.
        if next[0] <= 0.0 || next[1..].iter().any(|t| t.abs() >= std::f64::consts::PI) {
            return None;
        }
        let after = clearance(f, &next, y0);
        if gap > 0.0 && after <= 0.0 {
            let (mut lo, mut hi) = (0.0, 1.0);
            let at = |t: f64| -> Vec<f64> {
                theta
                    .iter()
                    .zip(&next)
                    .map(|(a, b)| a + t * (b - a))
                    .collect()
            };
            for _ in 0..50 {
                let mid = 0.5 * (lo + hi);
                if clearance(f, &at(mid), y0) > 0.0 {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            let r = relax(f, y0, &at(hi), &[], CLOSE_ITERATIONS);
            return (!r.touching().is_empty()).then_some(r);
        }
        (theta, gap) = (next, after);
    }
    None
}

/// Follow the released object from the finger `at` relaxed at `y0`, in steps of `step` mm,
/// stopped early as a grasp at Y = NaN as soon as a sample satisfies `arrived`. An error
/// ([`Error::NotConverged`]) where the finger's relaxation did not converge: the path is not
/// known beyond it, and no outcome is made up from the last iterate.
fn release_until(
    f: &GeneralDesign,
    y0: f64,
    at: Relaxed,
    step: f64,
    arrived: &dyn Fn(&GeneralSample) -> bool,
) -> Result<(Vec<GeneralSample>, Outcome)> {
    let unknown = |s: &GeneralSample| {
        (s.relaxed.stop != RelaxStop::Converged).then(|| Error::NotConverged {
            what: format!("the release of the object held at Y0 = {y0} mm"),
            y: s.y,
            reason: format!("{:?}", s.relaxed.stop),
        })
    };
    let first = sample(f, y0, at);
    if let Some(e) = unknown(&first) {
        return Err(e);
    }
    if !touches(&first) {
        return Ok((vec![first], Outcome::Escaped));
    }
    let dir = if first.relaxed.force > 0.0 { -1.0 } else { 1.0 };
    let top = y0.max(y_max(f));
    let mut path = vec![first];
    loop {
        let s = path.last().expect("the path starts with the first sample");
        let y = s.y;
        let yn = y + dir * step;
        if yn <= f.robj {
            return Ok((path, Outcome::Ejected));
        }
        if yn > top {
            return Ok((path, Outcome::Escaped));
        }
        let sn = step_to(f, s, yn);
        if let Some(e) = unknown(&sn) {
            return Err(e);
        }
        if !touches(&sn) {
            path.push(sn);
            return Ok((path, Outcome::Escaped));
        }
        if collapsed(f, &sn) {
            // The proximal phalanx has folded flat onto the palm: the finger collapses onto the
            // palm with the object, which is pushed into it.
            path.push(sn);
            return Ok((path, Outcome::Ejected));
        }
        if arrived(&sn) {
            path.push(sn);
            return Ok((path, Outcome::Grasp(f64::NAN)));
        }
        if sn.relaxed.force * s.relaxed.force <= 0.0 {
            let stop = settle(f, s, yn);
            path.push(sn);
            return Ok((path, Outcome::Grasp(stop)));
        }
        path.push(sn);
    }
}

/// Where the force vanishes between sample `a` and position `yb` on the branch followed from
/// `a`: bisection to 1e-5 mm.
fn settle(f: &GeneralDesign, a: &GeneralSample, yb: f64) -> f64 {
    let fa = a.relaxed.force;
    let (mut ya, mut yb) = (a.y, yb);
    let mut s = a.clone();
    for _ in 0..40 {
        if (yb - ya).abs() < 1e-5 {
            break;
        }
        let ym = 0.5 * (ya + yb);
        let sm = step_to(f, &s, ym);
        if !touches(&sm) {
            break;
        }
        if sm.relaxed.force * fa > 0.0 {
            ya = ym;
            s = sm;
        } else {
            yb = ym;
        }
    }
    0.5 * (ya + yb)
}

/// Close the finger on the object held at `y0` from `start` (default [`open_configuration`]),
/// then release the object and follow it every [`PATH_STEP`] mm until it settles in a grasp, is
/// ejected into the palm or escapes (issue 12, item 1). Errors name the value: Y0 inside the
/// palm or the finger, a start outside the joints' bounds.
pub fn close(f: &GeneralDesign, y0: f64, start: Option<&[f64]>) -> Result<GeneralClosing> {
    let open = open_configuration(f);
    let start = start.unwrap_or(&open);
    check_close(f, y0, start)?;
    let Some(at) = closed_at(f, y0, start) else {
        return Ok(GeneralClosing {
            y0,
            path: Vec::new(),
            outcome: Outcome::Escaped,
        });
    };
    let (path, outcome) = release_until(f, y0, at, PATH_STEP, &|_| false)?;
    Ok(GeneralClosing { y0, path, outcome })
}

// ---- walking away from a grasp ----------------------------------------------------------------

/// The grasp's branch of the general quasi-static path in one direction: from the grasp to where
/// the object escapes (the force vanishes again) or the branch ends.
#[derive(Debug, Clone, PartialEq)]
pub struct GeneralWalk {
    /// The direction.
    pub direction: Direction,
    /// The samples, from the grasp on, every [`WALK_STEP`] mm, and the end point last.
    pub samples: Vec<GeneralSample>,
    /// Where the branch ends (mm).
    pub end: f64,
    /// Why.
    pub stop: Stop,
}

/// The finger relaxed at a grasp, from the equilibrium's angles with its contacts and bounds
/// active.
fn at_grasp(f: &GeneralDesign, grasp: &GeneralEquilibrium) -> GeneralSample {
    let mut active: Vec<Active> = grasp
        .contacts
        .iter()
        .map(|c| Active::Contact(c.candidate))
        .collect();
    active.extend(grasp.limits.iter().map(|l| Active::Bound(l.joint, l.bound)));
    let r = relax(f, grasp.y, &grasp.angles, &active, STEP_ITERATIONS);
    sample(f, grasp.y, r)
}

/// Walk from the grasp in one direction along its branch of the path, until the force (in that
/// direction's sense: F out, -F in) vanishes, the finger snaps, the object reaches the palm or
/// the contact is lost. Each step follows the branch by [`follow`]: a snap is reported only where
/// the branch really ends (confirmed by retracing it to 1e-4 mm), a kink where a bound or contact
/// switches is walked through.
pub fn walk(f: &GeneralDesign, grasp: &GeneralEquilibrium, direction: Direction) -> GeneralWalk {
    let sgn = sign(direction);
    let first = at_grasp(f, grasp);
    let mut samples = vec![first];
    let limit = y_max(f);
    let resisting = |s: &GeneralSample| sgn * s.relaxed.force;
    let finish = |samples, end, stop| GeneralWalk {
        direction,
        samples,
        end,
        stop,
    };
    // What a branch that ends (`after`, the finger just past its end) ends in: a snap to another
    // state the model describes, else the object is lost.
    let ends_in = |after: &GeneralSample| {
        if modelled(f, after) {
            Stop::Snap
        } else {
            Stop::LostContact
        }
    };
    // Leave the equilibrium first: the resisting force is zero there.
    let mut left = false;
    loop {
        let s = samples
            .last()
            .expect("the walk starts at the grasp")
            .clone();
        let y = s.y;
        let yn = y + sgn * WALK_STEP;
        if yn <= f.robj {
            return finish(samples, f.robj, Stop::Palm);
        }
        if yn > limit {
            return finish(samples, y, Stop::LostContact);
        }
        // The branch toward yn ([`follow`]): `sn` is the finger at yn, or at the branch's end.
        let (sn, after) = match follow(f, &s, yn) {
            Follow::Continued(t) => (t, None),
            Follow::Ended { end, after } => (end, Some(after)),
        };
        if !left && (!modelled(f, &sn) || resisting(&sn) <= 0.0 || after.is_some()) {
            // The first step already lies past the grasp's resisting part (shorter than a step:
            // a grasp near the end of its branch) or past its end: start it [`LEAVE_STEP`] from
            // the grasp, as the paper finger's walk does, and step on from there. Where the
            // grasp resists nothing even that close, its branch ends at the grasp.
            let sd = match follow(f, &s, y + sgn * LEAVE_STEP) {
                Follow::Continued(t) => t,
                Follow::Ended { end, after } => {
                    let at = end.y;
                    let stop = ends_in(&after);
                    if end.y != y {
                        samples.push(end);
                    }
                    return finish(samples, at, stop);
                }
            };
            if !(modelled(f, &sd) && resisting(&sd) > 0.0) {
                return finish(samples, y, Stop::UnstableEquilibrium);
            }
            samples.push(sd);
            left = true;
            continue;
        }
        if !modelled(f, &sn) {
            let past = |t: &GeneralSample| !modelled(f, t);
            let end = branch_end(f, &s, sn.y, &past, &mut samples);
            return finish(samples, end, Stop::LostContact);
        }
        if left && resisting(&sn) <= 0.0 {
            // The force vanishes on the branch (before its end, if it ends within the step).
            let end = settle(f, &s, sn.y);
            let se = step_to(f, &s, end);
            let corner = se
                .relaxed
                .touching()
                .iter()
                .any(|c| matches!(c, Candidate::Corner(_)));
            samples.push(se);
            let stop = if corner {
                Stop::CornerEquilibrium
            } else {
                Stop::UnstableEquilibrium
            };
            return finish(samples, end, stop);
        }
        left = true;
        if let Some(after) = after {
            let end = sn.y;
            if end != y {
                samples.push(sn);
            }
            return finish(samples, end, ends_in(&after));
        }
        samples.push(sn);
    }
}

/// Bisect between the last sample of the branch (`a`) and the first position past its end
/// (`yb`) for the end of the branch, to 1e-4 mm: `past` tells a sample beyond it. The sample at
/// the end is added to `samples`.
fn branch_end(
    f: &GeneralDesign,
    a: &GeneralSample,
    yb: f64,
    past: &dyn Fn(&GeneralSample) -> bool,
    samples: &mut Vec<GeneralSample>,
) -> f64 {
    let mut s = a.clone();
    let mut yb = yb;
    let mut moved = false;
    for _ in 0..30 {
        if (yb - s.y).abs() < 1e-4 {
            break;
        }
        let ym = 0.5 * (s.y + yb);
        let sm = step_to(f, &s, ym);
        if past(&sm) {
            yb = ym;
        } else {
            s = sm;
            moved = true;
        }
    }
    let end = s.y;
    if moved {
        samples.push(s);
    }
    end
}

// ---- the quantities ---------------------------------------------------------------------------

/// The largest resisting force along a walk: the best sample, refined by a golden-section search
/// between its neighbours on the same branch.
fn peak(f: &GeneralDesign, w: &GeneralWalk) -> Peak {
    if held_by_palm(f, w) {
        return Peak {
            force: f64::INFINITY,
            y: w.end,
            end: w.end,
            stop: w.stop,
        };
    }
    let sgn = sign(w.direction);
    let force = |s: &GeneralSample| sgn * s.relaxed.force;
    let k =
        (0..w.samples.len()).max_by(|&a, &b| force(&w.samples[a]).total_cmp(&force(&w.samples[b])));
    let Some(k) = k else {
        return Peak {
            force: 0.0,
            y: w.end,
            end: w.end,
            stop: w.stop,
        };
    };
    let best = &w.samples[k];
    let (mut top, mut y) = (force(best), best.y);
    if k > 0 && k + 1 < w.samples.len() {
        let from = &w.samples[k - 1];
        // Only a converged relaxation on the branch counts (a maximiser picks up the error of
        // one that stopped early).
        let at = |yy: f64| {
            let s = step_to(f, from, yy);
            if touches(&s) && s.violations.is_empty() {
                force(&s)
            } else {
                f64::NEG_INFINITY
            }
        };
        let (mid, fm) = golden_max(at, from.y, w.samples[k + 1].y, 1e-5);
        if fm > top {
            (top, y) = (fm, mid);
        }
    }
    Peak {
        force: top.max(0.0),
        y,
        end: w.end,
        stop: w.stop,
    }
}

/// [`holding_force`] from the walks out and in.
pub fn holding_of(f: &GeneralDesign, out: &GeneralWalk, inward: &GeneralWalk) -> Holding {
    Holding {
        out: peak(f, out),
        inward: peak(f, inward),
    }
}

/// The holding force of a stable grasp: along the relaxed path from the grasp, the largest force
/// the grasp resists outward (F, pulled out) and inward (-F, pushed in), N, with the Y where it
/// peaks and where and why the branch ends.
pub fn holding_force(f: &GeneralDesign, grasp: &GeneralEquilibrium) -> Holding {
    holding_of(
        f,
        &walk(f, grasp, Direction::Out),
        &walk(f, grasp, Direction::In),
    )
}

/// Whether the walk pushes a grasp that rests on the palm into it: the palm, rigid, takes any
/// inward force, so nothing moves and the grasp does not give way in that direction (its
/// holding force and energy barrier that way are infinite; the JSON writes them as `null`).
fn held_by_palm(f: &GeneralDesign, w: &GeneralWalk) -> bool {
    w.direction == Direction::In
        && w.stop == Stop::Palm
        && w.samples.first().is_some_and(|s| at_palm(f, s.y))
}

fn rise(f: &GeneralDesign, w: &GeneralWalk) -> Rise {
    if held_by_palm(f, w) {
        return Rise {
            energy: f64::INFINITY,
            y: w.end,
            stop: w.stop,
        };
    }
    let v0 = w.samples.first().map_or(f64::NAN, |s| s.relaxed.energy);
    let best = w
        .samples
        .iter()
        .filter(|s| s.relaxed.energy.is_finite())
        .map(|s| (s.relaxed.energy, s.y))
        .max_by(|a, b| a.0.total_cmp(&b.0));
    let (e, y) = best.unwrap_or((v0, w.end));
    Rise {
        energy: (e - v0).max(0.0),
        y,
        stop: w.stop,
    }
}

/// [`barrier`] from the walks out and in.
pub fn barrier_of(f: &GeneralDesign, out: &GeneralWalk, inward: &GeneralWalk) -> Barrier {
    Barrier {
        out: rise(f, out),
        inward: rise(f, inward),
    }
}

/// The energy barrier of a stable grasp: the rise of V along the relaxed path from the grasp to
/// the highest point of its branch in each direction (N·mm), the integral of the force F dY.
pub fn barrier(f: &GeneralDesign, grasp: &GeneralEquilibrium) -> Barrier {
    barrier_of(
        f,
        &walk(f, grasp, Direction::Out),
        &walk(f, grasp, Direction::In),
    )
}

/// The stiffness of a grasp, dF/dY = d²V*/dY² at the grasp (N/mm), V* the energy with the finger
/// relaxed. In z = (θ1..θM, Y) the active constraints (contacts, bounds) leave a tangent space
/// with orthonormal basis Z on which the Lagrangian's Hessian is Hr = Zᵀ (∇²V - Σ λk ∇²gk) Z
/// (the reduced Hessian of the general solver's stability test). With c = Zᵀ e_Y the direction
/// of Y on it, minimising ½ uᵀ Hr u at fixed cᵀ u = ΔY gives V* = ½ ΔY² / (cᵀ Hr⁻¹ c): the Schur
/// complement of Hr onto Y. Infinite when the constraints fix Y (the palm touches); NaN where the
/// energy or a constraint cannot be evaluated.
pub fn stiffness(f: &GeneralDesign, grasp: &GeneralEquilibrium) -> f64 {
    stiffness_at(f, grasp).unwrap_or(f64::NAN)
}

fn stiffness_at(f: &GeneralDesign, grasp: &GeneralEquilibrium) -> Option<f64> {
    let m = f.m();
    let n = m + 1;
    let mut z = grasp.angles.clone();
    z.push(grasp.y);
    let (tau, curv) = torques(f, &grasp.angles)?;
    let grad_v = DVector::from_fn(n, |k, _| if k < m { tau[k] } else { 0.0 });
    let mut hl = DMatrix::from_fn(n, n, |a, b| if a == b && a < m { curv[a] } else { 0.0 });
    let mut rows: Vec<DVector<f64>> = Vec::new();
    let mut curvatures: Vec<DMatrix<f64>> = Vec::new();
    for c in &grasp.contacts {
        let (g, h) = gap_derivatives(f, c.candidate, &z)?;
        rows.push(g);
        curvatures.push(h);
    }
    for l in &grasp.limits {
        let mut e = DVector::zeros(n);
        e[l.joint] = if l.bound == BoundKind::Max { -1.0 } else { 1.0 };
        rows.push(e);
        curvatures.push(DMatrix::zeros(n, n));
    }
    let jac = DMatrix::from_fn(rows.len(), n, |a, b| rows[a][b]);
    if !rows.is_empty() {
        let lambda = jac.transpose().svd(true, true).solve(&grad_v, 1e-14).ok()?;
        for (k, h) in curvatures.iter().enumerate() {
            hl -= h * lambda[k];
        }
    }
    let basis = tangent_basis(&jac);
    let hr = basis.transpose() * &hl * &basis;
    let hr = (&hr + hr.transpose()) * 0.5;
    let c: DVector<f64> = basis.row(m).transpose().into_owned();
    if c.norm() < 1e-12 {
        return Some(f64::INFINITY);
    }
    let x = hr.lu().solve(&c)?;
    let s = c.dot(&x);
    Some(1.0 / s)
}

// ---- the basin of attraction ----------------------------------------------------------------

/// The grasp's branch of the path in both directions, by increasing Y: (Y, θ) of its samples.
struct Branch(Vec<(f64, Vec<f64>)>);

impl Branch {
    fn of(walks: [&GeneralWalk; 2]) -> Branch {
        let mut pts: Vec<(f64, Vec<f64>)> = walks
            .iter()
            .flat_map(|w| w.samples.iter())
            .filter(|s| touches(s))
            .map(|s| (s.y, s.relaxed.angles.clone()))
            .collect();
        pts.sort_by(|a, b| a.0.total_cmp(&b.0));
        pts.dedup_by(|a, b| (a.0 - b.0).abs() < 1e-12);
        Branch(pts)
    }

    /// Whether the finger at (y, θ) lies on the branch: every angle within 1e-3 rad of the
    /// branch's, interpolated linearly (a snap jumps by more than 0.01 rad).
    fn holds(&self, y: f64, theta: &[f64]) -> bool {
        let k = self.0.partition_point(|p| p.0 < y);
        if k == 0 || k >= self.0.len() {
            return false;
        }
        let ((y0, t0), (y1, t1)) = (&self.0[k - 1], &self.0[k]);
        let u = (y - y0) / (y1 - y0);
        theta
            .iter()
            .zip(t0.iter().zip(t1))
            .all(|(t, (a, b))| (t - (a + (b - a) * u)).abs() < 1e-3)
    }
}

/// Whether closing at `y0` from `start` and releasing ends in the grasp at `y` (within 1e-3 mm).
/// The release stops early once the finger is on the grasp's branch (which leads to the grasp by
/// construction: the force points toward it all along).
/// `None` where the model cannot follow the path (a relaxation that does not converge): the
/// outcome is unknown there.
fn ends_in(f: &GeneralDesign, start: &[f64], branch: &Branch, y0: f64, y: f64) -> Option<bool> {
    if check_close(f, y0, start).is_err() {
        return Some(false);
    }
    let Some(at) = closed_at(f, y0, start) else {
        return Some(false);
    };
    if at.stop == RelaxStop::Converged && branch.holds(y0, &at.angles) {
        return Some(true);
    }
    let arrived = |s: &GeneralSample| branch.holds(s.y, &s.relaxed.angles);
    let (_, outcome) = release_until(f, y0, at, WALK_STEP, &arrived).ok()?;
    Some(match outcome {
        Outcome::Grasp(g) => g.is_nan() || (g - y).abs() < 1e-3,
        Outcome::Ejected => at_palm(f, y),
        Outcome::Escaped => false,
    })
}

/// Whether a grasp at `y` rests on the palm (Y = Robj): an object that reaches the palm
/// (`ejected`) ends in it.
pub fn at_palm(f: &GeneralDesign, y: f64) -> bool {
    (y - f.robj).abs() < 1e-9
}

/// One end of the basin: step away from the grasp by 1 mm until the outcome changes, then bisect
/// to [`BASIN_TOL`]. The mechanism is the end of the walk in that direction when the basin's end
/// lies on it (within 0.05 mm), a snap between finger states otherwise, and `not_converged`
/// where the next probe's path cannot be followed (the basin is known up to there only).
fn basin_end(
    f: &GeneralDesign,
    start: &[f64],
    grasp: &GeneralEquilibrium,
    branch: &Branch,
    w: &GeneralWalk,
) -> BasinEnd {
    let sgn = sign(w.direction);
    let (lo_y, hi_y) = (f.robj + 1e-6, y_max(f));
    let unknown = std::cell::Cell::new(false);
    let inn = |y0: f64| {
        let known = ends_in(f, start, branch, y0, grasp.y);
        unknown.set(known.is_none());
        known.unwrap_or(false)
    };
    let mut inside = grasp.y;
    let mut out = grasp.y;
    loop {
        out += sgn;
        if out <= lo_y || out >= hi_y {
            let edge = out.clamp(lo_y, hi_y);
            if inn(edge) {
                return BasinEnd {
                    y: edge,
                    mechanism: "range_end",
                };
            }
            out = edge;
            break;
        }
        if !inn(out) {
            break;
        }
        inside = out;
    }
    let mut unknown_out = unknown.get();
    while (out - inside).abs() > BASIN_TOL {
        let mid = 0.5 * (inside + out);
        if inn(mid) {
            inside = mid;
        } else {
            out = mid;
            unknown_out = unknown.get();
        }
    }
    let mechanism = if unknown_out {
        "not_converged"
    } else if (w.end - inside).abs() <= 0.05 {
        w.stop.name()
    } else {
        "snap"
    };
    BasinEnd {
        y: inside,
        mechanism,
    }
}

/// The basin from the walks out and in, closing from `start`.
pub fn basin_of(
    f: &GeneralDesign,
    grasp: &GeneralEquilibrium,
    start: &[f64],
    out: &GeneralWalk,
    inward: &GeneralWalk,
) -> Basin {
    let branch = Branch::of([out, inward]);
    Basin {
        lo: basin_end(f, start, grasp, &branch, inward),
        hi: basin_end(f, start, grasp, &branch, out),
    }
}

/// The basin of attraction of a stable grasp: the interval of Y0 from which the object, held
/// while the finger closes from the open hand ([`open_configuration`]) and then released, ends in
/// this grasp; its ends found to [`BASIN_TOL`] by bisection on the outcome of [`close`], with the
/// mechanism that bounds each.
pub fn basin(f: &GeneralDesign, grasp: &GeneralEquilibrium) -> Basin {
    basin_from(f, grasp, &open_configuration(f))
}

/// [`basin`] with the finger closing from `start` (θ1..θM, rad).
pub fn basin_from(f: &GeneralDesign, grasp: &GeneralEquilibrium, start: &[f64]) -> Basin {
    let out = walk(f, grasp, Direction::Out);
    let inward = walk(f, grasp, Direction::In);
    basin_of(f, grasp, start, &out, &inward)
}

/// The basin (closing from the open hand), holding force, barrier and stiffness of a stable
/// grasp.
pub fn quality(f: &GeneralDesign, grasp: &GeneralEquilibrium) -> Quality {
    quality_from(f, grasp, &open_configuration(f))
}

/// [`quality`] with the basin's closings starting from `start` (θ1..θM, rad).
pub fn quality_from(f: &GeneralDesign, grasp: &GeneralEquilibrium, start: &[f64]) -> Quality {
    let out = walk(f, grasp, Direction::Out);
    let inward = walk(f, grasp, Direction::In);
    Quality {
        basin: basin_of(f, grasp, start, &out, &inward),
        holding_force: holding_of(f, &out, &inward),
        barrier: barrier_of(f, &out, &inward),
        stiffness: stiffness(f, grasp),
    }
}

/// Whether an equilibrium is a stable valid grasp: the ones the quality measures describe.
pub fn is_stable_grasp(e: &GeneralEquilibrium) -> bool {
    e.valid() && e.stable()
}

/// The stable valid grasps of a general design with their quality.
pub fn grasp_qualities(f: &GeneralDesign) -> Vec<(GeneralEquilibrium, Quality)> {
    find_general_equilibria(f)
        .into_iter()
        .filter(is_stable_grasp)
        .map(|e| {
            let q = quality(f, &e);
            (e, q)
        })
        .collect()
}
