//! `stablegrasp serve`, end to end over loopback: every endpoint answers byte for byte what the
//! CLI prints for the same design and options (the binary run beside it is the independent
//! source), bad input gets HTTP 400 with the CLI's own message, the grid caps hold, 500
//! requests from 50 concurrent clients all succeed in bounded time (p99 printed), a long
//! computation does not hold up a short one, and the server listens on 127.0.0.1 only unless
//! told otherwise.

use std::io::{BufRead, BufReader};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

const BIN: &str = env!("CARGO_BIN_EXE_stablegrasp");

/// A running `stablegrasp serve --port 0` (any free port), killed when dropped.
struct Server {
    child: Child,
    url: String,
}

impl Server {
    fn start(extra: &[&str]) -> Server {
        let mut child = Command::new(BIN)
            .args(["serve", "--port", "0"])
            .args(extra)
            .stdout(Stdio::piped())
            .stderr(Stdio::inherit())
            .spawn()
            .expect("start the server");
        let mut line = String::new();
        let stdout = child.stdout.take().expect("stdout");
        BufReader::new(stdout)
            .read_line(&mut line)
            .expect("the URL line");
        let url = line
            .split_whitespace()
            .find(|w| w.starts_with("http://"))
            .unwrap_or_else(|| panic!("no URL in {line:?}"))
            .trim_end_matches('/')
            .to_string();
        Server { child, url }
    }
}

impl Drop for Server {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

fn runtime() -> tokio::runtime::Runtime {
    tokio::runtime::Builder::new_multi_thread()
        .worker_threads(2)
        .enable_all()
        .build()
        .unwrap()
}

/// GET `url/api/path` with `query`: the status and the body.
async fn get(
    client: &reqwest::Client,
    base: &str,
    path: &str,
    query: &[(&str, &str)],
) -> (u16, Vec<u8>) {
    let url = reqwest::Url::parse_with_params(&format!("{base}/api/{path}"), query).unwrap();
    let res = client.get(url).send().await.expect("the request");
    let status = res.status().as_u16();
    (status, res.bytes().await.expect("the body").to_vec())
}

/// The CLI's standard output for `args`; it must succeed.
fn cli(args: &[String]) -> Vec<u8> {
    let out = Command::new(BIN).args(args).output().unwrap();
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    out.stdout
}

/// The CLI's message for `args`, which must fail with exit code 2: its standard error without
/// the `error: ` prefix.
fn cli_error(args: &[String]) -> String {
    let out = Command::new(BIN).args(args).output().unwrap();
    assert_eq!(out.status.code(), Some(2), "{args:?}");
    let err = String::from_utf8(out.stderr).unwrap();
    err.trim_end()
        .strip_prefix("error: ")
        .unwrap_or_else(|| panic!("{err:?}"))
        .to_string()
}

/// `--set K=V` for each setting.
fn sets(design: &[(&str, &str)]) -> Vec<String> {
    design
        .iter()
        .flat_map(|(k, v)| ["--set".to_string(), format!("{k}={v}")])
        .collect()
}

fn args(words: &[&str], design: &[(&str, &str)]) -> Vec<String> {
    let mut v: Vec<String> = words.iter().map(|w| w.to_string()).collect();
    v.extend(sets(design));
    v
}

/// Designs that take every branch of the model: the default, a straight phalanx without limit,
/// a spring, a large object, a short distal phalanx.
const DESIGNS: &[&[(&str, &str)]] = &[
    &[],
    &[("Rph", "inf"), ("theta2_ml", "none")],
    &[("K", "60"), ("theta2_0", "0.4"), ("Robj", "30")],
    &[("Robj", "55"), ("Rph", "90"), ("r1", "12")],
    &[("L2", "60"), ("d", "5"), ("theta2_ml", "0.3")],
];

fn assert_same(what: &str, api: &(u16, Vec<u8>), cli: &[u8]) {
    assert_eq!(api.0, 200, "{what}: {}", String::from_utf8_lossy(&api.1));
    assert!(
        api.1 == cli,
        "{what}: the API's body differs from the CLI's ({} vs {} bytes)",
        api.1.len(),
        cli.len()
    );
}

#[test]
fn every_endpoint_answers_what_the_cli_prints() {
    let server = Server::start(&[]);
    let client = reqwest::Client::new();
    let dir = tempfile::tempdir().unwrap();
    runtime().block_on(async {
        for design in DESIGNS {
            let q = |extra: &[(&'static str, &'static str)]| -> Vec<(&str, &str)> {
                design.iter().chain(extra).copied().collect()
            };
            let get = |path: &'static str, query: Vec<(&'static str, &'static str)>| {
                let (client, base) = (&client, server.url.clone());
                async move { get(client, &base, path, &query).await }
            };
            let name = format!("{design:?}");
            let api = get("equilibria", q(&[])).await;
            assert_same(&name, &api, &cli(&args(&["equilibria", "--json"], design)));
            let api = get("equilibria", q(&[("format", "csv")])).await;
            assert_same(&name, &api, &cli(&args(&["equilibria", "--csv"], design)));
            let api = get("pullout", q(&[])).await;
            assert_same(&name, &api, &cli(&args(&["pullout", "--json"], design)));
            let api = get(
                "pullout",
                q(&[
                    ("reverse", "true"),
                    ("from", "60"),
                    ("to", "180"),
                    ("step", "1.5"),
                ]),
            )
            .await;
            let words = [
                "pullout",
                "--json",
                "--reverse",
                "--from",
                "60",
                "--to",
                "180",
                "--step",
                "1.5",
            ];
            assert_same(&name, &api, &cli(&args(&words, design)));
            let api = get("pullout", q(&[("format", "csv")])).await;
            assert_same(&name, &api, &cli(&args(&["pullout", "--csv"], design)));
            let api = get("landscape", q(&[])).await;
            assert_same(&name, &api, &cli(&args(&["landscape", "--json"], design)));
            let axes = [("y", "100:160:31"), ("theta1", "1.0:1.6:25")];
            let api = get("landscape", q(&axes)).await;
            let words = [
                "landscape",
                "--json",
                "--y",
                "100:160:31",
                "--theta1",
                "1.0:1.6:25",
            ];
            assert_same(&name, &api, &cli(&args(&words, design)));
            // The map scans two parameters the design leaves free.
            let (x, y) = if design.iter().any(|(k, _)| *k == "Rph" || *k == "theta2_ml") {
                (("x", "Fa:5:20:7"), ("y", "r2:3:6:5"))
            } else {
                (("x", "Rph:80:250:12"), ("y", "theta2_ml:-0.2:1.4:9"))
            };
            let cli_axis = |a: &str| a.replacen(':', "=", 1);
            let words = ["map", "--x", &cli_axis(x.1), "--y", &cli_axis(y.1)];
            let api = get("map", q(&[x, y])).await;
            let mut json = words.to_vec();
            json.push("--json");
            assert_same(&name, &api, &cli(&args(&json, design)));
            let mut csv = words.to_vec();
            csv.push("--csv");
            let api = get("map", q(&[x, y, ("format", "csv")])).await;
            assert_same(&name, &api, &cli(&args(&csv, design)));
            // The figures: the same SVG as the CLI's --plot and draw.
            let svg = dir.path().join("figure.svg");
            let svg_arg = svg.to_str().unwrap();
            let api = get("figure/map", q(&[x, y])).await;
            let mut plot = words.to_vec();
            plot.extend(["--plot", svg_arg]);
            cli(&args(&plot, design));
            assert_same(&name, &api, &std::fs::read(&svg).unwrap());
            let api = get("figure/landscape", q(&[])).await;
            cli(&args(&["landscape", "--plot", svg_arg], design));
            assert_same(&name, &api, &std::fs::read(&svg).unwrap());
            let api = get("figure/drawing", q(&[])).await;
            cli(&args(&["draw", "-o", svg_arg], design));
            assert_same(&name, &api, &std::fs::read(&svg).unwrap());
            let api = get("figure/drawing", q(&[("equilibrium", "1")])).await;
            cli(&args(
                &["draw", "--equilibrium", "1", "-o", svg_arg],
                design,
            ));
            assert_same(&name, &api, &std::fs::read(&svg).unwrap());
        }
    });
}

#[test]
fn the_pullout_figure_draws_both_directions() {
    let server = Server::start(&[]);
    let client = reqwest::Client::new();
    runtime().block_on(async {
        let (status, body) = get(&client, &server.url, "figure/pullout", &[("Rph", "inf")]).await;
        assert_eq!(status, 200);
        let text = String::from_utf8(body).unwrap();
        let doc = roxmltree::Document::parse(&text).expect("well-formed SVG");
        let texts: Vec<&str> = doc.descendants().filter_map(|n| n.text()).collect();
        for label in ["pulled out", "pushed in", "Rph ∞ (straight)"] {
            assert!(
                texts.iter().any(|t| t.contains(label)),
                "no {label:?} in the figure's texts"
            );
        }
    });
}

#[test]
fn the_design_toml_reads_back_through_the_cli() {
    let server = Server::start(&[]);
    let client = reqwest::Client::new();
    let design = [
        ("Rph", "inf"),
        ("theta2_ml", "none"),
        ("r1", "12.25"),
        ("K", "33"),
    ];
    let (status, body) = runtime().block_on(get(&client, &server.url, "design.toml", &design));
    assert_eq!(status, 200);
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("design.toml");
    std::fs::write(&file, body).unwrap();
    let from_file = cli(&[
        "equilibria".into(),
        "--json".into(),
        "--design".into(),
        file.to_str().unwrap().into(),
    ]);
    assert_eq!(from_file, cli(&args(&["equilibria", "--json"], &design)));
}

/// A bad request: the endpoint, its query, and the CLI's arguments for the same input.
type BadCase = (&'static str, Vec<(&'static str, &'static str)>, Vec<String>);

#[test]
fn bad_input_gets_400_with_the_clis_message() {
    let server = Server::start(&[]);
    let client = reqwest::Client::new();
    runtime().block_on(async {
        // (endpoint, query, the CLI's arguments for the same input)
        let cases: Vec<BadCase> = vec![
            (
                "equilibria",
                vec![("Rph", "abc")],
                args(&["equilibria"], &[("Rph", "abc")]),
            ),
            (
                "equilibria",
                vec![("r1", "-3")],
                args(&["equilibria"], &[("r1", "-3")]),
            ),
            (
                "equilibria",
                vec![("Robj", "0")],
                args(&["equilibria"], &[("Robj", "0")]),
            ),
            (
                "equilibria",
                vec![("theta2_ml", "nope")],
                args(&["equilibria"], &[("theta2_ml", "nope")]),
            ),
            (
                "pullout",
                vec![("Fa", "inf")],
                args(&["pullout"], &[("Fa", "inf")]),
            ),
            (
                "pullout",
                vec![("from", "90"), ("to", "50")],
                args(&["pullout", "--from", "90", "--to", "50"], &[]),
            ),
            (
                "landscape",
                vec![("y", "150:105:10")],
                args(&["landscape", "--y", "150:105:10"], &[]),
            ),
            (
                "map",
                vec![("x", "Rph:250:80:10"), ("y", "theta2_ml:0:1:5")],
                args(
                    &["map", "--x", "Rph=250:80:10", "--y", "theta2_ml=0:1:5"],
                    &[],
                ),
            ),
            (
                "map",
                vec![("x", "Rpx:80:250:10"), ("y", "theta2_ml:0:1:5")],
                args(
                    &["map", "--x", "Rpx=80:250:10", "--y", "theta2_ml=0:1:5"],
                    &[],
                ),
            ),
            (
                "map",
                vec![
                    ("Rph", "100"),
                    ("x", "Rph:80:250:10"),
                    ("y", "theta2_ml:0:1:5"),
                ],
                args(
                    &["map", "--x", "Rph=80:250:10", "--y", "theta2_ml=0:1:5"],
                    &[("Rph", "100")],
                ),
            ),
            (
                "figure/drawing",
                vec![("equilibrium", "9")],
                args(&["draw", "-o", "/dev/null", "--equilibrium", "9"], &[]),
            ),
        ];
        for (endpoint, query, cli_args) in cases {
            let (status, body) = get(&client, &server.url, endpoint, &query).await;
            assert_eq!(status, 400, "{endpoint} {query:?}");
            let v: serde_json::Value = serde_json::from_slice(&body).expect("JSON");
            let expected = serde_json::json!({ "error": cli_error(&cli_args) });
            assert_eq!(v, expected, "{endpoint} {query:?}");
        }
        // What the CLI has no spelling for still names the culprit.
        for (endpoint, query, fragment) in [
            ("equilibria", vec![("Rpx", "3")], "Rpx"),
            ("equilibria", vec![("from", "3")], "from"),
            ("map", vec![("y", "theta2_ml:0:1:5")], "x"),
            ("pullout", vec![("step", "fast")], "fast"),
            ("pullout", vec![("reverse", "maybe")], "maybe"),
            ("equilibria", vec![("format", "xml")], "xml"),
        ] {
            let (status, body) = get(&client, &server.url, endpoint, &query).await;
            assert_eq!(status, 400, "{endpoint} {query:?}");
            let v: serde_json::Value = serde_json::from_slice(&body).expect("JSON");
            let message = v["error"].as_str().expect("an error message");
            assert!(message.contains(fragment), "{message}");
        }
        let (status, _) = get(&client, &server.url, "nothing", &[]).await;
        assert_eq!(status, 404);
    });
}

#[test]
fn grid_sizes_are_capped() {
    use stablegrasp::serve::api::{MAX_LANDSCAPE_POINTS, MAX_MAP_CELLS, MAX_PULLOUT_SAMPLES};
    let server = Server::start(&[]);
    let client = reqwest::Client::new();
    runtime().block_on(async {
        // One past each cap is refused, naming the size and the cap.
        let over = [
            (
                "map",
                vec![("x", "Rph:80:250:201"), ("y", "theta2_ml:0:1:200")],
                201 * 200,
                MAX_MAP_CELLS,
            ),
            (
                "landscape",
                vec![("y", "100:160:502"), ("theta1", "1:1.6:501")],
                502 * 501,
                MAX_LANDSCAPE_POINTS,
            ),
            (
                "pullout",
                vec![("from", "0"), ("to", "20001"), ("step", "1")],
                20_002,
                MAX_PULLOUT_SAMPLES,
            ),
            (
                "figure/pullout",
                vec![("from", "0"), ("to", "20001"), ("step", "1")],
                20_002,
                MAX_PULLOUT_SAMPLES,
            ),
        ];
        for (endpoint, query, needed, cap) in over {
            assert!(needed > cap);
            let (status, body) = get(&client, &server.url, endpoint, &query).await;
            assert_eq!(status, 400, "{endpoint}");
            let message = String::from_utf8(body).unwrap();
            assert!(
                message.contains(&needed.to_string()) && message.contains(&cap.to_string()),
                "{message}"
            );
        }
        // The largest map allowed is computed.
        let (status, _) = get(
            &client,
            &server.url,
            "figure/map",
            &[("x", "Rph:80:250:200"), ("y", "theta2_ml:0:1:200")],
        )
        .await;
        assert_eq!(status, 200);
        assert_eq!(200 * 200, MAX_MAP_CELLS);
    });
}

/// 500 requests from 50 concurrent clients (each its own connection pool, 10 requests in
/// sequence), a mix of the page's requests over varied designs: every one succeeds with the
/// design asked for, all within 120 s; the latencies' p50 and p99 are printed.
#[test]
fn load_500_requests_from_50_clients() {
    let server = Server::start(&[]);
    let base = server.url.clone();
    let started = Instant::now();
    let mut latencies: Vec<Duration> = runtime().block_on(async {
        let mut tasks = Vec::new();
        for c in 0..50 {
            let base = base.clone();
            tasks.push(tokio::spawn(async move {
                let client = reqwest::Client::new();
                let mut times = Vec::new();
                for k in 0..10 {
                    let rph = format!("{}", 80 + 3 * c + k);
                    let path = ["equilibria", "figure/drawing", "figure/pullout"][k % 3];
                    let t = Instant::now();
                    let (status, body) = get(&client, &base, path, &[("Rph", &rph)]).await;
                    times.push(t.elapsed());
                    assert_eq!(status, 200, "{path} Rph={rph}");
                    if path == "equilibria" {
                        let v: serde_json::Value = serde_json::from_slice(&body).unwrap();
                        let got = v["design"]["Rph"].as_f64().unwrap();
                        assert!((got - rph.parse::<f64>().unwrap()).abs() < 1e-9);
                    } else {
                        assert!(body.starts_with(b"<svg"), "{path}");
                    }
                }
                times
            }));
        }
        let mut all = Vec::new();
        for t in tasks {
            all.extend(t.await.expect("a client failed"));
        }
        all
    });
    let total = started.elapsed();
    assert_eq!(latencies.len(), 500);
    assert!(total < Duration::from_secs(120), "took {total:?}");
    latencies.sort();
    let p = |q: f64| latencies[((latencies.len() as f64 * q).ceil() as usize).min(500) - 1];
    println!(
        "load: 500 requests from 50 clients in {:.2} s; p50 {:.1} ms, p99 {:.1} ms, max {:.1} ms",
        total.as_secs_f64(),
        p(0.50).as_secs_f64() * 1e3,
        p(0.99).as_secs_f64() * 1e3,
        p(1.0).as_secs_f64() * 1e3,
    );
}

/// Computations run on the blocking pool: a short request is answered while large maps are
/// being computed, before they finish.
#[test]
fn a_long_computation_does_not_hold_up_a_short_one() {
    let server = Server::start(&[]);
    let base = server.url.clone();
    runtime().block_on(async {
        let client = reqwest::Client::new();
        let maps: Vec<_> = (0..3)
            .map(|k| {
                let (client, base) = (client.clone(), base.clone());
                tokio::spawn(async move {
                    let fa = format!("{}", 10 + k);
                    let query = [
                        ("Fa", fa.as_str()),
                        ("x", "Rph:80:250:200"),
                        ("y", "theta2_ml:-0.2:1.4:200"),
                    ];
                    let (status, _) = get(&client, &base, "map", &query).await;
                    assert_eq!(status, 200);
                    Instant::now()
                })
            })
            .collect();
        tokio::time::sleep(Duration::from_millis(50)).await;
        let (status, _) = get(&client, &base, "equilibria", &[("Rph", "123")]).await;
        let short_done = Instant::now();
        assert_eq!(status, 200);
        for m in maps {
            let map_done = m.await.unwrap();
            assert!(short_done < map_done, "the short request waited for a map");
        }
    });
}

#[test]
fn the_server_listens_on_loopback_only_by_default() {
    assert_eq!(
        stablegrasp::serve::DEFAULT_HOST,
        std::net::IpAddr::from([127, 0, 0, 1])
    );
    let server = Server::start(&[]);
    let rest = server
        .url
        .strip_prefix("http://127.0.0.1:")
        .unwrap_or_else(|| panic!("bound to {}", server.url));
    let port: u16 = rest.parse().unwrap();
    // Reachable on 127.0.0.1, not on another loopback address: bound to the one address.
    assert!(std::net::TcpStream::connect(("127.0.0.1", port)).is_ok());
    assert!(std::net::TcpStream::connect(("127.0.0.2", port)).is_err());
    // The page and its assets are served from the binary.
    let client = reqwest::Client::new();
    runtime().block_on(async {
        for (path, fragment) in [
            ("/", "id=\"equilibria\""),
            ("/app.js", "/api/equilibria"),
            ("/style.css", "#equilibria"),
        ] {
            let res = client
                .get(format!("{}{path}", server.url))
                .send()
                .await
                .unwrap();
            assert_eq!(res.status().as_u16(), 200, "{path}");
            assert!(res.text().await.unwrap().contains(fragment), "{path}");
        }
    });
}

#[test]
fn another_host_is_taken_when_given() {
    let server = Server::start(&["--host", "127.0.0.2"]);
    assert!(
        server.url.starts_with("http://127.0.0.2:"),
        "{}",
        server.url
    );
}

#[test]
fn a_bad_host_or_port_is_refused_with_exit_code_2() {
    for bad in [["--host", "localhost:80"], ["--port", "70000"]] {
        let out = Command::new(BIN).arg("serve").args(bad).output().unwrap();
        assert_eq!(out.status.code(), Some(2), "{bad:?}");
        assert!(String::from_utf8_lossy(&out.stderr).contains(bad[0]));
    }
}
