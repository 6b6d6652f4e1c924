//! The design-space figures: the stable position against Rph (Fig. 10) and the bounds of θ2ML
//! against Rph (Fig. 11) and of θ20 against K (Fig. 12) for the three reference objects.

use super::{Check, Grids, Out, design, finding, num, opt, set, variants};
use crate::analyses::limits::{EndReason, LimitsOptions, Row, default_scan, try_limits};
use crate::analyses::sweep::sweep;
use crate::error::Result;
use crate::finger::design::{Design, Param};
use crate::numerics::range::GridRange;
use crate::output::figures::{axis_label, figure_title, limits_chart, sweep_chart};
use crate::output::plot::line_chart_svg;
use crate::paper;

/// The abscissa of Figs. 10 and 11: Rph over Table I's interval.
fn rph_range(grids: Grids) -> GridRange {
    GridRange {
        from: paper::RPH_INTERVAL.0,
        to: paper::RPH_INTERVAL.1,
        points: grids.over,
    }
}

/// Fig. 10: the stable position against Rph for both pulley ratios and the three objects.
pub(super) fn fig10(out: &mut Out, grids: Grids) -> Result<()> {
    let r1s: Vec<String> = paper::R1_EXPERIMENTS.iter().map(|r| num(*r)).collect();
    let vary = format!("r1={}", r1s.join(","));
    let v10 = variants(
        &[set("theta2_ml", paper::THETA2_ML_EXPERIMENTS)],
        &[],
        Some(&vary),
    )?;
    let rows = sweep(&v10, Param::Rph, &rph_range(grids), &paper::OBJECTS);
    let designs: Vec<&Design> = v10.iter().map(|v| &v.design).collect();
    out.write(
        "fig10.svg",
        &line_chart_svg(&sweep_chart(
            &figure_title(
                "Stable equilibrium position against Rph",
                &designs,
                &[Param::Rph, Param::Robj],
            ),
            &axis_label(Param::Rph),
            &rows,
        ))?,
    )?;
    let csv: Vec<Vec<String>> = rows
        .iter()
        .map(|r| vec![r.series.clone(), num(r.robj), num(r.over), opt(r.grasp_y())])
        .collect();
    out.csv("fig10.csv", &["series", "Robj", "Rph", "grasp_y"], &csv)
}

fn limit_rows(param: Param, over: Param, range: GridRange, base: &Design) -> Result<Vec<Row>> {
    let opts = LimitsOptions {
        param,
        scan: default_scan(param, base),
        over,
        over_range: range,
        objects: paper::OBJECTS.to_vec(),
        tolerance: 1e-6,
    };
    try_limits(base, &opts, &|| {})
}

/// Write one limits figure and its CSV.
fn limits_figure(
    out: &mut Out,
    name: &str,
    what: &str,
    base: &Design,
    rows: &[Row],
    (param, over): (Param, Param),
) -> Result<()> {
    let title = figure_title(what, &[base], &[param, over, Param::Robj]);
    out.write(
        &format!("{name}.svg"),
        &line_chart_svg(&limits_chart(
            &title,
            &axis_label(param),
            &axis_label(over),
            rows,
        ))?,
    )?;
    let csv: Vec<Vec<String>> = rows
        .iter()
        .flat_map(|r| {
            r.intervals.iter().map(move |i| {
                vec![
                    num(r.robj),
                    num(r.over),
                    num(i.lower),
                    i.lower_reason.name().to_string(),
                    num(i.upper),
                    i.upper_reason.name().to_string(),
                ]
            })
        })
        .collect();
    out.csv(
        &format!("{name}.csv"),
        &[
            "Robj",
            over.symbol(),
            "lower",
            "lower_reason",
            "upper",
            "upper_reason",
        ],
        &csv,
    )
}

/// Figs. 11 and 12: the bounds and the reasons at their ends beside Section III's findings.
pub(super) fn limits(out: &mut Out, checks: &mut Vec<Check>, grids: Grids) -> Result<()> {
    use Param::{K, Rph, Theta2Ml, Theta20};
    let base = design::<&str>(&[])?;
    let rows11 = limit_rows(Theta2Ml, Rph, rph_range(grids), &base)?;
    let spring = design(&["theta2_ml=none".to_string(), set("Rph", 140.0)])?;
    let k_range = GridRange {
        from: 20.0,
        to: paper::K_INTERVAL.1,
        points: grids.over,
    };
    let rows12 = limit_rows(Theta20, K, k_range, &spring)?;
    limits_figure(
        out,
        "fig11",
        "Bounds of θ2ML for a stable precision grasp",
        &base,
        &rows11,
        (Theta2Ml, Rph),
    )?;
    limits_figure(
        out,
        "fig12",
        "Bounds of θ20 for a stable precision grasp",
        &spring,
        &rows12,
        (Theta20, K),
    )?;
    let reasons11 = rows11.iter().flat_map(|r| &r.intervals).all(|i| {
        i.lower_reason == EndReason::LeavesLimit
            && matches!(i.upper_reason, EndReason::BeyondTip | EndReason::RangeEnd)
    });
    checks.push(finding(
        "Fig. 11: upper limits at the tip, lower limits where Eq. 13 is an equality",
        "yes",
        yes_no(reasons11),
        reasons11,
    ));
    let reasons12 = rows12.iter().flat_map(|r| &r.intervals).all(|i| {
        i.lower_reason == EndReason::NeutralStability && i.upper_reason == EndReason::BeyondTip
    });
    checks.push(finding(
        "Fig. 12: upper limits at the tip, lower limits neutrally stable",
        "yes",
        yes_no(reasons12),
        reasons12,
    ));
    let smallest = paper::OBJECTS[0];
    let min_k = rows12
        .iter()
        .filter(|r| (r.robj - smallest).abs() < 1e-9 && !r.intervals.is_empty())
        .map(|r| r.over)
        .fold(f64::INFINITY, f64::min);
    checks.push(finding(
        "Fig. 12: a minimum stiffness K is required (Robj 20)",
        "yes",
        format!("K >= {min_k:.0} N·mm/rad"),
        min_k > k_range.from,
    ));
    Ok(())
}

/// "yes" or "no".
pub(super) fn yes_no(b: bool) -> String {
    if b { "yes".into() } else { "no".into() }
}
