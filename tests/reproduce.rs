//! `stablegrasp reproduce` at reduced resolution: every file it names exists and parses, and
//! every comparison with the paper agrees; Table III's computed column is the independent
//! oracle's (`tests/oracle/`) own computation and within 0.5 mm of the paper's.

mod oracle;

use assert_cmd::Command;
use stablegrasp::Design;

use oracle::Params;

/// The oracle's stable precision grasp of a Table III cell (θ2ML = 0.78 rad), if any.
fn table_iii_oracle(rph: &str, ratio: &str, robj: &str) -> Option<f64> {
    let r1 = if ratio == "0.30" { "15.5" } else { "10.0" };
    let sets = [
        format!("Rph={rph}"),
        format!("r1={r1}"),
        format!("Robj={robj}"),
        "theta2_ml=0.78".to_string(),
    ];
    let p = Params::of(&Design::from_sources(None, &sets).unwrap());
    let grasps: Vec<f64> = p
        .equilibria()
        .into_iter()
        .filter(|e| e.stable == Some(true) && e.violations.is_empty())
        .map(|e| e.y)
        .collect();
    assert!(grasps.len() <= 1, "{grasps:?}");
    grasps.first().copied()
}

#[test]
fn quick_reproduction_writes_every_file_it_names() {
    let dir = std::env::temp_dir().join(format!("stablegrasp-reproduce-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let out = Command::cargo_bin("stablegrasp")
        .unwrap()
        .args(["reproduce", "--quick", "--out", dir.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let stdout = String::from_utf8_lossy(&out.stdout);
    let report = std::fs::read_to_string(dir.join("report.md")).unwrap();
    // Every file the report links exists and parses as what its name says.
    let linked: Vec<&str> = report
        .lines()
        .filter_map(|l| l.strip_prefix("- [")?.split(']').next())
        .collect();
    assert!(linked.len() >= 17, "{linked:?}");
    for name in &linked {
        let text =
            std::fs::read_to_string(dir.join(name)).unwrap_or_else(|e| panic!("{name}: {e}"));
        if name.ends_with(".svg") {
            roxmltree::Document::parse(&text).unwrap_or_else(|e| panic!("{name}: {e}"));
        } else if name.ends_with(".csv") {
            let mut r = csv::Reader::from_reader(text.as_bytes());
            let width = r.headers().unwrap().len();
            let rows: Vec<_> = r.records().map(|x| x.unwrap()).collect();
            assert!(!rows.is_empty(), "{name} has no rows");
            assert!(rows.iter().all(|x| x.len() == width));
        }
        assert!(stdout.contains(name), "{name} not listed on stdout");
    }
    // The reproduction agrees with the paper everywhere it compares.
    assert!(!report.contains("| **no** |"), "{report}");
    // Table III, cell by cell: what the report computed is what the oracle computes, and
    // within 0.5 mm of the paper (the model sits 0.15-0.40 mm below it at θ2ML = 0.78).
    let mut cells = 0;
    for line in report.lines() {
        let Some(rest) = line.strip_prefix("| Table III, Rph ") else {
            continue;
        };
        let cols: Vec<&str> = rest.split('|').map(str::trim).collect();
        let key: Vec<&str> = cols[0].split(", ").collect();
        let (rph, ratio, robj) = (
            key[0],
            key[1].trim_start_matches("r2/r1 "),
            key[2].trim_start_matches("Robj "),
        );
        let (paper, computed) = (cols[1], cols[2]);
        match table_iii_oracle(rph, ratio, robj) {
            None => assert_eq!((paper, computed), ("-", "-"), "{line}"),
            Some(y) => {
                let got: f64 = computed.parse().unwrap_or_else(|_| panic!("{line}"));
                let want: f64 = paper.parse().unwrap_or_else(|_| panic!("{line}"));
                assert!(
                    (got - y).abs() <= 0.006,
                    "{line}: the oracle computes {y:.3}"
                );
                assert!((got - want).abs() <= 0.5, "{line}");
            }
        }
        cells += 1;
    }
    assert_eq!(cells, 30, "{report}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// The section "Beyond the paper": its numbers against independent paths.
#[test]
fn the_beyond_the_paper_section_agrees_with_the_commands() {
    let dir = std::env::temp_dir().join(format!("stablegrasp-beyond-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let out = Command::cargo_bin("stablegrasp")
        .unwrap()
        .args([
            "reproduce",
            "--quick",
            "--output-dir",
            dir.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let report = std::fs::read_to_string(dir.join("report.md")).unwrap();
    assert!(report.contains("## Beyond the paper"));
    let json = |args: &[&str]| -> serde_json::Value {
        let o = Command::cargo_bin("stablegrasp")
            .unwrap()
            .args(args)
            .output()
            .unwrap();
        assert!(o.status.success(), "{args:?}");
        serde_json::from_slice(&o.stdout).unwrap()
    };
    // The four-bar's distal phalanx is the paper's (Rph 140, d 8.5, limit π/4): against the
    // limit the finger is one rigid body turning about its proximal joint, so the object is held
    // where the contact normal is horizontal whatever drives it — the paper's closed-form grasp.
    let paper = json(&["equilibria", "--json"]);
    let y = paper["verdict"]["y"].as_f64().unwrap();
    let fourbar: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(dir.join("fourbar_equilibria.json")).unwrap(),
    )
    .unwrap();
    assert!(
        fourbar["equilibria"].as_array().unwrap().iter().any(|e| {
            e["stable"] == true
                && e["valid"] == true
                && e["grasp"] == "precision"
                && (e["y"].as_f64().unwrap() - y).abs() < 1e-7
        }),
        "{fourbar}"
    );
    // Table III's quality rows: the basin and holding force that `equilibria --json` gives the
    // same design, and a grasp at the height Table III's check computed.
    let text = std::fs::read_to_string(dir.join("table3_quality.csv")).unwrap();
    let mut r = csv::Reader::from_reader(text.as_bytes());
    let rows: Vec<csv::StringRecord> = r.records().map(|x| x.unwrap()).collect();
    assert!(rows.len() >= 10, "{text}");
    for row in rows.iter().step_by(4) {
        let (rph, ratio, robj) = (&row[0], &row[1], &row[2]);
        let r1 = if ratio == "0.47" { "10" } else { "15.5" };
        let e = json(&[
            "equilibria",
            "--set",
            &format!("Rph={rph}"),
            "--set",
            &format!("r1={r1}"),
            "--set",
            &format!("Robj={robj}"),
            "--set",
            "theta2_ml=0.78",
            "--json",
        ]);
        let g = e["equilibria"]
            .as_array()
            .unwrap()
            .iter()
            .find(|q| q["stable"] == true && q["valid"] == true && !q["basin"].is_null())
            .unwrap_or_else(|| panic!("{e}"));
        let num = |k: usize| row[k].parse::<f64>().unwrap();
        assert!((g["y"].as_f64().unwrap() - num(3)).abs() < 1e-9);
        assert!(
            (g["basin"][0].as_f64().unwrap() - num(4)).abs() < 1e-9,
            "{g}"
        );
        assert!(
            (g["basin"][1].as_f64().unwrap() - num(6)).abs() < 1e-9,
            "{g}"
        );
        assert!(
            (g["holding_force"]["out"].as_f64().unwrap() - num(8)).abs() < 1e-9,
            "{g}"
        );
        assert!(
            (g["holding_force"]["in"].as_f64().unwrap() - num(9)).abs() < 1e-9,
            "{g}"
        );
    }
    // The maps have one row per cell.
    for (name, cells) in [("three_phalanx_map.csv", 9), ("fourbar_map.csv", 81)] {
        let text = std::fs::read_to_string(dir.join(name)).unwrap();
        assert_eq!(text.lines().count(), cells + 1, "{name}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}
