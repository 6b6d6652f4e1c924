//! What the gripper's pull-out curve and grasp quality need of a gripper, written once for both
//! kinds: the paper-form gripper ([`Gripper`], MODEL.md's two-phalanx fingers, closed forms) and
//! the gripper of general fingers ([`GeneralGripper`], GENERAL.md). With the object held at
//! O = (X, Y) both fingers relax (each to the local minimum of its energy it reaches from where
//! it was); the relaxed energy V*(O) is then a function of the object's position alone, and
//! - the force that holds the object there is ∇V*(O) = (∂V/∂X, ∂V/∂Y) at the relaxed fingers
//!   (the envelope theorem; N), the negative of the force the fingers put on the object;
//! - its derivative, the object's 2×2 stiffness d²V*/dO² (N/mm), is the Schur complement of the
//!   Hessian (of the Lagrangian, with the fingers' active constraints) onto (X, Y).
//!
//! [`super::pullout::pullout`] and [`super::quality`] are written over this trait only.
//!
//! Units: mm, N, rad; energy N·mm.

use nalgebra::{DMatrix, DVector, Matrix2};

use super::general::{GeneralGripper, GripperConstraint, find_general_gripper_equilibria};
use super::pullout::{PulloutSpec, Relaxed, hold};
use super::quality::object_stiffness;
use super::{Gripper, Side};
use crate::general::model::energy;
use crate::general::pullout::{
    Active, Relaxed as GeneralRelaxed, SampleState, Stop, open_configuration, relax_at,
    relaxed_state,
};

/// Both fingers relaxed with the object held at (x, y).
#[derive(Debug, Clone, PartialEq)]
pub struct HeldAt<F> {
    /// The object's centre X (mm).
    pub x: f64,
    /// The object's centre Y (mm).
    pub y: f64,
    /// ∇V*(O) = (∂V/∂X, ∂V/∂Y) (N): the force that must act on the object to hold it there.
    pub force: [f64; 2],
    /// V at the relaxed fingers (N·mm).
    pub energy: f64,
    /// The object's 2×2 stiffness d²V*/dO² (N/mm), rows and columns (X, Y); NaN where the
    /// fingers' relaxed system is singular.
    pub stiffness: Matrix2<f64>,
    /// The left finger, then the right one.
    pub fingers: [F; 2],
}

impl<F> HeldAt<F> {
    /// The relaxed stiffness in X at fixed Y (N/mm): K_xx.
    pub fn stiffness_x(&self) -> f64 {
        self.stiffness[(0, 0)]
    }

    /// The stiffness in Y with X relaxed as well (N/mm): K_yy - K_xy² / K_xx, the slope of the
    /// pull-out force along y with the object free to slide in x.
    pub fn stiffness_y(&self) -> f64 {
        let k = &self.stiffness;
        k[(1, 1)] - k[(0, 1)] * k[(1, 0)] / k[(0, 0)]
    }
}

/// A stable grasp of a gripper, as the trait's algorithms start from it.
#[derive(Debug, Clone, PartialEq)]
pub struct GraspAt<F> {
    /// Its index among the gripper's equilibria (0-based, as `gripper equilibria` lists them).
    pub index: usize,
    /// The grasp with both fingers relaxed there.
    pub held: HeldAt<F>,
}

/// Why the relaxed fingers no longer hold the object, as [`GripperModel::lost`] sees it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LostHow {
    /// A finger's contact passed the tip of its distal phalanx (the paper's model, Eq. 12).
    OverTip(Side),
    /// A finger no longer touches the object, or a contact force fell to zero.
    LostContact(Side),
    /// A finger jumped to another configuration (its followed branch ended, or its state
    /// switched discontinuously).
    Jump(Side),
}

/// A gripper whose fingers can be relaxed with the object held: what the pull-out curve and
/// the grasp quality need.
pub trait GripperModel: Sync {
    /// One finger's relaxed configuration (the continuation's state).
    type Finger: Clone + std::fmt::Debug + PartialEq + Send + Sync;

    /// The object's radius Robj (mm).
    fn robj(&self) -> f64;

    /// The abscissae of the proximal joints (-L0_left, L0_right) (mm): the object is held
    /// between them.
    fn span(&self) -> (f64, f64);

    /// A force scale (N) for tolerances: an actuation moment over a finger's length.
    fn force_scale(&self) -> f64;

    /// A length scale (mm): the fingers' mean length.
    fn length(&self) -> f64;

    /// The default pull-out range: from Y = 44 mm (or Robj + 5 mm for a large object) to the
    /// longest finger's reach plus Robj, in 1 mm steps.
    fn default_pullout(&self) -> PulloutSpec;

    /// Both fingers relaxed with the object held at (x, y), continued from `from` (else each
    /// finger closes onto the object from its open configuration); `None` where a finger cannot
    /// hold the object there or it is not between the proximal joints.
    fn hold(
        &self,
        x: f64,
        y: f64,
        from: Option<&[Self::Finger; 2]>,
    ) -> Option<HeldAt<Self::Finger>>;

    /// Whether `next` continues `prev` without a jump (the same branch of each finger), and if
    /// not which finger jumped.
    fn continues(&self, prev: &[Self::Finger; 2], next: &[Self::Finger; 2]) -> Result<(), Side>;

    /// Why `hold` fails at (x, y) continued from `from` (where it held).
    fn lost(&self, x: f64, y: f64, from: &[Self::Finger; 2]) -> LostHow;

    /// One finger's state name for the reports (`free` / `limit` for the paper form; `profile`,
    /// `corner`, `power` for general fingers).
    fn state_name(&self, side: Side, f: &Self::Finger) -> &'static str;

    /// Every stable valid grasp with the object free (not on the palm), in the order of the
    /// gripper's equilibria.
    fn grasps(&self) -> Vec<GraspAt<Self::Finger>>;
}

// ---- the paper-form gripper ---------------------------------------------------------------------

impl GripperModel for Gripper {
    type Finger = Relaxed;

    fn robj(&self) -> f64 {
        Gripper::robj(self)
    }

    fn span(&self) -> (f64, f64) {
        (-self.left().l0(), self.right().l0())
    }

    fn force_scale(&self) -> f64 {
        self.moment(Side::Left) / self.left().l1()
    }

    fn length(&self) -> f64 {
        0.5 * (self.left().l1() + self.left().l2() + self.right().l1() + self.right().l2())
    }

    fn default_pullout(&self) -> PulloutSpec {
        PulloutSpec::default_for(self)
    }

    fn hold(&self, x: f64, y: f64, from: Option<&[Relaxed; 2]>) -> Option<HeldAt<Relaxed>> {
        let hints = from.map_or([None, None], |f| [Some(f[0].theta1), Some(f[1].theta1)]);
        let h = hold(self, x, y, hints)?;
        let d = &h.derivatives;
        let n = d.gradient.len();
        Some(HeldAt {
            x,
            y,
            force: [d.gradient[n - 2], d.gradient[n - 1]],
            energy: d.value,
            stiffness: object_stiffness(&d.hessian).unwrap_or(Matrix2::from_element(f64::NAN)),
            fingers: [h.left, h.right],
        })
    }

    fn continues(&self, prev: &[Relaxed; 2], next: &[Relaxed; 2]) -> Result<(), Side> {
        for (k, side) in Side::BOTH.into_iter().enumerate() {
            let (a, b) = (&prev[k], &next[k]);
            if (a.theta1 - b.theta1).abs() > JUMP || (a.theta2 - b.theta2).abs() > JUMP {
                return Err(side);
            }
        }
        Ok(())
    }

    fn lost(&self, x: f64, y: f64, from: &[Relaxed; 2]) -> LostHow {
        use crate::finger::geometry::{
            ContactPoint, beyond_tip, contact_point, theta2_from_contact,
        };
        for (k, side) in Side::BOTH.into_iter().enumerate() {
            let f = self.finger(side);
            let xf = side.sign() * x;
            if super::pullout::relax(f, xf, y, Some(from[k].theta1)).is_some() {
                continue;
            }
            // The contact of the configuration it was in, at the new position, at (or within
            // 1e-6 rad / 1e-4 mm of) the tip: it passed the tip (the ends are located to far
            // less than that); or the free closed form puts it beyond.
            let (t1, t2) = (from[k].theta1, from[k].theta2);
            let near = |c: ContactPoint| ContactPoint {
                psi: c.psi.map(|p| p + 1e-6),
                along: c.along + 1e-4,
            };
            let over = beyond_tip(f, &near(contact_point(f, t1, t2, xf, y)))
                || theta2_from_contact(f, t1, xf, y)
                    .is_some_and(|t2| beyond_tip(f, &contact_point(f, t1, t2, xf, y)));
            return if over {
                LostHow::OverTip(side)
            } else {
                LostHow::LostContact(side)
            };
        }
        LostHow::Jump(Side::Left)
    }

    fn state_name(&self, _side: Side, f: &Relaxed) -> &'static str {
        f.mode.state().name()
    }

    fn grasps(&self) -> Vec<GraspAt<Relaxed>> {
        super::find_gripper_equilibria(self)
            .into_iter()
            .enumerate()
            .filter(|(_, e)| e.is_stable_grasp())
            .filter_map(|(index, e)| {
                let hints = [Some(e.left.theta1), Some(e.right.theta1)];
                let h = hold(self, e.x, e.y, hints)?;
                let from = [h.left, h.right];
                let held = GripperModel::hold(self, e.x, e.y, Some(&from))?;
                Some(GraspAt { index, held })
            })
            .collect()
    }
}

/// The largest change of a finger's angle (rad) between two relaxations of a continuation that
/// still counts as the same branch (the continuations step by at most 0.02 rad).
const JUMP: f64 = 0.1;

// ---- the gripper of general fingers ------------------------------------------------------------

/// How many iterations one finger's relaxation may take.
const RELAX_ITERATIONS: usize = 3000;

impl GeneralGripper {
    /// One finger relaxed at the global object position (x, y), from `from` or the open hand.
    fn relax_finger(
        &self,
        side: Side,
        x: f64,
        y: f64,
        from: Option<&GeneralRelaxed>,
    ) -> Option<GeneralRelaxed> {
        let f = self.finger(side);
        let (start, act): (Vec<f64>, Vec<Active>) = match from {
            Some(r) => (r.angles.clone(), r.active.iter().map(|a| a.0).collect()),
            None => (open_configuration(f), Vec::new()),
        };
        let r = relax_at(f, [side.sign() * x, y], &start, &act, RELAX_ITERATIONS);
        (r.stop == Stop::Converged).then_some(r)
    }
}

impl GripperModel for GeneralGripper {
    type Finger = GeneralRelaxed;

    fn robj(&self) -> f64 {
        GeneralGripper::robj(self)
    }

    fn span(&self) -> (f64, f64) {
        // The general model has every phalanx: the object may pass a proximal joint's abscissa;
        // beyond the reach of both fingers nothing can hold it.
        let (l, r) = (self.finger(Side::Left), self.finger(Side::Right));
        (-l.l0 - l.reach(), r.l0 + r.reach())
    }

    fn force_scale(&self) -> f64 {
        // The largest actuation torque of either finger at its open configuration over its
        // reach (N); 1 N where the actuation has no torque there.
        let s = Side::BOTH
            .iter()
            .filter_map(|&side| {
                let f = self.finger(side);
                let (t, _) = crate::general::equilibria::torques(f, &open_configuration(f))?;
                Some(t.amax() / f.reach())
            })
            .fold(0.0, f64::max);
        if s > 0.0 && s.is_finite() { s } else { 1.0 }
    }

    fn length(&self) -> f64 {
        let len = |s: Side| -> f64 { self.finger(s).phalanges.iter().map(|p| p.length).sum() };
        0.5 * (len(Side::Left) + len(Side::Right))
    }

    fn default_pullout(&self) -> PulloutSpec {
        let robj = GeneralGripper::robj(self);
        let from = 44.0_f64.max(robj + 5.0);
        let reach = |s: Side| -> f64 {
            self.finger(s)
                .phalanges
                .iter()
                .map(|p| p.length)
                .sum::<f64>()
                + robj
        };
        let to = reach(Side::Left).max(reach(Side::Right)).max(from + 1.0);
        let samples = ((to - from).round() as usize + 1).clamp(2, super::pullout::MAX_SAMPLES);
        PulloutSpec { from, to, samples }
    }

    fn hold(
        &self,
        x: f64,
        y: f64,
        from: Option<&[GeneralRelaxed; 2]>,
    ) -> Option<HeldAt<GeneralRelaxed>> {
        let (lo, hi) = GripperModel::span(self);
        if !(x > lo && x < hi && y > GeneralGripper::robj(self)) {
            return None;
        }
        let left = self.relax_finger(Side::Left, x, y, from.map(|f| &f[0]))?;
        let right = self.relax_finger(Side::Right, x, y, from.map(|f| &f[1]))?;
        let fingers = [left, right];
        if fingers.iter().any(|r| r.touching().is_empty()) {
            return None;
        }
        let (force, stiffness) = relaxed_jet(self, &fingers, x, y)?;
        let energy = Side::BOTH
            .iter()
            .zip(&fingers)
            .map(|(&s, r)| energy::<f64>(self.finger(s), &r.angles))
            .sum::<Option<f64>>()?;
        Some(HeldAt {
            x,
            y,
            force,
            energy,
            stiffness,
            fingers,
        })
    }

    fn continues(
        &self,
        prev: &[GeneralRelaxed; 2],
        next: &[GeneralRelaxed; 2],
    ) -> Result<(), Side> {
        for (k, side) in Side::BOTH.into_iter().enumerate() {
            let jumped = prev[k]
                .angles
                .iter()
                .zip(&next[k].angles)
                .any(|(a, b)| (a - b).abs() > JUMP);
            if jumped {
                return Err(side);
            }
        }
        Ok(())
    }

    fn lost(&self, x: f64, y: f64, from: &[GeneralRelaxed; 2]) -> LostHow {
        for (k, side) in Side::BOTH.into_iter().enumerate() {
            match self.relax_finger(side, x, y, Some(&from[k])) {
                Some(r) if !r.touching().is_empty() => {}
                _ => return LostHow::LostContact(side),
            }
        }
        LostHow::Jump(Side::Left)
    }

    fn state_name(&self, side: Side, f: &GeneralRelaxed) -> &'static str {
        // The distal profile, its end corner or a power grasp: the same vocabulary as the
        // general pull-out's samples.
        let _ = side;
        general_state_name(f)
    }

    fn grasps(&self) -> Vec<GraspAt<GeneralRelaxed>> {
        find_general_gripper_equilibria(self)
            .into_iter()
            .enumerate()
            .filter(|(_, e)| e.valid() && e.stable() && e.palm.is_none())
            .filter_map(|(index, e)| {
                // Each finger relaxed at the grasp from its own configuration and active set.
                let from: Vec<GeneralRelaxed> = e
                    .fingers
                    .iter()
                    .map(|f| GeneralRelaxed {
                        angles: f.angles.clone(),
                        active: f
                            .contacts
                            .iter()
                            .map(|c| (Active::Contact(c.candidate), c.force))
                            .chain(
                                f.limits
                                    .iter()
                                    .map(|l| (Active::Bound(l.joint, l.bound), l.multiplier)),
                            )
                            .collect(),
                        energy: f64::NAN,
                        force: f64::NAN,
                        stop: Stop::Converged,
                    })
                    .collect();
                let from: [GeneralRelaxed; 2] = from.try_into().ok()?;
                let held = GripperModel::hold(self, e.x, e.y, Some(&from))?;
                Some(GraspAt { index, held })
            })
            .collect()
    }
}

/// The report's name of a general finger's state.
fn state_name_of(s: SampleState) -> &'static str {
    match s {
        SampleState::Profile => "profile",
        SampleState::Corner => "corner",
        SampleState::Power => "power",
        SampleState::NoContact => "no_contact",
    }
}

/// A relaxed general finger's state name (`profile`, `corner`, `power`, `no_contact`): the
/// general pull-out's rule ([`relaxed_state`]).
pub fn general_state_name(r: &GeneralRelaxed) -> &'static str {
    state_name_of(relaxed_state(r))
}

/// ∇V*(O) and d²V*/dO² of the general gripper at relaxed fingers: the force -Σ λ ∂g/∂O over the
/// active contacts (the envelope theorem) and the Schur complement of the KKT matrix onto
/// (X, Y) ([`super::general::schur_onto_object`]), exact derivatives of the gaps
/// ([`crate::general::model::gap_jet`]) and of the joints' energies.
fn relaxed_jet(
    g: &GeneralGripper,
    fingers: &[GeneralRelaxed; 2],
    x: f64,
    y: f64,
) -> Option<([f64; 2], Matrix2<f64>)> {
    let ml = g.finger(Side::Left).m();
    let n = ml + g.finger(Side::Right).m() + 2;
    let mut z: Vec<f64> = fingers[0].angles.clone();
    z.extend(&fingers[1].angles);
    z.extend([x, y]);
    let mut hl = DMatrix::zeros(n, n);
    let mut rows: Vec<DVector<f64>> = Vec::new();
    let mut force = [0.0, 0.0];
    for (k, side) in Side::BOTH.into_iter().enumerate() {
        let f = g.finger(side);
        let o = if k == 0 { 0 } else { ml };
        let m = f.m();
        let (_, c) = crate::general::equilibria::torques(f, &z[o..o + m])?;
        for j in 0..m {
            hl[(o + j, o + j)] += c[j];
        }
        for (a, lambda) in &fingers[k].active {
            let c = match *a {
                Active::Contact(c) => GripperConstraint::Contact(side, c),
                Active::Bound(j, b) => GripperConstraint::Bound(side, j, b),
            };
            let (_, grad, hess) = super::general::constraint_jet(g, c, &z)?;
            hl -= &hess * *lambda;
            force[0] -= lambda * grad[n - 2];
            force[1] -= lambda * grad[n - 1];
            rows.push(grad);
        }
    }
    let jac = DMatrix::from_fn(rows.len(), n, |a, b| rows[a][b]);
    let s = super::general::schur_onto_object(&hl, &jac)
        .map_or(Matrix2::from_element(f64::NAN), |s| {
            Matrix2::new(s[0][0], s[0][1], s[1][0], s[1][1])
        });
    Some((force, s))
}
