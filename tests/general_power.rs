//! Completeness of the power-grasp search (issue 9, item 2): on the paper's finger with both
//! phalanges touching the object, a dense scan of an independent formulation — the paper's own
//! closed-form geometry (`finger::geometry::theta2_from_contact`) along Y, θ1 from the proximal
//! line's contact — finds exactly the equilibria the general solver reports for that active set.

use std::f64::consts::PI;

use num_dual::{Dual64, DualNum, first_derivative};
use proptest::prelude::*;
use stablegrasp::Design;
use stablegrasp::finger::energy::potential;
use stablegrasp::finger::geometry::{contact_point, theta2_from_contact};
use stablegrasp::general::model::Candidate;
use stablegrasp::general::{GeneralDesign, find_general_equilibria};

/// θ1 with the proximal phalanx's line (thickness 0) touching the object at (0, y):
/// L0 sin θ1 - y cos θ1 = Robj, both roots.
fn theta1_roots<D: DualNum<Primitive = f64>>(d: &Design, y: D) -> [Option<D>; 2] {
    let r = (y.clone() * y.clone() + d.l0() * d.l0()).sqrt();
    let ratio = r.recip() * d.robj();
    if ratio.re().abs() > 1.0 {
        return [None, None];
    }
    // L0 sin θ - y cos θ = r sin(θ - δ), δ = atan(y / L0).
    let delta = (y / d.l0()).atan();
    let a = ratio.asin();
    [Some(delta.clone() + a.clone()), Some(delta + PI - a)]
}

/// V along the two-contact curve on root `k` of θ1, with its derivative in Y.
fn energy_along(d: &Design, k: usize, y: f64) -> Option<(f64, f64, f64, f64)> {
    let (_, dv) = first_derivative(
        |y: Dual64| {
            let t1 = theta1_roots(d, y)[k]?;
            let t2 = theta2_from_contact(d, t1, Dual64::from(0.0), y)?;
            Some(potential(d, t1, t2))
        },
        y,
    )?;
    let t1 = theta1_roots(d, y)[k]?;
    let t2 = theta2_from_contact(d, t1, 0.0, y)?;
    // The physical domain: θ1 in (0, π), both contacts ahead of their joints.
    let s1 = d.l0() * t1.cos() + y * t1.sin();
    let cp = contact_point(d, t1, t2, 0.0, y);
    let ahead = cp.psi.map_or(cp.along > 0.0, |p| p > 0.0 && p < PI);
    (t1 > 0.0 && t1 < PI && s1 > 0.0 && ahead).then_some((dv, t1, t2, y))
}

/// Above this height (mm) no point of either finite phalanx can touch the object: contacts
/// there lie on the extension of a profile past its tip, which the solver does not search.
fn top(d: &Design) -> f64 {
    d.l1() + d.l2() + d.d() + 2.0 * d.robj()
}

fn scan(d: &Design) -> Vec<(f64, f64, f64)> {
    let (lo, hi) = (d.robj() + 1e-6, top(d));
    let n = 20000;
    let mut out = Vec::new();
    for k in 0..2 {
        let ys: Vec<f64> = (0..=n)
            .map(|i| lo + (hi - lo) * i as f64 / n as f64)
            .collect();
        let vals: Vec<Option<f64>> = ys
            .iter()
            .map(|&y| energy_along(d, k, y).map(|v| v.0))
            .collect();
        for i in 0..n {
            let (Some(a), Some(b)) = (vals[i], vals[i + 1]) else {
                continue;
            };
            if a * b > 0.0 {
                continue;
            }
            let (mut p, mut q, mut fp) = (ys[i], ys[i + 1], a);
            for _ in 0..80 {
                let mid = 0.5 * (p + q);
                let Some((fm, ..)) = energy_along(d, k, mid) else {
                    break;
                };
                if fm * fp > 0.0 {
                    p = mid;
                    fp = fm;
                } else {
                    q = mid;
                }
            }
            if let Some((_, t1, t2, y)) = energy_along(d, k, 0.5 * (p + q)) {
                out.push((y, t1, t2));
            }
        }
    }
    out
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 60, ..ProptestConfig::default() })]
    /// Every two-contact equilibrium of a dense scan is found, and nothing else. A regression:
    /// L0 = 20, L1 = 50, L2 = 50, r1 = 5, r2 = 2, d = 4.77e-5, Rph = inf, K = 0, no limit,
    /// Robj = 10 has one at Y = 46.98 with θ2 = 0.0007, next to a hole in the manifold about
    /// 1e-5 mm wide (the distal tangent from J2 exists only where |J2 - O| >= Robj + d) that a
    /// sampled definedness scan stepped over.
    #[test]
    fn two_contact_equilibria_match_a_dense_scan(
        l0 in 20.0..60.0f64, l1 in 50.0..110.0f64, l2 in 50.0..110.0f64,
        r1 in 5.0..20.0f64, r2 in 2.0..10.0f64, dd in 0.0..10.0f64,
        rph in prop_oneof![Just(f64::INFINITY), 60.0..300.0f64],
        k in prop_oneof![Just(0.0), 0.0..120.0f64], t20 in -0.6..0.6f64, robj in 10.0..50.0f64,
    ) {
        prop_assume!(robj < rph);
        let sets = [
            format!("L0={l0}"), format!("L1={l1}"), format!("L2={l2}"), format!("r1={r1}"),
            format!("r2={r2}"), format!("d={dd}"), format!("Rph={rph}"), "theta2_ml=none".to_string(),
            format!("K={k}"), format!("theta2_0={t20}"), format!("Robj={robj}"),
        ];
        let d = Design::from_sources(None, &sets).unwrap();
        let g = GeneralDesign::from_paper(&d);
        let solver: Vec<_> = find_general_equilibria(&g)
            .into_iter()
            .filter(|e| e.limits.is_empty()
                && e.contacts.iter().map(|c| c.candidate).collect::<Vec<_>>() == [Candidate::Profile(0), Candidate::Profile(1)]
                && e.y > g.robj && e.y < top(&d))
            .collect();
        let found = scan(&d);
        for (y, t1, t2) in &found {
            prop_assert!(
                solver.iter().any(|e| (e.y - y).abs() < 1e-6 && (e.angles[0] - t1).abs() < 1e-6 && (e.angles[1] - t2).abs() < 1e-6),
                "scan found Y = {y}, θ = ({t1}, {t2}) which the solver missed: {solver:#?}"
            );
        }
        // Nothing invented: at every solver equilibrium the independent formulation is
        // stationary (dV/dY = 0 along the curve, on the root of θ1 the solver's angle is on).
        for e in &solver {
            let on_curve = (0..2).any(|k| {
                energy_along(&d, k, e.y).is_some_and(|(dv, t1, t2, _)| {
                    (t1 - e.angles[0]).abs() < 1e-9
                        && (t2 - e.angles[1]).abs() < 1e-9
                        && dv.abs() < 1e-7 * d.fa() * (d.r1() + d.r2())
                })
            });
            prop_assert!(on_curve || found.iter().any(|(y, ..)| (e.y - y).abs() < 1e-6),
                "the solver's {e:?} is not an equilibrium of the scan's formulation {found:?}");
        }
    }
}

/// A regression: on this design the manifold has a hole in Y (V undefined for Y in about
/// (54, 57.5) on one branch) that fell between two samples of the definedness scan, and the
/// two-contact equilibrium just past it (Y = 58.286 mm, θ = (1.15523, 0.05528)) was missed.
#[test]
fn two_contacts_next_to_a_gap_in_the_manifold() {
    let sets = [
        "L0=36.650359506799916",
        "L1=66.10520353557645",
        "L2=89.35890939597942",
        "r1=5",
        "r2=2",
        "d=0.07748723355210055",
        "Rph=67.23113157233914",
        "K=0",
        "theta2_ml=none",
        "Robj=10",
    ];
    let d = Design::from_sources(None, &sets).unwrap();
    let g = GeneralDesign::from_paper(&d);
    let found = scan(&d);
    assert!(
        found
            .iter()
            .any(|(y, ..)| (y - 58.286366484182054).abs() < 1e-6)
    );
    let solver = find_general_equilibria(&g);
    assert!(
        solver
            .iter()
            .any(|e| (e.y - 58.286366484182054).abs() < 1e-6 && e.contacts.len() == 2),
        "missed"
    );
}

// ---- several contacts on three-phalanx fingers: a brute-force scan of the KKT system ---------

mod kkt_scan {
    //! Completeness of the multi-contact search (issue 9, item 2) on random three-phalanx tendon
    //! fingers, against a scan that shares nothing with the solver's eliminations: the
    //! configuration space z = (θ1, θ2, θ3, Y) (less the coordinates a bound or the palm fixes)
    //! is sampled on a grid; the points where every active contact's gap (the model's
    //! [`gap`]) is within what its gradient can change over the cell and where the KKT residual
    //! ∇V - Jᵀλ (least-squares λ) is a local minimum among those points seed Newton's method on
    //! the full, square KKT system in (z, λ) with exact derivatives (num-dual). The torques are
    //! written here from GENERAL.md (τj = Fa rj + Kj (θj - θj0)). The scan keeps the solver's
    //! domain: θ1 in (0, π), θ2, θ3 in (-π, π) (relative angles, the seam ±π excluded), Y in
    //! (Robj, the height above which no profile can reach the object), each profile contact
    //! ahead of its joint.

    use std::collections::HashMap;
    use std::f64::consts::PI;

    use nalgebra::{DMatrix, DVector};
    use num_dual::{Dual2DVec64, hessian};
    use rand::RngExt;
    use rand::rngs::ChaCha8Rng;
    use rayon::prelude::*;
    use stablegrasp::general::design::{Actuation, GeneralDesign, Phalanx, Profile};
    use stablegrasp::general::equilibria::{
        ActiveSet, BoundKind, GeneralEquilibrium, active_sets, equilibria_of,
    };
    use stablegrasp::general::model::{Candidate, chain, gap, profile_position};

    /// A random three-phalanx tendon finger: straight proximal and middle phalanges, the distal
    /// one an arc or straight; with probability 1/2 a bound on joint 2 or 3.
    pub fn random_three(rng: &mut ChaCha8Rng) -> GeneralDesign {
        let mut u = |lo: f64, hi: f64| lo + (hi - lo) * rng.random::<f64>();
        let l0 = u(20.0, 50.0);
        let robj = u(10.0, 30.0);
        let arc = u(0.0, 1.0) < 0.7;
        let mut phalanges = Vec::new();
        let mut pulleys = Vec::new();
        for i in 0..3 {
            let stiffness = if u(0.0, 1.0) < 0.3 { 0.0 } else { u(0.0, 80.0) };
            phalanges.push(Phalanx {
                length: u(35.0, 75.0),
                thickness: if i == 2 { u(0.0, 10.0) } else { u(0.0, 3.0) },
                profile: if i == 2 && arc {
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
        let bound = u(0.0, 1.0);
        if bound < 0.25 {
            phalanges[1].max = Some(u(0.2, 1.2));
        } else if bound < 0.5 {
            phalanges[2].min = Some(u(-1.2, -0.2));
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

    /// The highest object position of the solver's domain (mm): no profile point (each within
    /// its length and its depth below its joint's line) can reach the object above it.
    fn y_top(g: &GeneralDesign) -> f64 {
        g.phalanges
            .iter()
            .map(|p| p.length + p.thickness + p.corner().1)
            .sum::<f64>()
            + 2.0 * g.robj
    }

    /// ∂V/∂θj (N·mm) and ∂²V/∂θj² of the tendon finger, from GENERAL.md.
    fn torque(g: &GeneralDesign, j: usize, t: f64) -> (f64, f64) {
        let Actuation::Tendon { force, pulleys } = &g.actuation else {
            unreachable!()
        };
        let p = &g.phalanges[j];
        (force * pulleys[j] + p.stiffness * (t - p.rest), p.stiffness)
    }

    fn gap_at(g: &GeneralDesign, c: Candidate, z: &[f64]) -> f64 {
        let (j, p) = chain(g, &z[..3]);
        gap(g, c, &j, &p, &z[3])
    }

    /// The gap of `c`, its gradient and its Hessian in z, exact (num-dual).
    fn gap_derivatives(
        g: &GeneralDesign,
        c: Candidate,
        z: &[f64],
    ) -> (f64, DVector<f64>, DMatrix<f64>) {
        hessian(
            |q: DVector<Dual2DVec64>| {
                let s = q.as_slice();
                let (j, p) = chain(g, &s[..3]);
                gap(g, c, &j, &p, &s[3])
            },
            &DVector::from_column_slice(z),
        )
    }

    /// The constraints of an active set: (the gradient row, the curvature) of each, the
    /// contacts' gaps first, then each bound as ±(θj - bound).
    struct Kkt {
        values: Vec<f64>,
        rows: Vec<DVector<f64>>,
        curv: Vec<DMatrix<f64>>,
    }

    fn constraints(g: &GeneralDesign, set: &ActiveSet, z: &[f64]) -> Kkt {
        let mut k = Kkt {
            values: vec![],
            rows: vec![],
            curv: vec![],
        };
        for &c in &set.contacts {
            let (v, d, h) = gap_derivatives(g, c, z);
            k.values.push(v);
            k.rows.push(d);
            k.curv.push(h);
        }
        for &(j, b) in &set.limits {
            let p = &g.phalanges[j];
            let (bound, sign) = match b {
                BoundKind::Min => (p.min.unwrap(), 1.0),
                BoundKind::Max => (p.max.unwrap(), -1.0),
            };
            k.values.push(sign * (z[j] - bound));
            k.rows
                .push(DVector::from_fn(4, |i, _| if i == j { sign } else { 0.0 }));
            k.curv.push(DMatrix::zeros(4, 4));
        }
        k
    }

    fn grad_v(g: &GeneralDesign, z: &[f64]) -> DVector<f64> {
        DVector::from_fn(4, |i, _| if i < 3 { torque(g, i, z[i]).0 } else { 0.0 })
    }

    /// Least-squares multipliers of ∇V = Jᵀλ and the residual.
    fn residual(
        g: &GeneralDesign,
        rows: &[DVector<f64>],
        z: &[f64],
    ) -> (DVector<f64>, DVector<f64>) {
        let jac = DMatrix::from_fn(rows.len(), 4, |a, b| rows[a][b]);
        let gv = grad_v(g, z);
        let lambda = jac
            .transpose()
            .svd(true, true)
            .solve(&gv, 1e-14)
            .unwrap_or_else(|_| DVector::zeros(rows.len()));
        let r = &gv - jac.transpose() * &lambda;
        (lambda, r)
    }

    /// Newton's method on the square KKT system F(z, λ) = (constraints, ∇V - Σ λ ∇c) = 0.
    fn polish(g: &GeneralDesign, set: &ActiveSet, start: &[f64]) -> Option<[f64; 4]> {
        let mut z = DVector::from_column_slice(start);
        let k0 = constraints(g, set, start);
        let (mut lambda, _) = residual(g, &k0.rows, start);
        let nc = lambda.len();
        for _ in 0..60 {
            let zs = z.as_slice().to_vec();
            let k = constraints(g, set, &zs);
            let gv = grad_v(g, &zs);
            let mut f = DVector::zeros(4 + nc);
            let mut jac = DMatrix::zeros(4 + nc, 4 + nc);
            let mut hl = DMatrix::from_fn(4, 4, |a, b| {
                if a == b && a < 3 {
                    torque(g, a, zs[a]).1
                } else {
                    0.0
                }
            });
            let mut stat = gv;
            for c in 0..nc {
                stat -= &k.rows[c] * lambda[c];
                hl -= &k.curv[c] * lambda[c];
                f[4 + c] = k.values[c];
                for q in 0..4 {
                    jac[(4 + c, q)] = k.rows[c][q];
                    jac[(q, 4 + c)] = -k.rows[c][q];
                }
            }
            for q in 0..4 {
                f[q] = stat[q];
                for p in 0..4 {
                    jac[(q, p)] = hl[(q, p)];
                }
            }
            let step = jac.lu().solve(&f)?;
            for q in 0..4 {
                z[q] -= step[q];
            }
            for c in 0..nc {
                lambda[c] -= step[4 + c];
            }
            if !z.iter().all(|x| x.is_finite()) {
                return None;
            }
            if step.norm() < 1e-12 * (1.0 + z.norm() + lambda.norm()) {
                return Some([z[0], z[1], z[2], z[3]]);
            }
        }
        None
    }

    /// The solver's domain (module documentation), with a margin of 1e-7 at its ends where
    /// the two cannot be told apart.
    fn inside(g: &GeneralDesign, set: &ActiveSet, z: &[f64; 4]) -> bool {
        let eps = 1e-7;
        if !(z[0] > eps && z[0] < PI - eps && z[1].abs() < PI - eps && z[2].abs() < PI - eps) {
            return false;
        }
        let palm = set.contacts.contains(&Candidate::Palm);
        let y_inside = z[3] > g.robj + eps && z[3] < y_top(g) - eps;
        if !palm && !y_inside {
            return false;
        }
        let (joints, phis) = chain(g, &z[..3]);
        set.contacts.iter().all(|&c| match c {
            Candidate::Profile(i) => match profile_position(g, i, joints[i], phis[i], z[3]) {
                (_, Some(psi)) => psi > eps && psi < PI - eps,
                (s, None) => s > eps,
            },
            _ => true,
        })
    }

    /// Every KKT point of the active set the scan finds, `n` grid cells along each coordinate.
    pub fn scan(g: &GeneralDesign, set: &ActiveSet, n: usize) -> Vec<[f64; 4]> {
        let palm = set.contacts.contains(&Candidate::Palm);
        let fixed = |q: usize| -> Option<f64> {
            if q == 3 {
                return palm.then_some(g.robj);
            }
            set.limits.iter().find(|l| l.0 == q).map(|&(j, b)| match b {
                BoundKind::Min => g.phalanges[j].min.unwrap(),
                BoundKind::Max => g.phalanges[j].max.unwrap(),
            })
        };
        let range = |q: usize| match q {
            0 => (0.0, PI),
            3 => (g.robj, y_top(g)),
            _ => (-PI, PI),
        };
        let free: Vec<usize> = (0..4).filter(|&q| fixed(q).is_none()).collect();
        // Finer where there are fewer coordinates: about as many points for every set.
        let n = match free.len() {
            4 => n,
            3 => 2 * n,
            _ => 6 * n,
        };
        let h: Vec<f64> = free
            .iter()
            .map(|&q| (range(q).1 - range(q).0) / n as f64)
            .collect();
        let contacts: Vec<Candidate> = set
            .contacts
            .iter()
            .copied()
            .filter(|c| *c != Candidate::Palm)
            .collect();
        let total = (n + 1).pow(free.len() as u32);
        let point = |idx: usize| -> (Vec<usize>, [f64; 4]) {
            let mut z = [0.0; 4];
            let mut ix = Vec::with_capacity(free.len());
            let mut rest = idx;
            for (k, &q) in free.iter().enumerate() {
                let i = rest % (n + 1);
                rest /= n + 1;
                ix.push(i);
                z[q] = range(q).0 + 1e-6 + (h[k] * n as f64 - 2e-6) * i as f64 / n as f64;
            }
            for (q, zq) in z.iter_mut().enumerate() {
                if let Some(v) = fixed(q) {
                    *zq = v;
                }
            }
            (ix, z)
        };
        // The gaps' tube: |g| at most 0.75 of what its gradient (forward differences) can
        // change it over a cell: every point within half a cell of the manifold passes.
        let tube: Vec<(Vec<usize>, [f64; 4], f64)> = (0..total)
            .into_par_iter()
            .filter_map(|idx| {
                let (ix, z) = point(idx);
                for &c in &contacts {
                    let v = gap_at(g, c, &z);
                    let mut slack = 0.0;
                    for (k, &q) in free.iter().enumerate() {
                        let mut a = z;
                        a[q] += 1e-6;
                        let d = (gap_at(g, c, &a) - v) / 1e-6;
                        slack += d.abs() * h[k];
                    }
                    if v.abs() > 0.75 * slack {
                        return None;
                    }
                }
                let k = constraints(g, set, &z);
                let (_, r) = residual(g, &k.rows, &z);
                // Y's residual (N) on the scale of the angles' (N·mm).
                let norm = (0..4)
                    .map(|q| if q == 3 { r[q] * 100.0 } else { r[q] })
                    .map(|x| x * x)
                    .sum::<f64>()
                    .sqrt();
                Some((ix, z, norm))
            })
            .collect();
        let map: HashMap<Vec<usize>, f64> =
            tube.iter().map(|(ix, _, r)| (ix.clone(), *r)).collect();
        let d = free.len();
        let offsets: Vec<Vec<i64>> = (0..3usize.pow(d as u32))
            .map(|mut c| {
                (0..d)
                    .map(|_| {
                        let o = (c % 3) as i64 - 1;
                        c /= 3;
                        o
                    })
                    .collect()
            })
            .filter(|o: &Vec<i64>| o.iter().any(|&x| x != 0))
            .collect();
        let seeds: Vec<[f64; 4]> = tube
            .iter()
            .filter(|(ix, _, r)| {
                offsets.iter().all(|o| {
                    let nb: Option<Vec<usize>> = ix
                        .iter()
                        .zip(o)
                        .map(|(&i, &d)| usize::try_from(i as i64 + d).ok())
                        .collect();
                    nb.and_then(|nb| map.get(&nb)).is_none_or(|s| s >= r)
                })
            })
            .map(|(_, z, _)| *z)
            .collect();
        let polished: Vec<[f64; 4]> = seeds.par_iter().filter_map(|z| polish(g, set, z)).collect();
        let mut found: Vec<[f64; 4]> = Vec::new();
        for z in polished {
            if inside(g, set, &z)
                && !found
                    .iter()
                    .any(|u| (0..4).all(|q| (u[q] - z[q]).abs() < 1e-7))
            {
                found.push(z);
            }
        }
        found
    }

    /// Nothing invented: the solver's equilibrium satisfies the KKT system written here.
    pub fn check_kkt(
        g: &GeneralDesign,
        set: &ActiveSet,
        e: &GeneralEquilibrium,
    ) -> Result<(), String> {
        let mut z = e.angles.clone();
        z.push(e.y);
        let k = constraints(g, set, &z);
        let (_, r) = residual(g, &k.rows, &z);
        let gv = grad_v(g, &z).norm();
        for v in &k.values {
            if v.abs() > 1e-7 * (1.0 + g.robj) {
                return Err(format!("a constraint is off by {v}"));
            }
        }
        if r.norm() > 1e-6 * (1.0 + gv) {
            return Err(format!("KKT residual {r}"));
        }
        Ok(())
    }

    /// The multi-contact active sets of a design: two or more contacts, the palm counted.
    pub fn multi_sets(g: &GeneralDesign) -> Vec<ActiveSet> {
        active_sets(g)
            .into_iter()
            .filter(|s| s.contacts.len() >= 2)
            .collect()
    }

    /// Compare the solver with the scan on every multi-contact active set of one design; the
    /// number of scan equilibria compared.
    pub fn compare(g: &GeneralDesign, n: usize, label: &str) -> usize {
        let mut checked = 0;
        for set in multi_sets(g) {
            let solver = equilibria_of(g, &set);
            for e in &solver {
                if let Err(why) = check_kkt(g, &set, e) {
                    panic!("{label}: {set:?}: the solver's {e:?} is not a KKT point: {why}");
                }
            }
            let found = scan(g, &set, n);
            // The solver's domain (docs/general-model.md, "Joint domain") intersects each joint's
            // range with its bounds: a point with a joint off the set's limits past its bound is
            // out of it, not required (the solver reports such a point, `exceeds_limit`, only
            // where that joint is one it solves a contact for, whose angle it does not choose).
            let within_bounds = |z: &[f64; 4]| {
                (0..3).all(|j| {
                    let p = &g.phalanges[j];
                    set.limits.iter().any(|l| l.0 == j)
                        || (p.max.is_none_or(|b| z[j] < b - 1e-9)
                            && p.min.is_none_or(|b| z[j] > b + 1e-9))
                })
            };
            for z in found.iter().filter(|z| within_bounds(z)) {
                assert!(
                    solver
                        .iter()
                        .any(|e| (0..3).all(|q| (e.angles[q] - z[q]).abs() < 1e-6)
                            && (e.y - z[3]).abs() < 1e-6),
                    "{label}: {set:?}: the scan found θ = {:?}, Y = {} which the solver \
                     missed: {solver:#?}\n{g:?}",
                    &z[..3],
                    z[3]
                );
                checked += 1;
            }
        }
        checked
    }
}

/// On random three-phalanx fingers, every multi-contact active set (two or three phalanges,
/// the palm with one or more, each with or without a bound) has exactly the solver's equilibria
/// as far as a brute-force KKT scan can tell (see `kkt_scan`). CI runs a fixed seed and a few
/// designs; run more with
/// `KKT_SCAN_CASES=40 KKT_SCAN_SEED=7 cargo test --release --test general_power multi_contact -- --nocapture`.
#[test]
fn multi_contact_equilibria_match_a_kkt_scan_on_three_phalanx_fingers() {
    use rand::SeedableRng;
    let cases: usize = std::env::var("KKT_SCAN_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(3);
    let seed: u64 = std::env::var("KKT_SCAN_SEED")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(9);
    let n: usize = std::env::var("KKT_SCAN_CELLS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(24);
    let mut rng = rand::rngs::ChaCha8Rng::seed_from_u64(seed);
    let mut checked = 0;
    for case in 0..cases {
        let g = kkt_scan::random_three(&mut rng);
        let k = kkt_scan::compare(&g, n, &format!("seed {seed}, case {case}"));
        eprintln!("seed {seed}, case {case}: {k} scan equilibria compared");
        checked += k;
    }
    assert!(checked >= 3, "only {checked} scan equilibria");
}

/// A regression the KKT scan found (seed 9, case 1): with joint 3 on its lower bound, the palm
/// and the profiles of phalanges 2 and 3 touch the object at θ = (1.2486, -1.1740, θ3,min),
/// Y = Robj. Phalanges 2 and 3 are one rigid piece there, so no joint was left to solve the
/// distal contact for, and the solver skipped the set.
#[test]
fn two_contacts_on_one_rigid_piece() {
    use stablegrasp::general::design::{Actuation, Phalanx, Profile};
    use stablegrasp::general::equilibria::{ActiveSet, BoundKind, equilibria_of};
    let ph = |length: f64, thickness: f64, stiffness: f64, rest: f64, min: Option<f64>| Phalanx {
        length,
        thickness,
        profile: Profile::Straight,
        min,
        max: None,
        stiffness,
        rest,
    };
    let g = GeneralDesign {
        l0: 38.83622710559307,
        robj: 19.63276198034209,
        phalanges: vec![
            ph(
                42.1092286026791,
                2.774423181075607,
                75.88019025469504,
                0.43752408722028213,
                None,
            ),
            ph(
                43.48177526403465,
                2.5202763085726194,
                54.1183059098121,
                -0.05198836012657593,
                None,
            ),
            ph(
                66.33578638218899,
                9.83937294663524,
                0.0,
                0.284998521273112,
                Some(-0.7983668134847802),
            ),
        ],
        actuation: Actuation::Tendon {
            force: 10.0,
            pulleys: vec![7.023393344211543, 13.724270444079773, 4.986815937828527],
        },
    };
    let set = ActiveSet {
        contacts: vec![
            Candidate::Palm,
            Candidate::Profile(1),
            Candidate::Profile(2),
        ],
        limits: vec![(2, BoundKind::Min)],
    };
    let t = [1.2485888931520042, -1.174014918159935];
    // The scan (independent of the solver) sees it ...
    let found = kkt_scan::scan(&g, &set, 24);
    assert!(
        found
            .iter()
            .any(|z| (z[0] - t[0]).abs() < 1e-6 && (z[1] - t[1]).abs() < 1e-6)
    );
    // ... and so does the solver now, a KKT point of the scan's formulation.
    let solver = equilibria_of(&g, &set);
    let e = solver
        .iter()
        .find(|e| (e.angles[0] - t[0]).abs() < 1e-6 && (e.angles[1] - t[1]).abs() < 1e-6)
        .unwrap_or_else(|| panic!("missed: {solver:#?}"));
    assert!((e.y - g.robj).abs() < 1e-9);
    kkt_scan::check_kkt(&g, &set, e).unwrap();
    // Through the whole search too.
    assert!(find_general_equilibria(&g).iter().any(|x| x == e));
}

/// Found by the KKT scan with `KKT_SCAN_SEED=1` (case 0): the palm and the distal end corner
/// touch the object with θ3 = -3.0249 rad, 0.117 rad from the wrap seam (and past θ3's lower
/// bound, so invalid: `exceeds_limit`). The solver used to miss it: the point lies 0.003 rad
/// from the edge of the manifold (where the elimination of θ3 has no solution and its acos is
/// singular), the 2-D search's seed (interpolated between two grid lines where ∂V/∂θ1 changes
/// sign along the root curve of ∂V/∂θ2) was right, but a full Newton step from it left the
/// manifold. The search now follows the root curve between the two lines (bisection in θ1,
/// damped Newton from each point of the curve) when Newton from the seed fails.
/// (`KKT_SCAN_SEED=2` case 2 and `KKT_SCAN_SEED=3` case 3 once flagged the same sets; their scan
/// points have θ2 past its max bound, outside the solver's domain: see `kkt_scan::compare`.)
#[test]
fn palm_and_distal_corner_near_the_seam() {
    use stablegrasp::general::design::{Actuation, Phalanx, Profile};
    use stablegrasp::general::equilibria::{ActiveSet, equilibria_of};
    let ph = |length: f64, thickness: f64, profile: Profile, stiffness: f64, rest: f64| Phalanx {
        length,
        thickness,
        profile,
        min: None,
        max: None,
        stiffness,
        rest,
    };
    let mut g = GeneralDesign {
        l0: 32.07456990994544,
        robj: 11.607674178595639,
        phalanges: vec![
            ph(
                46.34762365214951,
                2.131830671043326,
                Profile::Straight,
                0.0,
                -0.03891182679308425,
            ),
            ph(
                54.330286253500084,
                1.7316274114011239,
                Profile::Straight,
                56.52992576684494,
                -0.4005404771688904,
            ),
            ph(
                74.64129493605984,
                9.123549281413304,
                Profile::Arc {
                    radius: 239.95232061232517,
                },
                22.41829802191699,
                -0.366756087574692,
            ),
        ],
        actuation: Actuation::Tendon {
            force: 10.0,
            pulleys: vec![4.137137749684179, 5.694845953878748, 6.8115775577867055],
        },
    };
    g.phalanges[2].min = Some(-0.8026655637746937);
    let set = ActiveSet {
        contacts: vec![Candidate::Palm, Candidate::Corner(2)],
        limits: vec![],
    };
    let t = [0.12717271931511803, 0.2539818791832753, -3.0249171988914254];
    let found = kkt_scan::scan(&g, &set, 24);
    assert!(
        found
            .iter()
            .any(|z| (0..3).all(|q| (z[q] - t[q]).abs() < 1e-6))
    );
    let solver = equilibria_of(&g, &set);
    let e = solver
        .iter()
        .find(|e| (0..3).all(|q| (e.angles[q] - t[q]).abs() < 1e-6))
        .unwrap_or_else(|| panic!("missed: {solver:#?}"));
    kkt_scan::check_kkt(&g, &set, e).unwrap();
    assert!(e.violations.iter().any(|v| v == "exceeds_limit"), "{e:?}");
}
