//! Active sets that leave three free parameters (issue 9, item 2): the distal profile of a
//! four-phalanx tendon finger is the only contact, so θ1, θ2 and θ3 parametrize the manifold. On
//! seeded random designs, a dense 3-D scan of an independent formulation (the torque balance of
//! every joint with a horizontal contact force, written here from the geometry) finds no
//! equilibrium the solver misses, and every equilibrium the solver reports balances those torques.

use std::f64::consts::PI;

use rand::rngs::ChaCha8Rng;
use rand::{RngExt, SeedableRng};
use stablegrasp::general::design::{Actuation, GeneralDesign, Phalanx, Profile};
use stablegrasp::general::equilibria::{ActiveSet, equilibria_of};
use stablegrasp::general::model::Candidate;

/// A random four-phalanx tendon finger without bounds, the distal phalanx a concave arc.
fn four_phalanx(rng: &mut ChaCha8Rng) -> GeneralDesign {
    let mut u = |lo: f64, hi: f64| lo + (hi - lo) * rng.random::<f64>();
    let l0 = u(20.0, 50.0);
    let robj = u(10.0, 30.0);
    let mut phalanges = Vec::new();
    let mut pulleys = Vec::new();
    for i in 0..4 {
        let stiffness = if u(0.0, 1.0) < 0.3 { 0.0 } else { u(0.0, 80.0) };
        phalanges.push(Phalanx {
            length: u(30.0, 60.0),
            thickness: if i == 3 { u(0.0, 10.0) } else { u(0.0, 3.0) },
            profile: if i == 3 {
                Profile::Arc {
                    radius: u(60.0, 250.0),
                }
            } else {
                Profile::Straight
            },
            min: None,
            max: None,
            stiffness,
            rest: u(-0.5, 0.5),
        });
        pulleys.push(u(2.0, 16.0));
    }
    GeneralDesign {
        l0,
        robj,
        phalanges,
        actuation: Actuation::Tendon {
            force: 10.0,
            pulleys,
        },
    }
}

/// The independent formulation: for (θ1, θ2, θ3), θ4 puts the distal arc's centre at
/// x = R - Robj (the contact normal horizontal, the object at (0, Y) on the arc's circle),
/// Y = the centre's height, F = τ4 / (Y - J4.y) from the distal joint's balance, and the residual
/// torque balances τj - F (Y - Jj.y) at joints 1..3, with τj = Fa rj + Kj (θj - θj0).
fn residual(g: &GeneralDesign, t: [f64; 3]) -> Option<([f64; 3], [f64; 4], f64)> {
    let Actuation::Tendon { force, pulleys } = &g.actuation else {
        unreachable!()
    };
    let p = &g.phalanges;
    let mut j = vec![[-g.l0, 0.0]];
    let mut phi = 0.0;
    for k in 0..3 {
        phi += t[k];
        let last = j[k];
        j.push([
            last[0] + p[k].length * phi.cos(),
            last[1] + p[k].length * phi.sin(),
        ]);
    }
    let Profile::Arc { radius } = p[3].profile else {
        unreachable!()
    };
    let rd = radius + p[3].thickness;
    let s = (radius - g.robj - j[3][0]) / rd;
    if s.is_nan() || s.abs() > 1.0 {
        return None;
    }
    let phi4 = PI - s.asin();
    let t4 = (phi4 - phi + PI).rem_euclid(2.0 * PI) - PI;
    let y = j[3][1] - rd * phi4.cos();
    let theta = [t[0], t[1], t[2], t4];
    let tau = |k: usize| force * pulleys[k] + p[k].stiffness * (theta[k] - p[k].rest);
    let f = tau(3) / (y - j[3][1]);
    let r = [
        tau(0) - f * y,
        tau(1) - f * (y - j[1][1]),
        tau(2) - f * (y - j[2][1]),
    ];
    Some((r, theta, y))
}

/// Every root of the residual the scan sees: a grid cell whose corners show a sign change of all
/// three residuals seeds Newton's method (finite-difference Jacobian) from its centre.
fn scan(g: &GeneralDesign, n: usize) -> Vec<([f64; 4], f64)> {
    let axis = |lo: f64, hi: f64| -> Vec<f64> {
        (0..=n)
            .map(|k| lo + 1e-6 + (hi - lo - 2e-6) * k as f64 / n as f64)
            .collect()
    };
    let (a1, a2) = (axis(0.0, PI), axis(-PI, PI));
    let grid: Vec<Option<[f64; 3]>> = (0..=n)
        .flat_map(|i| (0..=n).flat_map(move |k| (0..=n).map(move |l| (i, k, l))))
        .map(|(i, k, l)| residual(g, [a1[i], a2[k], a2[l]]).map(|r| r.0))
        .collect();
    let at = |i: usize, k: usize, l: usize| grid[(i * (n + 1) + k) * (n + 1) + l];
    let mut found: Vec<([f64; 4], f64)> = Vec::new();
    for i in 0..n {
        for k in 0..n {
            for l in 0..n {
                let mut corners = Vec::with_capacity(8);
                for c in 0..8 {
                    corners.push(at(i + (c & 1), k + (c >> 1 & 1), l + (c >> 2 & 1)));
                }
                let Some(c) = corners.into_iter().collect::<Option<Vec<[f64; 3]>>>() else {
                    continue;
                };
                let changes =
                    |q: usize| c.iter().any(|x| x[q] > 0.0) && c.iter().any(|x| x[q] < 0.0);
                if !(changes(0) && changes(1) && changes(2)) {
                    continue;
                }
                let mut x = [
                    0.5 * (a1[i] + a1[i + 1]),
                    0.5 * (a2[k] + a2[k + 1]),
                    0.5 * (a2[l] + a2[l + 1]),
                ];
                if let Some(root) = newton(g, &mut x)
                    && !found
                        .iter()
                        .any(|(u, _)| (0..3).all(|q| (u[q] - root.0[q]).abs() < 1e-7))
                {
                    found.push(root);
                }
            }
        }
    }
    found
}

fn newton(g: &GeneralDesign, x: &mut [f64; 3]) -> Option<([f64; 4], f64)> {
    for _ in 0..60 {
        let (r, _, _) = residual(g, *x)?;
        let h = 1e-7;
        let mut jac = nalgebra::Matrix3::zeros();
        for q in 0..3 {
            let mut xp = *x;
            xp[q] += h;
            let (rp, _, _) = residual(g, xp)?;
            for e in 0..3 {
                jac[(e, q)] = (rp[e] - r[e]) / h;
            }
        }
        let dx = jac.lu().solve(&nalgebra::Vector3::from(r))?;
        for q in 0..3 {
            x[q] -= dx[q];
        }
        if dx.abs().sum() < 1e-13 {
            if !(x[0] > 0.0 && x[0] < PI && x[1].abs() < PI && x[2].abs() < PI) {
                return None;
            }
            let (_, t, y) = residual(g, *x)?;
            return Some((t, y));
        }
    }
    None
}

#[test]
fn a_dense_scan_finds_what_the_solver_finds_on_four_phalanx_fingers() {
    let mut rng = ChaCha8Rng::seed_from_u64(9);
    let set = ActiveSet {
        contacts: vec![Candidate::Profile(3)],
        limits: vec![],
    };
    let mut checked = 0;
    for case in 0..6 {
        let g = four_phalanx(&mut rng);
        let solver = equilibria_of(&g, &set);
        // Nothing invented: every solver equilibrium balances the independent torques.
        for e in &solver {
            let (res, t, y) = residual(&g, [e.angles[0], e.angles[1], e.angles[2]]).unwrap();
            assert!(
                (t[3] - e.angles[3]).abs() < 1e-9 && (y - e.y).abs() < 1e-9,
                "case {case}: {e:?}"
            );
            for r in res {
                assert!(r.abs() < 1e-7, "case {case}: {e:?}: {res:?}");
            }
        }
        // Nothing missed: every equilibrium of the scan with the object above the palm is one
        // of the solver's.
        let found = scan(&g, 40);
        eprintln!(
            "case {case}: solver {} equilibria, scan {} ({} above the palm)",
            solver.len(),
            found.len(),
            found.iter().filter(|(_, y)| *y > g.robj).count()
        );
        for (t, y) in found.iter().filter(|(_, y)| *y > g.robj) {
            assert!(
                solver
                    .iter()
                    .any(|e| (0..4).all(|q| (e.angles[q] - t[q]).abs() < 1e-6)
                        && (e.y - y).abs() < 1e-5),
                "case {case}: scan found θ = {t:?}, Y = {y} which the solver missed: {solver:#?}"
            );
            checked += 1;
        }
    }
    // The scan must have met equilibria for the comparison to say anything.
    assert!(checked >= 3, "only {checked} scan equilibria");
}
