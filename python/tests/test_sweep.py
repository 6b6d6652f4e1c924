"""`sweep` equals a Python loop over `Design.equilibria()` on random designs."""

import numpy as np
import pytest

import stablegrasp as sg

N = 1000


def random_designs(n, seed):
    """Designs over Table I's ranges and beyond: straight phalanges, no limit, springs, and
    objects larger than the arc (invalid designs)."""
    rng = np.random.default_rng(seed)
    rph = rng.uniform(30.0, 250.0, n)
    rph[rng.random(n) < 0.1] = np.inf
    ml = rng.uniform(-1.0, 1.5, n)
    ml[rng.random(n) < 0.1] = np.inf  # no mechanical limit
    return {
        "Rph": rph,
        "r1": rng.uniform(6.0, 20.0, n),
        "theta2_ml": ml,
        "K": np.where(rng.random(n) < 0.5, 0.0, rng.uniform(0.0, 200.0, n)),
        "theta2_0": rng.uniform(-1.0, 1.5, n),
        "Robj": rng.uniform(10.0, 60.0, n),
    }


def loop(designs, base):
    n = len(next(iter(designs.values())))
    count, y, k, reason = [], [], [], []
    for i in range(n):
        try:
            d = base.replace(**{p: float(v[i]) for p, v in designs.items()})
        except sg.DesignError:
            count.append(0), y.append(np.nan), k.append(np.nan), reason.append("invalid_design")
            continue
        eqs = d.equilibria(other_contacts=False)
        grasp = next((e for e in eqs if e.stable and e.valid), None)
        count.append(len(eqs))
        y.append(grasp.y if grasp else np.nan)
        k.append(grasp.stiffness if grasp else np.nan)
        reason.append(d.verdict()["reason"] or "")
    return count, y, k, reason


@pytest.mark.parametrize("base", [sg.Design(), sg.Design(L0=35, Fa=10, d=6)])
def test_sweep_equals_a_python_loop(base):
    designs = random_designs(N, seed=10)
    got = sg.sweep(designs, base=base)
    count, y, k, reason = loop(designs, base)
    np.testing.assert_array_equal(got["count"], count)
    np.testing.assert_array_equal(got["stable_y"], y)  # NaN equal to NaN, else identical
    np.testing.assert_array_equal(got["stiffness"], k)
    np.testing.assert_array_equal(got["reason"], reason)
    # The random designs reach every kind of outcome, so the comparison covers them.
    kinds = set(got["reason"])
    assert {"", "invalid_design", "unstable"} <= kinds and len(kinds) >= 5
    assert set(got["reason"]) <= set(sg.REASONS)


def test_sweep_stiffness_is_the_relaxed_stiffness_of_the_hessian():
    designs = random_designs(200, seed=3)
    got = sg.sweep(designs)
    checked = 0
    for i in np.flatnonzero(~np.isnan(got["stable_y"]))[:50]:
        d = sg.Design(**{p: float(v[i]) for p, v in designs.items()})
        g = next(e for e in d.equilibria(other_contacts=False) if e.stable and e.valid)
        h = np.array(g.hessian)
        assert got["stiffness"][i] == pytest.approx(1.0 / np.linalg.inv(h)[-1, -1], rel=1e-9)
        checked += 1
    assert checked > 10


def test_sweep_of_the_pulley_ratio_sets_r1():
    got = sg.sweep({"ratio": np.array([0.30, 0.47]), "Robj": np.array([40.0, 40.0])},
                   base=sg.Design(theta2_ml=0.78))
    expected = [sg.Design(ratio=r, Robj=40, theta2_ml=0.78).verdict()["y"] for r in (0.30, 0.47)]
    np.testing.assert_array_equal(got["stable_y"], [np.nan if v is None else v for v in expected])


def test_sweep_with_a_progress_bar_and_of_nothing():
    got = sg.sweep({"Robj": np.linspace(15, 60, 50)}, progress=True)
    assert got["count"].shape == (50,)
    empty = sg.sweep({"Robj": np.array([])})
    assert all(a.shape == (0,) for a in empty.values())
