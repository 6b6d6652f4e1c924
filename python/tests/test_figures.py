"""Figs. 4-6 of the paper (Rph = 140 mm, Robj = 20 mm, r2/r1 = 0.30) through Python: the
equilibria their captions print, the snap of Fig. 4, and the energy landscape checked by finite
differences against the equilibria's Hessians."""

import numpy as np
import pytest

import stablegrasp as sg

# Captions of Figs. 4-6 (Yobj in mm, one decimal) and Fig. 6's spring (K = 70 N·mm/rad,
# θ20 = 0.40 rad); also in src/paper.rs (FIG4, FIG5, FIG6, FIG4_SNAP_Y).
FIG4 = dict(design=dict(theta2_ml=None), unstable=112.6, stable=None)
FIG5 = dict(design=dict(), unstable=112.6, stable=140.2)  # the default: θ2ML = π/4
FIG6 = dict(design=dict(theta2_ml=None, K=70.0, theta2_0=0.40), unstable=116.2, stable=153.6)
FIG4_SNAP_Y = 113.0
PRINTED = 0.1  # one printed decimal, and the model's own rounding


@pytest.mark.parametrize("fig", [FIG4, FIG5, FIG6], ids=["fig4", "fig5", "fig6"])
def test_caption_equilibria(fig):
    d = sg.Design(Rph=140, Robj=20, **fig["design"])
    valid = [e for e in d.equilibria(other_contacts=False) if e.valid]
    unstable = [e.y for e in valid if not e.stable]
    stable = [e.y for e in valid if e.stable]
    assert len(unstable) == 1 and abs(unstable[0] - fig["unstable"]) <= PRINTED
    if fig["stable"] is None:
        assert stable == []
        assert d.verdict()["reason"] == "unstable"
    else:
        assert len(stable) == 1 and abs(stable[0] - fig["stable"]) <= PRINTED
        assert d.verdict()["y"] == stable[0]


def test_fig4_snap_when_pulled_out():
    # Fig. 4's caption: θ1 rapidly decreases at Yobj = 113 mm as the object is pulled out; the
    # pull-out run of Fig. 7 (θ2ML = 0.78 rad, Robj 20 mm) snaps there, past the saddle.
    run = sg.Design(theta2_ml=0.78, Robj=20).pullout()  # 40 to 200 mm by 0.5 mm
    assert len(run.snaps) == 1
    assert abs(run.snaps[0]["y"] - FIG4_SNAP_Y) <= 1.0
    assert run.snaps[0]["theta1_after"] < run.snaps[0]["theta1_before"]  # "θ1 rapidly decreases"


def fd_gradient_hessian(design, y0, t0, h):
    """Central differences of the landscape V(θ1, Y) on a 3×3 grid around (θ1, Y)."""
    v = design.landscape(np.linspace(y0 - h, y0 + h, 3), np.linspace(t0 - h, t0 + h, 3))
    # v[j, i]: θ1 index j, Y index i.
    g = np.array([(v[2, 1] - v[0, 1]) / (2 * h), (v[1, 2] - v[1, 0]) / (2 * h)])
    htt = (v[2, 1] - 2 * v[1, 1] + v[0, 1]) / h**2
    hyy = (v[1, 2] - 2 * v[1, 1] + v[1, 0]) / h**2
    hty = (v[2, 2] - v[2, 0] - v[0, 2] + v[0, 0]) / (4 * h**2)
    return g, np.array([[htt, hty], [hty, hyy]])


@pytest.mark.parametrize("fig", [FIG4, FIG6], ids=["fig4", "fig6"])
def test_landscape_is_stationary_at_free_equilibria_with_their_hessian(fig):
    d = sg.Design(Rph=140, Robj=20, **fig["design"])
    free = [e for e in d.equilibria(other_contacts=False) if e.valid and e.state == "free"]
    assert free
    for e in free:
        g, hess = fd_gradient_hessian(d, e.y, e.theta1, 1e-3)
        scale = np.abs(np.array(e.hessian)) * 1e-3  # the gradient one step away
        assert np.all(np.abs(g) <= np.diag(scale) + 1e-9)
        np.testing.assert_allclose(hess, np.array(e.hessian), rtol=1e-3, atol=1e-6)


def test_stiffness_is_the_slope_of_the_pullout_force():
    d = sg.Design()  # Fig. 5: the stable grasp against the limit
    g = next(e for e in d.equilibria(other_contacts=False) if e.stable and e.valid)
    run = d.pullout(np.linspace(g.y - 0.5, g.y + 0.5, 11))
    assert set(run.state) == {"limit"}
    slope = np.polyfit(run.y, run.force, 1)[0]
    assert slope == pytest.approx(g.stiffness, rel=1e-2)
    assert g.stiffness == pytest.approx(1.0 / np.linalg.inv(np.array(g.hessian))[-1, -1], rel=1e-12)


def test_free_stiffness_is_the_relaxed_slope_of_the_pullout_force():
    d = sg.Design(Rph=140, Robj=20, **FIG6["design"])  # Fig. 6: a free-state stable grasp
    g = next(e for e in d.equilibria(other_contacts=False) if e.stable and e.valid)
    assert g.state == "free"
    run = d.pullout(np.linspace(g.y - 0.5, g.y + 0.5, 11))
    slope = np.polyfit(run.y, run.force, 1)[0]
    assert slope == pytest.approx(g.stiffness, rel=1e-2)
    assert g.stiffness == pytest.approx(1.0 / np.linalg.inv(np.array(g.hessian))[-1, -1], rel=1e-9)
