//! `stablegrasp reproduce` at reduced resolution: every file it names exists and parses, and
//! every comparison with the paper agrees.

use assert_cmd::Command;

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
    assert!(
        report.contains("Table III, Rph 140, r2/r1 0.30, Robj 20 | 140.2 | 139.86"),
        "{report}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
