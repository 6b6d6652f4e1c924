//! The paper's finger through the general model (issue 9, item 1): its precision equilibria
//! (distal contact only, free or against θ2ML) equal the paper's own solver
//! `stablegrasp::find_equilibria` to 1e-9 mm and 1e-9 rad, with the same stability, on Table III,
//! Figs. 4-6 and random designs.

use std::f64::consts::{FRAC_PI_2, PI};

use proptest::prelude::*;
use stablegrasp::finger::design::Phalanx;
use stablegrasp::finger::equilibrium::{curve_domain, curve_point, torque_residual};
use stablegrasp::finger::stability::Stability;
use stablegrasp::general::equilibria::{BoundKind, GeneralEquilibrium};
use stablegrasp::general::model::Candidate;
use stablegrasp::general::{GeneralDesign, find_general_equilibria};
use stablegrasp::{Design, State, find_equilibria};

fn design(sets: &[String]) -> Design {
    Design::from_sources(None, sets).unwrap()
}

/// The general equilibria with the distal profile as the only contact and at most the distal
/// bound active, in the paper's domain (Y > Robj).
fn distal_only(g: &GeneralDesign, all: &[GeneralEquilibrium]) -> Vec<GeneralEquilibrium> {
    all.iter()
        .filter(|e| {
            e.contacts.len() == 1
                && e.contacts[0].candidate == Candidate::Profile(1)
                && e.limits
                    .iter()
                    .all(|l| l.joint == 1 && l.bound == BoundKind::Max)
                && e.y > g.robj
        })
        .cloned()
        .collect()
}

/// 1e-9 mm for positions within reach of the finger; relative 1e-11 for the far equilibria of a
/// straight phalanx whose contact lies metres beyond its tip (f64 cannot do better there).
fn ytol(y: f64) -> f64 {
    1e-9 * (y.abs() / 100.0).max(1.0)
}

/// Compare the two solvers on one design; returns the number of equilibria compared.
fn compare(d: &Design) -> usize {
    // The general model keeps only pushing contacts (GENERAL.md: a contact is active only if it
    // pushes); the paper's solver lists tensile ones too, as invalid.
    let paper: Vec<_> = find_equilibria(d)
        .into_iter()
        .filter(|e| e.contact_force > 0.0)
        .collect();
    let g = GeneralDesign::from_paper(d);
    let general = distal_only(&g, &find_general_equilibria(&g));
    // Beyond the tip the paper's solver can drop an equilibrium that the general solver finds
    // (seen near θ1 = 0, where θ1 = acos(...) has an infinite slope on its Ψ grid; at Ψ > π/2,
    // far past the tip; and where its θ2 = Ψ + π/2 - θ1 leaves (-π, π] while the joint's angle
    // wrapped into it balances). Every such extra equilibrium must be genuine
    // (the paper's own free-state torque balance, Eqs. 10-11, holds at it) and beyond the tip.
    let extra: Vec<&GeneralEquilibrium> = general
        .iter()
        .filter(|e| !paper.iter().any(|p| (e.y - p.y).abs() < ytol(p.y)))
        .collect();
    for e in &extra {
        let Phalanx::Curved { radius } = d.phalanx() else {
            panic!("{d:?}: extra equilibrium {e:?} on a straight phalanx");
        };
        let psi = e.angles[0] + e.angles[1] - FRAC_PI_2;
        let psi = psi.rem_euclid(2.0 * PI);
        // Only beyond the tip, where the paper's solver is not asked to be complete.
        let (lo, hi) = curve_domain(d, radius).unwrap();
        assert!(e.limits.is_empty(), "{d:?}: extra {e:?}");
        assert!(
            e.violations.iter().any(|v| v == "beyond_tip"),
            "{d:?}: extra {e:?}"
        );
        assert!(
            psi > lo && psi < hi,
            "{d:?}: extra {e:?} (Ψ {psi} in [{lo}, {hi}])"
        );
        let mut point = curve_point(d, radius, psi).unwrap();
        assert!((point.theta1 - e.angles[0]).abs() < 1e-9, "{d:?}: {e:?}");
        // The paper's curve may give θ2 outside (-π, π] (then it drops the point); the general
        // model uses the joint's physical angle, which differs by 2π and changes the spring's
        // torque.
        let turns = (point.theta2 - e.angles[1]) / (2.0 * PI);
        assert!((turns - turns.round()).abs() < 1e-9, "{d:?}: {e:?}");
        point.theta2 = e.angles[1];
        // (mm; 1e-7 relative: near θ1 = 0 the paper's θ1 = acos(...) is ill-conditioned.)
        let residual = torque_residual(d, &point).abs();
        assert!(
            residual < 1e-7 * (d.l1() + d.l2()),
            "{d:?}: {e:?}: residual {residual}"
        );
    }
    assert_eq!(
        paper.len() + extra.len(),
        general.len(),
        "{d:?}\npaper: {paper:#?}\ngeneral: {general:#?}"
    );
    for p in &paper {
        let limit = p.state == State::Limit;
        let e = general
            .iter()
            .find(|e| (e.y - p.y).abs() < ytol(p.y) && e.limits.is_empty() != limit)
            .unwrap_or_else(|| panic!("{d:?}: paper equilibrium {p:?} missing in {general:#?}"));
        assert!(
            (e.angles[0] - p.theta1).abs() < 1e-9,
            "{d:?}: {p:?} vs {e:?}"
        );
        assert!(
            (e.angles[1] - p.theta2).abs() < 1e-9,
            "{d:?}: {p:?} vs {e:?}"
        );
        let neutral = |s: Stability| s == Stability::Neutral;
        if !neutral(p.hessian.stability) && !neutral(e.hessian.stability) {
            assert_eq!(p.stable(), e.stable(), "{d:?}: {p:?} vs {e:?}");
        }
        // The contact force agrees with Eqs. 14 and 16.
        assert!(
            (e.contacts[0].force - p.contact_force).abs() < 1e-7 * (1.0 + p.contact_force.abs()),
            "{d:?}: force {} vs {}",
            e.contacts[0].force,
            p.contact_force
        );
    }
    paper.len()
}

#[test]
fn table_iii_designs_agree() {
    let mut n = 0;
    for rph in ["80", "90", "140", "200", "inf"] {
        for r1 in ["15.5", "10"] {
            for robj in ["20", "40", "55"] {
                let sets = [
                    format!("Rph={rph}"),
                    format!("r1={r1}"),
                    format!("Robj={robj}"),
                    "theta2_ml=0.78".to_string(),
                ];
                n += compare(&design(&sets));
            }
        }
    }
    assert!(n > 20, "only {n} equilibria compared");
}

#[test]
fn figures_4_to_6_agree() {
    // Fig. 4: no limit; Fig. 5: the default; Fig. 6: spring K = 70, θ20 = 0.40, no limit.
    let fig4 = design(&["theta2_ml=none".to_string()]);
    let fig5 = Design::default();
    let fig6 = design(&[
        "theta2_ml=none".to_string(),
        "K=70".to_string(),
        "theta2_0=0.4".to_string(),
    ]);
    assert_eq!(compare(&fig4), 1);
    assert_eq!(compare(&fig5), 2);
    assert_eq!(compare(&fig6), 2);
    // The paper's printed values (MODEL.md, reproduction targets).
    let g = GeneralDesign::from_paper(&fig6);
    let ys: Vec<f64> = distal_only(&g, &find_general_equilibria(&g))
        .iter()
        .map(|e| e.y)
        .collect();
    assert!(
        (ys[0] - 116.2).abs() < 0.1 && (ys[1] - 153.6).abs() < 0.1,
        "{ys:?}"
    );
}

#[test]
fn paper_finger_end_corner_escape_point() {
    // Issue 9: for Rph 140, Robj 20, θ2ML π/4 an independent physics engine finds an unstable
    // end-corner equilibrium at about 168.7 mm.
    let g = GeneralDesign::from_paper(&Design::default());
    let corner: Vec<_> = find_general_equilibria(&g)
        .into_iter()
        .filter(|e| {
            e.valid() && e.contacts.len() == 1 && e.contacts[0].candidate == Candidate::Corner(1)
        })
        .filter(|e| e.y > 100.0)
        .collect();
    assert_eq!(corner.len(), 1, "{corner:#?}");
    assert!((corner[0].y - 168.7).abs() < 0.1, "{}", corner[0].y);
    assert!(!corner[0].stable());
}

proptest! {
    // A fixed seed, so that CI is reproducible; `PAPER_AGREE_SEED=N` runs other designs.
    #![proptest_config(ProptestConfig {
        cases: 300,
        rng_seed: proptest::test_runner::RngSeed::Fixed(
            std::env::var("PAPER_AGREE_SEED").ok().and_then(|s| s.parse().ok()).unwrap_or(0x5EED_0011),
        ),
        failure_persistence: None,
        ..ProptestConfig::default()
    })]
    #[test]
    fn random_designs_agree(
        l0 in 20.0..60.0f64, l1 in 50.0..110.0f64, l2 in 50.0..110.0f64,
        r1 in 5.0..20.0f64, r2 in 2.0..10.0f64, d in 0.0..10.0f64,
        rph in prop_oneof![Just(f64::INFINITY), 60.0..300.0f64],
        limit in prop_oneof![Just(None), (0.2..1.3f64).prop_map(Some)],
        k in prop_oneof![Just(0.0), 0.0..120.0f64],
        t20 in -0.6..0.6f64, robj in 10.0..50.0f64,
    ) {
        prop_assume!(robj < rph);
        let sets = [
            format!("L0={l0}"), format!("L1={l1}"), format!("L2={l2}"), format!("r1={r1}"),
            format!("r2={r2}"), format!("d={d}"), format!("Rph={rph}"),
            format!("theta2_ml={}", limit.map_or("none".to_string(), |x: f64| x.to_string())),
            format!("K={k}"), format!("theta2_0={t20}"), format!("Robj={robj}"),
        ];
        compare(&design(&sets));
    }
}

/// A random run once flagged this design (its values as the failure printed them, rounded): a
/// free equilibrium 0.044 mm from the joint end of the distal arc (Ψ = 1.9e-4 rad), which both
/// solvers find, but at Y = 102.58990733121657 (closed form) and 102.5899073326401 (general):
/// 1.4e-9 mm apart, over the 1e-9 mm to which issue 9 asks them to agree. A known defect of the
/// general search's final precision near the end of an arc's domain, recorded here; run with
/// `--ignored` to see it.
#[test]
fn a_design_a_random_run_flagged_agrees() {
    compare(&design(&[
        "L0=48.887".into(),
        "L1=103.13".into(),
        "L2=50".into(),
        "r1=19.32".into(),
        "r2=2.11".into(),
        "d=1.59".into(),
        "Rph=228.9".into(),
        "theta2_ml=none".into(),
        "K=56.84".into(),
        "theta2_0=0.580".into(),
        "Robj=36.33".into(),
    ]));
}

/// The paper form's report (issue 9, item 5) loses nothing the general model finds: every
/// general equilibrium of the paper's finger is in the merged list (the closed form's, and
/// `beyond_closed_form` for the other active sets), on Fig. 5-6's designs.
#[test]
fn the_paper_forms_report_holds_every_general_equilibrium() {
    use stablegrasp::general::equilibria::beyond_closed_form;
    use stablegrasp::output::report::merged_json;
    for sets in [
        vec![],
        vec!["Robj=40".to_string(), "theta2_ml=0.78".to_string()],
        vec![
            "theta2_ml=none".to_string(),
            "K=70".to_string(),
            "theta2_0=0.4".to_string(),
        ],
    ] {
        let d = design(&sets);
        let merged = merged_json(&d, &find_equilibria(&d), &beyond_closed_form(&d));
        let g = GeneralDesign::from_paper(&d);
        let all = find_general_equilibria(&g);
        assert!(all.len() > 2, "{sets:?}");
        for e in &all {
            assert!(
                merged.iter().any(|j| (j.y - e.y).abs() < ytol(e.y)
                    && (j.theta1 - e.angles[0]).abs() < 1e-9
                    && (j.theta2 - e.angles[1]).abs() < 1e-9),
                "{sets:?}: {e:?} is missing"
            );
        }
    }
}

/// A regression: the free end-corner equilibrium of Rph 140, Robj 55, K 55, θ20 = -0.52, no
/// limit, at Y = 172.006 (θ = (1.7023, 0.3302)), which the paper finger's pull-out meets as a
/// corner crossing (its own closed form of the corner contact), was missing from the general
/// search before it found where each manifold exists from the margins' roots.
#[test]
fn the_free_corner_equilibrium_of_a_spring_finger_is_found() {
    use stablegrasp::analyses::pullout::{PathState, PulloutOptions, try_pullout};
    let d = design(&[
        "Robj=55".into(),
        "K=55".into(),
        "theta2_0=-0.52".into(),
        "theta2_ml=none".into(),
    ]);
    let run = try_pullout(
        &d,
        &PulloutOptions {
            from: 150.0,
            to: 190.0,
            step: 0.01,
            reverse: false,
        },
    )
    .unwrap();
    let near = |y: f64| {
        run.samples
            .iter()
            .min_by(|a, b| (a.y - y).abs().total_cmp(&(b.y - y).abs()))
            .unwrap()
            .state
    };
    let crossing = run
        .crossings
        .iter()
        .find(|c| near(c.y) == PathState::Corner)
        .expect("a corner crossing");
    let g = GeneralDesign::from_paper(&d);
    let corner: Vec<_> = find_general_equilibria(&g)
        .into_iter()
        .filter(|e| {
            e.valid() && e.contacts.len() == 1 && e.contacts[0].candidate == Candidate::Corner(1)
        })
        .collect();
    assert!(
        corner.iter().any(|e| (e.y - crossing.y).abs() < 0.01),
        "{crossing:?} vs {corner:?}"
    );
}
