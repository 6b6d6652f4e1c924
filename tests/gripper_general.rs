//! The gripper of two general fingers (issue 9, item 3) against independent sources.

use stablegrasp::finger::design::Design;
use stablegrasp::general::GeneralDesign;
use stablegrasp::general::find_general_equilibria;
use stablegrasp::gripper::general::{GeneralGripper, find_general_gripper_equilibria};
use stablegrasp::gripper::{Gripper, find_gripper_equilibria};

fn gripper(both: &[&str], left: &[&str], right: &[&str]) -> Gripper {
    Gripper::from_sources(None, both, left, right).expect("valid gripper")
}

#[test]
fn explore() {
    for g in [gripper(&[], &[], &[]), gripper(&[], &[], &["Rph=90"]), gripper(&[], &["r1=12"], &[])] {
        let t = std::time::Instant::now();
        let gg = GeneralGripper::from_paper(&g);
        let eqs = find_general_gripper_equilibria(&gg);
        println!("time {:?} n {}", t.elapsed(), eqs.len());
        for e in &eqs {
            if e.valid() { println!("gen x {:.9} y {:.9} L {:?} {:?} R {:?} {:?} stable {} valid {} {:?}", e.x, e.y, e.fingers[0].angles, e.fingers[0].contacts, e.fingers[1].angles, e.fingers[1].contacts, e.stable(), e.valid(), e.violations); }
        }
        for e in find_gripper_equilibria(&g) {
            println!("paper x {:.9} y {:.9} L {} {} R {} {} stable {} valid {}", e.x, e.y, e.left.theta1, e.left.theta2, e.right.theta1, e.right.theta2, e.stable(), e.valid());
        }
        let _ = Design::default();
        let f = GeneralDesign::from_paper(g.left());
        for e in find_general_equilibria(&f) {
            println!("sym y {:.9} {:?} stable {} valid {}", e.y, e.angles, e.stable(), e.valid());
        }
    }
}
