//! `reproduce`: every table and figure of the paper that the model yields, computed into one
//! folder as SVG and CSV, with `report.md` putting the paper's published numbers beside the
//! computed ones.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use crate::analyses::landscape::{LandscapeOptions, try_landscape};
use crate::analyses::limits::{LimitsOptions, default_scan, try_limits};
use crate::analyses::pullout::{Pullout, PulloutOptions, try_pullout};
use crate::analyses::sweep::sweep;
use crate::error::{Error, Result};
use crate::finger::design::{Design, RawDesign};
use crate::finger::equilibrium::{Facing, State, Violation, find_equilibria};
use crate::finger::variants::{Variant, expand};
use crate::numerics::range::GridRange;
use crate::output::figures::{
    axis_label, landscape_contour, landscape_surface, limits_chart, pullout_chart, sweep_chart,
};
use crate::output::plot::{contour_chart_svg, line_chart_svg, surface_chart_svg, write_file};

/// How finely to compute.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Resolution {
    /// The figures' full resolution.
    Full,
    /// Coarse grids and sweeps, for a quick check (tests).
    Quick,
}

/// What was written.
#[derive(Debug, Clone, PartialEq)]
pub struct Reproduction {
    /// Every file written, relative to the output folder, report first.
    pub files: Vec<PathBuf>,
    /// The comparisons of report.md: (what, paper, computed, agrees).
    pub checks: Vec<Check>,
}

/// One published number (or finding) beside the computed one.
#[derive(Debug, Clone, PartialEq)]
pub struct Check {
    /// What is compared.
    pub what: String,
    /// The paper's value.
    pub paper: String,
    /// The computed value.
    pub computed: String,
    /// The difference, where numeric.
    pub difference: Option<f64>,
    /// Whether it agrees within the stated tolerance.
    pub agrees: bool,
}

fn design(sets: &[&str]) -> Result<Design> {
    Design::from_sources(None, sets)
}

struct Out {
    dir: PathBuf,
    files: Vec<PathBuf>,
}

impl Out {
    fn write(&mut self, name: &str, contents: &str) -> Result<()> {
        write_file(&self.dir.join(name), contents)?;
        self.files.push(PathBuf::from(name));
        Ok(())
    }

    fn csv(&mut self, name: &str, header: &[&str], rows: &[Vec<String>]) -> Result<()> {
        let mut w = csv::Writer::from_writer(Vec::new());
        let err = |e: csv::Error| Error::WriteFile {
            path: self.dir.join(name),
            source: std::io::Error::other(e.to_string()),
        };
        w.write_record(header).map_err(err)?;
        for r in rows {
            w.write_record(r).map_err(err)?;
        }
        let bytes = w.into_inner().map_err(|e| Error::WriteFile {
            path: self.dir.join(name),
            source: std::io::Error::other(e.to_string()),
        })?;
        self.write(name, &String::from_utf8_lossy(&bytes))
    }
}

fn num(v: f64) -> String {
    format!("{v}")
}

fn opt(v: Option<f64>) -> String {
    v.map_or(String::new(), |v| format!("{v}"))
}

fn check(what: &str, paper: f64, computed: Option<f64>, tol: f64) -> Check {
    match computed {
        Some(c) => Check {
            what: what.to_string(),
            paper: format!("{paper:.1}"),
            computed: format!("{c:.2}"),
            difference: Some(c - paper),
            agrees: (c - paper).abs() <= tol,
        },
        None => Check {
            what: what.to_string(),
            paper: format!("{paper:.1}"),
            computed: "none".to_string(),
            difference: None,
            agrees: false,
        },
    }
}

fn finding(what: &str, paper: &str, computed: String, agrees: bool) -> Check {
    Check {
        what: what.to_string(),
        paper: paper.to_string(),
        computed,
        difference: None,
        agrees,
    }
}

/// Table III: (Rph, r1, [(Robj, calculated, measured)]) with `None` for "-".
#[allow(clippy::type_complexity)]
const TABLE_III: [(&str, f64, [(f64, Option<f64>, Option<f64>); 3]); 10] = [
    (
        "80",
        15.5,
        [
            (20.0, Some(119.4), Some(119.0)),
            (40.0, Some(133.6), Some(133.0)),
            (55.0, Some(141.5), Some(140.0)),
        ],
    ),
    (
        "90",
        15.5,
        [
            (20.0, Some(123.1), Some(124.0)),
            (40.0, Some(138.4), Some(137.0)),
            (55.0, Some(147.0), Some(146.0)),
        ],
    ),
    (
        "140",
        15.5,
        [
            (20.0, Some(140.2), Some(141.0)),
            (40.0, Some(160.2), Some(159.0)),
            (55.0, None, None),
        ],
    ),
    (
        "200",
        15.5,
        [
            (20.0, Some(158.3), Some(161.0)),
            (40.0, None, None),
            (55.0, None, None),
        ],
    ),
    (
        "inf",
        15.5,
        [(20.0, None, None), (40.0, None, None), (55.0, None, None)],
    ),
    (
        "80",
        10.0,
        [(20.0, None, None), (40.0, None, None), (55.0, None, None)],
    ),
    (
        "90",
        10.0,
        [(20.0, None, None), (40.0, None, None), (55.0, None, None)],
    ),
    (
        "140",
        10.0,
        [
            (20.0, None, None),
            (40.0, Some(160.2), None),
            (55.0, None, None),
        ],
    ),
    (
        "200",
        10.0,
        [
            (20.0, Some(158.3), Some(166.0)),
            (40.0, None, None),
            (55.0, None, None),
        ],
    ),
    (
        "inf",
        10.0,
        [(20.0, None, None), (40.0, None, None), (55.0, None, None)],
    ),
];

fn table_iii(out: &mut Out, checks: &mut Vec<Check>) -> Result<String> {
    let mut rows = Vec::new();
    let mut md = String::from(
        "| Rph | r2/r1 | Robj | paper measured | paper calculated | computed | difference | why none | computed at θ2ML = π/4 |\n|---|---|---|---|---|---|---|---|---|\n",
    );
    for (rph, r1, cells) in TABLE_III {
        for (robj, calc, meas) in cells {
            let rs = format!("Rph={rph}");
            let r1s = format!("r1={r1}");
            let os = format!("Robj={robj}");
            let f = design(&[&rs, &r1s, &os, "theta2_ml=0.78"])?;
            let eqs = find_equilibria(&f);
            let grasp = eqs
                .iter()
                .find(|e| e.is_stable_grasp() && e.state == State::Limit)
                .map(|e| e.y);
            let why = if grasp.is_some() {
                String::new()
            } else {
                let limit: Vec<_> = eqs.iter().filter(|e| e.state == State::Limit).collect();
                if limit.is_empty() {
                    "no equilibrium against the limit".to_string()
                } else {
                    let v: Vec<&str> = limit
                        .iter()
                        .flat_map(|e| e.violations.iter().map(|v: &Violation| v.name()))
                        .collect();
                    v.join(", ")
                }
            };
            let ratio = format!("{:.2}", 4.7 / r1);
            let show = |v: Option<f64>| v.map_or("-".to_string(), |v| format!("{v:.1}"));
            let diff = match (grasp, calc) {
                (Some(g), Some(c)) => format!("{:+.2}", g - c),
                _ => String::new(),
            };
            let quarter = f
                .with(
                    crate::finger::design::Param::Theta2Ml,
                    crate::finger::design::Value::Number(std::f64::consts::FRAC_PI_4),
                )
                .map(|g| {
                    find_equilibria(&g)
                        .into_iter()
                        .find(|e| e.is_stable_grasp() && e.state == State::Limit)
                        .map(|e| e.y)
                })?;
            let _ = writeln!(
                md,
                "| {rph} | {ratio} | {robj} | {} | {} | {} | {diff} | {why} | {} |",
                show(meas),
                show(calc),
                show(grasp),
                show(quarter)
            );
            rows.push(vec![
                rph.to_string(),
                ratio.clone(),
                num(robj),
                opt(meas),
                opt(calc),
                opt(grasp),
                why.clone(),
            ]);
            let what = format!("Table III, Rph {rph}, r2/r1 {ratio}, Robj {robj}");
            checks.push(match calc {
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

fn pullout_figure(
    out: &mut Out,
    name: &str,
    title: &str,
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
    out.write(
        &format!("{name}.svg"),
        &line_chart_svg(&pullout_chart(title, &labelled))?,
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

fn variants(sets: &[&str], series: &[&str], vary: Option<&str>) -> Result<Vec<Variant>> {
    let raw = RawDesign::from_sources(None, sets)?;
    let series: Vec<String> = series.iter().map(|s| s.to_string()).collect();
    expand(&raw, &series, vary)
}

fn landscape_figure(
    out: &mut Out,
    name: &str,
    f: &Design,
    opts: LandscapeOptions,
    surface: bool,
) -> Result<()> {
    let l = try_landscape(f, &opts, &|_| {})?;
    let title = "Potential energy V(Yobj, θ1)";
    out.write(
        &format!("{name}.svg"),
        &contour_chart_svg(&landscape_contour(title, &l))?,
    )?;
    if surface {
        out.write(
            &format!("{name}-surface.svg"),
            &surface_chart_svg(&landscape_surface(title, &l, f))?,
        )?;
    }
    Ok(())
}

/// Compute everything into `dir` (created if missing). `progress` is told each step's name.
pub fn try_reproduce(
    dir: &Path,
    resolution: Resolution,
    progress: &dyn Fn(&str),
) -> Result<Reproduction> {
    std::fs::create_dir_all(dir).map_err(|source| Error::WriteFile {
        path: dir.to_path_buf(),
        source,
    })?;
    let mut out = Out {
        dir: dir.to_path_buf(),
        files: Vec::new(),
    };
    let mut checks = Vec::new();
    let quick = resolution == Resolution::Quick;
    let (grid, step, n_over) = if quick {
        (41, 1.0, 12)
    } else {
        (201, 0.25, 86)
    };

    progress("Table III");
    let table = table_iii(&mut out, &mut checks)?;

    progress("Figs. 4-6: energy landscapes");
    let fig4 = design(&["theta2_ml=none"])?;
    let fig5 = Design::default();
    let fig6 = design(&["theta2_ml=none", "K=70", "theta2_0=0.40"])?;
    let axes = |y: (f64, f64), t: (f64, f64)| LandscapeOptions {
        y_from: y.0,
        y_to: y.1,
        y_points: grid,
        theta1_from: t.0,
        theta1_to: t.1,
        theta1_points: grid,
    };
    landscape_figure(
        &mut out,
        "fig4",
        &fig4,
        axes((100.0, 125.0), (1.0, 1.8)),
        true,
    )?;
    landscape_figure(
        &mut out,
        "fig5",
        &fig5,
        axes((105.0, 150.0), (1.2, 1.6)),
        false,
    )?;
    landscape_figure(
        &mut out,
        "fig6",
        &fig6,
        axes((110.0, 160.0), (0.95, 1.45)),
        false,
    )?;
    // The paper's equilibria pinch the object (the finger folded past it, facing away, has
    // tensile ones too, outside the figures).
    let ys = |f: &Design| {
        find_equilibria(f)
            .into_iter()
            .filter(|e| e.facing == Facing::Pinch)
            .map(|e| (e.y, e.stable()))
            .collect::<Vec<_>>()
    };
    let pick = |v: &[(f64, bool)], stable: bool| v.iter().find(|e| e.1 == stable).map(|e| e.0);
    let (e4, e5, e6) = (ys(&fig4), ys(&fig5), ys(&fig6));
    checks.push(check(
        "Fig. 4 unstable equilibrium (saddle)",
        112.6,
        pick(&e4, false),
        0.3,
    ));
    checks.push(finding(
        "Fig. 4 stable equilibria",
        "none",
        format!("{}", e4.iter().filter(|e| e.1).count()),
        !e4.iter().any(|e| e.1),
    ));
    checks.push(check(
        "Fig. 5 unstable equilibrium",
        112.6,
        pick(&e5, false),
        0.3,
    ));
    checks.push(check(
        "Fig. 5 stable equilibrium (against the limit)",
        140.2,
        pick(&e5, true),
        0.3,
    ));
    checks.push(check(
        "Fig. 6 unstable equilibrium",
        116.2,
        pick(&e6, false),
        0.3,
    ));
    checks.push(check(
        "Fig. 6 stable equilibrium (spring)",
        153.6,
        pick(&e6, true),
        0.3,
    ));

    progress("Figs. 7-9: pull-out curves");
    let v7 = variants(&["theta2_ml=0.78"], &[], Some("Robj=20,40,55"))?;
    let p7 = pullout_figure(
        &mut out,
        "fig7",
        "Pull-out force, Rph = 140 mm, θ2ML = 0.78 rad",
        &v7,
        step,
    )?;
    for (run, (robj, paper)) in p7.iter().zip([(20.0, 140.2), (40.0, 160.2)]) {
        let stable = run.crossings.iter().find(|c| c.stable).map(|c| c.y);
        checks.push(check(
            &format!("Fig. 7 stable crossing, Robj {robj}"),
            paper,
            stable,
            0.5,
        ));
    }
    let s55 = p7[2].crossings.iter().filter(|c| c.stable).count();
    checks.push(finding(
        "Fig. 7, Robj 55: stable crossing on the phalanx",
        "none",
        format!("{s55}"),
        s55 == 0,
    ));
    let snap = p7[0].snaps.first().map(|s| s.y);
    checks.push(check(
        "Fig. 4/7 snap (θ1 rapidly decreases), Robj 20",
        113.0,
        snap,
        1.0,
    ));
    let series8 = [
        "Rph=80",
        "Rph=90",
        "Rph=140",
        "Rph=200",
        "Rph=inf,theta2_ml=1.22",
    ];
    let v8 = variants(&["theta2_ml=0.78"], &series8, None)?;
    let p8 = pullout_figure(
        &mut out,
        "fig8",
        "Pull-out force, Robj = 20 mm, θ2ML = 0.78 rad (1.22 straight)",
        &v8,
        step,
    )?;
    for (run, (rph, paper)) in
        p8.iter()
            .zip([("80", 119.4), ("90", 123.1), ("140", 140.2), ("200", 158.3)])
    {
        let stable = run.crossings.iter().find(|c| c.stable).map(|c| c.y);
        checks.push(check(
            &format!("Fig. 8 stable crossing, Rph {rph}"),
            paper,
            stable,
            0.5,
        ));
    }
    let straight = p8[4].crossings.iter().filter(|c| c.stable).count();
    checks.push(finding(
        "Fig. 8, straight phalanx: stable crossing",
        "none",
        format!("{straight}"),
        straight == 0,
    ));
    let series9 = ["Rph=80", "Rph=90", "Rph=140", "Rph=200", "Rph=inf"];
    let v9 = variants(
        &["theta2_ml=none", "K=55", "theta2_0=-0.52"],
        &series9,
        None,
    )?;
    let p9 = pullout_figure(
        &mut out,
        "fig9",
        "Pull-out force with a spring K = 55 N·mm/rad, θ20 = -0.52 rad",
        &v9,
        step,
    )?;
    let stable9: usize = p9
        .iter()
        .map(|r| r.crossings.iter().filter(|c| c.stable).count())
        .sum();
    checks.push(finding(
        "Fig. 9: stable precision grasps",
        "none observed",
        format!("{stable9}"),
        stable9 == 0,
    ));

    progress("Fig. 10: stable positions against Rph");
    let rph = GridRange {
        from: 80.0,
        to: 250.0,
        points: n_over,
    };
    let v10 = variants(&["theta2_ml=0.78"], &[], Some("r1=15.5,10"))?;
    let rows10 = sweep(
        &v10,
        crate::finger::design::Param::Rph,
        &rph,
        &[20.0, 40.0, 55.0],
    );
    out.write(
        "fig10.svg",
        &line_chart_svg(&sweep_chart(
            "Stable equilibrium position against Rph",
            &axis_label(crate::finger::design::Param::Rph),
            &rows10,
        ))?,
    )?;
    let csv10: Vec<Vec<String>> = rows10
        .iter()
        .map(|r| vec![r.series.clone(), num(r.robj), num(r.over), opt(r.grasp_y())])
        .collect();
    out.csv("fig10.csv", &["series", "Robj", "Rph", "grasp_y"], &csv10)?;

    progress("Figs. 11-12: design limits");
    let base = Design::default();
    let limits =
        |param, over, range: GridRange, b: &Design| -> Result<Vec<crate::analyses::limits::Row>> {
            let opts = LimitsOptions {
                param,
                scan: default_scan(param, b),
                over,
                over_range: range,
                objects: vec![20.0, 40.0, 55.0],
                tolerance: 1e-6,
            };
            try_limits(b, &opts, &|| {})
        };
    use crate::finger::design::Param::{K, Rph, Theta2Ml, Theta20};
    let rows11 = limits(Theta2Ml, Rph, rph, &base)?;
    let spring = design(&["theta2_ml=none", "Rph=140"])?;
    let k_range = GridRange {
        from: 20.0,
        to: 200.0,
        points: n_over,
    };
    let rows12 = limits(Theta20, K, k_range, &spring)?;
    for (name, title, rows, p, o) in [
        (
            "fig11",
            "Bounds of θ2ML for a stable precision grasp",
            &rows11,
            Theta2Ml,
            Rph,
        ),
        (
            "fig12",
            "Bounds of θ20 for a stable precision grasp (Rph = 140 mm)",
            &rows12,
            Theta20,
            K,
        ),
    ] {
        out.write(
            &format!("{name}.svg"),
            &line_chart_svg(&limits_chart(title, &axis_label(p), &axis_label(o), rows))?,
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
                o.symbol(),
                "lower",
                "lower_reason",
                "upper",
                "upper_reason",
            ],
            &csv,
        )?;
    }
    let reasons11 = rows11.iter().flat_map(|r| &r.intervals).all(|i| {
        i.lower_reason == crate::analyses::limits::EndReason::LeavesLimit
            && matches!(
                i.upper_reason,
                crate::analyses::limits::EndReason::BeyondTip
                    | crate::analyses::limits::EndReason::RangeEnd
            )
    });
    checks.push(finding(
        "Fig. 11: upper limits at the tip, lower limits where Eq. 13 is an equality",
        "yes",
        if reasons11 { "yes".into() } else { "no".into() },
        reasons11,
    ));
    let reasons12 = rows12.iter().flat_map(|r| &r.intervals).all(|i| {
        i.lower_reason == crate::analyses::limits::EndReason::NeutralStability
            && i.upper_reason == crate::analyses::limits::EndReason::BeyondTip
    });
    checks.push(finding(
        "Fig. 12: upper limits at the tip, lower limits neutrally stable",
        "yes",
        if reasons12 { "yes".into() } else { "no".into() },
        reasons12,
    ));
    let min_k = rows12
        .iter()
        .filter(|r| r.robj == 20.0 && !r.intervals.is_empty())
        .map(|r| r.over)
        .fold(f64::INFINITY, f64::min);
    checks.push(finding(
        "Fig. 12: a minimum stiffness K is required (Robj 20)",
        "yes",
        format!("K >= {min_k:.0} N·mm/rad"),
        min_k > 20.0,
    ));

    progress("Section II.A and IV.B: the two-finger gripper");
    gripper_sections(&mut out, &mut checks)?;

    let report = report_md(&table, &checks, &out.files);
    out.write("report.md", &report)?;
    let mut files = out.files;
    files.rotate_right(1);
    Ok(Reproduction { files, checks })
}

/// Section II.A: the reference gripper's sweep at the paper's 8 × 9 × 7 designs (every feasible
/// design has one or two negative eigenvalues); Section IV.B: the limit grasps of two curved
/// fingers are stable in x.
fn gripper_sections(out: &mut Out, checks: &mut Vec<Check>) -> Result<()> {
    use crate::gripper::equilibrium::find_gripper_equilibria;
    use crate::gripper::sweep::{SweepSpec, run_sweep, write_csv};
    use crate::gripper::{
        Gripper,
        map::{MapSpec, class_map_svg},
    };
    let result = run_sweep(&SweepSpec::paper(8, 9, 7));
    let c = result.counts;
    let mut csv = Vec::new();
    write_csv(&result, &mut csv).map_err(|source| Error::WriteFile {
        path: out.dir.join("section2a.csv"),
        source,
    })?;
    out.write("section2a.csv", &String::from_utf8_lossy(&csv))?;
    let spec = MapSpec::try_new(
        crate::gripper::sweep::SweepParam::L0,
        crate::gripper::sweep::SweepParam::L1,
        None,
    )?;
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
    let mut rows = Vec::new();
    let mut all_stable = true;
    for rph in [80.0, 90.0, 140.0, 200.0] {
        for robj in [20.0, 40.0, 55.0] {
            let f = Design::from_sources(None, &[format!("Rph={rph}"), format!("Robj={robj}")])?;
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
                grasp.map_or("-".into(), |e| stable_word(e.stable())),
                grasp.map_or("-".into(), |e| stable_word(e.valid())),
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

fn stable_word(b: bool) -> String {
    if b { "yes".into() } else { "no".into() }
}

fn report_md(table: &str, checks: &[Check], files: &[PathBuf]) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "# Reproduction of Kragten et al., *Stable Precision Grasps by Underactuated Fingers*\n"
    );
    let _ = writeln!(
        s,
        "Computed by `stablegrasp reproduce` from the model of MODEL.md (d = 8.5 mm, r1 = 15.5 mm for r2/r1 = 0.30 and 10.0 mm for 0.47). Every number below comes from the model; the paper's are copied from its text, Table III and figure captions.\n"
    );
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
    let _ = writeln!(
        s,
        "\n## Table III\n\nStable equilibrium positions (mm) against the limit θ2ML = 0.78 rad, the value of the experiments (MODEL.md). The last column repeats the computation at θ2ML = π/4, the value of Figs. 4-6 and 10-12: it matches every calculated value of the paper to 0.05 mm, where 0.78 rad leaves 0.2-0.4 mm, which suggests that the paper's calculated column used π/4.\n\n{table}"
    );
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
        "- The left-most parts of the force curves, where the proximal phalanx also touches the object, and the right-most parts, where the tip's corner does: the model describes the distal phalanx's surface only (beyond the tip it is drawn dashed)."
    );
    let _ = writeln!(s, "- The photograph of the set-up (Fig. 3).");
    s
}
