//! The paper's finger through the general model equals the paper's solver.
use stablegrasp::general::{GeneralDesign, find_general_equilibria};
use stablegrasp::{Design, find_equilibria};

#[test]
fn debug_print() {
    let d = Design::default();
    for e in find_equilibria(&d) {
        println!(
            "paper {:?} y={} t1={} t2={} stable={} valid={:?}",
            e.state,
            e.y,
            e.theta1,
            e.theta2,
            e.stable(),
            e.violations
        );
    }
    let g = GeneralDesign::from_paper(&d);
    for e in find_general_equilibria(&g) {
        println!(
            "gen y={} th={:?} c={:?} l={:?} st={:?} v={:?}",
            e.y, e.angles, e.contacts, e.limits, e.hessian.stability, e.violations
        );
    }
}

#[test]
fn debug_free() {
    use stablegrasp::general::equilibria::{ActiveSet, equilibria_of};
    use stablegrasp::general::model::{Candidate, energy};
    let g = GeneralDesign::from_paper(&Design::default());
    let set = ActiveSet {
        contacts: vec![Candidate::Profile(1)],
        limits: vec![],
    };
    println!("{:?}", equilibria_of(&g, &set));
    // W(θ1) by hand
    for k in 0..20 {
        let t1 = 1.3 + 0.01 * k as f64;
        let j2x = -40.0 + 80.0 * t1.cos();
        let s = (140.0 - 20.0 - j2x) / 148.5;
        let phi = std::f64::consts::PI - s.asin();
        let v: f64 = energy(&g, &[t1, phi - t1]).unwrap();
        println!("{t1} {v}");
    }
}
