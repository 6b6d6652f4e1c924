//! Design-space computations (targets: Fig. 11 data at 1,000 Rph × 3 objects < 100 ms; a
//! 1,000 × 1,000 map < 2 s).

use criterion::{Criterion, criterion_group, criterion_main};
use stablegrasp::analyses::limits::{LimitsOptions, default_scan, try_limits};
use stablegrasp::analyses::map::{MapOptions, try_map};
use stablegrasp::numerics::range::GridRange;
use stablegrasp::{Design, Param};

fn bench(c: &mut Criterion) {
    let f = Design::default();
    let fig11 = LimitsOptions {
        param: Param::Theta2Ml,
        scan: default_scan(Param::Theta2Ml, &f),
        over: Param::Rph,
        over_range: GridRange {
            from: 80.0,
            to: 250.0,
            points: 1000,
        },
        objects: vec![20.0, 40.0, 55.0],
        tolerance: 1e-6,
    };
    let mut g = c.benchmark_group("design space");
    g.sample_size(10);
    g.bench_function("Fig. 11 limits, 1000 Rph x 3 objects", |b| {
        b.iter(|| try_limits(std::hint::black_box(&f), &fig11, &|| {}).unwrap())
    });
    let map = MapOptions {
        x: (
            Param::Rph,
            GridRange {
                from: 80.0,
                to: 250.0,
                points: 1000,
            },
        ),
        y: (
            Param::Theta2Ml,
            GridRange {
                from: -0.2,
                to: 1.4,
                points: 1000,
            },
        ),
    };
    g.bench_function("map 1000 x 1000 (Rph, theta2_ml)", |b| {
        b.iter(|| try_map(std::hint::black_box(&f), &map, &|| {}).unwrap())
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
