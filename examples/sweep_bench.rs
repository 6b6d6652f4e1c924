//! The Rust side of `python/bench.py`: the library's time for the design sweep that
//! `stablegrasp.sweep` runs from Python, on the same grid of designs.
//!
//! `cargo run --release --example sweep_bench -- N` sweeps N × N designs (Rph 60-250 mm ×
//! Robj 10-60 mm, θ2ML = 0.78 rad, N = 1000 by default) with
//! [`stablegrasp::analyses::sweep::outcomes`] and prints the best of three wall times (s).

use std::time::Instant;

use stablegrasp::analyses::sweep::outcomes;
use stablegrasp::{Design, Param, RawDesign, Value};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let n: usize = std::env::args().nth(1).map_or(Ok(1000), |a| a.parse())?;
    let mut raw = RawDesign::default();
    raw.set(
        Param::Theta2Ml,
        Value::Number(0.78),
        stablegrasp::Origin::Program,
    );
    let base = Design::try_from(&raw)?;
    let axis = |from: f64, to: f64| -> Vec<f64> {
        (0..n)
            .map(|i| from + (to - from) * i as f64 / (n - 1) as f64)
            .collect()
    };
    let (rph, robj) = (axis(60.0, 250.0), axis(10.0, 60.0));
    // Rph outer, Robj inner: numpy.meshgrid(rph, robj, indexing="ij") raveled.
    let columns = vec![
        (
            Param::Rph,
            rph.iter()
                .flat_map(|&r| std::iter::repeat_n(r, n))
                .collect(),
        ),
        (Param::Robj, rph.iter().flat_map(|_| robj.clone()).collect()),
    ];
    let mut best = f64::INFINITY;
    let mut grasps = 0;
    for _ in 0..3 {
        let start = Instant::now();
        let out = outcomes(&base, &columns, &|| {});
        best = best.min(start.elapsed().as_secs_f64());
        grasps = out.iter().filter(|o| o.stable_y.is_some()).count();
    }
    println!(
        "{} designs, {grasps} stable grasps, best of 3: {best:.3} s",
        n * n
    );
    Ok(())
}
