//! The energy figures: the landscapes V(Yobj, θ1) of Figs. 4-6 with their equilibria, and the
//! pull-out force curves of Figs. 7-9 with their stable crossings and snaps.

use super::{Check, Grids, Out, check, design, finding, num, opt, set, variants};
use crate::analyses::landscape::{LandscapeOptions, try_landscape};
use crate::analyses::pullout::{Pullout, PulloutOptions, try_pullout};
use crate::error::Result;
use crate::finger::design::Design;
use crate::finger::equilibrium::{Facing, find_equilibria};
use crate::finger::variants::Variant;
use crate::output::figures::{figure_title, landscape_contour, landscape_surface, pullout_chart};
use crate::output::plot::{contour_chart_svg, line_chart_svg, surface_chart_svg};
use crate::paper;

/// The axes of one of the paper's energy figures: Yobj (mm) and θ1 (rad).
struct Axes {
    y: (f64, f64),
    theta1: (f64, f64),
}

/// The axes of the paper's Figs. 4, 5 and 6.
const FIG4_AXES: Axes = Axes {
    y: (100.0, 125.0),
    theta1: (1.0, 1.8),
};
const FIG5_AXES: Axes = Axes {
    y: (105.0, 150.0),
    theta1: (1.2, 1.6),
};
const FIG6_AXES: Axes = Axes {
    y: (110.0, 160.0),
    theta1: (0.95, 1.45),
};

fn landscape_figure(
    out: &mut Out,
    name: &str,
    f: &Design,
    axes: &Axes,
    points: usize,
    surface: bool,
) -> Result<()> {
    let opts = LandscapeOptions {
        y_from: axes.y.0,
        y_to: axes.y.1,
        y_points: points,
        theta1_from: axes.theta1.0,
        theta1_to: axes.theta1.1,
        theta1_points: points,
    };
    let l = try_landscape(f, &opts, &|_| {})?;
    let title = figure_title("Potential energy V(Yobj, θ1)", &[f], &[]);
    out.write(
        &format!("{name}.svg"),
        &contour_chart_svg(&landscape_contour(&title, &l))?,
    )?;
    if surface {
        out.write(
            &format!("{name}-surface.svg"),
            &surface_chart_svg(&landscape_surface(&title, &l, f))?,
        )?;
    }
    Ok(())
}

/// (Y, stable) of every equilibrium that pinches the object, as the paper's (the finger folded
/// past the object, facing away, has tensile ones too, outside the figures).
fn equilibria(f: &Design) -> Vec<(f64, bool)> {
    find_equilibria(f)
        .into_iter()
        .filter(|e| e.facing == Facing::Pinch)
        .map(|e| (e.y, e.stable()))
        .collect()
}

fn first(v: &[(f64, bool)], stable: bool) -> Option<f64> {
    v.iter().find(|e| e.1 == stable).map(|e| e.0)
}

/// Figs. 4-6: the three landscapes and their equilibria beside the captions'.
pub(super) fn landscapes(out: &mut Out, checks: &mut Vec<Check>, grids: Grids) -> Result<()> {
    let fig4 = design(&["theta2_ml=none"])?;
    let fig5 = design(&[set("theta2_ml", paper::THETA2_ML_FIGURES)])?;
    let fig6 = design(&[
        "theta2_ml=none".to_string(),
        set("K", paper::FIG6_K),
        set("theta2_0", paper::FIG6_THETA20),
    ])?;
    let n = grids.landscape;
    landscape_figure(out, "fig4", &fig4, &FIG4_AXES, n, true)?;
    landscape_figure(out, "fig5", &fig5, &FIG5_AXES, n, false)?;
    landscape_figure(out, "fig6", &fig6, &FIG6_AXES, n, false)?;
    let (e4, e5, e6) = (equilibria(&fig4), equilibria(&fig5), equilibria(&fig6));
    let f4 = paper::FIG4.unstable_y;
    checks.push(check(
        "Fig. 4 unstable equilibrium (saddle)",
        f4,
        first(&e4, false),
        0.3,
    ));
    checks.push(finding(
        "Fig. 4 stable equilibria",
        "none",
        format!("{}", e4.iter().filter(|e| e.1).count()),
        !e4.iter().any(|e| e.1),
    ));
    for (fig, eqs, paper, stable_what) in [
        (
            5,
            &e5,
            paper::FIG5,
            "stable equilibrium (against the limit)",
        ),
        (6, &e6, paper::FIG6, "stable equilibrium (spring)"),
    ] {
        checks.push(check(
            &format!("Fig. {fig} unstable equilibrium"),
            paper.unstable_y,
            first(eqs, false),
            0.3,
        ));
        if let Some(stable) = paper.stable_y {
            checks.push(check(
                &format!("Fig. {fig} {stable_what}"),
                stable,
                first(eqs, true),
                0.3,
            ));
        }
    }
    Ok(())
}

/// Compute the pull-out curves of `variants` into `{name}.svg` and `{name}.csv`.
fn pullout_figure(
    out: &mut Out,
    name: &str,
    what: &str,
    variants: &[Variant],
    step: f64,
) -> Result<Vec<Pullout>> {
    let opts = PulloutOptions {
        step,
        ..PulloutOptions::default()
    };
    let runs: Vec<Pullout> = variants
        .iter()
        .map(|v| try_pullout(&v.design, &opts))
        .collect::<Result<_>>()?;
    let labelled: Vec<(String, &Pullout)> = variants
        .iter()
        .map(|v| v.label.clone())
        .zip(&runs)
        .collect();
    let designs: Vec<&Design> = variants.iter().map(|v| &v.design).collect();
    let title = figure_title(what, &designs, &[]);
    out.write(
        &format!("{name}.svg"),
        &line_chart_svg(&pullout_chart(&title, &labelled))?,
    )?;
    let rows: Vec<Vec<String>> = variants
        .iter()
        .zip(&runs)
        .flat_map(|(v, r)| {
            r.samples.iter().map(move |s| {
                vec![
                    v.label.clone(),
                    num(s.y),
                    num(s.force),
                    opt(s.theta1),
                    opt(s.theta2),
                    opt(s.psi),
                    opt(s.contact),
                    s.state.name().to_string(),
                ]
            })
        })
        .collect();
    out.csv(
        &format!("{name}.csv"),
        &[
            "series", "y", "force", "theta1", "theta2", "psi", "contact", "state",
        ],
        &rows,
    )?;
    Ok(runs)
}

fn stable_crossing(run: &Pullout) -> Option<f64> {
    run.crossings.iter().find(|c| c.stable).map(|c| c.y)
}

fn stable_crossings(run: &Pullout) -> usize {
    run.crossings.iter().filter(|c| c.stable).count()
}

/// The `Rph=...` series of a figure's fingers.
fn rph_series(rphs: &[f64]) -> Vec<String> {
    rphs.iter().map(|&r| set("Rph", r)).collect()
}

/// Figs. 7-9: the pull-out curves and their stable crossings beside Table III and the captions.
pub(super) fn pullouts(out: &mut Out, checks: &mut Vec<Check>, grids: Grids) -> Result<()> {
    let step = grids.step;
    let limit = set("theta2_ml", paper::THETA2_ML_EXPERIMENTS);
    // Fig. 7: Rph 140 and the three objects; its crossings are Table III's row Rph 140, 0.30.
    let objects: Vec<String> = paper::FIG7_OBJECTS.iter().map(|o| num(*o)).collect();
    let vary = format!("Robj={}", objects.join(","));
    let v7 = variants(std::slice::from_ref(&limit), &[], Some(&vary))?;
    let p7 = pullout_figure(out, "fig7", "Pull-out force", &v7, step)?;
    let row140 = &paper::TABLE_III[2];
    for (run, cell) in p7.iter().zip(row140.cells) {
        match cell.calculated {
            Some(paper) => checks.push(check(
                &format!("Fig. 7 stable crossing, Robj {}", cell.robj),
                paper,
                stable_crossing(run),
                0.5,
            )),
            None => {
                let n = stable_crossings(run);
                checks.push(finding(
                    &format!("Fig. 7, Robj {}: stable crossing on the phalanx", cell.robj),
                    "none",
                    format!("{n}"),
                    n == 0,
                ));
            }
        }
    }
    checks.push(check(
        "Fig. 4/7 snap (θ1 rapidly decreases), Robj 20",
        paper::FIG4_SNAP_Y,
        p7[0].snaps.first().map(|s| s.y),
        1.0,
    ));
    // Fig. 8: Robj 20 and the five fingers (the straight one against 1.22 rad); its crossings
    // are Table III's column Robj 20, 0.30.
    let mut series8 = rph_series(&paper::FIG8_RPH);
    if let Some(straight) = series8.last_mut() {
        straight.push_str(&format!(",{}", set("theta2_ml", paper::THETA2_ML_STRAIGHT)));
    }
    let v8 = variants(std::slice::from_ref(&limit), &series8, None)?;
    let p8 = pullout_figure(out, "fig8", "Pull-out force", &v8, step)?;
    for (run, row) in p8.iter().zip(&paper::TABLE_III[..5]) {
        match row.cells[0].calculated {
            Some(paper) => checks.push(check(
                &format!("Fig. 8 stable crossing, Rph {}", row.rph),
                paper,
                stable_crossing(run),
                0.5,
            )),
            None => {
                let n = stable_crossings(run);
                checks.push(finding(
                    "Fig. 8, straight phalanx: stable crossing",
                    "none",
                    format!("{n}"),
                    n == 0,
                ));
            }
        }
    }
    // Fig. 9: the spring of the experiments, no limit: no stable precision grasp.
    let spring = [
        "theta2_ml=none".to_string(),
        set("K", paper::K_EXPERIMENTS),
        set("theta2_0", paper::THETA20_EXPERIMENTS),
    ];
    let v9 = variants(&spring, &rph_series(&paper::FIG9_RPH), None)?;
    let p9 = pullout_figure(out, "fig9", "Pull-out force with a spring", &v9, step)?;
    let stable9: usize = p9.iter().map(stable_crossings).sum();
    checks.push(finding(
        "Fig. 9: stable precision grasps",
        "none observed",
        format!("{stable9}"),
        stable9 == 0,
    ));
    Ok(())
}
