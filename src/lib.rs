//! # stablegrasp
//!
//! Stable precision grasps by underactuated fingers: the model of Kragten, Baril, Gosselin and
//! Herder, *Stable Precision Grasps by Underactuated Fingers* (IEEE T-RO), as a library.
//!
//! A cable-driven two-phalanx finger pinches a cylinder that moves along the line of symmetry.
//! Equilibria follow from the potential energy V (Eq. 15), their stability from its Hessian
//! (Eq. 8). Data flows one way: [`design`] → [`geometry`] → [`energy`] → [`equilibrium`]
//! (with [`roots`] and [`stability`]) → [`report`]. [`gripper`] puts two mirrored fingers
//! around an object free in x and y (the paper's Sections II.A and IV.B).
//!
//! Units: mm, N, rad; energy N·mm; stiffness K N·mm/rad.

#![warn(missing_docs)]
// `!(x < y)` is deliberate throughout: it is true when x is NaN, so a NaN never passes a check.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod design;
pub mod draw;
pub mod energy;
pub mod equilibrium;
pub mod error;
pub mod experiment;
pub mod figures;
pub mod geometry;
pub mod gripper;
pub mod landscape;
pub mod limits;
pub mod map;
pub mod plot;
pub mod pullout;
pub mod range;
pub mod report;
pub mod reproduce;
pub mod roots;
pub mod stability;
pub mod sweep;
pub mod synthesis;
pub mod variants;

pub use design::{Design, Param, RawDesign, Value};
pub use equilibrium::{Equilibrium, State, Violation, find_equilibria};
pub use error::{Error, Origin, Result};
