//! The finger model (the paper's Sections II.B-D): a design's checked parameters, the closed-form
//! geometry of finger and object, the potential energy written once over num-dual numbers, the
//! complete equilibrium search, and the stability test on the Hessian.
//!
//! Data flows one way: [`design`] → [`geometry`] → [`energy`] → [`equilibrium`] (with
//! [`stability`]); [`variants`] derives labelled designs from a base one.

pub mod design;
pub mod energy;
pub mod equilibrium;
pub mod geometry;
pub mod stability;
pub mod variants;
