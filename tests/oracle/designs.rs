//! Random designs over realistic and edge ranges, and the command line that reproduces one.

use rand::RngExt;
use stablegrasp::Design;

/// A design's `--set` arguments, KEY=VALUE with every number printed to round-trip exactly.
pub type Sets = Vec<String>;

/// The command line that reproduces a design.
pub fn command(sets: &Sets) -> String {
    let mut s = String::from("stablegrasp equilibria");
    for a in sets {
        s.push_str(" --set ");
        s.push_str(a);
    }
    s
}

/// Build the design of `sets`.
pub fn build(sets: &Sets) -> Option<Design> {
    Design::from_sources(None, sets).ok()
}

fn uniform<R: RngExt>(rng: &mut R, lo: f64, hi: f64) -> f64 {
    lo + (hi - lo) * rng.random::<f64>()
}

/// A random design: Table I's ranges widened, with the edges weighted in: straight phalanges,
/// springs, r2/r1 from 0.1 to 1, Robj close to Rph, very large Rph, no thickness, limits
/// anywhere in (-π, π) and small pulley ratios (contact near the joint).
pub fn random<R: RngExt>(rng: &mut R) -> Sets {
    let l0 = uniform(rng, 5.0, 100.0);
    let l1 = uniform(rng, 20.0, 150.0);
    let l2 = uniform(rng, 10.0, 200.0);
    let r1 = uniform(rng, 2.0, 30.0);
    let ratio = if rng.random::<f64>() < 0.15 {
        uniform(rng, 0.1, 0.15)
    } else {
        uniform(rng, 0.1, 1.0)
    };
    let r2 = r1 * ratio;
    let d = if rng.random::<f64>() < 0.15 {
        0.0
    } else {
        uniform(rng, 0.0, 20.0)
    };
    let u = rng.random::<f64>();
    let (rph, robj) = if u < 0.2 {
        (f64::INFINITY, uniform(rng, 2.0, 80.0))
    } else {
        let rph = if u < 0.25 {
            10f64.powf(uniform(rng, 3.0, 6.0))
        } else {
            uniform(rng, 20.0, 500.0)
        };
        let v = rng.random::<f64>();
        let robj = if v < 0.15 {
            // Close to Rph: a gap from 1e-9 to 1e-1 of Rph (issue 14's reproducer has 8e-9).
            rph * (1.0 - 10f64.powf(uniform(rng, -9.0, -1.0)))
        } else {
            uniform(rng, 0.02, 0.95) * rph.min(120.0)
        };
        (rph, robj)
    };
    let ml = if rng.random::<f64>() < 0.25 {
        None
    } else {
        Some(uniform(rng, -1.5, 2.0))
    };
    let (k, t20) = if rng.random::<f64>() < 0.5 {
        (0.0, 0.0)
    } else {
        (uniform(rng, 0.0, 300.0), uniform(rng, -1.5, 1.5))
    };
    let fa = uniform(rng, 1.0, 50.0);
    settings([l0, l1, l2, r1, r2, d, rph], ml, [k, t20, fa, robj])
}

/// A random design near the paper's (Table I, Figs. 4-6, Table III): L0 = 40, L1 = 80,
/// L2 = 85, Fa = 12.8, r2 = 4.7 and d = 8.5 varied by ±30 %, Rph 60-300 or straight, Robj
/// 10-60, r2/r1 0.15-0.9, a limit in 0-1.3 or none, a spring or none.
pub fn paperlike<R: RngExt>(rng: &mut R) -> Sets {
    let mut vary = |x: f64| x * uniform(rng, 0.7, 1.3);
    let (l0, l1, l2, fa, r2, d) = (
        vary(40.0),
        vary(80.0),
        vary(85.0),
        vary(12.8),
        vary(4.7),
        vary(8.5),
    );
    let r1 = r2 / uniform(rng, 0.15, 0.9);
    let rph = if rng.random::<f64>() < 0.15 {
        f64::INFINITY
    } else {
        uniform(rng, 60.0, 300.0)
    };
    let robj = uniform(rng, 10.0, 60.0_f64.min(0.9 * rph));
    let ml = if rng.random::<f64>() < 0.2 {
        None
    } else {
        Some(uniform(rng, 0.0, 1.3))
    };
    let (k, t20) = if rng.random::<f64>() < 0.6 {
        (0.0, 0.0)
    } else {
        (uniform(rng, 0.0, 150.0), uniform(rng, -0.6, 0.6))
    };
    settings([l0, l1, l2, r1, r2, d, rph], ml, [k, t20, fa, robj])
}

/// The `--set` arguments of a design, every number exactly (`{:?}`), `inf` for a straight
/// phalanx and `none` without a limit.
fn settings(
    [l0, l1, l2, r1, r2, d, rph]: [f64; 7],
    ml: Option<f64>,
    [k, t20, fa, robj]: [f64; 4],
) -> Sets {
    let num = |x: f64| {
        if x.is_infinite() {
            "inf".to_string()
        } else {
            format!("{x:?}")
        }
    };
    vec![
        format!("L0={}", num(l0)),
        format!("L1={}", num(l1)),
        format!("L2={}", num(l2)),
        format!("r1={}", num(r1)),
        format!("r2={}", num(r2)),
        format!("d={}", num(d)),
        format!("Rph={}", num(rph)),
        format!("theta2_ml={}", ml.map_or("none".to_string(), num)),
        format!("K={}", num(k)),
        format!("theta2_0={}", num(t20)),
        format!("Fa={}", num(fa)),
        format!("Robj={}", num(robj)),
    ]
}
