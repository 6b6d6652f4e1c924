"""Stable precision grasps by underactuated fingers, from Python.

The model of Kragten, Baril, Gosselin and Herder, *Stable Precision Grasps by Underactuated
Fingers* (IEEE T-RO), computed by the Rust library ``stablegrasp``: every call goes to it, so
the numbers are those of the ``stablegrasp`` command line. Units: mm, N, rad; energy N·mm;
spring stiffness N·mm/rad.

>>> import stablegrasp as sg
>>> d = sg.Design(Rph=140, theta2_ml=0.78, Robj=40)
>>> [round(e.y, 1) for e in d.equilibria() if e.stable and e.valid and e.grasp == "precision"]
[159.9]
"""

from __future__ import annotations

from typing import Dict, Mapping, Optional

import numpy as np

from ._core import (
    Design,
    DesignError,
    Equilibrium,
    GeneralDesign,
    Pullout,
    _sweep,
    sweep_reasons,
)

__all__ = [
    "Design",
    "DesignError",
    "Equilibrium",
    "GeneralDesign",
    "Pullout",
    "REASONS",
    "sweep",
]

#: Every value of a sweep's ``reason``: ``""`` where a stable precision grasp exists, else the
#: verdict's reason of ``stablegrasp equilibria --json`` (``no_contact``, ``unstable``,
#: ``no_limit_equilibrium``, ``beyond_tip``, ``leaves_limit``, ``tensile_contact``,
#: ``exceeds_limit``, ``undetermined``) or ``invalid_design``.
REASONS = tuple(sweep_reasons())

_REASON_ARRAY = np.array(REASONS, dtype="<U%d" % max(len(r) for r in REASONS))


def _column(key: str, values) -> np.ndarray:
    array = np.ascontiguousarray(np.asarray(values, dtype=np.float64))
    if array.ndim != 1:
        raise DesignError(
            "sweep: `%s` must be a 1-D array of values, not of shape %s" % (key, array.shape)
        )
    return array


def sweep(
    designs: Mapping[str, "np.ndarray"],
    base: Optional[Design] = None,
    progress: bool = False,
) -> Dict[str, np.ndarray]:
    """Evaluate many designs at once, in parallel (rayon) with the GIL released.

    ``designs`` maps parameter names (the keywords of :class:`Design`) to equal-length 1-D
    arrays; design ``i`` is ``base`` (default: ``Design()``) with each parameter set to its
    ``i``-th value. Returns a dict of numpy arrays of that length:

    - ``count`` (int64): the number of equilibria of the paper's closed form (the distal profile
      the only contact: ``len(d.equilibria(other_contacts=False))``; 0 for an invalid design);
    - ``stable_y`` (float64, mm): the stable precision grasp's position, NaN where none;
    - ``stiffness`` (float64, N/mm): its stiffness along Y with the finger relaxed
      (1 / (H⁻¹)_YY, Eq. 8), NaN where none;
    - ``reason`` (str): why there is no stable grasp, ``""`` where there is one (see
      :data:`REASONS`).

    ``progress=True`` shows a progress bar on the terminal (standard error).
    """
    if base is None:
        base = Design()
    if not isinstance(base, Design):
        raise DesignError("sweep: base must be a Design, not %s" % type(base).__name__)
    keys = list(designs.keys())
    columns = [_column(k, designs[k]) for k in keys]
    lengths = {k: len(c) for k, c in zip(keys, columns)}
    if len(set(lengths.values())) > 1:
        raise DesignError(
            "sweep: the arrays must have equal lengths, got "
            + ", ".join("%s: %d" % kv for kv in lengths.items())
        )
    count, stable_y, stiffness, codes = _sweep(
        base, [str(k) for k in keys], [c.tobytes() for c in columns], progress
    )
    return {
        "count": np.frombuffer(count, dtype=np.int64).copy(),
        "stable_y": np.frombuffer(stable_y, dtype=np.float64).copy(),
        "stiffness": np.frombuffer(stiffness, dtype=np.float64).copy(),
        "reason": _REASON_ARRAY[np.frombuffer(codes, dtype=np.uint8)],
    }
