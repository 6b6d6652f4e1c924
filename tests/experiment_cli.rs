//! `simulate-experiment` and `analyze` end to end: CSV written by one and read by the other,
//! JSON parsed back, Table III rebuilt from the simulated plan, bad input refused with exit
//! code 2 and a message naming the file, line and column.

mod common;
use common::{json, rejects, run_ok, stablegrasp};

use std::path::{Path, PathBuf};

use serde_json::Value;
use stablegrasp::{Design, find_equilibria};

fn dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!(
        "stablegrasp-experiment-{}-{name}",
        std::process::id()
    ));
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn write(path: &Path, text: &str) -> String {
    std::fs::write(path, text).unwrap();
    path.to_str().unwrap().to_string()
}

fn keys(v: &Value) -> Vec<&str> {
    v.as_object().unwrap().keys().map(String::as_str).collect()
}

#[test]
fn simulated_noisy_data_with_crosstalk_gives_the_model_equilibria() {
    let d = dir("e2e");
    let csv = d.join("fig7-40.csv");
    let csv = csv.to_str().unwrap();
    let sets = ["--set", "Robj=40", "--set", "theta2_ml=0.78"];
    let mut args = vec![
        "simulate-experiment",
        "--noise",
        "0.005",
        "--crosstalk",
        "0.05",
    ];
    args.extend(sets);
    args.extend(["--seed", "3", "-o", csv]);
    let out = stablegrasp().args(&args).output().unwrap();
    assert!(out.status.success());
    let note = String::from_utf8_lossy(&out.stderr);
    let window = note
        .split("--window ")
        .nth(1)
        .expect("the window is suggested")
        .trim()
        .to_string();
    let mut args = vec!["analyze", csv, "--crosstalk", "0.05", "--compare", "--json"];
    args.extend(sets);
    args.extend(["--window", &window]);
    let v = json(&args);
    assert_eq!(keys(&v), ["equilibria", "runs", "skipped_lines"]);
    assert_eq!(v["skipped_lines"], 0);
    let eqs = v["equilibria"].as_array().unwrap();
    let model =
        find_equilibria(&Design::from_sources(None, &["Robj=40", "theta2_ml=0.78"]).unwrap());
    assert_eq!(eqs.len(), 2, "{eqs:?}");
    for e in eqs {
        assert_eq!(keys(e), ["y_mean", "y_std", "stable", "runs", "model_y"]);
        assert_eq!(e["runs"], 3);
        let y = e["y_mean"].as_f64().unwrap();
        let stable = e["stable"].as_bool().unwrap();
        // The solver's equilibrium of the same stability, independently of the path.
        let m = model
            .iter()
            .find(|m| m.valid() && m.stable() == stable)
            .unwrap();
        assert!((y - m.y).abs() < 1.0, "{e} vs {}", m.y);
        assert!((e["model_y"].as_f64().unwrap() - m.y).abs() < 1e-9);
    }
    assert!(!eqs[0]["stable"].as_bool().unwrap() && eqs[1]["stable"].as_bool().unwrap());
    let runs = v["runs"].as_array().unwrap();
    assert_eq!(runs.len(), 3);
    for r in runs {
        assert!(r["rms"].as_f64().unwrap() < 0.01, "{r}");
        assert!((r["speed"].as_f64().unwrap() - 15.7).abs() < 1e-6, "{r}");
        assert_eq!(r["crossings"].as_array().unwrap().len(), 2);
        assert_eq!(r["direction"], "out");
    }
    // Without --compare there is no model_y; without the correction the stable grasp moves.
    let mut args = vec!["analyze", csv, "--json", "--window", &window];
    args.extend(sets);
    let v = json(&args);
    let e = &v["equilibria"].as_array().unwrap()[1];
    assert_eq!(keys(e), ["y_mean", "y_std", "stable", "runs"]);
    let shift = e["y_mean"].as_f64().unwrap() - 159.88;
    assert!(shift < -3.0, "uncorrected shift {shift}");
}

#[test]
fn simulate_is_reproducible_and_in_the_format_analyze_reads() {
    let a = run_ok(&["simulate-experiment", "--noise", "0.01", "--seed", "5"]);
    let b = run_ok(&["simulate-experiment", "--noise", "0.01", "--seed", "5"]);
    let c = run_ok(&["simulate-experiment", "--noise", "0.01", "--seed", "6"]);
    assert_eq!(a, b);
    assert_ne!(a, c);
    let mut lines = a.lines();
    assert_eq!(lines.next(), Some("run,t,y,force"));
    assert_eq!(
        lines.next().unwrap().split(',').take(3).collect::<Vec<_>>(),
        ["1", "0", "44"]
    );
    assert_eq!(a.lines().filter(|l| l.starts_with("3,")).count(), 199);
    // Robj = 55 starts at 60 mm; options change the sampling.
    let big = run_ok(&[
        "simulate-experiment",
        "--set",
        "Robj=55",
        "--repetitions",
        "1",
        "--rate",
        "10",
        "--speed",
        "20",
    ]);
    let rows: Vec<Vec<f64>> = big
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows[0][2], 60.0);
    assert!((rows[1][2] - 62.0).abs() < 1e-9 && (rows[1][1] - 0.1).abs() < 1e-12);
}

#[test]
fn the_paper_plan_reproduces_table_iii() {
    let d = dir("plan");
    let out = d.to_str().unwrap();
    let msg = run_ok(&[
        "simulate-experiment",
        "--plan",
        "paper",
        "--output-dir",
        out,
        "--noise",
        "0.005",
        "--crosstalk",
        "0.05",
    ]);
    assert!(msg.contains("90 experiments"), "{msg}");
    let manifest = d.join("manifest.csv");
    let text = std::fs::read_to_string(&manifest).unwrap();
    assert_eq!(text.lines().count(), 91);
    assert!(text.starts_with(
        "file,series,L0,L1,L2,r1,r2,d,Rph,theta2_ml,K,theta2_0,Fa,Robj,window_from,window_to"
    ));
    let m = manifest.to_str().unwrap();
    let v = json(&["analyze", "--manifest", m, "--crosstalk", "0.05", "--json"]);
    assert_eq!(keys(&v), ["tables", "experiments", "skipped_lines"]);
    assert_eq!(v["experiments"].as_array().unwrap().len(), 90);
    let tables = v["tables"].as_array().unwrap();
    let series: Vec<&str> = tables
        .iter()
        .map(|t| t["series"].as_str().unwrap())
        .collect();
    assert_eq!(series, ["limit", "curved", "spring"]);
    let limit = &tables[0];
    assert_eq!(
        limit["columns"],
        serde_json::json!(["Robj=20", "Robj=40", "Robj=55"])
    );
    let rows = limit["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 10);
    // Table III's calculated values (the paper's, within 0.5 mm) and its "-".
    let paper: [[Option<f64>; 3]; 10] = [
        [Some(119.4), Some(133.6), Some(141.5)],
        [Some(123.1), Some(138.4), Some(147.0)],
        [Some(140.2), Some(160.2), None],
        [Some(158.3), None, None],
        [None, None, None],
        [None, None, None],
        [None, None, None],
        [None, Some(160.2), None],
        [Some(158.3), None, None],
        [None, None, None],
    ];
    for (row, want) in rows.iter().zip(paper) {
        let label = row["label"].as_str().unwrap();
        for (cell, want) in row["cells"].as_array().unwrap().iter().zip(want) {
            let pairs = cell["pairs"].as_array().unwrap();
            let text = cell["text"].as_str().unwrap();
            match want {
                None => {
                    assert!(pairs.is_empty(), "{label}: {cell}");
                    assert_eq!(text, "-");
                }
                Some(y) => {
                    assert_eq!(pairs.len(), 1, "{label}: {cell}");
                    let calc = pairs[0]["calculated"].as_f64().unwrap();
                    assert!((calc - y).abs() <= 0.5, "{label}: {calc} vs paper {y}");
                    // Measured from the simulated data, within 1 mm, in all three runs -- unless
                    // the grasp's force never leaves the analyser's ±0.03 N band: with the end
                    // corner past the tip (Rph 200, Robj 20) the object escapes 5.6 mm beyond
                    // the grasp, which holds only 0.031 N outward (see the README).
                    let meas = &pairs[0]["measured"];
                    if label.contains("Rph=200") && (y - 158.3).abs() < 1e-9 && meas.is_null() {
                        assert!(text.starts_with("- ("), "{label}: {cell}");
                        continue;
                    }
                    assert!(
                        (meas["y_mean"].as_f64().unwrap() - calc).abs() < 1.0,
                        "{cell}"
                    );
                    assert_eq!(meas["runs"], 3);
                    assert_eq!(
                        text,
                        format!("{:.0} ({calc:.1})", meas["y_mean"].as_f64().unwrap())
                    );
                }
            }
        }
    }
    // Only curving, or the spring of the experiments: no stable precision grasp (Fig. 9).
    for t in &tables[1..] {
        for row in t["rows"].as_array().unwrap() {
            for cell in row["cells"].as_array().unwrap() {
                assert_eq!(cell["text"], "-", "{}: {cell}", t["series"]);
            }
        }
    }
    // The paper's sensor precision (0.2 N) hides the equilibrium pair of (140, 40, 0.47)
    // (Discussion, item 2): "- (160.2)".
    let text = run_ok(&[
        "analyze",
        "--manifest",
        m,
        "--crosstalk",
        "0.05",
        "--precision",
        "0.2",
    ]);
    let row = text
        .lines()
        .find(|l| l.starts_with("r1=10, Rph=140"))
        .unwrap();
    assert!(row.contains("- (159.9)"), "{row}");
    let text = run_ok(&["analyze", "--manifest", m, "--crosstalk", "0.05"]);
    assert!(text.contains("== series limit"), "{text}");
    assert!(text.contains("140 (139.9)"), "{text}");
}

#[test]
fn hand_made_manifest_and_files() {
    let d = dir("manifest");
    write(&d.join("a.csv"), "y,force\n100,-1\n101,1\n");
    write(&d.join("b.csv"), "y,force\n100,1\n101,2\n");
    let m = write(
        &d.join("m.csv"),
        "file,series,Robj,theta2_ml,notes\na.csv,s,20,none,first\n# skipped\nb.csv,s,40,none,\n",
    );
    let v = json(&["analyze", "--manifest", &m, "--json", "--smooth", "0"]);
    let t = &v["tables"][0];
    assert_eq!(t["columns"], serde_json::json!(["Robj=20", "Robj=40"]));
    assert_eq!(t["rows"].as_array().unwrap().len(), 1);
    // a.csv's stable crossing at 100.5 has no model counterpart (only curving: none).
    assert_eq!(t["rows"][0]["cells"][0]["text"], "100 (-)");
    assert_eq!(t["rows"][0]["cells"][1]["text"], "-");
    let bad = write(&d.join("bad.csv"), "file,Rph\na.csv,abc\n");
    rejects(
        &["analyze", "--manifest", &bad],
        &["bad.csv:2", "Rph", "abc"],
    );
    let bad = write(&d.join("bad2.csv"), "file,colour\na.csv,red\n");
    rejects(
        &["analyze", "--manifest", &bad],
        &["bad2.csv:1:2", "colour"],
    );
    let bad = write(&d.join("bad3.csv"), "file,Robj\nmissing.csv,20\n");
    rejects(&["analyze", "--manifest", &bad], &["missing.csv"]);
}

#[test]
fn skipped_lines_are_counted_and_runs_listed() {
    let d = dir("skipped");
    let f = write(
        &d.join("s.csv"),
        "# lab notebook 12\nrun,y,force\n1,100,-1\n1,101,NaN\n\n1,102,1\n2,100,-1\n2,102,1\n",
    );
    let g = write(&d.join("t.csv"), "y,force\n100,-1\n101,1\n\n");
    let v = json(&["analyze", &f, &g, "--json", "--smooth", "0"]);
    assert_eq!(v["skipped_lines"], 4);
    let labels: Vec<&str> = v["runs"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r["label"].as_str().unwrap())
        .collect();
    assert_eq!(labels.len(), 3);
    assert!(
        labels[0].ends_with("s.csv#1") && labels[2].ends_with("t.csv"),
        "{labels:?}"
    );
    assert_eq!(v["equilibria"][0]["runs"], 3);
    assert!(v["equilibria"][0]["y_std"].as_f64().unwrap() > 0.0);
    let table = run_ok(&["analyze", &f, "--smooth", "0"]);
    assert!(
        table.contains("3 line(s) skipped (1 blank, 1 comment, 1 with a missing value)"),
        "{table}"
    );
}

#[test]
fn bad_data_and_options_are_refused_with_exit_code_2() {
    let d = dir("bad");
    let missing = write(&d.join("missing.csv"), "position,force\n1,2\n");
    rejects(
        &["analyze", &missing],
        &["missing.csv:1", "`y`", "--position-col"],
    );
    rejects(
        &[
            "analyze",
            &missing,
            "--position-col",
            "position",
            "--run-col",
            "rep",
        ],
        &["`rep`"],
    );
    let cell = write(&d.join("cell.csv"), "y,force\n1,2\n2,two\n");
    rejects(
        &["analyze", &cell],
        &["cell.csv:3:2", "`force`", "`two` is not a number"],
    );
    let empty = write(&d.join("empty.csv"), "");
    rejects(&["analyze", &empty], &["empty.csv", "empty"]);
    let mono = write(&d.join("mono.csv"), "run,y,force\nA,1,0\nA,2,0\nA,1.5,0\n");
    rejects(&["analyze", &mono], &["mono.csv:4", "run `A`", "monotonic"]);
    let nan = write(&d.join("nan.csv"), "y,force\nnan,1\n1,NaN\n");
    rejects(&["analyze", &nan], &["nan.csv", "every row was skipped"]);
    rejects(&["analyze", "/nonexistent/x.csv"], &["/nonexistent/x.csv"]);
    let ok = write(&d.join("ok.csv"), "y,force\n100,-1\n101,1\n");
    rejects(&["analyze", &ok, "--smooth", "4"], &["--smooth", "odd"]);
    rejects(&["analyze", &ok, "--window", "180:100"], &["--window"]);
    rejects(&["analyze", &ok, "--window", "a:b"], &["--window", "`a`"]);
    rejects(&["analyze", &ok, "--precision", "-1"], &["--precision"]);
    rejects(&["analyze", &ok, "--crosstalk", "inf"], &["--crosstalk"]);
    rejects(&["analyze", &ok, "--set", "Robj=500"], &["Robj"]);
    rejects(&["analyze"], &["FILE"]);
    rejects(
        &["simulate-experiment", "--plan", "mine", "--output-dir", "x"],
        &["--plan", "mine"],
    );
    rejects(
        &["simulate-experiment", "--plan", "paper"],
        &["--output-dir"],
    );
    rejects(&["simulate-experiment", "--speed", "0"], &["--speed"]);
    rejects(&["simulate-experiment", "--noise", "-0.1"], &["--noise"]);
    rejects(
        &["simulate-experiment", "--repetitions", "0"],
        &["--repetitions"],
    );
    rejects(&["simulate-experiment", "--start", "250"], &["--end"]);
}

#[test]
fn plot_draws_every_run_and_the_model_dashed() {
    let d = dir("plot");
    let csv = d.join("r.csv");
    let csv = csv.to_str().unwrap();
    run_ok(&["simulate-experiment", "--noise", "0.005", "-o", csv]);
    let svg = d.join("r.svg");
    let svg = svg.to_str().unwrap();
    let table = run_ok(&["analyze", csv, "--plot", svg, "--window", "44:164"]);
    // The plot needs the model, but the table only compares with --compare.
    assert!(!table.contains("model [mm]"), "{table}");
    let text = std::fs::read_to_string(svg).unwrap();
    let doc = roxmltree::Document::parse(&text).unwrap();
    let texts: Vec<&str> = doc
        .descendants()
        .filter(|n| n.tag_name().name() == "text")
        .filter_map(|n| n.text())
        .map(str::trim)
        .collect();
    for want in [
        "model (pull-out)",
        "Object position Yobj [mm]",
        "window 44:164 mm",
    ] {
        assert!(
            texts.iter().any(|t| t.contains(want)),
            "{want} not in {texts:?}"
        );
    }
    let runs = texts
        .iter()
        .filter(|t| t.starts_with("measured ") && t.contains("r.csv#"))
        .count();
    assert_eq!(runs, 3, "{texts:?}");
}
