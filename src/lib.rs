//! # stablegrasp
//!
//! Stable precision grasps by underactuated fingers: the model of Kragten, Baril, Gosselin and
//! Herder, *Stable Precision Grasps by Underactuated Fingers* (IEEE T-RO), as a library.
//!
//! A cable-driven two-phalanx finger pinches a cylinder that moves along the line of symmetry.
//! Equilibria follow from the potential energy V (Eq. 15), their stability from its Hessian
//! (Eq. 8). Data flows one way, and the modules follow it:
//! - [`finger`]: design → geometry → energy → equilibria and their stability;
//! - [`gripper`]: two mirrored fingers around an object free in x and y (Sections II.A, IV.B);
//! - [`numerics`]: the complete root search and parameter ranges the model relies on;
//! - [`analyses`]: pull-out, landscape, limits, maps, sweeps and design synthesis;
//! - [`experiment`]: measured and simulated pull-out data (Section II.D, Table II);
//! - [`output`]: JSON, tables, charts and drawings;
//! - [`paper`]: the paper's published numbers, with their table or figure;
//! - [`reproduce`]: the paper's tables and figures, computed;
//! - [`serve`]: the browser explorer's server and API.
//!
//! Units: mm, N, rad; energy N·mm; stiffness K N·mm/rad.

#![warn(missing_docs)]
// `!(x < y)` is deliberate throughout: it is true when x is NaN, so a NaN never passes a check.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod analyses;
pub mod error;
pub mod experiment;
pub mod finger;
pub mod general;
pub mod gripper;
pub mod numerics;
pub mod output;
pub mod paper;
pub mod reproduce;
pub mod serve;

pub use error::{Error, Origin, Result};
pub use finger::design::{Design, Param, RawDesign, Value};
pub use finger::equilibrium::{Equilibrium, State, Violation, find_equilibria};
