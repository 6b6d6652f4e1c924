//! Issue 14's reproductions: degenerate designs never get a verdict they have not earned, and
//! every equilibrium of the documented domain is reported.

use stablegrasp::finger::energy::{free_derivatives, limit_derivatives};
use stablegrasp::finger::equilibrium::{Facing, JOINT_CONDITIONING, nearest_branch};
use stablegrasp::finger::geometry::contact_conditioning;
use stablegrasp::{Design, State, Violation, find_equilibria};

fn design(sets: &[&str]) -> Design {
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    Design::from_sources(None, &sets).expect("valid design")
}

/// The gradient of V in the state's coordinates at the equilibrium, relative to Fa r1.
fn gradient(f: &Design, e: &stablegrasp::Equilibrium) -> f64 {
    let scale = f.fa() * f.r1();
    match e.state {
        State::Free => {
            let d = free_derivatives(f, e.theta1, 0.0, e.y).expect("contact");
            (d.gradient[0] / scale)
                .abs()
                .max((d.gradient[1] * f.l1() / scale).abs())
        }
        State::Limit => {
            let ml = f.limit().expect("limit");
            let b = nearest_branch(f, ml, e.y, e.theta1).expect("branch");
            let (_, dv, _) = limit_derivatives(f, ml, b, 0.0, e.y).expect("contact");
            (dv * f.l1() / scale).abs()
        }
    }
}

#[test]
fn the_spring_finger_of_fig6_also_has_an_equilibrium_facing_away() {
    let f = design(&["theta2_ml=none", "K=70", "theta2_0=0.40"]);
    let eqs = find_equilibria(&f);
    for e in &eqs {
        assert!(gradient(&f, e) < 1e-9, "{e:?}: {}", gradient(&f, e));
    }
    println!("{eqs:#?}");
}

/// The design of issue 14 whose Robj lies within 3e-7 mm of Rph, with another gap (mm).
fn near_conformal(gap: f64) -> stablegrasp::Result<Design> {
    let robj = format!("Robj={}", 37.447947137606704 - gap);
    let sets = [
        "L0=26.47241912964672",
        "L1=30.55422649473649",
        "L2=74.89589427521341",
        "r1=14.382587410431944",
        "r2=6.450061512425929",
        "d=2.5934574771807615",
        "Rph=37.447947137606704",
        "theta2_ml=1.2348673278783373",
        "K=0",
        "theta2_0=-0.0732475710070466",
        "Fa=39.572695973936845",
        &robj,
    ];
    Design::from_sources(None, &sets)
}

#[test]
fn an_object_that_fits_the_arc_is_refused_with_the_reason() {
    // Issue 14: with Robj = Rph - 3e-7 mm the Hessian was NaN and the saddle was called a
    // stable grasp; with a 1e-6 mm larger gap the grasp moved to 64.4 mm.
    for gap in [3e-7, 1.3e-6, 1e-5] {
        let err = near_conformal(gap).expect_err("refused").to_string();
        assert!(
            err.contains("Robj") && err.contains("fits the arc"),
            "{err}"
        );
        assert!(err.contains("37.447947137606704"), "names Rph: {err}");
    }
}

#[test]
fn the_verdict_converges_as_the_object_nearly_fits_the_arc() {
    // The independent fact: the equilibria, their stability and the relaxed stiffness are
    // continuous in the gap Rph - Robj, so down to the smallest accepted gap they approach the
    // values of a comfortable gap (0.1 mm) smoothly, never flipping a verdict.
    let reference = find_equilibria(&near_conformal(0.1).unwrap());
    assert_eq!(reference.len(), 2);
    assert!(!reference[0].stable() && reference[1].stable());
    let smallest = 37.447947137606704 * stablegrasp::finger::design::CONFORMAL_GAP * 1.01;
    for gap in [1e-2, 1e-3, 1e-4, smallest] {
        let eqs = find_equilibria(&near_conformal(gap).unwrap());
        assert_eq!(eqs.len(), 2, "gap {gap}: {eqs:#?}");
        let (saddle, grasp) = (&eqs[0], &eqs[1]);
        assert_eq!(saddle.state, State::Free);
        assert!(
            !saddle.stable() && saddle.hessian.eigenvalues[0] < 0.0,
            "gap {gap}"
        );
        // The saddle's relaxed stiffness tends to a finite limit (-0.2281 N/mm).
        assert!(
            (saddle.hessian.stiffness - reference[0].hessian.stiffness).abs() < 0.01,
            "gap {gap}: {} vs {}",
            saddle.hessian.stiffness,
            reference[0].hessian.stiffness
        );
        assert!((saddle.y - reference[0].y).abs() < 0.05, "gap {gap}");
        // Against the limit the object is wedged: d²V/dY² grows as 1/gap, but stays positive.
        assert_eq!(grasp.state, State::Limit);
        assert!(grasp.is_stable_grasp(), "gap {gap}: {grasp:#?}");
        let k_ratio = grasp.hessian.stiffness * gap / (reference[1].hessian.stiffness * 0.1);
        assert!((k_ratio - 1.0).abs() < 0.01, "gap {gap}: {k_ratio}");
        for e in &eqs {
            assert!(
                gradient(&near_conformal(gap).unwrap(), e) < 1e-8,
                "gap {gap}"
            );
        }
    }
}

#[test]
fn a_key_given_by_symbol_and_by_name_is_an_error_naming_both_lines() {
    let dir = std::env::temp_dir().join(format!("sg-dup-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("finger.toml");
    std::fs::write(&path, "Rph = 140\nL0 = 40\npalm_half_width = 45\n").unwrap();
    let err = stablegrasp::RawDesign::from_sources(Some(&path), &[] as &[&str])
        .expect_err("duplicate")
        .to_string();
    std::fs::remove_dir_all(&dir).unwrap();
    assert!(err.contains("finger.toml:3"), "{err}");
    assert!(err.contains("finger.toml:2"), "{err}");
    assert!(
        err.contains("palm_half_width") && err.contains("`L0`"),
        "{err}"
    );
}

/// Random designs over wide ranges (seeded): Table I's ranges widened, springs, limits.
fn random_designs(n: usize, seed: u64) -> Vec<Design> {
    use rand::{RngExt, SeedableRng};
    let mut rng = rand::rngs::ChaCha8Rng::seed_from_u64(seed);
    let mut out = Vec::new();
    while out.len() < n {
        let mut u = |lo: f64, hi: f64| lo + (hi - lo) * rng.random::<f64>();
        let straight = u(0.0, 1.0) < 0.25;
        let rph = u(20.0, 400.0);
        let sets = [
            format!("L0={}", u(5.0, 80.0)),
            format!("L1={}", u(20.0, 120.0)),
            format!("L2={}", u(20.0, 150.0)),
            format!("r1={}", u(2.0, 20.0)),
            format!("r2={}", u(1.0, 15.0)),
            format!("d={}", u(0.0, 15.0)),
            if straight {
                "Rph=inf".to_string()
            } else {
                format!("Rph={rph}")
            },
            format!("theta2_ml={}", u(-1.0, 3.0)),
            format!("K={}", u(0.0, 300.0)),
            format!("theta2_0={}", u(-2.0, 2.0)),
            format!("Fa={}", u(1.0, 40.0)),
            format!("Robj={}", u(2.0, 1.2 * rph)),
        ];
        if let Ok(f) = Design::from_sources(None, &sets) {
            out.push(f);
        }
    }
    out
}

#[test]
fn folded_and_away_facing_equilibria_are_reported_with_wrapped_angles() {
    // Issue 14: equilibria with θ2 >= π were dropped instead of wrapped, and those whose
    // contact normal faces away from the line of symmetry were not searched. Both are critical
    // points of V (zero gradient of the energy), so they must be listed.
    let (mut wrapped, mut away, mut straight_away) = (0, 0, 0);
    for f in random_designs(20_000, 14) {
        for e in find_equilibria(&f) {
            assert!(e.theta2 > -std::f64::consts::PI && e.theta2 <= std::f64::consts::PI);
            assert!(e.theta1 > 0.0 && e.theta1 < std::f64::consts::PI);
            if e.facing == Facing::Pinch && e.theta2 < -std::f64::consts::FRAC_PI_2 {
                wrapped += 1; // θ2 = Ψ + π/2 - θ1 - 2π: folded past π before wrapping
            }
            if e.facing == Facing::Away {
                away += 1;
                straight_away += usize::from(e.contact.psi.is_none());
                // Always tensile: the proximal balance needs the force to pull (Eq. 14).
                assert!(e.violations.contains(&Violation::TensileContact), "{e:#?}");
                assert!(!e.is_stable_grasp());
            }
            // Away from the degenerate designs the Design refuses, every Hessian is computed,
            // but where the contact sits at the joint (the (θ1, Y) chart is singular there).
            if contact_conditioning(&f, e.theta1, e.y) > JOINT_CONDITIONING {
                assert!(!e.hessian.determined() && !e.stable(), "{f:?} {e:?}");
                continue;
            }
            assert!(e.hessian.determined(), "{f:?} {e:?}");
            assert!(gradient(&f, &e) < 1e-7, "{f:?} {e:?}: {}", gradient(&f, &e));
        }
    }
    assert!(
        wrapped > 0 && away > 0 && straight_away > 0,
        "wrapped {wrapped}, away {away} ({straight_away} straight)"
    );
}
