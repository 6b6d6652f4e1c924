//! The paper's negative claims with a real oracle. "No stable grasp" passes for a solver that
//! finds nothing; here the independent oracle of `tests/oracle/` finds the equilibria itself,
//! the solver must report the same ones (substitution, nothing missed or spurious), and the
//! oracle confirms that none of them is a valid stable precision grasp.

mod oracle;

use stablegrasp::{Design, find_equilibria};

use oracle::check::{Known, compare};
use oracle::{OEq, Params};

/// The design, checked: the oracle finds `at_least` equilibria on the paper's family, the
/// solver agrees with it, and neither has a stable valid grasp.
fn no_stable_grasp(sets: &[&str], at_least: usize) -> Vec<OEq> {
    let f = Design::from_sources(None, sets).unwrap();
    let p = Params::of(&f);
    let oracle: Vec<OEq> = p
        .equilibria()
        .into_iter()
        .filter(|o| o.family == 1)
        .collect();
    assert!(oracle.len() >= at_least, "{sets:?}: {oracle:?}");
    // A second opinion, the dense 2-D scan: no stable valid free equilibrium either.
    let top = p.l1 + p.rph.map_or(3.0 * p.l2, |r| 2.0 * r + p.d);
    let scanned = p.scan_free_2d(240, 240, top);
    assert!(
        scanned
            .iter()
            .all(|o| !(o.stable == Some(true) && o.violations.is_empty())),
        "{sets:?}: {scanned:?}"
    );
    assert!(
        oracle
            .iter()
            .all(|o| !(o.stable == Some(true) && o.violations.is_empty())),
        "{sets:?}: {oracle:?}"
    );
    let eqs = find_equilibria(&f);
    let o = compare(&f, &eqs);
    // Issue 14's (c) (the far family) is tallied apart; it holds no stable grasp either.
    assert!(
        o.clean() && o.known.iter().all(|(k, _)| *k == Known::FarCentre),
        "{sets:?}: {o:#?}"
    );
    assert!(
        eqs.iter().all(|e| !e.is_stable_grasp()),
        "{sets:?}: {eqs:#?}"
    );
    oracle
}

/// Fig. 9: the spring of the experiments (K = 55, θ20 = -0.52) gives no stable precision
/// grasp for any phalanx the paper tried: the curved ones have no equilibrium at all (the
/// oracle's 1-D search and its 2-D scan agree), the straight one a saddle.
#[test]
fn fig9_spring_has_no_stable_grasp() {
    let mut found = 0;
    for rph in ["80", "90", "140", "200", "inf"] {
        let s = format!("Rph={rph}");
        found += no_stable_grasp(&[&s, "theta2_ml=none", "K=55", "theta2_0=-0.52"], 0).len();
    }
    assert_eq!(found, 1);
}

/// Fig. 4: without the limit the only equilibrium is the saddle at 112.6 mm.
#[test]
fn fig4_has_only_the_saddle() {
    let eqs = no_stable_grasp(&["theta2_ml=none"], 1);
    assert_eq!(eqs.len(), 1);
    assert!((eqs[0].y - 112.6).abs() < 0.05 && eqs[0].stable == Some(false));
}

/// Table III's dashes: the equilibria are there, each fails Eq. 12 or 13 or is unstable.
#[test]
fn table_iii_dashes_have_equilibria_but_no_grasp() {
    for (rph, r1, robj) in [
        ("140", "15.5", "55"),
        ("200", "15.5", "40"),
        ("200", "15.5", "55"),
        ("inf", "15.5", "20"),
        ("80", "10.0", "20"),
        ("90", "10.0", "40"),
        ("140", "10.0", "20"),
        ("inf", "10.0", "55"),
    ] {
        let (a, b, c) = (
            format!("Rph={rph}"),
            format!("r1={r1}"),
            format!("Robj={robj}"),
        );
        no_stable_grasp(&[&a, &b, &c, "theta2_ml=0.78"], 1);
    }
}

/// Section II.A's single finger (straight phalanx, no thickness, no spring): an equilibrium
/// exists (Eq. 5) and is a saddle, det H = -(∂²V/∂θ1∂Y)² < 0.
#[test]
fn section_ii_a_straight_finger_has_a_saddle() {
    for (l0, l1) in [("10", "40"), ("30", "70"), ("50", "100"), ("80", "120")] {
        let (a, b) = (format!("L0={l0}"), format!("L1={l1}"));
        let l2 = format!("L2={}", 160.0 - l1.parse::<f64>().unwrap());
        let eqs = no_stable_grasp(
            &[&a, &b, &l2, "Rph=inf", "d=0", "theta2_ml=none", "r1=12"],
            1,
        );
        assert!(eqs.iter().all(|e| e.stable == Some(false)), "{eqs:?}");
    }
}

/// `no_contact_is_not_an_error` (tests/cli.rs) expects no equilibrium for L0 = 300: the
/// oracle's own search agrees that there is none to find.
#[test]
fn a_wide_palm_has_no_equilibrium_to_find() {
    let f = Design::from_sources(None, &["L0=300"]).unwrap();
    let p = Params::of(&f);
    assert!(p.equilibria().is_empty());
    assert!(
        p.scan_free_2d(200, 200, p.l1 + 2.0 * p.rph.unwrap() + p.d)
            .is_empty()
    );
    assert!(find_equilibria(&f).is_empty());
}
