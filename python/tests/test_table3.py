"""Table III of the paper through Python: every cell, against the printed calculated values and
against the command line's JSON for the same designs."""

import math

import pytest

import stablegrasp as sg

# Table III of Kragten et al. (the numbers between brackets: the calculated stable equilibrium
# positions Yobj in mm against the mechanical limit θ2ML = 0.78 rad; None where the table prints
# "-"), for the objects Robj = 20, 40, 55 mm. Rows: Rph (mm), r2/r1 as printed, and the r1 (mm)
# it stands for (Table II: r2 = 4.7 mm, r1 = 15.5 or 10 mm). Also in src/paper.rs (TABLE_III).
TABLE_III = [
    (80.0, 0.30, 15.5, [119.4, 133.6, 141.5]),
    (90.0, 0.30, 15.5, [123.1, 138.4, 147.0]),
    (140.0, 0.30, 15.5, [140.2, 160.2, None]),
    (200.0, 0.30, 15.5, [158.3, None, None]),
    (math.inf, 0.30, 15.5, [None, None, None]),
    (80.0, 0.47, 10.0, [None, None, None]),
    (90.0, 0.47, 10.0, [None, None, None]),
    (140.0, 0.47, 10.0, [None, 160.2, None]),
    (200.0, 0.47, 10.0, [158.3, None, None]),
    (math.inf, 0.47, 10.0, [None, None, None]),
]
OBJECTS = [20.0, 40.0, 55.0]
THETA2_ML = 0.78  # the experiments' limit (Section III.B)
# The paper prints one decimal and computed with θ2ML = π/4 where the experiments used 0.78 rad:
# the reproduction (README, `stablegrasp reproduce`) finds 0.2-0.4 mm between them, so 0.5 mm.
TOLERANCE_MM = 0.5

CELLS = [
    (rph, ratio, r1, robj, expected)
    for rph, ratio, r1, row in TABLE_III
    for robj, expected in zip(OBJECTS, row)
]


def limit_grasp(design):
    """The stable precision grasp against the mechanical limit (Table III's column), or None."""
    for e in design.equilibria(other_contacts=False):
        if e.stable and e.valid and e.state == "limit":
            return e.y
    return None


@pytest.mark.parametrize("rph,ratio,r1,robj,expected", CELLS)
def test_table_iii_cell_matches_the_paper(rph, ratio, r1, robj, expected):
    d = sg.Design(Rph=rph, r1=r1, Robj=robj, theta2_ml=THETA2_ML)
    assert round(d.ratio, 2) == pytest.approx(ratio, abs=0.01)
    y = limit_grasp(d)
    if expected is None:
        assert y is None, "the paper prints '-' but Python finds %s" % y
    else:
        assert y is not None, "the paper prints %s but Python finds none" % expected
        assert abs(y - expected) <= TOLERANCE_MM


def cli_design(design_json):
    """The CLI's design dict with Python's values (its "inf" string is math.inf)."""
    return {k: (math.inf if v == "inf" else v) for k, v in design_json.items()}


@pytest.mark.parametrize("rph,ratio,r1,row", TABLE_III)
def test_table_iii_row_equals_the_cli_json(cli_json, rph, ratio, r1, row):
    rph_text = "inf" if math.isinf(rph) else repr(rph)
    out = cli_json(
        "equilibria",
        "--set", "Rph=" + rph_text,
        "--set", "r1=%r" % r1,
        "--set", "theta2_ml=%r" % THETA2_ML,
        "--objects", ",".join(repr(o) for o in OBJECTS),
    )
    assert len(out["objects"]) == len(OBJECTS)
    for robj, obj in zip(OBJECTS, out["objects"]):
        d = sg.Design(Rph=rph, r1=r1, Robj=robj, theta2_ml=THETA2_ML)
        # The same Rust code behind both interfaces, and JSON floats round-trip exactly: the
        # values are identical, not merely close.
        assert d.to_dict() == cli_design(obj["design"])
        quality = ("basin", "holding_force", "barrier", "stiffness")
        cli = [{k: v for k, v in e.items() if k not in quality} for e in obj["equilibria"]]
        assert [e.to_dict() for e in d.equilibria()] == cli
        assert d.verdict() == obj["verdict"]
