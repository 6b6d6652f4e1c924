//! Every "no grasp" carries its reason: Table III's "-" cells give the reasons MODEL.md (from the
//! paper's Section III) states for them, and the verdict's grasp is the equilibria's.

use stablegrasp::finger::equilibrium::{Reason, Verdict};
use stablegrasp::{Design, Violation, find_equilibria};

fn verdict(sets: &[&str]) -> Verdict {
    let mut all = vec!["theta2_ml=0.78"];
    all.extend_from_slice(sets);
    let f = Design::from_sources(None, &all).unwrap();
    Verdict::of(&f, &find_equilibria(&f))
}

#[test]
fn table_iii_dashes_carry_the_papers_reasons() {
    let beyond = Some(Reason::Violation(Violation::BeyondTip));
    let leaves = Some(Reason::Violation(Violation::LeavesLimit));
    // r2/r1 = 0.30 (r1 = 15.5): the contact passes the tip.
    for (rph, robj) in [("140", "55"), ("200", "40"), ("200", "55")] {
        let v = verdict(&[&format!("Rph={rph}"), &format!("Robj={robj}")]);
        assert_eq!(v.reason, beyond, "Rph {rph}, Robj {robj}: {v:?}");
        assert!(!v.stable_grasp && v.y.is_none());
    }
    // r2/r1 = 0.47 (r1 = 10): the phalanx would flex off the limit (Eq. 13).
    for (rph, robj) in [("80", "20"), ("80", "40"), ("90", "55"), ("140", "20")] {
        let v = verdict(&["r1=10", &format!("Rph={rph}"), &format!("Robj={robj}")]);
        assert_eq!(v.reason, leaves, "Rph {rph}, Robj {robj}: {v:?}");
    }
    // A straight phalanx has no isolated equilibrium against the limit.
    for robj in ["20", "40", "55"] {
        let v = verdict(&["Rph=inf", &format!("Robj={robj}")]);
        assert_eq!(
            v.reason,
            Some(Reason::NoLimitEquilibrium),
            "Robj {robj}: {v:?}"
        );
    }
}

#[test]
fn a_grasp_has_no_reason_and_the_equilibria_position() {
    // Table III: Rph 140, r2/r1 0.30, Robj 40 settles at 160.2 mm (calculated).
    let v = verdict(&["Robj=40"]);
    assert!(v.stable_grasp && v.reason.is_none());
    assert!((v.y.unwrap() - 160.2).abs() < 0.5, "{v:?}");
}

#[test]
fn fig4_without_limit_is_unstable_and_a_far_object_has_no_contact() {
    let f = Design::from_sources(None, &["theta2_ml=none"]).unwrap();
    assert_eq!(
        Verdict::of(&f, &find_equilibria(&f)).reason,
        Some(Reason::Unstable)
    );
    // A palm so wide (L0 = 400 mm > L1 + 2 (Rph + d)) that the finger cannot reach the line
    // of symmetry.
    let f = Design::from_sources(None, &["L0=400", "Robj=5"]).unwrap();
    assert!(find_equilibria(&f).is_empty());
    assert_eq!(
        Verdict::of(&f, &find_equilibria(&f)).reason,
        Some(Reason::NoContact)
    );
}
