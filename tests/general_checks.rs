//! Independent checks of the general model (issue 9, "How it is checked"): constant torque tables
//! give the tendon's answers, a four-bar's joint torques are the linkage's virtual-work torques,
//! the reduced Hessian equals finite differences of V along the constraint manifold, a very large
//! radius gives the straight profile, a dense scan of an independent formulation finds every
//! equilibrium the solver finds and no other, and the JSON has the shape of issue 9.

use std::f64::consts::PI;
use std::path::Path;

use nalgebra::{DMatrix, DVector};
use proptest::prelude::*;
use stablegrasp::Design;
use stablegrasp::general::design::{
    Actuation, FourBar, GeneralDesign, Phalanx, Profile, RawGeneral, TorqueTable,
};
use stablegrasp::general::equilibria::{BoundKind, GeneralEquilibrium};
use stablegrasp::general::model::{Candidate, chain, energy, gap};
use stablegrasp::general::{find_general_equilibria, general_report};

fn example(name: &str) -> GeneralDesign {
    let raw = RawGeneral::from_file(Path::new(&format!("examples/{name}.toml"))).unwrap();
    GeneralDesign::try_from(&raw).unwrap()
}

fn same_equilibria(a: &[GeneralEquilibrium], b: &[GeneralEquilibrium], tol: f64) {
    assert_eq!(a.len(), b.len(), "{a:#?}\n{b:#?}");
    for (p, q) in a.iter().zip(b) {
        assert!((p.y - q.y).abs() < tol, "{p:?}\n{q:?}");
        for (s, t) in p.angles.iter().zip(&q.angles) {
            assert!((s - t).abs() < tol, "{p:?}\n{q:?}");
        }
        let cand =
            |e: &GeneralEquilibrium| e.contacts.iter().map(|c| c.candidate).collect::<Vec<_>>();
        assert_eq!(cand(p), cand(q));
        for (c, d) in p.contacts.iter().zip(&q.contacts) {
            assert!(
                (c.force - d.force).abs() < 1e3 * tol * (1.0 + c.force.abs()),
                "{p:?}\n{q:?}"
            );
        }
        assert_eq!(p.hessian.stability, q.hessian.stability, "{p:?}\n{q:?}");
        assert_eq!(p.violations, q.violations);
    }
}

#[test]
fn constant_torque_tables_give_the_tendon_answers() {
    for tendon in [
        GeneralDesign::from_paper(&Design::default()),
        example("three-phalanx"),
    ] {
        let Actuation::Tendon { force, pulleys } = &tendon.actuation else {
            unreachable!()
        };
        let mut tables = tendon.clone();
        tables.actuation = Actuation::Tables(
            pulleys
                .iter()
                .map(|r| TorqueTable {
                    points: vec![(-1.0, force * r), (2.0, force * r)],
                })
                .collect(),
        );
        let a = find_general_equilibria(&tendon);
        let b = find_general_equilibria(&tables);
        assert!(a.len() > 3);
        same_equilibria(&a, &b, 1e-9);
    }
}

/// θa by intersecting the circle of radius a about J1 with the circle of radius b about P, the
/// intersection on the design's side of the line J1-P: an independent formulation of the closure.
fn input_angle(l0: f64, l1: f64, f: &FourBar, t1: f64, t2: f64) -> f64 {
    let j1 = [-l0, 0.0];
    let j2 = [j1[0] + l1 * t1.cos(), l1 * t1.sin()];
    let g = t1 + t2 + f.psi;
    let p = [j2[0] + f.c * g.cos(), j2[1] + f.c * g.sin()];
    let (dx, dy) = (p[0] - j1[0], p[1] - j1[1]);
    let s = dx.hypot(dy);
    let along = (f.a * f.a - f.b * f.b + s * s) / (2.0 * s);
    let off = (f.a * f.a - along * along).sqrt();
    let (ux, uy) = (dx / s, dy / s);
    // A = J1 + along u ± off u⊥; (P - J1) × (A - J1) = s (∓off)... pick by the sign.
    let cands = [(-uy, ux), (uy, -ux)];
    for (px, py) in cands {
        let a = [along * ux + off * px, along * uy + off * py];
        let cross = dx * a[1] - dy * a[0];
        if cross * f.branch > 0.0 {
            return a[1].atan2(a[0]);
        }
    }
    unreachable!()
}

#[test]
fn four_bar_torques_are_the_linkage_virtual_work() {
    let g = example("fourbar");
    let Actuation::FourBar(f) = g.actuation else {
        unreachable!()
    };
    let l1 = g.phalanges[0].length;
    for &(t1, t2) in &[(1.2, 0.3), (0.8, -0.5), (1.5, 0.7), (2.0, -1.0)] {
        let x = DVector::from_vec(vec![t1, t2]);
        let (_, grad) = num_dual::gradient(
            |t: DVector<num_dual::DualDVec64>| energy(&g, t.as_slice()).unwrap(),
            &x,
        );
        let h = 1e-6;
        let fd = |d1: f64, d2: f64| {
            let up = input_angle(g.l0, l1, &f, t1 + d1, t2 + d2);
            let down = input_angle(g.l0, l1, &f, t1 - d1, t2 - d2);
            // Unwrap the difference of two angles.
            let diff = (up - down + PI).rem_euclid(2.0 * PI) - PI;
            f.torque * diff / (2.0 * h)
        };
        let spring = |j: usize, t: f64| g.phalanges[j].stiffness * (t - g.phalanges[j].rest);
        assert!(
            (grad[0] - fd(h, 0.0) - spring(0, t1)).abs() < 1e-5 * f.torque,
            "{grad} vs {}",
            fd(h, 0.0)
        );
        assert!(
            (grad[1] - fd(0.0, h) - spring(1, t2)).abs() < 1e-5 * f.torque,
            "{grad} vs {}",
            fd(0.0, h)
        );
    }
    // At every single-contact equilibrium the virtual-work torques balance the contact force:
    // τj = F (Y - Jj.y) at every free joint (the normal is horizontal).
    let mut checked = 0;
    for e in find_general_equilibria(&g) {
        if e.contacts.len() != 1 || e.contacts[0].candidate == Candidate::Palm {
            continue;
        }
        let (t1, t2) = (e.angles[0], e.angles[1]);
        let h = 1e-6;
        let torque = |d1: f64, d2: f64| {
            let diff = input_angle(g.l0, l1, &f, t1 + d1, t2 + d2)
                - input_angle(g.l0, l1, &f, t1 - d1, t2 - d2);
            f.torque * ((diff + PI).rem_euclid(2.0 * PI) - PI) / (2.0 * h)
        };
        let (joints, _) = chain(&g, &e.angles);
        let force = e.contacts[0].force;
        let taus = [torque(h, 0.0), torque(0.0, h)];
        for j in 0..2 {
            if e.limits.iter().any(|l| l.joint == j) {
                continue;
            }
            let lever = e.y - joints[j][1];
            assert!(
                (taus[j] - force * lever).abs() < 1e-5 * f.torque,
                "{e:?}: joint {j}: {} vs {}",
                taus[j],
                force * lever
            );
            checked += 1;
        }
    }
    assert!(checked >= 3, "{checked}");
}

/// An orthonormal basis of the null space of the rows.
fn null_space(rows: &[DVector<f64>], n: usize) -> Vec<DVector<f64>> {
    let mut basis: Vec<DVector<f64>> = rows.to_vec();
    let mut out = Vec::new();
    // Gram-Schmidt of the rows, then of the unit vectors against them.
    let mut ortho: Vec<DVector<f64>> = Vec::new();
    for v in basis
        .drain(..)
        .chain((0..n).map(|k| DVector::from_fn(n, |i, _| if i == k { 1.0 } else { 0.0 })))
    {
        let mut w = v.clone();
        for o in &ortho {
            w -= o * o.dot(&v);
        }
        for o in &ortho {
            let c = o.dot(&w);
            w -= o * c;
        }
        if w.norm() > 1e-8 {
            let w = w.normalize();
            if ortho.len() >= rows.len() {
                out.push(w.clone());
            }
            ortho.push(w);
        }
    }
    out
}

fn fd_gradient(f: impl Fn(&DVector<f64>) -> f64, z: &DVector<f64>) -> DVector<f64> {
    let h = 1e-6;
    DVector::from_fn(z.len(), |k, _| {
        let mut a = z.clone();
        let mut b = z.clone();
        a[k] += h;
        b[k] -= h;
        (f(&a) - f(&b)) / (2.0 * h)
    })
}

#[test]
fn reduced_hessians_match_finite_differences_on_the_manifold() {
    let mut checked = 0;
    for g in [
        GeneralDesign::from_paper(&Design::default()),
        example("three-phalanx"),
        example("fourbar"),
    ] {
        let m = g.m();
        for e in find_general_equilibria(&g) {
            if e.contacts.len() != 1 || e.contacts[0].candidate == Candidate::Palm {
                continue;
            }
            let c = e.contacts[0].candidate;
            let gap_of = |z: &DVector<f64>| {
                let (j, p) = chain(&g, &z.as_slice()[..m]);
                gap(&g, c, &j, &p, &z[m])
            };
            let v_of = |z: &DVector<f64>| energy(&g, &z.as_slice()[..m]).unwrap();
            let mut z0: Vec<f64> = e.angles.clone();
            z0.push(e.y);
            let z0 = DVector::from_vec(z0);
            let limited: Vec<usize> = e.limits.iter().map(|l| l.joint).collect();
            let mut normal = fd_gradient(gap_of, &z0);
            for &j in &limited {
                normal[j] = 0.0;
            }
            let mut rows = vec![fd_gradient(gap_of, &z0)];
            for &j in &limited {
                rows.push(DVector::from_fn(
                    m + 1,
                    |i, _| if i == j { 1.0 } else { 0.0 },
                ));
            }
            let basis = null_space(&rows, m + 1);
            assert_eq!(basis.len(), e.hessian.eigenvalues.len());
            // Back onto the manifold along the normal (limited joints untouched).
            let retract = |z: DVector<f64>| {
                let mut s = 0.0;
                for _ in 0..30 {
                    let zz = &z + &normal * s;
                    let r = gap_of(&zz);
                    let d =
                        (gap_of(&(&zz + &normal * 1e-7)) - gap_of(&(&zz - &normal * 1e-7))) / 2e-7;
                    s -= r / d;
                    if r.abs() < 1e-13 {
                        break;
                    }
                }
                v_of(&(&z + &normal * s))
            };
            let h = 2e-4;
            let k = basis.len();
            let hfd = DMatrix::from_fn(k, k, |a, b| {
                let (wa, wb) = (&basis[a], &basis[b]);
                let p = |sa: f64, sb: f64| retract(&z0 + wa * (sa * h) + wb * (sb * h));
                (p(1.0, 1.0) - p(1.0, -1.0) - p(-1.0, 1.0) + p(-1.0, -1.0)) / (4.0 * h * h)
            });
            let mut fd: Vec<f64> = hfd.symmetric_eigenvalues().iter().copied().collect();
            fd.sort_by(f64::total_cmp);
            let scale = fd.iter().fold(1.0f64, |a, x| a.max(x.abs()));
            for (x, y) in fd.iter().zip(&e.hessian.eigenvalues) {
                assert!(
                    (x - y).abs() < 1e-4 * scale,
                    "{e:?}\nfd {fd:?} vs {:?}",
                    e.hessian.eigenvalues
                );
            }
            checked += 1;
        }
    }
    assert!(checked >= 10, "{checked}");
}

#[test]
fn a_very_large_radius_gives_the_straight_profile() {
    for sets in [
        vec!["Rph=inf", "theta2_ml=none"],
        vec!["Rph=inf", "K=40", "theta2_0=0.3", "theta2_ml=none"],
        vec!["Rph=inf", "r1=10", "L0=30"],
    ] {
        let straight = Design::from_sources(None, &sets).unwrap();
        let g_straight = GeneralDesign::from_paper(&straight);
        let mut g_arc = g_straight.clone();
        // 1e6 mm: the arc's sag over a 30 mm contact is 4.5e-4 mm, and the arc's closed form
        // (sin φ2 = (R - Robj - J2.x) / (R + d) near 1) still resolves the contact.
        g_arc.phalanges[1].profile = Profile::Arc { radius: 1e6 };
        let pick = |g: &GeneralDesign| -> Vec<GeneralEquilibrium> {
            find_general_equilibria(g)
                .into_iter()
                .filter(|e| {
                    e.contacts
                        .iter()
                        .all(|c| matches!(c.candidate, Candidate::Profile(_)))
                })
                // On the profiles themselves: far beyond the tip the arc departs from the line.
                .filter(|e| !e.violations.iter().any(|v| v == "beyond_tip"))
                .collect()
        };
        let (a, b) = (pick(&g_straight), pick(&g_arc));
        assert!(!a.is_empty());
        assert_eq!(a.len(), b.len(), "{a:#?}\n{b:#?}");
        for (p, q) in a.iter().zip(&b) {
            // The arc departs from the line by O(L2/R) in angle and O(L2²/R) in position.
            let (l2, r) = (g_straight.phalanges[1].length, 1e6);
            assert!((p.y - q.y).abs() < l2 * l2 / r, "{p:?}\n{q:?}");
            for (s, t) in p.angles.iter().zip(&q.angles) {
                assert!((s - t).abs() < 2.0 * l2 / r, "{p:?}\n{q:?}");
            }
            assert_eq!(p.stable(), q.stable());
        }
    }
}

/// A random three-phalanx tendon finger without bounds, the distal phalanx an arc.
fn three_phalanx(v: &[f64]) -> GeneralDesign {
    let ph = |length: f64, thickness: f64, profile: Profile, k: f64, rest: f64| Phalanx {
        length,
        thickness,
        profile,
        min: None,
        max: None,
        stiffness: k,
        rest,
    };
    GeneralDesign {
        l0: v[0],
        robj: v[1],
        phalanges: vec![
            ph(v[2], 0.0, Profile::Straight, v[5], v[8]),
            ph(v[3], 2.0, Profile::Straight, v[6], v[9]),
            ph(v[4], v[13], Profile::Arc { radius: v[14] }, v[7], v[10]),
        ],
        actuation: Actuation::Tendon {
            force: 10.0,
            pulleys: vec![v[11], v[12], v[15]],
        },
    }
}

/// The independent formulation of a distal arc contact with a horizontal normal: for (θ1, θ2),
/// θ3 from the arc centre's abscissa C3.x = R - Robj, Y = C3.y, F = τ3 / (Y - J3.y), and the
/// residual torque balances τj - F (Y - Jj.y) at joints 1 and 2, with τj = Fa rj + Kj (θj - θj0).
fn scan_residual(g: &GeneralDesign, t1: f64, t2: f64) -> Option<([f64; 2], [f64; 3], f64)> {
    let Actuation::Tendon { force, pulleys } = &g.actuation else {
        unreachable!()
    };
    let p = &g.phalanges;
    let j2 = [-g.l0 + p[0].length * t1.cos(), p[0].length * t1.sin()];
    let phi2 = t1 + t2;
    let j3 = [
        j2[0] + p[1].length * phi2.cos(),
        j2[1] + p[1].length * phi2.sin(),
    ];
    let Profile::Arc { radius } = p[2].profile else {
        unreachable!()
    };
    let rd = radius + p[2].thickness;
    let s = (radius - g.robj - j3[0]) / rd;
    if s.is_nan() || s.abs() > 1.0 {
        return None;
    }
    let phi3 = PI - s.asin();
    let t3 = (phi3 - phi2 + PI).rem_euclid(2.0 * PI) - PI;
    let y = j3[1] - rd * phi3.cos();
    let tau = |j: usize, t: f64| force * pulleys[j] + p[j].stiffness * (t - p[j].rest);
    let f = tau(2, t3) / (y - j3[1]);
    let r = [tau(0, t1) - f * y, tau(1, t2) - f * (y - j2[1])];
    Some((r, [t1, t2, t3], y))
}

fn scan(g: &GeneralDesign) -> Vec<([f64; 3], f64)> {
    let n = 300;
    let t1s: Vec<f64> = (0..=n)
        .map(|k| 1e-6 + (PI - 2e-6) * k as f64 / n as f64)
        .collect();
    let t2s: Vec<f64> = (0..=n)
        .map(|k| -PI + 1e-6 + (2.0 * PI - 2e-6) * k as f64 / n as f64)
        .collect();
    let grid: Vec<Vec<Option<[f64; 2]>>> = t1s
        .iter()
        .map(|&a| {
            t2s.iter()
                .map(|&b| scan_residual(g, a, b).map(|r| r.0))
                .collect()
        })
        .collect();
    let mut found: Vec<([f64; 3], f64)> = Vec::new();
    for i in 0..n {
        for k in 0..n {
            let corners = [
                grid[i][k],
                grid[i + 1][k],
                grid[i][k + 1],
                grid[i + 1][k + 1],
            ];
            if corners.iter().any(|c| c.is_none()) {
                continue;
            }
            let c: Vec<[f64; 2]> = corners.iter().map(|c| c.unwrap()).collect();
            let changes = |q: usize| c.iter().any(|x| x[q] > 0.0) && c.iter().any(|x| x[q] < 0.0);
            if !(changes(0) && changes(1)) {
                continue;
            }
            // Newton from the cell's centre with a finite-difference Jacobian.
            let mut x = [0.5 * (t1s[i] + t1s[i + 1]), 0.5 * (t2s[k] + t2s[k + 1])];
            let mut ok = false;
            for _ in 0..50 {
                let Some((r, _, _)) = scan_residual(g, x[0], x[1]) else {
                    break;
                };
                let h = 1e-7;
                let (Some(a), Some(b)) = (
                    scan_residual(g, x[0] + h, x[1]),
                    scan_residual(g, x[0], x[1] + h),
                ) else {
                    break;
                };
                let j = [
                    [(a.0[0] - r[0]) / h, (b.0[0] - r[0]) / h],
                    [(a.0[1] - r[1]) / h, (b.0[1] - r[1]) / h],
                ];
                let det = j[0][0] * j[1][1] - j[0][1] * j[1][0];
                let dx = [
                    (r[0] * j[1][1] - r[1] * j[0][1]) / det,
                    (j[0][0] * r[1] - j[1][0] * r[0]) / det,
                ];
                x = [x[0] - dx[0], x[1] - dx[1]];
                if dx[0].abs() + dx[1].abs() < 1e-13 {
                    ok = true;
                    break;
                }
            }
            if !(ok && x[0] > 0.0 && x[0] < PI && x[1].abs() < PI) {
                continue;
            }
            let (_, t, y) = scan_residual(g, x[0], x[1]).unwrap();
            if !found
                .iter()
                .any(|(u, _)| (u[0] - t[0]).abs() < 1e-7 && (u[1] - t[1]).abs() < 1e-7)
            {
                found.push((t, y));
            }
        }
    }
    found
}

/// A number from the environment variable `name`, or `default`.
fn env_or(name: &str, default: u64) -> u64 {
    std::env::var(name)
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(default)
}

proptest! {
    // A fixed seed: the same 24 fingers on every run, so that CI is reproducible. A random run
    // found the miss that `a_miss_at_the_wrap_seam` below records. Run more with, e.g.,
    // `PROPTEST_CASES=500 DENSE_SCAN_SEED=1 cargo test --release --test general_checks dense_scan`.
    #![proptest_config(ProptestConfig {
        cases: env_or("PROPTEST_CASES", 24) as u32,
        rng_seed: proptest::test_runner::RngSeed::Fixed(env_or("DENSE_SCAN_SEED", 0x5EED_0009)),
        failure_persistence: None,
        ..ProptestConfig::default()
    })]
    #[test]
    fn a_dense_scan_finds_what_the_solver_finds_on_three_phalanx_fingers(
        l0 in 20.0..50.0f64, robj in 10.0..35.0f64,
        l in prop::array::uniform3(35.0..75.0f64),
        k in prop::array::uniform3(prop_oneof![Just(0.0), 0.0..80.0f64]),
        rest in prop::array::uniform3(-0.5..0.5f64),
        r in prop::array::uniform3(2.0..16.0f64),
        d3 in 0.0..10.0f64, radius in 60.0..250.0f64,
    ) {
        let v = [l0, robj, l[0], l[1], l[2], k[0], k[1], k[2], rest[0], rest[1], rest[2], r[0], r[1], d3, radius, r[2]];
        let g = three_phalanx(&v);
        let solver: Vec<GeneralEquilibrium> = find_general_equilibria(&g)
            .into_iter()
            .filter(|e| e.contacts.len() == 1 && e.contacts[0].candidate == Candidate::Profile(2) && e.limits.is_empty())
            .collect();
        // Nothing invented: every solver equilibrium balances the independent torques.
        for e in &solver {
            let (res, t, y) = scan_residual(&g, e.angles[0], e.angles[1]).unwrap();
            prop_assert!((t[2] - e.angles[2]).abs() < 1e-9 && (y - e.y).abs() < 1e-9, "{e:?}");
            prop_assert!(res[0].abs() < 1e-8 * (1.0 + r[0] * 10.0) && res[1].abs() < 1e-8 * (1.0 + r[1] * 10.0), "{e:?}: {res:?}");
        }
        // Nothing missed: every equilibrium of the scan with the object above the palm
        // (Y > Robj, the physical domain) is one of the solver's.
        let found = scan(&g);
        for (t, y) in found.iter().filter(|(_, y)| *y > g.robj) {
            prop_assert!(
                solver.iter().any(|e| (e.angles[0] - t[0]).abs() < 1e-6 && (e.angles[1] - t[1]).abs() < 1e-6 && (e.y - y).abs() < 1e-5),
                "scan found θ = {t:?}, Y = {y} which the solver missed: {solver:#?}"
            );
        }
    }
}

/// A regression (issue 9): the dense scan above, in a random run, found this equilibrium of the
/// distal arc contact that the solver missed. θ3 = -3.116 rad lies 0.026 rad from the wrap seam
/// θ3 = ±π, where the reduced energy jumps (the spring's ½ K3 (θ3 - θ30)² and the tendon's
/// Fa r3 θ3 see θ3 jump by 2π) and the search treated it as smooth. The seam now cuts the search's
/// runs like a boundary of the domain. The distal phalanx folds back over the middle one; the
/// model judges no phalanx against its neighbour (docs/general-model.md, "Joint domain"), so it
/// is reported, here invalid only because the contact lies past the distal tip.
#[test]
fn a_miss_at_the_wrap_seam() {
    let v = [
        20.0,
        31.35277614563962,
        70.72498726155351,
        73.97609655290798,
        35.0,
        0.0,
        0.0,
        23.649966378113145,
        0.0,
        0.0,
        -0.2759097332990868,
        10.28392777463323,
        8.55009947724449,
        2.8293187285937496,
        73.7360340375025,
        10.930481365945687,
    ];
    let g = three_phalanx(&v);
    let (t, y) = ([0.3056671220819475, 0.4973292274306021], 126.23811095305086);
    let (res, _, ys) = scan_residual(&g, t[0], t[1]).unwrap();
    assert!((ys - y).abs() < 1e-6 && res[0].abs() < 1e-3 && res[1].abs() < 1e-3);
    let found = find_general_equilibria(&g).into_iter().any(|e| {
        e.contacts.len() == 1
            && e.contacts[0].candidate == Candidate::Profile(2)
            && (e.angles[0] - t[0]).abs() < 1e-6
            && (e.y - y).abs() < 1e-5
    });
    assert!(found, "the solver misses the equilibrium at Y = {y}");
    let e = find_general_equilibria(&g)
        .into_iter()
        .find(|e| (e.y - y).abs() < 1e-5 && e.contacts.len() == 1)
        .unwrap();
    // The independent formulation's θ3 (wrapped into (-π, π]) is the solver's.
    let (_, ts, _) = scan_residual(&g, e.angles[0], e.angles[1]).unwrap();
    assert!((ts[2] - e.angles[2]).abs() < 1e-9 && (e.angles[2] + 3.1157).abs() < 1e-3);
    assert_eq!(e.violations, ["beyond_tip"]);
}

#[test]
fn the_json_has_the_issue_9_shape() {
    for name in ["three-phalanx", "fourbar", "torque-table", "paper-fig5"] {
        let g = example(name);
        let v = serde_json::to_value(general_report(&g)).unwrap();
        let keys =
            |o: &serde_json::Value| o.as_object().unwrap().keys().cloned().collect::<Vec<_>>();
        assert_eq!(keys(&v), ["design", "equilibria"]);
        assert_eq!(v["design"]["L0"], g.l0);
        let eqs = v["equilibria"].as_array().unwrap();
        assert!(!eqs.is_empty());
        for e in eqs {
            assert_eq!(
                keys(e),
                [
                    "y",
                    "angles",
                    "contacts",
                    "limits",
                    "grasp",
                    "stable",
                    "eigenvalues",
                    "valid",
                    "violations"
                ]
            );
            assert_eq!(e["angles"].as_array().unwrap().len(), g.m());
            for c in e["contacts"].as_array().unwrap() {
                assert_eq!(keys(c), ["phalanx", "at", "position", "force"]);
                let at = c["at"].as_str().unwrap();
                assert!(["profile", "corner", "palm"].contains(&at));
                assert_eq!(at == "palm", c["phalanx"] == 0);
                assert!(c["phalanx"].as_u64().unwrap() as usize <= g.m());
            }
            for l in e["limits"].as_array().unwrap() {
                assert_eq!(keys(l), ["joint", "bound"]);
                assert!(["max", "min"].contains(&l["bound"].as_str().unwrap()));
                assert!((1..=g.m() as u64).contains(&l["joint"].as_u64().unwrap()));
            }
            assert!(["precision", "power"].contains(&e["grasp"].as_str().unwrap()));
            assert_eq!(e["valid"], e["violations"].as_array().unwrap().is_empty());
        }
    }
    // The paper's finger: the valid stable precision grasp of Fig. 5 at 140.2 mm on its limit.
    let v = serde_json::to_value(general_report(&example("paper-fig5"))).unwrap();
    let grasp = v["equilibria"]
        .as_array()
        .unwrap()
        .iter()
        .find(|e| e["stable"] == true && e["valid"] == true && e["grasp"] == "precision")
        .unwrap();
    assert!((grasp["y"].as_f64().unwrap() - 140.19).abs() < 0.01);
    assert_eq!(grasp["limits"][0]["joint"], 2);
    assert_eq!(grasp["limits"][0]["bound"], "max");
    assert_eq!(grasp["contacts"][0]["phalanx"], 2);
    let _ = BoundKind::Max;
}

#[test]
fn results_do_not_depend_on_the_thread_count() {
    let g = example("three-phalanx");
    let many = find_general_equilibria(&g);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let one = pool.install(|| find_general_equilibria(&g));
    assert_eq!(many, one);
}

/// At a point of a torque table V is only C¹: the solver must not pretend one side's Hessian.
/// Put a kink of T1 exactly at the paper finger's free equilibrium (θ1*, θ2*) (T1(θ1*) = Fa r1,
/// so the equilibrium stays), with slope 0 on the left and S on the right. The smooth designs
/// "tendon" and "tendon + spring S at rest θ1*" have the two one-sided Hessians; the kinked
/// equilibrium must be stable (unstable) only if both are, neutral otherwise.
#[test]
fn a_torque_table_kink_at_an_equilibrium_is_judged_on_both_sides() {
    use stablegrasp::finger::stability::Stability;
    let tendon = GeneralDesign::from_paper(&Design::default());
    let free = |g: &GeneralDesign| {
        find_general_equilibria(g)
            .into_iter()
            .find(|e| {
                e.limits.is_empty()
                    && e.contacts.len() == 1
                    && e.contacts[0].candidate == Candidate::Profile(1)
                    && (e.y - 112.6).abs() < 1.0
            })
            .unwrap()
    };
    let star = free(&tendon);
    let (t1, t2) = (star.angles[0], star.angles[1]);
    let Actuation::Tendon { force, pulleys } = tendon.actuation.clone() else {
        unreachable!()
    };
    for s in [300.0, 5000.0] {
        let mut right = tendon.clone();
        right.phalanges[0].stiffness = s;
        right.phalanges[0].rest = t1;
        let mut kinked = tendon.clone();
        kinked.actuation = Actuation::Tables(vec![
            TorqueTable {
                points: vec![
                    (t1 - 1.0, force * pulleys[0]),
                    (t1, force * pulleys[0]),
                    (t1 + 1.0, force * pulleys[0] + s),
                ],
            },
            TorqueTable {
                points: vec![
                    (t2 - 1.0, force * pulleys[1]),
                    (t2 + 1.0, force * pulleys[1]),
                ],
            },
        ]);
        let (l, r, k) = (
            star.hessian.stability,
            free(&right).hessian.stability,
            free(&kinked),
        );
        assert!(
            (k.angles[0] - t1).abs() < 1e-9 && (k.y - star.y).abs() < 1e-9,
            "{k:?}"
        );
        let expected = if l == r { l } else { Stability::Neutral };
        assert_eq!(
            k.hessian.stability, expected,
            "S = {s}: left {l:?}, right {r:?}"
        );
    }
}
