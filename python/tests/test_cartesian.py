"""CartesianSolver and potential(): equality with a NumPy direct sum, the lattice kernel's order on an
analytic disk, equality with `diskgrav potential` on the same HDF5 file, and what a solve returns."""
import subprocess

import h5py
import numpy as np
import pytest

import diskgrav
from conftest import random_density

NX, NY, HX, HY, X0, Y0 = 13, 9, 0.3, 0.2, -1.7, -0.8


def direct_sum(sigma, hx, hy, kernel):
    """Phi_p = -sum_s sigma_s hx hy K(x_p - x_s) over every pair of cells (docs/method.md §2.2)."""
    ny, nx = sigma.shape
    i, j = np.meshgrid(np.arange(nx), np.arange(ny))
    dx = (i.ravel()[:, None] - i.ravel()[None, :]) * hx
    dy = (j.ravel()[:, None] - j.ravel()[None, :]) * hy
    k = kernel(np.hypot(dx, dy))
    return -(k @ (sigma.ravel() * hx * hy)).reshape(ny, nx)


def paper_kernel(r):
    """1/r with the paper's self term K(0) = 1 / (0.5 min(hx, hy))."""
    with np.errstate(divide="ignore"):
        k = 1.0 / r
    k[r == 0] = 1.0 / (0.5 * min(HX, HY))
    return k


@pytest.mark.parametrize("precision, tol", [("double", 1e-13), ("single", 2e-6)])
def test_paper_kernel_equals_direct_sum_on_a_non_square_grid(precision, tol):
    sigma = random_density(NY, NX)
    solver = diskgrav.CartesianSolver(NX, NY, HX, HY, X0, Y0, kernel="paper", precision=precision,
                                      planner="estimate")
    phi = solver.solve(sigma)
    ref = direct_sum(sigma, HX, HY, paper_kernel)
    assert phi.shape == (NY, NX) and phi.dtype == np.float64
    assert np.max(np.abs(phi - ref)) <= tol * np.max(np.abs(ref))


def test_softened_kernel_equals_direct_sum():
    eps = 0.15
    sigma = random_density(NY, NX, seed=3)
    phi = diskgrav.potential(sigma, HX, HY, kernel="softened", softening=eps, planner="estimate")
    ref = direct_sum(sigma, HX, HY, lambda r: 1.0 / np.sqrt(r * r + eps * eps))
    assert np.max(np.abs(phi - ref)) <= 1e-13 * np.max(np.abs(ref))


def lattice_error(disk, n):
    """Relative L2 error of the lattice kernel's Phi on an n x n grid over [-extent, extent]^2."""
    h = 2 * disk.extent / n
    c = -disk.extent + (np.arange(n) + 0.5) * h
    x, y = np.meshgrid(c, c)
    phi = diskgrav.potential(disk.sigma(x, y), h, x0=-disk.extent, y0=-disk.extent, planner="estimate")
    exact = disk.phi(x, y)
    return np.sqrt(np.sum((phi - exact) ** 2) / np.sum(exact ** 2))


def test_lattice_kernel_is_third_order_on_a_smooth_disk():
    # validation/tests/kernel_orders.tsv: lattice, gaussian, 64 -> 128, order >= 2.85 by the harness.
    disk = diskgrav.disks.make("gaussian")
    coarse, fine = lattice_error(disk, 64), lattice_error(disk, 128)
    order = np.log2(coarse / fine)
    assert fine < 2e-5
    assert order >= 2.7, f"observed order {order:.2f} (errors {coarse:.3e}, {fine:.3e})"


def write_density(path, sigma, **attrs):
    """A `diskgrav potential` input (docs/file-formats.md "Density input")."""
    with h5py.File(path, "w") as f:
        f["sigma"] = sigma
        for k, v in attrs.items():
            f.attrs[k] = v


def run_program(program, tmp_path, args):
    out = tmp_path / "out.h5"
    subprocess.run([program, "potential", "--input", str(tmp_path / "in.h5"), "--output", str(out),
                    "--threads", "1", "--planner", "estimate"] + args, check=True)
    with h5py.File(out, "r") as f:
        return {k: f[k][...] for k in f}


@pytest.mark.parametrize("kernel", ["lattice", "integrated"])
def test_potential_equals_the_program_on_the_same_file(program, tmp_path, kernel):
    sigma = random_density(40, 56, seed=11)
    write_density(tmp_path / "in.h5", sigma, grid="cartesian", x0=X0, y0=Y0, hx=HX, hy=HY)
    ref = run_program(program, tmp_path, ["--kernel", kernel])
    phi = diskgrav.potential(sigma, HX, HY, x0=X0, y0=Y0, kernel=kernel, planner="estimate")
    assert np.max(np.abs(phi - ref["phi"])) <= 1e-14 * np.max(np.abs(ref["phi"]))
    solver = diskgrav.CartesianSolver(56, 40, HX, HY, X0, Y0, kernel=kernel, planner="estimate")
    solver.solve(sigma)
    gx, gy = solver.accelerations()
    assert np.max(np.abs(gx - ref["gx"])) <= 1e-13 * np.max(np.abs(ref["gx"]))
    assert np.max(np.abs(gy - ref["gy"])) <= 1e-13 * np.max(np.abs(ref["gy"]))


def test_cylindrical_solver_equals_the_program_on_the_same_file(program, tmp_path):
    nr, nphi, hr = 24, 16, 0.1
    sigma = random_density(nphi, nr, seed=5)
    sigma[:, -3:] = 0  # the multipole boundary needs the outer rings empty
    write_density(tmp_path / "in.h5", sigma, grid="cylindrical", hr=hr)
    ref = run_program(program, tmp_path, ["--method", "direct"])
    solver = diskgrav.CylindricalSolver(nr, nphi, hr, planner="estimate")
    phi = solver.solve(sigma)
    gr, gphi = solver.accelerations()
    assert np.max(np.abs(phi - ref["phi"])) <= 1e-14 * np.max(np.abs(ref["phi"]))
    assert np.max(np.abs(gr - ref["gr"])) <= 1e-13 * np.max(np.abs(ref["gr"]))


def test_results_are_copies_or_written_into_out():
    sigma = random_density(NY, NX)
    solver = diskgrav.CartesianSolver(NX, NY, HX, HY, planner="estimate")
    first = solver.solve(sigma)
    kept = first.copy()
    solver.solve(2 * sigma)
    assert np.array_equal(first, kept)  # the second solve did not touch the first result
    out = np.empty((NY, NX))
    assert solver.solve(sigma, out=out) is out and np.array_equal(out, kept)
    g = (np.empty((NY, NX)), np.empty((NY, NX)))
    gx, gy = solver.accelerations(out=g)
    assert gx is g[0] and gy is g[1]
    assert solver.setup_seconds > 0 and solver.last_solve_seconds > 0


def test_float32_and_fortran_order_are_converted_to_the_same_result():
    sigma = random_density(NY, NX).astype(np.float32).astype(np.float64)
    solver = diskgrav.CartesianSolver(NX, NY, HX, HY, planner="estimate")
    ref = solver.solve(sigma)
    assert np.array_equal(solver.solve(sigma.astype(np.float32)), ref)
    assert np.array_equal(solver.solve(np.asfortranarray(sigma)), ref)
    assert np.array_equal(solver.solve(sigma.tolist()), ref)


def test_deposit_then_interpolate_at_cell_centres_gives_the_grid_values():
    solver = diskgrav.CartesianSolver(32, 24, 0.1, 0.1, -1.6, -1.2, planner="estimate")
    rng = np.random.default_rng(2)
    x, y = rng.uniform(-1.0, 1.0, 200), rng.uniform(-0.8, 0.8, 200)
    solver.deposit(x, y, np.full(200, 1e-3))
    assert solver.loaded_mass == pytest.approx(0.2, rel=1e-12)
    phi_grid = solver.solve(None)
    gx_grid, gy_grid = solver.accelerations()
    cx, cy = np.meshgrid(solver.x[1:-1], solver.y[1:-1])
    phi, gx, gy = solver.interpolate(cx.ravel(), cy.ravel())
    assert np.allclose(phi, phi_grid[1:-1, 1:-1].ravel(), rtol=1e-13, atol=0)
    assert np.allclose(gx, gx_grid[1:-1, 1:-1].ravel(), rtol=1e-12, atol=1e-14)
    assert np.allclose(gy, gy_grid[1:-1, 1:-1].ravel(), rtol=1e-12, atol=1e-14)


def test_the_module_documents_every_public_name():
    for obj in (diskgrav, diskgrav.potential, diskgrav.CartesianSolver, diskgrav.CylindricalSolver,
                diskgrav.CartesianSolver.solve, diskgrav.CartesianSolver.accelerations,
                diskgrav.CartesianSolver.deposit, diskgrav.CartesianSolver.interpolate,
                diskgrav.CylindricalSolver.harmonics, diskgrav.disks, diskgrav.disks.make,
                diskgrav.disks.AnalyticDisk.phi):
        assert obj.__doc__ and len(obj.__doc__.strip()) > 20, obj
