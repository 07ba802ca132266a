#!/usr/bin/python3
"""The polar solver against the cylindrical direct method on the same cells (docs/polar-solver.md
"Measured"): the Maclaurin (1 - R^2)^(3/2) disk (radius 1) as exact cell averages on the paper's grid
(nr = 200, nphi = 256, radius 2, hr = 0.01), solved by `diskgrav potential --method polar` and
`--method direct --multipole-order 8`, and by the polar solver on the grid that covers only the mass
(nr = 100, radius 1); prints each one's max error of Phi and of g_r relative to the exact maxima and
its solve seconds. Usage: scripts/polar_accuracy.py BUILD/app/diskgrav [--threads N]"""
import os
import subprocess
import sys
import tempfile

import h5py
import numpy as np

exe = sys.argv[1]
extra = sys.argv[2:]
tmp = tempfile.mkdtemp(prefix="diskgrav_polar_acc_")


def exact(r):
    """Phi and dPhi/dR of sigma = (1 - R^2)^(3/2) (docs/analytic-disks.md, maclaurin32, a = sigma0 = 1)."""
    r = np.asarray(r, dtype=float)
    phi, dphi = np.empty_like(r), np.empty_like(r)
    i = r <= 1
    x = r[i] ** 2
    phi[i] = -(3 * np.pi**2 / 8) * (1 - x + 3 * x**2 / 8)
    dphi[i] = -(3 * np.pi**2 / 8) * (-2 * r[i] + 1.5 * r[i] ** 3)
    t = 1 / r[~i]
    F = np.arcsin(t) * (t**4 / 2 - t**2 / 2 + 3 / 16) + t * np.sqrt(1 - t**2) * (3 * t**2 / 8 - 3 / 16)
    G = np.arcsin(t) * (t**2 - 0.75) + t * np.sqrt(1 - t**2) * (0.75 - t**2 / 2)
    phi[~i] = -(3 * np.pi / 2) * F / t**4
    dphi[~i] = (3 * np.pi / 2) * G / t**3
    return phi, dphi


def density(nr, nphi, hr):
    """Exact ring averages: int r (1 - r^2)^(3/2) dr = -(1 - r^2)^(5/2) / 5."""
    a, b = np.arange(nr) * hr, np.arange(1, nr + 1) * hr
    prim = lambda r: -np.clip(1 - r**2, 0, None) ** 2.5 / 5
    avg = (prim(b) - prim(a)) / (0.5 * (b**2 - a**2))
    path = os.path.join(tmp, f"sigma_{nr}.h5")
    with h5py.File(path, "w") as f:
        f["sigma"] = np.tile(avg, (nphi, 1))
        f.attrs.update({"grid": "cylindrical", "hr": hr})
    return path


def run(label, inp, args):
    out = os.path.join(tmp, label.replace(" ", "_") + ".h5")
    r = subprocess.run([exe, "potential", "--input", inp, "--output", out] + args + extra,
                       capture_output=True, text=True, timeout=600)
    if r.returncode != 0:
        sys.exit(f"{label}: {r.stderr}")
    with h5py.File(out) as f:
        rr, phi, gr = f["r"][...], f["phi"][...], f["gr"][...]
        seconds, setup = f.attrs["seconds"], f.attrs["setup_seconds"]
    ephi, edphi = exact(rr)
    e_phi = np.max(np.abs(phi - ephi[None, :])) / np.max(np.abs(ephi))
    e_g = np.max(np.abs(gr + edphi[None, :])) / np.max(np.abs(edphi))
    print(f"{label:38s} Phi {e_phi:.3e}  g_r {e_g:.3e}  solve {seconds:.4f} s  setup {setup:.2f} s")


paper = density(200, 256, 0.01)
run("polar, radius 2 (200 x 256)", paper, ["--method", "polar"])
run("cylindrical direct, multipole 8", paper, ["--method", "direct", "--multipole-order", "8"])
run("polar, radius 1 (100 x 256)", density(100, 256, 0.01), ["--method", "polar"])
