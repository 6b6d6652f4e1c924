//! Measured pull-out data (Section II.D): the reader, the crossings, the statistics and the
//! cross-talk correction on hand-made data with known answers; the simulated protocol against
//! the model's equilibria (an independent solver), with noise and cross-talk.

use std::path::Path;

use stablegrasp::experiment::analysis::Window;
use stablegrasp::experiment::data::parse_runs;
use stablegrasp::experiment::plan::paper_plan;
use stablegrasp::experiment::simulate::default_start;
use stablegrasp::experiment::{
    Analysis, AnalyzeOptions, Columns, Dataset, Protocol, SimulatedExperiment, analyze,
    correct_crosstalk, crosstalk_reading, lateral_force, simulate,
};
use stablegrasp::{Design, RawDesign, find_equilibria};

fn design(sets: &[&str]) -> Design {
    Design::from_sources(None, sets).unwrap()
}

fn parse(text: &str) -> Dataset {
    parse_runs(text.as_bytes(), Path::new("hand.csv"), &Columns::default()).unwrap()
}

/// No smoothing, a small band: hand-made data is analysed as written.
fn raw_opts() -> AnalyzeOptions {
    AnalyzeOptions {
        smooth: 0,
        precision: 0.2,
        ..AnalyzeOptions::default()
    }
}

fn run_of(ys: &[f64], fs: &[f64]) -> String {
    let mut s = String::from("y,force\n");
    for (y, f) in ys.iter().zip(fs) {
        s.push_str(&format!("{y},{f}\n"));
    }
    s
}

/// The crossings (y, stable) of one hand-made run.
fn crossings(ys: &[f64], fs: &[f64], opts: &AnalyzeOptions) -> Vec<(f64, bool)> {
    let a = analyze(&Design::default(), &parse(&run_of(ys, fs)), opts).unwrap();
    a.runs[0]
        .crossings
        .iter()
        .map(|c| (c.y, c.stable))
        .collect()
}

fn ys(n: usize) -> Vec<f64> {
    (0..n).map(|i| 100.0 + i as f64).collect()
}

#[test]
fn crossing_exactly_at_a_sample_is_reported_once() {
    let c = crossings(&ys(5), &[-2.0, -1.0, 0.0, 1.0, 2.0], &raw_opts());
    assert_eq!(c, [(102.0, true)]);
    let c = crossings(&ys(5), &[2.0, 1.0, 0.0, -1.0, -2.0], &raw_opts());
    assert_eq!(c, [(102.0, false)]);
}

#[test]
fn crossings_in_the_first_and_last_intervals() {
    // Between the first two samples: -1 → 1 vanishes at 100.5.
    let c = crossings(&ys(4), &[-1.0, 1.0, 2.0, 3.0], &raw_opts());
    assert_eq!(c.len(), 1);
    assert!((c[0].0 - 100.5).abs() < 1e-12 && c[0].1);
    // Between the last two: 1 → -3 vanishes a quarter of the way, at 102.25.
    let c = crossings(&ys(4), &[3.0, 2.0, 1.0, -3.0], &raw_opts());
    assert_eq!(c.len(), 1);
    assert!((c[0].0 - 102.25).abs() < 1e-12 && !c[0].1);
    // A run that starts or ends on zero shows no sign change there: no crossing (the sensor
    // reads zero before contact and after the object has left the finger).
    assert!(crossings(&ys(3), &[0.0, 1.0, 2.0], &raw_opts()).is_empty());
    assert!(crossings(&ys(3), &[2.0, 1.0, 0.0], &raw_opts()).is_empty());
}

#[test]
fn flat_segment_at_zero_is_one_crossing_at_its_middle() {
    let c = crossings(&ys(6), &[-1.0, 0.0, 0.0, 0.0, 0.0, 1.0], &raw_opts());
    assert_eq!(c, [(102.5, true)]);
    // Touching zero and going back is no crossing.
    assert!(crossings(&ys(5), &[1.0, 0.0, 0.0, 0.0, 1.0], &raw_opts()).is_empty());
}

#[test]
fn noise_crossing_three_times_within_the_band_is_one_crossing() {
    let f = [-1.0, -0.5, -0.05, 0.04, -0.03, 0.06, 0.5, 1.0];
    let c = crossings(&ys(8), &f, &raw_opts());
    assert_eq!(c.len(), 1, "{c:?}");
    assert!(c[0].1);
    // Its three zeros lie in (102, 103), (103, 104), (104, 105): reported between them.
    assert!(c[0].0 > 102.0 && c[0].0 < 105.0, "{c:?}");
    let first = 102.0 + 0.05 / 0.09;
    let last = 104.0 + 0.03 / 0.09;
    assert!((c[0].0 - 0.5 * (first + last)).abs() < 1e-12);
    // Without hysteresis each sign change counts.
    let none = AnalyzeOptions {
        precision: 0.0,
        ..raw_opts()
    };
    assert_eq!(crossings(&ys(8), &f, &none).len(), 3);
}

#[test]
fn smoothing_removes_a_spike_but_keeps_a_monotonic_crossing() {
    let f = [1.0, 0.9, -0.9, 0.8, 0.7, 0.6, 0.4, 0.2, -0.2, -0.4];
    let smooth = AnalyzeOptions {
        smooth: 3,
        ..raw_opts()
    };
    // Raw, the spike gives two extra crossings; the median removes it. The real crossing at
    // 107.5 (monotonic around it) does not move.
    assert_eq!(crossings(&ys(10), &f, &raw_opts()).len(), 3);
    let c = crossings(&ys(10), &f, &smooth);
    assert_eq!(c.len(), 1, "{c:?}");
    assert!((c[0].0 - 107.5).abs() < 1e-12 && !c[0].1);
}

#[test]
fn runs_without_crossing_and_statistics_over_repetitions() {
    let text = "run,y,force\n\
                a,9,-1\na,11,1\n\
                b,9.2,-1\nb,11.2,1\n\
                c,9.4,-1\nc,11.4,1\n\
                d,9,1\nd,11,2\n";
    let a = analyze(&Design::default(), &parse(text), &raw_opts()).unwrap();
    assert_eq!(a.runs.len(), 4);
    assert!(a.runs[3].crossings.is_empty());
    assert_eq!(a.equilibria.len(), 1);
    let e = &a.equilibria[0];
    assert_eq!(e.runs(), 3);
    assert!(e.stable);
    assert!((e.y_mean - 10.2).abs() < 1e-12, "{e:?}");
    assert!((e.y_std.unwrap() - 0.2).abs() < 1e-12, "{e:?}");
    // Only one run: no standard deviation.
    let one = analyze(
        &Design::default(),
        &parse("y,force\n9,-1\n11,1\n"),
        &raw_opts(),
    )
    .unwrap();
    assert_eq!(one.equilibria[0].y_std, None);
}

#[test]
fn crossings_far_apart_or_of_other_stability_are_other_equilibria() {
    let text = "run,y,force\n1,0,1\n1,2,-1\n1,4,1\n2,0.5,1\n2,2.5,-1\n2,4.5,1\n3,20,-1\n3,22,1\n";
    let a = analyze(&Design::default(), &parse(text), &raw_opts()).unwrap();
    let got: Vec<(f64, bool, usize)> = a
        .equilibria
        .iter()
        .map(|e| ((e.y_mean * 1e9).round() / 1e9, e.stable, e.runs()))
        .collect();
    assert_eq!(got, [(1.25, false, 2), (3.25, true, 2), (21.0, true, 1)]);
    assert_eq!(a.runs[2].crossings[0].equilibrium, 2);
}

#[test]
fn columns_in_another_order_give_the_same_analysis() {
    let a = "run,t,y,force\n1,0,100,-1\n1,1,101,-0.5\n1,2,102,0.5\n1,3,103,1\n";
    let b = "Force [N],y (mm),t,RUN\n-1,100,0,1\n-0.5,101,1,1\n0.5,102,2,1\n1,103,3,1\n";
    let (a, b) = (parse(a), parse(b));
    assert_eq!(a.runs[0].y, b.runs[0].y);
    assert_eq!(a.runs[0].force, b.runs[0].force);
    assert_eq!(b.runs[0].id.as_deref(), Some("1"));
    let (x, y) = (
        analyze(&Design::default(), &a, &raw_opts()).unwrap(),
        analyze(&Design::default(), &b, &raw_opts()).unwrap(),
    );
    assert_eq!(x.equilibria, y.equilibria);
    assert_eq!(x.runs[0].speed, Some(1.0));
    // Explicit names.
    let c = parse_runs(
        b"pos,f,rep\n100,-1,x\n101,1,x\n",
        Path::new("c.csv"),
        &Columns {
            position: "pos".into(),
            force: "f".into(),
            run: Some("rep".into()),
            time: None,
        },
    )
    .unwrap();
    assert_eq!(c.runs[0].label, "c.csv#x");
}

#[test]
fn window_negate_direction_and_merged_positions() {
    let f = [-1.0, 1.0, 2.0, 1.0, -1.0, -2.0];
    let windowed = AnalyzeOptions {
        window: Some(Window {
            from: 102.0,
            to: 110.0,
        }),
        ..raw_opts()
    };
    assert_eq!(crossings(&ys(6), &f, &windowed), [(103.5, false)]);
    let negated = AnalyzeOptions {
        negate: true,
        ..raw_opts()
    };
    assert_eq!(
        crossings(&ys(6), &f, &negated),
        [(100.5, false), (103.5, true)]
    );
    // A push-in run (decreasing Y): stability is still the slope along increasing Y.
    let a = analyze(
        &Design::default(),
        &parse("y,force\n103,1\n102,0.5\n101,-0.5\n100,-1\n"),
        &raw_opts(),
    )
    .unwrap();
    assert_eq!(a.runs[0].crossings.len(), 1);
    assert!(a.runs[0].crossings[0].stable && (a.runs[0].crossings[0].y - 101.5).abs() < 1e-12);
    // A stage at rest: equal positions merge into their mean.
    let a = analyze(
        &Design::default(),
        &parse("y,force\n100,-1\n100,-3\n101,1\n"),
        &raw_opts(),
    )
    .unwrap();
    assert_eq!(a.runs[0].y, [100.0, 101.0]);
    assert_eq!(a.runs[0].force, [-2.0, 1.0]);
    assert_eq!(a.runs[0].merged, 1);
}

#[test]
fn bad_input_names_file_line_column_and_run() {
    let err = |text: &str| {
        parse_runs(text.as_bytes(), Path::new("bad.csv"), &Columns::default())
            .unwrap_err()
            .to_string()
    };
    let e = err("y,f\n1,2\n");
    assert!(e.contains("bad.csv:1") && e.contains("`force`") && e.contains("--force-col"));
    let e = err("y,force\n1,2\n2,3 N\n");
    assert!(
        e.contains("bad.csv:3:2") && e.contains("`3 N` is not a number"),
        "{e}"
    );
    let e = err("t,y,force\n0,1,2\n0.05,x,3\n");
    assert!(e.contains("bad.csv:3:2") && e.contains("column `y`"), "{e}");
    assert!(err("").contains("empty"));
    assert!(err("\n\n").contains("empty"));
    assert!(err("# only a comment\n").contains("no header"));
    let e = err("y,force,run\n1,0,r1\n2,0,r1\n3,0,r2\n1.5,0,r1\n");
    assert!(e.contains("bad.csv:5") && e.contains("run `r1`"), "{e}");
    assert!(e.contains("monotonic"), "{e}");
    let e = err("y,force\nNaN,1\n,2\n");
    assert!(e.contains("every row was skipped"), "{e}");
    let e = parse_runs(
        b"y,force\n1,2\n",
        Path::new("bad.csv"),
        &Columns {
            run: Some("rep".into()),
            ..Columns::default()
        },
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("`rep`") && e.contains("--run-col"), "{e}");
}

#[test]
fn nan_and_blank_lines_are_skipped_and_counted() {
    let text = "# recorded 2024\ny,force\n100,-1\n101,nan\n\n102,NaN\n103,\n104,1\n105,inf\n";
    let d = parse(text);
    assert_eq!(d.runs[0].y, [100.0, 104.0]);
    assert_eq!(d.skipped.total(), 6);
    assert_eq!(
        (d.skipped.blank, d.skipped.comment, d.skipped.missing),
        (1, 1, 4)
    );
    let a = analyze(&Design::default(), &d, &raw_opts()).unwrap();
    assert_eq!(a.to_json().skipped_lines, 6);
}

#[test]
fn eq17_correction_inverts_the_reading_exactly() {
    let f = Design::default();
    for k in [-0.1, 0.0, 0.01, 0.05, 0.3] {
        for y in [45.0, 100.0, 160.0] {
            for fy in [-2.0, 0.0, 0.3, 5.0] {
                let reading = crosstalk_reading(&f, k, y, fy);
                let back = correct_crosstalk(&f, k, y, reading).unwrap();
                assert!((back - fy).abs() < 1e-12, "k={k} y={y} fy={fy}: {back}");
            }
        }
    }
    // Y = k L0: the reading no longer depends on Fobj,y.
    assert_eq!(correct_crosstalk(&f, 2.0, 80.0, 1.0), None);
}

#[test]
fn eq17_matches_the_contact_force_at_the_model_equilibria() {
    // At an equilibrium the contact normal is horizontal (Eq. 9), so Fobj,x is the contact
    // force F2 of Eqs. 14/16, which the solver computes independently of Eq. 17.
    for sets in [
        vec![],
        vec!["Robj=40", "theta2_ml=0.78"],
        vec!["Rph=80", "Robj=55", "theta2_ml=0.78"],
        vec!["K=70", "theta2_0=0.40", "theta2_ml=none"],
    ] {
        let f = design(&sets);
        let eqs = find_equilibria(&f);
        assert!(!eqs.is_empty());
        for e in eqs.iter().filter(|e| e.valid()) {
            let fx = lateral_force(&f, e.y, 0.0);
            assert!(
                (fx - e.contact_force).abs() < 1e-6 * fx,
                "{sets:?} at {}: Eq. 17 {fx} vs F2 {}",
                e.y,
                e.contact_force
            );
        }
    }
}

#[test]
fn the_protocol_positions_start_noise_and_seed() {
    let f = Design::default();
    let p = Protocol {
        noise: 0.01,
        seed: 7,
        ..Protocol::default()
    };
    let s = simulate(&f, &p).unwrap();
    assert_eq!(s.readings.len(), 3);
    let y0 = s.model.samples[0].y;
    assert_eq!(y0, 44.0);
    for (i, (smp, t)) in s.model.samples.iter().zip(&s.time).enumerate() {
        assert!((smp.y - (44.0 + 15.7 * t)).abs() < 1e-9);
        assert!((t - i as f64 / 20.0).abs() < 1e-12);
    }
    assert!(s.model.samples.last().unwrap().y <= 200.0);
    // The noise: zero mean, the given standard deviation (600 samples: within 10 %).
    let residuals: Vec<f64> = s
        .readings
        .iter()
        .flat_map(|r| r.iter().zip(&s.model.samples).map(|(x, m)| x - m.force))
        .collect();
    let n = residuals.len() as f64;
    let mean = residuals.iter().sum::<f64>() / n;
    let sd = (residuals.iter().map(|r| (r - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
    assert!(mean.abs() < 3.0 * 0.01 / n.sqrt(), "{mean}");
    assert!((sd - 0.01).abs() < 0.001, "{sd}");
    // Reproducible for a seed, different for another.
    assert_eq!(simulate(&f, &p).unwrap(), s);
    let other = simulate(&f, &Protocol { seed: 8, ..p }).unwrap();
    assert_ne!(other.readings, s.readings);
    // Large objects start at 60 mm.
    assert_eq!(default_start(&design(&["Robj=55"])), 60.0);
    assert_eq!(default_start(&design(&["Robj=40"])), 44.0);
    // Cross-talk: the reading is Fobj,y + k Fobj,x.
    let k = simulate(
        &f,
        &Protocol {
            crosstalk: 0.05,
            repetitions: 1,
            ..Protocol::default()
        },
    )
    .unwrap();
    // (Once the object has escaped over the tip the finger no longer touches it: 0 N.)
    let touching = k.model.samples.iter().filter(|m| m.state.touches());
    for (r, m) in k.readings[0].iter().zip(touching) {
        let want = m.force + 0.05 * (12.8 * 15.5 - m.force * 40.0) / m.y;
        assert!((r - want).abs() < 1e-12);
    }
}

fn csv_of(s: &SimulatedExperiment) -> Dataset {
    let mut out = Vec::new();
    s.write_csv(&mut out).unwrap();
    parse_runs(&out, Path::new("sim.csv"), &Columns::default()).unwrap()
}

/// Simulate, write CSV, read it back, analyse.
fn round_trip(f: &Design, p: &Protocol, k: Option<f64>) -> (SimulatedExperiment, Analysis) {
    let s = simulate(f, p).unwrap();
    let opts = AnalyzeOptions {
        crosstalk: k.unwrap_or(0.0),
        window: s.window,
        compare: true,
        ..AnalyzeOptions::default()
    };
    let a = analyze(f, &csv_of(&s), &opts).unwrap();
    (s, a)
}

/// Every measured equilibrium lies within `tol` of a valid model equilibrium of the same
/// stability, found by the independent solver — or is an unstable crossing at a snap of the
/// model's path (the force jumps through zero there; see the README). Every crossing of the
/// model's path at least 3 mm inside the window is measured (at the window's end the force
/// may not leave the hysteresis band before the record ends). Returns how many were checked.
fn agrees_with_model(f: &Design, s: &SimulatedExperiment, a: &Analysis, tol: f64) -> usize {
    let eqs: Vec<_> = find_equilibria(f)
        .into_iter()
        .filter(|e| e.valid())
        .collect();
    let runs = a.runs.len();
    let window = s.window.unwrap();
    let inside = |y: f64| y >= window.from + 3.0 && y <= window.to - 3.0;
    for m in &a.equilibria {
        if inside(m.y_mean) {
            assert_eq!(m.runs(), runs, "{f:?}: {m:?} not in every run");
        }
        let near = eqs
            .iter()
            .any(|e| e.stable() == m.stable && (e.y - m.y_mean).abs() <= tol);
        let at_snap = !m.stable && s.model.snaps.iter().any(|n| (n.y - m.y_mean).abs() <= tol);
        assert!(near || at_snap, "{f:?}: {m:?} vs {eqs:#?}");
    }
    // A crossing can be confirmed only if the force leaves the hysteresis band on both sides
    // before the neighbouring crossing: the end corner can end a branch with a tiny excursion
    // (Rph 200, Robj 20: 0.031 N between the grasp at 157.9 mm and the escape at 163.5 mm).
    let ys: Vec<f64> = s.model.crossings.iter().map(|c| c.y).collect();
    let excursion = |a: f64, b: f64| {
        s.model
            .samples
            .iter()
            .filter(|m| m.y > a && m.y < b)
            .map(|m| m.force.abs())
            .fold(0.0, f64::max)
    };
    let resolvable = |c: &&stablegrasp::analyses::pullout::Crossing| {
        let k = ys.iter().position(|y| *y == c.y).unwrap();
        let before = if k == 0 { f64::NEG_INFINITY } else { ys[k - 1] };
        let after = ys.get(k + 1).copied().unwrap_or(f64::INFINITY);
        let band = 2.0 * stablegrasp::experiment::analysis::DEFAULT_PRECISION;
        excursion(before, c.y) > band && excursion(c.y, after) > band
    };
    for c in s
        .model
        .crossings
        .iter()
        .filter(|c| inside(c.y))
        .filter(resolvable)
    {
        assert!(
            a.equilibria
                .iter()
                .any(|m| m.stable == c.stable && (m.y_mean - c.y).abs() <= tol),
            "{f:?}: model crossing {c:?} not measured: {:?}",
            a.equilibria
        );
    }
    a.equilibria.len()
}

#[test]
fn noisy_simulated_data_with_crosstalk_recovers_the_model_equilibria_within_1_mm() {
    let p = Protocol {
        noise: 0.005,
        crosstalk: 0.05,
        seed: 2024,
        ..Protocol::default()
    };
    let mut checked = 0;
    for e in paper_plan(&RawDesign::default()).unwrap() {
        let (s, a) = round_trip(&e.design, &p, Some(0.05));
        checked += agrees_with_model(&e.design, &s, &a, 1.0);
    }
    assert!(checked >= 50, "only {checked} equilibria in the plan");
    // The stable ones of Table III, one by one, with the right stability.
    let f = design(&["Robj=40", "theta2_ml=0.78"]);
    let (_, a) = round_trip(&f, &p, Some(0.05));
    let stable: Vec<_> = a.equilibria.iter().filter(|e| e.stable).collect();
    assert_eq!(stable.len(), 1);
    assert!((stable[0].y_mean - 159.88).abs() < 1.0, "{stable:?}");
    assert!(
        stable[0].y_std.unwrap() < 0.58,
        "the paper's spread: {stable:?}"
    );
}

#[test]
fn omitting_the_crosstalk_correction_shifts_the_stable_equilibrium() {
    // k = 0.05: the sensor adds 0.05 Fobj,x = 0.05 Fa r1 / Y ≈ 0.07 N at 140 mm; on the
    // limit's shallow slope (0.012 N/mm) that moves the stable grasp by about 6 mm toward
    // the palm.
    let p = Protocol {
        noise: 0.005,
        crosstalk: 0.05,
        ..Protocol::default()
    };
    let f = Design::default();
    let model = find_equilibria(&f)
        .into_iter()
        .find(|e| e.is_stable_grasp())
        .unwrap()
        .y;
    let stable = |a: &Analysis| {
        a.equilibria
            .iter()
            .find(|e| e.stable)
            .map(|e| e.y_mean)
            .unwrap()
    };
    let (_, with) = round_trip(&f, &p, Some(0.05));
    let (_, without) = round_trip(&f, &p, None);
    let (ew, eo) = (stable(&with) - model, stable(&without) - model);
    eprintln!(
        "stable equilibrium {model:.2} mm: corrected error {ew:+.2} mm, uncorrected {eo:+.2} mm; RMS {:.3} / {:.3} N",
        with.runs[0].rms.unwrap(),
        without.runs[0].rms.unwrap()
    );
    assert!(ew.abs() < 1.0, "corrected: {ew}");
    assert!(eo < -4.0 && eo > -8.0, "uncorrected: {eo}");
    // The predicted shift: the offset divided by the slope at the equilibrium.
    let slope = {
        let e = find_equilibria(&f)
            .into_iter()
            .find(|e| e.stable())
            .unwrap();
        e.hessian.eigenvalues[0]
    };
    let offset = 0.05 * lateral_force(&f, model, 0.0);
    assert!(
        (eo + offset / slope).abs() < 1.5,
        "{eo} vs {}",
        -offset / slope
    );
    // Uncorrected, the force curve is off by about that offset everywhere.
    let rms = without.runs[0].rms.unwrap();
    assert!(rms > 0.05 && rms < 0.12, "{rms}");
    assert!(with.runs[0].rms.unwrap() < 0.01);
}

/// Mean absolute error (mm) of the stable equilibrium over `seeds` simulated experiments.
fn stable_error(f: &Design, noise: f64, seeds: u64) -> f64 {
    let model = find_equilibria(f)
        .into_iter()
        .find(|e| e.is_stable_grasp())
        .unwrap()
        .y;
    let mut sum = 0.0;
    for seed in 0..seeds {
        let p = Protocol {
            noise,
            seed,
            ..Protocol::default()
        };
        let s = simulate(f, &p).unwrap();
        let opts = AnalyzeOptions {
            // The band scales with the noise, as a lab would set it.
            precision: (6.0 * noise).max(0.03),
            window: s.window,
            ..AnalyzeOptions::default()
        };
        let a = analyze(f, &csv_of(&s), &opts).unwrap();
        let y = a
            .equilibria
            .iter()
            .filter(|e| e.stable)
            .min_by(|a, b| {
                (a.y_mean - model)
                    .abs()
                    .total_cmp(&(b.y_mean - model).abs())
            })
            .map_or(f64::INFINITY, |e| e.y_mean);
        sum += (y - model).abs();
    }
    sum / seeds as f64
}

#[test]
fn the_error_grows_with_the_noise() {
    let f = Design::default();
    let errors: Vec<f64> = [0.001, 0.005, 0.02, 0.05]
        .iter()
        .map(|&n| stable_error(&f, n, 8))
        .collect();
    eprintln!(
        "mean |error| of the stable equilibrium for noise 0.001, 0.005, 0.02, 0.05 N: {errors:?} mm"
    );
    for w in errors.windows(2) {
        assert!(w[0] < w[1], "{errors:?}");
    }
    assert!(errors[0] < 0.15, "{errors:?}");
    assert!(errors[1] < 0.6, "{errors:?}");
    assert!(errors[3] > 1.0, "{errors:?}");
}

#[test]
fn the_paper_plan_has_60_plus_30_experiments() {
    let plan = paper_plan(&RawDesign::default()).unwrap();
    assert_eq!(plan.len(), 90);
    let count = |s: &str| plan.iter().filter(|e| e.series == s).count();
    assert_eq!(
        (count("limit"), count("curved"), count("spring")),
        (30, 30, 30)
    );
    let mut files: Vec<&str> = plan.iter().map(|e| e.file.as_str()).collect();
    files.sort();
    files.dedup();
    assert_eq!(files.len(), 90);
    for e in &plan {
        let d = &e.design;
        assert!([10.0, 15.5].contains(&d.r1()));
        assert!([20.0, 40.0, 55.0].contains(&d.robj()));
        match e.series.as_str() {
            "limit" => {
                let ml = if d.value(stablegrasp::Param::Rph).to_string() == "inf" {
                    1.22
                } else {
                    0.78
                };
                assert_eq!(d.limit(), Some(ml));
                assert_eq!(d.k(), 0.0);
            }
            "curved" => assert_eq!((d.limit(), d.k()), (None, 0.0)),
            _ => assert_eq!((d.limit(), d.k(), d.theta2_0()), (None, 55.0, -0.52)),
        }
    }
}

mod chunked_parsing {
    use std::path::Path;

    use proptest::prelude::*;
    use stablegrasp::experiment::Columns;
    use stablegrasp::experiment::data::parse_runs_in;

    /// A file of interleaved runs with blank lines, comments and missing values, one row per
    /// entry of `rows`: (kind, run, value).
    fn text(rows: &[(u8, u8, u16)], bad_at: Option<usize>) -> String {
        let mut s = String::from("# measured\nrun,y,force\n");
        let mut y = [0.0f64; 3];
        for (i, &(kind, run, v)) in rows.iter().enumerate() {
            let r = (run % 3) as usize;
            if bad_at == Some(i) {
                s.push_str(&format!("{r},{},oops\n", y[r]));
                continue;
            }
            match kind % 8 {
                0 => s.push('\n'),
                1 => s.push_str("# a comment\n"),
                2 => s.push_str(&format!("{r},,{}\n", v as f64 / 100.0)),
                _ => {
                    y[r] += 0.25 + (v % 7) as f64 / 10.0;
                    s.push_str(&format!("{r},{},{}\n", y[r], (v as f64 - 30000.0) / 1000.0));
                }
            }
        }
        s
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(200))]

        /// Parsing in pieces gives the same runs, skipped lines and errors as parsing at once.
        #[test]
        fn pieces_change_nothing(
            rows in prop::collection::vec((any::<u8>(), any::<u8>(), any::<u16>()), 1..400),
            chunks in 2..9usize,
            bad in prop::option::of(0..400usize),
        ) {
            let t = text(&rows, bad.filter(|b| *b < rows.len()));
            let path = Path::new("m.csv");
            let one = parse_runs_in(t.as_bytes(), path, &Columns::default(), 1);
            let many = parse_runs_in(t.as_bytes(), path, &Columns::default(), chunks);
            match (one, many) {
                (Ok(a), Ok(b)) => prop_assert_eq!(a, b),
                (Err(a), Err(b)) => prop_assert_eq!(a.to_string(), b.to_string()),
                (a, b) => prop_assert!(false, "{a:?} vs {b:?}"),
            }
        }
    }
}

#[test]
fn line_numbers_count_the_blank_lines_the_reader_skips() {
    use stablegrasp::experiment::data::parse_runs_in;
    let path = std::path::Path::new("m.csv");
    let text = "run,y,force\n0,1,2\n\n0,2,3\n# c\n0,3,4\n\n\n0,4,5\n0,5,6\n";
    for chunks in 1..5 {
        let d = parse_runs_in(
            text.as_bytes(),
            path,
            &stablegrasp::experiment::Columns::default(),
            chunks,
        )
        .unwrap();
        assert_eq!(d.runs[0].lines, [2, 4, 6, 9, 10], "{chunks} pieces");
        assert_eq!((d.skipped.blank, d.skipped.comment), (3, 1));
    }
    // An error after blank lines names its own line.
    let text = "run,y,force\n0,1,2\n\n\n0,x,3\n";
    let e = parse_runs_in(
        text.as_bytes(),
        path,
        &stablegrasp::experiment::Columns::default(),
        1,
    )
    .unwrap_err();
    assert!(e.to_string().contains("m.csv:5"), "{e}");
}
