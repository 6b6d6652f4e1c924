//! `report.md`: the comparisons with the paper, Table III in full, the files written and what
//! the paper shows that the report does not.

use std::fmt::Write as _;
use std::path::PathBuf;

use super::Check;

/// The comparisons as a markdown table.
fn comparisons(s: &mut String, checks: &[Check]) {
    let agree = checks.iter().filter(|c| c.agrees).count();
    let _ = writeln!(s, "**{agree} of {} comparisons agree.**\n", checks.len());
    let _ = writeln!(s, "## Published numbers beside computed ones\n");
    let _ = writeln!(
        s,
        "| what | paper | computed | difference | agrees |\n|---|---|---|---|---|"
    );
    for c in checks {
        let d = c.difference.map_or(String::new(), |d| format!("{d:+.2}"));
        let _ = writeln!(
            s,
            "| {} | {} | {} | {d} | {} |",
            c.what,
            c.paper,
            c.computed,
            if c.agrees { "yes" } else { "**no**" }
        );
    }
}

/// The whole report: `table` is Table III's markdown, `files` every file written before it.
pub(super) fn report_md(table: &str, checks: &[Check], beyond: &str, files: &[PathBuf]) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "# Reproduction of Kragten et al., *Stable Precision Grasps by Underactuated Fingers*\n"
    );
    let _ = writeln!(
        s,
        "Computed by `stablegrasp reproduce` from the model of MODEL.md (d = 8.5 mm, r1 = 15.5 mm for r2/r1 = 0.30 and 10.0 mm for 0.47). Every number below comes from the model; the paper's are copied from its text, Table III and figure captions.\n"
    );
    comparisons(&mut s, checks);
    let _ = writeln!(
        s,
        "\n## Table III\n\nStable equilibrium positions (mm) against the limit θ2ML = 0.78 rad, the value of the experiments (MODEL.md). The last column repeats the computation at θ2ML = π/4, the value of Figs. 4-6 and 10-12: it matches every calculated value of the paper to 0.05 mm, where 0.78 rad leaves 0.2-0.4 mm, which suggests that the paper's calculated column used π/4.\n\n{table}"
    );
    let _ = writeln!(s, "{beyond}");
    let _ = writeln!(s, "## Files\n");
    for f in files {
        let _ = writeln!(s, "- [{0}]({0})", f.display());
    }
    let _ = writeln!(s, "\n## What the paper shows that this report does not\n");
    let _ = writeln!(
        s,
        "- The measured force curves of Figs. 7-9 and the measured positions and error bars of Fig. 10: only the model's curves are drawn (the measured column of Table III is copied from the paper)."
    );
    let _ = writeln!(
        s,
        "- In the paper-form curves of Figs. 7-9, the left-most parts, where the proximal phalanx also touches the object: the paper's model describes the distal phalanx only. The section \"Beyond the paper\" draws them with the general model (fig5_contacts_pullout.svg), the end corner's part too."
    );
    let _ = writeln!(s, "- The photograph of the set-up (Fig. 3).");
    s
}
