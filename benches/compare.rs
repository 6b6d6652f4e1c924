//! `compare` with general designs (issue 12, item 6 for the general fingers of issue 9): the
//! cases of a comparison (every equilibrium, every stable grasp's basin, holding force, barrier
//! and stiffness) of the Fig. 5 finger in both forms, and of the paper-form Fig. 5 finger beside
//! the four-bar example, at the 20 mm object; and the figure's pull-out curves of the latter.

use std::hint::black_box;
use std::path::Path;

use criterion::{Criterion, criterion_group, criterion_main};
use stablegrasp::Design;
use stablegrasp::analyses::compare::{Compared, compare, pullouts};
use stablegrasp::general::GeneralDesign;

fn general(name: &str) -> GeneralDesign {
    let path = format!("{}/examples/{name}", env!("CARGO_MANIFEST_DIR"));
    GeneralDesign::from_sources::<&str>(Path::new(&path), &[]).unwrap()
}

fn bench(c: &mut Criterion) {
    let paper = Compared::Paper(Design::default());
    let fig5 = vec![vec![
        Ok(paper.clone()),
        Ok(Compared::General(general("paper-fig5.toml"))),
    ]];
    let fourbar = vec![vec![
        Ok(paper),
        Ok(Compared::General(general("fourbar.toml"))),
    ]];
    let mut group = c.benchmark_group("compare");
    group.sample_size(10);
    group.bench_function("Fig. 5 in both forms, 1 object", |b| {
        b.iter(|| compare(black_box(&fig5), &|| {}))
    });
    group.bench_function("Fig. 5 and the four-bar finger, 1 object", |b| {
        b.iter(|| compare(black_box(&fourbar), &|| {}))
    });
    let designs: Vec<&Compared> = fourbar[0].iter().map(|d| d.as_ref().unwrap()).collect();
    group.bench_function("pull-out curves of Fig. 5 and the four-bar finger", |b| {
        b.iter(|| pullouts(black_box(&designs), 20.0).unwrap())
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
