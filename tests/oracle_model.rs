//! The oracle of `tests/oracle/` checked on its own, before it judges the solver: its
//! derivatives against finite differences of its energy, its equilibria against the paper's
//! force and moment balances (Eqs. 9-11, 13, 14, 16), and its numbers against the paper's
//! printed values (Figs. 4-6, Table III, Section II.A). Nothing here calls the solver.

mod oracle;

use std::f64::consts::PI;

use rand::SeedableRng;
use rand::rngs::ChaCha8Rng;
use stablegrasp::Design;

use oracle::{OEq, OState, Params, designs};

fn params(sets: &[&str]) -> Params {
    Params::of(&Design::from_sources(None, sets).unwrap())
}

/// Random designs of both generators, leaving out objects that nearly fill the arc (their
/// geometry is conditioned by (Rph + L1) / (Rph - Robj); the fuzz covers them).
fn sample(n: usize, seed: u64) -> Vec<Params> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut out = Vec::new();
    while out.len() < n {
        let sets = if out.len().is_multiple_of(2) {
            designs::paperlike(&mut rng)
        } else {
            designs::random(&mut rng)
        };
        if let Some(f) = designs::build(&sets) {
            let p = Params::of(&f);
            if p.rph.is_none_or(|r| r - p.robj > 0.01 * r) {
                out.push(p);
            }
        }
    }
    out
}

/// A central difference of `v` at 0 with one Richardson step, and its error estimate.
fn richardson(v: impl Fn(f64) -> Option<f64>, h: f64) -> Option<(f64, f64)> {
    let d = |s: f64| Some((v(s)? - v(-s)?) / (2.0 * s));
    let (coarse, fine) = (d(h)?, d(0.5 * h)?);
    let r = (4.0 * fine - coarse) / 3.0;
    Some((r, (r - fine).abs()))
}

#[test]
fn the_gradient_is_the_derivative_of_the_energy() {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let mut checked = 0;
    for p in sample(300, 1) {
        for _ in 0..20 {
            use rand::RngExt;
            let t1 = PI * rng.random::<f64>();
            let y = p.robj + (p.l1 + p.l2) * 2.0 * rng.random::<f64>();
            let (Some(g), Some((_, s))) =
                (p.free_gradient(t1, y), p.free_gradient_with_scale(t1, y))
            else {
                continue;
            };
            let (t2, _) = p.free_config(t1, y).unwrap();
            // Away from the wrap of θ2 at ±π, where V jumps with a spring.
            if PI - t2.abs() < 1e-3 {
                continue;
            }
            let h = [1e-5, 1e-5 * p.l1];
            let dv0 = richardson(|s| p.free_energy(t1 + s, y), h[0]);
            let dv1 = richardson(|s| p.free_energy(t1, y + s), h[1]);
            let v = p.free_energy(t1, y).unwrap().abs();
            for (i, dv) in [dv0, dv1].into_iter().enumerate() {
                let Some((fd, err)) = dv else { continue };
                let tol = 100.0 * err + 1e-7 * s[i] + 1e3 * f64::EPSILON * v / h[i];
                assert!(
                    (fd - g[i]).abs() <= tol,
                    "{p:?} at ({t1}, {y}): ∇V[{i}] = {} vs FD {fd} ± {tol}",
                    g[i]
                );
                checked += 1;
            }
        }
    }
    assert!(checked > 3000, "{checked}");
}

#[test]
fn the_contact_condition_holds_on_the_physical_branch() {
    let mut rng = ChaCha8Rng::seed_from_u64(8);
    let mut checked = 0;
    for p in sample(300, 2) {
        for _ in 0..20 {
            use rand::RngExt;
            let t1 = PI * rng.random::<f64>();
            let y = p.robj + (p.l1 + p.l2) * 2.0 * rng.random::<f64>();
            let Some(phi) = p.contact_phi(t1, y) else {
                continue;
            };
            let j = p.joint(t1);
            let (n, u) = ([phi.sin(), -phi.cos()], [phi.cos(), phi.sin()]);
            let (ox, oy) = (-j[0], y - j[1]); // O - J
            match p.rph {
                Some(r) => {
                    // |C - O| = Rph - Robj with C = J + (Rph + d) n (Eq. 6).
                    let c = [j[0] + (r + p.d) * n[0], j[1] + (r + p.d) * n[1]];
                    let dist = c[0].hypot(c[1] - y);
                    assert!(
                        (dist - (r - p.robj)).abs() <= 1e-9 * (r + p.l1),
                        "{dist} vs {}",
                        r - p.robj
                    );
                }
                // (O - J)·n = d + Robj (Eq. 2).
                None => assert!((ox * n[0] + oy * n[1] - (p.d + p.robj)).abs() <= 1e-9 * p.l1),
            }
            // Ahead of the joint, Ψ in (0, π) or p > 0.
            assert!(ox * u[0] + oy * u[1] > 0.0);
            let c = p.contact(t1, phi, y);
            if let Some(psi) = c.psi {
                assert!(psi > 0.0 && psi < PI, "Ψ = {psi}");
            }
            assert!((p.g(t1, phi, y)).abs() <= 1e-9 * (p.l1 + y));
            checked += 1;
        }
    }
    assert!(checked > 1000, "{checked}");
}

/// Every free equilibrium on the paper's family balances as Eqs. 9-11 and 16 say: the
/// contact normal is horizontal (Ψ = α), r2 Fa + K (θ2 - θ20) = F2 (Rph + d) sin Ψ and
/// Fa r1 = F2 ((Rph + d) sin Ψ + L1 sin θ1); a straight phalanx with p for (Rph + d) sin Ψ.
/// Against the limit, Eq. 14: F2 = Fa r1 / ((Rph + d) sin Ψ + L1 sin θ1), and its d²V/dY²
/// matches second differences of V(Y).
#[test]
fn equilibria_satisfy_the_papers_balances() {
    let (mut free, mut limit) = (0, 0);
    for p in sample(1500, 3) {
        for e in p.equilibria().iter().filter(|e| e.family == 1) {
            let arm = match (p.rph, e.contact.psi) {
                (Some(r), Some(psi)) => (r + p.d) * psi.sin(),
                _ => e.contact.along,
            };
            let lever = arm + p.l1 * e.theta1.sin();
            let size = p.fa * p.r1 + p.tau2(e.theta2).abs();
            match e.state {
                OState::Free => {
                    if let (Some(r), Some(psi)) = (p.rph, e.contact.psi) {
                        let alpha = e.theta1 + e.theta2 - PI / 2.0;
                        assert!(
                            oracle::wrap(psi - alpha).abs() < 1e-9 * (1.0 + r / p.l1),
                            "Ψ {psi} α {alpha}"
                        );
                    }
                    assert!(
                        (p.tau2(e.theta2) - e.contact_force * arm).abs() <= 1e-8 * size,
                        "{e:?}"
                    );
                    assert!(
                        (p.fa * p.r1 - e.contact_force * lever).abs() <= 1e-8 * size,
                        "{e:?}"
                    );
                    free += 1;
                }
                OState::Limit => {
                    let ml = p.ml.unwrap();
                    assert!(
                        (e.contact_force - p.fa * p.r1 / lever).abs()
                            <= 1e-9 * e.contact_force.abs(),
                        "{e:?}"
                    );
                    assert!((lever - e.y).abs() <= 1e-9 * e.y);
                    // Eq. 13's margin.
                    let margin = e.contact_force * arm - p.tau2(ml);
                    assert!((e.limit_margin.unwrap() - margin).abs() <= 1e-8 * size);
                    let (fd, err) = p.limit_stiffness_fd(ml, e.theta1, e.y).unwrap();
                    let k = e.hessian[0];
                    assert!(
                        (fd - k).abs() <= 10.0 * err + 1e-6 * k.abs(),
                        "{p:?}: {fd} ± {err} vs {k}"
                    );
                    limit += 1;
                }
            }
        }
    }
    assert!(free > 300 && limit > 300, "{free} free, {limit} limit");
}

fn stable_valid(eqs: &[OEq]) -> Vec<&OEq> {
    eqs.iter()
        .filter(|e| e.stable == Some(true) && e.violations.is_empty())
        .collect()
}

/// Fig. 4 (no limit): one equilibrium, a saddle at 112.6 mm. Fig. 5 (limit π/4): the same
/// saddle and the stable grasp against the limit at 140.2 mm with θ1 about 1.24 rad.
/// Fig. 6 (K = 70, θ20 = 0.40, no limit): unstable at 116.2, stable at 153.6 mm.
#[test]
fn the_oracle_reproduces_figs_4_to_6() {
    let fig4 = params(&["theta2_ml=none"]).equilibria();
    let fig4: Vec<&OEq> = fig4.iter().filter(|e| e.family == 1).collect();
    assert_eq!(fig4.len(), 1, "{fig4:?}");
    assert!((fig4[0].y - 112.6).abs() < 0.05 && fig4[0].stable == Some(false));
    let fig5 = params(&[]).equilibria();
    let saddle = fig5
        .iter()
        .find(|e| e.state == OState::Free && e.family == 1)
        .unwrap();
    assert!((saddle.y - 112.6).abs() < 0.05 && saddle.stable == Some(false));
    let grasp = stable_valid(&fig5);
    assert_eq!(grasp.len(), 1, "{fig5:?}");
    assert_eq!(grasp[0].state, OState::Limit);
    assert!(
        (grasp[0].y - 140.2).abs() < 0.05 && (grasp[0].theta1 - 1.24).abs() < 0.01,
        "{:?}",
        grasp[0]
    );
    let fig6 = params(&["theta2_ml=none", "K=70", "theta2_0=0.40"]).equilibria();
    let fig6: Vec<&OEq> = fig6.iter().filter(|e| e.family == 1).collect();
    assert_eq!(fig6.len(), 2, "{fig6:?}");
    assert!(
        (fig6[0].y - 116.2).abs() < 0.05 && fig6[0].stable == Some(false),
        "{:?}",
        fig6[0]
    );
    assert!(
        (fig6[1].y - 153.6).abs() < 0.05 && fig6[1].stable == Some(true),
        "{:?}",
        fig6[1]
    );
}

/// Table III's cells: the paper's calculated stable grasp position, or `None` for "-".
const TABLE_III: [(&str, &str, [Option<f64>; 3]); 10] = [
    ("80", "15.5", [Some(119.4), Some(133.6), Some(141.5)]),
    ("90", "15.5", [Some(123.1), Some(138.4), Some(147.0)]),
    ("140", "15.5", [Some(140.2), Some(160.2), None]),
    ("200", "15.5", [Some(158.3), None, None]),
    ("inf", "15.5", [None, None, None]),
    ("80", "10.0", [None, None, None]),
    ("90", "10.0", [None, None, None]),
    ("140", "10.0", [None, Some(160.2), None]),
    ("200", "10.0", [Some(158.3), None, None]),
    ("inf", "10.0", [None, None, None]),
];

/// The oracle's Table III at the limit `ml`: one stable precision grasp against the limit
/// within `tol` of each printed value, and none where the paper prints "-", for the reasons
/// MODEL.md gives (a curved limit equilibrium exists and fails Eq. 12 or 13; a straight
/// phalanx has none against the limit).
fn check_table_iii(ml: f64, tol: f64) {
    let ml = format!("theta2_ml={ml}");
    for (rph, r1, row) in TABLE_III {
        for (robj, want) in ["20", "40", "55"].into_iter().zip(row) {
            let (a, b, c) = (
                format!("Rph={rph}"),
                format!("r1={r1}"),
                format!("Robj={robj}"),
            );
            let p = params(&[&a, &b, &c, &ml]);
            let eqs = p.equilibria();
            let got = stable_valid(&eqs);
            let at = format!("{a} {b} {c} {ml}");
            match want {
                Some(y) => {
                    assert_eq!(got.len(), 1, "{at}: {eqs:?}");
                    assert_eq!(got[0].state, OState::Limit);
                    assert!((got[0].y - y).abs() <= tol, "{at}: {} vs {y}", got[0].y);
                }
                None => {
                    assert!(got.is_empty(), "{at}: {got:?}");
                    let lim: Vec<&OEq> = eqs
                        .iter()
                        .filter(|e| e.state == OState::Limit && e.family == 1)
                        .collect();
                    if rph == "inf" {
                        assert!(lim.is_empty());
                    } else {
                        assert!(
                            !lim.is_empty() && lim.iter().all(|e| !e.violations.is_empty()),
                            "{at}: {lim:?}"
                        );
                    }
                }
            }
        }
    }
}

/// Table III at MODEL.md's θ2ML = 0.78 rad: MODEL.md says within 0.3 mm, but the model sits
/// 0.15 to 0.40 mm below every cell (158.3 comes out 157.90), so 0.5 mm.
#[test]
fn the_oracle_reproduces_table_iii() {
    check_table_iii(0.78, 0.5);
}

/// At θ2ML = π/4 (Figs. 4-6's limit) the model gives Table III's calculated positions to the
/// 0.1 mm they are printed to, every cell, dashes included: the table was evidently
/// calculated with π/4, not 0.78 rad.
#[test]
fn table_iii_was_calculated_with_the_limit_at_pi_over_4() {
    check_table_iii(std::f64::consts::FRAC_PI_4, 0.05);
}

/// Section II.A and Eq. 5: a straight phalanx's free equilibrium has ∂²V/∂Y² = 0 (the phalanx
/// is vertical, φ = π/2, whatever p), so det H = -(∂²V/∂θ1∂Y)² <= 0: never a stable grasp.
#[test]
fn a_straight_phalanx_is_never_stable_in_the_free_state() {
    let mut checked = 0;
    let mut rng = ChaCha8Rng::seed_from_u64(4);
    while checked < 300 {
        let mut sets = designs::paperlike(&mut rng);
        sets[6] = "Rph=inf".to_string();
        let Some(f) = designs::build(&sets) else {
            continue;
        };
        for e in Params::of(&f).equilibria() {
            if e.state == OState::Free {
                let h = &e.hessian;
                assert!(
                    h[3].abs() <= 1e-6 * h[0].abs().max(1.0) + 10.0 * e.hessian_err,
                    "{e:?}"
                );
                assert_ne!(e.stable, Some(true), "{e:?}");
                checked += 1;
            }
        }
    }
}

/// The far family (the arc's centre at x = -(Rph - Robj), Ψ = α - π; issue 14's (c)) holds no
/// precision grasp: against the limit d²V/dY² = -Fa r1 / ((Rph - Robj) Y) < 0 there in closed
/// form, and every free equilibrium of it the oracle finds is unstable or invalid (in the
/// fuzz's 10^5 designs: 7,749, none stable, none valid).
#[test]
fn the_far_family_holds_no_grasp() {
    let mut far = 0;
    for p in sample(3000, 5) {
        for e in p.equilibria().iter().filter(|e| e.family < 0) {
            assert!(
                !(e.stable == Some(true) && e.violations.is_empty()),
                "{p:?}: {e:?}"
            );
            if e.state == OState::Limit {
                let k = -p.fa * p.r1 / ((p.rph.unwrap() - p.robj) * e.y);
                assert!(
                    (e.hessian[0] - k).abs() <= 1e-8 * k.abs(),
                    "{} vs {k}",
                    e.hessian[0]
                );
            }
            far += 1;
        }
    }
    assert!(far > 100, "{far}");
}
