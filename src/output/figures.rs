//! Figures built from the analyses: which data goes on which axis, with which label. The
//! drawing itself is in [`crate::output::plot`].

use crate::analyses::landscape::{Landscape, LandscapeOptions};
use crate::analyses::limits::{EndReason, Interval};
use crate::analyses::map::{Cell, CellClass, MapOptions, Metric};
use crate::analyses::pullout::Pullout;
use crate::finger::design::{Design, Param};
use crate::general::scan::{
    GeneralCell, GeneralClass, GeneralLimitsOptions, GeneralLimitsRow, GeneralMapOptions,
    GeneralParam, GeneralSweepRow,
};
use crate::output::plot::{
    ClassMap, ContourChart, LineChart, Marker, Series, Stroke, SurfaceChart, nice_levels,
};
use plotters::style::RGBColor;

/// The parameters a figure's title names, each as (name, value with unit): Rph, θ2ML (or "no
/// limit"), the spring K and θ20 when K > 0, r2/r1 and Robj.
fn named_parameters(f: &Design) -> Vec<(Param, String)> {
    use crate::finger::design::Phalanx;
    let mut v = vec![(
        Param::Rph,
        match f.phalanx() {
            Phalanx::Curved { radius } => format!("Rph {} mm", short(radius)),
            Phalanx::Straight => "Rph ∞ (straight)".to_string(),
        },
    )];
    v.push((
        Param::Theta2Ml,
        match f.limit() {
            Some(ml) => format!("θ2ML {ml:.3} rad"),
            None => "no limit".to_string(),
        },
    ));
    if f.k() > 0.0 {
        v.push((Param::K, format!("K {} N·mm/rad", short(f.k()))));
        v.push((Param::Theta20, format!("θ20 {:.2} rad", f.theta2_0())));
    }
    v.push((Param::R1, format!("r2/r1 {:.2}", f.r2() / f.r1())));
    v.push((Param::Robj, format!("Robj {} mm", short(f.robj()))));
    v
}

/// A number without trailing zeros (at most 3 decimals).
fn short(v: f64) -> String {
    let s = format!("{v:.3}");
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}

/// What the designs of a figure share, e.g. "Rph 140 mm, θ2ML 0.785 rad, r2/r1 0.30, Robj 20
/// mm": the parameters that differ between the designs, and those in `varied` (an axis or the
/// objects of the figure), are left out (the axes and the legend name them). r2/r1 stands for
/// [`Param::R1`].
pub fn design_caption(designs: &[&Design], varied: &[Param]) -> String {
    let Some(first) = designs.first() else {
        return String::new();
    };
    let all: Vec<Vec<(Param, String)>> = designs.iter().map(|d| named_parameters(d)).collect();
    named_parameters(first)
        .into_iter()
        .filter(|p| !varied.contains(&p.0) && all.iter().all(|d| d.contains(p)))
        .map(|p| p.1)
        .collect::<Vec<_>>()
        .join(", ")
}

/// A figure's title: `what` on the first line, the designs' shared parameters except `varied`
/// ([`design_caption`]) on the second (the charts draw a title's lines one under the other).
pub fn figure_title(what: &str, designs: &[&Design], varied: &[Param]) -> String {
    let caption = design_caption(designs, varied);
    if caption.is_empty() {
        what.to_string()
    } else {
        format!("{what}\n{caption}")
    }
}

/// Whether two object radii (mm) are the same object.
fn same(a: f64, b: f64) -> bool {
    (a - b).abs() < 1e-9
}

/// Split samples into runs of consecutive points that satisfy `keep`.
fn pieces<T>(
    items: &[T],
    keep: impl Fn(&T) -> bool,
    point: impl Fn(&T) -> (f64, f64),
) -> Vec<Vec<(f64, f64)>> {
    let mut out: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut current = Vec::new();
    for it in items {
        if keep(it) {
            current.push(point(it));
        } else if !current.is_empty() {
            out.push(std::mem::take(&mut current));
        }
    }
    if !current.is_empty() {
        out.push(current);
    }
    out
}

/// One run's line on a pull-out chart of several, either finger form: solid over `on`, dashed
/// over `off`, labelled `label` ("model" when empty), in colour `color`; and its equilibria
/// (filled = stable).
fn run_line(
    label: &str,
    on: Vec<Vec<(f64, f64)>>,
    off: Vec<Vec<(f64, f64)>>,
    crossings: &[crate::analyses::pullout::Crossing],
    color: usize,
) -> (Series, Vec<Marker>) {
    let label = if label.is_empty() {
        "model".to_string()
    } else {
        label.to_string()
    };
    let series = Series {
        label,
        pieces: on,
        dashed_pieces: off,
        stroke: Stroke::Solid,
        color,
    };
    let markers = crossings
        .iter()
        .map(|c| Marker {
            x: c.y,
            y: 0.0,
            filled: c.stable,
            color,
        })
        .collect();
    (series, markers)
}

/// The line of one paper-form pull-out run on a chart of several: solid where the contact is
/// on the profile, dashed where the end corner touches, in colour `color`; and its equilibria
/// (filled = stable).
fn pullout_series(label: &str, run: &Pullout, color: usize) -> (Series, Vec<Marker>) {
    let on = pieces(&run.samples, |s| s.state.on_phalanx(), |s| (s.y, s.force));
    let off = pieces(
        &run.samples,
        |s| s.state == crate::analyses::pullout::PathState::Corner,
        |s| (s.y, s.force),
    );
    run_line(label, on, off, &run.crossings, color)
}

/// The line of one general pull-out run on a chart of several, as [`pullout_series`] draws a
/// paper-form run: solid over the valid samples with the distal profile or several contacts
/// (power), dashed over those with the distal end corner alone (past the tip); its equilibria
/// (filled = stable).
fn general_pullout_series(
    label: &str,
    run: &crate::general::pullout::GeneralPullout,
    color: usize,
) -> (Series, Vec<Marker>) {
    use crate::general::pullout::SampleState;
    let on = pieces(
        &run.samples,
        |s| s.violations.is_empty() && matches!(s.state, SampleState::Profile | SampleState::Power),
        |s| (s.y, s.relaxed.force),
    );
    let off = pieces(
        &run.samples,
        |s| s.violations.is_empty() && s.state == SampleState::Corner,
        |s| (s.y, s.relaxed.force),
    );
    run_line(label, on, off, &run.crossings, color)
}

/// A pull-out chart of the given lines.
fn pullout_lines(title: &str, lines: Vec<(Series, Vec<Marker>)>) -> LineChart {
    let mut series = Vec::new();
    let mut markers = Vec::new();
    for (s, m) in lines {
        series.push(s);
        markers.extend(m);
    }
    LineChart {
        title: title.to_string(),
        x_label: "Object position Yobj [mm]".to_string(),
        y_label: "Pull-out force Fobj,y = ∂V/∂Y [N]".to_string(),
        series,
        markers,
        zero_line: true,
        marker_note: Some(
            "equilibrium: filled = stable, open = unstable; dashed = beyond the tip".to_string(),
        ),
    }
}

/// Pull-out force against object position, one line per run (Figs. 7-9): solid where the
/// contact is on the profile, thin dashed where the end corner touches; equilibria marked
/// (filled = stable).
pub fn pullout_chart(title: &str, runs: &[(String, &Pullout)]) -> LineChart {
    let lines = runs
        .iter()
        .enumerate()
        .map(|(i, (label, run))| pullout_series(label, run, i))
        .collect();
    pullout_lines(title, lines)
}

/// The pull-out force of general fingers, one line per run (`pullout --vary/--series` on a
/// general design): each run in its own colour, solid on the distal profile or in a power
/// grasp, dashed on the distal end corner (past the tip), its equilibria marked (filled =
/// stable).
pub fn general_pullout_runs_chart(
    title: &str,
    runs: &[(String, &crate::general::pullout::GeneralPullout)],
) -> LineChart {
    let lines = runs
        .iter()
        .enumerate()
        .map(|(i, (label, run))| general_pullout_series(label, run, i))
        .collect();
    pullout_lines(title, lines)
}

/// The pull-out force of a general finger (issue 9, item 4): one curve per kind of contact — the
/// distal profile, the distal end corner (past the tip), several or other phalanges (power) —
/// each over the valid samples of its kind, and the crossings marked.
pub fn general_pullout_chart(
    title: &str,
    run: &crate::general::pullout::GeneralPullout,
) -> LineChart {
    use crate::general::pullout::SampleState;
    let kinds = [
        (SampleState::Profile, "distal profile", Stroke::Solid),
        (
            SampleState::Corner,
            "distal end corner (past the tip)",
            Stroke::Dashed,
        ),
        (
            SampleState::Power,
            "power grasp (other or several contacts)",
            Stroke::Solid,
        ),
    ];
    let series = kinds
        .iter()
        .enumerate()
        .map(|(i, &(state, label, stroke))| Series {
            label: label.to_string(),
            pieces: pieces(
                &run.samples,
                |s| s.state == state && s.violations.is_empty(),
                |s| (s.y, s.relaxed.force),
            ),
            dashed_pieces: Vec::new(),
            stroke,
            color: i,
        })
        .filter(|s| !s.pieces.is_empty())
        .collect();
    LineChart {
        title: title.to_string(),
        x_label: "Object position Yobj [mm]".to_string(),
        y_label: "Pull-out force Fobj,y = dV*/dY [N]".to_string(),
        series,
        markers: run
            .crossings
            .iter()
            .map(|c| Marker {
                x: c.y,
                y: 0.0,
                filled: c.stable,
                color: 0,
            })
            .collect(),
        zero_line: true,
        marker_note: Some("equilibrium: filled = stable, open = unstable".to_string()),
    }
}

/// Landscape axes fitted to a design (for `landscape` when the user gives none): Yobj and θ1
/// spanning every pinching equilibrium (Eqs. 9-11, 13) with a margin (at least 7.5 mm and 0.1 rad below,
/// 0.2 rad above where the energy rises towards the open finger), rounded outwards to 5 mm and
/// 0.05 rad, with `points` points along each axis. Without any equilibrium: Fig. 5's axes.
pub fn landscape_axes(f: &Design, points: usize) -> LandscapeOptions {
    // The equilibria that pinch the object: those facing away (the finger folded past it)
    // would stretch the axes far from where a grasp can be.
    use crate::finger::equilibrium::{Facing, find_equilibria};
    let eqs: Vec<_> = find_equilibria(f)
        .into_iter()
        .filter(|e| e.facing == Facing::Pinch)
        .collect();
    let fallback = LandscapeOptions {
        y_points: points,
        theta1_points: points,
        ..LandscapeOptions::default()
    };
    if eqs.is_empty() {
        return fallback;
    }
    let span = |v: &mut dyn Iterator<Item = f64>| {
        v.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
            (a.min(x), b.max(x))
        })
    };
    let (y0, y1) = span(&mut eqs.iter().map(|e| e.y));
    let (t0, t1) = span(&mut eqs.iter().map(|e| e.theta1));
    let pad_y = (0.25 * (y1 - y0)).max(7.5);
    let (pad_lo, pad_hi) = ((0.3 * (t1 - t0)).max(0.1), (0.6 * (t1 - t0)).max(0.2));
    let down = |v: f64, step: f64| (v / step).floor() * step;
    let up = |v: f64, step: f64| (v / step).ceil() * step;
    LandscapeOptions {
        y_from: down(y0 - pad_y, 5.0),
        y_to: up(y1 + pad_y, 5.0),
        y_points: points,
        theta1_from: down(t0 - pad_lo, 0.05).max(0.0),
        theta1_to: up(t1 + pad_hi, 0.05).min(std::f64::consts::PI),
        theta1_points: points,
    }
}

/// The landscape's grid: `y` and `theta1` as `FROM:TO[:N]` texts (the `--y` and `--theta1`
/// options, named in their errors), each axis not given fitted to the design
/// ([`landscape_axes`], 201 points).
pub fn landscape_grid(
    f: &Design,
    y: Option<&str>,
    theta1: Option<&str>,
) -> crate::error::Result<LandscapeOptions> {
    use crate::numerics::range::{GridRange, parse_named};
    let fitted = landscape_axes(f, 201);
    let y = match y {
        Some(text) => parse_named("--y", text, &["y", "Yobj"], 201)?,
        None => GridRange {
            from: fitted.y_from,
            to: fitted.y_to,
            points: fitted.y_points,
        },
    };
    let t = match theta1 {
        Some(text) => parse_named("--theta1", text, &["theta1"], 201)?,
        None => GridRange {
            from: fitted.theta1_from,
            to: fitted.theta1_to,
            points: fitted.theta1_points,
        },
    };
    Ok(LandscapeOptions {
        y_from: y.from,
        y_to: y.to,
        y_points: y.points,
        theta1_from: t.from,
        theta1_to: t.to,
        theta1_points: t.points,
    })
}

/// The energy landscape as a contour plot (Figs. 5, 6): labelled isolines of V, the region the
/// mechanical limit excludes shaded, its lower bound on θ1 (solid where Eq. 13 holds,
/// dash-dotted where it fails), the minimum-energy path dashed and the equilibria marked.
pub fn landscape_contour(title: &str, l: &Landscape) -> ContourChart {
    let (lo, hi) = finite_range(&l.energy);
    let mut overlays = Vec::new();
    if !l.bound.is_empty() {
        overlays.push(Series {
            label: "lower limit of θ1 (mechanical limit); dotted: Eq. 13 fails".to_string(),
            pieces: pieces(&l.bound, |b| b.presses, |b| (b.y, b.theta1)),
            dashed_pieces: pieces(&l.bound, |b| !b.presses, |b| (b.y, b.theta1)),
            stroke: Stroke::Solid,
            color: 1,
        });
    }
    let o = &l.options;
    let inside =
        |y: f64, t: f64| y >= o.y_from && y <= o.y_to && t >= o.theta1_from && t <= o.theta1_to;
    let path: Vec<(f64, f64)> = l
        .path
        .iter()
        .copied()
        .filter(|&(y, t)| inside(y, t))
        .collect();
    if !path.is_empty() {
        overlays.push(Series {
            label: "θ1 along the pull-out path".to_string(),
            pieces: vec![path],
            dashed_pieces: Vec::new(),
            stroke: Stroke::Dashed,
            color: 7,
        });
    }
    let markers = l
        .equilibria
        .iter()
        .filter(|e| inside(e.y, e.theta1))
        .map(|e| Marker {
            x: e.y,
            y: e.theta1,
            filled: e.stable(),
            color: 0,
        })
        .collect();
    let shade = (!l.bound.is_empty()).then(|| {
        (
            l.beyond_limit.clone(),
            "excluded by the mechanical limit".to_string(),
        )
    });
    ContourChart {
        title: title.to_string(),
        x_label: "Object position Yobj [mm]".to_string(),
        y_label: "Angle of proximal phalanx θ1 [rad]".to_string(),
        xs: o.ys(),
        ys: o.theta1s(),
        values: l.energy.clone(),
        levels: {
            // Round levels over the whole range, and finer ones near the bottom where the
            // basins of the equilibria are.
            let mut v = nice_levels(lo, hi, 20);
            v.extend(nice_levels(lo, lo + 0.12 * (hi - lo), 5));
            v.sort_by(f64::total_cmp);
            v.dedup_by(|a, b| (*a - *b).abs() < 1e-9 * (1.0 + b.abs()));
            v
        },
        shade,
        overlays,
        markers,
        marker_note: Some("equilibrium: filled = stable, open = unstable".to_string()),
    }
}

fn finite_range(v: &[f64]) -> (f64, f64) {
    v.iter()
        .filter(|x| x.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
            (a.min(x), b.max(x))
        })
}

/// The energy landscape as a 3-D surface (Fig. 4), on at most 60 × 60 of the grid's points, with
/// the minimum-energy path on it and the equilibria marked.
pub fn landscape_surface(title: &str, l: &Landscape, f: &Design) -> SurfaceChart {
    let o = &l.options;
    let (xs, ys) = (o.ys(), o.theta1s());
    let pick = |n: usize| -> Vec<usize> {
        let k = n.div_ceil(60).max(1);
        let mut idx: Vec<usize> = (0..n).step_by(k).collect();
        if idx.last() != Some(&(n - 1)) {
            idx.push(n - 1);
        }
        idx
    };
    let (ix, iy) = (pick(xs.len()), pick(ys.len()));
    let values = iy
        .iter()
        .flat_map(|&j| ix.iter().map(move |&i| (i, j)))
        .map(|(i, j)| l.energy[l.index(i, j)])
        .collect();
    let inside =
        |y: f64, t: f64| y >= o.y_from && y <= o.y_to && t >= o.theta1_from && t <= o.theta1_to;
    let path = l
        .path
        .iter()
        .filter(|&&(y, t)| inside(y, t))
        .filter_map(|&(y, t)| Some((y, t, crate::finger::energy::free_energy(f, t, 0.0, y)?)))
        .collect();
    let points = l
        .equilibria
        .iter()
        .filter(|e| inside(e.y, e.theta1))
        .map(|e| {
            (
                e.y,
                e.theta1,
                crate::finger::energy::potential(f, e.theta1, e.theta2),
                e.stable(),
            )
        })
        .collect();
    SurfaceChart {
        title: title.to_string(),
        x_label: "Yobj [mm]".to_string(),
        y_label: "θ1 [rad]".to_string(),
        z_label: "V [N·mm]".to_string(),
        xs: ix.iter().map(|&i| xs[i]).collect(),
        ys: iy.iter().map(|&j| ys[j]).collect(),
        values,
        path: Some((path, "θ1 along the pull-out path".to_string())),
        points,
    }
}

/// The bounds of a parameter against another for each object (Figs. 11, 12): the upper end of
/// each interval solid, the lower end dashed, one colour per object; where an interval only
/// reaches the end of the scanned range, that end is drawn grey and named as such.
pub fn limits_chart(
    title: &str,
    param: &str,
    over: &str,
    rows: &[crate::analyses::limits::Row],
) -> LineChart {
    let mut objects: Vec<f64> = rows.iter().map(|r| r.robj).collect();
    objects.dedup_by(|a, b| same(*a, *b));
    let mut series = Vec::new();
    let mut scan_ends = Vec::new();
    for (c, &robj) in objects.iter().enumerate() {
        let mine: Vec<(f64, &[Interval])> = rows
            .iter()
            .filter(|r| same(r.robj, robj))
            .map(|r| (r.over, r.intervals.as_slice()))
            .collect();
        let (limits, ends) = interval_series(&mine, |end| format!("Robj={robj} {end} limit"), c);
        series.extend(limits);
        scan_ends.extend(ends);
    }
    series.extend(scan_end_series(scan_ends));
    LineChart {
        title: title.to_string(),
        x_label: over.to_string(),
        y_label: param.to_string(),
        series,
        markers: Vec::new(),
        zero_line: false,
        marker_note: None,
    }
}

/// The ends of feasible intervals along an abscissa as two series: the upper ends solid, the
/// lower ends dashed, each interval index its own pieces (broken where a row has fewer). An end
/// that is only the end of the scanned range ([`EndReason::RangeEnd`]) is not a limit: it is
/// left out of these series and returned apart, as pieces of its own.
#[allow(clippy::type_complexity)]
fn interval_series(
    rows: &[(f64, &[Interval])],
    label: impl Fn(&str) -> String,
    color: usize,
) -> (Vec<Series>, Vec<Vec<(f64, f64)>>) {
    let most = rows.iter().map(|r| r.1.len()).max().unwrap_or(0);
    let mut series = Vec::new();
    let mut scan_ends = Vec::new();
    for (end, stroke) in [("upper", Stroke::Solid), ("lower", Stroke::Dashed)] {
        let mut all = Vec::new();
        for k in 0..most {
            let value = |r: &(f64, &[Interval])| {
                r.1.get(k).map(|i| {
                    if end == "upper" {
                        (i.upper, i.upper_reason)
                    } else {
                        (i.lower, i.lower_reason)
                    }
                })
            };
            let point = |r: &(f64, &[Interval])| (r.0, value(r).map_or(f64::NAN, |v| v.0));
            all.extend(pieces(
                rows,
                |r| value(r).is_some_and(|v| v.1 != EndReason::RangeEnd),
                point,
            ));
            scan_ends.extend(pieces(
                rows,
                |r| value(r).is_some_and(|v| v.1 == EndReason::RangeEnd),
                point,
            ));
        }
        if !all.is_empty() {
            series.push(Series {
                label: label(end),
                pieces: all,
                dashed_pieces: Vec::new(),
                stroke,
                color,
            });
        }
    }
    (series, scan_ends)
}

/// The grey series of the ends of the scanned range (not limits), if any.
fn scan_end_series(scan_ends: Vec<Vec<(f64, f64)>>) -> Option<Series> {
    (!scan_ends.is_empty()).then(|| Series {
        label: "end of the scanned range (not a limit)".to_string(),
        pieces: scan_ends,
        dashed_pieces: Vec::new(),
        stroke: Stroke::Dashed,
        color: 7,
    })
}

/// A parameter's axis label with its unit, e.g. `Curvature of the distal phalanx Rph [mm]`.
pub fn axis_label(p: Param) -> String {
    use crate::finger::design::Param::*;
    let what = match p {
        Rph => "Curvature of the distal phalanx Rph",
        Theta2Ml => "Angle of the mechanical limit θ2ML",
        Theta20 => "Initial angle of the spring θ20",
        K => "Spring stiffness K",
        R1 => "Proximal pulley radius r1",
        R2 => "Distal pulley radius r2",
        L0 => "Half palm width L0",
        L1 => "Proximal phalanx length L1",
        L2 => "Distal phalanx length L2",
        D => "Distal thickness d",
        Fa => "Cable tension Fa",
        Robj => "Object radius Robj",
        Ratio => "Pulley ratio r2/r1",
    };
    format!("{what} [{}]", p.unit())
}

/// The stable equilibrium position against the swept parameter (Fig. 10): one colour per
/// object, solid for the first design series and dashed for the others.
pub fn sweep_chart(
    title: &str,
    over: &str,
    rows: &[crate::analyses::sweep::SweepRow],
) -> LineChart {
    let mut keys: Vec<(String, f64)> = Vec::new();
    for r in rows {
        if !keys.iter().any(|(s, o)| *s == r.series && same(*o, r.robj)) {
            keys.push((r.series.clone(), r.robj));
        }
    }
    let mut series_names: Vec<&str> = Vec::new();
    let mut objects: Vec<f64> = Vec::new();
    for (s, o) in &keys {
        if !series_names.contains(&s.as_str()) {
            series_names.push(s);
        }
        if !objects.iter().any(|x| same(*x, *o)) {
            objects.push(*o);
        }
    }
    let series = keys
        .iter()
        .map(|(s, o)| {
            let mine: Vec<&crate::analyses::sweep::SweepRow> = rows
                .iter()
                .filter(|r| r.series == *s && same(r.robj, *o))
                .collect();
            let si = series_names.iter().position(|n| n == s).unwrap_or(0);
            let label = if s.is_empty() {
                format!("Robj={o}")
            } else {
                format!("Robj={o}, {s}")
            };
            Series {
                label,
                pieces: pieces(
                    &mine,
                    |r| r.grasp_y().is_some(),
                    |r| (r.over, r.grasp_y().unwrap_or(f64::NAN)),
                ),
                dashed_pieces: Vec::new(),
                stroke: if si == 0 {
                    Stroke::Solid
                } else {
                    Stroke::DashedRings
                },
                color: objects.iter().position(|x| same(*x, *o)).unwrap_or(0),
            }
        })
        .collect();
    LineChart {
        title: title.to_string(),
        x_label: over.to_string(),
        y_label: "Stable equilibrium position Yobj [mm]".to_string(),
        series,
        markers: Vec::new(),
        zero_line: false,
        marker_note: None,
    }
}

/// The design region for a range of objects: the common interval's bounds and the
/// recommended design.
pub fn synthesis_chart(
    title: &str,
    x_label: &str,
    y_label: &str,
    s: &crate::analyses::synthesis::Synthesis,
) -> LineChart {
    let bands: Vec<(f64, &[Interval])> = s
        .bands
        .iter()
        .map(|b| (b.x, b.intervals.as_slice()))
        .collect();
    let (mut series, scan_ends) =
        interval_series(&bands, |end| format!("{end} limit for every object"), 0);
    series.extend(scan_end_series(scan_ends));
    let markers = s
        .recommended
        .iter()
        .map(|r| Marker {
            x: r.x,
            y: r.y,
            filled: true,
            color: 1,
        })
        .collect();
    LineChart {
        title: title.to_string(),
        x_label: x_label.to_string(),
        y_label: y_label.to_string(),
        series,
        markers,
        zero_line: false,
        marker_note: s
            .recommended
            .map(|_| "recommended design (largest margin)".to_string()),
    }
}

/// The colours of a design map's classes, in [`CellClass::ALL`] order: stable precision grasp
/// green, unstable only orange, no valid equilibrium purple, no equilibrium light grey, invalid
/// design dark grey.
pub const CLASS_COLORS: [RGBColor; 5] = [
    RGBColor(0, 150, 60),
    RGBColor(230, 140, 0),
    RGBColor(150, 60, 170),
    RGBColor(200, 200, 200),
    RGBColor(60, 60, 60),
];

/// The design map of `map --plot`: every cell of the grid of `opts` coloured by its class.
pub fn map_chart(opts: &MapOptions, cells: &[Cell]) -> ClassMap {
    let index = |c: CellClass| CellClass::ALL.iter().position(|k| *k == c).unwrap_or(0);
    ClassMap {
        title: "Design map: precision grasp of the object".to_string(),
        x_label: axis_label(opts.x.0),
        y_label: axis_label(opts.y.0),
        xs: opts.x.1.values(),
        ys: opts.y.1.values(),
        classes: cells.iter().map(|c| index(c.class)).collect(),
        legend: CellClass::ALL
            .iter()
            .zip(CLASS_COLORS)
            .map(|(c, col)| (c.name().replace('_', " "), col))
            .collect(),
    }
}

/// Bands of a metric map: stable cells in six equal bands between the metric's smallest and
/// largest value, light to dark.
const METRIC_COLORS: [RGBColor; 6] = [
    RGBColor(255, 237, 160),
    RGBColor(199, 233, 180),
    RGBColor(127, 205, 187),
    RGBColor(65, 182, 196),
    RGBColor(34, 94, 168),
    RGBColor(12, 44, 132),
];

/// What one cell of a map coloured by a metric shows: a grasp's value (`None` or not finite
/// where it has none), or the index of a class of the other legend entries.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Graded {
    /// A cell with a grasp and its metric.
    Value(Option<f64>),
    /// A cell of another class: its index into the other legend entries.
    Other(usize),
}

/// A design map coloured by `metric` ([`metric_map_chart`], [`general_metric_map_chart`]): the
/// graded cells in six equal bands between the metric's smallest and largest finite value,
/// the other cells in the colours of `others` (legend text and colour), a graded cell without a
/// finite value in `others[fallback]`. The one band rule of the paper form's and the general
/// form's maps.
pub fn graded_map(
    title: String,
    (x_label, y_label): (String, String),
    (xs, ys): (Vec<f64>, Vec<f64>),
    cells: &[Graded],
    metric: Metric,
    others: Vec<(String, RGBColor)>,
    fallback: usize,
) -> ClassMap {
    let values: Vec<f64> = cells
        .iter()
        .filter_map(|c| match c {
            Graded::Value(v) => *v,
            Graded::Other(_) => None,
        })
        .filter(|v| v.is_finite())
        .collect();
    let lo = values.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let bands = METRIC_COLORS.len();
    let width = if hi > lo {
        (hi - lo) / bands as f64
    } else {
        1.0
    };
    let band = |v: f64| (((v - lo) / width) as usize).min(bands - 1);
    let mut legend: Vec<(String, RGBColor)> = (0..bands)
        .map(|k| {
            let (a, b) = (lo + width * k as f64, lo + width * (k + 1) as f64);
            (
                format!(
                    "{} {a:.3}-{b:.3} {}",
                    metric.name().replace('_', " "),
                    metric.unit()
                ),
                METRIC_COLORS[k],
            )
        })
        .collect();
    legend.extend(others);
    ClassMap {
        title,
        x_label,
        y_label,
        xs,
        ys,
        classes: cells
            .iter()
            .map(|c| match *c {
                Graded::Value(Some(v)) if v.is_finite() => band(v),
                Graded::Value(_) => bands + fallback,
                Graded::Other(k) => bands + k,
            })
            .collect(),
        legend,
    }
}

/// The map coloured by `metric`: its value in bands over the stable cells, the other classes in
/// their usual colours.
pub fn metric_map_chart(opts: &MapOptions, cells: &[Cell], metric: Metric) -> ClassMap {
    // The other legend entries: every class but the stable one.
    let other = |c: CellClass| CellClass::ALL.iter().position(|k| *k == c).unwrap_or(1) - 1;
    let graded: Vec<Graded> = cells
        .iter()
        .map(|c| match c.class {
            CellClass::Stable => Graded::Value(c.metric),
            k => Graded::Other(other(k)),
        })
        .collect();
    graded_map(
        format!(
            "Design map coloured by {} [{}]",
            metric.name().replace('_', " "),
            metric.unit()
        ),
        (axis_label(opts.x.0), axis_label(opts.y.0)),
        (opts.x.1.values(), opts.y.1.values()),
        &graded,
        metric,
        CellClass::ALL
            .iter()
            .zip(CLASS_COLORS)
            .skip(1)
            .map(|(c, col)| (c.name().replace('_', " "), col))
            .collect(),
        other(CellClass::NoValid),
    )
}

// ---- scans of a general design (issue 9, item 5) ---------------------------------------------

/// The colours of [`GeneralClass::ALL`]: the precision grasp green as on the paper's maps, the
/// power grasp blue, the rest as there.
pub const GENERAL_CLASS_COLORS: [RGBColor; 6] = [
    CLASS_COLORS[0],
    RGBColor(40, 110, 200),
    CLASS_COLORS[1],
    CLASS_COLORS[2],
    CLASS_COLORS[3],
    CLASS_COLORS[4],
];

/// The design map of `map --plot` for a general design.
pub fn general_map_chart(opts: &GeneralMapOptions, cells: &[GeneralCell]) -> ClassMap {
    let index = |c: GeneralClass| GeneralClass::ALL.iter().position(|k| *k == c).unwrap_or(0);
    ClassMap {
        title: "Design map: stable grasp of the object (general finger)".to_string(),
        x_label: opts.x.0.label(),
        y_label: opts.y.0.label(),
        xs: opts.x.1.values(),
        ys: opts.y.1.values(),
        classes: cells.iter().map(|c| index(c.class)).collect(),
        legend: GeneralClass::ALL
            .iter()
            .zip(GENERAL_CLASS_COLORS)
            .map(|(c, col)| (c.name().replace('_', " "), col))
            .collect(),
    }
}

/// The design map of `map --metric M --plot` for a general design: the cells with a grasp
/// (precision or power) coloured by its metric in bands ([`graded_map`]), the other classes in
/// their colours; axes labelled with the paths and their units.
pub fn general_metric_map_chart(
    opts: &GeneralMapOptions,
    cells: &[GeneralCell],
    metric: Metric,
) -> ClassMap {
    // The other legend entries: the classes without a grasp.
    let others: Vec<(GeneralClass, RGBColor)> = GeneralClass::ALL
        .iter()
        .copied()
        .zip(GENERAL_CLASS_COLORS)
        .filter(|(c, _)| !matches!(c, GeneralClass::Precision | GeneralClass::Power))
        .collect();
    let other = |c: GeneralClass| others.iter().position(|o| o.0 == c).unwrap_or(0);
    let graded: Vec<Graded> = cells
        .iter()
        .map(|c| match c.class {
            GeneralClass::Precision | GeneralClass::Power => Graded::Value(c.metric.flatten()),
            k => Graded::Other(other(k)),
        })
        .collect();
    graded_map(
        format!(
            "Design map coloured by {} [{}] (general finger)",
            metric.name().replace('_', " "),
            metric.unit()
        ),
        (opts.x.0.label(), opts.y.0.label()),
        (opts.x.1.values(), opts.y.1.values()),
        &graded,
        metric,
        others
            .iter()
            .map(|(c, col)| (c.name().replace('_', " "), *col))
            .collect(),
        other(GeneralClass::NoValid),
    )
}

/// `limits --metric M --plot` for a general design, the metric's panel: its value at the
/// midpoint of each feasible interval against the abscissa, one line per object and interval
/// (numbered from the lowest), broken where a row has no such interval or its midpoint no grasp.
pub fn general_limits_metric_chart(
    opts: &GeneralLimitsOptions,
    rows: &[GeneralLimitsRow],
    values: &[Vec<Option<f64>>],
    metric: Metric,
) -> LineChart {
    let objects = distinct(rows.iter().map(|r| r.robj));
    let most = rows.iter().map(|r| r.intervals.len()).max().unwrap_or(0);
    let mut series = Vec::new();
    for (c, &robj) in objects.iter().enumerate() {
        for n in 0..most {
            let points: Vec<Option<(f64, f64)>> = rows
                .iter()
                .zip(values)
                .filter(|(r, _)| same(r.robj, robj))
                .map(|(r, v)| {
                    v.get(n)
                        .copied()
                        .flatten()
                        .filter(|x| x.is_finite())
                        .map(|x| (r.over, x))
                })
                .collect();
            let mut pieces: Vec<Vec<(f64, f64)>> = Vec::new();
            let mut run: Vec<(f64, f64)> = Vec::new();
            for p in points {
                match p {
                    Some(p) => run.push(p),
                    None if !run.is_empty() => pieces.push(std::mem::take(&mut run)),
                    None => {}
                }
            }
            if !run.is_empty() {
                pieces.push(run);
            }
            if pieces.is_empty() {
                continue;
            }
            let label = if most > 1 {
                format!("Robj={robj}, interval {}", n + 1)
            } else {
                format!("Robj={robj}")
            };
            series.push(Series {
                label,
                pieces,
                dashed_pieces: Vec::new(),
                stroke: if n == 0 {
                    Stroke::Solid
                } else {
                    Stroke::Dashed
                },
                color: c,
            });
        }
    }
    LineChart {
        title: format!(
            "{} at the middle of the feasible intervals of {}",
            metric.name().replace('_', " "),
            opts.param.0.path()
        ),
        x_label: opts.over.0.label(),
        y_label: format!("{} [{}]", metric.name().replace('_', " "), metric.unit()),
        series,
        markers: Vec::new(),
        zero_line: false,
        marker_note: None,
    }
}

/// The design region of `design --objective holding_force --plot` for a general design:
/// [`general_synthesis_chart`]'s region with the holding-force recommendation marked instead of
/// the margin's.
pub fn general_holding_synthesis_chart(
    opts: &GeneralLimitsOptions,
    s: &crate::general::scan::GeneralSynthesis,
    recommended: Option<
        &crate::analyses::synthesis::HoldingRecommendation<crate::general::scan::GeneralInterval>,
    >,
) -> LineChart {
    let mut chart = general_synthesis_chart(opts, s);
    chart.markers = recommended
        .iter()
        .map(|r| Marker {
            x: r.x,
            y: r.y,
            filled: true,
            color: 1,
        })
        .collect();
    chart.marker_note =
        recommended.map(|_| "recommended design (largest smallest holding force)".to_string());
    chart
}

/// The distinct object radii, in order of appearance.
fn distinct(radii: impl Iterator<Item = f64>) -> Vec<f64> {
    let mut objects: Vec<f64> = Vec::new();
    for r in radii {
        if !objects.iter().any(|o| same(*o, r)) {
            objects.push(r);
        }
    }
    objects
}

/// The stable grasp's position against the swept value, one line per object: solid where the
/// grasp is a precision grasp, dashed where it is a power grasp.
pub fn general_sweep_chart(over: &GeneralParam, rows: &[GeneralSweepRow]) -> LineChart {
    // One colour per (series, object) line, in the order of the rows.
    let mut keys: Vec<(&str, f64)> = Vec::new();
    for r in rows {
        if !keys.iter().any(|(s, o)| *s == r.series && same(*o, r.robj)) {
            keys.push((&r.series, r.robj));
        }
    }
    let mut series = Vec::new();
    for (c, &(name, robj)) in keys.iter().enumerate() {
        let mine: Vec<&GeneralSweepRow> = rows
            .iter()
            .filter(|r| r.series == name && same(r.robj, robj))
            .collect();
        let line = if name.is_empty() {
            format!("Robj={robj}")
        } else {
            format!("Robj={robj}, {name}")
        };
        let of = |class: GeneralClass| {
            pieces(
                &mine,
                |r| r.outcome.class == class,
                |r| (r.value, r.outcome.grasp_y().unwrap_or(f64::NAN)),
            )
        };
        series.push(Series {
            label: format!("{line} precision"),
            pieces: of(GeneralClass::Precision),
            dashed_pieces: Vec::new(),
            stroke: Stroke::Solid,
            color: c,
        });
        let power = of(GeneralClass::Power);
        if !power.is_empty() {
            series.push(Series {
                label: format!("{line} power"),
                pieces: power,
                dashed_pieces: Vec::new(),
                stroke: Stroke::Dashed,
                color: c,
            });
        }
    }
    LineChart {
        title: format!("Stable grasp position against {}", over.path()),
        x_label: over.label(),
        y_label: "Object position Y [mm]".to_string(),
        series,
        markers: Vec::new(),
        zero_line: false,
        marker_note: None,
    }
}

/// The ends of general feasible intervals along an abscissa, upper solid and lower dashed, each
/// interval index its own pieces; ends that are only the scan's end left out.
fn general_interval_series(
    rows: &[(f64, &[crate::general::scan::GeneralInterval])],
    label: impl Fn(&str) -> String,
    color: usize,
) -> Vec<Series> {
    let most = rows.iter().map(|r| r.1.len()).max().unwrap_or(0);
    let mut series = Vec::new();
    for (end, stroke) in [("upper", Stroke::Solid), ("lower", Stroke::Dashed)] {
        let mut all = Vec::new();
        for k in 0..most {
            let value = |r: &(f64, &[crate::general::scan::GeneralInterval])| {
                r.1.get(k).map(|i| {
                    if end == "upper" {
                        (i.upper, i.upper_reason == "range_end")
                    } else {
                        (i.lower, i.lower_reason == "range_end")
                    }
                })
            };
            all.extend(pieces(
                rows,
                |r| value(r).is_some_and(|v| !v.1),
                |r| (r.0, value(r).map_or(f64::NAN, |v| v.0)),
            ));
        }
        series.push(Series {
            label: label(end),
            pieces: all,
            dashed_pieces: Vec::new(),
            stroke,
            color,
        });
    }
    series
}

/// The ends of the feasible intervals against the abscissa, one colour per object: upper ends
/// solid, lower ends dashed; ends that are only the scan's end left out.
pub fn general_limits_chart(opts: &GeneralLimitsOptions, rows: &[GeneralLimitsRow]) -> LineChart {
    let objects = distinct(rows.iter().map(|r| r.robj));
    let mut series = Vec::new();
    for (c, &robj) in objects.iter().enumerate() {
        let mine: Vec<(f64, &[crate::general::scan::GeneralInterval])> = rows
            .iter()
            .filter(|r| same(r.robj, robj))
            .map(|r| (r.over, r.intervals.as_slice()))
            .collect();
        series.extend(general_interval_series(
            &mine,
            |end| format!("Robj={robj} {end} limit"),
            c,
        ));
    }
    LineChart {
        title: format!(
            "Limits of {} for a stable grasp against {}",
            opts.param.0.path(),
            opts.over.0.path()
        ),
        x_label: opts.over.0.label(),
        y_label: opts.param.0.label(),
        series,
        markers: Vec::new(),
        zero_line: false,
        marker_note: None,
    }
}

/// The design region of a general finger (`design --plot`): the common interval's ends against
/// the abscissa and the recommended design marked.
pub fn general_synthesis_chart(
    opts: &GeneralLimitsOptions,
    s: &crate::general::scan::GeneralSynthesis,
) -> LineChart {
    let bands: Vec<(f64, &[crate::general::scan::GeneralInterval])> = s
        .bands
        .iter()
        .map(|b| (b.x, b.intervals.as_slice()))
        .collect();
    let objects: Vec<String> = opts.objects.iter().map(|o| o.0.to_string()).collect();
    LineChart {
        title: format!(
            "Designs holding every object (Robj {} mm)",
            objects.join(", ")
        ),
        x_label: opts.over.0.label(),
        y_label: opts.param.0.label(),
        series: general_interval_series(&bands, |end| format!("{end} limit for every object"), 0),
        markers: s
            .recommended
            .iter()
            .map(|r| Marker {
                x: r.x,
                y: r.y,
                filled: true,
                color: 1,
            })
            .collect(),
        zero_line: false,
        marker_note: s
            .recommended
            .as_ref()
            .map(|_| "recommended design (largest margin)".to_string()),
    }
}

/// The pull-out curves of several designs on one chart (`compare --plot`): each design in its
/// own colour (`runs`: its name, its colour index into [`crate::output::plot::PALETTE`], its
/// curve, of the paper's finger or a general one), its equilibria marked in that colour
/// (filled = stable: the grasp).
pub fn compare_pullout_chart(
    title: &str,
    runs: &[(String, usize, &crate::analyses::compare::Curve)],
) -> LineChart {
    use crate::analyses::compare::Curve;
    let lines = runs
        .iter()
        .map(|(label, color, curve)| match curve {
            Curve::Paper(p) => pullout_series(label, p, *color),
            Curve::General(g) => general_pullout_series(label, g, *color),
        })
        .collect();
    pullout_lines(title, lines)
}

/// Panels (complete SVG documents) laid out in rows, each row's panels side by side, as one
/// SVG document: each panel is nested at its place, its clip path renamed so that the ids stay
/// unique.
pub fn tile_svg(rows: &[Vec<String>]) -> crate::error::Result<String> {
    let size = |svg: &str| -> Option<(f64, f64)> {
        let attr = |name: &str| -> Option<f64> {
            let head = &svg[svg.find("<svg")?..];
            let head = &head[..head.find('>')?];
            let at = head.find(&format!(" {name}=\""))? + name.len() + 3;
            head[at..].split('"').next()?.parse().ok()
        };
        Some((attr("width")?, attr("height")?))
    };
    let mut body = String::new();
    let (mut width, mut y, mut k) = (0.0f64, 0.0f64, 0usize);
    for row in rows {
        let (mut x, mut height) = (0.0f64, 0.0f64);
        for panel in row {
            let (w, h) = size(panel).ok_or_else(|| crate::error::Error::Plot {
                message: "a panel of the figure has no size".into(),
            })?;
            let start = panel.find("<svg").unwrap_or(0);
            let inner = panel[start + 4..]
                .replace("\"plot-area\"", &format!("\"plot-area-{k}\""))
                .replace("#plot-area)", &format!("#plot-area-{k})"));
            body.push_str(&format!("<svg x=\"{x}\" y=\"{y}\"{inner}"));
            if !body.ends_with('\n') {
                body.push('\n');
            }
            (x, height, k) = (x + w, height.max(h), k + 1);
        }
        (width, y) = (width.max(x), y + height);
    }
    Ok(format!(
        "<svg width=\"{width}\" height=\"{y}\" viewBox=\"0 0 {width} {y}\" xmlns=\"http://www.w3.org/2000/svg\">\n<rect x=\"0\" y=\"0\" width=\"{width}\" height=\"{y}\" fill=\"#FFFFFF\"/>\n{body}</svg>\n"
    ))
}

/// The figure of `compare --plot`: one row per object, its pull-out curves of every design
/// ([`compare_pullout_chart`]) beside the drawing of their fingers at their grasps overlaid in
/// the same colours ([`crate::output::draw::overlay_svg`]). `curves[object]` holds the curves
/// of the designs valid at that object, in the designs' order.
pub fn compare_figure(
    names: &[String],
    designs: &[crate::analyses::compare::Compared],
    objects: &[f64],
    cases: &[Vec<crate::analyses::compare::Case>],
    curves: &[Vec<crate::analyses::compare::Curve>],
) -> crate::error::Result<String> {
    use crate::analyses::compare::{Case, Compared, Curve, GraspRef};
    use crate::output::draw::{OverlayFinger, OverlayPose, overlay_svg};
    use crate::output::plot::line_chart_svg;
    // The caption lists the paper-form designs' values (a general design has its own file).
    let all: Vec<&Design> = designs.iter().filter_map(Compared::paper).collect();
    let mut rows = Vec::new();
    for ((robj, row), runs) in objects.iter().zip(cases).zip(curves) {
        let valid: Vec<usize> = (0..row.len())
            .filter(|&k| !matches!(row[k], Case::Invalid(_)))
            .collect();
        let labelled: Vec<(String, usize, &Curve)> = valid
            .iter()
            .zip(runs)
            .map(|(&k, p)| (names[k].clone(), k, p))
            .collect();
        let what = format!("Pull-out force of the compared designs, Robj {robj} mm");
        let title = figure_title(&what, &all, &[Param::Robj]);
        let chart = line_chart_svg(&compare_pullout_chart(&title, &labelled))?;
        let fingers: Vec<OverlayFinger> = row
            .iter()
            .enumerate()
            .map(|(k, c)| match c {
                Case::Valid {
                    design, verdict, ..
                } => OverlayFinger {
                    label: &names[k],
                    pose: OverlayPose::Paper {
                        design,
                        grasp: c.grasp().map(|g| &g.equilibrium),
                    },
                    note: format!(
                        "no stable grasp ({})",
                        verdict.reason.map_or("unstable", |r| r.name())
                    ),
                    color: k,
                },
                Case::General { design, class, .. } => OverlayFinger {
                    label: &names[k],
                    pose: OverlayPose::General {
                        design,
                        grasp: match c.verdict_grasp() {
                            Some(GraspRef::General(g)) => Some(&g.equilibrium),
                            _ => None,
                        },
                    },
                    note: format!("no stable grasp ({})", class.name()),
                    color: k,
                },
                Case::Invalid(_) => OverlayFinger {
                    label: &names[k],
                    pose: match &designs[k] {
                        Compared::Paper(d) => OverlayPose::Paper {
                            design: d,
                            grasp: None,
                        },
                        Compared::General(g) => OverlayPose::General {
                            design: g,
                            grasp: None,
                        },
                    },
                    note: "invalid design for this object".to_string(),
                    color: k,
                },
            })
            .collect();
        let caption = format!("The designs at their grasps, Robj {robj} mm");
        let drawing = overlay_svg(&caption, &fingers, *robj)?;
        rows.push(vec![chart, drawing]);
    }
    tile_svg(&rows)
}

/// The design region of `design --objective holding_force`: [`synthesis_chart`]'s region with
/// the holding-force recommendation marked instead of the margin's.
pub fn holding_synthesis_chart(
    title: &str,
    x_label: &str,
    y_label: &str,
    s: &crate::analyses::synthesis::Synthesis,
    recommended: Option<&crate::analyses::synthesis::HoldingRecommendation>,
) -> LineChart {
    let mut chart = synthesis_chart(title, x_label, y_label, s);
    chart.markers = recommended
        .iter()
        .map(|r| Marker {
            x: r.x,
            y: r.y,
            filled: true,
            color: 1,
        })
        .collect();
    chart.marker_note =
        recommended.map(|_| "recommended design (largest smallest holding force)".to_string());
    chart
}

/// The polar holding force of gripper grasps (issue 12, item 3) as SVG: one closed curve P(α)
/// per grasp around the object at the origin, axes in N at equal scales, the weakest direction
/// (over all curves) marked by a ray.
pub fn polar_chart(
    title: &str,
    curves: &[(String, &crate::gripper::quality::PolarHolding)],
) -> crate::error::Result<String> {
    use crate::output::plot::{PolarChart, PolarCurve, polar_chart_svg};
    let weakest = curves
        .iter()
        .filter_map(|(_, p)| p.weakest())
        .min_by(|a, b| a.force.total_cmp(&b.force));
    let chart = PolarChart {
        title: title.to_string(),
        unit: "N".to_string(),
        quantity: "holding force P".to_string(),
        curves: curves
            .iter()
            .enumerate()
            .map(|(i, (label, p))| PolarCurve {
                label: label.clone(),
                points: p.directions.iter().map(|d| (d.angle, d.force)).collect(),
                color: if i == 0 { 0 } else { i + 1 },
            })
            .collect(),
        mark: weakest.map(|d| {
            (
                d.angle,
                d.force,
                format!(
                    "weakest: P = {:.3} N at α = {:.0}° ({})",
                    d.force,
                    d.angle.to_degrees(),
                    d.reason.name().replace('_', " ")
                ),
            )
        }),
        origin_label: Some("object at the grasp (origin)".to_string()),
    };
    polar_chart_svg(&chart)
}
