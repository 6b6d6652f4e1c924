//! End-to-end tests of `stablegrasp gripper equilibria` and `gripper draw` with general finger
//! designs (issue 9, items 3 and 5): the JSON parsed back and compared with the library, the
//! paper-form gripper through `--left`/`--right`, overrides by path, refusals with exit code 2.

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
    for sub in ["pullout", "quality"] {
        rejects(
            &["gripper", sub, "--left", &l],
            &["--design", "three-phalanx.toml"],
        );
    }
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
