//! Table III: the stable equilibrium positions against the limit θ2ML = 0.78 rad for every
//! finger and object of the experiments, beside the paper's calculated and measured columns.

use std::fmt::Write as _;

use super::{Out, check, design, finding, num, opt, set};
use crate::error::Result;
use crate::finger::design::{Param, Value};
use crate::finger::equilibrium::{Equilibrium, State, find_equilibria};
use crate::paper::{TABLE_III, THETA2_ML_EXPERIMENTS, THETA2_ML_FIGURES};

/// The stable precision grasp against the limit, if any.
fn limit_grasp(eqs: &[Equilibrium]) -> Option<f64> {
    eqs.iter()
        .find(|e| e.is_stable_grasp() && e.state == State::Limit)
        .map(|e| e.y)
}

/// Why there is no stable precision grasp against the limit.
fn why_none(eqs: &[Equilibrium]) -> String {
    let limit: Vec<_> = eqs.iter().filter(|e| e.state == State::Limit).collect();
    if limit.is_empty() {
        return "no equilibrium against the limit".to_string();
    }
    let v: Vec<&str> = limit
        .iter()
        .flat_map(|e| e.violations.iter().map(|v| v.name()))
        .collect();
    v.join(", ")
}

/// Compute Table III into `table3.csv`, add one check per cell, and return its markdown.
pub(super) fn table_iii(out: &mut Out, checks: &mut Vec<super::Check>) -> Result<String> {
    let mut rows = Vec::new();
    let mut md = String::from(
        "| Rph | r2/r1 | Robj | paper measured | paper calculated | computed | difference | why none | computed at θ2ML = π/4 |\n|---|---|---|---|---|---|---|---|---|\n",
    );
    let show = |v: Option<f64>| v.map_or("-".to_string(), |v| format!("{v:.1}"));
    for row in TABLE_III {
        let (rph, r1) = (row.rph, row.r1);
        for cell in row.cells {
            let robj = cell.robj;
            let f = design(&[
                set("Rph", rph),
                set("r1", r1),
                set("Robj", robj),
                set("theta2_ml", THETA2_ML_EXPERIMENTS),
            ])?;
            let eqs = find_equilibria(&f);
            let grasp = limit_grasp(&eqs);
            let why = if grasp.is_some() {
                String::new()
            } else {
                why_none(&eqs)
            };
            let ratio = format!("{:.2}", f.r2() / r1);
            let diff = match (grasp, cell.calculated) {
                (Some(g), Some(c)) => format!("{:+.2}", g - c),
                _ => String::new(),
            };
            let quarter = f
                .with(Param::Theta2Ml, Value::Number(THETA2_ML_FIGURES))
                .map(|g| limit_grasp(&find_equilibria(&g)))?;
            let _ = writeln!(
                md,
                "| {rph} | {ratio} | {robj} | {} | {} | {} | {diff} | {why} | {} |",
                show(cell.measured),
                show(cell.calculated),
                show(grasp),
                show(quarter)
            );
            rows.push(vec![
                rph.to_string(),
                ratio.clone(),
                num(robj),
                opt(cell.measured),
                opt(cell.calculated),
                opt(grasp),
                why.clone(),
            ]);
            let what = format!("Table III, Rph {rph}, r2/r1 {ratio}, Robj {robj}");
            checks.push(match cell.calculated {
                Some(c) => check(&what, c, grasp, 0.5),
                None => finding(&what, "-", show(grasp), grasp.is_none()),
            });
        }
    }
    out.csv(
        "table3.csv",
        &[
            "Rph",
            "r2_r1",
            "Robj",
            "measured",
            "paper_calculated",
            "computed",
            "why_none",
        ],
        &rows,
    )?;
    Ok(md)
}
