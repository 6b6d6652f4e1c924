//! `tolerance` (issue 12, item 5): a box around a known design limit (an end of an interval
//! that `limits` reports) is unsafe; a small box well inside is safe, and its sampled worst-case
//! position agrees with the linear prediction from the exact sensitivities to second order in
//! the box's size; the command's JSON parsed back; bad input refused with exit code 2.

mod common;

use common::{json, rejects, run_ok};
use stablegrasp::analyses::limits::{default_scan, intervals};
use stablegrasp::analyses::tolerance::{Tolerance, check, points, tolerance_box};
use stablegrasp::{Design, Param};

fn design(sets: &[&str]) -> Design {
    Design::from_sources(None, sets).unwrap()
}

fn tols(args: &[&str]) -> Vec<Tolerance> {
    args.iter().map(|a| Tolerance::parse(a).unwrap()).collect()
}

#[test]
fn a_box_around_a_design_limit_from_limits_is_unsafe() {
    // Fig. 11's interval of θ2ML at Rph 140, Robj 20: below its lower end the phalanx flexes
    // off the limit (Eq. 13), above its upper end the contact passes the tip (Eq. 12).
    let f = design(&["Rph=140", "r1=15.5"]);
    let iv = intervals(
        &f,
        Param::Theta2Ml,
        &default_scan(Param::Theta2Ml, &f),
        1e-6,
    );
    assert_eq!(iv.len(), 1, "{iv:?}");
    for end in [iv[0].lower, iv[0].upper] {
        let g = f
            .with(Param::Theta2Ml, stablegrasp::Value::Number(end))
            .unwrap();
        let t = tols(&["theta2_ml=0.01", "L1=0.1"]);
        check(&g, &t).unwrap();
        let r = tolerance_box(&g, &t, 16);
        assert!(!r.safe, "box around θ2ML = {end} reported safe");
        assert!(r.points.iter().any(|p| p.stable_grasp));
        assert!(r.points.iter().any(|p| !p.stable_grasp));
        // Moved well inside the interval, the same box is safe.
        let mid = 0.5 * (iv[0].lower + iv[0].upper);
        let g = f
            .with(Param::Theta2Ml, stablegrasp::Value::Number(mid))
            .unwrap();
        assert!(tolerance_box(&g, &t, 16).safe);
    }
}

#[test]
fn a_small_box_well_inside_agrees_with_the_linear_prediction_to_second_order() {
    let f = design(&["theta2_ml=0.78"]);
    let err = |scale: f64| {
        let t: Vec<Tolerance> = [("L0", 0.2), ("L1", 0.2), ("Rph", 2.0), ("d", 0.1)]
            .iter()
            .map(|(p, d)| Tolerance::parse(&format!("{p}={}", d * scale)).unwrap())
            .collect();
        let r = tolerance_box(&f, &t, 8);
        assert!(r.safe);
        let lin = r.linear.unwrap();
        let (lo, hi) = (r.y_min.unwrap().value, r.y_max.unwrap().value);
        // A corner maximizes the linear prediction, so the sampled extremes sit within
        // second-order terms of it.
        ((lo - lin.y_min).abs().max((hi - lin.y_max).abs()), hi - lo)
    };
    let (e1, spread) = err(1.0);
    let (e2, _) = err(0.5);
    assert!(spread > 1.0, "{spread}");
    assert!(e1 < 0.01 * spread, "{e1} of {spread}");
    // Second order: halving the box divides the gap by about four.
    assert!(e2 < e1 / 3.0, "{e1} -> {e2}");
}

#[test]
fn the_box_has_every_corner_and_distinct_interior_points() {
    let p = points(3, 10);
    assert_eq!(p.len(), 18);
    let corners: std::collections::BTreeSet<Vec<i32>> = p[..8]
        .iter()
        .map(|(_, u)| u.iter().map(|x| *x as i32).collect())
        .collect();
    assert_eq!(corners.len(), 8);
    for (_, u) in &p[8..] {
        assert!(u.iter().all(|x| x.abs() < 1.0), "{u:?}");
    }
}

#[test]
fn cli_tolerance_json_reads_back() {
    let v = json(&[
        "tolerance",
        "--set",
        "theta2_ml=0.78",
        "--tol",
        "L1=0.2",
        "--tol",
        "Rph=2",
        "--samples",
        "8",
        "--json",
    ]);
    assert_eq!(v["tolerances"][0]["param"], "L1");
    assert_eq!(v["samples"], 8);
    let o = &v["objects"][0];
    assert_eq!(o["verdict"], "safe");
    assert_eq!(o["points_evaluated"], 12);
    assert_eq!(o["points"].as_array().unwrap().len(), 12);
    let y = o["nominal"]["y"].as_f64().unwrap();
    let dy = o["nominal"]["sensitivity"]["Y"]["L1"].as_f64().unwrap();
    let drph = o["nominal"]["sensitivity"]["Y"]["Rph"].as_f64().unwrap();
    let lin_hi = o["linear"]["y_max"].as_f64().unwrap();
    assert!((lin_hi - (y + dy.abs() * 0.2 + drph.abs() * 2.0)).abs() < 1e-9);
    let hi = o["y_max"]["value"].as_f64().unwrap();
    assert!((hi - lin_hi).abs() < 0.01, "{hi} vs {lin_hi}");
    assert!(o["y_max"]["at"]["L1"].is_number());
    assert!(o["holding_force_min"]["value"].as_f64().unwrap() > 0.0);
    // Unsafe is a result, not an error: exit 0 with the verdict (Rph 200, Robj 40 has its
    // contact beyond the tip).
    let v = json(&[
        "tolerance",
        "--set",
        "Rph=200",
        "--set",
        "Robj=40",
        "--tol",
        "L1=0.2",
        "--json",
    ]);
    assert_eq!(v["objects"][0]["verdict"], "unsafe");
    assert!(v["objects"][0]["reason"].is_string());
}

#[test]
fn cli_tolerance_objects_table_and_csv() {
    let v = json(&[
        "tolerance",
        "--tol",
        "L1=0.2",
        "--objects",
        "20,40",
        "--samples",
        "4",
        "--json",
    ]);
    let objects = v["objects"].as_array().unwrap();
    assert_eq!(objects.len(), 2);
    assert_eq!(objects[1]["Robj"], 40.0);
    let table = run_ok(&["tolerance", "--tol", "L1=0.2", "--samples", "4"]);
    assert!(table.contains("verdict: safe"), "{table}");
    let csv = run_ok(&["tolerance", "--tol", "L1=0.2", "--samples", "4", "--csv"]);
    let mut lines = csv.lines();
    assert_eq!(
        lines.next().unwrap(),
        "Robj,kind,L1,stable_grasp,reason,y,holding_out,holding_in"
    );
    assert_eq!(lines.count(), 2 + 4);
}

#[test]
fn cli_tolerance_refuses_bad_input() {
    rejects(&["tolerance", "--tol", "L9=0.2"], &["--tol", "L9"]);
    rejects(
        &["tolerance", "--tol", "L1=0"],
        &["--tol", "L1=0", "positive"],
    );
    rejects(&["tolerance", "--tol", "L1=-1"], &["L1=-1", "positive"]);
    rejects(
        &["tolerance", "--tol", "L1=abc"],
        &["L1=abc", "not a number"],
    );
    rejects(&["tolerance", "--tol", "L1=nan"], &["L1=nan"]);
    rejects(&["tolerance", "--tol", "L1"], &["NAME=DELTA"]);
    rejects(
        &[
            "tolerance",
            "--tol",
            "L1=0.1",
            "--tol",
            "proximal_length=0.2",
        ],
        &["second time", "L1=0.1"],
    );
    rejects(
        &["tolerance", "--tol", "r1=0.1", "--tol", "ratio=0.01"],
        &["ratio=0.01", "second time"],
    );
    // The box leaves the domain: Rph - δ <= Robj, K - δ < 0, Robj - δ <= 0.
    rejects(&["tolerance", "--tol", "Rph=130"], &["Rph=130", "domain"]);
    rejects(&["tolerance", "--tol", "K=1"], &["K=1", "domain"]);
    rejects(&["tolerance", "--tol", "Robj=25"], &["Robj=25", "domain"]);
    rejects(
        &["tolerance", "--set", "Rph=inf", "--tol", "Rph=1"],
        &["Rph=1", "straight"],
    );
    rejects(
        &[
            "tolerance",
            "--set",
            "theta2_ml=none",
            "--tol",
            "theta2_ml=0.1",
        ],
        &["theta2_ml=0.1", "no mechanical limit"],
    );
    rejects(
        &[
            "tolerance",
            "--tol",
            "L1=0.1",
            "--samples",
            "100",
            "--max-cells",
            "50",
        ],
        &["102", "--max-cells"],
    );
    rejects(&["tolerance"], &["--tol"]);
}

#[test]
fn cli_equilibria_sensitivity_field() {
    let v = json(&["equilibria", "--sensitivity", "--json"]);
    let eqs = v["equilibria"].as_array().unwrap();
    let grasps: Vec<_> = eqs
        .iter()
        .filter(|e| e["stable"] == true && e["valid"] == true)
        .collect();
    assert!(!grasps.is_empty());
    for e in eqs {
        let s = &e["sensitivity"];
        if e["stable"] == true
            && e["valid"] == true
            && e["state"] != "corner"
            && e["state"] != "power"
        {
            assert!(s["Y"]["L1"].is_number(), "{e}");
            assert!(s["holding_force"].is_object(), "{e}");
        } else {
            assert!(s.is_null(), "{e}");
        }
    }
    // Without the flag the field is absent.
    let v = json(&["equilibria", "--json"]);
    assert!(v["equilibria"][0].get("sensitivity").is_none());
    rejects(
        &["equilibria", "--sensitivity", "--objects", "20,40"],
        &["--sensitivity", "--objects"],
    );
}

#[test]
fn a_box_pushed_in_agrees_with_the_linear_holding_force_to_second_order() {
    // Table III's Rph 90, Robj 20 grasp holds least pushed in (0.33 N in, 0.72 N out), where
    // the force peaks as the finger leaves the limit: its exact sensitivities
    // (`sensitivity::limit_switch`) give the linear prediction F - Σ |dF/dp| δp, which the
    // sampled minimum (a corner holds the worst case of the linear part) meets to second order.
    let f = design(&["Rph=90", "theta2_ml=0.78"]);
    let err = |scale: f64| {
        let t: Vec<Tolerance> = [("L1", 0.4), ("Rph", 2.0), ("theta2_ml", 0.01)]
            .iter()
            .map(|(p, d)| Tolerance::parse(&format!("{p}={}", d * scale)).unwrap())
            .collect();
        let r = tolerance_box(&f, &t, 8);
        assert!(r.safe);
        let nominal = r.nominal.as_ref().unwrap().holding.1;
        let (worst, direction) = r.holding_force_min.unwrap();
        assert_eq!(direction, "in");
        let lin = r
            .linear
            .unwrap()
            .holding_force_min
            .expect("the pushed-in holding force is differentiable");
        ((worst.value - lin).abs(), nominal - worst.value)
    };
    let (e1, drop) = err(1.0);
    let (e2, _) = err(0.5);
    eprintln!("gap {e1} of a drop {drop}, halved {e2}");
    assert!(drop > 0.01, "{drop}");
    assert!(e1 < 0.05 * drop, "{e1} of {drop}");
    // Second order: halving the box divides the gap by about four.
    assert!(e2 < e1 / 3.0, "{e1} -> {e2}");
}
