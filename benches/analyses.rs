//! Pull-out curves and energy landscapes (targets: 1,000 samples < 5 ms; 500 × 500 grid < 50 ms).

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
}

criterion_group!(benches, bench);
criterion_main!(benches);
