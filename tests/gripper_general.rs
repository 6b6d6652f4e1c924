//! The gripper of two general fingers (issue 9, item 3) against independent sources: the
//! symmetric solver (two identical fingers, X = 0), the paper-form gripper's curve-pairing search
//! (two paper fingers written in the general form, asymmetric ones included), finite differences
//! of V and of the gaps (the KKT conditions and the Hessian on the constraint manifold), and a
//! penalty-method relaxation of the whole gripper from random starts (the stable equilibria).

use std::path::Path;

use nalgebra::{DMatrix, DVector};
use stablegrasp::general::design::{Actuation, Phalanx, Profile};
use stablegrasp::general::model::{Candidate, chain, corner_point, energy, gap_at};
use stablegrasp::general::pullout::{Stop, open_configuration, relax_at};
use stablegrasp::general::{GeneralDesign, find_general_equilibria};
use stablegrasp::gripper::Side;
use stablegrasp::gripper::general::{
    GeneralGripper, GeneralGripperEquilibrium, find_general_gripper_equilibria,
};
use stablegrasp::gripper::{Gripper, find_gripper_equilibria};

fn paper(both: &[&str], left: &[&str], right: &[&str]) -> Gripper {
    Gripper::from_sources(None, both, left, right).expect("valid gripper")
}

fn example(name: &str) -> GeneralDesign {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("examples")
        .join(name);
    GeneralDesign::from_sources(&path, &[] as &[&str]).expect("valid example")
}

fn identical(f: &GeneralDesign) -> GeneralGripper {
    GeneralGripper::try_new(f.clone(), f.clone(), stablegrasp::error::Origin::Program).unwrap()
}

/// Two identical fingers: every equilibrium of the symmetric solver (object at (0, Y), both
/// fingers mirror images) is a gripper equilibrium at X = 0 with both fingers at its angles, the
/// same contacts and forces (to 1e-7); conversely every gripper equilibrium with X = 0 and both
/// fingers alike is one of them. Stability can only be lost (the gripper's Hessian has the
/// asymmetric directions as well). Every other equilibrium comes with its mirror image.
#[test]
fn identical_fingers_reproduce_the_symmetric_solver() {
    for name in ["paper-fig5.toml", "three-phalanx.toml", "fourbar.toml"] {
        let f = example(name);
        let sym = find_general_equilibria(&f);
        let g = identical(&f);
        let eqs = find_general_gripper_equilibria(&g);
        let alike = |e: &GeneralGripperEquilibrium| {
            e.fingers[0]
                .angles
                .iter()
                .zip(&e.fingers[1].angles)
                .all(|(a, b)| (a - b).abs() < 1e-7)
        };
        // The symmetric solver also lists KKT points with a joint past its bound
        // (`exceeds_limit`); the gripper search drops those (outside the physical domain).
        for s in sym
            .iter()
            .filter(|s| !s.violations.iter().any(|v| v == "exceeds_limit"))
        {
            let hit = eqs.iter().find(|e| {
                e.x.abs() < 1e-7
                    && (e.y - s.y).abs() < 1e-7
                    && alike(e)
                    && e.fingers[0]
                        .angles
                        .iter()
                        .zip(&s.angles)
                        .all(|(a, b)| (a - b).abs() < 1e-7)
            });
            let Some(e) = hit else {
                panic!("{name}: symmetric {s:#?} not found among {eqs:#?}");
            };
            for finger in &e.fingers {
                let own: Vec<_> = s
                    .contacts
                    .iter()
                    .filter(|c| c.candidate != Candidate::Palm)
                    .collect();
                assert_eq!(finger.contacts.len(), own.len(), "{name}: {s:#?} {e:#?}");
                for b in &own {
                    let a = finger
                        .contacts
                        .iter()
                        .find(|a| a.candidate == b.candidate)
                        .expect("the same contacts");
                    assert!((a.force - b.force).abs() < 1e-7 * (1.0 + b.force.abs()));
                    assert!((a.position - b.position).abs() < 1e-7);
                }
            }
            if e.stable() {
                assert!(s.stable(), "{name}: {s:#?} {e:#?}");
            }
            assert_eq!(e.valid(), s.valid(), "{name}: {s:#?} {e:#?}");
        }
        for e in &eqs {
            if e.x.abs() < 1e-7 && alike(e) {
                assert!(
                    sym.iter().any(|s| (s.y - e.y).abs() < 1e-7
                        && s.angles
                            .iter()
                            .zip(&e.fingers[0].angles)
                            .all(|(a, b)| (a - b).abs() < 1e-7)),
                    "{name}: {e:#?} is not a symmetric equilibrium"
                );
            } else {
                let mirror = eqs.iter().any(|o| {
                    (o.x + e.x).abs() < 1e-6
                        && (o.y - e.y).abs() < 1e-6
                        && o.fingers[0]
                            .angles
                            .iter()
                            .zip(&e.fingers[1].angles)
                            .all(|(a, b)| (a - b).abs() < 1e-6)
                });
                assert!(mirror, "{name}: no mirror image of {e:#?}");
            }
        }
    }
}

fn distal_profile_only(e: &GeneralGripperEquilibrium) -> bool {
    e.palm.is_none()
        && e.fingers
            .iter()
            .all(|f| f.contacts.len() == 1 && f.contacts[0].candidate == Candidate::Profile(1))
}

/// Paper fingers written in the general form: every valid equilibrium of the paper-form
/// gripper (its own curve-pairing search, MODEL.md) is found at the same X, Y and angles to
/// 1e-7 mm and rad, with the same stability, asymmetric ones (X != 0) included; and every valid
/// general equilibrium of the paper's contact (the distal profile on both fingers) is one of
/// them. The general search also finds equilibria the paper's model has no contact for (end
/// corners, the proximal phalanx).
#[test]
fn paper_fingers_reproduce_the_paper_form_gripper() {
    let grippers = [
        paper(&[], &[], &[]),
        paper(&[], &[], &["Rph=90"]),
        paper(&[], &["r1=12"], &[]),
        // Section IV.B: curved phalanges, the limit at π/4, r2/r1 = 0.30, different lengths.
        paper(&["r2=4.65", "Rph=140"], &["L1=70"], &["L1=90", "L0=35"]),
    ];
    let mut asymmetric = 0;
    for p in &grippers {
        let reference = find_gripper_equilibria(p);
        let g = GeneralGripper::from_paper(p);
        let eqs = find_general_gripper_equilibria(&g);
        for r in reference.iter().filter(|r| r.valid()) {
            let hit = eqs.iter().find(|e| {
                (e.x - r.x).abs() < 1e-7
                    && (e.y - r.y).abs() < 1e-7
                    && (e.fingers[0].angles[0] - r.left.theta1).abs() < 1e-7
                    && (e.fingers[0].angles[1] - r.left.theta2).abs() < 1e-7
                    && (e.fingers[1].angles[0] - r.right.theta1).abs() < 1e-7
                    && (e.fingers[1].angles[1] - r.right.theta2).abs() < 1e-7
            });
            let Some(e) = hit else {
                panic!("paper-form {r:#?} not found among {eqs:#?}");
            };
            assert!(e.valid(), "{e:#?}");
            assert_eq!(e.stable(), r.stable(), "{r:#?}\n{e:#?}");
            assert!((e.fingers[0].contacts[0].force - r.contact_force()).abs() < 1e-7);
            if r.x.abs() > 1.0 {
                asymmetric += 1;
            }
        }
        for e in eqs.iter().filter(|e| e.valid() && distal_profile_only(e)) {
            assert!(
                reference
                    .iter()
                    .any(|r| (e.x - r.x).abs() < 1e-7 && (e.y - r.y).abs() < 1e-7 && r.valid()),
                "general {e:#?} is not a paper-form equilibrium: {reference:#?}"
            );
        }
    }
    assert!(asymmetric >= 3, "{asymmetric}");
}

/// The active constraints of an equilibrium as functions of z = (θL, θR, X, Y).
type Constraint<'a> = Box<dyn Fn(&[f64]) -> f64 + 'a>;

fn constraints<'a>(g: &'a GeneralGripper, e: &GeneralGripperEquilibrium) -> Vec<Constraint<'a>> {
    let ml = g.finger(Side::Left).m();
    let n = ml + g.finger(Side::Right).m() + 2;
    let mut out: Vec<Constraint<'a>> = Vec::new();
    for (k, side) in Side::BOTH.into_iter().enumerate() {
        let f = g.finger(side);
        let o = if k == 0 { 0 } else { ml };
        for c in &e.fingers[k].contacts {
            let cand = c.candidate;
            out.push(Box::new(move |z: &[f64]| {
                let (j, p) = chain(f, &z[o..o + f.m()]);
                gap_at(f, cand, &j, &p, &(side.sign() * z[n - 2]), &z[n - 1])
            }));
        }
        for l in &e.fingers[k].limits {
            let idx = o + l.joint;
            let p = &f.phalanges[l.joint];
            // >= 0 when satisfied, as the gaps.
            let (b, sign) = match l.bound {
                stablegrasp::general::equilibria::BoundKind::Max => (p.max.unwrap(), -1.0),
                stablegrasp::general::equilibria::BoundKind::Min => (p.min.unwrap(), 1.0),
            };
            out.push(Box::new(move |z: &[f64]| sign * (z[idx] - b)));
        }
    }
    if e.palm.is_some() {
        let r = g.robj();
        out.push(Box::new(move |z: &[f64]| z[n - 1] - r));
    }
    out
}

fn z_of(e: &GeneralGripperEquilibrium) -> Vec<f64> {
    let mut z = e.fingers[0].angles.clone();
    z.extend(&e.fingers[1].angles);
    z.push(e.x);
    z.push(e.y);
    z
}

fn total_energy(g: &GeneralGripper, z: &[f64]) -> f64 {
    let ml = g.finger(Side::Left).m();
    let n = z.len();
    energy::<f64>(g.finger(Side::Left), &z[..ml]).unwrap()
        + energy::<f64>(g.finger(Side::Right), &z[ml..n - 2]).unwrap()
}

fn fd_gradient(f: &dyn Fn(&[f64]) -> f64, z: &[f64], h: f64) -> DVector<f64> {
    DVector::from_fn(z.len(), |k, _| {
        let (mut a, mut b) = (z.to_vec(), z.to_vec());
        a[k] += h;
        b[k] -= h;
        (f(&a) - f(&b)) / (2.0 * h)
    })
}

/// Every reported equilibrium of a three-phalanx and a four-bar finger satisfies the KKT
/// conditions by central differences of V and of the gaps (the multipliers are the reported
/// contact forces), and the eigenvalues of its reduced Hessian equal those of the second
/// differences of V along the constraint manifold (points of the tangent plane projected back
/// onto the manifold by Newton steps on the gaps).
#[test]
fn kkt_and_hessian_match_finite_differences_on_the_manifold() {
    let g = GeneralGripper::try_new(
        example("three-phalanx.toml"),
        example("fourbar.toml"),
        stablegrasp::error::Origin::Program,
    )
    .unwrap();
    let eqs = find_general_gripper_equilibria(&g);
    assert!(eqs.iter().any(|e| e.valid()), "{eqs:#?}");
    let mut checked = 0;
    for e in eqs.iter().filter(|e| e.valid()) {
        let z = z_of(e);
        let n = z.len();
        let cs = constraints(&g, e);
        let v = |z: &[f64]| total_energy(&g, z);
        let gv = fd_gradient(&v, &z, 1e-6);
        let rows: Vec<DVector<f64>> = cs
            .iter()
            .map(|c| fd_gradient(c.as_ref(), &z, 1e-6))
            .collect();
        let k = rows.len();
        let jac = DMatrix::from_fn(k, n, |a, b| rows[a][b]);
        let lambda = jac.transpose().svd(true, true).solve(&gv, 1e-12).unwrap();
        let resid = (&gv - jac.transpose() * &lambda).norm();
        assert!(resid < 1e-5 * (1.0 + gv.norm()), "{resid} {e:#?}");
        // In the order of `constraints`: each finger's contacts, then its limits; the palm.
        let mut forces: Vec<f64> = e
            .fingers
            .iter()
            .flat_map(|f| {
                f.contacts
                    .iter()
                    .map(|c| c.force)
                    .chain(f.limits.iter().map(|l| l.multiplier))
            })
            .collect();
        forces.extend(e.palm);
        for (a, b) in forces.iter().zip(lambda.iter()) {
            assert!((a - b).abs() < 1e-5 * (1.0 + a.abs()), "{a} vs {b}: {e:#?}");
        }
        // The tangent space and a projection onto the manifold.
        let jtj = jac.transpose() * &jac;
        let eig = jtj.symmetric_eigen();
        let big = eig.eigenvalues.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let null: Vec<usize> = (0..n)
            .filter(|&a| eig.eigenvalues[a].abs() < 1e-10 * big.max(1.0))
            .collect();
        let r = null.len();
        if r == 0 {
            continue;
        }
        let basis = DMatrix::from_fn(n, r, |a, b| eig.eigenvectors[(a, null[b])]);
        let project = |t: &DVector<f64>| -> Vec<f64> {
            let mut q = DVector::from_column_slice(&z) + &basis * t;
            for _ in 0..30 {
                let vals = DVector::from_fn(k, |a, _| cs[a](q.as_slice()));
                if vals.norm() < 1e-13 {
                    break;
                }
                let jr: Vec<DVector<f64>> = cs
                    .iter()
                    .map(|c| fd_gradient(c.as_ref(), q.as_slice(), 1e-7))
                    .collect();
                let j = DMatrix::from_fn(k, n, |a, b| jr[a][b]);
                let step = j.clone().svd(true, true).solve(&vals, 1e-14).unwrap();
                q -= step;
            }
            q.iter().copied().collect()
        };
        let h = 1e-3;
        let vr = |t: &DVector<f64>| v(&project(t));
        let mut hess = DMatrix::zeros(r, r);
        for a in 0..r {
            for b in 0..r {
                let mut s = 0.0;
                for (sa, sb, w) in [
                    (1.0, 1.0, 1.0),
                    (1.0, -1.0, -1.0),
                    (-1.0, 1.0, -1.0),
                    (-1.0, -1.0, 1.0),
                ] {
                    let mut t = DVector::zeros(r);
                    t[a] += sa * h;
                    t[b] += sb * h;
                    s += w * vr(&t);
                }
                hess[(a, b)] = s / (4.0 * h * h);
            }
        }
        let mut fd: Vec<f64> = hess.symmetric_eigen().eigenvalues.iter().copied().collect();
        fd.sort_by(f64::total_cmp);
        let reported = &e.hessian.eigenvalues;
        assert_eq!(fd.len(), reported.len(), "{e:#?}");
        let big = reported.iter().fold(1.0f64, |m, x| m.max(x.abs()));
        for (a, b) in fd.iter().zip(reported) {
            assert!(
                (a - b).abs() < 1e-3 * big,
                "FD {fd:?} vs {reported:?}: {e:#?}"
            );
        }
        checked += 1;
    }
    assert!(checked >= 1);
}

/// A small deterministic generator (xorshift) for the random fingers.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.next()
    }
}

/// A random three-phalanx tendon finger: straight proximal and middle phalanges, a concave
/// distal arc with a bound against hyper-extension.
fn random_finger(rng: &mut Rng, robj: f64) -> GeneralDesign {
    let ph = |length: f64, thickness: f64, profile: Profile, max: Option<f64>, k: f64| Phalanx {
        length,
        thickness,
        profile,
        min: None,
        max,
        stiffness: k,
        rest: 0.0,
    };
    GeneralDesign {
        l0: rng.range(30.0, 45.0),
        robj,
        phalanges: vec![
            ph(rng.range(50.0, 70.0), 0.0, Profile::Straight, None, 0.0),
            ph(
                rng.range(35.0, 50.0),
                2.0,
                Profile::Straight,
                Some(0.6),
                rng.range(0.0, 40.0),
            ),
            ph(
                rng.range(35.0, 50.0),
                rng.range(2.0, 8.0),
                Profile::Arc {
                    radius: rng.range(80.0, 200.0),
                },
                Some(0.8),
                0.0,
            ),
        ],
        actuation: Actuation::Tendon {
            force: 10.0,
            pulleys: vec![
                rng.range(12.0, 16.0),
                rng.range(4.0, 9.0),
                rng.range(2.0, 5.0),
            ],
        },
    }
}

/// The penalty energy of the whole gripper: V plus k/2 times the squared overlap of the object
/// with every profile (the finite segment or arc, by its distance), every end corner and the
/// palm, and of every joint past a bound: an independent formulation of the contacts, with no
/// active set.
fn penalty(g: &GeneralGripper, z: &[f64], k: f64) -> f64 {
    let ml = g.finger(Side::Left).m();
    let n = z.len();
    let (x, y) = (z[n - 2], z[n - 1]);
    let robj = g.robj();
    let mut p = total_energy(g, z);
    let sq = |v: f64| if v > 0.0 { v * v } else { 0.0 };
    p += 0.5 * k * sq(robj - y);
    for (s, side) in Side::BOTH.into_iter().enumerate() {
        let f = g.finger(side);
        let o = if s == 0 { 0 } else { ml };
        let theta = &z[o..o + f.m()];
        let (joints, phis) = chain(f, theta);
        let ox = side.sign() * x;
        for i in 0..f.m() {
            let d =
                stablegrasp::general::model::profile_distance_at(f, i, joints[i], phis[i], [ox, y]);
            p += 0.5 * k * sq(robj - d);
            let e = corner_point(&f.phalanges[i], &joints[i], &phis[i]);
            p += 0.5 * k * sq(robj - (e[0] - ox).hypot(e[1] - y));
            if let Some(m) = f.phalanges[i].max {
                p += 0.5 * k * 1e4 * sq(theta[i] - m);
            }
            if let Some(m) = f.phalanges[i].min {
                p += 0.5 * k * 1e4 * sq(m - theta[i]);
            }
            // The joint domain: θ1 in (0, π) (above the palm), the others in (-π, π); the
            // finger stays above the palm (its joints and corners at y >= 0).
            let (lo, hi) = if i == 0 {
                (0.0, std::f64::consts::PI)
            } else {
                (-std::f64::consts::PI, std::f64::consts::PI)
            };
            p += 0.5 * k * 1e4 * (sq(lo - theta[i]) + sq(theta[i] - hi));
            p += 0.5 * k * (sq(-joints[i + 1][1]) + sq(-e[1]));
        }
    }
    p
}

/// Minimize the penalty energy by BFGS with central-difference gradients and a backtracking
/// line search; the point and whether the gradient became small.
fn minimize(g: &GeneralGripper, z0: &[f64], k: f64) -> (Vec<f64>, bool) {
    let n = z0.len();
    let f = |z: &[f64]| penalty(g, z, k);
    let grad = |z: &[f64]| fd_gradient(&f, z, 1e-7);
    let mut z = DVector::from_column_slice(z0);
    let mut gk = grad(z.as_slice());
    let mut hinv = DMatrix::<f64>::identity(n, n) * 1e-4;
    for _ in 0..6000 {
        if gk.norm() < 1e-5 {
            return (z.iter().copied().collect(), true);
        }
        let mut d = -(&hinv * &gk);
        if d.dot(&gk) >= 0.0 {
            hinv = DMatrix::identity(n, n) * 1e-4;
            d = -(&hinv * &gk);
        }
        // A trust region: at most 0.05 (rad, or mm) per step.
        let big = d.amax();
        if big > 0.05 {
            d *= 0.05 / big;
        }
        let f0 = f(z.as_slice());
        let mut a = 1.0;
        let mut next = &z + &d * a;
        while f(next.as_slice()) > f0 + 1e-4 * a * d.dot(&gk) && a > 1e-12 {
            a *= 0.5;
            next = &z + &d * a;
        }
        let gn = grad(next.as_slice());
        let s = &next - &z;
        let yv = &gn - &gk;
        let sy = s.dot(&yv);
        if sy > 1e-14 {
            let rho = 1.0 / sy;
            let i = DMatrix::<f64>::identity(n, n);
            let left = &i - &s * yv.transpose() * rho;
            let right = &i - &yv * s.transpose() * rho;
            hinv = &left * &hinv * &right + &s * s.transpose() * rho;
        }
        z = next;
        gk = gn;
    }
    (z.iter().copied().collect(), false)
}

/// Random pairs of three-phalanx fingers: the whole gripper relaxed by the penalty method from
/// random object positions (each finger first closed on the object there) ends at stable
/// equilibria; every one at which both fingers touch the object is a reported stable, valid
/// equilibrium (to the penalty's accuracy, 0.05 mm), those with the object on the palm included.
/// And every reported equilibrium satisfies the KKT conditions by central differences (nothing
/// invented). Most random starts squeeze the object out onto the palm.
///
/// A minimum held by the penalty's own walls (a finger lying on the palm, a joint at the edge of
/// its domain) is no equilibrium of the model, whose palm touches only the object, and is
/// counted apart: the first pair of the default seed has one at (-2.562, 13.169), with the left
/// distal phalanx folded to θ3 = -π and both middle phalanges' corners on the palm, once taken
/// for a miss of the search. `GRIPPER_RANDOM_PAIRS` (default 4) and `GRIPPER_RANDOM_SEED`
/// (default 0x5eed1234abcdef01, decimal or 0x-hex) choose the pairs.
#[test]
fn random_three_phalanx_pairs_match_a_penalty_relaxation() {
    let pairs: usize = std::env::var("GRIPPER_RANDOM_PAIRS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(4);
    let seed: u64 = std::env::var("GRIPPER_RANDOM_SEED")
        .ok()
        .and_then(|s| match s.strip_prefix("0x") {
            Some(h) => u64::from_str_radix(h, 16).ok(),
            None => s.parse().ok(),
        })
        .unwrap_or(0x5eed_1234_abcd_ef01);
    eprintln!("GRIPPER_RANDOM_PAIRS={pairs} GRIPPER_RANDOM_SEED={seed:#x}");
    let mut rng = Rng(seed.max(1));
    let k = 1e4;
    let mut matched = 0;
    let mut walled = 0;
    for _ in 0..pairs {
        let robj = rng.range(12.0, 25.0);
        let g = GeneralGripper::try_new(
            random_finger(&mut rng, robj),
            random_finger(&mut rng, robj),
            stablegrasp::error::Origin::Program,
        )
        .unwrap();
        let eqs = find_general_gripper_equilibria(&g);
        for e in &eqs {
            let z = z_of(e);
            let cs = constraints(&g, e);
            let gv = fd_gradient(&|z: &[f64]| total_energy(&g, z), &z, 1e-6);
            let rows: Vec<DVector<f64>> = cs
                .iter()
                .map(|c| fd_gradient(c.as_ref(), &z, 1e-6))
                .collect();
            let jac = DMatrix::from_fn(rows.len(), z.len(), |a, b| rows[a][b]);
            let lambda = jac.transpose().svd(true, true).solve(&gv, 1e-12).unwrap();
            let resid = (&gv - jac.transpose() * &lambda).norm();
            assert!(resid < 1e-5 * (1.0 + gv.norm()), "invented: {e:#?}");
        }
        let (l0l, l0r) = (g.finger(Side::Left).l0, g.finger(Side::Right).l0);
        for _ in 0..12 {
            let x = rng.range(-0.5 * l0l, 0.5 * l0r);
            let y = rng.range(robj + 40.0, robj + 130.0);
            let mut z = Vec::new();
            let mut touching = true;
            for side in Side::BOTH {
                let f = g.finger(side);
                let r = relax_at(f, [side.sign() * x, y], &open_configuration(f), &[], 3000);
                touching &= r.stop == Stop::Converged && !r.touching().is_empty();
                z.extend(r.angles);
            }
            if !touching {
                continue;
            }
            z.push(x);
            z.push(y);
            let (m, converged) = minimize(&g, &z, k);
            let n = m.len();
            // Both fingers still pressing on the object (an overlap with each).
            let ml = g.finger(Side::Left).m();
            let presses = |s: usize| {
                let side = Side::BOTH[s];
                let f = g.finger(side);
                let o = if s == 0 { 0 } else { ml };
                let (joints, phis) = chain(f, &m[o..o + f.m()]);
                let o2 = [side.sign() * m[n - 2], m[n - 1]];
                (0..f.m()).any(|i| {
                    stablegrasp::general::model::profile_distance_at(f, i, joints[i], phis[i], o2)
                        < g.robj() - 1e-6
                })
            };
            if !converged || !presses(0) || !presses(1) {
                continue;
            }
            let hit = eqs.iter().any(|e| {
                (e.x - m[n - 2]).abs() < 0.05 && (e.y - m[n - 1]).abs() < 0.05 && e.stable()
            });
            // The penalty's own walls are not constraints of the model: a finger lying on the
            // palm (a joint or corner at y = 0) or a joint at the edge of its domain (θ1 at 0 or
            // π, another at ±π). A minimum held by them is no equilibrium of the model.
            let walls = (0..2).any(|s| {
                let side = Side::BOTH[s];
                let f = g.finger(side);
                let o = if s == 0 { 0 } else { ml };
                let th = &m[o..o + f.m()];
                let (joints, phis) = chain(f, th);
                (0..f.m()).any(|i| {
                    let e = corner_point(&f.phalanges[i], &joints[i], &phis[i]);
                    let edge = if i == 0 {
                        th[0] < 1e-3 || th[0] > std::f64::consts::PI - 1e-3
                    } else {
                        th[i].abs() > std::f64::consts::PI - 1e-3
                    };
                    edge || joints[i + 1][1] < 1e-3 || e[1] < 1e-3
                })
            });
            if walls {
                walled += 1;
                continue;
            }
            assert!(
                hit,
                "seed {seed:#x}: penalty minimum at ({}, {}) missed: {eqs:#?}",
                m[n - 2],
                m[n - 1]
            );
            matched += 1;
        }
    }
    eprintln!("{matched} penalty minima matched, {walled} held by the penalty's walls");
    // Some penalty minima were checked (a miss fails above). With the default seed and with
    // seed 2 every one of them lies on the penalty's walls (the random fingers squeeze the
    // object onto the palm and fold onto it): the comparison then rests on the KKT check of
    // every reported equilibrium above. TODO: starts that reach free grasps.
    assert!(matched + walled >= 1, "{matched} {walled}");
}
