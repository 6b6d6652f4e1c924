//! `stablegrasp export` (issue 9, item 6) and `draw` of general fingers, end to end. The exported
//! DXF is read back with the `dxf` crate and the SVG with roxmltree, and every coordinate is
//! checked against the model's geometry written out here from GENERAL.md ("Frame"): the joints
//! Ji and angles φi from `general::model::chain`, the profile points Ji + di ni + s ui
//! (straight) and Ci - Ri (cos(αi - Ψ), sin(αi - Ψ)) with Ci = Ji + (Ri + di) ni (arc), the
//! four-bar's A = J1 + a (cos θa, sin θa) and P = J2 + c (cos(φ2 + ψ), sin(φ2 + ψ)).

mod common;
use std::f64::consts::{FRAC_PI_2, PI};
use std::path::Path;

use common::{rejects, run_ok, temp_dir};
use dxf::entities::EntityType;
use stablegrasp::general::design::{Actuation, GeneralDesign, Profile};
use stablegrasp::general::model::chain;

type P = [f64; 2];

const EXAMPLES: [&str; 4] = [
    "examples/paper-fig5.toml",
    "examples/three-phalanx.toml",
    "examples/fourbar.toml",
    "examples/torque-table.toml",
];

fn general(path: &str) -> GeneralDesign {
    GeneralDesign::from_sources::<&str>(Path::new(path), &[]).unwrap()
}

fn dist(a: P, b: P) -> f64 {
    (a[0] - b[0]).hypot(a[1] - b[1])
}

/// Sample points (world, mm) of phalanx i's profile by GENERAL.md's formulas, its joint end
/// first and its end corner last.
fn profile_samples(f: &GeneralDesign, angles: &[f64], i: usize) -> Vec<P> {
    let (joints, phis) = chain(f, angles);
    let (j, phi) = (joints[i], phis[i]);
    let p = &f.phalanges[i];
    let u = [phi.cos(), phi.sin()];
    let n = [phi.sin(), -phi.cos()];
    let d = p.thickness;
    (0..=20)
        .map(|k| {
            let t = k as f64 / 20.0;
            match p.profile {
                Profile::Straight => {
                    let s = t * p.length;
                    [j[0] + d * n[0] + s * u[0], j[1] + d * n[1] + s * u[1]]
                }
                Profile::Arc { radius: r } => {
                    let c = [j[0] + (r + d) * n[0], j[1] + (r + d) * n[1]];
                    let end = if r < p.length {
                        FRAC_PI_2
                    } else {
                        (p.length / r).asin()
                    };
                    let (alpha, psi) = (phi - FRAC_PI_2, t * end);
                    [
                        c[0] - r * (alpha - psi).cos(),
                        c[1] - r * (alpha - psi).sin(),
                    ]
                }
            }
        })
        .collect()
}

/// A segment of a polyline read back: from `a` to `b` with DXF bulge `bulge`.
/// The distance (mm) from `q` to it, decoding the bulge here (the included angle is 4 atan b,
/// counter-clockwise when positive; the centre on the chord's perpendicular bisector).
fn distance_to_segment(a: P, b: P, bulge: f64, q: P) -> f64 {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let len = dx.hypot(dy);
    if bulge.abs() < 1e-14 {
        let t = (((q[0] - a[0]) * dx + (q[1] - a[1]) * dy) / (len * len)).clamp(0.0, 1.0);
        return dist(q, [a[0] + t * dx, a[1] + t * dy]);
    }
    let theta = 4.0 * bulge.atan();
    let r = len / (2.0 * (theta / 2.0).sin().abs());
    // Distance of the centre from the chord's midpoint, towards the left of a → b when the arc
    // turns counter-clockwise by less than π.
    let h = (r * r - len * len / 4.0).max(0.0).sqrt() * if theta.abs() < PI { 1.0 } else { -1.0 };
    let side = theta.signum();
    let c = [
        (a[0] + b[0]) / 2.0 - side * h * dy / len,
        (a[1] + b[1]) / 2.0 + side * h * dx / len,
    ];
    // The point's angle must lie within the sweep from a.
    let start = (a[1] - c[1]).atan2(a[0] - c[0]);
    let at = (q[1] - c[1]).atan2(q[0] - c[0]);
    let mut swept = (at - start) * side;
    while swept < -1e-9 {
        swept += 2.0 * PI;
    }
    if swept <= theta.abs() + 1e-9 {
        (dist(q, c) - r).abs()
    } else {
        dist(q, a).min(dist(q, b))
    }
}

/// The closed polyline on `layer` as (vertices, bulges).
fn polyline(d: &dxf::Drawing, layer: &str) -> (Vec<P>, Vec<f64>) {
    let polys: Vec<_> = d
        .entities()
        .filter(|e| e.common.layer == layer)
        .filter_map(|e| match &e.specific {
            EntityType::LwPolyline(p) => Some(p),
            _ => None,
        })
        .collect();
    assert_eq!(polys.len(), 1, "one outline on layer {layer}");
    assert!(polys[0].is_closed(), "the outline on {layer} is closed");
    polys[0]
        .vertices
        .iter()
        .map(|v| ([v.x, v.y], v.bulge))
        .unzip()
}

fn on_outline(vertices: &[P], bulges: &[f64], q: P) -> f64 {
    (0..vertices.len())
        .map(|k| {
            let b = vertices[(k + 1) % vertices.len()];
            distance_to_segment(vertices[k], b, bulges[k], q)
        })
        .fold(f64::INFINITY, f64::min)
}

fn circles(d: &dxf::Drawing, layer: &str) -> Vec<P> {
    d.entities()
        .filter(|e| e.common.layer == layer)
        .filter_map(|e| match &e.specific {
            EntityType::Circle(c) => Some([c.center.x, c.center.y]),
            _ => None,
        })
        .collect()
}

fn lines(d: &dxf::Drawing, layer: &str) -> Vec<(P, P)> {
    d.entities()
        .filter(|e| e.common.layer == layer)
        .filter_map(|e| match &e.specific {
            EntityType::Line(l) => Some(([l.p1.x, l.p1.y], [l.p2.x, l.p2.y])),
            _ => None,
        })
        .collect()
}

fn export_dxf(dir: &Path, name: &str, extra: &[&str]) -> dxf::Drawing {
    let out = dir.join(name);
    let mut args = vec!["export", "-o", out.to_str().unwrap()];
    args.extend_from_slice(extra);
    run_ok(&args);
    dxf::Drawing::load_file(&out).unwrap()
}

/// Every phalanx's profile, its end corner and every joint centre of the model lie on the
/// exported DXF's entities to 1e-6 mm, at the rest configuration and at chosen angles.
#[test]
fn the_dxf_carries_the_models_profiles_and_joints() {
    let dir = temp_dir("export-dxf");
    let cases: [(&str, Option<&str>); 8] = [
        (EXAMPLES[0], None),
        (EXAMPLES[0], Some("1.2,0.4")),
        (EXAMPLES[1], None),
        (EXAMPLES[1], Some("1.1,-0.4,0.6")),
        (EXAMPLES[2], None),
        (EXAMPLES[2], Some("1.3,-0.5")),
        (EXAMPLES[3], None),
        (EXAMPLES[3], Some("0.9,0.2")),
    ];
    for (k, (path, angles)) in cases.iter().enumerate() {
        let f = general(path);
        let theta: Vec<f64> = match angles {
            Some(text) => text.split(',').map(|x| x.parse().unwrap()).collect(),
            // The rest configuration: every joint at its rest angle clamped to its bounds.
            None => f
                .phalanges
                .iter()
                .map(|p| p.rest.clamp(p.min.unwrap_or(-PI), p.max.unwrap_or(PI)))
                .collect(),
        };
        let mut extra = vec!["--design", path];
        if let Some(a) = angles {
            extra.extend(["--angles", a]);
        }
        let d = export_dxf(&dir, &format!("case{k}.dxf"), &extra);
        assert_eq!(
            d.header.default_drawing_units,
            dxf::enums::Units::Millimeters
        );
        for i in 0..f.m() {
            let layer = format!("phalanx-{}", i + 1);
            assert!(d.layers().any(|l| l.name == layer), "layer {layer}");
            let (vertices, bulges) = polyline(&d, &layer);
            let samples = profile_samples(&f, &theta, i);
            for q in &samples {
                let off = on_outline(&vertices, &bulges, *q);
                assert!(
                    off < 1e-6,
                    "{path} {angles:?} {layer}: {q:?} is {off} mm off"
                );
            }
            // The profile's ends are vertices: the joint end and the end corner.
            for q in [samples[0], samples[samples.len() - 1]] {
                let nearest = vertices
                    .iter()
                    .map(|v| dist(*v, q))
                    .fold(f64::INFINITY, f64::min);
                assert!(nearest < 1e-6, "{path} {layer}: no vertex at {q:?}");
            }
            // An arc profile is a real arc: its segment's bulge is tan(Ψend / 4).
            if let Profile::Arc { radius } = f.phalanges[i].profile {
                let end = (f.phalanges[i].length / radius).min(1.0).asin();
                assert!(
                    bulges
                        .iter()
                        .any(|b| (b.abs() - (end / 4.0).tan()).abs() < 1e-9),
                    "{layer}: {bulges:?}"
                );
            }
        }
        let (joints, _) = chain(&f, &theta);
        let drawn = circles(&d, "joints");
        assert_eq!(drawn.len(), f.m(), "{path}: one circle per joint");
        for (j, c) in joints.iter().zip(&drawn) {
            assert!(dist(*j, *c) < 1e-6, "{path}: joint {j:?} drawn at {c:?}");
        }
    }
}

/// The four-bar's input link, coupler and lever read back from the DXF and the SVG have the
/// design's lengths a, b, c to 1e-9 mm, at the model's positions.
#[test]
fn the_linkage_has_the_designs_lengths() {
    let dir = temp_dir("export-linkage");
    let f = general(EXAMPLES[2]);
    let Actuation::FourBar(fb) = f.actuation.clone() else {
        panic!("a four-bar example")
    };
    for (k, angles) in ["0,0", "1.3,-0.5", "0.9,0.7"].iter().enumerate() {
        let theta: Vec<f64> = angles.split(',').map(|x| x.parse().unwrap()).collect();
        let (joints, phis) = chain(&f, &theta);
        let pin = [
            joints[1][0] + fb.c * (phis[1] + fb.psi).cos(),
            joints[1][1] + fb.c * (phis[1] + fb.psi).sin(),
        ];
        let d = export_dxf(
            &dir,
            &format!("fourbar{k}.dxf"),
            &["--design", EXAMPLES[2], "--angles", angles],
        );
        let svg = dir.join(format!("fourbar{k}.svg"));
        run_ok(&[
            "export",
            "--design",
            EXAMPLES[2],
            "--angles",
            angles,
            "-o",
            svg.to_str().unwrap(),
        ]);
        let text = std::fs::read_to_string(&svg).unwrap();
        let doc = roxmltree::Document::parse(&text).unwrap();
        let layer = doc
            .descendants()
            .find(|n| n.attribute("id") == Some("linkage"))
            .expect("a linkage layer");
        let num = |n: roxmltree::Node, a: &str| n.attribute(a).unwrap().parse::<f64>().unwrap();
        // The SVG's y is the model's -y.
        let svg_lines: Vec<(P, P)> = layer
            .children()
            .filter(|n| n.has_tag_name("line"))
            .map(|n| ([num(n, "x1"), -num(n, "y1")], [num(n, "x2"), -num(n, "y2")]))
            .collect();
        for (what, ls) in [("dxf", lines(&d, "linkage")), ("svg", svg_lines)] {
            assert_eq!(ls.len(), 3, "{what}: input link, coupler, lever");
            let (input, coupler, lever) = (ls[0], ls[1], ls[2]);
            assert!(
                dist(input.0, joints[0]) < 1e-9,
                "{what}: the input link pivots at J1"
            );
            assert!((dist(input.0, input.1) - fb.a).abs() < 1e-9, "{what}: a");
            assert!(
                dist(coupler.0, input.1) < 1e-9,
                "{what}: the coupler starts at A"
            );
            assert!(
                (dist(coupler.0, coupler.1) - fb.b).abs() < 1e-9,
                "{what} at {angles}: coupler {} vs b = {}",
                dist(coupler.0, coupler.1),
                fb.b
            );
            assert!(dist(coupler.1, pin) < 1e-9, "{what}: the coupler ends at P");
            assert!(
                dist(lever.0, joints[1]) < 1e-9,
                "{what}: the lever pivots at J2"
            );
            assert!((dist(lever.0, lever.1) - fb.c).abs() < 1e-9, "{what}: c");
            // The chosen assembly branch: (P - J1) × (A - J1) > 0 for branch +1.
            let (a, j1) = (input.1, joints[0]);
            let cross = (pin[0] - j1[0]) * (a[1] - j1[1]) - (pin[1] - j1[1]) * (a[0] - j1[0]);
            assert!(cross * fb.branch > 0.0, "{what}: branch");
        }
    }
}

/// The SVG is at 1:1 in mm: width and height in mm equal to the viewBox's, one layer per part,
/// and each profile's path starts at the model's profile start and, for an arc, is an `A` of
/// the profile's radius ending at the end corner.
#[test]
fn the_svg_is_one_to_one_in_mm_with_the_models_profiles() {
    let dir = temp_dir("export-svg");
    for path in EXAMPLES {
        let f = general(path);
        let out = dir.join("part.svg");
        run_ok(&["export", "--design", path, "-o", out.to_str().unwrap()]);
        // The same file by --format, whatever the name.
        let other = dir.join("part.out");
        run_ok(&[
            "export",
            "--design",
            path,
            "--format",
            "svg",
            "-o",
            other.to_str().unwrap(),
        ]);
        let text = std::fs::read_to_string(&out).unwrap();
        assert_eq!(text, std::fs::read_to_string(&other).unwrap());
        let doc = roxmltree::Document::parse(&text).unwrap();
        let root = doc.root_element();
        let mm = |a: &str| {
            root.attribute(a)
                .and_then(|v| v.strip_suffix("mm"))
                .unwrap_or_else(|| panic!("{a} in mm"))
                .parse::<f64>()
                .unwrap()
        };
        let view: Vec<f64> = root
            .attribute("viewBox")
            .unwrap()
            .split_whitespace()
            .map(|v| v.parse().unwrap())
            .collect();
        assert!((mm("width") - view[2]).abs() < 1e-9 && (mm("height") - view[3]).abs() < 1e-9);
        let theta: Vec<f64> = f
            .phalanges
            .iter()
            .map(|p| p.rest.clamp(p.min.unwrap_or(-PI), p.max.unwrap_or(PI)))
            .collect();
        for i in 0..f.m() {
            let id = format!("phalanx-{}", i + 1);
            let g = doc
                .descendants()
                .find(|n| n.attribute("id") == Some(id.as_str()))
                .unwrap_or_else(|| panic!("{path}: layer {id}"));
            let d = g
                .children()
                .find(|n| n.has_tag_name("path"))
                .and_then(|n| n.attribute("d"))
                .unwrap();
            let words: Vec<&str> = d.split_whitespace().collect();
            let n = |k: usize| words[k].parse::<f64>().unwrap();
            let samples = profile_samples(&f, &theta, i);
            assert_eq!(words[0], "M");
            let start = [n(1), -n(2)];
            assert!(dist(start, samples[0]) < 1e-9, "{path} {id}: {d}");
            let corner = samples[samples.len() - 1];
            match f.phalanges[i].profile {
                Profile::Arc { radius } => {
                    assert_eq!(words[3], "A", "{d}");
                    assert!((n(4) - radius).abs() < 1e-9 && (n(5) - radius).abs() < 1e-9);
                    assert!(dist([n(9), -n(10)], corner) < 1e-9, "{path} {id}: {d}");
                    // The flags pick the arc about the model's centre Ci: in the SVG's frame
                    // (y down) sweep-flag 1 turns the angle up, and the profile is the small
                    // arc (large-arc-flag 0).
                    let (joints, phis) = chain(&f, &theta);
                    let (j, phi) = (joints[i], phis[i]);
                    let off = radius + f.phalanges[i].thickness;
                    let c = [j[0] + off * phi.sin(), -(j[1] - off * phi.cos())];
                    let angle = |p: [f64; 2]| (p[1] - c[1]).atan2(p[0] - c[0]);
                    let mut turn = angle([n(9), n(10)]) - angle([n(1), n(2)]);
                    turn = (turn + PI).rem_euclid(2.0 * PI) - PI;
                    assert_eq!(words[6], "0", "{path} {id}: {d}");
                    let sweep = if turn > 0.0 { "1" } else { "0" };
                    assert_eq!(words[8], sweep, "{path} {id}: {d}");
                }
                Profile::Straight => {
                    assert_eq!(words[3], "L", "{d}");
                    assert!(dist([n(4), -n(5)], corner) < 1e-9, "{path} {id}: {d}");
                }
            }
        }
        let joints = doc
            .descendants()
            .find(|n| n.attribute("id") == Some("joints"))
            .unwrap();
        assert_eq!(
            joints
                .children()
                .filter(|n| n.has_tag_name("circle"))
                .count(),
            f.m()
        );
        let linkage = doc
            .descendants()
            .any(|n| n.attribute("id") == Some("linkage"));
        assert_eq!(
            linkage,
            matches!(f.actuation, Actuation::FourBar(_)),
            "{path}"
        );
    }
}

/// The paper's parameter form exports the same parts as the same finger written in the general
/// form (the default design is the Fig. 5 finger of examples/paper-fig5.toml).
#[test]
fn the_paper_form_exports_the_same_finger() {
    let dir = temp_dir("export-paper");
    let paper = export_dxf(&dir, "paper.dxf", &["--angles", "1.1,0.3"]);
    let general = export_dxf(
        &dir,
        "general.dxf",
        &["--design", EXAMPLES[0], "--angles", "1.1,0.3"],
    );
    for layer in ["phalanx-1", "phalanx-2"] {
        let (a, ab) = polyline(&paper, layer);
        let (b, bb) = polyline(&general, layer);
        assert_eq!(a.len(), b.len());
        for (p, q) in a.iter().zip(&b) {
            assert!(dist(*p, *q) < 1e-9, "{layer}: {p:?} vs {q:?}");
        }
        for (p, q) in ab.iter().zip(&bb) {
            assert!((p - q).abs() < 1e-12);
        }
    }
    // A paper-form file too (Table III's Rph = 90 mm finger): its distal arc has R = 90 mm.
    let t3 = export_dxf(&dir, "t3.dxf", &["--design", "examples/table3-rph90.toml"]);
    let (v, b) = polyline(&t3, "phalanx-2");
    let arc = (0..v.len())
        .find(|&k| b[k].abs() > 1e-12)
        .expect("an arc segment");
    let theta = 4.0 * b[arc].atan();
    let chord = dist(v[arc], v[(arc + 1) % v.len()]);
    let r = chord / (2.0 * (theta / 2.0).sin().abs());
    assert!((r - 90.0).abs() < 1e-9, "R = {r}");
}

fn svg_doc(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap()
}

fn texts(doc: &roxmltree::Document) -> Vec<String> {
    doc.descendants()
        .filter(|n| n.has_tag_name("text"))
        .filter_map(|n| n.text().map(|t| t.trim().to_string()))
        .collect()
}

fn count_class(doc: &roxmltree::Document, class: &str) -> usize {
    doc.descendants()
        .filter(|n| n.has_tag_name("g") && n.attribute("class") == Some(class))
        .count()
}

/// `draw` renders each example design at the equilibrium asked for, with its phalanges, its
/// joints, its linkage (four-bar only) and the equilibrium of `equilibria --json`.
#[test]
fn draw_renders_every_example_design() {
    let dir = temp_dir("draw-general");
    for path in EXAMPLES {
        let f = general(path);
        let eqs = common::json(&["equilibria", "--design", path, "--json"]);
        let eqs = eqs["equilibria"].as_array().unwrap();
        assert!(!eqs.is_empty(), "{path}");
        for n in [1, eqs.len()] {
            let out = dir.join("finger.svg");
            run_ok(&[
                "draw",
                "--design",
                path,
                "--equilibrium",
                &n.to_string(),
                "-o",
                out.to_str().unwrap(),
            ]);
            let text = svg_doc(&out);
            let doc = roxmltree::Document::parse(&text).unwrap();
            assert_eq!(count_class(&doc, "phalanx"), f.m(), "{path}");
            assert_eq!(count_class(&doc, "joint"), f.m(), "{path}");
            let linkage = usize::from(matches!(f.actuation, Actuation::FourBar(_)));
            assert_eq!(count_class(&doc, "linkage"), linkage, "{path}");
            let e = &eqs[n - 1];
            let grasp = e["grasp"].as_str().unwrap();
            let t = texts(&doc);
            assert!(
                t.iter()
                    .any(|s| s.starts_with(&format!("equilibrium {n} ({grasp}, "))),
                "{path}: {t:?}"
            );
            let y = e["y"].as_f64().unwrap();
            let label = t.iter().find(|s| s.starts_with("object (Robj = ")).unwrap();
            let shown: f64 = label
                .rsplit("Y = ")
                .next()
                .and_then(|s| s.strip_suffix(" mm"))
                .unwrap()
                .parse()
                .unwrap();
            assert!((shown - y).abs() <= 0.051, "{label} vs Y = {y}");
            // One marked contact per contact of the equilibrium.
            let contacts = t
                .iter()
                .filter(|s| s.starts_with("contact on ") || s.starts_with("contact at "))
                .count();
            let expected = e["contacts"].as_array().unwrap().len();
            assert_eq!(contacts, expected, "{path} #{n}: {t:?}");
        }
    }
    // The default: a valid stable precision grasp where there is one (the Fig. 5 finger's, at
    // its limit).
    let out = dir.join("default.svg");
    run_ok(&["draw", "--design", EXAMPLES[0], "-o", out.to_str().unwrap()]);
    let text = svg_doc(&out);
    let t = texts(&roxmltree::Document::parse(&text).unwrap());
    assert!(
        t.iter().any(|s| s.contains("(precision, stable, valid)")),
        "{t:?}"
    );
}

#[test]
fn bad_input_exits_2_naming_the_value() {
    let dir = temp_dir("export-bad");
    let out = dir.join("x.dxf");
    let out = out.to_str().unwrap();
    let three = EXAMPLES[1];
    rejects(
        &[
            "export", "--design", three, "--angles", "0.1,0.2", "-o", out,
        ],
        &["--angles", "0.1,0.2", "3 joints"],
    );
    rejects(
        &[
            "export",
            "--design",
            three,
            "--angles",
            "0.1,0.9,0.1",
            "-o",
            out,
        ],
        &["--angles", "θ2 = 0.9", "phalanx.2.max = 0.5"],
    );
    rejects(
        &[
            "export",
            "--design",
            three,
            "--angles",
            "0.1,-1.6,0.1",
            "-o",
            out,
        ],
        &["θ2 = -1.6", "phalanx.2.min = -1.5"],
    );
    rejects(
        &[
            "export",
            "--design",
            three,
            "--angles",
            "0.1,x,0.1",
            "-o",
            out,
        ],
        &["--angles", "`x` is not a number"],
    );
    rejects(
        &["export", "--design", three, "-o", "/nonexistent/dir/x.dxf"],
        &["/nonexistent/dir/x.dxf"],
    );
    rejects(
        &["export", "--design", three, "-o", "finger.txt"],
        &["finger.txt", "--format"],
    );
    rejects(
        &[
            "export",
            "--design",
            three,
            "--set",
            "phalanx.9.length=3",
            "-o",
            out,
        ],
        &["phalanx.9.length"],
    );
    assert!(!Path::new(out).exists(), "nothing written on a refusal");
    rejects(
        &["draw", "--design", three, "--equilibrium", "999", "-o", out],
        &["--equilibrium", "999"],
    );
    rejects(
        &["draw", "--design", three, "--at", "50", "-o", out],
        &["--at", "50"],
    );
    rejects(
        &["draw", "--design", three, "-o", "/nonexistent/dir/x.svg"],
        &["/nonexistent/dir/x.svg"],
    );
}

/// `equilibria --plot` draws a general design as `draw` does (its default equilibrium).
#[test]
fn equilibria_plot_draws_a_general_design() {
    let dir = temp_dir("export-plot");
    let a = dir.join("plot.svg");
    let b = dir.join("draw.svg");
    common::json(&[
        "equilibria",
        "--design",
        EXAMPLES[1],
        "--json",
        "--plot",
        a.to_str().unwrap(),
    ]);
    run_ok(&["draw", "--design", EXAMPLES[1], "-o", b.to_str().unwrap()]);
    assert_eq!(svg_doc(&a), svg_doc(&b));
    let text = svg_doc(&a);
    let doc = roxmltree::Document::parse(&text).unwrap();
    assert_eq!(count_class(&doc, "phalanx"), 3);
}

/// Every combination of designs, angle lists (good, wrong, garbage), formats and paths: never
/// a panic, exit 0 with the file written or exit 2 with a message and no file.
#[test]
fn export_command_lines_never_panic() {
    let dir = temp_dir("export-combos");
    let designs = [
        None,
        Some(EXAMPLES[1]),
        Some(EXAMPLES[2]),
        Some("examples/table3-rph90.toml"),
        Some("/nonexistent.toml"),
    ];
    let angles = [
        None,
        Some("0.5,0.2"),
        Some("0.5,0.2,0.1"),
        Some("-3,3"),
        Some("nan,0"),
        Some("inf,0"),
        Some(",0"),
        Some("0:1:2"),
        Some("1e308,0"),
        Some("0.5,0.2,"),
    ];
    let outputs = ["a.dxf", "b.svg", "c.DXF", "d.txt", "no/such/e.dxf", ""];
    let formats = [None, Some("dxf"), Some("svg"), Some("pdf")];
    let mut runs = 0;
    for d in designs {
        for a in angles {
            for (k, o) in outputs.iter().enumerate() {
                let format = formats[(runs + k) % formats.len()];
                runs += 1;
                let path = dir.join(o);
                let _ = std::fs::remove_file(&path);
                let mut args = vec!["export".to_string(), "-o".into()];
                args.push(path.to_str().unwrap().into());
                if let Some(d) = d {
                    args.extend(["--design".into(), d.into()]);
                }
                if let Some(a) = a {
                    args.extend(["--angles".into(), a.into()]);
                }
                if let Some(f) = format {
                    args.extend(["--format".into(), f.into()]);
                }
                let out = common::stablegrasp().args(&args).output().unwrap();
                let err = String::from_utf8_lossy(&out.stderr);
                assert!(!err.contains("panicked"), "{args:?}: {err}");
                match out.status.code() {
                    Some(0) => assert!(path.is_file(), "{args:?}: no file"),
                    Some(2) => {
                        assert!(err.starts_with("error: "), "{args:?}: {err}");
                        assert!(
                            !path.is_file() || o.is_empty(),
                            "{args:?}: a file on refusal"
                        );
                    }
                    other => panic!("{args:?}: exit {other:?}: {err}"),
                }
            }
        }
    }
}
