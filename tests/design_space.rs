//! limits, map, sweep and design end to end: JSON shapes, thread-count independence, the
//! design synthesis of Section IV.A, and bad input.

mod common;
use common::{json, rejects, stablegrasp};

use serde_json::Value;
use stablegrasp::analyses::map::{CellClass, MapOptions, try_map};
use stablegrasp::numerics::range::GridRange;
use stablegrasp::{Design, Param, find_equilibria};

#[test]
fn limits_json_has_the_documented_shape() {
    let v = json(&[
        "limits",
        "--param",
        "theta2_ml",
        "--over",
        "Rph=80:250:5",
        "--objects",
        "20,40,55",
        "--json",
    ]);
    assert_eq!(v["param"], "theta2_ml");
    assert_eq!(v["over"], "Rph");
    let rows = v["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 15);
    let r = &rows[2];
    let mut keys: Vec<&str> = r.as_object().unwrap().keys().map(String::as_str).collect();
    keys.sort();
    assert_eq!(keys, ["Robj", "Rph", "intervals", "reasons"]);
    // A row with an interval needs no reason; every row without one says why.
    assert_eq!(r["reasons"], serde_json::json!([]));
    for row in rows {
        let empty = row["intervals"].as_array().unwrap().is_empty();
        assert_eq!(
            empty,
            !row["reasons"].as_array().unwrap().is_empty(),
            "{row}"
        );
    }
    let i = &r["intervals"][0];
    let mut keys: Vec<&str> = i.as_object().unwrap().keys().map(String::as_str).collect();
    keys.sort();
    assert_eq!(keys, ["lower", "lower_reason", "upper", "upper_reason"]);
    assert_eq!(i["lower_reason"], "leaves_limit");
    assert_eq!(i["upper_reason"], "beyond_tip");
    // Fig. 12's command.
    let v = json(&[
        "limits",
        "--param",
        "theta2_0",
        "--over",
        "K=20:200:4",
        "--set",
        "Rph=140",
        "--set",
        "theta2_ml=none",
        "--json",
    ]);
    let reasons: Vec<&Value> = v["rows"]
        .as_array()
        .unwrap()
        .iter()
        .flat_map(|r| r["intervals"].as_array().unwrap())
        .map(|i| &i["lower_reason"])
        .collect();
    assert!(
        !reasons.is_empty() && reasons.iter().all(|r| *r == "neutral_stability"),
        "{reasons:?}"
    );
}

#[test]
fn results_do_not_depend_on_the_thread_count() {
    let f = Design::default();
    let opts = MapOptions {
        x: (
            Param::Rph,
            GridRange {
                from: 80.0,
                to: 250.0,
                points: 23,
            },
        ),
        y: (
            Param::Theta2Ml,
            GridRange {
                from: -0.2,
                to: 1.4,
                points: 17,
            },
        ),
    };
    let run = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| try_map(&f, &opts, &|| {}).unwrap())
    };
    let (a, b) = (run(1), run(2));
    assert_eq!(a, b);
    // The map's classes are the equilibrium solver's at each cell.
    for c in a.iter().step_by(7) {
        let d = f
            .with(Param::Rph, stablegrasp::Value::Number(c.x))
            .unwrap()
            .with(Param::Theta2Ml, stablegrasp::Value::Number(c.y))
            .unwrap();
        let eqs = find_equilibria(&d);
        assert_eq!(
            c.class == CellClass::Stable,
            eqs.iter().any(|e| e.is_stable_grasp()),
            "{c:?}"
        );
        if let Some(y) = c.grasp_y {
            assert!(
                eqs.iter()
                    .any(|e| e.is_stable_grasp() && (e.y - y).abs() < 1e-12)
            );
        }
    }
    let opts = stablegrasp::analyses::limits::LimitsOptions {
        param: Param::Theta2Ml,
        scan: stablegrasp::analyses::limits::default_scan(Param::Theta2Ml, &f),
        over: Param::Rph,
        over_range: GridRange {
            from: 80.0,
            to: 250.0,
            points: 9,
        },
        objects: vec![20.0, 55.0],
        tolerance: 1e-6,
    };
    let run = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| stablegrasp::analyses::limits::try_limits(&f, &opts, &|| {}).unwrap())
    };
    assert_eq!(run(1), run(2));
}

#[test]
fn map_csv_and_plot() {
    let dir = std::env::temp_dir().join(format!("stablegrasp-map-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let svg = dir.join("map.svg");
    let out = stablegrasp()
        .args([
            "map",
            "--x",
            "Rph=10:250:25",
            "--y",
            "theta2_ml=-0.2:1.4:9",
            "--csv",
            "--plot",
            svg.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).unwrap();
    let mut r = csv::Reader::from_reader(text.as_bytes());
    assert_eq!(
        r.headers().unwrap().iter().collect::<Vec<_>>(),
        [
            "Rph",
            "theta2_ml",
            "class",
            "grasp_y",
            "stiffness",
            "tip_margin",
            "limit_margin",
            "contact_force",
            "limit_clearance"
        ]
    );
    let rows: Vec<csv::StringRecord> = r.records().map(|x| x.unwrap()).collect();
    assert_eq!(rows.len(), 225);
    // Rph = 10 mm < Robj = 20 mm: invalid cells, reported and passed over.
    assert!(
        rows.iter()
            .filter(|x| &x[0] == "10")
            .all(|x| &x[2] == "invalid")
    );
    let classes: std::collections::HashSet<&str> = rows.iter().map(|x| x.get(2).unwrap()).collect();
    assert!(
        classes.contains("stable") && classes.contains("unstable_only"),
        "{classes:?}"
    );
    // A stable cell's margins are positive.
    for x in rows.iter().filter(|x| &x[2] == "stable") {
        let tip: f64 = x[5].parse().unwrap();
        let lim: f64 = x[6].parse().unwrap();
        assert!(tip >= 0.0 && lim >= 0.0, "{x:?}");
    }
    let doc = std::fs::read_to_string(&svg).unwrap();
    roxmltree::Document::parse(&doc).unwrap();
    assert!(doc.contains("stable") && doc.contains("invalid"));
}

#[test]
fn sweep_reports_fig10() {
    let v = json(&[
        "sweep",
        "--over",
        "Rph=80:200:7",
        "--set",
        "theta2_ml=0.78",
        "--vary",
        "r1=15.5,10",
        "--json",
    ]);
    assert_eq!(v["over"], "Rph");
    let rows = v["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 2 * 3 * 7);
    // Table III at Rph = 140: 140.2 (Robj 20) with r1 = 15.5; none with r1 = 10 (Eq. 13).
    let at = |series: &str, robj: f64, rph: f64| {
        rows.iter()
            .find(|r| r["series"] == series && r["Robj"] == robj && r["Rph"] == rph)
            .map(|r| r["grasp_y"].clone())
            .unwrap()
    };
    assert!((at("r1=15.5", 20.0, 140.0).as_f64().unwrap() - 140.2).abs() < 0.5);
    assert_eq!(at("r1=10", 20.0, 140.0), Value::Null);
    assert!((at("r1=10", 40.0, 140.0).as_f64().unwrap() - 160.2).abs() < 0.5);
}

#[test]
fn design_for_a_range_of_objects() {
    let v = json(&["design", "--objects", "20:55:4", "--json"]);
    let rec = &v["recommended"];
    assert!(rec.is_object(), "{v}");
    let (rph, ml) = (rec["x"].as_f64().unwrap(), rec["y"].as_f64().unwrap());
    // The recommended design holds every object of the range in a stable precision grasp,
    // including ones between the listed radii.
    for robj in [20.0, 27.0, 31.7, 40.0, 48.0, 55.0] {
        let f = Design::from_sources(
            None,
            &[
                format!("Rph={rph}"),
                format!("theta2_ml={ml}"),
                format!("Robj={robj}"),
            ],
        )
        .unwrap();
        assert!(
            find_equilibria(&f).iter().any(|e| e.is_stable_grasp()),
            "Robj={robj} at Rph={rph}, θ2ML={ml}"
        );
    }
    // No design holds a 100 mm object with a 5 mm one: said plainly.
    let out = stablegrasp()
        .args(["design", "--objects", "5,100"])
        .output()
        .unwrap();
    assert!(out.status.success());
    assert!(
        String::from_utf8_lossy(&out.stdout)
            .contains("no design in this region holds every object")
    );
    let v = json(&["design", "--objects", "5,100", "--json"]);
    assert_eq!(v["recommended"], Value::Null);
}

#[test]
fn bad_design_space_options_exit_2() {
    rejects(
        &["limits", "--param", "foo", "--over", "Rph=80:250:5"],
        &["--param", "foo"],
    );
    rejects(
        &["limits", "--param", "theta2_ml", "--over", "Xyz=80:250:5"],
        &["--over", "Xyz"],
    );
    rejects(
        &["limits", "--param", "theta2_ml", "--over", "Rph=250:80:5"],
        &["--over", "250:80:5"],
    );
    rejects(
        &["limits", "--param", "theta2_ml", "--over", "Rph=80:250:1"],
        &["N >= 2"],
    );
    rejects(
        &[
            "limits",
            "--param",
            "theta2_ml",
            "--over",
            "theta2_ml=0:1:5",
        ],
        &["--param", "differ"],
    );
    rejects(
        &[
            "limits",
            "--param",
            "theta2_ml",
            "--over",
            "Rph=80:250:5",
            "--objects=-5",
        ],
        &["--objects"],
    );
    rejects(
        &["map", "--x", "Rph=80:250:5", "--y", "Rph=80:250:5"],
        &["different"],
    );
    rejects(
        &["map", "--x", "Rph=80:250", "--y", "bogus=1:2:3"],
        &["bogus"],
    );
    rejects(&["sweep", "--over", "Rph"], &["--over", "NAME=FROM:TO:N"]);
    rejects(&["design", "--objects", "a,b"], &["--objects"]);
    rejects(
        &["reproduce", "--out", "/proc/forbidden/dir"],
        &["/proc/forbidden/dir"],
    );
}

#[test]
fn a_recommendation_on_the_edge_of_the_scan_is_flagged_and_widening_moves_it() {
    use stablegrasp::analyses::limits::{EndReason, default_scan};
    use stablegrasp::analyses::synthesis::{Space, try_synthesis};
    let f = Design::from_sources(None, &[] as &[&str]).unwrap();
    let scan = default_scan(Param::Theta20, &f);
    let run = |to: f64| {
        let x = GridRange {
            from: 20.0,
            to,
            points: 10,
        };
        try_synthesis(&f, Space::Spring, &x, &scan, &[20.0, 40.0], &|| {}).unwrap()
    };
    // Scanning K up to 100: the widest margin is at the last K scanned, and the result says so.
    let narrow = run(100.0);
    let r = narrow
        .recommended
        .expect("a spring design holds both objects");
    assert_eq!(r.x, 100.0);
    assert!(
        narrow
            .warnings
            .iter()
            .any(|w| w.contains("edge of the scanned range")),
        "{:?}",
        narrow.warnings
    );
    // The warning was warranted: a wider scan finds a better design beyond 100.
    let wide = run(300.0);
    let w = wide.recommended.unwrap();
    assert!(
        w.x > 100.0 && w.margin.unwrap() > r.margin.unwrap(),
        "{w:?} vs {r:?}"
    );
    // A range end is never reported as a limit with a margin.
    for s in [&narrow, &wide] {
        let r = s.recommended.unwrap();
        let open = r.interval.lower_reason == EndReason::RangeEnd
            || r.interval.upper_reason == EndReason::RangeEnd;
        assert_eq!(
            open,
            s.warnings
                .iter()
                .any(|w| w.contains("end of the scanned range"))
        );
    }
}

#[test]
fn a_design_band_without_interval_says_why() {
    let v = json(&["design", "--objects", "5,100", "--json"]);
    let bands = v["region"].as_array().unwrap();
    for b in bands {
        let empty = b["intervals"].as_array().unwrap().is_empty();
        assert_eq!(empty, !b["reasons"].as_array().unwrap().is_empty(), "{b}");
    }
    // Robj 100 mm does not fit an arc of 80 mm: the design is invalid there (Robj < Rph).
    let first = &bands[0];
    assert_eq!(first["x"], 80.0);
    assert!(
        first["reasons"]
            .as_array()
            .unwrap()
            .iter()
            .any(|r| r == "Robj 100: invalid_design"),
        "{first}"
    );
}
