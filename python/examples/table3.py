"""Table III and Fig. 11 of Kragten et al., *Stable Precision Grasps by Underactuated Fingers*,
computed with the stablegrasp package (notebook-style: run it, or paste the cells).

    python python/examples/table3.py OUTPUT_DIR

prints Table III (the stable equilibrium positions against the mechanical limit θ2ML = 0.78 rad
beside the paper's calculated values) and writes Fig. 11 (the interval of θ2ML with a stable
precision grasp against Rph, for the three objects) as OUTPUT_DIR/fig11.png and fig11.svg.
"""

# %% Setup
import math
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # files only, no window
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import stablegrasp as sg  # noqa: E402

OBJECTS = [20.0, 40.0, 55.0]  # Robj (mm)
THETA2_ML = 0.78  # the experiments' mechanical limit (rad)

# Table III as printed: Rph (mm), r1 (mm; r2/r1 = 0.30 or 0.47 with r2 = 4.7 mm), and the
# calculated positions Yobj (mm) for the three objects, None for "-".
PAPER = [
    (80.0, 15.5, [119.4, 133.6, 141.5]),
    (90.0, 15.5, [123.1, 138.4, 147.0]),
    (140.0, 15.5, [140.2, 160.2, None]),
    (200.0, 15.5, [158.3, None, None]),
    (math.inf, 15.5, [None, None, None]),
    (80.0, 10.0, [None, None, None]),
    (90.0, 10.0, [None, None, None]),
    (140.0, 10.0, [None, 160.2, None]),
    (200.0, 10.0, [158.3, None, None]),
    (math.inf, 10.0, [None, None, None]),
]


def limit_grasp(design):
    """Table III's quantity: the stable precision grasp against the limit, or None."""
    for e in design.equilibria(other_contacts=False):
        if e.stable and e.valid and e.state == "limit":
            return e.y
    return None


def show(y):
    return "-" if y is None else "%.1f" % y


# %% Table III
def table_iii():
    lines = [
        "| Rph | r2/r1 | " + " | ".join("Robj %g: paper / computed" % r for r in OBJECTS) + " |",
        "|---|---|" + "---|" * len(OBJECTS),
    ]
    for rph, r1, paper in PAPER:
        base = sg.Design(Rph=rph, r1=r1, theta2_ml=THETA2_ML)
        cells = [
            "%s / %s" % (show(p), show(limit_grasp(base.replace(Robj=robj))))
            for robj, p in zip(OBJECTS, paper)
        ]
        lines.append("| %g | %.2f | %s |" % (rph, base.ratio, " | ".join(cells)))
    return "\n".join(lines)


# %% Fig. 11: the interval of θ2ML with a stable precision grasp, against Rph
def fig11(out_dir: Path, points: int = 120):
    limits = sg.Design().limits("theta2_ml", "Rph", (80.0, 250.0, points), objects=OBJECTS)
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    for robj, color in zip(OBJECTS, ["tab:blue", "tab:orange", "tab:green"]):
        rows = [r for r in limits["rows"] if r["Robj"] == robj and r["intervals"]]
        rph = np.array([r["Rph"] for r in rows])
        lower = np.array([r["intervals"][0]["lower"] for r in rows])
        upper = np.array([r["intervals"][-1]["upper"] for r in rows])
        ax.fill_between(rph, lower, upper, color=color, alpha=0.15)
        ax.plot(rph, upper, color=color, label="Robj = %g mm, upper (tip)" % robj)
        ax.plot(rph, lower, color=color, linestyle="--", label="lower (Eq. 13)")
    ax.set_xlabel("Rph [mm]")
    ax.set_ylabel("θ2ML [rad]")
    ax.set_title("Fig. 11: θ2ML with a stable precision grasp")
    ax.legend(fontsize=7, ncol=2)
    ax.grid(alpha=0.3)
    out_dir.mkdir(parents=True, exist_ok=True)
    written = []
    for ext in ("png", "svg"):
        path = out_dir / ("fig11." + ext)
        fig.savefig(path, dpi=120)
        written.append(path)
    plt.close(fig)
    return written


# %% Run
if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: python table3.py OUTPUT_DIR")
    print(table_iii())
    for path in fig11(Path(sys.argv[1])):
        print("wrote", path)
