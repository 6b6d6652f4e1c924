//! Every equilibrium of general fingers (issue 9): a three-phalanx tendon finger, a four-bar
//! finger, and the paper's Fig. 5 finger through the general path.

use std::hint::black_box;
use std::path::Path;

use criterion::{Criterion, criterion_group, criterion_main};
use stablegrasp::Design;
use stablegrasp::analyses::pullout::PulloutOptions;
use stablegrasp::general::pullout::general_pullout;
use stablegrasp::general::{GeneralDesign, RawGeneral, find_general_equilibria};

fn example(name: &str) -> GeneralDesign {
    let path = format!("{}/examples/{name}.toml", env!("CARGO_MANIFEST_DIR"));
    GeneralDesign::try_from(&RawGeneral::from_file(Path::new(&path)).unwrap()).unwrap()
}

fn bench(c: &mut Criterion) {
    let three = example("three-phalanx");
    let four = example("fourbar");
    let paper = GeneralDesign::from_paper(&Design::default());
    c.bench_function("general/three_phalanx_tendon", |b| {
        b.iter(|| find_general_equilibria(black_box(&three)))
    });
    c.bench_function("general/fourbar", |b| {
        b.iter(|| find_general_equilibria(black_box(&four)))
    });
    c.bench_function("general/paper_fig5", |b| {
        b.iter(|| find_general_equilibria(black_box(&paper)))
    });
    // 1000 samples from 25 to 200 mm (the target: under 20 ms).
    let opts = PulloutOptions {
        from: 25.0,
        to: 200.0,
        step: 0.175,
        reverse: false,
    };
    c.bench_function("general/pullout_three_phalanx_1000", |b| {
        b.iter(|| general_pullout(black_box(&three), black_box(&opts)))
    });
    quality(c);
}

/// The four quality measures (basin, holding force, barrier, stiffness; issue 12) of the stable
/// precision grasp of the three-phalanx finger with its distal bound at 0.3 rad (the shipped
/// file has no stable grasp).
fn quality(c: &mut Criterion) {
    let path = format!("{}/examples/three-phalanx.toml", env!("CARGO_MANIFEST_DIR"));
    let three = GeneralDesign::from_sources(Path::new(&path), &["phalanx.3.max=0.3"]).unwrap();
    let grasp = find_general_equilibria(&three)
        .into_iter()
        .find(stablegrasp::general::quality::is_stable_grasp)
        .expect("a stable grasp");
    c.bench_function("general/quality_three_phalanx", |b| {
        b.iter(|| stablegrasp::general::quality::quality(black_box(&three), black_box(&grasp)))
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
