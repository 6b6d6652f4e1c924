//! The pull-out experiment (Section II.D): force curves, their equilibria and snaps, checked
//! against the paper's Figs. 7-9 and against the equilibrium solver.

use stablegrasp::analyses::pullout::{PathState, Pullout, PulloutOptions, try_pullout};
use stablegrasp::{Design, find_equilibria};

fn design(sets: &[String]) -> Design {
    Design::from_sources(None, sets).unwrap()
}

fn fig7(robj: f64) -> Design {
    design(&[
        format!("Robj={robj}"),
        "theta2_ml=0.78".into(),
        "Rph=140".into(),
        "r1=15.5".into(),
    ])
}

fn fig8(rph: &str) -> Design {
    let ml = if rph == "inf" { "1.22" } else { "0.78" };
    design(&[format!("Rph={rph}"), format!("theta2_ml={ml}")])
}

fn fig9(rph: &str) -> Design {
    design(&[
        format!("Rph={rph}"),
        "theta2_ml=none".into(),
        "K=55".into(),
        "theta2_0=-0.52".into(),
    ])
}

fn run(f: &Design, reverse: bool) -> Pullout {
    let opts = PulloutOptions {
        reverse,
        ..PulloutOptions::default()
    };
    try_pullout(f, &opts).unwrap()
}

#[test]
fn fig7_two_crossings_unstable_then_stable_at_table_iii() {
    for (robj, table) in [(20.0, 140.2), (40.0, 160.2)] {
        let p = run(&fig7(robj), false);
        assert_eq!(p.crossings.len(), 2, "Robj={robj}: {:?}", p.crossings);
        assert!(
            !p.crossings[0].stable && p.crossings[1].stable,
            "{:?}",
            p.crossings
        );
        assert!(
            (p.crossings[1].y - table).abs() <= 0.5,
            "{:?} vs {table}",
            p.crossings[1]
        );
    }
    // Robj = 55: the stable equilibrium lies beyond the tip; on the phalanx none is stable.
    let p = run(&fig7(55.0), false);
    assert!(p.crossings.iter().all(|c| !c.stable), "{:?}", p.crossings);
    assert!(p.samples.iter().any(|s| s.state == PathState::BeyondTip));
}

#[test]
fn fig9_spring_gives_no_stable_crossing() {
    for rph in ["80", "90", "140", "200", "inf"] {
        let p = run(&fig9(rph), false);
        assert!(
            p.crossings.iter().all(|c| !c.stable),
            "Rph={rph}: {:?}",
            p.crossings
        );
    }
}

#[test]
fn fig4_snap_where_the_paper_sees_theta1_drop() {
    // Fig. 4: "When the position Yobj = 113 mm is reached, θ1 rapidly decreases".
    let p = run(&Design::default(), false);
    assert_eq!(p.snaps.len(), 1, "{:?}", p.snaps);
    let s = p.snaps[0];
    assert!((s.y - 113.0).abs() <= 1.0, "{s:?}");
    assert!(s.theta1_after < s.theta1_before - 0.05, "{s:?}");
}

/// Every crossing is an equilibrium of the solver, within one step, with the same stability.
fn crossings_are_equilibria(f: &Design, p: &Pullout, step: f64) {
    let eqs = find_equilibria(f);
    for c in &p.crossings {
        let hit = eqs.iter().any(|e| {
            (e.y - c.y).abs() <= step
                && e.stable() == c.stable
                && !e.violations.contains(&stablegrasp::Violation::BeyondTip)
        });
        assert!(
            hit,
            "{f:?}: crossing {c:?} matches no equilibrium in {eqs:#?}"
        );
    }
}

#[test]
fn every_crossing_is_a_solver_equilibrium_figs_7_8_9() {
    let mut designs: Vec<Design> = [20.0, 40.0, 55.0].into_iter().map(fig7).collect();
    for rph in ["80", "90", "140", "200", "inf"] {
        designs.push(fig8(rph));
        designs.push(fig9(rph));
    }
    let mut total = 0;
    for f in &designs {
        for reverse in [false, true] {
            let p = run(f, reverse);
            crossings_are_equilibria(f, &p, 0.5);
            total += p.crossings.len();
        }
    }
    assert!(
        total >= 20,
        "the paper's designs hold many crossings, found {total}"
    );
}

#[test]
fn force_is_the_derivative_of_the_energy_along_the_path() {
    for f in [Design::default(), fig9("140"), fig7(40.0)] {
        let opts = PulloutOptions {
            step: 0.05,
            ..PulloutOptions::default()
        };
        let p = try_pullout(&f, &opts).unwrap();
        let mut checked = 0;
        for w in p.samples.windows(3) {
            let [a, b, c] = w else { unreachable!() };
            // Smooth parts only: same state throughout, and clear of a snap (approaching the
            // fold, dθ1/dY diverges and so does the path's curvature).
            let same = a.state == b.state && b.state == c.state && b.state.on_phalanx();
            let jump = p.snaps.iter().any(|s| (s.y - b.y).abs() <= 1.0);
            if !same || jump {
                continue;
            }
            let (Some(ea), Some(ec)) = (a.energy, c.energy) else {
                continue;
            };
            let numeric = (ec - ea) / (c.y - a.y);
            assert!(
                (numeric - b.force).abs() <= 1e-3 * (1.0 + b.force.abs()),
                "Y={}: ∂V/∂Y = {} vs ΔV/ΔY = {numeric}",
                b.y,
                b.force
            );
            checked += 1;
        }
        assert!(checked > 1000, "{checked}");
    }
}

#[test]
fn reverse_run_follows_another_branch() {
    // Pushing the object in, the finger stays against the limit past the forward snap: the
    // free-state equilibrium is approached from the other side, and the snap differs.
    let f = Design::default();
    let fwd = run(&f, false);
    let rev = run(&f, true);
    assert!(rev.samples.first().unwrap().y > rev.samples.last().unwrap().y);
    let stable_rev: Vec<_> = rev.crossings.iter().filter(|c| c.stable).collect();
    assert_eq!(stable_rev.len(), 1);
    assert!((stable_rev[0].y - 140.2).abs() <= 0.5);
    assert_ne!(
        fwd.snaps.iter().map(|s| s.y.to_bits()).collect::<Vec<_>>(),
        rev.snaps.iter().map(|s| s.y.to_bits()).collect::<Vec<_>>(),
        "forward {:?} reverse {:?}",
        fwd.snaps,
        rev.snaps
    );
}

#[test]
fn bad_ranges_are_errors() {
    let f = Design::default();
    for (from, to, step) in [
        (100.0, 50.0, 0.5),
        (50.0, 50.0, 0.5),
        (40.0, 200.0, 0.0),
        (40.0, 200.0, -1.0),
        (40.0, f64::NAN, 1.0),
        (0.0, 1e6, 1e-5),
    ] {
        let opts = PulloutOptions {
            from,
            to,
            step,
            reverse: false,
        };
        assert!(try_pullout(&f, &opts).is_err(), "{opts:?}");
    }
}

#[test]
fn long_steps_do_not_lose_the_object() {
    // With 10 mm steps the previous θ1 may not touch the object at the next Y; the finger then
    // closes onto it again rather than reporting a loss of contact.
    let opts = PulloutOptions {
        step: 10.0,
        ..PulloutOptions::default()
    };
    let p = try_pullout(&fig7(20.0), &opts).unwrap();
    assert!(
        p.samples.iter().all(|s| s.state != PathState::NoContact),
        "{:#?}",
        p.samples
    );
}
