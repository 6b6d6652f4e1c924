//! End-to-end tests of the binary: its JSON parsed back, its errors and exit codes.

mod common;
use common::{json, rejects, stablegrasp};

use std::io::Write;

use serde_json::Value;

#[test]
fn default_design_json_has_the_documented_shape() {
    let v = json(&["equilibria", "--json"]);
    let obj = v.as_object().unwrap();
    assert_eq!(
        obj.keys().collect::<Vec<_>>(),
        ["design", "equilibria", "verdict"]
    );
    // Fig. 5: the stable grasp against the limit at 140.2 mm (the paper's value).
    let verdict = &obj["verdict"];
    assert_eq!(verdict["stable_grasp"], true);
    assert!((verdict["y"].as_f64().unwrap() - 140.2).abs() < 0.3);
    assert!(verdict["reason"].is_null());
    let design = obj["design"].as_object().unwrap();
    for key in [
        "L0",
        "L1",
        "L2",
        "r1",
        "r2",
        "d",
        "Rph",
        "theta2_ml",
        "K",
        "theta2_0",
        "Fa",
        "Robj",
    ] {
        assert!(design.contains_key(key), "design lacks {key}");
    }
    assert_eq!(design.len(), 12);
    assert!((design["theta2_ml"].as_f64().unwrap() - std::f64::consts::FRAC_PI_4).abs() < 1e-15);
    let all = obj["equilibria"].as_array().unwrap();
    let eqs = closed_form(all);
    assert_eq!(eqs.len(), 2);
    let keys = [
        "angles",
        "barrier",
        "basin",
        "contact",
        "contact_force",
        "contacts",
        "eigenvalues",
        "grasp",
        "holding_force",
        "psi",
        "stable",
        "state",
        "stiffness",
        "theta1",
        "theta2",
        "valid",
        "violations",
        "y",
    ];
    for e in all {
        let mut k: Vec<&str> = e.as_object().unwrap().keys().map(String::as_str).collect();
        k.sort();
        assert_eq!(k, keys);
        assert_eq!(
            e["valid"].as_bool().unwrap(),
            e["violations"].as_array().unwrap().is_empty()
        );
    }
    // Fig. 5: the free saddle at 112.6, the stable grasp against the limit at 140.2.
    assert_eq!(eqs[0]["state"], "free");
    assert_eq!(eqs[0]["stable"], false);
    assert!((eqs[0]["y"].as_f64().unwrap() - 112.6).abs() < 0.3);
    assert_eq!(eqs[1]["state"], "limit");
    assert_eq!(eqs[1]["stable"], true);
    assert!((eqs[1]["y"].as_f64().unwrap() - 140.2).abs() < 0.3);
    assert_eq!(eqs[1]["eigenvalues"].as_array().unwrap().len(), 1);
    // Issue 12's quality fields: null except at the stable grasp.
    assert!(eqs[0]["basin"].is_null() && eqs[0]["stiffness"].is_null());
    let basin = eqs[1]["basin"].as_array().unwrap();
    assert!(basin[0].as_f64().unwrap() < 140.2 && basin[1].as_f64().unwrap() > 140.2);
    assert!(eqs[1]["holding_force"]["out"].as_f64().unwrap() > 0.0);
    assert!(eqs[1]["holding_force"]["in"].as_f64().unwrap() > 0.0);
    assert!(eqs[1]["barrier"]["out"].as_f64().unwrap() > 0.0);
    let k = eqs[1]["stiffness"].as_f64().unwrap();
    assert!((k - eqs[1]["eigenvalues"][0].as_f64().unwrap()).abs() < 1e-6 * k);
}

#[test]
fn json_agrees_with_the_library() {
    let v = json(&[
        "equilibria",
        "--json",
        "--set",
        "K=70",
        "--set",
        "theta2_0=0.4",
        "--set",
        "theta2_ml=none",
    ]);
    let f = stablegrasp::Design::from_sources(None, &["K=70", "theta2_0=0.4", "theta2_ml=none"])
        .unwrap();
    let lib = stablegrasp::find_equilibria(&f);
    let eqs = closed_form(v["equilibria"].as_array().unwrap());
    assert_eq!(eqs.len(), lib.len());
    for (j, e) in eqs.iter().zip(&lib) {
        assert_eq!(j["y"].as_f64().unwrap(), e.y);
        assert_eq!(j["theta1"].as_f64().unwrap(), e.theta1);
        assert_eq!(j["stable"].as_bool().unwrap(), e.stable());
    }
    assert_eq!(v["design"]["theta2_ml"], Value::Null);
}

#[test]
fn straight_phalanx_prints_inf_and_null_psi() {
    let v = json(&["equilibria", "--json", "--set", "Rph=inf"]);
    assert_eq!(v["design"]["Rph"], "inf");
    let eqs = closed_form(v["equilibria"].as_array().unwrap());
    assert_eq!(eqs.len(), 1);
    assert_eq!(eqs[0]["psi"], Value::Null);
}

#[test]
fn violations_use_the_documented_names() {
    // Table III, Rph = 140, Robj = 55: the limit equilibrium lies beyond the tip.
    let v = json(&[
        "equilibria",
        "--json",
        "--set",
        "Robj=55",
        "--set",
        "theta2_ml=0.78",
    ]);
    let lim: Vec<&Value> = v["equilibria"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|e| e["state"] == "limit")
        .collect();
    assert_eq!(lim[0]["violations"], serde_json::json!(["beyond_tip"]));
    // r2/r1 = 0.47, Rph = 80: Eq. 13 fails, and the free equilibrium exceeds the limit.
    let v = json(&[
        "equilibria",
        "--json",
        "--set",
        "r1=10",
        "--set",
        "Rph=80",
        "--set",
        "theta2_ml=0.78",
    ]);
    let eqs = v["equilibria"].as_array().unwrap();
    let names: Vec<&Value> = eqs
        .iter()
        .flat_map(|e| e["violations"].as_array().unwrap())
        .collect();
    assert!(names.contains(&&Value::from("leaves_limit")), "{eqs:?}");
    assert!(names.contains(&&Value::from("exceeds_limit")), "{eqs:?}");
}

#[test]
fn no_contact_is_not_an_error() {
    // A palm so wide that the phalanx cannot reach the object on the line of symmetry.
    let v = json(&["equilibria", "--json", "--set", "L0=300"]);
    assert_eq!(closed_form(v["equilibria"].as_array().unwrap()).len(), 0);
    let out = stablegrasp()
        .args(["equilibria", "--set", "L0=300"])
        .output()
        .unwrap();
    assert!(out.status.success());
    assert!(String::from_utf8_lossy(&out.stdout).contains("no equilibrium"));
}

#[test]
fn table_output_names_the_grasp() {
    let out = stablegrasp().arg("equilibria").output().unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("stable precision grasp at Y = 140.2 mm"),
        "{text}"
    );
}

#[test]
fn design_file_with_descriptive_names_and_symbols() {
    let mut file = tempfile();
    writeln!(file.1, "# Table III cell Rph = 90, Robj = 40\ndistal_curvature_radius = 90\nRobj = 40\nmechanical_limit = 0.78").unwrap();
    let path = file.0.to_str().unwrap().to_string();
    let v = json(&["equilibria", "--json", "--design", &path]);
    assert_eq!(v["design"]["Rph"], 90.0);
    let grasp: Vec<&Value> = closed_form(v["equilibria"].as_array().unwrap())
        .into_iter()
        .filter(|e| e["stable"] == true && e["valid"] == true)
        .collect();
    assert!((grasp[0]["y"].as_f64().unwrap() - 138.4).abs() < 0.5);
    // --set applies after the file.
    let v = json(&[
        "equilibria",
        "--json",
        "--design",
        &path,
        "--set",
        "Robj=20",
    ]);
    assert_eq!(v["design"]["Robj"], 20.0);
    assert_eq!(v["design"]["Rph"], 90.0);
    // Strings for inf and none.
    let mut file = tempfile();
    writeln!(file.1, "Rph = \"inf\"\ntheta2_ml = \"none\"").unwrap();
    let v = json(&["equilibria", "--json", "--design", file.0.to_str().unwrap()]);
    assert_eq!(v["design"]["Rph"], "inf");
    assert_eq!(v["design"]["theta2_ml"], Value::Null);
}

fn tempfile() -> (std::path::PathBuf, std::fs::File) {
    use std::sync::atomic::{AtomicUsize, Ordering};
    static N: AtomicUsize = AtomicUsize::new(0);
    let dir = std::env::temp_dir().join(format!("stablegrasp-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(format!("design{}.toml", N.fetch_add(1, Ordering::SeqCst)));
    let file = std::fs::File::create(&path).unwrap();
    (path, file)
}

#[test]
fn bad_values_are_named_with_exit_code_2() {
    rejects(
        &["equilibria", "--set", "L1=0"],
        &["L1", "0", "positive", "--set L1=0"],
    );
    rejects(&["equilibria", "--set", "L2=-5"], &["L2", "-5", "positive"]);
    rejects(&["equilibria", "--set", "r2=0"], &["r2", "positive"]);
    rejects(
        &["equilibria", "--set", "Robj=150"],
        &["Robj", "150", "Rph = 140"],
    );
    rejects(&["equilibria", "--set", "Robj=140"], &["Robj", "140"]);
    rejects(&["equilibria", "--set", "Fa=0"], &["Fa", "positive"]);
    rejects(&["equilibria", "--set", "K=-1"], &["K", "-1", "negative"]);
    rejects(&["equilibria", "--set", "d=-1"], &["d", "-1"]);
    rejects(&["equilibria", "--set", "L0=nan"], &["L0", "NaN"]);
    rejects(&["equilibria", "--set", "r1=inf"], &["r1", "inf", "finite"]);
    rejects(
        &["equilibria", "--set", "theta2_0=inf"],
        &["theta2_0", "finite"],
    );
    rejects(&["equilibria", "--set", "theta2_ml=4"], &["theta2_ml", "4"]);
    rejects(&["equilibria", "--set", "Rph=none"], &["Rph", "none"]);
    rejects(&["equilibria", "--set", "Rph=abc"], &["Rph", "abc"]);
    rejects(&["equilibria", "--set", "Rph=-inf"], &["Rph", "-inf"]);
    rejects(&["equilibria", "--set", "R_ph=100"], &["unknown", "R_ph"]);
    rejects(&["equilibria", "--set", "L1"], &["L1", "KEY=VALUE"]);
    rejects(&["equilibria", "--bogus"], &["--bogus"]);
}

#[test]
fn bad_files_are_named_with_line_and_exit_code_2() {
    rejects(
        &["equilibria", "--design", "/nonexistent/design.toml"],
        &["/nonexistent/design.toml"],
    );
    let mut f = tempfile();
    writeln!(f.1, "L0 = 40\nL1 = = 80").unwrap();
    let p = f.0.to_str().unwrap().to_string();
    rejects(&["equilibria", "--design", &p], &[&format!("{p}:2")]);
    let mut f = tempfile();
    writeln!(f.1, "L0 = 40\n\nfinger_width = 3").unwrap();
    let p = f.0.to_str().unwrap().to_string();
    rejects(
        &["equilibria", "--design", &p],
        &[&format!("{p}:3"), "finger_width"],
    );
    let mut f = tempfile();
    writeln!(f.1, "L0 = 40\nL1 = \"long\"").unwrap();
    let p = f.0.to_str().unwrap().to_string();
    rejects(
        &["equilibria", "--design", &p],
        &[&format!("{p}:2"), "L1", "long"],
    );
    let mut f = tempfile();
    writeln!(f.1, "object_radius = 0").unwrap();
    let p = f.0.to_str().unwrap().to_string();
    rejects(
        &["equilibria", "--design", &p],
        &[&format!("{p}:1"), "Robj", "positive"],
    );
    let mut f = tempfile();
    writeln!(f.1, "L0 = [1, 2]").unwrap();
    let p = f.0.to_str().unwrap().to_string();
    rejects(&["equilibria", "--design", &p], &[&format!("{p}:1"), "L0"]);
}

/// The equilibria of the paper's closed form (the distal profile the only contact: `free` or
/// `limit`), without those the general model adds (`corner`, `power`).
fn closed_form(all: &[Value]) -> Vec<&Value> {
    all.iter()
        .filter(|e| e["state"] == "free" || e["state"] == "limit")
        .collect()
}

/// Issue 9, item 5: the paper's finger also gets its end-corner and power equilibria, in both
/// vocabularies. For Rph 140, Robj 20, θ2ML π/4 an independent physics engine puts an unstable
/// end-corner equilibrium at about 168.7 mm (issue 9); here it is also checked against the
/// corner's own geometry: the object's balance along y makes the normal horizontal, so the corner
/// lies at x = -Robj and Y is its height, with θ2 at its limit.
#[test]
fn paper_form_lists_the_end_corner_and_power_equilibria() {
    let v = json(&["equilibria", "--json"]);
    let all = v["equilibria"].as_array().unwrap();
    // Sorted by Y, and every equilibrium carries the general keys consistently.
    let ys: Vec<f64> = all.iter().map(|e| e["y"].as_f64().unwrap()).collect();
    assert!(ys.windows(2).all(|w| w[0] <= w[1]), "{ys:?}");
    for e in all {
        let angles = e["angles"].as_array().unwrap();
        assert_eq!(angles[0], e["theta1"]);
        assert_eq!(angles[1], e["theta2"]);
        let contacts = e["contacts"].as_array().unwrap();
        let distal_only = contacts.len() == 1 && contacts[0]["phalanx"] == 2;
        assert_eq!(e["grasp"] == "precision", distal_only, "{e}");
        match e["state"].as_str().unwrap() {
            "free" | "limit" => assert_eq!(contacts[0]["at"], "profile"),
            "corner" => assert!(distal_only && contacts[0]["at"] == "corner", "{e}"),
            "power" => assert!(!distal_only, "{e}"),
            other => panic!("unknown state {other}"),
        }
    }
    let corner: Vec<&Value> = all
        .iter()
        .filter(|e| {
            e["state"] == "corner"
                && e["valid"] == true
                && (e["theta2"].as_f64().unwrap() - std::f64::consts::FRAC_PI_4).abs() < 1e-12
        })
        .collect();
    assert_eq!(corner.len(), 1, "{all:?}");
    let e = corner[0];
    let y = e["y"].as_f64().unwrap();
    assert!((y - 168.7).abs() < 0.1, "{y}");
    assert_eq!(e["stable"], false);
    // Independent geometry: the corner of the distal phalanx (L2 = 85 along it, at the depth
    // d + R (1 - cos Ψend) below its line, sin Ψend = L2 / R) at x = -Robj, by bisection on θ1.
    let (l0, l1, l2, d, r, robj) = (40.0f64, 80.0f64, 85.0f64, 8.5f64, 140.0f64, 20.0f64);
    let theta2 = std::f64::consts::FRAC_PI_4;
    let depth = d + r * (1.0 - (1.0 - (l2 / r).powi(2)).sqrt());
    let corner_at = |t1: f64| {
        let phi = t1 + theta2;
        let (ux, uy) = (phi.cos(), phi.sin());
        let (nx, ny) = (uy, -ux);
        (
            -l0 + l1 * t1.cos() + l2 * ux + depth * nx,
            l1 * t1.sin() + l2 * uy + depth * ny,
        )
    };
    let t1 = e["theta1"].as_f64().unwrap();
    let (mut lo, mut hi) = (t1 - 0.05, t1 + 0.05);
    let f = |t: f64| corner_at(t).0 + robj;
    assert!(f(lo) * f(hi) < 0.0);
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if f(lo) * f(mid) <= 0.0 {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    assert!((lo - t1).abs() < 1e-9, "θ1 {lo} vs {t1}");
    assert!(
        (corner_at(lo).1 - y).abs() < 1e-9,
        "Y {} vs {y}",
        corner_at(lo).1
    );
    // The contact sits at the corner, L2 along the phalanx, and pushes.
    let c = &e["contacts"][0];
    assert_eq!(c["position"].as_f64().unwrap(), l2);
    assert!(c["force"].as_f64().unwrap() > 0.0);
}
