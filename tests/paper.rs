//! The paper's printed numbers, reproduced from the model (MODEL.md, "Reproduction targets").

use stablegrasp::{Design, Equilibrium, State, Violation, find_equilibria};

fn design(sets: &[&str]) -> Design {
    Design::from_sources(None, sets).expect("valid design")
}

fn sets(rph: &str, r1: f64, robj: f64) -> Vec<String> {
    vec![
        format!("Rph={rph}"),
        format!("r1={r1}"),
        format!("Robj={robj}"),
        "theta2_ml=0.78".to_string(),
    ]
}

fn stable_grasps(eqs: &[Equilibrium]) -> Vec<&Equilibrium> {
    eqs.iter().filter(|e| e.is_stable_grasp()).collect()
}

/// Why a "-" cell of Table III has no stable precision grasp (MODEL.md).
#[derive(Debug, Clone, Copy)]
enum Dash {
    /// The stable limit equilibrium puts the contact beyond the tip (Eq. 12).
    BeyondTip,
    /// The limit equilibrium fails Eq. 13: the phalanx would flex off the limit.
    LeavesLimit,
    /// A straight phalanx: no isolated equilibrium against the limit.
    Straight,
}

#[derive(Debug, Clone, Copy)]
enum Cell {
    Value(f64),
    Dash(Dash),
}

/// Table III, calculated values (the numbers in brackets), r1 = 15.5 mm for r2/r1 = 0.30 and
/// r1 = 10.0 mm for 0.47.
const TABLE_III: [(&str, f64, [Cell; 3]); 10] = {
    use Cell::{Dash as D, Value as V};
    use Dash::*;
    [
        ("80", 15.5, [V(119.4), V(133.6), V(141.5)]),
        ("90", 15.5, [V(123.1), V(138.4), V(147.0)]),
        ("140", 15.5, [V(140.2), V(160.2), D(BeyondTip)]),
        ("200", 15.5, [V(158.3), D(BeyondTip), D(BeyondTip)]),
        ("inf", 15.5, [D(Straight), D(Straight), D(Straight)]),
        ("80", 10.0, [D(LeavesLimit), D(LeavesLimit), D(LeavesLimit)]),
        ("90", 10.0, [D(LeavesLimit), D(LeavesLimit), D(LeavesLimit)]),
        ("140", 10.0, [D(LeavesLimit), V(160.2), D(BeyondTip)]),
        ("200", 10.0, [V(158.3), D(BeyondTip), D(BeyondTip)]),
        ("inf", 10.0, [D(Straight), D(Straight), D(Straight)]),
    ]
};

#[test]
fn table_iii_all_thirty_cells() {
    for (rph, r1, cells) in TABLE_III {
        for (robj, cell) in [20.0, 40.0, 55.0].into_iter().zip(cells) {
            let f = design(
                &sets(rph, r1, robj)
                    .iter()
                    .map(String::as_str)
                    .collect::<Vec<_>>(),
            );
            let eqs = find_equilibria(&f);
            let grasps = stable_grasps(&eqs);
            let limit: Vec<_> = eqs.iter().filter(|e| e.state == State::Limit).collect();
            let at = format!("Rph={rph} r1={r1} Robj={robj}: {eqs:#?}");
            match cell {
                Cell::Value(y) => {
                    assert_eq!(grasps.len(), 1, "{at}");
                    assert_eq!(grasps[0].state, State::Limit, "{at}");
                    assert!(
                        (grasps[0].y - y).abs() <= 0.5,
                        "Y = {} vs {y}: {at}",
                        grasps[0].y
                    );
                }
                Cell::Dash(why) => {
                    assert!(grasps.is_empty(), "{at}");
                    match why {
                        Dash::Straight => assert!(limit.is_empty(), "{at}"),
                        Dash::BeyondTip | Dash::LeavesLimit => {
                            let v = if matches!(why, Dash::BeyondTip) {
                                Violation::BeyondTip
                            } else {
                                Violation::LeavesLimit
                            };
                            // The equilibrium against the limit that would be the grasp is
                            // stable but fails for exactly the stated reason.
                            let failing: Vec<_> = limit
                                .iter()
                                .filter(|e| e.stable() && e.violations.contains(&v))
                                .collect();
                            assert_eq!(failing.len(), 1, "{at}");
                        }
                    }
                }
            }
        }
    }
}

#[test]
fn fig4_curved_only_has_one_unstable_equilibrium() {
    let eqs = find_equilibria(&design(&["theta2_ml=none"]));
    assert_eq!(eqs.len(), 1, "{eqs:#?}");
    assert!((eqs[0].y - 112.6).abs() <= 0.3, "{}", eqs[0].y);
    assert!(!eqs[0].stable());
    // A saddle: one negative and one positive eigenvalue.
    let ev = &eqs[0].hessian.eigenvalues;
    assert!(ev[0] < 0.0 && ev[1] > 0.0, "{ev:?}");
}

#[test]
fn fig5_limit_adds_a_stable_grasp() {
    let eqs = find_equilibria(&Design::default());
    assert_eq!(eqs.len(), 2, "{eqs:#?}");
    assert_eq!(eqs[0].state, State::Free);
    assert!((eqs[0].y - 112.6).abs() <= 0.3);
    assert!(!eqs[0].stable());
    assert_eq!(eqs[1].state, State::Limit);
    assert!((eqs[1].y - 140.2).abs() <= 0.3);
    assert!(eqs[1].stable() && eqs[1].valid());
    assert!(
        (eqs[1].theta1 - 1.24).abs() < 0.01,
        "θ1 = {}",
        eqs[1].theta1
    );
}

#[test]
fn fig6_spring_gives_unstable_then_stable() {
    // The pinching equilibria (compressive contact); the finger also has one folded past the
    // object, facing away, with a tensile contact (tests/edge_cases.rs).
    let eqs: Vec<_> = find_equilibria(&design(&["theta2_ml=none", "K=70", "theta2_0=0.40"]))
        .into_iter()
        .filter(|e| e.contact_force > 0.0)
        .collect();
    assert_eq!(eqs.len(), 2, "{eqs:#?}");
    assert!((eqs[0].y - 116.2).abs() <= 0.3 && !eqs[0].stable());
    assert!((eqs[1].y - 153.6).abs() <= 0.3 && eqs[1].stable() && eqs[1].valid());
    assert!(eqs.iter().all(|e| e.state == State::Free));
}

#[test]
fn fig9_spring_of_the_experiments_gives_no_stable_grasp() {
    // K = 55, θ20 = -0.52 (MODEL.md: only the negative sign reproduces the paper's finding).
    for rph in ["80", "90", "140", "200", "inf"] {
        let s = format!("Rph={rph}");
        let f = design(&[&s, "theta2_ml=none", "K=55", "theta2_0=-0.52"]);
        let eqs = find_equilibria(&f);
        assert!(stable_grasps(&eqs).is_empty(), "Rph={rph}: {eqs:#?}");
    }
}

#[test]
fn eq5_straight_phalanx_in_closed_form() {
    // Reference gripper of Section II.A: no thickness, K = 0: p2 = (r2/r1) L1 sin θ1 / (1 - r2/r1)
    // with L0 + L1 cos θ1 = Robj.
    let f = design(&[
        "Rph=inf",
        "d=0",
        "theta2_ml=none",
        "L0=30",
        "L1=70",
        "r1=12",
    ]);
    let eqs = find_equilibria(&f);
    assert_eq!(eqs.len(), 1);
    let theta1 = ((30.0_f64 - 20.0) / 70.0).acos(); // L0 - Robj = L1 cos θ1 in this frame
    let ratio = 4.7 / 12.0;
    let p2 = ratio * 70.0 * theta1.sin() / (1.0 - ratio);
    assert!((eqs[0].theta1 - theta1).abs() < 1e-12);
    assert!((eqs[0].contact.along - p2).abs() < 1e-9);
    assert!((eqs[0].y - (70.0 * theta1.sin() + p2)).abs() < 1e-9);
}
