"""CylindricalSolver's warm starts and iteration counts, and the analytic disks on NumPy arrays."""
import numpy as np
import pytest

import diskgrav


def ring_density(nr, nphi):
    r = (np.arange(nr) + 0.5) / nr
    phi = (np.arange(nphi) + 0.5) * 2 * np.pi / nphi
    return np.outer(1 + 0.3 * np.cos(2 * phi), np.clip(0.8 - r, 0, None))


def test_sor_agrees_with_direct_and_warm_starts():
    nr, nphi = 32, 16
    sigma = ring_density(nr, nphi)
    direct = diskgrav.CylindricalSolver(nr, nphi, 1 / nr, planner="estimate").solve(sigma)
    sor = diskgrav.CylindricalSolver(nr, nphi, 1 / nr, method="sor", tol=1e-10, planner="estimate")
    phi = sor.solve(sigma)
    cold = sor.last_iterations
    iterations, residuals = sor.harmonics()
    assert cold > 0 and iterations.shape == (nphi // 2 + 1,) and iterations.sum() == cold
    assert sor.last_residual <= 1e-10 and np.all(residuals >= 0)
    assert np.max(np.abs(phi - direct)) <= 1e-7 * np.max(np.abs(direct))
    sor.solve(sigma)
    assert sor.last_iterations < cold / 4  # warm start from the last solution
    sor.reset()
    sor.solve(sigma)
    assert sor.last_iterations == cold
    budget = diskgrav.CylindricalSolver(nr, nphi, 1 / nr, method="sor", budget=5, planner="estimate")
    budget.solve(sigma)
    assert np.all(budget.harmonics()[0] == 5) and budget.last_iterations == 5 * (nphi // 2 + 1)


def test_disks_evaluate_on_broadcast_arrays():
    disk = diskgrav.disks.make("gaussian")
    assert "gaussian" in diskgrav.disks.names() and disk.name == "gaussian" and disk.smooth
    x = np.linspace(-1, 1, 7)[None, :]
    y = np.linspace(-0.5, 0.5, 5)[:, None]
    assert disk.sigma(x, y).shape == (5, 7) and disk.phi(x, y).shape == (5, 7)
    gx, gy = disk.accel(x, y)
    assert gx.shape == (5, 7)
    # g = -grad Phi by central differences
    d = 1e-5
    assert np.allclose(gx, -(disk.phi(x + d, y) - disk.phi(x - d, y)) / (2 * d), rtol=1e-6, atol=1e-9)
    assert np.allclose(gy, -(disk.phi(x, y + d) - disk.phi(x, y - d)) / (2 * d), rtol=1e-6, atol=1e-9)


def test_density_only_disk_has_no_potential():
    disk = diskgrav.disks.make("paper-disk")
    assert not disk.has_potential
    with pytest.raises(RuntimeError):
        disk.phi(0.5, 0.5)
