"""PolarSolver: its cell-integrated kernel is exact for piecewise-constant sigma, so on a uniform disk or
annulus Phi equals the closed form at every target point; on the cylindrical cells it is the program's
`diskgrav potential --method polar`; make_solver("polar") builds it; bad options raise ValueError."""
import os
import subprocess
import tempfile

import h5py
import numpy as np
import pytest
from scipy.special import ellipe, ellipk

import diskgrav
from conftest import random_density


def uniform_disk_phi(r, a):
    """Phi of the disk sigma = 1, radius a, in its plane: -4 a E((r/a)^2) inside, outside
    -4 r [E((a/r)^2) - (1 - (a/r)^2) K((a/r)^2)] (parameter m = k^2, as scipy)."""
    r = np.asarray(r, dtype=float)
    inside = -4 * a * ellipe(np.minimum(r / a, 1) ** 2)
    m = np.where(r > a, (a / np.maximum(r, a)) ** 2, 0.0)  # 0 where the inside branch is taken: no K(1) = inf
    outside = -4 * r * (ellipe(m) - (1 - m) * ellipk(m))
    return np.where(r <= a, inside, outside)


def test_uniform_grid_equals_the_exact_uniform_disk():
    nr, nphi, hr = 16, 12, 1 / 16
    solver = diskgrav.PolarSolver(nr, nphi, hr, planner="estimate")
    assert solver.shape == (nphi, nr) and solver.spacing == "uniform" and solver.hr == hr and solver.q is None
    assert np.allclose(solver.r, (np.arange(nr) + 0.5) * hr, rtol=0, atol=1e-15)
    assert np.allclose(solver.angle, (np.arange(nphi) + 0.5) * 2 * np.pi / nphi, rtol=0, atol=1e-15)
    phi = solver.solve(np.ones((nphi, nr)))
    exact = uniform_disk_phi(solver.r, nr * hr)
    err = np.max(np.abs(phi - exact[None, :])) / np.max(np.abs(exact))
    assert err <= 1e-12, f"max relative difference {err:.2e} from -4 R E((r/R)^2)"
    assert solver.setup_seconds > 0 and solver.last_solve_seconds > 0
    assert solver.loaded_mass == pytest.approx(np.pi * (nr * hr) ** 2, rel=1e-14)


def test_log_grid_equals_the_exact_uniform_annulus():
    nr, nphi, r0, r1 = 24, 16, 0.05, 1.0
    solver = diskgrav.PolarSolver(nr, nphi, spacing="log", r0=r0, r1=r1, planner="estimate")
    assert solver.hr is None and solver.q == pytest.approx((r1 / r0) ** (1 / nr), rel=1e-15)
    assert solver.r0 == r0 and solver.r1 == pytest.approx(r1, rel=1e-14)
    assert np.allclose(solver.r, r0 * solver.q ** (np.arange(nr) + 0.5), rtol=1e-14, atol=0)
    phi = solver.solve(np.ones((nphi, nr)))
    exact = uniform_disk_phi(solver.r, solver.r1) - uniform_disk_phi(solver.r, r0)  # the hole r < r0 empty
    err = np.max(np.abs(phi - exact[None, :])) / np.max(np.abs(exact))
    assert err <= 1e-12, f"max relative difference {err:.2e} from the exact annulus"


def test_log_grid_keeps_mass_inside_r0_as_a_point_mass():
    solver = diskgrav.PolarSolver(12, 8, spacing="log", r0=0.1, r1=1.0, inner="point-mass", planner="estimate")
    solver.deposit(np.array([0.02]), np.array([-0.03]), np.array([0.5]))
    phi = solver.solve(None)
    assert solver.central_mass == 0.5
    assert np.allclose(phi, -0.5 / solver.r[None, :], rtol=1e-14, atol=0)
    excluded = diskgrav.PolarSolver(12, 8, spacing="log", r0=0.1, r1=1.0, planner="estimate")
    excluded.deposit(np.array([0.02]), np.array([-0.03]), np.array([0.5]))
    assert np.all(excluded.solve(None) == 0) and excluded.central_mass == 0


def test_equals_the_program_on_the_same_cylindrical_file(program):
    nr, nphi, hr = 20, 16, 0.05
    sigma = random_density(nphi, nr)
    tmp = tempfile.mkdtemp(prefix="diskgrav_pypolar_")
    inp, out = os.path.join(tmp, "in.h5"), os.path.join(tmp, "out.h5")
    with h5py.File(inp, "w") as f:
        f["sigma"] = sigma
        f.attrs.update({"grid": "cylindrical", "hr": hr})
    run = subprocess.run([program, "potential", "--planner", "estimate", "--method", "polar", "--input", inp,
                          "--output", out], capture_output=True, text=True, timeout=60)
    assert run.returncode == 0, run.stderr
    with h5py.File(out) as f:
        expected = f["phi"][...]
        assert f.attrs["solver"] == "polar"
    phi = diskgrav.PolarSolver(nr, nphi, hr, planner="estimate").solve(sigma)
    err = np.max(np.abs(phi - expected)) / np.max(np.abs(expected))
    assert err <= 1e-12, f"max relative difference {err:.2e} from the program"


def test_accelerations_interpolate_and_make_solver():
    nr, nphi, hr = 16, 8, 1 / 16
    sigma = random_density(nphi, nr)
    solver = diskgrav.make_solver("polar", nr=nr, nphi=nphi, hr=hr, planner="estimate")
    assert type(solver) is diskgrav.PolarSolver
    same = diskgrav.PolarSolver(nr, nphi, hr, planner="estimate")
    phi = solver.solve(sigma)
    assert np.array_equal(phi, same.solve(sigma))  # the same solver, bit for bit
    out = (np.empty((nphi, nr)), np.empty((nphi, nr)))
    gr, gphi = solver.accelerations(out=out)
    assert gr is out[0] and gphi is out[1]
    assert np.mean(gr[:, 2:-2]) < 0  # pulled inwards
    x = solver.r[[3, 8]] * np.cos(solver.angle[[1, 5]])
    y = solver.r[[3, 8]] * np.sin(solver.angle[[1, 5]])
    p, gx, gy = solver.interpolate(x, y)
    assert p.shape == (2,) and np.allclose(p, [phi[1, 3], phi[5, 8]], rtol=1e-12)
    assert "grid=uniform" in solver.options and "kernel=cell" in solver.options


@pytest.mark.parametrize("args, options, message", [
    ((16, 7, 0.1), {}, "nphi = 7 must be even"),
    ((2, 8, 0.1), {}, "nr = 2 is below the minimum 3"),
    ((16, 8, -0.1), {}, "hr = -0.1.* is not positive"),
    ((16, 8), {}, "the uniform polar grid needs hr"),
    ((16, 8, 0.1), {"r0": 0.1}, "r0 is not an option of the uniform polar grid"),
    ((16, 8), {"spacing": "log", "r0": 0.1}, "the log polar grid needs r1"),
    ((16, 8, 0.1), {"spacing": "log", "r0": 0.1, "r1": 1.0}, "hr is not an option of the log polar grid"),
    ((16, 8), {"spacing": "log", "r0": 1.0, "r1": 0.5}, "q = .* must exceed 1"),
    ((16, 8), {"spacing": "log", "r0": 0.0, "r1": 1.0}, "r0 = 0.* is not positive"),
    ((16, 8), {"spacing": "cosh", "hr": 0.1}, "unknown radial spacing 'cosh'"),
    ((16, 8, 0.1), {"kernel": "gaussian"}, "gaussian"),
    ((16, 8, 0.1), {"softening": 0.1}, "softening is not used by the cell kernel"),
    ((16, 8, 0.1), {"kernel": "plummer"}, "softening"),
    ((16, 8), {"spacing": "log", "r0": 0.1, "r1": 1.0, "kernel": "plummer", "softening": 0.1},
     "breaks the log grid's self-similarity"),
    ((16, 8, 0.1), {"inner": "point-mass"}, "needs a log-polar grid"),
    ((16, 8, 0.1), {"inner": "keep"}, "keep"),
    ((16, 8, 0.1), {"threads": -1}, "threads"),
    ((16, 8, 0.1), {"planner": "slow"}, "slow"),
])
def test_bad_options_raise_value_error(args, options, message):
    with pytest.raises(ValueError, match=message):
        diskgrav.PolarSolver(*args, **options)


def test_bad_density_and_points_raise_value_error():
    solver = diskgrav.PolarSolver(16, 8, 1 / 16, planner="estimate")
    with pytest.raises(ValueError, match=r"sigma has shape \[16\]\[8\], the grid needs \[nphi\]\[nr\] = \[8\]\[16\]"):
        solver.solve(np.ones((16, 8)))
    sigma = np.ones((8, 16))
    sigma[2, 3] = np.nan
    with pytest.raises(ValueError, match="nan"):
        solver.solve(sigma)
    solver.solve(np.ones((8, 16)))
    with pytest.raises(ValueError):
        solver.interpolate(np.array([2.0]), np.array([0.0]))  # beyond the outermost target point
