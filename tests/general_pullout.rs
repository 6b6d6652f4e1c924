//! Pull-out curves of general fingers (issue 9, item 4): the contact switching between profiles,
//! end corners and bounds, checked against the paper's own pull-out solver, the KKT conditions
//! evaluated independently by finite differences, the envelope theorem, and the independent
//! physics engine's end-corner escape.

mod common;

use std::path::Path;

use stablegrasp::Design;
use stablegrasp::analyses::pullout::{PathState, PulloutOptions, try_pullout};
use stablegrasp::general::model::{Candidate, chain, energy, gap};
use stablegrasp::general::pullout::{Active, GeneralPullout, SampleState, Stop, general_pullout};
use stablegrasp::general::{GeneralDesign, RawGeneral};

fn example(name: &str) -> GeneralDesign {
    let path = format!("{}/examples/{name}.toml", env!("CARGO_MANIFEST_DIR"));
    GeneralDesign::try_from(&RawGeneral::from_file(Path::new(&path)).unwrap()).unwrap()
}

fn run(f: &GeneralDesign, from: f64, to: f64, step: f64) -> GeneralPullout {
    general_pullout(
        f,
        &PulloutOptions {
            from,
            to,
            step,
            reverse: false,
        },
    )
    .unwrap()
}

/// Where the paper's solver models the contact on the distal profile (free or at the limit),
/// the general relaxation finds the same finger and force: the paper's finger is a configuration
/// of the general model. (Below, the general model also lets the proximal phalanx touch: the
/// power-grasp part of Fig. 7's left, which the paper's curve leaves out.)
#[test]
fn the_paper_finger_gives_the_papers_pullout_curve() {
    for sets in [
        vec![],
        vec!["Robj=40", "theta2_ml=0.78"],
        vec!["theta2_ml=none", "K=70", "theta2_0=0.4"],
        vec!["Rph=inf"],
        vec!["Rph=90", "r1=10", "Robj=30", "theta2_ml=0.78"],
    ] {
        let d = Design::from_sources(None, &sets).unwrap();
        let g = GeneralDesign::from_paper(&d);
        let opts = PulloutOptions {
            from: 40.0,
            to: 200.0,
            step: 0.5,
            reverse: false,
        };
        let paper = try_pullout(&d, &opts).unwrap();
        let general = general_pullout(&g, &opts).unwrap();
        let mut compared = 0;
        for (p, q) in paper.samples.iter().zip(&general.samples) {
            assert!((p.y - q.y).abs() < 1e-12);
            let paper_profile = matches!(p.state, PathState::Free | PathState::Limit);
            if !(paper_profile && q.state == SampleState::Profile && q.violations.is_empty()) {
                continue;
            }
            compared += 1;
            let a = &q.relaxed.angles;
            assert!(
                (p.theta1.unwrap() - a[0]).abs() < 1e-8 && (p.theta2.unwrap() - a[1]).abs() < 1e-8,
                "{sets:?} Y = {}: paper θ = ({:?}, {:?}), general {a:?}",
                p.y,
                p.theta1,
                p.theta2
            );
            assert!(
                (p.force - q.relaxed.force).abs() < 1e-8 * (1.0 + p.force.abs()),
                "{sets:?} Y = {}: paper force {}, general {}",
                p.y,
                p.force,
                q.relaxed.force
            );
        }
        assert!(compared > 100, "{sets:?}: only {compared} samples compared");
        // The paper's stable crossings on the profile are the general run's too.
        for c in paper.crossings.iter().filter(|c| c.stable) {
            assert!(
                general
                    .crossings
                    .iter()
                    .any(|d| d.stable && (d.y - c.y).abs() < 1e-6),
                "{sets:?}: {c:?} not in {:?}",
                general.crossings
            );
        }
    }
}

/// Past the fingertip the object rides on the distal phalanx's end corner (state `corner`), not
/// on the arc extended beyond the tip: for the paper's finger with Rph 140, Robj 20, θ2ML π/4 an
/// independent physics engine puts an unstable end-corner equilibrium at about 168.7 mm, where
/// the object escapes over the tip (issue 9); the general equilibrium search puts it at 168.656.
#[test]
fn the_object_escapes_over_the_end_corner_at_168_7() {
    let g = GeneralDesign::from_paper(&Design::default());
    let r = run(&g, 150.0, 200.0, 0.05);
    let escape: Vec<_> = r.crossings.iter().filter(|c| !c.stable).collect();
    assert_eq!(escape.len(), 1, "{:?}", r.crossings);
    assert!((escape[0].y - 168.7).abs() < 0.1, "{:?}", escape[0]);
    let at = |y: f64| {
        r.samples
            .iter()
            .find(|s| (s.y - y).abs() < 1e-9)
            .unwrap()
            .state
    };
    assert_eq!(at(160.0), SampleState::Profile);
    assert_eq!(at(170.0), SampleState::Corner);
    // Above the escape the finger pushes the object out (negative force), until it closes past.
    assert!(r.samples.iter().any(|s| s.state == SampleState::NoContact));
}

/// Central finite difference of f at x.
fn fd(f: impl Fn(f64) -> f64, x: f64, h: f64) -> f64 {
    (f(x + h) - f(x - h)) / (2.0 * h)
}

/// Every converged sample of every example satisfies the KKT conditions of min V(θ) subject to
/// its active constraints, evaluated independently: ∇V and the constraint gradients by central
/// finite differences of the model's energy and gaps, the multipliers by least squares, the
/// residual small, the contact forces and bound reactions non-negative, the active contacts
/// touching, the bounds respected.
#[test]
fn every_sample_is_a_kkt_point() {
    for name in ["three-phalanx", "fourbar", "torque-table", "paper-fig5"] {
        let f = example(name);
        let r = run(&f, 25.0, 200.0, 0.7);
        let mut checked = 0;
        for s in &r.samples {
            if s.relaxed.stop != Stop::Converged {
                continue;
            }
            checked += 1;
            let th = &s.relaxed.angles;
            let m = th.len();
            let grad = |g: &dyn Fn(&[f64]) -> f64| -> Vec<f64> {
                (0..m)
                    .map(|j| {
                        fd(
                            |t| {
                                let mut x = th.clone();
                                x[j] = t;
                                g(&x)
                            },
                            th[j],
                            1e-6,
                        )
                    })
                    .collect()
            };
            let dv = grad(&|x: &[f64]| energy(&f, x).unwrap());
            let mut rows: Vec<Vec<f64>> = Vec::new();
            for (a, _) in &s.relaxed.active {
                match *a {
                    Active::Contact(c) => {
                        let (j, p) = chain(&f, th);
                        assert!(gap(&f, c, &j, &p, &s.y).abs() < 1e-6, "{name} Y = {}", s.y);
                        rows.push(grad(&|x: &[f64]| {
                            let (j, p) = chain(&f, x);
                            gap(&f, c, &j, &p, &s.y)
                        }));
                    }
                    Active::Bound(j, kind) => {
                        let mut e = vec![0.0; m];
                        e[j] = if kind.name() == "max" { -1.0 } else { 1.0 };
                        rows.push(e);
                    }
                }
            }
            let jt = nalgebra::DMatrix::from_fn(m, rows.len(), |i, k| rows[k][i]);
            let rhs = nalgebra::DVector::from_vec(dv.clone());
            let lambda = if rows.is_empty() {
                nalgebra::DVector::zeros(0)
            } else {
                jt.clone().svd(true, true).solve(&rhs, 1e-12).unwrap()
            };
            let residual = (&rhs - &jt * &lambda).norm();
            let scale = 1.0 + rhs.norm();
            assert!(
                residual < 1e-4 * scale,
                "{name} Y = {}: |∇V - Jᵀλ| = {residual}",
                s.y
            );
            for (k, l) in lambda.iter().enumerate() {
                assert!(
                    *l > -1e-4 * scale,
                    "{name} Y = {}: multiplier {k} = {l}",
                    s.y
                );
            }
            for (j, p) in f.phalanges.iter().enumerate() {
                assert!(p.max.is_none_or(|b| th[j] <= b + 1e-9));
                assert!(p.min.is_none_or(|b| th[j] >= b - 1e-9));
            }
        }
        assert!(checked > 200, "{name}: {checked}");
    }
}

/// The force is the derivative of the relaxed energy along the path (the envelope theorem):
/// central differences of V* over a fine run, inside stretches without a change of contacts.
#[test]
fn the_force_is_the_slope_of_the_relaxed_energy() {
    for name in ["three-phalanx", "torque-table", "fourbar"] {
        let f = example(name);
        let h = 0.01;
        let r = run(&f, 30.0, 180.0, h);
        let mut checked = 0;
        for k in (1..r.samples.len() - 1).step_by(50) {
            let (a, s, b) = (&r.samples[k - 1], &r.samples[k], &r.samples[k + 1]);
            let key = |x: &stablegrasp::general::pullout::GeneralSample| {
                x.relaxed.active.iter().map(|a| a.0).collect::<Vec<_>>()
            };
            if key(a) != key(s) || key(s) != key(b) || !s.violations.is_empty() {
                continue;
            }
            if s.state == SampleState::NoContact {
                continue;
            }
            let slope = (b.relaxed.energy - a.relaxed.energy) / (2.0 * h);
            assert!(
                (slope - s.relaxed.force).abs() < 1e-3 * (1.0 + s.relaxed.force.abs()),
                "{name} Y = {}: dV*/dY {slope} vs force {}",
                s.y,
                s.relaxed.force
            );
            checked += 1;
        }
        assert!(checked > 50, "{name}: {checked}");
    }
}

/// The finger follows the object in sub-steps of at most 0.5 mm whatever the sampling step:
/// a coarse run lands on the same relaxed finger as a fine one at the common positions.
#[test]
fn the_path_does_not_depend_on_the_sampling_step() {
    let f = example("three-phalanx");
    let fine = run(&f, 30.0, 150.0, 0.5);
    let coarse = run(&f, 30.0, 150.0, 7.5);
    for c in &coarse.samples {
        let s = fine
            .samples
            .iter()
            .find(|s| (s.y - c.y).abs() < 1e-9)
            .unwrap();
        for (p, q) in s.relaxed.angles.iter().zip(&c.relaxed.angles) {
            assert!(
                (p - q).abs() < 1e-9,
                "Y = {}: {:?} vs {:?}",
                c.y,
                s.relaxed.angles,
                c.relaxed.angles
            );
        }
    }
}

/// A power grasp at small Y: with the object low, the proximal and middle phalanges touch too.
#[test]
fn the_curve_covers_the_power_grasp_part() {
    let f = example("three-phalanx");
    let r = run(&f, 25.0, 60.0, 0.5);
    let power: Vec<_> = r
        .samples
        .iter()
        .filter(|s| s.state == SampleState::Power && s.violations.is_empty())
        .collect();
    assert!(power.len() > 20);
    assert!(power.iter().all(|s| s.relaxed.force > 0.0));
    let touching: Vec<Candidate> = power[0].relaxed.touching();
    assert!(touching.len() >= 2, "{touching:?}");
}

/// The command line: `pullout --design` with a general file prints the documented JSON.
#[test]
fn the_cli_prints_a_general_pullout() {
    let path = format!("{}/examples/three-phalanx.toml", env!("CARGO_MANIFEST_DIR"));
    let v = common::json(&[
        "pullout", "--design", &path, "--from", "30", "--to", "150", "--step", "1", "--json",
    ]);
    let samples = v["samples"].as_array().unwrap();
    assert_eq!(samples.len(), 121);
    for key in [
        "y",
        "force",
        "angles",
        "contacts",
        "limits",
        "state",
        "valid",
        "violations",
    ] {
        assert!(samples[0].get(key).is_some(), "{key}");
    }
    assert_eq!(samples[0]["angles"].as_array().unwrap().len(), 3);
    assert!(v["crossings"].is_array() && v["snaps"].is_array());
    assert!(v["design"]["phalanx"].is_array());
    // --plot writes an SVG chart with its axes.
    let dir = std::env::temp_dir().join(format!("stablegrasp-gp-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let svg = dir.join("pullout.svg");
    let out = common::stablegrasp()
        .args([
            "pullout", "--design", &path, "--from", "30", "--to", "150", "--plot",
        ])
        .arg(&svg)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(&svg).unwrap();
    let doc = roxmltree::Document::parse(&text).unwrap();
    assert!(
        doc.descendants()
            .any(|n| n.text().is_some_and(|t| t.contains("Object position Yobj")))
    );
    assert!(
        doc.descendants()
            .any(|n| n.text().is_some_and(|t| t.contains("distal profile")))
    );
    // A bad range is refused with the option named.
    common::rejects(&["pullout", "--design", &path, "--step", "0"], &["--step"]);
}
