//! Analysing measured data (target: 100 runs of 10,000 samples in under 200 ms).
//!
//! The runs are the default design's simulated pull-out force (its model curve, resampled to
//! 10,000 positions between 44 and 200 mm) with Gaussian noise of 0.005 N and cross-talk
//! k = 0.05: the whole analysis (Eq. 17, running median of 5, hysteresis crossings, matching
//! over the runs) in memory, and the same from CSV text (1,000,000 rows).

use std::path::Path;

use criterion::{Criterion, criterion_group, criterion_main};
use stablegrasp::Design;
use stablegrasp::experiment::data::parse_runs;
use stablegrasp::experiment::{
    AnalyzeOptions, Columns, Dataset, Protocol, Run, Skipped, analyze, simulate,
};

const RUNS: usize = 100;
const SAMPLES: usize = 10_000;

fn dataset(f: &Design) -> Dataset {
    let sim = simulate(
        f,
        &Protocol {
            speed: 156.0 / (SAMPLES as f64 - 1.0),
            rate: 1.0,
            noise: 0.005,
            crosstalk: 0.05,
            repetitions: RUNS,
            ..Protocol::default()
        },
    )
    .unwrap();
    let y: Vec<f64> = sim.model.samples.iter().map(|s| s.y).collect();
    assert!(y.len() >= SAMPLES - 1, "{}", y.len());
    let runs = sim
        .readings
        .into_iter()
        .enumerate()
        .map(|(i, force)| Run {
            label: format!("bench#{i}"),
            file: "bench.csv".into(),
            id: Some(i.to_string()),
            y: y.clone(),
            force,
            time: None,
            lines: (0..y.len() as u64).collect(),
        })
        .collect();
    Dataset {
        runs,
        skipped: Skipped::default(),
    }
}

fn bench(c: &mut Criterion) {
    let f = Design::default();
    let data = dataset(&f);
    let samples: usize = data.runs.iter().map(|r| r.y.len()).sum();
    let opts = AnalyzeOptions {
        crosstalk: 0.05,
        ..AnalyzeOptions::default()
    };
    let a = analyze(&f, &data, &opts).unwrap();
    assert_eq!(a.runs.len(), RUNS);
    assert!(a.equilibria.iter().any(|e| e.stable && e.runs() == RUNS));
    let mut text = String::from("run,y,force\n");
    for r in &data.runs {
        for (y, v) in r.y.iter().zip(&r.force) {
            text.push_str(&format!("{},{y},{v}\n", r.id.as_deref().unwrap_or("")));
        }
    }
    let mut group = c.benchmark_group("analyze");
    group.sample_size(10);
    group.bench_function(
        format!("{RUNS} runs x {} samples, in memory", samples / RUNS),
        |b| b.iter(|| analyze(&f, std::hint::black_box(&data), &opts).unwrap()),
    );
    group.bench_function(
        format!("{RUNS} runs x {} samples, from CSV text", samples / RUNS),
        |b| {
            b.iter(|| {
                let d = parse_runs(
                    std::hint::black_box(text.as_bytes()),
                    Path::new("bench.csv"),
                    &Columns::default(),
                )
                .unwrap();
                analyze(&f, &d, &opts).unwrap()
            })
        },
    );
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
