//! Sensitivities of a general finger's grasps (src/general/sensitivity.rs; issue 12, item 5 for
//! the fingers of issue 9), each checked against an independent source:
//! - dY/dp against a central finite difference of the re-solved equilibrium
//!   (`find_general_equilibria` on the design at p ± h, the grasp with the same active set
//!   nearest the nominal one) on the three-phalanx, four-bar and torque-table examples and on
//!   random three-phalanx designs;
//! - d(holding force)/dp against a central difference of the holding force re-walked on the
//!   design at p ± h, where the peak is smooth;
//! - on the paper's finger through `GeneralDesign::from_paper`, dY/dp against the paper form's
//!   `analyses::sensitivity` (its own energy, the contact eliminated in closed form).

mod common;
use common::{example, examples};

use stablegrasp::analyses::sensitivity as paper;
use stablegrasp::general::equilibria::GeneralEquilibrium;
use stablegrasp::general::quality::{self as gq, is_stable_grasp};
use stablegrasp::general::sensitivity::{DesignPath, Kkt, PeakSensitivity, sensitivity};
use stablegrasp::general::{GeneralDesign, find_general_equilibria};
use stablegrasp::{Design, Param, find_equilibria};

/// The stable valid grasp of `g` with the active set of `e` nearest it in Y.
fn matched(g: &GeneralDesign, e: &GeneralEquilibrium) -> Option<GeneralEquilibrium> {
    let set = Kkt::of(e);
    find_general_equilibria(g)
        .into_iter()
        .filter(|x| is_stable_grasp(x) && Kkt::of(x) == set)
        .min_by(|a, b| (a.y - e.y).abs().total_cmp(&(b.y - e.y).abs()))
}

/// A central difference of `q` over the design at p ± h (the path's value set directly).
fn central(
    f: &GeneralDesign,
    p: DesignPath,
    h: f64,
    q: &dyn Fn(&GeneralDesign) -> Option<f64>,
) -> Option<f64> {
    let x = p.value(f)?;
    let a = q(&p.with(f, x + h)?)?;
    let b = q(&p.with(f, x - h)?)?;
    Some((a - b) / (2.0 * h))
}

fn step(f: &GeneralDesign, p: DesignPath) -> f64 {
    1e-4 * p.value(f).unwrap().abs().max(1.0)
}

/// Every dY/dp of every stable grasp of `f` against the re-solved equilibrium.
fn check_positions(name: &str, f: &GeneralDesign) -> usize {
    let mut checked = 0;
    for e in find_general_equilibria(f)
        .iter()
        .filter(|e| is_stable_grasp(e))
    {
        let s = sensitivity(f, e, false);
        assert!(!s.y.is_empty(), "{name}: no path");
        for (path, d) in &s.y {
            let p = DesignPath::parse(f, "test", path, path).unwrap();
            let fd = central(f, p, step(f, p), &|g| matched(g, e).map(|x| x.y))
                .unwrap_or_else(|| panic!("{name} {path}: the grasp is lost at p ± h"));
            assert!(
                (d - fd).abs() <= 1e-5 * d.abs().max(fd.abs()) + 1e-6,
                "{name}, grasp at {:.4}, {path}: dY/dp {d} vs finite difference {fd}",
                e.y
            );
            checked += 1;
        }
    }
    checked
}

#[test]
fn position_derivatives_equal_finite_differences_of_the_resolved_equilibrium() {
    let mut total = 0;
    for (name, f) in examples() {
        let n = check_positions(&name, &f);
        assert!(n > 0, "{name}: no stable grasp checked");
        total += n;
    }
    assert!(total > 30, "{total}");
}

/// A small deterministic generator (xorshift).
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
    fn between(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.next()
    }
}

#[test]
fn position_derivatives_on_random_three_phalanx_designs() {
    let mut rng = Rng(0x5eed_1234_abcd_0042);
    let mut designs = 0;
    for _ in 0..40 {
        let sets = [
            format!("phalanx.1.length={}", rng.between(50.0, 70.0)),
            format!("phalanx.2.length={}", rng.between(35.0, 55.0)),
            format!("phalanx.3.length={}", rng.between(35.0, 55.0)),
            format!("phalanx.3.radius={}", rng.between(80.0, 200.0)),
            format!("phalanx.3.max={}", rng.between(0.1, 0.5)),
            format!("phalanx.2.stiffness={}", rng.between(0.0, 60.0)),
            format!("Robj={}", rng.between(15.0, 28.0)),
        ];
        let f = example("three-phalanx.toml", &sets);
        if find_general_equilibria(&f).iter().any(is_stable_grasp) {
            check_positions(&format!("{sets:?}"), &f);
            designs += 1;
        }
        if designs == 3 {
            break;
        }
    }
    assert!(
        designs >= 3,
        "only {designs} random designs with a stable grasp"
    );
}

/// The paper form's parameter for each general path of `GeneralDesign::from_paper`.
fn paper_param(path: &str) -> Option<Param> {
    Some(match path {
        "L0" => Param::L0,
        "Robj" => Param::Robj,
        "tendon.force" => Param::Fa,
        "phalanx.1.length" => Param::L1,
        "phalanx.1.pulley" => Param::R1,
        "phalanx.2.length" => Param::L2,
        "phalanx.2.pulley" => Param::R2,
        "phalanx.2.thickness" => Param::D,
        "phalanx.2.radius" => Param::Rph,
        "phalanx.2.max" => Param::Theta2Ml,
        "phalanx.2.stiffness" => Param::K,
        "phalanx.2.rest" => Param::Theta20,
        _ => return None,
    })
}

#[test]
fn the_paper_finger_agrees_with_the_paper_forms_sensitivities() {
    let cases: [&[&str]; 4] = [
        &[],
        &["Rph=90"],
        &["theta2_ml=none", "K=70", "theta2_0=0.4"],
        &["Robj=30", "L2=70"],
    ];
    let mut compared = 0;
    for sets in cases {
        let d = Design::from_sources(None, sets).unwrap();
        let g = GeneralDesign::from_paper(&d);
        let geqs = find_general_equilibria(&g);
        for e in find_equilibria(&d).iter().filter(|e| e.is_stable_grasp()) {
            let ge = geqs
                .iter()
                .filter(|x| is_stable_grasp(x))
                .min_by(|a, b| (a.y - e.y).abs().total_cmp(&(b.y - e.y).abs()))
                .unwrap();
            assert!((ge.y - e.y).abs() < 1e-6, "{sets:?}: {} vs {}", ge.y, e.y);
            let ps = paper::sensitivity(&d, e, false);
            let gs = sensitivity(&g, ge, false);
            for (path, dg) in &gs.y {
                let Some(param) = paper_param(path) else {
                    continue;
                };
                let Some(dp) = ps.dy(param) else {
                    continue;
                };
                assert!(
                    (dg - dp).abs() <= 1e-6 * dp.abs() + 1e-8,
                    "{sets:?} {path} ({param}): general {dg} vs paper {dp}"
                );
                compared += 1;
            }
            // The proximal phalanx's thickness and spring, which the paper's finger lacks,
            // have derivatives too; the paper's names are all present.
            for param in paper::PARAMS {
                if param == Param::Ratio || ps.dy(param).is_none() {
                    continue;
                }
                assert!(
                    gs.y.iter().any(|(p, _)| paper_param(p) == Some(param)),
                    "{param} missing"
                );
            }
        }
    }
    assert!(compared >= 30, "{compared}");
}

#[test]
fn holding_force_derivatives_equal_finite_differences_of_the_rewalked_force() {
    let (mut exact, mut retried) = (0, 0);
    let mut cases: Vec<(String, GeneralDesign)> = examples();
    cases.push((
        "paper Fig. 6 (free, spring)".into(),
        GeneralDesign::from_paper(
            &Design::from_sources(None, &["theta2_ml=none", "K=70", "theta2_0=0.4"]).unwrap(),
        ),
    ));
    for (name, f) in cases {
        for e in find_general_equilibria(&f)
            .iter()
            .filter(|e| is_stable_grasp(e))
        {
            let s = sensitivity(&f, e, true);
            let h = s.holding_force.as_ref().unwrap();
            for (dir, ps) in [("out", &h.out), ("in", &h.inward)] {
                let PeakSensitivity::Exact(values) = ps else {
                    continue;
                };
                for (path, d) in values {
                    let p = DesignPath::parse(&f, "test", path, path).unwrap();
                    let force = |g: &GeneralDesign| {
                        let x = matched(g, e)?;
                        let hf = gq::holding_force(g, &x);
                        Some(if dir == "out" {
                            hf.out.force
                        } else {
                            hf.inward.force
                        })
                    };
                    let hstep = 1e-3 * p.value(&f).unwrap().abs().max(1.0);
                    let close = |fd: f64| (d - fd).abs() <= 2e-3 * d.abs().max(fd.abs()) + 2e-4;
                    let mut fd = central(&f, p, hstep, &force).unwrap();
                    if !close(fd) {
                        // Where the force peaks at a snap the branch's end is found by the
                        // walk's bisection to 1e-4 mm, an error |F_Y| 1e-4 in the force that a
                        // short step magnifies (torque-table pushed in, phalanx.1.stiffness:
                        // 0.0197 over 1e-4, 0.0111 over 1e-3, 0.0115 over 1e-2 and 5e-2), and
                        // the walk may change its course within the stencil (three-phalanx with
                        // phalanx.3.max = 0.3 pushed in jumps between max 0.299 and 0.2999): the
                        // quotient over ten times or a tenth of the step is the reference then,
                        // counted.
                        retried += 1;
                        let long = central(&f, p, 10.0 * hstep, &force);
                        fd = match long {
                            Some(x) if close(x) => x,
                            _ => central(&f, p, 0.1 * hstep, &force).unwrap(),
                        };
                    }
                    assert!(
                        close(fd),
                        "{name}, grasp at {:.4}, {dir}, {path}: dF/dp {d} vs finite difference {fd}",
                        e.y
                    );
                    exact += 1;
                }
            }
        }
    }
    assert!(exact > 10, "{exact}");
    assert!(
        retried * 20 <= exact,
        "{retried} of {exact} needed the shorter step"
    );
}

/// The holding force's derivatives at a kink of the force (the active set switching at the
/// peak), one case: the general form's (KKT rows of the larger set and the switch condition)
/// against the paper form's (its own energy, the contact eliminated in closed form, the switch
/// solved on Ψ = Ψtip or θ2c = θ2ML) on the paper's finger; returns how many were compared.
fn compare_kinks(sets: &[&str]) -> usize {
    let d = Design::from_sources(None, sets).unwrap();
    let g = GeneralDesign::from_paper(&d);
    let geqs = find_general_equilibria(&g);
    let mut compared = 0;
    for e in find_equilibria(&d).iter().filter(|e| e.is_stable_grasp()) {
        let ge = geqs
            .iter()
            .filter(|x| is_stable_grasp(x))
            .min_by(|a, b| (a.y - e.y).abs().total_cmp(&(b.y - e.y).abs()))
            .unwrap();
        let ps = paper::sensitivity(&d, e, true).holding_force.unwrap();
        let gs = sensitivity(&g, ge, true).holding_force.unwrap();
        for (dir, p, q) in [("out", &ps.out, &gs.out), ("in", &ps.inward, &gs.inward)] {
            let PeakSensitivity::Exact(values) = q else {
                continue;
            };
            for (path, dg) in values {
                let (Some(param), true) = (paper_param(path), p.reason().is_none()) else {
                    continue;
                };
                let dp = p.get(param).unwrap();
                assert!(
                    (dg - dp).abs() <= 1e-6 * dp.abs() + 1e-8,
                    "{sets:?} {dir} {path} ({param}): general {dg} vs paper {dp}"
                );
                compared += 1;
            }
        }
    }
    compared
}

#[test]
fn the_kinks_holding_force_derivatives_agree_with_the_paper_form() {
    // Pulled out, each of these peaks where the contact, against the limit, passes from the
    // distal profile to its end corner (Fig. 5's finger and Table III's kink cells).
    let mut n = 0;
    for sets in [
        &["theta2_ml=0.7853981633974483"][..],
        &["Rph=80", "Robj=55", "theta2_ml=0.78"],
        &["Rph=90", "Robj=40", "theta2_ml=0.78"],
        &["Rph=100", "Robj=20", "theta2_ml=0.78"],
        &["Rph=100", "Robj=55", "theta2_ml=0.78"],
        &["Rph=140", "Robj=20", "theta2_ml=0.78"],
    ] {
        let d = Design::from_sources(None, sets).unwrap();
        let g = GeneralDesign::from_paper(&d);
        let ge = find_general_equilibria(&g)
            .into_iter()
            .find(is_stable_grasp)
            .unwrap();
        let out = sensitivity(&g, &ge, true).holding_force.unwrap().out;
        assert!(out.reason().is_none(), "{sets:?}: {:?}", out.reason());
        let m = compare_kinks(sets);
        assert!(m >= 11, "{sets:?}: {m}");
        n += m;
    }
    assert!(n >= 66, "{n}");
}

// ---- end to end ---------------------------------------------------------------------------------

use common::{json, rejects};

const THREE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/examples/three-phalanx.toml");
const FOURBAR: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/examples/fourbar.toml");

/// The Y of the first stable valid precision grasp in `equilibria --json`.
fn precision_y(v: &serde_json::Value) -> f64 {
    v["equilibria"]
        .as_array()
        .unwrap()
        .iter()
        .find(|e| e["stable"] == true && e["valid"] == true && e["grasp"] == "precision")
        .and_then(|e| e["y"].as_f64())
        .unwrap()
}

#[test]
fn equilibria_sensitivity_json_agrees_with_finite_differences_of_the_cli() {
    let v = json(&[
        "equilibria",
        "--design",
        THREE,
        "--set",
        "phalanx.3.max=0.3",
        "--sensitivity",
        "--json",
    ]);
    let eqs = v["equilibria"].as_array().unwrap();
    let mut grasps = 0;
    for e in eqs {
        let stable_grasp = e["stable"] == true && e["valid"] == true;
        if !stable_grasp {
            assert!(e["sensitivity"].is_null(), "{e}");
            continue;
        }
        grasps += 1;
        let s = &e["sensitivity"];
        for key in ["Y", "holding_force", "skipped"] {
            assert!(s.get(key).is_some(), "{key} missing: {s}");
        }
        assert!(s["skipped"]["phalanx.1.radius"].is_string());
        let hf = &s["holding_force"];
        for dir in ["out", "in"] {
            // A direction is either differentiated or says why not.
            assert!(
                hf[dir].is_object() || hf["not_differentiable"][dir].is_string(),
                "{dir}: {hf}"
            );
        }
    }
    assert_eq!(grasps, 1);
    let y0 = precision_y(&v);
    let s = &eqs.iter().find(|e| e["y"].as_f64() == Some(y0)).unwrap()["sensitivity"]["Y"];
    // dY/dp against a central difference of the command's own output at p ± h.
    for (path, x, h) in [
        ("phalanx.1.length", 60.0, 1e-3),
        ("phalanx.3.thickness", 8.0, 1e-3),
        ("phalanx.3.max", 0.3, 1e-5),
    ] {
        let at = |x: f64| {
            precision_y(&json(&[
                "equilibria",
                "--design",
                THREE,
                "--set",
                &format!(
                    "phalanx.3.max={}",
                    if path == "phalanx.3.max" { x } else { 0.3 }
                ),
                "--set",
                &format!("{path}={x}"),
                "--json",
            ]))
        };
        let fd = (at(x + h) - at(x - h)) / (2.0 * h);
        let d = s[path].as_f64().unwrap();
        assert!(
            (d - fd).abs() <= 1e-4 * d.abs() + 1e-6,
            "{path}: {d} vs the CLI's finite difference {fd}"
        );
    }
}

#[test]
fn a_box_across_a_design_limit_is_unsafe_and_one_inside_is_safe() {
    // The upper end of phalanx.3.max for a stable precision grasp (the contact passes the
    // tip), from `limits`, at the example's phalanx.1.length = 60 mm.
    let limits = json(&[
        "limits",
        "--design",
        THREE,
        "--param",
        "phalanx.3.max",
        "--over",
        "phalanx.1.length=59.99:60.01:2",
        "--range",
        "0.26:0.34:5",
        "--tolerance",
        "1e-4",
        "--json",
    ]);
    let upper: Vec<f64> = limits["rows"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r["intervals"][0]["upper"].as_f64().unwrap())
        .collect();
    let limit = upper.iter().copied().fold(f64::NAN, f64::max);
    assert!(limit > 0.3 && limit < 0.32, "{upper:?}");
    let run = |delta: f64| {
        json(&[
            "tolerance",
            "--design",
            THREE,
            "--set",
            "phalanx.3.max=0.3",
            "--tol",
            &format!("phalanx.3.max=±{delta}"),
            "--samples",
            "3",
            "--json",
        ])
    };
    // The box 0.3 ± 0.02 contains the limit: unsafe, and every failing point lies beyond it.
    let v = run(0.02);
    let o = &v["objects"][0];
    assert_eq!(v["tolerances"][0]["param"], "phalanx.3.max");
    assert_eq!(o["verdict"], "unsafe", "{o}");
    assert!(o["reason"].is_string());
    assert!(o["failures"].as_u64().unwrap() >= 1);
    for p in o["points"].as_array().unwrap() {
        let x = p["at"]["phalanx.3.max"].as_f64().unwrap();
        if p["stable_grasp"] == false {
            assert!(x > limit - 2e-3, "fails at {x}, inside the limit {limit}");
        } else {
            assert!(x < limit + 2e-3, "a grasp at {x}, beyond the limit {limit}");
            assert!(p["y"].is_number());
        }
    }
    // 0.3 ± 0.005 lies inside [lower, upper]: safe, and the sampled Y lies within the linear
    // prediction's reach (dY/dp δ) of the nominal.
    let v = run(0.005);
    let o = &v["objects"][0];
    assert_eq!(o["verdict"], "safe", "{o}");
    let y = o["nominal"]["y"].as_f64().unwrap();
    let dy = o["nominal"]["sensitivity"]["Y"]["phalanx.3.max"]
        .as_f64()
        .unwrap();
    let lin = &o["linear"];
    assert!((lin["y_max"].as_f64().unwrap() - (y + dy.abs() * 0.005)).abs() < 1e-9);
    for (key, sign) in [("y_min", -1.0), ("y_max", 1.0)] {
        let sampled = o[key]["value"].as_f64().unwrap();
        let predicted = y + sign * dy.abs() * 0.005;
        // Y is nearly linear in the bound over 0.005 rad: the corner equals the prediction
        // to second order.
        assert!(
            (sampled - predicted).abs() < 0.05 * dy.abs() * 0.005,
            "{key}: {sampled} vs {predicted}"
        );
    }
}

#[test]
fn bad_tolerances_and_paths_exit_2_naming_them() {
    rejects(
        &[
            "tolerance",
            "--design",
            THREE,
            "--tol",
            "phalanx.7.length=0.2",
        ],
        &["--tol", "phalanx.7.length", "not a numeric path"],
    );
    rejects(
        &[
            "tolerance",
            "--design",
            THREE,
            "--tol",
            "phalanx.1.length=-0.2",
        ],
        &["--tol", "phalanx.1.length=-0.2", "positive"],
    );
    rejects(
        &[
            "tolerance",
            "--design",
            THREE,
            "--tol",
            "phalanx.1.radius=1",
        ],
        &["phalanx.1.radius", "straight"],
    );
    rejects(
        &[
            "tolerance",
            "--design",
            THREE,
            "--tol",
            "L0=0.1",
            "--tol",
            "L0=0.2",
        ],
        &["L0=0.2", "second time"],
    );
    rejects(
        &[
            "tolerance",
            "--design",
            FOURBAR,
            "--tol",
            "fourbar.branch=1",
        ],
        &["fourbar.branch", "not a numeric path"],
    );
    // A box whose corner is no design: the check that refuses it, named.
    rejects(
        &[
            "tolerance",
            "--design",
            THREE,
            "--tol",
            "phalanx.2.stiffness=30",
        ],
        &["phalanx.2.stiffness=30", "leaves the design's domain"],
    );
}
