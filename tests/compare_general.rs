//! `stablegrasp compare` with designs in the general form (GENERAL.md), alone and mixed with the
//! paper's parameter form, and `pullout --vary/--series` on a general design, end to end:
//! - the Fig. 5 finger written in both forms gives the same grasps (the general model against
//!   the paper's closed-form fast path, an independent formulation), at the position the
//!   independent physics simulation of issue 12 finds (140.2 mm);
//! - every general cell is what `equilibria --json` (with its quality fields) gives for that
//!   design alone, and its verdict is recomputed here from those equilibria;
//! - a paper-form design's cell does not change when a general design joins the comparison;
//! - each `pullout` variant is exactly `pullout --set` of that variant alone;
//! - bad input exits 2 naming the file and line or the value.

mod common;

use std::path::{Path, PathBuf};

use common::{curve_colours, json, rejects, run_ok, temp_dir};
use serde_json::Value;

fn example(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("examples")
        .join(name)
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// `a` and `b` are the same JSON value, numbers to `rel` (relative, with a floor of `rel`).
fn same(a: &Value, b: &Value, rel: f64, at: &str) {
    match (a, b) {
        (Value::Number(x), Value::Number(y)) => {
            let (x, y) = (x.as_f64().unwrap(), y.as_f64().unwrap());
            assert!(
                (x - y).abs() <= rel * (1.0 + x.abs().max(y.abs())),
                "{at}: {x} != {y}"
            );
        }
        (Value::Array(x), Value::Array(y)) => {
            assert_eq!(x.len(), y.len(), "{at}: lengths");
            for (k, (p, q)) in x.iter().zip(y).enumerate() {
                same(p, q, rel, &format!("{at}[{k}]"));
            }
        }
        (Value::Object(x), Value::Object(y)) => {
            let mut kx: Vec<&String> = x.keys().collect();
            let mut ky: Vec<&String> = y.keys().collect();
            kx.sort();
            ky.sort();
            assert_eq!(kx, ky, "{at}: keys");
            for k in kx {
                same(&x[k], &y[k], rel, &format!("{at}.{k}"));
            }
        }
        _ => assert_eq!(a, b, "{at}"),
    }
}

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

/// The Fig. 5 finger in the paper's parameter form (the defaults are Fig. 5's: Table I, r1 =
/// 15.5 mm, Rph 140 mm, θ2ML = π/4) and in the general form (examples/paper-fig5.toml).
#[test]
fn the_fig5_finger_in_both_forms_gives_the_same_grasps() {
    let dir = temp_dir("compare-general-fig5");
    let paper = dir.join("paper.toml");
    std::fs::write(&paper, "Rph = 140\ntheta2_ml = 0.7853981633974483\n").unwrap();
    let general = example("paper-fig5.toml");
    let out = json(&[
        "compare",
        s(&paper),
        s(&general),
        "--objects",
        "20,30",
        "--json",
    ]);
    let mut compared = 0;
    for row in out["comparison"].as_array().unwrap() {
        let robj = f(&row["Robj"]);
        let (p, g) = (&row["designs"][0], &row["designs"][1]);
        assert_eq!(g["verdict"]["stable_grasp"], p["verdict"]["stable_grasp"]);
        assert_eq!(g["verdict"]["class"], "precision", "Robj {robj}");
        same(&g["verdict"]["y"], &p["verdict"]["y"], 1e-9, "verdict y");
        // The general model's precision grasps are the paper finger's grasps.
        let precision: Vec<&Value> = g["grasps"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|e| e["grasp"] == "precision")
            .collect();
        let want = p["grasps"].as_array().unwrap();
        assert_eq!(precision.len(), want.len(), "Robj {robj}");
        for (a, b) in precision.iter().zip(want) {
            let ctx = format!("Robj {robj}, Y {}", b["y"]);
            same(&a["y"], &b["y"], 1e-9, &ctx);
            same(&a["angles"][0], &b["theta1"], 1e-9, &ctx);
            same(&a["angles"][1], &b["theta2"], 1e-9, &ctx);
            same(&a["contact_force"], &b["contact_force"], 1e-9, &ctx);
            assert_eq!(a["state"], b["state"], "{ctx}");
            same(&a["stiffness"], &b["stiffness"], 1e-6, &ctx);
            for key in ["holding_force", "barrier"] {
                for side in ["out", "in"] {
                    same(
                        &a[key][side],
                        &b[key][side],
                        1e-4,
                        &format!("{ctx} {key} {side}"),
                    );
                }
            }
            // The upper basin end (the escape over the tip) to the bisection's 0.01 mm; the
            // lower one where two finger states coexist, which depends on the closing's start
            // (the general model closes from its open hand, the fast path from its own start;
            // tests/general_quality.rs): within the coexistence interval of issue 12.
            assert!(
                (f(&a["basin"][1]) - f(&b["basin"][1])).abs() <= 0.02,
                "{ctx}"
            );
            assert!(
                (f(&a["basin"][0]) - f(&b["basin"][0])).abs() <= 0.5,
                "{ctx}"
            );
            compared += 1;
        }
        if (robj - 20.0).abs() < 1e-9 {
            // The independent physics simulation of issue 12: released objects settle at 140.2.
            assert!((f(&precision[0]["y"]) - 140.2).abs() < 0.05);
        }
    }
    assert_eq!(compared, 2);
    // The table names both and prints the general rows (grasp kind, contacts).
    let table = run_ok(&["compare", s(&paper), s(&general), "--objects", "20"]);
    assert!(table.contains("paper-fig5") && table.contains("grasp Y [mm]"));
    assert!(table.contains("contacts") && table.contains("2:profile"));
}

/// Which precision/power class the equilibria of `equilibria --json` give (as `map` names it).
fn class_of(eqs: &[Value]) -> &'static str {
    let grasp = |kind: &str| {
        eqs.iter()
            .any(|e| e["grasp"] == kind && e["stable"] == true && e["valid"] == true)
    };
    if grasp("precision") {
        "precision"
    } else if grasp("power") {
        "power"
    } else if eqs.iter().any(|e| e["valid"] == true) {
        "unstable_only"
    } else if !eqs.is_empty() {
        "no_valid"
    } else {
        "no_equilibrium"
    }
}

/// Every general cell is `equilibria --json` of the design alone at that object: its stable
/// valid equilibria (those with quality fields), in order, with every key, plus `state` and
/// `contact_force`; the verdict follows from those equilibria.
#[test]
fn every_general_cell_is_what_equilibria_gives_for_the_design_alone() {
    let dir = temp_dir("compare-general-rows");
    let paper = dir.join("P.toml");
    std::fs::write(&paper, "r2 = 4.7\n").unwrap();
    let files = [
        example("three-phalanx.toml"),
        example("fourbar.toml"),
        example("torque-table.toml"),
        paper.clone(),
    ];
    let mut args = vec!["compare"];
    args.extend(files.iter().map(|p| s(p)));
    args.extend(["--objects", "20,35", "--json"]);
    let out = json(&args);
    let mut seen = 0;
    let mut kinds: Vec<String> = Vec::new();
    for row in out["comparison"].as_array().unwrap() {
        let robj = f(&row["Robj"]);
        let set = format!("Robj={robj}");
        for (k, cell) in row["designs"].as_array().unwrap().iter().enumerate() {
            let file = &files[k];
            let alone = json(&["equilibria", "--design", s(file), "--set", &set, "--json"]);
            let eqs = alone["equilibria"].as_array().unwrap();
            let stable: Vec<&Value> = eqs.iter().filter(|e| !e["basin"].is_null()).collect();
            let got = cell["grasps"].as_array().unwrap();
            assert_eq!(got.len(), stable.len(), "{file:?} Robj {robj}");
            if k == 3 {
                // The paper-form design: its own keys, as tests/compare.rs checks them.
                assert_eq!(cell["verdict"], alone["verdict"]);
                continue;
            }
            for (g, e) in got.iter().zip(&stable) {
                let mut g = g.clone();
                let o = g.as_object_mut().unwrap();
                let state = o.remove("state").unwrap();
                let force = o.remove("contact_force").unwrap();
                same(&g, e, 1e-12, &format!("{file:?} Robj {robj}"));
                // The state in the paper form's words, the distal phalanx's contact force.
                let m = e["angles"].as_array().unwrap().len() as u64;
                let distal = e["contacts"]
                    .as_array()
                    .unwrap()
                    .iter()
                    .find(|c| c["phalanx"].as_u64() == Some(m));
                match distal {
                    Some(c) => same(&force, &c["force"], 1e-12, "contact_force"),
                    None => assert!(force.is_null()),
                }
                let want = if e["grasp"] == "power" {
                    "power"
                } else if distal.is_some_and(|c| c["at"] == "corner") {
                    "corner"
                } else if e["limits"].as_array().unwrap().is_empty() {
                    "free"
                } else {
                    "limit"
                };
                assert_eq!(state, want);
                kinds.push(e["grasp"].as_str().unwrap().to_string());
                seen += 1;
            }
            // The verdict, from the equilibria alone.
            let class = class_of(eqs);
            let v = &cell["verdict"];
            assert_eq!(v["class"], class, "{file:?} Robj {robj}");
            assert_eq!(v["stable_grasp"], class == "precision");
            if class == "precision" {
                assert!(v["reason"].is_null());
                let lowest = eqs
                    .iter()
                    .filter(|e| e["grasp"] == "precision" && !e["basin"].is_null())
                    .map(|e| f(&e["y"]))
                    .fold(f64::INFINITY, f64::min);
                same(&v["y"], &Value::from(lowest), 1e-12, "verdict y");
            } else {
                assert_eq!(v["reason"], class);
                assert!(v["y"].is_null());
            }
            // A general design has no margins (README: `limits --param PATH` gives them).
            assert!(cell["margins"].as_array().unwrap().is_empty());
            assert!(cell["error"].is_null());
        }
    }
    assert!(seen >= 4, "only {seen} general grasps compared");
    assert!(kinds.iter().any(|k| k == "precision"), "{kinds:?}");
    // The designs' entries carry each file's own form.
    assert!(out["designs"][0]["design"]["phalanx"].is_array());
    assert!(out["designs"][3]["design"]["Rph"].is_number());
}

/// Adding a general design to a comparison of paper-form designs leaves their cells exactly as
/// they were, and the CSV holds the JSON's numbers with the general columns added.
#[test]
fn mixed_inputs_keep_the_paper_cells_and_the_csv_holds_the_json() {
    let dir = temp_dir("compare-general-mixed");
    let a = dir.join("A.toml");
    let b = dir.join("B.toml");
    std::fs::write(&a, "r2 = 4.7\n").unwrap();
    std::fs::write(
        &b,
        "distal_curvature_radius = 100\nmechanical_limit = 0.6\n",
    )
    .unwrap();
    let three = example("three-phalanx.toml");
    let objects = ["--objects", "20,40"];
    let mut args = vec!["compare", s(&a), s(&b)];
    args.extend(objects);
    let mut paper_args = args.clone();
    paper_args.push("--json");
    let paper_only = json(&paper_args);
    let mut mixed_args = vec!["compare", s(&a), s(&three), s(&b)];
    mixed_args.extend(objects);
    let mut mixed_json = mixed_args.clone();
    mixed_json.push("--json");
    let mixed = json(&mixed_json);
    for (o, row) in mixed["comparison"].as_array().unwrap().iter().enumerate() {
        assert_eq!(row["designs"][0], paper_only["comparison"][o]["designs"][0]);
        assert_eq!(row["designs"][2], paper_only["comparison"][o]["designs"][1]);
    }
    let mut csv_args = mixed_args.clone();
    csv_args.push("--csv");
    let csv = run_ok(&csv_args);
    let mut reader = csv::Reader::from_reader(csv.as_bytes());
    let header = reader.headers().unwrap().clone();
    let col = |name: &str| {
        header
            .iter()
            .position(|h| h == name)
            .unwrap_or_else(|| panic!("no column {name}"))
    };
    let rows: Vec<csv::StringRecord> = reader.records().map(Result::unwrap).collect();
    assert_eq!(rows.len(), 6);
    let names = ["A", "three-phalanx", "B"];
    for r in &rows {
        let d = names.iter().position(|n| *n == &r[col("design")]).unwrap();
        let robj: f64 = r[col("Robj")].parse().unwrap();
        let o = usize::from((robj - 40.0).abs() < 1e-9);
        let cell = &mixed["comparison"][o]["designs"][d];
        assert_eq!(
            r[col("stable_grasp")],
            cell["verdict"]["stable_grasp"].to_string()
        );
        assert_eq!(
            r[col("grasps")],
            cell["grasps"].as_array().unwrap().len().to_string()
        );
        // The verdict's grasp: the lowest precision grasp, else the lowest power grasp.
        let grasps = cell["grasps"].as_array().unwrap();
        let pick = grasps
            .iter()
            .find(|g| g["grasp"] != "power")
            .or_else(|| grasps.first());
        match pick {
            Some(g) => {
                let y: f64 = r[col("y")].parse().unwrap();
                assert!((y - f(&g["y"])).abs() < 1e-12);
                let h: f64 = r[col("holding_force_out")].parse().unwrap();
                assert!((h - f(&g["holding_force"]["out"])).abs() < 1e-12);
                let lo: f64 = r[col("basin_lo")].parse().unwrap();
                assert!((lo - f(&g["basin"][0])).abs() < 1e-12);
                assert_eq!(&r[col("state")], g["state"].as_str().unwrap());
                let kind = g["grasp"].as_str().unwrap_or("precision");
                assert_eq!(&r[col("grasp")], kind);
            }
            None => assert_eq!(&r[col("y")], ""),
        }
        if d == 1 {
            let reason = cell["verdict"]["reason"].as_str().unwrap_or("");
            assert_eq!(&r[col("reason")], reason);
        }
    }
}

/// The figure draws one curve per design, the general one included, and the general finger's
/// three phalanges in its colour.
#[test]
fn the_figure_draws_the_general_finger_and_its_curve() {
    let dir = temp_dir("compare-general-plot");
    let a = dir.join("A.toml");
    std::fs::write(&a, "r2 = 4.7\n").unwrap();
    // The three-phalanx example with a lower distal bound, which gives it a precision grasp
    // at the 20 mm object (146.9 mm).
    let text = std::fs::read_to_string(example("three-phalanx.toml")).unwrap();
    assert!(text.contains("\nmax = 0.8\n"));
    let three = dir.join("three-phalanx.toml");
    std::fs::write(&three, text.replace("\nmax = 0.8\n", "\nmax = 0.3\n")).unwrap();
    let svg = dir.join("cmp.svg");
    run_ok(&[
        "compare",
        s(&a),
        s(&three),
        "--objects",
        "20",
        "--plot",
        s(&svg),
        "--json",
    ]);
    let text = std::fs::read_to_string(&svg).unwrap();
    let doc = roxmltree::Document::parse(&text).unwrap();
    let panels: Vec<roxmltree::Node> = doc
        .root_element()
        .children()
        .filter(|n| n.tag_name().name() == "svg")
        .collect();
    assert_eq!(panels.len(), 2, "one object × (chart, drawing)");
    let palette = ["rgb(0,90,181)", "rgb(220,50,32)"];
    let colours = curve_colours(panels[0]);
    let mut expected = palette.to_vec();
    expected.sort_unstable();
    assert_eq!(colours, expected, "one curve colour per design");
    let texts: Vec<&str> = panels[0].descendants().filter_map(|n| n.text()).collect();
    assert!(texts.iter().any(|t| t.trim() == "three-phalanx"));
    let outlined = |colour: &str| {
        panels[1]
            .descendants()
            .filter(|n| n.attribute("class") == Some("phalanx"))
            .filter(|g| g.children().any(|n| n.attribute("stroke") == Some(colour)))
            .count()
    };
    assert_eq!(outlined(palette[0]), 2, "the paper finger's two phalanges");
    assert_eq!(
        outlined(palette[1]),
        3,
        "the general finger's three phalanges"
    );
}

#[test]
fn bad_general_input_exits_with_code_2() {
    let dir = temp_dir("compare-general-bad");
    let a = dir.join("A.toml");
    std::fs::write(&a, "r2 = 4.7\n").unwrap();
    let three = example("three-phalanx.toml");
    let broken = dir.join("broken.toml");
    std::fs::write(
        &broken,
        "L0 = 40\nRobj = 20\n[tendon]\nforce = 12.8\n[[phalanx]]\nlength = = 80\n",
    )
    .unwrap();
    rejects(
        &["compare", s(&a), s(&broken)],
        &[&format!("{}:6", s(&broken))],
    );
    let unknown = dir.join("unknown.toml");
    std::fs::write(
        &unknown,
        "L0 = 40\nRobj = 20\n[tendon]\nforce = 12.8\n[[phalanx]]\nlength = 80\nwidth = 3\n[[phalanx]]\nlength = 85\n",
    )
    .unwrap();
    rejects(
        &["compare", s(&three), s(&unknown)],
        &[s(&unknown), "width"],
    );
    let one = dir.join("one.toml");
    std::fs::write(
        &one,
        "L0 = 40\nRobj = 20\n[tendon]\nforce = 12.8\n[[phalanx]]\nlength = 80\npulley = 10\n",
    )
    .unwrap();
    rejects(&["compare", s(&a), s(&one)], &[s(&one)]);
    // A --set path the paper form does not have, or a general design does not have.
    rejects(
        &["compare", s(&a), s(&three), "--set", "tendon.force=10"],
        &["tendon.force"],
    );
    rejects(&["compare", s(&three), s(&a), "--set", "Fa=10"], &["Fa"]);
    // --objects against a --set Robj.
    rejects(
        &[
            "compare",
            s(&three),
            s(&example("fourbar.toml")),
            "--set",
            "Robj=30",
            "--objects",
            "20",
        ],
        &["--objects", "Robj"],
    );
}

/// `pullout --vary` and `--series` on a general design: one labelled run per variant, each
/// exactly `pullout --set` of that variant alone; the CSV labels every row; the plot draws one
/// colour per variant.
#[test]
fn pullout_variants_of_a_general_design_are_the_runs_alone() {
    let three = example("three-phalanx.toml");
    let range = ["--from", "60", "--to", "130", "--step", "2"];
    let run = |extra: &[&str]| {
        let mut args = vec!["pullout", "--design", s(&three)];
        args.extend(range);
        args.extend(extra);
        args.push("--json");
        json(&args)
    };
    let varied = run(&["--vary", "phalanx.3.radius=60,120"]);
    let series = varied["series"].as_array().unwrap();
    assert_eq!(series.len(), 2);
    for (k, v) in ["60", "120"].iter().enumerate() {
        assert_eq!(series[k]["label"], format!("phalanx.3.radius={v}"));
        let alone = run(&["--set", &format!("phalanx.3.radius={v}")]);
        let mut got = series[k].clone();
        got.as_object_mut().unwrap().remove("label");
        same(&got, &alone, 0.0, &format!("radius {v}"));
    }
    // The two radii give different curves (the variant is applied).
    assert_ne!(series[0]["samples"], series[1]["samples"]);
    let both = run(&[
        "--series",
        "phalanx.3.max=0.6,tendon.force=10",
        "--series",
        "Robj=25",
    ]);
    let series = both["series"].as_array().unwrap();
    assert_eq!(series[0]["label"], "phalanx.3.max=0.6, tendon.force=10");
    let alone = run(&["--set", "phalanx.3.max=0.6", "--set", "tendon.force=10"]);
    let mut got = series[0].clone();
    got.as_object_mut().unwrap().remove("label");
    same(&got, &alone, 0.0, "series 1");
    let alone = run(&["--set", "Robj=25"]);
    let mut got = series[1].clone();
    got.as_object_mut().unwrap().remove("label");
    same(&got, &alone, 0.0, "series 2");
    // A single variant prints the single run's shape, as the paper form does.
    let single = run(&["--vary", "phalanx.3.radius=60"]);
    same(
        &single,
        &run(&["--set", "phalanx.3.radius=60"]),
        0.0,
        "single",
    );
    // CSV: a series column, then the single run's columns and rows.
    let mut args = vec!["pullout", "--design", s(&three)];
    args.extend(range);
    args.extend(["--vary", "phalanx.3.radius=60,120", "--csv"]);
    let csv = run_ok(&args);
    let mut alone_args = vec!["pullout", "--design", s(&three)];
    alone_args.extend(range);
    alone_args.extend(["--set", "phalanx.3.radius=120", "--csv"]);
    let alone = run_ok(&alone_args);
    let mut lines = csv.lines();
    let mut alone_lines = alone.lines();
    assert_eq!(
        lines.next().unwrap(),
        format!("series,{}", alone_lines.next().unwrap())
    );
    let rest: Vec<&str> = lines
        .filter_map(|l| l.strip_prefix("phalanx.3.radius=120,"))
        .collect();
    assert_eq!(rest, alone_lines.collect::<Vec<_>>());
    // The plot: one solid colour per variant, each label in the legend.
    let dir = temp_dir("pullout-general-vary");
    let svg = dir.join("vary.svg");
    let mut args = vec!["pullout", "--design", s(&three)];
    args.extend(range);
    args.extend([
        "--vary",
        "phalanx.3.radius=60,120",
        "--plot",
        s(&svg),
        "--json",
    ]);
    run_ok(&args);
    let text = std::fs::read_to_string(&svg).unwrap();
    let doc = roxmltree::Document::parse(&text).unwrap();
    let colours = curve_colours(doc.root());
    assert_eq!(colours.len(), 2, "{colours:?}");
    let texts: Vec<&str> = doc.descendants().filter_map(|n| n.text()).collect();
    for label in ["phalanx.3.radius=60", "phalanx.3.radius=120"] {
        assert!(
            texts.iter().any(|t| t.trim() == label),
            "legend names {label}"
        );
    }
}

#[test]
fn bad_pullout_variants_of_a_general_design_exit_with_code_2() {
    let three = example("three-phalanx.toml");
    let t = s(&three);
    rejects(
        &["pullout", "--design", t, "--vary", "phalanx.9.length=1,2"],
        &["--vary", "phalanx.9.length"],
    );
    rejects(
        &["pullout", "--design", t, "--vary", "tendon.force=ten"],
        &["--vary", "ten"],
    );
    rejects(
        &[
            "pullout",
            "--design",
            t,
            "--set",
            "tendon.force=10",
            "--vary",
            "tendon.force=8,12",
        ],
        &["tendon.force", "--set"],
    );
    rejects(
        &["pullout", "--design", t, "--series", "tendon.force"],
        &["--series", "PATH=VALUE"],
    );
    // A variant that makes no valid design names the value.
    rejects(
        &["pullout", "--design", t, "--vary", "phalanx.2.length=-5"],
        &["phalanx.2.length"],
    );
}
