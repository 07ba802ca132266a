#!/usr/bin/python3
"""Charts of the `diskgrav stability` studies (docs/stability.md), one PNG per study JSON found in DIR:
omega.json -> omega.png (SOR sweeps versus omega per harmonic, the default marked), warm_start.json ->
warm_start.png (error versus sweeps after a density change, warm and cold, and the cost against the
direct solve and the Cartesian convolution), boundary.json -> boundary.png (multipole boundary error
versus order and cylinder radius, with the fitted rates and the interior discretisation floor).
Usage: plot_stability.py DIR"""
import json
import math
import os
import sys
import textwrap

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.ticker  # noqa: E402


def footer(fig, doc):
    p = doc.get("provenance", {})
    fig.text(0.005, 0.003, f"commit {str(p.get('git_commit', ''))[:10]}, {p.get('build_type', '')}, "
             f"{p.get('threads', '?')} thread(s), {p.get('cpu_model', '')}, {p.get('timestamp_utc', '')}; "
             "times are this machine's", fontsize=7, color="0.4")


def save(fig, path):
    # Written beside the target and renamed, so an interrupted run never leaves half a PNG.
    tmp = path + ".tmp.png"
    fig.savefig(tmp, dpi=110)
    plt.close(fig)
    os.replace(tmp, path)


def readable_log_ticks(ax):
    # Plain numbers at 1-2-5 steps: a log axis spanning one or two decades otherwise shows one label.
    lo, hi = ax.get_ylim()
    ticks = [m * 10 ** e for e in range(-1, 7) for m in (1, 2, 5) if lo <= m * 10 ** e <= hi]
    if len(ticks) >= 2:
        ax.set_yticks(ticks, [f"{t:g}" for t in ticks])
        ax.yaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())


def grid_text(g):
    return f"nr = {g['nr']}, nz = {g['nz']}, nphi = {g['nphi']}, R = {g['radius']:g}, hr = hz = {g['hr']:.4g}"


def plot_omega(doc, path):
    series = doc["series"]
    cap = doc["config"]["max_iter"]
    tol = doc["config"]["tol"]
    cols = len(series)
    # Top row: the whole range (0, 2) per harmonic; bottom row: a zoom on the default and the optimum.
    fig, axes = plt.subplots(2, cols, figsize=(4.4 * cols, 8.2), squeeze=False)
    for n, s in enumerate(series):
        pts = s["points"]
        ok = [(p["omega"], p["iterations"]) for p in pts if p["converged"]]
        capped = [p["omega"] for p in pts if not p["converged"]]
        w0 = s["default_omega"]
        best = s["best_omega"] is not None
        lo = min(w0, s["best_omega"]) if best else w0
        hi = max(w0, s["best_omega_end"]) if best else w0
        for row, ax in enumerate(axes[:, n]):
            zoom = row == 1
            shown = [(w, k) for w, k in ok if not zoom or lo - 0.05 <= w <= hi + 0.05]
            ax.plot([w for w, _ in shown], [k for _, k in shown], ".-", color="C0", ms=3 if zoom else 2.5, lw=0.8,
                    label="sweeps to tolerance (scan)")
            if capped and not zoom:
                ax.plot(capped, [cap] * len(capped), "x", color="C3", ms=5, label=f"no convergence in {cap} sweeps (cap)")
                ax.axhline(cap, color="C3", lw=0.6, ls=":")
            ax.axvline(w0, color="C1", ls="--", lw=1.3, label="default omega (optimal_omega(m))")
            ax.plot([w0], [s["default_iterations"]], "*", color="C1", ms=11, label="sweeps at the default")
            if best:
                ax.axvspan(s["best_omega"] - 0.001, s["best_omega_end"] + 0.001, color="C2", alpha=0.4,
                           label="scan optimum (fewest sweeps)")
            ax.grid(True, which="both", alpha=0.3)
            ax.set_xlabel("SOR over-relaxation factor omega (dimensionless)")
            if zoom:
                ax.set_xlim(lo - 0.05, hi + 0.05)
                ax.set_title(f"zoom: default {w0:.4f} ({s['default_iterations']} sweeps), optimum "
                             + (f"{s['best_omega']:.4f}-{s['best_omega_end']:.4f} ({s['best_iterations']})"
                                if best else "none"), fontsize=8.5)
            else:
                ax.set_yscale("log")
                ax.set_xlim(0, 2)
                readable_log_ticks(ax)
                ax.set_title(f"harmonic m = {s['m']}  (line-Jacobi rho_J = {s['jacobi_radius']:.6f})", fontsize=10)
            if n == 0:
                ax.set_ylabel("sweeps (iterations) to tolerance")
    handles, labels = axes[0, 0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=len(labels), fontsize=8.5, bbox_to_anchor=(0.5, 0.02))
    nyquist = any(s["m"] == doc["grid"]["nphi"] // 2 for s in series)
    fig.suptitle("Block SOR of the cylindrical solver: sweeps from a cold start until the harmonic's residual falls "
                 f"by {tol:g}\n{doc['disk']} disk, {grid_text(doc['grid'])}"
                 + (f"; m = {doc['grid']['nphi'] // 2} is the Nyquist harmonic" if nyquist else ""), fontsize=10.5)
    footer(fig, doc)
    fig.tight_layout(rect=(0, 0.06, 1, 1))
    save(fig, path)


def plot_warm_start(doc, path):
    cases = doc["cases"]
    fig = plt.figure(figsize=(15, 9.4))
    gs = fig.add_gridspec(2, 3)
    budgets = doc["config"]["budgets"]
    for n, c in enumerate(cases[:4]):
        ax = fig.add_subplot(gs[n // 2, n % 2])
        for r, color, ls in ((c["warm"], "C0", "-"), (c["cold"], "C3", "--")):
            curve = r["curve"]
            ax.loglog(range(1, len(curve) + 1), curve, ls, color=color, lw=1.2, label=f"{r['start']} start")
            bx = [b["budget"] for b in r["budgets"]]
            ax.loglog(bx, [b["error"] for b in r["budgets"]], "o", color=color, ms=5)
            if r["budget_to_floor"] is not None:
                ax.axvline(r["budget_to_floor"], color=color, lw=0.8, ls=":",
                           label=f"fewest sweeps that reach the discretisation error ({r['start']})")
        ax.axhline(c["floor"], color="k", lw=1, label="discretisation error (direct solve vs exact)")
        ax.axhline(c["stale_error"], color="C2", lw=1, ls="-.", label="no solve: the old density's Phi")
        for b in budgets:
            ax.axvline(b, color="0.8", lw=0.5, zorder=0)
        ax.set_xlabel("sweeps per harmonic (fixed-budget mode); dots: budgets " + ", ".join(map(str, budgets)))
        ax.set_ylabel("rel. L2 error of in-plane Phi vs converged")
        title = textwrap.fill(f"{c['name']}: {c['description']}", 75)
        reach = ", ".join(f"{r['start']} {r['budget_to_floor'] if r['budget_to_floor'] is not None else '> curve'}"
                          for r in (c["warm"], c["cold"]))
        ax.set_title(f"{title}\ndensity change {c['change']:.2e}, floor {c['floor']:.2e}, no solve "
                     f"{c['stale_error']:.2e}\nsweeps per harmonic to the floor: {reach}", fontsize=8)
        ax.grid(True, which="both", alpha=0.3)
        if n == 0:
            handles, labels = ax.get_legend_handles_labels()
    # Sweeps over all harmonics to reach the discretisation error (tolerance mode, each harmonic stopping
    # on its own share of the residual).
    names = [c["name"] for c in cases]
    x = range(len(cases))
    ax = fig.add_subplot(gs[0, 2])
    w = 0.38
    warm = [c["warm"]["to_floor"]["total_sweeps"] for c in cases]
    cold = [c["cold"]["to_floor"]["total_sweeps"] for c in cases]
    ax.bar([i - w / 2 for i in x], warm, w, color="C0", label="warm")
    ax.bar([i + w / 2 for i in x], cold, w, color="C3", label="cold")
    for i, c in enumerate(cases):
        for dx, r in ((-w / 2, c["warm"]), (w / 2, c["cold"])):
            t = r["to_floor"]
            ax.annotate(f"{t['total_sweeps']} (max {t['max_sweeps']})\ntol {t['tol']:.0e}", (i + dx, t["total_sweeps"]),
                        ha="center", va="bottom", fontsize=6, rotation=90, xytext=(0, 2), textcoords="offset points")
    ax.set_xticks(list(x), names, fontsize=8)
    ax.set_ylabel("sweeps summed over all harmonics")
    ax.set_title("SOR sweeps to reach the discretisation error\n(tolerance mode; label: most sweeps of one harmonic)",
                 fontsize=9)
    ax.legend(fontsize=8)
    ax.grid(True, axis="y", alpha=0.3)
    ax.margins(y=0.45)
    # Wall time of each way to the same accuracy, against the convolution's fixed cost.
    ax = fig.add_subplot(gs[1, 2])
    w = 0.2
    kinds = (("SOR warm", "C0", lambda c: c["warm"]["to_floor"]["seconds"]),
             ("SOR cold", "C3", lambda c: c["cold"]["to_floor"]["seconds"]),
             ("direct (cylindrical)", "C4", lambda c: c["direct_seconds"]),
             (f"Cartesian FFT {cases[0]['cartesian']['n']}^2", "C2", lambda c: c["cartesian"]["seconds"]))
    for k, (label, color, f) in enumerate(kinds):
        ax.bar([i + (k - 1.5) * w for i in x], [f(c) for c in cases], w, color=color, label=label)
    ax.set_yscale("log")
    ax.set_xticks(list(x), names, fontsize=8)
    ax.set_ylabel("wall seconds per solve")
    ax.set_title(f"Wall time to the discretisation error, {doc['provenance'].get('threads', '?')} thread\n"
                 f"(SOR in tolerance mode; one sweep of all harmonics {doc['sweep_seconds'] * 1e3:.2f} ms)", fontsize=9)
    ax.legend(fontsize=7.5, loc="upper left", ncol=2)
    ax.grid(True, axis="y", which="both", alpha=0.3)
    ax.margins(y=0.3)
    fig.legend(handles, labels, loc="lower left", ncol=3, fontsize=8, bbox_to_anchor=(0.02, 0.015))
    fig.suptitle("Warm starts of the cylindrical SOR after a density change (warm: from the converged solution of "
                 f"the old density; cold: from zero)\n{grid_text(doc['grid'])}, multipole order "
                 f"{doc['config']['multipole_order']}; reference: direct solve of the new density", fontsize=10)
    footer(fig, doc)
    fig.tight_layout(rect=(0, 0.07, 1, 1))
    save(fig, path)


def plot_boundary(doc, path):
    series = doc["series"]
    hr = doc["grid"]["hr"]
    fig, axes = plt.subplots(1, 3, figsize=(16, 5.4))
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    floor = min(s["floor"]["l2"] for s in series)
    ax = axes[0]
    for s, color in zip(series, colors):
        orders = [r["order"] for r in s["rows"]]
        err = [r["boundary"]["l2"] for r in s["rows"]]
        ax.semilogy(orders, err, "o-", color=color, ms=3.5,
                    label=f"R/R_disk = {s['ratio']:g}: x{s['fit_factor']:.3f} per order" if s["fit_factor"] else
                    f"R/R_disk = {s['ratio']:g}")
        if s["fit_factor"]:
            # The fitted line through the fitted points' centroid.
            fit = [(r["order"], r["boundary"]["l2"]) for r in s["rows"]
                   if r["order"] >= 2 and r["boundary"]["l2"] > doc["config"]["fit_floor"]]
            mx = sum(o for o, _ in fit) / len(fit)
            my = sum(math.log10(e) for _, e in fit) / len(fit)
            xs = [fit[0][0], fit[-1][0]]
            ax.semilogy(xs, [10 ** (my + s["fit_slope"] * (o - mx)) for o in xs], ":", color=color, lw=1)
    ax.axhline(floor, color="k", lw=1.2, ls="--", label=f"interior discretisation error {floor:.2e}")
    ax.set_xlabel("multipole order L (boundary expansion up to degree L)")
    ax.set_ylabel("boundary error: rel. L2 of Phi over r < R_disk")
    ax.set_title("Boundary error inside the disk vs order\n(against the same grid with the direct-sum boundary)",
                 fontsize=9.5)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7.5)
    ax = axes[1]
    for s, color in zip(series, colors):
        orders = [r["order"] for r in s["rows"]]
        ax.semilogy(orders, [r["value_error"] for r in s["rows"]], "s-", color=color, ms=3,
                    label=f"R/R_disk = {s['ratio']:g}: x{s['value_fit_factor']:.3f} per order "
                    f"(R_disk/R = {s['disk_factor']:.3f})")
        ref = s["rows"][0]["value_error"]
        ax.semilogy(orders, [ref * s["disk_factor"] ** o for o in orders], ":", color=color, lw=0.9)
    ax.set_xlabel("multipole order L")
    ax.set_ylabel("max |multipole - direct sum| / max |Phi| on side and top faces")
    ax.set_title("Truncation error of the expansion on the cylinder's faces\n(dotted: (R_disk / R)^L from order 0)",
                 fontsize=9.5)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7)
    ax = axes[2]
    ratios = [s["ratio"] for s in series]
    shown = [o for o in (0, 2, 4, 8) if all(any(r["order"] == o for r in s["rows"]) for s in series)]
    for o, color in zip(shown, colors):
        ax.semilogy(ratios, [next(r["error"]["l2"] for r in s["rows"] if r["order"] == o) for s in series], "o-",
                    color=color, label=f"multipole order {o}")
    ax.semilogy(ratios, [s["floor"]["l2"] for s in series], "k--", lw=1.2,
                label="direct-sum ('exact') boundary: interior floor")
    ax.set_xlabel("cylinder radius / disk radius R / R_disk")
    ax.set_ylabel("rel. L2 error of Phi vs exact, r < R_disk")
    ax.set_title(f"Total in-plane error vs cylinder radius (hr = {hr:.4g} fixed)", fontsize=9.5)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.suptitle(f"Multipole boundary of the cylindrical solver (direct method: no iteration error): {doc['disk']} "
                 f"disk, R_disk = {doc['grid']['disk_radius']:g}, hr = hz = {hr:.4g}, nphi = {doc['grid']['nphi']}",
                 fontsize=10)
    footer(fig, doc)
    fig.tight_layout(rect=(0, 0.02, 1, 1))
    save(fig, path)


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    folder = sys.argv[1]
    plots = {"omega": plot_omega, "warm_start": plot_warm_start, "boundary": plot_boundary}
    done = 0
    for name, plot in plots.items():
        src = os.path.join(folder, name + ".json")
        if os.path.exists(src):
            with open(src) as f:
                plot(json.load(f), os.path.join(folder, name + ".png"))
            done += 1
    if not done:
        sys.exit(f"plot_stability.py: no omega.json, warm_start.json or boundary.json in {folder}")


if __name__ == "__main__":
    main()
