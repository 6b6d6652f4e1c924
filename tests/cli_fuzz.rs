//! A fuzz of the command line: random combinations of every subcommand's real flags with
//! values good and bad (negatives, NaN, infinities, huge counts, garbage, unwritable paths),
//! from a fixed seed. No run may panic (exit 101 or "panicked"); every refusal is exit 2 with a
//! message; nothing else than success or refusal. The grids are kept small so that the whole fuzz
//! runs in seconds.

use std::time::{Duration, Instant};

/// SplitMix64: a tiny, well-known generator, so the cases are the same on every machine.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }

    fn pick<'a>(&mut self, items: &[&'a str]) -> &'a str {
        items[self.below(items.len())]
    }
}

/// Values that are wrong for almost every option.
const GARBAGE: &[&str] = &[
    "",
    "nan",
    "NaN",
    "-nan",
    "inf",
    "-inf",
    "-1",
    "0",
    "1e308",
    "-1e308",
    "1e-300",
    "99999999999999999999999",
    "abc",
    "=",
    ":",
    "::",
    "1:2",
    "2:1:5",
    "-5:5:3",
    "1:2:0",
    "1:2:1",
    "1:2:nan",
    "Rph=",
    "=1:2:3",
    "Rph=nan:2:3",
    "Rph=-1:1:2",
    "nope=1:2:3",
    "L0=1:2:3",
    "Rph=80:250:3,4",
    "--json",
    "-",
    "Robj=",
    "K=V1,V2",
    "\u{e9}\u{1F600}",
];

/// Design settings: some ordinary, some degenerate or invalid.
const SETS: &[&str] = &[
    "Rph=inf",
    "Rph=90",
    "Rph=-5",
    "Rph=nan",
    "theta2_ml=none",
    "theta2_ml=0.2",
    "theta2_ml=4",
    "K=70",
    "K=-1",
    "theta2_0=-0.3",
    "Robj=20",
    "Robj=140",
    "Robj=0",
    "Robj=1e9",
    "L1=60",
    "L2=0",
    "r1=0",
    "r2=1e-12",
    "d=-1",
    "Fa=0",
    "L0=nan",
    "nope=1",
    "Rph",
    "ratio=0.47",
];

struct Flag {
    name: &'static str,
    /// Plausible values; garbage and settings are drawn besides.
    values: &'static [&'static str],
}

const fn flag(name: &'static str, values: &'static [&'static str]) -> Flag {
    Flag { name, values }
}

/// A switch (no value).
const fn switch(name: &'static str) -> Flag {
    Flag { name, values: &[] }
}

const RANGES: &[&str] = &[
    "Rph=80:250:3",
    "theta2_ml=0.2:1.5:3",
    "theta2_0=-0.6:-0.1:3",
    "K=20:200:3",
    "Robj=20:55:3",
    "L1=60:90:2",
    "r1=5:20:3",
];
/// A cheap general design (a four-bar finger), by absolute path: the fuzz runs in a scratch folder.
const FOURBAR: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/examples/fourbar.toml");
const THREE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/examples/three-phalanx.toml");
const FIG5: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/examples/paper-fig5.toml");
const TABLE3_90: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/examples/table3-rph90.toml");
const TABLE3_140: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/examples/table3-rph140.toml");
const GENERAL_RANGES: &[&str] = &[
    "fourbar.a=25:35:2",
    "phalanx.2.max=0.2:1.2:3",
    "phalanx.2.radius=90:200:2",
    "Robj=10:30:2",
    "phalanx.3.max=0:1:2",
    "fourbar.branch=0:1:2",
    "tendon.force=1:2:2",
];
const GENERAL_SETS: &[&str] = &[
    "fourbar.a=25",
    "fourbar.a=-1",
    "phalanx.2.max=none",
    "phalanx.2.min=2",
    "phalanx.2.radius=inf",
    "Robj=200",
    "L0=nan",
    "phalanx.9.length=1",
];
const OBJECTS: &[&str] = &["20,40,55", "40", "15:35:3", "15:35", "-5,20", "0", "20:20"];
const PATHS: &[&str] = &[
    "@tmp/a.svg",
    "@tmp/b.svg",
    "/proc/forbidden/x.svg",
    "",
    "/",
    "@tmp/no/such/x",
];

fn commands() -> Vec<(Vec<&'static str>, Vec<Flag>)> {
    let design = || {
        vec![
            flag("--set", SETS),
            flag("--design", &["/nonexistent.toml", "@tmp"]),
        ]
    };
    let output = || {
        vec![
            switch("--json"),
            switch("--csv"),
            flag("--plot", PATHS),
            flag("-o", PATHS),
        ]
    };
    let sized = || {
        let mut v = output();
        v.push(flag("--max-cells", &["0", "1", "4", "1000", "-1", "abc"]));
        v
    };
    let with = |mut v: Vec<Flag>, more: Vec<Flag>| {
        v.extend(more);
        v
    };
    vec![
        (vec!["equilibria"], with(design(), output())),
        (
            vec!["pullout"],
            with(
                design(),
                with(
                    sized(),
                    vec![
                        flag("--from", &["40", "100", "-50", "200"]),
                        flag("--to", &["60", "150", "40"]),
                        flag("--step", &["5", "10", "-1", "0", "1e-9"]),
                        switch("--reverse"),
                        flag("--vary", &["Robj=20,40", "Rph=80,inf", "Robj=", "x=1"]),
                        flag("--series", &["Rph=90,r1=10", "Rph", "Robj=30"]),
                    ],
                ),
            ),
        ),
        (
            vec!["landscape"],
            with(
                design(),
                with(
                    sized(),
                    vec![
                        flag(
                            "--y",
                            &["105:150:7", "y=105:150:5", "-10:10:4", "theta1=1:2:3"],
                        ),
                        flag("--theta1", &["1.2:1.6:7", "-3:3:5", "theta1=0:1:3"]),
                        flag("--surface", PATHS),
                    ],
                ),
            ),
        ),
        (
            vec!["limits", "--param", "theta2_ml", "--over", "Rph=80:250:3"],
            with(
                design(),
                with(
                    sized(),
                    vec![
                        flag("--objects", OBJECTS),
                        flag(
                            "--range",
                            &["0.2:1.5:8", "-0.6:0.6:5", "theta2_ml=0.2:1.5:5"],
                        ),
                        flag("--tolerance", &["1e-3", "0", "-1", "1e-30"]),
                    ],
                ),
            ),
        ),
        (
            vec!["map", "--x", "Rph=80:250:3", "--y", "theta2_ml=0.2:1.5:3"],
            with(design(), with(sized(), vec![flag("--x", RANGES)])),
        ),
        (
            vec!["sweep", "--over", "Rph=80:250:3"],
            with(
                design(),
                with(
                    sized(),
                    vec![
                        flag("--objects", OBJECTS),
                        flag("--vary", &["r1=10,15", "Rph=80,inf"]),
                    ],
                ),
            ),
        ),
        (
            vec!["design"],
            with(
                design(),
                with(
                    sized(),
                    vec![
                        flag("--objects", OBJECTS),
                        flag("--space", &["limit", "spring", "other"]),
                        flag(
                            "--x",
                            &["Rph=80:250:3", "80:250:3", "K=20:200:3", "Robj=1:2:3"],
                        ),
                    ],
                ),
            ),
        ),
        (
            vec!["draw", "-o", "@tmp/draw.svg"],
            with(
                design(),
                vec![
                    flag("-o", PATHS),
                    flag("--at", &["120", "-5", "1000"]),
                    flag("--equilibrium", &["1", "2", "0", "99"]),
                ],
            ),
        ),
        (
            vec!["simulate-experiment"],
            with(
                design(),
                vec![
                    flag("--start", &["44", "-10", "300"]),
                    flag("--end", &["120", "60", "-1"]),
                    flag("--speed", &["15.7", "1000", "0", "1e-300"]),
                    flag("--rate", &["20", "1", "0", "1e9"]),
                    flag("--noise", &["0", "0.01", "-1"]),
                    flag("--seed", &["1", "7"]),
                    flag("--crosstalk", &["0", "0.05"]),
                    flag("--repetitions", &["1", "2", "0", "100000"]),
                    flag("-o", PATHS),
                    flag("--max-cells", &["10", "1000000"]),
                ],
            ),
        ),
        (
            vec!["limits"],
            vec![
                flag("--param", &["theta2_ml", "K", "theta2_0", "Rph", "nope"]),
                flag("--over", RANGES),
                flag("--objects", OBJECTS),
            ],
        ),
        (vec!["map"], vec![flag("--x", RANGES), flag("--y", RANGES)]),
        (
            vec!["analyze"],
            with(
                design(),
                vec![
                    flag("--manifest", &["/nonexistent.csv", "@tmp"]),
                    flag("--crosstalk", &["0", "0.1"]),
                    flag("--smooth", &["0", "5", "4"]),
                    flag("--window", &["60:120", "-5:5", "2:1"]),
                    switch("--json"),
                ],
            ),
        ),
        (
            vec!["gripper", "equilibria"],
            with(
                design(),
                with(
                    output(),
                    vec![flag("--left-set", SETS), flag("--right-set", SETS)],
                ),
            ),
        ),
        (
            vec!["gripper", "equilibria", "--left", THREE],
            with(
                output(),
                vec![
                    flag("--right", &[FOURBAR, FIG5, "/nonexistent.toml"]),
                    flag(
                        "--left-set",
                        &[
                            "phalanx.3.max=0.6",
                            "phalanx.3.max",
                            "phalanx.9.max=1",
                            "Robj=-1",
                            "L0=nan",
                        ],
                    ),
                    flag(
                        "--right-set",
                        &["Rph=90", "phalanx.2.radius=90", "Robj=30", "tendon.force=0"],
                    ),
                ],
            ),
        ),
        (
            vec!["gripper", "pullout", "--left", THREE],
            with(
                output(),
                vec![
                    flag("--right", &[FOURBAR, FIG5, "/nonexistent.toml"]),
                    flag("--from", &["60", "-20"]),
                    flag("--to", &["120", "50"]),
                    flag("--step", &["5", "0", "-1"]),
                    flag("--left-set", &["phalanx.3.max=0.6", "Robj=-1"]),
                ],
            ),
        ),
        (
            vec!["gripper", "quality", "--left", THREE],
            with(
                output(),
                vec![
                    flag("--right", &[FOURBAR, FIG5, "/nonexistent.toml"]),
                    flag("--directions", &["4", "0", "x"]),
                    flag("--right-set", &["Rph=90", "Robj=30"]),
                ],
            ),
        ),
        (
            vec!["gripper", "sweep"],
            vec![
                flag("--design", &[THREE, "/nonexistent.toml"]),
                flag(
                    "--over",
                    &[
                        "L0=10:80:2",
                        "L1=40:120:2",
                        "ratio=0.2:0.8:2",
                        "L1=-5:5:2",
                        "L0=1:2:1",
                    ],
                ),
                switch("--json"),
                switch("--csv"),
                flag("--plot", PATHS),
                flag("-o", PATHS),
                flag("--map-axes", &["L0,L1", "L1,ratio", "L0", "x,y"]),
                flag("--map-at", &["0.5", "-1", "nan"]),
                flag("--threads", &["1", "0"]),
                flag("--max-cells", &["1", "100"]),
            ],
        ),
        (
            vec!["gripper", "pullout"],
            with(
                design(),
                with(
                    sized(),
                    vec![
                        flag("--from", &["60", "-20"]),
                        flag("--to", &["120", "50"]),
                        flag("--step", &["5", "20", "0", "-1"]),
                        flag("--samples", &["3", "1", "0"]),
                    ],
                ),
            ),
        ),
        (
            vec![
                "map",
                "--design",
                FOURBAR,
                "--x",
                "fourbar.a=25:35:2",
                "--y",
                "phalanx.2.max=0.2:1.2:2",
            ],
            with(
                output(),
                vec![
                    flag("--x", GENERAL_RANGES),
                    flag("--y", GENERAL_RANGES),
                    flag("--set", GENERAL_SETS),
                    flag(
                        "--metric",
                        &["basin", "holding_force", "barrier", "stiffness", "nope"],
                    ),
                ],
            ),
        ),
        (
            vec!["sweep", "--design", FOURBAR, "--over", "fourbar.a=25:35:2"],
            with(
                output(),
                vec![
                    flag("--over", GENERAL_RANGES),
                    flag("--objects", OBJECTS),
                    flag("--set", GENERAL_SETS),
                    flag(
                        "--vary",
                        &[
                            "fourbar.b=40,45",
                            "phalanx.2.max=0.5,1",
                            "fourbar.a=30,31",
                            "Robj=20,30",
                            "fourbar.b=",
                            "fourbar.b=x",
                            "nope=1",
                        ],
                    ),
                    flag(
                        "--series",
                        &[
                            "fourbar.c=20,phalanx.2.max=0.9",
                            "fourbar.b=44",
                            "fourbar.b",
                            "fourbar.b=1e9",
                            "fourbar.c=20,fourbar.c=21",
                        ],
                    ),
                ],
            ),
        ),
        (
            vec![
                "limits",
                "--design",
                FOURBAR,
                "--param",
                "phalanx.2.max",
                "--range",
                "0.2:1.2:3",
                "--over",
                "fourbar.a=25:35:2",
            ],
            with(
                output(),
                vec![
                    flag(
                        "--param",
                        &["phalanx.2.max", "fourbar.a", "nope", "phalanx.2"],
                    ),
                    flag("--range", &["0.2:1.2:3", "1:0:3", "phalanx.2.max=0:1:2"]),
                    flag("--grasp", &["precision", "power", "any", "firm"]),
                    flag("--tolerance", &["1e-3", "0", "-1"]),
                    flag("--objects", OBJECTS),
                    flag("--set", GENERAL_SETS),
                    flag("--metric", &["holding_force", "stiffness", "basin", "nope"]),
                ],
            ),
        ),
        (
            vec![
                "design",
                "--design",
                FOURBAR,
                "--x",
                "fourbar.a=25:35:2",
                "--y",
                "phalanx.2.max=0.2:1.2:3",
            ],
            with(
                output(),
                vec![
                    flag("--x", GENERAL_RANGES),
                    flag("--y", GENERAL_RANGES),
                    flag("--objective", &["margin", "holding_force", "x"]),
                    flag("--objects", OBJECTS),
                ],
            ),
        ),
        (
            vec!["compare", TABLE3_90, TABLE3_140],
            with(
                output(),
                vec![flag("--objects", OBJECTS), flag("--set", SETS)],
            ),
        ),
        (
            vec!["compare", FIG5, TABLE3_140],
            with(
                output(),
                vec![
                    flag("--objects", OBJECTS),
                    flag("--set", &["Robj=30", "Fa=10"]),
                ],
            ),
        ),
        (
            vec!["compare", FOURBAR, FIG5],
            with(
                output(),
                vec![
                    flag("--objects", &["20", "30", "0", "200"]),
                    flag("--set", GENERAL_SETS),
                ],
            ),
        ),
        (
            vec![
                "pullout", "--design", THREE, "--from", "60", "--to", "120", "--step", "5",
            ],
            with(
                sized(),
                vec![
                    flag(
                        "--vary",
                        &[
                            "phalanx.3.radius=60,120",
                            "Robj=15,25",
                            "tendon.force=",
                            "x=1",
                        ],
                    ),
                    flag(
                        "--series",
                        &[
                            "phalanx.3.max=0.6,tendon.force=10",
                            "Robj=30",
                            "phalanx.9.length=1",
                        ],
                    ),
                    flag("--set", GENERAL_SETS),
                    switch("--reverse"),
                ],
            ),
        ),
        (
            vec!["gripper", "quality"],
            with(
                design(),
                with(
                    output(),
                    vec![flag("--directions", &["8", "1", "0", "5000", "x"])],
                ),
            ),
        ),
        (
            vec!["tolerance", "--tol", "L1=0.2"],
            with(
                design(),
                with(
                    output(),
                    vec![
                        flag(
                            "--tol",
                            &["Rph=2", "L1=0", "L1=-1", "nope=1", "ratio=0.01", "Rph"],
                        ),
                        flag("--samples", &["4", "0", "-1", "100000"]),
                        flag("--objects", OBJECTS),
                    ],
                ),
            ),
        ),
        (
            vec!["equilibria", "--sensitivity"],
            with(design(), output()),
        ),
        (
            vec!["close", "--y0", "130"],
            with(
                design(),
                with(
                    output(),
                    vec![
                        flag("--y0", &["130", "100", "0", "-5", "1000", "nan"]),
                        flag("--start", &["1.5,0.7", "1.5", "9,9", "a,b"]),
                    ],
                ),
            ),
        ),
        (
            vec!["close", "--design", FOURBAR, "--y0", "130"],
            with(
                output(),
                vec![
                    flag("--y0", &["130", "150", "0", "-5", "1000", "nan", "20"]),
                    flag(
                        "--start",
                        &["1.5,0.7", "1.5", "9,9", "a,b", "1,-2", "3.1,0.5"],
                    ),
                    flag("--set", GENERAL_SETS),
                ],
            ),
        ),
        (
            vec!["equilibria", "--design", FOURBAR],
            with(output(), vec![flag("--set", GENERAL_SETS)]),
        ),
        (
            vec!["equilibria", "--design", FOURBAR, "--sensitivity"],
            with(output(), vec![flag("--set", GENERAL_SETS)]),
        ),
        (
            vec![
                "tolerance",
                "--design",
                FOURBAR,
                "--tol",
                "fourbar.a=0.1",
                "--samples",
                "2",
            ],
            with(
                output(),
                vec![
                    flag(
                        "--tol",
                        &[
                            "phalanx.2.length=0.1",
                            "fourbar.torque=±1",
                            "fourbar.a=0",
                            "fourbar.a=-1",
                            "fourbar.branch=1",
                            "phalanx.1.radius=1",
                            "nope=1",
                            "L0",
                            "phalanx.2.max=10",
                        ],
                    ),
                    flag("--samples", &["0", "2", "-1"]),
                    flag("--objects", OBJECTS),
                    flag("--set", GENERAL_SETS),
                ],
            ),
        ),
        (
            vec!["gripper", "draw", "-o", "@tmp/gripper.svg"],
            with(
                design(),
                vec![flag("-o", PATHS), flag("--equilibrium", &["1", "0", "50"])],
            ),
        ),
    ]
}

#[test]
fn random_command_lines_never_panic_and_refuse_with_exit_2() {
    let tmp = std::env::temp_dir().join(format!("stablegrasp-fuzz-{}", std::process::id()));
    std::fs::create_dir_all(&tmp).unwrap();
    let tmp_text = tmp.to_str().unwrap().to_string();
    let bin = assert_cmd::cargo::cargo_bin("stablegrasp");
    let commands = commands();
    let mut rng = Rng(0x5EED_2026);
    let started = Instant::now();
    let (mut ok, mut refused, mut runs) = (0, 0, 0);
    // A fixed number of cases, and a time budget so that a slow machine stays within limits.
    while runs < 800 && started.elapsed() < Duration::from_secs(40) {
        runs += 1;
        let (sub, flags) = &commands[rng.below(commands.len())];
        let mut args: Vec<String> = sub.iter().map(|s| s.replace("@tmp", &tmp_text)).collect();
        for _ in 0..rng.below(5) {
            let f = &flags[rng.below(flags.len())];
            args.push(f.name.to_string());
            if f.values.is_empty() {
                continue;
            }
            let value = match rng.below(10) {
                0..=6 => rng.pick(f.values),
                7 | 8 => rng.pick(GARBAGE),
                _ => rng.pick(SETS),
            };
            args.push(value.replace("@tmp", &tmp_text));
        }
        let out = std::process::Command::new(&bin)
            .args(&args)
            .current_dir(&tmp)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        let code = out.status.code();
        assert!(
            !err.contains("panicked") && code != Some(101),
            "panic: stablegrasp {args:?}\n{err}"
        );
        match code {
            Some(0) => ok += 1,
            Some(2) => {
                refused += 1;
                if std::env::var_os("FUZZ_VERBOSE").is_some() {
                    eprintln!("refused {args:?}: {}", err.lines().next().unwrap_or(""));
                }
                // Notes for people (`objects: Robj = 40 mm from ...`) may come first.
                assert!(
                    err.lines().any(|l| l.starts_with("error")),
                    "refusal without a message: {args:?}: {err:?}"
                );
            }
            other => panic!("exit {other:?}: stablegrasp {args:?}\n{err}"),
        }
    }
    eprintln!("{runs} command lines: {ok} succeeded, {refused} refused");
    // The fuzz exercises both sides.
    assert!(ok > 0 && refused > 0, "{ok} succeeded, {refused} refused");
    let _ = std::fs::remove_dir_all(&tmp);
}
