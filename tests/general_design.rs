//! The general design file (GENERAL.md): the shipped examples parse, the paper's finger maps onto
//! the general form, overrides reach every value by path, and bad input is refused with a message
//! that names the value and where it was written.

use std::path::Path;

use stablegrasp::general::design::{Actuation, GeneralDesign, Profile, RawGeneral};
use stablegrasp::{Design, Error, Origin};

fn parse(text: &str) -> Result<GeneralDesign, Error> {
    GeneralDesign::try_from(&RawGeneral::from_toml(Path::new("f.toml"), text)?)
}

fn refused(text: &str, fragments: &[&str]) {
    let e = parse(text).expect_err("the design must be refused");
    let msg = e.to_string();
    for f in fragments {
        assert!(msg.contains(f), "`{msg}` does not mention `{f}`");
    }
}

const PAPER: &str = include_str!("../examples/paper-fig5.toml");

#[test]
fn every_example_parses() {
    for name in ["paper-fig5", "three-phalanx", "fourbar", "torque-table"] {
        let path = format!("examples/{name}.toml");
        let raw = RawGeneral::from_file(Path::new(&path)).unwrap();
        let g = GeneralDesign::try_from(&raw).unwrap_or_else(|e| panic!("{path}: {e}"));
        assert!(g.m() >= 2);
    }
}

#[test]
fn the_fig5_file_is_the_paper_default() {
    assert_eq!(
        parse(PAPER).unwrap(),
        GeneralDesign::from_paper(&Design::default())
    );
}

#[test]
fn paper_designs_map_onto_the_general_form() {
    let d =
        Design::from_sources(None, &["Rph=inf", "K=70", "theta2_0=0.4", "theta2_ml=none"]).unwrap();
    let g = GeneralDesign::from_paper(&d);
    assert_eq!(g.m(), 2);
    assert_eq!(g.phalanges[1].profile, Profile::Straight);
    assert_eq!(g.phalanges[1].max, None);
    assert_eq!(g.phalanges[1].stiffness, 70.0);
    assert_eq!(g.phalanges[1].rest, 0.4);
    assert_eq!(g.phalanges[1].thickness, d.d());
    match g.actuation {
        Actuation::Tendon { force, pulleys } => {
            assert_eq!(force, d.fa());
            assert_eq!(pulleys, vec![d.r1(), d.r2()]);
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn settings_reach_values_by_path() {
    let mut raw = RawGeneral::from_toml(Path::new("f.toml"), PAPER).unwrap();
    raw.apply_set("phalanx.2.max=0.6").unwrap();
    raw.apply_set("tendon.force=10").unwrap();
    raw.apply_set("phalanx.1.thickness=2").unwrap();
    raw.apply_set("Robj=30").unwrap();
    let g = GeneralDesign::try_from(&raw).unwrap();
    assert_eq!(g.phalanges[1].max, Some(0.6));
    assert_eq!(g.phalanges[0].thickness, 2.0);
    assert_eq!(g.robj, 30.0);
    assert!(matches!(g.actuation, Actuation::Tendon { force, .. } if force == 10.0));
    raw.apply_set("phalanx.2.max=none").unwrap();
    raw.apply_set("phalanx.2.radius=inf").unwrap();
    let g = GeneralDesign::try_from(&raw).unwrap();
    assert_eq!(g.phalanges[1].max, None);
    assert_eq!(g.phalanges[1].profile, Profile::Straight);

    let mut four = RawGeneral::from_file(Path::new("examples/fourbar.toml")).unwrap();
    four.apply_set("fourbar.a=25").unwrap();
    let g = GeneralDesign::try_from(&four).unwrap();
    assert!(matches!(g.actuation, Actuation::FourBar(f) if f.a == 25.0));

    // Unknown paths and values name themselves.
    for (arg, part) in [
        ("phalanx.3.max=0.6", "phalanx.3.max"),
        ("phalanx.1.colour=1", "phalanx.1.colour"),
        ("fourbar.a=25", "fourbar.a"),
        ("tendon.force=ten", "ten"),
        ("L0", "L0"),
    ] {
        let e = raw.apply_set(arg).expect_err(arg).to_string();
        assert!(e.contains(part), "{arg}: {e}");
    }
    // The origin of a set value is the argument.
    raw.apply_set("phalanx.1.length=-3").unwrap();
    let e = GeneralDesign::try_from(&raw).unwrap_err().to_string();
    assert!(
        e.contains("--set phalanx.1.length=-3") && e.contains("positive"),
        "{e}"
    );
}

#[test]
fn errors_name_the_value_and_the_line() {
    // M = 1.
    refused(
        "L0 = 40\nRobj = 20\n[tendon]\nforce = 1\n[[phalanx]]\nlength = 80\npulley = 1\n",
        &["at least two", "f.toml:5"],
    );
    // min > max.
    let t = PAPER.replace("max = 0.7853981633974483", "min = 0.9\nmax = 0.5");
    refused(&t, &["phalanx.2.max", "0.5", "min = 0.9", "f.toml:"]);
    // Unknown key, with its line.
    let t = PAPER.replace("stiffness = 0", "stiffnes = 0");
    refused(&t, &["stiffnes", "f.toml:17"]);
    // Negative and NaN lengths.
    refused(
        &PAPER.replace("length = 85", "length = -85"),
        &["phalanx.2.length", "-85", "f.toml:12"],
    );
    refused(
        &PAPER.replace("length = 85", "length = nan"),
        &["phalanx.2.length", "NaN"],
    );
    refused(
        &PAPER.replace("thickness = 8.5", "thickness = -1"),
        &["phalanx.2.thickness", "-1"],
    );
    // An object the arc cannot hold.
    refused(
        &PAPER.replace("Robj = 20", "Robj = 150"),
        &["phalanx.2.radius", "Robj"],
    );
    // A chain that cannot reach the object.
    refused(
        &PAPER.replace("L0 = 40", "L0 = 400"),
        &["L0", "400", "reach", "f.toml:3"],
    );
    // Two actuations, or none.
    refused(
        &PAPER.replace("[tendon]", "[fourbar]\na = 1\n[tendon]"),
        &["exactly one"],
    );
    // A pulley without a tendon.
    let tables = include_str!("../examples/torque-table.toml");
    refused(
        &tables.replace("length = 80", "length = 80\npulley = 3"),
        &["phalanx.1.pulley", "tendon"],
    );
    // An unsorted torque table.
    refused(
        &tables.replace("[[0.5, 150.0], [1.2, 198.4]", "[[1.5, 150.0], [1.2, 198.4]"),
        &["phalanx.1.torque", "not sorted", "1.2", "f.toml:"],
    );
    // A missing table.
    refused(
        &tables.replace("torque = [[0.5, 150.0], [1.2, 198.4], [2.0, 230.0]]", ""),
        &["phalanx.1.torque", "every"],
    );
    // A four-bar with three phalanges.
    let four = include_str!("../examples/fourbar.toml");
    refused(
        &format!("{four}[[phalanx]]\nlength = 30\n"),
        &["fourbar", "M = 2", "3 phalanges"],
    );
    // A four-bar that does not assemble over the distal range: say where.
    refused(
        &four.replace("b = 80", "b = 140"),
        &["does not assemble", "θ2 in [", "f.toml:"],
    );
    refused(
        &four.replace("branch = 1", "branch = 0.5"),
        &["fourbar.branch", "+1 or -1"],
    );
    // Too many phalanges for the active-set enumeration.
    let seven = format!(
        "{PAPER}{}",
        "[[phalanx]]\nlength = 10\npulley = 1\n".repeat(5)
    );
    refused(&seven, &["7 tables", "at most 6"]);
    // Malformed TOML.
    refused("L0 = = 4", &["f.toml:1", "malformed"]);
}

#[test]
fn four_bar_that_assembles_only_in_part_of_the_range_says_where() {
    let four = include_str!("../examples/fourbar.toml");
    // |P - J1| runs over [60, 100] mm; with a = 30, b = 100 it must be >= 70.
    let e = parse(&four.replace("b = 80", "b = 100")).unwrap_err();
    let msg = e.to_string();
    assert!(msg.contains("does not assemble"), "{msg}");
    assert!(matches!(
        e,
        Error::InvalidGeneral {
            origin: Origin::File { .. },
            ..
        }
    ));
}
