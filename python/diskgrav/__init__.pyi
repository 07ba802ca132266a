# Type stub of the diskgrav package (python/src/*.cpp); docs/python.md describes the API.
from typing import Any, Literal, Optional, Sequence, Union, overload

import numpy as np
import numpy.typing as npt

from . import disks as disks

ArrayLike = npt.ArrayLike
Array = npt.NDArray[np.float64]
Kernel = Literal["lattice", "paper", "cell-average", "integrated", "softened"]
Precision = Literal["double", "single"]
Planner = Literal["estimate", "measure", "patient", "exhaustive", "wisdom-only"]

def potential(sigma: ArrayLike, hx: float, hy: Optional[float] = None, *, x0: float = 0.0, y0: float = 0.0,
              kernel: Kernel = "lattice", precision: Precision = "double", threads: int = 1,
              softening: Optional[float] = None, planner: Planner = "measure") -> Array:
    """Phi of a Cartesian density [ny][nx] in one call, as `diskgrav potential` computes it."""

class _Solver:
    """What CartesianSolver, CylindricalSolver and PolarSolver share."""
    def solve(self, sigma: Optional[ArrayLike], out: Optional[Array] = None) -> Array:
        """Load sigma (None: the last deposit), solve, return Phi (a copy, or out)."""
    def accelerations(self, out: Optional[Sequence[Array]] = None) -> tuple[Array, Array]:
        """g = -grad Phi of the last solve: (gx, gy) or (gr, gphi)."""
    def deposit(self, x: ArrayLike, y: ArrayLike, m: ArrayLike) -> None:
        """Cloud-in-cell deposit of particle masses; solve(None) solves it."""
    def interpolate(self, x: ArrayLike, y: ArrayLike) -> tuple[Array, Array, Array]:
        """(phi, gx, gy) at the points from the last solve."""
    @property
    def shape(self) -> tuple[int, int]:
        """The shape of sigma and Phi: (ny, nx) or (nphi, nr)."""
    @property
    def setup_seconds(self) -> float:
        """Wall seconds of the construction."""
    @property
    def last_solve_seconds(self) -> float:
        """Wall seconds of the last solve (the load and the copy excluded)."""
    @property
    def options(self) -> str:
        """The solver's option string."""
    @property
    def loaded_mass(self) -> float:
        """Total mass of the loaded density."""

class CartesianSolver(_Solver):
    """The Cartesian convolution solver on [ny][nx] arrays, planned once."""
    def __init__(self, nx: int, ny: int, hx: float, hy: float, x0: float = 0.0, y0: float = 0.0,
                 kernel: Kernel = "lattice", precision: Precision = "double", threads: int = 1,
                 softening: Optional[float] = None, *, accel: Literal["fd", "kernel"] = "fd",
                 planner: Planner = "measure") -> None: ...
    @property
    def nx(self) -> int: ...
    @property
    def ny(self) -> int: ...
    @property
    def hx(self) -> float: ...
    @property
    def hy(self) -> float: ...
    @property
    def x(self) -> Array:
        """Cell-centre x coordinates, [nx]."""
    @property
    def y(self) -> Array:
        """Cell-centre y coordinates, [ny]."""

class CylindricalSolver(_Solver):
    """The cylindrical solver on [nphi][nr] arrays, warm-started across solves."""
    def __init__(self, nr: int, nphi: int, hr: float, *, nz: Optional[int] = None, zmax: Optional[float] = None,
                 method: Literal["direct", "sor"] = "direct", multipole_order: int = 2, tol: float = 1e-8,
                 budget: Optional[int] = None, threads: int = 1, softening: Optional[float] = None,
                 omega: Optional[float] = None, max_iter: int = 20000, planner: Planner = "measure") -> None: ...
    @property
    def nr(self) -> int: ...
    @property
    def nphi(self) -> int: ...
    @property
    def hr(self) -> float: ...
    @property
    def nz(self) -> int: ...
    @property
    def zmax(self) -> float: ...
    @property
    def last_iterations(self) -> int:
        """SOR sweeps of the last solve, summed over the harmonics (0 for direct)."""
    @property
    def last_residual(self) -> float:
        """Relative residual of the last solve."""
    @property
    def last_converged(self) -> bool:
        """Whether the last solve met tol."""
    def harmonics(self) -> tuple[npt.NDArray[np.int64], Array]:
        """Per harmonic m = 0 .. nphi/2: sweeps and residual share of the last solve."""
    def reset(self) -> None:
        """Forget the warm state."""

class PolarSolver(_Solver):
    """The polar convolution solver on [nphi][nr] arrays: uniform (hr) or log-polar (r0 to r1) rings."""
    def __init__(self, nr: int, nphi: int, hr: Optional[float] = None, *,
                 spacing: Literal["uniform", "log"] = "uniform", r0: Optional[float] = None,
                 r1: Optional[float] = None, kernel: Literal["cell", "plummer-rr", "plummer"] = "cell",
                 softening: Optional[float] = None, inner: Literal["excluded", "point-mass"] = "excluded",
                 threads: int = 1, planner: Planner = "measure") -> None: ...
    @property
    def nr(self) -> int: ...
    @property
    def nphi(self) -> int: ...
    @property
    def spacing(self) -> str: ...
    @property
    def hr(self) -> Optional[float]:
        """Radial spacing of the uniform grid (None on the log grid)."""
    @property
    def q(self) -> Optional[float]:
        """Ratio of the log grid's successive ring edges (None on the uniform grid)."""
    @property
    def r0(self) -> float:
        """Inner edge of the grid (0 on the uniform grid)."""
    @property
    def r1(self) -> float:
        """Outer edge of the grid."""
    @property
    def r(self) -> Array:
        """Radii of the target points (nr values)."""
    @property
    def angle(self) -> Array:
        """Angles of the cell centres (nphi values)."""
    @property
    def central_mass(self) -> float:
        """The log grid's mass inside r0 held as a central point mass."""

@overload
def make_solver(kind: Literal["cartesian"], **options: Any) -> CartesianSolver: ...
@overload
def make_solver(kind: Literal["cylindrical"], **options: Any) -> CylindricalSolver: ...
@overload
def make_solver(kind: Literal["polar"], **options: Any) -> PolarSolver: ...
@overload
def make_solver(kind: str, **options: Any) -> Union[CartesianSolver, CylindricalSolver, PolarSolver]:
    """The solver of the kind the library's factory names, built with that class's keyword options."""
