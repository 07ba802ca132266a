"""diskgrav.make_solver: every kind the library's factory builds, by the program's --solver names."""
import numpy as np
import pytest

import diskgrav
from conftest import random_density


def test_make_solver_builds_each_kind_as_its_class():
    sigma = random_density(16, 16)
    cart = diskgrav.make_solver("cartesian", nx=16, ny=16, hx=0.125, hy=0.125, x0=-1.0, y0=-1.0,
                                planner="estimate")
    direct = diskgrav.CartesianSolver(16, 16, 0.125, 0.125, -1.0, -1.0, planner="estimate")
    assert type(cart) is diskgrav.CartesianSolver
    assert np.array_equal(cart.solve(sigma), direct.solve(sigma))  # the same solver, bit for bit

    cyl = diskgrav.make_solver("cylindrical", nr=16, nphi=8, hr=1 / 16, method="sor", tol=1e-10,
                               planner="estimate")
    same = diskgrav.CylindricalSolver(16, 8, 1 / 16, method="sor", tol=1e-10, planner="estimate")
    assert type(cyl) is diskgrav.CylindricalSolver
    ring = random_density(8, 16)
    ring[:, -4:] = 0  # the multipole boundary needs the outer rings empty
    assert np.array_equal(cyl.solve(ring), same.solve(ring))
    assert cyl.last_iterations == same.last_iterations > 0


def test_make_solver_refuses_unknown_kinds_and_options():
    with pytest.raises(ValueError, match=r"unknown solver 'spectral' \(known: cartesian, cylindrical, polar\)"):
        diskgrav.make_solver("spectral", nx=8)
    with pytest.raises(ValueError, match="unknown kernel 'gaussian'"):
        diskgrav.make_solver("cartesian", nx=8, ny=8, hx=1.0, hy=1.0, kernel="gaussian")
    with pytest.raises(TypeError):
        diskgrav.make_solver("cylindrical", nr=8, nphi=8, hr=1.0, kernel="lattice")  # not a cylinder's option
