"""Type stubs of the native module ``stablegrasp._core`` (the Rust library through PyO3)."""

import os
from typing import Any, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

ArrayLike = Union[Sequence[float], npt.NDArray[np.float64]]
ParamValue = Union[float, int, str, None]

class DesignError(ValueError):
    """A design, value or option the model cannot take; the command line's message."""

class Equilibrium:
    """One equilibrium, with the fields of ``stablegrasp equilibria --json``."""

    @property
    def y(self) -> float:
        """Object position Yobj (mm)."""
    @property
    def theta1(self) -> float:
        """Proximal phalanx angle θ1 (rad)."""
    @property
    def theta2(self) -> float:
        """Distal joint angle θ2 (rad)."""
    @property
    def psi(self) -> Optional[float]:
        """Ψ (rad); None for a straight phalanx."""
    @property
    def contact(self) -> Optional[float]:
        """Contact position along the distal phalanx from its joint (mm); None where it does not touch."""
    @property
    def contact_force(self) -> Optional[float]:
        """Contact force F2 (N), positive when compressive; None where it does not touch."""
    @property
    def state(self) -> str:
        """``"free"`` or ``"limit"`` (the closed form); ``"corner"`` or ``"power"`` (general model)."""
    @property
    def stable(self) -> bool:
        """Whether the Hessian of V is positive definite (Eq. 8)."""
    @property
    def eigenvalues(self) -> List[float]:
        """The Hessian's eigenvalues, ascending."""
    @property
    def valid(self) -> bool:
        """Whether ``violations`` is empty."""
    @property
    def violations(self) -> List[str]:
        """Why it is not a valid grasp."""
    @property
    def angles(self) -> List[float]:
        """[θ1, θ2] (rad)."""
    @property
    def contacts(self) -> List[Dict[str, Any]]:
        """The touching contacts: ``{"phalanx", "at", "position", "force"}``."""
    @property
    def grasp(self) -> str:
        """``"precision"`` (the distal phalanx alone) or ``"power"``."""
    @property
    def hessian(self) -> List[List[float]]:
        """The Hessian of V in the state's coordinates, Y last."""
    @property
    def stiffness(self) -> float:
        """Stiffness along Y with the finger relaxed, 1 / (H⁻¹)_YY (N/mm)."""
    def to_dict(self) -> Dict[str, Any]:
        """The fields of ``equilibria --json`` as a dict."""

class Pullout:
    """A quasi-static pull-out run (Section II.D)."""

    @property
    def y(self) -> npt.NDArray[np.float64]: ...
    @property
    def force(self) -> npt.NDArray[np.float64]: ...
    @property
    def theta1(self) -> npt.NDArray[np.float64]: ...
    @property
    def theta2(self) -> npt.NDArray[np.float64]: ...
    @property
    def psi(self) -> npt.NDArray[np.float64]: ...
    @property
    def contact(self) -> npt.NDArray[np.float64]: ...
    @property
    def state(self) -> npt.NDArray[np.str_]: ...
    @property
    def crossings(self) -> List[Dict[str, Any]]:
        """Zero crossings of the force: ``{"y", "stable"}``."""
    @property
    def snaps(self) -> List[Dict[str, float]]:
        """Snaps: ``{"y", "theta1_before", "theta1_after"}``."""

class Design:
    """A finger design with its object (keywords: the paper's symbols, Table I)."""

    def __init__(self, **params: ParamValue) -> None: ...
    @staticmethod
    def from_toml(path_or_text: Union[str, "os.PathLike[str]"]) -> Union["Design", "GeneralDesign"]:
        """Read a design file (a path) or its TOML text."""
    def replace(self, **changes: ParamValue) -> "Design":
        """A checked copy with some parameters changed."""
    def to_toml(self) -> str:
        """The design as a TOML design file."""
    def to_dict(self) -> Dict[str, Optional[float]]:
        """Every parameter by its symbol."""
    @property
    def L0(self) -> float: ...
    @property
    def L1(self) -> float: ...
    @property
    def L2(self) -> float: ...
    @property
    def r1(self) -> float: ...
    @property
    def r2(self) -> float: ...
    @property
    def ratio(self) -> float: ...
    @property
    def d(self) -> float: ...
    @property
    def Rph(self) -> float: ...
    @property
    def theta2_ml(self) -> Optional[float]: ...
    @property
    def K(self) -> float: ...
    @property
    def theta2_0(self) -> float: ...
    @property
    def Fa(self) -> float: ...
    @property
    def Robj(self) -> float: ...
    def equilibria(self, other_contacts: bool = True) -> List[Equilibrium]:
        """Every equilibrium in the physical domain, by increasing y, as ``equilibria --json``."""
    def verdict(self) -> Dict[str, Any]:
        """``{"stable_grasp", "y", "reason"}`` as in ``equilibria --json``."""
    def pullout(
        self,
        y: Optional[ArrayLike] = None,
        *,
        start: Optional[float] = None,
        stop: Optional[float] = None,
        step: Optional[float] = None,
    ) -> Pullout:
        """The pull-out run over evenly spaced positions, or start/stop/step."""
    def landscape(self, y: ArrayLike, theta1: ArrayLike) -> npt.NDArray[np.float64]:
        """V (N·mm) over the grid, shape (len(theta1), len(y))."""
    def limits(
        self,
        param: str,
        over: str,
        over_range: Tuple[float, float, int],
        *,
        objects: Sequence[float] = ...,
        scan: Optional[Tuple[float, float, int]] = None,
        tolerance: float = 1e-6,
    ) -> Dict[str, Any]:
        """The dict of ``stablegrasp limits --json``."""
    def map(
        self,
        x: str,
        x_range: Tuple[float, float, int],
        y: str,
        y_range: Tuple[float, float, int],
    ) -> Dict[str, Any]:
        """Every design of the grid classified, as 2-D arrays (y_points, x_points)."""
    def __eq__(self, other: object) -> bool: ...
    def __hash__(self) -> int: ...

class GeneralDesign:
    """A general finger (GENERAL.md), from ``Design.from_toml``."""

    def __init__(self, text: str) -> None: ...
    def equilibria(self) -> List[Dict[str, Any]]: ...
    def to_dict(self) -> Dict[str, Any]: ...
    def to_toml(self) -> str: ...

def sweep_reasons() -> List[str]: ...
def _sweep(
    base: Design, keys: List[str], columns: List[bytes], progress: bool = False
) -> Tuple[bytes, bytes, bytes, bytes]: ...
def _rust_equilibria_seconds(design: Design, repeats: int) -> float: ...
