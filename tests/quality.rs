//! How good a grasp is (issue 12): closing and release, basin of attraction, holding force,
//! energy barrier and stiffness, each checked against an independent source: an independent
//! physics engine's numbers (issue 12), the paper finger's equilibrium solver, the general
//! model's KKT solver, finely sampled pull-out curves, their numerical integral and slope, and a
//! brute-force scan of the outcome.

use stablegrasp::analyses::pullout::{PathState, Pullout, PulloutOptions, try_pullout};
use stablegrasp::analyses::quality::{
    Direction, Outcome, Start, Stop, WIDEN, barrier, basin, close, holding_force, stiffness, walk,
};
use stablegrasp::finger::energy::free_derivatives;
use stablegrasp::general::model::Candidate;
use stablegrasp::general::{GeneralDesign, find_general_equilibria};
use stablegrasp::{Design, Equilibrium, find_equilibria};

fn design(sets: &[&str]) -> Design {
    Design::from_sources(None, sets).unwrap()
}

/// The paper's Fig. 5 finger: Rph 140, Robj 20, θ2ML = π/4.
fn fig5() -> Design {
    design(&["theta2_ml=0.7853981633974483"])
}

fn grasp(f: &Design) -> Equilibrium {
    find_equilibria(f)
        .into_iter()
        .find(Equilibrium::is_stable_grasp)
        .expect("a stable grasp")
}

fn fine(f: &Design, from: f64, to: f64, reverse: bool) -> Pullout {
    try_pullout(
        f,
        &PulloutOptions {
            from,
            to,
            step: 0.01,
            reverse,
        },
    )
    .unwrap()
}

#[test]
fn releases_match_the_physics_engine() {
    // The independent physics simulation of issue 12: released objects between about 113 and
    // 168 mm settle at 140.2, below they are ejected toward the palm, above about 168.7 mm
    // they escape over the tip. The engine's figures are given to 0.1 mm; the thresholds are
    // tested 1 mm away from them, where the engine's stiff-penalty contact and the two
    // coexisting finger states (111.4-113.1 mm) no longer matter.
    let f = fig5();
    for y0 in [114.0, 120.0, 130.0, 140.0, 150.0, 160.0, 167.5] {
        let c = close(&f, y0, None).unwrap();
        let Outcome::Grasp(y) = c.outcome else {
            panic!("Y0 = {y0}: {:?}", c.outcome)
        };
        assert!((y - 140.2).abs() <= 0.05, "Y0 = {y0}: grasp at {y}");
    }
    for y0 in [100.0, 105.0, 110.0] {
        assert_eq!(
            close(&f, y0, None).unwrap().outcome,
            Outcome::Ejected,
            "Y0 = {y0}"
        );
    }
    for y0 in [169.7, 175.0, 185.0] {
        assert_eq!(
            close(&f, y0, None).unwrap().outcome,
            Outcome::Escaped,
            "Y0 = {y0}"
        );
    }
}

#[test]
fn the_release_path_is_the_pullout_branch() {
    // Released at 150 mm the object is pulled down along the limit branch: every sample's force
    // equals the reverse pull-out curve's at the same Y (an independent run of the path).
    let f = fig5();
    let c = close(&f, 150.0, None).unwrap();
    let p = fine(&f, 100.0, 150.0, true);
    assert!(c.path.len() > 50);
    for s in &c.path {
        let q = p
            .samples
            .iter()
            .min_by(|a, b| (a.y - s.y).abs().total_cmp(&(b.y - s.y).abs()))
            .unwrap();
        assert!((q.y - s.y).abs() < 1e-6, "{} vs {}", q.y, s.y);
        assert!(
            (q.force - s.force).abs() < 1e-9,
            "Y={}: {} vs {}",
            s.y,
            s.force,
            q.force
        );
        assert_eq!(s.state, PathState::Limit);
    }
}

#[test]
fn basin_ends_are_the_equilibria_that_bound_it() {
    let f = fig5();
    let g = grasp(&f);
    let b = basin(&f, &g);
    // Upper end: the end-corner equilibrium, where the general model's KKT solver puts it
    // (168.656 mm; the physics engine: about 168.7), to the bisection's 0.01 mm.
    let corner = find_general_equilibria(&GeneralDesign::from_paper(&f))
        .into_iter()
        .find(|e| {
            e.valid()
                && !e.stable()
                && e.contacts.len() == 1
                && e.contacts[0].candidate == Candidate::Corner(1)
                && !e.limits.is_empty()
        })
        .unwrap();
    assert_eq!(b.hi.mechanism, "corner_equilibrium");
    assert!(
        (b.hi.y - corner.y).abs() <= 0.011,
        "{:?} vs {}",
        b.hi,
        corner.y
    );
    assert!((b.hi.y - 168.7).abs() <= 0.5);
    // Lower end: the forward and reverse pull-out runs bound the range where the free and the
    // limit states coexist (their snaps; the physics engine: about 111.4-113.1 mm). There the
    // open hand closes onto one or the other: the basin ends where it switches from the free
    // state (F > 0: ejected) to the limit state (a snap between finger states), or else at the
    // saddle of the free state (112.64 mm, the paper solver).
    let saddle = find_equilibria(&f)
        .into_iter()
        .find(|e| !e.stable() && e.valid())
        .unwrap();
    let forward = fine(&f, 100.0, 140.0, false).snaps[0].y;
    let reverse = fine(&f, 100.0, 140.0, true).snaps[0].y;
    assert!(
        b.lo.y >= reverse - 0.02 && b.lo.y <= forward + 0.02,
        "{:?}",
        b.lo
    );
    match b.lo.mechanism {
        "snap" => {
            let state = |y0: f64| close(&f, y0, None).unwrap().path[0].state;
            assert_eq!(state(b.lo.y - 0.02), PathState::Free);
            assert_eq!(state(b.lo.y + 0.02), PathState::Limit);
        }
        "unstable_equilibrium" => assert!((b.lo.y - saddle.y).abs() <= 0.011, "{:?}", b.lo),
        other => panic!("{other}"),
    }
}

/// The largest value of `sign · F` over the samples between `a` and `b`, and where.
fn max_force(p: &Pullout, a: f64, b: f64, sign: f64) -> (f64, f64) {
    p.samples
        .iter()
        .filter(|s| s.y >= a.min(b) && s.y <= a.max(b) && s.state.touches())
        .map(|s| (sign * s.force, s.y))
        .fold(
            (f64::NEG_INFINITY, 0.0),
            |m, x| if x.0 > m.0 { x } else { m },
        )
}

#[test]
fn holding_force_is_the_largest_force_of_the_pullout_curve() {
    for f in [
        fig5(),
        design(&["theta2_ml=0.78", "Robj=40"]),
        design(&["theta2_ml=0.78", "Rph=90"]),
    ] {
        let g = grasp(&f);
        let h = holding_force(&f, &g);
        // Out: the forward curve from the grasp to the branch's end, sampled every 0.01 mm.
        let p = fine(&f, g.y - 1.0, h.out.end + 0.5, false);
        let (m, y) = max_force(&p, g.y, h.out.end, 1.0);
        assert!(
            (h.out.force - m).abs() <= 1e-3 * m.max(0.01),
            "{f:?}: {:?} vs {m} at {y}",
            h.out
        );
        assert!((h.out.y - y).abs() <= 0.2, "{:?} vs {y}", h.out);
        // In: the reverse curve from the grasp down to the branch's end.
        let p = fine(&f, h.inward.end - 0.5, g.y, true);
        let (m, y) = max_force(&p, g.y, h.inward.end, -1.0);
        assert!(
            (h.inward.force - m).abs() <= 1e-3 * m.max(0.01),
            "{f:?}: {:?} vs {m} at {y}",
            h.inward
        );
    }
}

/// ∫ F dY by the trapezoid rule over the samples between `a` and `b`, in the direction a → b.
fn integral(p: &Pullout, a: f64, b: f64) -> f64 {
    let s: Vec<_> = p
        .samples
        .iter()
        .filter(|s| s.y >= a.min(b) - 1e-9 && s.y <= a.max(b) + 1e-9)
        .collect();
    s.windows(2)
        .map(|w| 0.5 * (w[0].force + w[1].force) * (w[1].y - w[0].y))
        .sum()
}

#[test]
fn barrier_is_the_integral_of_the_force() {
    for f in [fig5(), design(&["theta2_ml=0.78", "Robj=40"])] {
        let g = grasp(&f);
        let b = barrier(&f, &g);
        let p = fine(&f, g.y - 1.0, b.out.y + 1.0, false);
        let want = integral(&p, g.y, b.out.y);
        assert!(
            (b.out.energy - want).abs() <= 2e-3 * want.abs() + 1e-4,
            "{f:?}: {:?} vs ∫F dY = {want}",
            b.out
        );
        let p = fine(&f, b.inward.y - 1.0, g.y, true);
        let want = integral(&p, g.y, b.inward.y);
        assert!(
            (b.inward.energy - want).abs() <= 2e-3 * want.abs() + 1e-4,
            "{f:?}: {:?} vs ∫F dY = {want}",
            b.inward
        );
        assert!(b.out.energy > 0.0 && b.inward.energy > 0.0);
    }
}

#[test]
fn stiffness_is_the_slope_of_the_curve_and_the_reduced_hessian() {
    // Against the limit (Fig. 5, Table III cells): the curve's central difference, and the
    // paper solver's d²V/dY² on the limit branch (its one eigenvalue, Section II.B.2).
    for f in [
        fig5(),
        design(&["theta2_ml=0.78", "Robj=40"]),
        design(&["theta2_ml=0.78", "Rph=90"]),
    ] {
        let g = grasp(&f);
        let k = stiffness(&f, &g);
        let p = fine(&f, g.y - 0.05, g.y + 0.05, false);
        let n = p.samples.len();
        let (a, b) = (&p.samples[0], &p.samples[n - 1]);
        let slope = (b.force - a.force) / (b.y - a.y);
        assert!(
            (k - slope).abs() <= 1e-3 * k.abs(),
            "{f:?}: {k} vs slope {slope}"
        );
        let eig = g.hessian.eigenvalues[0];
        assert!((k - eig).abs() <= 1e-6 * k.abs(), "{k} vs {eig}");
    }
    // Free (Fig. 6's spring finger, no limit): the Schur complement of the paper's closed-form
    // Hessian of V(θ1, Y) on θ1.
    let f = design(&["theta2_ml=none", "K=70", "theta2_0=0.40"]);
    let g = grasp(&f);
    let k = stiffness(&f, &g);
    let h = free_derivatives(&f, g.theta1, 0.0, g.y).unwrap().hessian;
    let schur = h[(1, 1)] - h[(0, 1)] * h[(0, 1)] / h[(0, 0)];
    assert!((k - schur).abs() <= 1e-6 * schur.abs(), "{k} vs {schur}");
    let p = fine(&f, g.y - 0.05, g.y + 0.05, false);
    let n = p.samples.len();
    let slope =
        (p.samples[n - 1].force - p.samples[0].force) / (p.samples[n - 1].y - p.samples[0].y);
    assert!((k - slope).abs() <= 1e-3 * k.abs(), "{k} vs slope {slope}");
}

#[test]
fn walks_stop_at_the_branch_ends() {
    let f = fig5();
    let g = grasp(&f);
    let out = walk(&f, &g, Direction::Out);
    assert_eq!(out.stop, Stop::CornerEquilibrium);
    let inward = walk(&f, &g, Direction::In);
    assert!(
        matches!(inward.stop, Stop::Snap | Stop::UnstableEquilibrium),
        "{:?}",
        inward.stop
    );
}

/// A small deterministic generator (xorshift) for random designs.
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

#[test]
fn a_brute_force_scan_of_the_outcome_agrees_with_the_bisected_basin() {
    // Random designs around Table III's: on a 0.1 mm grid of Y0 the releases that end in the
    // grasp form the basin [lo, hi], to the grid (plus the bisection's 0.01 mm).
    let mut rng = Rng(0x5eed_1234_abcd);
    let mut checked = 0;
    while checked < 3 {
        let rph = 80.0 + 120.0 * rng.next();
        let robj = 15.0 + 30.0 * rng.next();
        let ml = 0.7 + 0.15 * rng.next();
        let sets = [
            format!("Rph={rph}"),
            format!("Robj={robj}"),
            format!("theta2_ml={ml}"),
        ];
        let Ok(f) = Design::from_sources(None, &sets) else {
            continue;
        };
        let Some(g) = find_equilibria(&f)
            .into_iter()
            .find(Equilibrium::is_stable_grasp)
        else {
            continue;
        };
        let b = basin(&f, &g);
        let ends_in = |y0: f64| {
            close(&f, y0, None)
                .unwrap()
                .outcome
                .y()
                .is_some_and(|y| (y - g.y).abs() < 1e-3)
        };
        // 0.1 mm steps within 2 mm of each end, 1 mm steps in between.
        let mut grid: Vec<f64> = (0..=40).map(|i| b.lo.y - 2.0 + 0.1 * i as f64).collect();
        grid.extend((0..=40).map(|i| b.hi.y - 2.0 + 0.1 * i as f64));
        let mut y = b.lo.y + 2.0;
        while y < b.hi.y - 2.0 {
            grid.push(y);
            y += 1.0;
        }
        for y0 in grid {
            if y0 <= f.robj() {
                continue;
            }
            let inside = y0 >= b.lo.y - 0.011 && y0 <= b.hi.y + 0.011;
            let margin = (y0 - b.lo.y).abs().min((y0 - b.hi.y).abs());
            if margin <= 0.011 {
                continue;
            }
            assert_eq!(ends_in(y0), inside, "{f:?}: Y0 = {y0}, basin {b:?}");
        }
        checked += 1;
    }
}

#[test]
fn a_given_start_closes_from_there() {
    let f = fig5();
    let c = close(
        &f,
        130.0,
        Some(Start {
            theta1: 1.4,
            theta2: 0.5,
        }),
    )
    .unwrap();
    assert!(
        matches!(c.outcome, Outcome::Grasp(y) if (y - 140.19).abs() < 0.05),
        "{:?}",
        c.outcome
    );
}

#[test]
fn bad_input_is_an_error_naming_the_value() {
    let f = fig5();
    for (y0, start, needle) in [
        (10.0, None, "palm"),
        (f64::NAN, None, "finite"),
        (130.0, Some((3.5, 0.0)), "θ1"),
        (130.0, Some((1.2, 1.0)), "limit"),
        (130.0, Some((1.2, -4.0)), "θ2"),
        // The object at (0, 60) overlaps the proximal phalanx lying nearly flat toward it.
        (25.0, Some((0.3, 0.0)), "inside the finger"),
    ] {
        let start = start.map(|(theta1, theta2)| Start { theta1, theta2 });
        let e = close(&f, y0, start).unwrap_err().to_string();
        assert!(e.contains(needle), "{y0} {start:?}: {e}");
    }
}

#[test]
fn close_on_the_command_line() {
    let run = |args: &[&str]| {
        std::process::Command::new(env!("CARGO_BIN_EXE_stablegrasp"))
            .args(args)
            .output()
            .unwrap()
    };
    let ml = "theta2_ml=0.7853981633974483";
    let out = run(&["close", "--set", ml, "--y0", "150", "--json"]);
    assert!(out.status.success());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["outcome"], "grasp");
    assert!((v["y"].as_f64().unwrap() - 140.19).abs() < 0.01);
    assert!(v["path"].as_array().unwrap().len() > 50);
    let out = run(&["close", "--set", ml, "--y0", "175", "--json"]);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["outcome"], "escaped");
    assert!(v["y"].is_null());
    for (args, needle) in [
        (vec!["--y0", "10"], "--y0 = 10"),
        (
            vec!["--y0", "130", "--start", "1.2,1.0"],
            "--start = 1.2,1.0",
        ),
        (vec!["--y0", "130", "--start", "1.2"], "--start = 1.2"),
        (vec!["--y0", "130", "--start", "a,b"], "--start = a,b"),
    ] {
        let mut all = vec!["close", "--set", ml];
        all.extend(args.iter().copied());
        let out = run(&all);
        assert_eq!(out.status.code(), Some(2), "{all:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(needle), "{all:?}: {err}");
    }
}

#[test]
fn limits_and_map_metrics_are_the_grasps_quality() {
    let run = |args: &[&str]| {
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_stablegrasp"))
            .args(args)
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{args:?}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        serde_json::from_slice::<serde_json::Value>(&out.stdout).unwrap()
    };
    let v = run(&[
        "limits",
        "--param",
        "theta2_ml",
        "--over",
        "Rph=140:160:2",
        "--objects",
        "20",
        "--metric",
        "holding_force",
        "--json",
    ]);
    assert_eq!(v["metric"], "holding_force");
    let row = &v["rows"][0];
    let iv = &row["intervals"][0];
    let mid = 0.5 * (iv["lower"].as_f64().unwrap() + iv["upper"].as_f64().unwrap());
    // The same grasp through `equilibria`: the smaller holding force, out or in.
    let set = format!("theta2_ml={mid}");
    let e = run(&["equilibria", "--set", "Rph=140", "--set", &set, "--json"]);
    let g = e["equilibria"]
        .as_array()
        .unwrap()
        .iter()
        .find(|e| e["stable"] == true && e["valid"] == true)
        .unwrap();
    let h = g["holding_force"]["out"]
        .as_f64()
        .unwrap()
        .min(g["holding_force"]["in"].as_f64().unwrap());
    assert!(
        (row["metric"][0].as_f64().unwrap() - h).abs() < 1e-9,
        "{row} vs {h}"
    );
    // A map cell coloured by stiffness carries the grasp's stiffness (the map's own column).
    let m = run(&[
        "map",
        "--x",
        "Rph=120:160:3",
        "--y",
        "theta2_ml=0.7:0.8:2",
        "--metric",
        "stiffness",
        "--json",
    ]);
    for c in m["cells"].as_array().unwrap() {
        if c["class"] == "stable" {
            let (a, b) = (
                c["metric"].as_f64().unwrap(),
                c["stiffness"].as_f64().unwrap(),
            );
            assert!((a - b).abs() <= 1e-6 * b.abs(), "{c}");
        } else {
            assert!(c["metric"].is_null(), "{c}");
        }
    }
}

#[test]
fn a_grasp_near_the_end_of_its_branch_holds_what_the_pullout_curve_says() {
    // Two grasps whose resisting part is shorter than a walk step (found by a random search over
    // the property tests' ranges): the walk's first 0.5 mm step lies past it, and the walk used
    // to go on to the palm or the tip with a holding force of ~1e-15 N. The independent check:
    // the pull-out curve sampled every 1e-4 mm from the grasp to the first zero of the force,
    // whose largest resisting force is the holding force and whose zero is the branch's end.
    let pushed_in = design(&[
        "L0=49.16483776131601",
        "L1=101.60331489793016",
        "L2=87.67117910617391",
        "r1=18.97386623774356",
        "r2=5.658704855702003",
        "d=7.76258902940296",
        "Rph=156.2167996239028",
        "theta2_ml=0.2821681092177466",
        "K=0",
        "theta2_0=0",
        "Fa=10.032616451848387",
        "Robj=45.826028115555616",
    ]);
    let pulled_out = design(&[
        "Rph=188.4188410490362",
        "Robj=28.718003353959904",
        "theta2_ml=0.7711242323518068",
    ]);
    for (f, sign) in [(pushed_in, -1.0), (pulled_out, 1.0)] {
        let g = grasp(&f);
        let h = holding_force(&f, &g);
        let peak = if sign > 0.0 { h.out } else { h.inward };
        let p = try_pullout(
            &f,
            &PulloutOptions {
                from: g.y - 0.6,
                to: g.y + 0.6,
                step: 1e-4,
                reverse: sign < 0.0,
            },
        )
        .unwrap();
        // From the grasp in the walk's direction to the first sample that no longer resists.
        let along: Vec<_> = p
            .samples
            .iter()
            .filter(|s| sign * (s.y - g.y) > 1e-3)
            .take_while(|s| s.state.touches() && sign * s.force > 0.0)
            .collect();
        let (m, _) = along
            .iter()
            .map(|s| (sign * s.force, s.y))
            .fold((0.0, 0.0), |a, b| if b.0 > a.0 { b } else { a });
        let zero = along.last().unwrap().y;
        assert!(m > 1e-5, "{f:?}: the curve resists {m} N");
        assert!(
            (peak.force - m).abs() <= 1e-3 * m,
            "{f:?}: holding force {:?} vs the curve's {m}",
            peak
        );
        assert!(
            (peak.end - zero).abs() <= 2e-4,
            "{peak:?} vs the zero at {zero}"
        );
        assert!(sign * (peak.end - g.y) < 0.5, "{peak:?}");
    }
}

#[test]
fn an_object_wider_than_the_open_hand_is_closed_on_from_a_wider_hand() {
    // Rph 100, θ2ML 0.6, Robj 55: the open hand (θ1 = π/2, θ2 = θ2ML) overlaps the object
    // wherever it is held, so no closing could start from it and the basin used to be the
    // zero-width [Y, Y]. The hand now opens wider for such an object (Start::open_at): the
    // proximal joint turns outward to just past the least angle at which the object clears it.
    let f = design(&["Rph=100", "theta2_ml=0.6", "Robj=55"]);
    let g = grasp(&f);
    let open = Start::open(&f);
    let e = close(&f, g.y, Some(open)).unwrap_err().to_string();
    assert!(e.contains("inside the finger"), "{e}");
    let wide = Start::open_at(&f, g.y).unwrap();
    assert!(wide.theta1 > open.theta1 && (wide.theta2 - open.theta2).abs() < 1e-15);
    // Just below the least clearing angle the object still overlaps the finger; the start
    // itself clears it.
    let below = Start {
        theta1: wide.theta1 - WIDEN - 1e-6,
        ..wide
    };
    assert!(close(&f, g.y, Some(below)).is_err());
    assert!(close(&f, g.y, Some(wide)).is_ok());
    // The basin is an interval around the grasp, and closing from the wider hand (the default
    // start of `close`) on a 0.5 mm grid across it and just outside agrees with it.
    let b = basin(&f, &g);
    assert!(b.lo.y < g.y - 1.0 && b.hi.y > g.y + 1.0, "{b:?}");
    // (Below the basin the proximal phalanx reaches the object first: `close` refuses that
    // power grasp, which does not end in this one either.)
    let ends_in = |y0: f64| {
        close(&f, y0, None)
            .ok()
            .and_then(|c| c.outcome.y())
            .is_some_and(|y| (y - g.y).abs() < 1e-3)
    };
    let mut y0 = b.lo.y + 0.02;
    while y0 < b.hi.y - 0.02 {
        assert!(ends_in(y0), "Y0 = {y0}: {b:?}");
        y0 += 0.5;
    }
    assert!(ends_in(b.hi.y - 0.02), "{b:?}");
    for (end, beyond) in [(b.lo, b.lo.y - 0.02), (b.hi, b.hi.y + 0.02)] {
        if end.mechanism != "range_end" && beyond > f.robj() {
            assert!(!ends_in(beyond), "Y0 = {beyond}: {b:?}");
        }
    }
}
