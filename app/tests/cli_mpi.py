#!/usr/bin/python3
"""`diskgrav potential` under mpirun equals the serial run: a Cartesian density whose rows do not divide
by the ranks, through both distributed transforms, and a cylindrical density with its harmonics over
the ranks; Phi, g and the sample-point values to 1e-12, written once with ranks = K in its provenance.
Bad input under mpirun: a negative density in the last row (read by the last rank only) and, beyond
3 ranks, a grid of 3 rows, each give exit code 2, one error line, and no output file.
Usage: cli_mpi.py DISKGRAV "MPIRUN -n K ..." """
import os
import subprocess
import sys
import tempfile

import h5py
import numpy as np

exe, launcher = sys.argv[1], sys.argv[2].split()
ranks = int(launcher[launcher.index("-n") + 1] if "-n" in launcher else launcher[launcher.index("-np") + 1])
tmp = tempfile.mkdtemp(prefix="diskgrav_mpi_")
rng = np.random.default_rng(6)
failed = 0


def check(ok, what):
    global failed
    failed += not ok
    print(f"{'ok  ' if ok else 'FAIL'} {what}")


def run(args, mpi):
    return subprocess.run((launcher if mpi else []) + [exe, "potential", "--planner", "estimate", "--threads", "1"] + args,
                          capture_output=True, text=True, timeout=60)


def write(path, sigma, **attrs):
    with h5py.File(path, "w") as f:
        f["sigma"] = sigma
        f.attrs.update(attrs)
    return path


cart = write(os.path.join(tmp, "cart.h5"), rng.random((23, 17)), grid="cartesian", x0=-0.5, y0=-0.3, hx=0.06, hy=0.04)
cyl_sigma = rng.random((14, 24))
cyl_sigma[:, 12:] = 0  # the multipole boundary wants an empty outer half
cyl = write(os.path.join(tmp, "cyl.h5"), cyl_sigma, grid="cylindrical", hr=0.1)
points = os.path.join(tmp, "points.h5")
with h5py.File(points, "w") as f:
    f["points"] = np.array([[0.0, 0.0], [0.1, 0.35], [-0.3, 0.2], [0.4, 0.5]])

cases = [("cartesian fftw-mpi", cart, ["--accel", "kernel", "--transform", "fftw-mpi"]),
         ("cartesian half", cart, ["--transform", "half"]),
         ("cartesian default", cart, []),
         ("cylindrical", cyl, ["--tol", "1e-11"])]
for name, inp, extra in cases:
    serial_args = [a for a in extra if a not in ("--transform", "fftw-mpi", "half")]
    ref, out = os.path.join(tmp, "ref.h5"), os.path.join(tmp, "out.h5")
    r0 = run(["--input", inp, "--output", ref, "--sample", points] + serial_args, mpi=False)
    r1 = run(["--input", inp, "--output", out, "--sample", points] + extra, mpi=True)
    if r0.returncode or r1.returncode:
        check(False, f"{name}: serial exit {r0.returncode}, mpirun exit {r1.returncode}: {r0.stderr} {r1.stderr}")
        continue
    with h5py.File(ref) as a, h5py.File(out) as b:
        for field in ["phi", "phi_at", "g_at"] + (["gx", "gy"] if "cart" in name else ["gr", "gphi"]):
            x, y = b[field][...], a[field][...]
            err = np.max(np.abs(x - y)) / np.max(np.abs(y))
            check(x.shape == y.shape and err <= 1e-12, f"{name}: {field} max relative difference {err:.1e} (bound 1e-12)")
        check(int(b.attrs["ranks"]) == ranks, f"{name}: provenance ranks = {b.attrs['ranks']}")
    os.remove(out)

bad_sigma = rng.random((23, 17))
bad_sigma[-1, -1] = -1.0
bad = write(os.path.join(tmp, "bad.h5"), bad_sigma, grid="cartesian", x0=0.0, y0=0.0, hx=0.1, hy=0.1)
expect = [("negative density in the last row", bad, "(j=22, i=16)")]
if ranks > 3:
    expect.append(("more ranks than rows", write(os.path.join(tmp, "thin.h5"), np.ones((3, 9)), grid="cartesian",
                                                 x0=0.0, y0=0.0, hx=0.1, hy=0.1), "more than the 3 rows"))
for name, inp, text in expect:
    out = os.path.join(tmp, "never.h5")
    r = run(["--input", inp, "--output", out, "--transform", "half"], mpi=True)
    lines = [l for l in r.stderr.splitlines() if l.startswith("diskgrav:")]
    check(r.returncode == 2 and len(lines) == 1 and text in lines[0] and not os.path.exists(out),
          f"{name}: exit {r.returncode}, error lines {lines}")
    check(not [p for p in os.listdir(tmp) if p.startswith(".never")], f"{name}: no temporary file left")
print(f"{failed} failed")
sys.exit(1 if failed else 0)
