//! Helpers of the end-to-end tests: run the binary, parse its output, check its refusals.

#![allow(dead_code)] // each test file uses its own subset

use std::path::PathBuf;

use assert_cmd::Command;
use serde_json::Value;

/// The built binary.
pub fn stablegrasp() -> Command {
    Command::cargo_bin("stablegrasp").expect("binary built")
}

/// Run it; it must succeed. Its standard output.
pub fn run_ok(args: &[&str]) -> String {
    let out = stablegrasp().args(args).output().unwrap();
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).unwrap()
}

/// Run it; it must succeed and print exactly one JSON value.
pub fn json(args: &[&str]) -> Value {
    serde_json::from_str(&run_ok(args)).expect("one JSON value")
}

/// Run it with bad input: exit code 2, no panic, and the message names every fragment.
pub fn rejects(args: &[&str], fragments: &[&str]) {
    let out = stablegrasp().args(args).output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
    assert!(!err.contains("panicked"), "{err}");
    for f in fragments {
        assert!(
            err.contains(f),
            "{args:?}: message {err:?} does not name {f:?}"
        );
    }
}

/// A fresh folder for one test's files.
pub fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("stablegrasp-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The colours of the solid (undashed, 2 px) curves of the plot's data group (`class="data"`)
/// below `node` of an SVG: sorted, each once.
pub fn curve_colours<'a>(node: roxmltree::Node<'a, '_>) -> Vec<&'a str> {
    let data = node
        .descendants()
        .find(|n| n.attribute("class") == Some("data"))
        .expect("a data group");
    let mut colours: Vec<&str> = data
        .descendants()
        .filter(|n| {
            n.tag_name().name() == "polyline"
                && n.attribute("stroke-width") == Some("2")
                && n.attribute("stroke-dasharray").is_none()
        })
        .filter_map(|n| n.attribute("stroke"))
        .collect();
    colours.sort_unstable();
    colours.dedup();
    colours
}

/// A shipped general design, `examples/NAME`, with `--set` values.
pub fn example<S: AsRef<str>>(name: &str, sets: &[S]) -> stablegrasp::general::GeneralDesign {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("examples")
        .join(name);
    stablegrasp::general::GeneralDesign::from_sources(&path, sets).unwrap()
}

/// The example designs with a stable grasp, each with a name for messages: the three-phalanx
/// finger with its distal bound at 0.3 rad (a precision grasp at 146.9 mm; the shipped file has
/// none), and with Robj = 25 (a power grasp on the palm), the four-bar finger (power grasps at
/// the palm, a precision grasp at 140.2 mm) and the torque-table finger.
pub fn examples() -> Vec<(String, stablegrasp::general::GeneralDesign)> {
    [
        ("three-phalanx.toml", vec!["phalanx.3.max=0.3"]),
        ("three-phalanx.toml", vec!["Robj=25"]),
        ("fourbar.toml", vec![]),
        ("torque-table.toml", vec![]),
    ]
    .into_iter()
    .map(|(n, sets)| (format!("{n} {sets:?}"), example(n, &sets)))
    .collect()
}
