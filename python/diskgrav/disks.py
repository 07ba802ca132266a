"""The analytic thin disks with exact in-plane potential and acceleration (G = 1).

make(name) returns an AnalyticDisk with .sigma(x, y), .phi(x, y) and .accel(x, y) -> (gx, gy) on
NumPy arrays (broadcast), and .mass, .extent, .support_radius, .smooth, .description; names() lists
the names: maclaurin, maclaurin32, uniform, gaussian, exponential, kuzmin, clumps, paper-disk
(docs/analytic-disks.md gives their parameters).
"""
from ._diskgrav.disks import AnalyticDisk, make, names

__all__ = ["AnalyticDisk", "make", "names"]
