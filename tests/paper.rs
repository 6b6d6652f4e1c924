//! The paper's printed numbers, reproduced from the model (MODEL.md, "Reproduction targets").

use stablegrasp::finger::equilibrium::Facing;
use stablegrasp::paper;
use stablegrasp::{Design, Equilibrium, State, Violation, find_equilibria};

fn design(sets: &[&str]) -> Design {
    Design::from_sources(None, sets).expect("valid design")
}

fn sets(rph: f64, r1: f64, robj: f64) -> Vec<String> {
    vec![
        format!("Rph={rph}"),
        format!("r1={r1}"),
        format!("Robj={robj}"),
        format!("theta2_ml={}", paper::THETA2_ML_EXPERIMENTS),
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

/// Why each "-" of Table III holds (MODEL.md), in the table's order: rows Rph 80, 90, 140, 200,
/// ∞ at r2/r1 = 0.30, then at 0.47; columns Robj 20, 40, 55. `None` where the paper prints a
/// calculated value.
const DASHES: [[Option<Dash>; 3]; 10] = {
    use Dash::*;
    [
        [None, None, None],
        [None, None, None],
        [None, None, Some(BeyondTip)],
        [None, Some(BeyondTip), Some(BeyondTip)],
        [Some(Straight), Some(Straight), Some(Straight)],
        [Some(LeavesLimit), Some(LeavesLimit), Some(LeavesLimit)],
        [Some(LeavesLimit), Some(LeavesLimit), Some(LeavesLimit)],
        [Some(LeavesLimit), None, Some(BeyondTip)],
        [None, Some(BeyondTip), Some(BeyondTip)],
        [Some(Straight), Some(Straight), Some(Straight)],
    ]
};

#[test]
fn table_iii_all_thirty_cells() {
    for (row, dashes) in paper::TABLE_III.iter().zip(DASHES) {
        let (rph, r1) = (row.rph, row.r1);
        for (cell, dash) in row.cells.iter().zip(dashes) {
            let robj = cell.robj;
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
            match (cell.calculated, dash) {
                (Some(y), None) => {
                    assert_eq!(grasps.len(), 1, "{at}");
                    assert_eq!(grasps[0].state, State::Limit, "{at}");
                    assert!(
                        (grasps[0].y - y).abs() <= 0.5,
                        "Y = {} vs {y}: {at}",
                        grasps[0].y
                    );
                }
                (None, Some(why)) => {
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
                (calculated, dash) => panic!(
                    "the paper's cell {calculated:?} and its reason {dash:?} disagree at Rph={rph} r1={r1} Robj={robj}"
                ),
            }
        }
    }
}

#[test]
fn fig4_curved_only_has_one_unstable_equilibrium() {
    let eqs = find_equilibria(&design(&["theta2_ml=none"]));
    assert_eq!(eqs.len(), 1, "{eqs:#?}");
    assert!(
        (eqs[0].y - paper::FIG4.unstable_y).abs() <= 0.3,
        "{}",
        eqs[0].y
    );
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
    assert!((eqs[0].y - paper::FIG5.unstable_y).abs() <= 0.3);
    assert!(!eqs[0].stable());
    assert_eq!(eqs[1].state, State::Limit);
    assert!((eqs[1].y - paper::FIG5.stable_y.unwrap()).abs() <= 0.3);
    assert!(eqs[1].stable() && eqs[1].valid());
    assert!(
        (eqs[1].theta1 - 1.24).abs() < 0.01,
        "θ1 = {}",
        eqs[1].theta1
    );
}

#[test]
fn fig6_spring_gives_unstable_then_stable() {
    let k = format!("K={}", paper::FIG6_K);
    let t = format!("theta2_0={}", paper::FIG6_THETA20);
    // The pinching equilibria; the finger also has one folded past the object, facing away,
    // with a tensile contact (tests/edge_cases.rs).
    let eqs: Vec<_> = find_equilibria(&design(&["theta2_ml=none", &k, &t]))
        .into_iter()
        .filter(|e| e.facing == Facing::Pinch)
        .collect();
    assert_eq!(eqs.len(), 2, "{eqs:#?}");
    assert!((eqs[0].y - paper::FIG6.unstable_y).abs() <= 0.3 && !eqs[0].stable());
    let stable = paper::FIG6.stable_y.unwrap();
    assert!((eqs[1].y - stable).abs() <= 0.3 && eqs[1].stable() && eqs[1].valid());
    assert!(eqs.iter().all(|e| e.state == State::Free));
}

#[test]
fn fig9_spring_of_the_experiments_gives_no_stable_grasp() {
    // K = 55, θ20 = -0.52 (MODEL.md: only the negative sign reproduces the paper's finding).
    let k = format!("K={}", paper::K_EXPERIMENTS);
    let t = format!("theta2_0={}", paper::THETA20_EXPERIMENTS);
    for rph in paper::FIG9_RPH {
        let s = format!("Rph={rph}");
        let f = design(&[&s, "theta2_ml=none", &k, &t]);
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

#[test]
fn the_default_design_is_table_i_and_the_figures_limit() {
    let f = Design::default();
    for (what, value, paper) in [
        ("L0", f.l0(), paper::L0),
        ("L1", f.l1(), paper::L1),
        ("L2", f.l2(), paper::L2),
        ("Fa", f.fa(), paper::FA),
        ("r2", f.r2(), paper::R2),
        ("Robj", f.robj(), paper::OBJECTS[0]),
        ("theta2_ml", f.limit().unwrap(), paper::THETA2_ML_FIGURES),
        ("r1", f.r1(), paper::R1_EXPERIMENTS[0]),
    ] {
        assert!((value - paper).abs() < 1e-12, "{what}: {value} vs {paper}");
    }
    // The ratio the paper prints for each r1 of Table II.
    for (r1, printed) in paper::R1_EXPERIMENTS.iter().zip([0.30, 0.47]) {
        assert!((paper::R2 / r1 - printed).abs() < 0.005, "{r1}");
    }
}

#[test]
fn the_gripper_sweep_uses_section_ii_a_ranges() {
    use stablegrasp::gripper::sweep::SweepParam;
    for (p, range) in [
        (SweepParam::L0, paper::SECTION_II_A_L0),
        (SweepParam::L1, paper::SECTION_II_A_L1),
        (SweepParam::Ratio, paper::SECTION_II_A_RATIO),
    ] {
        let (lo, hi) = p.paper_range();
        assert!(
            (lo - range.0).abs() < 1e-12 && (hi - range.1).abs() < 1e-12,
            "{p}"
        );
    }
}
