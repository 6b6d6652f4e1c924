//! The checker can fail: the comparison of `tests/oracle/check.rs` flags a solver that drops,
//! moves, invents or misjudges an equilibrium. Each case doctors the solver's answer for the
//! paper's Fig. 5 finger (a saddle at 112.6 mm, the grasp against the limit at 140.2 mm).

mod oracle;

use stablegrasp::finger::equilibrium::Violation;
use stablegrasp::finger::stability::Stability;
use stablegrasp::{Design, Equilibrium, State, find_equilibria};

use oracle::check::compare;

fn fig5() -> (Design, Vec<Equilibrium>) {
    let f = Design::default();
    let eqs = find_equilibria(&f);
    assert_eq!(eqs.len(), 2);
    (f, eqs)
}

#[test]
fn the_true_answer_passes() {
    let (f, eqs) = fig5();
    let o = compare(&f, &eqs);
    assert!(o.clean() && o.known.is_empty() && o.compared == 2, "{o:#?}");
}

#[test]
fn a_dropped_equilibrium_is_missed() {
    let (f, mut eqs) = fig5();
    eqs.retain(|e| e.state != State::Limit);
    let o = compare(&f, &eqs);
    assert_eq!(o.missed.len(), 1, "{o:#?}");
}

#[test]
fn a_moved_equilibrium_is_unverified_missed_and_spurious() {
    let (f, mut eqs) = fig5();
    eqs[0].y += 1e-3;
    let o = compare(&f, &eqs);
    assert_eq!(
        (o.unverified.len(), o.missed.len(), o.spurious.len()),
        (1, 1, 1),
        "{o:#?}"
    );
}

#[test]
fn an_invented_equilibrium_is_spurious() {
    let (f, mut eqs) = fig5();
    let mut fake = eqs[1].clone();
    fake.y += 5.0;
    fake.theta1 -= 0.05;
    eqs.push(fake);
    let o = compare(&f, &eqs);
    assert_eq!((o.unverified.len(), o.spurious.len()), (1, 1), "{o:#?}");
}

#[test]
fn a_wrong_verdict_is_unverified() {
    // Stability.
    let (f, mut eqs) = fig5();
    eqs[0].hessian.stability = Stability::Stable;
    assert_eq!(compare(&f, &eqs).unverified.len(), 1);
    // A violation.
    let (f, mut eqs) = fig5();
    eqs[1].violations.push(Violation::BeyondTip);
    assert_eq!(compare(&f, &eqs).unverified.len(), 1);
    // The contact force.
    let (f, mut eqs) = fig5();
    eqs[1].contact_force *= 1.001;
    assert_eq!(compare(&f, &eqs).unverified.len(), 1);
    // The Hessian.
    let (f, mut eqs) = fig5();
    eqs[1].hessian.matrix[(0, 0)] *= 1.001;
    assert_eq!(compare(&f, &eqs).unverified.len(), 1);
    // A NaN Hessian called stable is issue 14's (a), tallied as known.
    let (f, mut eqs) = fig5();
    eqs[1].hessian.matrix[(0, 0)] = f64::NAN;
    let o = compare(&f, &eqs);
    assert!(!o.known.is_empty(), "{o:#?}");
}
