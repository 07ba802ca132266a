#!/usr/bin/python3
"""`diskgrav potential --kernel paper` on a random density on a non-square grid with hx != hy equals an
independent NumPy direct sum Phi_p = -sum_s sigma_s hx hy K(x_p - x_s), K = 1/r, K(0) = 2/min(hx, hy),
to 1e-10 relative; likewise its kernel accelerations g_p = -sum_s q_s d/|d|^3."""
import os
import subprocess
import sys
import tempfile

import h5py
import numpy as np

exe = sys.argv[1]
tmp = tempfile.mkdtemp(prefix="diskgrav_direct_")
rng = np.random.default_rng(20261213)
ny, nx, hx, hy, x0, y0 = 19, 29, 0.031, 0.047, -0.4, 0.25
sigma = rng.random((ny, nx)) ** 3
inp, out = os.path.join(tmp, "in.h5"), os.path.join(tmp, "out.h5")
with h5py.File(inp, "w") as f:
    f["sigma"] = sigma
    f.attrs.update({"grid": "cartesian", "x0": x0, "y0": y0, "hx": hx, "hy": hy})
r = subprocess.run([exe, "potential", "--input", inp, "--output", out, "--kernel", "paper", "--accel", "kernel",
                    "--planner", "estimate"], capture_output=True, text=True, timeout=60)
if r.returncode != 0:
    print("FAIL diskgrav:", r.stderr)
    sys.exit(1)

x = x0 + (np.arange(nx) + 0.5) * hx
y = y0 + (np.arange(ny) + 0.5) * hy
X, Y = np.meshgrid(x, y)
px, py, q = X.ravel(), Y.ravel(), (sigma * hx * hy).ravel()
dx = px[:, None] - px[None, :]
dy = py[:, None] - py[None, :]
r2 = dx * dx + dy * dy
np.fill_diagonal(r2, 1.0)
K = 1 / np.sqrt(r2)
np.fill_diagonal(K, 1 / (0.5 * min(hx, hy)))
D = 1 / (r2 * np.sqrt(r2))
np.fill_diagonal(D, 0.0)
phi = -(K @ q)
gx = -((dx * D) @ q)
gy = -((dy * D) @ q)
with h5py.File(out) as f:
    got = {"phi": f["phi"][...].ravel(), "gx": f["gx"][...].ravel(), "gy": f["gy"][...].ravel()}
failed = 0
for name, ref in [("phi", phi), ("gx", gx), ("gy", gy)]:
    err = np.max(np.abs(got[name] - ref)) / np.max(np.abs(ref))
    ok = err <= 1e-10
    failed += not ok
    print(f"{'ok  ' if ok else 'FAIL'} {name}: max relative difference {err:.2e} (bound 1e-10)")
print(f"{3 - failed} passed, {failed} failed")
sys.exit(1 if failed else 0)
