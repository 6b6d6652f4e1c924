//! `design --objective holding_force` (issue 12, item 4): the recommended design's smallest
//! holding force over the objects is the largest over the region's grid points, found here by
//! brute force over the same grid with the quality functions directly, and every object has a
//! stable grasp there (checked through `equilibria` on the command line, an independent path).

mod common;

use common::{json, run_ok};
use stablegrasp::analyses::limits::default_scan;
use stablegrasp::analyses::quality::holding_force;
use stablegrasp::analyses::synthesis::{Space, holding_force_design, try_synthesis};
use stablegrasp::finger::equilibrium::{Equilibrium, find_equilibria};
use stablegrasp::numerics::range::GridRange;
use stablegrasp::{Design, Param, Value};

/// The smallest holding force of the design over the objects, computed directly: `None` when an
/// object has no stable valid grasp (the first by Y is the one held).
fn brute_weakest(d: &Design, objects: &[f64]) -> Option<(f64, f64)> {
    let mut weakest: Option<(f64, f64)> = None;
    for &r in objects {
        let f = d.with(Param::Robj, Value::Number(r)).unwrap();
        let eqs = find_equilibria(&f);
        let g = eqs.iter().find(|e| Equilibrium::is_stable_grasp(e))?;
        let h = holding_force(&f, g);
        let force = h.out.force.min(h.inward.force);
        if weakest.is_none_or(|w| force < w.0) {
            weakest = Some((force, r));
        }
    }
    weakest
}

#[test]
fn the_recommendation_is_the_brute_force_maximum_over_the_grid() {
    let base = Design::default();
    let objects = [20.0, 40.0];
    let x = GridRange {
        from: 90.0,
        to: 190.0,
        points: 6,
    };
    let scan = GridRange {
        points: 21,
        ..default_scan(Param::Theta2Ml, &base)
    };
    let s = try_synthesis(&base, Space::Limit, &x, &scan, &objects, &|| {}).unwrap();
    let r = holding_force_design(&base, Space::Limit, &s, &scan, &objects, &|| {})
        .unwrap()
        .expect("a recommendation");
    let mut best: Option<(f64, f64, f64, f64)> = None;
    let mut feasible = 0;
    for xv in x.values() {
        for yv in scan.values() {
            let d = base
                .with(Param::Rph, Value::Number(xv))
                .and_then(|d| d.with(Param::Theta2Ml, Value::Number(yv)))
                .unwrap();
            if let Some((force, robj)) = brute_weakest(&d, &objects) {
                feasible += 1;
                if best.is_none_or(|b| force > b.2) {
                    best = Some((xv, yv, force, robj));
                }
            }
        }
    }
    let (bx, by, bf, brobj) = best.unwrap();
    assert!(feasible > 10, "only {feasible} feasible grid points");
    assert!(
        (r.holding_force.force - bf).abs() < 1e-12,
        "{r:?} vs brute force {bf} at ({bx}, {by})"
    );
    assert_eq!((r.x, r.y, r.holding_force.robj), (bx, by, brobj));
    // It lies in the region, inside its interval.
    assert!(r.interval.lower <= r.y && r.y <= r.interval.upper);
}

#[test]
fn every_object_has_a_stable_grasp_at_the_recommendation() {
    let args = [
        "design",
        "--objective",
        "holding_force",
        "--objects",
        "20,40",
        "--x",
        "Rph=90:190:6",
        "--range",
        "-1:1.5:21",
        "--json",
    ];
    let out = json(&args);
    assert_eq!(out["objective"], "holding_force");
    let r = &out["recommended"];
    let (x, y) = (r["x"].as_f64().unwrap(), r["y"].as_f64().unwrap());
    let force = r["holding_force"]["force"].as_f64().unwrap();
    let limiting = r["holding_force"]["robj"].as_f64().unwrap();
    let direction = r["holding_force"]["direction"]
        .as_str()
        .unwrap()
        .to_string();
    assert!(force > 0.0);
    let mut smallest = f64::INFINITY;
    for robj in [20.0, 40.0] {
        let alone = json(&[
            "equilibria",
            "--set",
            &format!("Rph={x}"),
            "--set",
            &format!("theta2_ml={y}"),
            "--set",
            &format!("Robj={robj}"),
            "--json",
        ]);
        assert_eq!(alone["verdict"]["stable_grasp"], true, "Robj {robj}");
        let gy = alone["verdict"]["y"].as_f64().unwrap();
        let g = alone["equilibria"]
            .as_array()
            .unwrap()
            .iter()
            .find(|e| (e["y"].as_f64().unwrap() - gy).abs() < 1e-12 && !e["basin"].is_null())
            .unwrap();
        let (out_f, in_f) = (
            g["holding_force"]["out"].as_f64().unwrap(),
            g["holding_force"]["in"].as_f64().unwrap(),
        );
        let m = out_f.min(in_f);
        if (robj - limiting).abs() < 1e-12 {
            assert!((m - force).abs() < 1e-9, "{m} vs {force}");
            let weaker = if in_f < out_f { "in" } else { "out" };
            assert_eq!(weaker, direction);
        }
        smallest = smallest.min(m);
    }
    assert!((smallest - force).abs() < 1e-9);
    // The table says the same.
    let table = run_ok(&args[..args.len() - 1]);
    assert!(table.contains("largest smallest holding force"), "{table}");
    assert!(table.contains(&format!("{force:.4} N")), "{table}");
}

/// The default objective is the margin's, byte for byte.
#[test]
fn the_default_objective_is_unchanged() {
    let args = [
        "design",
        "--objects",
        "20,40",
        "--x",
        "Rph=90:190:6",
        "--json",
    ];
    let default = run_ok(&args);
    let margin = run_ok(&[&args[..], &["--objective", "margin"]].concat());
    assert_eq!(default, margin);
    let v: serde_json::Value = serde_json::from_str(&default).unwrap();
    assert!(v.get("objective").is_none());
    assert!(v["recommended"].get("margin").is_some());
}
