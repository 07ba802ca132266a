#!/usr/bin/env python3
"""The solvers' response F(k) to an axisymmetric ring wave, the factor by which each grid's potential
differs from the exact thin-disk potential of the same density (issue 4, "ring growth against linear
theory": F enters omega^2 = kappa^2 - 2 pi G sigma |k| F(k) + c^2 k^2).

Density: b + sigma1(r) and b, b = 1 for r < 3.5 (the solvers take no negative density and the cylinder's
multipole boundary needs its outer ring empty; the difference is sigma1's),
sigma1 = cos(k (r - r0)) exp(-((r - r0) / L)^2), r0 = 1.2, L = min(max(2 lambda, 0.15), 0.5), sampled
at the cell centres and written as the /sigma input of `diskgrav potential` (Cartesian h = 0.016 on
[-4, 4]^2 with the paper kernel; cylindrical hr = 0.02, nphi = 256, radius 4, direct method). The grid's
Phi is read with the solver's own interpolation (the particles' path) at 256 points on the circle r0
and averaged; the exact Phi(r0) = -2 pi G int S(q) J0(q r0) dq with S the Hankel transform of sigma1.
F = Phi_grid(r0) / Phi_exact(r0). Then the local WKB growth rate at r0 = 1.2 of the paper's disk with
and without F (c^2 = gamma* T and c^2 = T), maximised over k.

Usage: /usr/bin/python3 scripts/sph_response.py DISKGRAV OUT_DIR
"""
import json, math, os, subprocess, sys, tempfile

import h5py
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from scipy.special import j0

R0 = 1.2
CELLS = [2, 3, 4, 6, 8, 12, 16, 24, 32]


def ring(r, k, L):
    # Cut at 4.5 L (below 2e-9; r0 + 4.5 L <= 3.45), so that b + sigma1 is never negative where b = 0.
    return np.where(abs(r - R0) < 4.5 * L, np.cos(k * (r - R0)) * np.exp(-((r - R0) / L) ** 2), 0.0)


def exact_phi(k, L):
    r = np.linspace(max(0.0, R0 - 5 * L), R0 + 5 * L, 6000)
    dr = r[1] - r[0]
    sig = ring(r, k, L)
    q = np.linspace(1e-4, k + 12 / L, 6000)
    dq = q[1] - q[0]
    S = (j0(np.outer(q, r)) * (sig * r)).sum(axis=1) * dr  # Hankel transform of order 0
    return -2 * math.pi * (S * j0(q * R0)).sum() * dq


def grid_phi(exe, solver, k, L, tmp, cell=None, deposit="centre", kernel="paper"):
    """The solver takes no negative density: solve 1 + sigma1 and 1 alone, and subtract (linear)."""
    return (grid_phi_of(exe, solver, k, L, tmp, 1.0, cell, deposit, kernel)
            - grid_phi_of(exe, solver, k, L, tmp, 0.0, cell, deposit, kernel))  # b + sigma1, b


def tent(sub=8):
    """Midpoint points u in (-1, 1) (units of the cell) and weights of the cloud-in-cell tent 1 - |u|,
    normalised to sum 1, `sub` points per cell step."""
    u = (np.arange(2 * sub) + 0.5) / sub - 1
    w = 1 - abs(u)
    return u, w / w.sum()


def tent_average(f, centres_r, h, sub=8):
    """The cloud-in-cell deposit of a continuum: each cell takes the field weighted by the tent
    (1 - |dx| / h)(1 - |dy| / h) over [-h, h]^2 around its centre (what SPH particles dense enough
    deposit). `centres_r(dx, dy)` gives the radii."""
    u, w = tent(sub)
    total = 0.0
    for ux, wx in zip(u, w):
        for uy, wy in zip(u, w):
            total = total + wx * wy * f(centres_r(ux * h, uy * h))
    return total


def grid_phi_of(exe, solver, k, L, tmp, wave, cell=None, deposit="centre", kernel="paper"):
    inp, out, pts = (os.path.join(tmp, n) for n in ("in.h5", "out.h5", "pts.h5"))
    field = lambda rr: np.where(rr < 3.5, 1.0, 0.0) + wave * ring(rr, k, L)
    with h5py.File(inp, "w") as f:
        if solver == "cartesian":
            h = cell or 0.016
            n = int(round(8 / h))
            c = -4 + (np.arange(n) + 0.5) * h
            X, Y = np.meshgrid(c, c)
            if deposit == "cic":
                f["sigma"] = tent_average(field, lambda dx, dy: np.hypot(X + dx, Y + dy), h)
            else:
                f["sigma"] = field(np.hypot(X, Y))
            f.attrs.update({"grid": "cartesian", "x0": -4.0, "y0": -4.0, "hx": h, "hy": h})
        else:
            hr = cell or 0.02
            nr, nphi = int(round(4 / hr)), 256
            rc = (np.arange(nr) + 0.5) * hr
            if deposit == "cic":  # radial tent only: the wave is axisymmetric
                col = sum(wx * field(abs(rc + ux * hr)) for ux, wx in zip(*tent()))
            else:
                col = field(rc)
            f["sigma"] = np.tile(col, (nphi, 1))
            f.attrs.update({"grid": "cylindrical", "hr": hr})
    th = 2 * math.pi * (np.arange(256) + 0.37) / 256
    with h5py.File(pts, "w") as f:
        f["points"] = np.stack([R0 * np.cos(th), R0 * np.sin(th)], axis=1)
    args = [exe, "potential", "--input", inp, "--output", out, "--sample", pts, "--planner", "estimate"]
    args += ["--kernel", kernel] if solver == "cartesian" else ["--method", "direct"]
    done = subprocess.run(args, capture_output=True, text=True)
    if done.returncode != 0:
        sys.exit(f"sph_response: {' '.join(args)}: {done.stderr.strip()}")
    with h5py.File(out) as f:
        return float(np.mean(f["phi_at"][:]))


def response(exe, solver, cell, wavelength, deposit="cic", kernel="paper"):
    """F(k) of `solver` with grid step `cell` (and Green's kernel, Cartesian) for a ring wave of this
    wavelength at r = R0."""
    k, L = 2 * math.pi / wavelength, min(max(2 * wavelength, 0.15), 0.5)
    with tempfile.TemporaryDirectory() as tmp:
        return grid_phi(exe, solver, k, L, tmp, cell, deposit, kernel) / exact_phi(k, L)


def wkb(sigma, kappa2, c2, F=None):
    k = np.linspace(0.05, 200, 40000)
    f = np.ones_like(k) if F is None else F(k)
    s2 = 2 * math.pi * sigma * k * f - c2 * k ** 2 - kappa2
    i = int(np.argmax(s2))
    return (math.sqrt(s2[i]) if s2[i] > 0 else 0.0), 2 * math.pi / k[i]


def main():
    exe, out = sys.argv[1], sys.argv[2]
    os.makedirs(out, exist_ok=True)
    rows = {"cartesian": [], "cylindrical": []}
    with tempfile.TemporaryDirectory() as tmp:
        for solver, h in (("cartesian", 0.016), ("cylindrical", 0.02)):
            for n in CELLS:
                lam = n * h
                k, L = 2 * math.pi / lam, min(max(2 * lam, 0.15), 0.5)
                F = grid_phi(exe, solver, k, L, tmp) / exact_phi(k, L)
                rows[solver].append({"cells_per_wavelength": n, "wavelength": lam, "k": k, "F": F})
                print(flush=True, *[f"{solver:11s} {n:3d} cells/lambda  lambda = {lam:.3f}  F = {F:.4f}"])
    # The paper's disk at r = 1.2 (docs/method.md §3): Maclaurin sigma, T = 0.01 sigma / sigma(0.1), kappa^2
    # of the Keplerian + Maclaurin rotation curve v^2 = M_c / r + pi^2 sigma0 r^2 / (2 R) (the Maclaurin
    # disk's exact in-plane field), pressure neglected in kappa.
    M, R, Mc, gamma = 0.5, 2.0, 0.5, 1.667
    s0 = 3 * M / (2 * math.pi * R * R)
    sig = lambda r: s0 * math.sqrt(1 - r * r / (R * R))
    T = 0.01 * sig(R0) / sig(0.1)
    j2 = lambda r: r * r * (Mc / r + math.pi ** 2 * s0 * r * r / (2 * R))
    kappa2 = (j2(R0 + 1e-4) - j2(R0 - 1e-4)) / 2e-4 / R0 ** 3
    table = {"r": R0, "sigma": sig(R0), "T": T, "kappa2": kappa2, "F": rows, "wkb": []}
    lines = ["| c^2 | grid | growth rate | fastest wavelength | cells per wavelength |", "|---|---|---|---|---|"]
    for c2name, c2 in (("T", T), ("gamma* T", gamma * T)):
        s, lam = wkb(sig(R0), kappa2, c2)
        table["wkb"].append({"c2": c2name, "grid": "exact (F = 1)", "growth_rate": s, "wavelength": lam})
        lines.append(f"| {c2name} | exact (F = 1) | {s:.3f} | {lam:.3f} | - |")
        for solver, h in (("cartesian", 0.016), ("cylindrical", 0.02)):
            ks = np.array([r["k"] for r in rows[solver]])
            Fs = np.array([r["F"] for r in rows[solver]])
            Fk = lambda k: np.interp(k, ks[::-1], Fs[::-1], left=Fs[-1], right=0.0)
            s, lam = wkb(sig(R0), kappa2, c2, Fk)
            table["wkb"].append({"c2": c2name, "grid": solver, "growth_rate": s, "wavelength": lam})
            lines.append(f"| {c2name} | {solver} h = {h} | {s:.3f} | {lam:.3f} | {lam / h:.1f} |")
    json.dump(table, open(os.path.join(out, "response.json"), "w"), indent=1)
    open(os.path.join(out, "response.md"), "w").write("\n".join(lines) + "\n")
    print("\n".join(lines))
    plt.figure(figsize=(5.5, 3.8))
    for solver in rows:
        plt.semilogx([r["cells_per_wavelength"] for r in rows[solver]], [r["F"] for r in rows[solver]], "o-", label=solver)
    plt.axhline(1, color="k", lw=0.5); plt.axvline(8, color="0.6", ls=":")
    plt.xlabel("cells per wavelength"); plt.ylabel("F(k) = Phi_grid / Phi_exact at r = 1.2"); plt.legend()
    plt.tight_layout(); plt.savefig(os.path.join(out, "response.png"), dpi=110)


if __name__ == "__main__":
    main()
