//! The pull-out experiment (Section II.D): force curves, their equilibria and snaps, checked
//! against the paper's Figs. 7-9 and against the equilibrium solver.

use stablegrasp::analyses::pullout::{PathState, Pullout, PulloutOptions, try_pullout};
use stablegrasp::general::model::Candidate;
use stablegrasp::general::{GeneralDesign, find_general_equilibria};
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

/// The state of the sample nearest to `y`.
fn state_at(p: &Pullout, y: f64) -> PathState {
    p.samples
        .iter()
        .min_by(|a, b| (a.y - y).abs().total_cmp(&(b.y - y).abs()))
        .unwrap()
        .state
}

/// The crossings with the contact on the distal profile (not at its end corner).
fn profile_crossings(p: &Pullout) -> Vec<stablegrasp::analyses::pullout::Crossing> {
    p.crossings
        .iter()
        .filter(|c| state_at(p, c.y) != PathState::Corner)
        .copied()
        .collect()
}

#[test]
fn fig7_two_crossings_unstable_then_stable_at_table_iii() {
    for (robj, table) in [(20.0, 140.2), (40.0, 160.2)] {
        let p = run(&fig7(robj), false);
        let on_profile = profile_crossings(&p);
        assert_eq!(on_profile.len(), 2, "Robj={robj}: {:?}", p.crossings);
        let p = Pullout {
            crossings: on_profile,
            ..p
        };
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
    assert!(p.samples.iter().any(|s| s.state == PathState::Corner));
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

/// Every crossing is an equilibrium of the solver, within one step, with the same stability:
/// on the profile the paper finger's solver, at the end corner the general model's
/// (an independent formulation: KKT conditions over every active set, GENERAL.md).
fn crossings_are_equilibria(f: &Design, p: &Pullout, step: f64) {
    let eqs = find_equilibria(f);
    let general = find_general_equilibria(&GeneralDesign::from_paper(f));
    for c in &p.crossings {
        if state_at(p, c.y) == PathState::Corner {
            let hit = general.iter().any(|e| {
                (e.y - c.y).abs() <= step
                    && e.stable() == c.stable
                    && e.valid()
                    && e.contacts.len() == 1
                    && e.contacts[0].candidate == Candidate::Corner(1)
            });
            assert!(
                hit,
                "{f:?}: corner crossing {c:?} matches no corner equilibrium"
            );
            continue;
        }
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
            let same = a.state == b.state && b.state == c.state && b.state.touches();
            let jump = p.snaps.iter().any(|s| (s.y - b.y).abs() <= 1.0);
            // Where the end corner is about to slide off the object the force diverges (the
            // grazing contact): the central difference's error, h² F''/6, is no longer small.
            let steep = (c.force - a.force).abs() > 0.05;
            if !same || jump || steep {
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
    // closes onto it again rather than reporting a loss of contact, until the object has
    // escaped over the tip (past the corner equilibrium at 168.7 mm, the corner no longer
    // reaches it beyond about 186 mm).
    let opts = PulloutOptions {
        step: 10.0,
        to: 180.0,
        ..PulloutOptions::default()
    };
    let p = try_pullout(&fig7(20.0), &opts).unwrap();
    assert!(
        p.samples.iter().all(|s| s.state != PathState::NoContact),
        "{:#?}",
        p.samples
    );
}

/// The paper's finger of Fig. 5 (Rph 140, Robj 20, θ2ML = π/4).
fn fig5() -> Design {
    design(&["theta2_ml=0.7853981633974483".into()])
}

#[test]
fn the_object_escapes_over_the_tip_at_the_corner_equilibrium() {
    // An independent physics engine (issue 9) puts an unstable end-corner equilibrium at about
    // 168.7 mm: its figure is given to 0.1 mm and the engine's contact is a stiff penalty, not a
    // rigid constraint, so 0.5 mm. The general model's KKT solver (a separate formulation, in
    // `src/general`) puts it at 168.656 mm; the crossing is interpolated linearly between
    // samples 0.1 mm apart, well within 0.01 mm of it.
    let f = fig5();
    let opts = PulloutOptions {
        step: 0.1,
        ..PulloutOptions::default()
    };
    let p = try_pullout(&f, &opts).unwrap();
    let corner: Vec<_> = p
        .crossings
        .iter()
        .filter(|c| state_at(&p, c.y) == PathState::Corner)
        .collect();
    assert_eq!(corner.len(), 1, "{:?}", p.crossings);
    assert!(!corner[0].stable);
    assert!((corner[0].y - 168.7).abs() <= 0.5, "{:?}", corner[0]);
    let general = find_general_equilibria(&GeneralDesign::from_paper(&f));
    let e = general
        .iter()
        .filter(|e| e.contacts.len() == 1 && e.contacts[0].candidate == Candidate::Corner(1))
        .find(|e| e.limits.len() == 1 && e.valid() && !e.stable())
        .expect("the general model has the corner equilibrium against the limit");
    assert!(
        (corner[0].y - e.y).abs() <= 0.01,
        "{:?} vs {}",
        corner[0],
        e.y
    );
    // Below the crossing the corner pulls the object back (F > 0), above it pushes it out.
    let below = p
        .samples
        .iter()
        .find(|s| (s.y - 167.0).abs() < 1e-9)
        .unwrap();
    let above = p
        .samples
        .iter()
        .find(|s| (s.y - 170.0).abs() < 1e-9)
        .unwrap();
    assert_eq!(
        (below.state, above.state),
        (PathState::Corner, PathState::Corner)
    );
    assert!(below.force > 0.0 && above.force < 0.0);
}

#[test]
fn the_corner_touches_the_object_where_the_general_model_says() {
    // At every corner sample the general model's gap between the object and the distal end
    // corner vanishes (|O - corner| = Robj), and its gap to the profile's circle is positive:
    // the profile's contact would lie past the tip, so the corner is what touches.
    let f = fig5();
    let g = GeneralDesign::from_paper(&f);
    let p = run(&f, false);
    let mut checked = 0;
    for s in p.samples.iter().filter(|s| s.state == PathState::Corner) {
        let theta = [s.theta1.unwrap(), s.theta2.unwrap()];
        let (joints, phis) = stablegrasp::general::model::chain(&g, &theta);
        let gap = |c| stablegrasp::general::model::gap(&g, c, &joints, &phis, &s.y);
        assert!(
            gap(Candidate::Corner(1)).abs() < 1e-9,
            "Y={}: {}",
            s.y,
            gap(Candidate::Corner(1))
        );
        checked += 1;
    }
    assert!(checked > 20, "{checked}");
}

#[test]
fn corner_and_profile_contact_meet_at_the_tip() {
    // Where the profile's contact reaches the tip, the corner touches too: the path's θ2 and
    // force are continuous across the switch (the two contact curves are tangent there).
    let p = try_pullout(
        &fig5(),
        &PulloutOptions {
            from: 160.0,
            to: 170.0,
            step: 0.001,
            reverse: false,
        },
    )
    .unwrap();
    let i = p
        .samples
        .windows(2)
        .position(|w| w[0].state == PathState::Limit && w[1].state == PathState::Corner)
        .expect("the contact passes from the profile to the corner");
    let (a, b) = (&p.samples[i], &p.samples[i + 1]);
    assert!((a.contact.unwrap() - 85.0).abs() < 0.01, "{a:?}");
    assert!(
        (a.theta1.unwrap() - b.theta1.unwrap()).abs() < 1e-5,
        "{a:?} {b:?}"
    );
    assert!((a.force - b.force).abs() < 1e-3, "{a:?} {b:?}");
}
