//! The energy landscape V(Y, θ1) of Figs. 4-6: V over a grid of object positions and proximal
//! angles, the region the mechanical limit excludes, the limit's lower bound on θ1 (and where
//! Eq. 13 fails along it), the minimum-energy path of the pull-out run, and the equilibria.

use rayon::prelude::*;

use crate::analyses::pullout::{PulloutOptions, limit_bound, presses_limit, try_pullout};
use crate::error::{Error, Result};
use crate::finger::design::Design;
use crate::finger::energy::free_energy;
use crate::finger::equilibrium::{Equilibrium, find_equilibria};
use crate::finger::geometry::theta2_from_contact;

/// Most grid points a landscape may have.
pub const MAX_POINTS: f64 = 1e8;

/// The grid of a landscape.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LandscapeOptions {
    /// Object positions from (mm).
    pub y_from: f64,
    /// Object positions to (mm).
    pub y_to: f64,
    /// Number of object positions (>= 2).
    pub y_points: usize,
    /// Proximal angles from (rad).
    pub theta1_from: f64,
    /// Proximal angles to (rad).
    pub theta1_to: f64,
    /// Number of proximal angles (>= 2).
    pub theta1_points: usize,
}

impl Default for LandscapeOptions {
    /// The axes of Fig. 5: Y 105-150 mm, θ1 1.2-1.6 rad, 201 × 201 points.
    fn default() -> Self {
        LandscapeOptions {
            y_from: 105.0,
            y_to: 150.0,
            y_points: 201,
            theta1_from: 1.2,
            theta1_to: 1.6,
            theta1_points: 201,
        }
    }
}

impl LandscapeOptions {
    /// Check the grid: finite ordered ranges, at least 2 points each, at most [`MAX_POINTS`].
    pub fn validate(&self) -> Result<()> {
        let bad = |option: &str, value: String, reason: &str| Error::InvalidOption {
            option: option.to_string(),
            value,
            reason: reason.to_string(),
        };
        for (name, lo, hi) in [
            ("--y", self.y_from, self.y_to),
            ("--theta1", self.theta1_from, self.theta1_to),
        ] {
            if !(lo.is_finite() && hi.is_finite() && lo < hi) {
                return Err(bad(
                    name,
                    format!("{lo}:{hi}"),
                    "must be a finite range FROM:TO with FROM < TO",
                ));
            }
        }
        for (name, n) in [("--y", self.y_points), ("--theta1", self.theta1_points)] {
            if n < 2 {
                return Err(bad(name, n.to_string(), "needs at least 2 points"));
            }
        }
        let total = self.y_points as f64 * self.theta1_points as f64;
        if total > MAX_POINTS {
            return Err(bad(
                "--y/--theta1",
                format!("{} × {}", self.y_points, self.theta1_points),
                &format!("is {total:e} grid points, more than {MAX_POINTS:e}"),
            ));
        }
        Ok(())
    }

    fn axis(from: f64, to: f64, n: usize) -> Vec<f64> {
        (0..n)
            .map(|i| from + (to - from) * i as f64 / (n - 1) as f64)
            .collect()
    }

    /// The object positions of the grid (mm).
    pub fn ys(&self) -> Vec<f64> {
        Self::axis(self.y_from, self.y_to, self.y_points)
    }

    /// The proximal angles of the grid (rad).
    pub fn theta1s(&self) -> Vec<f64> {
        Self::axis(self.theta1_from, self.theta1_to, self.theta1_points)
    }
}

/// A point of the mechanical limit's lower bound on θ1.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BoundPoint {
    /// Object position (mm).
    pub y: f64,
    /// The lowest θ1 the limit allows (rad).
    pub theta1: f64,
    /// Whether the contact presses the phalanx onto the limit there (Eq. 13 holds).
    pub presses: bool,
}

/// The energy over the grid, and what is drawn on it.
#[derive(Debug, Clone, PartialEq)]
pub struct Landscape {
    /// The grid.
    pub options: LandscapeOptions,
    /// V (N·mm) at grid point (Y index i, θ1 index j), stored at `j * y_points + i`; NaN where
    /// the object cannot touch the phalanx. Beyond the limit V is the free finger's, as in Fig. 4.
    pub energy: Vec<f64>,
    /// θ2 - θ2ML (rad) at each grid point (NaN without contact or without limit): positive in
    /// the region the mechanical limit excludes.
    pub beyond_limit: Vec<f64>,
    /// The limit's lower bound on θ1 along Y (empty without limit).
    pub bound: Vec<BoundPoint>,
    /// The minimum-energy path θ1(Y) of the pull-out run over the grid's Y range (free and
    /// limit samples).
    pub path: Vec<(f64, f64)>,
    /// Every equilibrium of the design (some may lie outside the grid).
    pub equilibria: Vec<Equilibrium>,
}

impl Landscape {
    /// Index of grid point (Y index i, θ1 index j).
    pub fn index(&self, i: usize, j: usize) -> usize {
        j * self.options.y_points + i
    }
}

/// Compute the landscape; rows are evaluated in parallel (the result does not depend on the
/// number of threads). `progress` is called with the number of finished rows.
pub fn try_landscape(
    f: &Design,
    opts: &LandscapeOptions,
    progress: &(dyn Fn(usize) + Sync),
) -> Result<Landscape> {
    opts.validate()?;
    let (ys, ts) = (opts.ys(), opts.theta1s());
    let rows: Vec<Vec<(f64, f64)>> = ts
        .par_iter()
        .map(|&t| {
            let row = ys
                .iter()
                .map(|&y| {
                    let v = free_energy(f, t, 0.0, y).unwrap_or(f64::NAN);
                    let over = match (f.limit(), theta2_from_contact(f, t, 0.0, y)) {
                        (Some(ml), Some(t2)) => t2 - ml,
                        _ => f64::NAN,
                    };
                    (v, over)
                })
                .collect();
            progress(1);
            row
        })
        .collect();
    let (energy, beyond_limit) = rows.into_iter().flatten().unzip();
    let mut bound = Vec::new();
    if f.limit().is_some() {
        let mut near = 0.5 * (opts.theta1_from + opts.theta1_to);
        for &y in &ys {
            if let Some(t) = limit_bound(f, y, near) {
                let presses = presses_limit(f, y, t).unwrap_or(false);
                bound.push(BoundPoint {
                    y,
                    theta1: t,
                    presses,
                });
                near = t;
            }
        }
    }
    let run = PulloutOptions {
        from: opts.y_from,
        to: opts.y_to,
        step: (opts.y_to - opts.y_from) / 400.0,
        reverse: false,
    };
    let path = try_pullout(f, &run)?
        .samples
        .iter()
        .filter(|s| s.state.on_phalanx())
        .filter_map(|s| Some((s.y, s.theta1?)))
        .collect();
    Ok(Landscape {
        options: *opts,
        energy,
        beyond_limit,
        bound,
        path,
        equilibria: find_equilibria(f),
    })
}
