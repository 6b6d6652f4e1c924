//! The solver against the oracle: substitution of each reported equilibrium into the oracle's
//! conditions, and the two lists matched both ways (missed, spurious), with each disagreement
//! that is one of issue 14's known defects labelled as such.

use std::f64::consts::PI;

use stablegrasp::finger::stability::Stability;
use stablegrasp::{Design, Equilibrium, State, find_equilibria};

use super::{OEq, OState, Params, wrap};

/// Issue 14's known defects, which the lead is fixing in `src/`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Known {
    /// (a) a non-finite Hessian called stable, or without the `undetermined` violation (Robj
    /// within ~3e-7 mm of Rph).
    NanStable,
    /// (b) an equilibrium whose θ2 >= π is dropped instead of wrapped into (-π, π].
    Theta2Wrap,
    /// (c) an equilibrium with the arc's centre at x = -(Rph - Robj) (Ψ = α - π) not reported.
    FarCentre,
    /// (d) an equilibrium of a degenerate design (Robj ~ Rph) dropped.
    Dropped,
    /// Issue 14 item 1, a finding of this oracle: with the object nearly filling the arc the
    /// solver's Hessian loses digits (e.g. d²V/dY² against the limit, whose closed form is
    /// Fa r1 / ((Rph - Robj) Y)), with the same verdict.
    Imprecise,
    /// A finding of this oracle: a straight phalanx has ∂²V/∂Y² = 0 at its free equilibrium,
    /// so det H = -(∂²V/∂θ1∂Y)² < 0 (a saddle), but the solver's definiteness test scales
    /// that row by 1 and calls a small off-diagonal term "neutral".
    StraightNeutral,
    /// Issue 14 item 1, a finding of this oracle: with Robj within ~1e-6 of Rph (conditioning
    /// (Rph + L1) / (Rph - Robj) > 5e5) the solver's verdict is wrong, e.g. a limit
    /// equilibrium whose d²V/dY² = Fa r1 / ((Rph - Robj) Y) > 0 called unstable, or an
    /// equilibrium whose gradient the oracle cannot confirm to that conditioning.
    DegenerateVerdict,
}

impl Known {
    /// Every kind, in report order.
    pub const ALL: [Known; 7] = [
        Known::NanStable,
        Known::Theta2Wrap,
        Known::FarCentre,
        Known::Dropped,
        Known::Imprecise,
        Known::StraightNeutral,
        Known::DegenerateVerdict,
    ];
}

/// What one design's comparison found.
#[derive(Debug, Default)]
pub struct Outcome {
    /// Solver equilibria that fail substitution, with why.
    pub unverified: Vec<String>,
    /// Oracle equilibria the solver did not report, none of them a known defect.
    pub missed: Vec<String>,
    /// Solver equilibria the oracle did not find.
    pub spurious: Vec<String>,
    /// Disagreements that are known defects.
    pub known: Vec<(Known, String)>,
    /// Stability comparisons skipped because the oracle's Hessian is too close to singular
    /// (or not computable) to decide.
    pub undecided: usize,
    /// Equilibria compared.
    pub compared: usize,
}

impl Outcome {
    /// No unknown disagreement.
    pub fn clean(&self) -> bool {
        self.unverified.is_empty() && self.missed.is_empty() && self.spurious.is_empty()
    }

    /// The same findings, each followed by the command line that reproduces it.
    pub fn tagged(self, cmd: &str) -> Outcome {
        let tag = |v: Vec<String>| -> Vec<String> {
            v.into_iter().map(|w| format!("{w}\n    {cmd}")).collect()
        };
        Outcome {
            unverified: tag(self.unverified),
            missed: tag(self.missed),
            spurious: tag(self.spurious),
            known: self
                .known
                .into_iter()
                .map(|(k, w)| (k, format!("{w}\n    {cmd}")))
                .collect(),
            ..self
        }
    }
}

/// One list of findings for a test's report: its name, its length and its first few entries
/// (`ORACLE_SHOW=N` shows N, default 5).
pub fn show(name: &str, v: &[String]) -> String {
    let mut s = format!("{name}: {}\n", v.len());
    let n = std::env::var("ORACLE_SHOW")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(5);
    for w in v.iter().take(n) {
        s.push_str(&format!("  {w}\n"));
    }
    s
}

/// [`show`] for every kind of known defect, each with its count (0 included).
pub fn show_known(known: &[(Known, String)]) -> String {
    Known::ALL
        .into_iter()
        .map(|k| {
            let v: Vec<String> = known
                .iter()
                .filter(|(x, _)| *x == k)
                .map(|(_, w)| w.clone())
                .collect();
            show(&format!("known defect {k:?}"), &v)
        })
        .collect()
}

/// The violation names, without the solver's `undetermined` (which only says its Hessian
/// could not be computed, checked separately).
fn names(e: &Equilibrium) -> Vec<&'static str> {
    let mut v: Vec<&'static str> = e
        .violations
        .iter()
        .map(|v| v.name())
        .filter(|n| *n != "undetermined")
        .collect();
    v.sort();
    v
}

/// Whether the solver's Hessian has a non-finite entry or eigenvalue.
fn non_finite_hessian(e: &Equilibrium) -> bool {
    e.hessian.matrix.iter().any(|x| !x.is_finite())
        || e.hessian.eigenvalues.iter().any(|x| !x.is_finite())
}

/// Substitute one solver equilibrium into the oracle: `Ok(oracle's view)` or why it fails.
/// A non-finite Hessian is reported through `known` when the solver calls it stable.
pub fn substitute(
    p: &Params,
    e: &Equilibrium,
    known: &mut Vec<(Known, String)>,
    undecided: &mut usize,
) -> Result<OEq, String> {
    let fail = |what: String| {
        Err(format!(
            "{:?} eq at Y = {}, θ1 = {}: {what}",
            e.state, e.y, e.theta1
        ))
    };
    if !(e.theta1.is_finite() && e.theta2.is_finite() && e.y.is_finite()) {
        return fail("non-finite coordinates".into());
    }
    if !(e.theta2 > -PI && e.theta2 <= PI) {
        return fail(format!("θ2 = {} outside (-π, π]", e.theta2));
    }
    if non_finite_hessian(e) {
        if e.stable() {
            known.push((
                Known::NanStable,
                format!("Y = {}: {:?} called stable", e.y, e.hessian.eigenvalues),
            ));
        } else if !e.violations.iter().any(|v| v.name() == "undetermined") {
            known.push((
                Known::NanStable,
                format!(
                    "Y = {}: {:?} without the `undetermined` violation",
                    e.y, e.hessian.eigenvalues
                ),
            ));
        }
    }
    let o = match e.state {
        State::Free => {
            let Some((t2, _)) = p.free_config(e.theta1, e.y) else {
                return fail("the object does not touch the phalanx".into());
            };
            if wrap(t2 - e.theta2).abs() > 1e-9 {
                return fail(format!(
                    "θ2 = {} but the contact condition gives {t2}",
                    e.theta2
                ));
            }
            let (g, s) = p.free_gradient_with_scale(e.theta1, e.y).unwrap();
            // Round-off: the gradient's terms to ~1e-9 of their size (the solver's own root
            // tolerance is 1e-12 of the lengths), plus the gradient that the rounding of the
            // coordinates to a few ulps leaves (Hessian rows times ulps).
            let h = p
                .free_hessian(e.theta1, e.y)
                .map(|(m, _)| m)
                .or_else(|| p.local_slope(e.theta1, e.y));
            let small = (0..2).all(|i| {
                let ulps = h.map_or(0.0, |m| {
                    16.0 * f64::EPSILON
                        * (m[2 * i].abs() * e.theta1.abs() + m[2 * i + 1].abs() * e.y.abs())
                });
                g[i].abs() <= 1e-9 * s[i] + ulps
            });
            // Within 1e-3 rad of the joint the (θ1, Y) chart can be singular (the ±Ψ branches
            // meet): the solver must then refuse a verdict, and the contact condition checked
            // above locates the equilibrium.
            let at_joint = p
                .free_config(e.theta1, e.y)
                .and_then(|_| p.classify_free(e.theta1, e.y, 0))
                .map(|o| {
                    o.contact
                        .psi
                        .unwrap_or_else(|| (o.contact.along / (p.d + p.robj)).atan())
                })
                .is_some_and(|a| a < 1e-3);
            if !small && at_joint {
                if e.stable() || !e.violations.iter().any(|v| v.name() == "undetermined") {
                    return fail(format!(
                        "contact at the joint (∇V = {g:?}) without the `undetermined` violation"
                    ));
                }
            } else if !small {
                // Backward error instead: the oracle's own Newton from the solver's point must
                // land within what the design's conditioning allows (ill-conditioned when the
                // object nearly fills the arc).
                let tol = 1e-10 + 100.0 * p.conditioning();
                match p.newton_free(e.theta1, e.y) {
                    Some((t, y))
                        if (t - e.theta1).abs() <= tol
                            && (y - e.y).abs() <= tol * (p.l1 + e.y.abs()) => {}
                    other if p.conditioning() > 1e-10 => {
                        known.push((
                            Known::DegenerateVerdict,
                            format!("Y = {}: ∇V = {g:?} (terms {s:?}) not confirmed, oracle's Newton {other:?}", e.y),
                        ));
                    }
                    other => {
                        return fail(format!(
                            "∇V = {g:?} (terms of size {s:?}); oracle's Newton gives {other:?}, tolerance {tol:e}"
                        ));
                    }
                }
            }
            match p.classify_free(e.theta1, e.y, 0) {
                Some(o) => o,
                None => return fail("outside the documented domain".into()),
            }
        }
        State::Limit => {
            let Some(ml) = p.ml else {
                return fail("a limit state without a limit".into());
            };
            if (e.theta2 - ml).abs() > 1e-12 {
                return fail(format!("θ2 = {} but θ2ML = {ml}", e.theta2));
            }
            let phi = e.theta1 + ml;
            let gc = p.g(e.theta1, phi, e.y);
            if !(gc.abs() <= 1e-9 * (p.l1 + e.y.abs())) {
                return fail(format!("contact condition g = {gc} mm"));
            }
            let q = p.partials(e.theta1, phi, e.y);
            let dy = p.joint(e.theta1)[1] - e.y;
            // dV/dY = Fa r1 θ1' vanishes exactly where g_Y = cos φ - κ Dy does.
            if !(q.y.abs() <= 1e-9 * (1.0 + p.kappa() * dy.abs())) {
                return fail(format!(
                    "g_Y = {} (dV/dY = {})",
                    q.y,
                    p.limit_dvdy(ml, e.theta1, e.y)
                ));
            }
            match p.classify_limit(ml, e.theta1, e.y, 0) {
                Some(o) => o,
                None => return fail("outside the documented domain".into()),
            }
        }
    };
    // The contact point, to what the conditioning allows: where the object nearly fills the
    // arc, Ψ moves by the coordinates' rounding over the gap Rph - Robj.
    let tol_psi = 1e-8 + 1e3 * p.conditioning();
    if let (Some(a), Some(b)) = (e.contact.psi, o.contact.psi)
        && (a - b).abs() > tol_psi
    {
        return fail(format!("Ψ = {a}, oracle {b}"));
    }
    let tol_along = 1e-8 * (1.0 + o.contact.along.abs()) + p.rph.map_or(0.0, |r| r * tol_psi);
    if (e.contact.along - o.contact.along).abs() > tol_along {
        return fail(format!(
            "contact at {} along, oracle {}",
            e.contact.along, o.contact.along
        ));
    }
    // Contact force (Eqs. 14, 16) and the limit's margin (Eq. 13).
    // F2 ∝ 1 / sin Ψ (Eq. 16) inherits Ψ's uncertainty.
    let rel_f2 = 1e-6 + o.contact.psi.map_or(0.0, |psi| tol_psi / psi.sin().abs());
    if !((e.contact_force - o.contact_force).abs() <= rel_f2 * o.contact_force.abs() + 1e-12) {
        return fail(format!(
            "F2 = {}, oracle {}",
            e.contact_force, o.contact_force
        ));
    }
    if let (Some(a), Some(b)) = (e.limit_margin, o.limit_margin) {
        let size = (o.contact_force * o.contact.along).abs() + p.tau2(o.theta2).abs();
        if !((a - b).abs() <= rel_f2 * size) {
            return fail(format!("Eq. 13 margin {a}, oracle {b}"));
        }
    }
    // Violations, except those within round-off of their threshold.
    let mut want: Vec<&str> = o
        .violations
        .iter()
        .copied()
        .filter(|v| !o.ambiguous.contains(v))
        .collect();
    let mut got: Vec<&str> = names(e)
        .into_iter()
        .filter(|v| !o.ambiguous.contains(v))
        .collect();
    want.sort();
    got.sort();
    if want != got {
        return fail(format!("violations {got:?}, oracle {want:?}"));
    }
    // Stability and the Hessian itself.
    if !non_finite_hessian(e) {
        match o.stable {
            Some(s) if s != e.stable() && p.conditioning() > 1e-10 => {
                known.push((
                    Known::DegenerateVerdict,
                    format!(
                        "Y = {}: stable = {}, oracle {s} (solver {:?}, oracle {:?})",
                        e.y,
                        e.stable(),
                        e.hessian.eigenvalues,
                        o.hessian
                    ),
                ));
            }
            Some(s) if s != e.stable() => {
                return fail(format!(
                    "stable = {}, oracle {s} (solver {:?} {:?}, oracle {:?})",
                    e.stable(),
                    e.hessian.stability,
                    e.hessian.eigenvalues,
                    o.hessian
                ));
            }
            Some(_) => {}
            None => *undecided += 1,
        }
        if o.hessian.iter().all(|x| x.is_finite()) {
            let norm = o.hessian.iter().map(|x| x * x).sum::<f64>().sqrt();
            let m: Vec<f64> = e.hessian.matrix.iter().copied().collect(); // column-major
            let n = o.hessian.len();
            let tol = 100.0 * o.hessian_err + 1e-6 * norm;
            let matches = match n {
                1 => (m[0] - o.hessian[0]).abs() <= tol,
                _ => (0..2)
                    .all(|i| (0..2).all(|j| (m[j * 2 + i] - o.hessian[2 * i + j]).abs() <= tol)),
            };
            if !matches && p.conditioning() > 1e-12 {
                known.push((
                    Known::Imprecise,
                    format!(
                        "Y = {}: Hessian {m:?} (column-major), oracle {:?}",
                        e.y, o.hessian
                    ),
                ));
            } else if !matches {
                return fail(format!(
                    "Hessian {m:?} (column-major), oracle {:?} ± {}",
                    o.hessian, o.hessian_err
                ));
            }
        }
        if e.hessian.stability == Stability::Neutral && o.stable.is_some() {
            // A straight phalanx is not stable either way; "neutral" is wrong only where the
            // saddle is certain: det H = -(∂²V/∂θ1∂Y)² with that term well above its error.
            if p.rph.is_none() {
                if o.hessian[1].abs() > 100.0 * o.hessian_err {
                    known.push((
                        Known::StraightNeutral,
                        format!(
                            "Y = {}: solver Hessian {:?} neutral",
                            e.y,
                            e.hessian.matrix.as_slice()
                        ),
                    ));
                }
            } else {
                return fail(format!("neutral, oracle stable = {:?}", o.stable));
            }
        }
    }
    Ok(o)
}

/// Whether the oracle's and the solver's equilibrium are the same one.
fn same(p: &Params, o: &OEq, e: &Equilibrium, loose: bool) -> bool {
    let state = matches!(
        (o.state, e.state),
        (OState::Free, State::Free) | (OState::Limit, State::Limit)
    );
    let tol = if loose { 1e-3 } else { 1e-6 };
    state
        && (o.theta1 - e.theta1).abs() <= tol
        // Relative beyond the finger's size: a nearly balanced straight finger (r2 ≈ r1) can
        // put the object kilometres out, where f64 holds Y to ~1e-11 of itself.
        && (o.y - e.y).abs() <= tol * (p.l1 + p.l2).max(1e-3 * o.y.abs())
        && wrap(o.theta2 - e.theta2).abs() <= tol
}

/// Which known defect explains an oracle equilibrium the solver did not report, if any.
fn known_miss(p: &Params, o: &OEq) -> Option<Known> {
    if p.rph.is_some_and(|r| r - p.robj <= 1e-6 * r) {
        Some(Known::Dropped)
    } else if o.family < 0 {
        Some(Known::FarCentre)
    } else if o.state == OState::Free && o.theta2 <= -PI / 2.0 {
        // On the paper's family θ2 = Ψ + π/2 - θ1 > -π/2; below it is θ2 >= π wrapped.
        Some(Known::Theta2Wrap)
    } else {
        None
    }
}

/// Compare the solver's and the oracle's equilibria of one design.
pub fn compare(f: &Design, solver: &[Equilibrium]) -> Outcome {
    let p = Params::of(f);
    compare_with(f, solver, &p.equilibria(), |_| true)
}

/// Compare the solver's equilibria with a list the oracle found (by any of its methods) in a
/// region: the solver's equilibria outside `in_region` are substituted but not required in
/// the list.
pub fn compare_with(
    f: &Design,
    solver: &[Equilibrium],
    oracle: &[OEq],
    in_region: impl Fn(&Equilibrium) -> bool,
) -> Outcome {
    let p = Params::of(f);
    let mut out = Outcome::default();
    for e in solver {
        match substitute(&p, e, &mut out.known, &mut out.undecided) {
            Ok(_) => out.compared += 1,
            Err(why) => out.unverified.push(why),
        }
    }
    let mut used = vec![false; solver.len()];
    let mut unmatched: Vec<&OEq> = Vec::new();
    for o in oracle {
        match (0..solver.len()).find(|&i| !used[i] && same(&p, o, &solver[i], false)) {
            Some(i) => used[i] = true,
            None => unmatched.push(o),
        }
    }
    // A pair about to merge (double root) is ill-conditioned in position: match loosely
    // what the oracle cannot decide the stability of.
    unmatched.retain(|o| {
        if (o.stable.is_none() || o.at_edge)
            && let Some(i) = (0..solver.len()).find(|&i| !used[i] && same(&p, o, &solver[i], true))
        {
            used[i] = true;
            return false;
        }
        true
    });
    for o in unmatched {
        if o.at_edge {
            continue;
        }
        let what = format!(
            "{:?} family {} Y = {} θ1 = {} θ2 = {} Ψ = {:?} stable {:?}",
            o.state, o.family, o.y, o.theta1, o.theta2, o.contact.psi, o.stable
        );
        match known_miss(&p, o) {
            Some(k) => out.known.push((k, what)),
            None => out.missed.push(what),
        }
    }
    for (i, e) in solver.iter().enumerate() {
        if used[i] || !in_region(e) {
            continue;
        }
        // At the domain's edge the two may disagree on which side a root lies.
        let edge = p
            .free_config(e.theta1, e.y)
            .map(|(t2, phi)| {
                p.in_domain(e.theta1, t2, e.y, &p.contact(e.theta1, phi, e.y))
                    .1
            })
            .unwrap_or(false);
        if !edge {
            out.spurious.push(format!(
                "{:?} Y = {} θ1 = {} θ2 = {}",
                e.state, e.y, e.theta1, e.theta2
            ));
        }
    }
    out
}

/// Solve and compare.
pub fn check_design(f: &Design) -> Outcome {
    compare(f, &find_equilibria(f))
}
