//! Two-finger grippers: a left and a right finger on either side of the line of symmetry x = 0
//! and a cylindrical object free in x and y (the paper's Section II.A reference gripper and its
//! Section IV.B extension).
//!
//! Frame (MODEL.md, extended): the left finger is the single-finger model's finger, proximal
//! joint at (-L0, 0); the right finger is its mirror image in x = 0, with its own design, so its
//! proximal joint is at (+L0_right, 0). Each finger's formulas are evaluated in its own frame,
//! where it is a left finger: the object at (X, Y) is at (X, Y) for the left finger and at
//! (-X, Y) for the right one. Angles θ1, θ2 are each finger's own (for the right finger, measured
//! in the mirrored frame, so that both fingers close by decreasing θ1 and θ2).
//!
//! The energy is the sum of the fingers' energies (Eqs. 1, 7, 15):
//! V(q) = V_left(θ1L; X, Y) + V_right(θ1R; -X, Y), with generalized coordinates q = (θ1L, θ1R,
//! X, Y), a finger's θ1 present only while it is free (against its limit θ1 follows from the
//! contact condition). See [`energy`] for V and its exact Hessian, [`equilibrium`] for every
//! equilibrium, [`sweep`] for the Section II.A classification, [`pullout`] for the pull-out curve.
//!
//! Units: mm, N, rad; energy N·mm.

pub mod curves;
pub mod energy;
pub mod equilibrium;
pub mod general;
pub mod map;
pub mod model;
pub mod pullout;
pub mod quality;
pub mod report;
pub mod sweep;

use std::fmt;
use std::path::Path;

use serde::Serialize;

use crate::error::{Error, Origin, Result};
use crate::finger::design::{Design, Param, RawDesign, Value};

pub use equilibrium::{FingerAt, GripperEquilibrium, find_gripper_equilibria};

/// One of the two fingers.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Side {
    /// The finger whose proximal joint is at (-L0, 0).
    Left,
    /// The mirror-image finger, proximal joint at (+L0, 0).
    Right,
}

impl Side {
    /// Both sides, left first.
    pub const BOTH: [Side; 2] = [Side::Left, Side::Right];

    /// The JSON name.
    pub fn name(self) -> &'static str {
        match self {
            Side::Left => "left",
            Side::Right => "right",
        }
    }

    /// +1 for the left finger, -1 for the right: the object at global X is at `sign · X` in the
    /// finger's own frame.
    pub fn sign(self) -> f64 {
        match self {
            Side::Left => 1.0,
            Side::Right => -1.0,
        }
    }
}

impl fmt::Display for Side {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// A two-finger gripper: two checked finger designs holding one object. Both designs carry the
/// same object radius Robj (mm); everything else may differ.
#[derive(Debug, Clone, PartialEq)]
pub struct Gripper {
    left: Design,
    right: Design,
}

impl Gripper {
    /// A gripper of two fingers. Fails when the two designs disagree on the object's radius
    /// Robj: both fingers hold the same object.
    pub fn try_new(left: Design, right: Design) -> Result<Gripper> {
        let (a, b) = (left.robj(), right.robj());
        if (a - b).abs() > 1e-12 * a.max(b) {
            let l = left.raw().get(Param::Robj).origin.clone();
            let r = right.raw().get(Param::Robj);
            return Err(Error::InvalidDesign {
                param: Param::Robj,
                value: r.value.to_string(),
                origin: r.origin.clone(),
                reason: format!(
                    "of the right finger must equal the left finger's Robj = {a} (from {l}): both fingers hold the same object"
                ),
            });
        }
        Ok(Gripper { left, right })
    }

    /// The symmetric gripper of two identical fingers.
    pub fn symmetric(finger: Design) -> Gripper {
        Gripper {
            left: finger.clone(),
            right: finger,
        }
    }

    /// Build a gripper from the usual sources: the embedded default, an optional design file,
    /// `--set` arguments (both fingers), then `--left-set` and `--right-set` arguments (one
    /// finger each), in that order.
    pub fn from_sources<S: AsRef<str>>(
        file: Option<&Path>,
        sets: &[S],
        left_sets: &[S],
        right_sets: &[S],
    ) -> Result<Gripper> {
        let both = RawDesign::from_sources(file, sets)?;
        let mut raws = [both.clone(), both];
        for (raw, (flag, args)) in raws
            .iter_mut()
            .zip([("--left-set", left_sets), ("--right-set", right_sets)])
        {
            for arg in args {
                apply_side_set(raw, flag, arg.as_ref())?;
            }
        }
        let [l, r] = raws;
        Gripper::try_new(Design::try_from(&l)?, Design::try_from(&r)?)
    }

    /// The left finger's design.
    pub fn left(&self) -> &Design {
        &self.left
    }

    /// The right finger's design (in its own, mirrored, frame).
    pub fn right(&self) -> &Design {
        &self.right
    }

    /// One finger's design.
    pub fn finger(&self, side: Side) -> &Design {
        match side {
            Side::Left => &self.left,
            Side::Right => &self.right,
        }
    }

    /// The object's radius Robj (mm), common to both fingers.
    pub fn robj(&self) -> f64 {
        self.left.robj()
    }

    /// Whether both fingers have the same design (a gripper symmetric about x = 0).
    pub fn is_symmetric(&self) -> bool {
        Param::ALL
            .into_iter()
            .all(|p| same_value(self.left.value(p), self.right.value(p)))
    }

    /// The actuation moment Fa r1 of one finger (N·mm): the cable's torque about the proximal
    /// joint, which the contact force balances (Eqs. 3, 14).
    pub fn moment(&self, side: Side) -> f64 {
        let f = self.finger(side);
        f.fa() * f.r1()
    }
}

fn same_value(a: Value, b: Value) -> bool {
    match (a, b) {
        (Value::None, Value::None) => true,
        // Deliberate exact comparison: "identical designs" means identical numbers.
        (Value::Number(x), Value::Number(y)) => x == y,
        _ => false,
    }
}

/// Apply one `--left-set KEY=VALUE` / `--right-set KEY=VALUE` argument to one finger's raw
/// design; errors name the flag and the argument.
fn apply_side_set(raw: &mut RawDesign, flag: &str, arg: &str) -> Result<()> {
    let Some((key, text)) = arg.split_once('=') else {
        return Err(Error::InvalidOption {
            option: flag.to_string(),
            value: arg.to_string(),
            reason: format!("expected KEY=VALUE, e.g. {flag} Rph=90"),
        });
    };
    let origin = Origin::Flag {
        flag: flag.to_string(),
        arg: arg.to_string(),
    };
    raw.apply_setting(key, text, origin)
}
