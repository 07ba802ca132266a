#!/usr/bin/python3
"""`diskgrav potential --method polar` on a cylindrical density: the polar convolution solver's kernel is
exact for piecewise-constant sigma, so on a uniform disk (sigma = 1 on every cell of radius R = nr hr)
its Phi equals the exact Phi(r) = -4 sigma R E((r/R)^2) (complete elliptic integral of the second
kind) at every cell centre, to 1e-10; the output names solver "polar" and method "polar"; --softening
and an odd nphi are refused with exit 2 and no file."""
import os
import subprocess
import sys
import tempfile

import h5py
import numpy as np
from scipy.special import ellipe

exe = sys.argv[1]
tmp = tempfile.mkdtemp(prefix="diskgrav_polar_")
failures = []


def density(path, nphi, nr, hr):
    with h5py.File(path, "w") as f:
        f["sigma"] = np.ones((nphi, nr))
        f.attrs.update({"grid": "cylindrical", "hr": hr})
    return path


def run(args):
    return subprocess.run([exe, "potential", "--planner", "estimate", "--method", "polar"] + args,
                          capture_output=True, text=True, timeout=60)


nr, nphi, hr = 16, 12, 1.0 / 16
inp, out = density(os.path.join(tmp, "in.h5"), nphi, nr, hr), os.path.join(tmp, "out.h5")
r = run(["--input", inp, "--output", out])
if r.returncode != 0:
    failures.append(f"polar run failed: {r.stderr}")
else:
    with h5py.File(out) as f:
        phi = f["phi"][...]
        radius = f["r"][...]
        solver, method = f.attrs["solver"], f.attrs["method"]
    exact = -4 * (nr * hr) * ellipe((radius / (nr * hr)) ** 2)
    err = np.max(np.abs(phi - exact[None, :])) / np.max(np.abs(exact))
    print(f"uniform disk: max relative difference {err:.2e} (bound 1e-10)")
    if not err <= 1e-10:
        failures.append(f"Phi differs from the exact uniform disk by {err:.2e}")
    if solver != "polar" or method != "polar":
        failures.append(f"output names solver '{solver}', method '{method}'")

for name, args, word in [("softening", ["--softening", "0.1"], "softening"),
                         ("odd nphi", [], "nphi")]:
    bad_in = inp if name != "odd nphi" else density(os.path.join(tmp, "odd.h5"), 7, nr, hr)
    bad_out = os.path.join(tmp, f"bad_{len(failures)}_{word}.h5")
    r = run(["--input", bad_in, "--output", bad_out] + args)
    lines = r.stderr.strip().splitlines()
    if r.returncode != 2 or os.path.exists(bad_out) or len(lines) != 1 or word not in r.stderr:
        failures.append(f"{name}: exit {r.returncode}, stderr {r.stderr!r}, file {os.path.exists(bad_out)}")
    else:
        print(f"ok   {name} refused: {lines[0]}")

for f in failures:
    print("FAIL", f)
sys.exit(1 if failures else 0)
