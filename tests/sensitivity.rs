//! Exact sensitivities of a stable grasp (issue 12, item 5) against central finite differences
//! of the *solved* model: the equilibrium re-solved by `find_equilibria` and the holding force
//! re-walked by `holding_force` at p ± h (`Design::with`), on Table III's designs and on seeded
//! random designs.
//!
//! Tolerances. The solver finds Y to about 1e-12 of its scale, so the difference quotient's
//! rounding is about 1e-12 Y / h; its truncation is Y''' h² / 6. With h = 1e-5 of the
//! parameter's scale (1e-3 mm on 100 mm, 1e-5 rad) both are below 1e-6 of |dY/dp| + 1: the
//! bound used. The holding force comes from a relaxation to 1e-11 Fa r1 and a peak located to
//! δ: 1e-5 mm by the golden-section search inside the branch, 1e-4 mm by the bisection for the
//! branch's end where the force peaks there (the finger snapping off the limit: Table III's
//! grasps pushed in). At a smooth peak the force's error is second order in the peak's
//! position (~1e-10 N); at a kink (the contact reaching the tip, the finger leaving the limit)
//! or at the branch's end it is first order, ε = |F_Y| δ, with |F_Y| bounded by twice the
//! steepest slope between the walk's samples within 1.5 mm of the peak ([`peak_noise`]), and ε
//! at least [`PEAK_NOISE`]. The difference quotient is then allowed
//! 1e-4 (1 + |dF/dp|) + 2 ε / h, with h = 3e-4 of the scale for a peak inside the branch (the
//! tip's switch moves fast with L2, ~4 mm/mm: its truncation was measured below 1e-4 there) and
//! 3e-3 of the scale for a peak at the branch's end, where ε is ten times larger (the
//! truncation there was measured below 1e-4 (1 + |dF/dp|) up to steps of 1e-2 of the scale).

mod common;
mod oracle;

use rand::SeedableRng;
use rand::rngs::ChaCha8Rng;
use stablegrasp::analyses::pullout::PathState;
use stablegrasp::analyses::quality::{Direction, Peak, Walk, holding_force, holding_of, walk};
use stablegrasp::analyses::sensitivity::{ForceSensitivity, PARAMS, sensitivity};
use stablegrasp::{Design, Equilibrium, Param, State, Value, find_equilibria};

/// The least error allowed a holding force at a kink of the force curve (N): see the module's
/// text.
const PEAK_NOISE: f64 = 1e-6;

/// Whether the force peaks at the end of its branch (within 1e-3 mm).
fn at_branch_end(peak: &Peak) -> bool {
    (peak.y - peak.end).abs() < 1e-3
}

/// The error of a walked holding force at its peak (N): |F_Y| δ, |F_Y| twice the steepest
/// slope between the walk's samples within 1.5 mm of the peak, δ the peak's resolution (see
/// the module's text).
fn peak_noise(w: &Walk, peak: &Peak) -> f64 {
    let near: Vec<_> = w
        .samples
        .iter()
        .filter(|s| (s.y - peak.y).abs() <= 1.5)
        .collect();
    let slope = near
        .windows(2)
        .filter(|p| (p[1].y - p[0].y).abs() > 1e-6)
        .map(|p| ((p[1].force - p[0].force) / (p[1].y - p[0].y)).abs())
        .fold(0.0, f64::max);
    let delta = if at_branch_end(peak) { 1e-4 } else { 1e-5 };
    (2.0 * slope * delta).max(PEAK_NOISE)
}

/// How many derivatives [`check`] compared: dY/dp, d(holding force)/dp in both directions, and
/// of those the pushed-in ones of grasps against the limit.
#[derive(Debug, Default, Clone, Copy)]
struct Compared {
    y: usize,
    force: usize,
    limit_in: usize,
    /// Holding-force derivatives whose difference quotient is no reference (see [`check`]).
    unusable: usize,
}

impl std::ops::AddAssign for Compared {
    fn add_assign(&mut self, o: Compared) {
        self.y += o.y;
        self.force += o.force;
        self.limit_in += o.limit_in;
        self.unusable += o.unusable;
    }
}

fn value(f: &Design, p: Param) -> f64 {
    match f.value(p) {
        Value::Number(x) => x,
        Value::None => f64::NAN,
    }
}

/// The step of a difference quotient in parameter `p`: `rel` of the parameter's scale (its
/// value, at least 0.1: θ20 and K may be 0).
fn step(f: &Design, p: Param, rel: f64) -> f64 {
    rel * value(f, p).abs().max(0.1)
}

/// The stable grasp of the perturbed design nearest `e`, in the same state.
fn resolved(f: &Design, e: &Equilibrium, p: Param, x: f64) -> Option<(Design, Equilibrium)> {
    let g = f.with(p, Value::Number(x)).ok()?;
    let q = find_equilibria(&g)
        .into_iter()
        .filter(|q| q.state == e.state && q.is_stable_grasp())
        .min_by(|a, b| (a.y - e.y).abs().total_cmp(&(b.y - e.y).abs()))?;
    Some((g, q))
}

/// A difference quotient of `of` in parameter `p`: central where both sides are valid
/// designs, else the one-sided second-order form (K = 0 cannot go below 0).
fn quotient(
    f: &Design,
    e: &Equilibrium,
    p: Param,
    h: f64,
    of: &dyn Fn(&Design, &Equilibrium) -> f64,
) -> Option<f64> {
    let x = value(f, p);
    let at = |x: f64| resolved(f, e, p, x).map(|(g, q)| of(&g, &q));
    match (at(x + h), at(x - h)) {
        (Some(a), Some(b)) => Some((a - b) / (2.0 * h)),
        (Some(a), None) => Some((-3.0 * of(f, e) + 4.0 * a - at(x + 2.0 * h)?) / (2.0 * h)),
        _ => None,
    }
}

/// Check every sensitivity of every stable grasp of `f`; returns how many derivatives were
/// compared.
fn check(f: &Design, holding: bool) -> Compared {
    let mut n = Compared::default();
    for e in find_equilibria(f)
        .into_iter()
        .filter(|e| e.is_stable_grasp())
    {
        let s = sensitivity(f, &e, holding);
        for &(p, exact) in &s.y {
            let Some(fd) = quotient(f, &e, p, step(f, p, 1e-5), &|_, q| q.y) else {
                continue;
            };
            assert!(
                (exact - fd).abs() <= 1e-6 * (1.0 + exact.abs()),
                "dY/d{p}: exact {exact}, finite difference {fd}, {f:?} at Y = {}",
                e.y
            );
            n.y += 1;
        }
        let Some(h) = &s.holding_force else { continue };
        let walks = [walk(f, &e, Direction::Out), walk(f, &e, Direction::In)];
        let peaks = holding_of(f, &walks[0], &walks[1]);
        for (sens, out) in [(&h.out, true), (&h.inward, false)] {
            let ForceSensitivity::Exact(values) = sens else {
                continue;
            };
            let (w, peak) = if out {
                (&walks[0], &peaks.out)
            } else {
                (&walks[1], &peaks.inward)
            };
            let eps = peak_noise(w, peak);
            let rel = if at_branch_end(peak) { 3e-3 } else { 3e-4 };
            let force = |g: &Design, q: &Equilibrium| {
                let hf = holding_force(g, q);
                if out { hf.out.force } else { hf.inward.force }
            };
            for &(p, exact) in values {
                let h = step(f, p, rel);
                let Some(fd) = quotient(f, &e, p, h, &force) else {
                    continue;
                };
                let tol = 1e-4 * (1.0 + exact.abs()) + 2.0 * eps / h;
                let what = format!(
                    "d(holding force {})/d{p}: exact {exact}, finite difference {fd} (h {h}, noise {eps} N), {f:?} at Y = {}",
                    if out { "out" } else { "in" },
                    e.y
                );
                if (exact - fd).abs() > tol {
                    // The reference must be a derivative: the quotient over twice the step
                    // agrees with it where the walked force is smooth over the stencil. Where
                    // it does not, the walk changed its course in between (its snap rule firing
                    // on one side only), and the quotient is no reference: counted, not used.
                    let wide = quotient(f, &e, p, 2.0 * h, &force);
                    if wide.is_some_and(|w| (w - fd).abs() > tol) {
                        eprintln!("unusable reference ({wide:?} over 2h): {what}");
                        n.unusable += 1;
                        continue;
                    }
                    panic!("{what}");
                }
                n.force += 1;
                if !out && e.state == State::Limit {
                    n.limit_in += 1;
                }
            }
        }
    }
    n
}

/// The `--set` values of one cell of Table III (θ2ML = 0.78).
fn cell(r1: &str, rph: &str, robj: &str) -> [String; 4] {
    [
        format!("r1={r1}"),
        format!("Rph={rph}"),
        format!("Robj={robj}"),
        "theta2_ml=0.78".to_string(),
    ]
}

/// Table III's designs (θ2ML = 0.78, r1 15.5 or 10.0, Rph 80..200, Robj 20, 40, 55).
fn table3() -> Vec<Design> {
    let mut out = Vec::new();
    for r1 in ["15.5", "10.0"] {
        for rph in ["80", "90", "140", "200"] {
            for robj in ["20", "40", "55"] {
                out.push(Design::from_sources(None, &cell(r1, rph, robj)).unwrap());
            }
        }
    }
    out
}

#[test]
fn position_and_holding_force_sensitivities_match_finite_differences_on_table_iii() {
    let mut n = Compared::default();
    for f in table3() {
        n += check(&f, true);
    }
    // Table III has 11 grasps, each with 12 applicable parameters. Pulled out, their holding
    // forces peak where the contact reaches the tip (a kink, differentiated exactly, whichever
    // side of it the peak sample lies on); pushed in, every one where the finger
    // leaves the limit, snapping at the end of its branch or going on free (exact too).
    eprintln!("compared {n:?}");
    assert!(n.y >= 100, "only {} position derivatives compared", n.y);
    assert!(
        n.force >= 180,
        "only {} holding-force derivatives compared",
        n.force
    );
    assert!(n.limit_in >= 120, "only {} pushed in", n.limit_in);
    assert_eq!(n.unusable, 0);
}

#[test]
fn every_table_iii_grasp_pushed_in_has_exact_holding_force_sensitivities() {
    let mut grasps = 0;
    for f in table3() {
        for e in find_equilibria(&f)
            .into_iter()
            .filter(|e| e.is_stable_grasp())
        {
            assert_eq!(e.state, State::Limit);
            let s = sensitivity(&f, &e, true);
            let h = s.holding_force.unwrap();
            let ForceSensitivity::Exact(values) = &h.inward else {
                panic!("{f:?} at Y = {}: {:?}", e.y, h.inward.reason());
            };
            assert_eq!(values.len(), s.y.len());
            // θ2ML moves the switch, and with it the force.
            assert!(h.inward.get(Param::Theta2Ml).unwrap().abs() > 0.1);
            grasps += 1;
        }
    }
    assert_eq!(grasps, 11);
}

#[test]
fn equilibria_sensitivity_json_has_no_null_pushed_in_for_table_iii_limit_grasps() {
    for (r1, rph, robj) in [
        ("15.5", "140", "20"),
        ("10.0", "140", "40"),
        ("15.5", "90", "55"),
    ] {
        let sets = cell(r1, rph, robj);
        let mut args = vec!["equilibria", "--sensitivity", "--json"];
        for s in &sets {
            args.extend(["--set", s.as_str()]);
        }
        let v = common::json(&args);
        let f = Design::from_sources(None, &sets).unwrap();
        let grasp = find_equilibria(&f)
            .into_iter()
            .find(|e| e.is_stable_grasp())
            .unwrap();
        let expect = sensitivity(&f, &grasp, true).holding_force.unwrap().inward;
        // The one stable grasp of the paper's model (the general model's power grasps beside
        // it have no sensitivities).
        let e = v["equilibria"]
            .as_array()
            .unwrap()
            .iter()
            .find(|e| e["sensitivity"].is_object())
            .unwrap();
        assert_eq!(e["state"], "limit");
        let hf = &e["sensitivity"]["holding_force"];
        assert!(hf["not_differentiable"].get("in").is_none(), "{hf}");
        for p in PARAMS {
            let got = hf["in"][p.symbol()].as_f64().unwrap_or(f64::NAN);
            let want = expect.get(p).unwrap();
            assert!(
                (got - want).abs() <= 1e-12 * (1.0 + want.abs()),
                "{p}: {got} vs {want}"
            );
        }
    }
}

#[test]
fn sensitivities_match_finite_differences_on_random_designs() {
    let mut rng = ChaCha8Rng::seed_from_u64(125);
    let (mut n, mut designs, mut free) = (Compared::default(), 0, 0);
    while designs < 40 {
        let sets = oracle::designs::paperlike(&mut rng);
        let Some(f) = oracle::designs::build(&sets) else {
            continue;
        };
        let grasps: Vec<_> = find_equilibria(&f)
            .into_iter()
            .filter(|e| e.is_stable_grasp())
            .collect();
        if grasps.is_empty() {
            continue;
        }
        free += grasps.iter().filter(|e| e.state == State::Free).count();
        designs += 1;
        n += check(&f, true);
    }
    eprintln!("compared {n:?} on {designs} designs, {free} free grasps");
    assert!(n.y >= 300, "only {} position derivatives compared", n.y);
    assert!(
        n.force >= 500,
        "only {} holding-force derivatives compared",
        n.force
    );
    // Most random grasps rest against the limit, and pushed in they leave it.
    assert!(
        n.limit_in >= 300,
        "only {} pushed in against the limit",
        n.limit_in
    );
    // The walk's snap rule makes its force jump with p for a few grasps (see `check`).
    assert!(
        n.unusable * 50 <= n.force,
        "{} unusable of {}",
        n.unusable,
        n.force
    );
    assert!(free >= 1, "no free-state grasp among the random designs");
}

#[test]
fn a_spring_grasp_in_the_free_state_has_exact_sensitivities() {
    // Fig. 6: K 70, θ20 0.40, no limit: the stable grasp at 153.6 mm is free (z = (θ1, Y)).
    let f = Design::from_sources(None, &["theta2_ml=none", "K=70", "theta2_0=0.4"]).unwrap();
    let n = check(&f, true);
    assert!(n.y >= 11, "{n:?}");
    let e = find_equilibria(&f)
        .into_iter()
        .find(|e| e.is_stable_grasp())
        .unwrap();
    let s = sensitivity(&f, &e, false);
    assert_eq!(s.skipped.len(), 1);
    assert_eq!(s.skipped[0].0, Param::Theta2Ml);
    // The grasp is free: the limit is absent, and L2 (the phalanx's length) does not move it.
    assert!(s.dy(Param::L2).unwrap().abs() < 1e-12);
}

#[test]
fn every_parameter_is_reported_or_skipped_with_a_reason() {
    let f = Design::default();
    let e = find_equilibria(&f)
        .into_iter()
        .find(|e| e.is_stable_grasp())
        .unwrap();
    let s = sensitivity(&f, &e, true);
    assert_eq!(s.y.len() + s.skipped.len(), PARAMS.len());
    let j = s.to_json();
    for p in PARAMS {
        assert!(j["Y"][p.symbol()].is_number(), "{p}: {j}");
    }
    // r2/r1 keeps r2 and moves r1 = r2 / ratio: dY/dratio = dY/dr1 · (-r1² / r2).
    let chain = s.dy(Param::R1).unwrap() * -(f.r1() * f.r1()) / f.r2();
    assert!((s.dy(Param::Ratio).unwrap() - chain).abs() <= 1e-9 * chain.abs());
    let hf = &j["holding_force"];
    for dir in ["out", "in"] {
        assert!(
            hf[dir].is_object() || hf["not_differentiable"][dir].is_string(),
            "{dir}: {hf}"
        );
    }
}

/// Whether the walk's force peaks where the contact passes from the profile (free or against
/// the limit) to the end corner: the walk's samples within 1 mm before the peak touch the
/// profile, those within 1 mm after it the corner (the sample states are the walk's own).
fn peaks_at_tip(w: &Walk, peak: &Peak) -> bool {
    let sign = match w.direction {
        Direction::Out => 1.0,
        Direction::In => -1.0,
    };
    let near = |lo: f64, hi: f64| {
        w.samples
            .iter()
            .filter(move |s| (lo..hi).contains(&(sign * (s.y - peak.y))))
            .map(|s| s.state)
            .collect::<Vec<_>>()
    };
    let (before, after) = (near(-1.0, -1e-3), near(1e-3, 1.0));
    !before.is_empty()
        && !after.is_empty()
        && before.iter().all(|s| s.on_phalanx())
        && after.iter().all(|s| *s == PathState::Corner)
}

/// d(holding force)/dp by Richardson extrapolation of central differences of the whole
/// computation (equilibrium re-solved, branch re-walked, peak re-found) at steps h and h/2:
/// (4 D(h/2) - D(h)) / 3, whose truncation is O(h⁴). Where the walk's own noise at a kink is ε
/// (|F_Y| times the peak's resolution, [`peak_noise`]) each D(h) errs by ε/h, and the
/// extrapolation by at most (4 · 2ε/h + ε/h) / 3 = 3ε/h: returned with the value.
fn richardson(
    f: &Design,
    e: &Equilibrium,
    p: Param,
    h: f64,
    eps: f64,
    force: &dyn Fn(&Design, &Equilibrium) -> f64,
) -> Option<(f64, f64)> {
    let d1 = quotient(f, e, p, h, force)?;
    let d2 = quotient(f, e, p, 0.5 * h, force)?;
    Some(((4.0 * d2 - d1) / 3.0, 3.0 * eps / h))
}

/// Check the pulled-out holding force's derivatives of every stable grasp of `f` whose force
/// peaks at the tip kink against [`richardson`]; returns how many were compared.
fn check_tip_kinks(f: &Design) -> usize {
    let mut n = 0;
    for e in find_equilibria(f)
        .into_iter()
        .filter(|e| e.is_stable_grasp())
    {
        let out = walk(f, &e, Direction::Out);
        let inward = walk(f, &e, Direction::In);
        let peak = holding_of(f, &out, &inward).out;
        if !peaks_at_tip(&out, &peak) {
            continue;
        }
        let s = sensitivity(f, &e, true);
        let h = s.holding_force.unwrap();
        let ForceSensitivity::Exact(values) = &h.out else {
            panic!("{f:?} at Y = {}: {:?}", e.y, h.out.reason());
        };
        let eps = peak_noise(&out, &peak);
        let force = |g: &Design, q: &Equilibrium| holding_force(g, q).out.force;
        for &(p, exact) in values {
            let Some((fd, noise)) = richardson(f, &e, p, step(f, p, 1e-3), eps, &force) else {
                continue;
            };
            let tol = 1e-5 * (1.0 + exact.abs()) + noise;
            eprintln!(
                "{p}: exact {exact:.6e}, Richardson {fd:.6e}, |diff| {:.1e}, tol {tol:.1e}",
                (exact - fd).abs()
            );
            assert!(
                (exact - fd).abs() <= tol,
                "d(holding force out)/d{p} at the tip kink: exact {exact}, Richardson {fd} (tol {tol}), {f:?} at Y = {}",
                e.y
            );
            n += 1;
        }
    }
    n
}

#[test]
fn the_tip_kink_of_table_iii_cells_matches_richardson_differences() {
    // Table III's cells whose pulled-out force peaks with the end corner touching the object
    // (the contact passing from the distal profile to its end corner, against the limit):
    // Rph 80 / Robj 55, Rph 90 / Robj 40, and Rph 100 (a column the table does not print).
    let mut n = 0;
    for (r1, rph, robj) in [
        ("15.5", "80", "55"),
        ("15.5", "90", "40"),
        ("15.5", "100", "20"),
        ("15.5", "100", "40"),
        ("15.5", "100", "55"),
        ("10.0", "100", "55"),
    ] {
        let sets = cell(r1, rph, robj);
        let f = Design::from_sources(None, &sets).unwrap();
        let m = check_tip_kinks(&f);
        assert!(m >= 12, "{sets:?}: {m} compared");
        n += m;
    }
    assert!(n >= 72, "{n}");
}

#[test]
fn the_tip_kink_of_random_designs_matches_richardson_differences() {
    // Seeded random designs whose pulled-out force peaks at the tip kink, free or against the
    // limit.
    let mut rng = ChaCha8Rng::seed_from_u64(125);
    let (mut designs, mut n, mut tried) = (0, 0, 0);
    while designs < 12 && tried < 2000 {
        tried += 1;
        let sets = oracle::designs::paperlike(&mut rng);
        let Some(f) = oracle::designs::build(&sets) else {
            continue;
        };
        let m = check_tip_kinks(&f);
        if m > 0 {
            designs += 1;
            n += m;
        }
    }
    assert!(designs >= 12, "only {designs} designs peak at the tip kink");
    assert!(n >= 120, "{n}");
}

#[test]
fn equilibria_sensitivity_json_has_no_null_pulled_out_for_the_tip_kink_cells() {
    for (rph, robj) in [("80", "55"), ("90", "40"), ("100", "20"), ("100", "55")] {
        let sets = cell("15.5", rph, robj);
        let mut args = vec!["equilibria", "--sensitivity", "--json"];
        for s in &sets {
            args.extend(["--set", s.as_str()]);
        }
        let v = common::json(&args);
        let e = v["equilibria"]
            .as_array()
            .unwrap()
            .iter()
            .find(|e| e["sensitivity"].is_object())
            .unwrap();
        let hf = &e["sensitivity"]["holding_force"];
        assert!(hf["not_differentiable"].get("out").is_none(), "{hf}");
        for p in PARAMS {
            assert!(hf["out"][p.symbol()].is_number(), "{p}: {hf}");
        }
    }
}
