//! `sweep` on a general design with labelled lines (issue 9, item 5): the four-bar example over
//! `fourbar.a`, plain and with `--series` × `--vary` (every line a design per value, on every
//! core), to show what the variants cost: the designs' equilibria, nothing more. And `map
//! --metric` on a general design (issue 12, item 4): the four-bar's 3 × 3 map over
//! (`phalanx.2.radius`, `phalanx.2.max`), plain and graded by each metric.

use std::hint::black_box;
use std::path::Path;

use criterion::{Criterion, criterion_group, criterion_main};
use stablegrasp::Origin;
use stablegrasp::analyses::map::Metric;
use stablegrasp::general::RawGeneral;
use stablegrasp::general::scan::{
    GeneralMapOptions, GeneralVariant, general_map_metric, general_sweep, general_variants,
    parse_general_range,
};

fn bench(c: &mut Criterion) {
    let path = format!("{}/examples/fourbar.toml", env!("CARGO_MANIFEST_DIR"));
    let raw = RawGeneral::from_file(Path::new(&path)).unwrap();
    let over = parse_general_range(&raw, "--over", "fourbar.a=25:35:5", 50).unwrap();
    let origin = Origin::Program;
    let objects = [(20.0, Origin::Program)];
    let variants = general_variants(
        &raw,
        &["fourbar.c=22".to_string(), "fourbar.b=81".to_string()],
        Some("phalanx.2.max=0.6,0.9"),
        &[],
    )
    .unwrap();
    let mut group = c.benchmark_group("general sweep");
    group.sample_size(10);
    group.bench_function("four-bar, 5 values", |b| {
        b.iter(|| {
            general_sweep(
                black_box(&raw),
                &[GeneralVariant::base()],
                &over,
                &origin,
                &objects,
                &|| {},
            )
        })
    });
    group.bench_function("four-bar, 2 series × 2 --vary values × 5 values", |b| {
        b.iter(|| general_sweep(black_box(&raw), &variants, &over, &origin, &objects, &|| {}))
    });
    group.finish();
}

fn map_metric(c: &mut Criterion) {
    let path = format!("{}/examples/fourbar.toml", env!("CARGO_MANIFEST_DIR"));
    let raw = RawGeneral::from_file(Path::new(&path)).unwrap();
    let opts = GeneralMapOptions {
        x: parse_general_range(&raw, "--x", "phalanx.2.radius=100:180:3", 3).unwrap(),
        y: parse_general_range(&raw, "--y", "phalanx.2.max=0.2:1.2:3", 3).unwrap(),
        origins: [Origin::Program, Origin::Program],
    };
    let mut group = c.benchmark_group("general map --metric");
    group.sample_size(10);
    group.bench_function("four-bar 3 × 3, no metric", |b| {
        b.iter(|| general_map_metric(black_box(&raw), &opts, None, &|| {}))
    });
    for m in Metric::ALL {
        group.bench_function(format!("four-bar 3 × 3, {}", m.name()), |b| {
            b.iter(|| general_map_metric(black_box(&raw), &opts, Some(m), &|| {}))
        });
    }
    group.finish();
}

criterion_group!(benches, bench, map_metric);
criterion_main!(benches);
