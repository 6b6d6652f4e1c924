//! Finding and classifying every equilibrium of one design (target: < 20 µs for the default).

use criterion::{Criterion, criterion_group, criterion_main};
use stablegrasp::{Design, find_equilibria};

fn bench(c: &mut Criterion) {
    let cases = [
        ("default (Fig. 5: curved + limit)", Design::default()),
        (
            "spring (Fig. 6: curved + spring)",
            Design::from_sources(None, &["theta2_ml=none", "K=70", "theta2_0=0.4"]).unwrap(),
        ),
        (
            "straight + limit",
            Design::from_sources(None, &["Rph=inf", "theta2_ml=1.22"]).unwrap(),
        ),
    ];
    for (name, design) in cases {
        c.bench_function(&format!("find_equilibria {name}"), |b| {
            b.iter(|| find_equilibria(std::hint::black_box(&design)))
        });
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
