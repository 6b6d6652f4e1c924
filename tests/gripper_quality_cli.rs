//! End-to-end tests of `stablegrasp gripper quality`: the JSON parsed back and checked against
//! the library (stiffness) and against itself where the model fixes it (symmetry of identical
//! fingers), the CSV, the polar plot, and bad input.

mod common;
use common::{json, rejects, run_ok, temp_dir};

use serde_json::Value;

fn keys(v: &Value) -> Vec<&str> {
    let mut k: Vec<&str> = v.as_object().unwrap().keys().map(String::as_str).collect();
    k.sort();
    k
}

fn num(v: &Value) -> f64 {
    v.as_f64().unwrap()
}

#[test]
fn quality_json_has_the_documented_shape() {
    let v = json(&["gripper", "quality", "--directions", "8", "--json"]);
    assert_eq!(keys(&v), ["design", "directions", "grasps"]);
    assert_eq!(v["directions"], 8);
    let grasps = v["grasps"].as_array().unwrap();
    // The Fig. 5 fingers: one stable grasp, both against the limit, on the axis (Fig. 5's
    // Y = 140.2 mm).
    assert_eq!(grasps.len(), 1);
    let g = &grasps[0];
    assert_eq!(
        keys(g),
        [
            "equilibrium",
            "holding",
            "states",
            "stiffness",
            "weakest",
            "x",
            "y"
        ]
    );
    assert!((num(&g["y"]) - 140.2).abs() < 0.05);
    assert_eq!(g["states"]["left"], "limit");
    assert_eq!(
        keys(&g["stiffness"]),
        ["directions", "eigenvalues", "matrix"]
    );
    let k = &g["stiffness"]["matrix"];
    assert!((num(&k[0][1]) - num(&k[1][0])).abs() < 1e-12);
    let ev = &g["stiffness"]["eigenvalues"];
    assert!(num(&ev[0]) <= num(&ev[1]) && num(&ev[0]) > 0.0);
    // The equilibrium number is `gripper equilibria`'s (1-based).
    let eqs = json(&["gripper", "equilibria", "--json"]);
    let e = &eqs["equilibria"][g["equilibrium"].as_u64().unwrap() as usize - 1];
    assert_eq!(e["stable"], true);
    assert!((num(&e["y"]) - num(&g["y"])).abs() < 1e-9);
    let holding = g["holding"].as_array().unwrap();
    assert_eq!(holding.len(), 8);
    let reasons = [
        "fold",
        "lost_contact",
        "over_tip",
        "state_switch",
        "out_of_reach",
        "force_cap",
    ];
    for (i, d) in holding.iter().enumerate() {
        assert_eq!(
            keys(d),
            [
                "alpha_deg",
                "displacement",
                "finger",
                "force",
                "reason",
                "states",
                "x",
                "y"
            ]
        );
        assert!((num(&d["alpha_deg"]) - 45.0 * i as f64).abs() < 1e-9);
        assert!(num(&d["force"]) > 0.0);
        assert!(reasons.contains(&d["reason"].as_str().unwrap()));
        assert!((num(&d["x"]) - num(&g["x"]) - num(&d["displacement"][0])).abs() < 1e-9);
    }
    // Identical fingers: P(α) = P(180° - α) (45° and 135°, 0° and 180°).
    for (a, b) in [(1, 3), (0, 4), (5, 7)] {
        let (pa, pb) = (num(&holding[a]["force"]), num(&holding[b]["force"]));
        assert!((pa - pb).abs() < 1e-5 * pa, "{pa} vs {pb}");
    }
    let weakest = num(&g["weakest"]["force"]);
    assert!(holding.iter().all(|d| num(&d["force"]) >= weakest));
}

#[test]
fn quality_writes_csv_and_a_polar_plot() {
    let dir = temp_dir("gripper-quality");
    let svg = dir.join("polar.svg");
    let csv = run_ok(&[
        "gripper",
        "quality",
        "--directions",
        "12",
        "--csv",
        "--plot",
        svg.to_str().unwrap(),
    ]);
    let mut lines = csv.lines();
    assert_eq!(
        lines.next().unwrap(),
        "equilibrium,x,y,alpha_deg,force,reason,finger,end_x,end_y"
    );
    assert_eq!(lines.count(), 12);
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.starts_with("<svg") || text.contains("<svg"));
    assert!(text.contains("holding force P cos α [N]"));
    assert!(text.contains("weakest: P ="));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn quality_rejects_bad_input() {
    rejects(
        &["gripper", "quality", "--directions", "0"],
        &["--directions", "0"],
    );
    rejects(
        &["gripper", "quality", "--directions", "100000"],
        &["--directions", "100000", "3600"],
    );
    rejects(
        &["gripper", "quality", "--left-set", "Robj=30"],
        &["Robj", "30"],
    );
    // No stable grasp to draw (a straight phalanx has none): the plot says so.
    let dir = temp_dir("gripper-quality-none");
    let svg = dir.join("none.svg");
    rejects(
        &[
            "gripper",
            "quality",
            "--set",
            "Rph=inf",
            "--plot",
            svg.to_str().unwrap(),
        ],
        &["--plot", "no stable precision grasp"],
    );
    assert!(!svg.exists());
    std::fs::remove_dir_all(&dir).ok();
}
