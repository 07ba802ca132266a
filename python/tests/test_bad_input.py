"""Every bad array and option: ValueError with the library's message; an untrusted solve: RuntimeError."""
import numpy as np
import pytest

import diskgrav

NX, NY = 12, 8


@pytest.fixture(scope="module")
def solver():
    return diskgrav.CartesianSolver(NX, NY, 0.1, 0.1, planner="estimate")


def good():
    return np.ones((NY, NX))


@pytest.mark.parametrize("sigma, message", [
    (np.ones((NX, NY)), r"sigma has shape \[12\]\[8\], the grid needs \[ny\]\[nx\] = \[8\]\[12\]"),
    (np.ones(NX * NY), r"sigma has shape \[96\]"),
    (np.ones((1, NY, NX)), r"sigma has shape \[1\]\[8\]\[12\]"),
    (np.float64(1.0), r"sigma has a scalar"),
    (np.array([["a"] * NX] * NY), r"cannot be read as a float64 array"),
])
def test_wrong_shape_or_type(solver, sigma, message):
    with pytest.raises(ValueError, match=message):
        solver.solve(sigma)


@pytest.mark.parametrize("value, shown", [(np.nan, "nan"), (np.inf, "inf"), (-np.inf, "-inf"), (-1e-3, "-0.001")])
def test_non_finite_or_negative_density(solver, value, shown):
    sigma = good()
    sigma[5, 7] = value
    with pytest.raises(ValueError, match=rf"density at cell \(j=5, i=7\) is {shown}.*must be finite and non-negative"):
        solver.solve(sigma)


@pytest.mark.parametrize("out, message", [
    (np.empty((NY, NX), dtype=np.float32), "dtype float32, expected float64"),
    (np.empty((NX, NY)), r"out has shape \[12\]\[8\]"),
    (np.empty((NY, 2 * NX))[:, ::2], "not C-contiguous"),
    ([[0.0] * NX] * NY, "must be a NumPy array"),
])
def test_unusable_out(solver, out, message):
    with pytest.raises(ValueError, match=message):
        solver.solve(good(), out=out)


def test_read_only_out(solver):
    out = np.empty((NY, NX))
    out.flags.writeable = False
    with pytest.raises(ValueError, match="read-only"):
        solver.solve(good(), out=out)


def test_bad_accelerations_out_and_particles(solver):
    solver.solve(good())
    with pytest.raises(ValueError, match="pair of arrays"):
        solver.accelerations(out=np.empty((NY, NX)))
    with pytest.raises(ValueError, match="y has 2 values, expected 3"):
        solver.interpolate(np.zeros(3), np.zeros(2))
    with pytest.raises(ValueError, match="outside the interpolation region"):
        solver.interpolate(np.array([5.0]), np.array([0.0]))
    with pytest.raises(ValueError, match="m has 1 values, expected 2"):
        solver.deposit(np.zeros(2), np.zeros(2), np.ones(1))


def test_solve_none_without_a_deposit():
    s = diskgrav.CartesianSolver(NX, NY, 0.1, 0.1, planner="estimate")
    with pytest.raises(ValueError, match="deposit"):
        s.solve(None)
    with pytest.raises(RuntimeError, match="needs a solve"):
        s.accelerations()


@pytest.mark.parametrize("kwargs, message", [
    (dict(kernel="foo"), "unknown kernel 'foo'"),
    (dict(kernel="softened"), "needs a positive --softening length"),
    (dict(precision="half"), "unknown precision 'half'"),
    (dict(threads=-1), "threads must be 0"),
    (dict(planner="quick"), "planner"),
    (dict(hx=0.0), "spacing"),
])
def test_bad_cartesian_options(kwargs, message):
    args = dict(nx=NX, ny=NY, hx=0.1, hy=0.1, planner="estimate") | kwargs
    with pytest.raises(ValueError, match=message):
        diskgrav.CartesianSolver(**args)


@pytest.mark.parametrize("kwargs, message", [
    (dict(method="jacobi"), "unknown method 'jacobi'"),
    (dict(tol=-1.0), "tolerance"),
    (dict(budget=-2), "budget -2 must not be negative"),
    (dict(omega=2.5), "outside \\(0, 2\\)"),
    (dict(nphi=15), "must be even"),
])
def test_bad_cylindrical_options(kwargs, message):
    args = dict(nr=16, nphi=16, hr=0.1, planner="estimate") | kwargs
    nr, nphi, hr = args.pop("nr"), args.pop("nphi"), args.pop("hr")
    with pytest.raises(ValueError, match=message):
        diskgrav.CylindricalSolver(nr, nphi, hr, **args)


def test_an_untrusted_solve_raises_runtime_error():
    s = diskgrav.CylindricalSolver(24, 16, 0.1, method="sor", tol=1e-14, max_iter=3, planner="estimate")
    sigma = np.ones((16, 24))
    sigma[:, -3:] = 0
    with pytest.raises(RuntimeError, match="did not converge"):
        s.solve(sigma)
    assert not s.last_converged and s.last_residual > 1e-14


def test_unknown_disk():
    with pytest.raises(ValueError, match="unknown disk 'foo' \\(known: maclaurin"):
        diskgrav.disks.make("foo")
