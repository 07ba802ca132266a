# Type stub of diskgrav.disks (python/src/disks.cpp).
import numpy as np
import numpy.typing as npt

ArrayLike = npt.ArrayLike
Array = npt.NDArray[np.float64]

class AnalyticDisk:
    """A thin disk with exact sigma, Phi and g = -grad Phi in the plane."""
    def sigma(self, x: ArrayLike, y: ArrayLike) -> Array:
        """Surface density at (x, y), broadcast over NumPy arrays."""
    def phi(self, x: ArrayLike, y: ArrayLike) -> Array:
        """Exact in-plane potential at (x, y); RuntimeError for a density-only disk (paper-disk)."""
    def accel(self, x: ArrayLike, y: ArrayLike) -> tuple[Array, Array]:
        """Exact in-plane acceleration (gx, gy) at (x, y)."""
    @property
    def name(self) -> str:
        """The name make() takes."""
    @property
    def mass(self) -> float:
        """Total mass."""
    @property
    def extent(self) -> float:
        """Half-width of the centred square the accuracy harness covers."""
    @property
    def support_radius(self) -> float:
        """Radius beyond which sigma is zero (inf for infinite disks)."""
    @property
    def mass_outside_extent(self) -> float:
        """Fraction of the mass outside [-extent, extent]^2."""
    @property
    def smooth(self) -> bool:
        """Whether sigma is infinitely differentiable."""
    @property
    def has_potential(self) -> bool:
        """False for density-only profiles."""
    @property
    def description(self) -> str:
        """One line: profile, parameters, smoothness."""

def make(name: str) -> AnalyticDisk:
    """The named disk with its canonical parameters; ValueError naming the known ones otherwise."""

def names() -> list[str]:
    """The names make() knows."""
