//! Exact sensitivities of one design's grasp (issue 12, item 5): dY/dp for every parameter
//! alone, and with the holding force's (which walks the branch both ways); a tolerance box.

use criterion::{Criterion, criterion_group, criterion_main};
use stablegrasp::Design;
use stablegrasp::analyses::sensitivity::sensitivity;
use stablegrasp::analyses::tolerance::{Tolerance, tolerance_box};

fn bench(c: &mut Criterion) {
    let cases = [
        ("Fig. 5 (limit)", Design::default()),
        (
            "Fig. 6 (free, spring)",
            Design::from_sources(None, &["theta2_ml=none", "K=70", "theta2_0=0.4"]).unwrap(),
        ),
    ];
    let mut group = c.benchmark_group("sensitivity");
    group.sample_size(20);
    for (name, f) in &cases {
        let grasp = stablegrasp::find_equilibria(f)
            .into_iter()
            .find(|e| e.is_stable_grasp())
            .unwrap();
        group.bench_function(format!("dY/dp, 13 parameters, {name}"), |b| {
            b.iter(|| sensitivity(std::hint::black_box(f), &grasp, false))
        });
        group.bench_function(format!("dY/dp + d(holding force)/dp, {name}"), |b| {
            b.iter(|| sensitivity(std::hint::black_box(f), &grasp, true))
        });
    }
    let tols: Vec<Tolerance> = ["L1=0.2", "Rph=2", "L0=0.2"]
        .iter()
        .map(|t| Tolerance::parse(t).unwrap())
        .collect();
    group.sample_size(10);
    group.bench_function(
        "tolerance box, 3 parameters, 8 corners + 64 samples (Fig. 5)",
        |b| b.iter(|| tolerance_box(std::hint::black_box(&cases[0].1), &tols, 64)),
    );
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
