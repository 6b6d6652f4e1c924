//! `map --metric`, `limits --metric` and `design --objective holding_force` on a design in the
//! general form (issue 12, item 4, for the general fingers of issue 9). The independent source
//! for every value is the `equilibria` command run on the same design file with the scanned
//! values given by `--set` (its quality fields come from `general::quality::quality`, all four
//! measures at once, not from the scans' metric path), or, for the holding-force objective, a
//! brute-force maximum over the same grid computed here with the library's quality functions.

mod common;

use std::path::Path;

use common::{json, rejects, temp_dir};
use serde_json::Value;
use stablegrasp::Origin;
use stablegrasp::general::design::{GeneralDesign, RawGeneral};
use stablegrasp::general::equilibria::find_general_equilibria;
use stablegrasp::general::quality::{holding_force, is_stable_grasp};
use stablegrasp::general::scan::{
    GeneralLimitsOptions, GeneralParam, GraspKind, general_feasible_points, general_holding_design,
    general_synthesis,
};
use stablegrasp::numerics::range::GridRange;

const THREE: &str = "examples/three-phalanx.toml";
const FOURBAR: &str = "examples/fourbar.toml";

/// The metric's value of one equilibrium of `equilibria --json`, read from its quality fields
/// by the metric's definition (README, `map --metric`): the smaller of out and in for the
/// holding force and the barrier, the width hi - lo of the basin, the stiffness itself (`null`
/// where it is not finite, as the JSON writes an infinite one). A `null` holding force or
/// barrier of a direction is an infinite one (a grasp on the palm pushed in; README,
/// `equilibria`), so the smaller is the other direction's.
fn expected(e: &Value, metric: &str) -> Option<f64> {
    let f = |v: &Value| v.as_f64();
    let weaker = |q: &Value| {
        let (out, inward) = (f(&q["out"]), f(&q["in"]));
        match (out, inward) {
            (Some(a), Some(b)) => Some(a.min(b)),
            (a, b) => a.or(b),
        }
    };
    match metric {
        "holding_force" => weaker(&e["holding_force"]),
        "barrier" => weaker(&e["barrier"]),
        "basin" => Some(f(&e["basin"][1])? - f(&e["basin"][0])?),
        "stiffness" => f(&e["stiffness"]),
        _ => panic!("unknown metric {metric}"),
    }
}

/// The grasp a scan judges a design by, from `equilibria --json`: the first (lowest) valid stable
/// equilibrium of the kind, among those printed by increasing Y.
fn grasp_of<'a>(eqs: &'a Value, kind: &str) -> Option<&'a Value> {
    eqs["equilibria"]
        .as_array()
        .unwrap()
        .iter()
        .find(|e| e["valid"] == true && e["stable"] == true && e["grasp"] == kind)
}

fn same(a: Option<f64>, b: Option<f64>) -> bool {
    match (a, b) {
        (Some(a), Some(b)) => (a - b).abs() <= 1e-9 * (1.0 + b.abs()),
        (None, None) => true,
        _ => false,
    }
}

/// `map --metric` cell by cell against `equilibria --set X --set Y` on the same file.
fn check_map(file: &str, x: &str, y: &str, metric: &str) -> usize {
    let m = json(&[
        "map", "--design", file, "--x", x, "--y", y, "--metric", metric, "--json",
    ]);
    assert_eq!(m["metric"], metric);
    let (px, py) = (m["x"].as_str().unwrap(), m["y"].as_str().unwrap());
    let mut graded = 0;
    for c in m["cells"].as_array().unwrap() {
        let class = c["class"].as_str().unwrap();
        // The key is there, `null` without a grasp.
        let value = c.get("metric").expect("every cell has `metric`");
        if class != "precision" && class != "power" {
            assert!(value.is_null(), "{file}: {c}");
            continue;
        }
        let sx = format!("{px}={}", c["x"]);
        let sy = format!("{py}={}", c["y"]);
        let eqs = json(&[
            "equilibria",
            "--design",
            file,
            "--set",
            &sx,
            "--set",
            &sy,
            "--json",
        ]);
        let g = grasp_of(&eqs, class).unwrap_or_else(|| panic!("{file} {sx} {sy}: no {class}"));
        assert_eq!(c["grasp_y"].as_f64(), g["y"].as_f64(), "{c}");
        let want = expected(g, metric);
        assert!(
            same(value.as_f64(), want),
            "{file} {sx} {sy}: map {value} vs equilibria {want:?}"
        );
        graded += usize::from(want.is_some());
    }
    graded
}

#[test]
fn map_metric_is_the_quality_of_each_cells_grasp_three_phalanx() {
    // Unstable-only cells (null), a precision grasp and a power grasp (at the palm).
    let graded = check_map(
        THREE,
        "phalanx.3.max=0.2:0.6:2",
        "Robj=15:25:2",
        "holding_force",
    );
    assert!(graded >= 2, "{graded}");
}

#[test]
fn map_metric_is_the_quality_of_each_cells_grasp_four_bar() {
    let (x, y) = ("phalanx.2.radius=100:180:2", "phalanx.2.max=0.2:1.2:3");
    assert!(check_map(FOURBAR, x, y, "basin") >= 4);
    assert!(check_map(FOURBAR, x, y, "barrier") >= 4);
    // The power grasps at the palm have no finite stiffness: only the precision grasps count.
    assert!(check_map(FOURBAR, x, y, "stiffness") >= 3);
}

#[test]
fn map_metric_csv_and_plot() {
    let (x, y) = ("phalanx.2.radius=100:180:2", "phalanx.2.max=0.2:1.2:3");
    let dir = temp_dir("general-metric-map");
    let svg = dir.join("map.svg");
    let base = [
        "map",
        "--design",
        FOURBAR,
        "--x",
        x,
        "--y",
        y,
        "--metric",
        "holding_force",
    ];
    let j = json(&[&base[..], &["--json"]].concat());
    let csv = common::run_ok(&[&base[..], &["--csv", "--plot", svg.to_str().unwrap()]].concat());
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let k = header
        .iter()
        .position(|h| *h == "metric")
        .expect("a metric column");
    assert_eq!(header[0], "phalanx.2.radius");
    let cells = j["cells"].as_array().unwrap();
    let rows: Vec<&str> = lines.collect();
    assert_eq!(rows.len(), cells.len());
    for (row, c) in rows.iter().zip(cells) {
        let field = row.split(',').nth(k).unwrap();
        match c["metric"].as_f64() {
            Some(v) => assert!((field.parse::<f64>().unwrap() - v).abs() <= 1e-12, "{row}"),
            None => assert!(field.is_empty(), "{row}"),
        }
    }
    // The figure: coloured by the metric, the axes named by the paths with their units.
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.contains("holding force"), "no metric legend");
    assert!(text.contains("phalanx.2.radius [mm]"), "no x label");
    assert!(text.contains("phalanx.2.max [rad]"), "no y label");
    // Without --metric the cells have no `metric` key and the CSV no column (unchanged).
    let plain = json(&["map", "--design", FOURBAR, "--x", x, "--y", y, "--json"]);
    assert!(plain.get("metric").is_none());
    assert!(plain["cells"][0].get("metric").is_none());
}

/// `limits --metric`: each row's value at each interval's midpoint is the quality of the grasp
/// `equilibria` finds there (the object and the abscissa given by `--set` as well).
fn check_limits(file: &str, param: &str, range: &str, over: &str, extra: &[&str], metric: &str) {
    let args = [
        "limits", "--design", file, "--param", param, "--range", range, "--over", over, "--metric",
        metric, "--json",
    ];
    let v = json(&[&args[..], extra].concat());
    assert_eq!(v["metric"], metric);
    let po = v["over"].as_str().unwrap().to_string();
    let mut checked = 0;
    for row in v["rows"].as_array().unwrap() {
        let intervals = row["intervals"].as_array().unwrap();
        let values = row["metric"].as_array().unwrap();
        assert_eq!(values.len(), intervals.len(), "{row}");
        for (i, value) in intervals.iter().zip(values) {
            let mid = 0.5 * (i["lower"].as_f64().unwrap() + i["upper"].as_f64().unwrap());
            let sets = [
                format!("Robj={}", row["Robj"]),
                format!("{po}={}", row[&po]),
                format!("{param}={mid}"),
            ];
            let eqs = json(&[
                "equilibria",
                "--design",
                file,
                "--set",
                &sets[0],
                "--set",
                &sets[1],
                "--set",
                &sets[2],
                "--json",
            ]);
            let want = grasp_of(&eqs, "precision").and_then(|g| expected(g, metric));
            assert!(
                same(value.as_f64(), want),
                "{file} {sets:?}: limits {value} vs equilibria {want:?}"
            );
            checked += 1;
        }
    }
    assert!(checked >= 2, "{checked}");
}

#[test]
fn limits_metric_is_the_quality_at_each_midpoint() {
    check_limits(
        FOURBAR,
        "phalanx.2.max",
        "0.2:1.2:6",
        "phalanx.2.radius=100:180:2",
        &["--objects", "18,22"],
        "holding_force",
    );
    // Two rows of the three-phalanx finger (its designs are slow to solve): ends to 0.05 rad.
    check_limits(
        THREE,
        "phalanx.3.max",
        "0:0.8:5",
        "phalanx.2.stiffness=10:30:2",
        &["--objects", "25", "--tolerance", "0.05"],
        "barrier",
    );
}

#[test]
fn limits_metric_csv_has_the_values() {
    let args = [
        "limits",
        "--design",
        FOURBAR,
        "--param",
        "phalanx.2.max",
        "--range",
        "0.2:1.2:6",
        "--over",
        "phalanx.2.radius=100:180:2",
        "--metric",
        "stiffness",
    ];
    let j = json(&[&args[..], &["--json"]].concat());
    let csv = common::run_ok(&[&args[..], &["--csv"]].concat());
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(header.last(), Some(&"metric"));
    let from_json: Vec<f64> = j["rows"]
        .as_array()
        .unwrap()
        .iter()
        .flat_map(|r| r["metric"].as_array().unwrap().clone())
        .map(|v| v.as_f64().unwrap())
        .collect();
    let from_csv: Vec<f64> = lines
        .map(|l| l.rsplit(',').next().unwrap().parse().unwrap())
        .collect();
    assert_eq!(from_json.len(), 2);
    assert_eq!(from_csv, from_json);
}

/// The smallest holding force over the objects of the four-bar with (x, y) set, computed
/// directly: `None` when an object has no valid stable precision grasp.
fn brute_weakest(
    raw: &RawGeneral,
    paths: (&str, &str),
    (x, y): (f64, f64),
    objects: &[f64],
) -> Option<(f64, f64)> {
    let mut weakest: Option<(f64, f64)> = None;
    for &r in objects {
        let mut d = raw.clone();
        for (p, v) in [("Robj", r), (paths.0, x), (paths.1, y)] {
            d.apply_setting(p, &v.to_string(), Origin::Program).unwrap();
        }
        let f = GeneralDesign::try_from(&d).ok()?;
        let eqs = find_general_equilibria(&f);
        let g = eqs.iter().find(|e| {
            is_stable_grasp(e) && e.grasp == stablegrasp::general::equilibria::Grasp::Precision
        })?;
        let h = holding_force(&f, g);
        let force = h.out.force.min(h.inward.force);
        if weakest.is_none_or(|w| force < w.0) {
            weakest = Some((force, r));
        }
    }
    weakest
}

#[test]
fn design_holding_force_pick_is_the_brute_force_best_of_its_candidates() {
    let raw = RawGeneral::from_file(Path::new(FOURBAR)).unwrap();
    let objects = [18.0, 22.0];
    let param = |p: &str| GeneralParam::parse(&raw, "--x", p, p).unwrap();
    let opts = GeneralLimitsOptions {
        param: (
            param("phalanx.2.max"),
            GridRange {
                from: 0.2,
                to: 1.2,
                points: 6,
            },
            Origin::Program,
        ),
        over: (
            param("phalanx.2.radius"),
            GridRange {
                from: 100.0,
                to: 180.0,
                points: 3,
            },
            Origin::Program,
        ),
        objects: objects.iter().map(|&r| (r, Origin::Program)).collect(),
        kind: GraspKind::Precision,
        tolerance: 1e-6,
    };
    let s = general_synthesis(&raw, &opts, &|| {}).unwrap();
    let r = general_holding_design(&raw, &opts, &s, &|| {})
        .unwrap()
        .expect("a recommendation");
    // The candidates: each abscissa × each scanned ordinate inside a common interval, listed
    // here from the region and the scan, and the library's list is the same.
    let mut candidates: Vec<(f64, f64)> = Vec::new();
    for b in &s.bands {
        for y in opts.param.1.values() {
            if b.intervals.iter().any(|i| i.lower <= y && y <= i.upper) {
                candidates.push((b.x, y));
            }
        }
    }
    let listed: Vec<(f64, f64)> = general_feasible_points(&opts, &s)
        .iter()
        .map(|(x, y, _)| (*x, *y))
        .collect();
    assert_eq!(listed, candidates);
    assert!(candidates.len() >= 6, "{}", candidates.len());
    let mut best: Option<(f64, f64, f64, f64)> = None;
    for &(x, y) in &candidates {
        let paths = ("phalanx.2.radius", "phalanx.2.max");
        let Some((force, robj)) = brute_weakest(&raw, paths, (x, y), &objects) else {
            continue;
        };
        if best.is_none_or(|b| force > b.2) {
            best = Some((x, y, force, robj));
        }
    }
    let (bx, by, bf, brobj) = best.expect("a feasible candidate");
    assert!(
        (r.holding_force.force - bf).abs() <= 1e-12,
        "{r:?} vs brute force {bf} at ({bx}, {by})"
    );
    assert_eq!((r.x, r.y, r.holding_force.robj), (bx, by, brobj));
    assert!(r.interval.lower <= r.y && r.y <= r.interval.upper);

    // The command line gives the same pick, and `equilibria` there (each object by --set) gives
    // its smallest holding force.
    let out = json(&[
        "design",
        "--design",
        FOURBAR,
        "--x",
        "phalanx.2.radius=100:180:3",
        "--y",
        "phalanx.2.max=0.2:1.2:6",
        "--objects",
        "18,22",
        "--objective",
        "holding_force",
        "--json",
    ]);
    assert_eq!(out["objective"], "holding_force");
    let rec = &out["recommended"];
    let (x, y) = (rec["x"].as_f64().unwrap(), rec["y"].as_f64().unwrap());
    assert_eq!((x, y), (r.x, r.y));
    let force = rec["holding_force"]["force"].as_f64().unwrap();
    assert!((force - r.holding_force.force).abs() <= 1e-12);
    let mut smallest = f64::INFINITY;
    for robj in objects {
        let sets = [
            format!("phalanx.2.radius={x}"),
            format!("phalanx.2.max={y}"),
            format!("Robj={robj}"),
        ];
        let eqs = json(&[
            "equilibria",
            "--design",
            FOURBAR,
            "--set",
            &sets[0],
            "--set",
            &sets[1],
            "--set",
            &sets[2],
            "--json",
        ]);
        let g = grasp_of(&eqs, "precision").expect("a precision grasp at the pick");
        smallest = smallest.min(expected(g, "holding_force").unwrap());
    }
    assert!((smallest - force).abs() <= 1e-9, "{smallest} vs {force}");
    let dir = rec["holding_force"]["direction"].as_str().unwrap();
    assert!(dir == "out" || dir == "in");
}

#[test]
fn an_unknown_metric_is_refused_naming_it() {
    rejects(
        &[
            "map",
            "--design",
            FOURBAR,
            "--x",
            "fourbar.a=25:35:2",
            "--y",
            "phalanx.2.max=0.2:1.2:2",
            "--metric",
            "grip",
        ],
        &["--metric", "grip", "unknown metric"],
    );
    rejects(
        &[
            "limits",
            "--design",
            FOURBAR,
            "--param",
            "phalanx.2.max",
            "--range",
            "0.2:1.2:3",
            "--over",
            "fourbar.a=25:35:2",
            "--metric",
            "grip",
        ],
        &["--metric", "grip", "unknown metric"],
    );
    rejects(
        &[
            "design",
            "--design",
            FOURBAR,
            "--x",
            "fourbar.a=25:35:2",
            "--y",
            "phalanx.2.max=0.2:1.2:3",
            "--objective",
            "grip",
        ],
        &["--objective", "grip"],
    );
}
