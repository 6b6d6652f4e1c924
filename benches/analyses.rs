//! Pull-out curves, energy landscapes and grasp quality (targets: 1,000 samples < 5 ms;
//! 500 × 500 grid < 50 ms; basin + holding force + barrier + stiffness of one grasp < 2 ms; a
//! 200 × 200 map coloured by holding force < 10 s).

use criterion::{Criterion, criterion_group, criterion_main};
use stablegrasp::Design;
use stablegrasp::analyses::landscape::{LandscapeOptions, try_landscape};
use stablegrasp::analyses::pullout::{PulloutOptions, try_pullout};

fn bench(c: &mut Criterion) {
    let f = Design::default();
    let opts = PulloutOptions {
        from: 40.0,
        to: 200.0,
        step: 160.0 / 999.0,
        reverse: false,
    };
    assert_eq!(opts.positions().len(), 1000);
    c.bench_function("pullout 1000 samples (default design)", |b| {
        b.iter(|| try_pullout(std::hint::black_box(&f), &opts).unwrap())
    });
    let grid = LandscapeOptions {
        y_points: 500,
        theta1_points: 500,
        ..LandscapeOptions::default()
    };
    let mut group = c.benchmark_group("landscape");
    group.sample_size(20);
    group.bench_function("500 x 500 grid (default design, rayon)", |b| {
        b.iter(|| try_landscape(std::hint::black_box(&f), &grid, &|_| {}).unwrap())
    });
    group.finish();
    let f5 = Design::from_sources(None, &["theta2_ml=0.7853981633974483"]).unwrap();
    let grasp = stablegrasp::find_equilibria(&f5)
        .into_iter()
        .find(|e| e.is_stable_grasp())
        .unwrap();
    let mut group = c.benchmark_group("quality");
    group.sample_size(10);
    group.bench_function(
        "basin + holding force + barrier + stiffness (Fig. 5)",
        |b| b.iter(|| stablegrasp::analyses::quality::quality(std::hint::black_box(&f5), &grasp)),
    );
    group.bench_function("holding force + barrier + stiffness (Fig. 5)", |b| {
        b.iter(|| {
            let f = std::hint::black_box(&f5);
            (
                stablegrasp::analyses::quality::holding_force(f, &grasp),
                stablegrasp::analyses::quality::barrier(f, &grasp),
                stablegrasp::analyses::quality::stiffness(f, &grasp),
            )
        })
    });
    let map = stablegrasp::analyses::map::MapOptions {
        x: (
            stablegrasp::Param::Rph,
            stablegrasp::numerics::range::GridRange {
                from: 80.0,
                to: 250.0,
                points: 200,
            },
        ),
        y: (
            stablegrasp::Param::Theta2Ml,
            stablegrasp::numerics::range::GridRange {
                from: 0.4,
                to: 1.2,
                points: 200,
            },
        ),
    };
    group.bench_function("200 x 200 map coloured by holding force (rayon)", |b| {
        b.iter(|| {
            stablegrasp::analyses::map::try_map_metric(
                std::hint::black_box(&f),
                &map,
                Some(stablegrasp::analyses::map::Metric::HoldingForce),
                &|| {},
            )
            .unwrap()
        })
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
