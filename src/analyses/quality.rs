//! How good a grasp is, not only whether it is stable (issue 12): what happens when the finger
//! closes on an object held at Y0 and the object is then released ([`close`]), from how far away
//! the object still ends in the grasp (the basin of attraction, [`basin`]), how hard it can be
//! pulled or pushed before it escapes ([`holding_force`]), how deep the energy well is
//! ([`barrier`]) and how stiff the grasp is ([`stiffness`]).
//!
//! Everything follows the quasi-static path of the pull-out experiment (Section II.D,
//! [`crate::analyses::pullout`]): at each object position the finger relaxes to the local minimum
//! of V it is in, and the force on the object is Fobj,y = ∂V/∂Y (envelope theorem). A released
//! object moves in the direction of the force, -sign(F) along Y, until the force vanishes with
//! positive slope (a stable grasp), the object reaches the palm (`ejected`) or the finger no
//! longer touches it (`escaped`, over the tip).

use std::f64::consts::PI;

use serde::Serialize;

use crate::analyses::pullout::{
    Finger, PathState, Relaxed, Sample, contact_energy, relax, sample, snap_at, snapped, step_to,
    touching_theta2,
};
use crate::error::{Error, Result};
use crate::finger::design::Design;
use crate::finger::equilibrium::{Equilibrium, State, find_equilibria};
use crate::general::design::GeneralDesign;
use crate::general::model::{chain, profile_distance};
use crate::numerics::optimize::golden_max;

/// Step of the object along Y when it is released (mm), as `close` prints the path.
pub const PATH_STEP: f64 = 0.1;

/// Step along a grasp's branch (mm) for the quality measures: zero crossings, the ends of the
/// branch and the force's peak are refined below it (bisection, golden-section search).
pub const WALK_STEP: f64 = 0.5;

/// First step from a grasp (mm) when a whole [`WALK_STEP`] already passes the end of the force
/// that resists the motion (the grasp lies that close to the end of its branch).
pub const LEAVE_STEP: f64 = 1e-3;

/// Tolerance of the basin's ends (mm): the bisection on the outcome stops below it.
pub const BASIN_TOL: f64 = 0.01;

/// Farthest the released object is followed from where it started (mm): the finger's reach.
fn y_max(f: &Design) -> f64 {
    f.l1() + f.l2() + f.d() + f.robj() + f.l0()
}

// ---- closing and release ---------------------------------------------------------------------

/// The finger's start configuration before it closes: (θ1, θ2) in rad.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Start {
    /// θ1 (rad), in (0, π).
    pub theta1: f64,
    /// θ2 (rad), in (-π, θ2ML].
    pub theta2: f64,
}

impl Start {
    /// The open hand: the proximal phalanx upright (θ1 = π/2: it has neither a bound nor a
    /// spring), the distal joint at its upper bound θ2ML, or at the spring's rest angle θ20
    /// without a limit.
    pub fn open(f: &Design) -> Start {
        Start {
            theta1: PI / 2.0,
            theta2: f.limit().unwrap_or(f.theta2_0()),
        }
    }

    /// The open hand for an object at `y0` (mm): [`Start::open`] where the object clears the
    /// finger there. Where it does not (an object wider than the open hand admits), the hand
    /// opens wider: the proximal joint turns outward, θ1 in (π/2, π) with θ2 unchanged, to
    /// [`WIDEN`] rad beyond the least θ1 at which the object clears both phalanges (bisected to
    /// 1e-9 rad). `None` where even the hand opened flat (θ1 → π) does not clear it.
    pub fn open_at(f: &Design, y0: f64) -> Option<Start> {
        let open = Start::open(f);
        let g = GeneralDesign::from_paper(f);
        let clear = |t1: f64| overlapped(f, &g, t1, open.theta2, y0).is_none();
        if clear(open.theta1) {
            return Some(open);
        }
        let (mut lo, mut hi) = (open.theta1, PI - 1e-6);
        if !clear(hi) {
            return None;
        }
        while hi - lo > 1e-9 {
            let m = 0.5 * (lo + hi);
            if clear(m) {
                hi = m;
            } else {
                lo = m;
            }
        }
        let wide = hi + WIDEN;
        let theta1 = if wide < PI && clear(wide) { wide } else { hi };
        Some(Start {
            theta1,
            theta2: open.theta2,
        })
    }
}

/// How much wider than the least clearing angle [`Start::open_at`] opens the hand (rad).
pub const WIDEN: f64 = 0.01;

/// The phalanx (0: proximal, 1: distal) that the object at (0, y0) overlaps with the finger at
/// (θ1, θ2), by the general model's profiles (the proximal phalanx's axis, the distal phalanx's
/// arc or line); `None` where it clears both.
fn overlapped(f: &Design, g: &GeneralDesign, t1: f64, t2: f64, y0: f64) -> Option<usize> {
    let (joints, phis) = chain(g, &[t1, t2]);
    (0..2).find(|&i| profile_distance(g, i, joints[i], phis[i], y0) < f.robj() - 1e-9)
}

/// How a released object ends.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Outcome {
    /// It settles in a stable equilibrium at this Y (mm).
    Grasp(f64),
    /// It is pushed into the palm (Y reaches Robj).
    Ejected,
    /// The finger loses it: the contact slides off (over the tip), or closing never touches it.
    Escaped,
}

impl Outcome {
    /// The JSON name: `grasp`, `ejected` or `escaped`.
    pub fn name(self) -> &'static str {
        match self {
            Outcome::Grasp(_) => "grasp",
            Outcome::Ejected => "ejected",
            Outcome::Escaped => "escaped",
        }
    }

    /// Where the object stops (mm): the grasp's Y, `None` otherwise.
    pub fn y(self) -> Option<f64> {
        match self {
            Outcome::Grasp(y) => Some(y),
            _ => None,
        }
    }
}

/// The result of [`close`]: the path of the released object and how it ends.
#[derive(Debug, Clone, PartialEq)]
pub struct Closing {
    /// Where the object was held while the finger closed (mm).
    pub y0: f64,
    /// The relaxed finger at each position of the released object, from Y0 on.
    pub path: Vec<Sample>,
    /// How it ends.
    pub outcome: Outcome,
}

fn bad(option: &str, value: impl std::fmt::Display, reason: &str) -> Error {
    Error::InvalidOption {
        option: option.into(),
        value: value.to_string(),
        reason: reason.into(),
    }
}

/// Check that the object at Y0 and the finger at `start` do not overlap and that `start` lies
/// within the joints' bounds.
fn check_close(f: &Design, y0: f64, start: &Start) -> Result<()> {
    if !y0.is_finite() {
        return Err(bad("--y0", y0, "must be a finite number"));
    }
    if y0 <= f.robj() {
        let reason = format!(
            "puts the object inside the palm (Y0 must exceed Robj = {})",
            f.robj()
        );
        return Err(bad("--y0", y0, &reason));
    }
    let (t1, t2) = (start.theta1, start.theta2);
    let text = format!("{t1},{t2}");
    if !(t1.is_finite() && t1 > 0.0 && t1 < PI) {
        return Err(bad(
            "--start",
            text,
            "θ1 must lie in (0, π) rad: the proximal phalanx above the palm",
        ));
    }
    if !(t2.is_finite() && t2 > -PI && t2 <= PI) {
        return Err(bad("--start", text, "θ2 must lie in (-π, π] rad"));
    }
    if let Some(ml) = f.limit().filter(|ml| t2 > ml + 1e-12) {
        let reason = format!("θ2 exceeds the mechanical limit θ2ML = {ml} rad");
        return Err(bad("--start", text, &reason));
    }
    // The object must not overlap a phalanx (the general model's profiles: the proximal
    // phalanx's axis, the distal phalanx's arc or line).
    let g = GeneralDesign::from_paper(f);
    if let Some(i) = overlapped(f, &g, t1, t2, y0) {
        let reason = format!(
            "puts the object inside the finger at the start configuration θ = ({t1}, {t2}) rad (it overlaps phalanx {})",
            i + 1
        );
        return Err(bad("--y0", y0, &reason));
    }
    Ok(())
}

/// θ2 - θ2c(θ1, Y): how far the distal phalanx is from touching the object (rad, positive when
/// open), `None` where it cannot touch it at this θ1.
fn opening(fc: &Finger, theta1: f64, theta2: f64, y: f64) -> Option<f64> {
    touching_theta2(fc, theta1, y).map(|(t2, _)| theta2 - t2)
}

/// Close the finger from `start` with the object held at `y0`: the joints move down the
/// gradient of V (the tendon and spring torques) until the distal phalanx touches the object,
/// then the finger relaxes on the contact to the local minimum of V it reaches. `Ok(None)` if
/// it closes without touching; an error if the proximal phalanx reaches the object first (a
/// power grasp, which the paper finger's model does not describe).
fn closed_at(fc: &Finger, y0: f64, start: &Start) -> Result<Option<Relaxed>> {
    match sweep(fc, y0, start) {
        Sweep::Distal(r) => Ok(Some(r)),
        Sweep::Nothing => Ok(None),
        Sweep::Proximal(t1, t2) => {
            let reason = format!(
                "the proximal phalanx reaches the object first as the finger closes (at θ = ({t1:.4}, {t2:.4}) rad): a power grasp, which the paper finger's model (contact on the distal phalanx) does not describe"
            );
            Err(bad("--y0", y0, &reason))
        }
    }
}

enum Sweep {
    Distal(Relaxed),
    Proximal(f64, f64),
    Nothing,
}

/// The closing path from `start` in closed form. With constant tendon torques and a linear
/// spring, the torques ∂V/∂θ (Eq. 15) are g1 = Fa r1 (constant) and g2 = Fa r2 + K (θ2 - θ20),
/// so the gradient flow dθ/dt = -∂V/∂θ gives θ1 = θ1s - Fa r1 t and θ2 relaxing exponentially
/// to θ2* = θ20 - Fa r2 / K (linearly, θ2s - Fa r2 t, with K = 0), held at θ2ML once it reaches
/// the limit (the flow toward θ2* is monotone, so the clamped path is min(θ2ML, free)).
/// Parameterised by u = θ1s - θ1 (rad), it returns (θ1, θ2) and |dθ2/du| there, which bounds
/// |dθ2/du| further along (the approach to θ2* slows down).
#[derive(Debug, Clone, Copy)]
struct ClosingPath {
    theta1: f64,
    theta2: f64,
    /// Fa r1 (N·mm).
    g1: f64,
    /// Fa r2 + K (θ2s - θ20) (N·mm): the distal torque at the start.
    g2: f64,
    k: f64,
    limit: Option<f64>,
}

impl ClosingPath {
    fn new(f: &Design, start: &Start) -> ClosingPath {
        ClosingPath {
            theta1: start.theta1,
            theta2: start.theta2,
            g1: f.fa() * f.r1(),
            g2: f.fa() * f.r2() + f.k() * (start.theta2 - f.theta2_0()),
            k: f.k(),
            limit: f.limit(),
        }
    }

    /// (θ1, θ2, |dθ2/du|) at u.
    fn at(&self, u: f64) -> (f64, f64, f64) {
        // θ2 - θ2s = -(g2 / K) (1 - exp(-K u / g1)), written with expm1 so that a small K
        // tends to the linear K = 0 path without cancellation.
        let (free, rate) = if self.k > 0.0 {
            let e = (-self.k * u / self.g1).exp_m1();
            (
                self.theta2 + self.g2 / self.k * e,
                (self.g2 / self.g1 * (1.0 + e)).abs(),
            )
        } else {
            (
                self.theta2 - self.g2 / self.g1 * u,
                (self.g2 / self.g1).abs(),
            )
        };
        match self.limit {
            Some(ml) if free >= ml => (self.theta1 - u, ml, 0.0),
            _ => (self.theta1 - u, free, rate),
        }
    }
}

/// Step along the closing path near the object (rad of path length): the resolution at which a
/// touch or an overlap of the proximal phalanx is looked for.
const SWEEP_STEP: f64 = 2e-3;

/// Follow the closing path ([`ClosingPath`]) to its first event: the proximal phalanx overlaps
/// the object (`Proximal`), the distal phalanx touches it (its opening θ2 - θ2c changes sign
/// between two steps: the touch is bisected on the path and the finger relaxed from there), or
/// the finger closes past θ1 = 0 or θ2 = -π without touching (`Nothing`). Far from the object the
/// steps are as long as the distances allow without skipping a contact: a point of the proximal
/// phalanx moves at most L1 per radian of u, one of the distal phalanx at most
/// (L1 + ρ) + ρ |dθ2/du| (ρ the distance from its joint to its far corner, the farthest point
/// of its profile), so while the object is at distance D from a profile (beyond Robj) a step of
/// (D - Robj) / speed cannot reach it. Near the object the steps are [`SWEEP_STEP`] long.
fn sweep(fc: &Finger, y0: f64, start: &Start) -> Sweep {
    let f = fc.f;
    let g = GeneralDesign::from_paper(f);
    let path = ClosingPath::new(f, start);
    let (a, b) = g.phalanges[1].corner();
    let rho = a.hypot(b);
    let l1 = f.l1();
    let margins = |t1: f64, t2: f64| {
        let j1 = [-f.l0(), 0.0];
        let j2 = [j1[0] + l1 * t1.cos(), l1 * t1.sin()];
        (
            profile_distance(&g, 0, j1, t1, y0) - f.robj(),
            profile_distance(&g, 1, j2, t1 + t2, y0) - f.robj(),
        )
    };
    let (mut u, (mut t1, mut t2, mut rate)) = (0.0, path.at(0.0));
    let mut gap = opening(fc, t1, t2, y0);
    loop {
        let (m1, m2) = margins(t1, t2);
        let fine = SWEEP_STEP / rate.hypot(1.0);
        let safe = (m1 / l1).min(m2 / (l1 + rho + rho * rate));
        let un = u + safe.clamp(fine, 0.1);
        let (n1, n2, nrate) = path.at(un);
        if n1 <= 0.0 || n2 <= -PI {
            return Sweep::Nothing;
        }
        if margins(n1, n2).0 < 0.0 {
            return Sweep::Proximal(n1, n2);
        }
        let next = opening(fc, n1, n2, y0);
        if let (Some(o), Some(p)) = (gap, next)
            && o > 0.0
            && p <= 0.0
        {
            // Touch between the two configurations: bisect on the opening along the path, to
            // 1e-10 rad (the finger then relaxes from there to its local minimum).
            let (mut lo, mut hi) = (u, un);
            while hi - lo > 1e-10 {
                let m = 0.5 * (lo + hi);
                let (m1, m2, _) = path.at(m);
                if opening(fc, m1, m2, y0).is_some_and(|o| o > 0.0) {
                    lo = m;
                } else {
                    hi = m;
                }
            }
            return match relax(fc, y0, path.at(hi).0) {
                Relaxed::NoContact => Sweep::Nothing,
                r => Sweep::Distal(r),
            };
        }
        (u, t1, t2, rate, gap) = (un, n1, n2, nrate, next);
    }
}

/// Follow the released object from the relaxed finger `at` at `y0`: it moves in the direction of
/// the force until the force changes sign (a grasp, refined by bisection), it reaches the palm,
/// or the finger no longer touches it.
fn release(fc: &Finger, y0: f64, at: Relaxed) -> (Vec<Sample>, Outcome) {
    release_until(fc, y0, at, PATH_STEP, &|_, _| None)
}

/// [`release`] with steps of `step` mm, stopped early as soon as `known` tells how a sample (moving in direction ±1)
/// ends: `Some(true)`, on a branch known to lead to the grasp, gives a grasp at Y = NaN;
/// `Some(false)`, on a path known to end elsewhere, gives `Escaped` (for "not in the grasp").
fn release_until(
    fc: &Finger,
    y0: f64,
    at: Relaxed,
    step: f64,
    known: &dyn Fn(&Sample, f64) -> Option<bool>,
) -> (Vec<Sample>, Outcome) {
    let f = fc.f;
    let (first, _) = sample(fc, y0, at);
    let mut path = vec![first];
    if !first.state.touches() {
        return (path, Outcome::Escaped);
    }
    let dir = if first.force > 0.0 { -1.0 } else { 1.0 };
    let (mut y, mut r, mut s) = (y0, at, first);
    let top = y0.max(y_max(f));
    loop {
        let yn = y + dir * step;
        if yn <= f.robj() {
            return (path, Outcome::Ejected);
        }
        if yn > top {
            return (path, Outcome::Escaped);
        }
        let rn = step_to(fc, Some(r), yn);
        let (sn, _) = sample(fc, yn, rn);
        // Only the contact matters for the object's motion along Y: a finger curled so far
        // that its contact no longer pinches ([`Sample::modelled`]) still pushes it by ∂V/∂Y.
        if !sn.state.touches() {
            path.push(sn);
            return (path, Outcome::Escaped);
        }
        if sn.theta1.is_some_and(|t| t <= 1e-9) {
            // The proximal phalanx has folded flat onto the palm: the finger collapses onto
            // the palm with the object, which is pushed into it.
            path.push(sn);
            return (path, Outcome::Ejected);
        }
        match known(&sn, dir) {
            Some(true) => {
                path.push(sn);
                return (path, Outcome::Grasp(f64::NAN));
            }
            Some(false) => {
                path.push(sn);
                return (path, Outcome::Escaped);
            }
            None => {}
        }
        if sn.force * s.force <= 0.0 {
            // The force changes sign between y and yn: the object stops where it vanishes.
            let stop = settle(fc, (y, r, s.force), (yn, sn.force));
            path.push(sn);
            return (path, Outcome::Grasp(stop));
        }
        path.push(sn);
        (y, r, s) = (yn, rn, sn);
    }
}

/// Where the force vanishes between `a` (y, the finger there, its force) and `b` (y, force), on
/// the branch followed from `a`: bisection to 1e-5 mm (linear interpolation where the finger
/// snaps in between, and the force jumps).
fn settle(fc: &Finger, a: (f64, Relaxed, f64), b: (f64, f64)) -> f64 {
    let (mut ya, ra, fa) = a;
    let (mut yb, _) = b;
    let mut r = ra;
    for _ in 0..40 {
        if (yb - ya).abs() < 1e-5 {
            break;
        }
        let ym = 0.5 * (ya + yb);
        let rm = step_to(fc, Some(r), ym);
        let (sm, _) = sample(fc, ym, rm);
        if !sm.state.touches() {
            break;
        }
        if sm.force * fa > 0.0 {
            (ya, r) = (ym, rm);
        } else {
            yb = ym;
        }
    }
    0.5 * (ya + yb)
}

/// Close the finger on the object held at `y0` (from `start`, default the open hand for an
/// object there, [`Start::open_at`]), then release the object and follow it (issue 12, item 1).
/// Errors name the value: Y0 inside the palm or the finger, a start outside the joints' bounds.
pub fn close(f: &Design, y0: f64, start: Option<Start>) -> Result<Closing> {
    let start = start
        .or_else(|| y0.is_finite().then(|| Start::open_at(f, y0)).flatten())
        .unwrap_or_else(|| Start::open(f));
    check_close(f, y0, &start)?;
    let fc = Finger::new(f);
    let Some(at) = closed_at(&fc, y0, &start)? else {
        return Ok(Closing {
            y0,
            path: Vec::new(),
            outcome: Outcome::Escaped,
        });
    };
    let (path, outcome) = release(&fc, y0, at);
    Ok(Closing { y0, path, outcome })
}

// ---- walking away from a grasp ----------------------------------------------------------------

/// Which way the object is moved from the grasp.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Direction {
    /// Pulled out, away from the palm (+Y).
    Out,
    /// Pushed in, toward the palm (-Y).
    In,
}

impl Direction {
    fn sign(self) -> f64 {
        match self {
            Direction::Out => 1.0,
            Direction::In => -1.0,
        }
    }
}

/// Why a walk from the grasp stopped: the end of the grasp's branch of the path.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Stop {
    /// The force vanished again on the profile: an unstable free or limit equilibrium.
    UnstableEquilibrium,
    /// The force vanished with the end corner touching: the end-corner equilibrium.
    CornerEquilibrium,
    /// The finger's local minimum disappeared and it snapped to another state.
    Snap,
    /// The finger lost the object (the contact slid off, or it no longer pinches).
    LostContact,
    /// The object reached the palm.
    Palm,
}

impl Stop {
    /// The JSON name.
    pub fn name(self) -> &'static str {
        match self {
            Stop::UnstableEquilibrium => "unstable_equilibrium",
            Stop::CornerEquilibrium => "corner_equilibrium",
            Stop::Snap => "snap",
            Stop::LostContact => "lost_contact",
            Stop::Palm => "palm",
        }
    }
}

/// The grasp's branch of the quasi-static path in one direction: from the grasp to where the
/// object escapes (the force vanishes again) or the branch ends.
#[derive(Debug, Clone, PartialEq)]
pub struct Walk {
    /// The direction.
    pub direction: Direction,
    /// The samples, from the grasp on, every [`WALK_STEP`] mm, and the end point last.
    pub samples: Vec<Sample>,
    /// Where and why it ended (mm).
    pub end: f64,
    /// Why.
    pub stop: Stop,
}

/// The finger at a grasp, in the state the paper solver found it in.
fn at_grasp(fc: &Finger, grasp: &Equilibrium) -> Relaxed {
    match grasp.state {
        State::Limit => Relaxed::Limit(grasp.theta1),
        State::Free => match relax(fc, grasp.y, grasp.theta1) {
            Relaxed::NoContact => Relaxed::Free(grasp.theta1),
            r => r,
        },
    }
}

/// Walk from the grasp in one direction along its branch of the path, until the force (in that
/// direction's sense: F out, -F in) vanishes, the finger snaps, the object reaches the palm or
/// the contact is lost.
pub fn walk(f: &Design, grasp: &Equilibrium, direction: Direction) -> Walk {
    let fc = Finger::new(f);
    let sign = direction.sign();
    let mut r = at_grasp(&fc, grasp);
    let (mut s, mut slope) = sample(&fc, grasp.y, r);
    let mut samples = vec![s];
    let mut y = grasp.y;
    let limit = y_max(f);
    let resisting = |s: &Sample| sign * s.force;
    // Leave the equilibrium first: the resisting force is zero there.
    let mut left = false;
    loop {
        let yn = y + sign * WALK_STEP;
        if yn <= f.robj() {
            return finish(samples, direction, f.robj(), Stop::Palm);
        }
        if yn > limit {
            return finish(samples, direction, y, Stop::LostContact);
        }
        let rn = step_to(&fc, Some(r), yn);
        let (sn, sl) = sample(&fc, yn, rn);
        let ends = !sn.state.touches() || !sn.modelled || resisting(&sn) <= 0.0;
        if !left && (ends || snapped(&fc, (y, r, &s), &sn, slope.abs().min(sl.abs()), WALK_STEP)) {
            // The first step already lies past the grasp's resisting part (shorter than a step:
            // a grasp near the end of its branch) or past its end: start it
            // [`LEAVE_STEP`] from the grasp, and step on from there (the next step then stops
            // where the resisting part ends). Where the grasp resists nothing even that close,
            // its branch ends at the grasp.
            let yd = y + sign * LEAVE_STEP;
            let rd = step_to(&fc, Some(r), yd);
            let (sd, sld) = sample(&fc, yd, rd);
            if !(sd.state.touches() && sd.modelled && resisting(&sd) > 0.0) {
                return finish(samples, direction, y, Stop::UnstableEquilibrium);
            }
            samples.push(sd);
            (y, r, s, slope) = (yd, rd, sd, sld);
            left = true;
            continue;
        }
        if !sn.state.touches() || !sn.modelled {
            let past = |s: &Sample| !s.state.touches() || !s.modelled;
            let end = branch_end(&fc, (y, r), yn, &past, &mut samples);
            return finish(samples, direction, end, Stop::LostContact);
        }
        if let Some((end, re)) = snap_at(&fc, (y, r, &s), &sn, slope.abs().min(sl.abs()), WALK_STEP)
        {
            // The branch ends where the finger jumps, located by the snap's confirmation; the
            // force may vanish on it first (an unstable equilibrium before the snap).
            let (se, _) = sample(&fc, end, re);
            if left && resisting(&se) <= 0.0 {
                let stop_at = settle(&fc, (y, r, s.force), (end, se.force));
                let (sz, _) = sample(&fc, stop_at, step_to(&fc, Some(r), stop_at));
                samples.push(sz);
                let stop = if sz.state == PathState::Corner {
                    Stop::CornerEquilibrium
                } else {
                    Stop::UnstableEquilibrium
                };
                return finish(samples, direction, stop_at, stop);
            }
            if end != y {
                samples.push(se);
            }
            return finish(samples, direction, end, Stop::Snap);
        }
        if left && resisting(&sn) <= 0.0 {
            let end = settle(&fc, (y, r, s.force), (yn, sn.force));
            let (se, _) = sample(&fc, end, step_to(&fc, Some(r), end));
            samples.push(se);
            let stop = if se.state == PathState::Corner {
                Stop::CornerEquilibrium
            } else {
                Stop::UnstableEquilibrium
            };
            return Walk {
                direction,
                samples,
                end,
                stop,
            };
        }
        left = left || resisting(&sn) > 0.0;
        samples.push(sn);
        (y, r, s, slope) = (yn, rn, sn, sl);
    }
}

/// Bisect between the last sample of the branch (`a`) and the first past its end (`yb`) for the
/// end of the branch, to 1e-4 mm: `past` tells a sample beyond it. The sample at the end is
/// added to `samples`.
fn branch_end(
    fc: &Finger,
    a: (f64, Relaxed),
    yb: f64,
    past: &dyn Fn(&Sample) -> bool,
    samples: &mut Vec<Sample>,
) -> f64 {
    let (mut ya, mut r) = a;
    let mut yb = yb;
    for _ in 0..30 {
        if (yb - ya).abs() < 1e-4 {
            break;
        }
        let ym = 0.5 * (ya + yb);
        let rm = step_to(fc, Some(r), ym);
        let (sm, _) = sample(fc, ym, rm);
        if past(&sm) {
            yb = ym;
        } else {
            (ya, r) = (ym, rm);
        }
    }
    if ya != a.0 {
        samples.push(sample(fc, ya, r).0);
    }
    ya
}

fn finish(samples: Vec<Sample>, direction: Direction, end: f64, stop: Stop) -> Walk {
    Walk {
        direction,
        samples,
        end,
        stop,
    }
}

// ---- the quantities ---------------------------------------------------------------------------

/// The largest force the grasp resists in one direction (N), where it peaks (mm), and where and
/// why the branch ends.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Peak {
    /// The force (N): F pulled out, -F pushed in; positive.
    pub force: f64,
    /// Where it peaks (mm).
    pub y: f64,
    /// Where the branch ends (mm).
    pub end: f64,
    /// Why it ends.
    pub stop: Stop,
}

/// Holding force out and in (issue 12, item 3).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Holding {
    /// Pulled out (toward the basin's upper end).
    pub out: Peak,
    /// Pushed in (toward its lower end).
    #[serde(rename = "in")]
    pub inward: Peak,
}

impl Holding {
    /// The weaker direction: the smaller of the forces out and in (N) and its direction (`out`
    /// where they are equal). The one rule by which a map's `holding_force` metric and the
    /// holding-force objective of `design` read a grasp's holding force, for every finger model.
    pub fn weakest(&self) -> (f64, Direction) {
        if self.inward.force < self.out.force {
            (self.inward.force, Direction::In)
        } else {
            (self.out.force, Direction::Out)
        }
    }
}

/// The largest resisting force along a walk: the best sample, refined by a golden-section
/// search between its neighbours on the same branch (the force may peak at a kink, where the
/// contact passes from the profile to the corner).
fn peak(f: &Design, w: &Walk) -> Peak {
    let sign = w.direction.sign();
    let fc = Finger::new(f);
    let k = (0..w.samples.len())
        .max_by(|&a, &b| (sign * w.samples[a].force).total_cmp(&(sign * w.samples[b].force)));
    let Some(k) = k else {
        return Peak {
            force: 0.0,
            y: w.end,
            end: w.end,
            stop: w.stop,
        };
    };
    let best = w.samples[k];
    let (mut force, mut y) = (sign * best.force, best.y);
    if k > 0 && k + 1 < w.samples.len() {
        let from = w.samples[k - 1];
        let at = |yy: f64| {
            let r = step_to(&fc, Some(resume(&from)), yy);
            let (s, _) = sample(&fc, yy, r);
            if s.state.touches() {
                sign * s.force
            } else {
                f64::NEG_INFINITY
            }
        };
        let (m, fm) = golden_max(at, from.y, w.samples[k + 1].y, 1e-5);
        if fm > force {
            (force, y) = (fm, m);
        }
    }
    Peak {
        force: force.max(0.0),
        y,
        end: w.end,
        stop: w.stop,
    }
}

/// The finger of a sample, to continue the path from it ([`step_to`] relaxes from its θ1).
pub(crate) fn resume(s: &Sample) -> Relaxed {
    s.theta1.map_or(Relaxed::NoContact, Relaxed::Free)
}

/// The holding force of a stable grasp: along the relaxed path from the grasp, the largest force
/// the grasp resists outward (F, pulled out) and inward (-F, pushed in), N, with the Y where it
/// peaks.
pub fn holding_force(f: &Design, grasp: &Equilibrium) -> Holding {
    holding_of(
        f,
        &walk(f, grasp, Direction::Out),
        &walk(f, grasp, Direction::In),
    )
}

/// [`holding_force`] from the walks out and in.
pub fn holding_of(f: &Design, out: &Walk, inward: &Walk) -> Holding {
    Holding {
        out: peak(f, out),
        inward: peak(f, inward),
    }
}

/// The rise of V from the grasp to the highest point of its branch in one direction (N·mm),
/// where that is (mm), and why the branch ends.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Rise {
    /// V(there) - V(grasp) (N·mm), >= 0.
    pub energy: f64,
    /// Where V is highest (mm): the escape point.
    pub y: f64,
    /// Why the branch ends.
    pub stop: Stop,
}

/// Energy barrier out and in (issue 12, item 3).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Barrier {
    /// Toward the basin's upper end.
    pub out: Rise,
    /// Toward its lower end.
    #[serde(rename = "in")]
    pub inward: Rise,
}

fn rise(w: &Walk) -> Rise {
    let v0 = w.samples.first().and_then(|s| s.energy).unwrap_or(f64::NAN);
    let best = w
        .samples
        .iter()
        .filter_map(|s| s.energy.map(|e| (e, s.y)))
        .max_by(|a, b| a.0.total_cmp(&b.0));
    let (e, y) = best.unwrap_or((v0, w.end));
    Rise {
        energy: (e - v0).max(0.0),
        y,
        stop: w.stop,
    }
}

/// The energy barrier of a stable grasp: the rise of V along the relaxed path from the grasp to
/// the lowest escape point in each direction (N·mm), the integral of the force F dY.
pub fn barrier(f: &Design, grasp: &Equilibrium) -> Barrier {
    barrier_of(
        &walk(f, grasp, Direction::Out),
        &walk(f, grasp, Direction::In),
    )
}

/// [`barrier`] from the walks out and in.
pub fn barrier_of(out: &Walk, inward: &Walk) -> Barrier {
    Barrier {
        out: rise(out),
        inward: rise(inward),
    }
}

/// The stiffness of a grasp, dF/dY at the grasp (N/mm): d²V/dY² along the relaxed path. Free
/// finger: the Hessian of V(θ1, Y) reduced on θ1 (its Schur complement, V_YY - V_θY²/V_θθ).
/// Against the limit: V = Fa r1 θ1(Y) + const with θ1(Y) from θ2(θ1, Y) = θ2ML, so
/// dF/dY = Fa r1 θ1''(Y), θ1'' by implicit differentiation.
pub fn stiffness(f: &Design, grasp: &Equilibrium) -> f64 {
    let fc = Finger::new(f);
    let y = grasp.y;
    match at_grasp(&fc, grasp) {
        Relaxed::Free(t) => {
            let q = nalgebra::SVector::from([t, y]);
            num_dual::hessian(
                |v: nalgebra::SVector<_, 2>| contact_energy(&fc, v[0], v[1]),
                &q,
            )
            .map_or(f64::NAN, |(_, _, h)| {
                h[(1, 1)] - h[(0, 1)] * h[(0, 1)] / h[(0, 0)]
            })
        }
        Relaxed::Limit(t) => {
            let q = nalgebra::SVector::from([t, y]);
            num_dual::hessian(
                |v: nalgebra::SVector<_, 2>| touching_theta2(&fc, v[0], v[1]).map(|r| r.0),
                &q,
            )
            .map_or(f64::NAN, |(_, g, h)| {
                let d1 = -g[1] / g[0];
                let d2 = -(h[(1, 1)] + 2.0 * h[(0, 1)] * d1 + h[(0, 0)] * d1 * d1) / g[0];
                // ∂V/∂θ1 at fixed θ2 is Fa r1 (Eq. 15).
                f.fa() * f.r1() * d2
            })
        }
        Relaxed::NoContact => f64::NAN,
    }
}

/// One end of a basin of attraction.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct BasinEnd {
    /// The last Y0 (mm) whose release ends in the grasp, to [`BASIN_TOL`].
    pub y: f64,
    /// What bounds it: an unstable equilibrium, the end-corner equilibrium, a snap between finger
    /// states, or the search range.
    pub mechanism: &'static str,
}

/// The basin of attraction of a grasp: the interval of Y0 from which closing and release end in
/// it (issue 12, item 2).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Basin {
    /// The lower end.
    pub lo: BasinEnd,
    /// The upper end.
    pub hi: BasinEnd,
}

/// The grasp's branch of the path in both directions, by increasing Y: (Y, θ1) of its samples.
struct Branch(Vec<(f64, f64)>);

impl Branch {
    fn of(walks: [&Walk; 2]) -> Branch {
        let mut pts: Vec<(f64, f64)> = walks
            .iter()
            .flat_map(|w| w.samples.iter())
            .filter_map(|s| s.theta1.map(|t| (s.y, t)))
            .collect();
        pts.sort_by(|a, b| a.0.total_cmp(&b.0));
        pts.dedup_by(|a, b| (a.0 - b.0).abs() < 1e-12);
        Branch(pts)
    }

    /// Whether the finger at (y, θ1) lies on the branch: θ1 within 1e-3 rad of the branch's,
    /// interpolated linearly (a snap jumps by more than 0.01 rad).
    fn holds(&self, y: f64, theta1: f64) -> bool {
        let k = self.0.partition_point(|p| p.0 < y);
        if k == 0 || k >= self.0.len() {
            return false;
        }
        let ((y0, t0), (y1, t1)) = (self.0[k - 1], self.0[k]);
        let t = t0 + (t1 - t0) * (y - y0) / (y1 - y0);
        (theta1 - t).abs() < 1e-3
    }
}

/// Releases that did not end in the grasp: the smooth pieces of their paths (split where θ1
/// jumps by more than 0.01 rad between samples, a snap) with their direction of motion (+Y).
/// A later release that reaches one of these pieces (θ1 within 1e-3 rad of it, the rule of
/// [`Branch::holds`]) moves on as that one did, so it does not end in the grasp either.
type Lost = Vec<(Branch, bool)>;

/// Whether closing at `y0` from the open hand ([`Start::open_at`]) and releasing ends in the grasp at `y` (within
/// 1e-3 mm). The release stops early once the finger is on the grasp's branch (which leads to
/// the grasp by construction: the force points toward it all along), or in a state that an
/// earlier release passed through without ending in the grasp (`lost`, which it extends).
fn ends_in(fc: &Finger, branch: &Branch, lost: &mut Lost, y0: f64, y: f64) -> bool {
    let f = fc.f;
    if y0 <= f.robj() {
        return false;
    }
    let Some(start) = Start::open_at(f, y0) else {
        return false;
    };
    let Ok(Some(at)) = closed_at(fc, y0, &start) else {
        return false;
    };
    if at.theta1().is_some_and(|t| branch.holds(y0, t)) {
        return true;
    }
    let known = |s: &Sample, dir: f64| {
        let t = s.theta1?;
        if branch.holds(s.y, t) {
            return Some(true);
        }
        lost.iter()
            .any(|(b, up)| *up == (dir > 0.0) && b.holds(s.y, t))
            .then_some(false)
    };
    let (path, outcome) = release_until(fc, y0, at, WALK_STEP, &known);
    let inside = match outcome {
        Outcome::Grasp(g) => g.is_nan() || (g - y).abs() < 1e-3,
        _ => false,
    };
    if !inside && path.len() > 2 {
        // The samples before the last (where the path ended: it may have crossed into a grasp
        // between it and the one before), in smooth pieces.
        let up = path[0].force <= 0.0;
        let pts: Vec<(f64, f64)> = path[..path.len() - 1]
            .iter()
            .filter_map(|s| s.theta1.map(|t| (s.y, t)))
            .collect();
        for piece in pts.chunk_by(|a, b| (a.1 - b.1).abs() <= 0.01) {
            if piece.len() > 1 {
                let mut piece = piece.to_vec();
                piece.sort_by(|a, b| a.0.total_cmp(&b.0));
                lost.push((Branch(piece), up));
            }
        }
    }
    inside
}

/// One end of the basin: step away from the grasp by 1 mm until the outcome changes, then bisect
/// to [`BASIN_TOL`]. The mechanism is read off the grasp's branch: the end of the walk in that
/// direction when the basin's end lies on it (within 0.05 mm), a snap between finger states
/// otherwise (closing puts the finger in another state there).
fn basin_end(
    fc: &Finger,
    grasp: &Equilibrium,
    branch: &Branch,
    lost: &mut Lost,
    w: &Walk,
) -> BasinEnd {
    let f = fc.f;
    let sign = w.direction.sign();
    let (lo_y, hi_y) = (f.robj() + 1e-6, y_max(f));
    let mut inn = |y0: f64| ends_in(fc, branch, lost, y0, grasp.y);
    let mut inside = grasp.y;
    let step = 1.0;
    let mut out = grasp.y;
    loop {
        out += sign * step;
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
    while (out - inside).abs() > BASIN_TOL {
        let m = 0.5 * (inside + out);
        if inn(m) {
            inside = m;
        } else {
            out = m;
        }
    }
    let mechanism = if (w.end - inside).abs() <= 0.05 {
        w.stop.name()
    } else {
        "snap"
    };
    BasinEnd {
        y: inside,
        mechanism,
    }
}

/// [`basin`] from the walks out and in.
pub(crate) fn basin_of(f: &Design, grasp: &Equilibrium, out: &Walk, inward: &Walk) -> Basin {
    let fc = Finger::new(f);
    let branch = Branch::of([out, inward]);
    let mut lost = Lost::new();
    Basin {
        lo: basin_end(&fc, grasp, &branch, &mut lost, inward),
        hi: basin_end(&fc, grasp, &branch, &mut lost, out),
    }
}

/// The basin of attraction of a stable grasp: the interval of Y0 from which the object, held
/// while the finger closes from open ([`Start::open_at`]: opened wider where the object would
/// not fit the open hand) and then released, ends in this grasp; its
/// ends found to [`BASIN_TOL`] by bisection on the outcome of [`close`].
pub fn basin(f: &Design, grasp: &Equilibrium) -> Basin {
    let out = walk(f, grasp, Direction::Out);
    let inward = walk(f, grasp, Direction::In);
    basin_of(f, grasp, &out, &inward)
}

/// All four quantities of one stable grasp.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Quality {
    /// The basin of attraction.
    pub basin: Basin,
    /// The holding force.
    pub holding_force: Holding,
    /// The energy barrier.
    pub barrier: Barrier,
    /// The stiffness dF/dY (N/mm).
    pub stiffness: f64,
}

/// The basin, holding force, barrier and stiffness of a stable grasp.
pub fn quality(f: &Design, grasp: &Equilibrium) -> Quality {
    let out = walk(f, grasp, Direction::Out);
    let inward = walk(f, grasp, Direction::In);
    Quality {
        basin: basin_of(f, grasp, &out, &inward),
        holding_force: holding_of(f, &out, &inward),
        barrier: barrier_of(&out, &inward),
        stiffness: stiffness(f, grasp),
    }
}

/// The stable valid grasps of a design with their quality.
pub fn grasp_qualities(f: &Design) -> Vec<(Equilibrium, Quality)> {
    find_equilibria(f)
        .into_iter()
        .filter(Equilibrium::is_stable_grasp)
        .map(|e| {
            let q = quality(f, &e);
            (e, q)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A small deterministic generator (xorshift) for random designs.
    struct Rng(u64);
    impl Rng {
        fn next(&mut self) -> f64 {
            self.0 ^= self.0 << 13;
            self.0 ^= self.0 >> 7;
            self.0 ^= self.0 << 17;
            (self.0 >> 11) as f64 / (1u64 << 53) as f64
        }
        fn in_(&mut self, a: f64, b: f64) -> f64 {
            a + (b - a) * self.next()
        }
    }

    /// `pullout::first_touch`'s single pass (the contact in f64, the second-order probe only
    /// where it touches) finds the same θ1 as the plain definition it replaced, written here as
    /// it was: the grid from open, first the most open touch where closing lowers V, then the
    /// most open touch, then the limit's root (on random designs and Y from 20 to 220 mm).
    #[test]
    fn first_touch_is_the_two_scans_of_its_definition() {
        use crate::analyses::pullout::{Finger, first_touch, touching_theta2};
        use num_dual::{Dual2_64, DualStruct};
        let definition = |fc: &Finger, y: f64| -> Option<f64> {
            let n = 400;
            let grid = || {
                (1..n)
                    .rev()
                    .map(|i| std::f64::consts::PI * i as f64 / n as f64)
            };
            let exceeds = |t2: f64| fc.f.limit().is_some_and(|ml| t2 > ml);
            let touch = |t: f64| {
                let d = Dual2_64::from_re(t).derivative();
                let (t2, _) = touching_theta2(fc, d, Dual2_64::from(y))?;
                let v = crate::finger::energy::potential(fc.f, d, t2);
                (!exceeds(t2.re())).then_some(v.v1)
            };
            grid()
                .find(|&t| touch(t).is_some_and(|dv| dv > 0.0))
                .or_else(|| grid().find(|&t| touch(t).is_some()))
                .or_else(|| {
                    crate::analyses::pullout::limit_bound(fc.f, y, std::f64::consts::FRAC_PI_2)
                })
        };
        let mut compared = 0;
        for f in designs(0x0f1a_57ed, 60) {
            let fc = Finger::new(&f);
            for i in 0..290 {
                let y = 20.0 + 0.69 * i as f64;
                let (a, b) = (first_touch(&fc, y), definition(&fc, y));
                assert_eq!(a.map(f64::to_bits), b.map(f64::to_bits), "{f:?} at Y = {y}");
                compared += a.is_some() as usize;
            }
        }
        assert!(compared > 3000, "only {compared} touches compared");
    }

    /// Random designs: half around Table III's (Rph, Robj, θ2ML), half with every parameter
    /// varied as the property tests vary them (tests/oracle/designs.rs, `paperlike`), springs
    /// and straight phalanges included.
    fn designs(seed: u64, n: usize) -> Vec<Design> {
        let mut rng = Rng(seed);
        let mut out = Vec::new();
        while out.len() < n {
            let sets = if out.len() % 2 == 0 {
                vec![
                    format!("Rph={}", rng.in_(80.0, 200.0)),
                    format!("Robj={}", rng.in_(15.0, 45.0)),
                    format!("theta2_ml={}", rng.in_(0.7, 0.85)),
                ]
            } else {
                let mut vary = |x: f64| x * rng.in_(0.7, 1.3);
                let v = [40.0, 80.0, 85.0, 12.8, 4.7, 8.5].map(&mut vary);
                let r1 = v[4] / rng.in_(0.15, 0.9);
                let rph = if rng.next() < 0.15 {
                    "inf".to_string()
                } else {
                    rng.in_(60.0, 300.0).to_string()
                };
                let ml = if rng.next() < 0.2 {
                    "none".to_string()
                } else {
                    rng.in_(0.0, 1.3).to_string()
                };
                let (k, t20) = if rng.next() < 0.5 {
                    (0.0, 0.0)
                } else {
                    (rng.in_(0.0, 150.0), rng.in_(-0.6, 0.6))
                };
                vec![
                    format!("L0={}", v[0]),
                    format!("L1={}", v[1]),
                    format!("L2={}", v[2]),
                    format!("Fa={}", v[3]),
                    format!("r2={}", v[4]),
                    format!("d={}", v[5]),
                    format!("r1={r1}"),
                    format!("Rph={rph}"),
                    format!("theta2_ml={ml}"),
                    format!("K={k}"),
                    format!("theta2_0={t20}"),
                    format!("Robj={}", rng.in_(10.0, 60.0)),
                ]
            };
            if let Ok(f) = Design::from_sources(None, &sets) {
                out.push(f);
            }
        }
        out
    }

    /// One step of the gradient flow of V in the joints, normalised to length `h` (rad), the
    /// distal joint held at its limit: the stepping the closing used before its closed form.
    fn flow_step(f: &Design, t1: f64, t2: f64, h: f64) -> Option<(f64, f64)> {
        let g1 = f.fa() * f.r1();
        let g2 = f.fa() * f.r2() + f.k() * (t2 - f.theta2_0());
        let mut d2 = -g2;
        if f.limit().is_some_and(|ml| t2 >= ml - 1e-12) && d2 > 0.0 {
            d2 = 0.0;
        }
        let norm = g1.hypot(d2);
        let (n1, n2) = (t1 - h * g1 / norm, t2 + h * d2 / norm);
        Some((n1, f.limit().map_or(n2, |ml| n2.min(ml))))
    }

    /// The closing as it was before the closed form: normalised gradient steps of 2e-3 rad, the
    /// proximal phalanx and the opening checked at every step (a test-only copy).
    fn old_sweep(fc: &Finger, y0: f64, start: &Start) -> Sweep {
        let f = fc.f;
        let g = GeneralDesign::from_paper(f);
        let proximal = |t1: f64, t2: f64| {
            let (joints, phis) = chain(&g, &[t1, t2]);
            profile_distance(&g, 0, joints[0], phis[0], y0) < g.robj
        };
        let h = 2e-3;
        let (mut t1, mut t2) = (start.theta1, start.theta2);
        let mut gap = opening(fc, t1, t2, y0);
        for _ in 0..20_000 {
            let (n1, n2) = flow_step(f, t1, t2, h).unwrap();
            if n1 <= 0.0 || n2 <= -PI {
                return Sweep::Nothing;
            }
            if proximal(n1, n2) {
                return Sweep::Proximal(n1, n2);
            }
            let next = opening(fc, n1, n2, y0);
            if let (Some(a), Some(b)) = (gap, next)
                && a > 0.0
                && b <= 0.0
            {
                let (mut lo, mut hi) = (0.0, 1.0);
                for _ in 0..50 {
                    let m = 0.5 * (lo + hi);
                    let (m1, m2) = (t1 + m * (n1 - t1), t2 + m * (n2 - t2));
                    if opening(fc, m1, m2, y0).is_some_and(|o| o > 0.0) {
                        lo = m;
                    } else {
                        hi = m;
                    }
                }
                return match relax(fc, y0, t1 + hi * (n1 - t1)) {
                    Relaxed::NoContact => Sweep::Nothing,
                    r => Sweep::Distal(r),
                };
            }
            (t1, t2, gap) = (n1, n2, next);
        }
        Sweep::Nothing
    }

    #[test]
    fn the_closing_path_is_the_gradient_flow() {
        // The closed form against a dense stepping of the flow (steps of 1e-5 rad): θ2 at the
        // same θ1, from the open hand and from random starts below the limit.
        let mut rng = Rng(0x00c1_05ed);
        for f in designs(7, 40) {
            let open = Start::open(&f);
            let below = Start {
                theta1: rng.in_(0.8, 2.5),
                theta2: open.theta2 - rng.in_(0.0, 1.5),
            };
            for start in [open, below] {
                let path = ClosingPath::new(&f, &start);
                let (mut t1, mut t2) = (start.theta1, start.theta2);
                let mut worst: f64 = 0.0;
                while t1 > 0.05 && t2 > -PI {
                    (t1, t2) = flow_step(&f, t1, t2, 1e-5).unwrap();
                    let (p1, p2, _) = path.at(start.theta1 - t1);
                    assert!((p1 - t1).abs() < 1e-12);
                    worst = worst.max((p2 - t2).abs());
                }
                assert!(worst < 1e-4, "{f:?} from {start:?}: θ2 off by {worst}");
            }
        }
    }

    #[test]
    fn the_sweep_agrees_with_the_old_stepping() {
        // On random designs and object positions, closing along the closed-form path ends where
        // the old 2e-3 rad stepping ended: the same finger state, θ1 to 1e-6 rad (both relax from
        // their touch to the same local minimum), or the same refusal.
        let mut rng = Rng(0xc105_e000);
        let (mut same, mut cases) = (0, 0);
        for f in designs(11, 120) {
            let fc = Finger::new(&f);
            let start = Start::open(&f);
            for _ in 0..10 {
                let y0 = rng.in_(f.robj() + 1.0, y_max(&f));
                if check_close(&f, y0, &start).is_err() {
                    continue;
                }
                cases += 1;
                let (new, old) = (sweep(&fc, y0, &start), old_sweep(&fc, y0, &start));
                let ok = match (&new, &old) {
                    (Sweep::Distal(a), Sweep::Distal(b)) => {
                        std::mem::discriminant(a) == std::mem::discriminant(b)
                            && (a.theta1().unwrap() - b.theta1().unwrap()).abs() < 1e-6
                    }
                    (Sweep::Proximal(..), Sweep::Proximal(..))
                    | (Sweep::Nothing, Sweep::Nothing) => true,
                    _ => false,
                };
                if ok {
                    same += 1;
                } else {
                    let show = |s: &Sweep| match s {
                        Sweep::Distal(r) => format!("{r:?}"),
                        Sweep::Proximal(a, b) => format!("proximal {a} {b}"),
                        Sweep::Nothing => "nothing".into(),
                    };
                    eprintln!("{f:?} y0 {y0}: new {} old {}", show(&new), show(&old));
                }
            }
        }
        assert!(cases > 500, "{cases}");
        assert_eq!(same, cases);
    }
}
