//! The two-finger gripper: Section II.A's reference gripper (every feasible design has one or
//! two negative eigenvalues) and Section IV.B's curved fingers (their limit grasps are stable
//! in x).

use super::design_space::yes_no;
use super::{Check, Out, design, finding, num, opt, set};
use crate::error::{Error, Result};
use crate::finger::equilibrium::State;
use crate::gripper::Gripper;
use crate::gripper::equilibrium::find_gripper_equilibria;
use crate::gripper::map::{MapSpec, class_map_svg};
use crate::gripper::sweep::{SweepParam, SweepSpec, run_sweep, write_csv};
use crate::paper;

/// Section II.A: the reference gripper's sweep at 8 × 9 × 7 designs over the paper's ranges.
fn section_ii_a(out: &mut Out, checks: &mut Vec<Check>) -> Result<()> {
    let result = run_sweep(&SweepSpec::paper(8, 9, 7));
    let c = result.counts;
    let mut csv = Vec::new();
    write_csv(&result, &mut csv).map_err(|source| Error::WriteFile {
        path: out.path("section2a.csv"),
        source,
    })?;
    out.write("section2a.csv", &String::from_utf8_lossy(&csv))?;
    let spec = MapSpec::try_new(SweepParam::L0, SweepParam::L1, None)?;
    out.write("section2a.svg", &class_map_svg(&result, &spec)?)?;
    let counts = format!(
        "{} feasible: {} with 0, {} with 1, {} with 2, {} with 3, {} with 4 negative eigenvalues ({} infeasible)",
        c.feasible(),
        c.negative[0],
        c.negative[1],
        c.negative[2],
        c.negative[3],
        c.negative[4],
        c.infeasible
    );
    checks.push(finding(
        "Section II.A: every feasible reference gripper (8 × 9 × 7 designs) has one or two negative eigenvalues",
        "yes",
        counts,
        c.paper_claim_holds(),
    ));
    Ok(())
}

/// Section IV.B: the symmetric grasps against the limit for the curved fingers and the
/// reference objects, and whether each is stable in x and y.
fn section_iv_b(out: &mut Out, checks: &mut Vec<Check>) -> Result<()> {
    let mut rows = Vec::new();
    let mut all_stable = true;
    for rph in paper::SECTION_IV_B_RPH {
        for robj in paper::OBJECTS {
            let f = design(&[set("Rph", rph), set("Robj", robj)])?;
            let eqs = find_gripper_equilibria(&Gripper::symmetric(f));
            let grasp = eqs.iter().find(|e| {
                e.x.abs() < 1e-6 && e.left.state == State::Limit && e.right.state == State::Limit
            });
            let stable = grasp.is_some_and(|e| e.stable());
            all_stable &= grasp.is_none() || stable;
            rows.push(vec![
                num(rph),
                num(robj),
                opt(grasp.map(|e| e.y)),
                grasp.map_or("-".into(), |e| yes_no(e.stable())),
                grasp.map_or("-".into(), |e| yes_no(e.valid())),
            ]);
        }
    }
    out.csv(
        "section4b.csv",
        &["Rph", "Robj", "limit_grasp_y", "stable_in_x_and_y", "valid"],
        &rows,
    )?;
    checks.push(finding(
        "Section IV.B: the limit grasps of two curved fingers (Rph 80-200, Robj 20-55) are stable in x",
        "always",
        if all_stable { "always".into() } else { "not always".into() },
        all_stable,
    ));
    Ok(())
}

/// Sections II.A and IV.B.
pub(super) fn sections(out: &mut Out, checks: &mut Vec<Check>) -> Result<()> {
    section_ii_a(out, checks)?;
    section_iv_b(out, checks)
}
