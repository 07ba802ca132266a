#!/usr/bin/python3
"""Every bad input to `diskgrav potential` gets a one-line error, a non-zero exit, and no output file
(neither under the final name nor as a leftover temporary); a good input writes the documented layout."""
import os
import subprocess
import sys
import tempfile

import h5py
import numpy as np

exe = sys.argv[1]
tmp = tempfile.mkdtemp(prefix="diskgrav_cli_")
failures = []


def density(path, sigma=None, drop=None, **override):
    attrs = {"grid": "cartesian", "x0": -1.0, "y0": -0.5, "hx": 0.1, "hy": 0.05}
    attrs.update(override)
    with h5py.File(path, "w") as f:
        f["sigma"] = np.ones((20, 16)) if sigma is None else sigma
        for k, v in attrs.items():
            if k != drop:
                f.attrs[k] = v
    return path


def run(*args):
    return subprocess.run([exe, *args], capture_output=True, text=True, timeout=60)


def expect_refused(name, args, fragment, out=None):
    out = out or os.path.join(tmp, name + ".out.h5")
    r = run("potential", *args, "--output", out, "--planner", "estimate")
    lines = r.stderr.strip().splitlines()
    left = [f for f in os.listdir(tmp) if f.startswith("." + name + ".out.h5") or f == name + ".out.h5"]
    if r.returncode == 0 or len(lines) != 1 or fragment not in r.stderr or left:
        failures.append(f"{name}: rc={r.returncode} stderr={r.stderr!r} left={left}")


good = density(os.path.join(tmp, "good.h5"))
expect_refused("missing_file", ["--input", os.path.join(tmp, "nope.h5")], "nope.h5")
with h5py.File(os.path.join(tmp, "nodata.h5"), "w") as f:
    f.attrs["grid"] = "cartesian"
expect_refused("missing_dataset", ["--input", os.path.join(tmp, "nodata.h5")], "sigma")
expect_refused("missing_attribute", ["--input", density(os.path.join(tmp, "nohx.h5"), drop="hx")], "hx")
expect_refused("wrong_rank", ["--input", density(os.path.join(tmp, "rank1.h5"), sigma=np.ones(30))], "rank")
neg = np.ones((20, 16)); neg[3, 4] = -1.0
expect_refused("negative_sigma", ["--input", density(os.path.join(tmp, "neg.h5"), sigma=neg)], "non-negative")
nan = np.ones((20, 16)); nan[5, 2] = np.nan
expect_refused("nan_sigma", ["--input", density(os.path.join(tmp, "nan.h5"), sigma=nan)], "finite")
expect_refused("zero_spacing", ["--input", density(os.path.join(tmp, "h0.h5"), hx=0.0)], "hx")
expect_refused("negative_spacing", ["--input", density(os.path.join(tmp, "hneg.h5"), hy=-0.1)], "hy")
expect_refused("unknown_grid", ["--input", density(os.path.join(tmp, "polar.h5"), grid="polar")], "grid")
expect_refused("unknown_kernel", ["--input", good, "--kernel", "gaussian"], "kernel")
expect_refused("unknown_accel", ["--input", good, "--accel", "spectral"], "acceleration")
expect_refused("softened_without_length", ["--input", good, "--kernel", "softened"], "softening")
expect_refused("missing_folder", ["--input", good], "does not exist", out=os.path.join(tmp, "no", "dir", "x.h5"))
# A grid too large for this machine's memory: a chunked dataset that is never written stays tiny on
# disk; the program must refuse it from its shape, before reading or allocating.
with h5py.File(os.path.join(tmp, "huge.h5"), "w") as f:
    f.create_dataset("sigma", shape=(300000, 300000), dtype="f8", chunks=(64, 64))
    for k, v in {"grid": "cartesian", "x0": 0.0, "y0": 0.0, "hx": 1.0, "hy": 1.0}.items():
        f.attrs[k] = v
expect_refused("too_large", ["--input", os.path.join(tmp, "huge.h5")], "needs")
pts = os.path.join(tmp, "pts.h5")
with h5py.File(pts, "w") as f:
    f["points"] = np.array([[0.0, 0.0], [5.0, 0.0]])
expect_refused("sample_outside", ["--input", good, "--sample", pts], "outside")

# Cylindrical inputs: /sigma [nphi][nr] with grid = "cylindrical", hr.
def cylinder(path, edge=False):
    nr, nphi, hr = 24, 32, 0.05
    r = (np.arange(nr) + 0.5) * hr
    s = np.tile(np.where(r < 0.8, np.sqrt(np.clip(1 - (r / 0.8) ** 2, 0, None)), 0.0), (nphi, 1))
    if edge:
        s[:, -1] = 0.1  # mass in the outermost ring: the multipole boundary is invalid
    with h5py.File(path, "w") as f:
        f["sigma"] = s
        f.attrs["grid"] = "cylindrical"
        f.attrs["hr"] = hr
    return path


cyl = cylinder(os.path.join(tmp, "cyl.h5"))
expect_refused("omega_above_two", ["--input", cyl, "--omega", "2.0"], "omega")
expect_refused("omega_negative", ["--input", cyl, "--omega", "-0.5"], "omega")
expect_refused("tolerance_zero", ["--input", cyl, "--tol", "0"], "tolerance")
expect_refused("sor_not_converging", ["--input", cyl, "--max-iter", "2"], "did not converge")
expect_refused("mass_on_outer_ring", ["--input", cylinder(os.path.join(tmp, "edge.h5"), edge=True)], "outermost ring")
expect_refused("cylinder_without_hr", ["--input", density(os.path.join(tmp, "nohr.h5"), grid="cylindrical")], "hr")
out = os.path.join(tmp, "cyl.out.h5")
r = run("potential", "--input", cyl, "--output", out, "--planner", "estimate", "--budget", "3")
if r.returncode != 0:
    failures.append(f"cylindrical budget run failed: {r.stderr}")
else:
    with h5py.File(out) as f:
        for d in ["phi", "gr", "gphi", "r", "phi_angle"]:
            if d not in f:
                failures.append(f"cylindrical output lacks /{d}")
        for a in ["iterations", "residual", "converged", "sor_omega", "hr", "nz", "method", "multipole_order"]:
            if a not in f.attrs:
                failures.append(f"cylindrical output lacks attribute {a}")
        if f.attrs["iterations"] != 3 * 17:  # exactly the budget for each of the nphi/2 + 1 harmonics
            failures.append(f"budget mode ran {f.attrs['iterations']} sweeps, expected {3 * 17}")

# The good input: exit 0 and the documented layout.
out = os.path.join(tmp, "good.out.h5")
with h5py.File(pts, "w") as f:
    f["points"] = np.array([[0.0, 0.0], [-0.5, 0.2]])
r = run("potential", "--input", good, "--output", out, "--planner", "estimate", "--sample", pts)
if r.returncode != 0:
    failures.append(f"good input failed: {r.stderr}")
else:
    with h5py.File(out) as f:
        for d in ["phi", "gx", "gy", "x", "y", "phi_at", "g_at"]:
            if d not in f:
                failures.append(f"output lacks /{d}")
        for a in ["grid", "x0", "y0", "hx", "hy", "solver", "kernel", "iterations", "seconds", "setup_seconds",
                  "git_commit", "fftw_version", "cpu_model", "threads", "ranks", "build_type"]:
            if a not in f.attrs:
                failures.append(f"output lacks attribute {a}")
        if f["phi"].shape != (20, 16) or not np.all(np.isfinite(f["phi"][...])) or not np.all(f["phi"][...] < 0):
            failures.append("phi has the wrong shape, a non-finite or a non-negative value")

for f in failures:
    print("FAIL", f)
checks = 24
print(f"{checks - min(len(failures), checks)} passed, {len(failures)} failed")
sys.exit(1 if failures else 0)
