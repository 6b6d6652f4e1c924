"""The package's API: types, numpy dtypes and shapes, pickling, TOML, and bad input."""

import math
import pickle

import numpy as np
import pytest

import stablegrasp as sg


def test_keywords_by_symbol_and_by_name_and_defaults():
    d = sg.Design(Rph=140, theta2_ml=0.78, Robj=40)
    assert (d.Rph, d.theta2_ml, d.Robj) == (140.0, 0.78, 40.0)
    assert d == sg.Design(distal_curvature_radius=140, mechanical_limit=0.78, object_radius=40)
    # The rest is the embedded default, the finger of Fig. 5 (Table I constants).
    assert (d.L0, d.L1, d.L2, d.r1, d.r2, d.Fa) == (40.0, 80.0, 85.0, 15.5, 4.7, 12.8)
    straight = sg.Design(Rph=math.inf, theta2_ml=None)
    assert math.isinf(straight.Rph) and straight.theta2_ml is None
    assert sg.Design(Rph="inf", theta2_ml="none") == straight
    assert sg.Design(ratio=0.47).r1 == pytest.approx(4.7 / 0.47, rel=1e-15)


def test_replace_repr_equality_hash():
    d = sg.Design(Rph=140)
    e = d.replace(Robj=40)
    assert e.Robj == 40.0 and d.Robj == 20.0  # immutable
    assert e != d and e == sg.Design(Robj=40) and hash(e) == hash(sg.Design(Robj=40))
    assert d.replace(ratio=0.47).r1 == pytest.approx(10.0, rel=1e-12)
    assert repr(sg.Design()).startswith("Design(L0=40.0, L1=80.0")
    assert "Rph=inf" in repr(sg.Design(Rph=math.inf)) and "theta2_ml=None" in repr(
        sg.Design(theta2_ml=None)
    )
    assert len({sg.Design(), sg.Design(), e}) == 2


@pytest.mark.parametrize(
    "params", [dict(), dict(Rph=math.inf, theta2_ml=None), dict(K=70, theta2_0=0.4, r1=10)]
)
def test_pickle_round_trip(params):
    d = sg.Design(**params)
    back = pickle.loads(pickle.dumps(d))
    assert back == d and back.to_dict() == d.to_dict()
    assert [e.to_dict() for e in back.equilibria()] == [e.to_dict() for e in d.equilibria()]


def test_to_toml_reads_back_here_and_in_the_cli(tmp_path, cli_json):
    d = sg.Design(Rph=math.inf, theta2_ml=None, K=55, theta2_0=-0.52, Robj=31.25)
    assert sg.Design.from_toml(d.to_toml()) == d
    path = tmp_path / "design.toml"
    path.write_text(d.to_toml())
    assert sg.Design.from_toml(path) == d
    assert sg.Design.from_toml(str(path)) == d
    out = cli_json("equilibria", "--design", str(path))
    assert {k: (math.inf if v == "inf" else v) for k, v in out["design"].items()} == d.to_dict()
    assert [e.to_dict() for e in d.equilibria()] == [without_quality(e) for e in out["equilibria"]]


def test_from_toml_reads_the_repository_examples(cli_json):
    from conftest import REPO

    paper = sg.Design.from_toml(REPO / "examples" / "table3-rph90.toml")
    assert isinstance(paper, sg.Design) and paper.Rph == 90.0
    general = sg.Design.from_toml(REPO / "examples" / "three-phalanx.toml")
    assert isinstance(general, sg.GeneralDesign)
    out = cli_json("equilibria", "--design", str(REPO / "examples" / "three-phalanx.toml"))
    # The CLI adds each stable grasp's quality (issue 12); the Python list does not carry it.
    cli = [without_quality(e) for e in out["equilibria"]]
    assert general.equilibria() == cli
    assert general.to_dict() == out["design"]
    assert pickle.loads(pickle.dumps(general)).equilibria() == cli


def test_equilibrium_fields_and_types():
    eqs = sg.Design(Robj=40, theta2_ml=0.78).equilibria(other_contacts=False)
    assert [type(e) for e in eqs] == [sg.Equilibrium] * 2
    keys = ["y", "theta1", "theta2", "psi", "contact", "contact_force", "state", "stable",
            "eigenvalues", "valid", "violations", "angles", "contacts", "grasp"]
    assert list(eqs[0].to_dict()) == keys
    for e in eqs:
        assert all(getattr(e, k) == v for k, v in e.to_dict().items())
    assert [e.state for e in eqs] == ["free", "limit"]
    assert [len(e.eigenvalues) for e in eqs] == [2, 1]
    assert sg.Design(Rph=math.inf).equilibria(other_contacts=False)[0].psi is None
    # The general model's others come too, as in `equilibria --json`: the end corner at 168.66 mm.
    others = [e for e in sg.Design().equilibria() if e.state in ("corner", "power")]
    assert any(e.state == "corner" and e.valid and abs(e.y - 168.7) < 0.1 for e in others)
    assert all(e.contacts for e in others)


def test_numpy_dtypes_and_shapes():
    d = sg.Design()
    run = d.pullout(np.arange(40.0, 200.01, 0.5))
    n = 321
    for name in ["y", "force", "theta1", "theta2", "psi", "contact"]:
        a = getattr(run, name)
        assert isinstance(a, np.ndarray) and a.dtype == np.float64 and a.shape == (n,)
    assert run.state.dtype.kind == "U" and run.state.shape == (n,)
    assert set(run.state) <= {"free", "limit", "corner", "no_contact"}
    assert np.all(np.isnan(run.theta1[run.state == "no_contact"]))
    np.testing.assert_allclose(run.y, np.arange(40.0, 200.01, 0.5), rtol=0, atol=1e-9)
    assert run.crossings == d.pullout(start=40, stop=200, step=0.5).crossings
    back = d.pullout(np.arange(200.0, 39.99, -0.5))
    np.testing.assert_allclose(back.y, np.arange(200.0, 39.99, -0.5), rtol=0, atol=1e-9)
    v = d.landscape(np.linspace(105, 150, 7), np.linspace(1.2, 1.6, 5))
    assert v.dtype == np.float64 and v.shape == (5, 7)
    m = d.map("Rph", (80, 200, 4), "theta2_ml", (0.4, 1.2, 3))
    assert m["class"].shape == (3, 4) and m["class"].dtype.kind == "U"
    for k in ["grasp_y", "stiffness", "tip_margin", "limit_margin", "contact_force", "limit_clearance"]:
        assert m[k].dtype == np.float64 and m[k].shape == (3, 4)
    np.testing.assert_array_equal(np.isnan(m["grasp_y"]), m["class"] != "stable")
    s = sg.sweep({"Robj": np.array([20.0, 40.0, 55.0, 150.0])})
    assert s["count"].dtype == np.int64 and s["stable_y"].dtype == np.float64
    assert s["stiffness"].dtype == np.float64 and s["reason"].dtype.kind == "U"
    assert all(a.shape == (4,) for a in s.values())
    assert list(s["reason"]) == ["", "", "beyond_tip", "invalid_design"]


def test_map_and_limits_equal_the_cli(cli_json):
    d = sg.Design()
    m = d.map("Rph", (80, 200, 4), "theta2_ml", (0.4, 1.2, 3))
    out = cli_json("map", "--x", "Rph=80:200:4", "--y", "theta2_ml=0.4:1.2:3")
    cells = out["cells"]
    assert [c["class"] for c in cells] == list(m["class"].ravel())
    got = [None if math.isnan(v) else v for v in m["stiffness"].ravel()]
    assert got == [c["stiffness"] for c in cells]
    lim = d.limits("theta2_ml", "Rph", (80, 200, 4))
    assert lim == cli_json("limits", "--param", "theta2_ml", "--over", "Rph=80:200:4")


def cli_message(cli, arg):
    code, _, err = cli("equilibria", "--set", arg)
    assert code == 2
    return err.strip().removeprefix("error: ")


@pytest.mark.parametrize(
    "kwargs,arg,names",
    [
        (dict(Rph=float("nan")), "Rph=nan", "Rph = NaN"),
        (dict(L1=-5), "L1=-5", "L1 = -5"),
        (dict(foo=1), "foo=1", "`foo`"),
        (dict(Robj=150), "Robj=150", "Robj = 150"),
    ],
)
def test_bad_values_raise_design_error_with_the_cli_message(cli, kwargs, arg, names):
    with pytest.raises(sg.DesignError) as err:
        sg.Design(**kwargs)
    assert isinstance(err.value, ValueError)
    assert names in str(err.value)
    # The command line's message, with its origin `--set X` said as `keyword argument X`.
    assert str(err.value) == cli_message(cli, arg).replace("--set ", "keyword argument ")


@pytest.mark.parametrize("value", [[1.0], "abc", True, object()])
def test_wrong_types_raise_design_error_naming_the_value(value):
    with pytest.raises(sg.DesignError, match=r"cannot read `Rph` = .*expected a number"):
        sg.Design(Rph=value)


def test_bad_options_raise_design_error():
    d = sg.Design()
    with pytest.raises(sg.DesignError, match="evenly spaced"):
        d.pullout([40.0, 41.0, 45.0])
    with pytest.raises(sg.DesignError, match="--step"):
        d.pullout(start=40, stop=200, step=-1)
    with pytest.raises(sg.DesignError, match="needs at least 2"):
        d.landscape([100.0], [1.2, 1.3])
    with pytest.raises(sg.DesignError, match="unknown design parameter `nope`"):
        d.limits("nope", "Rph", (80, 200, 3))
    with pytest.raises(sg.DesignError, match="N >= 2"):
        d.map("Rph", (80, 200, 1), "K", (0, 100, 3))
    with pytest.raises(sg.DesignError, match="equal lengths"):
        sg.sweep({"Robj": [20.0, 30.0], "Rph": [100.0]})
    with pytest.raises(sg.DesignError, match="unknown design parameter `nope`"):
        sg.sweep({"nope": [1.0]})
    with pytest.raises(sg.DesignError, match="1-D"):
        sg.sweep({"Robj": [[20.0]]})
    with pytest.raises(sg.DesignError, match=r"from keyword argument Robj=150\)"):
        d.replace(Robj=150)


QUALITY_KEYS = ("basin", "holding_force", "barrier", "stiffness")


def without_quality(e):
    """The CLI's equilibrium without issue 12's quality fields, which `Equilibrium.to_dict()`
    does not carry (they take a basin bisection per grasp)."""
    return {k: v for k, v in e.items() if k not in QUALITY_KEYS}
