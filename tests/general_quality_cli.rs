//! `equilibria` and `close` with a general design (issue 12 for general fingers): the JSON parsed
//! back equals the library's `general::quality` values, and bad input exits 2 naming the value.

mod common;
use common::{json, rejects};

use std::path::Path;

use stablegrasp::general::GeneralDesign;
use stablegrasp::general::find_general_equilibria;
use stablegrasp::general::quality as gq;

const THREE: &str = "examples/three-phalanx.toml";
const TORQUE: &str = "examples/torque-table.toml";

fn load(path: &str, sets: &[&str]) -> GeneralDesign {
    GeneralDesign::from_sources(&Path::new(env!("CARGO_MANIFEST_DIR")).join(path), sets).unwrap()
}

#[test]
fn equilibria_prints_each_stable_grasps_quality() {
    for (path, sets) in [(TORQUE, vec![]), (THREE, vec!["phalanx.3.max=0.3"])] {
        let mut args = vec!["equilibria", "--design", path, "--json"];
        for s in &sets {
            args.extend(["--set", s]);
        }
        let v = json(&args);
        let f = load(path, &sets);
        let eqs = find_general_equilibria(&f);
        let printed = v["equilibria"].as_array().unwrap();
        assert_eq!(printed.len(), eqs.len());
        let mut stable = 0;
        for (p, e) in printed.iter().zip(&eqs) {
            if !gq::is_stable_grasp(e) {
                for k in ["basin", "holding_force", "barrier", "stiffness"] {
                    assert!(p[k].is_null(), "{path}: {k} of {p}");
                }
                continue;
            }
            stable += 1;
            let q = gq::quality(&f, e);
            let num = |x: &serde_json::Value| x.as_f64().unwrap();
            assert!((num(&p["basin"][0]) - q.basin.lo.y).abs() < 1e-9, "{p}");
            assert!((num(&p["basin"][1]) - q.basin.hi.y).abs() < 1e-9, "{p}");
            let hf = &p["holding_force"];
            assert!((num(&hf["out"]) - q.holding_force.out.force).abs() < 1e-12);
            assert!((num(&hf["in"]) - q.holding_force.inward.force).abs() < 1e-12);
            let b = &p["barrier"];
            assert!((num(&b["out"]) - q.barrier.out.energy).abs() < 1e-12);
            assert!((num(&b["in"]) - q.barrier.inward.energy).abs() < 1e-12);
            assert!((num(&p["stiffness"]) - q.stiffness).abs() < 1e-12 * q.stiffness.abs());
            // A stable grasp lies inside its basin and resists both ways.
            assert!(q.basin.lo.y <= e.y && e.y <= q.basin.hi.y);
            assert!(q.holding_force.out.force > 0.0 && q.holding_force.inward.force > 0.0);
        }
        assert!(stable >= 1, "{path}: no stable grasp");
    }
}

#[test]
fn close_prints_the_outcome_and_the_path() {
    let f = load(THREE, &["phalanx.3.max=0.3"]);
    for y0 in [135.0, 140.0, 150.0] {
        let text = y0.to_string();
        let v = json(&[
            "close",
            "--design",
            THREE,
            "--set",
            "phalanx.3.max=0.3",
            "--y0",
            &text,
            "--json",
        ]);
        let c = gq::close(&f, y0, None).unwrap();
        assert_eq!(v["outcome"], c.outcome.name());
        match c.outcome.y() {
            Some(y) => assert!((v["y"].as_f64().unwrap() - y).abs() < 1e-12),
            None => assert!(v["y"].is_null()),
        }
        let path = v["path"].as_array().unwrap();
        assert_eq!(path.len(), c.path.len());
        for (p, s) in path.iter().zip(&c.path) {
            assert!((p["y"].as_f64().unwrap() - s.y).abs() < 1e-12);
            assert!((p["force"].as_f64().unwrap() - s.relaxed.force).abs() < 1e-12);
            assert_eq!(p["angles"].as_array().unwrap().len(), 3);
            for k in ["contacts", "limits", "state", "valid", "violations"] {
                assert!(!p[k].is_null(), "{k} in {p}");
            }
        }
        // Released at 140 mm the object settles in the design's stable grasp.
        if y0 == 140.0 {
            let g = find_general_equilibria(&f)
                .into_iter()
                .find(gq::is_stable_grasp)
                .unwrap();
            assert!((v["y"].as_f64().unwrap() - g.y).abs() < 1e-3, "{v}");
        }
    }
    // A start given explicitly.
    let v = json(&[
        "close",
        "--design",
        THREE,
        "--y0",
        "140",
        "--start",
        "2.0,0.4,0.7",
        "--json",
    ]);
    assert!(["grasp", "ejected", "escaped"].contains(&v["outcome"].as_str().unwrap()));
}

#[test]
fn close_refuses_bad_input_with_exit_2() {
    rejects(
        &["close", "--design", THREE, "--y0", "10"],
        &["--y0", "10", "palm"],
    );
    rejects(
        &[
            "close", "--design", THREE, "--y0", "140", "--start", "1,0.9,0",
        ],
        &["--start", "1,0.9,0", "upper bound"],
    );
    rejects(
        &["close", "--design", THREE, "--y0", "140", "--start", "1,0"],
        &["--start", "3 angles"],
    );
    rejects(
        &[
            "close", "--design", THREE, "--y0", "140", "--start", "1,x,0",
        ],
        &["--start", "`x`"],
    );
    rejects(
        &[
            "close", "--design", THREE, "--y0", "140", "--start", "3.5,0,0",
        ],
        &["--start", "(0, π)"],
    );
    // The object inside the finger: the proximal phalanx at θ1 = π/2 runs up x = -40 from
    // (-40, 0); an object of radius 20 at Y0 = 30 clears it (x = 0 is 40 mm away), but with
    // L0 = 10 it overlaps it.
    rejects(
        &[
            "close",
            "--design",
            THREE,
            "--set",
            "L0=10",
            "--y0",
            "30",
            "--start",
            "1.5708,0,0",
        ],
        &["--y0", "30", "inside the finger", "phalanx 1"],
    );
}

/// A grasp that rests on the palm (the four-bar finger's first two: the object on the palm,
/// against the proximal phalanx) cannot be pushed further in: the palm, rigid, takes any inward
/// load (its gap Y - Robj has gradient e_Y alone, so an inward load P raises the palm's contact
/// force by P and leaves the finger's balance as it is). Its holding force and barrier inward
/// are infinite, written `null` in the JSON (not 0: a grasp the palm holds is not the weakest
/// inward), and the weaker direction by which maps and `design` rank grasps is the pull out.
#[test]
fn a_grasp_on_the_palm_is_not_pushed_in() {
    const FOURBAR: &str = "examples/fourbar.toml";
    let v = json(&["equilibria", "--design", FOURBAR, "--json"]);
    let f = load(FOURBAR, &[]);
    let eqs = find_general_equilibria(&f);
    let mut on_palm = 0;
    for (p, e) in v["equilibria"].as_array().unwrap().iter().zip(&eqs) {
        if !gq::is_stable_grasp(e) {
            continue;
        }
        let q = gq::quality(&f, e);
        let palm = e
            .contacts
            .iter()
            .find(|c| c.candidate == stablegrasp::general::model::Candidate::Palm);
        if !gq::at_palm(&f, e.y) {
            assert!(palm.is_none());
            assert!(q.holding_force.inward.force.is_finite(), "{p}");
            assert!(p["holding_force"]["in"].as_f64().is_some(), "{p}");
            continue;
        }
        on_palm += 1;
        let palm = palm.expect("a grasp at Y = Robj touches the palm");
        assert!(palm.force > 0.0, "the palm pushes: {p}");
        assert!(q.holding_force.inward.force.is_infinite(), "{q:?}");
        assert!(q.barrier.inward.energy.is_infinite(), "{q:?}");
        assert!(p["holding_force"]["in"].is_null(), "{p}");
        assert!(p["barrier"]["in"].is_null(), "{p}");
        let out = p["holding_force"]["out"].as_f64().unwrap();
        assert!(
            out > 0.0 && (out - q.holding_force.out.force).abs() < 1e-12,
            "{p}"
        );
        let (weakest, direction) = q.holding_force.weakest();
        assert!((weakest - out).abs() < 1e-12, "{p}");
        assert_eq!(direction, stablegrasp::analyses::quality::Direction::Out);
    }
    assert!(on_palm >= 2, "{on_palm} grasps on the palm");
}
