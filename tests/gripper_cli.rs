//! End-to-end tests of `stablegrasp gripper ...`: JSON parsed back, files written, errors and
//! exit codes.

mod common;
mod oracle;
use common::{json, rejects, run_ok};

use serde_json::Value;

use oracle::Params;

fn keys(v: &Value) -> Vec<&str> {
    let mut k: Vec<&str> = v.as_object().unwrap().keys().map(String::as_str).collect();
    k.sort();
    k
}

fn tempdir() -> std::path::PathBuf {
    use std::sync::atomic::{AtomicUsize, Ordering};
    static N: AtomicUsize = AtomicUsize::new(0);
    let dir = std::env::temp_dir().join(format!(
        "stablegrasp-gripper-cli-{}-{}",
        std::process::id(),
        N.fetch_add(1, Ordering::SeqCst)
    ));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn equilibria_json_has_the_documented_shape() {
    let v = json(&["gripper", "equilibria", "--json"]);
    assert_eq!(keys(&v), ["design", "equilibria"]);
    assert_eq!(keys(&v["design"]), ["left", "right"]);
    assert_eq!(v["design"]["left"], v["design"]["right"]);
    assert_eq!(v["design"]["left"].as_object().unwrap().len(), 12);
    let eqs = v["equilibria"].as_array().unwrap();
    assert!(!eqs.is_empty());
    for e in eqs {
        assert_eq!(
            keys(e),
            [
                "contact_force",
                "coordinates",
                "eigenvalues",
                "left",
                "line_angle",
                "right",
                "stable",
                "valid",
                "violations",
                "x",
                "y"
            ]
        );
        for side in ["left", "right"] {
            assert_eq!(
                keys(&e[side]),
                [
                    "contact",
                    "contact_force",
                    "limit_margin",
                    "psi",
                    "state",
                    "theta1",
                    "theta2",
                    "valid",
                    "violations"
                ]
            );
        }
        let n = e["eigenvalues"].as_array().unwrap().len();
        assert_eq!(n, e["coordinates"].as_array().unwrap().len());
        let free = ["left", "right"]
            .iter()
            .filter(|s| e[**s]["state"] == "free")
            .count();
        assert_eq!(n, 2 + free);
        let ev: Vec<f64> = e["eigenvalues"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect();
        assert!(ev.windows(2).all(|w| w[0] <= w[1]));
        assert_eq!(e["stable"].as_bool().unwrap(), ev[0] > 0.0);
        assert_eq!(
            e["valid"].as_bool().unwrap(),
            e["violations"].as_array().unwrap().is_empty()
        );
    }
    // On the line of symmetry the two mirrored fingers are one finger: the equilibria with
    // x = 0 are exactly the single finger's, as the independent oracle finds them (Fig. 5: the
    // saddle at 112.6 mm and the grasp against the limit at 140.2 mm), stable in y where the
    // single finger is. The others come in mirror pairs (x, -x).
    let x = |e: &Value| e["x"].as_f64().unwrap();
    let y = |e: &Value| e["y"].as_f64().unwrap();
    let on_axis: Vec<&Value> = eqs.iter().filter(|e| x(e).abs() < 1e-9).collect();
    let single: Vec<_> = Params::of(&stablegrasp::Design::default())
        .equilibria()
        .into_iter()
        .filter(|o| o.family == 1)
        .collect();
    assert_eq!(on_axis.len(), single.len(), "{on_axis:?} vs {single:?}");
    for (e, o) in on_axis.iter().zip(&single) {
        assert!((y(e) - o.y).abs() <= 1e-8 * o.y, "{e} vs {o:?}");
        let state = if o.state == oracle::OState::Limit {
            "limit"
        } else {
            "free"
        };
        assert_eq!(e["left"]["state"], state);
        if o.stable == Some(false) {
            assert_eq!(e["stable"], false, "{e}");
        }
    }
    let grasp = on_axis
        .iter()
        .find(|e| e["stable"] == true)
        .expect("Fig. 5's grasp");
    assert!(
        (y(grasp) - 140.2).abs() < 0.05,
        "the paper's 140.2 mm: {grasp}"
    );
    for e in eqs.iter().filter(|e| x(e).abs() >= 1e-9) {
        let twin = eqs.iter().any(|t| {
            (x(t) + x(e)).abs() < 1e-9 * (1.0 + x(e).abs()) && (y(t) - y(e)).abs() < 1e-9 * y(e)
        });
        assert!(twin, "no mirror image of {e}");
    }
}

#[test]
fn section_iv_b_through_the_command_line() {
    // Rph = 80, 90, 140, 200 with Robj = 20, 40, 55: every limit grasp that the single finger
    // finds is an equilibrium of the gripper with x = 0, and it is stable in x.
    for rph in ["80", "90", "140", "200"] {
        for robj in ["20", "40", "55"] {
            let (a, b) = (format!("Rph={rph}"), format!("Robj={robj}"));
            let single = json(&["equilibria", "--json", "--set", &a, "--set", &b]);
            let lim: Vec<&Value> = single["equilibria"]
                .as_array()
                .unwrap()
                .iter()
                .filter(|e| e["state"] == "limit" && e["stable"] == true)
                .collect();
            assert_eq!(lim.len(), 1);
            let v = json(&["gripper", "equilibria", "--set", &a, "--set", &b, "--json"]);
            let e = v["equilibria"]
                .as_array()
                .unwrap()
                .iter()
                .find(|e| e["left"]["state"] == "limit" && e["right"]["state"] == "limit")
                .expect("limit grasp");
            assert!(e["x"].as_f64().unwrap().abs() < 1e-9);
            assert!((e["y"].as_f64().unwrap() - lim[0]["y"].as_f64().unwrap()).abs() < 1e-9);
            assert_eq!(e["stable"], true, "Rph={rph} Robj={robj}: {e}");
            assert_eq!(e["valid"], lim[0]["valid"]);
            assert!(
                e["eigenvalues"]
                    .as_array()
                    .unwrap()
                    .iter()
                    .all(|x| x.as_f64().unwrap() > 0.0)
            );
        }
    }
}

#[test]
fn per_finger_sets_make_an_asymmetric_gripper() {
    let v = json(&["gripper", "equilibria", "--json", "--right-set", "Rph=90"]);
    assert_eq!(v["design"]["left"]["Rph"], 140.0);
    assert_eq!(v["design"]["right"]["Rph"], 90.0);
    let eqs = v["equilibria"].as_array().unwrap();
    assert!(!eqs.is_empty());
    assert!(
        eqs.iter().all(|e| e["x"].as_f64().unwrap().abs() > 0.5),
        "{eqs:?}"
    );
    // --set applies to both, before the per-finger sets.
    let v = json(&[
        "gripper",
        "equilibria",
        "--json",
        "--set",
        "Rph=200",
        "--left-set",
        "Rph=90",
    ]);
    assert_eq!(v["design"]["left"]["Rph"], 90.0);
    assert_eq!(v["design"]["right"]["Rph"], 200.0);
    let t = run_ok(&["gripper", "equilibria", "--left-set", "Rph=90"]);
    assert!(
        t.contains("left finger:") && t.contains("right finger:"),
        "{t}"
    );
}

#[test]
fn sweep_json_counts_and_designs() {
    let v = json(&[
        "gripper",
        "sweep",
        "--over",
        "L0=10:80:8",
        "--over",
        "L1=40:120:9",
        "--over",
        "ratio=0.2:0.8:7",
        "--json",
    ]);
    assert_eq!(keys(&v), ["counts", "designs"]);
    let c = v["counts"].as_object().unwrap();
    assert_eq!(
        c.keys().collect::<Vec<_>>(),
        ["infeasible", "0", "1", "2", "3", "4"]
    );
    let n = |k: &str| c[k].as_u64().unwrap();
    assert_eq!(
        n("infeasible") + n("0") + n("1") + n("2") + n("3") + n("4"),
        504
    );
    // The paper's claim, from the computation.
    assert_eq!(n("0") + n("3") + n("4"), 0);
    assert!(n("1") + n("2") > 0);
    let designs = v["designs"].as_array().unwrap();
    assert_eq!(designs.len(), 504);
    for d in designs {
        assert_eq!(keys(d), ["L0", "L1", "class", "eigenvalues", "ratio"]);
        let class = d["class"].as_str().unwrap();
        let ev = d["eigenvalues"].as_array().unwrap();
        if class == "infeasible" {
            assert!(ev.is_empty());
        } else {
            assert_eq!(ev.len(), 4);
            let neg = ev.iter().filter(|x| x.as_f64().unwrap() < -1e-6).count();
            assert_eq!(class, neg.to_string(), "{d}");
        }
    }
    // Thread count does not change the answer.
    let one = json(&["gripper", "sweep", "--json", "--threads", "1"]);
    assert_eq!(one["counts"], v["counts"]);
}

#[test]
fn sweep_writes_csv_and_svg_map() {
    let dir = tempdir();
    let (csv, svg) = (dir.join("sweep.csv"), dir.join("map.svg"));
    let t = run_ok(&[
        "gripper",
        "sweep",
        "--csv",
        csv.to_str().unwrap(),
        "--map",
        svg.to_str().unwrap(),
        "--map-axes",
        "L0,ratio",
        "--map-at",
        "80",
    ]);
    assert!(t.contains("paper's claim holds"), "{t}");
    assert!(t.contains("504 designs"), "{t}");
    let csv = std::fs::read_to_string(&csv).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines.len(), 505);
    assert_eq!(
        lines[0],
        "L0,L1,L2,ratio,class,reason,theta1,p2,y,eig1,eig2,eig3,eig4"
    );
    assert!(lines[1..].iter().all(|l| l.split(',').count() == 13));
    let svg = std::fs::read_to_string(&svg).unwrap();
    assert!(svg.starts_with("<svg") || svg.contains("<svg"), "not SVG");
    for needle in [
        "L0 (half palm width) [mm]",
        "r2/r1 (pulley ratio)",
        "L1 = 80 mm",
        "negative eigenvalue",
        "infeasible",
    ] {
        assert!(svg.contains(needle), "map lacks {needle:?}");
    }
    assert!(svg.matches("<rect").count() > 56, "cells missing");
}

#[test]
fn a_sweep_with_no_feasible_design_is_reported() {
    let v = json(&["gripper", "sweep", "--over", "L0=150:160:3", "--json"]);
    let total = v["designs"].as_array().unwrap().len() as u64;
    assert_eq!(v["counts"]["infeasible"].as_u64().unwrap(), total);
    assert!(
        v["designs"]
            .as_array()
            .unwrap()
            .iter()
            .all(|d| d["class"] == "infeasible" && d["eigenvalues"] == serde_json::json!([]))
    );
    let t = run_ok(&["gripper", "sweep", "--over", "L0=150:160:3"]);
    assert!(t.contains("no feasible design"), "{t}");
    assert!(t.contains("unreachable"), "{t}");
}

#[test]
fn sweep_rejects_bad_ranges_with_exit_code_2() {
    rejects(
        &["gripper", "sweep", "--over", "L0=10:80:1"],
        &["--over", "L0=10:80:1", "at least 2"],
    );
    rejects(
        &["gripper", "sweep", "--over", "L0=80:10:5"],
        &["L0=80:10:5", "smaller"],
    );
    rejects(
        &["gripper", "sweep", "--over", "Lx=10:80:5"],
        &["Lx", "unknown"],
    );
    rejects(
        &["gripper", "sweep", "--over", "L0=a:80:5"],
        &["`a`", "not a finite number"],
    );
    rejects(
        &["gripper", "sweep", "--over", "L0=10:80:x"],
        &["`x`", "whole number"],
    );
    rejects(
        &["gripper", "sweep", "--over", "L1=40:200:3"],
        &["L1=40:200:3", "160"],
    );
    rejects(
        &[
            "gripper",
            "sweep",
            "--over",
            "L0=10:20:2",
            "--over",
            "L0=30:40:2",
        ],
        &["twice"],
    );
    rejects(
        &["gripper", "sweep", "--threads", "0"],
        &["--threads", "at least 1"],
    );
    rejects(
        &[
            "gripper",
            "sweep",
            "--map",
            "/tmp/x.svg",
            "--map-axes",
            "L0,L0",
        ],
        &["--map-axes", "different"],
    );
    rejects(
        &[
            "gripper",
            "sweep",
            "--map",
            "/tmp/x.svg",
            "--map-axes",
            "L0",
        ],
        &["--map-axes", "X,Y"],
    );
    rejects(
        &[
            "gripper",
            "sweep",
            "--map",
            "/tmp/x.svg",
            "--map-axes",
            "L0,foo",
        ],
        &["foo"],
    );
    rejects(
        &["gripper", "sweep", "--csv", "/nonexistent/dir/s.csv"],
        &["/nonexistent/dir/s.csv"],
    );
}

#[test]
fn pullout_json_csv_and_table() {
    let v = json(&[
        "gripper",
        "pullout",
        "--json",
        "--from",
        "60",
        "--to",
        "170",
        "--samples",
        "56",
    ]);
    assert_eq!(keys(&v), ["design", "lost", "samples"]);
    let samples = v["samples"].as_array().unwrap();
    // Held from the first sample until the contact passes the fingertips (Eq. 12, below).
    assert!(samples.len() < 56, "{}", samples.len());
    assert_eq!(samples[0]["y"], 60.0);
    for s in samples {
        assert_eq!(
            keys(s),
            [
                "force_y",
                "left",
                "right",
                "stiffness_x",
                "stiffness_y",
                "x",
                "y"
            ]
        );
        assert_eq!(keys(&s["left"]), ["state", "theta1", "theta2"]);
        assert!(s["stiffness_x"].as_f64().unwrap() >= 0.0);
    }
    // The pull force changes sign once with a positive slope near Fig. 5's grasp at 140.2 mm,
    // where both fingers rest against their limits and the object is back on the axis.
    let near: Vec<&Value> = samples
        .iter()
        .filter(|s| (s["y"].as_f64().unwrap() - 140.0).abs() < 1.01)
        .collect();
    assert_eq!(near.len(), 1);
    assert!(near[0]["x"].as_f64().unwrap().abs() < 1e-6);
    assert_eq!(near[0]["left"]["state"], "limit");
    assert!(near[0]["force_y"].as_f64().unwrap().abs() < 0.02);
    assert!(near[0]["stiffness_y"].as_f64().unwrap() > 0.0);
    // Released where the contact passes the fingertips (Eq. 12): against the limit, the
    // oracle puts the contact at the tip, Rph sin Ψ = L2, at Y_tip between the last sample
    // held and the first one lost.
    assert_eq!(v["lost"]["reason"], "released", "{}", v["lost"]);
    let p = Params::of(&stablegrasp::Design::default());
    let ml = p.ml.unwrap();
    let tip = (p.l2 / p.rph.unwrap()).asin();
    let psi_at = |yy: f64| -> f64 {
        let t1 = p
            .limit_theta1s(ml, yy)
            .into_iter()
            .flatten()
            .min_by(|a, b| (a - 1.25).abs().total_cmp(&(b - 1.25).abs()))
            .unwrap();
        p.contact(t1, t1 + ml, yy).psi.unwrap()
    };
    let (mut lo, mut hi) = (140.0, 200.0);
    assert!(psi_at(lo) < tip && psi_at(hi) > tip);
    for _ in 0..60 {
        let m = 0.5 * (lo + hi);
        if psi_at(m) < tip { lo = m } else { hi = m }
    }
    let last = samples.last().unwrap()["y"].as_f64().unwrap();
    let lost = v["lost"]["y"].as_f64().unwrap();
    assert!(
        last < lo && lo <= lost,
        "held to {last}, lost at {lost}, tip at {lo}"
    );
    let csv = run_ok(&[
        "gripper",
        "pullout",
        "--csv",
        "--from",
        "60",
        "--to",
        "170",
        "--samples",
        "56",
    ]);
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(
        lines[0],
        "y,x,force_y,stiffness_x,stiffness_y,left_state,left_theta1,left_theta2,right_state,right_theta1,right_theta2"
    );
    assert_eq!(lines.len(), samples.len() + 1);
    let t = run_ok(&[
        "gripper",
        "pullout",
        "--from",
        "100",
        "--to",
        "120",
        "--samples",
        "5",
    ]);
    assert!(t.contains("Fy [N]"), "{t}");
}

#[test]
fn pullout_reports_where_the_object_is_lost_sideways() {
    // Rph = 200, Robj = 55: the relaxed stiffness in x of the free fingers falls to zero as the
    // object is pulled out, and the object slides off to one side.
    let v = json(&[
        "gripper", "pullout", "--json", "--set", "Rph=200", "--set", "Robj=55",
    ]);
    let lost = &v["lost"];
    assert!(lost.is_object(), "{v}");
    assert_eq!(keys(lost), ["reason", "side", "x", "y"]);
    assert_eq!(lost["reason"], "sideways");
    // A symmetric gripper on its axis: either side.
    assert_eq!(lost["side"], "either");
    let samples = v["samples"].as_array().unwrap();
    let last = samples.last().unwrap();
    assert!(lost["y"].as_f64().unwrap() > last["y"].as_f64().unwrap());
    let kx: Vec<f64> = samples
        .iter()
        .map(|s| s["stiffness_x"].as_f64().unwrap())
        .collect();
    assert!(
        kx[kx.len() - 1] < 0.01 * kx.iter().cloned().fold(0.0, f64::max),
        "{kx:?}"
    );
    // An asymmetric gripper escapes to a definite side.
    let v = json(&[
        "gripper",
        "pullout",
        "--json",
        "--set",
        "Rph=200",
        "--set",
        "Robj=55",
        "--left-set",
        "Rph=190",
    ]);
    let side = v["lost"]["side"].as_str().unwrap();
    assert!(side == "left" || side == "right", "{}", v["lost"]);
}

#[test]
fn pullout_rejects_bad_options_with_exit_code_2() {
    rejects(
        &["gripper", "pullout", "--from", "120", "--to", "100"],
        &["--to", "100", "--from 120"],
    );
    rejects(
        &["gripper", "pullout", "--samples", "1"],
        &["--samples", "1"],
    );
    rejects(&["gripper", "pullout", "--from", "NaN"], &["--from", "NaN"]);
    rejects(&["gripper", "pullout", "--from", "abc"], &["abc"]);
    rejects(&["gripper", "pullout", "--json", "--csv"], &["--csv"]);
}

#[test]
fn gripper_design_errors_are_named_with_exit_code_2() {
    rejects(
        &["gripper", "equilibria", "--left-set", "Robj=30"],
        &["Robj", "30", "--left-set Robj=30", "same object"],
    );
    rejects(
        &["gripper", "equilibria", "--right-set", "Rph"],
        &["--right-set", "KEY=VALUE"],
    );
    rejects(
        &["gripper", "equilibria", "--right-set", "Rph=-1"],
        &["Rph", "-1", "--right-set Rph=-1"],
    );
    rejects(
        &["gripper", "equilibria", "--left-set", "Lq=3"],
        &["unknown", "Lq", "--left-set Lq=3"],
    );
    rejects(
        &["gripper", "equilibria", "--set", "L1=0"],
        &["L1", "--set L1=0"],
    );
    rejects(
        &["gripper", "pullout", "--set", "Robj=150"],
        &["Robj", "150"],
    );
    rejects(&["gripper", "bogus"], &["bogus"]);
}
