//! The general underactuated finger (GENERAL.md; the paper's Eq. 18): M >= 2 phalanges, tendon,
//! four-bar or torque-table actuation, springs and bounds at every joint, and an object that can
//! touch any phalanx's profile, its end corner or the palm.
//!
//! Data flows one way: [`design`] (the TOML file, overrides, checks) → [`model`] (geometry and
//! energy, generic over num-dual) → [`equilibria`] (every equilibrium with the object on the line
//! of symmetry, its validity and stability) → [`pullout`] (the quasi-static pull-out run, the
//! contact switching on the way) → [`report`] (the JSON shape of issue 9).

pub mod design;
pub mod equilibria;
pub mod model;
pub mod pullout;
pub mod quality;
pub mod report;
pub mod scan;
pub mod sensitivity;

pub use design::{GeneralDesign, RawGeneral};
pub use equilibria::{GeneralEquilibrium, find_general_equilibria};
pub use report::{GeneralReport, general_report};
