//! The Section II.A sweep at 100 x 100 x 100 designs (target: under 1 s), the gripper's
//! equilibrium search and pull-out curve on the default design, and the polar holding force of
//! one gripper grasp (72 directions); for a gripper of general fingers, every equilibrium, the
//! polar holding force of one grasp and the pull-out curve.

use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use stablegrasp::Design;
use stablegrasp::gripper::pullout::{PulloutSpec, pullout};
use stablegrasp::gripper::sweep::{SweepSpec, run_sweep};
use stablegrasp::gripper::{Gripper, find_gripper_equilibria};

fn sweep(c: &mut Criterion) {
    let mut group = c.benchmark_group("gripper sweep");
    group.sample_size(10);
    group.measurement_time(Duration::from_secs(20));
    let spec = SweepSpec::paper(100, 100, 100);
    group.bench_function("Section II.A, 100 x 100 x 100 designs", |b| {
        b.iter(|| run_sweep(std::hint::black_box(&spec)))
    });
    let spec = SweepSpec::paper(8, 9, 7);
    group.bench_function("Section II.A, 8 x 9 x 7 designs", |b| {
        b.iter(|| run_sweep(std::hint::black_box(&spec)))
    });
    group.finish();
}

fn equilibria(c: &mut Criterion) {
    let g = Gripper::symmetric(Design::default());
    c.bench_function("find_gripper_equilibria default (Fig. 5 fingers)", |b| {
        b.iter(|| find_gripper_equilibria(std::hint::black_box(&g)))
    });
    let a = Gripper::from_sources(None, &[] as &[&str], &["r1=12"], &["Rph=90"]).unwrap();
    c.bench_function("find_gripper_equilibria asymmetric (r1, Rph differ)", |b| {
        b.iter(|| find_gripper_equilibria(std::hint::black_box(&a)))
    });
    let spec = PulloutSpec::default_for(&g);
    c.bench_function("pullout default, 1 mm steps", |b| {
        b.iter(|| pullout(std::hint::black_box(&g), &spec))
    });
}

fn quality(c: &mut Criterion) {
    use stablegrasp::gripper::quality::{polar_holding, stiffness};
    let g = Gripper::symmetric(Design::default());
    let grasp = find_gripper_equilibria(&g)
        .into_iter()
        .find(|e| e.is_stable_grasp())
        .unwrap();
    let mut group = c.benchmark_group("gripper quality");
    group.sample_size(20);
    group.bench_function(
        "polar holding force, 72 directions (Fig. 5 fingers, rayon)",
        |b| b.iter(|| polar_holding(std::hint::black_box(&g), &grasp, 72).unwrap()),
    );
    group.bench_function("2x2 stiffness (Fig. 5 fingers)", |b| {
        b.iter(|| stiffness(std::hint::black_box(&grasp)))
    });
    group.finish();
}

/// Every equilibrium of a gripper of two general fingers (issue 9, item 3): the paper's Fig. 5
/// fingers through the general model, and a three-phalanx finger facing a four-bar finger.
fn general(c: &mut Criterion) {
    use stablegrasp::general::GeneralDesign;
    use stablegrasp::gripper::general::{GeneralGripper, find_general_gripper_equilibria};
    let example = |name: &str| {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("examples")
            .join(name);
        GeneralDesign::from_sources(&path, &[] as &[&str]).unwrap()
    };
    let paper = GeneralGripper::from_paper(&Gripper::symmetric(Design::default()));
    let mixed = GeneralGripper::try_new(
        example("three-phalanx.toml"),
        example("fourbar.toml"),
        stablegrasp::error::Origin::Program,
    )
    .unwrap();
    let mut group = c.benchmark_group("general gripper");
    group.sample_size(10);
    group.bench_function("every equilibrium, Fig. 5 fingers (general path)", |b| {
        b.iter(|| find_general_gripper_equilibria(std::hint::black_box(&paper)))
    });
    group.bench_function("every equilibrium, three-phalanx + four-bar", |b| {
        b.iter(|| find_general_gripper_equilibria(std::hint::black_box(&mixed)))
    });
    // The quality of one grasp of the pair: its 2×2 stiffness and 72-direction polar holding
    // force through the relaxed force (the grasp found once, outside the loop).
    {
        use stablegrasp::gripper::model::GripperModel;
        use stablegrasp::gripper::quality::polar_holding_along;
        // The three-phalanx finger's middle joint held at θ2 >= 0.1: a grasp free of the palm.
        let path =
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/three-phalanx.toml");
        let held = GeneralGripper::try_new(
            GeneralDesign::from_sources(&path, &["phalanx.2.min=0.1"]).unwrap(),
            example("fourbar.toml"),
            stablegrasp::error::Origin::Program,
        )
        .unwrap();
        let grasp = held
            .grasps()
            .into_iter()
            .next()
            .expect("a stable grasp")
            .held;
        group.bench_function(
            "polar holding force, 72 directions, three-phalanx + four-bar (rayon)",
            |b| b.iter(|| polar_holding_along(std::hint::black_box(&held), &grasp, 72).unwrap()),
        );
        let spec = mixed.default_pullout();
        group.bench_function("pull-out, three-phalanx + four-bar, 1 mm steps", |b| {
            b.iter(|| pullout(std::hint::black_box(&mixed), &spec))
        });
    }
    group.finish();
}

criterion_group!(benches, sweep, equilibria, quality, general);
criterion_main!(benches);
