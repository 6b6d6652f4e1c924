//! End-to-end tests of `stablegrasp gripper equilibria`, `gripper draw`, `gripper pullout` and
//! `gripper quality` with general finger designs (issue 9, items 3 and 5; issue 12, item 3): the
//! JSON parsed back and compared with the library, the paper-form gripper through
//! `--left`/`--right`, overrides by path, refusals with exit code 2.

mod common;
use common::{json, rejects, run_ok};

use serde_json::Value;
use stablegrasp::general::GeneralDesign;
use stablegrasp::gripper::general::{GeneralGripper, find_general_gripper_equilibria};
use stablegrasp::gripper::{Gripper, find_gripper_equilibria};

fn example(name: &str) -> String {
    format!("{}/examples/{name}", env!("CARGO_MANIFEST_DIR"))
}

fn keys(v: &Value) -> Vec<&str> {
    v.as_object().unwrap().keys().map(String::as_str).collect()
}

#[test]
fn json_has_the_documented_shape_and_agrees_with_the_library() {
    let (l, r) = (example("three-phalanx.toml"), example("fourbar.toml"));
    let v = json(&[
        "gripper",
        "equilibria",
        "--left",
        &l,
        "--right",
        &r,
        "--json",
    ]);
    assert_eq!(keys(&v), ["left", "right", "equilibria"]);
    let g = GeneralGripper::try_new(
        GeneralDesign::from_sources(std::path::Path::new(&l), &[] as &[&str]).unwrap(),
        GeneralDesign::from_sources(std::path::Path::new(&r), &[] as &[&str]).unwrap(),
        stablegrasp::error::Origin::Program,
    )
    .unwrap();
    let lib = find_general_gripper_equilibria(&g);
    let eqs = v["equilibria"].as_array().unwrap();
    assert_eq!(eqs.len(), lib.len());
    assert!(!eqs.is_empty());
    for (e, x) in eqs.iter().zip(&lib) {
        assert_eq!(
            keys(e),
            [
                "x",
                "y",
                "fingers",
                "stable",
                "eigenvalues",
                "valid",
                "violations",
                "palm",
                "object_stiffness",
                "object_eigenvalues"
            ]
        );
        assert!((e["x"].as_f64().unwrap() - x.x).abs() < 1e-12);
        assert!((e["y"].as_f64().unwrap() - x.y).abs() < 1e-12);
        assert_eq!(e["stable"].as_bool().unwrap(), x.stable());
        assert_eq!(e["valid"].as_bool().unwrap(), x.valid());
        let fingers = e["fingers"].as_array().unwrap();
        assert_eq!(fingers.len(), 2);
        for (f, side) in fingers.iter().zip(["left", "right"]) {
            assert_eq!(keys(f), ["side", "angles", "contacts", "limits", "grasp"]);
            assert_eq!(f["side"], side);
            for c in f["contacts"].as_array().unwrap() {
                assert_eq!(keys(c), ["phalanx", "at", "position", "force"]);
                assert!(["profile", "corner"].contains(&c["at"].as_str().unwrap()));
            }
            for l in f["limits"].as_array().unwrap() {
                assert_eq!(keys(l), ["joint", "bound"]);
                assert!(["max", "min"].contains(&l["bound"].as_str().unwrap()));
            }
            assert!(["precision", "power", "none"].contains(&f["grasp"].as_str().unwrap()));
        }
        assert_eq!(fingers[0]["angles"].as_array().unwrap().len(), 3);
        assert_eq!(fingers[1]["angles"].as_array().unwrap().len(), 2);
    }
}

/// The paper's Fig. 5 finger as a general file on the left, the paper-form default finger with
/// Rph = 90 on the right (converted): the valid equilibria of the paper-form gripper of the same
/// two fingers are printed, asymmetric ones included.
#[test]
fn a_general_and_a_paper_finger_give_the_paper_form_equilibria() {
    let v = json(&[
        "gripper",
        "equilibria",
        "--left",
        &example("paper-fig5.toml"),
        "--right-set",
        "Rph=90",
        "--json",
    ]);
    let eqs = v["equilibria"].as_array().unwrap();
    let p = Gripper::from_sources(None, &[] as &[&str], &[] as &[&str], &["Rph=90"]).unwrap();
    let reference: Vec<_> = find_gripper_equilibria(&p)
        .into_iter()
        .filter(|e| e.valid())
        .collect();
    assert!(reference.iter().any(|r| r.x.abs() > 1.0));
    for r in &reference {
        assert!(
            eqs.iter()
                .any(|e| (e["x"].as_f64().unwrap() - r.x).abs() < 1e-7
                    && (e["y"].as_f64().unwrap() - r.y).abs() < 1e-7
                    && e["valid"].as_bool().unwrap()
                    && e["stable"].as_bool().unwrap() == r.stable()),
            "{r:#?} not printed"
        );
    }
    // The path override reaches the general file: the same right finger written as a path.
    let w = json(&[
        "gripper",
        "equilibria",
        "--left",
        &example("paper-fig5.toml"),
        "--right",
        &example("paper-fig5.toml"),
        "--right-set",
        "phalanx.2.radius=90",
        "--json",
    ]);
    let xs = |v: &Value| -> Vec<(f64, f64)> {
        v["equilibria"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|e| e["valid"].as_bool().unwrap())
            .map(|e| (e["x"].as_f64().unwrap(), e["y"].as_f64().unwrap()))
            .collect()
    };
    let (a, b) = (xs(&v), xs(&w));
    assert_eq!(a.len(), b.len());
    for (p, q) in a.iter().zip(&b) {
        assert!((p.0 - q.0).abs() < 1e-9 && (p.1 - q.1).abs() < 1e-9);
    }
}

#[test]
fn draw_writes_both_general_fingers() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("g.svg");
    let out = out.to_str().unwrap();
    run_ok(&[
        "gripper",
        "draw",
        "--left",
        &example("three-phalanx.toml"),
        "--right",
        &example("fourbar.toml"),
        "-o",
        out,
    ]);
    let svg = std::fs::read_to_string(out).unwrap();
    roxmltree::Document::parse(&svg).expect("well-formed SVG");
    assert!(svg.contains("gripper equilibrium"));
}

#[test]
fn bad_input_exits_2_and_names_the_value() {
    let l = example("three-phalanx.toml");
    rejects(
        &[
            "gripper",
            "equilibria",
            "--left",
            &l,
            "--left-set",
            "phalanx.3.max",
        ],
        &["--left-set", "phalanx.3.max"],
    );
    rejects(
        &[
            "gripper",
            "equilibria",
            "--left",
            &l,
            "--left-set",
            "phalanx.9.max=1",
        ],
        &["phalanx.9.max"],
    );
    rejects(
        &[
            "gripper",
            "equilibria",
            "--left",
            &l,
            "--right-set",
            "Robj=30",
        ],
        &["Robj", "30", "--right-set Robj=30"],
    );
    rejects(
        &["gripper", "equilibria", "--left", "/nonexistent.toml"],
        &["/nonexistent.toml"],
    );
    // The Section II.A sweep is over the paper's parameters: it says so.
    rejects(
        &["gripper", "sweep", "--design", &l],
        &["--design", "three-phalanx.toml", "Section II.A", "general"],
    );
    rejects(
        &["gripper", "sweep", "--over", "phalanx.2.max=0.2:1:3"],
        &["--over", "phalanx.2.max", "Section II.A", "general"],
    );
    rejects(
        &["gripper", "quality", "--left", &l, "--directions", "0"],
        &["--directions", "0"],
    );
    rejects(
        &["gripper", "pullout", "--left", &l, "--step", "0"],
        &["--step", "0"],
    );
    rejects(
        &[
            "gripper",
            "draw",
            "--left",
            &l,
            "--equilibrium",
            "999",
            "-o",
            "/tmp/x.svg",
        ],
        &["--equilibrium", "999"],
    );
}

/// `gripper pullout --left --right --json`: the paper form's keys, each finger as `{"state",
/// "angles", "contacts", "limits"}`, the samples those of the library's pull-out; `--csv` has
/// one row per sample with every joint's angle.
#[test]
fn general_pullout_json_has_the_paper_shape_and_agrees_with_the_library() {
    let (l, r) = (example("three-phalanx.toml"), example("fourbar.toml"));
    let args = [
        "gripper", "pullout", "--left", &l, "--right", &r, "--from", "40", "--to", "120", "--step",
        "2",
    ];
    let mut with_json = args.to_vec();
    with_json.push("--json");
    let v = json(&with_json);
    assert_eq!(keys(&v), ["design", "samples", "lost"]);
    assert_eq!(keys(&v["design"]), ["left", "right"]);
    let g = GeneralGripper::try_new(
        GeneralDesign::from_sources(std::path::Path::new(&l), &[] as &[&str]).unwrap(),
        GeneralDesign::from_sources(std::path::Path::new(&r), &[] as &[&str]).unwrap(),
        stablegrasp::error::Origin::Program,
    )
    .unwrap();
    let spec = stablegrasp::gripper::pullout::PulloutSpec::try_new(40.0, 120.0, 41).unwrap();
    let lib = stablegrasp::gripper::pullout::pullout(&g, &spec);
    let samples = v["samples"].as_array().unwrap();
    assert!(!samples.is_empty());
    assert_eq!(samples.len(), lib.samples.len());
    for (s, t) in samples.iter().zip(&lib.samples) {
        assert_eq!(
            keys(s),
            [
                "y",
                "x",
                "force_y",
                "stiffness_x",
                "stiffness_y",
                "left",
                "right"
            ]
        );
        assert!((s["y"].as_f64().unwrap() - t.y).abs() < 1e-12);
        assert!((s["x"].as_f64().unwrap() - t.x).abs() < 1e-12);
        assert!((s["force_y"].as_f64().unwrap() - t.force_y).abs() < 1e-12);
        for (f, m) in [(&s["left"], 3), (&s["right"], 2)] {
            assert_eq!(keys(f), ["state", "angles", "contacts", "limits"]);
            assert!(["profile", "corner", "power"].contains(&f["state"].as_str().unwrap()));
            assert_eq!(f["angles"].as_array().unwrap().len(), m);
            for c in f["contacts"].as_array().unwrap() {
                assert_eq!(keys(c), ["phalanx", "at", "force"]);
                assert!(c["force"].as_f64().unwrap() > 0.0);
            }
        }
    }
    match (&v["lost"], &lib.lost) {
        (Value::Null, None) => {}
        (l, Some(t)) => assert!((l["y"].as_f64().unwrap() - t.y).abs() < 1e-12),
        (l, None) => panic!("{l}"),
    }
    let mut with_csv = args.to_vec();
    with_csv.push("--csv");
    let csv = run_ok(&with_csv);
    let mut lines = csv.lines();
    assert_eq!(
        lines.next().unwrap(),
        "y,x,force_y,stiffness_x,stiffness_y,left_state,left_theta1,left_theta2,left_theta3,right_state,right_theta1,right_theta2"
    );
    assert_eq!(lines.count(), lib.samples.len());
}

/// `gripper quality --left --right --json` (the three-phalanx finger's middle joint held at
/// θ2 >= 0.1, which gives a grasp free of the palm): the paper form's keys; every stable grasp
/// with the object free is listed with its number among `gripper equilibria`'s, a symmetric positive
/// definite stiffness and one holding force >= 0 per direction, the weakest the smallest;
/// `--plot` writes the polar chart.
#[test]
fn general_quality_json_has_the_paper_shape() {
    let (l, r) = (example("three-phalanx.toml"), example("fourbar.toml"));
    let v = json(&[
        "gripper",
        "quality",
        "--left",
        &l,
        "--right",
        &r,
        "--left-set",
        "phalanx.2.min=0.1",
        "--directions",
        "8",
        "--json",
    ]);
    assert_eq!(keys(&v), ["design", "directions", "grasps"]);
    assert_eq!(v["directions"], 8);
    let eqs = json(&[
        "gripper",
        "equilibria",
        "--left",
        &l,
        "--right",
        &r,
        "--left-set",
        "phalanx.2.min=0.1",
        "--json",
    ]);
    let eqs = eqs["equilibria"].as_array().unwrap();
    let grasps = v["grasps"].as_array().unwrap();
    assert!(!grasps.is_empty());
    let free_stable = eqs
        .iter()
        .filter(|e| e["stable"] == true && e["valid"] == true && e["palm"].is_null())
        .count();
    assert_eq!(grasps.len(), free_stable);
    for q in grasps {
        assert_eq!(
            keys(q),
            [
                "equilibrium",
                "x",
                "y",
                "states",
                "stiffness",
                "holding",
                "weakest"
            ]
        );
        let n = q["equilibrium"].as_u64().unwrap() as usize;
        let e = &eqs[n - 1];
        assert!((e["x"].as_f64().unwrap() - q["x"].as_f64().unwrap()).abs() < 1e-9);
        assert!((e["y"].as_f64().unwrap() - q["y"].as_f64().unwrap()).abs() < 1e-9);
        let k = &q["stiffness"];
        let m = |i: usize, j: usize| k["matrix"][i][j].as_f64().unwrap();
        assert!((m(0, 1) - m(1, 0)).abs() <= 1e-12 * m(0, 0).abs().max(m(1, 1).abs()));
        assert!(k["eigenvalues"][0].as_f64().unwrap() > 0.0);
        // The object stiffness `gripper equilibria` reports for the same grasp.
        let s = &e["object_stiffness"];
        for i in 0..2 {
            for j in 0..2 {
                let a = s[i][j].as_f64().unwrap();
                assert!((a - m(i, j)).abs() < 1e-6 * (1.0 + a.abs()), "{s} vs {k}");
            }
        }
        let holding = q["holding"].as_array().unwrap();
        assert_eq!(holding.len(), 8);
        let mut smallest = f64::INFINITY;
        for d in holding {
            assert!(d["force"].as_f64().unwrap() >= 0.0);
            assert!(
                [
                    "fold",
                    "lost_contact",
                    "over_tip",
                    "state_switch",
                    "out_of_reach",
                    "force_cap"
                ]
                .contains(&d["reason"].as_str().unwrap())
            );
            smallest = smallest.min(d["force"].as_f64().unwrap());
        }
        assert!((q["weakest"]["force"].as_f64().unwrap() - smallest).abs() < 1e-12);
    }
    let dir = std::env::temp_dir().join(format!("stablegrasp-gq-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let svg = dir.join("polar.svg");
    run_ok(&[
        "gripper",
        "quality",
        "--left",
        &l,
        "--right",
        &r,
        "--left-set",
        "phalanx.2.min=0.1",
        "--directions",
        "8",
        "--plot",
        svg.to_str().unwrap(),
    ]);
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.contains("<svg") && text.contains("grasp"));
    let _ = std::fs::remove_dir_all(&dir);
}
