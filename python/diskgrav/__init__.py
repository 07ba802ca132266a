"""diskgrav: self-gravity of thin gas disks on NumPy arrays (G = 1, docs/python.md).

The C++ solvers of the diskgrav suite, without files in between:

    potential(sigma, hx, hy=None, *, x0=0.0, y0=0.0, kernel="lattice", precision="double",
              threads=1, softening=None) -> Phi
        One call on a Cartesian density [ny][nx]; the same result as `diskgrav potential`.
    CartesianSolver(nx, ny, hx, hy, x0=0.0, y0=0.0, kernel="lattice", ...)
        The Cartesian convolution solver, planned once: .solve(sigma, out=None) -> Phi,
        .accelerations(out=None) -> (gx, gy), .deposit(x, y, m), .interpolate(x, y) -> (phi, gx, gy),
        .setup_seconds, .last_solve_seconds.
    CylindricalSolver(nr, nphi, hr, *, nz=None, zmax=None, method="direct", ...)
        The cylindrical (angular FFT + direct or SOR) solver on [nphi][nr] arrays, warm-started across
        solves, with the iterations and residual of the last solve.
    PolarSolver(nr, nphi, hr=None, *, spacing="uniform", r0=None, r1=None, kernel="cell", ...)
        The polar convolution solver (exact cell-integrated kernel, open boundary) on [nphi][nr]
        arrays, on the cylindrical solver's uniform cells or on a log-polar grid from r0 to r1.
    make_solver(kind, **options)
        The solver of a kind the library's factory names ("cartesian", "cylindrical", "polar"),
        built with that class's keyword options.
    disks.make(name)
        An analytic disk with exact .sigma(x, y), .phi(x, y), .accel(x, y) for accuracy checks.

Arrays: a C-contiguous float64 density is read in place; other dtypes and layouts are converted
once. Results are new float64 arrays, or written into out=. A wrong shape, a NaN, infinite or
negative density, or a bad option raises ValueError with the program's message; a solve that
cannot be trusted raises RuntimeError. The GIL is released while solvers plan and solve, so solvers
in different Python threads run in parallel (each with its own `threads`).

Grids: Cartesian cell (j, i) has its centre at (x0 + (i + 1/2) hx, y0 + (j + 1/2) hy); cylindrical
cell (k, i) at r = (i + 1/2) hr, phi = (k + 1/2) 2 pi / nphi (docs/file-formats.md "Array order"); a
polar solver's cell (k, i) at its .r[i], .angle[k] (docs/polar-solver.md "Grids").
"""
from . import disks
from ._diskgrav import CartesianSolver, CylindricalSolver, PolarSolver, make_solver, potential

__all__ = ["potential", "CartesianSolver", "CylindricalSolver", "PolarSolver", "make_solver", "disks"]
