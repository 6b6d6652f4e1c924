//! Nothing the user set is silently overridden (issue 13): a command that would scan, vary or
//! replace a value the design fixes refuses, naming both; where it can honour it, it does and
//! says so.

mod common;
use common::{json, rejects, stablegrasp};

#[test]
fn a_scanned_parameter_that_the_design_fixes_is_an_error_naming_both() {
    let straight = ["--set", "Rph=inf", "--set", "L1=60", "--set", "L2=70"];
    let mut args = vec!["design"];
    args.extend(straight);
    args.extend(["--objects", "15:35"]);
    rejects(&args, &["--x", "Rph", "--set Rph=inf"]);
    rejects(
        &[
            "limits",
            "--param",
            "theta2_ml",
            "--over",
            "Rph=80:250:3",
            "--set",
            "Rph=90",
        ],
        &["--over", "--set Rph=90"],
    );
    rejects(
        &[
            "map",
            "--x",
            "Rph=80:250:3",
            "--y",
            "K=0:10:3",
            "--set",
            "K=5",
        ],
        &["--y", "--set K=5"],
    );
    rejects(
        &["sweep", "--over", "r1=6:20:3", "--set", "r1=10"],
        &["--over", "--set r1=10"],
    );
    rejects(
        &["pullout", "--set", "Robj=30", "--vary", "Robj=20,40"],
        &["--vary", "--set Robj=30"],
    );
    rejects(
        &["design", "--space", "spring", "--set", "theta2_ml=0.5"],
        &["--space spring", "--set theta2_ml=0.5"],
    );
    // Sweeping the object radius is what --objects is for: no second Robj column.
    rejects(&["sweep", "--over", "Robj=15:35:3"], &["--objects"]);
    // Both r1 and the ratio that sets it.
    rejects(
        &["equilibria", "--set", "ratio=0.47", "--set", "r1=3"],
        &["ratio", "--set r1=3"],
    );
}

#[test]
fn a_design_that_sets_robj_is_honoured_and_conflicts_with_objects() {
    // limits with --set Robj=30 and no --objects: rows for Robj 30 only, and a note saying so.
    let out = stablegrasp()
        .args([
            "limits",
            "--param",
            "theta2_ml",
            "--over",
            "Rph=80:250:3",
            "--set",
            "Robj=30",
            "--json",
        ])
        .output()
        .unwrap();
    assert!(out.status.success());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let rows = v["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 3);
    assert!(rows.iter().all(|r| r["Robj"] == 30.0), "{v}");
    assert!(String::from_utf8_lossy(&out.stderr).contains("Robj = 30"));
    rejects(
        &[
            "limits",
            "--param",
            "theta2_ml",
            "--over",
            "Rph=80:250:3",
            "--set",
            "Robj=30",
            "--objects",
            "20,40",
        ],
        &["--objects", "--set Robj=30"],
    );
}

#[test]
fn ratio_keeps_r2_and_sets_r1() {
    // Table III's r2/r1 = 0.47 is r1 = 10 mm with r2 = 4.7 mm (MODEL.md).
    let v = json(&["equilibria", "--set", "ratio=0.47", "--json"]);
    assert!((v["design"]["r1"].as_f64().unwrap() - 4.7 / 0.47).abs() < 1e-12);
    assert_eq!(v["design"]["r2"], 4.7);
    let by_r1 = json(&["equilibria", "--set", "r1=10", "--json"]);
    assert_eq!(
        v["equilibria"].as_array().unwrap().len(),
        by_r1["equilibria"].as_array().unwrap().len()
    );
    for (a, b) in v["equilibria"]
        .as_array()
        .unwrap()
        .iter()
        .zip(by_r1["equilibria"].as_array().unwrap())
    {
        assert!((a["y"].as_f64().unwrap() - b["y"].as_f64().unwrap()).abs() < 1e-9);
    }
}

#[test]
fn design_scans_any_pair_and_a_wider_range_on_request() {
    let v = json(&[
        "design",
        "--x",
        "L1=60:100:3",
        "--y",
        "theta2_ml=0.2:1.5:14",
        "--objects",
        "20,40",
        "--json",
    ]);
    assert_eq!(v["x"], "L1");
    assert_eq!(v["y"], "theta2_ml");
    assert_eq!(v["region"].as_array().unwrap().len(), 3);
    assert!(v["warnings"].is_array());
    rejects(
        &["design", "--y", "theta2_ml=0.2:1.5:14", "--range", "0:1:5"],
        &["--range"],
    );
}

#[test]
fn equilibria_takes_several_objects_and_keeps_every_one_with_its_verdict() {
    let v = json(&[
        "equilibria",
        "--objects",
        "20,40,150",
        "--set",
        "theta2_ml=0.78",
        "--json",
    ]);
    let objects = v["objects"].as_array().unwrap();
    assert_eq!(objects.len(), 3);
    // Table III, Rph 140, r2/r1 0.30: 140.2 and 160.2 mm (calculated); Robj 150 > Rph.
    for (o, paper) in objects.iter().zip([140.2, 160.2]) {
        assert_eq!(o["verdict"]["stable_grasp"], true);
        assert!(
            (o["verdict"]["y"].as_f64().unwrap() - paper).abs() < 0.5,
            "{o}"
        );
    }
    assert_eq!(objects[2]["verdict"]["reason"], "invalid_design");
    assert!(objects[2]["error"].as_str().unwrap().contains("Robj = 150"));
    let csv = common::run_ok(&["equilibria", "--objects", "20,150", "--csv"]);
    let last = csv.lines().last().unwrap();
    assert!(
        last.starts_with("150,0,") && last.ends_with(",invalid_design"),
        "{csv}"
    );
}

#[test]
fn with_objects_an_error_of_the_design_itself_is_still_an_error() {
    // Only what the object's radius makes invalid becomes a row; a bad K is the design's own.
    rejects(
        &["equilibria", "--objects", "20", "--set", "K=-1"],
        &["K = -1"],
    );
    // ratio fixes r1 and r1 fixes ratio: neither can be scanned then.
    rejects(
        &[
            "design",
            "--set",
            "ratio=0.3",
            "--x",
            "r1=6:20:3",
            "--objects",
            "20",
        ],
        &["--set ratio=0.3"],
    );
    rejects(
        &[
            "limits",
            "--param",
            "ratio",
            "--over",
            "Rph=80:200:3",
            "--set",
            "r1=10",
            "--objects",
            "20",
        ],
        &["--set r1=10"],
    );
    // --space spring clears the limit; with another pair it would not, so it is refused.
    rejects(
        &[
            "design",
            "--space",
            "spring",
            "--x",
            "Rph=80:250:3",
            "--objects",
            "20",
        ],
        &["--space"],
    );
}

#[test]
fn a_flat_arc_keeps_its_verdict_and_an_undetermined_equilibrium_is_named() {
    // Rph 1e7 mm is nearly straight: the same equilibria as Rph = inf (Fig. 6's spring),
    // with determined Hessians (the contact near the joint in Ψ is far from it in mm).
    let flat = json(&[
        "equilibria",
        "--set",
        "Rph=1e7",
        "--set",
        "theta2_ml=none",
        "--set",
        "K=70",
        "--set",
        "theta2_0=0.4",
        "--json",
    ]);
    let straight = json(&[
        "equilibria",
        "--set",
        "Rph=inf",
        "--set",
        "theta2_ml=none",
        "--set",
        "K=70",
        "--set",
        "theta2_0=0.4",
        "--json",
    ]);
    let (a, b) = (
        flat["equilibria"].as_array().unwrap(),
        straight["equilibria"].as_array().unwrap(),
    );
    assert_eq!(a.len(), b.len());
    for (x, y) in a.iter().zip(b) {
        assert!(
            (x["y"].as_f64().unwrap() - y["y"].as_f64().unwrap()).abs() < 0.05,
            "{x} {y}"
        );
        assert!(
            !x["violations"]
                .as_array()
                .unwrap()
                .iter()
                .any(|v| v == "undetermined"),
            "{x}"
        );
    }
    assert_eq!(flat["verdict"]["reason"], straight["verdict"]["reason"]);
}

#[test]
fn an_empty_item_in_a_list_is_a_typo() {
    rejects(
        &[
            "limits",
            "--param",
            "theta2_ml",
            "--over",
            "Rph=80:200:2",
            "--objects",
            "20,,40",
        ],
        &["--objects", "empty item"],
    );
}
