#!/usr/bin/env python3
"""Where the SPH-grid coupling fails (issue 4): analysis and charts of the runs of scripts/sph-failure
(the paper's disk on Cartesian grids of cell 0.008 .. 0.085 with 5000 .. 80 000 particles).

Per run and output time (t = 5, 7.5, 10), from diagnostics.json and the snapshots:
  clumps      the diagnostics' `clumps` (particles with sigma > clump_sigma that are the densest within
              their support); also the first record time with a clump
  m4          the m = 4 azimuthal Fourier amplitude |sum m e^{-4 i phi}| / sum m (the grid's square
              imprint), averaged over the diagnostics' radial bins inside r = R_FOURIER; m3_m5 the mean
              of the m = 3 and m = 5 amplitudes in the same bins (the level without a 4-fold imprint:
              particle noise and spirals), m8 the next harmonic of the square; the same over the rim
              bins R_FOURIER < r < R_RIM as m4_rim, m8_rim, m3_m5_rim
  m4_cos      the grid-aligned part of the square: the mean over the same radial bins (0.1 wide) of
              sum m cos(4 phi) / sum m from the snapshot, signed (the grid's imprint is mirror-symmetric
              about the axes, so it has a cos(4 phi) part of one sign at all radii, while spirals and
              noise average out); m4_sin the same with sin(4 phi), which a static imprint of the grid
              (origin on a cell corner) cannot produce, though one dragged by the rotation could (the
              control)
  pairing     fraction of the particles inside r = R_FOURIER whose nearest neighbour is closer than
              PAIR_FACTOR x the local mean spacing sqrt(m / sigma) (SPH sigma of the snapshot);
              nn_median the median of that ratio
  drift       the diagnostics' total energy and angular momentum drift (removed amounts included)
Per run also the snapshot measures at t = 0 (the ring lattice of the initial conditions) as t0.
Per run: cells per Jeans length lambda_J / cell with lambda_J = T / (G sigma) (c^2 = T, G = 1) taken
from the t = 0 profiles (bins that hold particles; T proportional to sigma: one number for the disk), the diagnostics' own
jeans_cells min and fraction below 4 at t = 0, and h_SPH / h_grid = median support radius at t = 0 /
cell.

Writes OUT/failure.json, OUT/failure.md, OUT/clumps_vs_jeans.png, OUT/clumps_vs_hratio.png,
OUT/maps_t10.png (log10 sigma at t = 10), OUT/pairs_t10.png (the particles in PAIR_BOX at t = 10 with the
grid lines).

Usage: /usr/bin/python3 scripts/plot_sph_failure.py OUT_DIR RUN_DIR [RUN_DIR ...]
"""
import json, os, sys

import h5py
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from scipy.spatial import cKDTree

from dgplot.manifest import load_series
from dgplot.scene import grid_step, record_at, scene_sha256
from dgplot.snapshots import sigma_map, snapshot_index

TIMES = [5.0, 7.5, 10.0]
R_FOURIER = 1.8     # radial bins (and particles) inside this radius enter m4 and pairing
PAIR_FACTOR = 0.3   # "paired": nearest neighbour closer than this times sqrt(m / sigma)
R_RIM = 2.3         # the rim bins R_FOURIER < r < R_RIM: m4_rim, m8_rim, m3_m5_rim (where the disk "turns square")
MAP_TIME = 10.0
PAIR_BOX = (0.7, 1.3, -0.3, 0.3)   # the box of pairs_t10.png


def snapshot_metrics(path):
    """pairing fraction, median nn / sqrt(m / sigma), and the grid-aligned m = 4 parts (see above)."""
    with h5py.File(path) as f:
        x, y, m, sig = f["x"][:], f["y"][:], f["m"][:], f["sigma"][:]
    d, _ = cKDTree(np.column_stack([x, y])).query(np.column_stack([x, y]), k=2)
    ratio = d[:, 1] / np.sqrt(m / sig)
    r, phi = np.hypot(x, y), np.arctan2(y, x)
    inside = r < R_FOURIER
    edges = np.arange(0.0, R_FOURIER + 1e-9, 0.1)
    k = np.digitize(r, edges) - 1
    cos4, sin4 = [], []
    for b in range(len(edges) - 1):
        sel = k == b
        if sel.any():
            cos4.append(np.sum(m[sel] * np.cos(4 * phi[sel])) / np.sum(m[sel]))
            sin4.append(np.sum(m[sel] * np.sin(4 * phi[sel])) / np.sum(m[sel]))
    return {"pairing": float(np.mean(ratio[inside] < PAIR_FACTOR)), "nn_median": float(np.median(ratio[inside])),
            "m4_cos": float(np.mean(cos4)), "m4_sin": float(np.mean(sin4))}


def fourier_means(series, rec):
    bins = np.array(series["axes"]["fourier_r"])
    f = np.array(rec["fourier"])
    a = f[bins < R_FOURIER - 0.05 + 1e-9]   # bins wholly inside R_FOURIER
    rim = f[(bins > R_FOURIER) & (bins < R_RIM)]
    return {"m4": float(a[:, 3].mean()), "m3_m5": float(0.5 * (a[:, 2] + a[:, 4]).mean()), "m8": float(a[:, 7].mean()),
            "m4_rim": float(rim[:, 3].mean()), "m8_rim": float(rim[:, 7].mean()),
            "m3_m5_rim": float(0.5 * (rim[:, 2] + rim[:, 4]).mean())}


def jeans_length(series):
    """lambda_J = T / (G sigma) at t = 0 from the diagnostics' profiles (median over r < R_FOURIER)."""
    r0 = series["records"][0]
    r = np.array(series["axes"]["r"])
    t, s = np.array(r0["temperature_r"]), np.array(r0["sigma_r"])
    ok = (r > 0.15) & (r < R_FOURIER) & (s > 0) & (t > 0)   # bins between the initial particle rings hold no T
    return float(np.median(t[ok] / s[ok]))


def analyse(d):
    (s, name), snaps = load_series(d), snapshot_index(d)
    r0 = s["records"][0]
    cell = grid_step(s)
    lam = jeans_length(s)
    first = next((r["time"] for r in s["records"] if r["clumps"] > 0), None)
    run = {"name": name, "scene": s["scene"], "solver": s["solver"],
           "cell": cell, "particles": r0["particles"], "jeans_length": lam,
           "cells_per_jeans": lam / cell,
           "jeans_cells_t0": r0["jeans_cells"], "h_sph_median_t0": r0["smoothing_support"]["median"],
           "h_ratio": r0["smoothing_support"]["median"] / cell, "first_clump_time": first,
           "steps": s["records"][-1]["step"], "t_last": s["records"][-1]["time"],
           "scene_sha256": scene_sha256(s),
           "git_commit": s["provenance"]["git_commit"], "times": []}
    if 0.0 in snaps:   # the initial ring lattice's level of the snapshot measures
        run["t0"] = snapshot_metrics(snaps[0.0])
    for t in TIMES:
        rec = record_at(s, t)
        if rec is None:
            continue
        row = {"time": t, "clumps": rec["clumps"], **fourier_means(s, rec),
               "energy_drift": rec["drift"]["energy"], "angmom_drift": rec["drift"]["angular_momentum"],
               "accreted": rec["accreted"]["count"] if isinstance(rec["accreted"], dict) and "count" in rec["accreted"] else None,
               "lost": rec["lost"]["count"] if isinstance(rec["lost"], dict) and "count" in rec["lost"] else None}
        path = snaps.get(round(t, 6))
        if path is not None:
            row.update(snapshot_metrics(path))
        run["times"].append(row)
    return run, snaps


def at(run, t, key):
    row = next((x for x in run["times"] if abs(x["time"] - t) < 1e-6), None)
    return np.nan if row is None or row.get(key) is None else row[key]


def chart(runs, xkey, group, xlabel, path, title):
    if not runs:
        return
    fig, axes = plt.subplots(1, 4, figsize=(18, 4))
    keys = [("clumps", "clumps"), ("pairing", f"fraction paired (nn < {PAIR_FACTOR} sqrt(m/sigma))"),
            ("m4", f"m = 4 amplitude, mean over r < {R_FOURIER}"),
            ("m4_cos", f"grid-aligned cos(4 phi) part, mean over r < {R_FOURIER}")]
    groups = sorted({r[group] for r in runs})
    styles = {5.0: ":", 7.5: "--", 10.0: "-"}
    for gi, g in enumerate(groups):
        sel = sorted([r for r in runs if r[group] == g], key=lambda r: r[xkey])
        x = [r[xkey] for r in sel]
        for ax, (key, lab) in zip(axes, keys):
            for t in TIMES:
                ax.plot(x, [at(r, t, key) for r in sel], styles[t], marker="o", color=f"C{gi}",
                        label=f"{group} = {g}, t = {t}")
            ax.set_ylabel(lab)
    for r in runs:   # the m = 3, 5 level at t = 10 as the reference for the m = 4 panel
        axes[2].plot(r[xkey], at(r, 10.0, "m3_m5"), "x", color="0.4")
        axes[3].plot(r[xkey], at(r, 10.0, "m4_sin"), "+", color="0.4")
    axes[2].plot([], [], "x", color="0.4", label="mean of m = 3, 5 at t = 10")
    axes[3].plot([], [], "+", color="0.4", label="sin(4 phi) part at t = 10 (control)")
    axes[3].axhline(0, color="k", lw=0.5)
    for ax in axes:
        ax.set_xlabel(xlabel)
        ax.set_xscale("log")
    axes[0].set_yscale("symlog", linthresh=1)
    axes[2].legend(fontsize=6)
    axes[3].legend(fontsize=6)
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def fmt(v, f):
    return "-" if v is None or (isinstance(v, float) and np.isnan(v)) else format(v, f)


def main():
    out, dirs = sys.argv[1], sys.argv[2:]
    os.makedirs(out, exist_ok=True)
    pairs = sorted((analyse(d) for d in dirs), key=lambda p: p[0]["name"])   # independent of the argument order
    runs = [p[0] for p in pairs]
    json.dump({"times": TIMES, "r_fourier": R_FOURIER, "pair_factor": PAIR_FACTOR, "runs": runs},
              open(os.path.join(out, "failure.json"), "w"), indent=1)

    lines = ["| run | cell | N | cells / lambda_J | jeans_cells min / frac < 4 (t = 0) | h_SPH (t = 0) | h_SPH / h_grid "
             "| first clump | clumps t = 5 / 7.5 / 10 | paired t = 5 / 7.5 / 10 | m4 t = 5 / 7.5 / 10 (m3,5 at 10) "
             "| cos4 / sin4 at 7.5 | cos4 / sin4 at 10 | rim m4 / m8 (m3,5) at 10 | dE/E, dL/L at 10 |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in sorted(runs, key=lambda r: (r["particles"] != 20000, -r["cell"] if r["particles"] == 20000 else r["h_ratio"])):
        j = r["jeans_cells_t0"]
        lines.append(
            f"| {r['name']} | {r['cell']} | {r['particles']} | {r['cells_per_jeans']:.1f} | "
            f"{j['min']:.2f} / {j['fraction_below_4']:.2g} | {r['h_sph_median_t0']:.4f} | {r['h_ratio']:.2f} | "
            f"{fmt(r['first_clump_time'], '.1f')} | "
            + " / ".join(fmt(at(r, t, "clumps"), "d") if not np.isnan(at(r, t, "clumps")) else "-" for t in TIMES) + " | "
            + " / ".join(fmt(at(r, t, "pairing"), ".3f") for t in TIMES) + " | "
            + " / ".join(fmt(at(r, t, "m4"), ".3f") for t in TIMES) + f" ({fmt(at(r, 10.0, 'm3_m5'), '.3f')}) | "
            + " | ".join(f"{fmt(at(r, t, 'm4_cos'), '+.3f')} / {fmt(at(r, t, 'm4_sin'), '+.3f')}" for t in (7.5, 10.0)) + " | "
            + f"{fmt(at(r, 10.0, 'm4_rim'), '.3f')} / {fmt(at(r, 10.0, 'm8_rim'), '.3f')} ({fmt(at(r, 10.0, 'm3_m5_rim'), '.3f')}) | "
            f"{fmt(at(r, 10.0, 'energy_drift'), '.1e')}, {fmt(at(r, 10.0, 'angmom_drift'), '.1e')} |")
    open(os.path.join(out, "failure.md"), "w").write("\n".join(lines) + "\n")
    print("\n".join(lines))

    coarse = [r for r in runs if r["particles"] == 20000]
    chart(coarse, "cells_per_jeans", "particles", "cells per Jeans length (lambda_J = T / G sigma = "
          f"{coarse[0]['jeans_length']:.3f})" if coarse else "cells per Jeans length",
          os.path.join(out, "clumps_vs_jeans.png"), "Cartesian grid, cell coarsened at fixed N")
    fine = [r for r in runs if r["cell"] <= 0.016 + 1e-12]
    chart(fine, "h_ratio", "cell", "h_SPH / h_grid (median support radius at t = 0 / cell)",
          os.path.join(out, "clumps_vs_hratio.png"), "Fine Cartesian grids, particle number varied")

    # first row: the coarse-grid series fine to coarse; then the h_SPH / h_grid runs
    coarse_row = lambda r: r["particles"] == 20000 and r["cell"] >= 0.016 - 1e-12
    order = sorted(pairs, key=lambda p: (not coarse_row(p[0]),
                                         p[0]["cell"] if coarse_row(p[0]) else -p[0]["cell"], p[0]["particles"]))
    ncol = 4
    nrow = (len(order) + ncol - 1) // ncol
    fig, axes = plt.subplots(nrow, ncol, figsize=(3.6 * ncol, 3.5 * nrow), squeeze=False)
    im = None
    for ax in axes.flat:
        ax.set_xticks([]); ax.set_yticks([])
    for ax, (r, snaps) in zip(axes.flat, order):
        path = snaps.get(round(MAP_TIME, 6))
        ax.set_title(f"cell {r['cell']}, N = {r['particles']}\n{r['cells_per_jeans']:.1f} cells/lambda_J, "
                     f"h_SPH/h = {r['h_ratio']:.1f}, {fmt(at(r, MAP_TIME, 'clumps'), '.0f')} clumps", fontsize=6.5)
        if path is None:
            ax.text(0.5, 0.5, f"t = {MAP_TIME}: not reached", ha="center", va="center", transform=ax.transAxes)
            continue
        im = ax.imshow(sigma_map(path), origin="lower", extent=[-2.3, 2.3, -2.3, 2.3], vmin=-2.5, vmax=-0.5,
                       cmap="inferno")
    for ax in axes.flat[len(order):]:
        ax.axis("off")
    if im is not None:
        fig.colorbar(im, ax=axes, shrink=0.6, label=f"log10 sigma at t = {MAP_TIME}")
    fig.savefig(os.path.join(out, "maps_t10.png"), dpi=100)
    plt.close(fig)

    # the particles themselves in a small box (pairs are below the maps' smoothing)
    x0, x1, y0, y1 = PAIR_BOX
    fig, axes = plt.subplots(nrow, ncol, figsize=(3.0 * ncol, 3.1 * nrow), squeeze=False)
    for ax in axes.flat:
        ax.set_xticks([]); ax.set_yticks([])
    for ax, (r, snaps) in zip(axes.flat, order):
        ax.set_title(f"cell {r['cell']}, N = {r['particles']}, h_SPH/h = {r['h_ratio']:.1f}\n"
                     f"paired {fmt(at(r, MAP_TIME, 'pairing'), '.2f')}", fontsize=6.5)
        path = snaps.get(round(MAP_TIME, 6))
        if path is None:
            continue
        with h5py.File(path) as f:
            x, y = f["x"][:], f["y"][:]
        sel = (x > x0) & (x < x1) & (y > y0) & (y < y1)
        ax.plot(x[sel], y[sel], ".", ms=1.5, color="k")
        for g in np.arange(np.ceil(x0 / r["cell"]), np.floor(x1 / r["cell"]) + 1) * r["cell"]:
            ax.axvline(g, color="C0", lw=0.2)
        for g in np.arange(np.ceil(y0 / r["cell"]), np.floor(y1 / r["cell"]) + 1) * r["cell"]:
            ax.axhline(g, color="C0", lw=0.2)
        ax.set_xlim(x0, x1); ax.set_ylim(y0, y1); ax.set_aspect("equal")
    for ax in axes.flat[len(order):]:
        ax.axis("off")
    fig.suptitle(f"particles at t = {MAP_TIME} in x {x0}..{x1}, y {y0}..{y1} (blue: grid lines)", fontsize=9)
    fig.savefig(os.path.join(out, "pairs_t10.png"), dpi=110)
    plt.close(fig)


if __name__ == "__main__":
    main()
