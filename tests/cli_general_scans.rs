//! `map`, `sweep` and `limits` on a design in the general form (issue 9, item 5): the scanned
//! values are paths of the design file. The paper's finger written in the general form must give
//! the paper form's answers (the closed form, an independent formulation); other fingers are
//! checked cell by cell against `equilibria` on the same design, and against a law of the model.

mod common;
use common::{json, rejects};
use serde_json::Value;

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol
}

#[test]
fn the_general_map_of_the_papers_finger_is_the_closed_forms() {
    let g = json(&[
        "map",
        "--design",
        "examples/paper-fig5.toml",
        "--x",
        "phalanx.2.radius=90:250:9",
        "--y",
        "phalanx.2.max=-0.1:1.3:9",
        "--json",
    ]);
    let p = json(&[
        "map",
        "--x",
        "Rph=90:250:9",
        "--y",
        "theta2_ml=-0.1:1.3:9",
        "--json",
    ]);
    assert_eq!(g["x"], "phalanx.2.radius");
    let (gc, pc) = (
        g["cells"].as_array().unwrap(),
        p["cells"].as_array().unwrap(),
    );
    assert_eq!(gc.len(), 81);
    assert_eq!(gc.len(), pc.len());
    let mut stable = 0;
    for (a, b) in gc.iter().zip(pc) {
        assert!(close(
            a["x"].as_f64().unwrap(),
            b["x"].as_f64().unwrap(),
            1e-12
        ));
        assert!(close(
            a["y"].as_f64().unwrap(),
            b["y"].as_f64().unwrap(),
            1e-12
        ));
        // A stable precision grasp exactly where the closed form has one, at the same height.
        assert_eq!(
            a["class"] == "precision",
            b["class"] == "stable",
            "{a} vs {b}"
        );
        if b["class"] == "stable" {
            stable += 1;
            let (ya, yb) = (
                a["grasp_y"].as_f64().unwrap(),
                b["grasp_y"].as_f64().unwrap(),
            );
            assert!(close(ya, yb, 1e-7), "{a} vs {b}");
        }
    }
    assert!(
        stable > 10 && stable < 81,
        "{stable} stable cells: the grid crosses a limit"
    );
    let counts: u64 = g["counts"]
        .as_object()
        .unwrap()
        .values()
        .map(|v| v.as_u64().unwrap())
        .sum();
    assert_eq!(counts, 81);
}

#[test]
fn the_general_limits_of_the_papers_finger_are_the_closed_forms() {
    let g = json(&[
        "limits",
        "--design",
        "examples/paper-fig5.toml",
        "--param",
        "phalanx.2.max",
        "--range",
        "-0.2:1.4:33",
        "--over",
        "phalanx.2.radius=90:250:3",
        "--objects",
        "20,40",
        "--tolerance",
        "1e-6",
        "--json",
    ]);
    let p = json(&[
        "limits",
        "--param",
        "theta2_ml",
        "--range",
        "-0.2:1.4:33",
        "--over",
        "Rph=90:250:3",
        "--objects",
        "20,40",
        "--json",
    ]);
    let (gr, pr) = (g["rows"].as_array().unwrap(), p["rows"].as_array().unwrap());
    assert_eq!(gr.len(), 6);
    let mut ends = 0;
    for (a, b) in gr.iter().zip(pr) {
        assert_eq!(a["Robj"], b["Robj"]);
        assert_eq!(a["phalanx.2.radius"], b["Rph"]);
        let (ai, bi) = (
            a["intervals"].as_array().unwrap(),
            b["intervals"].as_array().unwrap(),
        );
        assert_eq!(ai.len(), bi.len(), "{a} vs {b}");
        for (x, y) in ai.iter().zip(bi) {
            for end in ["lower", "upper"] {
                let (u, v) = (x[end].as_f64().unwrap(), y[end].as_f64().unwrap());
                // Each side bisected to 1e-6 (the general one keeps its last feasible value).
                assert!(close(u, v, 2.1e-6), "{end}: {x} vs {y}");
                let reason = format!("{end}_reason");
                assert_eq!(x[&reason], y[&reason], "{x} vs {y}");
                ends += usize::from(x[&reason] != "range_end");
            }
        }
    }
    assert!(ends >= 6, "only {ends} real limits met");
}

#[test]
fn the_general_sweep_of_the_papers_finger_is_the_closed_forms() {
    let g = json(&[
        "sweep",
        "--design",
        "examples/paper-fig5.toml",
        "--over",
        "phalanx.2.radius=80:250:6",
        "--objects",
        "20,40",
        "--json",
    ]);
    let p = json(&[
        "sweep",
        "--over",
        "Rph=80:250:6",
        "--objects",
        "20,40",
        "--json",
    ]);
    let (gr, pr) = (g["rows"].as_array().unwrap(), p["rows"].as_array().unwrap());
    assert_eq!(gr.len(), 12);
    for (a, b) in gr.iter().zip(pr) {
        assert_eq!(a["Robj"], b["Robj"]);
        assert_eq!(a["phalanx.2.radius"], b["Rph"]);
        // A precision grasp where the closed form has its grasp (the general model may add a
        // power grasp where it has none: the palm and both phalanges touching).
        let precision = a["class"] == "precision";
        match (precision, b["grasp_y"].as_f64()) {
            (true, Some(v)) => {
                assert!(close(a["grasp_y"].as_f64().unwrap(), v, 1e-7), "{a} vs {b}")
            }
            (false, None) => {}
            _ => panic!("grasp differs: {} vs {}", a["class"], b["grasp_y"]),
        }
        // Every equilibrium of the closed form is among the general model's.
        for e in b["equilibria"].as_array().unwrap() {
            let y = e["y"].as_f64().unwrap();
            assert!(
                a["equilibria"].as_array().unwrap().iter().any(|f| close(
                    f["y"].as_f64().unwrap(),
                    y,
                    1e-7
                )),
                "{y} missing in {a}"
            );
        }
    }
}

/// The class `equilibria` gives one design, judged by the same rule as the map's cells.
fn class_of(design: &Value) -> &'static str {
    let eqs = design["equilibria"].as_array().unwrap();
    let good = |kind: &str| {
        eqs.iter()
            .find(|e| e["grasp"] == kind && e["stable"] == true && e["valid"] == true)
    };
    if good("precision").is_some() {
        "precision"
    } else if good("power").is_some() {
        "power"
    } else if eqs.iter().any(|e| e["valid"] == true) {
        "unstable_only"
    } else if !eqs.is_empty() {
        "no_valid"
    } else {
        "no_equilibrium"
    }
}

#[test]
fn a_three_phalanx_map_cell_is_what_equilibria_says_of_its_design() {
    let m = json(&[
        "map",
        "--design",
        "examples/three-phalanx.toml",
        "--x",
        "phalanx.3.radius=90:150:2",
        "--y",
        "phalanx.3.max=0.4:0.9:2",
        "--json",
    ]);
    let cells = m["cells"].as_array().unwrap();
    assert_eq!(cells.len(), 4);
    for c in cells {
        let (x, y) = (c["x"].as_f64().unwrap(), c["y"].as_f64().unwrap());
        let e = json(&[
            "equilibria",
            "--design",
            "examples/three-phalanx.toml",
            "--set",
            &format!("phalanx.3.radius={x}"),
            "--set",
            &format!("phalanx.3.max={y}"),
            "--json",
        ]);
        assert_eq!(c["class"], class_of(&e), "{c}");
        if let Some(gy) = c["grasp_y"].as_f64() {
            let kind = c["class"].as_str().unwrap();
            let g = e["equilibria"]
                .as_array()
                .unwrap()
                .iter()
                .find(|q| q["grasp"] == kind && q["stable"] == true && q["valid"] == true)
                .unwrap();
            assert!(close(g["y"].as_f64().unwrap(), gy, 1e-12));
        }
    }
}

#[test]
fn the_four_bars_grasp_does_not_depend_on_the_input_torque() {
    // Without springs V is the input torque times a function of the angles: scaling the torque
    // scales V and moves no equilibrium (a law of the model, not of the search).
    let s = json(&[
        "sweep",
        "--design",
        "examples/fourbar.toml",
        "--over",
        "fourbar.torque=50:800:4",
        "--json",
    ]);
    let rows = s["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 4);
    let y0 = rows[0]["grasp_y"]
        .as_f64()
        .expect("the four-bar holds Robj 20");
    for r in rows {
        assert_eq!(r["class"], "precision");
        assert!(close(r["grasp_y"].as_f64().unwrap(), y0, 1e-7), "{r}");
        assert_eq!(
            r["equilibria"].as_array().unwrap().len(),
            rows[0]["equilibria"].as_array().unwrap().len()
        );
    }
}

#[test]
fn bad_scans_of_a_general_design_are_refused() {
    let d = "examples/three-phalanx.toml";
    rejects(
        &[
            "map",
            "--design",
            d,
            "--x",
            "phalanx.4.radius=1:2:2",
            "--y",
            "Robj=10:20:2",
        ],
        &["--x", "phalanx.4.radius", "phalanx numbers 1..=3"],
    );
    rejects(
        &[
            "map",
            "--design",
            d,
            "--x",
            "phalanx.3.colour=1:2:2",
            "--y",
            "Robj=10:20:2",
        ],
        &["--x", "phalanx.3.colour"],
    );
    rejects(
        &[
            "map",
            "--design",
            d,
            "--set",
            "phalanx.3.max=0.5",
            "--x",
            "phalanx.3.max=0.1:0.9:2",
            "--y",
            "Robj=10:20:2",
        ],
        &["--x", "phalanx.3.max", "--set phalanx.3.max=0.5"],
    );
    rejects(
        &[
            "map",
            "--design",
            d,
            "--x",
            "Robj=10:20:2",
            "--y",
            "Robj=10:20:2",
        ],
        &["--y", "Robj"],
    );
    rejects(
        &[
            "map",
            "--design",
            d,
            "--x",
            "phalanx.3.max=0.1:0.9:2",
            "--y",
            "Robj=10:20:2",
            "--metric",
            "basin-width",
        ],
        &["--metric", "basin-width", "unknown metric"],
    );
    rejects(
        &[
            "limits",
            "--design",
            d,
            "--param",
            "phalanx.3.max",
            "--over",
            "Robj=10:20:2",
        ],
        &["--range", "phalanx.3.max"],
    );
    rejects(
        &[
            "limits",
            "--design",
            d,
            "--param",
            "phalanx.3.max",
            "--range",
            "0:1:3",
            "--over",
            "Robj=10:20:2",
            "--grasp",
            "firm",
        ],
        &["--grasp", "firm", "precision, power or any"],
    );
    rejects(
        &[
            "limits",
            "--param",
            "theta2_ml",
            "--over",
            "Rph=80:90:2",
            "--grasp",
            "power",
        ],
        &["--grasp", "general form"],
    );
    rejects(
        &[
            "sweep",
            "--design",
            d,
            "--set",
            "Robj=30",
            "--over",
            "phalanx.3.max=0.1:0.9:2",
            "--objects",
            "20,40",
        ],
        &["--objects", "--set Robj=30"],
    );
    rejects(
        &["sweep", "--design", d, "--over", "phalanx.3.max"],
        &["--over", "PATH=FROM:TO:N"],
    );
    // --series/--vary: a path that is also --over, fixed by --set, the objects, unknown, set
    // twice, a value that is not a number, a setting without its value.
    let over = "phalanx.3.max=0.1:0.9:3";
    let sweep = |more: &[&'static str]| {
        let mut a = vec!["sweep", "--design", d, "--over", over];
        a.extend(more);
        a
    };
    rejects(
        &sweep(&["--vary", "phalanx.3.max=0.2,0.4"]),
        &["--vary", "phalanx.3.max", "--over"],
    );
    rejects(
        &sweep(&["--series", "phalanx.2.length=50,phalanx.3.max=0.3"]),
        &["--series", "phalanx.3.max", "--over"],
    );
    rejects(
        &sweep(&[
            "--set",
            "phalanx.3.radius=100",
            "--vary",
            "phalanx.3.radius=60,90",
        ]),
        &["--vary", "phalanx.3.radius", "--set phalanx.3.radius=100"],
    );
    rejects(
        &sweep(&["--set", "tendon.force=9", "--series", "tendon.force=10"]),
        &["--series", "tendon.force", "--set tendon.force=9"],
    );
    rejects(
        &sweep(&["--vary", "Robj=20,30"]),
        &["--vary", "Robj", "--objects"],
    );
    rejects(
        &sweep(&["--vary", "phalanx.9.radius=60,90"]),
        &["--vary", "phalanx.9.radius", "unknown path"],
    );
    rejects(
        &sweep(&["--series", "phalanx.3.radius=60,phalanx.3.radius=70"]),
        &["--series", "phalanx.3.radius", "twice"],
    );
    rejects(
        &sweep(&[
            "--series",
            "phalanx.3.radius=60",
            "--vary",
            "phalanx.3.radius=70",
        ]),
        &["--vary", "phalanx.3.radius", "--series phalanx.3.radius=60"],
    );
    rejects(
        &sweep(&["--vary", "phalanx.3.radius=60,wide"]),
        &["--vary", "`wide`", "not a number"],
    );
    rejects(
        &sweep(&["--series", "phalanx.3.radius"]),
        &["--series", "PATH=VALUE"],
    );
    rejects(
        &sweep(&["--vary", "phalanx.3.radius="]),
        &["--vary", "no value"],
    );
    rejects(
        &sweep(&["--series", "phalanx.3.min=1,phalanx.3.max=0.5"]),
        &["min", "max"],
    );
}

/// The rows of a `sweep --json` run on a general design.
fn sweep_rows(args: &[&str]) -> Vec<Value> {
    let mut a = vec!["sweep"];
    a.extend(args);
    a.push("--json");
    json(&a)["rows"].as_array().unwrap().clone()
}

#[test]
fn each_labelled_line_of_a_general_sweep_is_the_sweep_of_its_design_alone() {
    let (d, over) = ("examples/three-phalanx.toml", "phalanx.3.max=0.1:0.9:3");
    let base = ["--design", d, "--over", over, "--objects", "20,30"];
    let mut args = base.to_vec();
    args.extend([
        "--series",
        "phalanx.3.radius=60",
        "--series",
        "phalanx.3.radius=70, tendon.force=10",
        "--vary",
        "phalanx.2.stiffness=15,25",
    ]);
    let rows = sweep_rows(&args);
    // Series × --vary × objects × values, by series first, as the paper form crosses them.
    assert_eq!(rows.len(), 2 * 2 * 2 * 3);
    let labels = [
        "phalanx.3.radius=60, phalanx.2.stiffness=15",
        "phalanx.3.radius=60, phalanx.2.stiffness=25",
        "phalanx.3.radius=70, tendon.force=10, phalanx.2.stiffness=15",
        "phalanx.3.radius=70, tendon.force=10, phalanx.2.stiffness=25",
    ];
    let mut precision = 0;
    for (k, label) in labels.iter().enumerate() {
        let mine = &rows[6 * k..6 * (k + 1)];
        let mut alone_args = base.to_vec();
        for set in label.split(", ") {
            alone_args.extend(["--set", set]);
        }
        let alone = sweep_rows(&alone_args);
        assert_eq!(alone.len(), 6);
        for (a, b) in mine.iter().zip(&alone) {
            assert_eq!(a["series"], *label);
            assert_eq!(b["series"], "");
            // The same designs: every key but the label equal, every equilibrium included.
            let strip = |v: &Value| {
                let mut v = v.clone();
                v.as_object_mut().unwrap().remove("series");
                v
            };
            assert_eq!(strip(a), strip(b), "{label}");
            precision += usize::from(a["class"] == "precision");
        }
    }
    assert!(
        precision >= 10,
        "only {precision} precision grasps: a weak comparison"
    );
    // Without --series/--vary one line, labelled empty.
    assert!(sweep_rows(&base).iter().all(|r| r["series"] == ""));
}

#[test]
fn a_general_sweep_varied_over_the_papers_radius_is_the_paper_forms() {
    // The paper's finger in the general form, --vary over its distal radius, against the
    // paper form's own --vary Rph (the closed form): line by line the same grasps.
    let g = sweep_rows(&[
        "--design",
        "examples/paper-fig5.toml",
        "--over",
        "phalanx.2.max=0.5:1.2:4",
        "--vary",
        "phalanx.2.radius=90,200",
    ]);
    let p = sweep_rows(&[
        "--over",
        "theta2_ml=0.5:1.2:4",
        "--vary",
        "Rph=90,200",
        "--objects",
        "20",
    ]);
    assert_eq!(g.len(), 8);
    assert_eq!(g.len(), p.len());
    let mut grasps = 0;
    for (a, b) in g.iter().zip(&p) {
        assert_eq!(
            a["series"]
                .as_str()
                .unwrap()
                .replace("phalanx.2.radius", "Rph"),
            b["series"].as_str().unwrap()
        );
        assert_eq!(a["phalanx.2.max"], b["theta2_ml"]);
        match (a["class"] == "precision", b["grasp_y"].as_f64()) {
            (true, Some(v)) => {
                assert!(close(a["grasp_y"].as_f64().unwrap(), v, 1e-7), "{a} vs {b}");
                grasps += 1;
            }
            (false, None) => {}
            _ => panic!("grasp differs: {} vs {}", a["class"], b["grasp_y"]),
        }
    }
    assert!(grasps >= 4, "{grasps}");
}

#[test]
fn a_general_sweeps_figure_has_a_line_per_series() {
    let dir = common::temp_dir("general-sweep-series");
    let svg = dir.join("sweep.svg");
    let svg_text = svg.to_str().unwrap();
    common::run_ok(&[
        "sweep",
        "--design",
        "examples/three-phalanx.toml",
        "--over",
        "phalanx.3.max=0.1:0.9:5",
        "--vary",
        "phalanx.3.radius=60,90",
        "--plot",
        svg_text,
    ]);
    let text = std::fs::read_to_string(&svg).unwrap();
    for label in [
        "Robj=20, phalanx.3.radius=60 precision",
        "Robj=20, phalanx.3.radius=90 precision",
    ] {
        assert!(text.contains(label), "{label} missing from the legend");
    }
}

#[test]
fn the_general_design_region_of_the_papers_finger_is_the_closed_forms() {
    let g = json(&[
        "design",
        "--design",
        "examples/paper-fig5.toml",
        "--objects",
        "20,40",
        "--x",
        "phalanx.2.radius=100:200:3",
        "--y",
        "phalanx.2.max=-0.2:1.5:35",
        "--json",
    ]);
    let p = json(&[
        "design",
        "--objects",
        "20,40",
        "--x",
        "Rph=100:200:3",
        "--range=-0.2:1.5:35",
        "--json",
    ]);
    let (gr, pr) = (
        g["region"].as_array().unwrap(),
        p["region"].as_array().unwrap(),
    );
    assert_eq!(gr.len(), 3);
    for (a, b) in gr.iter().zip(pr) {
        let (ai, bi) = (
            a["intervals"].as_array().unwrap(),
            b["intervals"].as_array().unwrap(),
        );
        assert_eq!(ai.len(), bi.len(), "{a} vs {b}");
        for (x, y) in ai.iter().zip(bi) {
            for end in ["lower", "upper"] {
                let (u, v) = (x[end].as_f64().unwrap(), y[end].as_f64().unwrap());
                assert!(close(u, v, 2.1e-6), "{x} vs {y}");
                let reason = format!("{end}_reason");
                assert_eq!(x[&reason], y[&reason]);
            }
        }
    }
    let (gr, pr) = (&g["recommended"], &p["recommended"]);
    assert_eq!(gr["x"], pr["x"]);
    assert!(close(
        gr["y"].as_f64().unwrap(),
        pr["y"].as_f64().unwrap(),
        2.1e-6
    ));
    rejects(
        &[
            "design",
            "--design",
            "examples/fourbar.toml",
            "--x",
            "fourbar.a=20:30:3",
        ],
        &["--y", "general design"],
    );
    rejects(
        &[
            "design",
            "--design",
            "examples/fourbar.toml",
            "--x",
            "fourbar.a=20:30:3",
            "--y",
            "phalanx.2.max=0:1:5",
            "--objective",
            "holding",
        ],
        &["--objective", "holding"],
    );
}
