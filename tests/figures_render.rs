//! What a reader sees in the figures, checked on the SVG itself: the title names the design,
//! the legend covers no data, curves have sub-pixel coordinates, the surface has a colour bar,
//! the excluded region is shaded on any grid, drawings are cropped to the finger, and the
//! landscape's default axes hold the design's equilibria.

use stablegrasp::Design;
use stablegrasp::analyses::landscape::try_landscape;
use stablegrasp::analyses::pullout::{Pullout, PulloutOptions, try_pullout};
use stablegrasp::finger::equilibrium::find_equilibria;
use stablegrasp::output::figures::{
    figure_title, landscape_axes, landscape_contour, landscape_surface, pullout_chart,
};
use stablegrasp::output::plot::{
    LineChart, Series, Stroke, contour_chart_svg, line_chart_svg, surface_chart_svg,
};

fn design(sets: &[&str]) -> Design {
    Design::from_sources(None, sets).unwrap()
}

fn parse(svg: &str) -> roxmltree::Document<'_> {
    roxmltree::Document::parse(svg).unwrap_or_else(|e| panic!("not well-formed: {e}"))
}

fn attr(n: roxmltree::Node, name: &str) -> f64 {
    n.attribute(name)
        .unwrap_or_else(|| panic!("{name} missing"))
        .parse()
        .unwrap()
}

fn points(n: roxmltree::Node) -> Vec<(f64, f64)> {
    n.attribute("points")
        .unwrap_or("")
        .split_whitespace()
        .map(|p| {
            let (x, y) = p.split_once(',').unwrap();
            (x.parse().unwrap(), y.parse().unwrap())
        })
        .collect()
}

/// The legend's box (x, y, w, h).
fn legend_box(doc: &roxmltree::Document) -> (f64, f64, f64, f64) {
    let r = doc
        .descendants()
        .find(|n| n.attribute("class") == Some("legend-box"))
        .expect("a legend box");
    (
        attr(r, "x"),
        attr(r, "y"),
        attr(r, "width"),
        attr(r, "height"),
    )
}

/// Points of the data layer: vertices and points every pixel along each polyline, and circle
/// centres, in px.
fn data_points(doc: &roxmltree::Document) -> Vec<(f64, f64)> {
    let layer = doc
        .descendants()
        .find(|n| n.attribute("class") == Some("data"))
        .expect("a data layer");
    let mut out = Vec::new();
    for n in layer.descendants() {
        match n.tag_name().name() {
            "polyline" => {
                let p = points(n);
                for w in p.windows(2) {
                    let steps = ((w[1].0 - w[0].0).hypot(w[1].1 - w[0].1)).ceil().max(1.0);
                    for k in 0..=steps as usize {
                        let t = k as f64 / steps;
                        out.push((
                            w[0].0 + t * (w[1].0 - w[0].0),
                            w[0].1 + t * (w[1].1 - w[0].1),
                        ));
                    }
                }
            }
            "circle" => out.push((attr(n, "cx"), attr(n, "cy"))),
            _ => {}
        }
    }
    out
}

/// The plotting area (x, y, w, h) the data layer is clipped to.
fn plot_area(doc: &roxmltree::Document) -> (f64, f64, f64, f64) {
    let clip = doc
        .descendants()
        .find(|n| n.tag_name().name() == "clipPath")
        .expect("a clip path");
    let r = clip.first_element_child().unwrap();
    (
        attr(r, "x"),
        attr(r, "y"),
        attr(r, "width"),
        attr(r, "height"),
    )
}

fn inside((x, y, w, h): (f64, f64, f64, f64), p: (f64, f64)) -> bool {
    p.0 >= x && p.0 <= x + w && p.1 >= y && p.1 <= y + h
}

fn assert_legend_clear(svg: &str) {
    let doc = parse(svg);
    let b = legend_box(&doc);
    let area = plot_area(&doc);
    let hits: Vec<_> = data_points(&doc)
        .into_iter()
        .filter(|p| inside(area, *p) && inside(b, *p))
        .collect();
    assert!(
        hits.is_empty(),
        "legend {b:?} covers {:?}",
        &hits[..hits.len().min(5)]
    );
}

fn fig7_runs() -> (Vec<Design>, Vec<Pullout>) {
    let designs: Vec<Design> = ["Robj=20", "Robj=40", "Robj=55"]
        .iter()
        .map(|o| design(&[o, "theta2_ml=0.78"]))
        .collect();
    let runs = designs
        .iter()
        .map(|d| try_pullout(d, &PulloutOptions::default()).unwrap())
        .collect();
    (designs, runs)
}

#[test]
fn titles_name_the_shared_design_and_leave_out_what_varies() {
    let (designs, runs) = fig7_runs();
    let refs: Vec<&Design> = designs.iter().collect();
    let labelled: Vec<(String, &Pullout)> = ["Robj=20", "Robj=40", "Robj=55"]
        .iter()
        .map(|s| s.to_string())
        .zip(&runs)
        .collect();
    let svg = line_chart_svg(&pullout_chart(
        &figure_title("Pull-out force", &refs, &[]),
        &labelled,
    ))
    .unwrap();
    let doc = parse(&svg);
    let texts: Vec<&str> = doc.descendants().filter_map(|n| n.text()).collect();
    assert!(texts.contains(&"Pull-out force"), "{texts:?}");
    // The design set above: Rph 140 (default), θ2ML 0.78; Robj varies, so it is not named.
    let caption = texts
        .iter()
        .find(|t| t.starts_with("Rph"))
        .unwrap_or_else(|| panic!("no design line in {texts:?}"));
    assert!(caption.contains("Rph 140 mm"), "{caption}");
    assert!(caption.contains("θ2ML 0.780 rad"), "{caption}");
    assert!(!caption.contains("Robj"), "{caption}");
    // One design: the object is named too.
    let one = figure_title("V", &[&Design::default()], &[]);
    assert!(one.ends_with("Robj 20 mm"), "{one}");
    assert!(one.contains("θ2ML 0.785 rad"), "{one}");
}

#[test]
fn the_legend_covers_no_data_and_moves_away_from_it() {
    let (_, runs) = fig7_runs();
    let labelled: Vec<(String, &Pullout)> = vec![
        ("a".into(), &runs[0]),
        ("b".into(), &runs[1]),
        ("c".into(), &runs[2]),
    ];
    assert_legend_clear(&line_chart_svg(&pullout_chart("Fig. 7", &labelled)).unwrap());
    // Data crowding the upper right: the legend goes elsewhere, and still covers nothing.
    let grid: Vec<(f64, f64)> = (0..=40)
        .flat_map(|i| (0..=40).map(move |j| (0.5 + i as f64 / 80.0, 0.5 + j as f64 / 80.0)))
        .collect();
    let chart = LineChart {
        title: "crowded".into(),
        x_label: "x".into(),
        y_label: "y".into(),
        series: vec![
            Series {
                label: "upper right block".into(),
                pieces: grid.chunks(41).map(|c| c.to_vec()).collect(),
                dashed_pieces: vec![],
                stroke: Stroke::Solid,
                color: 0,
            },
            Series {
                label: "corner".into(),
                pieces: vec![vec![(0.0, 0.0), (0.01, 0.01)]],
                dashed_pieces: vec![],
                stroke: Stroke::Solid,
                color: 1,
            },
        ],
        markers: vec![],
        zero_line: false,
        marker_note: None,
    };
    let svg = line_chart_svg(&chart).unwrap();
    assert_legend_clear(&svg);
    let doc = parse(&svg);
    let (bx, by, _, _) = legend_box(&doc);
    let (ax, ay, aw, ah) = plot_area(&doc);
    assert!(
        bx < ax + 0.5 * aw || by > ay + 0.5 * ah,
        "legend at {bx}, {by} in the crowded upper right"
    );
}

#[test]
fn curves_have_sub_pixel_coordinates() {
    let (_, runs) = fig7_runs();
    let svg = line_chart_svg(&pullout_chart("t", &[("a".into(), &runs[0])])).unwrap();
    let doc = parse(&svg);
    let coords: Vec<f64> = doc
        .descendants()
        .filter(|n| n.tag_name().name() == "polyline")
        .flat_map(points)
        .flat_map(|(x, y)| [x, y])
        .collect();
    assert!(coords.len() > 100);
    let fractional = coords
        .iter()
        .filter(|v| (*v - v.round()).abs() > 0.005)
        .count();
    assert!(
        fractional > coords.len() / 2,
        "{fractional} of {} coordinates are fractional",
        coords.len()
    );
}

#[test]
fn landscape_axes_hold_the_equilibria_of_figs_4_to_6() {
    for sets in [
        vec!["theta2_ml=none"],
        vec![],
        vec!["theta2_ml=none", "K=70", "theta2_0=0.40"],
    ] {
        let f = design(&sets);
        let a = landscape_axes(&f, 51);
        assert!(a.validate().is_ok(), "{sets:?}: {a:?}");
        let eqs: Vec<_> = find_equilibria(&f)
            .into_iter()
            .filter(|e| e.facing == stablegrasp::finger::equilibrium::Facing::Pinch)
            .collect();
        assert!(!eqs.is_empty());
        for e in &eqs {
            assert!(
                e.y > a.y_from + 5.0 && e.y < a.y_to - 5.0,
                "{sets:?}: {e:?} {a:?}"
            );
            assert!(
                e.theta1 > a.theta1_from + 0.05 && e.theta1 < a.theta1_to - 0.05,
                "{sets:?}: {} {a:?}",
                e.theta1
            );
        }
        // Fitted, not the whole range: spans of a figure, not of the model's domain.
        assert!(
            a.y_to - a.y_from <= 70.0 && a.theta1_to - a.theta1_from <= 1.0,
            "{a:?}"
        );
    }
}

#[test]
fn the_excluded_region_is_shaded_on_a_coarse_grid_and_the_legend_stays_clear() {
    let f = Design::default();
    for points in [5, 41] {
        let l = try_landscape(&f, &landscape_axes(&f, points), &|_| {}).unwrap();
        assert!(l.beyond_limit.iter().any(|v| *v > 0.0), "nothing excluded");
        let svg = contour_chart_svg(&landscape_contour("t", &l)).unwrap();
        let doc = parse(&svg);
        let region = doc
            .descendants()
            .find(|n| n.attribute("class") == Some("region"))
            .unwrap_or_else(|| panic!("{points} points: no shaded region"));
        assert!(region.attribute("points").is_some());
        assert_legend_clear(&svg);
    }
}

#[test]
fn the_surface_has_a_colour_bar() {
    let f = design(&["theta2_ml=none"]);
    let l = try_landscape(&f, &landscape_axes(&f, 31), &|_| {}).unwrap();
    let svg = surface_chart_svg(&landscape_surface("t", &l, &f)).unwrap();
    let doc = parse(&svg);
    let width = attr(doc.root_element(), "width");
    // The bar: many thin rectangles of different colours right of the surface.
    let fills: std::collections::BTreeSet<&str> = doc
        .descendants()
        .filter(|n| n.tag_name().name() == "rect")
        .filter(|n| {
            n.attribute("x")
                .and_then(|x| x.parse::<f64>().ok())
                .is_some_and(|x| x > width - 120.0)
        })
        .filter_map(|n| n.attribute("fill"))
        .collect();
    assert!(fills.len() >= 50, "{} colours in the bar", fills.len());
    let labels = doc
        .descendants()
        .filter(|n| n.text().is_some_and(|t| t.trim() == "V [N·mm]"))
        .count();
    assert!(labels >= 2, "the bar names the quantity");
}

#[test]
fn a_drawing_is_cropped_to_the_finger() {
    use stablegrasp::output::draw::{Pose, finger_svg};
    let f = Design::default();
    let e = find_equilibria(&f)
        .into_iter()
        .find(|e| e.is_stable_grasp())
        .unwrap();
    let svg = finger_svg(
        &f,
        &Pose {
            theta1: e.theta1,
            theta2: e.theta2,
            y: e.y,
            contact_force: None,
            caption: "c".into(),
        },
    )
    .unwrap();
    let doc = parse(&svg);
    let view: Vec<f64> = doc
        .root_element()
        .attribute("viewBox")
        .unwrap()
        .split_whitespace()
        .map(|v| v.parse().unwrap())
        .collect();
    // The distal phalanx (the polygons) lies inside the view and fills a good part of it: the
    // finger spans about 160 mm high and 70 mm wide with the object (Table I's L1, L2).
    let poly: Vec<(f64, f64)> = doc
        .descendants()
        .filter(|n| n.tag_name().name() == "polygon")
        .flat_map(points)
        .collect();
    assert!(!poly.is_empty());
    // Drawn at sub-pixel precision: the arcs are smooth.
    let fractional = poly
        .iter()
        .filter(|p| (p.0 - p.0.round()).abs() > 0.005 || (p.1 - p.1.round()).abs() > 0.005)
        .count();
    assert!(
        fractional > poly.len() / 2,
        "{fractional} of {}",
        poly.len()
    );
    for p in &poly {
        assert!(
            p.0 >= view[0]
                && p.0 <= view[0] + view[2]
                && p.1 >= view[1]
                && p.1 <= view[1] + view[3],
            "{p:?} outside {view:?}"
        );
    }
    let (lo, hi) = poly
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
            (a.min(p.1), b.max(p.1))
        });
    assert!(
        hi - lo > 0.25 * view[3],
        "the phalanx is {} of {} px high",
        hi - lo,
        view[3]
    );
    assert!(
        view[2] < 1.4 * view[3],
        "a view {view:?} much wider than the finger and its legend"
    );
}

#[test]
fn a_scan_end_is_not_drawn_as_a_limit() {
    use stablegrasp::analyses::limits::{EndReason, Interval, Row};
    use stablegrasp::output::figures::limits_chart;
    // Hand-made rows: at Rph 80 and 90 the upper end is only the scan's end (1.5 rad), at 100
    // and 110 it is the tip.
    let row = |over: f64, upper: f64, reason: EndReason| Row {
        robj: 20.0,
        over,
        intervals: vec![Interval {
            lower: 0.5,
            lower_reason: EndReason::LeavesLimit,
            upper,
            upper_reason: reason,
        }],
        reasons: Vec::new(),
    };
    let rows = [
        row(80.0, 1.5, EndReason::RangeEnd),
        row(90.0, 1.5, EndReason::RangeEnd),
        row(100.0, 1.4, EndReason::BeyondTip),
        row(110.0, 1.3, EndReason::BeyondTip),
    ];
    let chart = limits_chart("t", "θ2ML", "Rph", &rows);
    let upper = chart
        .series
        .iter()
        .find(|s| s.label == "Robj=20 upper limit")
        .unwrap();
    let ys: Vec<f64> = upper.pieces.iter().flatten().map(|p| p.1).collect();
    assert_eq!(ys.len(), 2, "{ys:?}");
    assert!(ys.iter().all(|y| *y < 1.45), "{ys:?}");
    let ends = chart
        .series
        .iter()
        .find(|s| s.label.starts_with("end of the scanned range"))
        .expect("the scan's end named in the legend");
    let xs: Vec<f64> = ends.pieces.iter().flatten().map(|p| p.0).collect();
    assert!(xs.len() == 2 && (xs[0] - 80.0).abs() < 1e-12 && (xs[1] - 90.0).abs() < 1e-12);
    let lower = chart
        .series
        .iter()
        .find(|s| s.label == "Robj=20 lower limit")
        .unwrap();
    assert_eq!(lower.pieces.iter().flatten().count(), 4);
    let svg = line_chart_svg(&chart).unwrap();
    assert!(svg.contains("end of the scanned range (not a limit)"));
}
