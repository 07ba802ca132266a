#!/usr/bin/env python3
"""Ring growth against linear theory (issue 4): SPH runs of one axisymmetric wave (scenes/wave.toml,
run by scripts/sph-wave) against the WKB relation of the razor-thin disk,

    s^2 = -omega^2 = 2 pi G sigma |k| F(k) - kappa^2 - c^2 k^2,

with F(k) the coupling's own measured response to a ring wave (scripts/sph_response.py: a cloud-in-cell
deposit of the ring density, the solve, the particles' interpolation, against the exact thin-disk
potential) on the run's grid, and sigma, kappa, T measured at the wave's centre in the t = 0 record.

Each perturbed run (wave.amplitude > 0) is paired with the run of the same grid, particle count and seed
with wave.amplitude = 0: the same particles and the same noise, so sigma_wave / sigma_reference - 1 is
the wave alone. Its amplitude A(t) = (2 / lambda) int (sigma / sigma_ref - 1) cos(k (r - r0)) dr over
the central wavelength |r - r0| < lambda / 2. The linear mode started from delta sigma with zero
velocity perturbation (initial_conditions.hpp) is A(t) = a cosh(s t) + b (s^2 > 0) or a cos(omega t) + b;
s^2 is fitted over [wave.fit_start, wave.fit_end] (scene keys, fixed before the runs), a and b by
weighted least squares for each s^2 of a fine scan.

Writes OUT/wave.json, OUT/wave.md (the table, with the 20 % check where the wave has at least 8 cells per
wavelength) and OUT/wave.png.
Usage: /usr/bin/python3 scripts/plot_sph_wave.py DISKGRAV OUT_DIR RUN_DIR [RUN_DIR ...]
"""
import json, math, os, sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from dgplot.manifest import load_series
from dgplot.scene import grid_step, local_state, scene_sha256, scene_value
from sph_response import response

RESOLVED_CELLS = 8   # the issue's "resolved": at least 8 cells per wavelength
TOLERANCE = 0.20     # relative agreement of the growth rate required there


def kernel(series):
    return scene_value(series, "gravity.kernel") if series["solver"] == "cartesian" else "-"


def mode(series):
    """The cylinder's solve: "budget" (fixed SOR sweeps per step, warm start) or "tolerance"."""
    return scene_value(series, "gravity.mode") if series["solver"] == "cylindrical" else "-"


def key(series):
    return (series["solver"], grid_step(series), kernel(series), mode(series), series["records"][0]["particles"],
            scene_value(series, "particles.seed"))


def amplitude(wave, ref, r0, lam):
    """A(t) at the wave run's record times; the reference's sigma_r interpolated to them in time."""
    r = np.array(wave["axes"]["r"])
    sel = abs(r - r0) <= lam / 2
    k = 2 * math.pi / lam
    tr = np.array([x["time"] for x in ref["records"]])
    sr = np.array([x["sigma_r"] for x in ref["records"]])
    t, a = [], []
    for rec in wave["records"]:
        if rec["time"] > tr[-1] + 1e-9:
            break
        s_ref = np.array([np.interp(rec["time"], tr, sr[:, j]) for j in np.flatnonzero(sel)])
        d = np.array(rec["sigma_r"])[sel] / s_ref - 1
        t.append(rec["time"])
        a.append(2 / lam * np.trapz(d * np.cos(k * (r[sel] - r0)), r[sel]))
    return np.array(t), np.array(a)


def fit_mode(t, a):
    """s^2 of A = a cosh(s t) + b (s^2 > 0) or a cos(omega t) + b (s^2 = -omega^2 < 0), weighted by
    1 / max(|A|, |A(0)| / 2) so that the late, large amplitudes do not decide alone."""
    w = 1 / np.maximum(abs(a), abs(a[0]) / 2)
    best = None
    for s2 in np.linspace(-6, 6, 6001):
        s = math.sqrt(abs(s2))
        basis = np.cosh(s * t) if s2 >= 0 else np.cos(s * t)
        M = np.stack([basis * w, w], axis=1)
        coef, *_ = np.linalg.lstsq(M, a * w, rcond=None)
        res = float(np.sum((M @ coef - a * w) ** 2))
        if best is None or res < best[0]:
            best = (res, s2, coef)
    _, s2, coef = best
    return s2, coef


def signed_root(s2):
    return math.copysign(math.sqrt(abs(s2)), s2)


def analyse(exe, s, ref):
    """One wave run against its reference: A(t), the fitted s^2 (None when mixed), the local disk, F(k)
    on the run's grid and the WKB s^2 with c^2 = gamma* T and T, with F(k) and with F = 1.
    Returns (row, t, A, fit coefficients)."""
    lam, r0 = scene_value(s, "wave.wavelength"), scene_value(s, "wave.centre")
    window = (scene_value(s, "wave.fit_start"), scene_value(s, "wave.fit_end"))
    t, a = amplitude(s, ref, r0, lam)
    sel = (t >= window[0] - 1e-9) & (t <= window[1] + 1e-9)
    s2, coef = fit_mode(t[sel], a[sel])
    # A single mode started from rest is monotonic in the window (cosh) or turns at most at
    # t = pi / omega; an amplitude that first falls and then grows holds more than one k (the
    # window's spread of wavenumbers reaches unstable longer waves): no single s fits it.
    aw, tw = a[sel], t[sel]
    i_min = int(np.argmin(aw))
    mixed = 0 < i_min < len(aw) - 1 and aw[-1] > aw[i_min] * 1.05 and aw[0] > aw[i_min] * 1.05
    late = tw >= tw[-1] - (tw[-1] - tw[0]) / 3
    late_rate = float(np.polyfit(tw[late], np.log(abs(aw[late])), 1)[0])
    st = local_state(ref, r0)
    gamma = scene_value(s, "disk.gamma")
    k = 2 * math.pi / lam
    h = grid_step(s)
    F = response(exe, s["solver"], h, lam, kernel=kernel(s))
    wkb = {}
    for name, c2 in (("gamma*T", gamma * st["T"]), ("T", st["T"])):
        wkb[name] = {"F=1": 2 * math.pi * st["sigma"] * k - st["kappa2"] - c2 * k * k,
                     "F": 2 * math.pi * st["sigma"] * k * F - st["kappa2"] - c2 * k * k}
    pred = wkb["gamma*T"]["F"]
    cells = lam / h
    rel = None
    if pred > 0 and s2 > 0 and not mixed:
        rel = math.sqrt(s2) / math.sqrt(pred) - 1
    row = {"solver": s["solver"], "kernel": kernel(s), "mode": mode(s), "h": h, "extent": scene_value(s, "wave.extent"),
           "particles": s["records"][0]["particles"], "wavelength": lam,
           "cells_per_wavelength": cells, "k": k, "F": F, "r0": r0, "sigma": st["sigma"],
           "kappa2": st["kappa2"], "T": st["T"], "gamma": gamma, "fit_window": window, "amplitude_t0": float(a[0]),
           "s2_measured": None if mixed else s2, "s2_wkb": wkb, "mixed": bool(mixed),
           "minimum": {"time": float(tw[i_min]), "A_over_A0": float(aw[i_min] / a[0])} if mixed else None,
           "late_log_slope": late_rate, "growth_rate_measured": None if mixed else signed_root(s2),
           "growth_rate_wkb": signed_root(pred), "relative_error": rel,
           "resolved": cells >= RESOLVED_CELLS,
           "within_tolerance": None if rel is None or cells < RESOLVED_CELLS else abs(rel) <= TOLERANCE,
           "sor_sweeps_per_step": s["records"][-1]["gravity"]["iterations_per_step"],
           "sor_residual_last_step": s["records"][-1]["gravity"]["residual_last_step"],
           "support_radius_median_t0": ref["records"][0]["smoothing_support"]["median"],
           "scene_sha256": scene_sha256(s),
           "git_commit": s["provenance"]["git_commit"], "t": t.tolist(), "A": a.tolist()}
    return row, t, a, coef


def main():
    exe, out, dirs = sys.argv[1], sys.argv[2], sys.argv[3:]
    os.makedirs(out, exist_ok=True)
    runs = [load_series(d)[0] for d in dirs]
    refs = {key(s): s for s in runs if scene_value(s, "wave.amplitude") == 0}
    rows, curves = [], []
    for s in runs:
        amp = scene_value(s, "wave.amplitude")
        if amp == 0:
            continue
        if key(s) not in refs:
            sys.exit(f"plot_sph_wave: run {s['scene']} {key(s)} has no reference run (wave.amplitude = 0)")
        ref = refs[key(s)]
        row, t, a, coef = analyse(exe, s, ref)
        rows.append(row)
        curves.append((row, t, a, coef))
        wkb = row["s2_wkb"]["gamma*T"]
        measured = "mixed" if row["mixed"] else f"{row['s2_measured']:+.3f}"
        print(f"{s['solver']:11s} h={row['h']:<7g} lambda={row['wavelength']:<5g} cells={row['cells_per_wavelength']:5.1f} "
              f"F={row['F']:.3f} s2 measured {measured}  WKB(F) {wkb['F']:+.3f}  WKB(F=1) {wkb['F=1']:+.3f}", flush=True)
    rows.sort(key=lambda r: (r["solver"], r["kernel"], r["mode"], -r["cells_per_wavelength"], r["wavelength"], r["particles"], r["extent"]))

    lines = ["| grid | kernel / solve | h | particles | lambda | window (lambda) | cells per lambda | F(k) | s WKB, F = 1 | s WKB, F(k) | s measured | "
             "error | within 20 %? |", "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        check = "-" if r["within_tolerance"] is None else ("yes" if r["within_tolerance"] else "**no**")
        if not r["resolved"]:
            check = "(under 8 cells)"
        err = "-" if r["relative_error"] is None else f"{100 * r['relative_error']:+.0f} %"
        meas = (f"mixed: falls to {r['minimum']['A_over_A0']:.2f} A(0) by t = {r['minimum']['time']:.1f}, then "
                f"grows at {r['late_log_slope']:.2f}" if r["mixed"] else f"{r['growth_rate_measured']:+.3f}")
        lines.append(f"| {r['solver']} | {r['kernel'] if r['solver'] == 'cartesian' else r['mode']} | {r['h']:g} | {r['particles']} | {r['wavelength']:g} | +-{r['extent']:g} | {r['cells_per_wavelength']:.1f} | "
                     f"{r['F']:.3f} | {signed_root(r['s2_wkb']['gamma*T']['F=1']):+.3f} | "
                     f"{r['growth_rate_wkb']:+.3f} | {meas} | {err} | {check} |")
    note = ("s = sqrt(s^2) signed: negative values are -omega, the oscillation frequency of a stable wave. "
            "c^2 = gamma* T (adiabatic); sigma, kappa, T at r0 from the reference run's t = 0 record.")
    open(os.path.join(out, "wave.md"), "w").write("\n".join(lines) + "\n\n" + note + "\n")
    json.dump({"resolved_cells": RESOLVED_CELLS, "tolerance": TOLERANCE, "runs": rows},
              open(os.path.join(out, "wave.json"), "w"), indent=1)
    print("\n".join(lines))

    # The wavelength and grid series share one particle count (the most common); the particle series
    # is the fine grid at lambda = 0.5 with other counts.
    counts = [r["particles"] for r in rows]
    n0 = max(set(counts), key=counts.count) if rows else 0
    fig, ax = plt.subplots(1, 4, figsize=(19, 4.2))
    for row, t, a, coef in curves:
        lab = (f"{row['solver'][:4]} {row['kernel'] if row['solver'] == 'cartesian' else row['mode']} h={row['h']:g} "
               f"lambda={row['wavelength']:g} N={row['particles']}")
        line, = ax[0].plot(t, a / row["amplitude_t0"], label=lab)
        if not row["mixed"]:
            s = math.sqrt(abs(row["s2_measured"]))
            model = coef[0] * (np.cosh(s * t) if row["s2_measured"] >= 0 else np.cos(s * t)) + coef[1]
            ax[0].plot(t, model / row["amplitude_t0"], ":", color=line.get_color())
    ax[0].set_yscale("symlog", linthresh=1); ax[0].set_xlabel("t"); ax[0].set_ylabel("A(t) / A(0)  (dotted: fit)")
    ax[0].axvspan(*rows[0]["fit_window"], color="0.92"); ax[0].legend(fontsize=6)
    # The dispersion relation on the finest Cartesian grid: WKB with F = 1 and with F(k), measured points.
    main = [r for r in rows if r["particles"] == n0 and r["extent"] == 1 and r["mode"] != "tolerance"]
    fine = [r for r in main if r["solver"] == "cartesian" and r["kernel"] == "paper"
            and r["h"] == min(x["h"] for x in main if x["solver"] == "cartesian")]
    if fine:
        st = fine[0]
        lam = np.linspace(0.2, 1.3, 200)
        kk = 2 * math.pi / lam
        gamma_T = st["gamma"] * st["T"]
        ax[1].plot(lam, 2 * math.pi * st["sigma"] * kk - st["kappa2"] - gamma_T * kk ** 2, "k-", label="WKB, F = 1, c^2 = gamma* T")
        ax[1].plot(lam, 2 * math.pi * st["sigma"] * kk - st["kappa2"] - st["T"] * kk ** 2, "k--", lw=0.8, label="WKB, F = 1, c^2 = T")
        ax[1].plot([r["wavelength"] for r in fine], [r["s2_wkb"]["gamma*T"]["F"] for r in fine], "bs", mfc="none",
                   label=f"WKB with measured F(k), h = {st['h']:g}")
        ok = [r for r in fine if not r["mixed"]]
        ax[1].plot([r["wavelength"] for r in ok], [r["s2_measured"] for r in ok], "ro", label="SPH, measured")
        for r in fine:
            if r["mixed"]:
                ax[1].annotate("mixed", (r["wavelength"], r["s2_wkb"]["gamma*T"]["F"]), fontsize=7, color="r")
        ax[1].axhline(0, color="0.6", lw=0.5)
        ax[1].set_xlabel("wavelength"); ax[1].set_ylabel("s^2 = -omega^2"); ax[1].legend(fontsize=7)
        ax[1].set_title(f"r0 = {st['r0']}, N = {st['particles']}", fontsize=9)
    # Resolution: growth rate against cells per wavelength, each grid.
    for (solver, kern), mark in zip(sorted({(r["solver"], r["kernel"]) for r in main}), "o^sv"):
        sel = [r for r in main if (r["solver"], r["kernel"]) == (solver, kern)]
        name = solver if kern == "-" else f"{solver} {kern}"
        for lam in sorted({r["wavelength"] for r in sel}):
            pts = sorted([r for r in sel if r["wavelength"] == lam], key=lambda r: r["cells_per_wavelength"])
            c = [r["cells_per_wavelength"] for r in pts]
            meas = [np.nan if r["mixed"] else r["growth_rate_measured"] for r in pts]
            line, = ax[2].semilogx(c, meas, mark + "-", label=f"{name} lambda={lam:g}: SPH (gaps: mixed)")
            ax[2].semilogx(c, [r["growth_rate_wkb"] for r in pts], mark + "--", mfc="none", color=line.get_color(),
                           label=f"{name} lambda={lam:g}: WKB with F(k)")
    ax[2].axhline(signed_root(rows[0]["s2_wkb"]["gamma*T"]["F=1"]) if rows else 0, color="k", lw=0.6, ls=":")
    ax[2].axvline(RESOLVED_CELLS, color="0.6", ls=":")
    ax[2].set_xlabel("cells per wavelength"); ax[2].set_ylabel("s (negative: -omega)"); ax[2].legend(fontsize=6)
    ax[2].set_title(f"N = {n0}; dotted: WKB with F = 1", fontsize=9)
    # Particle number: each grid's finest lambda = 0.5 wave (paper kernel; the cylinder in budget and in
    # tolerance mode) at each count.
    series = {}
    for r in rows:
        if r["wavelength"] == 0.5 and r["extent"] == 1 and r["kernel"] in ("paper", "-"):
            series.setdefault((r["solver"], r["mode"], r["h"]), []).append(r)
    series = {k: v for k, v in series.items() if k[2] == min(x[2] for x in series if x[0] == k[0])}
    if any(len({r["particles"] for r in v}) > 1 for v in series.values()):
        for ((solver, md, h), pts), mark in zip(sorted(series.items()), "os^v"):
            pts.sort(key=lambda r: r["particles"])
            name = f"{solver} h={h:g}" + ("" if md == "-" else f" {md}")
            n = [r["particles"] for r in pts]
            line, = ax[3].semilogx(n, [np.nan if r["mixed"] else r["growth_rate_measured"] for r in pts], mark + "-",
                                   label=f"{name}: SPH")
            ax[3].semilogx(n, [r["growth_rate_wkb"] for r in pts], mark + "--", mfc="none", color=line.get_color(),
                           label=f"{name}: WKB with F(k)")
        ax[3].set_xlabel("particles"); ax[3].set_ylabel("s"); ax[3].legend(fontsize=6)
        ax[3].set_title("lambda = 0.5 against particle number", fontsize=9)
    else:
        ax[3].set_axis_off()
    fig.tight_layout(); fig.savefig(os.path.join(out, "wave.png"), dpi=110)


if __name__ == "__main__":
    main()
