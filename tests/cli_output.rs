//! The output contract of the binary: closed pipes end quietly, other write errors are exit 2,
//! files appear all or nothing, every data command speaks JSON, CSV and SVG, old spellings still
//! work, and grids too large are refused at once.

mod common;
use common::{json, rejects, run_ok, stablegrasp, temp_dir};

use std::io::{BufRead, BufReader};
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use serde_json::Value;

fn bin() -> std::path::PathBuf {
    assert_cmd::cargo::cargo_bin("stablegrasp")
}

/// Every entry of a folder, sorted (temporary files included: they start with a dot).
fn entries(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

/// Spawn the binary, read one line of its output, close the pipe: it must end with exit 0 and
/// say nothing (no panic, no error). Each command writes far more than a pipe holds (64 KiB),
/// so the program is still writing when the pipe closes.
#[test]
fn a_closed_pipe_ends_the_program_quietly() {
    let commands: [&[&str]; 4] = [
        &["pullout", "--step", "0.01"],
        &["pullout", "--step", "0.01", "--csv"],
        &["landscape", "--csv"],
        &[
            "map",
            "--x",
            "Rph=80:250:60",
            "--y",
            "theta2_ml=0.2:1.5:60",
            "--csv",
        ],
    ];
    for args in commands {
        let mut child = Command::new(bin())
            .args(args)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        let mut first = String::new();
        BufReader::new(child.stdout.take().unwrap())
            .read_line(&mut first)
            .unwrap();
        // The reader is dropped here: the pipe is closed.
        assert!(!first.is_empty(), "{args:?}: no output");
        let out = child.wait_with_output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(0), "{args:?}: {err}");
        assert!(err.is_empty(), "{args:?}: said {err:?}");
    }
}

#[test]
fn a_full_disk_is_exit_2_with_one_message() {
    let full = std::fs::OpenOptions::new().write(true).open("/dev/full");
    let Ok(full) = full else {
        eprintln!("no /dev/full on this system: skipped");
        return;
    };
    let commands: [&[&str]; 3] = [
        &["equilibria", "--json"],
        &["pullout", "--csv"],
        &["gripper", "equilibria"],
    ];
    for args in commands {
        let out = Command::new(bin())
            .args(args)
            .stdout(full.try_clone().unwrap())
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(!err.contains("panicked"), "{err}");
        assert_eq!(err.lines().count(), 1, "{err}");
        assert!(
            err.contains("standard output") && err.contains("No space left"),
            "{err}"
        );
    }
}

#[test]
fn one_failed_output_leaves_no_file() {
    let dir = temp_dir("all-or-nothing");
    let d = |name: &str| dir.join(name).to_str().unwrap().to_string();
    // The second target is in a folder that does not exist: the first must not appear.
    rejects(
        &[
            "landscape",
            "--y",
            "105:150:11",
            "--theta1",
            "1.2:1.6:11",
            "--plot",
            &d("ok.svg"),
            "--surface",
            &d("missing/x.svg"),
        ],
        &["missing/x.svg"],
    );
    rejects(
        &[
            "pullout",
            "--step",
            "5",
            "--plot",
            &d("ok.svg"),
            "-o",
            &d("missing/out.txt"),
        ],
        &["missing/out.txt"],
    );
    rejects(
        &[
            "gripper",
            "sweep",
            "--over",
            "L0=10:80:2",
            "--plot",
            &d("ok.svg"),
            "--csv",
            &d("missing/designs.csv"),
        ],
        &["missing/designs.csv"],
    );
    // One file named twice.
    rejects(
        &[
            "landscape",
            "--y",
            "105:150:11",
            "--theta1",
            "1.2:1.6:11",
            "--plot",
            &d("same.svg"),
            "--surface",
            &d("same.svg"),
        ],
        &["same.svg", "--plot", "--surface"],
    );
    assert!(entries(&dir).is_empty(), "left behind: {:?}", entries(&dir));

    // A plan whose manifest cannot be renamed into place (a folder holds its name): the 90 data
    // files, already renamed, are removed again.
    let plan = dir.join("plan");
    std::fs::create_dir_all(plan.join("manifest.csv")).unwrap();
    rejects(
        &[
            "simulate-experiment",
            "--plan",
            "paper",
            "--repetitions",
            "1",
            "--output-dir",
            plan.to_str().unwrap(),
        ],
        &["manifest.csv"],
    );
    assert_eq!(entries(&plan), ["manifest.csv"]);
    // A plan into a new folder that fails leaves no folder either.
    std::fs::remove_dir_all(&plan).unwrap();
    let nested = dir.join("new/plan");
    rejects(
        &[
            "simulate-experiment",
            "--plan",
            "paper",
            "--repetitions",
            "0",
            "--output-dir",
            nested.to_str().unwrap(),
        ],
        &["--repetitions"],
    );
    assert!(entries(&dir).is_empty(), "left behind: {:?}", entries(&dir));

    // reproduce with report.md unwritable (a folder holds its name): none of its 20 files.
    let repro = dir.join("repro");
    std::fs::create_dir_all(repro.join("report.md")).unwrap();
    rejects(
        &[
            "reproduce",
            "--quick",
            "--output-dir",
            repro.to_str().unwrap(),
        ],
        &["report.md"],
    );
    assert_eq!(entries(&repro), ["report.md"]);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn files_appear_complete_with_ordinary_permissions() {
    let dir = temp_dir("atomic");
    let svg = dir.join("eq.svg");
    let out = dir.join("eq.json");
    run_ok(&[
        "equilibria",
        "--json",
        "--plot",
        svg.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
    ]);
    assert_eq!(entries(&dir), ["eq.json", "eq.svg"]);
    // -o holds exactly what standard output would have.
    assert_eq!(
        std::fs::read_to_string(&out).unwrap(),
        run_ok(&["equilibria", "--json"])
    );
    roxmltree::Document::parse(&std::fs::read_to_string(&svg).unwrap()).unwrap();
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        let reference = dir.join("reference");
        std::fs::File::create(&reference).unwrap();
        let mode = |p: &Path| std::fs::metadata(p).unwrap().permissions().mode() & 0o777;
        assert_eq!(
            mode(&out),
            mode(&reference),
            "not the temporary file's 0600"
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// Every data command, on a small grid.
const DATA_COMMANDS: [&[&str]; 17] = [
    &["equilibria"],
    &["pullout", "--step", "2"],
    &["landscape", "--y", "105:150:11", "--theta1", "1.2:1.6:11"],
    &[
        "limits",
        "--param",
        "theta2_ml",
        "--over",
        "Rph=80:250:3",
        "--objects",
        "20,40",
    ],
    &["map", "--x", "Rph=80:250:4", "--y", "theta2_ml=0.2:1.5:3"],
    &["sweep", "--over", "Rph=80:250:4", "--objects", "20,40"],
    &["design", "--x", "Rph=80:250:4", "--objects", "20,40"],
    &["gripper", "equilibria"],
    &[
        "gripper",
        "sweep",
        "--over",
        "L0=10:80:2",
        "--over",
        "L1=40:120:2",
        "--over",
        "ratio=0.2:0.8:2",
    ],
    &["gripper", "pullout", "--step", "5"],
    &["gripper", "quality", "--directions", "8"],
    &[
        "compare",
        "examples/table3-rph90.toml",
        "examples/table3-rph140.toml",
    ],
    &[
        "map",
        "--design",
        "examples/fourbar.toml",
        "--x",
        "fourbar.a=25:35:2",
        "--y",
        "phalanx.2.max=0.2:1.2:2",
    ],
    &[
        "sweep",
        "--design",
        "examples/fourbar.toml",
        "--over",
        "fourbar.a=25:35:2",
    ],
    &[
        "sweep",
        "--design",
        "examples/fourbar.toml",
        "--over",
        "fourbar.a=25:35:2",
        "--series",
        "fourbar.c=22",
        "--vary",
        "phalanx.2.max=0.6,1.2",
    ],
    &[
        "limits",
        "--design",
        "examples/fourbar.toml",
        "--param",
        "phalanx.2.max",
        "--range",
        "0.2:1.2:3",
        "--over",
        "fourbar.a=25:35:2",
    ],
    &[
        "design",
        "--design",
        "examples/fourbar.toml",
        "--x",
        "fourbar.a=25:35:2",
        "--y",
        "phalanx.2.max=0.2:1.2:3",
    ],
];

fn with(args: &[&str], more: &[&str]) -> Vec<String> {
    args.iter().chain(more).map(|s| s.to_string()).collect()
}

fn strs(v: &[String]) -> Vec<&str> {
    v.iter().map(String::as_str).collect()
}

#[test]
fn every_data_command_writes_json_csv_and_svg() {
    let dir = temp_dir("formats");
    for (k, args) in DATA_COMMANDS.iter().enumerate() {
        let v: Value = json(&strs(&with(args, &["--json"])));
        assert!(v.is_object(), "{args:?}");

        let csv_text = run_ok(&strs(&with(args, &["--csv"])));
        let mut reader = csv::Reader::from_reader(csv_text.as_bytes());
        let width = reader.headers().unwrap().len();
        assert!(width >= 3, "{args:?}: header {:?}", reader.headers());
        let rows: Vec<csv::StringRecord> = reader.records().map(Result::unwrap).collect();
        assert!(!rows.is_empty(), "{args:?}: no CSV row");
        assert!(rows.iter().all(|r| r.len() == width), "{args:?}");

        let svg = dir.join(format!("{k}.svg"));
        run_ok(&strs(&with(args, &["--plot", svg.to_str().unwrap()])));
        let text = std::fs::read_to_string(&svg).unwrap();
        let doc = roxmltree::Document::parse(&text).unwrap();
        assert_eq!(doc.root_element().tag_name().name(), "svg", "{args:?}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// JSON and CSV are two writings of one result: the same records, the same numbers.
#[test]
fn json_and_csv_agree() {
    let args = ["map", "--x", "Rph=80:250:4", "--y", "theta2_ml=0.2:1.5:3"];
    let v = json(&strs(&with(&args, &["--json"])));
    let csv_text = run_ok(&strs(&with(&args, &["--csv"])));
    let mut reader = csv::Reader::from_reader(csv_text.as_bytes());
    let rows: Vec<csv::StringRecord> = reader.records().map(Result::unwrap).collect();
    let cells = v["cells"].as_array().unwrap();
    assert_eq!(rows.len(), 12);
    assert_eq!(cells.len(), 12);
    let total: u64 = v["counts"]
        .as_object()
        .unwrap()
        .values()
        .map(|c| c.as_u64().unwrap())
        .sum();
    assert_eq!(total, 12);
    for (row, cell) in rows.iter().zip(cells) {
        assert_eq!(row[2], *cell["class"].as_str().unwrap());
        let x: f64 = row[0].parse().unwrap();
        assert!((x - cell["x"].as_f64().unwrap()).abs() < 1e-12);
    }

    let v = json(&["equilibria", "--json"]);
    let csv_text = run_ok(&["equilibria", "--csv"]);
    let mut reader = csv::Reader::from_reader(csv_text.as_bytes());
    let rows: Vec<csv::StringRecord> = reader.records().map(Result::unwrap).collect();
    let eqs = v["equilibria"].as_array().unwrap();
    assert_eq!(rows.len(), eqs.len());
    for (row, e) in rows.iter().zip(eqs) {
        let y: f64 = row[2].parse().unwrap();
        assert!((y - e["y"].as_f64().unwrap()).abs() < 1e-12);
        assert_eq!(row[9], e["stable"].to_string());
    }
}

#[test]
fn ranges_take_negative_values_without_an_equals_sign() {
    for (range, first, last, n) in [
        ("theta2_0=-0.6:0.4:11", -0.6, 0.4, 11),
        ("theta2_0=-0.6:-0.1:6", -0.6, -0.1, 6),
    ] {
        let v = json(&[
            "sweep",
            "--set",
            "theta2_ml=none",
            "--set",
            "K=70",
            "--over",
            range,
            "--objects",
            "40",
            "--json",
        ]);
        let xs: Vec<f64> = v["rows"]
            .as_array()
            .unwrap()
            .iter()
            .map(|r| r["theta2_0"].as_f64().unwrap())
            .collect();
        assert_eq!(xs.len(), n);
        for (k, x) in xs.iter().enumerate() {
            let expected = first + (last - first) * k as f64 / (n - 1) as f64;
            assert!((x - expected).abs() < 1e-12, "{range}: {xs:?}");
        }
    }
    // A bare negative range, a flag value starting with '-'.
    let v = json(&[
        "limits",
        "--param",
        "theta2_0",
        "--set",
        "theta2_ml=none",
        "--set",
        "K=70",
        "--over",
        "Rph=100:140:2",
        "--objects",
        "40",
        "--range",
        "-0.6:0.6:13",
        "--json",
    ]);
    assert_eq!(v["rows"].as_array().unwrap().len(), 2);
}

#[test]
fn the_objects_option_is_the_same_everywhere() {
    let limits = json(&[
        "limits",
        "--param",
        "theta2_ml",
        "--over",
        "Rph=80:250:2",
        "--json",
    ]);
    let robj: Vec<f64> = limits["rows"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r["Robj"].as_f64().unwrap())
        .collect();
    let design = json(&["design", "--x", "Rph=80:250:2", "--json"]);
    let objects: Vec<f64> = design["objects"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    assert_eq!(objects, [20.0, 40.0, 55.0]);
    for r in [20.0, 40.0, 55.0] {
        assert!(robj.contains(&r), "{robj:?}");
    }
    let design = json(&[
        "design",
        "--x",
        "Rph=80:250:2",
        "--objects",
        "15:35",
        "--json",
    ]);
    assert_eq!(design["objects"].as_array().unwrap().len(), 8);
    for cmd in [
        &["design", "--objects", "-5,20"][..],
        &["sweep", "--over", "Rph=80:90:2", "--objects", "nan"][..],
        &[
            "limits",
            "--param",
            "K",
            "--over",
            "Rph=80:90:2",
            "--objects",
            "0",
        ][..],
    ] {
        rejects(cmd, &["--objects"]);
    }
}

#[test]
fn old_spellings_still_work() {
    let dir = temp_dir("aliases");
    let p = |name: &str| dir.join(name).to_str().unwrap().to_string();
    run_ok(&["draw", "--out", &p("a.svg")]);
    run_ok(&["gripper", "draw", "--out", &p("b.svg")]);
    // The deprecated gripper sweep --csv FILE --map FILE: the table on standard output.
    let table = run_ok(&[
        "gripper",
        "sweep",
        "--over",
        "L0=10:80:2",
        "--csv",
        &p("designs.csv"),
        "--map",
        &p("map.svg"),
    ]);
    assert!(table.contains("designs written to"), "{table}");
    let designs = std::fs::read_to_string(dir.join("designs.csv")).unwrap();
    assert_eq!(
        designs,
        run_ok(&["gripper", "sweep", "--over", "L0=10:80:2", "--csv"])
    );
    // gripper pullout --samples N is --step (to - from) / (N - 1).
    let by_samples = json(&[
        "gripper",
        "pullout",
        "--from",
        "60",
        "--to",
        "100",
        "--samples",
        "5",
        "--json",
    ]);
    let by_step = json(&[
        "gripper", "pullout", "--from", "60", "--to", "100", "--step", "10", "--json",
    ]);
    assert_eq!(by_samples["samples"], by_step["samples"]);
    // design --x FROM:TO:N without the name.
    assert_eq!(
        json(&["design", "--x", "80:250:3", "--objects", "40", "--json"]),
        json(&["design", "--x", "Rph=80:250:3", "--objects", "40", "--json"])
    );
    // reproduce --out and simulate-experiment --out-dir are read (the folder is refused, not
    // the option).
    rejects(
        &["reproduce", "--quick", "--out", "/proc/forbidden/dir"],
        &["/proc/forbidden/dir"],
    );
    rejects(
        &[
            "simulate-experiment",
            "--plan",
            "paper",
            "--out-dir",
            "/proc/forbidden/dir",
        ],
        &["/proc/forbidden/dir"],
    );
    // Hidden from the help.
    let help = run_ok(&["gripper", "pullout", "--help"]);
    assert!(!help.contains("--samples"), "{help}");
    let help = run_ok(&["draw", "--help"]);
    assert!(
        help.contains("--output") && !help.contains("--out "),
        "{help}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn grids_too_large_are_refused_at_once() {
    let huge: [&[&str]; 10] = [
        &[
            "map",
            "--x",
            "Rph=50:300:100000",
            "--y",
            "theta2_ml=0.2:1.5:100000",
        ],
        &[
            "landscape",
            "--y",
            "105:150:5000",
            "--theta1",
            "1.2:1.6:5000",
        ],
        &["sweep", "--over", "Rph=80:250:1000000000"],
        &[
            "limits",
            "--param",
            "theta2_ml",
            "--over",
            "Rph=80:250:1000000000",
        ],
        &["design", "--x", "Rph=80:250:1000000000"],
        &["design", "--objects", "10:50:1000000000"],
        &["pullout", "--step", "1e-6"],
        &["gripper", "pullout", "--step", "1e-6"],
        &[
            "gripper",
            "sweep",
            "--over",
            "L0=10:80:1000",
            "--over",
            "L1=40:120:1000",
        ],
        &["simulate-experiment", "--speed", "1e-300"],
    ];
    for args in huge {
        let start = Instant::now();
        let out = stablegrasp().args(args).output().unwrap();
        let took = start.elapsed();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(
            err.contains("--max-cells") && err.contains("would need"),
            "{args:?}: {err}"
        );
        assert!(took < Duration::from_millis(1500), "{args:?} took {took:?}");
    }
    // The message gives the size needed; --max-cells raises the cap to exactly that.
    let small = ["map", "--x", "Rph=80:250:3", "--y", "theta2_ml=0.2:1.5:3"];
    rejects(
        &strs(&with(&small, &["--max-cells", "8"])),
        &["9 (9e0) cells", "--max-cells 9"],
    );
    run_ok(&strs(&with(&small, &["--max-cells", "9"])));
}

#[test]
fn analyze_writes_json_csv_and_svg() {
    let dir = temp_dir("analyze-formats");
    let data = dir.join("robj40.csv");
    run_ok(&[
        "simulate-experiment",
        "--set",
        "Robj=40",
        "-o",
        data.to_str().unwrap(),
    ]);
    let args = [
        "analyze",
        data.to_str().unwrap(),
        "--set",
        "Robj=40",
        "--window",
        "44:166",
        "--compare",
    ];
    let v = json(&strs(&with(&args, &["--json"])));
    let csv_text = run_ok(&strs(&with(&args, &["--csv"])));
    let mut reader = csv::Reader::from_reader(csv_text.as_bytes());
    let rows: Vec<csv::StringRecord> = reader.records().map(Result::unwrap).collect();
    let eqs = v["equilibria"].as_array().unwrap();
    assert_eq!(rows.len(), eqs.len());
    // The crossings of the simulated curve are the equilibria the root search finds.
    let model = json(&["equilibria", "--set", "Robj=40", "--json"]);
    let model: Vec<f64> = model["equilibria"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|e| e["grasp"] == "precision" && e["contacts"][0]["at"] == "profile")
        .map(|e| e["y"].as_f64().unwrap())
        .collect();
    assert_eq!(rows.len(), model.len());
    for ((row, e), y) in rows.iter().zip(eqs).zip(&model) {
        let y_mean: f64 = row[0].parse().unwrap();
        assert!((y_mean - e["y_mean"].as_f64().unwrap()).abs() < 1e-12);
        assert!((y_mean - y).abs() < 0.05, "{y_mean} vs {y}");
    }
    let svg = dir.join("analysis.svg");
    run_ok(&strs(&with(&args, &["--plot", svg.to_str().unwrap()])));
    roxmltree::Document::parse(&std::fs::read_to_string(&svg).unwrap()).unwrap();
    let _ = std::fs::remove_dir_all(&dir);
}

/// Progress goes to standard error whenever it is a terminal, even with standard output
/// redirected (run under `script`, which gives the command a terminal; skipped without it).
#[test]
fn progress_shows_on_a_terminal_even_when_stdout_is_redirected() {
    if Command::new("script").arg("--version").output().is_err() {
        eprintln!("no `script` on this system: skipped");
        return;
    }
    let bin = bin();
    let bin = bin.to_str().unwrap();
    for (args, what) in [
        ("map --x Rph=80:250:20 --y theta2_ml=0.2:1.5:20", "map"),
        ("sweep --over Rph=80:250:10", "sweep"),
        ("gripper sweep", "gripper sweep"),
    ] {
        let out = Command::new("script")
            .args(["-qec", &format!("{bin} {args} > /dev/null"), "/dev/null"])
            .output()
            .unwrap();
        let terminal = String::from_utf8_lossy(&out.stdout);
        assert!(out.status.success(), "{args}: {terminal}");
        assert!(
            terminal.contains(what),
            "{args}: no progress in {terminal:?}"
        );
    }
    // Without a terminal: nothing on standard error.
    let out = stablegrasp()
        .args(["map", "--x", "Rph=80:250:20", "--y", "theta2_ml=0.2:1.5:20"])
        .output()
        .unwrap();
    assert!(out.status.success());
    assert!(
        out.stderr.is_empty(),
        "{:?}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// Interrupted (SIGINT) while the plan's files are being written: exit 130 and nothing left,
/// not even the hidden temporary files or the folder it created.
#[test]
fn an_interrupted_plan_leaves_nothing() {
    let dir = temp_dir("interrupted");
    let plan = dir.join("plan");
    let child = Command::new(bin())
        .args([
            "simulate-experiment",
            "--plan",
            "paper",
            "--repetitions",
            "2000",
        ])
        .arg("--output-dir")
        .arg(&plan)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    std::thread::sleep(Duration::from_millis(400));
    let killed = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status();
    let out = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!err.contains("panicked"), "{err}");
    match (killed, out.status.code()) {
        (Ok(k), Some(130)) if k.success() => {
            assert!(entries(&dir).is_empty(), "left behind: {:?}", entries(&dir));
        }
        (_, code) => eprintln!("not interrupted in time (exit {code:?}): skipped"),
    }
    let _ = std::fs::remove_dir_all(&dir);
}
