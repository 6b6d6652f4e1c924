//! `stablegrasp compare` end to end: every number it prints for a design is what the other
//! commands print for that design alone (`equilibria --json` for the grasps and their quality,
//! `close` for the grasp a release ends in, `limits --json` for the margins), its CSV holds the
//! same numbers, its figure draws one curve per design, and bad input exits with code 2.

mod common;

use std::path::{Path, PathBuf};

use common::{curve_colours, json, rejects, run_ok, stablegrasp, temp_dir};
use serde_json::Value;

/// Two designs of the paper's form: A differs from the default finger only in a parameter it
/// sets to the default's value (r2), B has a flatter arc and a lower limit.
fn designs(name: &str) -> (PathBuf, PathBuf, PathBuf) {
    let dir = temp_dir(name);
    let a = dir.join("A.toml");
    let b = dir.join("B.toml");
    std::fs::write(&a, "r2 = 4.7\n").unwrap();
    std::fs::write(
        &b,
        "distal_curvature_radius = 100\nmechanical_limit = 0.6\n",
    )
    .unwrap();
    (dir, a, b)
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

fn close_to(a: &Value, b: &Value, what: &str) {
    let (x, y) = (a.as_f64().unwrap(), b.as_f64().unwrap());
    assert!(
        (x - y).abs() <= 1e-9 * (1.0 + x.abs().max(y.abs())),
        "{what}: {x} != {y}"
    );
}

/// Which parameters each test design's file sets (so `limits` may not scan them).
fn fixed(file: &Path) -> Vec<&'static str> {
    if file.ends_with("A.toml") {
        vec!["r2"]
    } else {
        vec!["Rph", "theta2_ml"]
    }
}

#[test]
fn every_number_is_what_the_design_alone_gives() {
    let (_dir, a, b) = designs("compare-numbers");
    let out = json(&["compare", s(&a), s(&b), "--json"]);
    // Neither file sets Robj: the objects are the default 20, 40, 55 mm.
    assert_eq!(out["objects"], serde_json::json!([20.0, 40.0, 55.0]));
    let names: Vec<&str> = out["designs"]
        .as_array()
        .unwrap()
        .iter()
        .map(|d| d["name"].as_str().unwrap())
        .collect();
    assert_eq!(names, ["A", "B"]);
    let files = [&a, &b];
    let mut grasps_seen = 0;
    let mut margins_seen = 0;
    let mut closes_seen = 0;
    for row in out["comparison"].as_array().unwrap() {
        let robj = row["Robj"].as_f64().unwrap();
        for (k, cell) in row["designs"].as_array().unwrap().iter().enumerate() {
            let file = files[k];
            let set = format!("Robj={robj}");
            let alone = json(&["equilibria", "--design", s(file), "--set", &set, "--json"]);
            assert_eq!(cell["verdict"], alone["verdict"], "{file:?} Robj {robj}");
            // The stable valid grasps of the design alone, by Y, with their quality.
            let expected: Vec<&Value> = alone["equilibria"]
                .as_array()
                .unwrap()
                .iter()
                .filter(|e| !e["basin"].is_null())
                .collect();
            let got = cell["grasps"].as_array().unwrap();
            assert_eq!(got.len(), expected.len(), "{file:?} Robj {robj}");
            for (g, e) in got.iter().zip(&expected) {
                for key in ["y", "theta1", "theta2", "contact_force", "stiffness"] {
                    close_to(&g[key], &e[key], key);
                }
                assert_eq!(g["state"], e["state"]);
                for i in 0..2 {
                    close_to(&g["basin"][i], &e["basin"][i], "basin");
                }
                for key in ["holding_force", "barrier"] {
                    for side in ["out", "in"] {
                        close_to(&g[key][side], &e[key][side], key);
                    }
                }
                grasps_seen += 1;
                // Released inside its basin (halfway to its upper end), the object settles in
                // this grasp. (A grasp within 0.02 mm of its basin's upper end has no room for
                // such a start.)
                let y = g["y"].as_f64().unwrap();
                let hi = g["basin"][1].as_f64().unwrap();
                if hi - y < 0.02 {
                    continue;
                }
                let y0 = 0.5 * (y + hi);
                let closing = json(&[
                    "close",
                    "--design",
                    s(file),
                    "--set",
                    &set,
                    "--y0",
                    &y0.to_string(),
                    "--json",
                ]);
                assert_eq!(closing["outcome"], "grasp", "{file:?} Robj {robj}");
                assert!((closing["y"].as_f64().unwrap() - y).abs() < 1e-3);
                closes_seen += 1;
            }
            // The margins against `limits` for the same design: the interval of each parameter
            // holding the design's value, at the row of its own Fa.
            let margins = cell["margins"].as_array().unwrap();
            if got.is_empty() {
                assert!(margins.is_empty());
            }
            for m in margins {
                let param = m["param"].as_str().unwrap();
                if fixed(file).contains(&param) || param == "Fa" {
                    continue;
                }
                let lim = json(&[
                    "limits",
                    "--design",
                    s(file),
                    "--param",
                    param,
                    "--over",
                    "Fa=12.8:13.8:2",
                    "--objects",
                    &robj.to_string(),
                    "--json",
                ]);
                let row = lim["rows"]
                    .as_array()
                    .unwrap()
                    .iter()
                    .find(|r| (r["Fa"].as_f64().unwrap() - 12.8).abs() < 1e-12)
                    .unwrap();
                let v = m["value"].as_f64().unwrap();
                let iv = row["intervals"]
                    .as_array()
                    .unwrap()
                    .iter()
                    .find(|i| {
                        i["lower"].as_f64().unwrap() - 1e-5 <= v
                            && v <= i["upper"].as_f64().unwrap() + 1e-5
                    })
                    .unwrap_or_else(|| panic!("{param} = {v}: no interval in {row}"));
                let lower = iv["lower"].as_f64().unwrap();
                let upper = iv["upper"].as_f64().unwrap();
                assert!((m["below"]["distance"].as_f64().unwrap() - (v - lower)).abs() < 1e-9);
                assert!((m["above"]["distance"].as_f64().unwrap() - (upper - v)).abs() < 1e-9);
                assert_eq!(m["below"]["reason"], iv["lower_reason"], "{param}");
                assert_eq!(m["above"]["reason"], iv["upper_reason"], "{param}");
                margins_seen += 1;
            }
        }
    }
    assert!(grasps_seen >= 3, "only {grasps_seen} grasps compared");
    assert!(closes_seen >= 3, "only {closes_seen} releases checked");
    assert!(margins_seen >= 8, "only {margins_seen} margins compared");
}

/// The paper's finger's θ2ML margin: Fig. 11's interval at Rph 140 mm holds π/4 with its lower
/// end where the phalanx leaves the limit and its upper end beyond the tip.
#[test]
fn the_papers_finger_has_fig11s_margins() {
    let (_dir, a, b) = designs("compare-fig11");
    let out = json(&["compare", s(&a), s(&b), "--objects", "20", "--json"]);
    let m = out["comparison"][0]["designs"][0]["margins"]
        .as_array()
        .unwrap()
        .iter()
        .find(|m| m["param"] == "theta2_ml")
        .unwrap()
        .clone();
    assert_eq!(m["below"]["reason"], "leaves_limit");
    assert_eq!(m["above"]["reason"], "beyond_tip");
    let v = m["value"].as_f64().unwrap();
    assert!((v - std::f64::consts::FRAC_PI_4).abs() < 1e-12);
}

#[test]
fn csv_has_one_row_per_design_and_object_with_the_json_numbers() {
    let (_dir, a, b) = designs("compare-csv");
    let out = json(&["compare", s(&a), s(&b), "--objects", "20,40", "--json"]);
    let csv = run_ok(&["compare", s(&a), s(&b), "--objects", "20,40", "--csv"]);
    let mut reader = csv::Reader::from_reader(csv.as_bytes());
    let header = reader.headers().unwrap().clone();
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    let rows: Vec<csv::StringRecord> = reader.records().map(Result::unwrap).collect();
    assert_eq!(rows.len(), 4);
    for r in &rows {
        let d = ["A", "B"]
            .iter()
            .position(|n| *n == &r[col("design")])
            .unwrap();
        let robj: f64 = r[col("Robj")].parse().unwrap();
        let o = [20.0, 40.0].iter().position(|v| *v == robj).unwrap();
        let cell = &out["comparison"][o]["designs"][d];
        assert_eq!(
            r[col("stable_grasp")],
            cell["verdict"]["stable_grasp"].to_string()
        );
        match cell["grasps"].get(0) {
            Some(g) => {
                let y: f64 = r[col("y")].parse().unwrap();
                assert!((y - g["y"].as_f64().unwrap()).abs() < 1e-12);
                let h: f64 = r[col("holding_force_in")].parse().unwrap();
                assert!((h - g["holding_force"]["in"].as_f64().unwrap()).abs() < 1e-12);
                for m in cell["margins"].as_array().unwrap() {
                    let p = m["param"].as_str().unwrap();
                    let v: f64 = r[col(&format!("margin_{p}_above"))].parse().unwrap();
                    assert!((v - m["above"]["distance"].as_f64().unwrap()).abs() < 1e-12);
                    assert_eq!(
                        &r[col(&format!("margin_{p}_below_reason"))],
                        m["below"]["reason"].as_str().unwrap()
                    );
                }
            }
            None => {
                assert_eq!(&r[col("y")], "");
                assert_eq!(
                    &r[col("reason")],
                    cell["verdict"]["reason"].as_str().unwrap()
                );
            }
        }
    }
    // The table: one column per design, named by the file stems.
    let table = run_ok(&["compare", s(&a), s(&b), "--objects", "20,40"]);
    let head = table.lines().next().unwrap();
    assert!(head.contains("Robj = 20 mm") && head.contains('A') && head.contains('B'));
    assert!(table.contains("Robj = 40 mm"));
}

/// The figure parses as XML; each object's chart draws one solid curve colour per design, and
/// its legend names every design; the drawing beside it outlines each design's phalanges in
/// the same colours.
#[test]
fn the_figure_has_one_curve_per_design() {
    let (dir, a, b) = designs("compare-plot");
    let c = dir.join("C.toml");
    std::fs::write(&c, "L2 = 70\n").unwrap();
    let svg_path = dir.join("cmp.svg");
    run_ok(&[
        "compare",
        s(&a),
        s(&b),
        s(&c),
        "--objects",
        "20,40",
        "--plot",
        s(&svg_path),
        "--json",
    ]);
    let text = std::fs::read_to_string(&svg_path).unwrap();
    let doc = roxmltree::Document::parse(&text).unwrap();
    let panels: Vec<roxmltree::Node> = doc
        .root_element()
        .children()
        .filter(|n| n.tag_name().name() == "svg")
        .collect();
    assert_eq!(panels.len(), 4, "two objects × (chart, drawing)");
    let palette = ["rgb(0,90,181)", "rgb(220,50,32)", "rgb(0,150,60)"];
    for pair in panels.chunks(2) {
        let (chart, drawing) = (pair[0], pair[1]);
        let colours = curve_colours(chart);
        let mut expected = palette.to_vec();
        expected.sort_unstable();
        assert_eq!(colours, expected, "one curve colour per design");
        let texts: Vec<&str> = chart.descendants().filter_map(|n| n.text()).collect();
        for name in ["A", "B", "C"] {
            assert!(
                texts.iter().any(|t| t.trim() == name),
                "legend names {name}"
            );
        }
        let outlined: Vec<&str> = drawing
            .descendants()
            .filter(|n| n.attribute("class") == Some("phalanx"))
            .flat_map(|g| g.children())
            .filter_map(|n| n.attribute("stroke"))
            .collect();
        for (k, colour) in palette.iter().enumerate() {
            // A design without a grasp at this object is named in the legend, not drawn.
            let has = outlined.contains(colour);
            let legend = drawing
                .descendants()
                .filter_map(|n| n.text())
                .any(|t| t.starts_with(["A", "B", "C"][k]));
            assert!(has || legend, "design {k} neither drawn nor named");
        }
        assert!(!outlined.is_empty());
    }
    // Clip paths stay unique across the panels.
    let ids: Vec<&str> = doc
        .descendants()
        .filter_map(|n| n.attribute("id"))
        .collect();
    let mut unique = ids.clone();
    unique.sort_unstable();
    unique.dedup();
    assert_eq!(ids.len(), unique.len());
}

#[test]
fn bad_input_exits_with_code_2() {
    let (dir, a, b) = designs("compare-bad");
    rejects(&["compare", s(&a)], &["at least two"]);
    rejects(&["compare"], &["at least two"]);
    let missing = dir.join("missing.toml");
    rejects(&["compare", s(&a), s(&missing)], &[s(&missing)]);
    let broken = dir.join("broken.toml");
    std::fs::write(&broken, "L0 = 40\nL1 = = 80\n").unwrap();
    rejects(
        &["compare", s(&a), s(&broken)],
        &[&format!("{}:2", s(&broken))],
    );
    let unknown = dir.join("unknown.toml");
    std::fs::write(&unknown, "L0 = 40\n\nfinger_width = 3\n").unwrap();
    rejects(
        &["compare", s(&a), s(&unknown)],
        &[&format!("{}:3", s(&unknown)), "finger_width"],
    );
    rejects(&["compare", s(&a), s(&b), s(&a)], &["same file", s(&a)]);
    // The same file under another name.
    let other = dir.join(".").join("A.toml");
    rejects(&["compare", s(&a), s(&other)], &["same file"]);
    // A design in the general form is compared too (tests/compare_general.rs).
    let many: Vec<PathBuf> = (0..9)
        .map(|k| {
            let p = dir.join(format!("d{k}.toml"));
            std::fs::write(&p, format!("L1 = {}\n", 70 + k)).unwrap();
            p
        })
        .collect();
    let mut args = vec!["compare"];
    args.extend(many.iter().map(|p| s(p)));
    rejects(&args, &["at most 8"]);
    rejects(
        &[
            "compare",
            s(&a),
            s(&b),
            "--set",
            "Robj=30",
            "--objects",
            "20",
        ],
        &["--objects", "Robj"],
    );
    rejects(
        &["compare", s(&a), s(&b), "--objects", "-3"],
        &["--objects"],
    );
    rejects(
        &["compare", s(&a), s(&b), "--set", "Rph=oops"],
        &["Rph", "oops"],
    );
}

/// A file's Robj is the default object; `--objects` replaces it in every design, and says so.
#[test]
fn objects_default_to_the_files_and_objects_replaces_them() {
    let (dir, a, _) = designs("compare-objects");
    let c = dir.join("C.toml");
    std::fs::write(&c, "object_radius = 30\nL2 = 80\n").unwrap();
    let d = dir.join("D.toml");
    std::fs::write(&d, "object_radius = 25\n").unwrap();
    let out = json(&["compare", s(&c), s(&d), "--json"]);
    assert_eq!(out["objects"], serde_json::json!([30.0, 25.0]));
    let both = json(&["compare", s(&a), s(&c), "--json"]);
    assert_eq!(both["objects"], serde_json::json!([20.0, 40.0, 55.0, 30.0]));
    let o = stablegrasp()
        .args(["compare", s(&c), s(&d), "--objects", "40", "--json"])
        .output()
        .unwrap();
    assert!(o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("replaces Robj = 30"), "{err}");
    let v: Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["objects"], serde_json::json!([40.0]));
    // --set applies to every design.
    let set = json(&["compare", s(&c), s(&d), "--set", "Fa=10", "--json"]);
    for d in set["designs"].as_array().unwrap() {
        assert_eq!(d["design"]["Fa"], 10.0);
    }
}

/// `-o FILE` writes what standard output would show, atomically through the output set.
#[test]
fn output_file_holds_the_report() {
    let (dir, a, b) = designs("compare-output");
    let path = dir.join("cmp.json");
    let stdout = run_ok(&["compare", s(&a), s(&b), "--objects", "20", "--json"]);
    let quiet = run_ok(&[
        "compare",
        s(&a),
        s(&b),
        "--objects",
        "20",
        "--json",
        "-o",
        s(&path),
    ]);
    assert!(quiet.is_empty());
    assert_eq!(std::fs::read_to_string(&path).unwrap(), stdout);
}

/// A design the object does not fit (Robj >= Rph) keeps its column with `invalid_design` and
/// the message, as `equilibria --objects` keeps it; the others are compared as usual.
#[test]
fn an_object_that_does_not_fit_is_an_invalid_design_case() {
    let (dir, a, _) = designs("compare-invalid");
    let small = dir.join("S.toml");
    std::fs::write(&small, "Rph = 35\n").unwrap();
    let out = json(&["compare", s(&a), s(&small), "--objects", "20,40", "--json"]);
    let alone = json(&[
        "equilibria",
        "--design",
        s(&small),
        "--objects",
        "20,40",
        "--json",
    ]);
    let cell = &out["comparison"][1]["designs"][1];
    assert_eq!(cell["verdict"], alone["objects"][1]["verdict"]);
    assert_eq!(cell["verdict"]["reason"], "invalid_design");
    assert_eq!(cell["error"], alone["objects"][1]["error"]);
    assert!(cell["grasps"].as_array().unwrap().is_empty());
    assert_eq!(
        out["comparison"][1]["designs"][0]["verdict"]["stable_grasp"],
        true
    );
    let svg = dir.join("invalid.svg");
    run_ok(&[
        "compare",
        s(&a),
        s(&small),
        "--objects",
        "40",
        "--plot",
        s(&svg),
    ]);
    let text = std::fs::read_to_string(&svg).unwrap();
    roxmltree::Document::parse(&text).unwrap();
    assert!(text.contains("S: invalid design for this object"));
}
