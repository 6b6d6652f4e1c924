//! The pull-out, landscape and draw commands end to end: their JSON and CSV parsed back, their
//! figures well-formed SVG with the expected series and axis labels, their bad input refused.

mod common;
mod oracle;
use common::{rejects, run_ok};

use serde_json::Value;

use oracle::{OEq, OState, Params};

/// The oracle's stable precision grasp of the default design (Fig. 5): Y = 140.19 mm against
/// the limit, F2 = Fa r1 / Y (Eq. 14).
fn fig5_grasp() -> OEq {
    let p = Params::of(&stablegrasp::Design::default());
    let mut g: Vec<OEq> = p
        .equilibria()
        .into_iter()
        .filter(|e| e.stable == Some(true) && e.violations.is_empty())
        .collect();
    assert_eq!(g.len(), 1);
    let g = g.remove(0);
    assert_eq!(g.state, OState::Limit);
    assert!((g.y - 140.2).abs() < 0.05, "the paper's Fig. 5: {}", g.y);
    g
}

/// The number that follows `prefix` in `text`, up to the next space.
fn number_after(text: &str, prefix: &str) -> f64 {
    let rest = &text[text
        .find(prefix)
        .unwrap_or_else(|| panic!("{prefix:?} not in {text:?}"))
        + prefix.len()..];
    rest.split(' ')
        .next()
        .unwrap()
        .trim_end_matches(',')
        .parse()
        .unwrap_or_else(|_| panic!("{text:?}"))
}

/// The label of `texts` that starts with `prefix`.
fn label<'a>(texts: &'a [String], prefix: &str) -> &'a str {
    texts
        .iter()
        .find(|t| t.starts_with(prefix))
        .unwrap_or_else(|| panic!("{prefix:?} missing from {texts:?}"))
}

fn out_dir() -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("stablegrasp-figures-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Parse an SVG file as XML and return all its text content (labels, legends, ticks).
fn svg_texts(path: &std::path::Path) -> (Vec<String>, usize, usize) {
    let text = std::fs::read_to_string(path).unwrap();
    let doc = roxmltree::Document::parse(&text)
        .unwrap_or_else(|e| panic!("{path:?} is not well-formed: {e}"));
    assert_eq!(doc.root_element().tag_name().name(), "svg");
    let texts = doc
        .descendants()
        .filter(|n| n.tag_name().name() == "text")
        .map(|n| n.text().unwrap_or("").trim().to_string())
        .collect();
    let polylines = doc
        .descendants()
        .filter(|n| n.tag_name().name() == "polyline")
        .count();
    let polygons = doc
        .descendants()
        .filter(|n| n.tag_name().name() == "polygon")
        .count();
    (texts, polylines, polygons)
}

#[test]
fn pullout_json_has_the_documented_shape() {
    let v: Value =
        serde_json::from_str(&run_ok(&["pullout", "--json", "--set", "theta2_ml=0.78"])).unwrap();
    let keys: Vec<&str> = v.as_object().unwrap().keys().map(String::as_str).collect();
    assert_eq!(keys, ["samples", "crossings", "snaps"]);
    let samples = v["samples"].as_array().unwrap();
    assert_eq!(samples.len(), 321);
    let mut k: Vec<&str> = samples[0]
        .as_object()
        .unwrap()
        .keys()
        .map(String::as_str)
        .collect();
    k.sort();
    assert_eq!(
        k,
        ["contact", "force", "psi", "state", "theta1", "theta2", "y"]
    );
    let states: Vec<&str> = samples
        .iter()
        .map(|s| s["state"].as_str().unwrap())
        .collect();
    for s in ["free", "limit", "corner"] {
        assert!(states.contains(&s), "{s}");
    }
    // The force's zero crossings are the oracle's equilibria (the saddle at 112.6 mm and the
    // grasp against the limit, 140.2 mm in the paper), within the 0.5 mm sampling step, with
    // the same stability.
    // (The end corner's crossing past the tip, state `corner`, is the general model's: see
    // tests/pullout.rs.)
    let samples_all = v["samples"].as_array().unwrap();
    let state_at = |y: f64| {
        samples_all
            .iter()
            .min_by(|a, b| {
                let d = |s: &serde_json::Value| (s["y"].as_f64().unwrap() - y).abs();
                d(a).total_cmp(&d(b))
            })
            .map(|s| s["state"].as_str().unwrap().to_string())
            .unwrap()
    };
    let crossings: Vec<&serde_json::Value> = v["crossings"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|c| state_at(c["y"].as_f64().unwrap()) != "corner")
        .collect();
    let design = stablegrasp::Design::from_sources(None, &["theta2_ml=0.78"]).unwrap();
    let oracle: Vec<OEq> = Params::of(&design)
        .equilibria()
        .into_iter()
        .filter(|e| e.family == 1)
        .collect();
    assert_eq!(crossings.len(), oracle.len(), "{crossings:?} vs {oracle:?}");
    for (c, o) in crossings.iter().zip(&oracle) {
        assert!(
            (c["y"].as_f64().unwrap() - o.y).abs() <= 0.5,
            "{c} vs {o:?}"
        );
        assert_eq!(c["stable"].as_bool(), o.stable, "{c} vs {o:?}");
    }
    assert!((crossings[1]["y"].as_f64().unwrap() - 140.2).abs() < 0.5);
    let snap = &v["snaps"][0];
    assert!(snap["theta1_before"].as_f64().unwrap() > snap["theta1_after"].as_f64().unwrap());
}

#[test]
fn pullout_series_plot_and_csv() {
    let dir = out_dir();
    let svg = dir.join("fig7.svg");
    let csv = run_ok(&[
        "pullout",
        "--set",
        "theta2_ml=0.78",
        "--vary",
        "Robj=20,40,55",
        "--csv",
        "--plot",
        svg.to_str().unwrap(),
    ]);
    let mut rows = csv.lines();
    assert_eq!(
        rows.next().unwrap(),
        "series,y,force,theta1,theta2,psi,contact,state"
    );
    assert_eq!(rows.count(), 3 * 321);
    let (texts, polylines, _) = svg_texts(&svg);
    for label in [
        "Robj=20",
        "Robj=40",
        "Robj=55",
        "Object position Yobj [mm]",
        "Pull-out force Fobj,y = ∂V/∂Y [N]",
    ] {
        assert!(
            texts.iter().any(|t| t == label),
            "{label} missing from {texts:?}"
        );
    }
    assert!(polylines >= 3, "{polylines} polylines");
    // Several series in JSON: one object per series with its label and design.
    let v: Value = serde_json::from_str(&run_ok(&[
        "pullout",
        "--json",
        "--vary",
        "Rph=90,inf",
        "--step",
        "2",
    ]))
    .unwrap();
    let series = v["series"].as_array().unwrap();
    assert_eq!(series.len(), 2);
    assert_eq!(series[1]["label"], "Rph=inf");
    assert_eq!(series[1]["design"]["Rph"], "inf");
    assert!(series[0]["samples"].as_array().unwrap().len() == 81);
}

#[test]
fn landscape_contour_surface_and_csv() {
    let dir = out_dir();
    let (plot, surface) = (dir.join("fig5.svg"), dir.join("fig4.svg"));
    let summary = run_ok(&[
        "landscape",
        "--y",
        "105:150:61",
        "--theta1",
        "1.2:1.6:41",
        "--plot",
        plot.to_str().unwrap(),
        "--surface",
        surface.to_str().unwrap(),
    ]);
    // The stable grasp it reports is the oracle's (printed to 0.01 mm).
    let y = number_after(&summary, "equilibrium (limit, stable) at Y = ");
    assert!((y - fig5_grasp().y).abs() <= 0.006, "{summary}");
    let (texts, polylines, polygons) = svg_texts(&plot);
    for label in [
        "Object position Yobj [mm]",
        "Angle of proximal phalanx θ1 [rad]",
        "excluded by the mechanical limit",
        "V [N·mm] isolines",
    ] {
        assert!(
            texts.iter().any(|t| t == label),
            "{label} missing from {texts:?}"
        );
    }
    // Labelled levels: numbers between the extremes of the oracle's V over the same grid.
    let p = Params::of(&stablegrasp::Design::default());
    let grid: Vec<f64> = (0..61)
        .flat_map(|i| {
            (0..41).map(move |j| (105.0 + 45.0 * i as f64 / 60.0, 1.2 + 0.4 * j as f64 / 40.0))
        })
        .filter_map(|(y, t1)| p.free_energy(t1, y))
        .collect();
    let (lo, hi) = grid
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(*v), b.max(*v))
        });
    let levels: Vec<f64> = texts
        .iter()
        .filter_map(|t| t.parse::<f64>().ok())
        .filter(|v| *v >= lo && *v <= hi)
        .collect();
    assert!(levels.len() >= 8, "{levels:?} in [{lo}, {hi}]");
    assert!(polylines >= 10 && polygons >= 1, "{polylines} {polygons}");
    let (texts, _, polygons) = svg_texts(&surface);
    assert!(texts.iter().any(|t| t == "V [N·mm]"));
    assert!(polygons > 1000, "{polygons}");
    let csv = run_ok(&[
        "landscape",
        "--y",
        "105:150:11",
        "--theta1",
        "1.2:1.6:5",
        "--csv",
    ]);
    let mut rows = csv.lines();
    assert_eq!(rows.next().unwrap(), "y,theta1,energy,beyond_limit");
    let rows: Vec<&str> = rows.collect();
    assert_eq!(rows.len(), 55);
    // The grid's energy is the oracle's V, and beyond_limit its θ2 - θ2ML (θ2ML = π/4).
    let p = Params::of(&stablegrasp::Design::default());
    for row in rows {
        let c: Vec<f64> = row.split(',').map(|x| x.parse().unwrap()).collect();
        let v = p.free_energy(c[1], c[0]).unwrap();
        assert!((v - c[2]).abs() < 1e-9 * v.abs(), "{row}: oracle V = {v}");
        let (t2, _) = p.free_config(c[1], c[0]).unwrap();
        let over = t2 - std::f64::consts::FRAC_PI_4;
        assert!(
            (c[3] - over).abs() < 1e-9,
            "{row}: oracle θ2 - θ2ML = {over}"
        );
    }
}

#[test]
fn draw_an_equilibrium_and_a_relaxed_finger() {
    let dir = out_dir();
    let svg = dir.join("finger.svg");
    run_ok(&["draw", "-o", svg.to_str().unwrap()]);
    let (texts, _, polygons) = svg_texts(&svg);
    for label in ["x [mm]", "y [mm]"] {
        assert!(
            texts.iter().any(|t| t == label),
            "{label} missing from {texts:?}"
        );
    }
    // The object and the contact force of the oracle's stable grasp (Y to 0.1 mm, F2 to
    // 0.01 N).
    let g = fig5_grasp();
    let y = number_after(label(&texts, "object (Robj = 20 mm) at Y = "), "Y = ");
    assert!((y - g.y).abs() <= 0.051, "{y} vs {}", g.y);
    let f2 = number_after(label(&texts, "contact force F2 = "), "F2 = ");
    assert!(
        (f2 - g.contact_force).abs() <= 0.0051,
        "{f2} vs {}",
        g.contact_force
    );
    assert!(label(&texts, "contact force F2 = ").ends_with("N (10 mm/N)"));
    assert!(
        texts
            .iter()
            .any(|t| t.starts_with("equilibrium 2 (limit, stable, valid)")),
        "{texts:?}"
    );
    assert!(polygons >= 2);
    run_ok(&[
        "draw",
        "--at",
        "120",
        "--set",
        "Rph=inf",
        "-o",
        svg.to_str().unwrap(),
    ]);
    let (texts, _, _) = svg_texts(&svg);
    assert!(
        texts
            .iter()
            .any(|t| t.starts_with("relaxed at Y = 120.0 mm")),
        "{texts:?}"
    );
}

#[test]
fn bad_options_exit_with_code_2() {
    rejects(
        &["pullout", "--from", "100", "--to", "50"],
        &["--from", "100"],
    );
    rejects(&["pullout", "--step", "0"], &["--step", "positive"]);
    rejects(&["pullout", "--step", "-1"], &["--step"]);
    rejects(&["pullout", "--vary", "Robj"], &["--vary", "Robj"]);
    rejects(&["pullout", "--vary", "Robj=200"], &["Robj", "200"]);
    rejects(
        &["pullout", "--plot", "/nonexistent/dir/x.svg"],
        &["/nonexistent/dir/x.svg"],
    );
    rejects(
        &["landscape", "--y", "100:150:20000", "--theta1", "1:2:20000"],
        &["4e8", "1e8"],
    );
    rejects(&["landscape", "--y", "150:100:20"], &["--y", "150:100:20"]);
    rejects(&["landscape", "--theta1", "1:2:1"], &["--theta1", "N >= 2"]);
    rejects(
        &["landscape", "--surface", "/nonexistent/s.svg"],
        &["/nonexistent/s.svg"],
    );
    rejects(
        &["draw", "--equilibrium", "5", "-o", "/tmp/x.svg"],
        &["--equilibrium", "5", "between 1 and 2"],
    );
    rejects(
        &["draw", "--at", "1000", "-o", "/tmp/x.svg"],
        &["--at", "1000"],
    );
    rejects(
        &["draw", "-o", "/nonexistent/dir/x.svg"],
        &["/nonexistent/dir/x.svg"],
    );
}

#[test]
fn draw_a_gripper_equilibrium() {
    let dir = out_dir();
    let svg = dir.join("gripper.svg");
    run_ok(&["gripper", "draw", "-o", svg.to_str().unwrap()]);
    let (texts, _, polygons) = svg_texts(&svg);
    // The symmetric gripper's grasp is the single finger's (the oracle's), on the axis.
    let g = fig5_grasp();
    let title = label(&texts, "gripper equilibrium");
    assert!(title.contains("(stable, valid) at X = "), "{title}");
    assert!(number_after(title, "X = ").abs() <= 0.05, "{title}");
    assert!(
        (number_after(title, "Y = ") - g.y).abs() <= 0.051,
        "{title}"
    );
    let f2 = number_after(label(&texts, "each finger: contact force F2 = "), "F2 = ");
    assert!(
        (f2 - g.contact_force).abs() <= 0.0051,
        "{f2} vs {}",
        g.contact_force
    );
    // Both distal phalanges and both arrow heads.
    assert!(polygons >= 4, "{polygons}");
    // An asymmetric gripper labels each finger.
    run_ok(&[
        "gripper",
        "draw",
        "--left-set",
        "Rph=90",
        "-o",
        svg.to_str().unwrap(),
    ]);
    let (texts, _, _) = svg_texts(&svg);
    assert!(
        texts
            .iter()
            .any(|t| t.starts_with("left distal phalanx (Rph = 90")),
        "{texts:?}"
    );
    assert!(
        texts
            .iter()
            .any(|t| t.starts_with("right distal phalanx (Rph = 140")),
        "{texts:?}"
    );
    rejects(
        &[
            "gripper",
            "draw",
            "--equilibrium",
            "99",
            "-o",
            svg.to_str().unwrap(),
        ],
        &["--equilibrium", "99"],
    );
}
