//! Regression tests for issue 14's known defects and for what the oracle of `tests/oracle/`
//! found besides, each on its reproducing design (from the fuzz of `oracle_fuzz.rs`). They
//! are written for the correct behaviour and ignored while the fix is on its way to main.

mod oracle;

use oracle::check::compare;
use oracle::{OState, Params};
use stablegrasp::{Design, State, find_equilibria};

/// A design from `--set` arguments written as one string.
fn design(sets: &str) -> Design {
    let sets: Vec<String> = sets.split_whitespace().map(String::from).collect();
    Design::from_sources(None, &sets).unwrap()
}

/// The solver and the oracle agree on the design: nothing unverified, missed or spurious, and
/// none of the known defects either. A design with Robj within 1e-6 of Rph may instead be
/// refused, with a message naming Robj (issue 14: "solved robustly or refused").
fn agrees(sets: &str) {
    let args: Vec<String> = sets.split_whitespace().map(String::from).collect();
    let f = match Design::from_sources(None, &args) {
        Ok(f) => f,
        Err(e) => {
            let raw = stablegrasp::RawDesign::from_sources(None, &args).unwrap();
            let value = |p: stablegrasp::Param| match raw.get(p).value {
                stablegrasp::Value::Number(x) => x,
                stablegrasp::Value::None => f64::NAN,
            };
            let (rph, robj) = (
                value(stablegrasp::Param::Rph),
                value(stablegrasp::Param::Robj),
            );
            assert!(rph - robj <= 1e-6 * rph, "{sets} refused: {e}");
            assert!(e.to_string().contains("Robj"), "{e}");
            return;
        }
    };
    let o = compare(&f, &find_equilibria(&f));
    assert!(
        o.clean() && o.known.is_empty(),
        "stablegrasp equilibria --set {}\n{o:#?}",
        sets.replace(' ', " --set ")
    );
}

/// Issue 14's reproducer, Robj 3e-7 mm below Rph.
const ISSUE_14_NAN: &str = "L0=26.47241912964672 L1=30.55422649473649 L2=74.89589427521341 \
    r1=14.382587410431944 r2=6.450061512425929 d=2.5934574771807615 Rph=37.447947137606704 \
    theta2_ml=1.2348673278783373 K=0 theta2_0=-0.0732475710070466 Fa=39.572695973936845 \
    Robj=37.4479468376067";

#[test]
fn a_nan_hessian_is_never_stable() {
    // The design is refused now (the object fits the arc); the NaN rule itself is unit-tested
    // in `stability`. Were it accepted, no non-finite Hessian may pass for stable.
    let sets: Vec<String> = ISSUE_14_NAN.split_whitespace().map(String::from).collect();
    let f = match Design::from_sources(None, &sets) {
        Ok(f) => f,
        Err(e) => {
            let msg = e.to_string();
            assert!(
                msg.contains("Robj") && msg.contains("fits the arc"),
                "{msg}"
            );
            return;
        }
    };
    for e in find_equilibria(&f) {
        let finite = e.hessian.matrix.iter().all(|x| x.is_finite());
        if !finite {
            assert!(!e.stable(), "{e:#?}");
            assert!(
                e.violations.iter().any(|v| v.name() == "undetermined"),
                "{e:#?}"
            );
        }
    }
    agrees(ISSUE_14_NAN);
}

/// "The Robj ~ Rph design gives the 1e-6-gap answer or a clear refusal": a saddle at
/// Y = 54.6 mm and the stable grasp against the limit at 64.4 mm, as the oracle finds (the
/// limit's d²V/dY² is Fa r1 / ((Rph - Robj) Y) > 0 in closed form).
#[test]
fn a_robj_next_to_rph_gives_the_wider_gap_answer() {
    let sets: Vec<String> = ISSUE_14_NAN.split_whitespace().map(String::from).collect();
    let Ok(f) = Design::from_sources(None, &sets) else {
        return; // a refusal; its message is the CLI tests' business
    };
    let oracle = Params::of(&f).equilibria();
    let saddle = oracle
        .iter()
        .find(|o| o.state == OState::Free && o.family == 1)
        .unwrap();
    let grasp = oracle
        .iter()
        .find(|o| o.state == OState::Limit && o.family == 1)
        .unwrap();
    assert!((saddle.y - 54.6).abs() < 0.05 && (grasp.y - 64.4).abs() < 0.05);
    assert_eq!(grasp.stable, Some(true));
    let eqs = find_equilibria(&f);
    let at = |y: f64, state: State| {
        eqs.iter()
            .find(|e| e.state == state && (e.y - y).abs() < 1e-6)
    };
    assert!(
        at(saddle.y, State::Free).is_some_and(|e| !e.stable()),
        "{eqs:#?}"
    );
    assert!(
        at(grasp.y, State::Limit).is_some_and(|e| e.is_stable_grasp()),
        "{eqs:#?}"
    );
}

#[test]
fn b_theta2_beyond_pi_is_wrapped_not_dropped() {
    // The oracle's free equilibrium at Y = 92.54 mm, θ2 = -2.854 rad (3.429 rad unwrapped).
    agrees(
        "L0=72.63602287817419 L1=134.6161219532837 L2=193.9617742837529 r1=20.35765939188371 \
         r2=15.088916973540716 d=14.410784971528756 Rph=62.369600997295564 \
         theta2_ml=-0.30465442148245914 K=0.0 theta2_0=0.0 Fa=6.499076827632234 \
         Robj=37.04240814233142",
    );
    // With a spring the wrap must come before the torque balance: the spring acts on θ2 in
    // (-π, π], the documented domain. A stable equilibrium at Y = 71.36 mm, θ2 = -2.198 rad
    // (K = 185 N·mm/rad), which the unwrapped θ2 = 4.085 rad would put elsewhere.
    agrees(
        "L0=34.822409921451445 L1=130.9957741885581 L2=157.00105445498664 \
         r1=28.099040240230245 r2=16.212377564045852 d=0.0 Rph=66.53081712348568 \
         theta2_ml=1.4594039267291725 K=185.18295501853663 theta2_0=-0.36770548516300394 \
         Fa=26.23073732440143 Robj=52.51099125472481",
    );
}

#[test]
fn c_every_equilibrium_of_the_far_family_is_reported() {
    // A limit equilibrium at Y = 92.97 mm and free ones with C = O - (Rph - Robj) x.
    agrees(
        "L0=10.856486128782574 L1=120.02011833455741 L2=146.66991894606767 \
         r1=23.989628709749816 r2=5.8488599793764715 d=4.822110540745738 \
         Rph=39.26320103142311 theta2_ml=-0.777513258607756 K=0.0 theta2_0=0.0 \
         Fa=32.40567876417288 Robj=11.63812666578996",
    );
    // A straight phalanx pointing down (φ = -π/2) at Y = 21.37 mm.
    agrees(
        "L0=46.86569719013919 L1=103.43427888043055 L2=39.216133347413745 \
         r1=26.85228337957976 r2=8.49183101213673 d=16.205649486833675 Rph=inf \
         theta2_ml=-1.0852695154805854 K=295.7769697977987 theta2_0=1.1714325253314066 \
         Fa=13.176034732874589 Robj=3.468607382840537",
    );
}

#[test]
fn d_no_equilibrium_is_dropped() {
    // Robj 5.4e-7 mm below Rph: a stable limit equilibrium at Y = 263.88 mm is dropped.
    agrees(
        "L0=6.75137686243188 L1=27.458958632247416 L2=164.5035653931321 r1=5.466284253602731 \
         r2=4.123084163540564 d=8.889252994488082 Rph=231.31295365579734 \
         theta2_ml=1.0177723302075368 K=150.77150215140858 theta2_0=0.5843745232141564 \
         Fa=30.6929717891726 Robj=231.3129531140344",
    );
}

/// Against the limit (family s = +1) the oracle's d²V/dY² reduces to Fa r1 / ((Rph - Robj) Y):
/// where the contact normal is horizontal θ1'(Y) = 0 and θ1'' = -κ / (g_θ1 + g_φ), and the
/// moment balance about the proximal joint makes -σ (g_θ1 + g_φ) = Y.
fn limit_stiffness_closed_form(f: &Design, y: f64) -> f64 {
    let Params {
        r1, fa, robj, rph, ..
    } = Params::of(f);
    fa * r1 / ((rph.unwrap() - robj) * y)
}

#[test]
fn the_limit_stiffness_matches_its_closed_form_on_ordinary_designs() {
    let mut checked = 0;
    for rph in [60.0, 80.0, 140.0, 200.0, 400.0] {
        for robj in [10.0, 20.0, 40.0, 55.0] {
            for ml in [0.3, 0.78, 1.2] {
                let f = design(&format!("Rph={rph} Robj={robj} theta2_ml={ml}"));
                for e in find_equilibria(&f)
                    .iter()
                    .filter(|e| e.state == State::Limit)
                {
                    let k = limit_stiffness_closed_form(&f, e.y);
                    let got = e.hessian.eigenvalues[0];
                    assert!(
                        (got - k).abs() <= 1e-8 * k.abs(),
                        "Rph={rph} Robj={robj} θ2ML={ml}: {got} vs {k}"
                    );
                    assert!(e.stable());
                    checked += 1;
                }
            }
        }
    }
    assert!(checked > 30, "{checked}");
}

#[test]
fn near_degenerate_limit_stiffness_keeps_its_digits() {
    // Robj 3.5e-4 mm below Rph: the solver's d²V/dY² is 2.5e-5 off its closed form.
    let f = design(
        "L0=80.8720230503391 L1=80.2018697126926 L2=36.23366976523319 r1=14.078381735751792 \
         r2=3.9768771655451096 d=0.0 Rph=211.05509636983416 theta2_ml=0.6792563845067972 \
         K=0.0 theta2_0=0.0 Fa=6.449742422638326 Robj=211.0547508550182",
    );
    let eqs = find_equilibria(&f);
    let lim: Vec<_> = eqs.iter().filter(|e| e.state == State::Limit).collect();
    assert!(!lim.is_empty());
    for e in lim {
        let k = limit_stiffness_closed_form(&f, e.y);
        // The gap itself is known to eps Rph / gap = 1e-10: allow 1e-8.
        assert!(
            (e.hessian.eigenvalues[0] - k).abs() <= 1e-8 * k,
            "{} vs {k}",
            e.hessian.eigenvalues[0]
        );
    }
}

#[test]
fn near_degenerate_limit_grasp_is_stable() {
    // Robj 4.6e-7 mm below Rph: d²V/dY² = Fa r1 / ((Rph - Robj) Y) = 5.0e6 N/mm at
    // Y = 194.97 mm; the solver prints -6.1e5 and "unstable".
    let sets = "L0=75.10136950504574 L1=41.86123283002753 L2=66.73332961841567 \
        r1=17.115660307971066 r2=2.817179912416716 d=19.17534074348151 Rph=168.14654799065383 \
        theta2_ml=0.4491864742757734 K=131.01878984806265 theta2_0=-0.22572194880716623 \
        Fa=26.4817073745169 Robj=168.14654752959873";
    let Ok(f) = Design::from_sources(None, &sets.split_whitespace().collect::<Vec<_>>()) else {
        return agrees(sets); // refused: `agrees` checks the message names Robj
    };
    for e in find_equilibria(&f)
        .iter()
        .filter(|e| e.state == State::Limit)
    {
        assert!(limit_stiffness_closed_form(&f, e.y) > 0.0);
        assert!(e.stable(), "{e:#?}");
    }
    agrees(sets);
}

#[test]
fn a_straight_phalanx_saddle_is_not_neutral() {
    // ∂²V/∂Y² = 0 at a straight phalanx's free equilibrium, so det H = -(∂²V/∂θ1∂Y)² < 0.
    let sets = "L0=67.39289598894428 L1=106.16632333660274 L2=188.32813983550275 \
        r1=11.893301815298791 r2=9.97167555221257 d=7.780951406863606 Rph=inf theta2_ml=none \
        K=252.77823732494633 theta2_0=-0.12573583204116168 Fa=45.30214009088173 \
        Robj=38.42366770391843";
    let f = design(sets);
    let eqs = find_equilibria(&f);
    assert_eq!(eqs.len(), 1);
    let h = &eqs[0].hessian.matrix;
    assert!(h[(0, 0)] * h[(1, 1)] - h[(0, 1)] * h[(1, 0)] < 0.0);
    assert_eq!(
        eqs[0].hessian.stability,
        stablegrasp::finger::stability::Stability::Unstable
    );
}
