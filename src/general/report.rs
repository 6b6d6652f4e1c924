//! The JSON shape of a general design's equilibria (issue 9, item 5):
//! `{"design": {...}, "equilibria": [{"y", "angles", "contacts": [{"phalanx", "at", "position",
//! "force"}], "limits": [{"joint", "bound"}], "grasp", "stable", "eigenvalues", "valid",
//! "violations"}]}`. Phalanx and joint numbers count from 1; 0 is the palm.

use serde::Serialize;

use crate::general::design::GeneralDesign;
use crate::general::equilibria::{GeneralEquilibrium, Grasp, find_general_equilibria};

/// One contact: phalanx number (0 = palm), `profile` | `corner` | `palm`, position along the
/// phalanx from its joint (mm), force (N).
#[derive(Debug, Clone, Serialize)]
pub struct ContactJson {
    /// 1-based phalanx; 0 for the palm.
    pub phalanx: usize,
    /// `profile`, `corner` or `palm`.
    pub at: &'static str,
    /// mm along the phalanx from its joint.
    pub position: f64,
    /// N, positive when pushing.
    pub force: f64,
}

/// A joint on a bound.
#[derive(Debug, Clone, Serialize)]
pub struct LimitJson {
    /// 1-based joint.
    pub joint: usize,
    /// `max` or `min`.
    pub bound: &'static str,
}

/// One equilibrium.
#[derive(Debug, Clone, Serialize)]
pub struct EquilibriumJson {
    /// Y (mm).
    pub y: f64,
    /// θ1..θM (rad).
    pub angles: Vec<f64>,
    /// Active contacts.
    pub contacts: Vec<ContactJson>,
    /// Active bounds.
    pub limits: Vec<LimitJson>,
    /// `precision` or `power`.
    pub grasp: &'static str,
    /// Positive definite reduced Hessian.
    pub stable: bool,
    /// Its eigenvalues, ascending.
    pub eigenvalues: Vec<f64>,
    /// No violation.
    pub valid: bool,
    /// Why not valid.
    pub violations: Vec<String>,
}

/// The whole output.
#[derive(Debug, Clone, Serialize)]
pub struct GeneralReport {
    /// The design, with the design file's keys.
    pub design: serde_json::Value,
    /// Every equilibrium, by increasing Y.
    pub equilibria: Vec<EquilibriumJson>,
}

impl From<&GeneralEquilibrium> for EquilibriumJson {
    fn from(e: &GeneralEquilibrium) -> Self {
        EquilibriumJson {
            y: e.y,
            angles: e.angles.clone(),
            contacts: e
                .contacts
                .iter()
                .map(|c| ContactJson {
                    phalanx: c.candidate.phalanx_number(),
                    at: c.candidate.at(),
                    position: c.position,
                    force: c.force,
                })
                .collect(),
            limits: e
                .limits
                .iter()
                .map(|l| LimitJson {
                    joint: l.joint + 1,
                    bound: l.bound.name(),
                })
                .collect(),
            grasp: match e.grasp {
                Grasp::Precision => "precision",
                Grasp::Power => "power",
            },
            stable: e.stable(),
            eigenvalues: e.hessian.eigenvalues.clone(),
            valid: e.valid(),
            violations: e.violations.clone(),
        }
    }
}

/// Every equilibrium of `f` in the JSON shape of issue 9.
pub fn general_report(f: &GeneralDesign) -> GeneralReport {
    GeneralReport {
        design: f.to_json(),
        equilibria: find_general_equilibria(f)
            .iter()
            .map(EquilibriumJson::from)
            .collect(),
    }
}
