//! Exact sensitivities of one design's grasp (issue 12, item 5): dY/dp for every parameter
//! alone, and with the holding force's (which walks the branch both ways); a tolerance box.

use criterion::{Criterion, criterion_group, criterion_main};
use stablegrasp::Design;
use stablegrasp::analyses::sensitivity::sensitivity;
use stablegrasp::analyses::tolerance::{Tolerance, tolerance_box};
use stablegrasp::general::quality::is_stable_grasp;
use stablegrasp::general::sensitivity::sensitivity as general_sensitivity;
use stablegrasp::general::{GeneralDesign, find_general_equilibria};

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
    // A general design: the three-phalanx example with its distal bound at 0.3 rad (a precision
    // grasp at 146.9 mm against two bounds), every one of its 22 numeric paths.
    let three =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/three-phalanx.toml");
    let g = GeneralDesign::from_sources(&three, &["phalanx.3.max=0.3"]).unwrap();
    let grasp = find_general_equilibria(&g)
        .into_iter()
        .find(is_stable_grasp)
        .unwrap();
    group.sample_size(20);
    group.bench_function("general dY/dp, 22 paths, three-phalanx grasp", |b| {
        b.iter(|| general_sensitivity(std::hint::black_box(&g), &grasp, false))
    });
    group.sample_size(10);
    group.bench_function(
        "general dY/dp + d(holding force)/dp, three-phalanx grasp",
        |b| b.iter(|| general_sensitivity(std::hint::black_box(&g), &grasp, true)),
    );
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
