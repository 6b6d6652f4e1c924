"""Type stubs of the ``stablegrasp`` package."""

from typing import Dict, Mapping, Optional, Tuple

import numpy as np
import numpy.typing as npt

from ._core import Design as Design
from ._core import DesignError as DesignError
from ._core import Equilibrium as Equilibrium
from ._core import GeneralDesign as GeneralDesign
from ._core import Pullout as Pullout

REASONS: Tuple[str, ...]

def sweep(
    designs: Mapping[str, npt.ArrayLike],
    base: Optional[Design] = None,
    progress: bool = False,
) -> Dict[str, np.ndarray]:
    """Evaluate many designs in parallel: ``count``, ``stable_y``, ``stiffness``, ``reason``."""
