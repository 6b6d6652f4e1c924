//! `equilibria` with a general design file (docs/general-model.md): the JSON shape of issue 9,
//! and the paper's finger written in the general form gives the paper-form command's grasp.

mod common;
use common::{json, rejects};

#[test]
fn a_general_design_prints_the_issue_9_shape_and_the_papers_grasp() {
    let v = json(&[
        "equilibria",
        "--design",
        "examples/paper-fig5.toml",
        "--json",
    ]);
    let eqs = v["equilibria"].as_array().unwrap();
    assert!(v["design"]["phalanx"].as_array().unwrap().len() == 2);
    for e in eqs {
        let mut keys: Vec<&str> = e.as_object().unwrap().keys().map(String::as_str).collect();
        keys.sort();
        assert_eq!(
            keys,
            [
                "angles",
                "barrier",
                "basin",
                "contacts",
                "eigenvalues",
                "grasp",
                "holding_force",
                "limits",
                "stable",
                "stiffness",
                "valid",
                "violations",
                "y"
            ]
        );
        for c in e["contacts"].as_array().unwrap() {
            assert!(["profile", "corner", "palm"].contains(&c["at"].as_str().unwrap()));
        }
    }
    // The same finger in the paper's form: its stable grasp against the limit (Fig. 5).
    let paper = json(&["equilibria", "--json"]);
    let y = paper["verdict"]["y"].as_f64().unwrap();
    let grasp = eqs
        .iter()
        .find(|e| e["grasp"] == "precision" && e["stable"] == true && e["valid"] == true)
        .expect("a stable precision grasp");
    assert!(
        (grasp["y"].as_f64().unwrap() - y).abs() < 1e-9,
        "{grasp} vs {y}"
    );
    assert_eq!(grasp["limits"][0]["joint"], 2);
    assert_eq!(grasp["limits"][0]["bound"], "max");
    // The end-corner equilibrium where the object escapes over the tip: about 168.7 mm by an
    // independent physics simulation (issue 9).
    assert!(eqs.iter().any(|e| {
        e["contacts"][0]["at"] == "corner" && (e["y"].as_f64().unwrap() - 168.7).abs() < 0.1
    }));
}

#[test]
fn general_settings_by_path_and_bad_ones() {
    let v = json(&[
        "equilibria",
        "--design",
        "examples/three-phalanx.toml",
        "--set",
        "phalanx.3.max=0.6",
        "--json",
    ]);
    assert_eq!(v["design"]["phalanx"][2]["max"], 0.6);
    rejects(
        &[
            "equilibria",
            "--design",
            "examples/three-phalanx.toml",
            "--set",
            "phalanx.3.max=abc",
        ],
        &["phalanx.3.max"],
    );
}
