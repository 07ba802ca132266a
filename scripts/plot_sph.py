#!/usr/bin/env python3
"""Figures of the SPH runs (issue 4), read from the HDF5 snapshots and the series of each run folder
(a fresh run's diagnostics.json or a study's compact runs/ID/series.h5, dgplot.manifest).
One command per chart:

  plot_sph.py fig1 PNG RUN...    PNG: log10 sigma maps at t = 5, 7.5, 8.75, 10, one row per run (like the
                                 paper's Fig. 1), and beside it PNG with .md, the table of each panel (clumps,
                                 strongest azimuthal mode, m = 4, Jeans length in cells); maps and table
                                 rows are kept in DIR(PNG)/maps/NAME.npz (label, scene hash, commit), and a
                                 RUN whose snapshots are gone is drawn from there
  plot_sph.py fig2 OUT RUN...    OUT/fig2.png: azimuthally averaged sigma(r) at t = 5 (r 0..2, sigma from 0;
                                 the paper's Fig. 2), the mean over the noise seeds of each configuration
                                 (scene, grid, particles) with its +-1 standard deviation band, one panel
                                 per ring set and particle number;
                                 OUT/fig2.json = {"runs": [{"scene", "solver", "h", "particles", "seed", "r",
                                 "sigma", "ring_amplitude", scene_sha256, git_commit}], "configurations":
                                 [mean and standard deviation of the ring amplitudes]}; OUT/fig2.md the table
  plot_sph.py growth OUT RUN...  OUT/growth.{png,json,md}: ring amplitudes against time and their rates
                                 (fit window fixed below) against the local WKB estimates; OUT/sor_cost.png:
                                 cylindrical runs' SOR sweeps and residual per step against clumps
"""
import json, math, os, sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from dgplot.charts import colours, panel_grid, save
from dgplot.files import write_atomically
from dgplot.scene import grid_step, label, local_state, record_at, scene_sha256, scene_value, seed_of
from dgplot.snapshots import load_run, sigma_map

FIG1_TIMES = [5.0, 7.5, 8.75, 10.0]
MAP_PIXELS = 300   # fig1 map cache resolution (a panel of fig1.png is about 300 pixels wide)
FIG2_TIME = 5.0
# Growth fit window, fixed before the runs: amplitudes between t = 1 and t = 4 (after the start-up
# transient, before the rings saturate by t = 5 in the paper).
FIT_WINDOW = (1.0, 4.0)


def wkb_rates(series):
    """Local WKB growth rate at each ring centre from the t = 0 profile: with F(k) = 1 (the unsoftened
    thin disk) s^2 = max_k (2 pi G sigma k - c^2 k^2) - kappa^2 = (pi G sigma)^2 / c^2 - kappa^2 at
    k = pi G sigma / c^2, lambda = 2 c^2 / (G sigma)."""
    gamma = scene_value(series, "disk.gamma")
    out = []
    for c in series["axes"]["ring_centres"]:
        row = local_state(series, c)
        for name, c2 in (("c2=T", row["T"]), ("c2=gamma*T", gamma * row["T"])):
            s2 = (math.pi * row["sigma"]) ** 2 / c2 - row["kappa2"]
            row[name] = {"growth_rate": math.sqrt(s2) if s2 > 0 else 0.0,
                         "wavelength": 2 * c2 / row["sigma"],
                         "Q": math.sqrt(max(row["kappa2"], 0) * c2) / (math.pi * row["sigma"])}
        out.append(row)
    return out


def fit_growth(series):
    t = np.array([r["time"] for r in series["records"]])
    a = np.array([r["ring_amplitude"] for r in series["records"]])
    sel = (t >= FIT_WINDOW[0]) & (t <= FIT_WINDOW[1])
    rates = []
    for k in range(a.shape[1]):
        y = a[sel, k]
        good = y > 0
        if good.sum() >= 3:
            rates.append(float(np.polyfit(t[sel][good], np.log(y[good]), 1)[0]))
        else:
            rates.append(None)
    return rates


def panel_stats(series, t, log_sigma):
    """The numbers behind one fig1 panel: clumps, the strongest azimuthal mode over r = 0.5..2 (m, its
    amplitude and radius), the m = 4 amplitude (the Cartesian grid's imprint), the Jeans length in cells
    (minimum, fraction of particles below 4) and the map's peak log10 sigma."""
    rec = record_at(series, t)
    f = np.array(rec["fourier"])
    r = np.array(series["axes"]["fourier_r"])
    f[(r < 0.5) | (r > 2.0)] = 0.0
    b, m = np.unravel_index(int(f.argmax()), f.shape)
    return {"clumps": rec["clumps"], "mode_m": int(m) + 1, "mode_amplitude": float(f[b, m]), "mode_r": float(r[b]),
            "m4_amplitude": float(f[:, 3].max()), "jeans_cells_min": rec["jeans_cells"]["min"],
            "jeans_below_4": rec["jeans_cells"]["fraction_below_4"],
            "log_sigma_max": float(np.max(log_sigma[np.isfinite(log_sigma)]))}


def fig1_maps(cache, d):
    """The log10 sigma maps of one run at FIG1_TIMES, with its label, provenance and panel_stats, from
    the run's snapshots, merged into the committed cache CACHE/NAME.npz (float16, MAP_PIXELS^2 per time)
    so the figure can be redrawn when some runs' snapshots are gone (they are not committed). Times the
    run has no snapshot for are taken from the cache; None when neither has any."""
    path = os.path.join(cache, os.path.basename(os.path.normpath(d)) + ".npz")
    maps, meta = {}, None
    if os.path.exists(path):
        with np.load(path) as z:
            meta = json.loads(str(z["meta"]))
            maps = {t: z[f"t{t:g}"].astype(float) for t in meta["times"]}
    if os.path.exists(os.path.join(d, "diagnostics.json")):
        s, snaps = load_run(d)
        fresh = {t: sigma_map(snaps[round(t, 6)], n=MAP_PIXELS) for t in FIG1_TIMES if round(t, 6) in snaps}
        if fresh:
            if meta is not None and meta["scene_sha256"] != scene_sha256(s):
                meta, maps = None, {}  # the cache is of another scene: replaced, not merged
            maps.update(fresh)
            stats = (meta or {}).get("stats", {})
            stats.update({f"{t:g}": panel_stats(s, t, m) for t, m in fresh.items()})
            rings = "" if scene_value(s, "rings.balanced", True) else ", rings unbalanced"
            meta = {"label": label(s, s["records"][0]["particles"]) + rings, "times": sorted(maps),
                    "stats": stats, "scene_sha256": scene_sha256(s),
                    "run_git_commit": s["provenance"].get("git_commit")}
            os.makedirs(cache, exist_ok=True)
            np.savez_compressed(path + ".tmp.npz", meta=json.dumps(meta),
                                **{f"t{t:g}": m.astype(np.float16) for t, m in maps.items()})
            os.replace(path + ".tmp.npz", path)
    return (meta, maps) if maps else None


def fig1(png, dirs):
    """One row per run folder, drawn from its snapshots or, where they are gone, the map cache; the
    panels' numbers in the .md beside PNG."""
    rows = [r for r in (fig1_maps(os.path.join(os.path.dirname(png), "maps"), d) for d in dirs) if r is not None]
    if not rows:
        print(f"plot_sph fig1: no run has snapshots or cached maps; {png} left as it is", file=sys.stderr)
        return
    im = None
    fig, axes = plt.subplots(len(rows), 4, figsize=(13, 3.3 * len(rows)), squeeze=False)
    lines = ["| run | t | clumps | strongest mode m (amplitude, r) | m = 4 amplitude | Jeans length in cells: "
             "min, fraction < 4 | max log10 sigma |", "|---|---|---|---|---|---|---|"]
    for row, (meta, maps) in enumerate(rows):
        for col, t in enumerate(FIG1_TIMES):
            ax = axes[row][col]
            ax.set_xticks([]); ax.set_yticks([])
            if t not in maps:
                ax.text(0.5, 0.5, f"t = {t}: not reached", ha="center", va="center", transform=ax.transAxes)
                continue
            im = ax.imshow(maps[t], origin="lower", extent=[-2.3, 2.3, -2.3, 2.3], vmin=-2.5, vmax=-0.5,
                           cmap="inferno")
            ax.set_title(f"t = {t}", fontsize=9)
            p = meta.get("stats", {}).get(f"{t:g}")
            if p:
                lines.append(f"| {meta['label']} | {t:g} | {p['clumps']} | {p['mode_m']} ({p['mode_amplitude']:.3f}, "
                             f"{p['mode_r']:.2f}) | {p['m4_amplitude']:.3f} | {p['jeans_cells_min']:.2f}, "
                             f"{p['jeans_below_4']:.3f} | {p['log_sigma_max']:.2f} |")
        axes[row][0].set_ylabel(meta["label"].replace(" (", "\n("), fontsize=8)
    if im is not None:
        fig.colorbar(im, ax=axes, shrink=0.6, label="log10 sigma")
    fig.savefig(png, dpi=110)
    plt.close(fig)
    write_atomically(os.path.splitext(png)[0] + ".md", "\n".join(lines) + "\n")


def spread(e, *configs):
    """" +- e" (a standard deviation or standard error, two significant digits) for the tables; nothing
    where a configuration is a single run, whose spread over seeds is unknown."""
    return "" if any(len(c["seeds"]) < 2 for c in configs) else f" +- {e:.1e}"


def fig2_chart(out, curves, axes):
    """fig2.png: one panel per ring set (rows: balanced, unbalanced) and particle number (columns), in
    each the grids' mean sigma(r) with the +-1 standard deviation band over seeds and the t = 0 profile
    (at most four lines a panel; one colour per grid throughout)."""
    rows = sorted({c["rings_balanced"] for c, *_ in curves}, reverse=True)
    cols = sorted({c["particles"] for c, *_ in curves})
    colour = colours(sorted({(c["solver"], c["h"]) for c, *_ in curves}))
    fig, ax = panel_grid(rows, cols)
    for c, r, mean, std in curves:
        a, k, seeds = ax[(c["rings_balanced"], c["particles"])], colour[(c["solver"], c["h"])], len(c["seeds"])
        a.plot(r, mean, color=k, label=f"{c['solver']} h={c['h']} ({seeds} seed{'s' if seeds > 1 else ''})")
        a.fill_between(r, mean - std, mean + std, color=k, alpha=0.25, lw=0)
    for (bal, n), a in ax.items():
        a.plot(axes["r"], axes["sigma_unperturbed"], "k:", label="t = 0 (Maclaurin)")
        a.set_title(f"N = {n}, rings {'balanced' if bal else 'unbalanced'}", fontsize=9)
        a.set_xlim(0, 2); a.set_ylim(bottom=0); a.legend(fontsize=7)
    for (bal, n), a in ax.items():
        if bal == rows[-1]:
            a.set_xlabel("r")
        if n == cols[0]:
            a.set_ylabel("sigma")
    fig.suptitle(f"azimuthally averaged sigma(r) at t = {FIG2_TIME} (band: +-1 std over seeds)", fontsize=10)
    fig.tight_layout(); save(fig, os.path.join(out, "fig2.png"))


def fig2(out, loaded):
    runs, groups = [], {}
    for d, s, snaps in loaded:
        rec = record_at(s, FIG2_TIME)
        if rec is None:
            continue
        run = {"scene": s["scene"], "solver": s["solver"], "h": grid_step(s),
               "particles": s["records"][0]["particles"], "seed": seed_of(s), "time": rec["time"],
               "r": s["axes"]["r"], "sigma": rec["sigma_r"], "ring_amplitude": rec["ring_amplitude"],
               "ring_centres": s["axes"]["ring_centres"], "clumps": rec["clumps"],
               "rings_balanced": scene_value(s, "rings.balanced", True),  # runs before the key: balanced
               "scene_sha256": scene_sha256(s),
               "git_commit": s["provenance"]["git_commit"]}
        runs.append(run)
        groups.setdefault((run["scene"], run["solver"], run["h"], run["particles"], run["rings_balanced"]), []).append(run)
    configs, curves = [], []
    for (scene, solver, h, n, bal), members in sorted(groups.items(), key=lambda g: (not g[0][4], g[0][1], g[0][2], g[0][3])):
        sig = np.array([m["sigma"] for m in members])
        amp = np.array([m["ring_amplitude"] for m in members])
        mean, std = sig.mean(axis=0), sig.std(axis=0, ddof=1) if len(members) > 1 else np.zeros(sig.shape[1])
        configs.append({"scene": scene, "solver": solver, "h": h, "particles": n, "rings_balanced": bal,
                        "seeds": [m["seed"] for m in members],
                        "ring_centres": members[0]["ring_centres"],
                        "ring_amplitude_mean": amp.mean(axis=0).tolist(),
                        "ring_amplitude_std": (amp.std(axis=0, ddof=1) if len(members) > 1 else np.zeros(amp.shape[1])).tolist(),
                        "clumps_mean": float(np.mean([m["clumps"] for m in members]))})
        curves.append((configs[-1], members[0]["r"], mean, std))
    if runs:
        fig2_chart(out, curves, loaded[0][1]["axes"])
    write_atomically(os.path.join(out, "fig2.json"),
                     json.dumps({"time": FIG2_TIME, "runs": runs, "configurations": configs}, indent=1))
    lines = ["| configuration | seeds | " + " | ".join(f"ring r = {c}" for c in configs[0]["ring_centres"]) + " |",
             "|---|---|" + "---|" * len(configs[0]["ring_centres"])] if configs else []
    for c in configs:
        cells = " | ".join(f"{m:.4f}{spread(e, c)}" for m, e in zip(c["ring_amplitude_mean"], c["ring_amplitude_std"]))
        tag = "" if c["rings_balanced"] else ", rings unbalanced"
        lines.append(f"| {c['solver']} h = {c['h']}, N = {c['particles']}{tag} | {len(c['seeds'])} | {cells} |")
    # Differences from each cylindrical configuration, with the standard error sqrt(s_a^2 / n_a + s_b^2 / n_b)
    # of the difference of two means (not shown where a side is a single run: its spread is unknown).
    def diff(a, c, k):
        d = a["ring_amplitude_mean"][k] - c["ring_amplitude_mean"][k]
        e = math.sqrt(a["ring_amplitude_std"][k] ** 2 / len(a["seeds"]) + c["ring_amplitude_std"][k] ** 2 / len(c["seeds"]))
        return d, e

    def seeds(c):
        return f"{len(c['seeds'])} seed{'s' if len(c['seeds']) > 1 else ''}"

    statements = []
    for bal in (True, False):
        same = [c for c in configs if c["rings_balanced"] == bal]
        cart = [c for c in same if c["solver"] == "cartesian"]
        tag = "" if bal else ", rings unbalanced"
        for a in sorted([c for c in same if c["solver"] == "cylindrical"], key=lambda c: c["particles"]):
            lines += ["", f"Difference of the ring amplitude, cylindrical h = {a['h']} N = {a['particles']}{tag} minus each "
                          "Cartesian configuration (+- the standard error of the difference of the means, where both have seeds):", "",
                      "| configuration | " + " | ".join(f"ring r = {c}" for c in a["ring_centres"]) + " |",
                      "|---|" + "---|" * len(a["ring_centres"])]
            for c in cart:
                cells = " | ".join(f"{d:+.4f}{spread(e, a, c)}"
                                   for d, e in (diff(a, c, k) for k in range(len(a["ring_centres"]))))
                lines.append(f"| {c['solver']} h = {c['h']}, N = {c['particles']} ({seeds(c)}) | {cells} |")
            # The paper's statements: (1) cylinder minus the coarse Cartesian grid at the same N; (2) minus
            # the halved grid (each N: the same, and the cross counts), as a fraction of (1).
            coarse = [c for c in cart if c["particles"] == a["particles"] and c["h"] == max(x["h"] for x in cart)]
            for b in coarse:
                for c in [c for c in cart if c["h"] < b["h"]]:
                    row = ["balanced" if bal else "unbalanced", f"{a['particles']} ({seeds(a)})", f"{b['h']}",
                           f"{c['h']}, N = {c['particles']} ({seeds(c)})"]
                    for k in (0, 1):
                        d1, d2 = diff(a, b, k)[0], diff(a, c, k)[0]
                        row += [f"{d1:+.4f}", f"{d2:+.4f}", f"{d2 / d1:.2f}"]
                    statements.append("| " + " | ".join(row) + " |")
    if statements:
        c0, c1 = configs[0]["ring_centres"][:2]
        lines += ["", "The paper's two statements: (1) the inner ring grows faster on the cylinder than on the coarse "
                      "Cartesian grid, the difference at the same particle number N; (2) halving the Cartesian step makes "
                      "the difference small, the difference to the fine grid (at N and at the cross counts) and its "
                      "fraction of (1):", "",
                  f"| rings | cylinder N | coarse h | fine h, N | (1) r = {c0} | (2) r = {c0} | fraction | (1) r = {c1} | "
                  f"(2) r = {c1} | fraction |", "|---|---|---|---|---|---|---|---|---|---|"] + statements
    write_atomically(os.path.join(out, "fig2.md"),
        f"Ring amplitude (peak sigma within width / 2 of the centre minus the Maclaurin sigma there) at t = {FIG2_TIME}, "
        "mean +- standard deviation over the noise seeds (none shown for a single run).\n\n" + "\n".join(lines) + "\n")
    print("\n".join(lines))


def sor_cost_chart(out, cyl):
    """sor_cost.png, the paper's cost argument: per cylindrical run (one panel each) the SOR residual
    after each step's sweeps, the sweeps in the last step and the clumps (dashed, right axis)."""
    fig, axes = plt.subplots(1, len(cyl), figsize=(5.2 * len(cyl), 4), squeeze=False)
    for ax, s in zip(axes[0], cyl):
        recs = [r for r in s["records"] if r["step"] > 0]
        t = [r["time"] for r in recs]
        ax2 = ax.twinx()
        ax.semilogy(t, [max(r["gravity"].get("residual_last_step", 0), 1e-16) for r in recs],
                    label="residual after the step's sweeps")
        ax.semilogy(t, [r["gravity"]["iterations_last_step"] for r in recs], label="sweeps in the last step")
        ax2.plot(t, [r["clumps"] for r in recs], "k--", label="clumps")
        ax.set_title(f"N={s['records'][0]['particles']} {scene_value(s, 'gravity.mode')}", fontsize=9)
        ax2.set_ylabel("clumps (sigma > clump_sigma), dashed")
        ax.set_xlabel("t"); ax.legend(fontsize=7, loc="upper left")
    fig.tight_layout(); save(fig, os.path.join(out, "sor_cost.png"))


def growth_chart(out, curves):
    """growth.png: the ring amplitudes against time, one panel per ring (rows) and particle number
    (columns), one line per scene (grid), the fit window shaded."""
    rows = sorted({c[2] for c in curves})
    cols = sorted({c[1] for c in curves})
    colour = colours(sorted({c[0] for c in curves}))
    fig, ax = panel_grid(rows, cols, width=3.6, height=2.8, sharey=True)
    for scene, n, ring, t, a, name in curves:
        ax[(ring, n)].semilogy(t, np.maximum(a, 1e-5), color=colour[scene], label=name)
    for (ring, n), a in ax.items():
        a.axvspan(*FIT_WINDOW, color="0.9")
        a.set_title(f"ring r = {ring}, N = {n}", fontsize=8)
        if a.lines:
            a.legend(fontsize=6)
        if ring == rows[-1]:
            a.set_xlabel("t")
        if n == cols[0]:
            a.set_ylabel("ring amplitude")
    fig.suptitle("ring amplitude (sigma peak - Maclaurin) against t; shaded: the fit window", fontsize=10)
    fig.tight_layout(); save(fig, os.path.join(out, "growth.png"))


def growth(out, loaded):
    cyl = [s for d, s, _ in loaded if s["solver"] == "cylindrical"]
    if cyl:
        sor_cost_chart(out, cyl)
    # Ring growth against local WKB estimates.
    result = {"fit_window": FIT_WINDOW, "runs": []}
    curves = []
    lines = ["| run | ring r | measured rate | WKB c^2=T | WKB c^2=gamma T | Q (gamma T) | lambda (gamma T) |",
             "|---|---|---|---|---|---|---|"]
    for d, s, snaps in loaded:
        t = [r["time"] for r in s["records"]]
        a = np.array([r["ring_amplitude"] for r in s["records"]])
        rates, wkb = fit_growth(s), wkb_rates(s)
        n = s["records"][0]["particles"]
        name = f"{s['scene']} N={n} seed {seed_of(s)}"
        result["runs"].append({"scene": s["scene"], "particles": n, "seed": seed_of(s),
                               "measured": rates, "wkb": wkb})
        for k, row in enumerate(wkb):
            mode = scene_value(s, "gravity.mode", "budget")
            curves.append((s["scene"], n, row["r"], t, a[:, k],
                           s["scene"] + ("" if mode == "budget" else f" ({mode})")))
            m = "-" if rates[k] is None else f"{rates[k]:.2f}"
            lines.append(f"| {name} | {row['r']} | {m} | {row['c2=T']['growth_rate']:.2f} | "
                         f"{row['c2=gamma*T']['growth_rate']:.2f} | {row['c2=gamma*T']['Q']:.2f} | "
                         f"{row['c2=gamma*T']['wavelength']:.2f} |")
    growth_chart(out, curves)
    write_atomically(os.path.join(out, "growth.json"), json.dumps(result, indent=1))
    write_atomically(os.path.join(out, "growth.md"), "\n".join(lines) + "\n")
    print("\n".join(lines))


def main():
    charts = {"fig1": fig1, "fig2": fig2, "growth": growth}
    if len(sys.argv) < 4 or sys.argv[1] not in charts:
        sys.exit("usage: plot_sph.py fig1 PNG RUN_DIR... | {fig2|growth} OUT_DIR RUN_DIR...")
    out = sys.argv[2]
    os.makedirs(os.path.dirname(out) if sys.argv[1] == "fig1" else out, exist_ok=True)
    if sys.argv[1] == "fig1":  # run folders, or names of runs whose maps are cached beside the PNG
        fig1(out, sys.argv[3:])
    else:
        charts[sys.argv[1]](out, [(d,) + load_run(d) for d in sys.argv[3:]])


if __name__ == "__main__":
    main()
